// Closed-form checks of the three newer effector types against the conventions of
// docs/effector-types.md: spinning_body (axis inertia, motor torque sign and reaction, reaction
// wheel spin-up, motor power), translating_body (motor force, spring frequency, its rotational
// inertia) and dual_hinged_rigid_body (the chain's normal modes, the single-panel limit), plus the
// kinematics of each (centre of mass, momenta and energy at large angles) computed here by hand from
// the documented geometry. The generic suites (equivalence, conservation, KanesMethod) cannot see a
// model that is self-consistent but means something else; these can.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <backsub/integrators.h>
#include <backsub/mrp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

namespace backsub {
namespace {

using Spinner = gen::SpinningBody<double>;
using Slider = gen::TranslatingBody<double>;
using Dual = gen::DualHingedRigidBody<double>;
using Panel = gen::HingedRigidBody<double>;
using Slosh = gen::LinearSpringMassDamper<double>;

constexpr Method kAllMethods[] = {Method::kBackSubstitution, Method::kHouseholderQR,
                                  Method::kColPivHouseholderQR, Method::kPartialPivLU, Method::kLDLT};

// ---------------------------------------------------------------------------------------------
// The documented geometry, written out independently of the generator.

// hinged panels (SPEC): dcm_SH, rotation by t about h2.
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

// Inertia of a point mass m at r about the origin (parallel-axis term).
Mat3 pointInertia(double m, const Vec3& r) {
  return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
}

HubParams veryHeavyHub() {
  HubParams hub;
  hub.mass = 1e9;
  hub.r_BcB_B = Vec3(0.2, 0.1, -0.1);
  hub.I_Bc_B = Vec3(1e9, 1.2e9, 0.9e9).asDiagonal();
  return hub;
}

// The default scenario's hub, with products of inertia.
HubParams finiteHub() {
  HubParams hub;
  hub.mass = 750;
  hub.r_BcB_B = Vec3(0.05, -0.02, 0.1);
  hub.I_Bc_B << 900, 12, -8, 12, 800, 15, -8, 15, 600;
  return hub;
}

// A relative error bound for a body on veryHeavyHub(): the hub's reaction changes the body's
// accelerations by about (body mass / hub mass + body inertia (incl. offsets) / hub inertia); ten
// times that. Anything the model gets wrong (an inertia term, a sign) is O(1).
double heavyHubBound(double bodyMass, double bodyInertia) {
  const HubParams hub = veryHeavyHub();
  return 10 * (bodyMass / hub.mass + bodyInertia / hub.I_Bc_B.diagonal().minCoeff());
}

// Zero crossings of a time history, linearly interpolated; returns the mean angular frequency.
double measuredFrequency(const std::vector<double>& t, const std::vector<double>& q) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < q.size(); ++i) {
    if ((q[i - 1] < 0) != (q[i] < 0)) {
      crossings.push_back(t[i - 1] - q[i - 1] * (t[i] - t[i - 1]) / (q[i] - q[i - 1]));
    }
  }
  EXPECT_GE(crossings.size(), 6u);
  if (crossings.size() < 2) return 0;
  const double halfPeriod = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  return M_PI / halfPeriod;
}

// RK4 at dt = 1e-3, every step recorded.
template <class Record>
void run(const Spacecraft& sc, Eigen::VectorXd x, double duration, Record record) {
  IntegratorSettings settings;
  settings.dt = 1e-3;
  integrate(sc, Method::kBackSubstitution, settings, duration, 1, &x,
            [&](double t, const Eigen::VectorXd& y) {
              record(t, y);
              return true;
            });
}

// Time derivative of a diagnostic along the flow, fourth-order central difference along xDot (as
// in test_conservation.cpp).
template <class Quantity>
auto rateAlongFlow(const Eigen::VectorXd& x, const Eigen::VectorXd& xDot, double h, Quantity q) {
  using Value = decltype(q(x));
  const Value result =
      (q(x - 2 * h * xDot) - 8.0 * q(x - h * xDot) + 8.0 * q(x + h * xDot) - q(x + 2 * h * xDot)) /
      (12.0 * h);
  return result;
}

Eigen::Index offsetOf(std::size_t offset) { return static_cast<Eigen::Index>(offset); }

