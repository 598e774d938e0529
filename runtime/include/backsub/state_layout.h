#pragma once
// Where everything lives in the flat state vector: the one place that computes an offset.
//
//   [kPosition, +3) r_BN_N, [kVelocity, +3) v_BN_N, [kAttitude, +3) sigma_BN,
//   [kRate, +3) omega_BN_B, then one block per generated effector type in gen::EffectorTypes
//   order; inside a block, effector by effector in the order they were added, its coordinates q
//   (kNumCoords values) followed by their rates qDot.
// The accelerations (and the generalized speeds) follow the same order: rDDot_BN_N (3),
// omegaDot_BN_B (3), then every coordinate's second derivative.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include <backsub/eigen_abi.h>
#include <backsub/fields.h>

namespace backsub {

// A generated effector type as a value, so that generic code (lambdas taking `auto tag`) can be
// written once for every type: `using Params = typename decltype(tag)::Params;`.
template <template <typename> class T>
struct EffectorTag {
  template <typename Scalar>
  using Type = T<Scalar>;
  using Effector = T<double>;
  using Params = typename T<double>::Params;
};

namespace detail {
// Block of type T in StateLayout::blocks(): 0 for the hub, then one per generated type. Defined in
// effector_types.h, which every file that names a generated type includes.
template <template <typename> class T>
constexpr int blockOf();
}  // namespace detail

// The hub's part of the state.
struct HubState {
  Eigen::Vector3d r_BN_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_BN_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_BN = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_BN_B = Eigen::Vector3d::Zero();
};

// One coordinate of one effector, for generic output code.
struct CoordinateSlot {
  const char* listName;   // the type's kListName, e.g. "hinged_rigid_bodies"
  std::size_t index;      // effector index within its list
  const char* name;       // kCoordNames entry, e.g. "theta"
  Eigen::Index offset;    // state index of the coordinate
  Eigen::Index rateOffset;  // state index of its rate (in xDot: of its second derivative)
  Eigen::Index accelerationIndex;  // index of its second derivative among the accelerations
};

class StateLayout {
 public:
  static constexpr Eigen::Index kPosition = 0;  // r_BN_N
  static constexpr Eigen::Index kVelocity = 3;  // v_BN_N
  static constexpr Eigen::Index kAttitude = 6;  // sigma_BN
  static constexpr Eigen::Index kRate = 9;      // omega_BN_B
  static constexpr Eigen::Index kHubSize = 12;
  // The accelerations (the generalized speeds' order): the hub's, then every coordinate's.
  static constexpr Eigen::Index kLinearAcceleration = 0;   // rDDot_BN (N; B inside M x = f)
  static constexpr Eigen::Index kAngularAcceleration = 3;  // omegaDot_BN_B
  static constexpr Eigen::Index kHubAccelerations = 6;

  // The state entries of one effector of `numCoords` coordinates: its coordinates, then their
  // rates; a type's effectors follow one another at this stride.
  static constexpr Eigen::Index effectorStride(int numCoords) { return 2 * numCoords; }

  // The effectors of one type: `count` effectors of `numCoords` coordinates each.
  struct Block {
    const char* listName = "";
    const char* const* coordNames = nullptr;
    int numCoords = 0;
    std::size_t count = 0;
    Eigen::Index state = kHubSize;  // state index of the first effector's first coordinate
    Eigen::Index coordinate = 0;    // index of that coordinate among all coordinates
  };

  StateLayout();

  Eigen::Index size() const { return kHubSize + 2 * numCoordinates_; }
  Eigen::Index numCoordinates() const { return numCoordinates_; }
  Eigen::Index numAccelerations() const { return kHubAccelerations + numCoordinates_; }
  // The hub's (empty) block first, then one per generated type (detail::kNumBlocks in all).
  const std::vector<Block>& blocks() const { return blocks_; }

