#include <backsub/integrators.h>
#include <backsub/param_rules.h>

#include <backsub/detail/rk4.h>
#include <backsub/detail/finite.h>
#include <backsub/errors.h>
#include <backsub/mrp.h>
#include <backsub/scenario.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace backsub {
namespace detail {
template <class Stage>
bool rkf45Attempt(Evaluator& f, const IntegratorSettings& settings, double h, Eigen::VectorXd* x,
                  double* hNext, RKF45Workspace* ws, Stage&& stage);
}  // namespace detail
namespace {

// Fehlberg's 4(5) pair.
constexpr double a21 = 1.0 / 4.0;
constexpr double a31 = 3.0 / 32.0, a32 = 9.0 / 32.0;
constexpr double a41 = 1932.0 / 2197.0, a42 = -7200.0 / 2197.0, a43 = 7296.0 / 2197.0;
constexpr double a51 = 439.0 / 216.0, a52 = -8.0, a53 = 3680.0 / 513.0, a54 = -845.0 / 4104.0;
constexpr double a61 = -8.0 / 27.0, a62 = 2.0, a63 = -3544.0 / 2565.0, a64 = 1859.0 / 4104.0,
                 a65 = -11.0 / 40.0;
// 5th-order weights (the solution carried forward) and 5th minus 4th (the error estimate).
constexpr double b1 = 16.0 / 135.0, b3 = 6656.0 / 12825.0, b4 = 28561.0 / 56430.0,
                 b5 = -9.0 / 50.0, b6 = 2.0 / 55.0;
constexpr double e1 = 1.0 / 360.0, e3 = -128.0 / 4275.0, e4 = -2197.0 / 75240.0, e5 = 1.0 / 50.0,
                 e6 = 2.0 / 55.0;

constexpr double kSafety = 0.9;
constexpr double kMinFactor = 0.2;
constexpr double kMaxFactor = 5.0;

// Inlined: called by every step, where it is five size comparisons.
[[gnu::always_inline]] inline void resizeAll(Eigen::Index n, std::initializer_list<Eigen::VectorXd*> vectors) {
  for (Eigen::VectorXd* v : vectors) {
    if (v->size() != n) v->resize(n);
  }
}

void requireFinite(const Eigen::VectorXd& x, double t) {
  if (!detail::allEntriesFinite(x)) {
    throw std::runtime_error("integration: the state became non-finite at t = " +
                             formatRoundTrip(t) + " s");
  }
}

bool stopNow(const volatile std::sig_atomic_t* stopRequested) {
  return stopRequested && *stopRequested != 0;
}

void validate(const IntegratorSettings& s, double duration, int outputEvery) {
  validateSimulationSettings(SimulationSettings{s, duration, outputEvery});
}

// The closed loop's sampling: the controller's inputs, checked, clipped and set on f.
class Sampler {
 public:
  Sampler(Evaluator& f, const ControlLoop* loop, double duration, IntegrationStats* stats)
      : f_(f), loop_(loop), duration_(duration), stats_(stats) {
    if (!loop_) return;
    if (!loop_->controller) throw std::invalid_argument("integrate: the control loop has no controller");
    u_ = f.inputs();
    if (loop_->lower.size() != 0) stats_->saturatedTime.assign(static_cast<std::size_t>(u_.size()), 0.0);
  }
  bool active() const { return loop_ != nullptr; }
  void sample(double t, const Eigen::VectorXd& x) {
    ++stats_->samples;
    const double hold = std::min(loop_->period, duration_ - t);
    const Eigen::Index bad = sampleControl(*loop_, t, hold, x, &u_,
                                           loop_->lower.size() != 0 ? stats_->saturatedTime.data() : nullptr);
    if (bad >= 0) {
      const std::string name = static_cast<std::size_t>(bad) < loop_->names.size()
                                   ? loop_->names[static_cast<std::size_t>(bad)] : "u[" + std::to_string(bad) + "]";
      throw InputError("control: the controller set input " + name + " to " + formatRoundTrip(u_(bad)) +
                       " at t = " + formatRoundTrip(t) + " s (inputs must be finite)");
    }
    f_.setInputs(u_);
  }

