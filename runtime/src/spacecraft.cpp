// Sums the generated effector terms, solves for the accelerations and converts frames. No body's
// equations are written here: every term comes from the generated headers.
#include <backsub/spacecraft.h>

#include <backsub/errors.h>
#include <backsub/mrp.h>

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace backsub {
namespace {

using Hub = gen::Hub<double>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using HubCoords = Hub::Coords;

template <class Stores, class F>
void forEachStore(Stores& stores, F&& f) {
  std::apply([&](auto&... s) { (f(s), ...); }, stores);
}

template <class Store>
constexpr int coordsOf() {
  return std::decay_t<Store>::kN;
}

std::size_t stateOffsetOfCoordinate(std::size_t coordIndex) {
  return 12 + 2 * coordIndex;
}

// Calls f(store, i, q, qDot) for every effector, in state order, with its coordinates and rates
// read from the state vector x.
template <class Stores, class F>
void forEachEffectorState(Stores& stores, const Eigen::VectorXd& x, F&& f) {
  forEachStore(stores, [&](auto& s) {
    using E = typename std::decay_t<decltype(s)>::Effector;
    constexpr int N = E::kNumCoords;
    for (std::size_t i = 0; i < s.params.size(); ++i) {
      const auto offset = static_cast<Eigen::Index>(stateOffsetOfCoordinate(s.coordIndex[i]));
      const typename E::Coords q = x.template segment<N>(offset);
      const typename E::Coords qDot = x.template segment<N>(offset + N);
      f(s, i, q, qDot);
    }
  });
}

template <class Store>
using EffectorOf = typename std::decay_t<Store>::Effector;


}  // namespace

Method parseMethod(std::string_view name) {
  if (name == "backsub") return Method::kBackSubstitution;
  if (name == "householder-qr") return Method::kHouseholderQR;
  if (name == "col-piv-qr") return Method::kColPivHouseholderQR;
  if (name == "lu") return Method::kPartialPivLU;
  if (name == "ldlt") return Method::kLDLT;
  throw InputError("--method: unknown method '" + std::string(name) +
                   "' (expected backsub, householder-qr, col-piv-qr, lu or ldlt)");
}

const char* methodName(Method method) {
  switch (method) {
    case Method::kBackSubstitution:
      return "backsub";
    case Method::kHouseholderQR:
      return "householder-qr";
    case Method::kColPivHouseholderQR:
      return "col-piv-qr";
    case Method::kPartialPivLU:
      return "lu";
    case Method::kLDLT:
      return "ldlt";
  }
  return "unknown";
}

Spacecraft::Spacecraft(const HubParams& hub) : hub_(hub) {
  validateParams<Hub>(hub, Hub::kListName);
  Hub::precompute(hub_, &hubConstants_);
  resizeWorkspace();
}

const HubParams& Spacecraft::hub() const { return hub_; }

void Spacecraft::setExternalLoads(const Vec3& force_B, const Vec3& torque_B) {
  checkParamRule("external.force_B", gen::ParamRule::kAny, force_B);
  checkParamRule("external.torque_B", gen::ParamRule::kAny, torque_B);
  force_B_ = force_B;
  torque_B_ = torque_B;
}

void Spacecraft::setGravity(double mu) {
  checkParamRule("gravity.mu", gen::ParamRule::kNonNegative, mu);
  mu_ = mu;
}

std::size_t Spacecraft::numCoordinates() const { return numCoords_; }

std::size_t Spacecraft::stateSize() const { return 12 + 2 * numCoords_; }

void Spacecraft::resizeWorkspace() {
  numCoords_ = 0;
  forEachStore(stores_, [&](auto& s) {
    for (auto& index : s.coordIndex) {
      index = numCoords_;
      numCoords_ += static_cast<std::size_t>(coordsOf<decltype(s)>());
    }
  });
  qDDot_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(numCoords_));
  // The O(n^2) full-matrix workspace is sized on its first use, so building a large spacecraft
  // effector by effector stays cheap and back-substitution users never hold it.
  fullMatrixSized_ = false;
  M_.resize(0, 0);
}

