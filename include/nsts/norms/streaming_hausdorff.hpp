#pragma once
/// @file
/// Hausdorff distance (20) between the graph of a numerical solution received point by point
/// and the sampled graph of an exact solution, in memory independent of the number of points:
/// the computation of hausdorff_distance(grid_graph(t, x), sampled_graph(...)) done on time
/// windows that slide along the two graphs.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/norms/grid_norms.hpp"
#include "nsts/norms/hausdorff.hpp"

namespace nsts {

/// Sizes of the chunks, windows and memory of streaming_hausdorff (each validated by name at
/// construction). The defaults take 10–40 MB on the examples' runs (110 MB at most measured).
struct streaming_hausdorff_parameters {
  /// Absolute tolerance of the branch and bound, as hausdorff_distance's abs_tol (finite, > 0).
  double abs_tol = hausdorff_default_tolerance;
  /// ≥ 1: segments of either graph measured per chunk. A run with at most this many segments
  /// in each graph is one chunk, measured exactly as hausdorff_distance measures it.
  std::size_t chunk_segments = std::size_t{1} << 16;
  /// ≥ 4·(chunk_segments + 1): points of either graph held at most (the memory bound: 16 bytes
  /// a point, plus the chunk's search structures; the history behind a chunk takes a quarter at
  /// most). Reached only by a numerical graph with that many points inside one smooth piece of
  /// the exact solution (see streaming_hausdorff), or by a distance wider in time than the
  /// points held (see exact()).
  std::size_t max_buffered_points = std::size_t{1} << 20;
  /// ≥ 1: points of either graph kept behind the chunk being measured, at least (more when the
  /// distance found so far asks for it).
  std::size_t history_points = std::size_t{1} << 12;
  /// ≥ 1: points of the other graph a chunk's window holds at most on either side of the
  /// chunk's time span; a distance that needs more is reported as bounds (see exact()), at a
  /// cost per chunk that stays bounded (a run that blew up, its distances far wider in time
  /// than its steps, is then measured in linear time).
  std::size_t window_points = std::size_t{1} << 16;
  /// ≥ 1: the room, in points (16 bytes; a segment counts 8 for itself), of the segments kept
  /// to be explored at the end (see streaming_hausdorff). Past it the ones with the largest
  /// bounds are explored at once, against the distance found so far, which costs more probes.
  std::size_t kept_points = std::size_t{1} << 22;
};

namespace detail {

// The points of sampled_graph(x_minus, x_plus, breakpoints, t0, t1, max_spacing) in order,
// produced before t1 is known: a point is produced once no later t1 can change it. A smooth
// piece [a, b] is sampled with ⌈(b − a)/max_spacing⌉ intervals, so its samples are known once
// b is: when b is a breakpoint the numerical solution has reached (t1 ≥ its time), or t1 itself
// at the end. force_knot(v) ends the open piece at v instead (the memory bound of
// streaming_hausdorff), which samples the exact graph at other points than sampled_graph does.
template <class FMinus, class FPlus>
class sampled_graph_cursor {
 public:
  sampled_graph_cursor(FMinus x_minus, FPlus x_plus, std::vector<double> breakpoints,
                       double max_spacing)
      : x_minus_(std::move(x_minus)),
        x_plus_(std::move(x_plus)),
        breakpoints_(std::move(breakpoints)),
        spacing_(max_spacing) {
    require_positive("max_spacing", spacing_);
    require_finite_values("breakpoints", breakpoints_);
    require_increasing("breakpoints", breakpoints_, true);
  }

  /// Starts the graph at t0 (the first numerical time).
  void start(double t0) {
    require(std::isfinite(t0), "t0", t0, "must be finite");
    t0_ = t0;
    next_breakpoint_ = static_cast<std::size_t>(
        std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t0) - breakpoints_.begin());
    break_at_t0_ = std::binary_search(breakpoints_.begin(), breakpoints_.end(), t0);
    a_ = t0;
    phase_ = phase::start_minus;
  }

