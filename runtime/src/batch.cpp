// The generic half of the batch rollout: instances into structure-of-arrays rows, settings, the
// worker threads and the outputs (diagnostics in double, per instance). The lanes are in
// simd/kernel_<arch>.cpp.
#include <backsub/batch.h>

#include <backsub/detail/inertial_sums.h>
#include <backsub/detail/rk4.h>
#include <backsub/dynamics.h>
#include <backsub/errors.h>
#include <backsub/integrators.h>
#include <backsub/limits.h>
#include <backsub/number_format.h>
#include <backsub/param_rules.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

#include "simd/kernel.h"

namespace backsub {

namespace {

// Appends every parameter value of `p` (visitParams order, matrices column-major) as one more
// column of rows[next], rows[next + 1], ...
template <class Effector>
void appendColumn(const typename Effector::Params& p, BatchModel::Rows* rows, std::size_t* next) {
  detail::visitParamScalars<Effector>(p, [&](double value) {
    if (*next == rows->size()) rows->emplace_back();
    (*rows)[(*next)++].push_back(value);
  });
}

void appendColumn(const Eigen::VectorXd& values, BatchModel::Rows* rows) {
  rows->resize(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) (*rows)[static_cast<std::size_t>(i)].push_back(values(i));
}

// The part of a model a batch shares: effector counts per type and whether gravity is on.
void checkSameStructure(const Model& first, const Model& other, std::size_t index) {
  const std::string where = "instances[" + std::to_string(index) + "]";
  const auto& a = first.layout().blocks();
  const auto& b = other.layout().blocks();
  for (std::size_t k = 1; k < a.size(); ++k) {
    if (a[k].count != b[k].count) {
      throw InputError(where + ": has " + std::to_string(b[k].count) + " " + b[k].listName +
                       ", the first instance " + std::to_string(a[k].count) +
                       " (a batch shares one structure)");
    }
  }
  if ((first.gravityMu() != 0) != (other.gravityMu() != 0)) {
    throw InputError(where + ".gravity.mu: gravity must be on in every instance or in none");
  }
}

class ArraySink : public detail::BatchSink {
 public:
  ArraySink(const BatchModel& model, const BatchSettings& settings, const BatchShape& shape, const BatchOutputs& out,
            const std::vector<double>& saturated, unsigned workers)
      : model_(model), shape_(shape), out_(out), times_(batchOutputTimes(settings)), saturated_(saturated),
        scratch_(workers, Eigen::VectorXd(static_cast<Eigen::Index>(shape.states))) {
    if (out.energyDrift || out.momentumDrift) initial_.resize(model.size());
    metrics_.reserve(model.size());
    for (std::size_t i = 0; i < model.size(); ++i) {
      metrics_.emplace_back(settings.metrics, model.control(i), settings.simulation.duration);
    }
  }
  // Some metric needs the loads' powers at the RK4 stages (the same requests for every instance).
  bool stages() const { return !metrics_.empty() && metrics_.front().needsStages(); }
  // Whether the kernel hands output() the conserved quantities (from the lanes, with or without the
  // diagnostics' histories, so that a drift does not depend on what else a batch keeps).
  bool drifts() const { return !initial_.empty(); }

