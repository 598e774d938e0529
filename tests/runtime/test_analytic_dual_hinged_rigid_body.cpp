// Closed-form checks of dual_hinged_rigid_body against the conventions of docs/effector-types.md:
// the chain's normal modes, the single-panel limit. Shared helpers: analytic_support.h.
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
using Panel = gen::HingedRigidBody<double>;

// ---------------------------------------------------------------------------------------------
// dual_hinged_rigid_body.
//
// Linearized about theta1 = theta2 = 0 on a fixed hub: panel 1 turns by theta1 about the hinge
// axis h2 through H1, panel 2 by phi2 = theta1 + theta2 (theta2 is relative) about the parallel
// axis through H2 = H1 - l1 s1_1, centre of mass at H2 - d2 s1_2. The velocity of S2c is
// l1 theta1Dot s3_1 + d2 phi2Dot s3_2, so with I1 = I_S1c_S1(1, 1) and I2 = I_S2c_S2(1, 1)
//   2T = (I1 + m1 d1^2 + m2 l1^2) theta1Dot^2 + 2 m2 l1 d2 cos(theta2) theta1Dot phi2Dot
//        + (I2 + m2 d2^2) phi2Dot^2,
// and in (theta1, theta2), at theta2 = 0:
//   M11 = I1 + m1 d1^2 + I2 + m2 (l1 + d2)^2, M12 = I2 + m2 d2 (l1 + d2), M22 = I2 + m2 d2^2,
// K = diag(k1, k2).
Eigen::Matrix2d chainMassMatrix(const Dual::Params& p) {
  const double I1 = p.I_S1c_S1(1, 1), I2 = p.I_S2c_S2(1, 1);
  const double L = p.l1 + p.d2;
  Eigen::Matrix2d M;
  M << I1 + p.mass1 * p.d1 * p.d1 + I2 + p.mass2 * L * L, I2 + p.mass2 * p.d2 * L,
      I2 + p.mass2 * p.d2 * L, I2 + p.mass2 * p.d2 * p.d2;
  return M;
}

TEST(DualHingedHeavyHub, NormalModesMatchTheLinearizedChain) {
  Model sc(veryHeavyHub());
  const Dual::Params p = chain();
  sc.add<gen::DualHingedRigidBody>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::DualHingedRigidBody>(0));
  const Eigen::Matrix2d M = chainMassMatrix(p);
  const Eigen::Matrix2d K = Eigen::Vector2d(p.k1, p.k2).asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(K, M);
  ASSERT_EQ(modes.info(), Eigen::Success);
  for (int mode = 0; mode < 2; ++mode) {
    const double expected = std::sqrt(modes.eigenvalues()(mode));
    const Eigen::Vector2d v = modes.eigenvectors().col(mode);  // M-normalized
    // Amplitude 1e-4 rad: the nonlinear frequency shift is O(1e-8).
    const Eigen::Vector2d q0 = 1e-4 * v / v.cwiseAbs().maxCoeff();
    Eigen::VectorXd x = sc.layout().pack(HubState{});
    x.segment<2>(at) = q0;
    std::vector<double> t, eta, other;
    run(sc, x, 8 * 2 * M_PI / expected, [&](double time, const Eigen::VectorXd& y) {
      const Eigen::Vector2d q = y.segment<2>(at);
      t.push_back(time);
      eta.push_back(v.dot(M * q));  // the modal coordinate of this mode
      other.push_back(modes.eigenvectors().col(1 - mode).dot(M * q));
    });
    const double measured = measuredFrequency(t, eta);
    const double leak = *std::max_element(other.begin(), other.end(), [](double a, double b) {
      return std::abs(a) < std::abs(b);
    }) / std::abs(eta.front());
    std::cout << "dual hinged mode " << mode << ": expected " << expected << " rad/s, measured " << measured
              << ", relative error " << measured / expected - 1 << ", other mode excited to "
              << std::abs(leak) << " of the amplitude\n";
    EXPECT_NEAR(measured / expected, 1.0, 1e-4) << "mode " << mode;
    // A pure normal mode of the linearized chain stays pure (the hub's reaction and the O(1e-8)
    // nonlinearity aside), so the documented mass matrix is the model's, coupling included.
    EXPECT_LT(std::abs(leak), 1e-5) << "mode " << mode;
  }
}