void Spacecraft::sizeFullMatrixWorkspace() const {
  const Eigen::Index n = static_cast<Eigen::Index>(6 + numCoords_);
  M_ = Eigen::MatrixXd::Zero(n, n);
  f_ = Eigen::VectorXd::Zero(n);
  solution_ = Eigen::VectorXd::Zero(n);
  // Constructing with the size preallocates each decomposition's storage.
  householderQR_ = Eigen::HouseholderQR<Eigen::MatrixXd>(n, n);
  colPivQR_ = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
  ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(n);
  fullMatrixSized_ = true;
}

void Spacecraft::checkState(const Eigen::VectorXd& x) const {
  if (static_cast<std::size_t>(x.size()) != stateSize()) {
    throw std::invalid_argument("state vector has " + std::to_string(x.size()) +
                                " elements, expected " + std::to_string(stateSize()));
  }
}

Eigen::VectorXd Spacecraft::packHubState(const HubState& hub) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(stateSize()));
  x.segment<3>(0) = hub.r_BN_N;
  x.segment<3>(3) = hub.v_BN_N;
  x.segment<3>(6) = hub.sigma_BN;
  x.segment<3>(9) = hub.omega_BN_B;
  return x;
}

HubState Spacecraft::unpackHubState(const Eigen::VectorXd& x) const {
  checkState(x);
  HubState hub;
  hub.r_BN_N = x.segment<3>(0);
  hub.v_BN_N = x.segment<3>(3);
  hub.sigma_BN = x.segment<3>(6);
  hub.omega_BN_B = x.segment<3>(9);
  return hub;
}

void Spacecraft::derivatives(const Eigen::VectorXd& x, Eigen::VectorXd* xDot, Method method) const {
  checkState(x);
  if (xDot->size() != x.size()) xDot->resize(x.size());
  Vec3 rDDot_BN_N;
  Vec3 omegaDot_BN_B;
  solve(x, method, &rDDot_BN_N, &omegaDot_BN_B);
  xDot->segment<3>(0) = x.segment<3>(3);
  xDot->segment<3>(3) = rDDot_BN_N;
  xDot->segment<3>(6) = mrpRate(x.segment<3>(6), x.segment<3>(9));
  xDot->segment<3>(9) = omegaDot_BN_B;
  forEachStore(stores_, [&](const auto& s) {
    constexpr int N = coordsOf<decltype(s)>();
    for (const std::size_t k : s.coordIndex) {
      const Eigen::Index offset = static_cast<Eigen::Index>(stateOffsetOfCoordinate(k));
      xDot->template segment<N>(offset) = x.template segment<N>(offset + N);
      xDot->template segment<N>(offset + N) = qDDot_.template segment<N>(static_cast<Eigen::Index>(k));
    }
  });
}

void Spacecraft::accelerations(const Eigen::VectorXd& x, Eigen::VectorXd* acc, Method method) const {
  checkState(x);
  const Eigen::Index n = static_cast<Eigen::Index>(6 + numCoords_);
  if (acc->size() != n) acc->resize(n);
  Vec3 rDDot_BN_N;
  Vec3 omegaDot_BN_B;
  solve(x, method, &rDDot_BN_N, &omegaDot_BN_B);
  acc->segment<3>(0) = rDDot_BN_N;
  acc->segment<3>(3) = omegaDot_BN_B;
  acc->tail(n - 6) = qDDot_;
}

