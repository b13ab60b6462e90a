#pragma once
/// @file
/// The errors of measure_errors (solution_errors.hpp) accumulated while the trajectory is being
/// computed, one point at a time, in memory independent of the number of points.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/norms/grid_norms.hpp"
#include "nsts/norms/solution_errors.hpp"
#include "nsts/norms/streaming_hausdorff.hpp"

namespace nsts {

/// The L1 and uniform norms (21) of a grid function received one value at a time, with the
/// weights of grid_lp_norm: h_i = t_{i+1} − t_i for i < N, h_N = t_N − t_{N−1}.
///
/// Value: Σ h_i |e_i|, with a compensated sum (Neumaier's), so that its rounding does not grow
/// with the number of points. grid_lp_norm(t, e, 1) sums the same terms scaled by max |e_i|
/// (it serves every p) in plain floating point: the two differ by that sum's round-off, at most
/// about N ε relative for N points (2.8e-12 measured for 51,200 points; the examples print 7
/// digits). The uniform norm is the same maximum, exactly.
class streaming_grid_norms {
 public:
  /// Adds e_i at t_i: t strictly increasing, both finite.
  /// @throws nsts::invalid_argument naming t[i] or `name`[i] (with the value).
  void add(double t, double e, const char* name = "e") {
    const std::size_t i = count_;
    if (!std::isfinite(t)) detail::reject(detail::indexed_name("t", i), t, "must be finite");
    if (i > 0 && !(t > last_t_)) {
      detail::reject(detail::indexed_name("t", i), t,
                     "must be > " + detail::indexed_name("t", i - 1) + " = " +
                         detail::format_value(last_t_));
    }
    if (!std::isfinite(e)) detail::reject(detail::indexed_name(name, i), e, "must be finite");
    const double magnitude = std::abs(e);
    if (i > 0) {
      last_h_ = t - last_t_;
      add_to_sum(last_h_ * last_abs_);
    }
    uniform_ = std::max(uniform_, magnitude);
    last_t_ = t;
    last_abs_ = magnitude;
    ++count_;
  }

  /// Values received.
  std::size_t size() const noexcept { return count_; }
  /// ‖e‖₁ = Σ h_i |e_i| (needs 2 values at least).
  double l1() const {
    detail::require(count_ >= 2, "t.size()", static_cast<double>(count_),
                    "the grid needs at least 2 points");
    streaming_grid_norms last = *this;
    last.add_to_sum(last_h_ * last_abs_);
    return last.l1_ + last.l1_error_;
  }
  /// ‖e‖_∞ = max |e_i| (needs 1 value at least).
  double uniform() const {
    detail::require(count_ >= 1, "e.size()", 0.0, "the grid function needs at least 1 value");
    return uniform_;
  }

 private:
  // l1_ + l1_error_ is the sum, l1_error_ the rounding errors of the additions (Neumaier).
  void add_to_sum(double x) {
    const double s = l1_ + x;
    if (!std::isfinite(s)) {  // the norm overflows: +∞ (the compensation would make it NaN)
      l1_ = s;
      l1_error_ = 0.0;
      return;
    }
    l1_error_ += std::abs(l1_) >= std::abs(x) ? (l1_ - s) + x : (x - s) + l1_;
    l1_ = s;
  }

