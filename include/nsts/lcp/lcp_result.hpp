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

}  // namespace detail

/// lcp_residual with caller-provided work vectors `w` and `s` (plain vectors, resized to n: no
/// allocation once they have that size; or views of size n, e.g. Eigen::Map on a workspace). The residual of a backend's answer is then free of
/// temporaries for run-time sizes: w = Wz + q by a matrix-vector product, s = |W||z| column by
/// column for dense W (|W| is not formed), by a lazy product for sparse W.
template <class MatW, class VecQ, class VecZ, class VecWork>
lcp_residual_value lcp_residual(const MatW& W, const Eigen::MatrixBase<VecQ>& q,
                                const Eigen::MatrixBase<VecZ>& z, VecWork& w, VecWork& s) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lcp_residual_value r;
  const Eigen::Index n = q.size();
  if (z.size() != n) {
    r.absolute = r.scaled = inf;
    return r;
  }
  w.resize(n);
  w.noalias() = W * z;
  w += q;
  if constexpr (detail::has_abs_product<MatW, VecZ>::value) {
    s = W.abs_product(z);
  } else if constexpr (std::is_same_v<typename MatW::StorageKind, Eigen::Sparse>) {
    s.resize(n);
    s.noalias() = W.cwiseAbs() * z.cwiseAbs();
  } else {
    s.resize(n);
    s.setZero();
    for (Eigen::Index j = 0; j < n; ++j) s += W.col(j).cwiseAbs() * std::abs(z.coeff(j));
  }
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

/// The residual every backend and every test uses, for dense or sparse `W` (any Eigen matrix
/// type with a matrix–vector product and cwiseAbs, or an operator with `operator*` and
/// `abs_product`). NaN in `z` or `w` gives an infinite residual, so a NaN solution can never
/// pass a tolerance check.
/// Its work vectors are of q's size class (on the stack for compile-time bounds).
template <class MatW, class VecQ, class VecZ>
lcp_residual_value lcp_residual(const MatW& W, const Eigen::MatrixBase<VecQ>& q,
                                const Eigen::MatrixBase<VecZ>& z) {
  using vec = Eigen::Matrix<double, VecQ::RowsAtCompileTime, 1, 0, VecQ::MaxRowsAtCompileTime, 1>;
  vec w, s;
  return lcp_residual(W, q, z, w, s);
}

}  // namespace nsts
