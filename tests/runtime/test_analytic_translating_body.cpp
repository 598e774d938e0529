// Closed-form checks of translating_body against the conventions of docs/effector-types.md: motor
// force and its power, spring frequency, its rotational inertia. Shared helpers: analytic_support.h.
#include <gtest/gtest.h>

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
using Slosh = gen::LinearSpringMassDamper<double>;

// ---------------------------------------------------------------------------------------------
// Motor power (see powerAlongFlow in analytic_support.h).

TEST(MotorPower, TranslatingBodyEnergyRateIsForceTimesRelativeRate) {
  Slider::Params p = offsetSlider();
  p.motor_force = 5;
  for (const bool loaded : {false, true}) {
    if (loaded) {
      p.k = 40;
      p.c = 3;
    }
    Model sc(finiteHub());
    sc.add<gen::TranslatingBody>(p);
    Eigen::VectorXd x = movingState(sc);
    const auto at = offsetOf(sc.layout().coordinates<gen::TranslatingBody>(0));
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
  Model sc(veryHeavyHub());
  Slider::Params p = offsetSlider();
  p.motor_force = 3;
  sc.add<gen::TranslatingBody>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::TranslatingBody>(0));
  const double expected = p.motor_force / p.mass;
  const double reach = p.r_PB_B.norm() + 1.5;  // farthest the body gets from B below
  const double bound = heavyHubBound(p.mass, p.I_Sc_B.norm() + p.mass * reach * reach);
  double worst = 0;
  for (const double rho : {0.0, 0.5, -1.5}) {
    Eigen::VectorXd x = sc.layout().pack(HubState{}), acc;
    x(at) = rho;
    acc = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
    worst = std::max(worst, std::abs(acc(6) / expected - 1));
  }
  double worstHistory = 0;
  const double duration = 2.0;
  const double scale = 0.5 * expected * duration * duration;
  run(sc, sc.layout().pack(HubState{}), duration, [&](double t, const Eigen::VectorXd& y) {
    worstHistory = std::max(worstHistory, std::abs(y(at) - 0.5 * expected * t * t) / scale);
  });
  std::cout << "translating body motor: rho_ddot relative error " << worst << ", history " << worstHistory
            << " (bound " << bound << ")\n";
  EXPECT_LT(worst, bound);
  EXPECT_LT(worstHistory, bound);
}

TEST(TranslatingBodyHeavyHub, SpringOscillatesAtSqrtKOverM) {
  Model sc(veryHeavyHub());
  Slider::Params p = offsetSlider();
  p.k = 100;
  sc.add<gen::TranslatingBody>(p);
  const auto at = offsetOf(sc.layout().coordinates<gen::TranslatingBody>(0));
  Eigen::VectorXd x = sc.layout().pack(HubState{});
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
  const auto accelerations = [&](const Model& sc, std::size_t offset) {
    Eigen::VectorXd x = sc.layout().pack(s), acc;
    x(offsetOf(offset)) = rho;
    x(offsetOf(offset) + 1) = rhoDot;
    acc = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
    return acc;
  };
  Model a(hub);
  a.add<gen::TranslatingBody>(p);
  r.slider = accelerations(a, a.layout().coordinates<gen::TranslatingBody>(0));
  Model b(hub);
  b.add<gen::LinearSpringMassDamper>(q);
  r.slosh = accelerations(b, b.layout().coordinates<gen::LinearSpringMassDamper>(0));
  Model c(augmented);
  c.add<gen::LinearSpringMassDamper>(q);
  r.sloshOnAugmentedHub = accelerations(c, c.layout().coordinates<gen::LinearSpringMassDamper>(0));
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

}  // namespace
}  // namespace backsub
