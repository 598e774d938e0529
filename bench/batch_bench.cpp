// BatchRollout (issue 12): 256 instances of the (10, 10) spacecraft, 1000 RK4 steps each, as one
// batch rollout (SIMD lanes x threads) and, for comparison in the same binary, as sequential
// single-instance runs of integrate(). Throughput is the items_per_second counter
// (instance-steps per second).
#include <backsub/batch.h>
#include <backsub/integrators.h>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "random_system.h"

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

// state.range(0): threads; range(1): SIMD target (0 sse2, 1 avx2).
void batchRollout(benchmark::State& state) {
  const BatchModel& batch = dispersedBatch();
  BatchSettings s;
  s.dt = kDt;
  s.duration = kDuration;
  s.outputEvery = kOutputEvery;
  s.threads = static_cast<unsigned>(state.range(0));
  s.simd = state.range(1) ? SimdTarget::kAvx2 : SimdTarget::kSse2;
  if (!cpuSupports(*s.simd)) {
    state.SkipWithError("this CPU lacks the SIMD target");
    return;
  }
  const BatchShape shape = batchShape(batch, s);
  std::vector<double> states(shape.instances * shape.outputs * shape.states);
  std::vector<double> diags(shape.instances * shape.outputs * BatchShape::kDiagnostics);
  std::vector<double> finals(shape.instances * shape.states);
  std::vector<std::int64_t> failed(shape.instances);
  long steps = 0;
  for (auto _ : state) {
    steps = batchRollout(batch, s, {states.data(), diags.data(), finals.data(), failed.data()}).steps;
    benchmark::DoNotOptimize(finals.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kInstances) * steps);
}

// The same instances one after the other, each with integrate() and the same outputs.
void sequentialSingleRuns(benchmark::State& state) {
  const BatchModel& batch = dispersedBatch();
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
      steps = integrate(batch.instance(i), Method::kBackSubstitution, rk4, kDuration, kOutputEvery, &x,
                        [&](double, const Eigen::VectorXd& xs) {
                          const auto d = diagnosticColumns(diagnostics(batch.instance(i), xs));
                          out.insert(out.end(), xs.data(), xs.data() + xs.size());
                          benchmark::DoNotOptimize(d.data());
                          return true;
                        }).steps;
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kInstances) * steps);
}

const bool registered = [] {
  benchmark::RegisterBenchmark("BatchRollout/Sequential", sequentialSingleRuns)
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("BatchRollout/Batch", batchRollout)
      ->ArgNames({"threads", "avx2"})
      ->Args({1, 0})->Args({1, 1})->Args({2, 1})
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  return true;
}();

}  // namespace
