#include <backsub/simd.h>

#include <backsub/errors.h>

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
}  // namespace detail

namespace {
// AVX2's table: the batch rollout without FMA, so that its bits stay SSE2's, and the effector lanes
// with FMA. On the rare CPU with AVX2 and no FMA the lanes are SSE2's (two at a time, the same
// results to rounding): an AVX2 copy without FMA would add its whole compile time for them.
// Joined at first use, after every table's constant initialization.
const detail::SimdKernels* avx2Kernels() {
  static const detail::SimdKernels joined = [] {
    const detail::SimdKernels& lanes =
        __builtin_cpu_supports("fma") != 0 ? detail::kAvx2FmaLaneKernels : detail::kSse2Kernels;
    detail::SimdKernels k = detail::kAvx2BatchKernels;
    k.effectorLaneSums = lanes.effectorLaneSums;
    k.effectorLaneAccelerations = lanes.effectorLaneAccelerations;
    k.laneSinCos = lanes.laneSinCos;
    return k;
  }();
  return &joined;
}

struct TargetRow {
  const char* name;
  bool (*supported)();                  // this CPU and operating system run it
  const detail::SimdKernels* kernels;  // null: no SIMD kernels (the scalar template)
};
// The one table of targets: a new target is a case here, with its kernel table's declaration
// above (and its kernel_<arch>.cpp and CMake line; docs/simd-dispatch.md). A switch, so that an
// enumerator without its row is a compiler warning (-Wswitch; an error in the project's builds)
// instead of a target that silently runs as another. nullopt: not an enumerator. GCC's and
// clang's CPU checks include the operating system's support for the AVX registers.
std::optional<TargetRow> rowOf(SimdTarget target) {
  switch (target) {
    case SimdTarget::kScalar: return TargetRow{"scalar", [] { return true; }, nullptr};
    case SimdTarget::kSse2: return TargetRow{"sse2", [] { return true; }, &detail::kSse2Kernels};  // part of x86-64
    case SimdTarget::kAvx2:
      return TargetRow{"avx2", [] { return __builtin_cpu_supports("avx2") != 0; }, avx2Kernels()};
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

// The table's answers for every target, asked once (the CPU checks, AVX2's joined kernel table):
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

// "sse2 or avx2": the names a message offers.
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