  std::size_t count_ = 0;
  double last_t_ = 0.0;
  double last_abs_ = 0.0;
  double last_h_ = 0.0;
  double l1_ = 0.0;
  double l1_error_ = 0.0;
  double uniform_ = 0.0;
};

namespace detail {

// q(t) of an exact solution, by reference (a sampled_graph callable).
template <class Exact>
struct exact_position {
  const Exact* exact;
  double operator()(double t) const { return exact->q(t); }
};

}  // namespace detail

/// measure_errors (solution_errors.hpp) computed on the fly: add(t_i, q_i, v_i) for each point
/// of the trajectory as it is computed (an integrate loop's observer can call it), then
/// finish(). Memory does not grow with the number of points (the Hausdorff distance's windows
/// are bounded, see streaming_hausdorff), where measure_errors holds the trajectory and the
/// sampled exact graph (about 8 sampled points per step at spacing h/8).
///
/// Values: those of measure_errors(t, q, v, exact, sample_spacing) on the same points: the
/// uniform norms exactly, the L1 norms to round-off (streaming_grid_norms: about N ε relative at
/// most, that of measure_errors' plain sum), the Hausdorff
/// distance exactly when the graphs are within one chunk (65,536 segments each by default),
/// else to within its tolerance (streaming_hausdorff, which also reports the rare cases of a
/// value that is only an upper bound: hausdorff_exact()).
///
/// @tparam Exact provides q(t), v_plus(t) and impact_times() (the scenes' exact solutions).
template <class Exact>
class streaming_solution_errors {
 public:
  /// `exact` must outlive this object. `sample_spacing` as for measure_errors.
  /// @throws nsts::invalid_argument naming sample_spacing, or a parameter of `p`.
  streaming_solution_errors(const Exact& exact, double sample_spacing,
                            const streaming_hausdorff_parameters& p = {})
      : exact_(&exact),
        hausdorff_(detail::exact_position<Exact>{&exact}, detail::exact_position<Exact>{&exact},
                   checked_breakpoints(exact, sample_spacing), sample_spacing, p) {}

  /// Adds the point (t, q, v) of the trajectory: t strictly increasing, all finite.
  /// @throws nsts::invalid_argument naming t[i], q[i] or v[i], or the error e_q[i], e_v[i]
  ///   when the exact solution's value makes it non-finite.
  void add(double t, double q, double v) {
    const std::size_t i = q_errors_.size();
    if (!std::isfinite(q)) detail::reject(detail::indexed_name("q", i), q, "must be finite");
    if (!std::isfinite(v)) detail::reject(detail::indexed_name("v", i), v, "must be finite");
    q_errors_.add(t, q - exact_->q(t), "e_q");
    v_errors_.add(t, v - exact_->v_plus(t), "e_v");
    hausdorff_.add(t, q);
  }

  /// Points added.
  std::size_t size() const noexcept { return q_errors_.size(); }

  /// The errors of the points added (at least 2).
  /// @throws nsts::invalid_argument naming t.size() when fewer than 2 points were added.
  solution_errors finish() {
    detail::require(size() >= 2, "t.size()", static_cast<double>(size()), "must be >= 2");
    solution_errors e;
    e.q_L1 = q_errors_.l1();
    e.q_uniform = q_errors_.uniform();
    e.v_L1 = v_errors_.l1();
    e.v_uniform = v_errors_.uniform();
    e.q_hausdorff = hausdorff_.finish();
    return e;
  }

  /// Whether the Hausdorff distance is exact (see streaming_hausdorff::exact()); when not,
  /// finish()'s q_hausdorff is an upper bound and this a lower bound.
  bool hausdorff_exact() const noexcept { return hausdorff_.exact(); }
  double hausdorff_lower_bound() const noexcept { return hausdorff_.lower_bound(); }
  /// The Hausdorff measurement itself (memory and chunk counters).
  const streaming_hausdorff<detail::exact_position<Exact>, detail::exact_position<Exact>>&
  hausdorff() const noexcept {
    return hausdorff_;
  }

 private:
  static std::vector<double> checked_breakpoints(const Exact& exact, double sample_spacing) {
    detail::require_positive("sample_spacing", sample_spacing);
    return exact.impact_times();
  }

  const Exact* exact_;
  streaming_grid_norms q_errors_;
  streaming_grid_norms v_errors_;
  streaming_hausdorff<detail::exact_position<Exact>, detail::exact_position<Exact>> hausdorff_;
};

}  // namespace nsts
