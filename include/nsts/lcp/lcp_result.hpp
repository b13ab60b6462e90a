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

/// Outcome of an LCP solve. Only `solved` is a success (lcp_report::ok); every backend decides
/// it by the one acceptance rule of lcp_residual_value::within, and maps a terminal candidate
/// that misses it by lcp_classify.
enum class lcp_status {
  /// z passes the acceptance rule: finite, data-relative and componentwise natural-map
  /// residuals both within the tolerance (lcp_residual_value::within).
  solved,
  /// z is finite and satisfies complementarity to the tolerance against its own size (the
  /// componentwise residual `scaled` is within it) but not against the data (`relative` is not):
  /// either W is so ill-conditioned that the solution is huge against q and round-off in
  /// w = W z + q exceeds tolerance · ‖q‖∞, or the problem has no solution and the backend's
  /// iterate diverges. Not a success; z is the candidate.
  roundoff_limited,
  /// the iteration, pivot or factorization cap was reached before the tolerance
  iteration_limit,
  /// Lemke's method ended on a secondary ray (lemke_lcp.hpp). What that proves depends on the
  /// matrix class: for a copositive-plus W (positive semidefinite W included, symmetric or not)
  /// the problem has no solution; a P-matrix never reaches a ray in exact arithmetic (a nearly
  /// singular one can, through the pivot tolerance: a numerical ray, no proof); for any other W
  /// it proves nothing — a solution may exist (W = [[0, 1], [1, 0]], q = (−1, −1) has
  /// z = (1, 1)).
  ray_termination,
  /// the backend proved or found that there is no solution: the enumeration of every
  /// complementary basis was exhausted, a scalar W ≤ 0 with q < 0, Newton stalled at a point that
  /// is not a solution (newton_lcp.hpp says what that means per matrix class)
  no_solution,
  /// the backend does not handle this size or matrix class
  not_applicable,
  /// non-finite or mis-sized data, or a tunable outside its documented range (a tolerance that is
  /// NaN, negative or ≥ 1 in every backend)
  bad_input,
};

/// Human-readable name of an LCP status.
constexpr const char* to_string(lcp_status s) noexcept {
  switch (s) {
    case lcp_status::solved: return "solved";
    case lcp_status::roundoff_limited: return "roundoff_limited";
    case lcp_status::iteration_limit: return "iteration_limit";
    case lcp_status::ray_termination: return "ray_termination";
    case lcp_status::no_solution: return "no_solution";
    case lcp_status::not_applicable: return "not_applicable";
    case lcp_status::bad_input: return "bad_input";
  }
  return "unknown";
}

/// Natural-map residual of a candidate `z`: `r = min(z, W z + q)` componentwise (equal to
/// `z − max(0, z − w)`), in the max-norm, in three measures. Acceptance (within) asks for two
/// of them at once, for two different reasons:
///
/// - `relative` = ‖r‖∞ / ‖q‖∞ (‖q‖∞ replaced by 1 when q = 0 exactly: then z = 0 solves and the
///   tolerance is absolute) measures r against the data. It is what rules out a diverging
///   iterate: on a problem without a solution some wᵢ stays negative in absolute terms whatever
///   z does. E.g. with a Farkas vector e ≥ 0, e ≠ 0, Wᵀe = 0, eᵀq < 0 (an infeasible positive
///   semidefinite problem), eᵀw = eᵀq for every z, so some wᵢ ≤ eᵀq / ‖e‖₁ and, since
///   |min(zᵢ, wᵢ)| ≥ −wᵢ when wᵢ < 0, relative ≥ −eᵀq / (‖e‖₁ ‖q‖∞) for every z.
/// - `scaled` = maxᵢ |rᵢ| / sᵢ, sᵢ = |qᵢ| + Σⱼ |Wᵢⱼ| |zⱼ| (0 where rᵢ = 0), the componentwise
///   measure, is what resolves every contact at its own scale: a contact creeping at 1e-11 next
///   to one hitting at 1 is resolved as accurately as the other. (A test against ‖q‖∞ alone,
///   like dividing by max(1, ‖q‖∞), accepts z = 0 for any component below tolerance · ‖q‖∞ — it
///   let the critical windows of RK–Moreau drop impulses of 1e-11 and never close an
///   accumulation.) Alone it is not enough: sᵢ grows with |z|, so a diverging z (z ≈ 1e15 on an
///   infeasible problem with min(z, w) = −3.8) looks converged.
///
/// Both are positively homogeneous of degree 0 in (q, z) (the LCP scales z with q), so a
/// tolerance means the same at every scale of the data.
struct lcp_residual_value {
  double absolute = 0.0;  ///< ‖min(z, w)‖∞; infinite when z or w has a non-finite entry
  /// max_i |r_i| / s_i with s_i = |q_i| + Σ_j |W_ij| |z_j| (0 where r_i = 0): the componentwise
  /// relative residual (see the struct comment).
  double scaled = 0.0;
  /// absolute / ‖q‖∞ (absolute itself when q = 0 exactly): the data-relative residual.
  double relative = 0.0;

