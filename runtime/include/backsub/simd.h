#pragma once
// Run-time choice of the SIMD instruction set for code compiled once per target (the batch
// rollout's kernels, the derivative path's effector lanes; docs/simd-dispatch.md). The default
// build has no -march: only the kernel files of a target are compiled with its flags, and this
// picks one on the running CPU.

#include <string_view>

namespace backsub {

enum class SimdTarget {
  kScalar,  // no SIMD kernel: the header-only scalar code (the derivative path only)
  kSse2,  // x86-64 baseline: 2 doubles per register
  kAvx2,  // AVX2: 4 doubles per register
};

// "scalar", "sse2", "avx2": the names BACKSUB_SIMD and --simd take.
const char* simdTargetName(SimdTarget target);
// False when no target is called `name`.
bool parseSimdTargetName(std::string_view name, SimdTarget* target);
// Doubles per register (lanes): 1 for kScalar.
int simdLanes(SimdTarget target);
// Whether this CPU and operating system run the target's instructions.
bool cpuSupports(SimdTarget target);

// The widest target this CPU supports, unless the environment variable BACKSUB_SIMD names one
// (to force a narrower one, or to compare targets). Throws InputError naming BACKSUB_SIMD when
// it names no target or one this CPU cannot run.
SimdTarget selectSimdTarget();
// The same with an explicit request (what BACKSUB_SIMD would say); checked the same way.
SimdTarget selectSimdTarget(SimdTarget requested, const char* source);

}  // namespace backsub
