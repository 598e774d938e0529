#include <backsub/state_layout.h>

#include <backsub/effector_types.h>
#include <backsub/paths.h>

#include <stdexcept>

namespace backsub {
namespace {

template <template <typename> class T>
StateLayout::Block blockFor() {
  StateLayout::Block b;
  b.listName = T<double>::kListName;
  b.coordNames = T<double>::kCoordNames.data();
  b.numCoords = T<double>::kNumCoords;
  return b;
}

template <typename List>
struct AllBlocks;
template <template <typename> class... Ts>
struct AllBlocks<gen::EffectorTypeList<Ts...>> {
  static std::vector<StateLayout::Block> make() {
    return {blockFor<gen::Hub>(), blockFor<Ts>()...};
  }
};

}  // namespace

StateLayout::StateLayout() : blocks_(AllBlocks<gen::EffectorTypes>::make()) {
  blocks_[0].count = 1;  // the hub: no coordinates of its own
  renumber();
}

void StateLayout::renumber() {
  numCoordinates_ = 0;
  for (Block& b : blocks_) {
    b.coordinate = numCoordinates_;
    b.state = kHubSize + 2 * numCoordinates_;
    numCoordinates_ += b.numCoords * static_cast<Eigen::Index>(b.count);
  }
}

const std::array<std::pair<const char*, Eigen::Index>, 4>& StateLayout::hubStates() {
  static const std::array<std::pair<const char*, Eigen::Index>, 4> states = [] {
    std::array<std::pair<const char*, Eigen::Index>, 4> out;
    std::size_t i = 0;
    const HubState any;
    visitHubStateFields(any, [&](const FieldSpec& spec, const auto&, Eigen::Index offset) {
      out[i++] = {spec.name, offset};
    });
    return out;
  }();
  return states;
}

Eigen::VectorXd StateLayout::pack(const HubState& hub) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  visitHubStateFields(hub, [&](const FieldSpec&, const Eigen::Vector3d& value, Eigen::Index offset) {
    x.segment<3>(offset) = value;
  });
  return x;
}

HubState StateLayout::unpackHub(const Eigen::VectorXd& x) const {
  if (x.size() != size()) {
    throw std::invalid_argument("state vector has " + std::to_string(x.size()) +
                                " elements, expected " + std::to_string(size()));
  }
  HubState hub;
  visitHubStateFields(hub, [&](const FieldSpec&, Eigen::Vector3d& value, Eigen::Index offset) {
    value = x.segment<3>(offset);
  });
  return hub;
}

std::vector<CoordinateSlot> StateLayout::coordinateSlots() const {
  std::vector<CoordinateSlot> out;
  out.reserve(static_cast<std::size_t>(numCoordinates_));
  for (const Block& b : blocks_) {
    for (std::size_t i = 0; i < b.count; ++i) {
      for (int c = 0; c < b.numCoords; ++c) {
        const Eigen::Index offset = b.state + effectorStride(b.numCoords) * static_cast<Eigen::Index>(i) + c;
        const Eigen::Index coordinate = b.coordinate + b.numCoords * static_cast<Eigen::Index>(i) + c;
        out.push_back(CoordinateSlot{b.listName, i, b.coordNames[c], offset, offset + b.numCoords,
                                     kHubAccelerations + coordinate});
      }
    }
  }
  return out;
}

namespace {
std::vector<Eigen::Index> hubAndSlots(const StateLayout& layout, Eigen::Index first, Eigen::Index second,
                                      Eigen::Index CoordinateSlot::*slotIndex) {
  std::vector<Eigen::Index> out;
  for (const Eigen::Index hub : {first, second}) {
    for (int i = 0; i < 3; ++i) out.push_back(hub + i);
  }
  for (const CoordinateSlot& slot : layout.coordinateSlots()) out.push_back(slot.*slotIndex);
  return out;
}
}  // namespace

std::vector<Eigen::Index> StateLayout::configurationIndices() const {
  return hubAndSlots(*this, kPosition, kAttitude, &CoordinateSlot::offset);
}

std::vector<Eigen::Index> StateLayout::rateIndices() const {
  return hubAndSlots(*this, kVelocity, kRate, &CoordinateSlot::rateOffset);
}

std::vector<std::string> StateLayout::stateNames() const {
  std::vector<std::string> names;
  for (const std::string& path : statePaths(*this)) names.push_back(stateColumnName(path));
  return names;
}

}  // namespace backsub