  void output(unsigned worker, std::size_t instance, std::size_t k, const double* x, const double* u,
              std::size_t stride, bool alive, const double* conserved) override {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXd& s = scratch_[worker];
    for (Eigen::Index i = 0; i < s.size(); ++i) s(i) = alive ? x[static_cast<std::size_t>(i) * stride] : kNaN;
    const std::size_t row = instance * shape_.outputs + k;
    if (out_.states) std::copy(s.data(), s.data() + s.size(), out_.states + row * shape_.states);
    if (out_.inputs) {
      double* to = out_.inputs + row * shape_.inputs;
      for (std::size_t j = 0; j < shape_.inputs; ++j) to[j] = alive ? u[j * stride] : kNaN;
    }
    if (out_.pointingError) out_.pointingError[row] = alive ? metrics_[instance].pointingError(times_[k], x, stride) : kNaN;
    if (out_.peakAbsStates && alive) {
      double* peak = out_.peakAbsStates + instance * shape_.states;
      for (std::size_t i = 0; i < shape_.states; ++i) {
        const double a = std::abs(s(static_cast<Eigen::Index>(i)));
        peak[i] = k == 0 ? a : std::max(peak[i], a);
      }
    }
    if (out_.diagnostics) {
      double* d = out_.diagnostics + row * BatchShape::kDiagnostics;
      if (alive) {
        const auto columns = diagnosticColumns(diagnostics(model_.instance(instance), s));
        std::copy(columns.begin(), columns.end(), d);
      } else {
        std::fill(d, d + BatchShape::kDiagnostics, kNaN);
      }
    }
    if (conserved != nullptr && alive) {  // diagnostics()' first pass, from the lanes
      addDrift(instance, k, {conserved[0], Vec3(conserved[stride], conserved[2 * stride], conserved[3 * stride])});
    }
  }

  void finish(std::size_t instance, const double* x, std::size_t stride, std::int64_t failedStep) override {
    double* f = out_.finalStates + instance * shape_.states;
    for (std::size_t i = 0; i < shape_.states; ++i) f[i] = x[i * stride];
    out_.failedStep[instance] = failedStep;
    if (failedStep != 0) {  // a failed run's summaries are unknown, not those of the outputs before it failed
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      if (out_.peakAbsStates) std::fill(out_.peakAbsStates + instance * shape_.states, out_.peakAbsStates + (instance + 1) * shape_.states, kNaN);
      if (out_.energyDrift) out_.energyDrift[instance] = kNaN;
      if (out_.momentumDrift) out_.momentumDrift[instance] = kNaN;
    }
    if (out_.metrics) {
      double* m = out_.metrics + instance * shape_.metrics;
      if (failedStep == 0) {
        metrics_[instance].finish(saturated_.data() + instance * shape_.inputs, m);
      } else {
        std::fill(m, m + shape_.metrics, std::numeric_limits<double>::quiet_NaN());
      }
    }
  }

  void start(std::size_t instance, const double* x, std::size_t stride, double energy) override {
    metrics_[instance].start(x, stride, energy);
  }
  void step(std::size_t instance, double t, double h, const double* x, const double* u, std::size_t stride,
            double energy, const double* powers) override {
    metrics_[instance].step(t, h, x, u, stride, energy, powers);
  }

 private:
  struct Initial {
    double energy = 0;
    Vec3 h_N = Vec3::Zero();
  };
  void addDrift(std::size_t instance, std::size_t k, const detail::Conserved<double>& d) {
    Initial& first = initial_[instance];
    if (k == 0) first = {d.totalEnergy, d.angularMomentum_N};
    const Vec3 dh = d.angularMomentum_N - first.h_N;
    const double energy = std::abs(d.totalEnergy - first.energy);
    const double momentum = std::sqrt((dh(0) * dh(0) + dh(1) * dh(1)) + dh(2) * dh(2));
    if (out_.energyDrift) out_.energyDrift[instance] = k == 0 ? energy : std::max(out_.energyDrift[instance], energy);
    if (out_.momentumDrift) {
      out_.momentumDrift[instance] = k == 0 ? momentum : std::max(out_.momentumDrift[instance], momentum);
    }
  }

