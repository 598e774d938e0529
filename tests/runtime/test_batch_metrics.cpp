// Requirement metrics of the batch rollout against hand computations: a rigid hub turning about
// a principal axis under linear feedback (an overdamped second-order system whose settling time,
// peak rate and input history follow from its two real eigenvalues), a rate damper that
// saturates for a number of samples known in advance, every effector coordinate's peak and an
// underdamped slew's settling times and peak error against the full-rate history of the single
// run, and the energy balance residual against the single
// closed-loop run's E - E0 - input work - damper work at every step (and RK4's order in dt).
#include <gtest/gtest.h>

#include <backsub/batch.h>
#include <backsub/control.h>
#include <backsub/diagnostics.h>
#include <backsub/errors.h>
#include <backsub/integrators.h>
#include <backsub/metrics.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

constexpr double kDeg = M_PI / 180;

Model rigidHub() {
  HubParams hub;
  hub.mass = 100;
  hub.r_BcB_B.setZero();
  hub.I_Bc_B = Eigen::Vector3d(10, 20, 30).asDiagonal();
  return Model(hub);
}

std::vector<double> rollout(const BatchModel& batch, BatchSettings s, const std::vector<MetricRequest>& metrics,
                            std::vector<double>* saturated = nullptr) {
  s.metrics = metrics;
  const BatchShape shape = batchShape(batch, s);
  std::vector<double> finals(shape.instances * shape.states), values(shape.instances * shape.metrics);
  std::vector<double> sat(shape.instances * shape.inputs);
  std::vector<std::int64_t> failed(shape.instances);
  BatchOutputs o;
  o.finalStates = finals.data();
  o.failedStep = failed.data();
  o.metrics = values.data();
  o.saturatedTime = sat.data();
  batchRollout(batch, s, o);
  for (std::int64_t f : failed) EXPECT_EQ(f, 0);
  if (saturated) *saturated = sat;
  return values;
}

ControlSettings zAxisFeedback(double kp, double kd, double period) {
  ControlSettings c;
  c.type = ControlSettings::Kind::kLinearStateFeedback;
  c.period = period;
  c.states = {"sigma_BN_0", "sigma_BN_1", "sigma_BN_2", "omega_BN_B_0", "omega_BN_B_1", "omega_BN_B_2"};
  c.inputs = {"torque_B[2]"};
  c.K = Eigen::MatrixXd(1, 6);
  c.K << 0, 0, kp, 0, 0, kd;
  return c;
}