  /// The next point, when it is final given t1 ≥ t_known (t1 = t_known when `t1_known`);
  /// false when it is not yet (or the graph is complete).
  bool next(double t_known, bool t1_known, graph_point& out) {
    for (;;) {
      graph_point p{};
      switch (phase_) {
        case phase::idle:
        case phase::done:
          return false;
        case phase::start_minus:
          phase_ = phase::start_plus;
          if (!break_at_t0_) continue;
          p = {t0_, evaluate(x_minus_, t0_, "x_minus")};
          break;
        case phase::start_plus:
          phase_ = phase::open;
          p = {t0_, evaluate(x_plus_, t0_, "x_plus")};
          break;
        case phase::open:
          if (!close_piece(t_known, t1_known)) return false;
          continue;
        case phase::sampling:
          if (k_ < n_) {
            const double s = a_ + (b_ - a_) * (static_cast<double>(k_) / intervals_);
            ++k_;
            p = {s, evaluate(x_plus_, s, "x_plus")};
            break;
          }
          phase_ = phase::end_minus;
          continue;
        case phase::end_minus:
          phase_ = end_ == piece_end::last ? phase::done : phase::end_plus;
          p = {b_, evaluate(x_minus_, b_, "x_minus")};
          break;
        case phase::end_plus:
          phase_ = phase::open;
          a_ = b_;
          p = {b_, evaluate(x_plus_, b_, "x_plus")};
          break;
      }
      // sampled_graph does not repeat a point equal to its predecessor.
      if (!(have_last_ && last_.t == p.t && last_.x == p.x)) {
        last_ = p;
        have_last_ = true;
        out = p;
        return true;
      }
    }
  }

  /// Whether every point has been produced.
  bool done() const noexcept { return phase_ == phase::done; }
  /// Whether the cursor waits for a later t_known to close the open piece.
  bool waiting() const noexcept { return phase_ == phase::open; }

  /// Ends the open piece at v (a_ < v ≤ t_known, before the next breakpoint): its samples
  /// become final. False when there is no open piece or v does not lie after its start.
  bool force_knot(double v) {
    if (phase_ != phase::open || !(v > a_)) return false;
    if (next_breakpoint_ < breakpoints_.size() && !(v < breakpoints_[next_breakpoint_])) {
      return false;
    }
    open_piece(v, piece_end::knot);
    ++forced_knots_;
    return true;
  }
  std::size_t forced_knots() const noexcept { return forced_knots_; }

 private:
  enum class phase { idle, start_minus, start_plus, open, sampling, end_minus, end_plus, done };
  enum class piece_end { breakpoint, knot, last };

  template <class F>
  static double evaluate(F& f, double t, const char* name) {
    const double x = f(t);
    if (!std::isfinite(x)) {
      reject(std::string(name) + "(" + format_value(t) + ")", x, "must be finite");
    }
    return x;
  }

  // The end of the open piece [a_, ?], if final: the next breakpoint once t1 ≥ it is known,
  // else t1 at the end.
  bool close_piece(double t_known, bool t1_known) {
    if (t1_known && !(t_known > a_)) {  // the last piece ended at t1 (a breakpoint at t1)
      phase_ = phase::done;
      return true;
    }
    const bool have_breakpoint = next_breakpoint_ < breakpoints_.size();
    if (have_breakpoint && breakpoints_[next_breakpoint_] <= t_known) {
      open_piece(breakpoints_[next_breakpoint_], piece_end::breakpoint);
      ++next_breakpoint_;
      return true;
    }
    if (t1_known) {
      open_piece(t_known, piece_end::last);
      return true;
    }
    return false;
  }

  void open_piece(double b, piece_end end) {
    b_ = b;
    end_ = end;
    intervals_ = std::ceil((b_ - a_) / spacing_);
    if (!(intervals_ < 0x1p63)) {
      reject("max_spacing", spacing_,
             "gives more than 2^63 samples on the piece [" + format_value(a_) + ", " +
                 format_value(b_) + "]");
    }
    n_ = static_cast<std::uint64_t>(intervals_);
    k_ = 1;
    phase_ = phase::sampling;
  }

  FMinus x_minus_;
  FPlus x_plus_;
  std::vector<double> breakpoints_;
  double spacing_;
  double t0_ = 0.0;
  std::size_t next_breakpoint_ = 0;
  bool break_at_t0_ = false;
  phase phase_ = phase::idle;
  double a_ = 0.0;  // start of the open piece
  double b_ = 0.0;  // end of the piece being sampled
  piece_end end_ = piece_end::last;
  double intervals_ = 0.0;
  std::uint64_t n_ = 0;
  std::uint64_t k_ = 0;
  graph_point last_{};
  bool have_last_ = false;
  std::size_t forced_knots_ = 0;
};

// Points of a graph by their index in the whole graph, of which the stretch [base, end) is held.
class graph_window {
 public:
  std::size_t base() const noexcept { return base_; }
  std::size_t end() const noexcept { return base_ + points_.size(); }
  std::size_t held() const noexcept { return points_.size(); }
  bool empty() const noexcept { return points_.empty(); }
  const graph_point& operator[](std::size_t i) const { return points_[i - base_]; }
  const graph_point& back() const { return points_.back(); }
  void push(const graph_point& p) { points_.push_back(p); }

