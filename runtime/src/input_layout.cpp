#include <backsub/input_layout.h>

#include <backsub/model.h>
#include <backsub/paths.h>

namespace backsub {
namespace detail {
namespace {

// The lane entry of every actuator scalar: its position among visitParamScalars' scalars, found by
// address on a default Params (the parameters come first in a lane group, simd/lane_storage.h).
template <template <typename> class T>
std::vector<ActuatorScalar> actuatorScalarsOf() {
  using Type = T<double>;
  typename Type::Params p;
  std::vector<const double*> lane;
  visitParamScalars<Type>(p, [&](const double& v) { lane.push_back(&v); });
  std::vector<ActuatorScalar> out;
  forEachActuatorScalar<Type>(p, [&](const char* name, int k, const double& v) {
    std::size_t entry = 0;
    while (lane[entry] != &v) ++entry;
    out.push_back({k < 0 ? std::string(name) : elementPath(name, static_cast<std::size_t>(k)), entry});
  });
  return out;
}

using ActuatorTable = std::array<std::vector<ActuatorScalar>, kNumBlocks>;
// Out of line, so that actuatorScalars (called by every derivative call with actuators) is a
// guard check and an index, without the register saves of an inlined initialisation.
[[gnu::noinline]] ActuatorTable makeActuatorTable() {
  ActuatorTable t;
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    t[static_cast<std::size_t>(blockOf<Tag::template Type>())] = actuatorScalarsOf<Tag::template Type>();
  });
  return t;
}

}  // namespace

const std::vector<ActuatorScalar>& actuatorScalars(int block) {
  static const ActuatorTable table = makeActuatorTable();
  return table[static_cast<std::size_t>(block)];
}
}  // namespace detail

void InputLayout::renumber(const StateLayout& layout) {
  state_ = layout;
  size_ = kNumLoads;
  const int numBlocks = static_cast<int>(layout.blocks().size());
  perEffector_.assign(layout.blocks().size(), 0);
  offset_.assign(layout.blocks().size(), 0);
  for (int b = 0; b < numBlocks; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    perEffector_[ub] = b == 0 ? 0 : static_cast<Eigen::Index>(detail::actuatorScalars(b).size());
    offset_[ub] = size_;
    size_ += perEffector_[ub] * static_cast<Eigen::Index>(b == 0 ? 0 : layout.blocks()[ub].count);
  }
}

template <class F>
void InputLayout::visit(F&& f) const {
  Eigen::Vector3d any;
  visitLoadInputFields(any, any, [&](const FieldSpec& spec, const Eigen::Vector3d&, Eigen::Index offset) {
    const std::vector<std::string> entries = entryPaths(memberPath(kLoadsSection, spec.name), {3});
    for (std::size_t i = 0; i < entries.size(); ++i) {
      f(offset + static_cast<Eigen::Index>(i), entries[i], std::string(spec.units));
    }
  });
  for (int b = 1; b < static_cast<int>(state_.blocks().size()); ++b) {
    const StateLayout::Block& block = state_.blocks()[static_cast<std::size_t>(b)];
    for (std::size_t i = 0; i < block.count; ++i) {
      const std::string effector = elementPath(block.listName, i);
      Eigen::Index next = offset(b, i);
      for (const detail::ActuatorScalar& a : detail::actuatorScalars(b)) {
        f(next++, memberPath(effector, a.name), std::string());
      }
    }
  }
}

std::vector<std::string> InputLayout::paths() const {
  std::vector<std::string> out;
  visit([&](Eigen::Index, const std::string& path, const std::string&) { out.push_back(path); });
  return out;
}

std::vector<std::string> InputLayout::names() const {
  std::vector<std::string> out;
  visit([&](Eigen::Index, const std::string& path, const std::string&) { out.push_back(inputName(path)); });
  return out;
}

std::vector<std::string> InputLayout::units() const {
  std::vector<std::string> out;
  visit([&](Eigen::Index, const std::string&, const std::string& u) { out.push_back(u); });
  return out;
}

Eigen::Index InputLayout::find(std::string_view name) const {
  Eigen::Index found = -1;
  visit([&](Eigen::Index i, const std::string& path, const std::string&) {
    if (found < 0 && inputName(path) == name) found = i;
  });
  return found;
}

}  // namespace backsub
