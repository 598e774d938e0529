// Closed-loop batch rollouts against their independent reference, each instance run alone in
// closed loop with integrate(): a mix of open-loop, linear-state-feedback and MRP PD instances
// (torque_B and reaction wheels, fixed and slewing references, saturated and not, two sample
// periods) of one structure; the same bits on every SIMD target and thread count; controller
// errors refused before the run, naming the instance.
#include <gtest/gtest.h>

#include <backsub/batch.h>
#include <backsub/control.h>
#include <backsub/errors.h>
#include <backsub/integrators.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "random_system.h"
#include "simd_targets.h"

namespace backsub {
namespace {

using namespace testsupport;

const Counts kCounts{{"hinged_rigid_body", 2}, {"spinning_body", 4}, {"linear_spring_mass_damper", 1}};

std::vector<std::string> torqueNames() { return {"torque_B[0]", "torque_B[1]", "torque_B[2]"}; }

ControlSettings stateFeedback(double period, double kp, double kd, const Vec3& sigma_ref, double limit) {
  ControlSettings c;
  c.type = ControlSettings::Kind::kLinearStateFeedback;
  c.period = period;
  c.states = {"sigma_BN_0", "sigma_BN_1", "sigma_BN_2", "omega_BN_B_0", "omega_BN_B_1", "omega_BN_B_2"};
  c.inputs = torqueNames();
  c.K = Eigen::MatrixXd::Zero(3, 6);
  c.K.leftCols(3) = kp * Eigen::Matrix3d::Identity();
  c.K.rightCols(3) = kd * Eigen::Matrix3d::Identity();
  c.x_ref = Eigen::VectorXd::Zero(6);
  c.x_ref.head(3) = sigma_ref;
  if (limit > 0) c.limits = Eigen::VectorXd::Constant(3, limit);
  return c;
}

ControlSettings mrpPd(double period, const Vec3& sigma_RN, const Vec3& omega_RN_N, bool wheels, double limit) {
  ControlSettings c;
  c.type = ControlSettings::Kind::kMrpPd;
  c.period = period;
  c.gain_K = 40;
  c.gain_P = 250;
  c.sigma_RN = sigma_RN;
  c.omega_RN_N = omega_RN_N;
  c.inputs = wheels ? std::vector<std::string>{"spinning_bodies[0].motor_torque", "spinning_bodies[1].motor_torque",
                                               "spinning_bodies[2].motor_torque", "spinning_bodies[3].motor_torque"}
                    : torqueNames();
  if (limit > 0) c.limits = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(c.inputs.size()), limit);
  return c;
}

// Open loop first, then every controller kind; 7 instances: the last AVX2 group is partial.
std::vector<ControlSettings> mixedControls() {
  const Vec3 sigma_RN = Vec3(1, 2, 2) / 3 * std::tan(20 * M_PI / 180 / 4);
  return {ControlSettings{},
          stateFeedback(0.05, 60, 300, sigma_RN, 0),
          stateFeedback(0.1, 60, 300, sigma_RN, 2.0),  // saturates during the slew
          mrpPd(0.05, sigma_RN, Vec3::Zero(), false, 0),
          mrpPd(0.05, Vec3::Zero(), Vec3(0, 0, 0.01), false, 0),  // a turning reference
          mrpPd(0.1, sigma_RN, Vec3::Zero(), true, 0.5),         // wheels, saturated
          ControlSettings{}};
}

struct Instance {
  Model model;
  Eigen::VectorXd x0;
  ControlSettings control;
};

std::vector<Instance> mixedInstances() {
  std::vector<Instance> out;
  const std::vector<ControlSettings> controls = mixedControls();
  for (std::size_t i = 0; i < controls.size(); ++i) {
    Model m = plausibleSpacecraft(kCounts, 300 + i);
    Eigen::VectorXd x = plausibleState(m, 400 + i);
    x.segment<3>(StateLayout::kRate) *= 0.02;  // a slew from near rest
    out.push_back({m, x, controls[i]});
  }
  return out;
}

BatchSettings settings(double duration) {
  BatchSettings s;
  s.simulation.integrator.dt = 0.01;
  s.simulation.duration = duration;
  s.simulation.outputEvery = 20;
  return s;
}

struct BatchResult {
  BatchShape shape;
  BatchStats stats;
  std::vector<double> states, inputs, finals, saturated;
  std::vector<std::int64_t> failed;
};

BatchResult rollout(const BatchModel& batch, const BatchSettings& s) {
  BatchResult r;
  r.shape = batchShape(batch, s);
  r.states.resize(r.shape.instances * r.shape.outputs * r.shape.states);
  r.inputs.resize(r.shape.instances * r.shape.outputs * r.shape.inputs);
  r.finals.resize(r.shape.instances * r.shape.states);
  r.saturated.resize(r.shape.instances * r.shape.inputs);
  r.failed.resize(r.shape.instances);
  BatchOutputs o;
  o.states = r.states.data();
  o.inputs = r.inputs.data();
  o.finalStates = r.finals.data();
  o.failedStep = r.failed.data();
  o.saturatedTime = r.saturated.data();
  r.stats = batchRollout(batch, s, o);
  return r;
}

BatchModel batchOf(const std::vector<Instance>& instances) {
  BatchModel batch;
  for (const Instance& i : instances) batch.add(i.model, i.x0, i.control);
  return batch;
}

double largest(const std::vector<double>& v) {
  double m = 0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

// Each instance alone: integrate() with its scenario controller, or open loop; the states and
// the held inputs at every output, and the saturated time per input.
TEST(BatchControl, MixedClosedLoopInstancesMatchSingleClosedLoopRuns) {
  const std::vector<Instance> instances = mixedInstances();
  const BatchSettings s = settings(30.0);
  const BatchResult r = rollout(batchOf(instances), s);
  EXPECT_EQ(r.stats.controlled, 5u);
  IntegratorSettings rk4;
  rk4.dt = s.simulation.integrator.dt;
  int saturatedInstances = 0;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    ASSERT_EQ(r.failed[i], 0) << "instance " << i;
    Evaluator f(instances[i].model);
    Eigen::VectorXd x = instances[i].x0;
    std::vector<double> states, inputs;
    const auto output = [&](double, const Eigen::VectorXd& xs) {
      states.insert(states.end(), xs.data(), xs.data() + xs.size());
      inputs.insert(inputs.end(), f.inputs().data(), f.inputs().data() + f.inputs().size());
      return true;
    };
    const ScenarioControl control = makeControl(instances[i].control, instances[i].model);
    std::vector<double> saturated(r.shape.inputs, 0.0);
    if (control.controller) {
      const IntegrationStats stats = integrate(f, rk4, s.simulation.duration, s.simulation.outputEvery, &x, output, control.loop);
      if (!stats.saturatedTime.empty()) saturated = stats.saturatedTime;
    } else {
      integrate(f, rk4, s.simulation.duration, s.simulation.outputEvery, &x, output);
    }
    ASSERT_EQ(states.size(), r.shape.outputs * r.shape.states);
    ASSERT_EQ(inputs.size(), r.shape.outputs * r.shape.inputs);
    const double xScale = largest(states), uScale = largest(inputs);
    const double* bx = &r.states[i * states.size()];
    const double* bu = &r.inputs[i * inputs.size()];
    for (std::size_t j = 0; j < states.size(); ++j) {
      ASSERT_LE(std::abs(bx[j] - states[j]), 1e-12 * xScale)
          << "instance " << i << ", output " << j / r.shape.states << ", state " << j % r.shape.states;
    }
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      ASSERT_LE(std::abs(bu[j] - inputs[j]), 1e-12 * uScale + 1e-300)
          << "instance " << i << ", output " << j / r.shape.inputs << ", input " << j % r.shape.inputs;
    }
    for (std::size_t j = 0; j < r.shape.inputs; ++j) {
      EXPECT_EQ(r.saturated[i * r.shape.inputs + j], saturated[j]) << "instance " << i << ", input " << j;
      if (saturated[j] > 0) ++saturatedInstances;
    }
  }
  EXPECT_GE(saturatedInstances, 2);  // the cases meant to saturate do
}