// A spinning body with every feature on: centre of mass off the axis, products of inertia, a
// tilted mount away from B.
Spinner::Params unbalancedSpinner() {
  Spinner::Params p;
  p.mass = 8;
  p.I_Sc_S << 3, 0.2, -0.1, 0.2, 4, 0.3, -0.1, 0.3, 5;
  p.r_ScM_S = Vec3(0.3, -0.2, 0.15);
  p.r_MB_B = Vec3(0.4, 0.1, -0.2);
  p.dcm_MB = Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  p.k = 0;
  p.c = 0;
  p.motor_torque = 0;
  return p;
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
  Spacecraft sc(veryHeavyHub());
  Spinner::Params p = unbalancedSpinner();
  p.motor_torque = 0.7;
  sc.add<gen::SpinningBody>(p);
  const double I_axis = spinAxisInertia(p);  // 5 + 8 * 0.13 = 6.04
  const double expected = p.motor_torque / I_axis;
  const double reach = p.r_MB_B.norm() + p.r_ScM_S.norm();
  const double bound = heavyHubBound(p.mass, I_axis + p.mass * reach * reach);
  const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));

  // From the derivatives, at several angles (the axis moment does not depend on theta).
  double worst = 0;
  for (const double theta : {0.0, 0.8, -2.5}) {
    Eigen::VectorXd x = sc.packHubState(HubState{}), acc;
    x(at) = theta;
    sc.accelerations(x, &acc, Method::kBackSubstitution);
    worst = std::max(worst, std::abs(acc(6) / expected - 1));
  }
  // From a simulated history: theta(t) = 1/2 (tau / I_axis) t^2 (RK4 is exact on a quadratic, so
  // only the hub's reaction shows).
  Eigen::VectorXd x = sc.packHubState(HubState{});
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
  Spacecraft sc(veryHeavyHub());
  Spinner::Params p = unbalancedSpinner();
  p.k = 20;
  sc.add<gen::SpinningBody>(p);
  const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));
  Eigen::VectorXd x = sc.packHubState(HubState{});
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

Spacecraft wheelSpacecraft(const WheelCase& w, Eigen::VectorXd* x) {
  Spacecraft sc(w.hub);
  sc.add<gen::SpinningBody>(w.wheel);
  *x = sc.packHubState(w.state);
  (*x)(offsetOf(sc.stateOffset<gen::SpinningBody>(0))) = w.theta;
  return sc;
}

