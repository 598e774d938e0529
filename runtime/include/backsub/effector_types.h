#pragma once
// The generated effector types as the runtime sees them: which block of StateLayout each one
// owns, how many blocks there are, and a loop over all of them. The one runtime header that
// includes the generated registry; the headers most files include (state_layout.h,
// input_layout.h, evaluator.h, integrators.h, control.h, ...) do not, so that adding a type
// rebuilds only the files that name the types.

#include <type_traits>

#include <backsub/generated/registry.h>
#include <backsub/state_layout.h>

namespace backsub {

namespace detail {
template <template <typename> class T, typename List>
struct TypeIndexIn;
template <template <typename> class T, template <typename> class... Ts>
struct TypeIndexIn<T, gen::EffectorTypeList<Ts...>> {
  static constexpr int find() {
    constexpr bool same[] = {std::is_same_v<T<double>, Ts<double>>...};
    for (int i = 0; i < static_cast<int>(sizeof...(Ts)); ++i) {
      if (same[i]) return i;
    }
    return -1;
  }
};

// Block of type T: 0 for the hub, 1 + its position in gen::EffectorTypes for an effector.
template <template <typename> class T>
constexpr int blockOf() {
  if constexpr (std::is_same_v<T<double>, gen::Hub<double>>) {
    return 0;
  } else {
    constexpr int i = TypeIndexIn<T, gen::EffectorTypes>::find();
    static_assert(i >= 0, "not a generated effector type");
    return 1 + i;
  }
}

// The number of blocks of every StateLayout: the hub's (empty) one, then one per type.
inline constexpr int kNumBlocks = 1 + gen::EffectorTypes::size;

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

}  // namespace backsub
