#include <backsub/evaluator.h>

namespace backsub {
namespace {

DenseSolver denseSolver(Method method) {
  switch (method) {
    case Method::kHouseholderQR:
      return DenseSolver::kHouseholderQR;
    case Method::kColPivHouseholderQR:
      return DenseSolver::kColPivHouseholderQR;
    case Method::kPartialPivLU:
      return DenseSolver::kPartialPivLU;
    default:
      return DenseSolver::kLDLT;
  }
}

}  // namespace

Evaluator::Evaluator(const Model& model, Method method)
    : Evaluator(model, method,
                method == Method::kBackSubstitution ? selectSimdTarget() : SimdTarget::kScalar) {}

Evaluator::Evaluator(const Model& model, Method method, SimdTarget simd)
    : model_(&model),
      method_(method),
      simd_(method == Method::kBackSubstitution ? selectSimdTarget(simd, "Evaluator simd") : SimdTarget::kScalar),
      ws_(model) {
  if (method != Method::kBackSubstitution) full_ = std::make_unique<FullMatrixWorkspace>(model);
}

void Evaluator::derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot) {
  if (full_) {
    fullMatrixDerivatives(*model_, *full_, denseSolver(method_), x, xDot);
  } else {
    backsub::derivatives(*model_, ws_, x, xDot, simd_);
  }
}

const Eigen::VectorXd& Evaluator::accelerations(const Eigen::VectorXd& x) {
  if (full_) {
    fullMatrixAccelerations(*model_, *full_, denseSolver(method_), x);
    return full_->acc;
  }
  backsub::accelerations(*model_, ws_, x, simd_);
  return ws_.acc;
}

}  // namespace backsub
