#pragma once
// Run-time choice of the SIMD instruction set for code compiled once per target (the batch
// rollout's kernels, the derivative path's effector lanes; docs/simd-dispatch.md). The default
// build has no -march: only the kernel files of a target are compiled with its flags, and one is
// picked on the running CPU. The library reads no environment: a caller that lets users force a
// target (the CLI's --simd and BACKSUB_SIMD, the Python module's BACKSUB_SIMD) parses the name
// with parseSimdTarget and passes the target down.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace backsub {

// Numbered 0, 1, 2, ... narrowest first (simdTargets() counts them up through simd.cpp's table).
enum class SimdTarget {
  kScalar,  // no SIMD kernel: the header-only scalar code (the derivative path only)
  kSse2,  // x86-64 baseline: 2 doubles per register
  kAvx2,  // AVX2: 4 doubles per register
  kAvx512,  // AVX-512 F, CD, DQ and BW: the batch rollout 8 doubles per register; the
            // derivative path's effector lanes are AVX2's (docs/simd-dispatch.md)
};

// Every target, narrowest first (the table in simd.cpp, which also names each one's kernels).
const std::vector<SimdTarget>& simdTargets();
// "scalar", "sse2", "avx2", "avx512": the names BACKSUB_SIMD and --simd take.
const char* simdTargetName(SimdTarget target);
// False when no target is called `name`.
bool parseSimdTargetName(std::string_view name, SimdTarget* target);
// Doubles per register of the batch rollout (its lanes, instances): 1 for kScalar.
int simdLanes(SimdTarget target);
// Whether this CPU and operating system run the target's instructions.
bool cpuSupports(SimdTarget target);
// Whether the target has SIMD kernels (every one but kScalar): the batch rollout needs them,
// since its lanes are instances.
bool hasSimdKernels(SimdTarget target);

// The widest target this CPU supports.
SimdTarget widestSimdTarget();
// `requested`, after checking that this CPU runs it (InputError naming `source` otherwise).
SimdTarget selectSimdTarget(SimdTarget requested, const std::string& source);
// The target called `name`, checked for this CPU: what --simd or BACKSUB_SIMD says, `source`
// naming which. With `kernelsOnly`, only targets with SIMD kernels are accepted (the batch).
// Throws InputError "<source>: must be sse2, avx2 or avx512, is 'neon'" (the accepted names
// listed).
SimdTarget parseSimdTarget(std::string_view name, const std::string& source, bool kernelsOnly = false);

// The environment variable that forces a target for a whole program. Only the edges read it (the
// CLI, the Python module) and pass its value here: null or empty is "not set" (nullopt),
// anything else is parsed as parseSimdTarget does, naming BACKSUB_SIMD.
inline constexpr const char* kSimdVariable = "BACKSUB_SIMD";
std::optional<SimdTarget> simdTargetFromVariable(const char* value, bool kernelsOnly = false);

}  // namespace backsub