  template <template <typename> class T>
  const Block& block() const {
    return blocks_[detail::blockOf<T>()];
  }
  // State index of effector `index` of type T's coordinates; its rates follow them.
  template <template <typename> class T>
  Eigen::Index coordinates(std::size_t index) const {
    return coordinates(detail::blockOf<T>(), index);
  }
  Eigen::Index coordinates(int block, std::size_t index) const {
    const Block& b = blocks_[static_cast<std::size_t>(block)];
    return b.state + effectorStride(b.numCoords) * static_cast<Eigen::Index>(index);
  }
  template <template <typename> class T>
  Eigen::Index coordinates(EffectorTag<T>, std::size_t index) const {
    return coordinates<T>(index);
  }
  template <template <typename> class T>
  Eigen::Index rates(std::size_t index) const {
    return coordinates<T>(index) + block<T>().numCoords;
  }
  // Index of that effector's first coordinate among all coordinates.
  template <template <typename> class T>
  Eigen::Index coordinateIndex(std::size_t index) const {
    return coordinateIndex(detail::blockOf<T>(), index);
  }
  Eigen::Index coordinateIndex(int block, std::size_t index) const {
    const Block& b = blocks_[static_cast<std::size_t>(block)];
    return b.coordinate + b.numCoords * static_cast<Eigen::Index>(index);
  }

  // Index of that effector's first coordinate's second derivative among the accelerations.
  Eigen::Index accelerationIndex(int block, std::size_t index) const {
    return kHubAccelerations + coordinateIndex(block, index);
  }
  template <template <typename> class T>
  Eigen::Index accelerationIndex(std::size_t index) const {
    return accelerationIndex(detail::blockOf<T>(), index);
  }

  // Every coordinate, in state order.
  std::vector<CoordinateSlot> coordinateSlots() const;
  // State indices of the configuration (r_BN_N, sigma_BN, then every coordinate) and of its
  // rates (v_BN_N, omega_BN_B, then every coordinate's rate), entry by entry in the same order.
  std::vector<Eigen::Index> configurationIndices() const;
  std::vector<Eigen::Index> rateIndices() const;
  // A name for every state entry, the CSV column of its path (stateColumnName(statePaths()),
  // paths.h): "r_BN_N_0" ... "omega_BN_B_2", then "<listName>_<index>_<coordinate>" and
  // "<listName>_<index>_<coordinate>_dot".
  std::vector<std::string> stateNames() const;
  // The hub's entries: {"r_BN_N", kPosition}, ... in state order.
  static const std::array<std::pair<const char*, Eigen::Index>, 4>& hubStates();

  // A state of size() with the hub's entries from `hub` and every effector state zero.
  Eigen::VectorXd pack(const HubState& hub) const;
  // The hub's entries of x; throws std::invalid_argument when x does not have size() entries.
  HubState unpackHub(const Eigen::VectorXd& x) const;

  // One more effector of type T (used by ModelTpl::add).
  template <template <typename> class T>
  void append() {
    ++blocks_[detail::blockOf<T>()].count;
    renumber();
  }

 private:
  void renumber();  // O(number of types)

  std::vector<Block> blocks_;
  Eigen::Index numCoordinates_ = 0;
};

// The scenario section of the hub (a hub state's path is hub.<field>[i]).
inline constexpr char kHubSection[] = "hub";

// Calls f(FieldSpec, member, state offset) for the hub's four states, in state order: the names
// of the state entries, of the scenario's "hub" fields and of the CSV columns.
template <class Hub, class F>  // HubState, const or not
void visitHubStateFields(Hub& h, F&& f) {
  using gen::ParamRule;
  f(FieldSpec{"r_BN_N", FieldShape::kVector3, ParamRule::kAny, "m", true,
              "initial position of B relative to N, N components"},
    h.r_BN_N, StateLayout::kPosition);
  f(FieldSpec{"v_BN_N", FieldShape::kVector3, ParamRule::kAny, "m/s", true,
              "initial inertial velocity of B, N components"},
    h.v_BN_N, StateLayout::kVelocity);
  f(FieldSpec{"sigma_BN", FieldShape::kVector3, ParamRule::kAny, "", true,
              "initial attitude of B relative to N, MRPs (any set; one with norm above 1 is switched to its shadow after the first step)"},
    h.sigma_BN, StateLayout::kAttitude);
  f(FieldSpec{"omega_BN_B", FieldShape::kVector3, ParamRule::kAny, "rad/s", true,
              "initial angular velocity of B relative to N, B components"},
    h.omega_BN_B, StateLayout::kRate);
}

}  // namespace backsub