// I theta'' + kd theta' + (kp / 4) theta = 0 for small angles (sigma = tan(theta / 4)); from
// theta0 at rest: theta = c1 e^(s1 t) + c2 e^(s2 t) with s1, s2 the real roots.
TEST(BatchMetrics, OverdampedSlewMatchesItsEigenvalues) {
  const double I = 30, kp = 8, kd = 20, theta0 = 1.0 * kDeg, T = 40, period = 0.001;
  const double disc = std::sqrt(kd * kd - 4 * I * kp / 4);
  const double s1 = (-kd + disc) / (2 * I), s2 = (-kd - disc) / (2 * I);
  const double c1 = theta0 * s2 / (s2 - s1), c2 = -theta0 * s1 / (s2 - s1);
  const auto theta = [&](double t) { return c1 * std::exp(s1 * t) + c2 * std::exp(s2 * t); };
  const double band = 0.1 * theta0 / kDeg;  // degrees
  double lo = 0, hi = T;                    // theta decreases monotonically: one crossing
  for (int i = 0; i < 200; ++i) (theta(0.5 * (lo + hi)) / kDeg > band ? lo : hi) = 0.5 * (lo + hi);
  const double settling = 0.5 * (lo + hi);
  const double tPeakRate = std::log(-c2 * s2 * s2 / (c1 * s1 * s1)) / (s1 - s2);
  const double peakRate = std::abs(c1 * s1 * std::exp(s1 * tPeakRate) + c2 * s2 * std::exp(s2 * tPeakRate));
  // u = I theta'': the integral of u^2 over [0, T] in closed form.
  const double a = I * c1 * s1 * s1, b = I * c2 * s2 * s2;
  const auto integral = [&](double t) {
    return a * a * std::expm1(2 * s1 * t) / (2 * s1) + 2 * a * b * std::expm1((s1 + s2) * t) / (s1 + s2) +
           b * b * std::expm1(2 * s2 * t) / (2 * s2);
  };

  const Model hub = rigidHub();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hub.layout().size());
  x0(StateLayout::kAttitude + 2) = std::tan(theta0 / 4);
  BatchModel batch;
  batch.add(hub, x0, zAxisFeedback(kp, kd, period));
  BatchSettings s;
  s.simulation.integrator.dt = period;
  s.simulation.duration = T;
  s.simulation.outputEvery = 1000;
  const Eigen::Index torque = InputLayout::kTorque + 2;
  const std::vector<double> v = rollout(batch, s, {{MetricKind::kFinalPointingError},
                                                   {MetricKind::kPeakPointingError},
                                                   {MetricKind::kSettlingTime, -1, band},
                                                   {MetricKind::kPeakBodyRate},
                                                   {MetricKind::kPeakInput, torque},
                                                   {MetricKind::kRmsInput, torque}});
  // The zero-order hold delays the feedback by about half a period, 5e-4 s: relative changes of
  // that order in the decay rates, so 1e-3 relative (and 0.01 s on the settling time).
  EXPECT_NEAR(v[0], theta(T) / kDeg, 1e-3 * theta(T) / kDeg);
  EXPECT_NEAR(v[1], theta0 / kDeg, 1e-12);  // at t = 0
  EXPECT_NEAR(v[2], settling, 0.01);
  EXPECT_NEAR(v[3], peakRate / kDeg, 1e-3 * peakRate / kDeg);
  EXPECT_NEAR(v[4], kp * std::tan(theta0 / 4), 1e-12);  // the first sample's: |I theta''| is largest at rest
  EXPECT_NEAR(v[5], std::sqrt(integral(T) / T), 1e-3 * std::sqrt(integral(T) / T));
}

// u = -kd omega clipped to |u| <= L: while saturated the hub decelerates at L / I exactly (no
// gyroscopic term about a principal axis), so the samples k with kd omega(k P) > L are known.
TEST(BatchMetrics, SaturatedTimeCountsTheClippedSamples) {
  const double I = 30, kd = 200, L = 2, omega0 = 0.1033, P = 0.05;  // 27.99 samples: no tie
  ControlSettings c;
  c.type = ControlSettings::Kind::kLinearStateFeedback;
  c.period = P;
  c.states = {"omega_BN_B_2"};
  c.inputs = {"torque_B[2]"};
  c.K = Eigen::MatrixXd::Constant(1, 1, kd);
  c.limits = Eigen::VectorXd::Constant(1, L);
  const Model hub = rigidHub();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hub.layout().size());
  x0(StateLayout::kRate + 2) = omega0;
  BatchModel batch;
  batch.add(hub, x0, c);
  BatchSettings s;
  s.simulation.integrator.dt = 0.01;
  s.simulation.duration = 5;
  s.simulation.outputEvery = 100;
  const Eigen::Index torque = InputLayout::kTorque + 2;
  std::vector<double> saturated;
  const std::vector<double> v =
      rollout(batch, s, {{MetricKind::kSaturatedTime, torque}, {MetricKind::kPeakInput, torque}}, &saturated);
  const double clippedSamples = std::ceil((omega0 - L / kd) * I / (L * P));  // k = 0 .. count - 1
  EXPECT_NEAR(v[0], clippedSamples * P, 1e-12);
  EXPECT_EQ(v[0], saturated[static_cast<std::size_t>(torque)]);
  EXPECT_EQ(v[1], L);
}

