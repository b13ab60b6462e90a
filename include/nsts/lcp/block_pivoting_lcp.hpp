#pragma once
/// @file
/// Block principal pivoting (Júdice & Pires, with Murty's single-pivot fallback): an exact LCP
/// backend for dense or sparse P-matrices, at one sparse factorization per iteration. The
/// default backend of sparse scenes (the bead column: O(N) per step, where PGS needs O(N²)).
///
///     find z:  w = W z + q,   0 ≤ z ⊥ w ≥ 0

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <vector>

namespace nsts {
namespace detail {

/// The index set and values of one block-pivoting iterate on a local problem of size k.
struct bpp_iterate {
  Eigen::Array<bool, Eigen::Dynamic, 1> free;  ///< F: z_F = −W_FF⁻¹ q_F; off F z_i = 0
  Eigen::VectorXd z, w;                        ///< the iterate and w = W z + q
  Eigen::VectorXd delta;                       ///< feasibility slack per index (see below)
};

/// Block principal pivoting on a problem of size `k` given by two operations:
/// `solve_free(free, z)` sets z_F = −W_FF⁻¹ q_F and z = 0 off F (false: W_FF is singular), and
/// `apply(z, w, δ)` sets w = W z + q and the slack δ_i = tolerance · (|q_i| + Σ_j |W_ij||z_j|)
/// (the shared residual's componentwise scale). An index is infeasible when z_i < −δ_i on F or
/// w_i < −δ_i off it. All infeasible indices
/// switch sides while their count keeps falling, or for `trials` more iterations without
/// progress; then only the largest one (Murty's rule), which terminates for every P-matrix.
/// A block step also frees the binding indices off F (|w_i| ≤ δ_i): on a chain of contacts
/// (tridiagonal W) the sign of w travels one index per iteration otherwise — a column pressed on
/// every other contact took n/2 iterations, and takes 2 with it. Termination is kept: block steps
/// only follow a fall of the infeasibility count or use up the `trials`, Murty's steps are
/// unchanged (Júdice & Pires's argument).
template <class SolveFree, class Apply>
lcp_status block_pivoting(bpp_iterate& it, int trials_allowed, int max_iterations,
                          int& iterations, SolveFree&& solve_free, Apply&& apply) {
  const Eigen::Index k = it.free.size();
  Eigen::Index best = k + 1;
  int trials = trials_allowed;
  for (iterations = 1; iterations <= max_iterations; ++iterations) {
    if (!solve_free(it.free, it.z)) return lcp_status::not_applicable;
    apply(it.z, it.w, it.delta);
    Eigen::Index count = 0, last = -1;
    for (Eigen::Index i = 0; i < k; ++i) {
      const bool bad = it.free(i) ? !(it.z(i) >= -it.delta(i)) : !(it.w(i) >= -it.delta(i));
      if (bad) {
        ++count;
        last = i;
      }
    }
    if (count == 0) {
      it.z = it.z.cwiseMax(0.0);
      return lcp_status::solved;
    }
    const bool block = count < best || trials > 0;
    if (count < best) {
      best = count;
      trials = trials_allowed;
    } else if (trials > 0) {
      --trials;
    }
    for (Eigen::Index i = 0; i < k; ++i) {
      const bool bad = it.free(i) ? !(it.z(i) >= -it.delta(i)) : !(it.w(i) >= -it.delta(i));
      if (bad && (block || i == last)) {
        it.free(i) = !it.free(i);
      } else if (block && !it.free(i) && it.w(i) <= it.delta(i)) {
        it.free(i) = true;  // binding off F (w_i ≈ 0): free it too, see below
      }
    }
  }
  iterations = max_iterations;
  return lcp_status::iteration_limit;
}

/// W is symmetric to round-off (relative 1e-12 of its largest entry).
inline bool sparse_is_symmetric(const Eigen::SparseMatrix<double>& W) {
  const Eigen::SparseMatrix<double> Wt = W.transpose();
  const Eigen::SparseMatrix<double> D = W - Wt;
  double scale = 1e-300, asym = 0.0;
  for (Eigen::Index j = 0; j < W.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator e(W, j); e; ++e)
      scale = std::max(scale, std::abs(e.value()));
  for (Eigen::Index j = 0; j < D.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator e(D, j); e; ++e)
      asym = std::max(asym, std::abs(e.value()));
  return asym <= 1e-12 * scale;
}

/// The indices with `mask(i)` true, in increasing order.
template <class Mask>
Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> indices_where(const Mask& mask, Eigen::Index n) {
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < n; ++i) count += mask(i) ? 1 : 0;
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> idx(count);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (mask(i)) idx(k++) = i;
  return idx;
}

}  // namespace detail

