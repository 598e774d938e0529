#include <backsub/param_rules.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

namespace backsub {
namespace {

constexpr double kTolerance = 1e-9;  // SPEC section 4

}  // namespace

std::string ruleViolation(gen::ParamRule rule, double value) {
  using gen::ParamRule;
  if (!std::isfinite(value)) return "must be finite";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kPositive:
      return value > 0 ? "" : "must be > 0";
    case ParamRule::kNonNegative:
      return value >= 0 ? "" : "must be >= 0";
    case ParamRule::kUnitVector:
    case ParamRule::kRotation:
    case ParamRule::kInertia:
      break;
  }
  return "rule does not apply to a scalar";
}

std::string ruleViolation(gen::ParamRule rule, const Eigen::Vector3d& value) {
  using gen::ParamRule;
  if (!value.allFinite()) return "must be finite";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kUnitVector:
      return std::abs(value.norm() - 1.0) <= kTolerance ? "" : "must be a unit vector";
    case ParamRule::kPositive:
    case ParamRule::kNonNegative:
    case ParamRule::kRotation:
    case ParamRule::kInertia:
      break;
  }
  return "rule does not apply to a vector";
}

std::string ruleViolation(gen::ParamRule rule, const Eigen::Matrix3d& value) {
  using gen::ParamRule;
  if (!value.allFinite()) return "must be finite";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kRotation: {
      const double orthogonality =
          (value * value.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (orthogonality > kTolerance) return "must be orthonormal";
      return std::abs(value.determinant() - 1.0) <= kTolerance ? "" : "must have determinant +1";
    }
    case ParamRule::kInertia: {
      const double scale = value.cwiseAbs().maxCoeff();
      if ((value - value.transpose()).cwiseAbs().maxCoeff() > kTolerance * scale) {
        return "must be symmetric";
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(value, Eigen::EigenvaluesOnly);
      const Eigen::Vector3d moments = eig.eigenvalues();  // ascending
      if (!(moments(0) > 0)) return "must be positive-definite";
      // A flat plate sits exactly on the bound, so allow rounding there.
      if (moments(0) + moments(1) < moments(2) * (1.0 - kTolerance)) {
        return "principal moments violate the triangle inequality";
      }
      return "";
    }
    case ParamRule::kPositive:
    case ParamRule::kNonNegative:
    case ParamRule::kUnitVector:
      break;
  }
  return "rule does not apply to a matrix";
}

}  // namespace backsub
