#pragma once
// Batch rollouts (docs/batch.md): many instances of one spacecraft structure (the same effector
// types and counts, gravity on or off) with their own parameters, initial states and controllers
// (a scenario's control section, closed loop per instance), integrated with fixed-step RK4
// together. SIMD lanes are instances (2 with SSE2, 4 with AVX2, chosen at
// run time: simd.h) and threads take groups of lanes, each with its own workspace.

#include <Eigen/Core>
#include <array>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <backsub/control.h>
#include <backsub/diagnostics.h>
#include <backsub/integrators.h>
#include <backsub/metrics.h>
#include <backsub/model.h>
#include <backsub/simd.h>

namespace backsub {

class BatchModel {
 public:
  // Adds an instance: a validated model and its initial state. The first instance fixes the
  // structure; a later one of another structure is refused with InputError naming
  // "instances[i]", a state of the wrong size with std::invalid_argument. Returns its index.
  // `control` (a scenario's control section; none: open loop) is checked by batchRollout, against
  // the instance's model and the settings' dt, naming "instances[i].control.<field>".
  std::size_t add(const Model& instance, const Eigen::VectorXd& x0, const ControlSettings& control = {});

  std::size_t size() const { return instances_.size(); }
  // The shared state layout (of the first instance). Throws std::logic_error when empty.
  const StateLayout& layout() const;
  const Model& instance(std::size_t i) const { return instances_.at(i); }
  const ControlSettings& control(std::size_t i) const { return controls_.at(i); }

  // Structure of arrays: one row per scalar value, one column per instance. params(block) holds
  // that layout block's parameters effector by effector, each in its type's visitParams order
  // (matrices column-major); initialStates() one row per state entry; loads() the rows of
  // the external loads in input order (InputLayout: force_B, torque_B) and then gravity mu, at
  // kGravityRow.
  using Rows = std::vector<std::vector<double>>;
  static constexpr std::size_t kGravityRow = InputLayout::kNumLoads;
  static constexpr std::size_t kNumLoadRows = kGravityRow + 1;
  const Rows& params(int block) const { return params_[static_cast<std::size_t>(block)]; }
  const Rows& initialStates() const { return states_; }
  const Rows& loads() const { return loads_; }

 private:
  std::vector<Model> instances_;  // for the diagnostics, computed per instance in double
  std::vector<ControlSettings> controls_;
  std::array<Rows, detail::kNumBlocks> params_;
  Rows states_;
  Rows loads_;
};

struct BatchSettings {
  // The scenario's simulation section: dt (the RK4 step, the last one shortened to end at
  // duration, as integrate()), duration, output_every (outputs at t = 0, every output_every-th
  // step and at the end). Its integrator must be rk4, the batch's (checked by batchShape).
  SimulationSettings simulation;
  unsigned threads = 0;    // 0: every core (std::thread::hardware_concurrency())
  std::optional<SimdTarget> simd;  // empty: the widest this CPU runs
  const volatile std::sig_atomic_t* stopRequested = nullptr;  // read before every step
  // Requirement metrics of every instance, accumulated at every step (metrics.h; checked by
  // batchRollout against the structure, naming "metrics[k]").
  std::vector<MetricRequest> metrics;
};

// Array sizes of a rollout; throws InputError naming the simulation field for invalid settings
// (the rules of integrate(), and simulation.integrator for another integrator than rk4).
struct BatchShape {
  std::size_t instances = 0, outputs = 0, states = 0;
  std::size_t inputs = 0;  // u: InputLayout::size() of the shared structure
  std::size_t metrics = 0;  // settings.metrics.size()
  static constexpr std::size_t kDiagnostics = kNumDiagnosticColumns;
};
BatchShape batchShape(const BatchModel& model, const BatchSettings& settings);
// The outputs entry of batchShape from the settings alone (before any instance exists), with
// the same checks.
std::size_t batchOutputCount(const SimulationSettings& simulation);

// Memory a batch of `instances` instances like `first` takes: each instance's stored model and
// rows, its final state and, with `histories`, its states, inputs, diagnostics and pointing error
// at every output; with `summaries` (BatchOutputs' peaks and drifts), the peaks and the pointing
// error at every output. Saturates at SIZE_MAX. An estimate within a small factor, for refusing
// early.
std::size_t batchMemoryBytes(const Model& first, std::size_t instances, std::size_t outputs, bool histories,
                             bool summaries = false);
// Throws InputError with the figure, its factors and `limitName` (how to raise maxBytes) when
// batchMemoryBytes exceeds maxBytes: before anything is built or allocated.
void checkBatchMemory(const Model& first, std::size_t instances, std::size_t outputs, bool histories,
                      std::size_t maxBytes, const std::string& limitName, bool summaries = false);

// The output times, outputs entries: the times integrate() calls its output at.
std::vector<double> batchOutputTimes(const BatchSettings& settings);

// Caller-provided arrays, C order. A null `states` or `diagnostics` is not written.
struct BatchOutputs {
  double* states = nullptr;       // [instance][output][state]; NaN once the instance failed
  double* diagnostics = nullptr;  // [instance][output][diagnosticColumnNames()]; NaN likewise
  double* finalStates = nullptr;  // [instance][state]: at the end, or the last finite state
  // [instance]: 0, or the step whose state was non-finite or at whose end the controller set a
  // non-finite input
  std::int64_t* failedStep = nullptr;
  // [instance][output][input]: u as held from that output's time on (a sample due then comes
  // first, as the CSV's u_ columns); NaN once the instance failed.
  double* inputs = nullptr;
  double* saturatedTime = nullptr;  // [instance][input]: seconds each input was clipped to its limit
  double* metrics = nullptr;        // [instance][metric]: settings.metrics' values; NaN for a failed instance
  // [instance][output]: the pointing error (control.h) at each output, degrees; NaN once failed
  double* pointingError = nullptr;
  // Over the outputs, without keeping them (a campaign's per-run summaries; NaN for a failed
  // instance): [instance][state] the largest |value| of each state entry; [instance] the largest
  // |E(t) - E(0)| and |H_N(t) - H_N(0)|, E and H_N by diagnostics()' first pass in the lanes
  // (detail::conserved: equal to diagnostics()' to rounding), the norm as ((h0^2 + h1^2) + h2^2)^(1/2).
  double* peakAbsStates = nullptr;
  double* energyDrift = nullptr;
  double* momentumDrift = nullptr;
};

struct BatchStats {
  long steps = 0;             // RK4 steps per instance
  std::size_t controlled = 0;  // instances with a controller
  std::size_t failed = 0;     // instances that became non-finite (frozen at their last state)
  SimdTarget simd = SimdTarget::kSse2;
  unsigned threads = 0;
  bool stopped = false;       // *stopRequested became nonzero; the outputs are incomplete
};

// The checks batchRollout makes of every instance's control section before anything runs (the
// controller against the instance's model, its period a whole number of steps dt, its first
// sample finite), for a caller that checks before it creates its outputs. Throws InputError
// naming "instances[i].control.<field>".
void checkBatchControls(const BatchModel& model, const BatchSettings& settings);

// Integrates every instance from t = 0 to settings.duration. An instance whose state becomes
// non-finite is flagged in failedStep and frozen; the others go on. Heap allocation happens only
// before each group of lanes starts stepping. Throws InputError for invalid settings,
// std::invalid_argument for an empty model or a missing finalStates / failedStep array.
BatchStats batchRollout(const BatchModel& model, const BatchSettings& settings,
                        const BatchOutputs& outputs);

}  // namespace backsub
