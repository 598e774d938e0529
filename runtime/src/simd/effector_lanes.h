#pragma once
// The derivative path's effector lanes over one SIMD architecture, included by each
// kernel_<arch>.cpp: one spacecraft, the effectors of one type evaluated B::size at a time by
// the generated backSubstitution with a batch as Scalar (docs/simd-dispatch.md). The hub, the
// Schur complement and the kinematics stay in the generic code (dynamics_lanes.cpp).
//
// A last group with fewer effectors than lanes is evaluated full width on the structure-of-arrays
// padding (copies of valid effectors) and its extra lanes are dropped, instead of a scalar tail:
// one 4-lane panel call costs about what one scalar panel does (docs/simd-dispatch.md).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <immintrin.h>  // every width's intrinsics: xsimd includes only its own target's

#include <backsub/model.h>

#include "batch_scalar.h"
#include "kernel.h"
#include "lane_storage.h"

namespace backsub::detail {

// Padded to whole registers for the horizontal sums (haddp sums B::size accumulators at once).
template <class B>
using LaneSums = std::array<B, (kHubSumEntries + kLaneGroup - 1) / kLaneGroup * kLaneGroup>;

template <class B>
auto liveLanes(std::size_t live) {
  std::array<double, B::size> index;
  for (std::size_t l = 0; l < B::size; ++l) index[l] = static_cast<double>(l);
  return B::load_unaligned(index.data()) < B(static_cast<double>(live));
}

// W scalars at x[at[0]], .., x[at[W - 1]] as one batch, built in registers: a scalar store per lane
// and a vector load of the stores would stall on store forwarding.
template <class B>
B fromLanes(const double* x, const std::ptrdiff_t* at) {
  if constexpr (B::size == 4) {
    return _mm256_set_pd(x[at[3]], x[at[2]], x[at[1]], x[at[0]]);
  } else {
    static_assert(B::size == 2, "a register of 2 or 4 doubles");
    return _mm_set_pd(x[at[1]], x[at[0]]);
  }
}

// The coordinates and rates of effectors first.. of a type whose state starts at x: effector i's
// N coordinates at x[S i] (S = StateLayout::effectorStride(N)), its rates just after them. Lanes
// from `live` on are effector first's, as its group's padding is (lane_storage.h).
template <class B, int N, class Coords>
[[gnu::always_inline]] inline void loadCoordinates(const double* x, std::size_t first, std::size_t live, Coords* q, Coords* qDot) {
  constexpr std::size_t W = B::size;
  constexpr std::ptrdiff_t S = StateLayout::effectorStride(N);
  const double* at0 = x + S * static_cast<std::ptrdiff_t>(first);
  if constexpr (N == 1) {
    if (live == W) {  // [q0 r0 q1 r1 ..]: whole registers, deinterleaved
      if constexpr (W == 4) {
        const __m256d lo = _mm256_loadu_pd(at0), hi = _mm256_loadu_pd(at0 + 4);
        (*q)(0) = _mm256_permute4x64_pd(_mm256_unpacklo_pd(lo, hi), 0xd8);
        (*qDot)(0) = _mm256_permute4x64_pd(_mm256_unpackhi_pd(lo, hi), 0xd8);
      } else {
        const __m128d lo = _mm_loadu_pd(at0), hi = _mm_loadu_pd(at0 + 2);
        (*q)(0) = _mm_unpacklo_pd(lo, hi);
        (*qDot)(0) = _mm_unpackhi_pd(lo, hi);
      }
      return;
    }
  }
  std::array<std::ptrdiff_t, W> at;
  for (std::size_t l = 0; l < W; ++l) at[l] = S * static_cast<std::ptrdiff_t>(l < live ? l : 0);
  for (int c = 0; c < N; ++c) {
    (*q)(c) = fromLanes<B>(at0 + c, at.data());
    (*qDot)(c) = fromLanes<B>(at0 + N + c, at.data());
  }
}

// A lane group (EffectorLanes::groups, lane_storage.h) is, byte for byte, T's Params then Constants
// over 4-lane batches (kLaneAlignment-aligned, members in visitParams order, Eigen matrices
// column-major): with 4-lane registers they are read in place. The batch's register type is
// declared may_alias by the compiler's intrinsics headers, so reading doubles through it is
// allowed. Narrower registers copy their half of the group.
template <class B, template <typename> class T>
struct GroupView {
  using Params = typename T<B>::Params;
  using Constants = typename T<B>::Constants;
  static constexpr bool kInPlace = B::size == kLaneGroup;