 private:
  Evaluator& f_;
  const ControlLoop* loop_;
  double duration_;
  IntegrationStats* stats_;
  Eigen::VectorXd u_;
};

// rk4Step adding the works of the step: the powers at the four stages with RK4's weights.
void rk4StepWithWork(Evaluator& f, double h, Eigen::VectorXd* x, RK4Workspace* ws, InputWork* work) {
  resizeAll(x->size(), {&ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->tmp});
  std::array<double, 4> input{}, damper{};
  int stage = 0;
  detail::rk4Stages(
      [&](const Eigen::VectorXd& in, Eigen::VectorXd* out) {
        f.derivatives(in, out);
        work->powers(in, f.inputs(), &input[static_cast<std::size_t>(stage)], &damper[static_cast<std::size_t>(stage)]);
        ++stage;
      },
      h, x, &ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->tmp);
  work->addRk4Step(h, input, damper);
  switchMrpShadowSet(x);
}

IntegrationStats integrateRK4(Evaluator& f, const IntegratorSettings& s,
                              double duration, int outputEvery, Eigen::VectorXd* x,
                              const OutputCallback& output, const ControlLoop* control,
                              const volatile std::sig_atomic_t* stopRequested) {
  IntegrationStats stats;
  Sampler sampler(f, control, duration, &stats);
  const long perSample = control ? stepsPerSample(control->period, s.dt) : 0;
  if (sampler.active()) sampler.sample(0.0, *x);
  if (output && !output(0.0, *x)) return stats;
  RK4Workspace ws;
  InputWork* work = control ? control->work : nullptr;
  const long n = stepCount(duration, s.dt);
  for (long i = 1; i <= n; ++i) {
    if (stopNow(stopRequested)) {
      stats.stopped = true;
      break;
    }
    const double h = detail::rk4StepSize(i, n, s.dt, duration);
    if (work) {
      rk4StepWithWork(f, h, x, &ws, work);
    } else {
      rk4Step(f, h, x, &ws);
    }
    ++stats.steps;
    stats.derivativeCalls += 4;
    const double t = detail::rk4StepEndTime(i, n, s.dt, duration);
    requireFinite(*x, t);
    if (sampler.active() && i % perSample == 0) sampler.sample(t, *x);
    if ((i % outputEvery == 0 || i == n) && output && !output(t, *x)) break;
  }
  return stats;
}

IntegrationStats integrateRKF45(Evaluator& f, const IntegratorSettings& s,
                                double duration, Eigen::VectorXd* x, const OutputCallback& output,
                                const ControlLoop* control,
                                const volatile std::sig_atomic_t* stopRequested) {
  IntegrationStats stats;
  Sampler sampler(f, control, duration, &stats);
  if (sampler.active()) sampler.sample(0.0, *x);
  if (output && !output(0.0, *x)) return stats;
  RKF45Workspace ws;
  InputWork* work = control ? control->work : nullptr;
  const long nOutputs = stepCount(duration, s.dt);
  long nextSample = 1;  // the sample at t = nextSample * period
  const auto sampleTime = [&](long k) { return static_cast<double>(k) * control->period; };
  // Sample and output times closer than this are one time (k period and k' dt round apart).
  const auto sameTime = [](double t) { return 1e-12 * std::max(1.0, std::abs(t)); };
  double t = 0;
  double h = s.dt;  // the controller shrinks it on the first rejections if needed
  for (long k = 1; k <= nOutputs; ++k) {
    const double tOut = detail::rk4StepEndTime(k, nOutputs, s.dt, duration);
    while (t < tOut) {
      if (stopNow(stopRequested)) {
        stats.stopped = true;
        return stats;
      }
      // A step ends at the next sample time, or the output time, whichever is first.
      const bool toSample = sampler.active() && sampleTime(nextSample) < tOut - sameTime(tOut);
      const double tEnd = toSample ? sampleTime(nextSample) : tOut;
      const double remaining = tEnd - t;
      const bool reachesOutput = h >= remaining;
      const double hTry = reachesOutput ? remaining : h;
      if (hTry <= 16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        throw std::runtime_error("rkf45: step size underflow at t = " + formatRoundTrip(t) + " s");
      }
      double hNext = hTry;
      std::array<double, 6> input{}, damper{};
      const bool accepted = detail::rkf45Attempt(f, s, hTry, x, &hNext, &ws, [&](int i, const Eigen::VectorXd& in) {
        if (work) work->powers(in, f.inputs(), &input[static_cast<std::size_t>(i)], &damper[static_cast<std::size_t>(i)]);
      });
      if (accepted && work) {
        const auto weighted = [&](const std::array<double, 6>& p) {
          return hTry * (b1 * p[0] + b3 * p[2] + b4 * p[3] + b5 * p[4] + b6 * p[5]);
        };
        work->add(weighted(input), weighted(damper));
      }
      stats.derivativeCalls += 6;
      if (accepted) {
        ++stats.steps;
        t = reachesOutput ? tEnd : t + hTry;
        requireFinite(*x, t);
        if (reachesOutput && toSample) {
          sampler.sample(t, *x);
          ++nextSample;
        }
        // A step cut short to land on an output time says nothing against the longer one.
        h = reachesOutput ? std::max(h, hNext) : hNext;
      } else {
        ++stats.rejectedSteps;
        h = hNext;
      }
    }
    // An output time that is a sample time: the sample first, so the output shows its inputs.
    if (sampler.active() && std::abs(sampleTime(nextSample) - tOut) <= sameTime(tOut)) {
      sampler.sample(t, *x);
      ++nextSample;
    }
    if (output && !output(t, *x)) break;
  }
  return stats;
}

}  // namespace