TEST(ReactionWheel, PrincipalAxisHubSpinsUpOppositeWithScalarClosedForm) {
  const WheelCase w = principalWheel();
  Eigen::VectorXd x;
  const Spacecraft sc = wheelSpacecraft(w, &x);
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
    sc.accelerations(x, &acc, method);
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
  const Spacecraft sc = wheelSpacecraft(w, &x);
  const WheelClosedForm f = wheelClosedForm(w);
  const Vec3 a = w.wheel.dcm_MB.row(2).transpose();
  EXPECT_LT(a.dot(f.omegaDot_B) * w.wheel.motor_torque, 0.0) << "the hub turns against the motor";
  for (const Method method : kAllMethods) {
    Eigen::VectorXd acc;
    sc.accelerations(x, &acc, method);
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
  const Spacecraft sc = wheelSpacecraft(w, &x);
  const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));
  const WheelClosedForm f = wheelClosedForm(w);
  const Diagnostics d0 = sc.diagnostics(x);
  const double Is = w.wheel.I_Sc_S(2, 2);
  double worstRate = 0, worstMomentum = 0, worstCenter = 0;
  IntegratorSettings settings;
  settings.dt = 0.01;
  integrate(sc, Method::kBackSubstitution, settings, 30.0, 10, &x, [&](double t, const Eigen::VectorXd& y) {
    if (t == 0) return true;
    const Vec3 omega = y.segment<3>(9);
    worstRate = std::max({worstRate, (omega - f.omegaDot_B * t).norm() / (f.omegaDot_B.norm() * t),
                          std::abs(y(at + 1) / (f.thetaDDot * t) - 1)});
    const Diagnostics d = sc.diagnostics(y);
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
  const Spacecraft sc = wheelSpacecraft(w, &x);
  double worst = 0;
  IntegratorSettings settings;
  settings.dt = 0.01;
  integrate(sc, Method::kBackSubstitution, settings, 30.0, 10, &x, [&](double t, const Eigen::VectorXd& y) {
    if (t == 0) return true;
    const Diagnostics d = sc.diagnostics(y);
    worst = std::max(worst, d.rotationalAngularMomentum_N.norm() / (std::abs(w.wheel.motor_torque) * t));
    return true;
  });
  std::cout << "reaction wheel spin-up (general mount): |H_C| / (|tau| t) " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(x.segment<3>(9).norm(), 1e-3) << "the hub did spin up";
}

// ---------------------------------------------------------------------------------------------
// Motor power: the motor torque (force) acts on the body and reacts on the hub, so it is internal
// (momenta unchanged) and its power is tau thetaDot (F rhoDot), the rate relative to the hub. With
// a damper the rate loses c qDot^2; the spring's energy is part of E.

struct PowerCheck {
  double eDot, expected, energy;
  Vec3 pDot, hDot, P, H;
};

PowerCheck powerAlongFlow(const Spacecraft& sc, const Eigen::VectorXd& x, double expected) {
  Eigen::VectorXd xDot;
  sc.derivatives(x, &xDot);
  const double h = 1e-4;
  PowerCheck c;
  c.expected = expected;
  c.eDot = rateAlongFlow(x, xDot, h, [&](const Eigen::VectorXd& y) { return sc.diagnostics(y).totalEnergy; });
  c.pDot = rateAlongFlow(x, xDot, h,
                         [&](const Eigen::VectorXd& y) -> Vec3 { return sc.diagnostics(y).linearMomentum_N; });
  c.hDot = rateAlongFlow(x, xDot, h,
                         [&](const Eigen::VectorXd& y) -> Vec3 { return sc.diagnostics(y).angularMomentum_N; });
  const Diagnostics d = sc.diagnostics(x);
  c.energy = d.totalEnergy;
  c.P = d.linearMomentum_N;
  c.H = d.angularMomentum_N;
  return c;
}

// Rounding in the difference quotient is ~1e-16 |Q| / h = 1e-12 |Q|; 1e-8 as in the Balance test.
void expectPower(const PowerCheck& c, const char* what) {
  std::cout << what << ": dE/dt " << c.eDot << " vs " << c.expected << ", error " << c.eDot - c.expected
            << " (|E| " << c.energy << "), |dP/dt| " << c.pDot.norm() << ", |dH/dt| " << c.hDot.norm() << "\n";
  EXPECT_LT(std::abs(c.eDot - c.expected), 1e-8 * (std::abs(c.expected) + std::abs(c.energy))) << what;
  EXPECT_LT(c.pDot.norm(), 1e-8 * c.P.norm()) << what;
  EXPECT_LT(c.hDot.norm(), 1e-8 * c.H.norm()) << what;
}

Eigen::VectorXd movingState(const Spacecraft& sc) {
  HubState s;
  s.r_BN_N = Vec3(1, -2, 0.5);
  s.v_BN_N = Vec3(0.3, -0.1, 0.2);
  s.sigma_BN = Vec3(0.2, 0.1, -0.3);
  s.omega_BN_B = Vec3(0.05, -0.08, 0.1);
  return sc.packHubState(s);
}

TEST(MotorPower, SpinningBodyEnergyRateIsTauTimesRelativeRate) {
  Spinner::Params p = unbalancedSpinner();
  p.motor_torque = 0.8;
  {
    Spacecraft sc(finiteHub());
    sc.add<gen::SpinningBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));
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
    Spacecraft sc(finiteHub());
    sc.add<gen::SpinningBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));
    x(at) = -0.7;
    x(at + 1) = -1.2;
    const double rate = x(at + 1);
    expectPower(powerAlongFlow(sc, x, p.motor_torque * rate - p.c * rate * rate),
                "spinning body, spring and damper");
  }
}