  GroupView(const LaneBlock& blk, std::size_t first) {
    const double* group = blk.lanes + (first / kLaneGroup) * blk.entries * kLaneGroup;
    if constexpr (kInPlace) {
      p = std::launder(reinterpret_cast<const Params*>(group));
      k = std::launder(reinterpret_cast<const Constants*>(group + blk.paramEntries * kLaneGroup));
    } else {
      p = &copyP;
      k = &copyK;
      const double* src = group + first % kLaneGroup;
      visitLaneScalars<T, B>(copyP, copyK, [&](B& v) {
        v = B::load_unaligned(src);
        src += kLaneGroup;
      });
    }
  }
  static void checkLayout(const LaneBlock& blk) {  // the in-place reading's and the terms' premise
    if ((kInPlace && (sizeof(Params) != blk.paramEntries * sizeof(B) ||
                      sizeof(Constants) != (blk.entries - blk.paramEntries) * sizeof(B) ||
                      reinterpret_cast<std::uintptr_t>(blk.lanes) % alignof(B) != 0)) ||
        reinterpret_cast<std::uintptr_t>(blk.terms) % alignof(B) != 0) {
      throw std::logic_error(std::string(T<double>::kTypeName) + ": lane group layout differs from its batch types");
    }
  }

  struct Nothing {};
  std::conditional_t<kInPlace, Nothing, Params> copyP;
  std::conditional_t<kInPlace, Nothing, Constants> copyK;
  const Params* p;
  const Constants* k;
};

// The terms of effectors first.. (a register's worth) in the block's scratch: written by the
// generated function in phase 1, summed from there, and ab and c read back in phase 2.
template <class B, int N>
gen::BackSubTerms<B, N>* laneTerms(const LaneBlock& blk, std::size_t first) {
  static_assert(sizeof(gen::BackSubTerms<B, N>) == laneTermsPerEffector(N) * sizeof(B),
                "a register's BackSubTerms fills the scratch lane_storage.h sizes for it");
  return std::launder(reinterpret_cast<gen::BackSubTerms<B, N>*>(blk.terms + first * laneTermsPerEffector(N)));
}

// Where forEachSummedEntry's entries lie in a gen::BackSubTerms<S, N>, in scalars: its members
// in their order (ab, c, A, B, C, D, vecTrans, vecRot), matrices column-major. As constants, so
// that the sums below address them directly; addTypeSums checks them against the members
// (a comparison of constants, which the compiler removes).
template <int N>
constexpr std::array<int, kHubSumEntries> summedEntryPlaces() {
  std::array<int, kHubSumEntries> at{};
  const int a = 7 * N, b = a + 9, d = b + 18, vecTrans = d + 9, vecRot = vecTrans + 3;
  int k = 0;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i <= j; ++i) at[static_cast<std::size_t>(k++)] = a + i + 3 * j;
  }
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i <= j; ++i) at[static_cast<std::size_t>(k++)] = d + i + 3 * j;
  }
  for (int i = 0; i < 9; ++i) at[static_cast<std::size_t>(k++)] = b + i;
  for (int i = 0; i < 3; ++i) at[static_cast<std::size_t>(k++)] = vecTrans + i;
  for (int i = 0; i < 3; ++i) at[static_cast<std::size_t>(k++)] = vecRot + i;
  return at;
}

// Entries c0.. (kChunk of them) of every register's terms added to s, in register order: the
// order of one sum per register, with the accumulators in registers over all of the type's
// registers instead of a load and a store of each per register.
template <class B, int N, std::size_t C0, std::size_t kChunk>
[[gnu::always_inline]] inline void addSummedChunk(const B* first, std::size_t full, std::size_t registers,
                                                  std::size_t live, B* s) {
  constexpr std::array<int, kHubSumEntries> kAt = summedEntryPlaces<N>();
  constexpr std::size_t kStride = sizeof(gen::BackSubTerms<B, N>) / sizeof(B);
  std::array<B, kChunk> a;
#pragma GCC unroll 16
  for (std::size_t k = 0; k < kChunk; ++k) a[k] = s[C0 + k];
  const B* r = first;
  for (std::size_t g = 0; g < full; ++g, r += kStride) {
#pragma GCC unroll 16
    for (std::size_t k = 0; k < kChunk; ++k) a[k] += r[kAt[C0 + k]];
  }
  if (full < registers) {  // the last register's padding lanes are not summed
    const auto mask = liveLanes<B>(live);
#pragma GCC unroll 16
    for (std::size_t k = 0; k < kChunk; ++k) a[k] += xsimd::select(mask, r[kAt[C0 + k]], B(-0.0));
  }
#pragma GCC unroll 16
  for (std::size_t k = 0; k < kChunk; ++k) s[C0 + k] = a[k];
}

template <class B, int N>
void addTypeSums(const LaneBlock& blk, B* s) {
  constexpr std::size_t W = B::size;
  const std::size_t registers = (blk.count + W - 1) / W;
  const std::size_t live = blk.count - (registers - 1) * W;  // in the last register
  const std::size_t full = live == W ? registers : registers - 1;
  const gen::BackSubTerms<B, N>* t = laneTerms<B, N>(blk, 0);
  const B* first = reinterpret_cast<const B*>(t);
  constexpr std::array<int, kHubSumEntries> kAt = summedEntryPlaces<N>();
  forEachSummedEntry(*t, [&](const B& v, int i) {
    if (&v - first != kAt[static_cast<std::size_t>(i)]) throw std::logic_error("BackSubTerms: members moved");
  });
  // Three chunks of 9 accumulators: with the mask and a term, what 16 registers hold.
  addSummedChunk<B, N, 0, 9>(first, full, registers, live, s);
  addSummedChunk<B, N, 9, 9>(first, full, registers, live, s);
  addSummedChunk<B, N, 18, 9>(first, full, registers, live, s);
}

