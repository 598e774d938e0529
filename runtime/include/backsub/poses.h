#pragma once
// Every body's pose, from each type's generated bodyPoses (the model files' bodies): what a viewer
// draws. Generic over the effector types: a new type's bodies appear here the day it is generated.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <backsub/model_fwd.h>

namespace backsub {

// One body with mass (the hub, an effector's rigid body or point mass), at one state.
struct BodyPose {
  std::string effector;  // "hub" or "<list>[<i>]", the scenario list and index it belongs to
  std::string body;      // the body's name in its model file ("panel", "wheel", ...)
  double mass = 0;
  Mat3 I_F = Mat3::Zero();       // inertia about its center of mass, F components (0: point mass)
  bool pointMass = false;        // no rotational inertia: F is any frame (identity relative to B)
  Vec3 r_B = Vec3::Zero();       // center of mass relative to B, B components
  Mat3 dcm_FB = Mat3::Identity();  // body frame F from B
  Vec3 axis_B = Vec3::Zero();      // unit hinge or spin axis that last turned it (zero: none)
  Vec3 axisPoint_B = Vec3::Zero(); // a point of that axis relative to B
  // Inertial: center of mass relative to N's origin (N components) and F from N.
  Vec3 r_cN_N = Vec3::Zero();
  Mat3 dcm_FN = Mat3::Identity();
};

// Every body of the model at state x, the hub first, then each type in generalized-speed order,
// each effector's bodies in its model's declaration order. Throws std::invalid_argument when x
// does not have the layout's size.
std::vector<BodyPose> bodyPoses(const Model& model, const Eigen::VectorXd& x);

// The number of bodies bodyPoses returns (without evaluating anything).
std::size_t numBodies(const Model& model);

}  // namespace backsub
