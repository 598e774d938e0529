#pragma once
// The system model: the hub and every effector's parameters and precomputed constants, external
// loads, gravity and the state layout. Built once (add effectors, set loads), then shared
// read-only: every evaluation takes a `const Model&` and a workspace of its caller's own
// (dynamics.h), so one model serves any number of threads.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <backsub/effector_types.h>
#include <backsub/input_layout.h>
#include <backsub/model_fwd.h>
#include <backsub/param_rules.h>
#include <backsub/state_layout.h>

namespace backsub {

using HubParams = gen::Hub<double>::Params;

namespace detail {
// The parameters and constants of every body of one generated type (the hub's store has one).
template <typename Scalar, template <typename> class T>
struct TypeStore {
  using Type = T<Scalar>;
  static constexpr int kN = Type::kNumCoords;
  static constexpr int kBlock = blockOf<T>();  // in StateLayout::blocks()
  std::vector<typename Type::Params> params;
  std::vector<typename Type::Constants> constants;  // Type::precompute(params[i])
};

// Calls f(scalar) for every scalar of a generated type's parameters (const or not), in
// visitParams order, matrices column-major: the flat order of castParams, the batch's rows and
// the SIMD lanes (runtime/src/simd/lane_storage.h). Type is e.g. gen::HingedRigidBody<double>.
template <class Type, typename P, class F>
void visitParamScalars(P& params, F&& f) {
  using S = typename Type::Coords::Scalar;
  Type::visitParams(params, [&](const char*, gen::ParamRule, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, S>) {
      f(v);
    } else {
      for (Eigen::Index i = 0; i < v.size(); ++i) f(v.data()[i]);
    }
  });
}

template <typename Scalar, typename List>
struct StoreTuple;
template <typename Scalar, template <typename> class... Ts>
struct StoreTuple<Scalar, gen::EffectorTypeList<Ts...>> {
  using type = std::tuple<TypeStore<Scalar, gen::Hub>, TypeStore<Scalar, Ts>...>;
};

// Every parameter value of `from`, in visitParams order, written into `to` as another scalar type.
template <template <typename> class T, typename To>
typename T<To>::Params castParams(const typename T<double>::Params& from) {
  std::vector<double> flat;
  visitParamScalars<T<double>>(from, [&](const double& v) { flat.push_back(v); });
  typename T<To>::Params to;
  std::size_t next = 0;
  visitParamScalars<T<To>>(to, [&](To& v) { v = To(flat[next++]); });
  return to;
}
}  // namespace detail

// Built in double with validated parameters; ModelTpl<double>::cast<S>() gives the same model in
// another scalar type (float, an automatic-differentiation scalar) for the derivative path.
template <typename Scalar>
class ModelTpl {
 public:
  using Stores = typename detail::StoreTuple<Scalar, gen::EffectorTypes>::type;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  // Throws InputError ("hub.<field>: ...") when a parameter breaks its gen::ParamRule.
  explicit ModelTpl(const typename gen::Hub<Scalar>::Params& hub) {
    if constexpr (std::is_same_v<Scalar, double>) validateParams<gen::Hub<double>>(hub, "hub");
    addToStore<gen::Hub>(hub);
  }

  // Adds an effector of generated type T (e.g. gen::HingedRigidBody); returns its index in its
  // type. Throws InputError ("<kListName>[i].<field>: ...") when a parameter breaks its rule.
  // Constant time: the layout keeps one block per type, not one entry per effector.
  template <template <typename> class T>
  std::size_t add(const typename T<Scalar>::Params& params) {
    const std::size_t index = store<T>().params.size();
    if constexpr (std::is_same_v<Scalar, double>) {
      validateParams<T<double>>(params, std::string(T<double>::kListName) + "[" +
                                            std::to_string(index) + "]");
    }
    addToStore<T>(params);
    layout_.template append<T>();
    inputs_.renumber(layout_);
    insertInputDefaults<T>(index, params);
    return index;
  }
  template <template <typename> class T>
  std::size_t add(EffectorTag<T>, const typename T<Scalar>::Params& params) {
    return add<T>(params);
  }

  // Constant force through B and torque about B, B components.
  void setExternalLoads(const Vector3& force_B, const Vector3& torque_B) {
    if constexpr (std::is_same_v<Scalar, double>) {
      checkParamRule("external.force_B", gen::ParamRule::kAny, force_B);
      checkParamRule("external.torque_B", gen::ParamRule::kAny, torque_B);
    }
    force_B_ = force_B;
    torque_B_ = torque_B;
    u0_.template segment<3>(InputLayout::kForce) = force_B;
    u0_.template segment<3>(InputLayout::kTorque) = torque_B;
  }
  // Point mass at N evaluated at the system center of mass; 0 = off.
  void setGravity(const Scalar& mu) {
    if constexpr (std::is_same_v<Scalar, double>) {
      checkParamRule("gravity.mu", gen::ParamRule::kNonNegative, mu);
    }
    mu_ = mu;
  }