void Spacecraft::solve(const Eigen::VectorXd& x, Method method, Vec3* rDDot_BN_N,
                       Vec3* omegaDot_BN_B) const {
  Vec3 rDDot_BN_B;
  if (method == Method::kBackSubstitution) {
    solveBackSubstitution(x, &rDDot_BN_B, omegaDot_BN_B);
  } else {
    solveFullMatrix(x, method, &rDDot_BN_B, omegaDot_BN_B);
  }
  const Mat3 dcm_BN = dcmFromMrp(x.segment<3>(6));
  *rDDot_BN_N = dcm_BN.transpose() * rDDot_BN_B;
  // Every body sees the same g, so M x = f + M[:, 0:3] g_B: only rDDot shifts, and the
  // coordinates' accelerations (computed from the gravity-free rDDot) stay as they are.
  if (mu_ != 0) *rDDot_BN_N += gravity_N(x, dcm_BN);
}

void Spacecraft::solveBackSubstitution(const Eigen::VectorXd& x, Vec3* rDDot_BN_B,
                                       Vec3* omegaDot_BN_B) const {
  const Vec3 omega_BN_B = x.segment<3>(9);
  gen::BackSubTerms<double, 0> hubTerms;
  Hub::backSubstitution(hub_, hubConstants_, HubCoords(), HubCoords(), omega_BN_B, &hubTerms);
  Mat3 A = hubTerms.A;
  Mat3 B = hubTerms.B;
  Mat3 C = hubTerms.C;
  Mat3 D = hubTerms.D;
  Vec3 vecTrans = hubTerms.vecTrans + force_B_;  // force_B acts through B
  Vec3 vecRot = hubTerms.vecRot + torque_B_;

  forEachEffectorState(stores_, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    auto& terms = s.backSub[i];
    EffectorOf<decltype(s)>::backSubstitution(s.params[i], s.constants[i], q, qDot, omega_BN_B, &terms);
    A += terms.A;
    B += terms.B;
    C += terms.C;
    D += terms.D;
    vecTrans += terms.vecTrans;
    vecRot += terms.vecRot;
  });

  // Schur complement (paper eqs. 51-52). A is the system mass times identity plus the effectors'
  // couplings and the Schur complement is an inertia: both are well conditioned 3x3 matrices, for
  // which Eigen's closed-form fixed-size inverse is exact to rounding and far cheaper than a
  // pivoted factorization (whose solve takes Eigen's generic blocked path).
  const Mat3 Ainv = A.inverse();
  const Mat3 Ainv_B = Ainv * B;
  const Vec3 Ainv_vecTrans = Ainv * vecTrans;
  const Mat3 schur = D - C * Ainv_B;
  *omegaDot_BN_B = schur.inverse() * (vecRot - C * Ainv_vecTrans);
  *rDDot_BN_B = Ainv_vecTrans - Ainv_B * *omegaDot_BN_B;

  Vec6 hubAcc;
  hubAcc << *rDDot_BN_B, *omegaDot_BN_B;
  forEachStore(stores_, [&](const auto& s) {
    constexpr int N = coordsOf<decltype(s)>();
    for (std::size_t i = 0; i < s.params.size(); ++i) {
      const auto& terms = s.backSub[i];
      qDDot_.template segment<N>(static_cast<Eigen::Index>(s.coordIndex[i])).noalias() =
          terms.ab * hubAcc + terms.c;
    }
  });
}

void Spacecraft::assemble(const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f) const {
  const Vec3 omega_BN_B = x.segment<3>(9);
  gen::KaneTerms<double, 0> hubTerms;
  Hub::kaneTerms(hub_, hubConstants_, HubCoords(), HubCoords(), omega_BN_B, &hubTerms);
  M->topLeftCorner<6, 6>() = hubTerms.M_hh;
  f->head<6>() = hubTerms.f_h;
  f->head<3>() += force_B_;
  f->segment<3>(3) += torque_B_;

  forEachEffectorState(stores_, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
    using E = EffectorOf<decltype(s)>;
    constexpr int N = E::kNumCoords;
    auto& terms = s.kane[i];
    E::kaneTerms(s.params[i], s.constants[i], q, qDot, omega_BN_B, &terms);
    const Eigen::Index row = 6 + static_cast<Eigen::Index>(s.coordIndex[i]);
    M->template topLeftCorner<6, 6>() += terms.M_hh;
    M->template block<N, 6>(row, 0) = terms.M_qh;
    M->template block<6, N>(0, row) = terms.M_qh.transpose();
    M->template block<N, N>(row, row) = terms.M_qq;
    f->template head<6>() += terms.f_h;
    f->template segment<N>(row) = terms.f_q;
  });
}

