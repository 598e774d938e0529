#pragma once
// Closed loop (docs/control.md): controllers sampled at a period with a zero-order hold. At every
// sample time t_k = k T (the integrators land on each: RK4's period is a whole number of steps,
// RKF45 cuts its steps there) the controller is called with (t_k, x(t_k)) and returns the inputs
// u (input_layout.h); u is clipped to the loop's limits and held until the next sample.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <backsub/fields.h>
#include <backsub/model_fwd.h>

namespace backsub {

// The scenario's "control" section (docs/scenario-format.md; SPEC section 7).
struct ControlSettings {
  enum class Kind { kNone, kLinearStateFeedback, kMrpPd };
  Kind type = Kind::kNone;  // kNone: the section is absent, the run is open loop
  double period = 0;
  std::vector<std::string> states;  // linearize's state names (the CSV columns)
  std::vector<std::string> inputs;  // linearize's input names
  Eigen::MatrixXd K;                // inputs x states
  std::string K_file;               // .npz or .mat with a variable K (backsub linearize --out's format)
  std::string K_source;             // not a field: the file K was read from (K_file is then cleared)
  Eigen::VectorXd x_ref, u_ref;     // empty: zero state reference; the scenario's input values
  Eigen::VectorXd limits;           // |u_i| <= limits_i per named input; empty: none
  // mrp_pd
  double gain_K = 0, gain_P = 0;             // N m (per unit MRP), N m s
  Eigen::Vector3d sigma_RN = Eigen::Vector3d::Zero();    // reference attitude at t = 0
  Eigen::Vector3d omega_RN_N = Eigen::Vector3d::Zero();  // reference rate (constant), N components
};

// The controller types' names in scenario files: "linear_state_feedback", "mrp_pd".
const char* controlTypeName(ControlSettings::Kind kind);
// False when no controller type is called `name` ("none" is not a name a file may use).
bool parseControlTypeName(std::string_view name, ControlSettings::Kind* kind);

// Calls f(FieldSpec, member) for every field of the "control" section, in file order.
template <class Control, class F>  // ControlSettings, const or not
void visitControlFields(Control& c, F&& f) {
  using gen::ParamRule;
  f(FieldSpec{"type", FieldShape::kName, ParamRule::kAny, "", true,
              "linear_state_feedback: u = u_ref - K (x - x_ref); mrp_pd: the MRP PD attitude law"},
    c.type);
  f(FieldSpec{"period", FieldShape::kNumber, ParamRule::kPositive, "s", true,
              "sample period: the controller runs at t = 0, period, 2 period, ... and its inputs are held in between (rk4: a whole number of steps dt)"},
    c.period);
  f(FieldSpec{"states", FieldShape::kNameList, ParamRule::kAny, "", false,
              "linear_state_feedback: the states K multiplies, by linearize's names (or from K_file; sigma_BN_0..2 all three or none)"},
    c.states);
  f(FieldSpec{"inputs", FieldShape::kNameList, ParamRule::kAny, "", false,
              "the inputs the controller sets, by linearize's names (or from K_file); the others keep their scenario values"},
    c.inputs);
  f(FieldSpec{"K", FieldShape::kMatrix, ParamRule::kAny, "", false,
              "linear_state_feedback: the gain, one row per input, one column per state (or K_file)"},
    c.K);
  f(FieldSpec{"K_file", FieldShape::kText, ParamRule::kAny, "", false,
              "linear_state_feedback: a .npz or .mat file holding K (and optionally state_names and input_names), relative to the scenario file"},
    c.K_file);
  f(FieldSpec{"x_ref", FieldShape::kVector, ParamRule::kAny, "", false,
              "linear_state_feedback: the reference state, one entry per state (omitted: zero)"},
    c.x_ref);
  f(FieldSpec{"u_ref", FieldShape::kVector, ParamRule::kAny, "", false,
              "linear_state_feedback: the reference inputs, one entry per input (omitted: their scenario values)"},
    c.u_ref);
  f(FieldSpec{"limits", FieldShape::kVector, ParamRule::kNonNegative, "", false,
              "saturation: -limits_i <= u_i <= limits_i, one entry per input, in its units (omitted: none)"},
    c.limits);
  f(FieldSpec{"gain_K", FieldShape::kNumber, ParamRule::kNonNegative, "N m", false,
              "mrp_pd: the attitude gain K of -K sigma_BR"},
    c.gain_K);
  f(FieldSpec{"gain_P", FieldShape::kNumber, ParamRule::kNonNegative, "N m s", false,
              "mrp_pd: the rate gain P of -P omega_BR"},
    c.gain_P);
  f(FieldSpec{"sigma_RN", FieldShape::kVector3, ParamRule::kAny, "", false,
              "mrp_pd: the reference attitude at t = 0, MRPs"},
    c.sigma_RN);
  f(FieldSpec{"omega_RN_N", FieldShape::kVector3, ParamRule::kAny, "rad/s", false,
              "mrp_pd: the reference's constant angular velocity, N components (zero: a fixed reference)"},
    c.omega_RN_N);
}

// A controller: called at every sample time with the state there, it writes the inputs to hold
// until the next sample into *u (the whole input vector, holding the inputs in force until now;
// entries it does not set keep their values).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void sample(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) = 0;
};

