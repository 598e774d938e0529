// Builds a spacecraft model in code (no scenario file), simulates it for 10 s and prints a small
// table of the hub rate, the panel angle and the conserved quantities, then checks the
// back-substitution against the full mass matrix.
#include <backsub/backsub.h>
#include <backsub/full_matrix.h>

#include <cmath>
#include <cstdio>

int main() {
  using backsub::gen::HingedRigidBody;
  using backsub::gen::LinearSpringMassDamper;

  backsub::HubParams hub;
  hub.mass = 750.0;
  hub.I_Bc_B = Eigen::Vector3d(900.0, 800.0, 600.0).asDiagonal();
  hub.r_BcB_B = Eigen::Vector3d(0.0, 0.0, 0.1);
  backsub::Model model(hub);

  // One panel hinged at +y, one at -y: the hinge frame H is a fixed rotation of B.
  for (double side : {1.0, -1.0}) {
    HingedRigidBody<double>::Params panel;
    panel.mass = 80.0;
    panel.I_Sc_S = Eigen::Vector3d(80.0, 40.0, 40.0).asDiagonal();
    panel.d = 1.5;
    panel.k = 300.0;  // N m/rad
    panel.c = 0.0;
    panel.r_HB_B = Eigen::Vector3d(0.0, side * 1.0, 0.5);
    panel.dcm_HB << 0, -side, 0,  //
        side, 0, 0,               //
        0, 0, 1;
    model.add<HingedRigidBody>(panel);
  }
  LinearSpringMassDamper<double>::Params slosh;
  slosh.mass = 20.0;
  slosh.k = 150.0;  // N/m
  slosh.r_PB_B = Eigen::Vector3d(0.0, 0.0, -0.3);
  slosh.p_hat_B = Eigen::Vector3d(1.0, 0.0, 0.0);
  model.add<LinearSpringMassDamper>(slosh);

  backsub::HubState hubState;
  hubState.omega_BN_B = Eigen::Vector3d(0.02, -0.01, 0.05);
  const backsub::StateLayout& layout = model.layout();
  Eigen::VectorXd x = layout.pack(hubState);
  const Eigen::Index theta0 = layout.coordinates<HingedRigidBody>(0);
  x[theta0] = 0.1;  // first panel deflected by 0.1 rad

  const backsub::Diagnostics start = backsub::diagnostics(model, x);
  backsub::IntegratorSettings rk4;
  rk4.dt = 0.01;
  std::printf("%6s %12s %12s %16s %16s\n", "t [s]", "omega_3", "theta_0", "energy drift",
              "|H| drift");
  backsub::Evaluator evaluator(model);  // back-substitution, with a workspace of its own
  backsub::integrate(evaluator, rk4, 10.0, 100, &x, [&](double t, const Eigen::VectorXd& state) {
                       const backsub::Diagnostics d = backsub::diagnostics(model, state);
                       std::printf("%6.2f %12.8f %12.8f %16.3e %16.3e\n", t,
                                   state[backsub::StateLayout::kRate + 2], state[theta0],
                                   (d.totalEnergy - start.totalEnergy) / start.totalEnergy,
                                   (d.angularMomentum_N - start.angularMomentum_N).norm() /
                                       start.angularMomentum_N.norm());
                       return true;
                     });

  // The full mass-matrix solution is the reference the back-substitution must match.
  // Free functions over the const model and a caller-owned workspace (one per thread).
  backsub::Workspace ws(model);
  backsub::accelerations(model, ws, x);
  backsub::FullMatrixWorkspace full(model);
  backsub::fullMatrixAccelerations(model, full, backsub::DenseSolver::kHouseholderQR, x);
  const Eigen::VectorXd& accBacksub = ws.acc;
  const Eigen::VectorXd& accQR = full.acc;
  std::printf("back-substitution vs Householder QR: relative difference %.1e\n",
              (accBacksub - accQR).norm() / accQR.norm());
  return 0;
}
