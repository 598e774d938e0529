// An outside engine confirming the physics: MuJoCo 2.2.2 (mj_forward on the MJCF translation of
// bench/peer, docs/mujoco-peer.md) against backsub's back-substitution accelerations.
//
// Agreement is measured per group of the acceleration vector [rDDot_BN_N; omegaDot_BN_B; qDDot]:
// hub linear (3 entries), hub angular (3), coordinates (every theta_ddot and rho_ddot):
//   relative difference of a group = max |MuJoCo - backsub| over the group
//                                    / max |backsub| over the same group
// (over the whole vector when backsub's group is exactly zero, as for a hub at rest), and every
// group of every case must be below 1e-9.
//
// Why 1e-9 is a fair bound, not a loose one: both engines solve the same equations in double
// precision, so what separates them is rounding (measured: at most 6e-15 over these cases) plus
// the one modelling difference, the slosh particle's rotational inertia in MuJoCo
// (kPointMassInertia, 1e-15 kg m^2 per particle, see mjcf.h). Its effect is bounded in every case
// by
//   n_slosh * 1e-15 * |omegaDot_BN_B| / lambda_min(M)
// (M is backsub's system mass matrix: the extra inertia adds n * 1e-15 I3 to its hub-rotation
// block and nothing to the forcing, as the particle cannot turn relative to the hub), and the
// test checks that this bound is below 1e-13 of the largest acceleration (measured: 4e-17).
//
// The states are those of testsupport::randomState: |r_BN_N| components up to 10 m, |v_BN_N| up to
// 1 m/s. MuJoCo works in world coordinates (com offsets as differences of world positions, spatial
// velocities including the translation), so at orbital position and speed (7e6 m, 7.5 km/s) it
// loses digits that backsub, formulated relative to B, does not: docs/mujoco-peer.md.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>

#include <backsub/backsub.h>
#include <backsub/errors.h>
#include <backsub/full_matrix.h>
#include <backsub/scenario.h>

#include "mjcf.h"
#include "random_system.h"

namespace {

using backsub::Evaluator;
using backsub::InputError;
using backsub::Model;
using backsub::StateLayout;
using backsub::Vec3;
using backsub::gen::HingedRigidBody;
using backsub::gen::LinearSpringMassDamper;
using backsub::mujoco_peer::MuJoCoSystem;
namespace ts = backsub::testsupport;

constexpr double kTolerance = 1e-9;

struct GroupDifferences {
  double linear = 0, angular = 0, coordinates = 0;
  double worst() const { return std::max({linear, angular, coordinates}); }
};

// max |a - b| / max |b| over [start, start + n) (max |b| over all of b if that is 0); 0 for an
// empty group.
double groupRelative(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Eigen::Index start,
                     Eigen::Index n) {
  if (n == 0) return 0.0;
  double scale = b.segment(start, n).cwiseAbs().maxCoeff();
  if (scale == 0.0) scale = b.cwiseAbs().maxCoeff();
  const double diff = (a.segment(start, n) - b.segment(start, n)).cwiseAbs().maxCoeff();
  return diff == 0.0 ? 0.0 : diff / scale;
}

GroupDifferences compare(const Eigen::VectorXd& mujoco, const Eigen::VectorXd& backsub) {
  GroupDifferences g;
  g.linear = groupRelative(mujoco, backsub, StateLayout::kLinearAcceleration, 3);
  g.angular = groupRelative(mujoco, backsub, StateLayout::kAngularAcceleration, 3);
  g.coordinates = groupRelative(mujoco, backsub, StateLayout::kHubAccelerations,
                                backsub.size() - StateLayout::kHubAccelerations);
  return g;
}

std::string describe(const GroupDifferences& g) {
  char text[160];
  std::snprintf(text, sizeof text, "hub linear %.3g, hub angular %.3g, coordinates %.3g", g.linear,
                g.angular, g.coordinates);
  return text;
}

// Random spacecraft: 0-6 panels (random dcm_HB, r_HB_B, d, non-diagonal inertia, k, c), 0-6 slosh
// particles (random p_hat_B, r_PB_B, k, c), a random hub with r_BcB_B != 0, random external force
// and torque; random state (hub position, velocity, attitude, rates; every angle, displacement
// and rate).
struct Case {
  Model model;
  Eigen::VectorXd x;
};

Case randomCase(std::uint64_t seed) {
  ts::Rng rng(seed);
  std::uniform_int_distribution<int> count(0, 6);
  ts::Counts counts;
  counts[HingedRigidBody<double>::kTypeName] = count(rng);
  counts[LinearSpringMassDamper<double>::kTypeName] = count(rng);
  Model model = ts::randomSpacecraft(rng, counts);
  model.setExternalLoads(ts::uniformVector(rng, 100.0), ts::uniformVector(rng, 100.0));
  Eigen::VectorXd x = ts::randomState(model, rng);
  return Case{std::move(model), std::move(x)};
}

// The effect bound of the particles' rotational inertia, relative to max |acceleration|.
double pointMassInertiaBound(const Model& model, const Eigen::VectorXd& x,
                             const Eigen::VectorXd& acc) {
  const auto n = static_cast<double>(model.effectors<LinearSpringMassDamper>().size());
  Eigen::MatrixXd M;
  Eigen::VectorXd f;
  backsub::massMatrix(model, x, &M, &f);
  const double lambdaMin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff();
  const double omegaDot = acc.segment<3>(StateLayout::kAngularAcceleration).norm();
  return n * backsub::mujoco_peer::kPointMassInertia * omegaDot / lambdaMin /
         acc.cwiseAbs().maxCoeff();
}

TEST(MuJoCoAgreement, RandomSpacecraft) {
  GroupDifferences worst;
  double worstBound = 0;
  int panels = 0, slosh = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Case c = randomCase(seed);
    panels += static_cast<int>(c.model.effectors<HingedRigidBody>().size());
    slosh += static_cast<int>(c.model.effectors<LinearSpringMassDamper>().size());
    Evaluator evaluator(c.model);
    const Eigen::VectorXd expected = evaluator.accelerations(c.x);
    MuJoCoSystem mujoco(c.model);
    const GroupDifferences g = compare(mujoco.forward(c.x), expected);
    EXPECT_LT(g.worst(), kTolerance) << describe(g);
    const double bound = pointMassInertiaBound(c.model, c.x, expected);
    EXPECT_LT(bound, 1e-13);
    worstBound = std::max(worstBound, bound);
    // The reduced pipeline of the benchmark's MuJoCoSmoothDynamics rows gives the same numbers.
    MuJoCoSystem smooth(c.model);
    EXPECT_EQ(smooth.forwardSmooth(c.x), mujoco.forward(c.x));
    worst.linear = std::max(worst.linear, g.linear);
    worst.angular = std::max(worst.angular, g.angular);
    worst.coordinates = std::max(worst.coordinates, g.coordinates);
  }
  EXPECT_GT(panels, 40);  // the draws did cover panels and particles
  EXPECT_GT(slosh, 40);
  std::cout << "worst relative difference over 40 spacecraft (" << panels << " panels, " << slosh
            << " particles): hub linear " << worst.linear << ", hub angular " << worst.angular
            << ", coordinates " << worst.coordinates
            << "; largest bound of the particles' inertia effect " << worstBound << "\n";
}

