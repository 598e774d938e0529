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
  static void checkLayout(const LaneBlock& blk) {  // the in-place reading's premise
    if (sizeof(Params) != blk.paramEntries * sizeof(B) ||
        sizeof(Constants) != (blk.entries - blk.paramEntries) * sizeof(B) ||
        reinterpret_cast<std::uintptr_t>(blk.lanes) % alignof(B) != 0) {
      throw std::logic_error(std::string(T<double>::kTypeName) + ": lane group layout differs from its batch types");
    }
  }

  struct Nothing {};
  std::conditional_t<kInPlace, Nothing, Params> copyP;
  std::conditional_t<kInPlace, Nothing, Constants> copyK;
  const Params* p;
  const Constants* k;
};

template <class B, template <typename> class T>
void typeLaneSums(const LaneInput& in, const LaneBlock& blk, const Eigen::Matrix<B, 3, 1>& omega,
                  LaneSums<B>* sums) {
  using Type = T<B>;
  constexpr int N = Type::kNumCoords;
  constexpr std::size_t W = B::size;
  static_assert(kLaneGroup % W == 0, "a lane group holds whole registers");
  if constexpr (GroupView<B, T>::kInPlace) GroupView<B, T>::checkLayout(blk);
  for (std::size_t first = 0; first < blk.count; first += W) {
    const GroupView<B, T> group(blk, first);
    const std::size_t live = std::min(W, blk.count - first);
    typename Type::Coords q, qDot;
    for (int c = 0; c < N; ++c) {
      std::array<double, W> qs, rs;
      for (std::size_t l = 0; l < W; ++l) {
        const std::ptrdiff_t at = blk.state + 2 * N * static_cast<std::ptrdiff_t>(first + (l < live ? l : 0));
        qs[l] = in.x[at + c];
        rs[l] = in.x[at + N + c];
      }
      q(c) = B::load_unaligned(qs.data());
      qDot(c) = B::load_unaligned(rs.data());
    }
    gen::BackSubTerms<B, N> t;
    Type::backSubstitution(*group.p, *group.k, q, qDot, omega, &t);

    B* s = sums->data();
    if (live == W) {
      forEachSummedEntry(t, [&](const B& v, int i) { s[i] += v; });
    } else {
      const auto mask = liveLanes<B>(live);
      forEachSummedEntry(t, [&](const B& v, int i) { s[i] += xsimd::select(mask, v, B(-0.0)); });
    }
    double* out = blk.terms + first * kLaneTermsPerCoordinate * N;  // this group's ab then c, W lanes per entry
    for (Eigen::Index i = 0; i < t.ab.size(); ++i) t.ab.data()[i].store_unaligned(out + i * W);
    for (int i = 0; i < N; ++i) t.c(i).store_unaligned(out + (6 * N + i) * W);
  }
}

template <class B>
void effectorLaneSums(const LaneInput& in, double* sums) {
  const Eigen::Matrix<B, 3, 1> omega(B(in.x[StateLayout::kRate]), B(in.x[StateLayout::kRate + 1]),
                                     B(in.x[StateLayout::kRate + 2]));
  LaneSums<B> lanes;
  lanes.fill(B(-0.0));
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    const LaneBlock& blk = in.blocks[blockOf<Tag::template Type>()];
    if (blk.count > 0) typeLaneSums<B, Tag::template Type>(in, blk, omega, &lanes);
  });
  std::array<double, std::tuple_size_v<LaneSums<B>>> total;
  for (std::size_t i = 0; i < total.size(); i += B::size) xsimd::haddp(&lanes[i]).store_unaligned(&total[i]);
  for (std::size_t i = 0; i < kHubSumEntries; ++i) sums[i] += total[i];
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
      const double* terms = blk.terms + first * kLaneTermsPerCoordinate * N;
      const std::size_t live = std::min(W, blk.count - first);
      for (int c = 0; c < N; ++c) {
        // ab is N x 6 column-major: entry (c, j) at c + N j.
        B v = B::load_unaligned(terms + c * W) * h[0];
        for (int j = 1; j < 6; ++j) v += B::load_unaligned(terms + (c + N * j) * W) * h[static_cast<std::size_t>(j)];
        v += B::load_unaligned(terms + (6 * N + c) * W);
        double* to = acc + blk.acceleration + N * static_cast<std::ptrdiff_t>(first) + c;
        if (N == 1 && live == W) {  // consecutive effectors' accelerations are adjacent
          v.store_unaligned(to);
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
