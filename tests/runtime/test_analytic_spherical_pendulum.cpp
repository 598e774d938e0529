// Closed-form checks of spherical_pendulum against docs/effector-types.md: the documented angles
// (position, relative velocity, the 2 x 2 mass block and its singularity), the swing frequency
// sqrt(a / l) under a steady acceleration, the damping's decay rate c / (2 m) (the moment arm enters
// squared, like the pendulum's inertia, so it does not depend on l) and its power -c |r'|^2 in any
// motion. Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <backsub/integrators.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"

namespace backsub {
namespace {

using namespace analytic_support;
using Pendulum = gen::SphericalPendulum<double>;

Pendulum::Params slosh(double l, double c) {
  Pendulum::Params p;
  p.mass = 10;
  p.l = l;
  p.c = c;
  p.r_PB_B = Vec3(0.3, -0.2, 0.4);
  p.dcm_PB = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  return p;
}

// The documented geometry: the mass relative to P, in P components, and its rate.
Vec3 rodP(double l, double phi, double theta) {
  return -l * Vec3(std::sin(theta), -std::sin(phi) * std::cos(theta), std::cos(phi) * std::cos(theta));
}
Vec3 rodRateP(double l, double phi, double theta, double phiDot, double thetaDot) {
  const Vec3 dPhi = -l * Vec3(0, -std::cos(phi) * std::cos(theta), -std::sin(phi) * std::cos(theta));
  const Vec3 dTheta = -l * Vec3(std::cos(theta), std::sin(phi) * std::sin(theta), -std::cos(phi) * std::sin(theta));
  return dPhi * phiDot + dTheta * thetaDot;
}

TEST(SphericalPendulum, DocumentedAnglesPositionRateAndMassBlock) {
  const Pendulum::Params p = slosh(0.8, 0);
  const Mat3 dcm_BP = p.dcm_PB.transpose();
  double worstPosition = 0, worstRate = 0, worstBlock = 0;
  for (const auto& [phi, theta, phiDot, thetaDot] :
       std::vector<std::array<double, 4>>{{0, 0, 0.3, -0.2}, {0.7, -0.4, -0.5, 0.8}, {-2.5, 1.2, 1.1, 0.4}}) {
    Pendulum::Coords q(phi, theta), qDot(phiDot, thetaDot);
    gen::MassProperties<double> mp;
    Pendulum::massProperties(p, q, qDot, &mp);
    const Vec3 r = p.r_PB_B + dcm_BP * rodP(p.l, phi, theta);
    const Vec3 rPrime = dcm_BP * rodRateP(p.l, phi, theta, phiDot, thetaDot);
    worstPosition = std::max(worstPosition, (mp.firstMoment_B / p.mass - r).norm() / r.norm());
    worstRate = std::max(worstRate, (mp.firstMomentPrime_B / p.mass - rPrime).norm() / rPrime.norm());
    // With the hub at rest, the coordinates' block is m l^2 diag(cos^2 theta, 1).
    gen::KaneTerms<double, 2> k;
    Pendulum::kaneTerms(p, q, qDot, Vec3::Zero(), &k);
    Eigen::Matrix2d expected = Eigen::Vector2d(std::cos(theta) * std::cos(theta), 1).asDiagonal();
    expected *= p.mass * p.l * p.l;
    worstBlock = std::max(worstBlock, (k.M_qq - expected).norm() / expected.norm());
  }
  std::cout << "spherical pendulum geometry: position " << worstPosition << ", rate " << worstRate
            << ", mass block " << worstBlock << " (relative errors)\n";
  EXPECT_LT(worstPosition, 1e-14);
  EXPECT_LT(worstRate, 1e-14);
  EXPECT_LT(worstBlock, 1e-14);
  // At rest the rod hangs along -p3.
  gen::MassProperties<double> mp;
  Pendulum::massProperties(p, Pendulum::Coords::Zero(), Pendulum::Coords::Zero(), &mp);
  EXPECT_LT((mp.firstMoment_B / p.mass - (p.r_PB_B - p.l * p.dcm_PB.row(2).transpose())).norm(), 1e-15);
  // The singularity: at theta = pi/2 the phi column of the block vanishes.
  gen::KaneTerms<double, 2> k;
  Pendulum::kaneTerms(p, Pendulum::Coords(0.4, M_PI / 2), Pendulum::Coords::Zero(), Vec3::Zero(), &k);
  EXPECT_LT(std::abs(k.M_qq.determinant()), 1e-28 * std::pow(p.mass * p.l * p.l, 2));
}

// ---------------------------------------------------------------------------------------------
// On a very heavy hub pushed by a constant external force: every body's acceleration is a = F / m_total
// along the force, so in the hub frame the pendulum sees a uniform field -a and swings about -p3
// (the force is along p3) like a plane pendulum, omega = sqrt(a / l), in either angle. The force acts
// at B and the pivot sits on its line of action (r_PB_B along p3), so at rest the system's centre of
// mass is on it too and the hub is not turned.

struct Pushed {
  Model sc;
  double a;
};

Pushed pushedPendulum(const Pendulum::Params& pendulum, double a) {
  HubParams hub;
  hub.mass = 1e9;
  hub.r_BcB_B = Vec3::Zero();
  hub.I_Bc_B = Vec3(1e9, 1.2e9, 0.9e9).asDiagonal();
  Pushed out{Model(hub), a};
  Pendulum::Params p = pendulum;
  const Vec3 p3 = p.dcm_PB.row(2).transpose();
  p.r_PB_B = 0.4 * p3;
  out.sc.add<gen::SphericalPendulum>(p);
  out.sc.setExternalLoads((hub.mass + p.mass) * a * p3, Vec3::Zero());
  return out;
}

TEST(SphericalPendulumPushed, SwingsAtSqrtAOverLInEitherAngle) {
  for (const double l : {0.5, 2.0}) {
    const double a = 2.0;
    const Pushed pushed = pushedPendulum(slosh(l, 0), a);
    const Model& sc = pushed.sc;
    const auto at = offsetOf(sc.layout().coordinates<gen::SphericalPendulum>(0));
    const double expected = std::sqrt(a / l);
    for (int angle = 0; angle < 2; ++angle) {
      Eigen::VectorXd x = sc.layout().pack(HubState{});
      x(at + angle) = 0.01;  // the nonlinear shift is theta0^2 / 16, ~6e-6
      std::vector<double> t, q;
      run(sc, x, 10 * 2 * M_PI / expected, [&](double time, const Eigen::VectorXd& y) {
        t.push_back(time);
        q.push_back(y(at + angle));
      });
      const double measured = measuredFrequency(t, q);
      std::cout << "pushed pendulum, l = " << l << ", " << (angle == 0 ? "phi" : "theta") << ": expected "
                << expected << " rad/s, measured " << measured << ", relative error " << measured / expected - 1
                << "\n";
      EXPECT_NEAR(measured / expected, 1.0, 1e-4) << "l " << l << " angle " << angle;
    }
  }
}

// Peaks of a sampled history, each refined by the parabola through it and its neighbours.
struct Peak {
  double t, value;
};
std::vector<Peak> peaks(const std::vector<double>& t, const std::vector<double>& q) {
  std::vector<Peak> out;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    if (q[i] > q[i - 1] && q[i] >= q[i + 1] && q[i] > 0) {
      const double a = 0.5 * (q[i - 1] - 2 * q[i] + q[i + 1]);
      const double b = 0.5 * (q[i + 1] - q[i - 1]);
      const double s = -b / (2 * a);  // offset in samples
      out.push_back({t[i] + s * (t[i + 1] - t[i]), q[i] + b * s + a * s * s});
    }
  }
  return out;
}

// Linearized with damping: m l^2 qDDot + c l^2 qDot + m a l q = 0, so qDDot + (c / m) qDot +
// (a / l) q = 0: the amplitude decays as exp(-c t / (2 m)) whatever l. A damper without the moment
// arm (a force summed as a torque) would not dissipate at all; one with the arm once, c l, would
// decay at c / (2 m l).
TEST(SphericalPendulumPushed, DampingDecaysAtCOverTwoMWhateverTheLength) {
  for (const double l : {0.5, 2.0}) {
    const double a = 2.0, c = 2.0;
    const Pendulum::Params p = slosh(l, c);
    const Pushed pushed = pushedPendulum(p, a);
    const Model& sc = pushed.sc;
    const auto at = offsetOf(sc.layout().coordinates<gen::SphericalPendulum>(0));
    for (int angle = 0; angle < 2; ++angle) {
      Eigen::VectorXd x = sc.layout().pack(HubState{});
      x(at + angle) = 0.01;
      std::vector<double> t, q;
      run(sc, x, 20.0, [&](double time, const Eigen::VectorXd& y) {
        t.push_back(time);
        q.push_back(y(at + angle));
      });
      const std::vector<Peak> found = peaks(t, q);
      ASSERT_GE(found.size(), 3u);
      const double measured = std::log(found.front().value / found.back().value) /
                              (found.back().t - found.front().t);
      const double expected = c / (2 * p.mass);
      std::cout << "damped pendulum, l = " << l << ", " << (angle == 0 ? "phi" : "theta")
                << ": decay rate " << measured << " 1/s, expected c / (2 m) = " << expected
                << ", relative error " << measured / expected - 1 << " (" << found.size() << " peaks)\n";
      EXPECT_NEAR(measured / expected, 1.0, 1e-3) << "l " << l << " angle " << angle;
    }
  }
}

// In any motion (a tumbling, translating hub, large angles and rates, no applied load) the energy
// falls at exactly c |r'|^2, r' the mass's velocity relative to the hub from the documented
// geometry, and the momenta stay (the damping torque is internal: its reaction is on the hub).
TEST(SphericalPendulum, DampingPowerIsMinusCTimesRelativeSpeedSquared) {
  const Pendulum::Params p = slosh(0.9, 3.5);
  Model sc(finiteHub());
  sc.add<gen::SphericalPendulum>(p);
  for (const auto& [phi, theta, phiDot, thetaDot] :
       std::vector<std::array<double, 4>>{{0.4, -0.3, 0.9, -0.6}, {-1.9, 1.1, -0.3, 1.4}}) {
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::SphericalPendulum>(0));
    x(at) = phi;
    x(at + 1) = theta;
    x(at + 2) = phiDot;
    x(at + 3) = thetaDot;
    const double relativeSpeed = rodRateP(p.l, phi, theta, phiDot, thetaDot).norm();
    const PowerCheck check = powerAlongFlow(sc, x, -p.c * relativeSpeed * relativeSpeed);
    expectPower(check, "spherical pendulum damping");
    EXPECT_GT(std::abs(check.expected), 1e5 * 1e-8 * (std::abs(check.expected) + std::abs(check.energy)));
  }
}

}  // namespace
}  // namespace backsub
