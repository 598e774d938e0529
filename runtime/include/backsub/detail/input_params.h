#pragma once
// The inputs u of one derivative call, where the generated functions read them: a caller-owned
// copy of every effector's parameters whose actuator entries are overwritten from u before each
// evaluation (the SIMD lanes keep their own copy: runtime/src/simd/lane_storage.h). The
// model stays const and shared; the copy is made once, when a workspace is sized, so that a
// call writes a few scalars and allocates nothing. With u = model.inputDefaults() the copy holds
// the model's own values, so every result is the one of the model's parameters, bit for bit.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <backsub/model.h>

namespace backsub::detail {

template <typename Scalar, typename List>
struct ParamsTuple;
template <typename Scalar, template <typename> class... Ts>
struct ParamsTuple<Scalar, gen::EffectorTypeList<Ts...>> {
  // By block: the hub's slot stays empty (it has no actuators; its parameters are read in place).
  using type = std::tuple<std::vector<typename gen::Hub<Scalar>::Params>,
                          std::vector<typename Ts<Scalar>::Params>...>;
};

template <typename Scalar>
struct InputParams {
  using Tuple = typename ParamsTuple<Scalar, gen::EffectorTypes>::type;
  Tuple params;

  explicit InputParams(const ModelTpl<Scalar>& model) {
    model.forEachStore([&](const auto& s) {
      using Store = std::decay_t<decltype(s)>;
      if constexpr (Store::kBlock > 0) {
        std::get<Store::kBlock>(params) = s.params;
      }
    });
  }

  // The parameters the generated functions read for body i of store s.
  template <class Store>
  const auto& of(const Store& s, std::size_t i) const {
    if constexpr (Store::kBlock == 0) {
      return s.params[i];
    } else {
      return std::get<Store::kBlock>(params)[i];
    }
  }
};

// Throws std::invalid_argument "<what> has <size> elements, expected <expected>". Out of line and
// cold, so that the checks of every derivative call are inlined as a comparison.
[[noreturn, gnu::cold, gnu::noinline]] inline void throwSizeError(const char* what, Eigen::Index size,
                                                                  Eigen::Index expected) {
  throw std::invalid_argument(std::string(what) + " has " + std::to_string(size) + " elements, expected " +
                              std::to_string(expected));
}

template <typename Scalar>
void checkInputSize(const ModelTpl<Scalar>& model, Eigen::Index size) {
  if (size != model.inputs().size()) throwSizeError("input vector", size, model.inputs().size());
}

// Writes u's actuator entries into in's copies. Allocation-free.
template <typename Scalar>
void applyInputs(const ModelTpl<Scalar>& model, InputParams<Scalar>& in, const VectorX<Scalar>& u) {
  const InputLayout& L = model.inputs();
  if (!L.hasActuators()) return;  // nothing to write
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    constexpr int b = blockOf<Tag::template Type>();
    const Eigen::Index per = L.perEffector(b);
    if (per == 0) return;
    auto& list = std::get<b>(in.params);
    for (std::size_t i = 0; i < list.size(); ++i) {
      Eigen::Index next = L.offset(b, i);
      forEachActuatorScalar<typename Tag::template Type<Scalar>>(
          list[i], [&](const char*, int, Scalar& v) { v = u(next++); });
    }
  });
}

}  // namespace backsub::detail
