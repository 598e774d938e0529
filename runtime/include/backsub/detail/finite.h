#pragma once
// Whether every entry of a state is finite, as the integrators and `backsub simulate` check it
// after every step or output.

#include <Eigen/Core>

namespace backsub::detail {

// x - x is +0 in every finite entry and NaN in the others, so its sum is 0 exactly when every
// entry is finite: one vectorized pass, where allFinite() compares every entry twice.
inline bool allEntriesFinite(const Eigen::VectorXd& x) { return (x - x).sum() == 0.0; }

}  // namespace backsub::detail
