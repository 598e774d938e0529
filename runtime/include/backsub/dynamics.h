#pragma once
// The derivative path: back-substitution over a const model and a caller-owned workspace, for
// any scalar type (double and float are compiled into the library; other scalars, such as an
// automatic-differentiation type, instantiate these templates where they are used).
//
// Start reading here. accelerations() evaluates every body's generated back-substitution terms,
// sums them into the hub's 3x3 blocks, solves the Schur complement for the hub's accelerations
// and back-substitutes them into every effector's; derivatives() adds the kinematics. No body's
// equations are written here: every term comes from the generated headers.

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <backsub/detail/input_params.h>
#include <backsub/model.h>
#include <backsub/mrp.h>
#include <backsub/simd.h>

namespace backsub {

namespace detail {
// The derivative path's few decisions on data, specialised by scalars whose lanes are separate
// instances (the batch rollout's SIMD batches).
template <typename Scalar>
struct Lanes {
  static bool any(bool b) { return b; }  // the condition holds in some lane
  static bool notPositive(const Scalar& r) { return !(r > Scalar(0)); }  // NaN included
  static Scalar select(bool c, const Scalar& a, const Scalar& b) { return c ? a : b; }  // lane by lane
};

// A workspace's SIMD effector lanes: the parameters packed as the kernels read them, and their
// scratch (runtime/src/simd/lane_storage.h; private to the SIMD code). Built with the workspace,
// copied with it. Every member is defined in the library's generic code, not inline, so that no
// copy of one is compiled with a SIMD kernel's flags (docs/simd-dispatch.md, rule 1).
struct EffectorLanes;
class EffectorLanesHandle {
 public:
  EffectorLanesHandle();
  explicit EffectorLanesHandle(const ModelTpl<double>& model);
  EffectorLanesHandle(const EffectorLanesHandle& other);
  EffectorLanesHandle(EffectorLanesHandle&& other) noexcept;
  EffectorLanesHandle& operator=(EffectorLanesHandle other) noexcept;
  ~EffectorLanesHandle();
  EffectorLanes* get() const { return p_; }

 private:
  EffectorLanes* p_ = nullptr;
};

template <typename Scalar, typename List>
struct TermsTuple;
template <typename Scalar, template <typename> class... Ts>
struct TermsTuple<Scalar, gen::EffectorTypeList<Ts...>> {
  using type = std::tuple<std::vector<gen::BackSubTerms<Scalar, 0>>,
                          std::vector<gen::BackSubTerms<Scalar, Ts<Scalar>::kNumCoords>>...>;
};
}  // namespace detail

// Per-caller scratch space of the derivative path: size it once from the model, then every call
// is free of heap allocation. One per thread; of the model's data it holds only the copies of the
// effectors' parameters that the inputs u are written into (detail/input_params.h, and the SIMD
// lanes'), so it serves the model it was sized from (or an equal copy of it).
template <typename Scalar>
struct WorkspaceTpl {
  explicit WorkspaceTpl(const ModelTpl<Scalar>& model);

