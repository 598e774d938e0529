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

// dcm_BN = I + (8 [s~]^2 - 4 (1 - s^T s) [s~]) / (1 + s^T s)^2.
template <typename Derived>
Matrix3Of<Derived> dcmFromMrp(const Eigen::MatrixBase<Derived>& sigma_BN) {
  using S = typename Derived::Scalar;
  const S s2 = sigma_BN.squaredNorm();
  const Matrix3Of<Derived> s = tilde(sigma_BN);
  const S den = (S(1) + s2) * (S(1) + s2);
  return Matrix3Of<Derived>::Identity() + (S(8) * s * s - S(4) * (S(1) - s2) * s) / den;
}

// sigmaDot = 1/4 [(1 - s^T s) I + 2 [s~] + 2 s s^T] omega_BN_B.
template <typename DerivedS, typename DerivedW>
Vector3Of<DerivedS> mrpRate(const Eigen::MatrixBase<DerivedS>& sigma_BN,
                            const Eigen::MatrixBase<DerivedW>& omega_BN_B) {
  using S = typename DerivedS::Scalar;
  const S s2 = sigma_BN.squaredNorm();
  return S(0.25) * ((S(1) - s2) * omega_BN_B + S(2) * sigma_BN.cross(omega_BN_B) +
                    S(2) * sigma_BN.dot(omega_BN_B) * sigma_BN);
}

// The shadow set -s / (s^T s): the same attitude, the other way round the principal axis.
template <typename Derived>
Vector3Of<Derived> mrpShadow(const Eigen::MatrixBase<Derived>& sigma_BN) {
  return -sigma_BN / sigma_BN.squaredNorm();
}

}  // namespace backsub
