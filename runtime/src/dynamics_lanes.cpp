// The derivative path with SIMD effector lanes: the hub, the Schur complement and the kinematics
// here (generic code, double), every effector type's terms in the kernel chosen for the target
// (simd/effector_lanes.h, one copy per instruction set), reading the workspace's lane storage
// (simd/lane_storage.h).
#include <backsub/dynamics.h>

#include <array>
#include <utility>

#include "simd/kernel.h"
#include "simd/lane_storage.h"

namespace backsub {

namespace detail {
EffectorLanesHandle::EffectorLanesHandle() = default;
EffectorLanesHandle::EffectorLanesHandle(const Model& model) : p_(new EffectorLanes(model)) {}
EffectorLanesHandle::EffectorLanesHandle(const EffectorLanesHandle& other)
    : p_(other.p_ ? new EffectorLanes(*other.p_) : nullptr) {}
EffectorLanesHandle::EffectorLanesHandle(EffectorLanesHandle&& other) noexcept : p_(other.p_) {
  other.p_ = nullptr;
}
EffectorLanesHandle& EffectorLanesHandle::operator=(EffectorLanesHandle other) noexcept {
  std::swap(p_, other.p_);
  return *this;
}
EffectorLanesHandle::~EffectorLanesHandle() { delete p_; }
}  // namespace detail

namespace {
// Writes u's actuator entries into their lanes (the scalar path's applyInputs, for the lanes).
void applyLaneInputs(const Model& model, detail::EffectorLanes& lanes, const Eigen::VectorXd& u) {
  const InputLayout& L = model.inputs();
  if (!L.hasActuators()) return;  // nothing to write
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    constexpr int b = detail::blockOf<Tag::template Type>();
    if (L.perEffector(b) == 0) return;
    const std::vector<detail::ActuatorScalar>& act = detail::actuatorScalars(b);
    const detail::LaneBlock& blk = lanes.blocks[b];
    double* groups = lanes.groups[b].data();
    for (std::size_t i = 0; i < blk.count; ++i) {
      const Eigen::Index first = L.offset(b, i);
      for (std::size_t k = 0; k < act.size(); ++k) {
        groups[detail::laneOffset(i, blk.entries, act[k].laneEntry)] = u(first + static_cast<Eigen::Index>(k));
      }
    }
  });
}
}  // namespace

void accelerations(const Model& model, Workspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                   SimdTarget target) {
  if (!cpuSupports(target)) selectSimdTarget(target, "accelerations");  // throws the message
  // Without effectors there is nothing for the lanes to do.
  if (target == SimdTarget::kScalar || model.layout().numCoordinates() == 0) {
    return accelerations(model, ws, x, u);
  }
  const detail::SimdKernels& kernels = detail::kernelsFor(target);
  detail::checkWorkspace(model, ws, x);
  detail::checkInputSize(model, u.size());
  detail::EffectorLanes& lanes = *ws.lanes.get();
  applyLaneInputs(model, lanes, u);

  // The hub's own terms and the loads, then every effector's from the kernel.
  const auto& hub = model.store<gen::Hub>();
  detail::HubSums<double> sum;
  gen::Hub<double>::backSubstitution(hub.params[0], hub.constants[0], gen::Hub<double>::Coords(),
                                     gen::Hub<double>::Coords(),
                                     x.segment<3>(StateLayout::kRate), &sum);
  sum.vecTrans += u.segment<3>(InputLayout::kForce);
  sum.vecRot += u.segment<3>(InputLayout::kTorque);

  const detail::LaneInput in{x.data(), lanes.blocks.data()};
  std::array<double, detail::kHubSumEntries> sums;
  detail::forEachSummedEntry(sum, [&](const double& v, int i) { sums[static_cast<std::size_t>(i)] = v; });
  kernels.effectorLaneSums(in, sums.data());
  detail::forEachSummedEntry(sum, [&](double& v, int i) { v = sums[static_cast<std::size_t>(i)]; });

  const Eigen::Matrix<double, 6, 1> hubAcc = detail::solveHub(sum);
  ws.acc.head<6>() = hubAcc;
  kernels.effectorLaneAccelerations(in, hubAcc.data(), ws.acc.data());
  detail::toInertialHubAcceleration(model, x, &ws.acc);
}

void derivatives(const Model& model, Workspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 Eigen::VectorXd* xDot, SimdTarget target) {
  accelerations(model, ws, x, u, target);
  stateDerivative(model, x, ws.acc, xDot);
}

}  // namespace backsub
