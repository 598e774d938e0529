#include "runnable.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <backsub/diagnostics.h>
#include <backsub/dynamics.h>
#include <backsub/linearize.h>

namespace backsub::cli {

void requireRunnable(const std::string& name, const Scenario& scenario, const Model& model) {
  const Eigen::VectorXd x = initialState(scenario, model);
  Workspace ws(model);
  Eigen::VectorXd xDot(x.size());
  derivatives(model, ws, x, &xDot);
  if (!xDot.allFinite()) {
    throw InputError(name + ": cannot be run: the state derivative at the initial state is not "
                            "finite (parameters too large or too small for double precision?)");
  }
  const Diagnostics d = diagnostics(model, x);
  const bool finite = std::isfinite(d.totalEnergy) && d.angularMomentum_N.allFinite() &&
                      std::isfinite(d.rotationalEnergy) &&
                      d.rotationalAngularMomentum_N.allFinite() && std::isfinite(d.orbitalEnergy) &&
                      d.orbitalAngularMomentum_N.allFinite();
  if (!finite) {
    throw InputError(name + ": cannot be run: the energy or angular momentum at the initial "
                            "state is not finite (parameters too large for double precision?)");
  }
}

double fastestRate(const Scenario& scenario, const Model& model) {
  const Eigen::VectorXd x0 = initialState(scenario, model);
  if (static_cast<std::size_t>(x0.size()) > kMaxJacobianStates) return -1;
  const Eigen::MatrixXd jacobian = linearize(model, x0).A;  // exact, by automatic differentiation
  if (!jacobian.allFinite()) return -1;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(jacobian, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return -1;
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

std::string stepSizeWarning(const Scenario& scenario, const Model& model) {
  const IntegratorSettings& in = scenario.simulation.integrator;
  if (in.kind != IntegratorSettings::Kind::kRK4) return "";
  const double rate = fastestRate(scenario, model);
  if (!(rate > 0)) return "";
  const double period = 2 * M_PI / rate;
  if (in.dt <= period / kStepsPerPeriod) return "";
  char text[256];
  std::snprintf(text, sizeof text,
                "warning: simulation.dt = %.6g s is more than 1/%g of the fastest natural period "
                "(%.6g s): RK4 results will be inaccurate; dt <= %.3g s would resolve it",
                in.dt, kStepsPerPeriod, period, period / kStepsPerPeriod);
  return text;
}

}  // namespace backsub::cli
