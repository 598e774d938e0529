#pragma once
// Conserved quantities of a state (docs/conventions.md), N components.

#include <Eigen/Core>
#include <array>

#include <backsub/model_fwd.h>

namespace backsub {

struct Diagnostics {
  double totalEnergy = 0;        // kinetic + spring potential (+ gravity potential when on)
  Vec3 angularMomentum_N = Vec3::Zero();  // about N
  double rotationalEnergy = 0;   // kinetic energy relative to C + spring potential
  Vec3 rotationalAngularMomentum_N = Vec3::Zero();  // about C, relative velocities
  double orbitalEnergy = 0;      // 1/2 m v_C^2 - mu m / |r_CN| (0 potential without gravity)
  Vec3 orbitalAngularMomentum_N = Vec3::Zero();     // r_CN x m v_CN
  double mass = 0;
  Vec3 r_CN_N = Vec3::Zero();    // system center of mass
  Vec3 v_CN_N = Vec3::Zero();    // inertial velocity of the system center of mass
  Vec3 linearMomentum_N = Vec3::Zero();
};

// Throws std::invalid_argument when x does not have model.layout().size() elements.
Diagnostics diagnostics(const Model& model, const Eigen::VectorXd& x);

// diagnostics(model, x).totalEnergy without the rest (the energy balance asks for it at every
// step): the same sums, the gravity potential's center of mass from firstMoment (equal to
// rounding). Allocation-free.
double totalEnergy(const Model& model, const Eigen::VectorXd& x);

// The conserved quantities a time history records after the state, as named columns (the CSV
// of `backsub simulate --out`, the Python package's diagnostics): "total_energy", "H_N_0..2",
// then the same with the prefixes "rotational_" and "orbital_".
inline constexpr int kNumDiagnosticColumns = 12;
const std::array<const char*, kNumDiagnosticColumns>& diagnosticColumnNames();
std::array<double, kNumDiagnosticColumns> diagnosticColumns(const Diagnostics& d);

}  // namespace backsub
