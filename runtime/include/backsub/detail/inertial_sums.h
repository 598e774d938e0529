#pragma once
// The first pass of diagnostics() for any scalar type: every body's mass properties and its
// energy and momenta with inertial velocities, then the center of mass, the gravity potential, the
// total energy and H_N. One formula for diagnostics() in double and for the batch rollout's lanes
// (one instance per lane, runtime/src/simd/kernel_impl.h: its drift summaries at every output).

#include <Eigen/Core>
#include <type_traits>

#include <backsub/detail/energy_balance.h>
#include <backsub/dynamics.h>
#include <backsub/mrp.h>

namespace backsub::detail {

// Every body's mass properties, and its energy and momenta with inertial velocities, B components.
template <typename Scalar>
struct InertialSums {
  using Vec3S = Eigen::Matrix<Scalar, 3, 1>;
  Scalar mass = Scalar(0);
  Vec3S firstMoment_B = Vec3S::Constant(Scalar(0));
  Vec3S firstMomentPrime_B = Vec3S::Constant(Scalar(0));
  Scalar kinetic = Scalar(0);
  Scalar potential = Scalar(0);
  Vec3S P_B = Vec3S::Constant(Scalar(0));
  Vec3S H_B = Vec3S::Constant(Scalar(0));  // about B
};

template <typename Scalar>
[[gnu::always_inline]] inline InertialSums<Scalar> inertialSums(const ModelTpl<Scalar>& model,
                                                                const VectorX<Scalar>& x,
                                                                const Eigen::Matrix<Scalar, 3, 1>& v_BN_B,
                                                                const Eigen::Matrix<Scalar, 3, 1>& omega_BN_B) {
  InertialSums<Scalar> sums;
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::MassProperties<Scalar> props;
    Type::massProperties(s.params[i], q, qDot, &props);
    sums.mass += props.mass;
    sums.firstMoment_B += props.firstMoment_B;
    sums.firstMomentPrime_B += props.firstMomentPrime_B;
    gen::EnergyMomentum<Scalar> em;
    Type::energyMomentum(s.params[i], q, qDot, v_BN_B, omega_BN_B, &em);
    sums.kinetic += em.kineticEnergy;
    sums.potential += em.potentialEnergy;
    sums.P_B += em.linearMomentum_B;
    sums.H_B += em.angularMomentum_B;
  });
  return sums;
}

// The system's center of mass in N, the gravity potential, the total energy and H_N from the sums.
template <typename Scalar>
struct Inertial {
  Eigen::Matrix<Scalar, 3, 1> r_CN_N, linearMomentum_N, angularMomentum_N;
  Scalar gravityPotential, totalEnergy;
};
template <typename Scalar>
[[gnu::always_inline]] inline Inertial<Scalar> inertial(const ModelTpl<Scalar>& model, const InertialSums<Scalar>& sums,
                                                        const Eigen::Matrix<Scalar, 3, 1>& r_BN_N,
                                                        const Eigen::Matrix<Scalar, 3, 3>& dcm_NB) {
  Inertial<Scalar> o;
  o.r_CN_N = r_BN_N + dcm_NB * (sums.firstMoment_B / sums.mass);
  o.linearMomentum_N = dcm_NB * sums.P_B;
  o.gravityPotential = gravityPotential(model.gravityMu(), sums.mass, o.r_CN_N);
  o.totalEnergy = sums.kinetic + sums.potential + o.gravityPotential;
  // H_N = sum (r_BN + r_iB) x m v_i + I w = r_BN x P + H_B.
  o.angularMomentum_N = r_BN_N.cross(o.linearMomentum_N) + dcm_NB * sums.H_B;
  return o;
}

// diagnostics()' totalEnergy and angularMomentum_N alone. Flattened: every body's generated
// massProperties and energyMomentum inlined, so that what nothing reads of them (the inertias and
// their rates) is not computed.
template <typename Scalar>
struct Conserved {
  Scalar totalEnergy;
  Eigen::Matrix<Scalar, 3, 1> angularMomentum_N;
};
template <typename Scalar>
[[gnu::flatten]] Conserved<Scalar> conserved(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x) {
  using Vec3S = Eigen::Matrix<Scalar, 3, 1>;
  const Vec3S r_BN_N = x.template segment<3>(StateLayout::kPosition);
  const Eigen::Matrix<Scalar, 3, 3> dcm_BN = dcmFromMrp(x.template segment<3>(StateLayout::kAttitude));
  const Eigen::Matrix<Scalar, 3, 3> dcm_NB = dcm_BN.transpose();
  const Vec3S omega_BN_B = x.template segment<3>(StateLayout::kRate);
  const Vec3S v_BN_B = dcm_BN * Vec3S(x.template segment<3>(StateLayout::kVelocity));
  const Inertial<Scalar> o = inertial(model, inertialSums(model, x, v_BN_B, omega_BN_B), r_BN_N, dcm_NB);
  return {o.totalEnergy, o.angularMomentum_N};
}

}  // namespace backsub::detail
