#pragma once
// Where everything lives in the input vector u: the one place that names an input or computes its
// offset (the input counterpart of state_layout.h).
//
//   [kForce, +3) force_B, [kTorque, +3) torque_B (the external loads on the hub, B components),
//   then every actuator parameter (gen::ParamRole::kActuator) of every effector, in state order:
//   block by block (StateLayout::blocks()), effector by effector, each actuator scalar in the
//   type's visitLoadParams order (a vector parameter component by component).
//
// u drives the derivative path (dynamics.h: accelerations(model, ws, x, u)); the model's own
// values are the default u0 (ModelTpl::inputDefaults()). `backsub linearize` names B's columns,
// the scenario's `control` section names the inputs it commands and the CSV heads its u_<name>
// columns with names(); paths() are where each input lives in a scenario file.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <backsub/fields.h>
#include <backsub/state_layout.h>

namespace backsub {

// The scenario section of the external loads (a load input's path is external.<field>[i]).
inline constexpr char kLoadsSection[] = "external";

// Calls f(FieldSpec, member, input offset) for the external loads, in input order: the names of
// the inputs, of the scenario's "external" fields and their units.
template <class Vector3, class F>
void visitLoadInputFields(Vector3& force_B, Vector3& torque_B, F&& f) {
  using gen::ParamRule;
  f(FieldSpec{"force_B", FieldShape::kVector3, ParamRule::kAny, "N", false,
              "constant force acting through B, B components (it turns with the hub)"},
    force_B, Eigen::Index{0});
  f(FieldSpec{"torque_B", FieldShape::kVector3, ParamRule::kAny, "N m", false,
              "constant torque about B, B components"},
    torque_B, Eigen::Index{3});
}

namespace detail {
// Calls f(name, member) for every scalar of every actuator parameter of `params` (a vector
// parameter adds "[k]" per component), in visitLoadParams order. Effector is e.g.
// gen::SpinningBody<double>; P its Params (const or not, any scalar type).
template <class Effector, class P, class F>
void forEachActuatorScalar(P& params, F&& f) {
  Effector::visitLoadParams(params, [&](const char* name, gen::ParamRole role, auto& member) {
    if (role != gen::ParamRole::kActuator) return;
    using Member = std::decay_t<decltype(member)>;
    if constexpr (!std::is_base_of_v<Eigen::EigenBase<Member>, Member>) {
      f(name, -1, member);
    } else {
      for (Eigen::Index k = 0; k < member.size(); ++k) f(name, static_cast<int>(k), member.data()[k]);
    }
  });
}

// One actuator scalar of a generated type.
struct ActuatorScalar {
  std::string name;        // "motor_torque", "gimbal_torque", a vector's "name[k]"
  std::size_t laneEntry;   // its index in visitParamScalars order: its entry in a SIMD lane group
};
// Every actuator scalar of the type in block b (none for the hub), in input order.
const std::vector<ActuatorScalar>& actuatorScalars(int block);
}  // namespace detail

class InputLayout {
 public:
  static constexpr Eigen::Index kForce = 0;   // force_B
  static constexpr Eigen::Index kTorque = 3;  // torque_B
  static constexpr Eigen::Index kNumLoads = 6;

  InputLayout() { renumber(StateLayout()); }
  explicit InputLayout(const StateLayout& layout) { renumber(layout); }

  Eigen::Index size() const { return size_; }
  // Whether any effector has actuator inputs (else u is the hub's loads only).
  bool hasActuators() const { return size_ != kNumLoads; }
  // Actuator scalars per effector of block b, and the input index of effector `index`'s first.
  Eigen::Index perEffector(int block) const { return perEffector_[static_cast<std::size_t>(block)]; }
  Eigen::Index offset(int block, std::size_t index) const {
    return offset_[static_cast<std::size_t>(block)] +
           perEffector(block) * static_cast<Eigen::Index>(index);
  }

  // The scenario path of each input: "external.force_B[0]", ..., "spinning_bodies[0].motor_torque".
  std::vector<std::string> paths() const;
  // linearize's input names, inputName() of each path (paths.h): "force_B[0]" ... "torque_B[2]",
  // then "<kListName>[i].<name>" ("spinning_bodies[0].motor_torque").
  std::vector<std::string> names() const;
  // Units of each input where the declaration gives them ("N", "N m" for the loads), else "".
  std::vector<std::string> units() const;
  // Index of the input called `name` (names()), or -1.
  Eigen::Index find(std::string_view name) const;

  // The layout of `layout`'s effectors (ModelTpl::add calls it). O(number of types).
  void renumber(const StateLayout& layout);

 private:
  // Calls f(index, path, units) for every input, in order.
  template <class F>
  void visit(F&& f) const;

  StateLayout state_;
  Eigen::Index size_ = kNumLoads;
  std::vector<Eigen::Index> perEffector_;  // per block of state_
  std::vector<Eigen::Index> offset_;
};

}  // namespace backsub