// Every target with kernels gives SSE2's bits, on one thread and on two (docs/batch.md): the
// mixed instances three times, each copy with its own initial rates, 21 instances in 11, 6 and
// 3 lane groups. A target this CPU lacks is reported as skipped.
class BatchControlBits : public ::testing::TestWithParam<SimdTarget> {};
INSTANTIATE_TEST_SUITE_P(, BatchControlBits, ::testing::ValuesIn(kernelTargets()),
                         [](const auto& info) { return std::string(simdTargetName(info.param)); });

TEST_P(BatchControlBits, EveryTargetAndThreadCountGivesSse2sBits) {
  const SimdTarget target = GetParam();
  if (!cpuSupports(target)) GTEST_SKIP() << "this CPU does not run " << simdTargetName(target);
  static const BatchModel batch = [] {
    std::vector<Instance> instances;
    for (int copy = 0; copy < 3; ++copy) {
      for (Instance i : mixedInstances()) {
        i.x0.segment<3>(StateLayout::kRate) *= 1.0 + 0.25 * copy;
        instances.push_back(std::move(i));
      }
    }
    return batchOf(instances);
  }();
  BatchSettings s = settings(5.0);
  s.threads = 1;
  s.simd = SimdTarget::kSse2;
  static const BatchResult sse2 = rollout(batch, s);
  s.simd = target;
  const BatchResult one = rollout(batch, s);
  s.threads = 2;
  const BatchResult threaded = rollout(batch, s);
  EXPECT_EQ(one.stats.simd, target);
  EXPECT_EQ(threaded.stats.threads, 2u);
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  for (const BatchResult* r : {&one, &threaded}) {
    EXPECT_TRUE(same(sse2.states, r->states));
    EXPECT_TRUE(same(sse2.inputs, r->inputs));
    EXPECT_TRUE(same(sse2.finals, r->finals));
    EXPECT_TRUE(same(sse2.saturated, r->saturated));
  }
}

void expectRefused(std::vector<Instance> instances, const std::vector<std::string>& needles) {
  const BatchModel batch = batchOf(instances);
  try {
    checkBatchControls(batch, settings(1.0));
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
  EXPECT_THROW(rollout(batch, settings(1.0)), InputError);
}

TEST(BatchControl, BadControllersAreRefusedBeforeTheRunNamingTheInstance) {
  std::vector<Instance> base = mixedInstances();
  auto period = base;
  period[2].control.period = 0.015;  // 1.5 steps of dt = 0.01
  expectRefused(period, {"instances[2].control.period", "simulation.dt"});
  auto shape = base;
  shape[1].control.K = Eigen::MatrixXd::Ones(3, 5);
  expectRefused(shape, {"instances[1].control.K", "expected 3x6"});
  auto input = base;
  input[3].control.inputs[0] = "torque_B[7]";
  expectRefused(input, {"instances[3].control.inputs", "torque_B[7]"});
  auto nonFinite = base;
  nonFinite[1].control.K(0, 3) = std::numeric_limits<double>::infinity();  // inf * 0 at the first sample
  expectRefused(nonFinite, {"instances[1].control", "torque_B[0]", "t = 0"});
}

}  // namespace
}  // namespace backsub