void Spacecraft::solveFullMatrix(const Eigen::VectorXd& x, Method method, Vec3* rDDot_BN_B,
                                 Vec3* omegaDot_BN_B) const {
  if (!fullMatrixSized_) sizeFullMatrixWorkspace();
  assemble(x, &M_, &f_);
  switch (method) {
    case Method::kHouseholderQR:
      householderQR_.compute(M_);
      solution_ = householderQR_.solve(f_);
      break;
    case Method::kColPivHouseholderQR:
      colPivQR_.compute(M_);
      solution_ = colPivQR_.solve(f_);
      break;
    case Method::kPartialPivLU:
      lu_.compute(M_);
      solution_ = lu_.solve(f_);
      break;
    case Method::kLDLT:
      ldlt_.compute(M_);
      if (ldlt_.info() != Eigen::Success) throw std::runtime_error("ldlt: mass matrix factorization failed");
      solution_ = ldlt_.solve(f_);
      break;
    case Method::kBackSubstitution:
      throw std::logic_error("solveFullMatrix called for back-substitution");
  }
  *rDDot_BN_B = solution_.head<3>();
  *omegaDot_BN_B = solution_.segment<3>(3);
  qDDot_ = solution_.tail(static_cast<Eigen::Index>(numCoords_));
}

void Spacecraft::massMatrix(const Eigen::VectorXd& x, Eigen::MatrixXd* M, Eigen::VectorXd* f) const {
  checkState(x);
  const Eigen::Index n = static_cast<Eigen::Index>(6 + numCoords_);
  M->setZero(n, n);
  f->setZero(n);
  assemble(x, M, f);
}

void Spacecraft::firstMoment(const Eigen::VectorXd& x, double* mass, Vec3* firstMoment_B) const {
  gen::FirstMoment<double> sum;
  Hub::firstMoment(hub_, hubConstants_, HubCoords(), &sum);
  forEachEffectorState(stores_, x, [&](const auto& s, std::size_t i, const auto& q, const auto&) {
    gen::FirstMoment<double> part;
    EffectorOf<decltype(s)>::firstMoment(s.params[i], s.constants[i], q, &part);
    sum.mass += part.mass;
    sum.firstMoment_B += part.firstMoment_B;
  });
  *mass = sum.mass;
  *firstMoment_B = sum.firstMoment_B;
}

Vec3 Spacecraft::gravity_N(const Eigen::VectorXd& x, const Mat3& dcm_BN) const {
  double mass = 0;
  Vec3 firstMoment_B;
  firstMoment(x, &mass, &firstMoment_B);
  const Vec3 r_CN_N = x.segment<3>(0) + dcm_BN.transpose() * (firstMoment_B / mass);
  const double r = r_CN_N.norm();
  if (!(r > 0)) throw std::domain_error("gravity: the system center of mass is at the central body");
  return (-mu_ / (r * r * r)) * r_CN_N;
}