void validateSimulationSettings(const SimulationSettings& settings) {
  visitSimulationFields(settings, [](const FieldSpec& spec, const auto& value) {
    checkField("simulation", spec, value);
  });
  stepCount(settings.duration, settings.integrator.dt);
}

std::size_t outputCount(const SimulationSettings& settings) {
  validateSimulationSettings(settings);
  const auto n = static_cast<std::size_t>(stepCount(settings.duration, settings.integrator.dt));
  if (settings.integrator.kind == IntegratorSettings::Kind::kRKF45) return n + 1;
  const auto every = static_cast<std::size_t>(settings.outputEvery);
  return 1 + n / every + (n % every != 0 ? 1 : 0);
}

long stepCount(double duration, double dt) {
  // The comparison is false for NaN and infinity too, so only finite ratios reach the cast.
  const double ratio = duration / dt;
  if (!(ratio <= static_cast<double>(kMaxSteps))) {
    throw InputError("simulation.duration: duration / simulation.dt = " + formatRoundTrip(duration) +
                     " / " + formatRoundTrip(dt) + " is more than the " + std::to_string(kMaxSteps) +
                     " steps one run may take");
  }
  const double n = std::ceil(ratio - 1e-9);
  return n > 0 ? static_cast<long>(n) : 0;
}

void switchMrpShadowSet(Eigen::VectorXd* x) {
  const Vec3 sigma = x->segment<3>(StateLayout::kAttitude);
  if (sigma.squaredNorm() > 1.0) x->segment<3>(StateLayout::kAttitude) = mrpShadow(sigma);
}

void rk4Step(Evaluator& f, double h, Eigen::VectorXd* x, RK4Workspace* ws) {
  resizeAll(x->size(), {&ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->tmp});
  detail::rk4Stages([&](const Eigen::VectorXd& in, Eigen::VectorXd* out) { f.derivatives(in, out); },
                    h, x, &ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->tmp);
  switchMrpShadowSet(x);
}

namespace detail {
// rkf45Step with stage(i, state) called after each of the six derivative evaluations.
template <class Stage>
bool rkf45Attempt(Evaluator& f, const IntegratorSettings& settings, double h, Eigen::VectorXd* x,
                  double* hNext, RKF45Workspace* ws, Stage&& stage) {
  resizeAll(x->size(), {&ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->k5, &ws->k6, &ws->tmp, &ws->xNew});
  const Eigen::VectorXd& x0 = *x;
  f.derivatives(x0, &ws->k1);
  stage(0, x0);
  ws->tmp = x0 + h * (a21 * ws->k1);
  f.derivatives(ws->tmp, &ws->k2);
  stage(1, ws->tmp);
  ws->tmp = x0 + h * (a31 * ws->k1 + a32 * ws->k2);
  f.derivatives(ws->tmp, &ws->k3);
  stage(2, ws->tmp);
  ws->tmp = x0 + h * (a41 * ws->k1 + a42 * ws->k2 + a43 * ws->k3);
  f.derivatives(ws->tmp, &ws->k4);
  stage(3, ws->tmp);
  ws->tmp = x0 + h * (a51 * ws->k1 + a52 * ws->k2 + a53 * ws->k3 + a54 * ws->k4);
  f.derivatives(ws->tmp, &ws->k5);
  stage(4, ws->tmp);
  ws->tmp = x0 + h * (a61 * ws->k1 + a62 * ws->k2 + a63 * ws->k3 + a64 * ws->k4 + a65 * ws->k5);
  f.derivatives(ws->tmp, &ws->k6);
  stage(5, ws->tmp);

  ws->xNew = x0 + h * (b1 * ws->k1 + b3 * ws->k3 + b4 * ws->k4 + b5 * ws->k5 + b6 * ws->k6);
  ws->tmp = h * (e1 * ws->k1 + e3 * ws->k3 + e4 * ws->k4 + e5 * ws->k5 + e6 * ws->k6);

  double errorNorm = 0;  // max over components of |error| / allowed
  for (Eigen::Index i = 0; i < x0.size(); ++i) {
    const double scale =
        settings.absTol + settings.relTol * std::max(std::abs(x0(i)), std::abs(ws->xNew(i)));
    errorNorm = std::max(errorNorm, std::abs(ws->tmp(i)) / scale);
  }
  if (!std::isfinite(errorNorm) || !ws->xNew.allFinite()) {
    *hNext = kMinFactor * h;
    return false;
  }
  const double factor =
      errorNorm == 0 ? kMaxFactor
                     : std::clamp(kSafety * std::pow(errorNorm, -0.2), kMinFactor, kMaxFactor);
  if (errorNorm > 1.0) {
    *hNext = std::min(factor, 1.0) * h;
    return false;
  }
  *hNext = factor * h;
  *x = ws->xNew;
  switchMrpShadowSet(x);
  return true;
}

}  // namespace detail

