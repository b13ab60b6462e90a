#pragma once
/// @file
/// Errors of a computed 1-DOF trajectory against an exact solution, in every norm of the paper's
/// Section 2.1 ((20), (21)).

#include <algorithm>
#include <vector>
#include <nsts/core/errors.hpp>
#include <nsts/norms/grid_norms.hpp>
#include <nsts/norms/hausdorff.hpp>

namespace nsts {

/// Grid errors of `q` and `v = v(t⁺)` against an exact solution.
struct solution_errors {
  double q_L1 = 0.0;         ///< ‖q_i − q(t_i)‖₁ on the grid (21)
  double q_uniform = 0.0;    ///< max_i |q_i − q(t_i)|
  double q_hausdorff = 0.0;  ///< Hausdorff distance of the graphs of q (20)
  double v_L1 = 0.0;         ///< ‖v_i − v(t_i⁺)‖₁
  double v_uniform = 0.0;    ///< max_i |v_i − v(t_i⁺)|
};

/// Measures a trajectory `(t_i, q_i, v_i)` against `exact`, which provides `q(t)`,
/// `v_plus(t)` and `impact_times()` (the scenes' exact solutions do). The Hausdorff distance
/// compares the piecewise-linear graph of the grid values with the exact graph sampled at
/// spacing ≤ `sample_spacing` (its chord error is ≤ spacing²/8·max|q''|: pick it well below the
/// errors measured, e.g. h/8) with the impacts as breakpoints.
/// Throws nsts::invalid_argument on mismatched sizes, fewer than 2 points or a bad spacing.
template <class Exact>
solution_errors measure_errors(const std::vector<double>& t, const std::vector<double>& q,
                               const std::vector<double>& v, const Exact& exact,
                               double sample_spacing) {
  detail::require_size("q", static_cast<long>(q.size()), static_cast<long>(t.size()));
  detail::require_size("v", static_cast<long>(v.size()), static_cast<long>(t.size()));
  detail::require(t.size() >= 2, "t.size()", static_cast<double>(t.size()), "must be >= 2");
  detail::require_positive("sample_spacing", sample_spacing);
  std::vector<double> eq(t.size()), ev(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    eq[i] = q[i] - exact.q(t[i]);
    ev[i] = v[i] - exact.v_plus(t[i]);
  }
  solution_errors e;
  e.q_L1 = grid_lp_norm(t, eq, 1.0);
  e.q_uniform = grid_uniform_norm(eq);
  e.v_L1 = grid_lp_norm(t, ev, 1.0);
  e.v_uniform = grid_uniform_norm(ev);
  const auto xq = [&exact](double s) { return exact.q(s); };
  e.q_hausdorff = hausdorff_distance(
      grid_graph(t, q),
      sampled_graph(xq, xq, exact.impact_times(), t.front(), t.back(), sample_spacing));
  return e;
}

}  // namespace nsts
