#pragma once
// MuJoCo as a peer engine (docs/mujoco-peer.md): a backsub model translated to MJCF, MuJoCo's XML,
// and backsub states and accelerations converted to and from MuJoCo's generalized coordinates.
// For the benchmark and the agreement test only; the backsub library does not depend on MuJoCo.
//
// What is translated: the hub (a body with a free joint, its origin at B), every
// hinged_rigid_body (a child body at the hinge point H, oriented as the hinge frame, with a hinge
// joint about its second axis: stiffness k, damping c) and every linear_spring_mass_damper (a
// child body at P, oriented as B, with a slide joint along p_hat: stiffness k, damping c). Any
// other effector type, and gravity, are refused with an InputError naming the list or field.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include <backsub/model.h>
#include <backsub/scenario.h>

namespace backsub::mujoco_peer {

// Rotational inertia (kg m^2, each principal moment) given to a slosh particle's body. backsub's
// particle is a point mass; MuJoCo refuses a moving body whose principal moments are below
// mjMINVAL (1e-15), so this is the smallest value it accepts. The particle's body cannot turn
// relative to the hub (a slide joint), so the only effect is 1e-15 kg m^2 added, isotropically,
// to the hub's inertia about the particle: no gyroscopic term (omega x (j I) omega = 0), a change
// of the mass matrix of norm at most n * 1e-15 for n particles, hence a relative change of the
// accelerations of at most n * 1e-15 |omegaDot| / (smallest eigenvalue of the mass matrix) (the
// agreement test computes this bound for each case and requires it below 1e-13 of the largest
// acceleration; it is at most 4e-17 there, eight orders under the 1e-9 agreement).
inline constexpr double kPointMassInertia = mjMINVAL;

// The MJCF text of the model. Throws InputError ("spinning_bodies: ...", "gravity.mu: ...")
// for what MuJoCo is not given here. Numbers are written with 17 significant digits, so MuJoCo
// reads the same doubles.
std::string toMjcf(const Model& model);
std::string toMjcf(const Scenario& scenario);

// Names in the MJCF text: the hub's body and free joint, and each effector's body and joint
// ("hinged_rigid_bodies_3", "hinged_rigid_bodies_3_theta": the state names of docs/conventions.md).
inline constexpr const char* kHubBody = "hub";
inline constexpr const char* kHubJoint = "hub_free";

// The translated model compiled by MuJoCo, with one mjData made at construction. Keeps a
// reference to `model`, which must outlive it. Not copyable.
class MuJoCoSystem {
 public:
  // Throws InputError as toMjcf, std::runtime_error with MuJoCo's message if it refuses the text.
  explicit MuJoCoSystem(const Model& model);
  // The same with MJCF text of one's own (for tests: a deliberately altered translation); it must
  // have the translation's body and joint names.
  MuJoCoSystem(const Model& model, std::string mjcf);
  ~MuJoCoSystem();
  MuJoCoSystem(const MuJoCoSystem&) = delete;
  MuJoCoSystem& operator=(const MuJoCoSystem&) = delete;

  // Writes backsub state x (model.layout() order) into qpos and qvel, and the model's external
  // force and torque into the hub's xfrc_applied:
  //   qpos = [r_BN_N, quaternion (w, x, y, z) of dcm_NB, then theta / rho of every effector],
  //   qvel = [v_BN_N, omega_BN_B, then every thetaDot / rhoDot];
  //   xfrc_applied(hub) = [dcm_NB force_B, dcm_NB (torque_B - r_BcB_B x force_B)]
  // (MuJoCo applies it at the hub's center of mass Bc, in world components; backsub's force acts
  // through B and its torque is about B). Throws std::invalid_argument when x has the wrong size.
  void setState(const Eigen::VectorXd& x);
  // backsub's accelerations [rDDot_BN_N; omegaDot_BN_B; qDDot] (StateLayout order) from qacc:
  // MuJoCo's free-joint qacc is the world-frame acceleration of the body origin B and the time
  // derivative of the local-frame angular velocity, which equals omegaDot_BN_B.
  void accelerations(Eigen::VectorXd* acc) const;
  // setState, mj_forward, accelerations.
  const Eigen::VectorXd& forward(const Eigen::VectorXd& x);
  // setState, smoothDynamics, accelerations: the same numbers as forward() for these models.
  const Eigen::VectorXd& forwardSmooth(const Eigen::VectorXd& x);

  const mjModel* mjModelPtr() const { return m_; }
  mjData* mjDataPtr() { return d_; }
  const std::string& mjcf() const { return mjcf_; }

 private:
  const Model* model_;
  std::string mjcf_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int hubBody_ = -1;
  int hubQpos_ = 0, hubDof_ = 0;
  std::vector<int> qposAdr_, dofAdr_;  // per backsub coordinate, in layout order
  Eigen::VectorXd acc_;
};

// Only the stages of mj_forward that accelerations need in a model without contacts, constraints,
// tendons, actuators or sensors (the translated ones): mj_kinematics, mj_comPos, mj_crb,
// mj_factorM, mj_comVel, mj_passive, mj_rne (bias forces), mj_fwdAcceleration (qacc_smooth =
// M^-1 (passive - bias + applied)); then qacc = qacc_smooth, which is what mj_forward's constraint
// stage leaves when there are no constraints. Skipped: collision, constraint assembly and solver,
// tendons, transmission, actuation, cameras and lights, sensors, energy.
void smoothDynamics(const mjModel* m, mjData* d);

// MuJoCo compiles MJCF text; throws std::runtime_error with its message when it refuses.
// The caller owns the result (mj_deleteModel).
mjModel* compileMjcf(const std::string& text);

}  // namespace backsub::mujoco_peer
