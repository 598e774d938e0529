#include <backsub/simd.h>

#include <backsub/errors.h>

#include <cpuid.h>

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "simd/kernel.h"

namespace backsub {

namespace detail {
// Each defined by its kernel_<arch>.cpp (BACKSUB_KERNEL_TABLE and its half tables).
extern const SimdKernels kSse2Kernels;
extern const SimdKernels kAvx2BatchKernels;    // kernel_avx2.cpp: the batch rollout, no FMA
extern const SimdKernels kAvx2FmaLaneKernels;  // kernel_avx2_fma.cpp: the effector lanes, FMA
extern const SimdKernels kAvx512BatchKernels;  // kernel_avx512.cpp: the batch rollout, no FMA
}  // namespace detail

namespace {
// A target's table from two halves: the batch rollout of `batch`, the effector lanes of `lanes`.
detail::SimdKernels joined(const detail::SimdKernels& batch, const detail::SimdKernels& lanes) {
  detail::SimdKernels k = batch;
  k.effectorLanes = lanes.effectorLanes;
  k.effectorLaneSums = lanes.effectorLaneSums;
  k.effectorLaneAccelerations = lanes.effectorLaneAccelerations;
  k.laneSinCos = lanes.laneSinCos;
  return k;
}

// AVX2's table: the batch rollout without FMA, so that its bits stay SSE2's, and the effector lanes
// with FMA. On the rare CPU with AVX2 and no FMA the lanes are SSE2's (two at a time, the same
// results to rounding): an AVX2 copy without FMA would add its whole compile time for them.
// Joined at first use, after every table's constant initialization.
const detail::SimdKernels* avx2Kernels() {
  static const detail::SimdKernels k = joined(
      detail::kAvx2BatchKernels,
      __builtin_cpu_supports("fma") != 0 ? detail::kAvx2FmaLaneKernels : detail::kSse2Kernels);
  return &k;
}

// AVX-512's table: its own batch rollout (8 instances per register, no FMA: SSE2's bits), AVX2's
// effector lanes, whatever AVX2's are on this CPU. A single spacecraft has few effectors of one
// type, so lanes of 8 would mostly compute copies (lane_storage.h pads a group with them); AVX2's
// keep the single-spacecraft results of an AVX-512 CPU those of AVX2, bit for bit.
const detail::SimdKernels* avx512Kernels() {
  static const detail::SimdKernels k = joined(detail::kAvx512BatchKernels, *avx2Kernels());
  return &k;
}

// Whether the operating system saves the register state `mask` of XCR0 on a context switch
// (and the CPU has XGETBV to ask): without it the registers are unusable, whatever CPUID says.
// GCC's and clang's __builtin_cpu_supports make the same check for AVX and AVX-512; made here as
// well, so that it is not left to a compiler runtime's version. XGETBV is spelled as bytes
// (0f 01 d0), so that this generic file needs no -mxsave.
bool osSavesState(unsigned mask) {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid(1, &eax, &ebx, &ecx, &edx) == 0 || (ecx & bit_OSXSAVE) == 0) return false;
  unsigned low = 0, high = 0;
  __asm__(".byte 0x0f, 0x01, 0xd0" : "=a"(low), "=d"(high) : "c"(0));  // xgetbv, XCR0
  return (low & mask) == mask;
}
// XCR0's bits: 1 SSE (xmm), 2 AVX (upper halves of ymm), 5 opmask (k0-k7), 6 ZMM_Hi256 (upper
// halves of zmm0-15), 7 Hi16_ZMM (zmm16-31).
constexpr unsigned kXcr0Avx = 0x2u | 0x4u;
constexpr unsigned kXcr0Avx512 = kXcr0Avx | 0x20u | 0x40u | 0x80u;

bool avx2Supported() { return __builtin_cpu_supports("avx2") != 0 && osSavesState(kXcr0Avx); }
// Every instruction set kernel_avx512.cpp is compiled with (runtime/CMakeLists.txt: Eigen wants
// -mfma beside -mavx512f, and -mavx2 is implied).
bool avx512Supported() {
  return avx2Supported() && __builtin_cpu_supports("fma") != 0 && __builtin_cpu_supports("avx512f") != 0 &&
         __builtin_cpu_supports("avx512cd") != 0 && __builtin_cpu_supports("avx512dq") != 0 &&
         __builtin_cpu_supports("avx512bw") != 0 && osSavesState(kXcr0Avx512);
}

struct TargetRow {
  const char* name;
  bool (*supported)();                  // this CPU and operating system run it
  const detail::SimdKernels* kernels;  // null: no SIMD kernels (the scalar template)
};
// The one table of targets: a new target is a case here, with its kernel table's declaration
// above (and its kernel_<arch>.cpp and CMake line; docs/simd-dispatch.md). A switch, so that an
// enumerator without its row is a compiler warning (-Wswitch; an error in the project's builds)
// instead of a target that silently runs as another. nullopt: not an enumerator. The CPU checks
// include the operating system's support for the registers (osSavesState).
std::optional<TargetRow> rowOf(SimdTarget target) {
  switch (target) {
    case SimdTarget::kScalar: return TargetRow{"scalar", [] { return true; }, nullptr};
    case SimdTarget::kSse2: return TargetRow{"sse2", [] { return true; }, &detail::kSse2Kernels};  // part of x86-64
    case SimdTarget::kAvx2: return TargetRow{"avx2", &avx2Supported, avx2Kernels()};
    case SimdTarget::kAvx512: return TargetRow{"avx512", &avx512Supported, avx512Kernels()};
  }
  return std::nullopt;
}

[[noreturn, gnu::cold, gnu::noinline]] void throwNoRow(SimdTarget target) {
  throw std::logic_error("SimdTarget " + std::to_string(static_cast<int>(target)) +
                         " has no row in simd.cpp's table");
}

TargetRow row(SimdTarget target) {
  if (const std::optional<TargetRow> r = rowOf(target)) return *r;
  throwNoRow(target);
}

// The table's answers for every target, asked once (the CPU checks, the joined kernel tables):
// the derivative path asks cpuSupports and kernelsFor on every call. A fixed array, built at
// first use, so that no call allocates.
struct ResolvedRow {
  bool supported = false;
  const detail::SimdKernels* kernels = nullptr;
};
constexpr std::size_t kMaxTargets = 8;
struct ResolvedRows {
  std::array<ResolvedRow, kMaxTargets> rows{};
  std::size_t count = 0;
};
// Out of line, so that the callers' fast path (the guard, an index, a load) saves no registers.
[[gnu::noinline]] ResolvedRows resolveRows() {
  ResolvedRows r;
  for (std::optional<TargetRow> t; (t = rowOf(static_cast<SimdTarget>(r.count)));) {
    if (r.count == kMaxTargets) throw std::logic_error("simd.cpp: more targets than kMaxTargets");
    r.rows[r.count] = ResolvedRow{t->supported(), t->kernels};
    ++r.count;
  }
  return r;
}
// The answers for `target`; throws std::logic_error when it has no row.
[[gnu::always_inline]] inline const ResolvedRow& resolved(SimdTarget target) {
  static const ResolvedRows table = resolveRows();
  const auto i = static_cast<std::size_t>(target);
  if (i >= table.count) throwNoRow(target);
  return table.rows[i];
}

// "sse2, avx2 or avx512": the names a message offers.
std::string names(bool kernelsOnly) {
  std::vector<const char*> list;
  for (const SimdTarget t : simdTargets()) {
    const TargetRow r = row(t);
    if (!kernelsOnly || r.kernels) list.push_back(r.name);
  }
  std::string text;
  for (std::size_t i = 0; i < list.size(); ++i) {
    text += i == 0 ? "" : (i + 1 == list.size() ? " or " : ", ");
    text += list[i];
  }
  return text;
}
}  // namespace

