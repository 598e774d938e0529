// Helpers shared by the closed-form checks of the newer effector types
// (test_analytic_spinning_body.cpp, test_analytic_translating_body.cpp,
// test_analytic_dual_hinged_rigid_body.cpp, test_analytic_kinematics.cpp,
// test_analytic_hinged_rigid_body_chain.cpp, test_analytic_spherical_pendulum.cpp,
// test_analytic_spinning_body_two_dof.cpp, test_analytic_vscmg.cpp): the hubs, the reference
// bodies, the RK4 run, frequency measurement and the motor-power check.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <backsub/backsub.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace backsub {
namespace analytic_support {

using Spinner = gen::SpinningBody<double>;
using Slider = gen::TranslatingBody<double>;
using Dual = gen::DualHingedRigidBody<double>;

inline HubParams veryHeavyHub() {
  HubParams hub;
  hub.mass = 1e9;
  hub.r_BcB_B = Vec3(0.2, 0.1, -0.1);
  hub.I_Bc_B = Vec3(1e9, 1.2e9, 0.9e9).asDiagonal();
  return hub;
}

// The default scenario's hub, with products of inertia.
inline HubParams finiteHub() {
  HubParams hub;
  hub.mass = 750;
  hub.r_BcB_B = Vec3(0.05, -0.02, 0.1);
  hub.I_Bc_B << 900, 12, -8, 12, 800, 15, -8, 15, 600;
  return hub;
}

// A relative error bound for a body on veryHeavyHub(): the hub's reaction changes the body's
// accelerations by about (body mass / hub mass + body inertia (incl. offsets) / hub inertia); ten
// times that. Anything the model gets wrong (an inertia term, a sign) is O(1).
inline double heavyHubBound(double bodyMass, double bodyInertia) {
  const HubParams hub = veryHeavyHub();
  return 10 * (bodyMass / hub.mass + bodyInertia / hub.I_Bc_B.diagonal().minCoeff());
}

// Zero crossings of a time history, linearly interpolated; returns the mean angular frequency.
inline double measuredFrequency(const std::vector<double>& t, const std::vector<double>& q) {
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
void run(const Model& sc, Eigen::VectorXd x, double duration, Record record) {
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

inline Eigen::Index offsetOf(std::size_t offset) { return static_cast<Eigen::Index>(offset); }

// A spinning body with every feature on: centre of mass off the axis, products of inertia, a
// tilted mount away from B.
inline Spinner::Params unbalancedSpinner() {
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

// ---------------------------------------------------------------------------------------------
// Motor power: the motor torque (force) acts on the body and reacts on the hub, so it is internal
// (momenta unchanged) and its power is tau thetaDot (F rhoDot), the rate relative to the hub. With
// a damper the rate loses c qDot^2; the spring's energy is part of E.

struct PowerCheck {
  double eDot, expected, energy;
  Vec3 pDot, hDot, P, H;
};

inline PowerCheck powerAlongFlow(const Model& sc, const Eigen::VectorXd& x, double expected) {
  Eigen::VectorXd xDot;
  Evaluator(sc).derivatives(x, &xDot);
  const double h = 1e-4;
  PowerCheck c;
  c.expected = expected;
  c.eDot = rateAlongFlow(x, xDot, h, [&](const Eigen::VectorXd& y) { return diagnostics(sc, y).totalEnergy; });
  c.pDot = rateAlongFlow(x, xDot, h,
                         [&](const Eigen::VectorXd& y) -> Vec3 { return diagnostics(sc, y).linearMomentum_N; });
  c.hDot = rateAlongFlow(x, xDot, h,
                         [&](const Eigen::VectorXd& y) -> Vec3 { return diagnostics(sc, y).angularMomentum_N; });
  const Diagnostics d = diagnostics(sc, x);
  c.energy = d.totalEnergy;
  c.P = d.linearMomentum_N;
  c.H = d.angularMomentum_N;
  return c;
}

// Rounding in the difference quotient is ~1e-16 |Q| / h = 1e-12 |Q|; 1e-8 as in the Balance test.
inline void expectPower(const PowerCheck& c, const char* what) {
  std::cout << what << ": dE/dt " << c.eDot << " vs " << c.expected << ", error " << c.eDot - c.expected
            << " (|E| " << c.energy << "), |dP/dt| " << c.pDot.norm() << ", |dH/dt| " << c.hDot.norm() << "\n";
  EXPECT_LT(std::abs(c.eDot - c.expected), 1e-8 * (std::abs(c.expected) + std::abs(c.energy))) << what;
  EXPECT_LT(c.pDot.norm(), 1e-8 * c.P.norm()) << what;
  EXPECT_LT(c.hDot.norm(), 1e-8 * c.H.norm()) << what;
}

inline Eigen::VectorXd movingState(const Model& sc) {
  HubState s;
  s.r_BN_N = Vec3(1, -2, 0.5);
  s.v_BN_N = Vec3(0.3, -0.1, 0.2);
  s.sigma_BN = Vec3(0.2, 0.1, -0.3);
  s.omega_BN_B = Vec3(0.05, -0.08, 0.1);
  return sc.layout().pack(s);
}

inline Slider::Params offsetSlider() {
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

// The dual_hinged_rigid_body chain of test_analytic_dual_hinged_rigid_body.cpp.
inline Dual::Params chain() {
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

}  // namespace analytic_support
}  // namespace backsub
