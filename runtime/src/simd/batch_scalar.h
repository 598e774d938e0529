#pragma once
// xsimd::batch<double, Arch> as an Eigen scalar: one lane per spacecraft instance. Private to the
// per-architecture kernel files (kernel_<arch>.cpp), which are the only code compiled with that
// architecture's flags; nothing here may be included by a generic translation unit.
//
// Eigen does not vectorize a batch scalar (it has no packet traits for it), so every Eigen
// expression over batches is scalar code in which each operation is a SIMD instruction.

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <xsimd/xsimd.hpp>

#include <cstddef>
#include <cstdlib>
#include <new>

#include <backsub/dynamics.h>

namespace Eigen {

namespace internal {
// Fixed-size storage of batches at the batch's own alignment. With the kernels' pinned static
// alignment of 16 bytes (docs/simd-dispatch.md, rule 3) Eigen asks for alignas(16) on arrays of
// 32-byte-aligned batches: GCC ignores an alignment weaker than the type's, clang (the sanitizer
// build) refuses it. Without the alignas the layout is the one GCC already gives.
template <class A, int Size, int Options>
struct plain_array<xsimd::batch<double, A>, Size, Options, 16> {
  xsimd::batch<double, A> array[Size];
  plain_array() { check_static_allocation_size<xsimd::batch<double, A>, Size>(); }
  plain_array(constructor_without_unaligned_array_assert) {
    check_static_allocation_size<xsimd::batch<double, A>, Size>();
  }
};
template <class A, int Options>
struct plain_array<xsimd::batch<double, A>, 0, Options, 16> {
  xsimd::batch<double, A> array[1];
  plain_array() {}
  plain_array(constructor_without_unaligned_array_assert) {}
};
}  // namespace internal

template <class A>
struct NumTraits<xsimd::batch<double, A>> : NumTraits<double> {
  using Real = xsimd::batch<double, A>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<double>::highest()); }
  static Real lowest() { return Real(NumTraits<double>::lowest()); }
};


// The coordinate block of a multi-coordinate effector (gen::reduceToBackSubstitution) for batch
// scalars: the unblocked Cholesky-Crout order of Eigen's LLT, without its data-dependent early
// exit (a matrix that is not positive definite gives NaN lanes, which the rollout flags), and
// substitutions that divide by the diagonal as Eigen's vector solves do.
template <class A, int N, int Opt, int MR, int MC>
class LLT<Matrix<xsimd::batch<double, A>, N, N, Opt, MR, MC>, Lower> {
  using S = xsimd::batch<double, A>;

 public:
  template <class InputType>
  explicit LLT(const EigenBase<InputType>& m) : L_(m.derived()) {
    for (int k = 0; k < N; ++k) {
      S x = L_(k, k);
      for (int j = 0; j < k; ++j) x -= L_(k, j) * L_(k, j);
      L_(k, k) = x = xsimd::sqrt(x);
      for (int i = k + 1; i < N; ++i) {
        S y = L_(i, k);
        for (int j = 0; j < k; ++j) y -= L_(i, j) * L_(k, j);
        L_(i, k) = y / x;
      }
    }
  }

  template <class Rhs>
  Matrix<S, N, Rhs::ColsAtCompileTime> solve(const MatrixBase<Rhs>& b) const {
    Matrix<S, N, Rhs::ColsAtCompileTime> x = b;
    for (Index c = 0; c < x.cols(); ++c) {
      for (int i = 0; i < N; ++i) {  // L y = b
        S v = x(i, c);
        for (int j = 0; j < i; ++j) v -= L_(i, j) * x(j, c);
        x(i, c) = v / L_(i, i);
      }
      for (int i = N - 1; i >= 0; --i) {  // L^T x = y
        S v = x(i, c);
        for (int j = i + 1; j < N; ++j) v -= L_(j, i) * x(j, c);
        x(i, c) = v / L_(i, i);
      }
    }
    return x;
  }

 private:
  Matrix<S, N, N, Opt, MR, MC> L_;
};

}  // namespace Eigen

namespace backsub::detail {
// The derivative path's few decisions on data (dynamics_impl.h), over all lanes.
template <class A>
struct Lanes<xsimd::batch<double, A>> {
  static bool any(const xsimd::batch_bool<double, A>& b) { return xsimd::any(b); }
  // A NaN lane is not refused here: the rollout flags that instance as non-finite.
  static bool notPositive(const xsimd::batch<double, A>& r) {
    return xsimd::any(r <= xsimd::batch<double, A>(0.0));
  }
  static xsimd::batch<double, A> select(const xsimd::batch_bool<double, A>& c, const xsimd::batch<double, A>& a,
                                        const xsimd::batch<double, A>& b) {
    return xsimd::select(c, a, b);
  }
};
}  // namespace backsub::detail

// A batch may need more alignment (32 bytes for AVX2) than Eigen's heap allocator gives in a
// build without -march (16), so dynamic vectors of batches are allocated at the type's own
// alignment (fixed-size arrays get it from the C++ type). Expanded by each kernel file for its
// own architecture only.
#define BACKSUB_BATCH_ALLOCATION(ARCH)                                                       \
  namespace Eigen::internal {                                                                \
  template <>                                                                                \
  inline xsimd::batch<double, ARCH>* conditional_aligned_new_auto<xsimd::batch<double, ARCH>, \
                                                                  true>(std::size_t size) {  \
    using T = xsimd::batch<double, ARCH>;                                                    \
    if (size == 0) return nullptr;                                                           \
    return static_cast<T*>(::operator new(size * sizeof(T), std::align_val_t(alignof(T))));  \
  }                                                                                          \
  template <>                                                                                \
  inline void conditional_aligned_delete_auto<xsimd::batch<double, ARCH>, true>(             \
      xsimd::batch<double, ARCH> * p, std::size_t) {                                         \
    ::operator delete(p, std::align_val_t(alignof(xsimd::batch<double, ARCH>)));             \
  }                                                                                          \
  }
