#pragma once
// The declaration of a scenario field that is not an effector parameter (hub state, external
// loads, gravity, simulation settings): name, shape, rule, units, whether a file may omit it, and
// the line of documentation. One table per section, beside the struct that holds its values
// (visitHubStateFields in state_layout.h, visitLoadInputFields in input_layout.h,
// visitSimulationFields in integrators.h, visitControlFields in control.h), and one list of the
// sections (visitScenarioSections in scenario.h), drive the reader, the validator, the writer,
// the Python keywords and docs/scenario-format.md, the way the generated visitParams does for
// effector parameters.
// A field a file may omit takes the value its C++ member is initialised with.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <backsub/generated/common.h>
#include <backsub/param_rules.h>

namespace backsub {

// kName: one of a fixed set of names (an enum); kNameList: an array of strings; kVector: an array
// of numbers of any length; kMatrix: an array of rows of numbers; kText: a string.
enum class FieldShape { kNumber, kVector3, kMatrix3, kCount, kName, kNameList, kVector, kMatrix, kText };

// The shape as the documentation and the Python module name it.
inline const char* fieldShapeName(FieldShape shape) {
  switch (shape) {
    case FieldShape::kNumber: return "number";
    case FieldShape::kVector3: return "3-vector";
    case FieldShape::kMatrix3: return "3x3 matrix";
    case FieldShape::kCount: return "integer";
    case FieldShape::kName: return "string";
    case FieldShape::kNameList: return "list of names";
    case FieldShape::kVector: return "vector";
    case FieldShape::kMatrix: return "matrix";
    case FieldShape::kText: return "text";
  }
  return "?";
}

struct FieldSpec {
  const char* name;
  FieldShape shape;
  gen::ParamRule rule;  // numbers, vectors and matrices; a kCount is an integer >= 1
  const char* units;    // "" for dimensionless
  bool required;
  const char* doc;
};

// Empty when `value` obeys the field's rule, else the reason (as ruleViolation).
inline std::string fieldViolation(const FieldSpec& spec, double value) {
  return ruleViolation(spec.rule, value);
}
inline std::string fieldViolation(const FieldSpec& spec, const Eigen::Vector3d& value) {
  return ruleViolation(spec.rule, value);
}
inline std::string fieldViolation(const FieldSpec& spec, const Eigen::Matrix3d& value) {
  return ruleViolation(spec.rule, value);
}
inline std::string fieldViolation(const FieldSpec&, int count) {
  return count >= 1 ? std::string() : "must be an integer >= 1, is " + std::to_string(count);
}
inline std::string fieldViolation(const FieldSpec& spec, const Eigen::VectorXd& value) {
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const std::string why = ruleViolation(spec.rule, value(i));
    if (!why.empty()) return "element [" + std::to_string(i) + "] " + why;
  }
  return {};
}
inline std::string fieldViolation(const FieldSpec&, const Eigen::MatrixXd&) { return {}; }
inline std::string fieldViolation(const FieldSpec&, const std::vector<std::string>&) { return {}; }
inline std::string fieldViolation(const FieldSpec&, const std::string&) { return {}; }
template <class Enum>
std::string fieldViolation(const FieldSpec&, Enum) {
  return {};  // a name is checked when read: an enum holds only valid ones
}

// Throws InputError("<section>.<name>: <reason>").
template <class Value>
void checkField(const char* section, const FieldSpec& spec, const Value& value) {
  const std::string why = fieldViolation(spec, value);
  if (!why.empty()) throw InputError(std::string(section) + "." + spec.name + ": " + why);
}

}  // namespace backsub
