#pragma once
/// @file
/// Errors of a computed trajectory against a reference trajectory, for scenes without an exact
/// solution: the reference is a more accurate run (a higher-order method at a smaller step)
/// whose grid contains every time of the run.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nsts/core/errors.hpp"
#include "nsts/norms/grid_norms.hpp"
#include "nsts/norms/hausdorff.hpp"

namespace nsts {

namespace detail {
// x = values[i] has n coordinates, all finite.
template <class Vec>
void require_value(const char* values, std::size_t i, const Vec& x, Eigen::Index n) {
  const std::string name = indexed_name(values, i);
  require_size((name + ".size()").c_str(), static_cast<long>(x.size()), static_cast<long>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(x(k))) reject(name + "(" + std::to_string(k) + ")", x(k), "must be finite");
  }
}
}  // namespace detail

/// Errors of a run against a reference, on the run's grid t_0 … t_N.
struct reference_errors {
  double q_L1 = 0.0;         ///< grid L1 norm (21) of q_i − q_ref(t_i), max-norm over coordinates
  double v_L1 = 0.0;         ///< grid L1 norm of v_i − v_ref(t_i)
  /// Hausdorff distance (20) between the filled-in graphs of the run's q and of the reference's
  /// q sampled on the run's grid (grid_graph of each), the largest over the coordinates.
  double q_hausdorff = 0.0;
  double v_hausdorff = 0.0;  ///< the same for v
};

/// Measures the run `(t, q, v)` against the reference `(t_ref, q_ref, v_ref)` on the run's
/// grid: every t_i must be a time of the reference (equal to some t_ref,j within
/// 1e-12·max(1, |t_i|): a constant-step run whose step is a multiple of the reference's, or an
/// output grid that is).
///
/// Both norms compare values at the same times. The Hausdorff distance uses the reference
/// *on the run's grid*, not its fine graph: against the fine graph, a grid function's chord
/// across an impact's step misses the kink of q by up to h·|[q̇]|/4, so that distance is O(h)
/// for any grid method whatever the accuracy of its values. On the run's grid the distance
/// measures the values, a jump shifted in time counting at most by the shift (and never more
/// than the uniform norm of the error).
///
/// @tparam Vec an Eigen column vector type (nsts::vector<N>, Eigen::VectorXd).
/// @param t run times: at least 2, strictly increasing, finite.
/// @param q, v run values at t (same size as t), each of the size of q_ref[0], finite.
/// @param t_ref reference times: at least 1, strictly increasing, finite.
/// @param q_ref, v_ref reference values at t_ref (same size as t_ref).
/// @throws nsts::invalid_argument naming the parameter (and index) on a size mismatch, fewer
///         than 2 run points, times not increasing, non-finite values, or a run time that is
///         not a reference time (naming t[i], its value and the nearest reference time).
template <class Vec>
reference_errors measure_against_reference(const std::vector<double>& t,
                                           const std::vector<Vec>& q, const std::vector<Vec>& v,
                                           const std::vector<double>& t_ref,
                                           const std::vector<Vec>& q_ref,
                                           const std::vector<Vec>& v_ref) {
  detail::require_same_size("q", q.size(), t.size());
  detail::require_same_size("v", v.size(), t.size());
  detail::require_same_size("q_ref", q_ref.size(), t_ref.size());
  detail::require_same_size("v_ref", v_ref.size(), t_ref.size());
  detail::require(t.size() >= 2, "t.size()", static_cast<double>(t.size()), "must be >= 2");
  detail::require(!t_ref.empty(), "t_ref.size()", 0.0, "must be >= 1");
  detail::require_finite_values("t", t);
  detail::require_finite_values("t_ref", t_ref);
  detail::require_increasing("t", t, true);
  detail::require_increasing("t_ref", t_ref, true);
  const Eigen::Index n = q_ref.front().size();
  std::vector<std::size_t> at(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto it = std::lower_bound(t_ref.begin(), t_ref.end(), t[i]);
    std::size_t j = static_cast<std::size_t>(it - t_ref.begin());
    if (j == t_ref.size() || (j > 0 && t[i] - t_ref[j - 1] < t_ref[j] - t[i])) --j;
    if (!(std::abs(t_ref[j] - t[i]) <= 1e-12 * std::max(1.0, std::abs(t[i])))) {
      detail::reject(detail::indexed_name("t", i), t[i],
                     "is not a time of the reference (nearest t_ref[" + std::to_string(j) +
                         "] = " + detail::format_value(t_ref[j]) + ")");
    }
    at[i] = j;
    detail::require_value("q", i, q[i], n);
    detail::require_value("v", i, v[i], n);
    detail::require_value("q_ref", j, q_ref[j], n);
    detail::require_value("v_ref", j, v_ref[j], n);
  }
  std::vector<Eigen::VectorXd> eq(t.size()), ev(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    eq[i] = q[i] - q_ref[at[i]];
    ev[i] = v[i] - v_ref[at[i]];
  }
  reference_errors e;
  e.q_L1 = grid_lp_norm(t, eq, 1.0);
  e.v_L1 = grid_lp_norm(t, ev, 1.0);
  std::vector<double> run_c(t.size()), ref_c(t.size());
  const auto distance = [&](const std::vector<Vec>& x, const std::vector<Vec>& x_ref) {
    double d = 0.0;
    for (Eigen::Index c = 0; c < n; ++c) {
      for (std::size_t i = 0; i < t.size(); ++i) {
        run_c[i] = x[i](c);
        ref_c[i] = x_ref[at[i]](c);
      }
      d = std::max(d, hausdorff_distance(grid_graph(t, run_c), grid_graph(t, ref_c)));
    }
    return d;
  };
  e.q_hausdorff = distance(q, q_ref);
  e.v_hausdorff = distance(v, v_ref);
  return e;
}

}  // namespace nsts
