// Exact linear models (linearize.h) against independent references: central finite differences
// of the derivative path, closed-form natural frequencies of a panel and of a slosh mass on a
// free hub (docs/linearization.md derives them), and oscillation frequencies measured in
// nonlinear simulations of the default scenario's spacecraft.
#include <gtest/gtest.h>

#include <backsub/linearize.h>
#include <backsub/scenario.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "analytic_support.h"
#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;
using Panel = gen::HingedRigidBody<double>;
using Slosh = gen::LinearSpringMassDamper<double>;

Eigen::VectorXd derivative(const Model& model, const Eigen::VectorXd& x) {
  Workspace ws(model);
  Eigen::VectorXd xDot;
  derivatives(model, ws, x, &xDot);
  return xDot;
}

// The model with input `input` (inputNames() order: force_B, torque_B, then every actuator
// parameter in state order) moved by delta, rebuilt from the parameters.
Model withInput(const Model& model, std::size_t input, double delta) {
  Model out(model.hub());
  Vec3 force = model.externalForce_B(), torque = model.externalTorque_B();
  if (input < 3) force(static_cast<Eigen::Index>(input)) += delta;
  if (input >= 3 && input < 6) torque(static_cast<Eigen::Index>(input - 3)) += delta;
  std::size_t next = 6;
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    for (auto p : model.effectors(tag)) {
      E::visitLoadParams(p, [&](const char*, gen::ParamRole role, auto& member) {
        if (role != gen::ParamRole::kActuator) return;
        if constexpr (std::is_arithmetic_v<std::decay_t<decltype(member)>>) {
          if (next++ == input) member += delta;
        } else {
          for (Eigen::Index k = 0; k < member.size(); ++k) {
            if (next++ == input) member(k) += delta;
          }
        }
      });
      out.add(tag, p);
    }
  });
  out.setExternalLoads(force, torque);
  out.setGravity(model.gravityMu());
  return out;
}

// Largest difference over the column's largest entry (floored at 1e-9 ||J||, so an exactly zero
// column compares absolutely).
double columnError(const Eigen::VectorXd& exact, const Eigen::VectorXd& fd, double floor) {
  return (exact - fd).lpNorm<Eigen::Infinity>() / std::max(fd.lpNorm<Eigen::Infinity>(), floor);
}

void expectMatchesFiniteDifferences(const Model& model, const Eigen::VectorXd& x, const std::string& what) {
  const LinearModel lin = linearize(model, x);
  ASSERT_EQ(lin.A.rows(), x.size());
  ASSERT_EQ(lin.B.cols(), static_cast<Eigen::Index>(lin.inputs.size()));
  const double floor = 1e-9 * std::max(1.0, lin.A.cwiseAbs().maxCoeff());
  double worstA = 0, worstB = 0;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd plus = x, minus = x;
    plus(j) += h;
    minus(j) -= h;
    const Eigen::VectorXd fd = (derivative(model, plus) - derivative(model, minus)) / (2 * h);
    worstA = std::max(worstA, columnError(lin.A.col(j), fd, floor));
  }
  for (std::size_t u = 0; u < lin.inputs.size(); ++u) {
    const double h = 1e-4;  // loads of N and N m: the derivative is linear in them
    const Eigen::VectorXd fd =
        (derivative(withInput(model, u, h), x) - derivative(withInput(model, u, -h), x)) / (2 * h);
    worstB = std::max(worstB, columnError(lin.B.col(static_cast<Eigen::Index>(u)), fd, floor));
  }
  std::cout << what << ": " << x.size() << " states, " << lin.inputs.size()
            << " inputs, worst column error A " << worstA << ", B " << worstB << "\n";
  EXPECT_LT(worstA, 1e-6) << what;
  EXPECT_LT(worstB, 1e-6) << what;
}

TEST(Linearize, MatchesCentralDifferencesForEveryType) {
  Rng rng(31);
  forEachEffectorType([&](auto tag) {
    const std::string type = decltype(tag)::Effector::kTypeName;
    for (int trial = 0; trial < 3; ++trial) {
      Model model = randomSpacecraft(rng, Counts{{type, 2}});
      model.setExternalLoads(uniformVector(rng, 5), uniformVector(rng, 2));
      expectMatchesFiniteDifferences(model, randomState(model, rng), type);
    }
  });
}

TEST(Linearize, MatchesCentralDifferencesMixedWithGravity) {
  Rng rng(32);
  for (int trial = 0; trial < 3; ++trial) {
    Model model = randomSpacecraft(rng, countsOfEach(1));
    model.setExternalLoads(uniformVector(rng, 5), uniformVector(rng, 2));
    model.setGravity(3.986004415e14);
    Eigen::VectorXd x = randomState(model, rng);
    x.segment<3>(StateLayout::kPosition) = Vec3(7.0e6, -1.0e5, 2.0e5);
    expectMatchesFiniteDifferences(model, x, "every type, gravity");
  }
}

