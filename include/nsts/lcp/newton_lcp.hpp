#pragma once
/// @file
/// Semismooth Newton method on the Fischer–Burmeister reformulation of the LCP, globalized by an
/// Armijo line search on its merit function with a gradient-step fallback.
///
///     find z:  w = W z + q,   0 ≤ z ⊥ w ≥ 0

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts {
namespace detail {

/// Fischer–Burmeister function φ(a, b) = a + b − √(a² + b²), evaluated without cancellation
/// (for a + b > 0 as 2ab / (a + b + √(a² + b²))) and without overflow of a² + b² (hypot).
inline double fischer_burmeister(double a, double b) noexcept {
  const double r = std::hypot(a, b);
  const double s = a + b;
  if (s > 0.0) return 2.0 * (a / (s + r)) * b;
  return s - r;
}

}  // namespace detail

/// Semismooth Newton method for `w = W z + q, 0 ≤ z ⊥ w ≥ 0` (De Luca, Facchinei & Kanzow,
/// Math. Programming 75, 1996), on the Fischer–Burmeister equation
///
///     Φ(z)_i = φ(z_i, w_i) = z_i + w_i − √(z_i² + w_i²) = 0,     ψ(z) = ½ ‖Φ(z)‖²,
///
/// (Φ(z) = 0 ⇔ z solves the LCP; ψ is continuously differentiable with ∇ψ = Hᵀ Φ for any H in
/// the generalized Jacobian). Iteration k:
/// 1. H = D_a + D_b W, (D_a)_ii = 1 − z_i / r_i, (D_b)_ii = 1 − w_i / r_i, r_i = √(z_i² + w_i²).
///    At a kink (z_i = w_i = 0, index set β) the choice of De Luca–Facchinei–Kanzow: with y the
///    0/1 indicator of β, (D_a)_ii = 1 − 1/ρ_i, (D_b)_ii = 1 − (W y)_i/ρ_i, ρ_i = √(1 + (W y)_i²):
///    the limit of the Jacobians along z + t y, t → 0⁺, hence an element of the B-subdifferential
///    ∂_B Φ(z).
/// 2. Newton direction: H d = −Φ (partial-pivoting LU; a singular H gives a non-finite d, which
///    is rejected). Accepted when finite and a sufficient descent direction,
///    ∇ψᵀ d ≤ −descent_rho ‖d‖^descent_p (DFK's test).
/// 3. Armijo backtracking: the largest t = backtrack_factor^m, m < max_backtracks, with
///    ψ(z + t d) ≤ ψ(z) + armijo_sigma · t ∇ψᵀ d (a non-finite trial ψ is rejected).
/// 4. If the Newton direction fails the test or the line search, a Levenberg–Marquardt
///    direction (HᵀH + μI) d = −∇ψ, μ = ‖Φ‖ (Cholesky), under the same test and search; if
///    that fails too, the gradient direction d = −∇ψ (DFK's fallback). The Levenberg–Marquardt
///    step is an addition to DFK's scheme: with a singular W (redundant contacts) H is nearly
///    singular near the solution set, the Newton step is huge along its null space and fails
///    the test, and gradient steps crawl; DFK's global argument carries over, since the
///    direction's equation bounds ‖∇ψ‖ by (‖H‖² + μ)‖d‖.
/// Stops when the iterate — or its projection max(z, 0), preferred when it is as good — passes
/// the shared acceptance rule (lcp_residual_value::within: the data-relative and the
/// componentwise natural-map residuals both within `tolerance`); iterates are compared by
/// lcp_residual_value::tolerance_needed.
///
/// **Start.** When q ≥ 0, z = 0 is a solution and is returned at once (0 iterations, any W).
/// Otherwise from the warm start `z` when it has size n and is finite, else from 0.
///
/// **Guarantees** (theory for the linear map z ↦ W z + q, which makes Φ strongly semismooth;
/// exact arithmetic and unlimited backtracking assumed):
/// - Every accumulation point of the iterates is a stationary point of ψ (DFK 1996).
/// - When W is a P₀-matrix (this includes positive semidefinite and P-matrices), every
///   stationary point of ψ solves the LCP (Facchinei & Soares, SIAM J. Optim. 7, 1997); the
///   iterates may still have no accumulation point (unbounded, e.g. when there is no solution).
/// - When W is a P-matrix (e.g. positive definite, symmetric or not), the level sets of ψ are
///   bounded, so the iterates converge to the unique solution, which is R-regular.
/// - For any W: if an accumulation point is an R-regular solution (e.g. a nondegenerate
///   solution with W_αα nonsingular on its support α), the whole sequence converges to it,
///   eventually with full Newton steps, quadratically (DFK 1996). Otherwise no global promise.
/// The method never returns NaN: every division is guarded, trial points with non-finite merit
/// are rejected, and the answer is the best finite iterate seen (smallest
/// lcp_residual_value::tolerance_needed).
///
/// **Failure reporting** (never thrown; z = the best iterate unless stated):
/// - `bad_input` (z = 0): non-finite W or q, or tunables out of range (tolerance ∉ [0, 1) or
///   NaN, max_iterations < 0, armijo_sigma ∉ (0, ½), backtrack_factor ∉ (0, 1),
///   max_backtracks < 1, descent_rho ≤ 0 or not finite, descent_p ≤ 2 or not finite).
/// - `not_applicable` (z = 0): W not n × n, or n above MaxN.
/// - `roundoff_limited`: the best iterate meets the componentwise measure but not the
///   data-relative one (an iterate running off to infinity on a problem without a solution, or
///   a solution so large against q that round-off in w exceeds tolerance · ‖q‖∞).
/// - `iteration_limit`: `max_iterations` Newton iterations without reaching the tolerance.
/// - `no_solution`: the method stalled — ∇ψ = 0, or no step along either direction decreases ψ
///   — at a point that is not a solution: it found no solution. For a P₀-matrix an exactly
///   stationary point would be a solution, so this is then a sign of infeasibility or of a
///   tolerance below the round-off floor, not a proof.
///
/// `iterations` counts iterations (accepted steps: Newton, Levenberg–Marquardt or gradient).
/// Cost per iteration: one n × n LU (O(n³)), one Cholesky more when the Newton step is
/// rejected, plus a mat-vec per trial step; meant for a few hundred unknowns at most (n = 1000:
/// about 0.1 s per iteration).
///
/// @tparam MaxN compile-time bound on n (`nsts::dynamic` for none); with a fixed bound the
///   Newton matrix, its LU and every work vector have fixed capacity and the solve never
///   allocates.
template <int MaxN = dynamic>
struct newton_lcp {
  /// Largest problem this backend accepts (`nsts::dynamic`: any).
  static constexpr int max_size = MaxN;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-10;
  /// Cap on the number of Newton iterations.
  int max_iterations = 100;
  /// Armijo sufficient-decrease constant σ ∈ (0, ½).
  double armijo_sigma = 1e-4;
  /// Backtracking factor β ∈ (0, 1): trial steps 1, β, β², …
  double backtrack_factor = 0.5;
  /// Largest number of trial steps per direction.
  int max_backtracks = 60;
  /// Sufficient-descent test of the Newton direction: ∇ψᵀ d ≤ −descent_rho ‖d‖^descent_p.
  double descent_rho = 1e-8;
  /// Exponent of the sufficient-descent test (> 2, as DFK require).
  double descent_p = 2.1;

  /// Solves `w = W z + q, 0 ≤ z ⊥ w ≥ 0`. On entry `z` may hold a warm start (size n) or be
  /// empty; on exit it holds the answer (size n, finite) whatever the status.
  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    using vec = bounded_vector<MaxN>;
    using mat = bounded_matrix<MaxN>;
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (W.rows() != n || W.cols() != n || (MaxN != dynamic && n > MaxN)) {
      rep.status = lcp_status::not_applicable;
      zero_if_fits(z, n);
      return rep;
    }
    if (!tunables_valid() || !W.allFinite() || !q.allFinite()) {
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

    vec x(n), w(n), phi(n), g(n), d(n), xt(n), wt(n), phit(n), best(n), proj(n), da(n), db(n);
    mat H(n, n);
    Eigen::PartialPivLU<mat> lu(n);
    mat HtH(n, n);
    Eigen::LLT<mat> llt(n);

    // Merit of a point: w = W x + q, Φ, and ψ (infinite when anything overflows).
    const auto merit = [&](const vec& xx, vec& ww, vec& pp) {
      ww.noalias() = W * xx;
      ww += q;
      for (Eigen::Index i = 0; i < n; ++i) pp(i) = detail::fischer_burmeister(xx(i), ww(i));
      const double s = 0.5 * pp.squaredNorm();
      return std::isfinite(s) ? s : Eigen::NumTraits<double>::infinity();
    };

    if (z.size() == n && z.allFinite()) {
      x = z;
    } else {
      x.setZero();
    }
    double psi = merit(x, w, phi);
    if (!std::isfinite(psi)) {  // a wild warm start: start from 0 instead (ψ(0) is finite)
      x.setZero();
      psi = merit(x, w, phi);
    }

    best = x;
    double best_res = Eigen::NumTraits<double>::infinity();
    // Keeps the better of x and max(x, 0) when it beats the best so far.
    const auto record = [&]() {
      proj = x.cwiseMax(0.0);
      const double rp = lcp_residual(W, q, proj).tolerance_needed();
      const double rx = lcp_residual(W, q, x).tolerance_needed();
      if (rp <= rx && rp < best_res) {
        best_res = rp;
        best = proj;
      } else if (rx < best_res) {
        best_res = rx;
        best = x;
      }
    };
    record();

    // Armijo backtracking along d from x; on success x, w, Φ, ψ move to the accepted point.
    const auto line_search = [&](const vec& dir, double slope) {
      double t = 1.0;
      for (int m = 0; m < max_backtracks; ++m, t *= backtrack_factor) {
        xt = x + t * dir;
        const double psit = merit(xt, wt, phit);
        if (psit <= psi + armijo_sigma * t * slope) {
          x.swap(xt);
          w.swap(wt);
          phi.swap(phit);
          psi = psit;
          return true;
        }
      }
      return false;
    };

    bool stalled = false;
    while (!(best_res <= tolerance) && rep.iterations < max_iterations) {
      jacobian(W, x, w, H, da, db, g);
      g.noalias() = H.transpose() * phi;  // ∇ψ
      if (!g.allFinite() || g.squaredNorm() == 0.0) {
        stalled = true;
        break;
      }
      lu.compute(H);
      d = lu.solve(-phi);
      double slope = g.dot(d);
      const bool newton_ok = d.allFinite() && std::isfinite(slope) &&
                             slope <= -descent_rho * std::pow(d.norm(), descent_p);
      bool moved = newton_ok && line_search(d, slope);
      if (!moved) {
        // Levenberg–Marquardt, (HᵀH + μI) d = −∇ψ with μ = ‖Φ‖: bounded where H is (nearly)
        // singular, as with redundant contacts, where the Newton step blows up along the null
        // space and fails the descent test.
        HtH.noalias() = H.transpose() * H;
        HtH.diagonal().array() += phi.norm();
        llt.compute(HtH);
        d = llt.solve(-g);
        slope = g.dot(d);
        const bool lm_ok = llt.info() == Eigen::Success && d.allFinite() && std::isfinite(slope) &&
                           slope <= -descent_rho * std::pow(d.norm(), descent_p);
        moved = lm_ok && line_search(d, slope);
      }
      if (!moved) {
        d = -g;
        slope = -g.squaredNorm();
        moved = std::isfinite(slope) && line_search(d, slope);
      }
      if (!moved) {
        stalled = true;
        break;
      }
      ++rep.iterations;
      record();
    }

    z.derived() = best;
    const lcp_residual_value r = lcp_residual(W, q, z);
    rep.set_residual(r);
    rep.status = lcp_classify(r, tolerance,
                              stalled ? lcp_status::no_solution : lcp_status::iteration_limit);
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

  bool tunables_valid() const noexcept {
    return lcp_tolerance_valid(tolerance) && max_iterations >= 0 && armijo_sigma > 0.0 &&
           armijo_sigma < 0.5 && backtrack_factor > 0.0 && backtrack_factor < 1.0 &&
           max_backtracks >= 1 &&
           descent_rho > 0.0 && std::isfinite(descent_rho) && descent_p > 2.0 &&
           std::isfinite(descent_p);
  }

  /// The element H = D_a + D_b W of ∂_B Φ(x) described in the class comment. `y` is scratch.
  template <class MatW, class Vec, class Mat>
  static void jacobian(const Eigen::MatrixBase<MatW>& W, const Vec& x, const Vec& w, Mat& H,
                       Vec& da, Vec& db, Vec& y) {
    const Eigen::Index n = x.size();
    bool kink = false;
    y.setZero(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double r = std::hypot(x(i), w(i));
      if (r > 0.0) {
        da(i) = 1.0 - x(i) / r;
        db(i) = 1.0 - w(i) / r;
      } else {
        y(i) = 1.0;
        kink = true;
      }
    }
    if (kink) {
      const Vec wy = W * y;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (y(i) == 0.0) continue;
        const double rho = std::hypot(1.0, wy(i));  // ≥ 1
        da(i) = 1.0 - 1.0 / rho;
        db(i) = 1.0 - wy(i) / rho;
      }
    }
    H.noalias() = db.asDiagonal() * W;
    H.diagonal() += da;
  }
};

}  // namespace nsts
