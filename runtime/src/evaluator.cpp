#include <backsub/evaluator.h>

#include <backsub/dynamics.h>
#include <backsub/full_matrix.h>
#include <backsub/model.h>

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
                method == Method::kBackSubstitution ? widestSimdTarget() : SimdTarget::kScalar) {}

Evaluator::Evaluator(const Model& model, Method method, SimdTarget simd)
    : model_(&model),
      method_(method),
      simd_(method == Method::kBackSubstitution ? selectSimdTarget(simd, "Evaluator simd") : SimdTarget::kScalar),
      u_(model.inputDefaults()) {
  if (method == Method::kBackSubstitution) {
    ws_ = std::make_unique<Workspace>(model);
  } else {
    full_ = std::make_unique<FullMatrixWorkspace>(model);
  }
}

Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;
Evaluator::~Evaluator() = default;

void Evaluator::derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot) { derivatives(x, u_, xDot); }

void Evaluator::derivatives(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xDot) {
  if (full_) {
    fullMatrixDerivatives(*model_, *full_, denseSolver(method_), x, u, xDot);
  } else {
    backsub::derivatives(*model_, *ws_, x, u, xDot, simd_);
  }
}

const Eigen::VectorXd& Evaluator::accelerations(const Eigen::VectorXd& x) {
  if (full_) {
    fullMatrixAccelerations(*model_, *full_, denseSolver(method_), x, u_);
    return full_->acc;
  }
  backsub::accelerations(*model_, *ws_, x, u_, simd_);
  return ws_->acc;
}

void Evaluator::setInputs(const Eigen::VectorXd& u) {
  detail::checkInputSize(*model_, u.size());
  u_ = u;
}

}  // namespace backsub
