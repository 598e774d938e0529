// Closed-form checks of spinning_body against the conventions of docs/effector-types.md: axis
// inertia, motor torque sign and reaction, reaction wheel spin-up, motor power. The generic suites
// (equivalence, conservation, KanesMethod) cannot see a model that is self-consistent but means
// something else; these can. Shared helpers: analytic_support.h.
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

// Inertia of a point mass m at r about the origin (parallel-axis term).
Mat3 pointInertia(double m, const Vec3& r) {
  return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
}

// Moment of inertia about the spin axis: I_Sc_S(2, 2) (s3 = m3) plus the parallel-axis term of
// the centre of mass's distance from the axis.
double spinAxisInertia(const Spinner::Params& p) {
  const Vec3 r = p.r_ScM_S;
  return p.I_Sc_S(2, 2) + p.mass * (r(0) * r(0) + r(1) * r(1));
}

// ---------------------------------------------------------------------------------------------
// spinning_body on a very heavy hub.

TEST(SpinningBodyHeavyHub, MotorTorqueAcceleratesThetaByTauOverAxisInertia) {
  Model sc(veryHeavyHub());
  Spinner::Params p = unbalancedSpinner();
  p.motor_torque = 0.7;
  sc.add<gen::SpinningBody>(p);
  const double I_axis = spinAxisInertia(p);  // 5 + 8 * 0.13 = 6.04
  const double expected = p.motor_torque / I_axis;
  const double reach = p.r_MB_B.norm() + p.r_ScM_S.norm();
  const double bound = heavyHubBound(p.mass, I_axis + p.mass * reach * reach);
  const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));

  // From the derivatives, at several angles (the axis moment does not depend on theta).
  double worst = 0;
  for (const double theta : {0.0, 0.8, -2.5}) {
    Eigen::VectorXd x = sc.layout().pack(HubState{}), acc;
    x(at) = theta;
    acc = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
    worst = std::max(worst, std::abs(acc(6) / expected - 1));
  }
  // From a simulated history: theta(t) = 1/2 (tau / I_axis) t^2 (RK4 is exact on a quadratic, so
  // only the hub's reaction shows).
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  double worstHistory = 0;
  const double duration = 5.0;
  const double scale = 0.5 * expected * duration * duration;
  run(sc, x, duration, [&](double t, const Eigen::VectorXd& y) {
    worstHistory = std::max(worstHistory, std::abs(y(at) - 0.5 * expected * t * t) / scale);
  });
  std::cout << "spinning body motor: theta_ddot relative error " << worst << ", history " << worstHistory
            << " (bound " << bound << ")\n";
  EXPECT_LT(worst, bound);
  EXPECT_LT(worstHistory, bound);
}

TEST(SpinningBodyHeavyHub, SpringOscillatesAtSqrtKOverAxisInertia) {
  Model sc(veryHeavyHub());
  Spinner::Params p = unbalancedSpinner();
  p.k = 20;
  sc.add<gen::SpinningBody>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  x(at) = 0.1;
  std::vector<double> t, theta;
  run(sc, x, 20.0, [&](double time, const Eigen::VectorXd& y) {
    t.push_back(time);
    theta.push_back(y(at));
  });
  const double expected = std::sqrt(p.k / spinAxisInertia(p));
  const double measured = measuredFrequency(t, theta);
  std::cout << "spinning body spring: measured " << measured << " rad/s, relative error "
            << measured / expected - 1 << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
}

// ---------------------------------------------------------------------------------------------
// A balanced reaction wheel on a free hub.
//
// With the wheel's centre of mass on its axis and I_Sc_S axisymmetric about s3, the system centre
// of mass C is fixed in B and the wheel's inertia in B, I_w = It I + (Is - It) a a^T (a = m3), does
// not depend on theta. At rest (omega = 0, thetaDot = 0), with J the inertia of everything about C
// (the wheel as a rigid body included):
//   dH_C/dt = J omegaDot + Is thetaDDot a = 0          (the motor torque is internal)
//   Is (a . omegaDot + thetaDDot) = tau               (the wheel about its own axis)
// so (J - Is a a^T) omegaDot = -tau a: the hub spins up opposite to the motor torque with the
// inertia of everything except the wheel's own axial moment (the wheel's transverse inertia It and
// its mass at its distance from C stay in). thetaDDot = tau / Is - a . omegaDot, and C stays put:
// rDDot_BN = -omegaDot x c.
struct WheelCase {
  HubParams hub;
  Spinner::Params wheel;
  HubState state;
  double theta = 0;
};

