#pragma once
// The checks of the generated parameter rules (gen::ParamRule, docs/scenario-format.md). This is the one
// implementation: Model's constructor and add() and the scenario loader (validateScenario)
// all use it, so a bad value gets the same message whether it comes from a file or from code.

#include <Eigen/Core>
#include <string>

#include <backsub/errors.h>
#include <backsub/generated/common.h>

namespace backsub {

// docs/scenario-format.md: unit vectors and rotations within 1e-9. Inertia symmetry and the triangle
// inequality use the same tolerance, relative to the inertia's scale, so that inertias computed
// in floating point pass and a flat plate (I3 = I1 + I2 exactly) is accepted.
inline constexpr double kParamRuleTolerance = 1e-9;

// Empty when `value` satisfies `rule`, otherwise the reason, phrased to follow "<path>: " and
// carrying the measured values, e.g. "must be > 0, is -1" or "not a unit vector (norm 1.01,
// tolerance 1e-9)". Every rule, kAny included, requires finite values.
std::string ruleViolation(gen::ParamRule rule, double value);
std::string ruleViolation(gen::ParamRule rule, const Eigen::Vector3d& value);
std::string ruleViolation(gen::ParamRule rule, const Eigen::Matrix3d& value);

// Throws InputError("<path>: <reason>") when `value` breaks `rule`.
template <class Value>
void checkParamRule(const std::string& path, gen::ParamRule rule, const Value& value) {
  std::string why = ruleViolation(rule, value);
  if (!why.empty()) throw InputError(path + ": " + why);
}

// Throws InputError("<path>.<field>: <reason>") for the first parameter that breaks its rule.
template <class Effector>
void validateParams(const typename Effector::Params& params, const std::string& path) {
  Effector::visitParams(params, [&](const char* name, gen::ParamRule rule, const auto& value) {
    // The name is spelled only for a violation: a campaign validates every run's scenario.
    const std::string why = ruleViolation(rule, value);
    if (!why.empty()) throw InputError(path + "." + name + ": " + why);
  });
}

}  // namespace backsub
