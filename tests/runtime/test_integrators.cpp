// Output schedules and accuracy of the RK4 and RKF45 drivers.
#include <gtest/gtest.h>

#include <backsub/errors.h>
#include <backsub/integrators.h>
#include <backsub/scenario.h>

#include <cmath>
#include <csignal>
#include <utility>
#include <string>
#include <vector>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// A hub coasting without rotation: r_BN = r0 + v t exactly, so the state at an output tells the
// time it was really taken at.
Model coastingHub(Eigen::VectorXd* x) {
  HubParams hub;
  hub.mass = 100;
  hub.I_Bc_B = Vec3(10, 20, 25).asDiagonal();
  Model sc(hub);
  HubState s;
  s.r_BN_N = Vec3(1, 2, 3);
  s.v_BN_N = Vec3(0.5, -0.25, 2.0);
  *x = sc.layout().pack(s);
  return sc;
}

TEST(RK4, OutputsEveryNthStepAndAtTheEnd) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  const Eigen::VectorXd x0 = x;
  IntegratorSettings settings;
  settings.dt = 0.1;
  std::vector<double> times;
  const IntegrationStats stats = integrate(sc, Method::kBackSubstitution, settings, 1.05, 3, &x,
                                           [&](double t, const Eigen::VectorXd& y) {
                                             times.push_back(t);
                                             const Vec3 r = x0.segment<3>(StateLayout::kPosition) + t * x0.segment<3>(StateLayout::kVelocity);
                                             EXPECT_LT((y.segment<3>(StateLayout::kPosition) - r).norm(), 1e-12);
                                             return true;
                                           });
  // 11 steps (the last one 0.05 s): outputs at 0, steps 3, 6, 9 and the final step.
  EXPECT_EQ(stats.steps, 11);
  EXPECT_EQ(stats.derivativeCalls, 44);
  ASSERT_EQ(times.size(), 5u);
  EXPECT_EQ(times[0], 0.0);
  EXPECT_DOUBLE_EQ(times[1], 0.3);
  EXPECT_DOUBLE_EQ(times[3], 0.9);
  EXPECT_EQ(times[4], 1.05);
}

TEST(RK4, StopsWhenTheCallbackSaysSo) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  IntegratorSettings settings;
  settings.dt = 0.001;
  int calls = 0;
  const IntegrationStats stats = integrate(sc, Method::kBackSubstitution, settings, 1.0, 10, &x,
                                           [&](double, const Eigen::VectorXd&) { return ++calls < 3; });
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(stats.steps, 20);
}

TEST(RK4, FourthOrderConvergence) {
  // Torque-free asymmetric hub: compare against a much finer run.
  HubParams hub;
  hub.mass = 100;
  hub.r_BcB_B = Vec3(0.1, 0.2, 0.3);
  hub.I_Bc_B = Vec3(10, 20, 25).asDiagonal();
  const Model sc(hub);
  HubState s;
  s.omega_BN_B = Vec3(1.0, 2.0, -1.5);
  auto finalState = [&](double dt) {
    Eigen::VectorXd x = sc.layout().pack(s);
    IntegratorSettings settings;
    settings.dt = dt;
    integrate(sc, Method::kBackSubstitution, settings, 2.0, 1000000, &x, nullptr);
    return x;
  };
  const Eigen::VectorXd reference = finalState(1e-4);
  const double coarse = (finalState(0.02) - reference).norm();
  const double fine = (finalState(0.01) - reference).norm();
  EXPECT_NEAR(coarse / fine, 16.0, 2.0);
}

TEST(RKF45, LandsExactlyOnEveryOutputTime) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  const Eigen::VectorXd x0 = x;
  IntegratorSettings settings;
  settings.kind = IntegratorSettings::Kind::kRKF45;
  settings.dt = 0.25;
  std::vector<double> times;
  integrate(sc, Method::kBackSubstitution, settings, 2.1, 7, &x, [&](double t, const Eigen::VectorXd& y) {
    times.push_back(t);
    EXPECT_LT((y.segment<3>(StateLayout::kPosition) - x0.segment<3>(StateLayout::kPosition) - t * x0.segment<3>(StateLayout::kVelocity)).norm(), 1e-12) << "t = " << t;
    return true;
  });
  ASSERT_EQ(times.size(), 10u);  // 0, 0.25, ..., 2.0, 2.1
  for (std::size_t k = 0; k + 1 < times.size(); ++k) EXPECT_EQ(times[k], 0.25 * double(k));
  EXPECT_EQ(times.back(), 2.1);
}