  const StateLayout& layout() const { return layout_; }
  // The inputs u (input_layout.h) and their values in this model, the default u0 of every
  // derivative call without u.
  const InputLayout& inputs() const { return inputs_; }
  const VectorX<Scalar>& inputDefaults() const { return u0_; }
  const typename gen::Hub<Scalar>::Params& hub() const { return store<gen::Hub>().params[0]; }
  const Vector3& externalForce_B() const { return force_B_; }
  const Vector3& externalTorque_B() const { return torque_B_; }
  const Scalar& gravityMu() const { return mu_; }

  template <template <typename> class T>
  const std::tuple_element_t<detail::blockOf<T>(), Stores>& store() const {
    // By block index, not by type: an alias of T (EffectorTag<T>::Type) names a different
    // template for clang, though the same class.
    return std::get<detail::blockOf<T>()>(stores_);
  }
  template <template <typename> class T>
  const std::vector<typename T<Scalar>::Params>& effectors() const {
    return store<T>().params;
  }
  template <template <typename> class T>
  const std::vector<typename T<Scalar>::Params>& effectors(EffectorTag<T>) const {
    return store<T>().params;
  }

  // Calls f(store) for every type's store, the hub's first, in state order.
  template <class F>
  void forEachStore(F&& f) const {
    std::apply([&](const auto&... s) { (f(s), ...); }, stores_);
  }

  // The same model in scalar type To; constants are recomputed in To. `adjust(tag, index,
  // params)` may change each effector's parameters in To before they are added (linearize()
  // seeds the actuators' derivatives this way), in state order.
  template <typename To, class Adjust>
  ModelTpl<To> cast(Adjust&& adjust) const {
    static_assert(std::is_same_v<Scalar, double>, "cast from the double model");
    ModelTpl<To> out(detail::castParams<gen::Hub, To>(hub()));
    forEachEffectorType([&](auto tag) {
      const auto& list = effectors(tag);
      for (std::size_t i = 0; i < list.size(); ++i) {
        auto p = detail::castParams<decltype(tag)::template Type, To>(list[i]);
        adjust(tag, i, p);
        out.add(tag, p);
      }
    });
    out.setExternalLoads(force_B_.template cast<To>(), torque_B_.template cast<To>());
    out.setGravity(To(mu_));
    return out;
  }
  template <typename To>
  ModelTpl<To> cast() const {
    return cast<To>([](auto, std::size_t, auto&) {});
  }

 private:
  template <template <typename> class T>
  std::tuple_element_t<detail::blockOf<T>(), Stores>& store() {
    return std::get<detail::blockOf<T>()>(stores_);
  }
  template <template <typename> class T>
  void addToStore(const typename T<Scalar>::Params& params) {
    auto& s = store<T>();
    s.params.push_back(params);
    s.constants.emplace_back();
    T<Scalar>::precompute(params, &s.constants.back());
  }

  // u0 gets effector `index`'s actuator values at its offset (types may be added in any order).
  template <template <typename> class T>
  void insertInputDefaults(std::size_t index, const typename T<Scalar>::Params& params) {
    const Eigen::Index per = inputs_.perEffector(detail::blockOf<T>());
    if (per == 0) return;
    const Eigen::Index at = inputs_.offset(detail::blockOf<T>(), index);
    VectorX<Scalar> u(u0_.size() + per);
    u.head(at) = u0_.head(at);
    u.tail(u0_.size() - at) = u0_.tail(u0_.size() - at);
    Eigen::Index next = at;
    detail::forEachActuatorScalar<T<Scalar>>(params, [&](const char*, int, const Scalar& v) { u(next++) = v; });
    u0_ = std::move(u);
  }

  Stores stores_;
  StateLayout layout_;
  InputLayout inputs_;
  VectorX<Scalar> u0_ = VectorX<Scalar>::Zero(InputLayout::kNumLoads);
  Vector3 force_B_ = Vector3::Zero();
  Vector3 torque_B_ = Vector3::Zero();
  Scalar mu_ = Scalar(0);
};

using Model = ModelTpl<double>;

// Calls f(tag, index, params, stateOffset) for every effector (not the hub), in state order.
template <class F>
void forEachEffector(const Model& model, F&& f) {
  forEachEffectorType([&](auto tag) {
    const auto& list = model.effectors(tag);
    for (std::size_t i = 0; i < list.size(); ++i) f(tag, i, list[i], model.layout().coordinates(tag, i));
  });
}

}  // namespace backsub
