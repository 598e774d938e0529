// BatchRollout (issue 12): 256 instances of the (10, 10) spacecraft, 1000 RK4 steps each, as one
// batch rollout (SIMD lanes x threads) and, for comparison in the same binary, as sequential
// single-instance runs of integrate(). Throughput is the items_per_second counter
// (instance-steps per second). ClosedLoop (issue 26): the same instances under linear state
// feedback sampled every 10 steps, one at a time and batched, and batched with six requirement
// metrics accumulated at every step, and with those and energy_balance_residual (the loads'
// powers at every RK4 stage and the energy at every step, computed in the lanes).
#include <backsub/batch.h>
#include <backsub/control.h>
#include <backsub/integrators.h>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "random_system.h"
#include "simd_targets.h"

namespace {

using namespace backsub;
constexpr std::size_t kInstances = 256;
constexpr double kDt = 1e-3;
constexpr double kDuration = 1.0;  // 1000 steps
constexpr int kOutputEvery = 100;

const BatchModel& dispersedBatch() {
  static const BatchModel batch = [] {
    BatchModel b;
    const testsupport::Counts counts{{"hinged_rigid_body", 10}, {"linear_spring_mass_damper", 10}};
    for (std::size_t i = 0; i < kInstances; ++i) {
      const Model m = testsupport::plausibleSpacecraft(counts, 1000 + i);
      b.add(m, testsupport::plausibleState(m, 2000 + i));
    }
    return b;
  }();
  return batch;
}

// Attitude and rate feedback on torque_B, sampled every 10 steps.
ControlSettings attitudeFeedback() {
  ControlSettings c;
  c.type = ControlSettings::Kind::kLinearStateFeedback;
  c.period = 10 * kDt;
  c.states = {"sigma_BN_0", "sigma_BN_1", "sigma_BN_2", "omega_BN_B_0", "omega_BN_B_1", "omega_BN_B_2"};
  c.inputs = {"torque_B[0]", "torque_B[1]", "torque_B[2]"};
  c.K = Eigen::MatrixXd::Zero(3, 6);
  c.K.leftCols(3) = 400 * Eigen::Matrix3d::Identity();
  c.K.rightCols(3) = 600 * Eigen::Matrix3d::Identity();
  return c;
}

const BatchModel& controlledBatch() {
  static const BatchModel batch = [] {
    BatchModel b;
    const BatchModel& open = dispersedBatch();
    for (std::size_t i = 0; i < open.size(); ++i) {
      Eigen::VectorXd x0(open.layout().size());
      for (Eigen::Index j = 0; j < x0.size(); ++j) x0(j) = open.initialStates()[static_cast<std::size_t>(j)][i];
      b.add(open.instance(i), x0, attitudeFeedback());
    }
    return b;
  }();
  return batch;
}

std::vector<MetricRequest> sixMetrics() {
  const Eigen::Index torque = InputLayout::kTorque;
  return {{MetricKind::kFinalPointingError}, {MetricKind::kSettlingTime, -1, 0.5}, {MetricKind::kPeakBodyRate},
          {MetricKind::kPeakInput, torque}, {MetricKind::kRmsInput, torque},
          {MetricKind::kPeakDeflection, dispersedBatch().layout().coordinateSlots().front().offset}};
}

// The batch rollout of `batch` on `target`. state.range(0): threads; range(1): without metrics
// (0), with the six (1), with the six and energy_balance_residual (2).
void batched(benchmark::State& state, const BatchModel& (*instances)(), SimdTarget target) {
  const BatchModel& batch = instances();
  BatchSettings s;
  s.simulation.integrator.dt = kDt;
  s.simulation.duration = kDuration;
  s.simulation.outputEvery = kOutputEvery;
  s.threads = static_cast<unsigned>(state.range(0));
  s.simd = target;
  if (state.range(1)) s.metrics = sixMetrics();
  if (state.range(1) == 2) s.metrics.push_back({MetricKind::kEnergyBalanceResidual});
  if (!cpuSupports(*s.simd)) {
    state.SkipWithError("this CPU lacks the SIMD target");
    return;
  }
  const BatchShape shape = batchShape(batch, s);
  std::vector<double> states(shape.instances * shape.outputs * shape.states);
  std::vector<double> diags(shape.instances * shape.outputs * BatchShape::kDiagnostics);
  std::vector<double> inputs(shape.instances * shape.outputs * shape.inputs);
  std::vector<double> finals(shape.instances * shape.states), metrics(shape.instances * shape.metrics);
  std::vector<std::int64_t> failed(shape.instances);
  BatchOutputs o{states.data(), diags.data(), finals.data(), failed.data(), inputs.data(), nullptr, metrics.data()};
  long steps = 0;
  for (auto _ : state) {
    steps = batchRollout(batch, s, o).steps;
    benchmark::DoNotOptimize(finals.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kInstances) * steps);
}

// The same instances one after the other, each with integrate() (under its controller, if any)
// and the batch's outputs.
void oneAtATime(benchmark::State& state, const BatchModel& (*instances)()) {
  const BatchModel& batch = instances();
  IntegratorSettings rk4;
  rk4.dt = kDt;
  const Eigen::Index n = batch.layout().size();
  Eigen::VectorXd x(n);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n) * 20);
  long steps = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      for (Eigen::Index j = 0; j < n; ++j) x(j) = batch.initialStates()[static_cast<std::size_t>(j)][i];
      out.clear();
      const ScenarioControl control = makeControl(batch.control(i), batch.instance(i));
      Evaluator f(batch.instance(i));
      const OutputCallback output = [&](double, const Eigen::VectorXd& xs) {
        const auto d = diagnosticColumns(diagnostics(batch.instance(i), xs));
        out.insert(out.end(), xs.data(), xs.data() + xs.size());
        benchmark::DoNotOptimize(d.data());
        return true;
      };
      steps = (control.controller ? integrate(f, rk4, kDuration, kOutputEvery, &x, output, control.loop)
                                  : integrate(f, rk4, kDuration, kOutputEvery, &x, output)).steps;
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kInstances) * steps);
}

// The batch on every target with kernels (BatchRollout/Batch/<target>), a target this CPU lacks
// reported as skipped; the sequential runs take Evaluator's default, the widest target.
const bool registered = [] {
  benchmark::RegisterBenchmark("BatchRollout/Sequential", oneAtATime, &dispersedBatch)
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  for (const SimdTarget t : testsupport::kernelTargets()) {
    benchmark::RegisterBenchmark((std::string("BatchRollout/Batch/") + simdTargetName(t)).c_str(), batched,
                                 &dispersedBatch, t)
        ->ArgNames({"threads", "metrics"})->Args({1, 0})->Args({2, 0})
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  benchmark::RegisterBenchmark("ClosedLoop/Sequential", oneAtATime, &controlledBatch)
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  for (const SimdTarget t : testsupport::kernelTargets()) {
    benchmark::RegisterBenchmark((std::string("ClosedLoop/Batch/") + simdTargetName(t)).c_str(), batched,
                                 &controlledBatch, t)
        ->ArgNames({"threads", "metrics"})->Args({1, 0})->Args({1, 1})->Args({1, 2})
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  return true;
}();

}  // namespace
