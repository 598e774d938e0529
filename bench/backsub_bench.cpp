// One full derivative evaluation (state in, every acceleration out) by back-substitution and by
// the full mass matrix with four Eigen solvers, over the paper's (Ns, Np) grid.
#include <backsub/integrators.h>
#include <backsub/backsub.h>
#include <backsub/full_matrix.h>
#include <backsub/scenario.h>

#include "bench_spacecraft.h"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using backsub::Method;
using backsub::bench::grid;
using backsub::bench::kSeed;
using backsub::bench::makeSpacecraft;
using backsub::bench::makeState;

void derivativeEvaluation(benchmark::State& state, Method method) {
  std::mt19937_64 rng(kSeed);
  const backsub::Model sc =
      makeSpacecraft(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  const Eigen::VectorXd x = makeState(sc, rng);
  Eigen::VectorXd xDot(sc.layout().size());
  backsub::Evaluator evaluator(sc, method);
  for (auto _ : state) {
    evaluator.derivatives(x, &xDot);
    benchmark::DoNotOptimize(xDot.data());
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = static_cast<double>(sc.layout().numAccelerations());
}

// Back-substitution on one SIMD path (BackSubstitution above: the widest this CPU runs).
void derivativeOnTarget(benchmark::State& state, backsub::SimdTarget target) {
  if (!backsub::cpuSupports(target)) {
    state.SkipWithError("this CPU does not run this target");
    return;
  }
  std::mt19937_64 rng(20261213);
  const backsub::Model sc =
      makeSpacecraft(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  const Eigen::VectorXd x = makeState(sc, rng);
  Eigen::VectorXd xDot(sc.layout().size());
  backsub::Evaluator evaluator(sc, Method::kBackSubstitution, target);
  for (auto _ : state) {
    evaluator.derivatives(x, &xDot);
    benchmark::DoNotOptimize(xDot.data());
    benchmark::ClobberMemory();
  }
}

void rk4Step(benchmark::State& state) {
  std::mt19937_64 rng(kSeed);
  const backsub::Model sc =
      makeSpacecraft(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  Eigen::VectorXd x = makeState(sc, rng);
  const Eigen::VectorXd x0 = x;
  backsub::RK4Workspace ws;
  backsub::Evaluator evaluator(sc);
  for (auto _ : state) {
    backsub::rk4Step(evaluator, 1e-3, &x, &ws);
    benchmark::DoNotOptimize(x.data());
    state.PauseTiming();
    x = x0;
    state.ResumeTiming();
  }
}

// 1000 RK4 steps of 1 ms, open loop or closed by the built-in linear state feedback (K over every
// state onto torque_B, tiny gains so the run stays near the open loop's) sampled every 10 steps.
void integrateSteps(benchmark::State& state, bool closedLoop) {
  std::mt19937_64 rng(kSeed);
  const backsub::Model sc =
      makeSpacecraft(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  const Eigen::VectorXd x0 = makeState(sc, rng);
  const Eigen::Index n = sc.layout().size();
  std::vector<Eigen::Index> states(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) states[static_cast<std::size_t>(i)] = i;
  const std::vector<Eigen::Index> inputs{backsub::InputLayout::kTorque, backsub::InputLayout::kTorque + 1,
                                         backsub::InputLayout::kTorque + 2};
  backsub::LinearStateFeedback feedback(sc, states, inputs, Eigen::MatrixXd::Constant(3, n, 1e-3),
                                        Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(3));
  backsub::ControlLoop loop;
  loop.controller = &feedback;
  loop.period = 10e-3;
  backsub::IntegratorSettings settings;
  settings.dt = 1e-3;
  backsub::Evaluator evaluator(sc);
  for (auto _ : state) {
    Eigen::VectorXd x = x0;
    if (closedLoop) {
      backsub::integrate(evaluator, settings, 1.0, 1000, &x, nullptr, loop);
    } else {
      backsub::integrate(evaluator, settings, 1.0, 1000, &x, nullptr);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = 1000;
}

// A scenario file of N identical panels, as a user with a large model would write one.
std::string panelsScenario(int numPanels) {
  const std::string panel =
      R"({"mass": 80, "I_Sc_S": [[80, 0, 0], [0, 40, 0], [0, 0, 40]], "d": 1.5, "k": 300, "c": 0,)"
      R"( "r_HB_B": [0, 1, 0.5], "dcm_HB": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "theta": 0,)"
      R"( "theta_dot": 0})";
  std::string text =
      R"({"hub": {"mass": 750, "r_BcB_B": [0, 0, 0], "I_Bc_B": [[900, 0, 0], [0, 800, 0],)"
      R"( [0, 0, 600]], "r_BN_N": [0, 0, 0], "v_BN_N": [0, 0, 0], "sigma_BN": [0, 0, 0],)"
      R"( "omega_BN_B": [0, 0, 0]}, "hinged_rigid_bodies": [)";
  for (int i = 0; i < numPanels; ++i) text += (i ? ",\n" : "\n") + panel;
  return text + "]}\n";
}

// Loading and building must stay linear in the number of effectors: the fitted complexity
// ("BigO" rows) of these two says whether they are (building was quadratic: issue 17).
void loadScenarioText(benchmark::State& state) {
  const std::string text = panelsScenario(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const backsub::Scenario s = backsub::parseScenario(text);
    benchmark::DoNotOptimize(&s);
  }
  state.SetComplexityN(state.range(0));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}

void buildModel(benchmark::State& state) {
  const backsub::Scenario s = backsub::parseScenario(panelsScenario(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const backsub::Model model = backsub::buildModel(s);
    benchmark::DoNotOptimize(&model);
  }
  state.SetComplexityN(state.range(0));
}

const bool registered = [] {
  const std::pair<const char*, Method> methods[] = {
      {"BackSubstitution", Method::kBackSubstitution},
      {"FullMatrixHouseholderQR", Method::kHouseholderQR},
      {"FullMatrixColPivQR", Method::kColPivHouseholderQR},
      {"FullMatrixLU", Method::kPartialPivLU},
      {"FullMatrixLDLT", Method::kLDLT}};
  for (const auto& [name, method] : methods) {
    auto* b = benchmark::RegisterBenchmark(name, derivativeEvaluation, method);
    for (const auto& [ns, np] : grid()) b->Args({ns, np});
  }
  for (const backsub::SimdTarget t : backsub::simdTargets()) {
    auto* b = benchmark::RegisterBenchmark(
        (std::string("BackSubstitution_") + backsub::simdTargetName(t)).c_str(), derivativeOnTarget, t);
    for (const auto& [ns, np] : grid()) b->Args({ns, np});
  }
  benchmark::RegisterBenchmark("RK4Step", rk4Step)->Args({10, 10});
  benchmark::RegisterBenchmark("Integrate1000Steps_OpenLoop", integrateSteps, false)->Args({10, 10})->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Integrate1000Steps_ClosedLoopEvery10", integrateSteps, true)->Args({10, 10})->Unit(benchmark::kMillisecond);
  for (const auto& [name, f] : {std::pair{"LoadScenario", loadScenarioText},
                                std::pair{"BuildModel", buildModel}}) {
    benchmark::RegisterBenchmark(name, f)
        ->RangeMultiplier(4)
        ->Range(256, 16384)
        ->Complexity()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("build", BACKSUB_BUILD_INFO);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
