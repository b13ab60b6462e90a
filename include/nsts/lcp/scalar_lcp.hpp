#pragma once
/// @file
/// Closed-form LCP backend for one contact.

#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/compiler.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts {

/// Closed form for `n = 1`: `z = max(0, −q)/W`.
///
/// Guaranteed for `W > 0` (the Delassus "matrix" of one contact with positive definite mass).
/// `W ≤ 0`: solved when `q ≥ 0` (z = 0); otherwise reported as `no_solution` with z = 0, which
/// is then a proof (w = W z + q ≤ q < 0 for every z ≥ 0: `W = −1, q = −1` has no solution,
/// `W = 0, q < 0` neither). `W > 0` so small that −q/W overflows is `no_solution` too (no finite
/// solution). Any `n ≠ 1` is `not_applicable`; a `tolerance` outside [0, 1) or non-finite W or
/// q is `bad_input` (z = 0). `solved` follows the shared acceptance rule (lcp_result.hpp), its
/// two measures written out for n = 1: |min(z, w)| / |q| (|min(z, w)| when q = 0) and
/// |min(z, w)| / (|q| + |W| z).
/// Models the LCP backend concept (see lcp_backend.hpp).
struct scalar_lcp {
  /// Largest problem this backend accepts (compile-time bound used to size active sets).
  static constexpr int max_size = 1;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-12;

  /// Solves `w = W z + q, 0 ≤ z ⊥ w ≥ 0`; `z` is resized to 1 and overwritten.
  template <class MatW, class VecQ, class VecZ>
  NSTS_INLINE lcp_report solve(const Eigen::MatrixBase<MatW>& W,
                               const Eigen::MatrixBase<VecQ>& q,
                               Eigen::MatrixBase<VecZ>& z) const {
    lcp_report rep;
    if (q.size() != 1 || W.rows() != 1 || W.cols() != 1) {
      rep.status = lcp_status::not_applicable;
      return rep;
    }
    z.derived().resize(1);
    const double w = W.coeff(0, 0), b = q.coeff(0);
    if (!(w == w) || !(b == b) || w - w != 0.0 || b - b != 0.0 ||  // NaN or infinite
        !lcp_tolerance_valid(tolerance)) {
      z.coeffRef(0) = 0.0;
      rep.status = lcp_status::bad_input;
      return rep;
    }
    rep.iterations = 1;
    if (b >= 0.0) {
      z.coeffRef(0) = 0.0;
    } else if (w > 0.0 && std::isfinite(-b / w)) {
      z.coeffRef(0) = -b / w;
    } else {  // W ≤ 0, or W so small that z would overflow: no finite solution
      z.coeffRef(0) = 0.0;
      rep.status = lcp_status::no_solution;
    }
    // For n = 1 the componentwise measure never exceeds the data-relative one (its denominator
    // |q| + |W| z is at least |q|), so the shared rule (lcp_residual_value::within) reduces to
    // relative ≤ tolerance; the componentwise measure tells roundoff_limited from the failure.
    rep.residual_scaled = residual(w, b, z.coeff(0));
    rep.residual = relative_residual(w, b, z.coeff(0));
    if (rep.status == lcp_status::solved && !(rep.residual <= tolerance)) {
      rep.status = rep.residual_scaled <= tolerance ? lcp_status::roundoff_limited
                                                    : lcp_status::no_solution;
    }
    return rep;
  }

 private:
  // lcp_residual(W, q, z).scaled and .relative for n = 1, written out (the generic one is a
  // loop over bounded vectors, not inlined: a fifth of a 1-DOF Moreau–Jean step). Two plain
  // functions returning a double each, not one returning lcp_residual_value: with the struct,
  // the inlined 1-DOF Moreau–Jean step took 6.5 ns instead of 4.2 (docs/performance.md).
  NSTS_INLINE static double residual(double W, double q, double z) noexcept {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double w = W * z + q;
    const double r = std::abs(std::min(z, w));
    if (!(std::abs(w) < inf) || !(r < inf)) return inf;
    if (r == 0.0) return 0.0;
    const double s = std::abs(q) + std::abs(W) * std::abs(z);
    return s > 0.0 ? r / s : inf;
  }
  // lcp_residual(W, q, z).relative for n = 1: |min(z, w)| / |q| (|min(z, w)| when q = 0).
  NSTS_INLINE static double relative_residual(double W, double q, double z) noexcept {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double w = W * z + q;
    const double r = std::abs(std::min(z, w));
    if (!(std::abs(w) < inf) || !(r < inf)) return inf;
    if (r == 0.0) return 0.0;
    return q != 0.0 ? r / std::abs(q) : r;
  }
};

}  // namespace nsts