// Every coordinate's peak |q| and the peak body rate against the single run's history at every
// step, for an open-loop instance and a closed-loop one.
TEST(BatchMetrics, PeaksAreOverEveryStepNotTheOutputs) {
  const Counts counts{{"hinged_rigid_body", 2}, {"linear_spring_mass_damper", 2}};
  const Model m = plausibleSpacecraft(counts, 7);
  const Eigen::VectorXd x0 = plausibleState(m, 8);
  std::vector<MetricRequest> requests{{MetricKind::kPeakBodyRate}};
  for (const CoordinateSlot& slot : m.layout().coordinateSlots()) requests.push_back({MetricKind::kPeakDeflection, slot.offset});
  BatchModel batch;
  batch.add(m, x0);
  BatchSettings s;
  s.simulation.integrator.dt = 0.01;
  s.simulation.duration = 10;
  s.simulation.outputEvery = 500;  // three outputs: peaks from them alone would be wrong
  const std::vector<double> v = rollout(batch, s, requests);
  std::vector<double> peak(requests.size(), 0.0), outputsOnly(requests.size(), 0.0);
  Eigen::VectorXd x = x0;
  IntegratorSettings rk4;
  rk4.dt = s.simulation.integrator.dt;
  long step = 0;
  integrate(m, Method::kBackSubstitution, rk4, s.simulation.duration, 1, &x, [&](double, const Eigen::VectorXd& xs) {
    for (std::size_t k = 0; k < requests.size(); ++k) {
      const double value = k == 0 ? xs.segment<3>(StateLayout::kRate).norm() / kDeg : std::abs(xs(requests[k].index));
      peak[k] = std::max(peak[k], value);
      if (step % s.simulation.outputEvery == 0) outputsOnly[k] = std::max(outputsOnly[k], value);
    }
    ++step;
    return true;
  });
  int missedByOutputs = 0;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    EXPECT_NEAR(v[k], peak[k], 1e-12 * peak[k]) << k;
    missedByOutputs += outputsOnly[k] < 0.99 * peak[k];
  }
  EXPECT_GT(missedByOutputs, 0);
}

// An underdamped slew crosses each band several times: the settling time (the line between the
// steps around the last exit), the peak and the final error are those of the single run's error
// at every step, pointingErrorDeg of each state, for bands wide and narrow (one the error never
// leaves, one it is outside of at the end).
TEST(BatchMetrics, SettlingAndPointingPeaksAreThoseOfTheErrorAtEveryStep) {
  const double theta0 = 1.0 * kDeg, T = 60, dt = 0.01;
  const Model hub = rigidHub();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(hub.layout().size());
  x0(StateLayout::kAttitude + 2) = std::tan(theta0 / 4);
  x0(StateLayout::kRate + 2) = 0.02;  // the peak error comes after t = 0
  const ControlSettings feedback = zAxisFeedback(8, 2, dt);  // damping ratio 0.13: ringing
  const std::vector<double> bands{0.05, 0.3, 0.31, 0.7, 1.0, 5.0};
  std::vector<MetricRequest> requests{{MetricKind::kFinalPointingError}, {MetricKind::kPeakPointingError}};
  for (double band : bands) requests.push_back({MetricKind::kSettlingTime, -1, band});
  BatchModel batch;
  batch.add(hub, x0, feedback);
  BatchSettings s;
  s.simulation.integrator.dt = dt;
  s.simulation.duration = T;
  s.simulation.outputEvery = 1000;
  const std::vector<double> v = rollout(batch, s, requests);

  const ScenarioControl control = makeControl(feedback, hub);
  Evaluator f(hub);
  IntegratorSettings rk4;
  rk4.dt = dt;
  std::vector<double> times, errors;
  Eigen::VectorXd x = x0;
  integrate(f, rk4, T, 1, &x, [&](double t, const Eigen::VectorXd& xs) {
    times.push_back(t);
    errors.push_back(pointingErrorDeg(xs.segment<3>(StateLayout::kAttitude), Eigen::Vector3d::Zero()));
    return true;
  }, control.loop);
  ASSERT_EQ(times.size(), 6001u);
  EXPECT_NEAR(v[0], errors.back(), 1e-12 * errors.back());
  const double peak = *std::max_element(errors.begin(), errors.end());
  EXPECT_GT(peak, 1.05 * errors.front());
  EXPECT_NEAR(v[1], peak, 1e-12 * peak);
  int crossings = 0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    double settling = 0;
    for (std::size_t i = 1; i < errors.size(); ++i) {
      const double e0 = errors[i - 1], e1 = errors[i], band = bands[b];
      if (e0 > band && e1 <= band) settling = times[i - 1] + (e0 - band) / (e0 - e1) * (times[i] - times[i - 1]);
      crossings += e0 > band && e1 <= band;
    }
    if (errors.back() > bands[b]) {
      EXPECT_EQ(v[2 + b], std::numeric_limits<double>::infinity()) << "band " << bands[b];
    } else {
      EXPECT_NEAR(v[2 + b], settling, 1e-9) << "band " << bands[b];
    }
  }
  EXPECT_GT(crossings, 8);
  EXPECT_GT(errors.back(), bands.front());   // outside 0.05 deg at the end: +inf
  EXPECT_EQ(v[2 + bands.size() - 1], 0.0);    // never leaves 5 deg
}

