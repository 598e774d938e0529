// The derivative path for other scalar types (float; forward-mode automatic differentiation) and
// for several threads sharing one const model, each with its own workspace.
#include <gtest/gtest.h>

#include <backsub/backsub.h>

#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include <cmath>
#include <thread>
#include <vector>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// Two directions at once: the derivative vector is fixed-size, so nothing allocates.
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2, 1>>;

Model systemWithEveryType(Rng& rng, bool gravity) {
  Model model = randomSpacecraft(rng, countsOfEach(2));
  model.setExternalLoads(uniformVector(rng, 5), uniformVector(rng, 2));
  if (gravity) model.setGravity(3.986004415e14);
  return model;
}

Eigen::VectorXd stateFor(const Model& model, Rng& rng, bool gravity) {
  Eigen::VectorXd x = randomState(model, rng);
  if (gravity) x.segment<3>(StateLayout::kPosition) = Vec3(7.0e6, -1.0e5, 2.0e5);
  return x;
}

Eigen::VectorXd backSubstitution(const Model& model, const Eigen::VectorXd& x) {
  Workspace ws(model);
  Eigen::VectorXd xDot;
  derivatives(model, ws, x, &xDot);
  return xDot;
}

TEST(ScalarTypes, FloatFollowsDouble) {
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Model model = systemWithEveryType(rng, false);
    const Eigen::VectorXd x = stateFor(model, rng, false);
    const ModelTpl<float> modelF = model.cast<float>();
    WorkspaceTpl<float> ws(modelF);
    VectorX<float> xDotF;
    derivatives(modelF, ws, VectorX<float>(x.cast<float>()), &xDotF);
    const Eigen::VectorXd xDot = backSubstitution(model, x);
    // float carries 7 digits; the Schur complement solve loses about two of them.
    EXPECT_LT((xDotF.cast<double>() - xDot).norm(), 1e-4 * xDot.norm()) << "trial " << trial;
  }
}

// The AD tangent of xDot along random directions equals a central finite difference.
TEST(ScalarTypes, AutoDiffTangentMatchesCentralDifference) {
  Rng rng(12);
  for (int trial = 0; trial < 12; ++trial) {
    const bool gravity = trial % 2 == 1;
    const Model model = systemWithEveryType(rng, gravity);
    const Eigen::VectorXd x = stateFor(model, rng, gravity);
    const Eigen::Index n = x.size();
    Eigen::MatrixXd directions(n, 2);
    for (Eigen::Index j = 0; j < n; ++j) directions.row(j) = uniformVector(rng, 1).head<2>();
    // Keep the direction at the states' scale, so that h is small relative to each entry.
    for (Eigen::Index j = 0; j < n; ++j) directions.row(j) *= std::max(1e-3, std::abs(x(j)));

    const ModelTpl<AD> modelAD = model.cast<AD>();
    WorkspaceTpl<AD> ws(modelAD);
    VectorX<AD> xAD(n);
    for (Eigen::Index j = 0; j < n; ++j) xAD(j) = AD(x(j), directions.row(j).transpose());
    VectorX<AD> xDotAD;
    derivatives(modelAD, ws, xAD, &xDotAD);

    for (int d = 0; d < 2; ++d) {
      const double h = 1e-6;
      const Eigen::VectorXd plus = backSubstitution(model, x + h * directions.col(d));
      const Eigen::VectorXd minus = backSubstitution(model, x - h * directions.col(d));
      const Eigen::VectorXd fd = (plus - minus) / (2 * h);
      Eigen::VectorXd tangent(n);
      for (Eigen::Index j = 0; j < n; ++j) tangent(j) = xDotAD(j).derivatives()(d);
      EXPECT_LT((tangent - fd).norm(), 1e-6 * fd.norm()) << "trial " << trial << " direction " << d;
      // The value part is the double path's result to rounding.
      Eigen::VectorXd value(n);
      for (Eigen::Index j = 0; j < n; ++j) value(j) = xDotAD(j).value();
      EXPECT_LT((value - backSubstitution(model, x)).norm(), 1e-13 * value.norm());
    }
  }
}

// One const model, several threads with a workspace each: the same bits as one thread.
TEST(ScalarTypes, ThreadsSharingOneModelGetTheSameBits) {
  Rng rng(13);
  const Model model = systemWithEveryType(rng, true);
  std::vector<Eigen::VectorXd> states;
  for (int i = 0; i < 64; ++i) states.push_back(stateFor(model, rng, true));
  std::vector<Eigen::VectorXd> serial;
  for (const auto& x : states) serial.push_back(backSubstitution(model, x));

  const int numThreads = 4;
  std::vector<std::vector<Eigen::VectorXd>> results(numThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < numThreads; ++t) {
    threads.emplace_back([&, t] {
      Workspace ws(model);
      Eigen::VectorXd xDot;
      for (int repeat = 0; repeat < 50; ++repeat) {
        results[t].clear();
        for (const auto& x : states) {
          derivatives(model, ws, x, &xDot);
          results[t].push_back(xDot);
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < numThreads; ++t) {
    ASSERT_EQ(results[t].size(), serial.size());
    for (std::size_t i = 0; i < serial.size(); ++i) {
      EXPECT_EQ(results[t][i], serial[i]) << "thread " << t << " state " << i;
    }
  }
}

}  // namespace
}  // namespace backsub