Slider::Params offsetSlider() {
  Slider::Params p;
  p.mass = 12;
  p.I_Sc_B << 2, 0.3, -0.2, 0.3, 3, 0.1, -0.2, 0.1, 2.5;
  p.r_PB_B = Vec3(0.8, -0.5, 0.6);
  p.p_hat_B = Vec3(2, -1, 2) / 3.0;
  p.k = 0;
  p.c = 0;
  p.motor_force = 0;
  return p;
}

TEST(MotorPower, TranslatingBodyEnergyRateIsForceTimesRelativeRate) {
  Slider::Params p = offsetSlider();
  p.motor_force = 5;
  for (const bool loaded : {false, true}) {
    if (loaded) {
      p.k = 40;
      p.c = 3;
    }
    Spacecraft sc(finiteHub());
    sc.add<gen::TranslatingBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.stateOffset<gen::TranslatingBody>(0));
    x(at) = 0.2;
    x(at + 1) = -0.6;
    const double rate = x(at + 1);
    expectPower(powerAlongFlow(sc, x, p.motor_force * rate - p.c * rate * rate),
                loaded ? "translating body, spring and damper" : "translating body, k = c = 0");
  }
}

// ---------------------------------------------------------------------------------------------
// translating_body.

TEST(TranslatingBodyHeavyHub, MotorForceAcceleratesRhoByForceOverMass) {
  Spacecraft sc(veryHeavyHub());
  Slider::Params p = offsetSlider();
  p.motor_force = 3;
  sc.add<gen::TranslatingBody>(p);
  const auto at = offsetOf(sc.stateOffset<gen::TranslatingBody>(0));
  const double expected = p.motor_force / p.mass;
  const double reach = p.r_PB_B.norm() + 1.5;  // farthest the body gets from B below
  const double bound = heavyHubBound(p.mass, p.I_Sc_B.norm() + p.mass * reach * reach);
  double worst = 0;
  for (const double rho : {0.0, 0.5, -1.5}) {
    Eigen::VectorXd x = sc.packHubState(HubState{}), acc;
    x(at) = rho;
    sc.accelerations(x, &acc, Method::kBackSubstitution);
    worst = std::max(worst, std::abs(acc(6) / expected - 1));
  }
  double worstHistory = 0;
  const double duration = 2.0;
  const double scale = 0.5 * expected * duration * duration;
  run(sc, sc.packHubState(HubState{}), duration, [&](double t, const Eigen::VectorXd& y) {
    worstHistory = std::max(worstHistory, std::abs(y(at) - 0.5 * expected * t * t) / scale);
  });
  std::cout << "translating body motor: rho_ddot relative error " << worst << ", history " << worstHistory
            << " (bound " << bound << ")\n";
  EXPECT_LT(worst, bound);
  EXPECT_LT(worstHistory, bound);
}

TEST(TranslatingBodyHeavyHub, SpringOscillatesAtSqrtKOverM) {
  Spacecraft sc(veryHeavyHub());
  Slider::Params p = offsetSlider();
  p.k = 100;
  sc.add<gen::TranslatingBody>(p);
  const auto at = offsetOf(sc.stateOffset<gen::TranslatingBody>(0));
  Eigen::VectorXd x = sc.packHubState(HubState{});
  x(at) = 0.1;
  std::vector<double> t, rho;
  run(sc, x, 20.0, [&](double time, const Eigen::VectorXd& y) {
    t.push_back(time);
    rho.push_back(y(at));
  });
  const double expected = std::sqrt(p.k / p.mass);
  const double measured = measuredFrequency(t, rho);
  std::cout << "translating body spring: measured " << measured << " rad/s, relative error "
            << measured / expected - 1 << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
}

// A body that translates without rotating relative to B has angular momentum I_Sc omega about its
// own centre of mass, exactly as if I_Sc were rigidly part of the hub: a translating body (m, I_Sc_B)
// on a hub with I_Bc_B is the same system as a point mass m (linear_spring_mass_damper) on a hub
// with I_Bc_B + I_Sc_B. Checked on a free, spinning hub with the body off its centre of mass.
struct SliderVsSlosh {
  Eigen::VectorXd slider, slosh, sloshOnAugmentedHub;
};

