// The input vector u (input_layout.h) of the derivative path: its names and paths against the
// rule of SPEC section 6 written out by hand, f(x, u) against the same model rebuilt with u's
// values as its parameters (every path: the scalar template, the SIMD effector lanes, every
// full-matrix method), the full-matrix methods against back-substitution at random u, and
// linearize's B against central differences of f(x, u) in u.
#include <gtest/gtest.h>

#include <backsub/evaluator.h>
#include <backsub/linearize.h>

#include <cmath>
#include <string>
#include <vector>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// The model with every input set from u: the loads, and each actuator parameter written into
// the effector's parameters before it is added (an independent route to the same function).
Model rebuiltWith(const Model& model, const Eigen::VectorXd& u) {
  Model out(model.hub());
  Eigen::Index next = 6;
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    for (auto p : model.effectors(tag)) {
      E::visitLoadParams(p, [&](const char*, gen::ParamRole role, auto& member) {
        if (role != gen::ParamRole::kActuator) return;
        if constexpr (std::is_arithmetic_v<std::decay_t<decltype(member)>>) {
          member = u(next++);
        } else {
          for (Eigen::Index k = 0; k < member.size(); ++k) member(k) = u(next++);
        }
      });
      out.add(tag, p);
    }
  });
  EXPECT_EQ(next, u.size());
  out.setExternalLoads(u.segment<3>(0), u.segment<3>(3));
  out.setGravity(model.gravityMu());
  return out;
}

Eigen::VectorXd randomInputs(const Model& model, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd u(model.inputs().size());
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = uniform(rng, -2.0, 2.0);
  return u;
}

const Method kFullMatrixMethods[] = {Method::kHouseholderQR, Method::kColPivHouseholderQR,
                                     Method::kPartialPivLU, Method::kLDLT};

TEST(Inputs, NamesAndPathsFollowTheSpecRule) {
  Rng rng(3);
  Model sc(plausibleHubParams());
  // Added out of state order: the inputs still follow the state layout's type order.
  sc.add<gen::Vscmg>(randomParams<gen::Vscmg<double>>(rng));
  sc.add<gen::SpinningBody>(randomParams<gen::SpinningBody<double>>(rng));
  sc.add<gen::HingedRigidBody>(randomParams<gen::HingedRigidBody<double>>(rng));
  sc.add<gen::SpinningBody>(randomParams<gen::SpinningBody<double>>(rng));
  std::vector<std::string> expected{"force_B[0]", "force_B[1]", "force_B[2]",
                                    "torque_B[0]", "torque_B[1]", "torque_B[2]"};
  std::vector<std::string> paths{"external.force_B[0]", "external.force_B[1]", "external.force_B[2]",
                                 "external.torque_B[0]", "external.torque_B[1]", "external.torque_B[2]"};
  // gen::EffectorTypes order: spinning bodies come before the VSCMG (registry.h).
  for (const std::string& e : {std::string("spinning_bodies[0].motor_torque"), std::string("spinning_bodies[1].motor_torque"),
                               std::string("vscmgs[0].gimbal_torque"), std::string("vscmgs[0].wheel_torque")}) {
    expected.push_back(e);
    paths.push_back(e);
  }
  EXPECT_EQ(sc.inputs().names(), expected);
  EXPECT_EQ(sc.inputs().paths(), paths);
  EXPECT_EQ(sc.inputs().size(), 10);
  EXPECT_EQ(inputNames(sc), expected);
  EXPECT_EQ(sc.inputs().units()[0], "N");
  EXPECT_EQ(sc.inputs().units()[3], "N m");
  EXPECT_EQ(sc.inputs().find("vscmgs[0].wheel_torque"), 9);
  EXPECT_EQ(sc.inputs().find("nope"), -1);
  // u0 holds each effector's own actuator value at its offset.
  EXPECT_EQ(sc.inputDefaults()(6), sc.effectors<gen::SpinningBody>()[0].motor_torque);
  EXPECT_EQ(sc.inputDefaults()(7), sc.effectors<gen::SpinningBody>()[1].motor_torque);
  EXPECT_EQ(sc.inputDefaults()(8), sc.effectors<gen::Vscmg>()[0].gimbal_torque);
  EXPECT_EQ(sc.inputDefaults()(9), sc.effectors<gen::Vscmg>()[0].wheel_torque);
}