// A hub alone (the free joint's conventions: position, quaternion, local angular velocity, the
// external loads moved from B to Bc) and each effector type alone.
TEST(MuJoCoAgreement, EachPartAlone) {
  for (const auto& [panels, particles] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}}) {
    for (std::uint64_t seed = 100; seed < 110; ++seed) {
      ts::Rng rng(seed);
      ts::Counts counts{{HingedRigidBody<double>::kTypeName, panels},
                        {LinearSpringMassDamper<double>::kTypeName, particles}};
      Model model = ts::randomSpacecraft(rng, counts);
      model.setExternalLoads(ts::uniformVector(rng, 100.0), ts::uniformVector(rng, 100.0));
      const Eigen::VectorXd x = ts::randomState(model, rng);
      Evaluator evaluator(model);
      MuJoCoSystem mujoco(model);
      const GroupDifferences g = compare(mujoco.forward(x), evaluator.accelerations(x));
      EXPECT_LT(g.worst(), kTolerance) << panels << " panel(s), " << particles
                                       << " particle(s), seed " << seed << ": " << describe(g);
    }
  }
}

// The example scenarios that have only a hub, panels and particles, at their initial states.
TEST(MuJoCoAgreement, ScenarioFiles) {
  for (const char* name : {"default", "panel_and_slosh", "damped", "one_panel", "one_slosh",
                           "hub_only"}) {
    const backsub::Scenario scenario =
        backsub::loadScenario(std::string(BACKSUB_SOURCE_DIR) + "/scenarios/" + name + ".json");
    const Model model = backsub::buildModel(scenario);
    const Eigen::VectorXd x = backsub::initialState(scenario, model);
    Evaluator evaluator(model);
    const Eigen::VectorXd expected = evaluator.accelerations(x);
    ASSERT_GT(expected.cwiseAbs().maxCoeff(), 0.0) << name;
    MuJoCoSystem mujoco(model);
    const GroupDifferences g = compare(mujoco.forward(x), expected);
    EXPECT_LT(g.worst(), kTolerance) << name << ": " << describe(g);
  }
}

