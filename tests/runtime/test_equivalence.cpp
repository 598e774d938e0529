// Back-substitution against every full-mass-matrix solver, and the structure of that matrix.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cstdlib>
#include <iostream>

#include <backsub/mrp.h>
#include <backsub/methods.h>

#include "effector_cases.h"
#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// The back-substitution path under test: runtime.equivalence_on_<target> sets BACKSUB_SIMD
// (tests/runtime/CMakeLists.txt), read here as the CLI reads it; unset, the widest.
SimdTarget testedTarget() {
  static const SimdTarget t =
      simdTargetFromVariable(std::getenv(kSimdVariable)).value_or(widestSimdTarget());
  return t;
}

constexpr std::array<Method, 4> kFullMatrixMethods = {
    Method::kHouseholderQR, Method::kColPivHouseholderQR, Method::kPartialPivLU, Method::kLDLT};

// Slow, ordinary and fast motion (large rates make the velocity terms dominate).
StateRanges rangesWithRateScale(double scale) {
  StateRanges r;
  r.position = 100;
  r.velocity = 10;
  r.hubRate = 1.0 * scale;
  r.coordinate = 1.5;
  r.coordinateRate = 1.0 * scale;
  return r;
}

class Equivalence : public ::testing::TestWithParam<EffectorCase> {};
BACKSUB_INSTANTIATE_EFFECTOR_CASES(Equivalence);

TEST_P(Equivalence, BackSubstitutionMatchesEveryFullMatrixSolver) {
  Rng rng(20240601);
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Model sc = randomSpacecraft(rng, GetParam().randomCounts(rng, 20));
    if (trial % 2 == 1) sc.setExternalLoads(uniformVector(rng, 50.0), uniformVector(rng, 20.0));
    for (const double rateScale : {0.01, 1.0, 10.0}) {
      const Eigen::VectorXd x = randomState(sc, rng, rangesWithRateScale(rateScale));
      Eigen::VectorXd reference;
      reference = Evaluator(sc, Method::kBackSubstitution, testedTarget()).accelerations(x);
      ASSERT_TRUE(reference.allFinite());
      for (const Method method : kFullMatrixMethods) {
        Eigen::VectorXd acc;
        acc = Evaluator(sc, method).accelerations(x);
        const double relative = (acc - reference).norm() / reference.norm();
        worst = std::max(worst, relative);
        EXPECT_LT(relative, 1e-10) << methodName(method) << ", trial " << trial << ", rate scale "
                                   << rateScale << ", " << static_cast<std::size_t>(sc.layout().numCoordinates()) << " coordinates";
      }
    }
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
  std::cout << GetParam().name << ": worst relative difference " << worst << "\n";
}

// The derivative vector carries the same accelerations, in state order, for both paths.
TEST_P(Equivalence, DerivativesAgreeAcrossMethods) {
  Rng rng(77);
  for (int trial = 0; trial < 10; ++trial) {
    Model sc = randomSpacecraft(rng, GetParam().randomCounts(rng, 6));
    sc.setGravity(3.986004415e14);
    sc.setExternalLoads(uniformVector(rng, 5.0), uniformVector(rng, 5.0));
    Eigen::VectorXd x = randomState(sc, rng);
    x.segment<3>(StateLayout::kPosition) = Vec3(7.0e6, -1.0e6, 2.0e5);
    Eigen::VectorXd reference;
    Evaluator(sc, Method::kBackSubstitution, testedTarget()).derivatives(x, &reference);
    for (const Method method : kFullMatrixMethods) {
      Eigen::VectorXd xDot;
      Evaluator(sc, method).derivatives(x, &xDot);
      EXPECT_LT((xDot - reference).norm(), 1e-10 * reference.norm()) << methodName(method);
    }
  }
}

class MassMatrix : public ::testing::TestWithParam<EffectorCase> {};
BACKSUB_INSTANTIATE_EFFECTOR_CASES(MassMatrix);