/// Block principal pivoting for `w = W z + q, 0 ≤ z ⊥ w ≥ 0` (Júdice & Pires, *A block
/// principal pivoting algorithm for large-scale strictly monotone LCPs*, Comput. Oper. Res. 21,
/// 1994; Kostreva 1978). Each iteration takes a set F of indices, solves `W_FF z_F = −q_F`
/// (z = 0 off F), computes `w = W z + q`, and moves every infeasible index (z_i < 0 on F, w_i < 0
/// off F) to the other side; when the number of infeasible indices has not fallen for `trials`
/// iterations it moves only the largest one (Murty's least-index rule), which cannot cycle.
///
/// **Guarantees.** Every P-matrix (symmetric positive definite Delassus matrices of independent
/// contacts, nonsymmetric P-matrices): the unique solution after finitely many iterations, for
/// every q. Typically a handful of iterations; with a warm start at the previous step's
/// impulses, one or two. Outside the P class (singular principal submatrices: redundant
/// contacts, infeasible problems) it may meet a singular W_FF: reported `not_applicable` with
/// z = 0; the Lemke backend covers positive semidefinite matrices.
///
/// **Linear algebra.** Dense W: LDLᵀ with pivoting (symmetric W) or partial-pivoting LU, on the
/// extracted W_FF. Sparse W (`Eigen::SparseMatrix<double>`, column-major): W_FF extracted in
/// O(nnz) and factorized by a simplicial LDLᵀ (symmetric W: in the natural order when W_FF is
/// banded, bandwidth ≤ banded_natural_order, else after an AMD ordering) or SparseLU;
/// for the tridiagonal Delassus matrix of the bead column that is O(|F|) per iteration. Memory
/// and time are allocated per call (dynamic sizes only: `max_size = dynamic`).
///
/// **Tunables.** `tolerance` (scaled natural-map residual accepted as solved, also the
/// feasibility slack δ_i = tolerance · (|q_i| + Σ_j |W_ij||z_j|)), `max_iterations` (factorizations),
/// `trials` (block iterations allowed without progress before Murty's rule). The status always
/// comes from the shared lcp_residual of the returned z. Start: z = 0 at once when q ≥ 0
/// (0 iterations, any W); otherwise F starts as {i : w_i ≤ δ_i} at the z given on entry
/// (projected on z ≥ 0; z = 0 when it is empty or not finite): the constraints the warm start
/// leaves binding or violated. At a solution that is its support plus its degenerate indices
/// (one iteration); contacts that press without an impulse yet (a column of beads landing:
/// q_i = 0 between neighbours) start free together; and a contact that pressed at the last step
/// but now separates (w_i > 0) starts off F — on the bead column (N = 1000, Moreau–Jean) this
/// start takes 3.6 iterations per solve on average and at most 64, where F = {z_i > 0} takes
/// 127 on average, its first solve leaving most of F negative.
///
/// **Failure.** `bad_input` for bad tunables or non-finite W or q; `not_applicable` for a
/// non-square or mis-sized W, a mask of the wrong size, or a singular W_FF; `iteration_limit`
/// when the cap is reached or the final residual exceeds the tolerance (ill-conditioning). z is
/// finite on every return (zero on failure).
struct block_pivoting_lcp {
  /// Largest problem this backend accepts (any).
  static constexpr int max_size = dynamic;
  /// Scaled natural-map residual (lcp_residual) accepted as solved; also the feasibility slack.
  double tolerance = 1e-10;
  /// Cap on the number of iterations (one factorization each).
  int max_iterations = 1000;
  /// Block iterations allowed without a fall in the number of infeasible indices.
  int trials = 3;
  /// Sparse W_FF with at most this bandwidth are factorized in their natural order (no fill
  /// outside the band), wider ones after an AMD ordering.
  static constexpr Eigen::Index banded_natural_order = 8;

