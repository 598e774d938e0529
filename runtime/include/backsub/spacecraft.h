#pragma once
// A rigid hub with any number of each generated effector type, and its equations of motion solved
// either by back-substitution or through the full system mass matrix.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <backsub/generated/registry.h>
#include <backsub/param_rules.h>

namespace backsub {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using HubParams = gen::RigidHub<double>::Params;

enum class Method { kBackSubstitution, kHouseholderQR, kColPivHouseholderQR, kPartialPivLU, kLDLT };

// "backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"; throws InputError naming "--method".
Method parseMethod(std::string_view name);
const char* methodName(Method method);

// A generated effector type as a value, so that generic code (lambdas taking `auto tag`) can be
// written once for every type: `using Params = typename decltype(tag)::Params;`, `sc.add(tag, p)`.
template <template <typename> class T>
struct EffectorTag {
  template <typename Scalar>
  using Type = T<Scalar>;
  using Effector = T<double>;
  using Params = typename T<double>::Params;
};

namespace detail {
template <typename List>
struct EffectorTypeLoop;
template <template <typename> class... Ts>
struct EffectorTypeLoop<gen::EffectorTypeList<Ts...>> {
  template <class F>
  static void apply(F& f) {
    (f(EffectorTag<Ts>{}), ...);
  }
};
}  // namespace detail

// Calls f(EffectorTag<T>{}) for every generated effector type T, in gen::EffectorTypes order.
template <class F>
void forEachEffectorType(F&& f) {
  detail::EffectorTypeLoop<gen::EffectorTypes>::apply(f);
}

struct HubState {
  Vec3 r_BN_N = Vec3::Zero();
  Vec3 v_BN_N = Vec3::Zero();
  Vec3 sigma_BN = Vec3::Zero();
  Vec3 omega_BN_B = Vec3::Zero();
};

// Diagnostics of SPEC section 3, N components.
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

namespace detail {
// Parameters of every effector of one generated type, and the per-effector workspace that keeps
// derivatives() free of heap allocation.
template <template <typename> class T>
struct EffectorStore {
  using Effector = T<double>;
  static constexpr int kN = Effector::kNumCoords;
  std::vector<typename Effector::Params> params;
  std::vector<typename Effector::Constants> constants;  // precompute(params[i]), parameter-only
  std::vector<std::size_t> coordIndex;  // first generalized coordinate of each effector
  mutable std::vector<gen::BackSubTerms<double, kN>> backSub;
  mutable std::vector<gen::KaneTerms<double, kN>> kane;
};
template <typename List>
struct EffectorStoreTuple;
template <template <typename> class... Ts>
struct EffectorStoreTuple<gen::EffectorTypeList<Ts...>> {
  using type = std::tuple<EffectorStore<Ts>...>;
};
}  // namespace detail

// State vector layout (one flat Eigen::VectorXd):
//   [0,3) r_BN_N, [3,6) v_BN_N, [6,9) sigma_BN, [9,12) omega_BN_B,
//   then for each effector type in gen::EffectorTypes order, for each effector of that type in
//   the order it was added: its coordinates q (kNumCoords values), then their rates qDot.
// The generalized speeds (and derivatives()'s acceleration order) follow the same effector order.
//
// Not thread-safe: the const solve functions reuse mutable workspace (preallocated so that the
// solve paths do not allocate). Use one Spacecraft per thread; copies are independent.
class Spacecraft {
 public:
  // Throws InputError ("hub.<field>: ...") when a parameter breaks its gen::ParamRule.
  explicit Spacecraft(const HubParams& hub);

  // Adds an effector of generated type T (e.g. gen::HingedRigidBody); returns its index in its type.
  // Throws InputError ("<kListName>[i].<field>: ...") when a parameter breaks its gen::ParamRule.
  template <template <typename> class T>
  std::size_t add(const typename T<double>::Params& params);

  template <template <typename> class T>
  const std::vector<typename T<double>::Params>& effectors() const;

  const HubParams& hub() const;
  void setExternalLoads(const Vec3& force_B, const Vec3& torque_B);
  void setGravity(double mu);  // point mass at N evaluated at the system center of mass; 0 = off
  const Vec3& externalForce_B() const { return force_B_; }
  const Vec3& externalTorque_B() const { return torque_B_; }
  double gravityMu() const { return mu_; }

  std::size_t numCoordinates() const;  // sum of every effector's kNumCoords
  std::size_t stateSize() const;       // 12 + 2 * numCoordinates()
  // Offset in the state vector of effector `index` of type T (its q; its qDot follows).
  template <template <typename> class T>
  std::size_t stateOffset(std::size_t index) const;

  // The same, for generic code holding an EffectorTag (see forEachEffectorType).
  template <template <typename> class T>
  std::size_t add(EffectorTag<T>, const typename T<double>::Params& params) { return add<T>(params); }
  template <template <typename> class T>
  const std::vector<typename T<double>::Params>& effectors(EffectorTag<T>) const { return effectors<T>(); }
  template <template <typename> class T>
  std::size_t stateOffset(EffectorTag<T>, std::size_t index) const { return stateOffset<T>(index); }