  // First index ≥ from with t ≥ time (end() if none).
  std::size_t first_at_or_after(double time, std::size_t from) const {
    const auto it = std::lower_bound(
        points_.begin() + static_cast<std::ptrdiff_t>(from - base_), points_.end(), time,
        [](const graph_point& p, double s) { return p.t < s; });
    return base_ + static_cast<std::size_t>(it - points_.begin());
  }
  // First index ≥ from with t > time (end() if none).
  std::size_t first_after(double time, std::size_t from) const {
    const auto it = std::upper_bound(
        points_.begin() + static_cast<std::ptrdiff_t>(from - base_), points_.end(), time,
        [](double s, const graph_point& p) { return s < p.t; });
    return base_ + static_cast<std::size_t>(it - points_.begin());
  }

  // The points [from, to] as a graph.
  graph slice(std::size_t from, std::size_t to) const {
    return graph(points_.begin() + static_cast<std::ptrdiff_t>(from - base_),
                 points_.begin() + static_cast<std::ptrdiff_t>(to - base_ + 1));
  }

  // Forgets the points before `index`.
  void forget_before(std::size_t index) {
    while (base_ < index && !points_.empty()) {
      points_.pop_front();
      ++base_;
    }
  }

 private:
  std::deque<graph_point> points_;
  std::size_t base_ = 0;
};

}  // namespace detail

/// The Hausdorff distance (20) between the filled-in graph of a numerical solution, received
/// point by point (the piecewise-linear interpolant of its values, as grid_graph), and the graph
/// of an exact solution sampled on the same time span [t0, t1] (as sampled_graph: x_minus,
/// x_plus, breakpoints, max_spacing), t0 and t1 the first and last numerical times. Memory does
/// not grow with the number of points.
///
/// Why windows suffice: the metric is d((t, x), (s, y)) = max(|t − s|, |x − y|) ≥ |t − s|, so a
/// point p whose distance to a window of the other graph is r ≤ the window's margin in time
/// around p is at distance exactly r from the whole graph (the segments left out are farther
/// than the margin in time alone).
///
/// The computation is hausdorff_distance's branch and bound in two passes. The graphs are cut
/// into chunks, stretches of time holding at most `chunk_segments` segments of each. First
/// pass, chunk by chunk: the distances of the chunk's vertices to windows of the other graph
/// reaching R = 2·(the distance found so far) before and after the chunk (the chunk is measured
/// again with R = 2r when a distance or a bound r found is wider than the windows' margins);
/// the segments whose bounds exceed the distance found so far are kept, each with the points of
/// the other graph within its bound in time. Second pass, at the end: the kept segments are
/// explored in hausdorff_distance's order (decreasing bound) from the largest vertex distance,
/// as hausdorff_distance explores its candidates. The exact graph's samples on a smooth piece
/// are known once the piece's end is: the numerical points of the piece in progress are held
/// until then.
///
/// Value: equal to hausdorff_distance(grid_graph(t, x), sampled_graph(x_minus, x_plus,
/// breakpoints, t0, t1, max_spacing), abs_tol) when each graph has at most `chunk_segments`
/// segments (one chunk: that very computation). With more, nearest segments that tie may be
/// picked differently by the windows' search trees than by the whole graph's (the convex bounds
/// of the exploration then differ), so the value may differ from the in-memory one, within the
/// same guarantee v ≤ d_H ≤ v + abs_tol (up to rounding). Departures, each reported:
///   - forced_knots() > 0: more than `max_buffered_points` numerical points fell inside one
///     smooth piece of the exact solution (a long rest, say), and the piece was cut there: the
///     exact graph is then sampled at other (as dense) points than sampled_graph's, a
///     difference within the sampling's chord error (see sampled_graph);
///   - !exact(): a distance wider in time than the windows hold (window_points, or the points
///     held, max_buffered_points, or the history kept) needed a window that was not there:
///     value() is then an upper bound (d_H ≤ value() + abs_tol) and lower_bound() a lower one
///     (d_H ≥ lower_bound()).
/// More kept segments than `kept_points` allows are explored at once, against the distance
/// found so far: more probes, the same guarantee.
/// Cost: about that of hausdorff_distance on the two graphs (a chunk is measured again each
/// time the distance found doubles; windows of at most window_points points beyond a chunk).
///
/// @tparam FMinus, FPlus callables double → double, the exact solution's left and right limits
///   (as for sampled_graph).
template <class FMinus, class FPlus>
class streaming_hausdorff {
 public:
  /// @throws nsts::invalid_argument naming max_spacing, breakpoints or a parameter of `p`.
  streaming_hausdorff(FMinus x_minus, FPlus x_plus, std::vector<double> breakpoints,
                      double max_spacing, const streaming_hausdorff_parameters& p = {})
      : p_(p),
        cursor_(std::move(x_minus), std::move(x_plus), std::move(breakpoints), max_spacing) {
    detail::require_positive("abs_tol", p_.abs_tol);
    detail::require(p_.chunk_segments >= 1, "chunk_segments",
                    static_cast<double>(p_.chunk_segments), "must be >= 1");
    detail::require(p_.max_buffered_points / 4 >= p_.chunk_segments + 1, "max_buffered_points",
                    static_cast<double>(p_.max_buffered_points),
                    "must be >= 4 (chunk_segments + 1)");
    detail::require(p_.history_points >= 1, "history_points",
                    static_cast<double>(p_.history_points), "must be >= 1");
    detail::require(p_.window_points >= 1, "window_points", static_cast<double>(p_.window_points),
                    "must be >= 1");
    detail::require(p_.kept_points >= 1, "kept_points", static_cast<double>(p_.kept_points),
                    "must be >= 1");
  }

