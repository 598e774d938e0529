#include <backsub/simd.h>

#include <backsub/errors.h>

#include <cstdlib>
#include <string>

namespace backsub {

namespace {
constexpr SimdTarget kTargets[] = {SimdTarget::kScalar, SimdTarget::kSse2, SimdTarget::kAvx2};  // narrowest first
}  // namespace

const char* simdTargetName(SimdTarget target) {
  switch (target) {
    case SimdTarget::kScalar: return "scalar";
    case SimdTarget::kSse2: return "sse2";
    case SimdTarget::kAvx2: return "avx2";
  }
  return "?";
}

bool parseSimdTargetName(std::string_view name, SimdTarget* target) {
  for (const SimdTarget t : kTargets) {
    if (name == simdTargetName(t)) {
      *target = t;
      return true;
    }
  }
  return false;
}

int simdLanes(SimdTarget target) {
  switch (target) {
    case SimdTarget::kScalar: return 1;
    case SimdTarget::kSse2: return 2;
    case SimdTarget::kAvx2: return 4;
  }
  return 1;
}

bool cpuSupports(SimdTarget target) {
  // GCC's and clang's checks include the operating system's support for the AVX registers.
  if (target == SimdTarget::kAvx2) return __builtin_cpu_supports("avx2");
  return true;  // scalar code, and SSE2 is part of x86-64
}

SimdTarget selectSimdTarget(SimdTarget requested, const char* source) {
  if (!cpuSupports(requested)) {
    throw InputError(std::string(source) + ": this CPU does not support " +
                     simdTargetName(requested));
  }
  return requested;
}

SimdTarget selectSimdTarget() {
  if (const char* forced = std::getenv("BACKSUB_SIMD"); forced != nullptr && *forced != '\0') {
    SimdTarget t;
    if (!parseSimdTargetName(forced, &t)) {
      throw InputError(std::string("BACKSUB_SIMD: must be scalar, sse2 or avx2, is \"") + forced + "\"");
    }
    return selectSimdTarget(t, "BACKSUB_SIMD");
  }
  SimdTarget best = SimdTarget::kScalar;
  for (const SimdTarget t : kTargets) {
    if (cpuSupports(t)) best = t;
  }
  return best;
}

}  // namespace backsub
