#pragma once
/// @file
/// Hausdorff distance between filled-in graphs (Moreau), the paper's (20): the graph of a BV
/// function with its jumps filled by vertical segments, a closed subset of [t0, t1] × ℝ, measured
/// with the metric d((t, x), (s, y)) = max(|t − s|, |x − y|).
///
/// Graphs are polylines (graph_point sequences). The numerical solution's graph is the
/// piecewise-linear interpolant of its grid values (grid_graph); an exact solution's graph is
/// sampled finely between its jumps, which are filled in exactly (sampled_graph).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/norms/grid_norms.hpp"

namespace nsts {

/// A point (t, x) of a graph.
struct graph_point {
  double t;  ///< time
  double x;  ///< value
};

/// A graph: the polyline through its points in order, with t non-decreasing. Two consecutive
/// points with the same t form a vertical segment (a filled-in jump); a single point is a graph
/// too. The graph is the union of the segments as a continuous set, not only its vertices.
using graph = std::vector<graph_point>;

/// Default absolute tolerance of hausdorff_distance.
inline constexpr double hausdorff_default_tolerance = 1e-12;

/// Upper bound on the number of points sampled_graph will produce (a guard against a
/// max_spacing so small that the graph cannot be held in memory).
inline constexpr double sampled_graph_max_points = 1e8;

namespace detail {

// Validates a graph argument: non-empty, finite, t non-decreasing.
inline void require_graph(const char* parameter, const graph& g) {
  if (g.empty()) {
    throw invalid_argument(std::string(parameter) + " is empty: a graph needs at least 1 point");
  }
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!std::isfinite(g[k].t)) {
      reject(indexed_name(parameter, k) + ".t", g[k].t, "must be finite");
    }
    if (!std::isfinite(g[k].x)) {
      reject(indexed_name(parameter, k) + ".x", g[k].x, "must be finite");
    }
    if (k > 0 && g[k].t < g[k - 1].t) {
      reject(indexed_name(parameter, k) + ".t", g[k].t,
             "must be >= " + indexed_name(parameter, k - 1) + ".t = " + format_value(g[k - 1].t));
    }
  }
}

inline double max_metric(const graph_point& p, const graph_point& q) {
  return std::max(std::abs(p.t - q.t), std::abs(p.x - q.x));
}

inline graph_point point_on_segment(const graph_point& a, const graph_point& b, double s) {
  return {a.t + s * (b.t - a.t), a.x + s * (b.x - a.x)};
}

// Exact max-metric distance from p to the segment [a, b]. With r = p − a and d = b − a,
// φ(u) = max(|r_t − u d_t|, |r_x − u d_x|) is convex and piecewise linear on [0, 1], so its
// minimum is at u = 0, u = 1 or one of its breakpoints: a zero of either term, or a point where
// the two terms are equal (r_t − u d_t = ±(r_x − u d_x)).
inline double point_segment_distance(const graph_point& p, const graph_point& a,
                                     const graph_point& b) {
  const double rt = p.t - a.t;
  const double rx = p.x - a.x;
  const double dt = b.t - a.t;
  const double dx = b.x - a.x;
  const auto phi = [&](double u) { return std::max(std::abs(rt - u * dt), std::abs(rx - u * dx)); };
  double best = std::min(max_metric(p, a), max_metric(p, b));
  const auto consider = [&](double numerator, double denominator) {
    if (denominator != 0.0) {
      const double u = numerator / denominator;
      if (u > 0.0 && u < 1.0) {
        best = std::min(best, phi(u));
      }
    }
  };
  consider(rt, dt);
  consider(rx, dx);
  consider(rt - rx, dt - dx);
  consider(rt + rx, dt + dx);
  return best;
}