  /// Dense W. On entry `z` may hold a warm start (size n) or be empty.
  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    lcp_report rep;
    const Eigen::Index n = q.size();
    const auto fail = [&](lcp_status s) {
      z.derived().setZero(n);
      rep.status = s;
      rep.residual = W.rows() == n && W.cols() == n ? lcp_residual(W, q, z).scaled : 0.0;
      return rep;
    };
    if (W.rows() != n || W.cols() != n) return fail(lcp_status::not_applicable);
    if (!tunables_valid() || !q.allFinite() || !W.allFinite()) return fail(lcp_status::bad_input);
    const Eigen::MatrixXd Wd = W;
    const bool symmetric = (Wd - Wd.transpose()).cwiseAbs().maxCoeff() <=
                           1e-12 * std::max(Wd.cwiseAbs().maxCoeff(), 1e-300);
    const Eigen::VectorXd qd = q;
    const auto solve_free = [&](const Eigen::Array<bool, Eigen::Dynamic, 1>& free,
                                Eigen::VectorXd& zz) {
      const auto f = detail::indices_where(free, n);
      zz.setZero(n);
      const Eigen::Index nf = f.size();
      if (nf == 0) return true;
      Eigen::MatrixXd S(nf, nf);
      Eigen::VectorXd r(nf);
      for (Eigen::Index a = 0; a < nf; ++a) {
        r(a) = -qd(f(a));
        for (Eigen::Index b = 0; b < nf; ++b) S(a, b) = Wd(f(a), f(b));
      }
      Eigen::VectorXd x;
      if (symmetric) {
        Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
        if (ldlt.info() != Eigen::Success) return false;
        x = ldlt.solve(r);
      } else {
        x = S.partialPivLu().solve(r);
      }
      if (!x.allFinite()) return false;
      for (Eigen::Index a = 0; a < nf; ++a) zz(f(a)) = x(a);
      return true;
    };
    const auto apply = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& ww, Eigen::VectorXd& dd) {
      ww.noalias() = Wd * zz + qd;
      dd.noalias() = Wd.cwiseAbs() * zz.cwiseAbs();
      dd = tolerance * (dd + qd.cwiseAbs());
    };
    return finish(W, q, z, solve_free, apply, rep);
  }

  /// Sparse W (column-major). On entry `z` may hold a warm start (size n) or be empty.
  template <class VecQ, class VecZ>
  lcp_report solve(const Eigen::SparseMatrix<double>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    return solve_active(W, q, Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(q.size(), true), z);
  }

  /// The LCP restricted to A = {i : active(i)}: z_i = 0 and w_i unconstrained off A, i.e.
  /// `0 ≤ W_AA z_A + q_A ⊥ z_A ≥ 0` (the Moreau–Jean step of a sparse scene), with the residual
  /// of the restricted problem. On exit z has size n and is zero off A.
  template <class VecQ, class Mask, class VecZ>
  lcp_report solve_active(const Eigen::SparseMatrix<double>& W, const Eigen::MatrixBase<VecQ>& q,
                          const Mask& active, Eigen::MatrixBase<VecZ>& z) const {
    using inner_iterator = Eigen::SparseMatrix<double>::InnerIterator;
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (W.rows() != n || W.cols() != n || static_cast<Eigen::Index>(active.size()) != n) {
      z.derived().setZero(n);
      rep.status = lcp_status::not_applicable;
      return rep;
    }
    // Local numbering of the active indices: act(a) is the a-th one, pos(i) its local index
    // (−1 off A).
    const auto act = detail::indices_where(active, n);
    const Eigen::Index k = act.size();
    Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> pos = decltype(pos)::Constant(n, -1);
    for (Eigen::Index a = 0; a < k; ++a) pos(act(a)) = a;
    Eigen::VectorXd qa(k);
    for (Eigen::Index a = 0; a < k; ++a) qa(a) = q.coeff(act(a));
    // W_AA, in the local numbering: W itself when every index is active (no copy).
    Eigen::SparseMatrix<double> w_local;
    if (k != n) {
      std::vector<Eigen::Triplet<double>> t;
      for (Eigen::Index a = 0; a < k; ++a)
        for (inner_iterator e(W, act(a)); e; ++e)
          if (pos(e.row()) >= 0) t.emplace_back(pos(e.row()), a, e.value());
      w_local.resize(k, k);
      w_local.setFromTriplets(t.begin(), t.end());
    } else if (!W.isCompressed()) {
      w_local = W;
      w_local.makeCompressed();
    }
    const Eigen::SparseMatrix<double>& Wa = k != n || !W.isCompressed() ? w_local : W;
    Eigen::VectorXd za(k);
    if (z.size() == n) {
      for (Eigen::Index a = 0; a < k; ++a) za(a) = z.coeff(act(a));
    } else {
      za.setZero();
    }
    const auto scatter = [&](lcp_report r) {
      z.derived().setZero(n);
      for (Eigen::Index a = 0; a < k; ++a) z.coeffRef(act(a)) = za(a);
      return r;
    };
    if (!tunables_valid() || !qa.allFinite() ||
        (Wa.nonZeros() > 0 && !Wa.coeffs().head(Wa.nonZeros()).allFinite())) {
      za.setZero();
      rep.status = lcp_status::bad_input;
      rep.residual = lcp_residual(Wa, qa, za).scaled;
      return scatter(rep);
    }
    if (k == 0) return scatter(rep);
    const bool symmetric = detail::sparse_is_symmetric(Wa);
    const auto band_of = [](const Eigen::SparseMatrix<double>& A) {
      Eigen::Index bw = 0;
      for (Eigen::Index j = 0; j < A.outerSize(); ++j)
        for (inner_iterator e(A, j); e; ++e) bw = std::max(bw, std::abs(e.row() - j));
      return bw;
    };
    const Eigen::Index band_all = band_of(Wa);
    Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> fmap(k);  // local index → index in F, or −1
    std::vector<Eigen::Triplet<double>> t;
    const auto solve_free = [&](const Eigen::Array<bool, Eigen::Dynamic, 1>& free,
                                Eigen::VectorXd& zz) {
      const auto f = detail::indices_where(free, k);
      const Eigen::Index nf = f.size();
      fmap.setConstant(-1);
      for (Eigen::Index b = 0; b < nf; ++b) fmap(f(b)) = b;
      zz.setZero(k);
      if (nf == 0) return true;
      Eigen::VectorXd r(nf);
      for (Eigen::Index b = 0; b < nf; ++b) r(b) = -qa(f(b));
      // W_FF: W_AA itself when F is every active index (a resting scene), else extracted.
      Eigen::SparseMatrix<double> s_free;
      Eigen::Index bandwidth = band_all;
      if (nf != k) {
        t.clear();
        for (Eigen::Index b = 0; b < nf; ++b)
          for (inner_iterator e(Wa, f(b)); e; ++e)
            if (fmap(e.row()) >= 0) t.emplace_back(fmap(e.row()), b, e.value());
        s_free.resize(nf, nf);
        s_free.setFromTriplets(t.begin(), t.end());
        bandwidth = band_of(s_free);
      }
      const Eigen::SparseMatrix<double>& S = nf != k ? s_free : Wa;
      Eigen::VectorXd x;
      if (symmetric && bandwidth <= banded_natural_order) {
        // Banded (a chain of contacts): the natural order has no fill outside the band and
        // costs nothing to compute; AMD costs 4x the factorization on a tridiagonal W.
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                              Eigen::NaturalOrdering<int>>
            ldlt(S);
        if (ldlt.info() != Eigen::Success) return false;
        x = ldlt.solve(r);
      } else if (symmetric) {
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(S);
        if (ldlt.info() != Eigen::Success) return false;
        x = ldlt.solve(r);
      } else {
        Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
        lu.compute(S);
        if (lu.info() != Eigen::Success) return false;
        x = lu.solve(r);
      }
      if (!x.allFinite()) return false;
      for (Eigen::Index b = 0; b < nf; ++b) zz(f(b)) = x(b);
      return true;
    };
    const auto apply = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& ww, Eigen::VectorXd& dd) {
      ww.noalias() = Wa * zz + qa;
      dd.noalias() = Wa.cwiseAbs() * zz.cwiseAbs();
      dd = tolerance * (dd + qa.cwiseAbs());
    };
    rep = finish(Wa, qa, za, solve_free, apply, rep);
    return scatter(rep);
  }

 private:
  bool tunables_valid() const {
    return tolerance > 0.0 && std::isfinite(tolerance) && max_iterations >= 1 && trials >= 0;
  }

  template <class MatW, class VecQ, class VecZ, class SolveFree, class Apply>
  lcp_report finish(const MatW& W, const VecQ& q, Eigen::MatrixBase<VecZ>& z,
                    SolveFree&& solve_free, Apply&& apply, lcp_report rep) const {
    if (q.size() == 0 || q.minCoeff() >= 0.0) {  // z = 0 solves, whatever W
      z.derived().setZero(q.size());
      rep.iterations = 0;
      rep.residual = lcp_residual(W, q, z).scaled;
      rep.status = lcp_status::solved;
      return rep;
    }
    // The start: F = {i : w_i ≤ δ_i} at the warm start z (projected on z ≥ 0; 0 when absent
    // or not finite), see the class comment.
    detail::bpp_iterate it;
    it.z.setZero(q.size());
    if (z.size() == q.size() && z.allFinite()) it.z = z.derived().cwiseMax(0.0);
    apply(it.z, it.w, it.delta);
    it.free = it.w.array() <= it.delta.array();
    const lcp_status s = detail::block_pivoting(it, trials, max_iterations, rep.iterations,
                                                solve_free, apply);
    if (s == lcp_status::solved && it.z.allFinite()) {
      z.derived() = it.z;
    } else {
      z.derived().setZero(q.size());
    }
    rep.residual = lcp_residual(W, q, z).scaled;
    if (s == lcp_status::not_applicable) {
      rep.status = s;
    } else {
      rep.status = s == lcp_status::solved && rep.residual <= tolerance
                       ? lcp_status::solved
                       : lcp_status::iteration_limit;
    }
    return rep;
  }
};

}  // namespace nsts
