#pragma once
// A per-caller evaluator of xDot = f(x) by a chosen method, for the integrators: the model it
// reads (shared, const) and the workspace it writes (its own). One per thread.

#include <Eigen/Core>
#include <memory>

#include <backsub/model_fwd.h>
#include <backsub/simd.h>

namespace backsub {

template <typename Scalar>
struct WorkspaceTpl;  // dynamics.h
using Workspace = WorkspaceTpl<double>;
struct FullMatrixWorkspace;  // full_matrix.h

enum class Method { kBackSubstitution, kHouseholderQR, kColPivHouseholderQR, kPartialPivLU, kLDLT };

class Evaluator {
 public:
  // Keeps a reference to `model`, which must outlive the evaluator. Back-substitution runs on
  // the widest SIMD target this CPU runs, or on the one given (InputError when this CPU cannot
  // run it); the dense methods ignore `simd`.
  explicit Evaluator(const Model& model, Method method = Method::kBackSubstitution);
  Evaluator(const Model& model, Method method, SimdTarget simd);
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;
  ~Evaluator();

  // xDot = f(x, u) with u the evaluator's inputs (setInputs; initially the model's own).
  // Allocation-free for back-substitution; Eigen's dense solve() allocates a temporary.
  void derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot);
  // xDot = f(x, u) for these inputs (input_layout.h), leaving the evaluator's own as they are.
  void derivatives(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xDot);
  // [rDDot_BN_N; omegaDot_BN_B; qDDot] (StateLayout order), valid until the next call.
  const Eigen::VectorXd& accelerations(const Eigen::VectorXd& x);

  // The inputs the calls without u use (a zero-order hold: they stay until set again). Throws
  // std::invalid_argument unless u has model().inputs().size() entries. Allocation-free.
  void setInputs(const Eigen::VectorXd& u);
  const Eigen::VectorXd& inputs() const { return u_; }

  const Model& model() const { return *model_; }
  Method method() const { return method_; }
  SimdTarget simd() const { return simd_; }  // kScalar for the dense methods

 private:
  const Model* model_;
  Method method_;
  SimdTarget simd_;
  Eigen::VectorXd u_;
  // Behind pointers, so that this header names no generated type (model_fwd.h).
  std::unique_ptr<Workspace> ws_;              // only for back-substitution
  std::unique_ptr<FullMatrixWorkspace> full_;  // only for the dense methods
};

}  // namespace backsub
