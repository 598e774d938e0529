#pragma once
// Definitions of the templates declared in dynamics.h; include dynamics.h, not this file.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace backsub {

template <typename Scalar>
WorkspaceTpl<Scalar>::WorkspaceTpl(const ModelTpl<Scalar>& model)
    : acc(VectorX<Scalar>::Zero(model.layout().numAccelerations())), inputs(model) {
  model.forEachStore([&](const auto& s) {
    using Store = std::decay_t<decltype(s)>;
    std::get<Store::kBlock>(backSub).resize(s.params.size());
  });
  if constexpr (std::is_same_v<Scalar, double>) lanes = detail::EffectorLanesHandle(model);
}

template <typename Scalar>
void checkStateSize(const ModelTpl<Scalar>& model, Eigen::Index size) {
  if (size != model.layout().size()) {
    throw std::invalid_argument("state vector has " + std::to_string(size) +
                                " elements, expected " + std::to_string(model.layout().size()));
  }
}

namespace detail {
// -0 is the exact additive identity (-0 + x == x for every x, +0 included), so sums that start
// from it equal sums that start from their first term, bit for bit.
template <typename Matrix>
void setNegativeZero(Matrix* m) {
  m->setConstant(-typename Matrix::Scalar(0));
}

template <typename Scalar>
void checkWorkspace(const ModelTpl<Scalar>& model, const WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x) {
  checkStateSize(model, x.size());
  if (ws.acc.size() != model.layout().numAccelerations()) {
    throw std::invalid_argument("workspace was sized for another model (" +
                                std::to_string(ws.acc.size()) + " accelerations, the model has " +
                                std::to_string(model.layout().numAccelerations()) + ")");
  }
}

template <typename Scalar, typename Store>
auto& termsOf(WorkspaceTpl<Scalar>& ws, const Store&) {
  return std::get<Store::kBlock>(ws.backSub);
}
}  // namespace detail

template <typename Scalar>
void accelerations(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x,
                   const VectorX<Scalar>& u) {
  using Vec3S = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3S = Eigen::Matrix<Scalar, 3, 3>;
  detail::checkWorkspace(model, ws, x);
  detail::checkInputSize(model, u.size());
  detail::applyInputs(model, ws.inputs, u);
  const Vec3S omega_BN_B = x.template segment<3>(StateLayout::kRate);

  // The hub's blocks: every body's terms summed; the external loads act on the hub at B.
  detail::HubSums<Scalar> sum;
  for (Mat3S* m : {&sum.A, &sum.B, &sum.C, &sum.D}) detail::setNegativeZero(m);
  sum.vecTrans = u.template segment<3>(InputLayout::kForce);
  sum.vecRot = u.template segment<3>(InputLayout::kTorque);
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    auto& terms = detail::termsOf(ws, s)[i];
    Type::backSubstitution(ws.inputs.of(s, i), s.constants[i], q, qDot, omega_BN_B, &terms);
    sum.A += terms.A;
    sum.B += terms.B;
    sum.C += terms.C;
    sum.D += terms.D;
    sum.vecTrans += terms.vecTrans;
    sum.vecRot += terms.vecRot;
  });

  const Eigen::Matrix<Scalar, 6, 1> hubAcc = detail::solveHub(sum);  // BackSubTerms::ab's columns
  ws.acc.template head<6>() = hubAcc;
  model.forEachStore([&](const auto& s) {
    constexpr int N = std::decay_t<decltype(s)>::kN;
    if constexpr (N > 0) {
      const auto& terms = detail::termsOf(ws, s);
      for (std::size_t i = 0; i < s.params.size(); ++i) {
        const Eigen::Index row = model.layout().accelerationIndex(s.kBlock, i);
        ws.acc.template segment<N>(row).noalias() = terms[i].ab * hubAcc + terms[i].c;
      }
    }
  });
  detail::toInertialHubAcceleration(model, x, &ws.acc);
}

template <typename Scalar>
void derivatives(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x,
                 const VectorX<Scalar>& u, VectorX<Scalar>* xDot) {
  accelerations(model, ws, x, u);
  stateDerivative(model, x, ws.acc, xDot);
}

