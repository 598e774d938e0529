#include <backsub/metrics.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <backsub/errors.h>
#include <backsub/input_layout.h>
#include <backsub/number_format.h>

namespace backsub {
namespace {

struct KindInfo {
  MetricKind kind;
  const char* name;
  const char* subject;  // what index names, or nullptr
  const char* units;    // nullptr: the subject's
};
constexpr std::array<KindInfo, kNumMetricKinds> kKinds{{
    {MetricKind::kFinalPointingError, "final_pointing_error", nullptr, "deg"},
    {MetricKind::kPeakPointingError, "peak_pointing_error", nullptr, "deg"},
    {MetricKind::kSettlingTime, "settling_time", nullptr, "s"},
    {MetricKind::kPeakBodyRate, "peak_body_rate", nullptr, "deg/s"},
    {MetricKind::kPeakInput, "peak_input", "input", nullptr},
    {MetricKind::kRmsInput, "rms_input", "input", nullptr},
    {MetricKind::kSaturatedTime, "saturated_time", "input", "s"},
    {MetricKind::kPeakDeflection, "peak_deflection", "coordinate", nullptr},
    {MetricKind::kEnergyBalanceResidual, "energy_balance_residual", nullptr, "J"},
}};

const KindInfo& info(MetricKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k;
  }
  return kKinds[0];
}

bool needsPointing(MetricKind k) {
  return k == MetricKind::kFinalPointingError || k == MetricKind::kPeakPointingError ||
         k == MetricKind::kSettlingTime;
}

}  // namespace

const char* metricKindName(MetricKind kind) { return info(kind).name; }
const char* metricSubject(MetricKind kind) { return info(kind).subject; }
const char* metricUnits(MetricKind kind) { return info(kind).units; }

