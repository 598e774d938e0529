#include "mjcf.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <backsub/errors.h>
#include <backsub/mrp.h>

namespace backsub::mujoco_peer {
namespace {

using gen::HingedRigidBody;
using gen::LinearSpringMassDamper;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

// MuJoCo body quat (w, x, y, z): the rotation taking the child's components to the parent's.
std::string quat(const Eigen::Matrix3d& dcm_parentChild) {
  Eigen::Quaterniond q(dcm_parentChild);
  q.normalize();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

// The attributes of an <inertial> element for central inertia I (body-frame components): its
// principal moments (diaginertia) and the orientation of its principal axes in the body frame
// (quat), from Eigen's symmetric eigensolver in double precision, I = V diag(l) V^T with V a proper
// rotation. Not fullinertia: MuJoCo 2.2.2's compiler diagonalizes a fullinertia itself, and the
// inertia it then uses differs from the one given by up to 1.8e-7 relative (measured on random
// hub inertias of the agreement test; docs/mujoco-peer.md), which alone breaks a 1e-9 agreement.
// The reconstruction from diaginertia and quat is exact to rounding (about 1e-16).
std::string principalInertia(const Eigen::Matrix3d& I) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Eigen::Vector3d l = eig.eigenvalues();
  return "diaginertia=\"" + vec(l) + "\" quat=\"" + quat(V) + "\"";
}

std::string effectorName(const char* listName, std::size_t i) {
  return std::string(listName) + "_" + std::to_string(i);
}

void refuseUnsupported(const Model& model) {
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    if (std::is_same_v<E, HingedRigidBody<double>> || std::is_same_v<E, LinearSpringMassDamper<double>>) {
      return;
    }
    if (!model.effectors(tag).empty()) {
      throw InputError(std::string(E::kListName) + ": the MuJoCo translation has no " +
                       E::kTypeName +
                       " (it translates the hub, hinged_rigid_bodies and linear_spring_mass_dampers)");
    }
  });
  if (model.gravityMu() != 0.0) {
    throw InputError("gravity.mu: the MuJoCo translation runs without gravity (mu must be 0, is " +
                     num(model.gravityMu()) + ")");
  }
}

int idOf(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::logic_error("MuJoCo model has no object named " + name);
  return id;
}

}  // namespace

std::string toMjcf(const Model& model) {
  refuseUnsupported(model);
  std::ostringstream x;
  const HubParams& hub = model.hub();
  x << "<mujoco model=\"backsub\">\n"
       "  <!-- Translated from a backsub model (docs/mujoco-peer.md). Angles in radians; inertias\n"
       "       given about each body's center of mass as principal moments and axes; no geometry. -->\n"
       "  <compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\" boundinertia=\"0\""
       " balanceinertia=\"false\" settotalmass=\"-1\"/>\n"
       "  <option gravity=\"0 0 0\" density=\"0\" viscosity=\"0\">\n"
       "    <flag contact=\"disable\"/>\n"
       "  </option>\n"
       "  <worldbody>\n"
    // The hub's body frame is B (origin at B, axes b1, b2, b3); qpos sets its pose.
    << "    <body name=\"" << kHubBody << "\" pos=\"0 0 0\">\n"
    << "      <freejoint name=\"" << kHubJoint << "\"/>\n"
    << "      <inertial pos=\"" << vec(hub.r_BcB_B) << "\" mass=\"" << num(hub.mass)
    << "\" " << principalInertia(hub.I_Bc_B) << "/>\n";

  const auto& panels = model.effectors<HingedRigidBody>();
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto& p = panels[i];
    const std::string name = effectorName(HingedRigidBody<double>::kListName, i);
    // Body frame at H, axes of H at theta = 0 (quat: dcm_BH = dcm_HB^T); the hinge turns it by
    // theta about h2 (right-handed, as dcm_SH), so the body frame is S; Sc is at -d s1.
    x << "      <body name=\"" << name << "\" pos=\"" << vec(p.r_HB_B) << "\" quat=\""
      << quat(p.dcm_HB.transpose()) << "\">\n"
      << "        <joint name=\"" << name << "_theta\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 1 0\""
      << " stiffness=\"" << num(p.k) << "\" damping=\"" << num(p.c)
      << "\" springref=\"0\" ref=\"0\" armature=\"0\" frictionloss=\"0\" limited=\"false\"/>\n"
      << "        <inertial pos=\"" << num(-p.d) << " 0 0\" mass=\"" << num(p.mass)
      << "\" " << principalInertia(p.I_Sc_S) << "/>\n"
      << "      </body>\n";
  }
  const auto& slosh = model.effectors<LinearSpringMassDamper>();
  for (std::size_t i = 0; i < slosh.size(); ++i) {
    const auto& p = slosh[i];
    const std::string name = effectorName(LinearSpringMassDamper<double>::kListName, i);
    // Body frame at P, axes of B; the slide joint moves it by rho along p_hat (B components).
    x << "      <body name=\"" << name << "\" pos=\"" << vec(p.r_PB_B) << "\">\n"
      << "        <joint name=\"" << name << "_rho\" type=\"slide\" pos=\"0 0 0\" axis=\""
      << vec(p.p_hat_B) << "\" stiffness=\"" << num(p.k) << "\" damping=\"" << num(p.c)
      << "\" springref=\"0\" ref=\"0\" armature=\"0\" frictionloss=\"0\" limited=\"false\"/>\n"
      << "        <!-- a point mass: the smallest rotational inertia MuJoCo accepts (mjMINVAL) -->\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << num(p.mass) << "\" diaginertia=\""
      << num(kPointMassInertia) << " " << num(kPointMassInertia) << " " << num(kPointMassInertia)
      << "\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n"
       "  </worldbody>\n"
       "</mujoco>\n";
  return x.str();
}