  /// Adds the next point (t, x) of the numerical graph: finite, t ≥ the previous t (an equal t
  /// gives a vertical segment, as in grid_graph).
  /// @throws nsts::invalid_argument naming t[i] or x[i] (i the point's index), or the exact
  ///   solution (x_minus(t) / x_plus(t)) when it returns a non-finite value.
  void add(double t, double x) {
    if (finished_) throw nsts::invalid_argument("streaming_hausdorff: add() after finish()");
    const std::size_t i = numerical_.end();
    if (!std::isfinite(t)) detail::reject(detail::indexed_name("t", i), t, "must be finite");
    if (!std::isfinite(x)) detail::reject(detail::indexed_name("x", i), x, "must be finite");
    if (i > 0 && t < numerical_.back().t) {
      detail::reject(detail::indexed_name("t", i), t,
                     "must be >= " + detail::indexed_name("t", i - 1) + " = " +
                         detail::format_value(numerical_.back().t));
    }
    if (i == 0) {
      t0_ = t;
      cursor_.start(t);
    }
    numerical_.push({t, x});
    note_memory();
    process();
  }

  /// Ends the numerical graph (t1 = its last time) and returns the distance; later calls
  /// return it again.
  /// @throws nsts::invalid_argument naming t1 when the graph has fewer than 2 distinct times
  ///   (as sampled_graph), or the exact solution when it returns a non-finite value.
  double finish() {
    if (finished_) return best_;
    if (numerical_.end() == 0) {
      throw nsts::invalid_argument("the numerical graph is empty: it needs at least 2 points");
    }
    if (!(numerical_.back().t > t0_)) {
      detail::reject("t1", numerical_.back().t,
                     "must be finite and > t0 = " + detail::format_value(t0_));
    }
    finished_ = true;
    process();
    if (!done_) {
      // Every point is there: each chunk can be measured. Not reached; never a silent value.
      throw std::logic_error("streaming_hausdorff: the measurement did not complete");
    }
    return best_;
  }

  /// The distance (after finish(); before, the distance of the chunks measured so far).
  double value() const noexcept { return best_; }
  /// False when a window was cut short by the memory bound: value() is then an upper bound.
  bool exact() const noexcept { return certified_; }
  /// A lower bound on the distance: value() when exact().
  double lower_bound() const noexcept { return certified_ ? best_ : lower_; }
  /// Smooth pieces of the exact graph cut by the memory bound (see the class comment).
  std::size_t forced_knots() const noexcept { return cursor_.forced_knots(); }
  /// Points of the numerical graph received.
  std::size_t points() const noexcept { return numerical_.end(); }
  /// The most points of both graphs held at once.
  std::size_t peak_buffered_points() const noexcept { return peak_; }
  /// Chunks measured (those measured again with wider windows counted again).
  std::size_t chunks() const noexcept { return chunks_; }

 private:
  static constexpr double inf = std::numeric_limits<double>::infinity();

  // A segment kept for the end (see measure_vertices): its place in the order of exploration,
  // its ends and their probes (nearest segments as indices into `window`), the other graph's
  // points within its bound, and the margin in time they reach beyond the segment.
  struct kept_segment {
    detail::hausdorff_candidate order{};
    graph_point a{}, b{};
    detail::hausdorff_probe p0{}, p1{};
    graph window;
    double margin = inf;
  };

  void note_memory() {
    peak_ = std::max(peak_, numerical_.held() + exact_.held() + kept_points_);
  }

  bool exact_complete() const { return cursor_.done(); }

