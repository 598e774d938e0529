// Conservation of energy and angular momentum over RK4 runs, and the rates of momentum and energy
// against the applied loads (docs/conventions.md).
#include <gtest/gtest.h>

#include <backsub/integrators.h>
#include <backsub/mrp.h>

#include <cmath>
#include <iostream>

#include "effector_cases.h"
#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

constexpr double kMuEarth = 3.986004415e14;

double relative(double a, double a0) { return std::abs(a - a0) / std::abs(a0); }
double relative(const Vec3& a, const Vec3& a0) { return (a - a0).norm() / a0.norm(); }

struct Drifts {
  double energy = 0, momentum = 0;
  double rotationalEnergy = 0, rotationalMomentum = 0;
  double orbitalEnergy = 0, orbitalMomentum = 0;
  double largestEnergyRise = 0;  // over one step, relative to |E(0)|
  double energyChange = 0;       // (E(end) - E(0)) / |E(0)|
};

// RK4 at dt = 1e-3 for `duration`, tracking the largest relative drift of each quantity.
Drifts simulate(const Model& sc, Eigen::VectorXd x, double duration) {
  const double dt = 1e-3;
  const Diagnostics d0 = diagnostics(sc, x);
  Drifts drift;
  double previousEnergy = d0.totalEnergy;
  RK4Workspace ws;
  Evaluator evaluator(sc);
  const long steps = std::lround(duration / dt);
  for (long i = 0; i < steps; ++i) {
    rk4Step(evaluator, dt, &x, &ws);
    const Diagnostics d = diagnostics(sc, x);
    drift.energy = std::max(drift.energy, relative(d.totalEnergy, d0.totalEnergy));
    drift.momentum = std::max(drift.momentum, relative(d.angularMomentum_N, d0.angularMomentum_N));
    drift.rotationalEnergy =
        std::max(drift.rotationalEnergy, relative(d.rotationalEnergy, d0.rotationalEnergy));
    drift.rotationalMomentum = std::max(
        drift.rotationalMomentum,
        relative(d.rotationalAngularMomentum_N, d0.rotationalAngularMomentum_N));
    drift.orbitalEnergy = std::max(drift.orbitalEnergy, relative(d.orbitalEnergy, d0.orbitalEnergy));
    drift.orbitalMomentum = std::max(
        drift.orbitalMomentum, relative(d.orbitalAngularMomentum_N, d0.orbitalAngularMomentum_N));
    drift.largestEnergyRise = std::max(drift.largestEnergyRise,
                                       (d.totalEnergy - previousEnergy) / std::abs(d0.totalEnergy));
    previousEnergy = d.totalEnergy;
  }
  drift.energyChange = (previousEnergy - d0.totalEnergy) / std::abs(d0.totalEnergy);
  return drift;
}

void report(const std::string& what, const Drifts& d) {
  std::cout << what << ": energy " << d.energy << ", momentum " << d.momentum << ", rotational "
            << d.rotationalEnergy << " / " << d.rotationalMomentum << ", orbital " << d.orbitalEnergy
            << " / " << d.orbitalMomentum << ", largest energy rise " << d.largestEnergyRise
            << ", energy change " << d.energyChange << "\n";
}

class Conservation : public ::testing::TestWithParam<EffectorCase> {};
BACKSUB_INSTANTIATE_EFFECTOR_CASES(Conservation);

TEST_P(Conservation, FreeSpaceEnergyAndAngularMomentum) {
  const Model sc = plausibleSpacecraft(GetParam().counts(3), 11, /*damping=*/false, /*actuators=*/false);
  const Drifts d = simulate(sc, plausibleState(sc, 12), 10.0);
  report(GetParam().name + " free space", d);
  EXPECT_LT(d.energy, 1e-10);
  EXPECT_LT(d.momentum, 1e-10);
  EXPECT_LT(d.rotationalEnergy, 1e-10);
  EXPECT_LT(d.rotationalMomentum, 1e-10);
}

// In a point-mass field applied uniformly at C, C follows a Kepler orbit and the motion about C
// is torque-free: orbital and rotational quantities are conserved separately.
TEST_P(Conservation, InOrbitOrbitalAndRotationalQuantities) {
  Model sc = plausibleSpacecraft(GetParam().counts(3), 21, /*damping=*/false, /*actuators=*/false);
  sc.setGravity(kMuEarth);
  Eigen::VectorXd x = plausibleState(sc, 22);
  const Vec3 r_BN_N(7000e3, 300e3, -200e3);
  const Vec3 normal = Vec3(0.1, 0.2, 1.0).normalized();
  x.segment<3>(StateLayout::kPosition) = r_BN_N;
  x.segment<3>(StateLayout::kVelocity) = std::sqrt(kMuEarth / r_BN_N.norm()) * 1.01 * normal.cross(r_BN_N).normalized();
  const Drifts d = simulate(sc, x, 10.0);
  report(GetParam().name + " orbit", d);
  EXPECT_LT(d.energy, 1e-10);
  EXPECT_LT(d.momentum, 1e-10);
  EXPECT_LT(d.orbitalEnergy, 1e-10);
  EXPECT_LT(d.orbitalMomentum, 1e-10);
  EXPECT_LT(d.rotationalEnergy, 1e-10);
  EXPECT_LT(d.rotationalMomentum, 1e-10);
}

