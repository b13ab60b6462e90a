#pragma once
/// @file
/// Status and report shared by every LCP backend, and the one residual every backend and every
/// test measures solutions with.
///
/// The problem is always: find z with  w = W z + q,  0 ≤ z ⊥ w ≥ 0.

#include <algorithm>
#include <cmath>
#include <Eigen/Core>
#include <limits>
#include <type_traits>
#include <utility>

namespace nsts {

/// Outcome of an LCP solve.
enum class lcp_status {
  solved,           ///< natural-map residual within tolerance
  iteration_limit,  ///< iteration or pivot cap reached before the tolerance
  no_solution,      ///< the algorithm proved or found no solution (ray termination, exhausted)
  not_applicable,   ///< the backend does not handle this size or matrix class
  bad_input,        ///< non-finite or mis-sized data
};

/// Human-readable name of an LCP status.
constexpr const char* to_string(lcp_status s) noexcept {
  switch (s) {
    case lcp_status::solved: return "solved";
    case lcp_status::iteration_limit: return "iteration_limit";
    case lcp_status::no_solution: return "no_solution";
    case lcp_status::not_applicable: return "not_applicable";
    case lcp_status::bad_input: return "bad_input";
  }
  return "unknown";
}

/// What a backend reports besides `z`: status, iterations (or pivots, or bases tried) and the
/// scaled natural-map residual of the returned `z`.
struct lcp_report {
  lcp_status status = lcp_status::solved;
  int iterations = 0;
  double residual = 0.0;
  bool ok() const noexcept { return status == lcp_status::solved; }
};

/// Natural-map residual of a candidate `z`: `r = min(z, W z + q)` componentwise (equal to
/// `z − max(0, z − w)`), measured in the max-norm, absolutely and relative to each component's
/// own scale.
struct lcp_residual_value {
  double absolute = 0.0;  ///< ‖min(z, w)‖∞
  /// max_i |r_i| / s_i with s_i = |q_i| + Σ_j |W_ij| |z_j| (0 where r_i = 0): the
  /// componentwise relative residual. The LCP is positively homogeneous in q (z scales with q),
  /// so a test against it means the same for every scale of the data and every component: a
  /// contact creeping at 1e-11 next to one hitting at 1 is resolved as accurately as the other.
  /// (An absolute floor, such as dividing by max(1, ‖q‖∞), accepts z = 0 for any ‖q‖ below the
  /// tolerance — it let the critical windows of RK–Moreau drop impulses of 1e-11 and never
  /// close an accumulation.)
  double scaled = 0.0;
};

namespace detail {

template <class MatW, class VecZ, class = void>
struct has_abs_product : std::false_type {};
template <class MatW, class VecZ>
struct has_abs_product<
    MatW, VecZ,
    std::void_t<decltype(std::declval<const MatW&>().abs_product(std::declval<const VecZ&>()))>>
    : std::true_type {};

/// |W| |z| for a dense or sparse Eigen matrix, or an operator that provides `abs_product(z)`.
template <class MatW, class VecZ>
auto abs_product(const MatW& W, const VecZ& z) {
  if constexpr (has_abs_product<MatW, VecZ>::value) {
    return W.abs_product(z);
  } else {
    return (W.cwiseAbs() * z.cwiseAbs()).eval();
  }
}

}  // namespace detail

/// The residual every backend and every test uses, for dense or sparse `W` (any Eigen matrix
/// type with a matrix–vector product and cwiseAbs, or an operator with `operator*` and
/// `abs_product`). NaN in `z` or `w` gives an infinite residual, so a NaN solution can never
/// pass a tolerance check.
template <class MatW, class VecQ, class VecZ>
lcp_residual_value lcp_residual(const MatW& W, const Eigen::MatrixBase<VecQ>& q,
                                const Eigen::MatrixBase<VecZ>& z) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lcp_residual_value r;
  const Eigen::Index n = q.size();
  if (z.size() != n) {
    r.absolute = r.scaled = inf;
    return r;
  }
  using vec = Eigen::Matrix<double, VecQ::RowsAtCompileTime, 1, 0, VecQ::MaxRowsAtCompileTime, 1>;
  const vec w = W * z + q;
  const vec s = detail::abs_product(W, z);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ri = std::min(z.coeff(i), w.coeff(i));
    const bool finite = ri == ri && z.coeff(i) == z.coeff(i) && w.coeff(i) == w.coeff(i) &&
                        std::abs(w.coeff(i)) < inf;
    const double a = finite ? std::abs(ri) : inf;
    r.absolute = std::max(r.absolute, a);
    if (a == 0.0) continue;
    const double si = std::abs(q.coeff(i)) + s.coeff(i);
    // (a/si is NaN when both overflow: an infinite a is always an infinite residual)
    r.scaled = std::max(r.scaled, a < inf && si > 0.0 ? a / si : inf);
  }
  return r;
}

}  // namespace nsts
