// Closed-form solutions: torque-free hub, oscillation frequencies on a very heavy hub, and where
// gravity acts. These use the first two effector types (docs/effector-types.md) by name.
#include <gtest/gtest.h>

#include <backsub/integrators.h>
#include <backsub/mrp.h>
#include <backsub/methods.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"
#include "random_system.h"

namespace backsub {
namespace {

using Panel = gen::HingedRigidBody<double>;
using Slosh = gen::LinearSpringMassDamper<double>;

HubParams axisymmetricHub() {
  HubParams hub;
  hub.mass = 750;
  hub.r_BcB_B = Vec3(0.1, -0.2, 0.3);  // B off the center of mass makes B's motion nontrivial
  hub.I_Bc_B = Vec3(600, 600, 900).asDiagonal();
  return hub;
}

// Euler's equations for I = diag(I1, I1, I3): omega3 is constant and (omega1 + i omega2) turns
// at lambda = (I3 - I1) / I1 omega3.
TEST(TorqueFreeHub, AxisymmetricPrecessionMatchesClosedForm) {
  const Model sc(axisymmetricHub());
  HubState s;
  s.r_BN_N = Vec3(1, 2, 3);
  s.v_BN_N = Vec3(0.1, -0.2, 0.05);
  s.sigma_BN = Vec3(0.1, 0.2, -0.3);
  s.omega_BN_B = Vec3(0.3, -0.1, 0.5);
  Eigen::VectorXd x = sc.layout().pack(s);
  const Diagnostics d0 = diagnostics(sc, x);
  const double lambda = (900.0 - 600.0) / 600.0 * s.omega_BN_B(2);
  double worstRate = 0, worstMomentum = 0, worstCenter = 0;
  IntegratorSettings settings;
  settings.dt = 1e-3;
  integrate(sc, Method::kBackSubstitution, settings, 20.0, 100, &x,
            [&](double t, const Eigen::VectorXd& y) {
              const double c = std::cos(lambda * t), sn = std::sin(lambda * t);
              const Vec3 expected(s.omega_BN_B(0) * c - s.omega_BN_B(1) * sn,
                                  s.omega_BN_B(0) * sn + s.omega_BN_B(1) * c, s.omega_BN_B(2));
              worstRate = std::max(worstRate, (y.segment<3>(StateLayout::kRate) - expected).norm() / expected.norm());
              const Diagnostics d = diagnostics(sc, y);
              worstMomentum = std::max(worstMomentum, (d.angularMomentum_N - d0.angularMomentum_N).norm() /
                                                          d0.angularMomentum_N.norm());
              // The center of mass coasts.
              worstCenter = std::max(worstCenter, (d.r_CN_N - d0.r_CN_N - t * d0.v_CN_N).norm());
              return true;
            });
  std::cout << "axisymmetric hub: rate error " << worstRate << ", momentum drift " << worstMomentum
            << ", center of mass " << worstCenter << " m\n";
  EXPECT_LT(worstRate, 1e-10);
  EXPECT_LT(worstMomentum, 1e-10);
  EXPECT_LT(worstCenter, 1e-10);
}

TEST(TorqueFreeHub, PrincipalAxisSpinKeepsItsRate) {
  HubParams hub = axisymmetricHub();
  hub.I_Bc_B = Vec3(900, 800, 600).asDiagonal();
  const Model sc(hub);
  HubState s;
  s.sigma_BN = Vec3(0.3, -0.1, 0.2);
  s.omega_BN_B = Vec3(0, 0.7, 0);  // the intermediate axis: unstable, so errors would grow
  Eigen::VectorXd x = sc.layout().pack(s);
  IntegratorSettings settings;
  settings.dt = 0.001;
  integrate(sc, Method::kBackSubstitution, settings, 10.0, 1000, &x, nullptr);
  EXPECT_LT((x.segment<3>(StateLayout::kRate) - s.omega_BN_B).norm(), 1e-12);
}

using analytic_support::measuredFrequency;
using analytic_support::run;

HubParams veryHeavyHub() {
  HubParams hub;
  hub.mass = 1e9;
  hub.r_BcB_B = Vec3(0.2, 0.1, -0.1);
  hub.I_Bc_B = Vec3(1e12, 1.2e12, 0.9e12).asDiagonal();
  return hub;
}

TEST(HeavyHub, SloshParticleOscillatesAtSqrtKOverM) {
  Model sc(veryHeavyHub());
  Slosh::Params p;
  p.mass = 10;
  p.k = 100;
  p.c = 0;
  p.r_PB_B = Vec3(0.5, 0.2, -0.3);
  p.p_hat_B = Vec3(1, 2, 2) / 3.0;
  sc.add<gen::LinearSpringMassDamper>(p);
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  const auto offset = static_cast<Eigen::Index>(sc.layout().coordinates<gen::LinearSpringMassDamper>(0));
  x(offset) = 0.1;
  std::vector<double> t, rho;
  run(sc, x, 20.0, [&](double time, const Eigen::VectorXd& y) {
    t.push_back(time);
    rho.push_back(y(offset));
  });
  const double expected = std::sqrt(p.k / p.mass);
  const double measured = measuredFrequency(t, rho);
  std::cout << "slosh: measured " << measured << " rad/s, relative error " << measured / expected - 1 << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
}

TEST(HeavyHub, PanelOscillatesAtSqrtKOverHingeInertia) {
  Model sc(veryHeavyHub());
  Panel::Params p;
  p.mass = 50;
  // Products of inertia on purpose: only the hinge-axis moment I_Sc_S(1, 1) may matter.
  p.I_Sc_S << 60, 5, -3, 5, 40, 4, -3, 4, 70;
  p.d = 1.2;
  p.k = 100;
  p.c = 0;
  p.r_HB_B = Vec3(0.5, -0.3, 1.0);
  p.dcm_HB = Eigen::AngleAxisd(0.7, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  sc.add<gen::HingedRigidBody>(p);
  Eigen::VectorXd x = sc.layout().pack(HubState{});
  const auto offset = static_cast<Eigen::Index>(sc.layout().coordinates<gen::HingedRigidBody>(0));
  x(offset) = 0.05;
  std::vector<double> t, theta;
  run(sc, x, 40.0, [&](double time, const Eigen::VectorXd& y) {
    t.push_back(time);
    theta.push_back(y(offset));
  });
  const double expected = std::sqrt(p.k / (p.I_Sc_S(1, 1) + p.mass * p.d * p.d));
  const double measured = measuredFrequency(t, theta);
  std::cout << "panel: measured " << measured << " rad/s, relative error " << measured / expected - 1 << "\n";
  EXPECT_NEAR(measured / expected, 1.0, 1e-4);
}

// Gravity is evaluated once at the system center of mass, computed here from the documented geometry (docs/effector-types.md),
// and only shifts the hub's translational acceleration.
TEST(Gravity, ActsUniformlyAtTheSystemCenterOfMass) {
  HubParams hub = axisymmetricHub();
  Model sc(hub);
  Slosh::Params slosh;
  slosh.mass = 40;
  slosh.k = 20;
  slosh.c = 1;
  slosh.r_PB_B = Vec3(1.0, 0.5, -0.5);
  slosh.p_hat_B = Vec3(0, 0.6, 0.8);
  sc.add<gen::LinearSpringMassDamper>(slosh);
  Panel::Params panel;
  panel.mass = 60;
  panel.I_Sc_S = Vec3(50, 30, 70).asDiagonal();
  panel.d = 1.5;
  panel.k = 80;
  panel.c = 2;
  panel.r_HB_B = Vec3(0, 1, 0.5);
  panel.dcm_HB = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  sc.add<gen::HingedRigidBody>(panel);

  HubState s;
  s.r_BN_N = Vec3(6800e3, -1200e3, 500e3);
  s.v_BN_N = Vec3(100, 7000, 30);
  s.sigma_BN = Vec3(0.2, -0.4, 0.1);
  s.omega_BN_B = Vec3(0.05, 0.1, -0.2);
  Eigen::VectorXd x = sc.layout().pack(s);
  const auto panelAt = static_cast<Eigen::Index>(sc.layout().coordinates<gen::HingedRigidBody>(0));
  const auto sloshAt = static_cast<Eigen::Index>(sc.layout().coordinates<gen::LinearSpringMassDamper>(0));
  const double theta = 0.3, rho = -0.2;
  x(panelAt) = theta;
  x(panelAt + 1) = 0.1;
  x(sloshAt) = rho;
  x(sloshAt + 1) = -0.05;

  // docs/effector-types.md: r_ScB = r_HB - d s1 with s1 the first row of dcm_SB = dcm_SH dcm_HB.
  Mat3 dcm_SH;
  dcm_SH << std::cos(theta), 0, -std::sin(theta), 0, 1, 0, std::sin(theta), 0, std::cos(theta);
  const Vec3 s1_B = (dcm_SH * panel.dcm_HB).row(0).transpose();
  const Vec3 r_ScB_B = panel.r_HB_B - panel.d * s1_B;
  const Vec3 r_PcB_B = slosh.r_PB_B + rho * slosh.p_hat_B;
  const double mass = hub.mass + panel.mass + slosh.mass;
  const Vec3 c_B = (hub.mass * hub.r_BcB_B + panel.mass * r_ScB_B + slosh.mass * r_PcB_B) / mass;
  const Mat3 dcm_NB = dcmFromMrp(s.sigma_BN).transpose();
  const Vec3 r_CN_N = s.r_BN_N + dcm_NB * c_B;
  const double mu = 3.986004415e14;
  const Vec3 g_N = -mu / std::pow(r_CN_N.norm(), 3) * r_CN_N;

  EXPECT_LT((diagnostics(sc, x).r_CN_N - r_CN_N).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(diagnostics(sc, x).mass, mass);

  Eigen::VectorXd without, with;
  without = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
  sc.setGravity(mu);
  for (const Method method : {Method::kBackSubstitution, Method::kHouseholderQR}) {
    with = Evaluator(sc, method).accelerations(x);
    EXPECT_LT((with.head<3>() - without.head<3>() - g_N).norm(), 1e-12 * g_N.norm()) << methodName(method);
    EXPECT_LT((with.tail(with.size() - 3) - without.tail(without.size() - 3)).norm(),
              1e-12 * without.norm())
        << methodName(method);
  }
}

}  // namespace
}  // namespace backsub
