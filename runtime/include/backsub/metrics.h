#pragma once
// Requirement metrics of one run, accumulated at every integrator step (not from the thinned
// outputs): pointing, settling, body rate, inputs, saturation, effector deflections and the
// energy balance net of the loads' work, as a GN&C review states its requirements (docs/batch.md,
// "Metrics"). The batch rollout keeps one accumulator per instance; a single run can use one the
// same way (handing step() the loads' powers at its RK4 stages for the energy balance).

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <backsub/control.h>
#include <backsub/state_layout.h>

namespace backsub {

enum class MetricKind {
  kFinalPointingError,  // deg: the pointing error (control.h, pointingErrorDeg) at the end
  kPeakPointingError,   // deg: its largest value over every step, t = 0 included
  kSettlingTime,        // s: when the pointing error enters `band` for good (interpolated linearly
                        // between the steps around the last exit); 0 if it never leaves, +inf if
                        // it is outside at the end
  kPeakBodyRate,        // deg/s: the largest |omega_BN_B|
  kPeakInput,           // units of input `index`: the largest |u| held over a step
  kRmsInput,            // likewise: sqrt(integral of u^2 dt / duration), exact for the held inputs
  kSaturatedTime,       // s: time input `index` spent clipped to its limit
  kPeakDeflection,      // units of state entry `index` (an effector coordinate): the largest |q|
  kEnergyBalanceResidual,  // J: the largest |E(t) - E(0) - W_in(t) - W_damp(t)| (E the total
                           // energy, diagnostics.h; the works as InputWork integrates them), t = 0
                           // included: the integration's energy error net of the loads' work
};
inline constexpr int kNumMetricKinds = 9;

// The kinds' names in campaign files and Python ("final_pointing_error", ...), and their units.
const char* metricKindName(MetricKind kind);
bool parseMetricKindName(std::string_view name, MetricKind* kind);
// What the kind's `index` names: "input", "coordinate" or nullptr (none).
const char* metricSubject(MetricKind kind);
// The kind's units ("deg", "s", ...), or nullptr: those of its input or coordinate.
const char* metricUnits(MetricKind kind);

struct MetricRequest {
  MetricKind kind = MetricKind::kFinalPointingError;
  Eigen::Index index = -1;  // the input (kPeakInput, kRmsInput, kSaturatedTime) or state entry (kPeakDeflection)
  double band = 0;          // kSettlingTime: the band, degrees (> 0)
};

// Throws InputError naming `where` (e.g. "metrics[2]") when a request does not fit the model:
// an index out of range or of the wrong kind (a state entry that is not an effector coordinate),
// or a settling band that is not > 0.
void checkMetricRequest(const MetricRequest& r, const StateLayout& layout, Eigen::Index inputs, const std::string& where);

// One run's metrics, step by step. Allocation-free after construction. The energy balance's
// terms (the total energy at every step, the loads' powers at every RK4 stage) are the caller's:
// the batch rollout computes them in its lanes (detail/energy_balance.h).
//
// A step costs a few operations per request: what grows with a squared norm (the pointing error
// with |sigma_BR|^2, the body rate with |omega|^2) is tracked as that norm and converted once, by
// the same operations, at the end. The peaks are then those of converting every step, to the bit
// (sqrt and the products round monotonically; atan, accurate to its last bit, could differ there
// only where it were not monotonic). The settling band is compared on |sigma_BR|^2, with the error
// in degrees computed where that is too close to the band to tell.
class MetricAccumulator {
 public:
  MetricAccumulator(const std::vector<MetricRequest>& requests, const ControlSettings& control, double duration);
  // The initial state (t = 0) and its total energy (read by kEnergyBalanceResidual only).
  void start(const double* x, std::size_t stride, double energy);
  // True when some request needs the loads' powers at the RK4 stages and the energy at every
  // step (kEnergyBalanceResidual).
  bool needsStages() const { return energy_; }
  // After each step of size h ending at t with state x and its total energy; u the inputs held
  // over that step. With needsStages(), `powers` holds the inputs' and the dampers' power at the
  // step's four RK4 stages (InputWork::powers): stage s's at powers[2 s stride] and
  // powers[(2 s + 1) stride]; it is not read otherwise.
  void step(double t, double h, const double* x, const double* u, std::size_t stride, double energy,
            const double* powers);
  // The values in request order; saturatedTime per input (null: no limits, 0 s).
  void finish(const double* saturatedTime, double* values) const;

  // The pointing error at (t, x), degrees.
  double pointingError(double t, const double* x, std::size_t stride) const;

 private:
  struct Peak {  // the largest |x[index]| (a coordinate) or |u[index]| (an input), or sum u^2 h
    Eigen::Index index;
    double value;
  };
  struct Settling {
    double band;                 // degrees
    double inside, outside;      // |sigma_BR|^2 below `inside` is in the band, above `outside` out
    double time;                 // of the last entry into the band
    bool out;                    // outside the band at the last step
  };

  void observe(double t, const double* x, std::size_t stride);
  double squaredError(double t, const double* x, std::size_t stride) const;  // |sigma_BR|^2

  const std::vector<MetricRequest>* requests_;
  const ControlSettings* control_;
  double duration_;
  bool pointing_ = false;  // some request needs the pointing error
  bool rate_ = false;      // kPeakBodyRate
  // The reference attitude when it does not turn (it is computed once, not at every step).
  bool turning_ = false;
  Eigen::Vector3d fixedReference_ = Eigen::Vector3d::Zero();
  // One entry per request of the kind, in request order (finish() reads them in that order).
  std::vector<Settling> settling_;
  std::vector<Peak> deflections_, peakInputs_, rmsInputs_;
  double errorSq_ = 0, peakErrorSq_ = 0, peakRateSq_ = 0;  // |sigma_BR|^2 now and at most, |omega|^2 at most
  double lastTime_ = 0;
  // The energy balance: E(0), the works since t = 0, the largest residual.
  bool energy_ = false;
  double energy0_ = 0, inputWork_ = 0, damperWork_ = 0, residual_ = 0;
};

}  // namespace backsub