  const BatchModel& model_;
  BatchShape shape_;
  BatchOutputs out_;
  std::vector<double> times_;              // of the outputs
  const std::vector<double>& saturated_;   // [instance][input], filled by the controllers
  std::vector<MetricAccumulator> metrics_;  // per instance
  std::vector<Eigen::VectorXd> scratch_;  // per worker, sized before the threads start
  std::vector<Initial> initial_;           // per instance, for the drifts
};

// Every instance's controller (makeControl: the single runs' own), built and checked before the
// rollout, each with its held inputs and its saturated time.
class InstanceControllers : public detail::BatchControl {
 public:
  InstanceControllers(const BatchModel& model, const BatchSettings& settings, unsigned workers, double* saturatedTime)
      : duration_(settings.simulation.duration), saturated_(saturatedTime), inputs_(static_cast<std::size_t>(model.instance(0).inputs().size())),
        scratch_(workers, Eigen::VectorXd(model.layout().size())) {
    for (std::size_t i = 0; i < model.size(); ++i) {
      const std::string where = "instances[" + std::to_string(i) + "]";
      try {
        controls_.push_back(makeControl(model.control(i), model.instance(i)));
        perSample_.push_back(controls_.back().controller ? backsub::stepsPerSample(controls_.back().loop.period, settings.simulation.integrator.dt) : 0);
      } catch (const InputError& e) {
        throw InputError(where + "." + e.what());  // "control.<field>: ..."
      }
      u_.push_back(model.instance(i).inputDefaults());
      // The first sample is a function of the initial state alone: a controller that fails there
      // is refused before anything runs, as a single run refuses it.
      if (perSample_.back() != 0) {
        Eigen::VectorXd x0(model.layout().size());
        for (Eigen::Index j = 0; j < x0.size(); ++j) x0(j) = model.initialStates()[static_cast<std::size_t>(j)][i];
        Eigen::VectorXd u = u_.back();
        const Eigen::Index bad = sampleControl(controls_.back().loop, 0.0, 0.0, x0, &u, nullptr);
        if (bad >= 0) {
          throw InputError(where + ".control: the controller set input " + controls_.back().loop.names[static_cast<std::size_t>(bad)] +
                           " to " + formatRoundTrip(u(bad)) + " at t = 0 s (inputs must be finite)");
        }
      }
    }
  }
  bool any() const {
    return std::any_of(perSample_.begin(), perSample_.end(), [](long p) { return p != 0; });
  }
  std::size_t controlled() const {
    return static_cast<std::size_t>(std::count_if(perSample_.begin(), perSample_.end(), [](long p) { return p != 0; }));
  }

  long stepsPerSample(std::size_t instance) const override { return perSample_[instance]; }

  bool sample(unsigned worker, std::size_t instance, long /*step*/, double t, const double* x, double* u,
              std::size_t stride) override {
    Eigen::VectorXd& s = scratch_[worker];
    for (Eigen::Index i = 0; i < s.size(); ++i) s(i) = x[static_cast<std::size_t>(i) * stride];
    const ControlLoop& loop = controls_[instance].loop;
    Eigen::VectorXd& held = u_[instance];
    double* saturated = saturated_ && loop.lower.size() != 0 ? saturated_ + instance * inputs_ : nullptr;
    if (sampleControl(loop, t, std::min(loop.period, duration_ - t), s, &held, saturated) >= 0) return false;
    for (std::size_t j = 0; j < inputs_; ++j) u[j * stride] = held(static_cast<Eigen::Index>(j));
    return true;
  }

 private:
  double duration_;
  double* saturated_;
  std::size_t inputs_;
  std::vector<ScenarioControl> controls_;
  std::vector<long> perSample_;
  std::vector<Eigen::VectorXd> u_;
  std::vector<Eigen::VectorXd> scratch_;  // per worker
};

}  // namespace

std::size_t BatchModel::add(const Model& instance, const Eigen::VectorXd& x0, const ControlSettings& control) {
  checkStateSize(instance, x0.size());
  if (!instances_.empty()) checkSameStructure(instances_.front(), instance, instances_.size());
  std::size_t block = 0;
  instance.forEachStore([&](const auto& s) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    std::size_t next = 0;
    for (const auto& p : s.params) appendColumn<Type>(p, &params_[block], &next);
    ++block;
  });
  Eigen::VectorXd loads(kNumLoadRows);
  loads << instance.inputDefaults().head<InputLayout::kNumLoads>(), instance.gravityMu();
  appendColumn(loads, &loads_);
  appendColumn(x0, &states_);
  instances_.push_back(instance);
  controls_.push_back(control);
  return instances_.size() - 1;
}

