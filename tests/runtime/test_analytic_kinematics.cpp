// Kinematics of spinning_body, translating_body and dual_hinged_rigid_body (centre of mass, momenta
// and energy at large angles), computed here by hand from the documented geometry of
// docs/effector-types.md. Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <backsub/integrators.h>
#include <backsub/mrp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"

namespace backsub {
namespace {

using namespace analytic_support;

// ---------------------------------------------------------------------------------------------
// The documented geometry, written out independently of the generator.

// hinged panels (docs/effector-types.md): dcm_SH, rotation by t about h2.
Mat3 rotationAbout2(double t) {
  Mat3 m;
  m << std::cos(t), 0, -std::sin(t), 0, 1, 0, std::sin(t), 0, std::cos(t);
  return m;
}
Mat3 rotationAbout2Derivative(double t) {
  Mat3 m;
  m << -std::sin(t), 0, -std::cos(t), 0, 0, 0, std::cos(t), 0, -std::sin(t);
  return m;
}
// spinning_body: dcm_SM, rotation by t about m3.
Mat3 rotationAbout3(double t) {
  Mat3 m;
  m << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1;
  return m;
}
Mat3 rotationAbout3Derivative(double t) {
  Mat3 m;
  m << -std::sin(t), std::cos(t), 0, -std::cos(t), -std::sin(t), 0, 0, 0, 0;
  return m;
}

// ---------------------------------------------------------------------------------------------
// Kinematics: mass, centre of mass, momenta and energy of each type, at large angles and rates,
// computed here from docs/effector-types.md and compared with Model::diagnostics (which the
// generator builds from the model's bodies). Catches a wrong rotation sign, axis, or chain point.

// One rigid body: centre of mass r (relative to B) and its B-frame derivative, inertia about the
// centre of mass in B components, angular velocity relative to B.
struct HandBody {
  double m;
  Vec3 r_B, rPrime_B;
  Mat3 I_B;
  Vec3 omegaRel_B;
};

struct HandSums {
  double mass = 0, energy = 0;
  Vec3 firstMoment_N = Vec3::Zero(), P_N = Vec3::Zero(), H_N = Vec3::Zero();
};

void addBody(const HubState& s, const HandBody& b, HandSums* sums) {
  const Mat3 dcm_NB = dcmFromMrp(s.sigma_BN).transpose();
  const Vec3 w_B = s.omega_BN_B + b.omegaRel_B;
  const Vec3 v_N = s.v_BN_N + dcm_NB * (s.omega_BN_B.cross(b.r_B) + b.rPrime_B);
  const Vec3 r_N = s.r_BN_N + dcm_NB * b.r_B;
  sums->mass += b.m;
  sums->firstMoment_N += b.m * r_N;
  sums->P_N += b.m * v_N;
  sums->H_N += b.m * r_N.cross(v_N) + dcm_NB * (b.I_B * w_B);
  sums->energy += 0.5 * b.m * v_N.squaredNorm() + 0.5 * w_B.dot(b.I_B * w_B);
}

HubState kinematicsHubState() {
  HubState s;
  s.r_BN_N = Vec3(3, -1, 2);
  s.v_BN_N = Vec3(0.4, -0.3, 0.2);
  s.sigma_BN = Vec3(0.3, -0.4, 0.2);
  s.omega_BN_B = Vec3(0.2, 0.35, -0.25);
  return s;
}

void expectDiagnostics(const Model& sc, const Eigen::VectorXd& x, const HandSums& hand, const char* what) {
  const Diagnostics d = diagnostics(sc, x);
  const Vec3 r_CN_N = hand.firstMoment_N / hand.mass;
  const double eC = (d.r_CN_N - r_CN_N).norm() / r_CN_N.norm();
  const double eP = (d.linearMomentum_N - hand.P_N).norm() / hand.P_N.norm();
  const double eH = (d.angularMomentum_N - hand.H_N).norm() / hand.H_N.norm();
  const double eE = std::abs(d.totalEnergy / hand.energy - 1);
  std::cout << what << " kinematics: relative errors C " << eC << ", P " << eP << ", H " << eH << ", E " << eE << "\n";
  EXPECT_NEAR(d.mass, hand.mass, 1e-12 * hand.mass) << what;
  EXPECT_LT(eC, 1e-13) << what;
  EXPECT_LT(eP, 1e-13) << what;
  EXPECT_LT(eH, 1e-13) << what;
  EXPECT_LT(eE, 1e-13) << what;
}

HandBody hubBody(const HubParams& hub) {
  return {hub.mass, hub.r_BcB_B, Vec3::Zero(), hub.I_Bc_B, Vec3::Zero()};
}

TEST(Kinematics, SpinningBodyTurnsPositivelyAboutM3) {
  const HubParams hub = finiteHub();
  Spinner::Params p = unbalancedSpinner();
  p.k = 7;
  Model sc(hub);
  sc.add<gen::SpinningBody>(p);
  const HubState s = kinematicsHubState();
  const double theta = 2.2, thetaDot = 1.7;
  Eigen::VectorXd x = sc.layout().pack(s);
  const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));
  x(at) = theta;
  x(at + 1) = thetaDot;