// Nearest-segment queries on one graph (segment j joins points j and j + 1; a one-point graph
// has one degenerate segment). Only segments whose time span meets [p.t − r, p.t + r] can be
// within r of p, and since t is non-decreasing they are contiguous: a query first scans outward
// from a guess (the previous answer), which settles most queries in a few segment tests. When
// that window holds too many segments (large distances, steep or vertical stretches) it falls
// back to an implicit balanced binary tree whose nodes hold the bounding boxes of their
// segments: the max-metric distance to a box bounds every segment below it from below, and a
// depth-first search visiting the nearer child first skips boxes no closer than the best so far.
class segment_index {
 public:
  explicit segment_index(const graph& g) : points_(&g), segments_(g.size() > 1 ? g.size() - 1 : 1) {
    while (leaves_ < segments_) {
      leaves_ *= 2;
    }
    boxes_.assign(2 * leaves_, box{});
    for (std::size_t j = 0; j < segments_; ++j) {
      const graph_point& a = start(j);
      const graph_point& b = end(j);
      boxes_[leaves_ + j] = {std::min(a.t, b.t), std::max(a.t, b.t), std::min(a.x, b.x),
                             std::max(a.x, b.x)};
    }
    for (std::size_t node = leaves_ - 1; node >= 1; --node) {
      const box& l = boxes_[2 * node];
      const box& r = boxes_[2 * node + 1];
      boxes_[node] = {std::min(l.t_lo, r.t_lo), std::max(l.t_hi, r.t_hi), std::min(l.x_lo, r.x_lo),
                      std::max(l.x_hi, r.x_hi)};
    }
  }

  double distance_to_segment(const graph_point& p, std::size_t j) const {
    return point_segment_distance(p, start(j), end(j));
  }

  // Distance from p to the graph and the index of a nearest segment; `hint` (any segment index)
  // seeds the search and is returned on ties.
  std::pair<double, std::size_t> nearest(const graph_point& p, std::size_t hint) const {
    nearest_segment best{distance_to_segment(p, hint), hint};
    if (!scan_window(p, hint, best)) {
      search_tree(p, best);
    }
    return {best.distance, best.segment};
  }

 private:
  struct nearest_segment {
    double distance;
    std::size_t segment;
  };

  // Segment tests the outward scan may spend before handing over to the tree.
  static constexpr std::size_t scan_budget = 8;

  void visit(const graph_point& p, std::size_t j, nearest_segment& best) const {
    const double d = distance_to_segment(p, j);
    if (d < best.distance) {
      best = {d, j};
    }
  }

  // Scans the segments around `hint` whose time span meets [p.t − r, p.t + r], r the best
  // distance so far (shrinking as the scan goes); true when the window was exhausted within the
  // budget, so that `best` is the nearest segment.
  bool scan_window(const graph_point& p, std::size_t hint, nearest_segment& best) const {
    std::size_t budget = scan_budget;
    std::size_t left = hint;
    while (left > 0 && end(left - 1).t >= p.t - best.distance) {
      if (budget-- == 0) {
        return false;
      }
      visit(p, --left, best);
    }
    std::size_t right = hint;
    while (right + 1 < segments_ && start(right + 1).t <= p.t + best.distance) {
      if (budget-- == 0) {
        return false;
      }
      visit(p, ++right, best);
    }
    // The left scan stopped with a larger distance than the final one: its bound still holds.
    return true;
  }

  void search_tree(const graph_point& p, nearest_segment& best) const {
    // Depth-first: at most one pending sibling per level, and the tree has < 64 levels.
    std::array<std::pair<std::size_t, double>, 130> stack{};
    std::size_t top = 0;
    stack[top++] = {1, box_distance(boxes_[1], p)};
    while (top > 0) {
      const auto [node, lower_bound] = stack[--top];
      if (lower_bound >= best.distance) {
        continue;
      }
      if (node >= leaves_) {
        visit(p, node - leaves_, best);
        continue;
      }
      std::size_t near_child = 2 * node;
      std::size_t far_child = 2 * node + 1;
      double near_bound = box_distance(boxes_[near_child], p);
      double far_bound = box_distance(boxes_[far_child], p);
      if (far_bound < near_bound) {
        std::swap(near_child, far_child);
        std::swap(near_bound, far_bound);
      }
      if (far_bound < best.distance) {
        stack[top++] = {far_child, far_bound};
      }
      if (near_bound < best.distance) {
        stack[top++] = {near_child, near_bound};
      }
    }
  }