Diagnostics Spacecraft::diagnostics(const Eigen::VectorXd& x) const {
  checkState(x);
  const Vec3 r_BN_N = x.segment<3>(0);
  const Vec3 v_BN_N = x.segment<3>(3);
  const Mat3 dcm_BN = dcmFromMrp(x.segment<3>(6));
  const Mat3 dcm_NB = dcm_BN.transpose();
  const Vec3 omega_BN_B = x.segment<3>(9);
  const Vec3 v_BN_B = dcm_BN * v_BN_N;

  // Every body's mass properties (for C and its velocity relative to B).
  double mass = 0;
  Vec3 firstMoment_B = Vec3::Zero();
  Vec3 firstMomentPrime_B = Vec3::Zero();
  // Energy and momenta twice: with inertial velocities, and relative to C. The relative sums
  // are taken directly rather than as differences of inertial ones, which would lose every
  // digit of a 10 J spin to a 1e10 J orbit.
  double kinetic = 0;
  double potential = 0;
  Vec3 P_B = Vec3::Zero();
  Vec3 H_B = Vec3::Zero();  // about B, inertial velocities

  auto visitBody = [&](const auto& effector, const auto& params, const auto& q, const auto& qDot) {
    using E = std::decay_t<decltype(effector)>;
    gen::MassProperties<double> props;
    E::massProperties(params, q, qDot, &props);
    mass += props.mass;
    firstMoment_B += props.firstMoment_B;
    firstMomentPrime_B += props.firstMomentPrime_B;
    gen::EnergyMomentum<double> em;
    E::energyMomentum(params, q, qDot, v_BN_B, omega_BN_B, &em);
    kinetic += em.kineticEnergy;
    potential += em.potentialEnergy;
    P_B += em.linearMomentum_B;
    H_B += em.angularMomentum_B;
  };
  auto forEachBody = [&](auto&& visit) {
    visit(Hub(), hub_, HubCoords(), HubCoords());
    forEachEffectorState(stores_, x, [&](const auto& s, std::size_t i, const auto& q, const auto& qDot) {
      visit(EffectorOf<decltype(s)>(), s.params[i], q, qDot);
    });
  };
  forEachBody(visitBody);

  const Vec3 c_B = firstMoment_B / mass;        // r_CB
  const Vec3 cPrime_B = firstMomentPrime_B / mass;
  // v_CN = v_BN + omega x c + c'; the hub translating with -(omega x c + c') makes C still.
  const Vec3 v_BC_B = -(omega_BN_B.cross(c_B) + cPrime_B);

  double kineticRelative = 0;
  Vec3 P_rel_B = Vec3::Zero();
  Vec3 H_rel_B = Vec3::Zero();  // about B, velocities relative to C
  forEachBody([&](const auto& effector, const auto& params, const auto& q, const auto& qDot) {
    using E = std::decay_t<decltype(effector)>;
    gen::EnergyMomentum<double> em;
    E::energyMomentum(params, q, qDot, v_BC_B, omega_BN_B, &em);
    kineticRelative += em.kineticEnergy;
    P_rel_B += em.linearMomentum_B;
    H_rel_B += em.angularMomentum_B;
  });

  Diagnostics d;
  d.mass = mass;
  d.r_CN_N = r_BN_N + dcm_NB * c_B;
  d.v_CN_N = v_BN_N + dcm_NB * (omega_BN_B.cross(c_B) + cPrime_B);
  d.linearMomentum_N = dcm_NB * P_B;
  const double gravityPotential = mu_ != 0 ? -mu_ * mass / d.r_CN_N.norm() : 0.0;

  d.totalEnergy = kinetic + potential + gravityPotential;
  // H_N = sum (r_BN + r_iB) x m v_i + I w = r_BN x P + H_B.
  d.angularMomentum_N = r_BN_N.cross(d.linearMomentum_N) + dcm_NB * H_B;
  d.rotationalEnergy = kineticRelative + potential;
  // About C: H_C = H_B - c x P (P_rel vanishes up to rounding; kept for exactness).
  d.rotationalAngularMomentum_N = dcm_NB * (H_rel_B - c_B.cross(P_rel_B));
  d.orbitalEnergy = 0.5 * mass * d.v_CN_N.squaredNorm() + gravityPotential;
  d.orbitalAngularMomentum_N = d.r_CN_N.cross(mass * d.v_CN_N);
  return d;
}

}  // namespace backsub