  // Calls f(tag, index, params, stateOffset) for every effector, in state-vector order.
  template <class F>
  void forEachEffector(F&& f) const;

  Eigen::VectorXd packHubState(const HubState& hub) const;  // effector states zero
  HubState unpackHubState(const Eigen::VectorXd& x) const;

  // xDot = dx/dt. Allocation-free for kBackSubstitution once the Spacecraft is built (and xDot has
  // stateSize() elements). The full-matrix methods size their matrix and decompositions on the
  // first call after an add() and reuse them (Eigen's solve() still allocates a temporary).
  // Throws std::invalid_argument when x has the wrong size.
  void derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot,
                   Method method = Method::kBackSubstitution) const;

  // Accelerations only, in generalized-speed order: rDDot_BN_N (3), omegaDot_BN_B (3), then each
  // coordinate's second derivative.
  void accelerations(const Eigen::VectorXd& x, Eigen::VectorXd* acc, Method method) const;

  // Full system M x = f in unknowns x = [rDDot_BN_B; omegaDot_BN_B; qDDot] (B components),
  // without gravity (uniform gravity only shifts rDDot by g). f includes the external loads.
  // For tests and the baseline.
  void massMatrix(const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f) const;

  Diagnostics diagnostics(const Eigen::VectorXd& x) const;

 private:
  using Stores = typename detail::EffectorStoreTuple<gen::EffectorTypes>::type;

  template <template <typename> class T>
  detail::EffectorStore<T>& store() { return std::get<detail::EffectorStore<T>>(stores_); }
  template <template <typename> class T>
  const detail::EffectorStore<T>& store() const { return std::get<detail::EffectorStore<T>>(stores_); }

  void checkState(const Eigen::VectorXd& x) const;
  // Numbers the generalized coordinates (type-major order) and sizes the workspace.
  void resizeWorkspace();
  void sizeFullMatrixWorkspace() const;
  // Hub accelerations (rDDot in N components, gravity included); coordinates' into qDDot_.
  void solve(const Eigen::VectorXd& x, Method method, Vec3* rDDot_BN_N, Vec3* omegaDot_BN_B) const;
  void solveBackSubstitution(const Eigen::VectorXd& x, Vec3* rDDot_BN_B, Vec3* omegaDot_BN_B) const;
  void solveFullMatrix(const Eigen::VectorXd& x, Method method, Vec3* rDDot_BN_B,
                       Vec3* omegaDot_BN_B) const;
  // Writes every nonzero block of M and all of f; the effector-effector blocks are left untouched.
  void assemble(const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f) const;
  // Total mass, and first moment about B (B components), of every body.
  void firstMoment(const Eigen::VectorXd& x, double* mass, Vec3* firstMoment_B) const;
  Vec3 gravity_N(const Eigen::VectorXd& x, const Mat3& dcm_BN) const;

  HubParams hub_;
  gen::Hub<double>::Constants hubConstants_;
  Stores stores_;
  std::size_t numCoords_ = 0;
  Vec3 force_B_ = Vec3::Zero();
  Vec3 torque_B_ = Vec3::Zero();
  double mu_ = 0;

  // Workspace, sized by resizeWorkspace() whenever an effector is added (the full-matrix part on
  // the first full-matrix solve after that).
  mutable Eigen::VectorXd qDDot_;
  mutable bool fullMatrixSized_ = false;
  mutable Eigen::MatrixXd M_;  // its effector-effector blocks stay zero
  mutable Eigen::VectorXd f_;
  mutable Eigen::VectorXd solution_;
  mutable Eigen::HouseholderQR<Eigen::MatrixXd> householderQR_;
  mutable Eigen::ColPivHouseholderQR<Eigen::MatrixXd> colPivQR_;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  mutable Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

template <template <typename> class T>
std::size_t Spacecraft::add(const typename T<double>::Params& params) {
  auto& s = store<T>();
  const std::size_t index = s.params.size();
  validateParams<T<double>>(params,
                            std::string(T<double>::kListName) + "[" + std::to_string(index) + "]");
  s.params.push_back(params);
  s.constants.emplace_back();
  T<double>::precompute(params, &s.constants.back());
  s.coordIndex.push_back(0);  // resizeWorkspace() numbers coordinates in type-major order
  s.backSub.emplace_back();
  s.kane.emplace_back();
  resizeWorkspace();
  return index;
}

template <template <typename> class T>
const std::vector<typename T<double>::Params>& Spacecraft::effectors() const {
  return store<T>().params;
}

template <template <typename> class T>
std::size_t Spacecraft::stateOffset(std::size_t index) const {
  return 12 + 2 * store<T>().coordIndex.at(index);
}

template <class F>
void Spacecraft::forEachEffector(F&& f) const {
  forEachEffectorType([&](auto tag) {
    const auto& list = effectors(tag);
    for (std::size_t i = 0; i < list.size(); ++i) f(tag, i, list[i], stateOffset(tag, i));
  });
}

}  // namespace backsub
