#pragma once
/// @file
/// Size conventions shared by every nsts template: one template serves fixed and dynamic sizes.

#include <Eigen/Core>
#include <limits>

namespace nsts {

/// Size tag for run-time sizes, usable wherever nsts takes an `int N` template parameter.
inline constexpr int dynamic = Eigen::Dynamic;

/// Column vector of `N` doubles (`N = nsts::dynamic` for a run-time size).
template <int N>
using vector = Eigen::Matrix<double, N, 1>;

/// `R × C` matrix of doubles; either size may be `nsts::dynamic`.
template <int R, int C>
using matrix = Eigen::Matrix<double, R, C>;

/// Column vector with run-time size bounded by `MaxN` at compile time (no heap when `MaxN` is
/// fixed): used for active contact sets, whose size changes from step to step.
template <int MaxN>
using bounded_vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;

/// Square matrix with run-time size bounded by `MaxN` (see bounded_vector).
template <int MaxN>
using bounded_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;

/// The round-off floor of a quantity of magnitude `scale`: `64 ε · scale`. Below it a gap, a
/// relative velocity, a multiplier or a time difference computed in a step (a few dozen
/// operations, each within ε) is indistinguishable from zero; the steppers' contact rules (the
/// hybrids' closing rule and detachment, event-driven's impacts and rest) add it to their
/// tolerances or test against it.
constexpr double roundoff_floor(double scale) noexcept {
  return 64.0 * std::numeric_limits<double>::epsilon() * scale;
}

}  // namespace nsts