// Closed form, independent of both engines' formulations: a hub whose center of mass is at B and a
// particle on a spring along a line through B, everything at rest, the particle displaced by rho.
// The spring pushes the two apart along p_hat: the particle at -k rho / m, the hub at +k rho / M,
// so rhoDDot = -k rho (1/m + 1/M), rDDot_BN = k rho / M p_hat_N, no rotation.
TEST(MuJoCoAgreement, TwoMassesOnASpringClosedForm) {
  backsub::HubParams hub;
  hub.mass = 500.0;
  hub.I_Bc_B = Vec3(300.0, 400.0, 350.0).asDiagonal();
  Model model(hub);
  LinearSpringMassDamper<double>::Params p;
  p.mass = 20.0;
  p.k = 80.0;
  p.c = 0.0;
  p.r_PB_B = Vec3::Zero();
  p.p_hat_B = Vec3(1.0, 2.0, -2.0) / 3.0;
  model.add<LinearSpringMassDamper>(p);
  backsub::HubState h;
  h.sigma_BN = Vec3(0.1, -0.3, 0.2);
  Eigen::VectorXd x = model.layout().pack(h);
  const double rho = 0.25;
  x[model.layout().coordinates<LinearSpringMassDamper>(0)] = rho;

  Eigen::VectorXd expected = Eigen::VectorXd::Zero(7);
  const Eigen::Matrix3d dcm_NB = backsub::dcmFromMrp(h.sigma_BN).transpose();
  expected.head<3>() = p.k * rho / hub.mass * (dcm_NB * p.p_hat_B);
  expected[6] = -p.k * rho * (1.0 / p.mass + 1.0 / hub.mass);

  MuJoCoSystem mujoco(model);
  const Eigen::VectorXd mj = mujoco.forward(x);
  Evaluator evaluator(model);
  const Eigen::VectorXd bs = evaluator.accelerations(x);
  for (Eigen::Index i = 0; i < 7; ++i) {
    EXPECT_NEAR(mj[i], expected[i], 1e-12) << "MuJoCo, acceleration " << i;
    EXPECT_NEAR(bs[i], expected[i], 1e-12) << "backsub, acceleration " << i;
  }
}

// The comparison can fail: a translation with the hinge axis reversed (theta measured the other
// way round h2, the mistake the sign convention of dcm_SH invites) gives accelerations far from
// backsub's, while the translation itself agrees, at the same random state.
TEST(MuJoCoAgreement, ReversedHingeAxisDisagrees) {
  ts::Rng rng(7);
  Model model = ts::randomSpacecraft(rng, {{HingedRigidBody<double>::kTypeName, 1}});
  const Eigen::VectorXd x = ts::randomState(model, rng);
  Evaluator evaluator(model);
  const Eigen::VectorXd expected = evaluator.accelerations(x);

  MuJoCoSystem right(model);
  EXPECT_LT(compare(right.forward(x), expected).worst(), kTolerance);

  std::string text = backsub::mujoco_peer::toMjcf(model);
  const std::string axis = "axis=\"0 1 0\"";
  ASSERT_NE(text.find(axis), std::string::npos);
  text.replace(text.find(axis), axis.size(), "axis=\"0 -1 0\"");
  MuJoCoSystem reversed(model, text);
  const GroupDifferences g = compare(reversed.forward(x), expected);
  EXPECT_GT(g.worst(), 1e-3) << describe(g);
  std::cout << "reversed hinge axis: " << describe(g) << "\n";
}

// What the translation refuses, by name; and the particle inertia is MuJoCo's smallest.
TEST(MuJoCoAgreement, RefusesOtherTypesAndGravity) {
  ts::Rng rng(3);
  Model spinning = ts::randomSpacecraft(rng, {{"spinning_body", 1}});
  try {
    backsub::mujoco_peer::toMjcf(spinning);
    ADD_FAILURE() << "a spinning_body was translated";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("spinning_bodies: ", 0), 0u) << e.what();
  }
  Model withGravity = ts::randomSpacecraft(rng, {});
  withGravity.setGravity(3.986004415e14);
  try {
    MuJoCoSystem s(withGravity);
    ADD_FAILURE() << "a model with gravity was translated";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("gravity.mu: ", 0), 0u) << e.what();
  }
}

TEST(MuJoCoAgreement, PointMassInertiaIsTheSmallestMuJoCoAccepts) {
  ts::Rng rng(5);
  Model model = ts::randomSpacecraft(rng, {{LinearSpringMassDamper<double>::kTypeName, 1}});
  const std::string text = backsub::mujoco_peer::toMjcf(model);
  mj_deleteModel(backsub::mujoco_peer::compileMjcf(text));  // accepted as translated
  char below[40];
  std::snprintf(below, sizeof below, "%.17g",
                std::nextafter(backsub::mujoco_peer::kPointMassInertia, 0.0));
  char at[40];
  std::snprintf(at, sizeof at, "%.17g", backsub::mujoco_peer::kPointMassInertia);
  std::string smaller = text;
  for (std::size_t pos; (pos = smaller.find(at)) != std::string::npos;) {
    smaller.replace(pos, std::string(at).size(), below);
  }
  ASSERT_NE(smaller, text);
  EXPECT_THROW(mj_deleteModel(backsub::mujoco_peer::compileMjcf(smaller)), std::runtime_error);
}

}  // namespace
