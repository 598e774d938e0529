#pragma once
// Modified Rodrigues parameters (docs/conventions.md), for any scalar type.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

namespace backsub {

template <typename Derived>
using Vector3Of = Eigen::Matrix<typename Derived::Scalar, 3, 1>;
template <typename Derived>
using Matrix3Of = Eigen::Matrix<typename Derived::Scalar, 3, 3>;

// [v~] w = v x w.
template <typename Derived>
Matrix3Of<Derived> tilde(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  Matrix3Of<Derived> m;
  m << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  return m;
}

// dcm_BN = I + (8 [s~]^2 - 4 (1 - s^T s) [s~]) / (1 + s^T s)^2, with [s~]^2 = s s^T - s^T s I
// written out: a third of the matrix products' operations (it runs every derivative call).
template <typename Derived>
Matrix3Of<Derived> dcmFromMrp(const Eigen::MatrixBase<Derived>& sigma_BN) {
  using S = typename Derived::Scalar;
  const Vector3Of<Derived> s = sigma_BN;
  const S s2 = s(0) * s(0) + s(1) * s(1) + s(2) * s(2);
  const S r = S(1) / ((S(1) + s2) * (S(1) + s2));
  const S eight = S(8) * r;
  const S four = S(4) * (S(1) - s2) * r;
  const Vector3Of<Derived> a(eight * s(0), eight * s(1), eight * s(2));  // of [s~]^2's s s^T
  const Vector3Of<Derived> b(four * s(0), four * s(1), four * s(2));     // of [s~]
  const S diagonal = S(1) - eight * s2;
  Matrix3Of<Derived> m;
  m(0, 0) = diagonal + a(0) * s(0);
  m(1, 1) = diagonal + a(1) * s(1);
  m(2, 2) = diagonal + a(2) * s(2);
  m(0, 1) = a(0) * s(1) + b(2);
  m(1, 0) = a(0) * s(1) - b(2);
  m(0, 2) = a(0) * s(2) - b(1);
  m(2, 0) = a(0) * s(2) + b(1);
  m(1, 2) = a(1) * s(2) + b(0);
  m(2, 1) = a(1) * s(2) - b(0);
  return m;
}

// sigmaDot = 1/4 [(1 - s^T s) I + 2 [s~] + 2 s s^T] omega_BN_B.
template <typename DerivedS, typename DerivedW>
Vector3Of<DerivedS> mrpRate(const Eigen::MatrixBase<DerivedS>& sigma_BN,
                            const Eigen::MatrixBase<DerivedW>& omega_BN_B) {
  using S = typename DerivedS::Scalar;
  // Written out: Eigen's expressions over 3-vectors of doubles cost twice as much (packets of two).
  const Vector3Of<DerivedS> s = sigma_BN;
  const Vector3Of<DerivedS> w = omega_BN_B;
  const S k = S(1) - (s(0) * s(0) + s(1) * s(1) + s(2) * s(2));
  const S d = S(2) * (s(0) * w(0) + s(1) * w(1) + s(2) * w(2));
  Vector3Of<DerivedS> r;
  r(0) = S(0.25) * (k * w(0) + S(2) * (s(1) * w(2) - s(2) * w(1)) + d * s(0));
  r(1) = S(0.25) * (k * w(1) + S(2) * (s(2) * w(0) - s(0) * w(2)) + d * s(1));
  r(2) = S(0.25) * (k * w(2) + S(2) * (s(0) * w(1) - s(1) * w(0)) + d * s(2));
  return r;
}

// The shadow set -s / (s^T s): the same attitude, the other way round the principal axis.
template <typename Derived>
Vector3Of<Derived> mrpShadow(const Eigen::MatrixBase<Derived>& sigma_BN) {
  return -sigma_BN / sigma_BN.squaredNorm();
}

}  // namespace backsub
