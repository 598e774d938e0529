#pragma once
// Checks of the generated parameter rules (gen::ParamRule), shared by Spacecraft and loaders.

#include <Eigen/Core>
#include <string>

#include <backsub/errors.h>
#include <backsub/generated/common.h>

namespace backsub {

// Empty when `value` satisfies `rule`, otherwise the reason, e.g. "must be > 0". Every rule
// requires finite values. Unit length and rotation use the SPEC tolerance 1e-9.
std::string ruleViolation(gen::ParamRule rule, double value);
std::string ruleViolation(gen::ParamRule rule, const Eigen::Vector3d& value);
std::string ruleViolation(gen::ParamRule rule, const Eigen::Matrix3d& value);

// Throws InputError("<path>.<field>: <reason>") for the first parameter that breaks its rule.
template <class Effector>
void validateParams(const typename Effector::Params& params, const std::string& path) {
  Effector::visitParams(params, [&](const char* name, gen::ParamRule rule, const auto& value) {
    const std::string why = ruleViolation(rule, value);
    if (!why.empty()) throw InputError(path + "." + name + ": " + why);
  });
}

}  // namespace backsub