TEST(Linearize, InputsAreNamedAsSpecSectionSix) {
  Rng rng(33);
  const Model model = randomSpacecraft(rng, countsOfEach(2));
  const std::vector<std::string> names = inputNames(model);
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[0], "force_B[0]");
  EXPECT_EQ(names[5], "torque_B[2]");
  // The registry's actuators today, type by type in registry order, effector by effector: a motor
  // torque per spinning body, a motor force per slider, two motor torques per two-axis spinning
  // body, a gimbal and a wheel torque per VSCMG.
  const std::vector<std::string> actuators(names.begin() + 6, names.end());
  EXPECT_EQ(actuators, (std::vector<std::string>{
                           "spinning_bodies[0].motor_torque", "spinning_bodies[1].motor_torque",
                           "translating_bodies[0].motor_force", "translating_bodies[1].motor_force",
                           "spinning_bodies_two_dof[0].motor_torque1", "spinning_bodies_two_dof[0].motor_torque2",
                           "spinning_bodies_two_dof[1].motor_torque1", "spinning_bodies_two_dof[1].motor_torque2",
                           "vscmgs[0].gimbal_torque", "vscmgs[0].wheel_torque", "vscmgs[1].gimbal_torque",
                           "vscmgs[1].wheel_torque"}));
}

// ---- closed forms: a free hub at rest, its center of mass at B, every body in the b1-b2 plane.
constexpr double kHubMass = 700, kHubJ = 450;  // hub inertia about b3 through its center of mass

HubParams planarHub() {
  HubParams hub;
  hub.mass = kHubMass;
  hub.I_Bc_B = Vec3(500, 380, kHubJ).asDiagonal();
  return hub;
}

// The in-plane mass matrix blocks of the closed forms (docs/linearization.md): free coordinates
// r = (y, phi), effector coordinate e. A mode moves r = -M_rr^{-1} M_re e, so its kinetic energy
// is (1/2) S eDot^2 and the hub's rotation carries (1/2) J phiDot^2 of it.
struct PlanarBlocks {
  Eigen::Matrix2d M_rr;
  Eigen::Vector2d M_re;
  double M_ee;
  double schur() const { return M_ee - M_re.dot(M_rr.inverse() * M_re); }
  double hubRotationShare() const {
    const double phiPerE = -(M_rr.inverse() * M_re)(1);
    return kHubJ * phiPerE * phiPerE / schur();
  }
};

ModalAnalysis modesAtRest(const Model& model) {
  return modalAnalysis(model, linearize(model, model.layout().pack(HubState{})));
}

TEST(Linearize, HingedPanelOnFreeHubMatchesClosedForm) {
  const double m = 60, I = 25, R = 1.1, d = 1.4, k = 90;
  Panel::Params p;
  p.mass = m;
  p.I_Sc_S = Vec3(4, I, 27).asDiagonal();  // the hinge axis is s2
  p.d = d;
  p.k = k;
  p.c = 0;
  p.r_HB_B = Vec3(R, 0, 0);
  p.dcm_HB << -1, 0, 0, 0, 0, 1, 0, 1, 0;  // h1 = -b1 (the panel extends along +b1), h2 = b3
  Model model(planarHub());
  model.add<gen::HingedRigidBody>(p);
  const ModalAnalysis modal = modesAtRest(model);
  const double M = kHubMass, J = kHubJ;
  const double omega = std::sqrt(k * ((M + m) * (I + J) + M * m * (R + d) * (R + d)) /
                                 ((M + m) * I * J + M * m * (I * R * R + J * d * d)));
  ASSERT_EQ(modal.modes.size(), 1u);
  EXPECT_EQ(modal.rigidBodyModes, 12);
  const Mode& mode = modal.modes[0];
  std::cout << "panel on free hub: " << mode.frequencyRadPerS << " rad/s, closed form " << omega
            << ", relative error " << mode.frequencyRadPerS / omega - 1 << "\n";
  EXPECT_NEAR(mode.frequencyRadPerS, omega, 1e-10 * omega);
  EXPECT_NEAR(mode.dampingRatio, 0, 1e-10);
  EXPECT_EQ(mode.largest.front().name, "hinged_rigid_bodies_0_theta");
  PlanarBlocks blocks;
  blocks.M_rr << M + m, m * (R + d), m * (R + d), J + m * (R + d) * (R + d) + I;
  blocks.M_re << m * d, m * d * (R + d) + I;
  blocks.M_ee = m * d * d + I;
  EXPECT_NEAR(std::sqrt(k / blocks.schur()), omega, 1e-12 * omega);  // the factored form is S's
  std::cout << "  hub rotation share " << mode.hubRotationShare << ", closed form "
            << blocks.hubRotationShare() << "\n";
  EXPECT_NEAR(mode.hubRotationShare, blocks.hubRotationShare(), 1e-9 * blocks.hubRotationShare());
}

