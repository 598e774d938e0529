#pragma once
// Exact linear models xDot = A x + B u of the back-substituted equations, and their modes.
//
// A = d xDot / d x and B = d xDot / d u come from forward-mode automatic differentiation through
// the templated derivative path (dynamics.h), not from finite differences: the model is cast to
// an AD scalar, the state and the inputs are seeded, and the derivative path carries the exact
// tangents. The attitude coordinates are the MRP set the state holds, so A is the linearisation
// about that MRP set (no shadow-set switch happens in a derivative evaluation).
//
// Inputs u, in this order (docs/linearization.md): force_B[0..2] and torque_B[0..2] (the external loads,
// B components), then every actuator parameter (gen::ParamRole::kActuator) of every effector in
// state order, named "<kListName>[i].<name>" (a vector parameter adds "[k]" per component).

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include <backsub/model_fwd.h>

namespace backsub {

struct LinearModel {
  std::vector<std::string> states;  // StateLayout::stateNames(), the CSV column names
  std::vector<std::string> inputs;
  Eigen::MatrixXd A;  // states x states
  Eigen::MatrixXd B;  // states x inputs
  Eigen::VectorXd x;  // the operating point
};

// The input names of the model, in B's column order.
std::vector<std::string> inputNames(const Model& model);

// A and B at state x with the model's loads, gravity and actuator values as the operating point.
// Throws std::invalid_argument when x does not fit the model.
LinearModel linearize(const Model& model, const Eigen::VectorXd& x);

struct Participant {
  std::string name;     // a configuration coordinate (a state that is not a rate)
  double magnitude;     // |shape entry|, the largest participant has 1
  double phaseDeg;      // phase relative to the largest participant
};

struct Mode {
  std::complex<double> eigenvalue;  // the member of the pair with positive imaginary part
  double frequencyRadPerS = 0;      // natural frequency |lambda|
  double frequencyHz = 0;
  double dampedFrequencyRadPerS = 0;  // Im(lambda): what a time history oscillates at
  double dampingRatio = 0;          // -Re(lambda) / |lambda|
  // The right eigenvector over the configuration coordinates, scaled so that its largest entry
  // is exactly 1 (StateLayout order: r_BN_N, sigma_BN, then each effector's q).
  Eigen::VectorXcd shape;
  std::vector<std::string> shapeNames;
  std::vector<Participant> largest;  // entries with magnitude >= 0.1, largest first (at most 5)
  // Coupling to the hub's rotation: the share of the mode's kinetic energy that is the hub's
  // rotation about its own center of mass, (1/2) w^H I_Bc_B w / (1/2) u^H M u with w the mode's
  // omega_BN_B and u all its rates (an energy participation factor, docs/linearization.md). In
  // [0, 1].
  double hubRotationShare = 0;
  // The right eigenvector over the whole state (for exciting the mode in a simulation).
  Eigen::VectorXcd stateVector;
};

struct ModalAnalysis {
  std::vector<Mode> modes;           // oscillatory pairs, lowest natural frequency first
  int rigidBodyModes = 0;            // eigenvalues with |lambda| <= zeroTolerance
  std::vector<std::complex<double>> otherEigenvalues;  // real, nonzero (overdamped, unstable)
  Eigen::VectorXcd eigenvalues;      // all of A's, as Eigen's EigenSolver returns them
  double zeroTolerance = 0;
};

// Eigen-decomposition of A. An eigenvalue counts as zero (a rigid-body mode: the free hub's
// position and attitude) when |lambda| <= 1e-6 max(1, ||A||_inf): the free hub's double
// integrators are Jordan blocks whose computed eigenvalues scatter by about sqrt(eps) ||A||.
// A pair is oscillatory when Im(lambda) > that tolerance.
ModalAnalysis modalAnalysis(const Model& model, const LinearModel& linear);

}  // namespace backsub
