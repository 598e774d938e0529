// scenarios/every_type.json, the mixed scenario: it holds effectors of every registered type (old
// and new: a newly generated type must be added to the file, and this test says so), back-
// substitution and every full-matrix solver agree on it, and its free run (no dampers, no motors,
// no external loads) conserves energy and angular momentum over the file's own 100 s, to RK4's
// truncation error.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <backsub/diagnostics.h>
#include <backsub/evaluator.h>
#include <backsub/integrators.h>
#include <backsub/scenario.h>
#include <backsub/methods.h>


namespace backsub {
namespace {

std::string everyTypeFile() { return std::string(BACKSUB_SOURCE_DIR) + "/scenarios/every_type.json"; }

TEST(EveryTypeScenario, HoldsEveryRegisteredTypeWithLoadsOff) {
  const Scenario s = loadScenario(everyTypeFile());
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    const std::size_t count = effectorCount(s, E::kListName);
    EXPECT_GE(count, 1u) << "scenarios/every_type.json has no " << E::kListName;
  });
  s.forEachList([&](const auto& list) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      using E = typename std::decay_t<decltype(list[i])>::Type;
      E::visitLoadParams(list[i].params, [&](const char* name, gen::ParamRole, double value) {
        EXPECT_EQ(value, 0.0) << E::kListName << "[" << i << "]." << name << ": the free run needs loads off";
      });
    }
  });
  EXPECT_EQ(s.force_B, Vec3::Zero());
  EXPECT_EQ(s.torque_B, Vec3::Zero());
  EXPECT_EQ(s.mu, 0.0);
}

TEST(EveryTypeScenario, EveryMethodAgreesWithBackSubstitution) {
  const Scenario s = loadScenario(everyTypeFile());
  const Model sc = buildModel(s);
  Eigen::VectorXd x = initialState(s, sc);
  IntegratorSettings settings;
  settings.dt = 0.01;
  double worst = 0;
  for (int sample = 0; sample < 4; ++sample) {
    Eigen::VectorXd reference;
    reference = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
    for (const Method m : {Method::kHouseholderQR, Method::kColPivHouseholderQR, Method::kPartialPivLU,
                           Method::kLDLT}) {
      const Eigen::VectorXd acc = Evaluator(sc, m).accelerations(x);
      const double e = (acc - reference).norm() / reference.norm();
      worst = std::max(worst, e);
      EXPECT_LT(e, 1e-11) << methodName(m) << " at sample " << sample;
    }
    integrate(sc, Method::kBackSubstitution, settings, 5.0, 500, &x, [](double, const Eigen::VectorXd&) {
      return true;
    });
  }
  std::cout << "every_type.json (" << sc.layout().numCoordinates() << " coordinates): largest relative difference "
            << "from back-substitution over 4 states " << worst << "\n";
}

struct Drift {
  double energy = 0, momentum = 0;
};

// Largest relative drift of the total energy and |H_N| over the file's run, RK4 at step dt.
Drift freeRunDrift(const Scenario& s, double dt) {
  const Model sc = buildModel(s);
  Eigen::VectorXd x = initialState(s, sc);
  const Diagnostics d0 = diagnostics(sc, x);
  IntegratorSettings settings = s.simulation.integrator;
  settings.dt = dt;
  Drift drift;
  integrate(sc, Method::kBackSubstitution, settings, s.simulation.duration,
            std::max(1, static_cast<int>(std::lround(0.1 / dt))), &x, [&](double, const Eigen::VectorXd& y) {
              const Diagnostics d = diagnostics(sc, y);
              drift.energy = std::max(drift.energy, std::abs(d.totalEnergy - d0.totalEnergy) / std::abs(d0.totalEnergy));
              drift.momentum = std::max(drift.momentum, (d.angularMomentum_N - d0.angularMomentum_N).norm() /
                                                            d0.angularMomentum_N.norm());
              return true;
            });
  return drift;
}

// At the file's own step (RK4, dt = 0.01 s, 100 s) the drift is RK4's truncation error, dominated
// by the fastest motions (the wheels at 15 to 30 rad/s, Omega dt up to 0.3): it must be small, and
// shrink at least a hundredfold with a step four times smaller (a modelling error would not).
TEST(EveryTypeScenario, FreeRunConservesEnergyAndAngularMomentum) {
  const Scenario s = loadScenario(everyTypeFile());
  ASSERT_EQ(s.simulation.integrator.kind, IntegratorSettings::Kind::kRK4);
  const double dt = s.simulation.integrator.dt;
  const Drift coarse = freeRunDrift(s, dt);
  const Drift fine = freeRunDrift(s, dt / 4);
  std::cout << "every_type.json, " << s.simulation.duration << " s: largest relative drift of energy "
            << coarse.energy << " at dt " << dt << ", " << fine.energy << " at dt " << dt / 4 << "; of |H_N| "
            << coarse.momentum << ", " << fine.momentum << "\n";
  EXPECT_LT(coarse.energy, 1e-7);
  EXPECT_LT(coarse.momentum, 1e-8);
  EXPECT_LT(fine.energy, 1e-10);
  EXPECT_LT(fine.momentum, 1e-10);
  EXPECT_LT(fine.energy, coarse.energy / 100);
  EXPECT_LT(fine.momentum, coarse.momentum / 100);
}

}  // namespace
}  // namespace backsub