SliderVsSlosh compareSliderWithSlosh(const Mat3& I_Sc_B) {
  const HubParams hub = finiteHub();
  Slider::Params p = offsetSlider();
  p.I_Sc_B = I_Sc_B;
  p.k = 40;
  p.c = 2;
  Slosh::Params q;
  q.mass = p.mass;
  q.k = p.k;
  q.c = p.c;
  q.r_PB_B = p.r_PB_B;
  q.p_hat_B = p.p_hat_B;
  HubParams augmented = hub;
  augmented.I_Bc_B += I_Sc_B;

  HubState s;
  s.r_BN_N = Vec3(2, 1, -1);
  s.v_BN_N = Vec3(0.1, 0.2, -0.1);
  s.sigma_BN = Vec3(-0.2, 0.3, 0.1);
  s.omega_BN_B = Vec3(0.3, -0.5, 0.8);
  const double rho = 0.3, rhoDot = -0.4;
  SliderVsSlosh r;
  const auto accelerations = [&](const Spacecraft& sc, std::size_t offset) {
    Eigen::VectorXd x = sc.packHubState(s), acc;
    x(offsetOf(offset)) = rho;
    x(offsetOf(offset) + 1) = rhoDot;
    sc.accelerations(x, &acc, Method::kBackSubstitution);
    return acc;
  };
  Spacecraft a(hub);
  a.add<gen::TranslatingBody>(p);
  r.slider = accelerations(a, a.stateOffset<gen::TranslatingBody>(0));
  Spacecraft b(hub);
  b.add<gen::LinearSpringMassDamper>(q);
  r.slosh = accelerations(b, b.stateOffset<gen::LinearSpringMassDamper>(0));
  Spacecraft c(augmented);
  c.add<gen::LinearSpringMassDamper>(q);
  r.sloshOnAugmentedHub = accelerations(c, c.stateOffset<gen::LinearSpringMassDamper>(0));
  return r;
}

TEST(TranslatingBodyInertia, EqualsAPointMassWithItsInertiaAddedToTheHub) {
  const SliderVsSlosh r = compareSliderWithSlosh(offsetSlider().I_Sc_B);
  const double exact = (r.slider - r.sloshOnAugmentedHub).norm() / r.slider.norm();
  const double omegaDotShift = (r.slider.segment<3>(3) - r.slosh.segment<3>(3)).norm() / r.slider.segment<3>(3).norm();
  std::cout << "translating body vs point mass on hub + I_Sc_B: relative difference " << exact
            << "; vs point mass on the bare hub: omegaDot differs by " << omegaDotShift << " (relative)\n";
  // Same equations of motion: only round-off may differ.
  EXPECT_LT(exact, 1e-12);
  // And the inertia does matter (I_Sc_B ~ 2-3 kg m^2 against a hub of 600-900 kg m^2 spinning at ~1 rad/s).
  EXPECT_GT(omegaDotShift, 1e-3);
}

TEST(TranslatingBodyInertia, TinyInertiaIsAPointMass) {
  const Mat3 tiny = 1e-9 * Vec3(1, 1.5, 2).asDiagonal();
  const SliderVsSlosh r = compareSliderWithSlosh(tiny);
  const double difference = (r.slider - r.slosh).norm() / r.slider.norm();
  std::cout << "translating body with I_Sc_B ~ 1e-9: relative difference from the point mass " << difference << "\n";
  // The inertia shifts the hub's by 2e-9 / 600 ~ 3e-12 relative; round-off is ~1e-13.
  EXPECT_LT(difference, 1e-10);
}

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

