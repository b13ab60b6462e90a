#pragma once
/// @file
/// Projected Gauss–Seidel with over-relaxation (PSOR) for dense LCPs, and the sweep engine the
/// sparse variant (sparse_pgs_lcp.hpp) shares.
///
///     find z:  w = W z + q,   0 ≤ z ⊥ w ≥ 0
///
/// One sweep visits i = 1..n in order and sets  z_i ← max(0, z_i − ω w_i / W_ii), where w is
/// kept equal to `W z + q` for the current z by a column update `w += W(:, i) Δz_i` after each
/// change. A sweep therefore costs O(n) per changed component (O(n²) at most dense, O(nnz)
/// sparse), works for non-symmetric W with column access only, and gives the natural-map
/// residual of the iterate at the end of every sweep for O(n) more.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts {
namespace detail {

/// Parameters and bookkeeping of one PSOR run (shared by pgs_lcp and sparse_pgs_lcp).
struct psor_params {
  double omega;
  double tolerance;
  int max_iterations;
};

/// True when the tunables of a PSOR backend are valid: ω ∈ (0, 2), tolerance ∈ [0, 1)
/// (lcp_tolerance_valid; NaN fails both), max_iterations ≥ 0.
inline bool psor_params_valid(const psor_params& p) noexcept {
  return p.omega > 0.0 && p.omega < 2.0 && lcp_tolerance_valid(p.tolerance) &&
         p.max_iterations >= 0;
}

/// Max-norm of min(z_i, w_i) over the indices with `active(i)`, infinite when a term is not
/// finite. Uses the maintained `w`, so it is exact up to the drift of the column updates.
template <class VecZ, class VecW, class Active>
double psor_incremental_residual(const VecZ& z, const VecW& w, const Active& active) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (!active(i)) continue;
    const double ri = std::min(z.coeff(i), w.coeff(i));
    if (!std::isfinite(ri) || !std::isfinite(w.coeff(i))) {
      return Eigen::NumTraits<double>::infinity();
    }
    r = std::max(r, std::abs(ri));
  }
  return r;
}

/// The PSOR sweeps. On entry `z` (size n, ≥ 0, zero off the active set) is the start, `w` holds
/// `W z + q`, `inv_diag` the inverses of the (positive) diagonal entries, `scale` is
/// ‖q_A‖∞ (> 0: q_A ≱ 0 here), so that the prefilter below, ‖min(z, w)‖∞ ≤ tolerance · scale on
/// the maintained w, is the data-relative half of the shared rule. Callbacks:
/// `axpy(i, delta, w)` adds `delta · W(:, i)` to w; `refresh(z, w)` recomputes `w = W z + q`;
/// `confirm(z)` returns the shared residual (lcp_residual, an lcp_residual_value) of z from a
/// fresh w. Stops when `confirm(z)` passes the shared acceptance rule (within: both measures),
/// after `max_iterations` sweeps, or when a value overflows (divergence); `sweeps` is the number
/// of sweeps done. The caller takes the final status from the shared residual of z.
template <class VecZ, class VecW, class VecD, class Active, class Axpy, class Refresh,
          class Confirm>
void psor_sweeps(const psor_params& p, VecZ& z, VecW& w, const VecD& inv_diag, const Active& active,
                 double scale, Axpy&& axpy, Refresh&& refresh, Confirm&& confirm, int& sweeps) {
  // The column updates accumulate round-off in w: refresh it from scratch this often (one
  // mat-vec, the cost of one sweep at most).
  constexpr int refresh_interval = 64;
  const Eigen::Index n = z.size();
  const double threshold = p.tolerance * scale;
  sweeps = 0;
  while (sweeps < p.max_iterations) {
    bool diverged = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!active(i)) continue;
      const double wi = w.coeff(i);
      if (!std::isfinite(wi)) {
        diverged = true;
        break;
      }
      const double zi = z.coeff(i);
      double zn = zi - p.omega * wi * inv_diag.coeff(i);
      if (!std::isfinite(zn)) {
        diverged = true;
        break;
      }
      if (!(zn > 0.0)) zn = 0.0;
      const double delta = zn - zi;
      if (delta != 0.0) {
        z.coeffRef(i) = zn;
        axpy(i, delta, w);
      }
    }
    ++sweeps;
    // Overflow: the iteration diverges (W outside the guaranteed classes). Only finite values
    // were stored in z, but W z + q may overflow: the caller checks the shared residual.
    if (diverged) return;
    if (psor_incremental_residual(z, w, active) <= threshold) {
      if (confirm(z).within(p.tolerance)) return;
      refresh(z, w);  // the maintained w had drifted: start again from an exact one
    } else if (sweeps % refresh_interval == 0) {
      refresh(z, w);
    }
  }
}