// The work the inputs and the dampers do along a run, for the energy balance of closed-loop runs:
// E(t) - E(0) = inputWork(t) + damperWork(t) (gravity is part of E). The inputs' power is the
// external force and torque's on the hub's speeds (v_BN_B . force_B + omega_BN_B . torque_B)
// plus every effector's actuators'; the dampers' is every effector's: each type's generated
// loadPowers (qDot . Q of its loads of that role). The integrators add the powers at their
// stages with the stage weights, so the works are integrated to the integrator's own order.
// The closed-loop CSV's columns of InputWork: work() and damperWork() since t = 0, J.
inline constexpr const char* kInputWorkColumn = "input_work";
inline constexpr const char* kDamperWorkColumn = "damper_work";
class InputWork {
 public:
  explicit InputWork(const Model& model);
  InputWork(const InputWork&) = delete;
  InputWork& operator=(const InputWork&) = delete;
  ~InputWork();
  // The inputs' and the dampers' power at (x, u), W.
  void powers(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double* input, double* damper);
  void add(double input, double damper) {
    inputWork_ += input;
    damperWork_ += damper;
  }
  // One RK4 step of size h: the powers at its four stages, added with RK4's weights.
  void addRk4Step(double h, const std::array<double, 4>& input, const std::array<double, 4>& damper) {
    add(rk4Work(h, input), rk4Work(h, damper));
  }
  // The work over one RK4 step of size h of the powers at its four stages.
  static double rk4Work(double h, const std::array<double, 4>& p) { return h / 6 * (p[0] + 2 * p[1] + 2 * p[2] + p[3]); }
  double work() const { return inputWork_; }
  double damperWork() const { return damperWork_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double inputWork_ = 0, damperWork_ = 0;
};

// A controller with its sample period and saturation, as the integrators take it.
struct ControlLoop {
  Controller* controller = nullptr;
  double period = 0;
  Eigen::VectorXd lower, upper;  // per input (the whole vector); empty: no limits
  std::vector<std::string> names;  // input names for messages (model.inputs().names())
  InputWork* work = nullptr;       // when set, the integrators accumulate the works into it
};

// One sample of the zero-order hold, as every integrator and the batch take it: the controller's
// u at (t, x), each input clipped to the loop's limits, with `hold` seconds added to
// saturatedTime[i] (when not null: one entry per input) for every input i that was clipped. Returns -1, or the index
// of the first non-finite input the controller set (*u is then unclipped and not to be used).
Eigen::Index sampleControl(const ControlLoop& loop, double t, double hold, const Eigen::VectorXd& x,
                           Eigen::VectorXd* u, double* saturatedTime);

// MRP set of B relative to R from sigma_BN and sigma_RN (Schaub & Junkins, Analytical Mechanics
// of Space Systems, the MRP composition rule), the short way round (|sigma_BR| <= 1):
//   sigma_BR = ((1 - |r|^2) b - (1 - |b|^2) r + 2 b x r) / (1 + |r|^2 |b|^2 + 2 r.b).
// The denominator vanishes only for a 360 degree pair, which the shadow set of b avoids.
template <typename S>
Eigen::Matrix<S, 3, 1> mrpDifference(const Eigen::Matrix<S, 3, 1>& sigma_BN, const Eigen::Matrix<S, 3, 1>& sigma_RN) {
  Eigen::Matrix<S, 3, 1> b = sigma_BN;
  const Eigen::Matrix<S, 3, 1>& r = sigma_RN;
  // -> S: for an autodiff S the deduced type would be an expression holding references to the
  // lambda's temporaries, read after they are gone (ASan: stack-buffer-overflow).
  const auto den = [&]() -> S { return S(1) + r.squaredNorm() * b.squaredNorm() + S(2) * r.dot(b); };
  using std::abs;
  if (abs(den()) < S(0.1)) b = -b / b.squaredNorm();
  Eigen::Matrix<S, 3, 1> d = ((S(1) - r.squaredNorm()) * b - (S(1) - b.squaredNorm()) * r + S(2) * b.cross(r)) / den();
  if (d.squaredNorm() > S(1)) d = -d / d.squaredNorm();
  return d;
}

// u = u_ref - K (x - x_ref) over named states and inputs (SPEC section 7): the attitude entries
// of x - x_ref are the MRP set of the body relative to the reference attitude; every other entry
// is the plain difference. Allocation-free per sample.
class LinearStateFeedback : public Controller {
 public:
  // Indices into the state and input vectors; K is inputs x states. Throws InputError naming
  // control.<field> for a wrong shape or an attitude that is not all three sigma_BN entries.
  LinearStateFeedback(const Model& model, std::vector<Eigen::Index> states,
                      std::vector<Eigen::Index> inputs, Eigen::MatrixXd K, Eigen::VectorXd x_ref,
                      Eigen::VectorXd u_ref);
  void sample(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;

  const Eigen::MatrixXd& gain() const { return K_; }
  const std::vector<Eigen::Index>& states() const { return states_; }
  const std::vector<Eigen::Index>& inputs() const { return inputs_; }
  const Eigen::VectorXd& stateReference() const { return xRef_; }
  // Positions of sigma_BN_0..2 among states() (-1 each when the attitude is not named).
  const std::array<Eigen::Index, 3>& attitudePositions() const { return attitude_; }
  // x - x_ref over the named states, as sample() forms it.
  void stateError(const Eigen::VectorXd& x, Eigen::VectorXd* dx) const;

 private:
  std::vector<Eigen::Index> states_, inputs_;
  Eigen::MatrixXd K_;
  Eigen::VectorXd xRef_, uRef_;
  std::array<Eigen::Index, 3> attitude_{-1, -1, -1};  // positions of sigma_BN_0..2 in states_
  Eigen::VectorXd dx_;
};

// The MRP proportional-derivative law with gyroscopic feed-forward (Schaub & Junkins, Analytical
// Mechanics of Space Systems, 4th ed., section 8.4: the MRP feedback control law)
//   L = -K sigma_BR - P omega_BR + [omega_BN~] (I omega_BN)
// for a reference R that turns at the constant rate omega_RN_N from sigma_RN at t = 0 (omega_RN
// constant, so omegaDot_RN = 0 and the feed-forward needs no reference acceleration). I is the
// system's inertia about B at rest (the hub's plus every body's, from the model). L is commanded
// as torque_B, or, when the inputs are spinning bodies' motor torques, as reaction-wheel torques:
// the least-norm u with -G u = L, G the wheels' spin axes as columns.
class MrpPd : public Controller {
 public:
  MrpPd(const Model& model, double gainK, double gainP, const Eigen::Vector3d& sigma_RN,
        const Eigen::Vector3d& omega_RN_N, std::vector<Eigen::Index> inputs);
  void sample(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  // The commanded torque about B at (t, x), B components.
  Eigen::Vector3d torque(double t, const Eigen::VectorXd& x) const;

 private:
  double K_, P_;
  Eigen::Vector3d sigma_RN_, omega_RN_N_;
  Eigen::Matrix3d inertia_;
  std::vector<Eigen::Index> inputs_;
  bool wheels_ = false;
  Eigen::MatrixXd split_;  // wheels: u = split_ * L (the least-norm solution of -G u = L)
};

// sigma_RN(t) of a reference that turns at the constant rate omega_RN_N (N components) from
// sigma_RN at t = 0, on the short set: mrp_pd's reference.
Eigen::Vector3d turningReference(const Eigen::Vector3d& sigma_RN, const Eigen::Vector3d& omega_RN_N, double t);
// The reference attitude sigma_RN(t) a control section points at: mrp_pd's turning reference;
// linear_state_feedback's x_ref entries of sigma_BN_0..2 (zero for those not named); N (zero)
// without a controller.
Eigen::Vector3d referenceAttitude(const ControlSettings& control, double t);
// The pointing error: the angle of the rotation from R to B, degrees (4 atan |sigma_BR|, the
// short way: 0 to 180).
double pointingErrorDeg(const Eigen::Vector3d& sigma_BN, const Eigen::Vector3d& sigma_RN);
// The same from |sigma_BR|^2 (the metrics keep the squared norm and convert it once).
double pointingErrorDegFromSquared(double squaredNorm_BR);

struct LinearModel;
// The closed loop's state matrix A - B[:, inputs] K D about lin.x, D = d(x - x_ref)/dx over the
// named states (identity rows, and for the attitude the derivative of the MRP difference, by
// automatic differentiation): the linearisation of xDot = f(x, u(x)) with u held continuously.
Eigen::MatrixXd closedLoopMatrix(const LinearModel& lin, const LinearStateFeedback& controller);

// The controller and loop of a scenario's control section for its model (K_file loaded already:
// loadScenario does it). Throws InputError naming control.<field>: unknown state or input names
// (listing the known ones), K's shape (naming the shape expected and the row and column names),
// x_ref/u_ref/limits lengths, an attitude named partly.
struct ScenarioControl {
  std::unique_ptr<Controller> controller;
  ControlLoop loop;
};
ScenarioControl makeControl(const ControlSettings& settings, const Model& model);

// Reads the gain of a .npz or .mat file in the layout `backsub linearize --out` writes: a double
// variable K and, when present, the string lists state_names (K's columns) and input_names (its
// rows). Throws InputError naming `field`.
struct GainFile {
  Eigen::MatrixXd K;
  std::vector<std::string> states, inputs;
};
GainFile readGainFile(const std::string& path, const std::string& field);

}  // namespace backsub
