#pragma once
// Scenario paths: where a value lives in a scenario file, the one spelling of it
// ("hub.omega_BN_B[1]", "hinged_rigid_bodies[0].k", "external.force_B[2]", "gravity.mu") and the
// one home of the names derived from it. Overrides (`backsub batch --overrides`,
// System.with_overrides), batch results, campaigns and the CSV columns all read and write paths
// through these functions (docs/batch.md, Field paths).
//
//   path    := member ("." member)*     member := name ("[" index "]")*
//   name    := one or more characters other than . [ ]
//   index   := 0 | [1-9][0-9]*  (or * where a path may stand for every element: campaigns)

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <backsub/input_layout.h>
#include <backsub/model_fwd.h>
#include <backsub/state_layout.h>

namespace backsub {

// One step of a path: a member name, an array index, or "[*]" (every element).
struct PathStep {
  enum class Kind { kMember, kIndex, kEveryIndex };
  Kind kind = Kind::kMember;
  std::string member;     // kMember
  std::size_t index = 0;  // kIndex
};

// The steps of `path`; throws InputError "<where>: '<path>' is not a field path like
// hinged_rigid_bodies[0].k" for anything else, and for [*] unless `everyIndex`.
std::vector<PathStep> parsePath(std::string_view path, const std::string& where, bool everyIndex = false);
// The path of `steps`, in the one spelling (parsePath's inverse).
std::string pathString(const std::vector<PathStep>& steps);

// path[index] and path.member.
std::string elementPath(std::string_view path, std::size_t index);
std::string memberPath(std::string_view path, std::string_view member);
// The paths of every entry of a value of `shape` (nested arrays, C order): `path` for a scalar
// (empty shape), path[i] for a vector, path[i][j] for a matrix (an array of rows).
std::vector<std::string> entryPaths(std::string_view path, const std::vector<std::size_t>& shape);

// The path of every state entry, in state order: "hub.r_BN_N[0]" ... "hub.omega_BN_B[2]", then
// "<listName>[i].<coordinate>" and "<listName>[i].<coordinate>_dot".
std::vector<std::string> statePaths(const StateLayout& layout);
// The path of every input, in input order: "external.force_B[0]" ... "external.torque_B[2]", then
// "<listName>[i].<actuator>" ("spinning_bodies[0].motor_torque").
std::vector<std::string> inputPaths(const InputLayout& layout);
// The path of every value of a model, in the order of BatchModel's parameter rows (block by block,
// effector by effector, visitParams order, matrices column-major), then the external loads and
// "gravity.mu" (BatchModel::loads()).
std::vector<std::string> parameterPaths(const Model& model);

// The names derived from paths, each rule stated once:
// the CSV column (SPEC: also linearize's and the controller's state name) of a state path:
// "hub.sigma_BN[0]" -> "sigma_BN_0", "hinged_rigid_bodies[2].theta_dot" ->
// "hinged_rigid_bodies_2_theta_dot" (the hub's prefix dropped, every [i] and . spelt _i and _);
std::string stateColumnName(std::string_view statePath);
// the input name (linearize's inputs, control.inputs; the CSV heads it u_<name>) of an input
// path: a load by its field of `external` ("force_B[0]"), an actuator by its path.
std::string inputName(std::string_view inputPath);

}  // namespace backsub
