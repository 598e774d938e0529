// The value rules of SPEC section 4, applied to a Scenario however it was made.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include <backsub/scenario.h>

namespace backsub {
namespace {

using gen::ParamRule;

// SPEC section 4: unit vectors and rotations within 1e-9. Symmetry and the triangle inequality
// use the same relative tolerance so that inertias computed in floating point pass, and a flat
// plate (I3 = I1 + I2 exactly) is accepted.
constexpr double kTolerance = 1e-9;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

void checkFinite(const std::string& path, double v) {
  if (!std::isfinite(v)) fail(path, "must be a finite number");
}
template <typename Derived>
void checkFinite(const std::string& path, const Eigen::MatrixBase<Derived>& m) {
  if (!m.allFinite()) fail(path, "must contain finite numbers only");
}

void checkRule(const std::string& path, ParamRule rule, double v) {
  checkFinite(path, v);
  if (rule == ParamRule::kPositive && !(v > 0)) fail(path, "must be > 0, is " + formatRoundTrip(v));
  if (rule == ParamRule::kNonNegative && !(v >= 0)) {
    fail(path, "must be >= 0, is " + formatRoundTrip(v));
  }
}

void checkRule(const std::string& path, ParamRule rule, const Vec3& v) {
  checkFinite(path, v);
  if (rule == ParamRule::kUnitVector && !(std::abs(v.norm() - 1) <= kTolerance)) {
    fail(path, "not a unit vector (norm " + formatRoundTrip(v.norm()) + ", tolerance 1e-9)");
  }
}

void checkInertia(const std::string& path, const Mat3& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  if (!((m - m.transpose()).cwiseAbs().maxCoeff() <= kTolerance * scale)) {
    fail(path, "inertia not symmetric");
  }
  const Mat3 sym = 0.5 * (m + m.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(sym, Eigen::EigenvaluesOnly);
  const Vec3 moments = eig.eigenvalues();  // ascending
  if (!(moments(0) > 0)) {
    fail(path, "inertia not positive-definite (smallest principal moment " +
                   formatRoundTrip(moments(0)) + ")");
  }
  if (!(moments(2) <= moments(0) + moments(1) + kTolerance * moments.sum())) {
    fail(path, "principal moments " + formatRoundTrip(moments(0)) + ", " +
                   formatRoundTrip(moments(1)) + ", " + formatRoundTrip(moments(2)) +
                   " violate the triangle inequality");
  }
}

void checkRotation(const std::string& path, const Mat3& m) {
  const double orthoError = (m * m.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  const double det = m.determinant();
  if (!(orthoError <= kTolerance && std::abs(det - 1) <= kTolerance)) {
    fail(path, "not orthonormal with determinant +1 (max |R R^T - I| = " +
                   formatRoundTrip(orthoError) + ", det = " + formatRoundTrip(det) +
                   ", tolerance 1e-9)");
  }
}

void checkRule(const std::string& path, ParamRule rule, const Mat3& m) {
  checkFinite(path, m);
  if (rule == ParamRule::kInertia) checkInertia(path, m);
  if (rule == ParamRule::kRotation) checkRotation(path, m);
}

template <typename Type, typename Params>
void checkParams(const std::string& prefix, const Params& params) {
  Type::visitParams(params, [&](const char* name, ParamRule rule, const auto& member) {
    checkRule(prefix + name, rule, member);
  });
}

template <template <typename> class T>
void checkList(const std::vector<EffectorState<T>>& list) {
  using Type = T<double>;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = std::string(Type::kListName) + "[" + std::to_string(i) + "].";
    checkParams<Type>(prefix, list[i].params);
    for (int c = 0; c < Type::kNumCoords; ++c) {
      const std::string coord = Type::kCoordNames[static_cast<std::size_t>(c)];
      checkFinite(prefix + coord, list[i].q(c));
      checkFinite(prefix + coord + "_dot", list[i].qDot(c));
    }
  }
}

void checkSimulation(const SimulationSettings& sim) {
  const IntegratorSettings& in = sim.integrator;
  checkFinite("simulation.dt", in.dt);
  if (!(in.dt > 0)) fail("simulation.dt", "must be > 0, is " + formatRoundTrip(in.dt));
  checkFinite("simulation.duration", sim.duration);
  if (!(sim.duration >= 0)) {
    fail("simulation.duration", "must be >= 0, is " + formatRoundTrip(sim.duration));
  }
  if (sim.outputEvery < 1) {
    fail("simulation.output_every", "must be an integer >= 1, is " + std::to_string(sim.outputEvery));
  }
  checkRule("simulation.rel_tol", ParamRule::kPositive, in.relTol);
  checkRule("simulation.abs_tol", ParamRule::kPositive, in.absTol);
}

}  // namespace

void validateScenario(const Scenario& s) {
  checkParams<gen::Hub<double>>("hub.", s.hub);
  checkFinite("hub.r_BN_N", s.hubState.r_BN_N);
  checkFinite("hub.v_BN_N", s.hubState.v_BN_N);
  checkFinite("hub.sigma_BN", s.hubState.sigma_BN);
  checkFinite("hub.omega_BN_B", s.hubState.omega_BN_B);
  s.forEachList([](const auto& list) { checkList(list); });
  checkFinite("external.force_B", s.force_B);
  checkFinite("external.torque_B", s.torque_B);
  checkRule("gravity.mu", ParamRule::kNonNegative, s.mu);
  checkSimulation(s.simulation);
}

}  // namespace backsub
