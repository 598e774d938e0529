#pragma once
// The derivative path's SIMD lane storage: every effector type's parameters and constants
// structure-of-arrays, packed once per workspace from the model, with the kernels' scratch for ab
// and c. Private to the SIMD code (dynamics_lanes.cpp builds it, effector_lanes.h reads it): the
// model says what the spacecraft is, this says how the kernels want it laid out.

#include <array>
#include <cstddef>
#include <new>
#include <vector>

#include <backsub/model.h>

#include "kernel.h"

namespace backsub::detail {

// Effectors per structure-of-arrays group: the doubles of the widest SIMD target (AVX2).
inline constexpr std::size_t kLaneGroup = 4;
inline constexpr std::size_t kLaneAlignment = 64;  // a cache line; a multiple of every register
// The kernels keep each register's whole gen::BackSubTerms (effector_lanes.h), per lane: per
// coordinate ab's row (6 doubles: [rDDot; omegaDot]) and c (1), and A, B, C, D, vecTrans and vecRot.
inline constexpr std::size_t kLaneTermsPerCoordinate = 6 + 1;
inline constexpr std::size_t kLaneTermsPerEffector = 4 * 9 + 3 + 3;
inline constexpr std::size_t laneTermsPerEffector(int numCoords) {
  return kLaneTermsPerEffector + kLaneTermsPerCoordinate * static_cast<std::size_t>(numCoords);
}

// Where entry `entry` of effector `index` lives in its type's groups (`entries` per effector,
// laneScalars): its group, then the entry's kLaneGroup lanes, then its lane.
inline std::size_t laneOffset(std::size_t index, std::size_t entries, std::size_t entry) {
  return (index / kLaneGroup) * entries * kLaneGroup + entry * kLaneGroup + index % kLaneGroup;
}

// Allocates at kLaneAlignment, so that a lane group can be read as batches in place.
template <typename T>
struct LaneAllocator {
  using value_type = T;
  LaneAllocator() = default;
  template <typename U>
  LaneAllocator(const LaneAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kLaneAlignment)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(kLaneAlignment)); }
  friend bool operator==(const LaneAllocator&, const LaneAllocator&) { return true; }
  friend bool operator!=(const LaneAllocator&, const LaneAllocator&) { return false; }
};

// Calls f(scalar) for every scalar a type's generated functions read, in the order of a lane
// group: the parameters (visitParamScalars, so an actuator's ActuatorScalar::laneEntry is its
// entry here), then the hoisted constants.
template <template <typename> class T, typename S, typename P, typename K, class F>
void visitLaneScalars(P& params, K& constants, F&& f) {
  visitParamScalars<T<S>>(params, f);
  for (Eigen::Index i = 0; i < constants.c.size(); ++i) f(constants.c.data()[i]);
}

// How many scalars visitLaneScalars visits for type T, and how many of them are parameters.
template <template <typename> class T>
std::size_t laneScalars() {
  static const std::size_t n = [] {
    typename T<double>::Params p;
    typename T<double>::Constants k;
    std::size_t count = 0;
    visitLaneScalars<T, double>(p, k, [&](const double&) { ++count; });
    return count;
  }();
  return n;
}
template <template <typename> class T>
std::size_t laneParamScalars() {
  return laneScalars<T>() - static_cast<std::size_t>(
      decltype(std::declval<typename T<double>::Constants>().c)::RowsAtCompileTime);
}

// Doubles of the terms scratch for `count` effectors of `numCoords` coordinates, in whole lane
// groups (so that every type's part starts at a register's alignment).
inline std::size_t laneTermsSize(std::size_t count, int numCoords) {
  const std::size_t groups = (count + kLaneGroup - 1) / kLaneGroup;
  return groups * kLaneGroup * laneTermsPerEffector(numCoords);
}

// One workspace's lanes. Each type's `groups`: groups of kLaneGroup effectors, each group every
// laneScalars() entry in turn, kLaneGroup lanes per entry; a group's unused lanes hold copies of
// its first effector (valid values, results unused). A group is then, byte for byte, the Params
// and Constants of the type over 4-lane batches. The actuator entries are overwritten from u
// before each call (dynamics_lanes.cpp), which is why every workspace has its own copy.
struct EffectorLanes {
  std::array<std::vector<double, LaneAllocator<double>>, kNumBlocks> groups;
  // Every type's terms scratch, block b's from termsOffset[b], at kLaneAlignment: the kernels
  // place batches there.
  std::vector<double, LaneAllocator<double>> terms;
  std::array<std::size_t, kNumBlocks> termsOffset{};
  std::array<LaneBlock, kNumBlocks> blocks;  // what the kernels read: into the above

  explicit EffectorLanes(const Model& model) {
    std::size_t termsSize = 0;
    forEachEffectorType([&](auto tag) {
      using Tag = decltype(tag);
      constexpr int b = blockOf<Tag::template Type>();
      const auto& store = model.store<Tag::template Type>();
      for (std::size_t i = 0; i < store.params.size(); ++i) {
        pack<Tag::template Type>(&groups[b], i, store.params[i], store.constants[i]);
      }
      LaneBlock& blk = blocks[b];
      blk.entries = laneScalars<Tag::template Type>();
      blk.paramEntries = laneParamScalars<Tag::template Type>();
      blk.count = store.params.size();
      blk.state = model.layout().coordinates(b, 0);
      blk.acceleration = model.layout().accelerationIndex(b, 0);
      termsOffset[b] = termsSize;
      termsSize += laneTermsSize(blk.count, Tag::template Type<double>::kNumCoords);
    });
    terms.resize(termsSize);
    link();
  }
  EffectorLanes(const EffectorLanes& other)
      : groups(other.groups), terms(other.terms), termsOffset(other.termsOffset), blocks(other.blocks) {
    link();
  }
  EffectorLanes& operator=(const EffectorLanes&) = delete;

 private:
  void link() {
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      blocks[b].lanes = groups[b].data();
      blocks[b].terms = terms.data() + termsOffset[b];
    }
  }
  // Writes effector `index` into its lane of `lanes` (starting a group at lane 0).
  template <template <typename> class T>
  static void pack(std::vector<double, LaneAllocator<double>>* lanes, std::size_t index,
                   const typename T<double>::Params& params, const typename T<double>::Constants& constants) {
    const std::size_t lane = index % kLaneGroup;
    const std::size_t entries = laneScalars<T>();
    if (lane == 0) lanes->resize(lanes->size() + entries * kLaneGroup);
    std::size_t e = 0;
    visitLaneScalars<T, double>(params, constants, [&](const double& v) {
      double* entry = lanes->data() + laneOffset(index - lane, entries, e++);  // the group's lane 0
      if (lane == 0) {
        for (std::size_t l = 0; l < kLaneGroup; ++l) entry[l] = v;
      } else {
        entry[lane] = v;
      }
    });
  }
};

}  // namespace backsub::detail
