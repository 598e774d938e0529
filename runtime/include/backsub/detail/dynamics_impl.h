#pragma once
// Definitions of the templates declared in dynamics.h; include dynamics.h, not this file.

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace backsub {

template <typename Scalar>
WorkspaceTpl<Scalar>::WorkspaceTpl(const ModelTpl<Scalar>& model)
    : acc(VectorX<Scalar>::Zero(model.layout().numAccelerations())), inputs(model) {
  model.forEachStore([&](const auto& s) {
    using Store = std::decay_t<decltype(s)>;
    if constexpr (Store::kBlock > 0) std::get<Store::kBlock>(backSub).resize(s.params.size());
  });
  if constexpr (std::is_same_v<Scalar, double>) lanes = detail::EffectorLanesHandle(model);
}

template <typename Scalar>
void checkStateSize(const ModelTpl<Scalar>& model, Eigen::Index size) {
  if (size != model.layout().size()) detail::throwSizeError("state vector", size, model.layout().size());
}

namespace detail {
// -0 is the exact additive identity (-0 + x == x for every x, +0 included), so sums that start
// from it equal sums that start from their first term, bit for bit.
template <typename Matrix>
void setNegativeZero(Matrix* m) {
  m->setConstant(-typename Matrix::Scalar(0));
}

[[noreturn, gnu::cold, gnu::noinline]] inline void throwWorkspaceError(Eigen::Index size, Eigen::Index expected) {
  throw std::invalid_argument("workspace was sized for another model (" + std::to_string(size) +
                              " accelerations, the model has " + std::to_string(expected) + ")");
}

template <typename Scalar>
void checkWorkspace(const ModelTpl<Scalar>& model, const WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x) {
  checkStateSize(model, x.size());
  const Eigen::Index n = model.layout().numAccelerations();
  if (ws.acc.size() != n) throwWorkspaceError(ws.acc.size(), n);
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
  detail::checkWorkspace(model, ws, x);
  detail::checkInputSize(model, u.size());
  detail::applyInputs(model, ws.inputs, u);
  const Vec3S omega_BN_B = x.template segment<3>(StateLayout::kRate);

  // The hub's blocks: every body's terms summed; the external loads act on the hub at B.
  const auto& hub = model.template store<gen::Hub>();
  detail::HubSums<Scalar> sum;
  gen::Hub<Scalar>::backSubstitution(hub.params[0], hub.constants[0], typename gen::Hub<Scalar>::Coords(),
                                     typename gen::Hub<Scalar>::Coords(), omega_BN_B, &sum);
  sum.vecTrans += u.template segment<3>(InputLayout::kForce);
  sum.vecRot += u.template segment<3>(InputLayout::kTorque);
  // The hub alone has no effectors' terms to sum or to back-substitute: no type's list to visit.
  const bool effectors = model.layout().numCoordinates() > 0;
  if (effectors) {
    forEachBodyState(model, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
      using Store = std::decay_t<decltype(s)>;
      if constexpr (Store::kBlock > 0) {
        Store::Type::backSubstitution(ws.inputs.of(s, i), s.constants[i], q, qDot, omega_BN_B,
                                      &detail::termsOf(ws, s)[i]);
      }
    });
    // Summed after every term is out, type by type in the order above: the same sums, bit for bit.
    model.forEachStore([&](const auto& s) {
      if constexpr (std::decay_t<decltype(s)>::kBlock > 0) detail::addToHubSums(detail::termsOf(ws, s), &sum);
    });
  }

  const Eigen::Matrix<Scalar, 6, 1> hubAcc = detail::solveHub(sum);  // BackSubTerms::ab's columns
  ws.acc.template head<6>() = hubAcc;
  if (effectors) model.forEachStore([&](const auto& s) {
    constexpr int N = std::decay_t<decltype(s)>::kN;
    if constexpr (N > 0) {
      const auto& terms = detail::termsOf(ws, s);
      if (terms.empty()) return;
      // A type's effectors' accelerations are consecutive (state_layout.h).
      Eigen::Index row = model.layout().accelerationIndex(s.kBlock, 0);
      for (const auto& t : terms) {
        ws.acc.template segment<N>(row).noalias() = t.ab * hubAcc + t.c;
        row += N;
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
  if (L.numCoordinates() == 0) return;
  // A type's block is one matrix of its effectors' [q; qDot] columns (state_layout.h), and its
  // accelerations one of their qDDot columns: per effector, qDot then qDDot into its column.
  model.forEachStore([&](const auto& s) {
    constexpr int N = std::decay_t<decltype(s)>::kN;
    constexpr std::size_t S = static_cast<std::size_t>(StateLayout::effectorStride(N));
    if constexpr (N > 0) {
      const std::size_t count = s.params.size();
      if (count == 0) return;
      const Eigen::Index first = L.coordinates(s.kBlock, 0);
      Scalar* out = xDot->data() + first;
      const Scalar* rate = x.data() + first + N;
      const Scalar* qDDot = acc.data() + L.accelerationIndex(s.kBlock, 0);
#pragma GCC unroll 2
      for (std::size_t j = 0; j < count; ++j) {
        // Both read before either is written (x and acc must not alias xDot), so that the pair of
        // a one-coordinate effector's entries is one store.
        std::array<Scalar, S> column;
#pragma GCC unroll 8
        for (int k = 0; k < N; ++k) {
          column[static_cast<std::size_t>(k)] = rate[S * j + static_cast<std::size_t>(k)];
          column[static_cast<std::size_t>(N + k)] = qDDot[N * j + static_cast<std::size_t>(k)];
        }
#pragma GCC unroll 16
        for (std::size_t k = 0; k < S; ++k) out[S * j + k] = column[k];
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
// Entry k (0..26) of the sums that are read: A's upper triangle and vecTrans (0..8), D's and
// vecRot (9..17), B (18..26); T is BackSubTerms of any N.
template <int K, class T>
[[gnu::always_inline]] inline auto& hubSumEntry(T& t) {
  constexpr int kRow[6] = {0, 0, 1, 0, 1, 2}, kCol[6] = {0, 1, 1, 2, 2, 2};
  if constexpr (K < 6) return t.A(kRow[K], kCol[K]);
  else if constexpr (K < 9) return t.vecTrans(K - 6);
  else if constexpr (K < 15) return t.D(kRow[K - 9], kCol[K - 9]);
  else if constexpr (K < 18) return t.vecRot(K - 15);
  else return t.B((K - 18) % 3, (K - 18) / 3);
}

// Nine of the sums at a time, kept in registers over the type's bodies: a load and an add per
// body and entry, each sum's additions in the bodies' order.
template <int First, typename Scalar, int N, int... K>
[[gnu::always_inline]] inline void addNineToHubSums(const std::vector<gen::BackSubTerms<Scalar, N>>& terms,
                                                   HubSums<Scalar>* s, std::integer_sequence<int, K...>) {
  Scalar acc[] = {hubSumEntry<First + K>(*s)...};
  for (const auto& t : terms) ((acc[K] += hubSumEntry<First + K>(t)), ...);
  ((hubSumEntry<First + K>(*s) = acc[K]), ...);
}

template <typename Scalar, int N>
void addToHubSums(const std::vector<gen::BackSubTerms<Scalar, N>>& terms, HubSums<Scalar>* s) {
  if (terms.empty()) return;
  const auto nine = std::make_integer_sequence<int, 9>();
  addNineToHubSums<0>(terms, s, nine);
  addNineToHubSums<9>(terms, s, nine);
  addNineToHubSums<18>(terms, s, nine);
}

// The cofactors of a symmetric 3x3 matrix from its upper triangle, upper triangle only: its
// inverse times its determinant, m.row(0).dot(cofactors.col(0)).
template <typename Scalar>
[[gnu::always_inline]] inline Eigen::Matrix<Scalar, 3, 3> symmetricCofactors(const Eigen::Matrix<Scalar, 3, 3>& m) {
  Eigen::Matrix<Scalar, 3, 3> c;
  c(0, 0) = m(1, 1) * m(2, 2) - m(1, 2) * m(1, 2);
  c(0, 1) = m(0, 2) * m(1, 2) - m(0, 1) * m(2, 2);
  c(0, 2) = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  c(1, 1) = m(0, 0) * m(2, 2) - m(0, 2) * m(0, 2);
  c(1, 2) = m(0, 1) * m(0, 2) - m(0, 0) * m(1, 2);
  c(2, 2) = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1);
  return c;
}

// Schur complement (paper eqs. 51-52). A is the system mass times identity plus the effectors'
// couplings and the Schur complement D - B^T A^-1 B is an inertia: both symmetric positive
// definite and well conditioned, for which the closed-form inverse is exact to rounding and far
// cheaper than a factorization. Scalar loops over the symmetric entries, not Eigen products: the
// 3x3 products of doubles are neither inlined nor well vectorized (odd sizes, packets of two).
// Inlined into its callers, so that the entries of the sums it does not read (C, the lower
// triangles, which the generated hub writes) are not stored.
template <typename Scalar>
[[gnu::always_inline]] inline Eigen::Matrix<Scalar, 6, 1> solveHub(const HubSums<Scalar>& s) {
  using Mat3S = Eigen::Matrix<Scalar, 3, 3>;
  const auto sym = [](const Mat3S& m, int i, int j) -> const Scalar& { return i <= j ? m(i, j) : m(j, i); };
  const Mat3S cofA = symmetricCofactors(s.A);
  const Scalar detAInv = Scalar(1) / (s.A(0, 0) * cofA(0, 0) + s.A(0, 1) * cofA(0, 1) + s.A(0, 2) * cofA(0, 2));
  // A^-1 [B vecTrans] by rows of four (its columns 0-2 A^-1 B, 3 A^-1 vecTrans): in double,
  // two packets a row. Each entry's operations are the scalar loop's, in its order:
  // (c_i0 b_0j + c_i1 b_1j + c_i2 b_2j) / det A.
  using Row4 = Eigen::Matrix<Scalar, 1, 4>;
  std::array<Row4, 3> Bv;
#pragma GCC unroll 3
  for (int k = 0; k < 3; ++k) {
    Bv[static_cast<std::size_t>(k)] = Row4(s.B(k, 0), s.B(k, 1), s.B(k, 2), s.vecTrans(k));
  }
  std::array<Row4, 3> AinvBv;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    AinvBv[static_cast<std::size_t>(i)] =
        (sym(cofA, i, 0) * Bv[0] + sym(cofA, i, 1) * Bv[1] + sym(cofA, i, 2) * Bv[2]) * detAInv;
  }
  // B^T A^-1 [B vecTrans] by rows, of which the Schur complement's upper triangle and the
  // right-hand side are read.
  Mat3S schur;
  Eigen::Matrix<Scalar, 3, 1> rhs;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    const Row4 BtAinv = s.B(0, i) * AinvBv[0] + s.B(1, i) * AinvBv[1] + s.B(2, i) * AinvBv[2];
#pragma GCC unroll 3
    for (int j = i; j < 3; ++j) schur(i, j) = s.D(i, j) - BtAinv(j);
    rhs(i) = s.vecRot(i) - BtAinv(3);
  }
  const Mat3S cofS = symmetricCofactors(schur);
  const Scalar detSInv = Scalar(1) / (schur(0, 0) * cofS(0, 0) + schur(0, 1) * cofS(0, 1) + schur(0, 2) * cofS(0, 2));
  Eigen::Matrix<Scalar, 6, 1> hubAcc;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    hubAcc(3 + i) = (sym(cofS, i, 0) * rhs(0) + sym(cofS, i, 1) * rhs(1) + sym(cofS, i, 2) * rhs(2)) * detSInv;
  }
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    const Row4& a = AinvBv[static_cast<std::size_t>(i)];
    hubAcc(i) = a(3) - (a(0) * hubAcc(3) + a(1) * hubAcc(4) + a(2) * hubAcc(5));
  }
  return hubAcc;
}

template <typename Scalar>
void toInertialHubAcceleration(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                               VectorX<Scalar>* acc) {
  const Eigen::Matrix<Scalar, 3, 3> dcm_BN = dcmFromMrp(x.template segment<3>(StateLayout::kAttitude));
  const Eigen::Matrix<Scalar, 3, 1> rDDot_BN_B = acc->template segment<3>(StateLayout::kLinearAcceleration);
  Eigen::Matrix<Scalar, 3, 1> rDDot_BN_N;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {  // dcm_BN^T rDDot_BN_B, written out (solveHub says why)
    rDDot_BN_N(i) = dcm_BN(0, i) * rDDot_BN_B(0) + dcm_BN(1, i) * rDDot_BN_B(1) + dcm_BN(2, i) * rDDot_BN_B(2);
  }
  // Every body sees the same g, so M x = f + M[:, 0:3] g_B: only rDDot shifts, and the
  // coordinates' accelerations (computed from the gravity-free rDDot) stay as they are.
  if (Lanes<Scalar>::any(model.gravityMu() != Scalar(0))) rDDot_BN_N += gravity_N(model, x, dcm_BN);
  acc->template segment<3>(StateLayout::kLinearAcceleration) = rDDot_BN_N;
}
}  // namespace detail

}  // namespace backsub