// The enumerators are 0, 1, 2, ... (simd.h), so they are the values with a row, counted up.
const std::vector<SimdTarget>& simdTargets() {
  static const std::vector<SimdTarget> targets = [] {
    std::vector<SimdTarget> t;
    for (int i = 0; rowOf(static_cast<SimdTarget>(i)); ++i) t.push_back(static_cast<SimdTarget>(i));
    return t;
  }();
  return targets;
}

const char* simdTargetName(SimdTarget target) { return row(target).name; }

bool parseSimdTargetName(std::string_view name, SimdTarget* target) {
  for (const SimdTarget t : simdTargets()) {
    if (name == row(t).name) {
      *target = t;
      return true;
    }
  }
  return false;
}

int simdLanes(SimdTarget target) {
  const detail::SimdKernels* k = resolved(target).kernels;
  return k ? k->lanes : 1;
}

bool cpuSupports(SimdTarget target) { return resolved(target).supported; }

bool hasSimdKernels(SimdTarget target) { return resolved(target).kernels != nullptr; }

namespace {
[[noreturn, gnu::cold, gnu::noinline]] void throwNoKernels(SimdTarget target) {
  throw InputError(std::string("SIMD target ") + row(target).name + ": it has no SIMD kernels");
}
}  // namespace

const detail::SimdKernels& detail::kernelsFor(SimdTarget target) {
  const detail::SimdKernels* k = resolved(target).kernels;
  if (!k) throwNoKernels(target);
  return *k;
}

SimdTarget widestSimdTarget() {
  SimdTarget best = SimdTarget::kScalar;
  for (const SimdTarget t : simdTargets()) {
    if (cpuSupports(t)) best = t;
  }
  return best;
}

SimdTarget selectSimdTarget(SimdTarget requested, const std::string& source) {
  if (!cpuSupports(requested)) {
    throw InputError(source + ": this CPU does not support " + simdTargetName(requested));
  }
  return requested;
}

SimdTarget parseSimdTarget(std::string_view name, const std::string& source, bool kernelsOnly) {
  SimdTarget t;
  if (!parseSimdTargetName(name, &t) || (kernelsOnly && !hasSimdKernels(t))) {
    throw InputError(source + ": must be " + names(kernelsOnly) + ", is '" + std::string(name) + "'");
  }
  return selectSimdTarget(t, source);
}

std::optional<SimdTarget> simdTargetFromVariable(const char* value, bool kernelsOnly) {
  if (value == nullptr || *value == '\0') return std::nullopt;
  return parseSimdTarget(value, kSimdVariable, kernelsOnly);
}

}  // namespace backsub