Dual::Params chain() {
  Dual::Params p;
  p.mass1 = 20;
  p.I_S1c_S1 << 8, 0.5, -0.3, 0.5, 6, 0.2, -0.3, 0.2, 13;  // products on purpose: only (1, 1) matters
  p.d1 = 0.9;
  p.l1 = 2.0;
  p.k1 = 80;
  p.c1 = 0;
  p.mass2 = 12;
  p.I_S2c_S2 << 5, -0.2, 0.1, -0.2, 4, 0.3, 0.1, 0.3, 8.5;
  p.d2 = 1.1;
  p.k2 = 30;
  p.c2 = 0;
  p.r_H1B_B = Vec3(0.5, -0.3, 1.0);
  p.dcm_H1B = Eigen::AngleAxisd(0.7, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  return p;
}

TEST(DualHingedHeavyHub, NormalModesMatchTheLinearizedChain) {
  Spacecraft sc(veryHeavyHub());
  const Dual::Params p = chain();
  sc.add<gen::DualHingedRigidBody>(p);
  const auto at = offsetOf(sc.stateOffset<gen::DualHingedRigidBody>(0));
  const Eigen::Matrix2d M = chainMassMatrix(p);
  const Eigen::Matrix2d K = Eigen::Vector2d(p.k1, p.k2).asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(K, M);
  ASSERT_EQ(modes.info(), Eigen::Success);
  for (int mode = 0; mode < 2; ++mode) {
    const double expected = std::sqrt(modes.eigenvalues()(mode));
    const Eigen::Vector2d v = modes.eigenvectors().col(mode);  // M-normalized
    // Amplitude 1e-4 rad: the nonlinear frequency shift is O(1e-8).
    const Eigen::Vector2d q0 = 1e-4 * v / v.cwiseAbs().maxCoeff();
    Eigen::VectorXd x = sc.packHubState(HubState{});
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
  Spacecraft sc(veryHeavyHub());
  const Dual::Params p = chainWithNegligibleSecondPanel();
  sc.add<gen::DualHingedRigidBody>(p);
  const auto at = offsetOf(sc.stateOffset<gen::DualHingedRigidBody>(0));
  Eigen::VectorXd x = sc.packHubState(HubState{});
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
  Spacecraft dual(finiteHub());
  dual.add<gen::DualHingedRigidBody>(p);
  Eigen::VectorXd x = dual.packHubState(s), accDual;
  const auto at = offsetOf(dual.stateOffset<gen::DualHingedRigidBody>(0));
  x(at) = theta1;
  x(at + 1) = -0.8;  // theta2
  x(at + 2) = theta1Dot;
  x(at + 3) = 0.5;   // theta2Dot
  dual.accelerations(x, &accDual, Method::kBackSubstitution);

  Spacecraft single(finiteHub());
  single.add<gen::HingedRigidBody>(firstPanelOf(p));
  Eigen::VectorXd y = single.packHubState(s), accSingle;
  const auto ps = offsetOf(single.stateOffset<gen::HingedRigidBody>(0));
  y(ps) = theta1;
  y(ps + 1) = theta1Dot;
  single.accelerations(y, &accSingle, Method::kBackSubstitution);

  const double difference = (accDual.head<7>() - accSingle.head<7>()).norm() / accSingle.head<7>().norm();
  std::cout << "dual hinged, negligible panel 2, free hub: relative difference from a hinged panel "
            << difference << "\n";
  // Panel 2's loads on the rest scale with its 1e-9 mass, inertia and spring.
  EXPECT_LT(difference, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// Kinematics: mass, centre of mass, momenta and energy of each type, at large angles and rates,
// computed here from docs/effector-types.md and compared with Spacecraft::diagnostics (which the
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

void expectDiagnostics(const Spacecraft& sc, const Eigen::VectorXd& x, const HandSums& hand, const char* what) {
  const Diagnostics d = sc.diagnostics(x);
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
  Spacecraft sc(hub);
  sc.add<gen::SpinningBody>(p);
  const HubState s = kinematicsHubState();
  const double theta = 2.2, thetaDot = 1.7;
  Eigen::VectorXd x = sc.packHubState(s);
  const auto at = offsetOf(sc.stateOffset<gen::SpinningBody>(0));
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
  Spacecraft sc(hub);
  sc.add<gen::TranslatingBody>(p);
  const HubState s = kinematicsHubState();
  const double rho = -0.7, rhoDot = 0.9;
  Eigen::VectorXd x = sc.packHubState(s);
  const auto at = offsetOf(sc.stateOffset<gen::TranslatingBody>(0));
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
  Spacecraft sc(hub);
  sc.add<gen::DualHingedRigidBody>(p);
  const HubState s = kinematicsHubState();
  const double t1 = 0.9, t2 = -1.4, t1Dot = 0.6, t2Dot = -1.1;
  Eigen::VectorXd x = sc.packHubState(s);
  const auto at = offsetOf(sc.stateOffset<gen::DualHingedRigidBody>(0));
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