// Effectors couple only through the hub, and Kane's mass matrix is symmetric positive-definite.
TEST_P(MassMatrix, EffectorBlocksAreZeroAndMatrixIsSymmetricPositiveDefinite) {
  Rng rng(4242);
  for (int trial = 0; trial < 20; ++trial) {
    const Model sc = randomSpacecraft(rng, GetParam().randomCounts(rng, 20));
    const Eigen::VectorXd x = randomState(sc, rng, rangesWithRateScale(3.0));
    Eigen::MatrixXd M;
    Eigen::VectorXd f;
    massMatrix(sc, x, &M, &f);
    const Eigen::Index n = static_cast<Eigen::Index>(6 + static_cast<std::size_t>(sc.layout().numCoordinates()));
    ASSERT_EQ(M.rows(), n);
    ASSERT_EQ(f.size(), n);

    // Each effector's own rows and columns; everything else below the hub rows must be 0.
    Eigen::MatrixXi owner = Eigen::MatrixXi::Constant(n, 1, -1);
    int id = 0;
    forEachEffector(sc, [&](auto tag, std::size_t, const auto&, std::size_t offset) {
      constexpr int nq = decltype(tag)::Effector::kNumCoords;
      const Eigen::Index row = 6 + static_cast<Eigen::Index>(offset - 12) / 2;
      owner.block(row, 0, nq, 1).setConstant(id++);
    });
    for (Eigen::Index i = 6; i < n; ++i) {
      for (Eigen::Index j = 6; j < n; ++j) {
        if (owner(i) != owner(j)) {
          ASSERT_EQ(M(i, j), 0.0) << "block (" << i << ", " << j << ")";
        }
      }
    }
    EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M, Eigen::EigenvaluesOnly);
    EXPECT_GT(eig.eigenvalues()(0), 0.0);
  }
}

// Independent reference: the mass matrix is the Hessian of the kinetic energy in the generalized
// speeds u = [v_BN_B; omega_BN_B; qDot], and T(u) is exactly quadratic, so polarization
// M_ij = T(e_i + e_j) - T(e_i) - T(e_j) + T(0) recovers it from the generated energy expressions
// (which never see Kane's equations).
TEST_P(MassMatrix, IsTheHessianOfKineticEnergy) {
  Rng rng(99);
  for (int trial = 0; trial < 5; ++trial) {
    const Model sc = randomSpacecraft(rng, GetParam().randomCounts(rng, 5));
    Eigen::VectorXd x = randomState(sc, rng);
    const Eigen::Index n = static_cast<Eigen::Index>(6 + static_cast<std::size_t>(sc.layout().numCoordinates()));
    // Where each generalized speed lives in the state (v_BN_B is set through v_BN_N).
    std::vector<Eigen::Index> rateIndex;
    forEachEffector(sc, [&](auto tag, std::size_t, const auto&, std::size_t offset) {
      constexpr int nq = decltype(tag)::Effector::kNumCoords;
      for (int j = 0; j < nq; ++j) rateIndex.push_back(static_cast<Eigen::Index>(offset) + nq + j);
    });
    const Mat3 dcm_NB = dcmFromMrp(x.segment<3>(StateLayout::kAttitude)).transpose();
    auto energyAt = [&](const Eigen::VectorXd& u) {
      Eigen::VectorXd y = x;
      y.segment<3>(StateLayout::kVelocity) = dcm_NB * u.head<3>();
      y.segment<3>(StateLayout::kRate) = u.segment<3>(3);
      for (Eigen::Index k = 0; k < n - 6; ++k) y(rateIndex[static_cast<std::size_t>(k)]) = u(6 + k);
      return diagnostics(sc, y).totalEnergy;
    };
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const double e0 = energyAt(zero);
    Eigen::VectorXd single(n);
    for (Eigen::Index i = 0; i < n; ++i) single(i) = energyAt(Eigen::VectorXd::Unit(n, i)) - e0;
    Eigen::MatrixXd reference(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const Eigen::VectorXd u = Eigen::VectorXd::Unit(n, i) + Eigen::VectorXd::Unit(n, j);
        reference(i, j) = i == j ? 2.0 * single(i) : energyAt(u) - e0 - single(i) - single(j);
      }
    }
    Eigen::MatrixXd M;
    Eigen::VectorXd f;
    massMatrix(sc, x, &M, &f);
    EXPECT_LT((M - reference).norm(), 1e-10 * reference.norm());
  }
}

}  // namespace
}  // namespace backsub