  /// The acceptance rule of every backend: z and w finite, relative ≤ tol and scaled ≤ tol.
  /// False for a NaN tolerance and for any non-finite z or w (every measure is then infinite).
  constexpr bool within(double tol) const noexcept { return relative <= tol && scaled <= tol; }
  /// The smallest tolerance z passes at: max(relative, scaled) (within(t) ⇔ tolerance_needed()
  /// ≤ t). What backends compare candidates by.
  constexpr double tolerance_needed() const noexcept {
    return relative < scaled ? scaled : relative;
  }
};

/// The status of a backend's terminal candidate under the shared rule: `solved` when it passes
/// (lcp_residual_value::within), `roundoff_limited` when it is finite and only the
/// data-relative measure fails, otherwise the backend's own `failure` status (iteration_limit,
/// ray_termination, no_solution, ...).
constexpr lcp_status lcp_classify(const lcp_residual_value& r, double tolerance,
                                  lcp_status failure) noexcept {
  if (r.within(tolerance)) return lcp_status::solved;
  if (r.absolute < std::numeric_limits<double>::infinity() && r.scaled <= tolerance) {
    return lcp_status::roundoff_limited;
  }
  return failure;
}

/// Whether a backend's `tolerance` is valid: 0 ≤ tolerance < 1 (not NaN). A tolerance of 1 or
/// more would accept z = 0 on a problem without a solution (r = min(0, q) has relative and
/// componentwise residual at most 1), so every backend reports it as `bad_input`.
constexpr bool lcp_tolerance_valid(double tolerance) noexcept {
  return tolerance >= 0.0 && tolerance < 1.0;
}

/// What a backend reports besides `z`: status, iterations (or pivots, or bases tried) and the
/// shared natural-map residual of the returned `z` (lcp_residual): `residual` the data-relative
/// one (`relative`) that `solved` is tested against together with `residual_scaled` (the
/// componentwise `scaled`).
struct lcp_report {
  lcp_status status = lcp_status::solved;
  int iterations = 0;
  double residual = 0.0;         ///< lcp_residual_value::relative of the returned z
  double residual_scaled = 0.0;  ///< lcp_residual_value::scaled of the returned z
  bool ok() const noexcept { return status == lcp_status::solved; }
  /// Records the residual of the returned z.
  void set_residual(const lcp_residual_value& r) noexcept {
    residual = r.relative;
    residual_scaled = r.scaled;
  }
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
/// allocation once they have that size; or views of size n, e.g. Eigen::Map on a workspace).
/// The residual of a backend's answer is then free of temporaries for run-time sizes:
/// w = Wz + q by a matrix-vector product, s = |W||z| column by column for dense W (|W| is not
/// formed), by a lazy product for sparse W.
template <class MatW, class VecQ, class VecZ, class VecWork>
lcp_residual_value lcp_residual(const MatW& W, const Eigen::MatrixBase<VecQ>& q,
                                const Eigen::MatrixBase<VecZ>& z, VecWork& w, VecWork& s) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lcp_residual_value r;
  const Eigen::Index n = q.size();
  if (z.size() != n) {
    r.absolute = r.scaled = r.relative = inf;
    return r;
  }
  constexpr int max_n = VecQ::MaxRowsAtCompileTime;
  w.resize(n);
  s.resize(n);
  if constexpr (detail::has_abs_product<MatW, VecZ>::value) {
    w.noalias() = W * z;
    w += q;
    s = W.abs_product(z);
  } else if constexpr (std::is_same_v<typename MatW::StorageKind, Eigen::Sparse>) {
    w.noalias() = W * z;
    w += q;
    s.noalias() = W.cwiseAbs() * z.cwiseAbs();
  } else if constexpr (max_n != Eigen::Dynamic && max_n <= 4) {
    // A few contacts: w and s in one pass of scalar loops (the Eigen expressions below cost
    // more than the arithmetic at these sizes).
    for (Eigen::Index i = 0; i < n; ++i) {
      double wi = 0.0, si = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double wij = W.coeff(i, j), zj = z.coeff(j);
        wi += wij * zj;
        si += std::abs(wij) * std::abs(zj);
      }
      w.coeffRef(i) = wi + q.coeff(i);
      s.coeffRef(i) = si;
    }
  } else {
    w.noalias() = W * z;
    w += q;
    s.setZero();
    for (Eigen::Index j = 0; j < n; ++j) s += W.col(j).cwiseAbs() * std::abs(z.coeff(j));
  }
  double data_scale = 0.0;  // ‖q‖∞
  for (Eigen::Index i = 0; i < n; ++i) {
    data_scale = std::max(data_scale, std::abs(q.coeff(i)));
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
  // q = 0 exactly: z = 0 solves and the tolerance is absolute. (q is finite in every backend's
  // call; a non-finite q gives a non-finite w, hence infinite measures, anyway.)
  r.relative = !(r.absolute < inf) ? inf
               : r.absolute == 0.0  ? 0.0
                                    : r.absolute / (data_scale > 0.0 ? data_scale : 1.0);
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