const StateLayout& BatchModel::layout() const {
  if (instances_.empty()) throw std::logic_error("BatchModel: no instance added");
  return instances_.front().layout();
}

namespace {
// The rules of integrate() and the batch's one integrator; returns the step count.
long checkedSteps(const SimulationSettings& s) {
  validateSimulationSettings(s);
  if (s.integrator.kind != IntegratorSettings::Kind::kRK4) throw InputError("simulation.integrator: batch runs rk4 only");
  return stepCount(s.duration, s.integrator.dt);
}
}  // namespace

std::vector<double> batchOutputTimes(const BatchSettings& settings) {
  const SimulationSettings& sim = settings.simulation;
  const long n = checkedSteps(sim);
  std::vector<double> times{0.0};
  for (long i = 1; i <= n; ++i) {
    if (i % sim.outputEvery == 0 || i == n) {
      times.push_back(detail::rk4StepEndTime(i, n, sim.integrator.dt, sim.duration));
    }
  }
  return times;
}

std::size_t batchOutputCount(const SimulationSettings& simulation) {
  checkedSteps(simulation);
  return outputCount(simulation);
}

BatchShape batchShape(const BatchModel& model, const BatchSettings& s) {
  BatchShape shape;
  shape.instances = model.size();
  shape.outputs = batchOutputCount(s.simulation);
  shape.states = model.size() ? static_cast<std::size_t>(model.layout().size()) : 0;
  shape.inputs = model.size() ? static_cast<std::size_t>(model.instance(0).inputs().size()) : 0;
  shape.metrics = s.metrics.size();
  return shape;
}

namespace {
std::size_t modelBytes(const Model& m) {
  std::size_t bytes = sizeof(Model);
  m.forEachStore([&](const auto& s) {
    bytes += s.params.size() * sizeof(s.params[0]) + s.constants.size() * sizeof(s.constants[0]);
  });
  return bytes;
}
}  // namespace

std::size_t batchMemoryBytes(const Model& first, std::size_t instances, std::size_t outputs, bool histories,
                             bool summaries) {
  const std::size_t states = static_cast<std::size_t>(first.layout().size());
  std::size_t values = 0;  // the instance's rows: parameters, states, loads (one double each)
  first.forEachStore([&](const auto& s) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    for (const auto& p : s.params) detail::visitParamScalars<Type>(p, [&](const double&) { ++values; });
  });
  const std::size_t inputs = static_cast<std::size_t>(first.inputs().size());
  values += states + BatchModel::kNumLoadRows;
  std::size_t perInstance = modelBytes(first) + 2 * values * sizeof(double) + (states + inputs) * sizeof(double);
  if (summaries) perInstance += states * sizeof(double) + 2 * sizeof(double);
  if (histories || summaries) {
    const std::size_t perOutput = ((histories ? states + inputs + BatchShape::kDiagnostics : 0) + 1) * sizeof(double);
    const std::size_t h = saturatingProduct(outputs, perOutput);
    perInstance = h > std::numeric_limits<std::size_t>::max() - perInstance ? std::numeric_limits<std::size_t>::max()
                                                                            : perInstance + h;
  }
  return saturatingProduct(instances, perInstance);
}

void checkBatchMemory(const Model& first, std::size_t instances, std::size_t outputs, bool histories,
                      std::size_t maxBytes, const std::string& limitName, bool summaries) {
  const std::size_t bytes = batchMemoryBytes(first, instances, outputs, histories, summaries);
  if (bytes <= maxBytes) return;
  throw InputError("the batch would take about " + formatBytes(static_cast<double>(bytes)) + " of memory (" +
                   std::to_string(instances) + " instances x " + std::to_string(outputs) + " outputs of " +
                   std::to_string(first.layout().size()) + " states), more than the limit of " +
                   formatBytes(static_cast<double>(maxBytes)) + "; run fewer instances or outputs "
                   "(simulation.output_every, simulation.duration), or raise the limit with " + limitName);
}

