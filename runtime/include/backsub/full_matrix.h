#pragma once
// The baseline: the whole system's mass matrix M x = f assembled from the same generated terms
// and solved with a dense Eigen decomposition. For tests, benchmarks and `backsub --method`;
// back-substitution (dynamics.h) is the method of choice.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include <backsub/model.h>

namespace backsub {

enum class DenseSolver { kHouseholderQR, kColPivHouseholderQR, kPartialPivLU, kLDLT };

// Per-caller matrices and decompositions, preallocated from the model's size.
struct FullMatrixWorkspace {
  explicit FullMatrixWorkspace(const Model& model);

  Eigen::MatrixXd M;  // its effector-effector blocks stay zero
  Eigen::VectorXd f;
  Eigen::VectorXd acc;  // [rDDot_BN_N; omegaDot_BN_B; qDDot] of the last solve
  Eigen::HouseholderQR<Eigen::MatrixXd> householderQR;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> colPivQR;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

// M x = f in unknowns x = [rDDot_BN_B; omegaDot_BN_B; qDDot] (B components), without gravity
// (uniform gravity only shifts rDDot by g). f includes the external loads.
void massMatrix(const Model& model, const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f);

// Fills ws.acc by assembling and solving M x = f. Throws std::runtime_error when LDLT fails.
void fullMatrixAccelerations(const Model& model, FullMatrixWorkspace& ws, DenseSolver solver,
                             const Eigen::VectorXd& x);
void fullMatrixDerivatives(const Model& model, FullMatrixWorkspace& ws, DenseSolver solver,
                           const Eigen::VectorXd& x, Eigen::VectorXd* xDot);

}  // namespace backsub