  // Pulls exact points while fewer than `count` are held from index nb_ on, or the last one
  // held is not after `time`, as far as they are final and the memory bound allows.
  void pull_exact(std::size_t count, double time) {
    graph_point p{};
    while ((exact_.empty() || exact_.end() < nb_ + count || !(exact_.back().t > time)) &&
           exact_.held() < p_.max_buffered_points &&
           cursor_.next(numerical_.back().t, finished_, p)) {
      exact_.push(p);
      note_memory();
    }
  }

  // Pulls the exact points a window around [., hi + R] needs: until one is after hi + R, or
  // window_points are held after hi.
  void pull_window(double hi, double R) {
    std::size_t beyond = exact_.end() - exact_.first_after(hi, std::max(nb_, exact_.base()));
    graph_point p{};
    while (!(exact_.back().t > hi + R) && beyond <= p_.window_points &&
           exact_.held() < p_.max_buffered_points &&
           cursor_.next(numerical_.back().t, finished_, p)) {
      exact_.push(p);
      note_memory();
      if (p.t > hi) ++beyond;
    }
  }

  // A window of g around [lo − R, hi + R]: its first and last points, and whether it was cut
  // short behind (history forgotten, or window_points reached), ahead for want of points (not
  // received yet), or ahead at window_points.
  struct window_range {
    std::size_t from = 0;
    std::size_t to = 0;
    bool cut_back = false;
    bool cut_front = false;
    bool limited_front = false;
    bool cut() const { return cut_back || cut_front || limited_front; }
  };
  window_range window_of(const detail::graph_window& g, bool complete, double lo, double hi,
                         double R) const {
    const std::size_t L = p_.window_points;
    window_range w;
    // The last point before lo − R starts the window: the segments left out end before it.
    const std::size_t first_in = g.first_at_or_after(lo - R, g.base());
    w.from = first_in > g.base() ? first_in - 1 : g.base();
    w.cut_back = first_in == g.base() && g.base() > 0;
    const std::size_t at_lo = g.first_at_or_after(lo, w.from);
    if (at_lo > L && w.from < at_lo - L) {
      w.from = at_lo - L;
      w.cut_back = true;
    }
    // The first point after hi + R ends it: the segments left out start after it. At most L
    // points after hi: a window that holds them is limited (more points would not be used),
    // one that holds fewer and no point after hi + R waits for the points to come.
    const std::size_t at_hi = g.first_after(hi, w.from);
    w.to = g.first_after(hi + R, w.from);
    if (w.to == g.end()) {
      w.to = g.end() - 1;
      if (w.to >= at_hi + L) {
        w.limited_front = true;
      } else {
        w.cut_front = !complete;
      }
    }
    if (w.to > at_hi + L) {
      w.to = at_hi + L;
      w.limited_front = true;
    }
    return w;
  }

  // How far beyond [lo, hi] in time the segments a window of g leaves out lie (+∞ on a side
  // where it reaches the graph's end).
  static double margin(const detail::graph_window& g, bool complete, const window_range& w,
                       double lo, double hi) {
    const double back = w.from == 0 ? inf : lo - g[w.from].t;
    const double front = complete && w.to + 1 == g.end() ? inf : g[w.to].t - hi;
    return std::min(back, front);
  }

  // The segments of g starting before c1, from index `next`: the points [next, last], none
  // when last == next.
  static std::size_t last_point_before(const detail::graph_window& g, std::size_t next,
                                       double c1) {
    if (g.end() <= next + 1) return next;
    const std::size_t last = c1 == inf ? g.end() - 1 : g.first_at_or_after(c1, next);
    return std::min(last, g.end() - 1);
  }

  // Measures every chunk whose points are all there.
  void process() {
    const std::size_t K = p_.chunk_segments;
    while (!done_) {
      pull_exact(K + 1, -inf);
      const bool complete = finished_ && exact_complete();
      const double cA = numerical_.end() > na_ + K ? numerical_[na_ + K].t : inf;
      const double cB = exact_.end() > nb_ + K ? exact_[nb_ + K].t : inf;
      double c1 = std::min(cA, cB);
      if (c1 == inf && !complete) return;  // not a full chunk yet
      if (!(c1 > c0_)) c1 = std::nextafter(c0_, inf);  // a stack of points at one time
      if (c1 < inf) pull_exact(0, c1);
      // The chunk's segments start in [c0_, c1): their ends must be there.
      const bool reaches = exact_complete() || exact_.back().t >= c1;
      if (!reaches || !measure_chunk(c1)) {
        if (!make_room()) return;
      }
    }
  }