struct WheelClosedForm {
  Vec3 omegaDot_B, rDDot_N;
  double thetaDDot;
};

WheelClosedForm wheelClosedForm(const WheelCase& w) {
  const Spinner::Params& p = w.wheel;
  const Vec3 a = p.dcm_MB.row(2).transpose();
  const double It = p.I_Sc_S(0, 0), Is = p.I_Sc_S(2, 2);
  const Vec3 r_wheel = p.r_MB_B + p.r_ScM_S(2) * a;
  const double mass = w.hub.mass + p.mass;
  const Vec3 c = (w.hub.mass * w.hub.r_BcB_B + p.mass * r_wheel) / mass;
  const Mat3 J = w.hub.I_Bc_B + pointInertia(w.hub.mass, w.hub.r_BcB_B - c) +
                 (It * Mat3::Identity() + (Is - It) * a * a.transpose()) + pointInertia(p.mass, r_wheel - c);
  WheelClosedForm f;
  f.omegaDot_B = -p.motor_torque * (J - Is * a * a.transpose()).inverse() * a;
  f.thetaDDot = p.motor_torque / Is - a.dot(f.omegaDot_B);
  f.rDDot_N = dcmFromMrp(w.state.sigma_BN).transpose() * (-f.omegaDot_B.cross(c));
  return f;
}

// Hub inertia with b3 principal, the wheel's axis along b3 at the level of the hub's centre of mass
// and off it by (0.6, -0.3) m: b3 is then a principal axis of the whole system about C, and the
// closed form is scalar, omegaDot = -tau / (I_hub33 + mu d^2) b3 with the reduced mass
// mu = m_hub m_wheel / (m_hub + m_wheel) and d the distance from the hub's centre of mass to the axis.
WheelCase principalWheel() {
  WheelCase w;
  w.hub.mass = 750;
  w.hub.r_BcB_B = Vec3(0.1, 0.2, 0.3);
  w.hub.I_Bc_B << 900, 12, 0, 12, 800, 0, 0, 0, 600;
  Spinner::Params& p = w.wheel;
  p.mass = 5;
  p.I_Sc_S = Vec3(0.04, 0.04, 0.07).asDiagonal();
  p.r_ScM_S = Vec3(0, 0, 0.05);
  p.r_MB_B = w.hub.r_BcB_B + Vec3(0.6, -0.3, -0.05);  // so Sc is at the hub centre of mass's level
  p.dcm_MB = Mat3::Identity();
  p.k = 0;
  p.c = 0;
  p.motor_torque = 0.2;
  w.state.sigma_BN = Vec3(0.1, -0.2, 0.3);
  w.state.v_BN_N = Vec3::Zero();
  w.theta = 1.3;
  return w;
}

// Nothing aligned: hub inertia with products, wheel axis tilted, mount away from B and C.
WheelCase generalWheel() {
  WheelCase w;
  w.hub = finiteHub();
  Spinner::Params& p = w.wheel;
  p.mass = 6;
  p.I_Sc_S = Vec3(0.05, 0.05, 0.09).asDiagonal();
  p.r_ScM_S = Vec3(0, 0, -0.08);
  p.r_MB_B = Vec3(0.5, -0.4, 0.3);
  p.dcm_MB = Eigen::AngleAxisd(1.1, Vec3(0.3, -1, 0.5).normalized()).toRotationMatrix();
  p.k = 0;
  p.c = 0;
  p.motor_torque = -0.15;
  w.state.sigma_BN = Vec3(-0.3, 0.1, 0.2);
  w.state.r_BN_N = Vec3(1, -2, 3);
  w.state.v_BN_N = Vec3(0.2, 0.1, -0.3);  // uniform translation changes nothing
  w.theta = -0.6;
  return w;
}

Model wheelSpacecraft(const WheelCase& w, Eigen::VectorXd* x) {
  Model sc(w.hub);
  sc.add<gen::SpinningBody>(w.wheel);
  *x = sc.layout().pack(w.state);
  (*x)(offsetOf(sc.layout().coordinates<gen::SpinningBody>(0))) = w.theta;
  return sc;
}