  // [rDDot_BN_N; omegaDot_BN_B; qDDot] of the last accelerations() call (StateLayout order).
  VectorX<Scalar> acc;
  // Every effector's back-substitution terms, by StateLayout block. The hub's slot (block 0)
  // stays empty: its terms are written straight into the sums (detail::HubSums).
  typename detail::TermsTuple<Scalar, gen::EffectorTypes>::type backSub;
  // The SIMD effector lanes (double workspaces only).
  detail::EffectorLanesHandle lanes;
  // The parameters the generated functions read, with the actuator entries of the last call's u.
  detail::InputParams<Scalar> inputs;
};
using Workspace = WorkspaceTpl<double>;

// Throws std::invalid_argument unless x has model.layout().size() elements.
template <typename Scalar>
void checkStateSize(const ModelTpl<Scalar>& model, Eigen::Index size);

// Fills ws.acc by back-substitution at state x and inputs u (input_layout.h). Allocation-free.
// Throws std::invalid_argument when x or u does not fit the model.
template <typename Scalar>
void accelerations(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x,
                   const VectorX<Scalar>& u);
// The same at the model's own inputs, u = model.inputDefaults().
template <typename Scalar>
void accelerations(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x) {
  accelerations(model, ws, x, model.inputDefaults());
}

// The same with each type's effectors evaluated a register's width at a time by the target's SIMD
// kernels (2 with SSE2, 4 with AVX2 and with AVX-512, which runs AVX2's: docs/simd-dispatch.md);
// kScalar is the template above. Equal to it to rounding, not bit for
// bit (the effectors' terms are summed in another order). Allocation-free. Throws InputError
// when this CPU cannot run `target`.
void accelerations(const Model& model, Workspace& ws, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& u, SimdTarget target);
void derivatives(const Model& model, Workspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 Eigen::VectorXd* xDot, SimdTarget target);
inline void accelerations(const Model& model, Workspace& ws, const Eigen::VectorXd& x, SimdTarget target) {
  accelerations(model, ws, x, model.inputDefaults(), target);
}
inline void derivatives(const Model& model, Workspace& ws, const Eigen::VectorXd& x, Eigen::VectorXd* xDot,
                        SimdTarget target) {
  derivatives(model, ws, x, model.inputDefaults(), xDot, target);
}

// xDot = dx/dt = f(x, u) by back-substitution (xDot is resized if needed). Allocation-free when
// sized.
template <typename Scalar>
void derivatives(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x,
                 const VectorX<Scalar>& u, VectorX<Scalar>* xDot);
template <typename Scalar>
void derivatives(const ModelTpl<Scalar>& model, WorkspaceTpl<Scalar>& ws, const VectorX<Scalar>& x,
                 VectorX<Scalar>* xDot) {
  derivatives(model, ws, x, model.inputDefaults(), xDot);
}

// Mass and first moment about B (B components) of every body; the center of mass is r/m.
template <typename Scalar>
gen::FirstMoment<Scalar> firstMoment(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x);

// Gravity acceleration of the system center of mass (N components), zero when gravity is off.
// Throws std::domain_error when the center of mass is at the central body.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> gravity_N(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                                      const Eigen::Matrix<Scalar, 3, 3>& dcm_BN);

// xDot from the state and its accelerations (StateLayout order, rDDot_BN_N first): the MRP and
// coordinate kinematics. Shared by every solver.
template <typename Scalar>
void stateDerivative(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                     const VectorX<Scalar>& acc, VectorX<Scalar>* xDot);

namespace detail {
// The hub's blocks: every body's terms summed, the external loads in vecTrans and vecRot. The
// hub's own terms start the sums (its backSubstitution writes them here, so nothing is copied).
// A and D are symmetric and C = B^T: only A's and D's upper triangles and B are read (solveHub),
// so only they need the sums; C keeps the hub's own terms.
template <typename Scalar>
using HubSums = gen::BackSubTerms<Scalar, 0>;
// Adds the terms of a type's bodies, in order, to the entries of the sums that are read.
template <typename Scalar, int N>
void addToHubSums(const std::vector<gen::BackSubTerms<Scalar, N>>& terms, HubSums<Scalar>* s);
// [rDDot_BN_B; omegaDot_BN_B] from the hub's blocks: the Schur complement.
template <typename Scalar>
inline Eigen::Matrix<Scalar, 6, 1> solveHub(const HubSums<Scalar>& s);

// acc's first three entries: the gravity-free rDDot_BN_B in, rDDot_BN_N with gravity out.
template <typename Scalar>
void toInertialHubAcceleration(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x,
                               VectorX<Scalar>* acc);
}  // namespace detail

// Calls f(store, i, q, qDot) for every body (the hub first), with its coordinates and rates read
// from the state vector x.
template <typename Scalar, class F>
void forEachBodyState(const ModelTpl<Scalar>& model, const VectorX<Scalar>& x, F&& f) {
  model.forEachStore([&](const auto& s) {
    using Type = typename std::decay_t<decltype(s)>::Type;
    constexpr int N = Type::kNumCoords;
    if (s.params.empty()) return;  // before the offsets: most of the generated types are absent
    // The count and the first offset read once: f's stores could alias the layout's and the
    // list's memory as far as the compiler knows, so it read both again for every body.
    const std::size_t count = s.params.size();
    const Eigen::Index first = model.layout().coordinates(std::decay_t<decltype(s)>::kBlock, 0);
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Index offset = first + StateLayout::effectorStride(N) * static_cast<Eigen::Index>(i);
      const typename Type::Coords q = x.template segment<N>(offset);
      const typename Type::Coords qDot = x.template segment<N>(offset + N);
      f(s, i, q, qDot);
    }
  });
}

}  // namespace backsub

#include <backsub/detail/dynamics_impl.h>

namespace backsub {
extern template struct WorkspaceTpl<double>;
extern template struct WorkspaceTpl<float>;
extern template void accelerations(const ModelTpl<double>&, WorkspaceTpl<double>&, const VectorX<double>&,
                                   const VectorX<double>&);
extern template void accelerations(const ModelTpl<float>&, WorkspaceTpl<float>&, const VectorX<float>&,
                                   const VectorX<float>&);
extern template void derivatives(const ModelTpl<double>&, WorkspaceTpl<double>&, const VectorX<double>&,
                                 const VectorX<double>&, VectorX<double>*);
extern template void derivatives(const ModelTpl<float>&, WorkspaceTpl<float>&, const VectorX<float>&,
                                 const VectorX<float>&, VectorX<float>*);
}  // namespace backsub
