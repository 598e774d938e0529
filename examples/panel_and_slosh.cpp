// Builds a spacecraft in code (no scenario file), simulates it for 10 s with both solution
// methods and prints a small table of the hub rate, the panel angle and the conserved quantities.
#include <backsub/integrators.h>
#include <backsub/spacecraft.h>

#include <cmath>
#include <cstdio>

int main() {
  using backsub::gen::HingedRigidBody;
  using backsub::gen::LinearSpringMassDamper;

  backsub::HubParams hub;
  hub.mass = 750.0;
  hub.I_Bc_B = Eigen::Vector3d(900.0, 800.0, 600.0).asDiagonal();
  hub.r_BcB_B = Eigen::Vector3d(0.0, 0.0, 0.1);
  backsub::Spacecraft sc(hub);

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
    sc.add<HingedRigidBody>(panel);
  }
  LinearSpringMassDamper<double>::Params slosh;
  slosh.mass = 20.0;
  slosh.k = 150.0;  // N/m
  slosh.r_PB_B = Eigen::Vector3d(0.0, 0.0, -0.3);
  slosh.p_hat_B = Eigen::Vector3d(1.0, 0.0, 0.0);
  sc.add<LinearSpringMassDamper>(slosh);

  backsub::HubState hubState;
  hubState.omega_BN_B = Eigen::Vector3d(0.02, -0.01, 0.05);
  Eigen::VectorXd x = sc.packHubState(hubState);
  x[sc.stateOffset<HingedRigidBody>(0)] = 0.1;  // first panel deflected by 0.1 rad

  const backsub::Diagnostics start = sc.diagnostics(x);
  backsub::IntegratorSettings rk4;
  rk4.dt = 0.01;
  std::printf("%6s %12s %12s %16s %16s\n", "t [s]", "omega_3", "theta_0", "energy drift",
              "|H| drift");
  backsub::integrate(sc, backsub::Method::kBackSubstitution, rk4, 10.0, 100, &x,
                     [&](double t, const Eigen::VectorXd& state) {
                       const backsub::Diagnostics d = sc.diagnostics(state);
                       std::printf("%6.2f %12.8f %12.8f %16.3e %16.3e\n", t, state[11],
                                   state[sc.stateOffset<HingedRigidBody>(0)],
                                   (d.totalEnergy - start.totalEnergy) / start.totalEnergy,
                                   (d.angularMomentum_N - start.angularMomentum_N).norm() /
                                       start.angularMomentum_N.norm());
                       return true;
                     });

  // The full mass-matrix solution is the reference the back-substitution must match.
  Eigen::VectorXd accBacksub, accQR;
  sc.accelerations(x, &accBacksub, backsub::Method::kBackSubstitution);
  sc.accelerations(x, &accQR, backsub::Method::kHouseholderQR);
  std::printf("back-substitution vs Householder QR: relative difference %.1e\n",
              (accBacksub - accQR).norm() / accQR.norm());
  return 0;
}