/// Starting point of an iterative backend: the warm start `z` when it has size n and is finite,
/// projected onto z ≥ 0; otherwise zero.
template <class VecZ>
void projected_warm_start(Eigen::MatrixBase<VecZ>& z, Eigen::Index n) {
  if (z.size() == n && z.allFinite()) {
    z.derived() = z.derived().cwiseMax(0.0);
  } else {
    z.derived().setZero(n);
  }
}

}  // namespace detail

/// Projected successive over-relaxation (PSOR; projected Gauss–Seidel for ω = 1) on a dense
/// LCP `w = W z + q, 0 ≤ z ⊥ w ≥ 0`:
///
///     for i = 1..n:  z_i ← max(0, z_i − ω (W z + q)_i / W_ii)      (z updated in place)
///
/// **Start.** When q ≥ 0, z = 0 is a solution and is returned at once (0 sweeps, any W, even
/// with W_ii ≤ 0). Otherwise from the warm start `z` when it has size n and is finite
/// (projected onto z ≥ 0), else from z = 0.
///
/// **Stopping.** After every sweep the natural-map residual ‖min(z, w)‖∞ / ‖q‖∞ of the
/// iterate is read off the incrementally maintained `w = W z + q` (O(n), no mat-vec); when it is
/// within `tolerance` the shared acceptance rule (lcp_residual_value::within on a fresh mat-vec:
/// the data-relative measure again and the componentwise one, which may ask for more sweeps
/// when components of very different sizes coexist) confirms it, and the sweeps go on until it
/// does. The status is `solved` exactly when the returned z passes that rule at `tolerance`.
/// `iterations` counts sweeps.
///
/// **Guarantees** (W_ii > 0 required; ω ∈ (0, 2); references: Cottle, Pang & Stone, *The
/// Linear Complementarity Problem*, 1992, §5.2; Mangasarian, JOTA 22 (1977) 465–485; Luo &
/// Tseng, SIAM J. Control Optim. 29 (1991) 1037–1060, whose regular-splitting condition PSOR
/// meets: B − C = (2/ω − 1) D + L − Lᵀ is positive definite for D > 0 and ω ∈ (0, 2)):
/// - W symmetric positive definite: the iterates converge to the unique solution from any start.
/// - W symmetric positive semidefinite with positive diagonal and the LCP feasible (then it is
///   solvable): the iterates converge to a solution (Luo & Tseng) — e.g. singular Delassus
///   matrices of redundant contacts; convergence can be slow.
/// - W symmetric with positive diagonal: every accumulation point of the iterates solves the LCP
///   (Mangasarian); the iterates need not have one.
/// - W with positive diagonal and strictly diagonally dominant rows, ω ∈ (0, 1]: the sweep is a
///   contraction in the max-norm, hence converges to the unique solution.
/// Otherwise nothing is promised: the sweeps may cycle or diverge and end in `iteration_limit`.
/// In every case the returned z is finite and ≥ 0, `W z + q` is finite, and the status and
/// `residual` are those of the shared residual of the returned z.
///
/// **Tunables** (checked at each solve): ω ∈ (0, 2), `tolerance` ∈ [0, 1), `max_iterations` ≥ 0.
///
/// **Failure reporting** (never thrown):
/// - `bad_input` (z = 0): ω outside (0, 2) or NaN, tolerance outside [0, 1) or NaN,
///   max_iterations < 0, or non-finite W or q. (The tunables are public members; they are
///   checked at each solve, not on assignment.)
/// - `not_applicable` (z = 0): W not n × n, n above MaxN, or (q ≱ 0 and) W_ii ≤ 0 for some i (the
///   update divides by it; a Delassus matrix W = Gᵀ M⁻¹ G has W_ii = G_iᵀ M⁻¹ G_i > 0 unless
///   constraint i has a zero gradient).
/// - `roundoff_limited`: the last iterate (returned) meets the componentwise measure but not the
///   data-relative one: typically z drifting off to infinity on a problem without a solution
///   (W = [[1, −1], [−1, 1]], q = (−1, −1): z ≈ (2·10⁴, 2·10⁴) with w = (−2, 0) after 10⁴
///   sweeps, componentwise 5e-5, data-relative 2), or a
///   solution so large against q that round-off in w exceeds tolerance · ‖q‖∞.
/// - `iteration_limit`: `max_iterations` sweeps without reaching the tolerance (z = the last
///   iterate); also when the iteration diverges: an overflow stops it early, and z = 0 is
///   returned when `W z + q` of the last iterate is no longer finite (so `w` stays finite).
///
/// @tparam MaxN compile-time bound on n (`nsts::dynamic` for none); with a fixed bound and
///   fixed-capacity arguments the solve never allocates.
template <int MaxN = dynamic>
struct pgs_lcp {
  /// Largest problem this backend accepts (`nsts::dynamic`: any).
  static constexpr int max_size = MaxN;
  /// Relaxation factor ω ∈ (0, 2): 1 is Gauss–Seidel, above 1 over-relaxation.
  double omega = 1.0;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-10;
  /// Cap on the number of sweeps.
  int max_iterations = 10000;

