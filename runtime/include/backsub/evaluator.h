#pragma once
// A per-caller evaluator of xDot = f(x) by a chosen method, for the integrators: the model it
// reads (shared, const) and the workspace it writes (its own). One per thread.

#include <Eigen/Core>
#include <memory>

#include <backsub/dynamics.h>
#include <backsub/full_matrix.h>
#include <backsub/model.h>
#include <backsub/simd.h>

namespace backsub {

enum class Method { kBackSubstitution, kHouseholderQR, kColPivHouseholderQR, kPartialPivLU, kLDLT };

class Evaluator {
 public:
  // Keeps a reference to `model`, which must outlive the evaluator. Back-substitution runs on
  // the SIMD target selectSimdTarget() picks (BACKSUB_SIMD, else the widest this CPU runs), or on
  // the one given (InputError when this CPU cannot run it).
  explicit Evaluator(const Model& model, Method method = Method::kBackSubstitution);
  Evaluator(const Model& model, Method method, SimdTarget simd);

  // Allocation-free for back-substitution; Eigen's dense solve() allocates a temporary.
  void derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot);
  // [rDDot_BN_N; omegaDot_BN_B; qDDot] (StateLayout order), valid until the next call.
  const Eigen::VectorXd& accelerations(const Eigen::VectorXd& x);

  const Model& model() const { return *model_; }
  Method method() const { return method_; }
  SimdTarget simd() const { return simd_; }  // kScalar for the dense methods

 private:
  const Model* model_;
  Method method_;
  SimdTarget simd_;
  Workspace ws_;
  std::unique_ptr<FullMatrixWorkspace> full_;  // only for the dense methods
};

}  // namespace backsub
