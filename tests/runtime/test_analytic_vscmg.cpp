// Closed-form checks of vscmg against docs/effector-types.md: a locked gimbal leaves a spinning_body
// on a hub that carries the gimbal, so a balanced VSCMG is a reaction wheel (spin-up included); the
// wheel's static imbalance shakes the hub with the force m e Omega^2 at the spin frequency, its
// dynamic imbalance with the torque U_d Omega^2; the motors' and bearing dampers' power.
// Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <backsub/integrators.h>
#include <backsub/mrp.h>
#include <backsub/methods.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"

namespace backsub {
namespace {

using namespace analytic_support;
using Cmg = gen::Vscmg<double>;

// dcm_3(t) of docs/effector-types.md: a frame rotated by t about its parent's third axis.
Mat3 rotationAbout3(double t) {
  Mat3 m;
  m << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1;
  return m;
}

Mat3 pointInertia(double m, const Vec3& r) {
  return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
}

// Every feature on: tilted mount away from B, gimbal centre of mass off the axis, wheel axis point
// off the gimbal axis, wheel mount tilted in the gimbal, static and dynamic imbalance.
Cmg::Params imbalancedCmg() {
  Cmg::Params p;
  p.mass_g = 4;
  p.I_Gc_G << 0.09, 0.004, -0.002, 0.004, 0.07, 0.003, -0.002, 0.003, 0.05;
  p.r_GcM_G = Vec3(0.02, -0.01, 0.03);
  p.mass_w = 6;
  p.I_Wc_W << 0.05, 0.001, 0.0008, 0.001, 0.052, -0.0006, 0.0008, -0.0006, 0.09;
  p.r_WcW_W = Vec3(0.002, -0.001, 0.01);
  p.r_MB_B = Vec3(0.5, -0.4, 0.3);
  p.dcm_MB = Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  p.r_WM_G = Vec3(0.01, 0.02, 0.08);
  p.dcm_W0G = Eigen::AngleAxisd(1.4, Vec3(-0.5, 1, 0.2).normalized()).toRotationMatrix();
  p.gimbal_torque = 0;
  p.c_g = 0;
  p.wheel_torque = 0;
  p.c_w = 0;
  return p;
}

Cmg::Params balanced(Cmg::Params p) {
  p.I_Wc_W = Vec3(0.05, 0.05, 0.09).asDiagonal();
  p.r_WcW_W = Vec3(0, 0, 0.01);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Locked gimbal. With gamma held and gammaDot = 0, the VSCMG's equations without the gimbal's row
// and column (the row a gimbal lock's constraint torque absorbs) must be exactly those of the wheel
// as a spinning_body on a hub-fixed mount (the wheel frame at theta = 0 for the current gamma,
// through W) plus the gimbal as a rigid body fixed in the hub. That holds for any wheel; for a
// balanced one the spinning_body is a reaction wheel.

struct LockedEquivalent {
  Spinner::Params wheel;
  HubParams gimbal;  // the gimbal as a hub-fixed rigid body (RigidHub's terms)
};

LockedEquivalent lockedEquivalent(const Cmg::Params& p, double gamma) {
  const Mat3 dcm_GB = rotationAbout3(gamma) * p.dcm_MB;
  LockedEquivalent e;
  e.wheel.mass = p.mass_w;
  e.wheel.I_Sc_S = p.I_Wc_W;
  e.wheel.r_ScM_S = p.r_WcW_W;
  e.wheel.r_MB_B = p.r_MB_B + dcm_GB.transpose() * p.r_WM_G;
  e.wheel.dcm_MB = p.dcm_W0G * dcm_GB;
  e.wheel.k = 0;
  e.wheel.c = p.c_w;
  e.wheel.motor_torque = p.wheel_torque;
  e.gimbal.mass = p.mass_g;
  e.gimbal.r_BcB_B = p.r_MB_B + dcm_GB.transpose() * p.r_GcM_G;
  e.gimbal.I_Bc_B = dcm_GB.transpose() * p.I_Gc_G * dcm_GB;
  return e;
}

double lockedDifference(const Cmg::Params& p, double gamma, double theta, double Omega, const Vec3& omega) {
  gen::KaneTerms<double, 2> cmg;
  Cmg::kaneTerms(p, Cmg::Coords(gamma, theta), Cmg::Coords(0, Omega), omega, &cmg);
  const LockedEquivalent e = lockedEquivalent(p, gamma);
  gen::KaneTerms<double, 1> wheel;
  Spinner::kaneTerms(e.wheel, Spinner::Coords(theta), Spinner::Coords(Omega), omega, &wheel);
  gen::KaneTerms<double, 0> gimbal;
  gen::Hub<double>::kaneTerms(e.gimbal, gen::Hub<double>::Coords(), gen::Hub<double>::Coords(), omega, &gimbal);
  // [M_hh M_hw; M_wh M_ww] and [f_h; f_w] of both, the wheel's speed being the last unknown.
  Eigen::Matrix<double, 7, 7> M, Mref;
  Eigen::Matrix<double, 7, 1> f, fref;
  M << cmg.M_hh, cmg.M_qh.row(1).transpose(), cmg.M_qh.row(1), cmg.M_qq(1, 1);
  f << cmg.f_h, cmg.f_q(1);
  Mref << gimbal.M_hh + wheel.M_hh, wheel.M_qh.transpose(), wheel.M_qh, wheel.M_qq;
  fref << gimbal.f_h + wheel.f_h, wheel.f_q;
  return std::max((M - Mref).norm() / Mref.norm(), (f - fref).norm() / fref.norm());
}

TEST(Vscmg, LockedGimbalLeavesASpinningBodyOnAHubCarryingTheGimbal) {
  const Vec3 omega(0.3, -0.2, 0.25);  // a tumbling hub: the lock then carries gyroscopic torque
  double worstBalanced = 0, worstImbalanced = 0;
  for (const double gamma : {0.0, 0.8, -2.3}) {
    worstBalanced = std::max(worstBalanced, lockedDifference(balanced(imbalancedCmg()), gamma, 1.1, 40, omega));
    worstImbalanced = std::max(worstImbalanced, lockedDifference(imbalancedCmg(), gamma, -0.7, -55, omega));
  }
  std::cout << "vscmg, locked gimbal against a spinning body + rigid gimbal: relative difference "
            << worstBalanced << " (balanced), " << worstImbalanced << " (imbalanced)\n";
  EXPECT_LT(worstBalanced, 1e-13);
  EXPECT_LT(worstImbalanced, 1e-13);
}

// A free balanced VSCMG whose gimbal needs no torque to stay: gimbal axis b1, spin axis b3 (at
// gamma = 0), gimbal and wheel centred on the gimbal axis point M at the level of the hub's centre
// of mass, hub inertia with b3 principal. Spun up from rest by the wheel motor, the hub and the
// wheel turn about b3, nothing pushes the gimbal about b1, and the system is the reaction wheel of
// test_analytic_spinning_body.cpp on a hub carrying the gimbal:
//   omegaDot = -tau / (I_hub33 + I_gimbal33 + mu d^2) b3,  thetaDDot = tau / Is - omegaDot3,
// mu = m_hub (m_g + m_w) / m_total the reduced mass, d the distance from the hub's centre of mass
// to the spin axis.
struct FreeCmgCase {
  HubParams hub;
  Cmg::Params cmg;
};

FreeCmgCase freeBalancedCmg() {
  FreeCmgCase c;
  c.hub.mass = 750;
  c.hub.r_BcB_B = Vec3(0.1, 0.2, 0.3);
  c.hub.I_Bc_B << 900, 12, 0, 12, 800, 0, 0, 0, 600;
  Cmg::Params& p = c.cmg;
  p.mass_g = 4;
  p.I_Gc_G = Vec3(0.09, 0.07, 0.05).asDiagonal();
  p.r_GcM_G = Vec3::Zero();
  p.mass_w = 6;
  p.I_Wc_W = Vec3(0.05, 0.05, 0.09).asDiagonal();
  p.r_WcW_W = Vec3::Zero();
  p.r_MB_B = c.hub.r_BcB_B + Vec3(0.6, -0.3, 0);
  p.dcm_MB << 0, 1, 0, 0, 0, 1, 1, 0, 0;   // m1 = b2, m2 = b3, m3 = b1: the gimbal axis is b1
  p.r_WM_G = Vec3::Zero();
  p.dcm_W0G << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // w3 = g2 (= b3 at gamma = 0)
  p.gimbal_torque = 0;
  p.c_g = 0;
  p.wheel_torque = 0.2;
  p.c_w = 0;
  return c;
}

TEST(VscmgReactionWheel, BalancedWithItsGimbalAtRestSpinsUpLikeAReactionWheel) {
  const FreeCmgCase c = freeBalancedCmg();
  const Cmg::Params& p = c.cmg;
  Model sc(c.hub);
  sc.add<gen::Vscmg>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::Vscmg>(0));
  HubState s;
  s.sigma_BN = Vec3(0.1, -0.2, 0.3);
  Eigen::VectorXd x = sc.layout().pack(s);
  x(at + 1) = 1.3;  // wheel angle

  const Vec3 d = p.r_MB_B - c.hub.r_BcB_B;  // in the b1-b2 plane
  const double mw = p.mass_g + p.mass_w;
  const double mu = c.hub.mass * mw / (c.hub.mass + mw);
  const double axisInertia = c.hub.I_Bc_B(2, 2) + p.I_Gc_G(1, 1) + mu * d.squaredNorm();  // g2 = b3
  const double tau = p.wheel_torque, Is = p.I_Wc_W(2, 2);
  const double omegaDot3 = -tau / axisInertia;
  const double thetaDDot = tau / Is - omegaDot3;
  for (const Method method : kAllMethods) {
    Eigen::VectorXd acc;
    acc = Evaluator(sc, method).accelerations(x);
    EXPECT_LT((acc.segment<3>(3) - Vec3(0, 0, omegaDot3)).norm(), 1e-12 * std::abs(omegaDot3)) << methodName(method);
    EXPECT_LT(std::abs(acc(6)), 1e-12 * std::abs(thetaDDot)) << methodName(method) << ": the gimbal moved";
    EXPECT_NEAR(acc(7), thetaDDot, 1e-12 * thetaDDot) << methodName(method);
  }

  // 30 s of spin-up (the wheel reaches ~70 rad/s): the rates grow linearly, the gimbal stays, and
  // the history is that of a spinning_body reaction wheel on a hub carrying the gimbal.
  const LockedEquivalent e = lockedEquivalent(p, 0);
  HubParams carrying;
  carrying.mass = c.hub.mass + p.mass_g;
  carrying.r_BcB_B = (c.hub.mass * c.hub.r_BcB_B + p.mass_g * e.gimbal.r_BcB_B) / carrying.mass;
  carrying.I_Bc_B = c.hub.I_Bc_B + pointInertia(c.hub.mass, c.hub.r_BcB_B - carrying.r_BcB_B) +
                    e.gimbal.I_Bc_B + pointInertia(p.mass_g, e.gimbal.r_BcB_B - carrying.r_BcB_B);
  Model wheel(carrying);
  wheel.add<gen::SpinningBody>(e.wheel);
  Eigen::VectorXd y = wheel.layout().pack(s);
  const auto wt = offsetOf(wheel.layout().coordinates<gen::SpinningBody>(0));
  y(wt) = 1.3;

  std::vector<Eigen::VectorXd> cmgHistory, wheelHistory;
  IntegratorSettings settings;
  settings.dt = 0.01;
  integrate(sc, Method::kBackSubstitution, settings, 30.0, 10, &x, [&](double, const Eigen::VectorXd& z) {
    cmgHistory.push_back(z);
    return true;
  });
  integrate(wheel, Method::kBackSubstitution, settings, 30.0, 10, &y, [&](double, const Eigen::VectorXd& z) {
    wheelHistory.push_back(z);
    return true;
  });
  ASSERT_EQ(cmgHistory.size(), wheelHistory.size());
  double worstHub = 0, worstWheel = 0, worstGimbal = 0, worstRate = 0;
  for (std::size_t i = 1; i < cmgHistory.size(); ++i) {
    const Eigen::VectorXd& a = cmgHistory[i];
    const Eigen::VectorXd& b = wheelHistory[i];
    const double t = 0.1 * double(i);
    worstHub = std::max(worstHub, (a.head<12>() - b.head<12>()).norm() / b.head<12>().norm());
    worstWheel = std::max(worstWheel, std::abs(a(at + 3) / b(wt + 1) - 1));
    worstGimbal = std::max({worstGimbal, std::abs(a(at)), std::abs(a(at + 2))});
    worstRate = std::max(worstRate, std::abs(a(9 + 2) / (omegaDot3 * t) - 1));
  }
  std::cout << "vscmg reaction wheel spin-up (30 s, wheel at " << cmgHistory.back()(at + 3)
            << " rad/s): hub state vs spinning body " << worstHub << ", wheel speed " << worstWheel
            << ", gimbal angle and rate at most " << worstGimbal << ", hub rate vs closed form " << worstRate << "\n";
  EXPECT_LT(worstHub, 1e-11);
  EXPECT_LT(worstWheel, 1e-11);
  EXPECT_LT(worstGimbal, 1e-12);
  EXPECT_LT(worstRate, 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Imbalance jitter on a very heavy hub (centre of mass at B), the wheel coasting at Omega. The hub
// moves by O(1e-9) of everything, so the load it feels is m_hub rDDot (force) and I_hub omegaDot
// (torque).

HubParams heavyHubAtB() {
  HubParams hub;
  hub.mass = 1e9;
  hub.r_BcB_B = Vec3::Zero();
  hub.I_Bc_B = Vec3(1e9, 1.2e9, 0.9e9).asDiagonal();
  return hub;
}

// Static imbalance: the wheel's centre of mass e off the spin axis, wheel and gimbal centred on M.
// The wheel's centre of mass circles the axis, so the bearing pulls it inwards with m e Omega^2
// and the hub is pulled outwards, towards the heavy side: F = m e Omega^2 e_hat, e_hat the wheel's
// w1 axis (where the centre of mass is), turning at Omega. The force passes through M, so the
// gimbal feels no torque and the wheel keeps its speed.
TEST(VscmgJitter, StaticImbalanceForceIsMEOmegaSquaredAtTheSpinFrequency) {
  Cmg::Params p = balanced(imbalancedCmg());
  const double e = 1.5e-3, Omega = 50;
  p.r_GcM_G = Vec3::Zero();
  p.I_Gc_G = Vec3(0.09, 0.07, 0.05).asDiagonal();
  p.r_WM_G = Vec3::Zero();
  p.r_WcW_W = Vec3(e, 0, 0);
  const HubParams hub = heavyHubAtB();
  Model sc(hub);
  sc.add<gen::Vscmg>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::Vscmg>(0));
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  x(at) = 0.4;           // gimbal angle
  x(at + 3) = Omega;     // wheel speed
  const double expected = p.mass_w * e * Omega * Omega;

  std::vector<double> t, component;
  double worstAmplitude = 0, worstDirection = 0, worstSpeed = 0;
  int sample = 0;
  run(sc, x, 10 * 2 * M_PI / Omega, [&](double time, const Eigen::VectorXd& y) {
    if (sample++ % 5 != 0) return;
    Eigen::VectorXd acc;
    acc = Evaluator(sc, Method::kBackSubstitution).accelerations(y);
    const Vec3 force_N = hub.mass * acc.head<3>();
    const Mat3 dcm_NB = dcmFromMrp(y.segment<3>(6)).transpose();
    const Mat3 dcm_WB = rotationAbout3(y(at + 1)) * p.dcm_W0G * rotationAbout3(y(at)) * p.dcm_MB;
    const Vec3 eHat_N = dcm_NB * dcm_WB.row(0).transpose();
    worstAmplitude = std::max(worstAmplitude, std::abs(force_N.norm() / expected - 1));
    worstDirection = std::max(worstDirection, (force_N / expected - eHat_N).norm());
    worstSpeed = std::max(worstSpeed, std::abs(y(at + 3) / Omega - 1));
    t.push_back(time);
    // Along a fixed direction across the spin axis (w1 at theta = 0): a sinusoid at Omega.
    component.push_back(force_N.dot(dcm_NB * (p.dcm_W0G * rotationAbout3(0.4) * p.dcm_MB).row(0).transpose()));
  });
  const double measured = measuredFrequency(t, component);
  std::cout << "vscmg static imbalance: |F| / (m e Omega^2) - 1 up to " << worstAmplitude << ", direction "
            << worstDirection << ", frequency " << measured << " rad/s vs Omega " << Omega
            << ", wheel speed changed by " << worstSpeed << "\n";
  EXPECT_LT(worstAmplitude, 1e-6);
  EXPECT_LT(worstDirection, 1e-6);
  EXPECT_NEAR(measured / Omega, 1.0, 1e-4);
  EXPECT_LT(worstSpeed, 1e-6);
}

// Dynamic imbalance: a product of inertia U_d = I_Wc_W(0, 2) tilts the wheel's principal axis. Its
// angular momentum Omega (U_d w1 + Is w3) turns with the wheel, so the bearing must supply the
// torque Omega^2 U_d w2 and the hub receives -Omega^2 U_d w2: a torque of U_d Omega^2 turning at
// Omega. With the spin axis along the gimbal axis (dcm_W0G = I) that torque is perpendicular to
// the gimbal axis and reaches the hub whole, and the gimbal stays.
TEST(VscmgJitter, DynamicImbalanceTorqueIsUdOmegaSquaredAtTheSpinFrequency) {
  Cmg::Params p = balanced(imbalancedCmg());
  const double Ud = 2e-4, Omega = 50;
  p.r_GcM_G = Vec3::Zero();
  p.I_Gc_G = Vec3(0.09, 0.07, 0.05).asDiagonal();
  p.r_WM_G = Vec3::Zero();
  p.r_WcW_W = Vec3::Zero();
  p.dcm_W0G.setIdentity();
  p.I_Wc_W(0, 2) = p.I_Wc_W(2, 0) = Ud;
  const HubParams hub = heavyHubAtB();
  Model sc(hub);
  sc.add<gen::Vscmg>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::Vscmg>(0));
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  x(at) = -0.6;
  x(at + 3) = Omega;
  const double expected = Ud * Omega * Omega;

  std::vector<double> t, component;
  double worstAmplitude = 0, worstDirection = 0, worstGimbal = 0, worstForce = 0;
  int sample = 0;
  run(sc, x, 10 * 2 * M_PI / Omega, [&](double time, const Eigen::VectorXd& y) {
    if (sample++ % 5 != 0) return;
    Eigen::VectorXd acc;
    acc = Evaluator(sc, Method::kBackSubstitution).accelerations(y);
    const Vec3 torque_B = hub.I_Bc_B * acc.segment<3>(3);  // omega_BN ~ 1e-9: no gyroscopic term
    const Mat3 dcm_WB = rotationAbout3(y(at + 1)) * rotationAbout3(y(at)) * p.dcm_MB;
    const Vec3 w2_B = dcm_WB.row(1).transpose();
    worstAmplitude = std::max(worstAmplitude, std::abs(torque_B.norm() / expected - 1));
    worstDirection = std::max(worstDirection, (torque_B / expected + w2_B).norm());
    worstGimbal = std::max(worstGimbal, std::abs(y(at + 2)));
    worstForce = std::max(worstForce, hub.mass * acc.head<3>().norm() / expected);
    t.push_back(time);
    component.push_back(torque_B.dot(p.dcm_MB.row(0).transpose()));
  });
  const double measured = measuredFrequency(t, component);
  std::cout << "vscmg dynamic imbalance: |torque| / (U_d Omega^2) - 1 up to " << worstAmplitude
            << ", direction " << worstDirection << ", frequency " << measured << " rad/s vs Omega " << Omega
            << ", gimbal rate at most " << worstGimbal << ", force / (U_d Omega^2) " << worstForce << "\n";
  EXPECT_LT(worstAmplitude, 1e-6);
  EXPECT_LT(worstDirection, 1e-6);
  EXPECT_NEAR(measured / Omega, 1.0, 1e-4);
  EXPECT_LT(worstGimbal, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Power: both motors act between neighbours (gimbal on hub, wheel on gimbal), so they are internal
// (momenta kept) and put in tau_g gammaDot + tau_w thetaDot, the rates relative to the neighbour;
// the bearing dampers take out c_g gammaDot^2 + c_w thetaDot^2.
TEST(MotorPower, VscmgEnergyRateIsTheMotorsMinusTheBearings) {
  Cmg::Params p = imbalancedCmg();
  p.gimbal_torque = 0.6;
  p.wheel_torque = -0.25;
  for (const bool damped : {false, true}) {
    p.c_g = damped ? 0.3 : 0;
    p.c_w = damped ? 0.002 : 0;
    Model sc(finiteHub());
    sc.add<gen::Vscmg>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::Vscmg>(0));
    x(at) = 0.7;
    x(at + 1) = -1.2;
    x(at + 2) = 0.4;   // gimbal rate
    x(at + 3) = 60;    // wheel speed
    const double gammaDot = x(at + 2), Omega = x(at + 3);
    const double expected = p.gimbal_torque * gammaDot + p.wheel_torque * Omega - p.c_g * gammaDot * gammaDot -
                            p.c_w * Omega * Omega;
    const PowerCheck c = powerAlongFlow(sc, x, expected);
    expectPower(c, damped ? "vscmg motors and bearing dampers" : "vscmg motors");
    EXPECT_GT(std::abs(c.expected), 1e5 * 1e-8 * (std::abs(c.expected) + std::abs(c.energy)));
  }
}

}  // namespace
}  // namespace backsub
