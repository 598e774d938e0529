// MRP conventions (docs/conventions.md) against axis-angle, the shadow-set switch, and integration
// across it.
#include <gtest/gtest.h>

#include <backsub/integrators.h>
#include <backsub/mrp.h>

#include <cmath>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// dcm_BN of B rotated from N by angle phi about unit axis e (Euler's formula).
Mat3 dcmFromAxisAngle(const Vec3& e, double phi) {
  return std::cos(phi) * Mat3::Identity() + (1 - std::cos(phi)) * e * e.transpose() -
         std::sin(phi) * tilde(e);
}

TEST(Mrp, DcmMatchesAxisAngle) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 e = randomUnitVector(rng);
    const double phi = uniform(rng, -3.0, 3.0);
    const Vec3 sigma = std::tan(phi / 4) * e;
    EXPECT_LT((dcmFromMrp(sigma) - dcmFromAxisAngle(e, phi)).norm(), 1e-14);
  }
}

// dcm_BN' = -[omega_BN_B~] dcm_BN, differentiated numerically through sigmaDot.
TEST(Mrp, KinematicsMatchDcmRate) {
  Rng rng(4);
  for (int i = 0; i < 50; ++i) {
    const Vec3 sigma = randomUnitVector(rng) * uniform(rng, 0.0, 1.0);
    const Vec3 omega = uniformVector(rng, 2.0);
    const Vec3 sigmaDot = mrpRate(sigma, omega);
    const double h = 1e-6;
    const Mat3 numeric = (dcmFromMrp(sigma + h * sigmaDot) - dcmFromMrp(sigma - h * sigmaDot)) / (2 * h);
    EXPECT_LT((numeric + tilde(omega) * dcmFromMrp(sigma)).norm(), 1e-8);
  }
}

TEST(Mrp, ShadowSetSwitchOnlyBeyondUnitNorm) {
  Rng rng(5);
  const Model sc(randomHubParams(rng));
  for (int i = 0; i < 100; ++i) {
    Eigen::VectorXd x = randomState(sc, rng);
    const double norm = uniform(rng, 0.0, 3.0);
    const Vec3 sigma = randomUnitVector(rng) * norm;
    x.segment<3>(StateLayout::kAttitude) = sigma;
    const Eigen::VectorXd before = x;
    switchMrpShadowSet(&x);
    EXPECT_EQ(x.head<6>(), before.head<6>());
    EXPECT_EQ(x.tail(x.size() - 9), before.tail(x.size() - 9));
    if (norm <= 1.0) {
      EXPECT_EQ(x.segment<3>(StateLayout::kAttitude), sigma);
    } else {
      EXPECT_LT((x.segment<3>(StateLayout::kAttitude) + sigma / sigma.squaredNorm()).norm(), 1e-15);
      EXPECT_LE(x.segment<3>(StateLayout::kAttitude).norm(), 1.0);
      EXPECT_LT((dcmFromMrp(x.segment<3>(StateLayout::kAttitude)) - dcmFromMrp(sigma)).norm(), 1e-14);
    }
  }
}

// Steady spin about a principal axis e: the attitude is the axis-angle rotation by phi0 + w t.
// |sigma| reaches 1 at every half turn; the switch must leave the attitude history smooth.
void checkSpinAcrossSwitch(const IntegratorSettings& settings, double tolerance) {
  const Mat3 R = Eigen::AngleAxisd(0.8, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  HubParams hub;
  hub.mass = 500;
  hub.I_Bc_B = R * Vec3(400, 500, 300).asDiagonal() * R.transpose();
  const Model sc(hub);
  const Vec3 e = R.col(0);
  const double rate = 1.3, phi0 = 0.5;
  HubState s;
  s.sigma_BN = std::tan(phi0 / 4) * e;
  s.omega_BN_B = rate * e;
  Eigen::VectorXd x = sc.layout().pack(s);
  int switches = 0;
  double previousAlong = s.sigma_BN.dot(e);
  double worst = 0;
  integrate(sc, Method::kBackSubstitution, settings, 10.0, 1, &x,
            [&](double t, const Eigen::VectorXd& y) {
              const Vec3 sigma = y.segment<3>(StateLayout::kAttitude);
              EXPECT_LE(sigma.norm(), 1.0 + 1e-12) << "t = " << t;
              if (previousAlong > 0 && sigma.dot(e) < 0) ++switches;
              previousAlong = sigma.dot(e);
              worst = std::max(worst, (dcmFromMrp(sigma) - dcmFromAxisAngle(e, phi0 + rate * t)).norm());
              return true;
            });
  // phi goes from 0.5 to 13.5 rad: it passes pi, 3 pi and (at 5 pi = 15.7) not again.
  EXPECT_EQ(switches, 2);
  EXPECT_LT(worst, tolerance);
}

TEST(Mrp, RK4IntegrationAcrossTheSwitchIsSmooth) {
  IntegratorSettings settings;
  settings.dt = 1e-3;
  checkSpinAcrossSwitch(settings, 1e-10);
}

TEST(Mrp, RKF45IntegrationAcrossTheSwitchIsSmooth) {
  IntegratorSettings settings;
  settings.kind = IntegratorSettings::Kind::kRKF45;
  settings.dt = 0.01;
  settings.relTol = 1e-11;
  settings.absTol = 1e-12;
  checkSpinAcrossSwitch(settings, 1e-8);
}

}  // namespace
}  // namespace backsub
