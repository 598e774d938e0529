// Batch rollouts against their independent reference, each instance run alone with integrate()
// (RK4), and the properties the batch promises: the same bits whatever the SIMD target, thread
// count or company of an instance; non-finite instances flagged and frozen; settings refused as
// integrate() refuses them.
#include <gtest/gtest.h>

#include <backsub/batch.h>
#include <backsub/integrators.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <string>
#include <vector>

#include "random_system.h"
#include "simd_targets.h"

namespace backsub {
namespace {

using namespace testsupport;

struct BatchRun {
  BatchShape shape;
  BatchStats stats;
  std::vector<double> states, diagnostics, finals;
  std::vector<std::int64_t> failed;
};

BatchRun rollout(const BatchModel& model, const BatchSettings& settings) {
  BatchRun r;
  r.shape = batchShape(model, settings);
  r.states.resize(r.shape.instances * r.shape.outputs * r.shape.states);
  r.diagnostics.resize(r.shape.instances * r.shape.outputs * BatchShape::kDiagnostics);
  r.finals.resize(r.shape.instances * r.shape.states);
  r.failed.resize(r.shape.instances);
  r.stats = batchRollout(model, settings,
                         {r.states.data(), r.diagnostics.data(), r.finals.data(), r.failed.data()});
  return r;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Instances of one structure (two of every generated type: the multi-coordinate effectors'
// Cholesky included), each with its own parameters and initial state.
BatchModel dispersed(std::size_t count, const Counts& counts) {
  BatchModel batch;
  for (std::size_t i = 0; i < count; ++i) {
    Model m = plausibleSpacecraft(counts, 100 + i);
    m.setExternalLoads(Vec3(0.1, -0.2, 0.05) * double(i), Vec3(0.01, 0.0, -0.02));
    batch.add(m, plausibleState(m, 200 + i));
  }
  return batch;
}

BatchSettings settings100s() {
  BatchSettings s;
  s.simulation.integrator.dt = 0.01;
  s.simulation.duration = 100.0;
  s.simulation.outputEvery = 250;
  return s;
}

// The batch reorders no operation of the step but Eigen's: the double path's reductions (dot
// products, norms) are summed in SSE2 pairs, the batch's in Eigen's scalar order, and the batch
// uses xsimd's sin and cos rather than glibc's. Each differs by rounding only (docs/batch.md), so
// 100 s of RK4 agree to 1e-12 relative: per entry, |batch - alone| <= 1e-12 (|alone| + scale),
// with scale the largest |entry| of that kind over the run (states, or each diagnostic column).
TEST(Batch, MatchesEachInstanceRunAloneOver100Seconds) {
  const BatchModel batch = dispersed(6, countsOfEach(2));  // 6: the last lane group is partial
  const BatchSettings s = settings100s();
  const BatchRun r = rollout(batch, s);
  ASSERT_EQ(r.shape.outputs, 41u);  // t = 0 and every 2.5 s
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ(r.failed[i], 0);
    IntegratorSettings rk4;
    rk4.dt = s.simulation.integrator.dt;
    Eigen::VectorXd x(static_cast<Eigen::Index>(r.shape.states));
    for (std::size_t j = 0; j < r.shape.states; ++j) x(static_cast<Eigen::Index>(j)) = batch.initialStates()[j][i];
    std::vector<double> states, diags;
    integrate(batch.instance(i), Method::kBackSubstitution, rk4, s.simulation.duration, s.simulation.outputEvery, &x,
              [&](double, const Eigen::VectorXd& xs) {
                states.insert(states.end(), xs.data(), xs.data() + xs.size());
                const auto d = diagnosticColumns(diagnostics(batch.instance(i), xs));
                diags.insert(diags.end(), d.begin(), d.end());
                return true;
              });
    ASSERT_EQ(states.size(), r.shape.outputs * r.shape.states);
    const double* bs = &r.states[i * states.size()];
    const double* bd = &r.diagnostics[i * diags.size()];
    double scale = 0;
    for (double v : states) scale = std::max(scale, std::abs(v));
    double worst = 0;
    for (std::size_t j = 0; j < states.size(); ++j) {
      worst = std::max(worst, std::abs(bs[j] - states[j]) / (std::abs(states[j]) + scale));
      ASSERT_LE(std::abs(bs[j] - states[j]), 1e-12 * (std::abs(states[j]) + scale))
          << "instance " << i << ", output " << j / r.shape.states << ", state " << j % r.shape.states;
    }
    RecordProperty("worst_relative_state_difference_" + std::to_string(i), std::to_string(worst));
    std::printf("instance %zu: worst relative state difference %.3g\n", i, worst);
    for (std::size_t c = 0; c < BatchShape::kDiagnostics; ++c) {
      double cScale = 0;
      for (std::size_t k = 0; k < r.shape.outputs; ++k) cScale = std::max(cScale, std::abs(diags[k * BatchShape::kDiagnostics + c]));
      for (std::size_t k = 0; k < r.shape.outputs; ++k) {
        const std::size_t j = k * BatchShape::kDiagnostics + c;
        ASSERT_LE(std::abs(bd[j] - diags[j]), 1e-12 * (std::abs(diags[j]) + cScale))
            << "instance " << i << ", output " << k << ", " << diagnosticColumnNames()[c];
      }
    }
    for (std::size_t j = 0; j < r.shape.states; ++j) {
      EXPECT_EQ(r.finals[i * r.shape.states + j], bs[(r.shape.outputs - 1) * r.shape.states + j]);
    }
  }
}

TEST(Batch, OutputTimesAreThoseOfIntegrate) {
  BatchSettings s;
  s.simulation.integrator.dt = 0.3;
  s.simulation.duration = 2.0;  // 7 steps, the last one shortened
  s.simulation.outputEvery = 3;
  std::vector<double> expected;
  const Model m = plausibleSpacecraft({}, 1);
  Eigen::VectorXd x = plausibleState(m, 1);
  IntegratorSettings rk4;
  rk4.dt = s.simulation.integrator.dt;
  integrate(m, Method::kBackSubstitution, rk4, s.simulation.duration, s.simulation.outputEvery, &x,
            [&](double t, const Eigen::VectorXd&) { expected.push_back(t); return true; });
  EXPECT_EQ(batchOutputTimes(s), expected);
  BatchModel b;
  b.add(m, plausibleState(m, 1));
  EXPECT_EQ(batchShape(b, s).outputs, expected.size());
}

// Every target with kernels (SSE2 2 lanes, AVX2 4, AVX-512 8) does the same operations per lane,
// without FMA contraction: each gives SSE2's bits on one thread and on three. 19 instances are
// 10, 5 and 3 lane groups, the last one partial on every target. A target this CPU lacks is
// reported as skipped (CI machines may have no AVX-512).
class BatchBits : public ::testing::TestWithParam<SimdTarget> {};
INSTANTIATE_TEST_SUITE_P(, BatchBits, ::testing::ValuesIn(kernelTargets()),
                         [](const auto& info) { return std::string(simdTargetName(info.param)); });

TEST_P(BatchBits, EveryTargetAndThreadCountGivesSse2sBits) {
  const SimdTarget target = GetParam();
  if (!cpuSupports(target)) GTEST_SKIP() << "this CPU does not run " << simdTargetName(target);
  static const BatchModel batch = dispersed(19, countsOfEach(1));
  BatchSettings s = settings100s();
  s.simulation.duration = 5.0;
  s.simulation.outputEvery = 50;
  s.threads = 1;
  s.simd = SimdTarget::kSse2;
  static const BatchRun sse2 = rollout(batch, s);
  s.simd = target;
  const BatchRun one = rollout(batch, s);
  s.threads = 3;
  const BatchRun threaded = rollout(batch, s);
  EXPECT_EQ(sse2.stats.simd, SimdTarget::kSse2);
  EXPECT_EQ(one.stats.simd, target);
  EXPECT_EQ(threaded.stats.simd, target);
  EXPECT_EQ(threaded.stats.threads, 3u);  // at least 3 lane groups on every target
  for (const BatchRun* r : {&one, &threaded}) {
    EXPECT_TRUE(sameBits(sse2.states, r->states));
    EXPECT_TRUE(sameBits(sse2.diagnostics, r->diagnostics));
    EXPECT_TRUE(sameBits(sse2.finals, r->finals));
  }
}

// A stiff instance that RK4 cannot follow at this step overflows; the single-instance integrator
// names the time, the batch flags the same step, freezes that instance and runs the others as if
// it were not there.
TEST(Batch, NonFiniteInstancesAreFlaggedAndFrozen) {
  const Counts counts{{"hinged_rigid_body", 3}, {"linear_spring_mass_damper", 2}};
  BatchModel batch, withoutStiff;
  std::size_t stiff = 2;
  Eigen::VectorXd stiffX0;
  for (std::size_t i = 0; i < 5; ++i) {
    Model m(plausibleHubParams());
    Rng rng(7 + i);
    for (int p = 0; p < 3; ++p) {
      auto panel = randomParams<gen::HingedRigidBody<double>>(rng, plausibleRanges());
      if (i == stiff) panel.k *= 1e4;  // ~100x the natural frequency
      m.add<gen::HingedRigidBody>(panel);
    }
    for (int p = 0; p < 2; ++p) m.add<gen::LinearSpringMassDamper>(randomParams<gen::LinearSpringMassDamper<double>>(rng, plausibleRanges()));
    const Eigen::VectorXd x0 = plausibleState(m, 30 + i);
    batch.add(m, x0);
    if (i != stiff) withoutStiff.add(m, x0);
    if (i == stiff) stiffX0 = x0;
  }
  BatchSettings s;
  s.simulation.integrator.dt = 0.05;
  s.simulation.duration = 200.0;
  s.simulation.outputEvery = 100;
  const BatchRun r = rollout(batch, s);
  const BatchRun others = rollout(withoutStiff, s);

  Eigen::VectorXd x = stiffX0;
  IntegratorSettings rk4;
  rk4.dt = s.simulation.integrator.dt;
  std::string message;
  try {
    integrate(batch.instance(stiff), Method::kBackSubstitution, rk4, s.simulation.duration, s.simulation.outputEvery, &x, nullptr);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(message, m, std::regex("non-finite at t = ([0-9.e+-]+) s"))) << message;
  const double tFail = std::stod(m[1]);
  EXPECT_EQ(r.stats.failed, 1u);
  EXPECT_GT(r.failed[stiff], 1);
  EXPECT_NEAR(static_cast<double>(r.failed[stiff]) * s.simulation.integrator.dt, tFail, 1e-9);

  const std::size_t n = r.shape.states, outs = r.shape.outputs;
  const std::size_t lastGood = static_cast<std::size_t>(r.failed[stiff] - 1) / 100;  // outputs before the failure
  for (std::size_t k = 0; k < outs; ++k) {
    const double v = r.states[(stiff * outs + k) * n];
    const double e = r.diagnostics[(stiff * outs + k) * BatchShape::kDiagnostics];
    EXPECT_EQ(std::isfinite(v), k <= lastGood) << "output " << k;
    EXPECT_EQ(std::isfinite(e), k <= lastGood) << "output " << k;
  }
  for (std::size_t j = 0; j < n; ++j) EXPECT_TRUE(std::isfinite(r.finals[stiff * n + j]));
  // The others: exactly what they give without the stiff instance among them.
  std::size_t o = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (i == stiff) continue;
    EXPECT_EQ(r.failed[i], 0);
    EXPECT_EQ(std::memcmp(&r.states[i * outs * n], &others.states[o * outs * n], outs * n * sizeof(double)), 0)
        << "instance " << i;
    ++o;
  }
}

TEST(Batch, RefusesAnotherStructureAndBadSettings) {
  BatchModel batch;
  const Model a = plausibleSpacecraft({{"hinged_rigid_body", 2}}, 1);
  batch.add(a, plausibleState(a, 1));
  const Model b = plausibleSpacecraft({{"hinged_rigid_body", 3}}, 1);
  try {
    batch.add(b, plausibleState(b, 1));
    FAIL() << "accepted another structure";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("instances[1]: has 3 hinged_rigid_bodies", 0), 0u) << e.what();
  }
  Model g = a;
  g.setGravity(3.986e14);
  EXPECT_THROW(batch.add(g, plausibleState(g, 1)), InputError);
  EXPECT_THROW(batch.add(a, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_EQ(batch.size(), 1u);

  BatchSettings s;
  s.simulation.duration = 1;
  s.simulation.integrator.dt = 0;
  EXPECT_THROW(batchShape(batch, s), InputError);
  s.simulation.integrator.dt = 0.1;
  s.simulation.outputEvery = 0;
  EXPECT_THROW(batchShape(batch, s), InputError);
  s.simulation.outputEvery = 1;
  s.simulation.integrator.kind = IntegratorSettings::Kind::kRKF45;  // the batch integrates with RK4 only
  EXPECT_THROW(batchShape(batch, s), InputError);
  s.simulation.integrator.kind = IntegratorSettings::Kind::kRK4;
  EXPECT_THROW(batchRollout(batch, s, {}), std::invalid_argument);  // no final-state array
  EXPECT_THROW(batchRollout(BatchModel(), s, {}), std::invalid_argument);
}

}  // namespace
}  // namespace backsub
