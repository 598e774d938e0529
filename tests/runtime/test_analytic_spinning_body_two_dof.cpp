// Closed-form checks of spinning_body_two_dof against docs/effector-types.md: the normal modes of
// the two sprung axes from the 2 x 2 linear mass matrix at rest (axis 2 riding on body 1, general
// inertias and centres of mass), the one-axis limit (a negligible body 2 leaves a spinning_body),
// and the motors' and dampers' power. Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <backsub/integrators.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"

namespace backsub {
namespace {

using namespace analytic_support;
using TwoAxis = gen::SpinningBodyTwoDof<double>;

// A dual-axis gimbal: body 1 (the yoke) about a tilted hub axis, body 2 (the payload) about an axis
// fixed in the yoke at an angle to the first, both with centres of mass off their axes and
// products of inertia.
TwoAxis::Params gimbal() {
  TwoAxis::Params p;
  p.mass1 = 9;
  p.I_S1c_S1 << 0.5, 0.03, -0.02, 0.03, 0.6, 0.04, -0.02, 0.04, 0.4;
  p.r_S1cM1_S1 = Vec3(0.05, -0.03, 0.12);
  p.mass2 = 14;
  p.I_S2c_S2 << 0.9, -0.05, 0.02, -0.05, 0.7, 0.03, 0.02, 0.03, 1.1;
  p.r_S2cM2_S2 = Vec3(0.1, 0.04, -0.06);
  p.r_M1B_B = Vec3(0.6, -0.3, 0.8);
  p.dcm_M1B = Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  p.r_M2M1_S1 = Vec3(0.02, 0.01, 0.25);
  p.dcm_M2S1 = Eigen::AngleAxisd(1.2, Vec3(0.2, -1, 0.3).normalized()).toRotationMatrix();
  p.k1 = 30;
  p.c1 = 0;
  p.motor_torque1 = 0;
  p.k2 = 12;
  p.c2 = 0;
  p.motor_torque2 = 0;
  return p;
}

// ---------------------------------------------------------------------------------------------
// At theta1 = theta2 = 0 on a fixed hub: axis 1 is a1 = m1_3 through M1, axis 2 is a2 = m2_3
// through M2 = M1 + r_M2M1 (at rest S1 = M1). Body i's centre of mass r_i and inertia J_i (B
// components) are fixed there; body 1 turns by theta1 about a1, body 2 by theta1 about a1 and
// theta2 about a2, so omega_2 = theta1Dot a1 + theta2Dot a2 and
// v_2 = theta1Dot a1 x (r_2 - M1) + theta2Dot a2 x (r_2 - M2). The kinetic energy gives
//   M11 = m1 |a1 x (r_1 - M1)|^2 + a1.J_1 a1 + m2 |a1 x (r_2 - M1)|^2 + a1.J_2 a1,
//   M12 = m2 (a1 x (r_2 - M1)).(a2 x (r_2 - M2)) + a1.J_2 a2,
//   M22 = m2 |a2 x (r_2 - M2)|^2 + a2.J_2 a2,
// and K = diag(k1, k2).
Eigen::Matrix2d axesMassMatrix(const TwoAxis::Params& p) {
  const Mat3 dcm_S1B = p.dcm_M1B;  // theta1 = 0
  const Mat3 dcm_S2B = p.dcm_M2S1 * dcm_S1B;
  const Vec3 a1 = p.dcm_M1B.row(2).transpose();
  const Vec3 a2 = dcm_S2B.row(2).transpose();
  const Vec3 M1 = p.r_M1B_B;
  const Vec3 M2 = M1 + dcm_S1B.transpose() * p.r_M2M1_S1;
  const Vec3 r1 = M1 + dcm_S1B.transpose() * p.r_S1cM1_S1;
  const Vec3 r2 = M2 + dcm_S2B.transpose() * p.r_S2cM2_S2;
  const Mat3 J1 = dcm_S1B.transpose() * p.I_S1c_S1 * dcm_S1B;
  const Mat3 J2 = dcm_S2B.transpose() * p.I_S2c_S2 * dcm_S2B;
  Eigen::Matrix2d M;
  M(0, 0) = p.mass1 * a1.cross(r1 - M1).squaredNorm() + a1.dot(J1 * a1) +
            p.mass2 * a1.cross(r2 - M1).squaredNorm() + a1.dot(J2 * a1);
  M(0, 1) = p.mass2 * a1.cross(r2 - M1).dot(a2.cross(r2 - M2)) + a1.dot(J2 * a2);
  M(1, 1) = p.mass2 * a2.cross(r2 - M2).squaredNorm() + a2.dot(J2 * a2);
  M(1, 0) = M(0, 1);
  return M;
}

TEST(SpinningBodyTwoDofHeavyHub, NormalModesMatchTheLinearizedAxes) {
  Model sc(veryHeavyHub());
  const TwoAxis::Params p = gimbal();
  sc.add<gen::SpinningBodyTwoDof>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBodyTwoDof>(0));
  const Eigen::Matrix2d M = axesMassMatrix(p);
  const Eigen::Matrix2d K = Eigen::Vector2d(p.k1, p.k2).asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(K, M);
  ASSERT_EQ(modes.info(), Eigen::Success);
  for (int mode = 0; mode < 2; ++mode) {
    const double expected = std::sqrt(modes.eigenvalues()(mode));
    const Eigen::Vector2d v = modes.eigenvectors().col(mode);
    // Amplitude 1e-5 rad. Unlike a planar chain's, this mass matrix changes to first order in the
    // angles (axis 2 turns with theta1), so the modes couple in proportion to the amplitude.
    const Eigen::Vector2d q0 = 1e-5 * v / v.cwiseAbs().maxCoeff();
    Eigen::VectorXd x = sc.layout().pack(HubState{});
    x.segment<2>(at) = q0;
    std::vector<double> t, eta;
    double leak = 0;
    run(sc, x, 8 * 2 * M_PI / std::sqrt(modes.eigenvalues()(0)), [&](double time, const Eigen::VectorXd& y) {
      const Eigen::Vector2d q = y.segment<2>(at);
      t.push_back(time);
      eta.push_back(v.dot(M * q));
      leak = std::max(leak, std::abs(modes.eigenvectors().col(1 - mode).dot(M * q)));
    });
    const double measured = measuredFrequency(t, eta);
    leak /= std::abs(eta.front());
    std::cout << "two-axis spinning body mode " << mode << ": expected " << expected << " rad/s, measured "
              << measured << ", relative error " << measured / expected - 1 << ", other mode excited to "
              << leak << " of the amplitude\n";
    EXPECT_NEAR(measured / expected, 1.0, 1e-4) << "mode " << mode;
    EXPECT_LT(leak, 1e-5) << "mode " << mode;
  }
}

// Body 2 of negligible mass, inertia and spring: body 1 is a spinning_body about axis 1, on a free,
// tumbling, finite hub at large angles and rates.
TEST(SpinningBodyTwoDof, NegligibleSecondBodyMatchesASpinningBodyOnAFreeHub) {
  TwoAxis::Params p = gimbal();
  p.motor_torque1 = 0.3;
  p.c1 = 0.2;
  const double tiny = 1e-9;
  p.mass2 *= tiny;
  p.I_S2c_S2 *= tiny;
  p.k2 *= tiny;
  Spinner::Params s;
  s.mass = p.mass1;
  s.I_Sc_S = p.I_S1c_S1;
  s.r_ScM_S = p.r_S1cM1_S1;
  s.r_MB_B = p.r_M1B_B;
  s.dcm_MB = p.dcm_M1B;
  s.k = p.k1;
  s.c = p.c1;
  s.motor_torque = p.motor_torque1;

  HubState h;
  h.r_BN_N = Vec3(1, 2, -1);
  h.v_BN_N = Vec3(0.2, -0.1, 0.3);
  h.sigma_BN = Vec3(0.3, -0.2, 0.1);
  h.omega_BN_B = Vec3(0.2, -0.3, 0.4);
  Model two(finiteHub());
  two.add<gen::SpinningBodyTwoDof>(p);
  Eigen::VectorXd x = two.layout().pack(h), accTwo;
  const auto at = offsetOf(two.layout().coordinates<gen::SpinningBodyTwoDof>(0));
  x(at) = 0.9;
  x(at + 1) = -1.3;
  x(at + 2) = -0.7;
  x(at + 3) = 0.6;
  accTwo = Evaluator(two, Method::kBackSubstitution).accelerations(x);

  Model one(finiteHub());
  one.add<gen::SpinningBody>(s);
  Eigen::VectorXd y = one.layout().pack(h), accOne;
  const auto ps = offsetOf(one.layout().coordinates<gen::SpinningBody>(0));
  y(ps) = 0.9;
  y(ps + 1) = -0.7;
  accOne = Evaluator(one, Method::kBackSubstitution).accelerations(y);
  const double difference = (accTwo.head<7>() - accOne.head<7>()).norm() / accOne.head<7>().norm();
  std::cout << "two-axis spinning body, negligible body 2: relative difference from a spinning body "
            << difference << "\n";
  EXPECT_LT(difference, 1e-7);
}

// Motor 1 acts between the hub and body 1, motor 2 between body 1 and body 2: both internal, their
// power is tau_i theta_iDot with the rate relative to the neighbour; the dampers take c_i theta_iDot^2.
TEST(MotorPower, SpinningBodyTwoDofEnergyRateIsTheMotorsMinusTheDampers) {
  TwoAxis::Params p = gimbal();
  p.motor_torque1 = 0.5;
  p.motor_torque2 = -0.35;
  for (const bool damped : {false, true}) {
    p.c1 = damped ? 0.4 : 0;
    p.c2 = damped ? 0.25 : 0;
    Model sc(finiteHub());
    sc.add<gen::SpinningBodyTwoDof>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBodyTwoDof>(0));
    x(at) = 0.6;
    x(at + 1) = -0.9;
    x(at + 2) = 1.1;
    x(at + 3) = -0.8;
    const double r1 = x(at + 2), r2 = x(at + 3);
    const double expected = p.motor_torque1 * r1 + p.motor_torque2 * r2 - p.c1 * r1 * r1 - p.c2 * r2 * r2;
    const PowerCheck c = powerAlongFlow(sc, x, expected);
    expectPower(c, damped ? "two-axis spinning body, motors and dampers" : "two-axis spinning body, motors");
    EXPECT_GT(std::abs(c.expected), 1e5 * 1e-8 * (std::abs(c.expected) + std::abs(c.energy)));
  }
}

}  // namespace
}  // namespace backsub
