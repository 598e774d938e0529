// Closed-form checks of hinged_rigid_body_chain_N against docs/effector-types.md: the normal modes
// of a 3-panel chain of unequal panels from its 3 x 3 linear mass and stiffness matrices at rest,
// written out here; the short-chain limits (a negligible last panel leaves the shorter chain, a
// 2-panel chain is a dual_hinged_rigid_body). Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <backsub/integrators.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <type_traits>
#include <vector>

#include "analytic_support.h"

namespace backsub {
namespace {

using namespace analytic_support;
using Chain3 = gen::HingedRigidBodyChain3<double>;
using Chain4 = gen::HingedRigidBodyChain4<double>;

// Three unequal panels (masses, inertias, lengths, springs all different), products of inertia on
// purpose (only the (1, 1) entry, about the hinge axis, enters the planar modes).
Chain3::Params unequalChain() {
  Chain3::Params p;
  p.mass1 = 24;
  p.I_S1c_S1 << 6, 0.4, -0.2, 0.4, 9, 0.3, -0.2, 0.3, 14;
  p.d1 = 0.8;
  p.l1 = 1.7;
  p.k1 = 140;
  p.c1 = 0;
  p.mass2 = 15;
  p.I_S2c_S2 << 4, -0.3, 0.1, -0.3, 5.5, 0.2, 0.1, 0.2, 8.8;
  p.d2 = 0.6;
  p.l2 = 1.3;
  p.k2 = 60;
  p.c2 = 0;
  p.mass3 = 9;
  p.I_S3c_S3 << 2, 0.1, 0.05, 0.1, 2.6, -0.1, 0.05, -0.1, 4.2;
  p.d3 = 0.7;
  p.k3 = 25;
  p.c3 = 0;
  p.r_H1B_B = Vec3(0.6, -0.2, 0.9);
  p.dcm_H1B = Eigen::AngleAxisd(-0.8, Vec3(2, 1, -1).normalized()).toRotationMatrix();
  return p;
}

// ---------------------------------------------------------------------------------------------
// The linearized chain on a fixed hub, at theta = 0.
//
// Panel i turns about the parallel hinge axes by phi_i = theta_1 + ... + theta_i. Its centre of
// mass is at H1 - l_1 s1_1 - ... - l_(i-1) s1_(i-1) - d_i s1_i and, with d s1/d phi = -s3, its
// velocity at rest is (l_1 phi1Dot + ... + l_(i-1) phi_(i-1)Dot + d_i phi_iDot) h3. With
// I_i = I_SicSi(1, 1), the kinetic energy 2T = sum_i m_i (...)^2 + I_i phi_iDot^2 gives, in phi,
//   Mphi11 = I1 + m1 d1^2 + (m2 + m3) l1^2,  Mphi12 = m2 l1 d2 + m3 l1 l2,  Mphi13 = m3 l1 d3,
//   Mphi22 = I2 + m2 d2^2 + m3 l2^2,         Mphi23 = m3 l2 d3,
//   Mphi33 = I3 + m3 d3^2,
// and with phi = T theta, T = [[1, 0, 0], [1, 1, 0], [1, 1, 1]]: M = T^T Mphi T. The springs act on
// the relative angles: K = diag(k1, k2, k3).
Eigen::Matrix3d chainMassMatrix(const Chain3::Params& p) {
  const double I1 = p.I_S1c_S1(1, 1), I2 = p.I_S2c_S2(1, 1), I3 = p.I_S3c_S3(1, 1);
  const double m1 = p.mass1, m2 = p.mass2, m3 = p.mass3;
  Eigen::Matrix3d Mphi;
  Mphi(0, 0) = I1 + m1 * p.d1 * p.d1 + (m2 + m3) * p.l1 * p.l1;
  Mphi(0, 1) = m2 * p.l1 * p.d2 + m3 * p.l1 * p.l2;
  Mphi(0, 2) = m3 * p.l1 * p.d3;
  Mphi(1, 1) = I2 + m2 * p.d2 * p.d2 + m3 * p.l2 * p.l2;
  Mphi(1, 2) = m3 * p.l2 * p.d3;
  Mphi(2, 2) = I3 + m3 * p.d3 * p.d3;
  Mphi(1, 0) = Mphi(0, 1);
  Mphi(2, 0) = Mphi(0, 2);
  Mphi(2, 1) = Mphi(1, 2);
  Eigen::Matrix3d T;
  T << 1, 0, 0, 1, 1, 0, 1, 1, 1;
  return T.transpose() * Mphi * T;
}

TEST(HingedChainHeavyHub, ThreePanelModesMatchTheLinearizedChain) {
  Model sc(veryHeavyHub());
  const Chain3::Params p = unequalChain();
  sc.add<gen::HingedRigidBodyChain3>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::HingedRigidBodyChain3>(0));
  const Eigen::Matrix3d M = chainMassMatrix(p);
  const Eigen::Matrix3d K = Eigen::Vector3d(p.k1, p.k2, p.k3).asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> modes(K, M);
  ASSERT_EQ(modes.info(), Eigen::Success);
  const double slowest = std::sqrt(modes.eigenvalues()(0));
  for (int mode = 0; mode < 3; ++mode) {
    const double expected = std::sqrt(modes.eigenvalues()(mode));
    const Eigen::Vector3d v = modes.eigenvectors().col(mode);  // M-normalized
    // Amplitude 1e-4 rad: the nonlinear frequency shift is O(1e-8).
    const Eigen::Vector3d q0 = 1e-4 * v / v.cwiseAbs().maxCoeff();
    Eigen::VectorXd x = sc.layout().pack(HubState{});
    x.segment<3>(at) = q0;
    std::vector<double> t, eta;
    double leak = 0;
    // Eight periods of this mode, and at least two of the slowest (so the other modes, if
    // excited, would have time to show).
    const double duration = std::max(8 * 2 * M_PI / expected, 2 * 2 * M_PI / slowest);
    run(sc, x, duration, [&](double time, const Eigen::VectorXd& y) {
      const Eigen::Vector3d q = y.segment<3>(at);
      t.push_back(time);
      eta.push_back(v.dot(M * q));  // this mode's modal coordinate
      for (int other = 0; other < 3; ++other) {
        if (other != mode) leak = std::max(leak, std::abs(modes.eigenvectors().col(other).dot(M * q)));
      }
    });
    const double measured = measuredFrequency(t, eta);
    leak /= std::abs(eta.front());
    std::cout << "3-panel chain mode " << mode << ": expected " << expected << " rad/s, measured "
              << measured << ", relative error " << measured / expected - 1
              << ", other modes excited to " << leak << " of the amplitude\n";
    EXPECT_NEAR(measured / expected, 1.0, 1e-4) << "mode " << mode;
    // A pure normal mode of the linearized chain stays pure: the documented mass matrix is the
    // model's, every coupling between the unequal panels included.
    EXPECT_LT(leak, 1e-5) << "mode " << mode;
  }
}

// ---------------------------------------------------------------------------------------------
// Limits: a last panel of negligible mass, inertia and spring leaves the shorter chain. Compared on
// a free, spinning, finite hub at large angles (the accelerations of the hub and of the first
// panels), to O(1e-9).

// Copies the parameters of equal names (mass1, ..., r_H1B_B, dcm_H1B) from one chain type to
// another; returns the names of `To` that `From` does not have.
template <class From, class To>
std::vector<std::string> copyParamsByName(const typename From::Params& from, typename To::Params* to) {
  std::vector<std::string> missing;
  To::visitParams(*to, [&](const char* name, gen::ParamRule, auto& target) {
    bool found = false;
    From::visitParams(from, [&](const char* other, gen::ParamRule, const auto& value) {
      if constexpr (std::is_same_v<std::decay_t<decltype(target)>, std::decay_t<decltype(value)>>) {
        if (std::string(name) == other) {
          target = value;
          found = true;
        }
      }
    });
    if (!found) missing.push_back(name);
  });
  return missing;
}

HubState tumblingHub() {
  HubState s;
  s.r_BN_N = Vec3(1, 2, -1);
  s.v_BN_N = Vec3(0.2, -0.1, 0.3);
  s.sigma_BN = Vec3(0.3, -0.2, 0.1);
  s.omega_BN_B = Vec3(0.2, -0.3, 0.4);
  return s;
}

template <template <typename> class Short, template <typename> class Long>
double shortChainDifference(const typename Long<double>::Params& longParams) {
  using S = Short<double>;
  using L = Long<double>;
  typename S::Params shortParams;
  const std::vector<std::string> missing = copyParamsByName<L, S>(longParams, &shortParams);
  EXPECT_TRUE(missing.empty()) << "the shorter chain's parameters are the longer one's";
  const HubState s = tumblingHub();
  const Eigen::Vector4d angles(0.6, -0.8, 0.5, -0.4), rates(-0.4, 0.5, 0.3, -0.6);

  Model longSc(finiteHub());
  longSc.add<Long>(longParams);
  Eigen::VectorXd x = longSc.layout().pack(s), accLong;
  const auto at = offsetOf(longSc.layout().coordinates<Long>(0));
  x.segment<L::kNumCoords>(at) = angles.head<L::kNumCoords>();
  x.segment<L::kNumCoords>(at + L::kNumCoords) = rates.head<L::kNumCoords>();
  accLong = Evaluator(longSc, Method::kBackSubstitution).accelerations(x);

  Model shortSc(finiteHub());
  shortSc.add<Short>(shortParams);
  Eigen::VectorXd y = shortSc.layout().pack(s), accShort;
  const auto ps = offsetOf(shortSc.layout().coordinates<Short>(0));
  y.segment<S::kNumCoords>(ps) = angles.head<S::kNumCoords>();
  y.segment<S::kNumCoords>(ps + S::kNumCoords) = rates.head<S::kNumCoords>();
  accShort = Evaluator(shortSc, Method::kBackSubstitution).accelerations(y);

  constexpr int n = 6 + S::kNumCoords;
  return (accLong.head<n>() - accShort.head<n>()).norm() / accShort.head<n>().norm();
}

TEST(HingedChain, NegligibleThirdPanelMatchesADualHingedRigidBody) {
  Chain3::Params p = unequalChain();
  const double tiny = 1e-9;
  p.mass3 *= tiny;
  p.I_S3c_S3 *= tiny;
  p.k3 *= tiny;
  const double difference = shortChainDifference<gen::DualHingedRigidBody, gen::HingedRigidBodyChain3>(p);
  std::cout << "3-panel chain, negligible panel 3, free hub: relative difference from a dual hinged body "
            << difference << "\n";
  EXPECT_LT(difference, 1e-7);
}

TEST(HingedChain, NegligibleFourthPanelMatchesAThreePanelChain) {
  const Chain3::Params three = unequalChain();
  Chain4::Params p;
  const std::vector<std::string> added = copyParamsByName<Chain3, Chain4>(three, &p);
  EXPECT_EQ(added, (std::vector<std::string>{"l3", "mass4", "I_S4c_S4", "d4", "k4", "c4"}));
  p.l3 = 1.1;
  const double tiny = 1e-9;
  p.mass4 = 7 * tiny;
  p.I_S4c_S4 = Vec3(1, 1.5, 2).asDiagonal();
  p.I_S4c_S4 *= tiny;
  p.d4 = 0.5;
  p.k4 = 20 * tiny;
  p.c4 = 0;
  const double difference = shortChainDifference<gen::HingedRigidBodyChain3, gen::HingedRigidBodyChain4>(p);
  std::cout << "4-panel chain, negligible panel 4, free hub: relative difference from a 3-panel chain "
            << difference << "\n";
  EXPECT_LT(difference, 1e-7);
}

}  // namespace
}  // namespace backsub
