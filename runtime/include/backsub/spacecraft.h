#pragma once
// A rigid hub with any number of each generated effector type, and its equations of motion solved
// either by back-substitution or through the full system mass matrix.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <backsub/generated/registry.h>

namespace backsub {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using HubParams = gen::RigidHub<double>::Params;

enum class Method { kBackSubstitution, kHouseholderQR, kColPivHouseholderQR, kPartialPivLU, kLDLT };

// "backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"; throws InputError naming "--method".
Method parseMethod(std::string_view name);
const char* methodName(Method method);

struct HubState {
  Vec3 r_BN_N = Vec3::Zero();
  Vec3 v_BN_N = Vec3::Zero();
  Vec3 sigma_BN = Vec3::Zero();
  Vec3 omega_BN_B = Vec3::Zero();
};

// Diagnostics of SPEC section 3, N components.
struct Diagnostics {
  double totalEnergy = 0;        // kinetic + spring potential (+ gravity potential when on)
  Vec3 angularMomentum_N;        // about N
  double rotationalEnergy = 0;   // kinetic energy relative to C + spring potential
  Vec3 rotationalAngularMomentum_N;  // about C, relative velocities
  double orbitalEnergy = 0;      // 1/2 m v_C^2 - mu m / |r_CN| (0 potential without gravity)
  Vec3 orbitalAngularMomentum_N;     // r_CN x m v_CN
  double mass = 0;
  Vec3 r_CN_N;                   // system center of mass
};

// State vector layout (one flat Eigen::VectorXd):
//   [0,3) r_BN_N, [3,6) v_BN_N, [6,9) sigma_BN, [9,12) omega_BN_B,
//   then for each effector type in gen::EffectorTypes order, for each effector of that type in
//   the order it was added: its coordinates q (kNumCoords values), then their rates qDot.
// The generalized speeds (and derivatives()'s acceleration order) follow the same effector order.
class Spacecraft {
 public:
  explicit Spacecraft(const HubParams& hub);

  // Adds an effector of generated type T (e.g. gen::HingedRigidBody); returns its index in its type.
  template <template <typename> class T>
  std::size_t add(const typename T<double>::Params& params);

  template <template <typename> class T>
  const std::vector<typename T<double>::Params>& effectors() const;

  const HubParams& hub() const;
  void setExternalLoads(const Vec3& force_B, const Vec3& torque_B);
  void setGravity(double mu);  // point mass at N evaluated at the system center of mass; 0 = off

  std::size_t numCoordinates() const;  // sum of every effector's kNumCoords
  std::size_t stateSize() const;       // 12 + 2 * numCoordinates()
  // Offset in the state vector of effector `index` of type T (its q; its qDot follows).
  template <template <typename> class T>
  std::size_t stateOffset(std::size_t index) const;

  Eigen::VectorXd packHubState(const HubState& hub) const;  // effector states zero
  HubState unpackHubState(const Eigen::VectorXd& x) const;

  // xDot = dx/dt. Allocation-free for kBackSubstitution once the Spacecraft is built.
  void derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot,
                   Method method = Method::kBackSubstitution) const;

  // Accelerations only, in generalized-speed order: rDDot_BN_N (3), omegaDot_BN_B (3), then each
  // coordinate's second derivative.
  void accelerations(const Eigen::VectorXd& x, Eigen::VectorXd* acc, Method method) const;

  // Full system M x = f in unknowns x = [rDDot_BN_B; omegaDot_BN_B; qDDot] (B components),
  // without gravity (uniform gravity only shifts rDDot by g). For tests and the baseline.
  void massMatrix(const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f) const;

  Diagnostics diagnostics(const Eigen::VectorXd& x) const;
};

}  // namespace backsub