  // Called when progress waits for points. When the numerical points held reach the memory
  // bound while the exact graph waits for the end of its open piece, cuts the piece at the
  // last numerical time; true when that lets the measurement go on.
  bool make_room() {
    if (numerical_.held() < p_.max_buffered_points || !cursor_.waiting()) return false;
    return cursor_.force_knot(numerical_.back().t);
  }

  // Measures the chunk [c0_, c1); false when it must wait for points (the windows it needs
  // ahead of it are not there yet and can still come).
  bool measure_chunk(double c1) {
    const std::size_t a_last = last_point_before(numerical_, na_, c1);
    const std::size_t b_last = last_point_before(exact_, nb_, c1);
    const bool has_a = a_last > na_;
    const bool has_b = b_last > nb_;
    const double R = std::max(2.0 * best_, retry_window_);
    const bool numerical_full = numerical_.held() >= p_.max_buffered_points;
    window_range wa, wb;  // windows of the numerical graph (for exact points) and vice versa
    if (has_a) {
      pull_window(numerical_[a_last].t, R);
      wb = window_of(exact_, exact_complete(), numerical_[na_].t, numerical_[a_last].t, R);
      if (wb.cut_front && exact_.held() < p_.max_buffered_points && !numerical_full) {
        return false;  // the exact points after hi + R come with later numerical points
      }
    }
    if (has_b) {
      wa = window_of(numerical_, finished_, exact_[nb_].t, exact_[b_last].t, R);
      if (wa.cut_front && !numerical_full) return false;
    }
    ++chunks_;
    const bool last_chunk = c1 == inf;
    if (has_a || has_b) {
      const graph a_from = has_a ? numerical_.slice(na_, a_last) : graph{};
      const graph b_from = has_b ? exact_.slice(nb_, b_last) : graph{};
      const graph b_to = has_a ? exact_.slice(wb.from, wb.to) : graph{};
      const graph a_to = has_b ? numerical_.slice(wa.from, wa.to) : graph{};
      if (last_chunk && chunks_ == 1) {
        // One chunk: its windows are the whole graphs, and this is hausdorff_distance itself.
        best_ = measure_whole(a_from, b_from, b_to, a_to);
        lower_ = best_;
      } else if (!measure_vertices(a_from, b_from, b_to, a_to, wa, wb)) {
        return true;  // measured again with the wider windows asked for
      }
    }
    retry_window_ = 0.0;
    if (has_a) na_ = a_last;
    if (has_b) nb_ = b_last;
    c0_ = c1;
    if (last_chunk) {
      explore_kept(true);
      done_ = true;
      return true;
    }
    forget_history();
    return true;
  }

  double measure_whole(const graph& a_from, const graph& b_from, const graph& b_to,
                       const graph& a_to) const {
    if (!b_from.empty()) {
      const detail::segment_index index_b(b_to);
      const detail::segment_index index_a(a_to);
      return detail::hausdorff_branch_and_bound<2>(
          {detail::hausdorff_direction{&a_from, &index_b},
           detail::hausdorff_direction{&b_from, &index_a}},
          0.0, p_.abs_tol);
    }
    const detail::segment_index index_b(b_to);
    return detail::directed_hausdorff(a_from, index_b, 0.0, p_.abs_tol);
  }