TEST(BatchMetrics, RequestsThatDoNotFitTheModelAreRefused) {
  const Model m = plausibleSpacecraft({{"hinged_rigid_body", 1}}, 3);
  BatchModel batch;
  batch.add(m, plausibleState(m, 4));
  BatchSettings s;
  s.simulation.integrator.dt = 0.01;
  s.simulation.duration = 0.1;
  const auto refused = [&](MetricRequest r, const std::string& needle) {
    try {
      rollout(batch, s, {{MetricKind::kPeakBodyRate}, r});
      ADD_FAILURE() << "not refused: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused({MetricKind::kPeakInput, 99}, "metrics[1].input");
  refused({MetricKind::kPeakDeflection, StateLayout::kRate}, "metrics[1].coordinate");
  refused({MetricKind::kSettlingTime, -1, 0.0}, "metrics[1].band_deg: must be > 0");
}

// The energy balance: a hub with damped panels and a slosh mass slewing under linear feedback on
// torque_B (closed loop), and the same spacecraft open loop (the dampers' work only).
struct EnergyCase {
  Model model;
  Eigen::VectorXd x0;
  ControlSettings control;
};

EnergyCase energyCase(bool closedLoop) {
  EnergyCase c{plausibleSpacecraft({{"hinged_rigid_body", 2}, {"linear_spring_mass_damper", 1}}, 11), {}, {}};
  c.x0 = plausibleState(c.model, 12);
  c.x0.segment<3>(StateLayout::kRate) *= 0.2;
  if (closedLoop) {
    c.control.type = ControlSettings::Kind::kLinearStateFeedback;
    c.control.period = 0.04;  // a whole number of steps of dt = 0.02 and 0.01
    c.control.states = {"sigma_BN_0", "sigma_BN_1", "sigma_BN_2", "omega_BN_B_0", "omega_BN_B_1", "omega_BN_B_2"};
    c.control.inputs = {"torque_B[0]", "torque_B[1]", "torque_B[2]"};
    c.control.K = Eigen::MatrixXd::Zero(3, 6);
    c.control.K.leftCols(3) = 200 * Eigen::Matrix3d::Identity();
    c.control.K.rightCols(3) = 600 * Eigen::Matrix3d::Identity();
  }
  return c;
}

// A controller that changes nothing: a single open-loop run with the loop's work integration.
class Hold : public Controller {
 public:
  void sample(double, const Eigen::VectorXd&, Eigen::VectorXd*) override {}
};

// The single run (integrate(), RK4, output at every step): the largest |E - E0 - W_in - W_damp|
// from its energy diagnostic and its InputWork, and the works at the end.
struct SingleBalance {
  double residual = 0, inputWork = 0, damperWork = 0;
};
SingleBalance singleRun(const EnergyCase& c, double dt, double duration) {
  ScenarioControl control = makeControl(c.control, c.model);
  Hold hold;
  if (!control.controller) {
    control.loop.controller = &hold;
    control.loop.period = dt;
  }
  InputWork work(c.model);
  control.loop.work = &work;
  Evaluator f(c.model);
  IntegratorSettings rk4;
  rk4.dt = dt;
  Eigen::VectorXd x = c.x0;
  const double E0 = diagnostics(c.model, x).totalEnergy;
  SingleBalance b;
  integrate(f, rk4, duration, 1, &x, [&](double, const Eigen::VectorXd& xs) {
    b.residual = std::max(b.residual, std::abs(diagnostics(c.model, xs).totalEnergy - E0 - work.work() - work.damperWork()));
    return true;
  }, control.loop);
  b.inputWork = work.work();
  b.damperWork = work.damperWork();
  return b;
}

double batchResidual(const EnergyCase& c, double dt, double duration) {
  BatchModel batch;
  batch.add(c.model, c.x0, c.control);
  BatchSettings s;
  s.simulation.integrator.dt = dt;
  s.simulation.duration = duration;
  s.simulation.outputEvery = 1000;
  return rollout(batch, s, {{MetricKind::kPeakBodyRate}, {MetricKind::kEnergyBalanceResidual}})[1];
}

// The residual is a difference of energies of about 60 J, known to a few of their ulps (7e-15 J):
// the batch's closed-loop states agree with the single run's to roundoff, not to the bit (the
// lanes), so the tolerance is 1e-14 E0 (6e-13 J, 0.3 % of the residual; measured: 1.4e-14 J
// closed loop, the same bits open loop).
TEST(BatchMetrics, EnergyBalanceResidualIsTheSingleRunsAtEveryStep) {
  for (const bool closedLoop : {true, false}) {
    const EnergyCase c = energyCase(closedLoop);
    const SingleBalance single = singleRun(c, 0.01, 10);
    const double batch = batchResidual(c, 0.01, 10);
    const double E0 = diagnostics(c.model, c.x0).totalEnergy;
    EXPECT_GT(single.residual, 20 * 1e-14 * E0) << closedLoop;  // the tolerance can tell a wrong residual
    EXPECT_NEAR(batch, single.residual, 1e-14 * std::abs(E0)) << (closedLoop ? "closed" : "open") << " loop";
  }
}

// The dampers take energy and the feedback does work, both far larger than the residual (a
// wrong sign of either work would leave about twice that work); the residual is RK4's error,
// down by about 2^4 when dt halves.
TEST(BatchMetrics, EnergyBalanceResidualIsRk4sEnergyError) {
  for (const bool closedLoop : {true, false}) {
    const EnergyCase c = energyCase(closedLoop);
    const SingleBalance single = singleRun(c, 0.01, 10);
    const double coarse = batchResidual(c, 0.02, 10), fine = batchResidual(c, 0.01, 10);
    const std::string which = closedLoop ? "closed loop" : "open loop";
    EXPECT_LT(single.damperWork, 0) << which;
    EXPECT_LT(fine, 1e-8 * std::abs(single.damperWork)) << which;
    if (closedLoop) {
      EXPECT_GT(std::abs(single.inputWork), 1e-3 * std::abs(single.damperWork)) << which;
      EXPECT_LT(fine, 1e-8 * std::abs(single.inputWork)) << which;
    }
    EXPECT_GT(coarse / fine, 8) << which << ": " << coarse << " at dt = 0.02, " << fine << " at dt = 0.01";
    std::printf("%s: residual %.3e (dt 0.02) %.3e (dt 0.01), ratio %.2f; W_in %.4e, W_damp %.4e J\n", which.c_str(),
                coarse, fine, coarse / fine, single.inputWork, single.damperWork);
  }
}

}  // namespace
}  // namespace backsub
