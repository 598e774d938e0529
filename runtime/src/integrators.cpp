#include <backsub/integrators.h>
#include <backsub/param_rules.h>

#include <backsub/detail/rk4.h>
#include <backsub/errors.h>
#include <backsub/mrp.h>
#include <backsub/scenario.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace backsub {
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

void resizeAll(Eigen::Index n, std::initializer_list<Eigen::VectorXd*> vectors) {
  for (Eigen::VectorXd* v : vectors) {
    if (v->size() != n) v->resize(n);
  }
}

void requireFinite(const Eigen::VectorXd& x, double t) {
  if (!x.allFinite()) {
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

IntegrationStats integrateRK4(Evaluator& f, const IntegratorSettings& s,
                              double duration, int outputEvery, Eigen::VectorXd* x,
                              const OutputCallback& output,
                              const volatile std::sig_atomic_t* stopRequested) {
  IntegrationStats stats;
  RK4Workspace ws;
  const long n = stepCount(duration, s.dt);
  for (long i = 1; i <= n; ++i) {
    if (stopNow(stopRequested)) {
      stats.stopped = true;
      break;
    }
    const double h = detail::rk4StepSize(i, n, s.dt, duration);
    rk4Step(f, h, x, &ws);
    ++stats.steps;
    stats.derivativeCalls += 4;
    const double t = detail::rk4StepEndTime(i, n, s.dt, duration);
    requireFinite(*x, t);
    if ((i % outputEvery == 0 || i == n) && output && !output(t, *x)) break;
  }
  return stats;
}

IntegrationStats integrateRKF45(Evaluator& f, const IntegratorSettings& s,
                                double duration, Eigen::VectorXd* x, const OutputCallback& output,
                                const volatile std::sig_atomic_t* stopRequested) {
  IntegrationStats stats;
  RKF45Workspace ws;
  const long nOutputs = stepCount(duration, s.dt);
  double t = 0;
  double h = s.dt;  // the controller shrinks it on the first rejections if needed
  for (long k = 1; k <= nOutputs; ++k) {
    const double tOut = detail::rk4StepEndTime(k, nOutputs, s.dt, duration);
    while (t < tOut) {
      if (stopNow(stopRequested)) {
        stats.stopped = true;
        return stats;
      }
      const double remaining = tOut - t;
      const bool reachesOutput = h >= remaining;
      const double hTry = reachesOutput ? remaining : h;
      if (hTry <= 16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        throw std::runtime_error("rkf45: step size underflow at t = " + formatRoundTrip(t) + " s");
      }
      double hNext = hTry;
      const bool accepted = rkf45Step(f, s, hTry, x, &hNext, &ws);
      stats.derivativeCalls += 6;
      if (accepted) {
        ++stats.steps;
        t = reachesOutput ? tOut : t + hTry;
        requireFinite(*x, t);
        // A step cut short to land on an output time says nothing against the longer one.
        h = reachesOutput ? std::max(h, hNext) : hNext;
      } else {
        ++stats.rejectedSteps;
        h = hNext;
      }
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

bool rkf45Step(Evaluator& f, const IntegratorSettings& settings, double h,
               Eigen::VectorXd* x, double* hNext, RKF45Workspace* ws) {
  resizeAll(x->size(), {&ws->k1, &ws->k2, &ws->k3, &ws->k4, &ws->k5, &ws->k6, &ws->tmp, &ws->xNew});
  const Eigen::VectorXd& x0 = *x;
  f.derivatives(x0, &ws->k1);
  ws->tmp = x0 + h * (a21 * ws->k1);
  f.derivatives(ws->tmp, &ws->k2);
  ws->tmp = x0 + h * (a31 * ws->k1 + a32 * ws->k2);
  f.derivatives(ws->tmp, &ws->k3);
  ws->tmp = x0 + h * (a41 * ws->k1 + a42 * ws->k2 + a43 * ws->k3);
  f.derivatives(ws->tmp, &ws->k4);
  ws->tmp = x0 + h * (a51 * ws->k1 + a52 * ws->k2 + a53 * ws->k3 + a54 * ws->k4);
  f.derivatives(ws->tmp, &ws->k5);
  ws->tmp = x0 + h * (a61 * ws->k1 + a62 * ws->k2 + a63 * ws->k3 + a64 * ws->k4 + a65 * ws->k5);
  f.derivatives(ws->tmp, &ws->k6);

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

IntegrationStats integrate(Evaluator& f, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output,
                           const volatile std::sig_atomic_t* stopRequested) {
  validate(settings, duration, outputEvery);
  if (static_cast<std::size_t>(x->size()) != static_cast<std::size_t>(f.model().layout().size())) {
    throw std::invalid_argument("integrate: state vector has " + std::to_string(x->size()) +
                                " elements, expected " + std::to_string(static_cast<std::size_t>(f.model().layout().size())));
  }
  if (output && !output(0.0, *x)) return {};
  if (settings.kind == IntegratorSettings::Kind::kRK4) {
    return integrateRK4(f, settings, duration, outputEvery, x, output, stopRequested);
  }
  return integrateRKF45(f, settings, duration, x, output, stopRequested);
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