  // An empty box (the padding leaves) is at infinite distance from every point.
  struct box {
    double t_lo = std::numeric_limits<double>::infinity();
    double t_hi = -std::numeric_limits<double>::infinity();
    double x_lo = std::numeric_limits<double>::infinity();
    double x_hi = -std::numeric_limits<double>::infinity();
  };

  static double box_distance(const box& b, const graph_point& p) {
    const double dt = std::max({0.0, b.t_lo - p.t, p.t - b.t_hi});
    const double dx = std::max({0.0, b.x_lo - p.x, p.x - b.x_hi});
    return std::max(dt, dx);
  }

  const graph_point& start(std::size_t j) const { return (*points_)[j]; }
  const graph_point& end(std::size_t j) const {
    return (*points_)[std::min(j + 1, points_->size() - 1)];
  }

  const graph* points_;
  std::size_t segments_;
  std::size_t leaves_ = 1;
  std::vector<box> boxes_;
};

// One direction of the Hausdorff distance: the points of `from` measured against `to`.
struct hausdorff_direction {
  const graph* from;
  const segment_index* to;
};

// An end of a sub-segment: its parameter s on the segment, its point, its distance d to the
// other graph and the index j of a nearest segment there.
struct hausdorff_probe {
  double s;
  graph_point p;
  double d;
  std::size_t j;
};

// The probes of the vertices of `from` against `to` (s = 0, nearest segments found from the
// previous vertex's, the first from `hint`); returns the largest distance (0 for no vertex).
inline double hausdorff_vertex_probes(const graph& from, const segment_index& to,
                                      std::vector<hausdorff_probe>& probes, std::size_t hint = 0) {
  probes.resize(from.size());
  double best = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const auto [d, j] = to.nearest(from[i], hint);
    probes[i] = {0.0, from[i], d, j};
    hint = j;
    best = std::max(best, d);
  }
  return best;
}

// The Lipschitz bound (d0 + d1 + L)/2 on d(·, B) along the segment [a, b] with end distances
// d0, d1 (see hausdorff_branch_and_bound).
inline double hausdorff_segment_bound(const graph_point& a, const graph_point& b, double d0,
                                      double d1) {
  return (d0 + d1 + max_metric(a, b)) / 2.0;
}

// The bisection of hausdorff_branch_and_bound on one segment [a, b] of `from`, with the probes
// p0 of a (s = 0) and p1 of b (s = 1): returns max(best, the values found), and the value v
// returned satisfies sup_{[a, b]} d(·, to) ≤ max(v, best) + tol (up to rounding). `pending` is
// scratch storage.
inline double hausdorff_explore_segment(
    const graph_point& a, const graph_point& b, const hausdorff_probe& p_start,
    const hausdorff_probe& p_end, const segment_index& to, double best, double tol,
    std::vector<std::pair<hausdorff_probe, hausdorff_probe>>& pending) {
  const double length = max_metric(a, b);
  hausdorff_probe last = p_end;
  last.s = 1.0;
  pending.clear();
  pending.emplace_back(p_start, last);
  while (!pending.empty()) {
    const auto [p0, p1] = pending.back();
    pending.pop_back();
    if ((p0.d + p1.d + (p1.s - p0.s) * length) / 2.0 <= best + tol ||
        std::max(p0.d, to.distance_to_segment(p1.p, p0.j)) <= best + tol ||
        std::max(p1.d, to.distance_to_segment(p0.p, p1.j)) <= best + tol) {
      continue;
    }
    const double s = 0.5 * (p0.s + p1.s);
    if (!(s > p0.s && s < p1.s)) {
      continue;  // the sub-segment is one rounding unit long: nothing left to split
    }
    const graph_point p = point_on_segment(a, b, s);
    const auto [d, j] = to.nearest(p, p0.j);
    best = std::max(best, d);
    const hausdorff_probe mid{s, p, d, j};
    pending.emplace_back(mid, p1);
    pending.emplace_back(p0, mid);
  }
  return best;
}

