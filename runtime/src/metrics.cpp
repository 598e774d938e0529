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
    : requests_(&requests), control_(&control), duration_(duration), values_(2 * requests.size(), 0.0) {
  for (const MetricRequest& r : requests) {
    pointing_ = pointing_ || needsPointing(r.kind);
    energy_ = energy_ || r.kind == MetricKind::kEnergyBalanceResidual;
  }
  turning_ = control.type == ControlSettings::Kind::kMrpPd && control.omega_RN_N.squaredNorm() > 0;
  fixedReference_ = referenceAttitude(control, 0.0);
}

void MetricAccumulator::stage(int index, double inputPower, double damperPower) {
  inputPower_[static_cast<std::size_t>(index)] = inputPower;
  damperPower_[static_cast<std::size_t>(index)] = damperPower;
}

double MetricAccumulator::pointingError(double t, const double* x, std::size_t stride) const {
  Eigen::Vector3d sigma;
  for (int j = 0; j < 3; ++j) sigma(j) = x[static_cast<std::size_t>(StateLayout::kAttitude + j) * stride];
  return pointingErrorDeg(sigma, turning_ ? referenceAttitude(*control_, t) : fixedReference_);
}

void MetricAccumulator::start(const double* x, std::size_t stride, double energy) {
  std::fill(values_.begin(), values_.end(), 0.0);
  energy0_ = energy;
  inputWork_ = damperWork_ = residual_ = 0;
  observe(0.0, x, stride);
}

void MetricAccumulator::observe(double t, const double* x, std::size_t stride) {
  const std::size_t n = requests_->size();
  const double error = pointing_ ? pointingError(t, x, stride) : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const MetricRequest& r = (*requests_)[k];
    double& v = values_[k];
    switch (r.kind) {
      case MetricKind::kFinalPointingError: v = error; break;
      case MetricKind::kPeakPointingError: v = std::max(v, error); break;
      case MetricKind::kSettlingTime: {
        double& outside = values_[n + k];
        if (error > r.band) {
          outside = 1;
        } else if (outside != 0) {  // back inside: where the straight line between the steps crosses
          v = lastTime_ + (lastError_ - r.band) / (lastError_ - error) * (t - lastTime_);
          outside = 0;
        }
        break;
      }
      case MetricKind::kPeakBodyRate: {
        double sq = 0;
        for (int j = 0; j < 3; ++j) {
          const double w = x[static_cast<std::size_t>(StateLayout::kRate + j) * stride];
          sq += w * w;
        }
        v = std::max(v, std::sqrt(sq) * 180 / M_PI);
        break;
      }
      case MetricKind::kPeakDeflection:
        v = std::max(v, std::abs(x[static_cast<std::size_t>(r.index) * stride]));
        break;
      case MetricKind::kEnergyBalanceResidual: v = residual_; break;
      default: break;
    }
  }
  lastError_ = error;
  lastTime_ = t;
}

void MetricAccumulator::step(double t, double h, const double* x, const double* u, std::size_t stride,
                             double energy) {
  for (std::size_t k = 0; k < requests_->size(); ++k) {
    const MetricRequest& r = (*requests_)[k];
    if (r.kind != MetricKind::kPeakInput && r.kind != MetricKind::kRmsInput) continue;
    const double held = u[static_cast<std::size_t>(r.index) * stride];
    values_[k] = r.kind == MetricKind::kPeakInput ? std::max(values_[k], std::abs(held)) : values_[k] + held * held * h;
  }
  if (energy_) {  // the works as the single run's integrator adds them (InputWork::addRk4Step)
    inputWork_ += InputWork::rk4Work(h, inputPower_);
    damperWork_ += InputWork::rk4Work(h, damperPower_);
    const double r = std::abs(energy - energy0_ - inputWork_ - damperWork_);
    if (std::isnan(r) || r > residual_) residual_ = r;  // NaN (an energy that overflowed) sticks
  }
  observe(t, x, stride);
}

void MetricAccumulator::finish(const double* saturatedTime, double* values) const {
  const std::size_t n = requests_->size();
  for (std::size_t k = 0; k < n; ++k) {
    const MetricRequest& r = (*requests_)[k];
    switch (r.kind) {
      case MetricKind::kSettlingTime:
        values[k] = values_[n + k] != 0 ? std::numeric_limits<double>::infinity() : values_[k];
        break;
      case MetricKind::kRmsInput: values[k] = duration_ > 0 ? std::sqrt(values_[k] / duration_) : 0.0; break;
      case MetricKind::kSaturatedTime:
        values[k] = saturatedTime ? saturatedTime[static_cast<std::size_t>(r.index)] : 0.0;
        break;
      default: values[k] = values_[k]; break;
    }
  }
}

}  // namespace backsub