TEST(ReactionWheel, PrincipalAxisHubSpinsUpOppositeWithScalarClosedForm) {
  const WheelCase w = principalWheel();
  Eigen::VectorXd x;
  const Model sc = wheelSpacecraft(w, &x);
  const Vec3 d = w.wheel.r_MB_B - w.hub.r_BcB_B;  // in the b1-b2 plane
  const double mu = w.hub.mass * w.wheel.mass / (w.hub.mass + w.wheel.mass);
  const double hubAxisInertia = w.hub.I_Bc_B(2, 2) + mu * (d(0) * d(0) + d(1) * d(1));
  const double tau = w.wheel.motor_torque, Is = w.wheel.I_Sc_S(2, 2);
  const Vec3 omegaDot(0, 0, -tau / hubAxisInertia);
  const double thetaDDot = tau / Is + tau / hubAxisInertia;
  const WheelClosedForm general = wheelClosedForm(w);
  // The matrix form reduces to the scalar one here (checks the derivation above, not backsub).
  ASSERT_LT((general.omegaDot_B - omegaDot).norm(), 1e-14 * omegaDot.norm());
  ASSERT_NEAR(general.thetaDDot, thetaDDot, 1e-13 * thetaDDot);
  ASSERT_LT(omegaDot(2), 0);  // opposite to the positive motor torque

  for (const Method method : kAllMethods) {
    Eigen::VectorXd acc;
    acc = Evaluator(sc, method).accelerations(x);
    const Vec3 rDDot = acc.head<3>(), wDot = acc.segment<3>(3);
    // Round-off: the solves lose ~1e-13 of the largest term; the closed form is exact.
    EXPECT_LT((wDot - omegaDot).norm(), 1e-12 * omegaDot.norm()) << methodName(method) << wDot.transpose();
    EXPECT_NEAR(acc(6), thetaDDot, 1e-12 * thetaDDot) << methodName(method);
    EXPECT_LT((rDDot - general.rDDot_N).norm(), 1e-12 * general.rDDot_N.norm() + 1e-15)
        << methodName(method);
    if (method == Method::kBackSubstitution) {
      std::cout << "reaction wheel (principal): omegaDot3 " << wDot(2) << " vs " << omegaDot(2)
                << ", relative error " << (wDot - omegaDot).norm() / omegaDot.norm()
                << "; thetaDDot relative error " << acc(6) / thetaDDot - 1 << "\n";
    }
  }
}

TEST(ReactionWheel, GeneralMountMatchesTheMatrixClosedForm) {
  const WheelCase w = generalWheel();
  Eigen::VectorXd x;
  const Model sc = wheelSpacecraft(w, &x);
  const WheelClosedForm f = wheelClosedForm(w);
  const Vec3 a = w.wheel.dcm_MB.row(2).transpose();
  EXPECT_LT(a.dot(f.omegaDot_B) * w.wheel.motor_torque, 0.0) << "the hub turns against the motor";
  for (const Method method : kAllMethods) {
    Eigen::VectorXd acc;
    acc = Evaluator(sc, method).accelerations(x);
    const double eW = (acc.segment<3>(3) - f.omegaDot_B).norm() / f.omegaDot_B.norm();
    const double eT = std::abs(acc(6) / f.thetaDDot - 1);
    const double eR = (acc.head<3>() - f.rDDot_N).norm() / f.rDDot_N.norm();
    EXPECT_LT(eW, 1e-12) << methodName(method);
    EXPECT_LT(eT, 1e-12) << methodName(method);
    EXPECT_LT(eR, 1e-12) << methodName(method);
    if (method == Method::kBackSubstitution) {
      std::cout << "reaction wheel (general): relative errors omegaDot " << eW << ", thetaDDot " << eT
                << ", rDDot " << eR << "\n";
    }
  }
}