std::string toMjcf(const Scenario& scenario) { return toMjcf(buildModel(scenario)); }

mjModel* compileMjcf(const std::string& text) {
  // mjVFS holds 2000 file names of 1000 characters: too large for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "backsub_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(text.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot make a virtual file for the MJCF text");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], text.data(), text.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo refused the MJCF text: ") + error);
  return m;
}

MuJoCoSystem::MuJoCoSystem(const Model& model) : MuJoCoSystem(model, toMjcf(model)) {}

MuJoCoSystem::MuJoCoSystem(const Model& model, std::string mjcf)
    : model_(&model), mjcf_(std::move(mjcf)) {
  refuseUnsupported(model);
  m_ = compileMjcf(mjcf_);
  d_ = mj_makeData(m_);
  hubBody_ = idOf(m_, mjOBJ_BODY, kHubBody);
  const int hubJoint = idOf(m_, mjOBJ_JOINT, kHubJoint);
  hubQpos_ = m_->jnt_qposadr[hubJoint];
  hubDof_ = m_->jnt_dofadr[hubJoint];
  const StateLayout& layout = model.layout();
  qposAdr_.assign(static_cast<std::size_t>(layout.numCoordinates()), -1);
  dofAdr_ = qposAdr_;
  auto map = [&](auto tag, const char* coordinate) {
    using T = decltype(tag);
    for (std::size_t i = 0; i < model.effectors(tag).size(); ++i) {
      const int j = idOf(m_, mjOBJ_JOINT,
                         effectorName(T::Effector::kListName, i) + "_" + coordinate);
      const auto k = static_cast<std::size_t>(layout.coordinateIndex<T::template Type>(i));
      qposAdr_[k] = m_->jnt_qposadr[j];
      dofAdr_[k] = m_->jnt_dofadr[j];
    }
  };
  map(EffectorTag<HingedRigidBody>{}, "theta");
  map(EffectorTag<LinearSpringMassDamper>{}, "rho");
  if (m_->nv != layout.numAccelerations()) {
    throw std::logic_error("MuJoCo model has " + std::to_string(m_->nv) + " dofs, backsub " +
                           std::to_string(layout.numAccelerations()));
  }
  acc_.resize(layout.numAccelerations());
}

MuJoCoSystem::~MuJoCoSystem() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MuJoCoSystem::setState(const Eigen::VectorXd& x) {
  const StateLayout& layout = model_->layout();
  const HubState hub = layout.unpackHub(x);  // checks the size
  const Eigen::Matrix3d dcm_NB = dcmFromMrp(hub.sigma_BN).transpose();
  const Eigen::Quaterniond q(dcm_NB);
  double* qpos = d_->qpos + hubQpos_;
  double* qvel = d_->qvel + hubDof_;
  for (int k = 0; k < 3; ++k) {
    qpos[k] = hub.r_BN_N[k];
    qvel[k] = hub.v_BN_N[k];
    qvel[3 + k] = hub.omega_BN_B[k];
  }
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  for (const CoordinateSlot& s : layout.coordinateSlots()) {
    const auto k = static_cast<std::size_t>(s.accelerationIndex - StateLayout::kHubAccelerations);
    d_->qpos[qposAdr_[k]] = x[s.offset];
    d_->qvel[dofAdr_[k]] = x[s.rateOffset];
  }
  // A force F through B is F at Bc plus the moment (B - Bc) x F = -r_BcB x F.
  const Eigen::Vector3d& F_B = model_->externalForce_B();
  const Eigen::Vector3d torqueAboutBc_B = model_->externalTorque_B() - model_->hub().r_BcB_B.cross(F_B);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> xfrc(d_->xfrc_applied + 6 * hubBody_);
  xfrc.head<3>() = dcm_NB * F_B;
  xfrc.tail<3>() = dcm_NB * torqueAboutBc_B;
}

void MuJoCoSystem::accelerations(Eigen::VectorXd* acc) const {
  acc->resize(model_->layout().numAccelerations());
  for (int k = 0; k < 6; ++k) (*acc)[k] = d_->qacc[hubDof_ + k];
  for (std::size_t k = 0; k < dofAdr_.size(); ++k) {
    (*acc)[StateLayout::kHubAccelerations + static_cast<Eigen::Index>(k)] = d_->qacc[dofAdr_[k]];
  }
}

const Eigen::VectorXd& MuJoCoSystem::forward(const Eigen::VectorXd& x) {
  setState(x);
  mj_forward(m_, d_);
  accelerations(&acc_);
  return acc_;
}

const Eigen::VectorXd& MuJoCoSystem::forwardSmooth(const Eigen::VectorXd& x) {
  setState(x);
  smoothDynamics(m_, d_);
  accelerations(&acc_);
  return acc_;
}

void smoothDynamics(const mjModel* m, mjData* d) {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_comVel(m, d);
  mj_passive(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  mj_fwdAcceleration(m, d);
  mju_copy(d->qacc, d->qacc_smooth, m->nv);
}

}  // namespace backsub::mujoco_peer