void checkBatchControls(const BatchModel& model, const BatchSettings& settings) {
  if (model.size() != 0) InstanceControllers(model, settings, 1, nullptr);
}

BatchStats batchRollout(const BatchModel& model, const BatchSettings& settings, const BatchOutputs& outputs) {
  const BatchShape shape = batchShape(model, settings);
  if (model.size() == 0) throw std::invalid_argument("batchRollout: the batch has no instance");
  if (!outputs.finalStates || !outputs.failedStep) {
    throw std::invalid_argument("batchRollout: finalStates and failedStep are required");
  }
  BatchStats stats;
  stats.simd = settings.simd ? selectSimdTarget(*settings.simd, "BatchSettings.simd") : widestSimdTarget();
  if (!hasSimdKernels(stats.simd)) {  // instances are the lanes: there is no 1-lane kernel
    throw InputError(std::string("BatchSettings.simd: the batch rollout runs SIMD lanes, not ") +
                     simdTargetName(stats.simd));
  }
  const std::size_t groups = (model.size() + static_cast<std::size_t>(simdLanes(stats.simd)) - 1) /
                             static_cast<std::size_t>(simdLanes(stats.simd));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  stats.threads = static_cast<unsigned>(
      std::min<std::size_t>(settings.threads ? settings.threads : cores, groups));
  stats.steps = stepCount(settings.simulation.duration, settings.simulation.integrator.dt);

  for (std::size_t k = 0; k < settings.metrics.size(); ++k) {
    checkMetricRequest(settings.metrics[k], model.layout(), static_cast<Eigen::Index>(shape.inputs),
                       "metrics[" + std::to_string(k) + "]");
  }
  std::vector<double> saturated(shape.instances * shape.inputs, 0.0);
  InstanceControllers controllers(model, settings, stats.threads, saturated.data());
  stats.controlled = controllers.controlled();
  ArraySink sink(model, settings, shape, outputs, saturated, stats.threads);
  std::atomic<std::size_t> nextGroup{0};
  std::atomic<bool> stopped{false};
  detail::BatchJob job;
  job.model = &model;
  job.steps = stats.steps;
  job.dt = settings.simulation.integrator.dt;
  job.duration = settings.simulation.duration;
  job.outputEvery = settings.simulation.outputEvery;
  job.stopRequested = settings.stopRequested;
  job.sink = &sink;
  job.control = controllers.any() ? &controllers : nullptr;
  job.stepwise = !settings.metrics.empty();
  job.stages = sink.stages();
  job.drifts = sink.drifts();
  job.nextGroup = &nextGroup;
  job.stopped = &stopped;
  const auto run = detail::kernelsFor(stats.simd).runBatchGroups;

  // The first exception of any worker is rethrown here once every worker has stopped.
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto work = [&](unsigned worker) {
    try {
      run(job, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
      stopped = true;
    }
  };
  std::vector<std::thread> threads;
  try {
    threads.reserve(stats.threads);
    for (unsigned w = 1; w < stats.threads; ++w) threads.emplace_back(work, w);
  } catch (...) {  // no memory or thread for another worker: stop those started, then report
    stopped = true;
    for (std::thread& t : threads) t.join();
    throw;
  }
  work(0);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (outputs.saturatedTime) std::copy(saturated.begin(), saturated.end(), outputs.saturatedTime);
  stats.stopped = stopped.load();
  stats.failed = static_cast<std::size_t>(
      std::count_if(outputs.failedStep, outputs.failedStep + model.size(), [](std::int64_t s) { return s != 0; }));
  return stats;
}

}  // namespace backsub