// Spin-up from rest: the hub's rate and the wheel's relative rate grow linearly for all time (the
// system rotates about a principal axis parallel to the wheel's, so there is no gyroscopic torque),
// the angular momentum about C and about N stays zero, and C stays where it was.
TEST(ReactionWheel, SpinUpFromRestKeepsZeroAngularMomentum) {
  WheelCase w = principalWheel();
  w.state = HubState{};
  w.state.sigma_BN = Vec3(0.1, -0.2, 0.3);
  Eigen::VectorXd x;
  const Model sc = wheelSpacecraft(w, &x);
  const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));
  const WheelClosedForm f = wheelClosedForm(w);
  const Diagnostics d0 = diagnostics(sc, x);
  const double Is = w.wheel.I_Sc_S(2, 2);
  double worstRate = 0, worstMomentum = 0, worstCenter = 0;
  IntegratorSettings settings;
  settings.dt = 0.01;
  integrate(sc, Method::kBackSubstitution, settings, 30.0, 10, &x, [&](double t, const Eigen::VectorXd& y) {
    if (t == 0) return true;
    const Vec3 omega = y.segment<3>(StateLayout::kRate);
    worstRate = std::max({worstRate, (omega - f.omegaDot_B * t).norm() / (f.omegaDot_B.norm() * t),
                          std::abs(y(at + 1) / (f.thetaDDot * t) - 1)});
    const Diagnostics d = diagnostics(sc, y);
    // Relative to the wheel's own angular momentum Is (thetaDot + omega3), |tau| t.
    const double scale = std::abs(w.wheel.motor_torque) * t;
    worstMomentum = std::max({worstMomentum, d.angularMomentum_N.norm() / scale,
                              d.rotationalAngularMomentum_N.norm() / scale});
    worstCenter = std::max(worstCenter, (d.r_CN_N - d0.r_CN_N).norm());
    return true;
  });
  std::cout << "reaction wheel spin-up (30 s, wheel at " << f.thetaDDot * 30 << " rad/s, Is " << Is
            << "): rate error " << worstRate << ", |H| / (|tau| t) " << worstMomentum << ", C moved "
            << worstCenter << " m\n";
  // RK4 integrates the linear rates exactly and the attitude to ~1e-12; all of these are round-off.
  EXPECT_LT(worstRate, 1e-10);
  EXPECT_LT(worstMomentum, 1e-10);
  EXPECT_LT(worstCenter, 1e-10);
}

// The general mount tumbles the hub (its rate is not along a principal axis): no closed form for
// the motion, but the momentum about C stays zero.
TEST(ReactionWheel, GeneralMountSpinUpKeepsZeroAngularMomentum) {
  WheelCase w = generalWheel();
  w.state.v_BN_N = Vec3::Zero();
  Eigen::VectorXd x;
  const Model sc = wheelSpacecraft(w, &x);
  double worst = 0;
  IntegratorSettings settings;
  settings.dt = 0.01;
  integrate(sc, Method::kBackSubstitution, settings, 30.0, 10, &x, [&](double t, const Eigen::VectorXd& y) {
    if (t == 0) return true;
    const Diagnostics d = diagnostics(sc, y);
    worst = std::max(worst, d.rotationalAngularMomentum_N.norm() / (std::abs(w.wheel.motor_torque) * t));
    return true;
  });
  std::cout << "reaction wheel spin-up (general mount): |H_C| / (|tau| t) " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(x.segment<3>(StateLayout::kRate).norm(), 1e-3) << "the hub did spin up";
}

TEST(MotorPower, SpinningBodyEnergyRateIsTauTimesRelativeRate) {
  Spinner::Params p = unbalancedSpinner();
  p.motor_torque = 0.8;
  {
    Model sc(finiteHub());
    sc.add<gen::SpinningBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));
    x(at) = 0.4;
    x(at + 1) = 1.5;
    const PowerCheck c = powerAlongFlow(sc, x, p.motor_torque * x(at + 1));
    expectPower(c, "spinning body, k = c = 0");
    // The motor's power is not negligible against the bar, so a sign error would show.
    EXPECT_GT(std::abs(c.expected), 1e5 * 1e-8 * (std::abs(c.expected) + std::abs(c.energy)));
  }
  {
    p.k = 3;
    p.c = 0.4;
    Model sc(finiteHub());
    sc.add<gen::SpinningBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::SpinningBody>(0));
    x(at) = -0.7;
    x(at + 1) = -1.2;
    const double rate = x(at + 1);
    expectPower(powerAlongFlow(sc, x, p.motor_torque * rate - p.c * rate * rate),
                "spinning body, spring and damper");
  }
}

}  // namespace
}  // namespace backsub
