#pragma once
// Modified Rodrigues parameters, SPEC section 1 conventions.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace backsub {

// [v~] w = v x w.
inline Eigen::Matrix3d tilde(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return m;
}

// dcm_BN = I + (8 [s~]^2 - 4 (1 - s^T s) [s~]) / (1 + s^T s)^2.
inline Eigen::Matrix3d dcmFromMrp(const Eigen::Vector3d& sigma_BN) {
  const double s2 = sigma_BN.squaredNorm();
  const Eigen::Matrix3d s = tilde(sigma_BN);
  const double den = (1.0 + s2) * (1.0 + s2);
  return Eigen::Matrix3d::Identity() + (8.0 * s * s - 4.0 * (1.0 - s2) * s) / den;
}

// sigmaDot = 1/4 [(1 - s^T s) I + 2 [s~] + 2 s s^T] omega_BN_B.
inline Eigen::Vector3d mrpRate(const Eigen::Vector3d& sigma_BN, const Eigen::Vector3d& omega_BN_B) {
  const double s2 = sigma_BN.squaredNorm();
  return 0.25 * ((1.0 - s2) * omega_BN_B + 2.0 * sigma_BN.cross(omega_BN_B) +
                 2.0 * sigma_BN.dot(omega_BN_B) * sigma_BN);
}

// The shadow set -s / (s^T s): the same attitude, the other way round the principal axis.
inline Eigen::Vector3d mrpShadow(const Eigen::Vector3d& sigma_BN) {
  return -sigma_BN / sigma_BN.squaredNorm();
}

}  // namespace backsub
