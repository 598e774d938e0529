#include <backsub/diagnostics.h>

#include <backsub/detail/energy_balance.h>
#include <backsub/detail/inertial_sums.h>
#include <backsub/dynamics.h>
#include <backsub/mrp.h>

namespace backsub {

// Flattened: every body's generated massProperties and energyMomentum inlined here, so that what
// this function does not read of them (the inertias and their rates) is not computed.
[[gnu::flatten]] Diagnostics diagnostics(const Model& model, const Eigen::VectorXd& x) {
  checkStateSize(model, x.size());
  const Vec3 r_BN_N = x.segment<3>(StateLayout::kPosition);
  const Vec3 v_BN_N = x.segment<3>(StateLayout::kVelocity);
  const Mat3 dcm_BN = dcmFromMrp(x.segment<3>(StateLayout::kAttitude));
  const Mat3 dcm_NB = dcm_BN.transpose();
  const Vec3 omega_BN_B = x.segment<3>(StateLayout::kRate);
  const Vec3 v_BN_B = dcm_BN * v_BN_N;

  // Energy and momenta twice: with inertial velocities, and relative to C. The relative sums
  // are taken directly rather than as differences of inertial ones, which would lose every
  // digit of a 10 J spin to a 1e10 J orbit.
  const detail::InertialSums<double> sums = detail::inertialSums(model, x, v_BN_B, omega_BN_B);
  const double mass = sums.mass;
  const Vec3 c_B = sums.firstMoment_B / mass;  // r_CB
  const Vec3 cPrime_B = sums.firstMomentPrime_B / mass;
  // v_CN = v_BN + omega x c + c'; the hub translating with -(omega x c + c') makes C still.
  const Vec3 v_BC_B = -(omega_BN_B.cross(c_B) + cPrime_B);

  double kineticRelative = 0;
  Vec3 P_rel_B = Vec3::Zero();
  Vec3 H_rel_B = Vec3::Zero();  // about B, velocities relative to C
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::EnergyMomentum<double> em;
    Type::energyMomentum(s.params[i], q, qDot, v_BC_B, omega_BN_B, &em);
    kineticRelative += em.kineticEnergy;
    P_rel_B += em.linearMomentum_B;
    H_rel_B += em.angularMomentum_B;
  });

  const detail::Inertial<double> o = detail::inertial(model, sums, r_BN_N, dcm_NB);
  Diagnostics d;
  d.mass = mass;
  d.r_CN_N = o.r_CN_N;
  d.v_CN_N = v_BN_N + dcm_NB * (omega_BN_B.cross(c_B) + cPrime_B);
  d.linearMomentum_N = o.linearMomentum_N;
  d.totalEnergy = o.totalEnergy;
  d.angularMomentum_N = o.angularMomentum_N;
  d.rotationalEnergy = kineticRelative + sums.potential;
  // About C: H_C = H_B - c x P (P_rel vanishes up to rounding; kept for exactness).
  d.rotationalAngularMomentum_N = dcm_NB * (H_rel_B - c_B.cross(P_rel_B));
  d.orbitalEnergy = 0.5 * mass * d.v_CN_N.squaredNorm() + o.gravityPotential;
  d.orbitalAngularMomentum_N = d.r_CN_N.cross(mass * d.v_CN_N);
  return d;
}

double totalEnergy(const Model& model, const Eigen::VectorXd& x) {
  checkStateSize(model, x.size());
  return detail::totalEnergy(model, x);
}

const std::array<const char*, kNumDiagnosticColumns>& diagnosticColumnNames() {
  static const std::array<const char*, kNumDiagnosticColumns> names{
      "total_energy",      "H_N_0",            "H_N_1",            "H_N_2",
      "rotational_energy", "rotational_H_N_0", "rotational_H_N_1", "rotational_H_N_2",
      "orbital_energy",    "orbital_H_N_0",    "orbital_H_N_1",    "orbital_H_N_2"};
  return names;
}

std::array<double, kNumDiagnosticColumns> diagnosticColumns(const Diagnostics& d) {
  const Vec3& h = d.angularMomentum_N;
  const Vec3& hRot = d.rotationalAngularMomentum_N;
  const Vec3& hOrb = d.orbitalAngularMomentum_N;
  return {d.totalEnergy,      h(0),    h(1),    h(2),    d.rotationalEnergy, hRot(0),
          hRot(1),            hRot(2), d.orbitalEnergy, hOrb(0), hOrb(1),  hOrb(2)};
}

}  // namespace backsub