  /// Solves `w = W z + q, 0 ≤ z ⊥ w ≥ 0`. On entry `z` may hold a warm start (size n) or be
  /// empty; on exit it holds the answer (size n, finite, ≥ 0) whatever the status.
  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (W.rows() != n || W.cols() != n || (MaxN != dynamic && n > MaxN)) {
      rep.status = lcp_status::not_applicable;
      zero_if_fits(z, n);
      return rep;
    }
    const detail::psor_params p{omega, tolerance, max_iterations};
    if (!detail::psor_params_valid(p) || !W.allFinite() || !q.allFinite()) {
      z.derived().setZero(n);
      rep.status = lcp_status::bad_input;
      rep.set_residual(lcp_residual(W, q, z));
      return rep;
    }
    if (n == 0 || q.minCoeff() >= 0.0) {  // z = 0 solves (w = q ≥ 0), whatever W
      z.derived().setZero(n);
      rep.set_residual(lcp_residual(W, q, z));
      return rep;
    }
    bounded_vector<MaxN> inv_diag(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = W.coeff(i, i);
      if (!(d > 0.0)) {
        z.derived().setZero(n);
        rep.status = lcp_status::not_applicable;
        rep.set_residual(lcp_residual(W, q, z));
        return rep;
      }
      inv_diag(i) = 1.0 / d;
    }
    detail::projected_warm_start(z, n);
    bounded_vector<MaxN> w(n);
    const auto refresh = [&](const auto& zz, auto& ww) {
      ww.noalias() = W * zz;
      ww += q;
    };
    refresh(z, w);
    const auto all = [](Eigen::Index) { return true; };
    const auto axpy = [&](Eigen::Index i, double delta, auto& ww) { ww += delta * W.col(i); };
    const auto confirm = [&](const auto& zz) { return lcp_residual(W, q, zz); };
    const double scale = q.cwiseAbs().maxCoeff();
    detail::psor_sweeps(p, z, w, inv_diag, all, scale, axpy, refresh, confirm, rep.iterations);
    lcp_residual_value r = lcp_residual(W, q, z);
    if (!(r.absolute < Eigen::NumTraits<double>::infinity())) {
      z.derived().setZero(n);  // diverged until W z + q overflows: give back z = 0
      r = lcp_residual(W, q, z);
    }
    rep.set_residual(r);
    rep.status = lcp_classify(r, tolerance, lcp_status::iteration_limit);
    return rep;
  }

 private:
  // z = 0 of size n when z's type can hold n entries (else z is a fixed-capacity vector too
  // small for this problem and is left as it is).
  template <class VecZ>
  static void zero_if_fits(Eigen::MatrixBase<VecZ>& z, Eigen::Index n) {
    constexpr int rows = VecZ::RowsAtCompileTime, max_rows = VecZ::MaxRowsAtCompileTime;
    if ((rows == Eigen::Dynamic && (max_rows == Eigen::Dynamic || n <= max_rows)) || rows == n) {
      z.derived().setZero(n);
    }
  }
};

}  // namespace nsts