// The order in which hausdorff_branch_and_bound visits segments: decreasing Lipschitz bound,
// ties by direction then segment (a total order: streaming_hausdorff visits the segments it
// keeps in the same order).
struct hausdorff_candidate {
  double bound;
  std::size_t direction;
  std::size_t segment;
  friend bool operator<(const hausdorff_candidate& u, const hausdorff_candidate& v) {
    if (u.bound != v.bound) return u.bound > v.bound;
    if (u.direction != v.direction) return u.direction < v.direction;
    return u.segment < v.segment;
  }
};

// sup over the points p of every `from` graph of d(p, its `to` graph), or `lower` if larger, to
// within tol: returns a value v ≥ lower, attained (or lower), with v ≤ max(lower, sup) ≤ v + tol
// up to rounding.
//
// Branch and bound, after all vertices. On a sub-segment [P0, P1] of max-metric length L with
// end values d0 = d(P0, B), d1 = d(P1, B), the interior maximum of f = d(·, B) is bounded by
//   (d0 + d1 + L) / 2                      (f is 1-Lipschitz in the metric), and by
//   max(d0, d(P1, S0)), max(d1, d(P0, S1))  (f ≤ d(·, S) for any segment S of B, convex along
//                                            the sub-segment; S0, S1 nearest at P0, P1).
// A sub-segment is bisected (depth first) only while its bound exceeds the best value found plus
// tol. The Lipschitz bound ends the bisection once L ≤ 2 tol; the convex one prunes at once where
// one segment of B stays nearest (offset or parallel graphs). The segments of both directions
// are visited in decreasing order of their Lipschitz bound, so that a large interior maximum
// (a ramp across a jump) is found early and flat stretches below it are pruned at once.
template <std::size_t Directions>
double hausdorff_branch_and_bound(const std::array<hausdorff_direction, Directions>& directions,
                                  double lower, double tol) {
  double best = lower;
  std::array<std::vector<hausdorff_probe>, Directions> vertices;
  for (std::size_t k = 0; k < Directions; ++k) {
    best = std::max(best,
                    hausdorff_vertex_probes(*directions[k].from, *directions[k].to, vertices[k]));
  }

  std::vector<hausdorff_candidate> candidates;
  for (std::size_t k = 0; k < Directions; ++k) {
    const graph& from = *directions[k].from;
    for (std::size_t i = 0; i + 1 < from.size(); ++i) {
      const double bound =
          hausdorff_segment_bound(from[i], from[i + 1], vertices[k][i].d, vertices[k][i + 1].d);
      if (bound > best + tol) {
        candidates.push_back({bound, k, i});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());

  std::vector<std::pair<hausdorff_probe, hausdorff_probe>> pending;
  for (const hausdorff_candidate& c : candidates) {
    if (c.bound <= best + tol) {
      break;  // the rest are bounded lower still
    }
    const graph& from = *directions[c.direction].from;
    best = hausdorff_explore_segment(from[c.segment], from[c.segment + 1],
                                     vertices[c.direction][c.segment],
                                     vertices[c.direction][c.segment + 1],
                                     *directions[c.direction].to, best, tol, pending);
  }
  return best;
}

// Directed Hausdorff distance sup_{p ∈ a} d(p, b), or `lower` if larger (see above).
inline double directed_hausdorff(const graph& a, const segment_index& b, double lower, double tol) {
  return hausdorff_branch_and_bound<1>({hausdorff_direction{&a, &b}}, lower, tol);
}

}  // namespace detail

/// The graph of a numerical solution given on a grid: the piecewise-linear interpolant of its
/// grid values, i.e. the points (t_i, x_i) joined in order (a choice: see norms/README.md).
/// Equal consecutive times (an integrator that outputs pre- and post-impact values) give a
/// vertical segment.
/// @param t grid times, non-decreasing, finite, at least 1 point.
/// @param x values at t (same size as t), finite.
/// @throws nsts::invalid_argument naming t or x (and the index) on a size mismatch, an empty
///         grid, a non-finite value, or a decreasing time.
inline graph grid_graph(const std::vector<double>& t, const std::vector<double>& x) {
  detail::require(!t.empty(), "t.size()", 0.0, "a graph needs at least 1 point");
  detail::require_same_size("x", x.size(), t.size());
  detail::require_finite_values("t", t);
  detail::require_finite_values("x", x);
  detail::require_increasing("t", t, false);
  graph g(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    g[i] = {t[i], x[i]};
  }
  return g;
}

/// The filled-in graph of an exact BV function on [t0, t1], sampled for hausdorff_distance.
///
/// The function is smooth between its breakpoints (its jump or kink times). Each smooth piece
/// [a, b] between consecutive knots (t0, the breakpoints strictly inside (t0, t1), t1) is
/// sampled uniformly with n = ⌈(b − a) / max_spacing⌉ intervals: (a, x_plus(a)), interior points
/// (s, x_plus(s)), (b, x_minus(b)). At a breakpoint t_b ∈ [t0, t1] the graph holds
/// (t_b, x_minus(t_b)) then (t_b, x_plus(t_b)): a vertical segment when they differ, one kink
/// point when they are equal (a point equal to its predecessor is not repeated). At t0 the
/// graph starts from x_plus(t0) and at t1 it ends at x_minus(t1), unless t0 or t1 is itself a
/// breakpoint, which then contributes both values. Breakpoints outside [t0, t1] are ignored.
///
/// Interpolation error: on a piece where x is C², the chord between samples Δ ≤ max_spacing
/// apart deviates from the curve by at most Δ²/8 · max|x''| vertically, which bounds the
/// Hausdorff distance between this polyline and the true filled-in graph. Pick max_spacing so
/// that max_spacing²/8 · max|x''| is well below the errors to be measured, e.g.
/// max_spacing ≤ √(8 · 10⁻³ · error / max|x''|) for a 0.1 % perturbation.
/// @tparam FMinus callable double → double: the left limit x(t⁻).
/// @tparam FPlus callable double → double: the right limit x(t⁺) (equal to x_minus off the
///         breakpoints; interior samples use x_plus).
/// @param breakpoints jump/kink times, strictly increasing, finite (any number, may be empty).
/// @param t0 start time, finite.
/// @param t1 end time, finite, > t0.
/// @param max_spacing largest time between samples of a piece, finite, > 0, and such that the
///        graph has at most sampled_graph_max_points points.
/// @throws nsts::invalid_argument naming the parameter on invalid input, or naming
///         x_minus / x_plus (and t) when the function returns a non-finite value.
template <class FMinus, class FPlus>
graph sampled_graph(FMinus&& x_minus, FPlus&& x_plus, const std::vector<double>& breakpoints,
                    double t0, double t1, double max_spacing) {
  detail::require(std::isfinite(t0), "t0", t0, "must be finite");
  if (!(std::isfinite(t1) && t1 > t0)) {
    detail::reject("t1", t1, "must be finite and > t0 = " + detail::format_value(t0));
  }
  detail::require_positive("max_spacing", max_spacing);
  detail::require_finite_values("breakpoints", breakpoints);
  detail::require_increasing("breakpoints", breakpoints, true);
  const double estimate = (t1 - t0) / max_spacing + 2.0 * static_cast<double>(breakpoints.size());
  if (!(estimate <= sampled_graph_max_points)) {
    detail::reject("max_spacing", max_spacing,
                   "gives more than " + detail::format_value(sampled_graph_max_points) +
                       " points on [t0, t1]");
  }

  graph g;
  g.reserve(static_cast<std::size_t>(estimate) + 2);
  const auto push = [&g](double t, double x, const char* name) {
    if (!std::isfinite(x)) {
      detail::reject(std::string(name) + "(" + detail::format_value(t) + ")", x, "must be finite");
    }
    if (g.empty() || g.back().t != t || g.back().x != x) {
      g.push_back({t, x});
    }
  };
  const auto first_inside = std::upper_bound(breakpoints.begin(), breakpoints.end(), t0);
  const auto last_inside = std::lower_bound(first_inside, breakpoints.end(), t1);
  const bool break_at_t0 = std::binary_search(breakpoints.begin(), breakpoints.end(), t0);
  const bool break_at_t1 = last_inside != breakpoints.end() && *last_inside == t1;

  if (break_at_t0) {
    push(t0, x_minus(t0), "x_minus");
  }
  push(t0, x_plus(t0), "x_plus");
  double a = t0;
  for (auto next = first_inside;; ++next) {
    const bool is_last_piece = next == last_inside;
    const double b = is_last_piece ? t1 : *next;
    const double intervals = std::ceil((b - a) / max_spacing);
    const auto n = static_cast<std::size_t>(intervals);
    for (std::size_t k = 1; k < n; ++k) {
      const double s = a + (b - a) * (static_cast<double>(k) / intervals);
      push(s, x_plus(s), "x_plus");
    }
    push(b, x_minus(b), "x_minus");
    if (!is_last_piece || break_at_t1) {
      push(b, x_plus(b), "x_plus");
    }
    if (is_last_piece) {
      break;
    }
    a = b;
  }
  return g;
}

/// Symmetric Hausdorff distance between two graphs as continuous sets (every point of every
/// segment, not only the vertices), in the metric d((t, x), (s, y)) = max(|t − s|, |x − y|):
/// max( sup_{p ∈ a} d(p, b), sup_{q ∈ b} d(q, a) ).
///
/// Algorithm: exact point-to-segment distances (minimum of a convex piecewise-linear function
/// over its breakpoints); nearest segments found by a scan of the few segments within the
/// current distance in t, or else through a bounding-box tree; branch and bound along each
/// segment with two upper bounds on the distance inside a sub-segment — the 1-Lipschitz bound
/// (d0 + d1 + L)/2 and the convexity of the distance to any single segment.
/// Cost: about linear in n_a + n_b for solution graphs, plus O(log(L / abs_tol)) bisections near
/// each maximum; e.g. about 0.03 s (-O2) for a 81,921-point grid of the bouncing ball against
/// its 100,001-point sampled exact graph, and under 0.25 s for 10⁵-point pairs generally
/// (slowest when the two graphs are closer than their own sampling's chord error).
///
/// Guarantee: the value v returned is attained (it is the distance of some point of one graph to
/// the other) and satisfies v ≤ d_H(a, b) ≤ v + abs_tol, up to floating-point rounding of the
/// coordinates (a few units in the last place of the largest |t|, |x|) and no finer than about
/// 10⁻¹⁶ times the longest segment.
/// @param a, b graphs: non-empty, finite, t non-decreasing.
/// @param abs_tol absolute tolerance, finite and > 0.
/// @throws nsts::invalid_argument naming a or b and the index (or abs_tol) on invalid input.
inline double hausdorff_distance(const graph& a, const graph& b,
                                 double abs_tol = hausdorff_default_tolerance) {
  detail::require_graph("a", a);
  detail::require_graph("b", b);
  detail::require_positive("abs_tol", abs_tol);
  const detail::segment_index index_a(a);
  const detail::segment_index index_b(b);
  return detail::hausdorff_branch_and_bound<2>(
      {detail::hausdorff_direction{&a, &index_b}, detail::hausdorff_direction{&b, &index_a}}, 0.0,
      abs_tol);
}

}  // namespace nsts