  // dcm_SB = dcm_SM dcm_MB; r_ScB = r_MB + dcm_SB^T r_ScM_S; omega_SB = thetaDot m3.
  const Mat3 dcm_SB = rotationAbout3(theta) * p.dcm_MB;
  HandBody rotor{p.mass, p.r_MB_B + dcm_SB.transpose() * p.r_ScM_S,
                 p.dcm_MB.transpose() * rotationAbout3Derivative(theta).transpose() * p.r_ScM_S * thetaDot,
                 dcm_SB.transpose() * p.I_Sc_S * dcm_SB, thetaDot * p.dcm_MB.row(2).transpose()};
  HandSums hand;
  addBody(s, hubBody(hub), &hand);
  addBody(s, rotor, &hand);
  hand.energy += 0.5 * p.k * theta * theta;
  expectDiagnostics(sc, x, hand, "spinning body");
}

TEST(Kinematics, TranslatingBodySlidesWithoutTurning) {
  const HubParams hub = finiteHub();
  Slider::Params p = offsetSlider();
  p.k = 25;
  Model sc(hub);
  sc.add<gen::TranslatingBody>(p);
  const HubState s = kinematicsHubState();
  const double rho = -0.7, rhoDot = 0.9;
  Eigen::VectorXd x = sc.layout().pack(s);
  const auto at = offsetOf(sc.layout().coordinates<gen::TranslatingBody>(0));
  x(at) = rho;
  x(at + 1) = rhoDot;
  HandSums hand;
  addBody(s, hubBody(hub), &hand);
  addBody(s, {p.mass, p.r_PB_B + rho * p.p_hat_B, rhoDot * p.p_hat_B, p.I_Sc_B, Vec3::Zero()}, &hand);
  hand.energy += 0.5 * p.k * rho * rho;
  expectDiagnostics(sc, x, hand, "translating body");
}

TEST(Kinematics, DualHingedChainGeometry) {
  const HubParams hub = finiteHub();
  Dual::Params p = chain();
  Model sc(hub);
  sc.add<gen::DualHingedRigidBody>(p);
  const HubState s = kinematicsHubState();
  const double t1 = 0.9, t2 = -1.4, t1Dot = 0.6, t2Dot = -1.1;
  Eigen::VectorXd x = sc.layout().pack(s);
  const auto at = offsetOf(sc.layout().coordinates<gen::DualHingedRigidBody>(0));
  x.segment<4>(at) << t1, t2, t1Dot, t2Dot;

  // S1 = H1 rotated by theta1 about h2, S2 = S1 rotated by theta2 about the same axis.
  const Mat3 dcm_S1B = rotationAbout2(t1) * p.dcm_H1B;
  const Mat3 dcm_S2B = rotationAbout2(t2) * dcm_S1B;
  const Mat3 dcm_S1B_dot = rotationAbout2Derivative(t1) * p.dcm_H1B * t1Dot;
  const Mat3 dcm_S2B_dot = rotationAbout2Derivative(t2) * dcm_S1B * t2Dot + rotationAbout2(t2) * dcm_S1B_dot;
  const Vec3 s1_1 = dcm_S1B.row(0).transpose(), s1_2 = dcm_S2B.row(0).transpose();
  const Vec3 s1_1Dot = dcm_S1B_dot.row(0).transpose(), s1_2Dot = dcm_S2B_dot.row(0).transpose();
  const Vec3 h2 = p.dcm_H1B.row(1).transpose();
  // r_S1cB = r_H1B - d1 s1_1, r_H2B = r_H1B - l1 s1_1, r_S2cB = r_H2B - d2 s1_2.
  HandBody panel1{p.mass1, p.r_H1B_B - p.d1 * s1_1, -p.d1 * s1_1Dot,
                  dcm_S1B.transpose() * p.I_S1c_S1 * dcm_S1B, t1Dot * h2};
  HandBody panel2{p.mass2, p.r_H1B_B - p.l1 * s1_1 - p.d2 * s1_2, -p.l1 * s1_1Dot - p.d2 * s1_2Dot,
                  dcm_S2B.transpose() * p.I_S2c_S2 * dcm_S2B, (t1Dot + t2Dot) * h2};
  HandSums hand;
  addBody(s, hubBody(hub), &hand);
  addBody(s, panel1, &hand);
  addBody(s, panel2, &hand);
  hand.energy += 0.5 * p.k1 * t1 * t1 + 0.5 * p.k2 * t2 * t2;
  expectDiagnostics(sc, x, hand, "dual hinged rigid body");
}


}  // namespace
}  // namespace backsub