template <typename Scalar>
void stateDerivative(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                     const VectorX<Scalar>& acc, VectorX<Scalar>* xDot) {
  if (xDot->size() != x.size()) xDot->resize(x.size());
  const StateLayout& L = model.layout();
  xDot->template segment<3>(L.kPosition) = x.template segment<3>(L.kVelocity);
  xDot->template segment<3>(L.kVelocity) = acc.template segment<3>(L.kLinearAcceleration);
  xDot->template segment<3>(L.kAttitude) =
      mrpRate(x.template segment<3>(L.kAttitude), x.template segment<3>(L.kRate));
  xDot->template segment<3>(L.kRate) = acc.template segment<3>(L.kAngularAcceleration);
  model.forEachStore([&](const auto& s) {
    constexpr int N = std::decay_t<decltype(s)>::kN;
    if constexpr (N > 0) {
      for (std::size_t i = 0; i < s.params.size(); ++i) {
        const Eigen::Index offset = L.coordinates(s.kBlock, i);
        const Eigen::Index row = L.accelerationIndex(s.kBlock, i);
        xDot->template segment<N>(offset) = x.template segment<N>(offset + N);
        xDot->template segment<N>(offset + N) = acc.template segment<N>(row);
      }
    }
  });
}

template <typename Scalar>
gen::FirstMoment<Scalar> firstMoment(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x) {
  gen::FirstMoment<Scalar> sum;
  sum.mass = -Scalar(0);
  detail::setNegativeZero(&sum.firstMoment_B);
  forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto&) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    gen::FirstMoment<Scalar> part;
    Type::firstMoment(s.params[i], s.constants[i], q, &part);
    sum.mass += part.mass;
    sum.firstMoment_B += part.firstMoment_B;
  });
  return sum;
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> gravity_N(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                                      const Eigen::Matrix<Scalar, 3, 3>& dcm_BN) {
  const Scalar& mu = model.gravityMu();
  if (!detail::Lanes<Scalar>::any(mu != Scalar(0))) return Eigen::Matrix<Scalar, 3, 1>::Zero();
  const gen::FirstMoment<Scalar> m = firstMoment(model, x);
  const Eigen::Matrix<Scalar, 3, 1> r_CN_N = x.template segment<3>(StateLayout::kPosition) +
                                             dcm_BN.transpose() * (m.firstMoment_B / m.mass);
  const Scalar r = r_CN_N.norm();
  if (detail::Lanes<Scalar>::notPositive(r)) {
    throw std::domain_error("gravity: the system center of mass is at the central body");
  }
  return (-mu / (r * r * r)) * r_CN_N;
}

namespace detail {
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> solveHub(const HubSums<Scalar>& s) {
  using Vec3S = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3S = Eigen::Matrix<Scalar, 3, 3>;
  // Schur complement (paper eqs. 51-52). A is the system mass times identity plus the effectors'
  // couplings and the Schur complement is an inertia: both are well conditioned 3x3 matrices, for
  // which Eigen's closed-form fixed-size inverse is exact to rounding and far cheaper than a
  // pivoted factorization.
  const Mat3S Ainv = s.A.inverse();
  const Mat3S Ainv_B = Ainv * s.B;
  const Vec3S Ainv_vecTrans = Ainv * s.vecTrans;
  const Mat3S schur = s.D - s.C * Ainv_B;
  Eigen::Matrix<Scalar, 6, 1> hubAcc;
  hubAcc.template tail<3>() = schur.inverse() * (s.vecRot - s.C * Ainv_vecTrans);
  hubAcc.template head<3>() = Ainv_vecTrans - Ainv_B * hubAcc.template tail<3>();
  return hubAcc;
}

template <typename Scalar>
void toInertialHubAcceleration(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                               VectorX<Scalar>* acc) {
  const Eigen::Matrix<Scalar, 3, 3> dcm_BN = dcmFromMrp(x.template segment<3>(StateLayout::kAttitude));
  Eigen::Matrix<Scalar, 3, 1> rDDot_BN_N =
      dcm_BN.transpose() * acc->template segment<3>(StateLayout::kLinearAcceleration);
  // Every body sees the same g, so M x = f + M[:, 0:3] g_B: only rDDot shifts, and the
  // coordinates' accelerations (computed from the gravity-free rDDot) stay as they are.
  if (Lanes<Scalar>::any(model.gravityMu() != Scalar(0))) rDDot_BN_N += gravity_N(model, x, dcm_BN);
  acc->template segment<3>(StateLayout::kLinearAcceleration) = rDDot_BN_N;
}
}  // namespace detail

}  // namespace backsub
