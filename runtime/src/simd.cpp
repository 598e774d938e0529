#include <backsub/simd.h>

#include <backsub/errors.h>

#include <cstddef>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "simd/kernel.h"

namespace backsub {

namespace detail {
// Each defined by its kernel_<arch>.cpp (BACKSUB_KERNEL_TABLE).
extern const SimdKernels kSse2Kernels;
extern const SimdKernels kAvx2Kernels;
}  // namespace detail

namespace {
// The one table of targets: a new target is a row here with its kernel table's declaration above
// (and its kernel_<arch>.cpp and CMake line; docs/simd-dispatch.md). In enum order, which is
// narrowest first.
struct TargetRow {
  SimdTarget target;
  const char* name;
  bool (*supported)();                  // this CPU and operating system run it
  const detail::SimdKernels* kernels;  // null: no SIMD kernels (the scalar template)
};
// GCC's and clang's checks include the operating system's support for the AVX registers.
constexpr TargetRow kRows[] = {
    {SimdTarget::kScalar, "scalar", [] { return true; }, nullptr},
    {SimdTarget::kSse2, "sse2", [] { return true; }, &detail::kSse2Kernels},  // part of x86-64
    {SimdTarget::kAvx2, "avx2", [] { return __builtin_cpu_supports("avx2") != 0; }, &detail::kAvx2Kernels},
};
constexpr bool inEnumOrder() {
  for (std::size_t i = 0; i < std::size(kRows); ++i) {
    if (static_cast<std::size_t>(kRows[i].target) != i) return false;
  }
  return true;
}
static_assert(inEnumOrder(), "kRows must list the SimdTarget values in enum order");

const TargetRow& row(SimdTarget target) {
  const auto i = static_cast<std::size_t>(target);
  if (i >= std::size(kRows)) {
    throw std::logic_error("SimdTarget " + std::to_string(i) + " has no row in simd.cpp's table");
  }
  return kRows[i];
}

// "sse2 or avx2": the names a message offers.
std::string names(bool kernelsOnly) {
  std::vector<const char*> list;
  for (const TargetRow& r : kRows) {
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

const std::vector<SimdTarget>& simdTargets() {
  static const std::vector<SimdTarget> targets = [] {
    std::vector<SimdTarget> t;
    for (const TargetRow& r : kRows) t.push_back(r.target);
    return t;
  }();
  return targets;
}

const char* simdTargetName(SimdTarget target) { return row(target).name; }

bool parseSimdTargetName(std::string_view name, SimdTarget* target) {
  for (const TargetRow& r : kRows) {
    if (name == r.name) {
      *target = r.target;
      return true;
    }
  }
  return false;
}

int simdLanes(SimdTarget target) {
  const TargetRow& r = row(target);
  return r.kernels ? r.kernels->lanes : 1;
}

bool cpuSupports(SimdTarget target) { return row(target).supported(); }

bool hasSimdKernels(SimdTarget target) { return row(target).kernels != nullptr; }

const detail::SimdKernels& detail::kernelsFor(SimdTarget target) {
  const TargetRow& r = row(target);
  if (!r.kernels) throw InputError(std::string("SIMD target ") + r.name + ": it has no SIMD kernels");
  return *r.kernels;
}

SimdTarget widestSimdTarget() {
  SimdTarget best = SimdTarget::kScalar;
  for (const TargetRow& r : kRows) {
    if (r.supported()) best = r.target;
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