// Panel 2 of negligible mass, inertia and spring: panel 1 is a hinged_rigid_body.
Dual::Params chainWithNegligibleSecondPanel() {
  Dual::Params p = chain();
  const double tiny = 1e-9;
  p.mass2 *= tiny;
  p.I_S2c_S2 *= tiny;
  p.k2 *= tiny;  // keeps panel 2's own frequency where it was (not stiff)
  return p;
}

Panel::Params firstPanelOf(const Dual::Params& d) {
  Panel::Params p;
  p.mass = d.mass1;
  p.I_Sc_S = d.I_S1c_S1;
  p.d = d.d1;
  p.k = d.k1;
  p.c = d.c1;
  p.r_HB_B = d.r_H1B_B;
  p.dcm_HB = d.dcm_H1B;
  return p;
}

TEST(DualHingedHeavyHub, NegligibleSecondPanelLeavesASingleHingedPanel) {
  Model sc(veryHeavyHub());
  const Dual::Params p = chainWithNegligibleSecondPanel();
  sc.add<gen::DualHingedRigidBody>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::DualHingedRigidBody>(0));
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  x(at) = 0.05;
  std::vector<double> t, theta1;
  run(sc, x, 30.0, [&](double time, const Eigen::VectorXd& y) {
    t.push_back(time);
    theta1.push_back(y(at));
  });
  const double expected = std::sqrt(p.k1 / (p.I_S1c_S1(1, 1) + p.mass1 * p.d1 * p.d1));
  const double measured = measuredFrequency(t, theta1);
  std::cout << "dual hinged, negligible panel 2: theta1 at " << measured << " rad/s, relative error "
            << measured / expected - 1 << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
}

// The same on a free, spinning, finite hub at large angles: the accelerations of the hub and of
// theta1 are those of a hub with one hinged_rigid_body of panel 1's parameters, to O(1e-9).
TEST(DualHinged, NegligibleSecondPanelMatchesAHingedRigidBodyOnAFreeHub) {
  const Dual::Params p = chainWithNegligibleSecondPanel();
  HubState s;
  s.r_BN_N = Vec3(1, 2, -1);
  s.v_BN_N = Vec3(0.2, -0.1, 0.3);
  s.sigma_BN = Vec3(0.3, -0.2, 0.1);
  s.omega_BN_B = Vec3(0.2, -0.3, 0.4);
  const double theta1 = 0.6, theta1Dot = -0.4;
  Model dual(finiteHub());
  dual.add<gen::DualHingedRigidBody>(p);
  Eigen::VectorXd x = dual.layout().pack(s), accDual;
  const auto at = offsetOf(dual.layout().coordinates<gen::DualHingedRigidBody>(0));
  x(at) = theta1;
  x(at + 1) = -0.8;  // theta2
  x(at + 2) = theta1Dot;
  x(at + 3) = 0.5;   // theta2Dot
  accDual = Evaluator(dual, Method::kBackSubstitution).accelerations(x);

  Model single(finiteHub());
  single.add<gen::HingedRigidBody>(firstPanelOf(p));
  Eigen::VectorXd y = single.layout().pack(s), accSingle;
  const auto ps = offsetOf(single.layout().coordinates<gen::HingedRigidBody>(0));
  y(ps) = theta1;
  y(ps + 1) = theta1Dot;
  accSingle = Evaluator(single, Method::kBackSubstitution).accelerations(y);

  const double difference = (accDual.head<7>() - accSingle.head<7>()).norm() / accSingle.head<7>().norm();
  std::cout << "dual hinged, negligible panel 2, free hub: relative difference from a hinged panel "
            << difference << "\n";
  // Panel 2's loads on the rest scale with its 1e-9 mass, inertia and spring.
  EXPECT_LT(difference, 1e-7);
}

}  // namespace
}  // namespace backsub