bool rkf45Step(Evaluator& f, const IntegratorSettings& settings, double h,
               Eigen::VectorXd* x, double* hNext, RKF45Workspace* ws) {
  return detail::rkf45Attempt(f, settings, h, x, hNext, ws, [](int, const Eigen::VectorXd&) {});
}

IntegrationStats integrate(Evaluator& f, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output,
                           const volatile std::sig_atomic_t* stopRequested) {
  validate(settings, duration, outputEvery);
  if (static_cast<std::size_t>(x->size()) != static_cast<std::size_t>(f.model().layout().size())) {
    throw std::invalid_argument("integrate: state vector has " + std::to_string(x->size()) +
                                " elements, expected " + std::to_string(static_cast<std::size_t>(f.model().layout().size())));
  }
  if (settings.kind == IntegratorSettings::Kind::kRK4) {
    return integrateRK4(f, settings, duration, outputEvery, x, output, nullptr, stopRequested);
  }
  return integrateRKF45(f, settings, duration, x, output, nullptr, stopRequested);
}

IntegrationStats integrate(Evaluator& f, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output, const ControlLoop& control,
                           const volatile std::sig_atomic_t* stopRequested) {
  validate(settings, duration, outputEvery);
  checkField("control", FieldSpec{"period", FieldShape::kNumber, gen::ParamRule::kPositive, "s", true, ""},
             control.period);
  if (settings.kind == IntegratorSettings::Kind::kRK4) stepsPerSample(control.period, settings.dt);
  if (static_cast<std::size_t>(x->size()) != static_cast<std::size_t>(f.model().layout().size())) {
    throw std::invalid_argument("integrate: state vector has " + std::to_string(x->size()) +
                                " elements, expected " + std::to_string(static_cast<std::size_t>(f.model().layout().size())));
  }
  if (settings.kind == IntegratorSettings::Kind::kRK4) {
    return integrateRK4(f, settings, duration, outputEvery, x, output, &control, stopRequested);
  }
  return integrateRKF45(f, settings, duration, x, output, &control, stopRequested);
}

long stepsPerSample(double period, double dt) {
  const double ratio = period / dt;
  const double k = std::round(ratio);
  if (!(k >= 1) || std::abs(ratio - k) > 1e-9 * k || k > static_cast<double>(kMaxSteps)) {
    throw InputError("control.period: " + formatRoundTrip(period) + " s is not a whole number of RK4 steps of simulation.dt = " +
                     formatRoundTrip(dt) + " s (period / dt = " + formatRoundTrip(ratio) + ")");
  }
  return static_cast<long>(k);
}

IntegrationStats integrate(const Model& model, Method method, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output,
                           const volatile std::sig_atomic_t* stopRequested) {
  Evaluator f(model, method);
  return integrate(f, settings, duration, outputEvery, x, output, stopRequested);
}

const char* integratorName(IntegratorSettings::Kind kind) {
  return kind == IntegratorSettings::Kind::kRK4 ? "rk4" : "rkf45";
}

bool parseIntegratorName(std::string_view name, IntegratorSettings::Kind* kind) {
  for (const auto k : {IntegratorSettings::Kind::kRK4, IntegratorSettings::Kind::kRKF45}) {
    if (name == integratorName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace backsub