TEST_P(Conservation, DampedEnergyNeverRisesAndMomentumIsKept) {
  const Model sc = plausibleSpacecraft(GetParam().counts(3), 31, /*damping=*/true, /*actuators=*/false);
  const Drifts d = simulate(sc, plausibleState(sc, 32), 10.0);
  report(GetParam().name + " damped", d);
  EXPECT_LT(d.largestEnergyRise, 1e-12);
  EXPECT_LT(d.energyChange, -1e-6) << "the dampers should have dissipated energy";
  EXPECT_LT(d.momentum, 1e-10);
  EXPECT_LT(d.rotationalMomentum, 1e-10);
}

// Time derivative of a diagnostic along the flow: d/dt Q(x) = dQ/dx . xDot, by a fourth-order
// central difference along xDot.
template <class Quantity>
auto rateAlongFlow(const Eigen::VectorXd& x, const Eigen::VectorXd& xDot, double h, Quantity q) {
  using Value = decltype(q(x));  // evaluated here: an Eigen expression would outlive its operands
  const Value result =
      (q(x - 2 * h * xDot) - 8.0 * q(x - h * xDot) + 8.0 * q(x + h * xDot) - q(x + 2 * h * xDot)) /
      (12.0 * h);
  return result;
}

class Balance : public ::testing::TestWithParam<EffectorCase> {};
BACKSUB_INSTANTIATE_EFFECTOR_CASES(Balance);

// Without dampers and motors: dP/dt = F + m g, dH_N/dt = r_BN x F + L (gravity at C has no moment about N),
// dE/dt = F . v_BN + L . omega_BN. Any wrong velocity term, load or gravity point shows here.
TEST_P(Balance, MomentumAndEnergyRatesMatchTheLoads) {
  Rng rng(5150);
  BuildOptions options;
  options.damping = false;
  options.actuators = false;
  for (int trial = 0; trial < 12; ++trial) {
    Model sc = randomSpacecraft(rng, GetParam().randomCounts(rng, 5), options);
    const Vec3 force_B = uniformVector(rng, 50.0);
    const Vec3 torque_B = uniformVector(rng, 20.0);
    sc.setExternalLoads(force_B, torque_B);
    if (trial % 2 == 1) sc.setGravity(5e3);  // strong and curved: |r| ~ 20 m
    Eigen::VectorXd x = randomState(sc, rng);
    if (trial % 2 == 1) x.segment<3>(StateLayout::kPosition) += Vec3(20, -10, 15);
    Eigen::VectorXd xDot;
    Evaluator(sc).derivatives(x, &xDot);

    const Diagnostics d = diagnostics(sc, x);
    const Mat3 dcm_NB = dcmFromMrp(x.segment<3>(StateLayout::kAttitude)).transpose();
    const Vec3 force_N = dcm_NB * force_B;
    const double r = d.r_CN_N.norm();
    const Vec3 weight_N = sc.gravityMu() == 0 ? Vec3::Zero()
                                              : Vec3(-sc.gravityMu() * d.mass / (r * r * r) * d.r_CN_N);
    const Vec3 expectedPDot = force_N + weight_N;
    const Vec3 expectedHDot = x.segment<3>(StateLayout::kPosition).cross(force_N) + dcm_NB * torque_B;
    const double expectedEDot =
        force_N.dot(x.segment<3>(StateLayout::kVelocity)) + torque_B.dot(x.segment<3>(StateLayout::kRate));

    const double h = 1e-4;
    const Vec3 pDot = rateAlongFlow(x, xDot, h, [&](const Eigen::VectorXd& y) -> Vec3 {
      return diagnostics(sc, y).linearMomentum_N;
    });
    const Vec3 hDot = rateAlongFlow(x, xDot, h, [&](const Eigen::VectorXd& y) -> Vec3 {
      return diagnostics(sc, y).angularMomentum_N;
    });
    const double eDot = rateAlongFlow(x, xDot, h, [&](const Eigen::VectorXd& y) {
      return diagnostics(sc, y).totalEnergy;
    });
    // Rounding in the difference quotient is ~1e-16 |Q| / h; the bars sit well above it.
    EXPECT_LT((pDot - expectedPDot).norm(), 1e-8 * (expectedPDot.norm() + d.linearMomentum_N.norm()))
        << "trial " << trial;
    EXPECT_LT((hDot - expectedHDot).norm(), 1e-8 * (expectedHDot.norm() + d.angularMomentum_N.norm()))
        << "trial " << trial;
    EXPECT_LT(std::abs(eDot - expectedEDot), 1e-8 * (std::abs(expectedEDot) + std::abs(d.totalEnergy)))
        << "trial " << trial;
  }
}

TEST(Diagnostics, OrbitalPlusRotationalIsTotal) {
  Rng rng(8);
  Model sc = randomSpacecraft(rng, countsOfEach(4));
  sc.setGravity(kMuEarth);
  Eigen::VectorXd x = randomState(sc, rng);
  x.segment<3>(StateLayout::kPosition) = Vec3(-4000e3, 5000e3, 1000e3);
  x.segment<3>(StateLayout::kVelocity) = Vec3(5000, 4000, 1000);
  const Diagnostics d = diagnostics(sc, x);
  EXPECT_NEAR(d.orbitalEnergy + d.rotationalEnergy, d.totalEnergy, 1e-12 * std::abs(d.totalEnergy));
  EXPECT_LT((d.orbitalAngularMomentum_N + d.rotationalAngularMomentum_N - d.angularMomentum_N).norm(),
            1e-12 * d.angularMomentum_N.norm());
  EXPECT_LT((d.linearMomentum_N - d.mass * d.v_CN_N).norm(), 1e-12 * d.linearMomentum_N.norm());
}

}  // namespace
}  // namespace backsub