TEST(Linearize, SloshMassOnFreeHubMatchesClosedForm) {
  const double m = 15, R = 0.8, k = 120, c = 3;
  Slosh::Params p;
  p.mass = m;
  p.k = k;
  p.c = c;
  p.r_PB_B = Vec3(R, 0, 0);
  p.p_hat_B = Vec3(0, 1, 0);  // across the lever arm: the hub both translates and turns
  Model model(planarHub());
  model.add<gen::LinearSpringMassDamper>(p);
  const ModalAnalysis modal = modesAtRest(model);
  const double M = kHubMass, J = kHubJ;
  const double flexibility = 1 / m + 1 / M + R * R / J;  // omega^2 = k flexibility, zeta likewise
  const double omega = std::sqrt(k * flexibility);
  const double zeta = c * flexibility / (2 * omega);
  ASSERT_EQ(modal.modes.size(), 1u);
  EXPECT_EQ(modal.rigidBodyModes, 12);
  const Mode& mode = modal.modes[0];
  std::cout << "slosh on free hub: " << mode.frequencyRadPerS << " rad/s, closed form " << omega
            << ", relative error " << mode.frequencyRadPerS / omega - 1 << "; zeta "
            << mode.dampingRatio << " vs " << zeta << "\n";
  EXPECT_NEAR(mode.frequencyRadPerS, omega, 1e-10 * omega);
  EXPECT_NEAR(mode.dampingRatio, zeta, 1e-10 * zeta);
  PlanarBlocks blocks;
  blocks.M_rr << M + m, m * R, m * R, J + m * R * R;
  blocks.M_re << m, m * R;
  blocks.M_ee = m;
  std::cout << "  hub rotation share " << mode.hubRotationShare << ", closed form "
            << blocks.hubRotationShare() << "\n";
  // Damping makes the eigenvector complex; the share of each phase is the same.
  EXPECT_NEAR(mode.hubRotationShare, blocks.hubRotationShare(), 1e-9 * blocks.hubRotationShare());
}

// ---- the default scenario's spacecraft at rest: excite single modes, measure them nonlinearly.
TEST(Linearize, DefaultSpacecraftModesMatchNonlinearSimulation) {
  const Scenario scenario = loadScenario(BACKSUB_SOURCE_DIR "/scenarios/default.json");
  const Model model = buildModel(scenario);
  const Eigen::VectorXd rest = model.layout().pack(HubState{});
  const ModalAnalysis modal = modalAnalysis(model, linearize(model, rest));
  EXPECT_EQ(modal.rigidBodyModes, 12);
  EXPECT_EQ(modal.modes.size(), static_cast<std::size_t>(model.layout().numCoordinates()));
  ASSERT_FALSE(modal.modes.empty());
  for (std::size_t which : {std::size_t(0), modal.modes.size() / 2, modal.modes.size() - 1}) {
    const Mode& mode = modal.modes[which];
    const double amplitude = 1e-5;
    const Eigen::VectorXd x0 = rest + amplitude * mode.stateVector.real();
    Eigen::Index watch = 0;  // the largest participant's state index
    for (Eigen::Index i = 0; i < rest.size(); ++i) {
      if (model.layout().stateNames()[static_cast<std::size_t>(i)] == mode.largest.front().name) watch = i;
    }
    std::vector<double> t, q;
    const double period = 2 * M_PI / mode.dampedFrequencyRadPerS;
    analytic_support::run(model, x0, 8 * period, [&](double time, const Eigen::VectorXd& y) {
      t.push_back(time);
      q.push_back(y(watch));
    });
    const double measured = analytic_support::measuredFrequency(t, q);
    const double error = measured / mode.dampedFrequencyRadPerS - 1;
    std::cout << "default spacecraft mode " << which + 1 << " (" << mode.largest.front().name
              << "): linear " << mode.dampedFrequencyRadPerS << " rad/s, simulated " << measured
              << ", relative " << error << "\n";
    EXPECT_LT(std::abs(error), 1e-6) << "mode " << which + 1;
  }
}

}  // namespace
}  // namespace backsub
