#pragma once
// The SIMD targets with kernels (every one but scalar), narrowest first: the batch rollout's, for
// tests and benchmarks that run each one (a target this CPU lacks is theirs to skip).

#include <vector>

#include <backsub/simd.h>

namespace backsub::testsupport {

inline std::vector<SimdTarget> kernelTargets() {
  std::vector<SimdTarget> t;
  for (const SimdTarget target : simdTargets()) {
    if (hasSimdKernels(target)) t.push_back(target);
  }
  return t;
}

}  // namespace backsub::testsupport
