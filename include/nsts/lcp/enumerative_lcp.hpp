#pragma once
/// @file
/// Exact LCP backend by enumeration of complementary bases, for a few contacts.

#include <cmath>
#include <cstdint>
#include <Eigen/Core>
#include <Eigen/LU>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts {

/// Enumeration of the `2ⁿ` complementary bases: for each support `S ⊆ {1..n}` solve
/// `W_SS z_S = −q_S` (full-pivoting LU, so singular principal submatrices with a consistent
/// right-hand side are handled), set `z_{S^c} = 0`, and accept the first candidate that passes
/// the shared acceptance rule (lcp_residual_value::within: data-relative and componentwise
/// natural-map residuals both within `tolerance`).
///
/// Guarantees: finds a solution whenever one exists with a principal submatrix solve accurate
/// to the tolerance — every matrix class, including singular positive semidefinite Delassus
/// matrices (redundant contacts). When no basis passes: `roundoff_limited` with the best
/// candidate whose componentwise residual is within the tolerance, if there is one (a solution
/// so large against q that round-off in w exceeds tolerance · ‖q‖∞, or, on a problem without a
/// solution, the solve of an inconsistent singular W_SS); otherwise `no_solution` (z = 0): every
/// complementary basis was tried, so there is no solution to the tolerance. Never a NaN. Cost
/// `O(2ⁿ n³)`: meant for `n ≤ 12` or so; `n > max_enumerated` is `not_applicable`. Supports are
/// tried by increasing size, the warm-start support (`z > 0` on entry) first.
///
/// Tunables: `tolerance` ∈ [0, 1) (else `bad_input`, z = 0).
///
/// @tparam MaxN compile-time bound on n (`nsts::dynamic` for none); fixed bounds never allocate.
template <int MaxN = dynamic>
struct enumerative_lcp {
  static constexpr int max_size = MaxN;
  /// Largest n enumerated.
  static constexpr int max_enumerated = 20;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-10;

  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (W.rows() != n || W.cols() != n || n > max_enumerated ||
        (MaxN != dynamic && n > MaxN)) {
      rep.status = lcp_status::not_applicable;
      return rep;
    }
    if (!W.allFinite() || !q.allFinite() || !lcp_tolerance_valid(tolerance)) {
      z.derived().setZero(n);
      rep.status = lcp_status::bad_input;
      return rep;
    }
    std::uint32_t warm = 0;
    if (z.size() == n) {
      for (Eigen::Index i = 0; i < n; ++i)
        if (z.coeff(i) > 0.0) warm |= std::uint32_t{1} << i;
    }
    bounded_vector<MaxN> cand(n), best(n);
    // best: the candidate that passes, or else the roundoff-limited one closest to passing.
    lcp_residual_value best_res;
    bool have_best = false;
    const auto try_support = [&](std::uint32_t s) {
      ++rep.iterations;
      candidate(W, q, s, cand);
      const lcp_residual_value r = lcp_residual(W, q, cand);
      const bool pass = r.within(tolerance);
      if (pass || (lcp_classify(r, tolerance, lcp_status::no_solution) ==
                       lcp_status::roundoff_limited &&
                   (!have_best || r.tolerance_needed() < best_res.tolerance_needed()))) {
        best_res = r;
        best = cand;
        have_best = true;
      }
      return pass;
    };
    bool found = try_support(warm);
    const std::uint32_t count = std::uint32_t{1} << n;
    for (int k = 0; k <= n && !found; ++k) {
      for (std::uint32_t s = 0; s < count && !found; ++s) {
        if (s != warm && popcount(s) == k) found = try_support(s);
      }
    }
    if (have_best) {
      z.derived() = best;
      rep.set_residual(best_res);
      rep.status = lcp_classify(best_res, tolerance, lcp_status::no_solution);
    } else {
      z.derived().setZero(n);
      rep.set_residual(lcp_residual(W, q, z));
      rep.status = lcp_status::no_solution;
    }
    return rep;
  }

 private:
  static int popcount(std::uint32_t s) noexcept {
    int c = 0;
    for (; s != 0; s &= s - 1) ++c;
    return c;
  }

  // Solves [w00 w01; w10 w11] x = (r0, r1) as Eigen::FullPivLU does: the entry of largest
  // magnitude (the first in column-major order among equals) is the pivot, the second pivot is
  // its Schur complement, counted as nonzero when larger than 2ε times the first; with rank 1
  // the unknown of the second pivot is 0, with rank 0 both are.
  static void full_piv_solve_2x2(double w00, double w01, double w10, double w11, double r0,
                                 double r1, double* x) noexcept {
    const double m[2][2] = {{w00, w01}, {w10, w11}};
    int pr = 0, pc = 0;
    double big = std::abs(w00);
    const int order[3][2] = {{1, 0}, {0, 1}, {1, 1}};  // column-major after (0, 0)
    for (const auto& rc : order) {
      if (std::abs(m[rc[0]][rc[1]]) > big) {
        big = std::abs(m[rc[0]][rc[1]]);
        pr = rc[0];
        pc = rc[1];
      }
    }
    x[0] = x[1] = 0.0;
    if (big == 0.0) return;
    const int orow = 1 - pr, ocol = 1 - pc;
    const double u = m[pr][pc];
    const double l = m[orow][pc] / u;
    const double schur = m[orow][ocol] - l * m[pr][ocol];
    const double rp = pr == 0 ? r0 : r1;
    const double ro = (pr == 0 ? r1 : r0) - l * rp;
    if (std::abs(schur) > 2.0 * Eigen::NumTraits<double>::epsilon() * big) {
      x[ocol] = ro / schur;
      x[pc] = (rp - m[pr][ocol] * x[ocol]) / u;
    } else {
      x[pc] = rp / u;
    }
  }

  template <class MatW, class VecQ>
  static void candidate(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                        std::uint32_t support, bounded_vector<MaxN>& z) {
    const Eigen::Index n = q.size();
    z.setZero(n);
    const Eigen::Index k = popcount(support);
    if (k == 0) return;
    if (k <= 2) {
      // One or two contacts (the most frequent supports): the full-pivoting LU of W_SS written
      // out, with Eigen::FullPivLU's pivot order, rank threshold and rank-deficient solve, so
      // the candidates are those of the general path below at a fraction of its cost.
      Eigen::Index s[2] = {0, 0};
      for (Eigen::Index i = 0, a = 0; i < n; ++i)
        if (support >> i & 1u) s[a++] = i;
      double zs[2];
      if (k == 1) {
        const double a = W.coeff(s[0], s[0]);
        zs[0] = a != 0.0 ? -q.coeff(s[0]) / a : 0.0;
      } else {
        full_piv_solve_2x2(W.coeff(s[0], s[0]), W.coeff(s[0], s[1]), W.coeff(s[1], s[0]),
                           W.coeff(s[1], s[1]), -q.coeff(s[0]), -q.coeff(s[1]), zs);
      }
      if (!(std::isfinite(zs[0]) && (k == 1 || std::isfinite(zs[1])))) {
        z.setConstant(n, Eigen::NumTraits<double>::quiet_NaN());
        return;
      }
      for (Eigen::Index a = 0; a < k; ++a) z(s[a]) = zs[a];
      return;
    }
    if constexpr (MaxN == dynamic || MaxN > 2) general_candidate(W, q, support, k, z);
  }

  template <class MatW, class VecQ>
  static void general_candidate(const Eigen::MatrixBase<MatW>& W,
                                const Eigen::MatrixBase<VecQ>& q, std::uint32_t support,
                                Eigen::Index k, bounded_vector<MaxN>& z) {
    const Eigen::Index n = q.size();
    bounded_matrix<MaxN> Wss(k, k);
    bounded_vector<MaxN> rhs(k);
    Eigen::Index a = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(support >> i & 1u)) continue;
      Eigen::Index b = 0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (support >> j & 1u) Wss(a, b++) = W.coeff(i, j);
      rhs(a++) = -q.coeff(i);
    }
    const bounded_vector<MaxN> zs = Eigen::FullPivLU<bounded_matrix<MaxN>>(Wss).solve(rhs);
    if (!zs.allFinite()) {
      z.setConstant(n, Eigen::NumTraits<double>::quiet_NaN());
      return;
    }
    a = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (support >> i & 1u) z(i) = zs(a++);
  }
};

}  // namespace nsts