template <class B, template <typename> class T>
void typeLaneSums(const LaneInput& in, const LaneBlock& blk, const Eigen::Matrix<B, 3, 1>& omega,
                  LaneSums<B>* sums) {
  using Type = T<B>;
  constexpr int N = Type::kNumCoords;
  constexpr std::size_t W = B::size;
  static_assert(kLaneGroup % W == 0, "a lane group holds whole registers");
  GroupView<B, T>::checkLayout(blk);
  for (std::size_t first = 0; first < blk.count; first += W) {
    const GroupView<B, T> group(blk, first);
    const std::size_t live = std::min(W, blk.count - first);
    typename Type::Coords q, qDot;
    loadCoordinates<B, N>(in.x + blk.state, first, live, &q, &qDot);
    auto* t = new (laneTerms<B, N>(blk, first)) gen::BackSubTerms<B, N>;
    Type::backSubstitution(*group.p, *group.k, q, qDot, omega, t);
  }
  addTypeSums<B, N>(blk, sums->data());
}

template <class B>
void effectorLaneSums(const LaneInput& in, double* sums) {
  const Eigen::Matrix<B, 3, 1> omega(B(in.x[StateLayout::kRate]), B(in.x[StateLayout::kRate + 1]),
                                     B(in.x[StateLayout::kRate + 2]));
  LaneSums<B> lanes;
#pragma GCC unroll 28
  for (std::size_t i = 0; i < lanes.size(); ++i) lanes[i] = B(-0.0);
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    const LaneBlock& blk = in.blocks[blockOf<Tag::template Type>()];
    if (blk.count > 0) typeLaneSums<B, Tag::template Type>(in, blk, omega, &lanes);
  });
  // Each register's lane sums are added to sums as a register; the entries past kHubSumEntries
  // (the padding to whole registers) one by one, as sums has none there.
  constexpr std::size_t kWhole = kHubSumEntries / B::size * B::size;
#pragma GCC unroll 7
  for (std::size_t i = 0; i < kWhole; i += B::size) {
    (xsimd::haddp(&lanes[i]) + B::load_unaligned(sums + i)).store_unaligned(sums + i);
  }
  if constexpr (kWhole < kHubSumEntries) {
    std::array<double, B::size> tail;
    xsimd::haddp(&lanes[kWhole]).store_unaligned(tail.data());
    for (std::size_t i = kWhole; i < kHubSumEntries; ++i) sums[i] += tail[i - kWhole];
  }
}

template <class B>
void effectorLaneAccelerations(const LaneInput& in, const double* hubAcc, double* acc) {
  constexpr std::size_t W = B::size;
  std::array<B, 6> h;
  for (std::size_t j = 0; j < 6; ++j) h[j] = B(hubAcc[j]);
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    constexpr int N = Tag::template Type<double>::kNumCoords;
    const LaneBlock& blk = in.blocks[blockOf<Tag::template Type>()];
    for (std::size_t first = 0; first < blk.count; first += W) {
      const gen::BackSubTerms<B, N>& t = *laneTerms<B, N>(blk, first);
      const std::size_t live = std::min(W, blk.count - first);
      for (int c = 0; c < N; ++c) {
        B v = t.ab(c, 0) * h[0];
#pragma GCC unroll 5
        for (int j = 1; j < 6; ++j) v += t.ab(c, j) * h[static_cast<std::size_t>(j)];
        v += t.c(c);
        double* to = acc + blk.acceleration + N * static_cast<std::ptrdiff_t>(first) + c;
        if (N == 1 && live == W) {  // consecutive effectors' accelerations are adjacent
          v.store_unaligned(to);
        } else if (N == 1) {  // the same, masked (a copy loop of the lanes becomes a memcpy call)
          if constexpr (W == 4) {
            _mm256_maskstore_pd(to, _mm256_castpd_si256(liveLanes<B>(live)), v);
          } else {
            _mm_store_sd(to, v);  // live == 1
          }
        } else {
          std::array<double, W> out;
          v.store_unaligned(out.data());
          for (std::size_t l = 0; l < live; ++l) to[N * static_cast<std::ptrdiff_t>(l)] = out[l];
        }
      }
    }
  });
}

template <class B>
void laneSinCos(const double* angle, std::size_t n, double* sin, double* cos) {
  for (std::size_t i = 0; i + B::size <= n; i += B::size) {
    const B a = B::load_unaligned(angle + i);
    xsimd::sin(a).store_unaligned(sin + i);
    xsimd::cos(a).store_unaligned(cos + i);
  }
}

}  // namespace backsub::detail