// f(x, u) is the model with u's values as its parameters, bit for bit, on every path.
TEST(Inputs, DerivativesAtUEqualTheModelBuiltWithU) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Model sc = plausibleSpacecraft(countsOfEach(seed == 1 ? 1 : 5), seed);
    const Eigen::VectorXd x = plausibleState(sc, seed + 10);
    const Eigen::VectorXd u = randomInputs(sc, seed + 20);
    const Model rebuilt = rebuiltWith(sc, u);
    Workspace ws(sc), wsRebuilt(rebuilt);
    Eigen::VectorXd got, want;
    derivatives(sc, ws, x, u, &got);
    derivatives(rebuilt, wsRebuilt, x, &want);
    EXPECT_EQ(got, want) << "scalar template, seed " << seed;
    for (const SimdTarget target : simdTargets()) {
      if (!hasSimdKernels(target) || !cpuSupports(target)) continue;
      derivatives(sc, ws, x, u, &got, target);
      derivatives(rebuilt, wsRebuilt, x, &want, target);
      EXPECT_EQ(got, want) << simdTargetName(target) << ", seed " << seed;
    }
    for (const Method m : kFullMatrixMethods) {
      Evaluator a(sc, m), b(rebuilt, m);
      a.derivatives(x, u, &got);
      b.derivatives(x, &want);
      EXPECT_EQ(got, want) << "full-matrix method " << static_cast<int>(m) << ", seed " << seed;
    }
    // And the model's own values give the derivative without u.
    derivatives(sc, ws, x, sc.inputDefaults(), &got);
    derivatives(sc, ws, x, &want);
    EXPECT_EQ(got, want);
  }
}

// At random u every full-matrix method agrees with back-substitution (scalar and lanes) to 1e-10.
TEST(Inputs, FullMatrixMethodsAgreeWithBackSubstitutionAtRandomInputs) {
  const Model sc = plausibleSpacecraft(countsOfEach(3), 9);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const Eigen::VectorXd x = plausibleState(sc, 30 + seed);
    const Eigen::VectorXd u = randomInputs(sc, 40 + seed);
    Workspace ws(sc);
    Eigen::VectorXd reference;
    derivatives(sc, ws, x, u, &reference);
    const double scale = reference.lpNorm<Eigen::Infinity>();
    ASSERT_GT(scale, 0);
    for (const SimdTarget target : simdTargets()) {
      if (!hasSimdKernels(target) || !cpuSupports(target)) continue;
      Eigen::VectorXd lanes;
      derivatives(sc, ws, x, u, &lanes, target);
      EXPECT_LE((lanes - reference).lpNorm<Eigen::Infinity>(), 1e-10 * scale) << simdTargetName(target);
    }
    for (const Method m : kFullMatrixMethods) {
      Evaluator e(sc, m);
      Eigen::VectorXd full;
      e.derivatives(x, u, &full);
      EXPECT_LE((full - reference).lpNorm<Eigen::Infinity>(), 1e-10 * scale) << static_cast<int>(m);
    }
  }
}

// B is the derivative of f(x, u) in u: central differences (f is affine in u, so they are exact
// up to rounding) agree to 1e-6 of the column's size.
TEST(Inputs, BIsTheCentralDifferenceOfDerivativesInU) {
  const Model sc = plausibleSpacecraft(countsOfEach(2), 11);
  const Eigen::VectorXd x = plausibleState(sc, 12);
  const LinearModel lin = linearize(sc, x);
  ASSERT_EQ(lin.B.cols(), sc.inputs().size());
  Workspace ws(sc);
  const Eigen::VectorXd u0 = sc.inputDefaults();
  for (Eigen::Index j = 0; j < u0.size(); ++j) {
    const double h = 1e-3 * std::max(1.0, std::abs(u0(j)));
    Eigen::VectorXd plus = u0, minus = u0, fPlus, fMinus;
    plus(j) += h;
    minus(j) -= h;
    derivatives(sc, ws, x, plus, &fPlus);
    derivatives(sc, ws, x, minus, &fMinus);
    const Eigen::VectorXd fd = (fPlus - fMinus) / (2 * h);
    const double size = std::max(fd.lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LE((lin.B.col(j) - fd).lpNorm<Eigen::Infinity>(), 1e-6 * size) << lin.inputs[static_cast<std::size_t>(j)];
    EXPECT_GT(fd.lpNorm<Eigen::Infinity>(), 0) << lin.inputs[static_cast<std::size_t>(j)] << " moves nothing";
  }
}

TEST(Inputs, AWrongSizeIsRefused) {
  const Model sc = plausibleSpacecraft(countsOfEach(1), 13);
  const Eigen::VectorXd x = plausibleState(sc, 14);
  Workspace ws(sc);
  Eigen::VectorXd xDot;
  EXPECT_THROW(derivatives(sc, ws, x, Eigen::VectorXd(Eigen::VectorXd::Zero(sc.inputs().size() + 1)), &xDot), std::invalid_argument);
  Evaluator e(sc);
  EXPECT_THROW(e.setInputs(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace backsub