bool parseMetricKindName(std::string_view name, MetricKind* kind) {
  for (const KindInfo& k : kKinds) {
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

void checkMetricRequest(const MetricRequest& r, const StateLayout& layout, Eigen::Index inputs, const std::string& where) {
  const char* subject = metricSubject(r.kind);
  if (subject && std::string(subject) == "input" && !(r.index >= 0 && r.index < inputs)) {
    throw InputError(where + ".input: " + metricKindName(r.kind) + " needs one of the model's inputs");
  }
  if (subject && std::string(subject) == "coordinate") {
    bool found = false;
    for (const CoordinateSlot& s : layout.coordinateSlots()) found = found || s.offset == r.index;
    if (!found) throw InputError(where + ".coordinate: " + metricKindName(r.kind) + " needs an effector coordinate");
  }
  if (r.kind == MetricKind::kSettlingTime && !(r.band > 0 && std::isfinite(r.band))) {
    throw InputError(where + ".band_deg: must be > 0, is " + formatRoundTrip(r.band));
  }
}

MetricAccumulator::MetricAccumulator(const std::vector<MetricRequest>& requests, const ControlSettings& control,
                                     double duration)
    : requests_(&requests), control_(&control), duration_(duration) {
  for (const MetricRequest& r : requests) {
    pointing_ = pointing_ || needsPointing(r.kind);
    rate_ = rate_ || r.kind == MetricKind::kPeakBodyRate;
    energy_ = energy_ || r.kind == MetricKind::kEnergyBalanceResidual;
    switch (r.kind) {
      case MetricKind::kSettlingTime: {
        // |sigma_BR| at the band is tan(band / 4). Up to 90 degrees the error changes by at least
        // 0.85 times the relative change of |sigma_BR|, so a margin of 1e-9 either side is far
        // wider than the conversion's rounding: outside it the squared norm decides. Wider bands
        // (the error is at most 180 degrees) compare the error itself at every step.
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const double edge = std::tan(r.band * M_PI / 720);
        settling_.push_back(r.band <= 90 ? Settling{r.band, edge * edge * (1 - 1e-9), edge * edge * (1 + 1e-9), 0.0, false}
                                         : Settling{r.band, -kInf, kInf, 0.0, false});
        break;
      }
      case MetricKind::kPeakDeflection: deflections_.push_back({r.index, 0.0}); break;
      case MetricKind::kPeakInput: peakInputs_.push_back({r.index, 0.0}); break;
      case MetricKind::kRmsInput: rmsInputs_.push_back({r.index, 0.0}); break;
      default: break;
    }
  }
  turning_ = control.type == ControlSettings::Kind::kMrpPd && control.omega_RN_N.squaredNorm() > 0;
  fixedReference_ = referenceAttitude(control, 0.0);
}

double MetricAccumulator::squaredError(double t, const double* x, std::size_t stride) const {
  Eigen::Vector3d sigma;
  for (int j = 0; j < 3; ++j) sigma(j) = x[static_cast<std::size_t>(StateLayout::kAttitude + j) * stride];
  return mrpDifference<double>(sigma, turning_ ? referenceAttitude(*control_, t) : fixedReference_).squaredNorm();
}

double MetricAccumulator::pointingError(double t, const double* x, std::size_t stride) const {
  return pointingErrorDegFromSquared(squaredError(t, x, stride));
}

void MetricAccumulator::start(const double* x, std::size_t stride, double energy) {
  for (Settling& s : settling_) {
    s.time = 0;
    s.out = false;
  }
  for (auto* peaks : {&deflections_, &peakInputs_, &rmsInputs_}) {
    for (Peak& p : *peaks) p.value = 0;
  }
  errorSq_ = peakErrorSq_ = peakRateSq_ = 0;
  energy0_ = energy;
  inputWork_ = damperWork_ = residual_ = 0;
  observe(0.0, x, stride);
}

void MetricAccumulator::observe(double t, const double* x, std::size_t stride) {
  if (pointing_) {
    const double sq = squaredError(t, x, stride);
    for (Settling& s : settling_) {
      if (sq > s.outside || (!(sq < s.inside) && pointingErrorDegFromSquared(sq) > s.band)) {
        s.out = true;
      } else if (s.out) {  // back inside: where the straight line between the steps crosses
        const double last = pointingErrorDegFromSquared(errorSq_), error = pointingErrorDegFromSquared(sq);
        s.time = lastTime_ + (last - s.band) / (last - error) * (t - lastTime_);
        s.out = false;
      }
    }
    peakErrorSq_ = std::max(peakErrorSq_, sq);
    errorSq_ = sq;
  }
  if (rate_) {
    double sq = 0;
    for (int j = 0; j < 3; ++j) {
      const double w = x[static_cast<std::size_t>(StateLayout::kRate + j) * stride];
      sq += w * w;
    }
    peakRateSq_ = std::max(peakRateSq_, sq);
  }
  for (Peak& p : deflections_) p.value = std::max(p.value, std::abs(x[static_cast<std::size_t>(p.index) * stride]));
  lastTime_ = t;
}

void MetricAccumulator::step(double t, double h, const double* x, const double* u, std::size_t stride,
                             double energy, const double* powers) {
  for (Peak& p : peakInputs_) p.value = std::max(p.value, std::abs(u[static_cast<std::size_t>(p.index) * stride]));
  for (Peak& p : rmsInputs_) {
    const double held = u[static_cast<std::size_t>(p.index) * stride];
    p.value += held * held * h;
  }
  if (energy_) {  // the works as the single run's integrator adds them (InputWork::addRk4Step)
    std::array<double, 4> input, damper;
    for (std::size_t s = 0; s < 4; ++s) {
      input[s] = powers[2 * s * stride];
      damper[s] = powers[(2 * s + 1) * stride];
    }
    inputWork_ += InputWork::rk4Work(h, input);
    damperWork_ += InputWork::rk4Work(h, damper);
    const double r = std::abs(energy - energy0_ - inputWork_ - damperWork_);
    if (std::isnan(r) || r > residual_) residual_ = r;  // NaN (an energy that overflowed) sticks
  }
  observe(t, x, stride);
}

void MetricAccumulator::finish(const double* saturatedTime, double* values) const {
  auto settling = settling_.begin();
  auto deflection = deflections_.begin(), peakInput = peakInputs_.begin(), rmsInput = rmsInputs_.begin();
  for (std::size_t k = 0; k < requests_->size(); ++k) {
    const MetricRequest& r = (*requests_)[k];
    double& v = values[k];
    switch (r.kind) {
      case MetricKind::kFinalPointingError: v = pointingErrorDegFromSquared(errorSq_); break;
      case MetricKind::kPeakPointingError: v = pointingErrorDegFromSquared(peakErrorSq_); break;
      case MetricKind::kSettlingTime:
        v = settling->out ? std::numeric_limits<double>::infinity() : settling->time;
        ++settling;
        break;
      case MetricKind::kPeakBodyRate: v = std::sqrt(peakRateSq_) * 180 / M_PI; break;
      case MetricKind::kPeakInput: v = (peakInput++)->value; break;
      case MetricKind::kRmsInput: {
        const double integral = (rmsInput++)->value;
        v = duration_ > 0 ? std::sqrt(integral / duration_) : 0.0;
        break;
      }
      case MetricKind::kSaturatedTime: v = saturatedTime ? saturatedTime[static_cast<std::size_t>(r.index)] : 0.0; break;
      case MetricKind::kPeakDeflection: v = (deflection++)->value; break;
      case MetricKind::kEnergyBalanceResidual: v = residual_; break;
    }
  }
}

}  // namespace backsub