TEST(RKF45, MatchesAFineRK4Reference) {
  HubParams hub;
  hub.mass = 100;
  hub.r_BcB_B = Vec3(0.1, 0.2, 0.3);
  hub.I_Bc_B = Vec3(10, 20, 25).asDiagonal();
  Model sc(hub);
  Rng rng(6);
  forEachEffectorType([&](auto tag) {
    sc.add(tag, randomParams<typename decltype(tag)::Effector>(rng, plausibleRanges()));
  });
  const Eigen::VectorXd x0 = randomState(sc, rng);
  Eigen::VectorXd reference = x0;
  IntegratorSettings rk4;
  rk4.dt = 1e-4;
  integrate(sc, Method::kBackSubstitution, rk4, 3.0, 1000000, &reference, nullptr);

  Eigen::VectorXd x = x0;
  IntegratorSettings settings;
  settings.kind = IntegratorSettings::Kind::kRKF45;
  settings.dt = 0.5;
  settings.relTol = 1e-9;
  settings.absTol = 1e-9;
  const IntegrationStats stats = integrate(sc, Method::kBackSubstitution, settings, 3.0, 1, &x, nullptr);
  EXPECT_LT((x - reference).norm(), 1e-6 * reference.norm());
  EXPECT_GT(stats.steps, 6);
  EXPECT_LT(stats.steps, 3000) << "adaptive steps should be far longer than the reference's";
  EXPECT_EQ(stats.derivativeCalls, 6 * (stats.steps + stats.rejectedSteps));
}

TEST(Integrate, RejectsInvalidSettingsNamingTheField) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  auto messageOf = [&](IntegratorSettings s, double duration, int every) -> std::string {
    try {
      integrate(sc, Method::kBackSubstitution, s, duration, every, &x, nullptr);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  IntegratorSettings s;
  s.dt = 0;
  EXPECT_EQ(messageOf(s, 1.0, 1).rfind("simulation.dt: ", 0), 0u);
  s.dt = 0.1;
  EXPECT_EQ(messageOf(s, -1.0, 1).rfind("simulation.duration: ", 0), 0u);
  EXPECT_EQ(messageOf(s, 1.0, 0).rfind("simulation.output_every: ", 0), 0u);
  s.kind = IntegratorSettings::Kind::kRKF45;
  s.relTol = -1;
  EXPECT_EQ(messageOf(s, 1.0, 1).rfind("simulation.rel_tol: ", 0), 0u);
}

// The API and the file format apply one set of rules: the same settings get the same message
// (or none) from integrate() and from the scenario loader (rel_tol = 0 used to pass the one and
// fail the other).
TEST(Integrate, RefusesExactlyWhatTheScenarioLoaderRefuses) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  struct Case {
    const char* simulation;  // the file's "simulation" section
    SimulationSettings settings;
  };
  using Kind = IntegratorSettings::Kind;
  const std::vector<Case> cases = {
      {R"({"integrator": "rkf45", "dt": 0.1, "duration": 1, "rel_tol": 0})", {{Kind::kRKF45, 0.1, 0, 1e-12}, 1, 1}},
      {R"({"integrator": "rkf45", "dt": 0.1, "duration": 1, "abs_tol": 0})", {{Kind::kRKF45, 0.1, 1e-10, 0}, 1, 1}},
      {R"({"integrator": "rkf45", "dt": 0.1, "duration": 1, "output_every": 0})", {{Kind::kRKF45, 0.1, 1e-10, 1e-12}, 1, 0}},
      {R"({"dt": 0.1, "duration": 1, "rel_tol": -1})", {{Kind::kRK4, 0.1, -1, 1e-12}, 1, 1}},
      {R"({"dt": -0.1, "duration": 1})", {{Kind::kRK4, -0.1, 1e-10, 1e-12}, 1, 1}},
      {R"({"dt": 0.1, "duration": 1})", {{Kind::kRK4, 0.1, 1e-10, 1e-12}, 1, 1}},
  };
  const std::string hub =
      R"("hub": {"mass": 100, "r_BcB_B": [0, 0, 0], "I_Bc_B": [[10, 0, 0], [0, 20, 0], [0, 0, 25]],)"
      R"( "r_BN_N": [1, 2, 3], "v_BN_N": [0, 0, 0], "sigma_BN": [0, 0, 0], "omega_BN_B": [0, 0, 0]})";
  for (const Case& c : cases) {
    std::string fromFile = "no error", fromApi = "no error";
    try {
      parseScenario("{" + hub + R"(, "simulation": )" + c.simulation + "}");
    } catch (const InputError& e) {
      fromFile = e.what();
    }
    try {
      Eigen::VectorXd y = x;
      integrate(sc, Method::kBackSubstitution, c.settings.integrator, c.settings.duration,
                c.settings.outputEvery, &y, nullptr);
    } catch (const InputError& e) {
      fromApi = e.what();
    }
    EXPECT_EQ(fromApi, fromFile) << c.simulation;
  }
}

