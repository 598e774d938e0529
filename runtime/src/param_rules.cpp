#include <backsub/param_rules.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include <backsub/number_format.h>

namespace backsub {
namespace {

using gen::ParamRule;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

const char* ruleName(ParamRule rule) {
  switch (rule) {
    case ParamRule::kAny: return "kAny";
    case ParamRule::kPositive: return "kPositive";
    case ParamRule::kNonNegative: return "kNonNegative";
    case ParamRule::kUnitVector: return "kUnitVector";
    case ParamRule::kRotation: return "kRotation";
    case ParamRule::kInertia: return "kInertia";
  }
  return "unknown";
}

// A model declared a rule for a parameter of the wrong type: rejected rather than let through.
std::string inapplicable(ParamRule rule, const char* kind) {
  return std::string("rule ") + ruleName(rule) + " does not apply to a " + kind +
         " (error in the effector model)";
}

std::string inertiaViolation(const Mat3& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  if (!((m - m.transpose()).cwiseAbs().maxCoeff() <= kParamRuleTolerance * scale)) {
    return "inertia not symmetric";
  }
  const Mat3 sym = 0.5 * (m + m.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(sym, Eigen::EigenvaluesOnly);
  const Vec3 moments = eig.eigenvalues();  // ascending
  if (!(moments(0) > 0)) {
    return "inertia not positive-definite (smallest principal moment " +
           formatRoundTrip(moments(0)) + ")";
  }
  if (!(moments(2) <= moments(0) + moments(1) + kParamRuleTolerance * moments.sum())) {
    return "principal moments " + formatRoundTrip(moments(0)) + ", " +
           formatRoundTrip(moments(1)) + ", " + formatRoundTrip(moments(2)) +
           " violate the triangle inequality";
  }
  return "";
}

std::string rotationViolation(const Mat3& m) {
  const double orthoError = (m * m.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  const double det = m.determinant();
  if (orthoError <= kParamRuleTolerance && std::abs(det - 1) <= kParamRuleTolerance) return "";
  return "not orthonormal with determinant +1 (max |R R^T - I| = " + formatRoundTrip(orthoError) +
         ", det = " + formatRoundTrip(det) + ", tolerance 1e-9)";
}

}  // namespace

std::string ruleViolation(ParamRule rule, double value) {
  if (!std::isfinite(value)) return "must be a finite number";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kPositive:
      return value > 0 ? "" : "must be > 0, is " + formatRoundTrip(value);
    case ParamRule::kNonNegative:
      return value >= 0 ? "" : "must be >= 0, is " + formatRoundTrip(value);
    case ParamRule::kUnitVector:
    case ParamRule::kRotation:
    case ParamRule::kInertia:
      break;
  }
  return inapplicable(rule, "number");
}

std::string ruleViolation(ParamRule rule, const Vec3& value) {
  if (!value.allFinite()) return "must contain finite numbers only";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kUnitVector: {
      const double norm = value.norm();
      if (std::abs(norm - 1) <= kParamRuleTolerance) return "";
      return "not a unit vector (norm " + formatRoundTrip(norm) + ", tolerance 1e-9)";
    }
    case ParamRule::kPositive:
    case ParamRule::kNonNegative:
    case ParamRule::kRotation:
    case ParamRule::kInertia:
      break;
  }
  return inapplicable(rule, "vector");
}

std::string ruleViolation(ParamRule rule, const Mat3& value) {
  if (!value.allFinite()) return "must contain finite numbers only";
  switch (rule) {
    case ParamRule::kAny:
      return "";
    case ParamRule::kRotation:
      return rotationViolation(value);
    case ParamRule::kInertia:
      return inertiaViolation(value);
    case ParamRule::kPositive:
    case ParamRule::kNonNegative:
    case ParamRule::kUnitVector:
      break;
  }
  return inapplicable(rule, "matrix");
}

}  // namespace backsub