  // The first pass of hausdorff_branch_and_bound on a chunk: the distances of its vertices
  // (exact, to the whole other graph, when they lie within the windows' margins), and the
  // segments whose bounds exceed the distance found so far kept for the end, each with the
  // points of the other graph within its bound. False when a window's margin is shorter than a
  // distance or bound found (the chunk is then measured again with retry_window_ wide enough).
  bool measure_vertices(const graph& a_from, const graph& b_from, const graph& b_to,
                        const graph& a_to, const window_range& wa, const window_range& wb) {
    struct side {
      const graph* from;
      const graph* to;
      const window_range* window;
      const detail::graph_window* other;
      bool other_complete;
      std::size_t first;  // the global index of from's first point
      std::size_t* hint;  // the global index of the last vertex's nearest segment
      std::vector<detail::hausdorff_probe> probes;
      std::unique_ptr<detail::segment_index> index;
      double margin = inf;
    };
    std::array<side, 2> sides{side{&a_from, &b_to, &wb, &exact_, exact_complete(), na_,
                                   &hint_numerical_, {}, nullptr, inf},
                              side{&b_from, &a_to, &wa, &numerical_, finished_, nb_,
                                   &hint_exact_, {}, nullptr, inf}};
    double best = best_;
    for (side& sd : sides) {
      if (sd.from->size() < 2) continue;
      sd.index = std::make_unique<detail::segment_index>(*sd.to);
      const std::size_t segments = sd.to->size() > 1 ? sd.to->size() - 1 : 1;
      const std::size_t hint = *sd.hint >= sd.window->from && *sd.hint - sd.window->from < segments
                                   ? *sd.hint - sd.window->from
                                   : 0;
      best = std::max(best, detail::hausdorff_vertex_probes(*sd.from, *sd.index, sd.probes, hint));
      sd.margin = margin(*sd.other, sd.other_complete, *sd.window, sd.from->front().t,
                         sd.from->back().t);
    }
    // The segments that may hold more than `best` (as hausdorff_branch_and_bound's candidates,
    // less those its convex bounds prune at once), and the widest bound among them.
    struct candidate {
      std::size_t side, segment;
      double bound;
    };
    std::vector<candidate> candidates;
    double needed = 0.0;  // the largest distance or bound the windows must hold
    bool cut = false;
    for (std::size_t k = 0; k < 2; ++k) {
      const side& sd = sides[k];
      if (sd.probes.empty()) continue;
      cut = cut || sd.window->cut();
      double needed_here = 0.0;
      for (const auto& pr : sd.probes) needed_here = std::max(needed_here, pr.d);
      for (std::size_t i = 0; i + 1 < sd.probes.size(); ++i) {
        const auto& p0 = sd.probes[i];
        const auto& p1 = sd.probes[i + 1];
        const double bound = detail::hausdorff_segment_bound(p0.p, p1.p, p0.d, p1.d);
        if (!(bound > best + p_.abs_tol)) continue;
        if (std::max(p0.d, sd.index->distance_to_segment(p1.p, p0.j)) <= best + p_.abs_tol ||
            std::max(p1.d, sd.index->distance_to_segment(p0.p, p1.j)) <= best + p_.abs_tol) {
          continue;  // no point of it is farther than best + tol
        }
        candidates.push_back({k, i, bound});
        needed_here = std::max(needed_here, bound);
      }
      if (needed_here > sd.margin) {
        if (!sd.window->cut()) {
          retry_window_ = std::max(retry_window_, 2.0 * needed_here);
        }
        needed = std::max(needed, needed_here);
      }
    }
    if (needed > 0.0 && !cut) return false;
    // The vertices' distances are exact within the margins; beyond (a window cut short), they
    // and the segments' explorations are upper bounds.
    double vertex_max = best_;
    for (const side& sd : sides) {
      for (const auto& pr : sd.probes) vertex_max = std::max(vertex_max, pr.d);
    }
    if (vertex_max > best_) {
      const double margins = std::min(sides[0].margin, sides[1].margin);
      if (vertex_max > margins) {
        certified_ = false;
        lower_ = std::max(lower_, margins);
      } else {
        lower_ = std::max(lower_, vertex_max);
      }
    }
    best_ = std::max(best_, vertex_max);
    for (side& sd : sides) {
      if (!sd.probes.empty()) *sd.hint = sd.probes.back().j + sd.window->from;
    }
    for (const candidate& c : candidates) keep(sides[c.side], c.side, c.segment, c.bound);
    if (kept_points_ > p_.kept_points) explore_kept(false);
    return true;
  }

  // Keeps segment i of a side for the end, with the other graph's points within its bound.
  template <class Side>
  void keep(const Side& sd, std::size_t direction, std::size_t i, double bound) {
    kept_segment k;
    k.order = {bound, direction, sd.first + i};
    k.a = (*sd.from)[i];
    k.b = (*sd.from)[i + 1];
    k.p0 = sd.probes[i];
    k.p1 = sd.probes[i + 1];
    const graph& to = *sd.to;
    // The points of `to` from the last one before a.t − bound to the first one after b.t + bound.
    const auto before = [](const graph_point& p, double t) { return p.t < t; };
    const auto after = [](double t, const graph_point& p) { return t < p.t; };
    std::size_t from = static_cast<std::size_t>(
        std::lower_bound(to.begin(), to.end(), k.a.t - bound, before) - to.begin());
    from = from > 0 ? from - 1 : 0;
    std::size_t last = static_cast<std::size_t>(
        std::upper_bound(to.begin() + static_cast<std::ptrdiff_t>(from), to.end(),
                         k.b.t + bound, after) -
        to.begin());
    if (last == to.size()) last = to.size() - 1;
    // The nearest segments of the ends lie within the bound: inside, but keep them in any case.
    from = std::min({from, k.p0.j, k.p1.j});
    last = std::max(
        {last, std::min(k.p0.j + 1, to.size() - 1), std::min(k.p1.j + 1, to.size() - 1)});
    k.window.assign(to.begin() + static_cast<std::ptrdiff_t>(from),
                    to.begin() + static_cast<std::ptrdiff_t>(last + 1));
    k.p0.j -= from;
    k.p1.j -= from;
    // Its margin in time: +∞ on a side that reaches the other graph's end.
    const bool starts_graph = from == 0 && sd.window->from == 0;
    const bool ends_graph =
        last + 1 == to.size() && sd.other_complete && sd.window->to + 1 == sd.other->end();
    k.margin = std::min(starts_graph ? inf : k.a.t - to[from].t,
                        ends_graph ? inf : to[last].t - k.b.t);
    kept_points_ += cost(k);
    kept_.push_back(std::move(k));
    peak_ = std::max(peak_, numerical_.held() + exact_.held() + kept_points_);
  }

