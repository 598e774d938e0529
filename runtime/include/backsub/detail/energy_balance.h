#pragma once
// The energy balance's terms for any scalar type: a single run's and the metrics' in double, the
// batch rollout's over its lanes (one instance per lane, runtime/src/simd/kernel_impl.h), so that
// the metric costs a lane evaluation instead of one scalar evaluation per instance. Every term
// comes from the generated energyMomentum, firstMoment and loadPowers.

#include <Eigen/Core>

#include <backsub/dynamics.h>
#include <backsub/mrp.h>

namespace backsub::detail {

// The gravity potential -mu m / |r_CN_N| of the system's mass m at r_CN_N, 0 when gravity is off
// (mu = 0): diagnostics()'s and the energy balance's.
template <typename Scalar>
Scalar gravityPotential(const Scalar& mu, const Scalar& mass, const Eigen::Matrix<Scalar, 3, 1>& r_CN_N) {
  return Lanes<Scalar>::select(mu != Scalar(0), -mu * mass / r_CN_N.norm(), Scalar(0));
}

// Kinetic + spring potential (+ gravity potential when on), as diagnostics() sums them.
// Flattened (every generated call inlined), so that the momenta energyMomentum also computes,
// which nothing here reads, are dropped by the compiler: the balance asks for it every step.
template <typename Scalar>
[[gnu::flatten]] Scalar totalEnergy(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x) {
  using Vec3S = Eigen::Matrix<Scalar, 3, 1>;
  const Eigen::Matrix<Scalar, 3, 3> dcm_BN = dcmFromMrp(x.template segment<3>(StateLayout::kAttitude));
  const Vec3S omega_BN_B = x.template segment<3>(StateLayout::kRate);
  const Vec3S v_BN_B = dcm_BN * x.template segment<3>(StateLayout::kVelocity);
  Scalar kinetic(0), potential(0);
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::EnergyMomentum<Scalar> em;
    Type::energyMomentum(s.params[i], q, qDot, v_BN_B, omega_BN_B, &em);
    kinetic += em.kineticEnergy;
    potential += em.potentialEnergy;
  });
  const Scalar& mu = model.gravityMu();
  if (!Lanes<Scalar>::any(mu != Scalar(0))) return kinetic + potential;
  const gen::FirstMoment<Scalar> m = firstMoment(model, x);
  const Vec3S r_CN_N = x.template segment<3>(StateLayout::kPosition) +
                       dcm_BN.transpose() * (m.firstMoment_B / m.mass);
  return kinetic + potential + gravityPotential(mu, m.mass, r_CN_N);
}

// The inputs' and the dampers' power at state x: the external force and torque of u on the hub's
// speeds v_BN_B and omega_BN_B, plus every effector's actuators' (into *input) and dampers' (into
// *damper). `params` holds u's actuator entries (applyInputs; a workspace's after a derivative
// call at u).
template <typename Scalar>
[[gnu::flatten]] void loadPowers(const ModelTpl<Scalar>& model, const InputParams<Scalar>& params, const VectorX<Scalar>& x,
                const VectorX<Scalar>& u, Scalar* input, Scalar* damper) {
  const Eigen::Matrix<Scalar, 3, 1> v_BN_B =
      dcmFromMrp(x.template segment<3>(StateLayout::kAttitude)) * x.template segment<3>(StateLayout::kVelocity);
  Scalar in = v_BN_B.dot(u.template segment<3>(InputLayout::kForce)) +
              x.template segment<3>(StateLayout::kRate).dot(u.template segment<3>(InputLayout::kTorque));
  Scalar d(0);
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::LoadPowers<Scalar> p;
    Type::loadPowers(params.of(s, i), q, qDot, &p);
    in += p.actuatorPower;
    d += p.damperPower;
  });
  *input = in;
  *damper = d;
}

}  // namespace backsub::detail