// duration / dt beyond any representable step count used to be cast to long (undefined; in
// practice "0 steps" and a successful, empty run).
TEST(Integrate, RefusesMoreStepsThanTheCapNamingBothFields) {
  Eigen::VectorXd x;
  const Model sc = coastingHub(&x);
  const Eigen::VectorXd x0 = x;
  const std::pair<double, double> hostile[] = {{1e19, 1}, {1e300, 1e-10}, {10, 5e-324},
                                               {1.0000001e12, 1}};
  for (const IntegratorSettings::Kind kind :
       {IntegratorSettings::Kind::kRK4, IntegratorSettings::Kind::kRKF45}) {
    for (const auto& [duration, dt] : hostile) {
      IntegratorSettings s;
      s.kind = kind;
      s.dt = dt;
      bool called = false;
      try {
        integrate(sc, Method::kBackSubstitution, s, duration, 1, &x,
                  [&](double, const Eigen::VectorXd&) { return called = true; });
        ADD_FAILURE() << "no error for duration " << duration << ", dt " << dt;
      } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("simulation.duration: ", 0), 0u) << what;
        EXPECT_NE(what.find("simulation.dt"), std::string::npos) << what;
      }
      EXPECT_FALSE(called) << "refused before any output";
      EXPECT_EQ(x, x0);
    }
  }
  // The cap itself is allowed, counted exactly in integers.
  EXPECT_EQ(stepCount(1e12, 1), kMaxSteps);
  EXPECT_EQ(stepCount(1e12 * 0.5, 0.5), kMaxSteps);
  EXPECT_EQ(stepCount(1.05, 0.1), 11);
  EXPECT_EQ(stepCount(0, 0.1), 0);
}

// The stop flag is read before every step, not only at outputs: with one output at the end,
// a flag raised at t = 0 must stop the run before its first step.
TEST(Integrate, StopFlagIsReadBetweenOutputs) {
  for (const IntegratorSettings::Kind kind :
       {IntegratorSettings::Kind::kRK4, IntegratorSettings::Kind::kRKF45}) {
    Eigen::VectorXd x;
    const Model sc = coastingHub(&x);
    const Eigen::VectorXd x0 = x;
    IntegratorSettings s;
    s.kind = kind;
    s.dt = kind == IntegratorSettings::Kind::kRK4 ? 0.001 : 10.0;  // rkf45: one long interval
    volatile std::sig_atomic_t stop = 0;
    int outputs = 0;
    const IntegrationStats stats = integrate(
        sc, Method::kBackSubstitution, s, 10.0, 1000000, &x,
        [&](double, const Eigen::VectorXd&) {
          ++outputs;
          stop = 1;
          return true;
        },
        &stop);
    EXPECT_TRUE(stats.stopped);
    EXPECT_EQ(stats.steps, 0);
    EXPECT_EQ(outputs, 1);
    EXPECT_EQ(x, x0);
  }
}

}  // namespace
}  // namespace backsub