  // The room a kept segment takes, in points (8 for the segment itself: 168 bytes).
  static std::size_t cost(const kept_segment& k) { return k.window.size() + 8; }

  // Explores the kept segments in hausdorff_branch_and_bound's order (decreasing bound) with
  // the distance found so far: all of them (`all`), or, when they hold too many points, the
  // first ones until they hold a quarter of the memory bound (the rest are kept).
  void explore_kept(bool all) {
    std::sort(kept_.begin(), kept_.end(),
              [](const kept_segment& u, const kept_segment& v) { return u.order < v.order; });
    std::size_t next = 0;
    for (; next < kept_.size(); ++next) {
      kept_segment& k = kept_[next];
      if (!all && kept_points_ <= p_.kept_points / 2) break;
      kept_points_ -= cost(k);
      if (k.order.bound <= best_ + p_.abs_tol) continue;  // (all: the rest are lower still)
      const detail::segment_index index(k.window);
      const double r =
          detail::hausdorff_explore_segment(k.a, k.b, k.p0, k.p1, index, best_, p_.abs_tol,
                                            pending_);
      if (r > best_) {
        if (r > k.margin) {
          certified_ = false;
          lower_ = std::max(lower_, k.margin);
        } else {
          lower_ = std::max(lower_, r);
        }
        best_ = r;
      }
    }
    kept_.erase(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(next));
    // What is left and can no longer exceed the distance found is dropped.
    const double threshold = best_ + p_.abs_tol;
    const auto low = std::remove_if(kept_.begin(), kept_.end(), [&](const kept_segment& k) {
      return k.order.bound <= threshold;
    });
    for (auto it = low; it != kept_.end(); ++it) kept_points_ -= cost(*it);
    kept_.erase(low, kept_.end());
  }

  // Forgets the points no later window needs: those before the next chunk less a history of
  // history_points points at least, and of a time 4·best_ (the next chunks' windows reach
  // R = 2·best_, and twice that after a doubling), but at most a quarter of the memory bound.
  void forget_history() {
    const auto keep_from = [this](const detail::graph_window& g, std::size_t next) {
      const std::size_t by_count = next > p_.history_points ? next - p_.history_points : 0;
      const std::size_t by_time = g.first_at_or_after(c0_ - 4.0 * best_, g.base());
      std::size_t from = std::min(by_count, by_time > 0 ? by_time - 1 : 0);
      const std::size_t most = p_.max_buffered_points / 4;
      if (next - std::min(from, next) > most) from = next - most;
      return from;
    };
    numerical_.forget_before(keep_from(numerical_, na_));
    exact_.forget_before(keep_from(exact_, nb_));
  }

  streaming_hausdorff_parameters p_;
  detail::sampled_graph_cursor<FMinus, FPlus> cursor_;  // the exact graph's points, in order
  detail::graph_window numerical_;  // the numerical graph's points held
  detail::graph_window exact_;      // the exact graph's points held
  double t0_ = 0.0;
  std::size_t na_ = 0;         // first numerical segment not yet measured
  std::size_t nb_ = 0;         // first exact segment not yet measured
  double c0_ = -inf;           // every segment starting before c0_ is measured
  double best_ = 0.0;          // the distance so far (the chunks' lower bound)
  double lower_ = 0.0;         // a certified lower bound on the distance
  double retry_window_ = 0.0;  // the window a chunk asked for, to be measured again
  bool certified_ = true;      // every value found is a distance to the whole graph
  std::size_t hint_numerical_ = 0;  // nearest exact segment of the last numerical vertex
  std::size_t hint_exact_ = 0;      // nearest numerical segment of the last exact vertex
  std::vector<kept_segment> kept_;  // segments to explore at the end
  std::size_t kept_points_ = 0;     // the points of their windows
  std::vector<std::pair<detail::hausdorff_probe, detail::hausdorff_probe>> pending_;
  bool finished_ = false;
  bool done_ = false;
  std::size_t peak_ = 0;
  std::size_t chunks_ = 0;
};

}  // namespace nsts
