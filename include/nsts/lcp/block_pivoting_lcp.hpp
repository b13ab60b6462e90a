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

/// Grows a plain vector to at least n coefficients (never shrinks it): a buffer reused from
/// call to call through `.head(k)`, allocated only when a larger k than any before occurs.
template <class Vec>
void grow_to(Vec& v, Eigen::Index n) {
  if (v.size() < n) v.resize(n);
}

/// The index set and values of one block-pivoting iterate on a local problem of size k, in
/// grow-only storage (views of size k: a later problem of another size reuses it).
struct bpp_iterate {
  Eigen::Index k = 0;
  Eigen::Array<bool, Eigen::Dynamic, 1> free_buffer;
  Eigen::VectorXd z_buffer, w_buffer, delta_buffer;

  /// Room for problems up to size n.
  void reserve(Eigen::Index n) {
    grow_to(free_buffer, n);
    grow_to(z_buffer, n);
    grow_to(w_buffer, n);
    grow_to(delta_buffer, n);
  }
  void resize(Eigen::Index n) {
    reserve(n);
    k = n;
  }
  auto free() { return free_buffer.head(k); }  ///< F: z_F = −W_FF⁻¹ q_F; off F z_i = 0
  auto z() { return z_buffer.head(k); }        ///< the iterate
  auto w() { return w_buffer.head(k); }        ///< w = W z + q
  auto delta() { return delta_buffer.head(k); }  ///< feasibility slack per index (see below)
};

/// Block principal pivoting on a problem of size `k` given by two operations:
/// `solve_free(free, z)` sets z_F = −W_FF⁻¹ q_F and z = 0 off F (false: W_FF is singular), and
/// `apply(z, w, δ)` sets w = W z + q and the slack
/// δ_i = tolerance · min(|q_i| + Σ_j |W_ij||z_j|, ‖q‖∞): the smaller of the shared residual's
/// two scales (lcp_result.hpp), so that an index is resolved at its own scale (a contact at 1e-11
/// next to one at 1) and a diverging z (an inconsistent singular W_FF, an infeasible problem)
/// cannot make itself look feasible — δ_i ≤ tolerance · ‖q‖∞ whatever |z|. An index is
/// infeasible when z_i < −δ_i on F or w_i < −δ_i off it. All infeasible indices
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
  const Eigen::Index k = it.k;
  auto free = it.free();
  auto z = it.z();
  auto w = it.w();
  auto delta = it.delta();
  Eigen::Index best = k + 1;
  int trials = trials_allowed;
  for (iterations = 1; iterations <= max_iterations; ++iterations) {
    if (!solve_free(free, z)) return lcp_status::not_applicable;
    apply(z, w, delta);
    Eigen::Index count = 0, last = -1;
    for (Eigen::Index i = 0; i < k; ++i) {
      const bool bad = free(i) ? !(z(i) >= -delta(i)) : !(w(i) >= -delta(i));
      if (bad) {
        ++count;
        last = i;
      }
    }
    if (count == 0) {
      z = z.cwiseMax(0.0);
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
      const bool bad = free(i) ? !(z(i) >= -delta(i)) : !(w(i) >= -delta(i));
      if (bad && (block || i == last)) {
        free(i) = !free(i);
      } else if (block && !free(i) && w(i) <= delta(i)) {
        free(i) = true;  // binding off F (w_i ≈ 0): free it too, see below
      }
    }
  }
  iterations = max_iterations;
  return lcp_status::iteration_limit;
}

/// A compressed column-major sparse matrix viewed in place (W itself, or a principal submatrix
/// in a sparse_buffer).
using sparse_view = Eigen::Map<const Eigen::SparseMatrix<double>>;

/// A compressed column-major sparse matrix in grow-only storage (no allocation once it has held
/// a matrix with as many columns and entries), read through view().
struct sparse_buffer {
  Eigen::Matrix<int, Eigen::Dynamic, 1> outer, inner;
  Eigen::VectorXd value;
  Eigen::Index size = 0, nnz = 0;  // a square matrix: size × size, nnz entries

  sparse_view view() const {
    return sparse_view(size, size, nnz, outer.data(), inner.data(), value.data());
  }
};

/// The view of a compressed column-major sparse matrix.
inline sparse_view view_of(const Eigen::SparseMatrix<double>& A) {
  return sparse_view(A.rows(), A.cols(), A.nonZeros(), A.outerIndexPtr(), A.innerIndexPtr(),
                     A.valuePtr());
}

/// W is symmetric to round-off (relative 1e-12 of its largest entry), for a compressed W:
/// each entry against its transpose, looked up by binary search (no copy of W).
inline bool sparse_is_symmetric(const sparse_view& W) {
  double scale = 1e-300, asym = 0.0;
  for (Eigen::Index j = 0; j < W.outerSize(); ++j)
    for (sparse_view::InnerIterator e(W, j); e; ++e) {
      scale = std::max(scale, std::abs(e.value()));
      if (e.row() != j) asym = std::max(asym, std::abs(e.value() - W.coeff(j, e.row())));
    }
  return asym <= 1e-12 * scale;
}

/// The indices with `mask(i)` true (i < n), in increasing order, into `idx(0..count−1)`;
/// `idx` grows to n when shorter (a buffer reused from call to call). Returns the count.
template <class Mask, class Index>
Eigen::Index indices_where(const Mask& mask, Eigen::Index n, Index& idx) {
  grow_to(idx, n);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (mask(i)) idx(k++) = i;
  return k;
}

/// out = A(sel, sel) for the k sorted indices `sel(0..k−1)` of a compressed column-major sparse
/// A, with `local(i)` the position of i in sel (−1 when not selected), written directly in
/// compressed form (the rows stay sorted): O(nnz of the selected columns). The buffer grows to
/// A's column count and entry count on its first use, so that no later extraction from a matrix
/// of that pattern allocates, whatever k.
template <class Sel, class Local>
void extract_principal(const sparse_view& A, const Sel& sel, Eigen::Index k, const Local& local,
                       sparse_buffer& out) {
  grow_to(out.outer, A.outerSize() + 1);
  grow_to(out.inner, A.nonZeros());
  grow_to(out.value, A.nonZeros());
  int nz = 0;
  for (Eigen::Index a = 0; a < k; ++a) {
    out.outer(a) = nz;
    for (sparse_view::InnerIterator e(A, sel(a)); e; ++e) {
      const Eigen::Index i = local(e.row());
      if (i < 0) continue;
      out.inner(nz) = static_cast<int>(i);
      out.value(nz) = e.value();
      ++nz;
    }
  }
  out.outer(k) = nz;
  out.size = k;
  out.nnz = nz;
}

/// LDLᵀ of a symmetric band matrix of half-bandwidth `bw`, in the natural order (no fill
/// outside the band), on storage reused from call to call: column j of the lower band in
/// `L(0..bw, j)` (L(0, j) the pivot d_j). O(n·bw²) to factorize, O(n·bw) to solve; no
/// pivoting, as the simplicial LDLᵀ it stands for (a zero pivot is a failure: W_FF singular).
struct banded_ldlt {
  Eigen::MatrixXd L;
  Eigen::Index n = 0, bw = 0;

  /// Room for matrices up to size × size with half-bandwidth up to bw (grows only: L may keep
  /// more rows and columns than a later matrix uses).
  void reserve(Eigen::Index size, Eigen::Index half_bandwidth) {
    if (L.rows() < half_bandwidth + 1 || L.cols() < size) {
      L.resize(std::max(L.rows(), half_bandwidth + 1), std::max(L.cols(), size));
    }
  }
  /// Sizes the storage for n × n with half-bandwidth bw and clears it (allocates only when
  /// either exceeds what was reserved or used before).
  void reset(Eigen::Index size, Eigen::Index half_bandwidth) {
    n = size;
    bw = half_bandwidth;
    reserve(n, bw);
    L.leftCols(n).setZero();  // every row (contiguous: one memset, rows unused here included)
  }
  /// Entry (i, j), i ≥ j, i − j ≤ bw, of the matrix (before factorize).
  double& lower(Eigen::Index i, Eigen::Index j) { return L(i - j, j); }

  bool factorize() {
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index p0 = std::max<Eigen::Index>(0, j - bw);
      double dj = L(0, j);
      for (Eigen::Index p = p0; p < j; ++p) dj -= L(j - p, p) * L(j - p, p) * L(0, p);
      if (dj == 0.0 || !std::isfinite(dj)) return false;
      L(0, j) = dj;
      const Eigen::Index i1 = std::min(n - 1, j + bw);
      for (Eigen::Index i = j + 1; i <= i1; ++i) {
        double lij = L(i - j, j);
        for (Eigen::Index p = std::max<Eigen::Index>(0, i - bw); p < j; ++p)
          lij -= L(i - p, p) * L(j - p, p) * L(0, p);
        L(i - j, j) = lij / dj;
      }
    }
    return true;
  }
  /// x ← A⁻¹x in place.
  template <class Vec>
  void solve_in_place(Vec& x) const {
    for (Eigen::Index j = 0; j < n; ++j) {  // L y = x
      const Eigen::Index i1 = std::min(n - 1, j + bw);
      for (Eigen::Index i = j + 1; i <= i1; ++i) x(i) -= L(i - j, j) * x(j);
    }
    for (Eigen::Index j = 0; j < n; ++j) x(j) /= L(0, j);  // D
    for (Eigen::Index j = n - 1; j >= 0; --j) {  // Lᵀ x = y
      const Eigen::Index i1 = std::min(n - 1, j + bw);
      for (Eigen::Index i = j + 1; i <= i1; ++i) x(j) -= L(i - j, j) * x(i);
    }
  }
};

/// z.setZero() at size n, for a plain vector (resized) or a view of that size.
template <class VecZ>
void set_zero(Eigen::MatrixBase<VecZ>& z, Eigen::Index n) {
  if (z.size() != n) z.derived().resize(n);
  z.setZero();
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
/// extracted W_FF. Sparse W (`Eigen::SparseMatrix<double>`, column-major): symmetric W_AA of
/// half-bandwidth ≤ banded_natural_order (a chain of contacts) is factorized by a band LDLᵀ
/// in the natural order, loaded from W_AA's columns without extracting W_FF — for the
/// tridiagonal Delassus matrix of the bead column O(|F|) per iteration; other patterns extract
/// W_FF in O(nnz) and factorize it by Eigen's simplicial LDLᵀ after an AMD ordering (symmetric)
/// or SparseLU.
///
/// **Memory.** The sparse solve keeps its work vectors in a workspace (a `mutable` member
/// reused from call to call): grow-only storage, viewed at the active set's size. On the
/// banded path the first solve of a problem of size n allocates it (vectors of length n, room
/// for W's entries, the band factor's n columns; a wider band than any before grows it); later
/// solves of problems of that size and pattern allocate nothing, whatever their active sets (a
/// column of beads landing changes its active set at every step). An uncompressed W is copied
/// into a compressed one on every call. The general pattern's
/// factorizations and the dense path allocate per call. A
/// backend object is therefore not to be used from two threads at once (copy it: a copy
/// copies the workspace).
///
/// **Tunables** (outside their range: `bad_input`). `tolerance` ∈ (0, 1): the tolerance of the
/// shared acceptance rule (lcp_residual_value::within), also the feasibility slack
/// δ_i = tolerance · min(|q_i| + Σ_j |W_ij||z_j|, ‖q‖∞) (data-based: it does not grow with z);
/// `max_iterations` ≥ 1 (factorizations); `trials` ≥ 0 (block iterations allowed without
/// progress before Murty's rule). The status always comes from the shared rule applied to the
/// returned z (lcp_classify). Start: z = 0 at once when q ≥ 0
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
/// non-square or mis-sized W, a mask of the wrong size, or a singular W_FF; `roundoff_limited`
/// when the final basis' z satisfies the componentwise measure but not the data-relative one
/// (z is that candidate: a solution huge against q, or the garbage solve of an inconsistent
/// W_FF on a problem without a solution — the infeasible PSD problems of the contract suite end
/// here or in `iteration_limit`); `iteration_limit` when the cap is reached or the final
/// residual exceeds the tolerance in the componentwise measure too (ill-conditioning). z is
/// finite on every return (zero on the other failures).
struct block_pivoting_lcp {
  /// Largest problem this backend accepts (any).
  static constexpr int max_size = dynamic;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in (0, 1); also
  /// sets the feasibility slack δ (see **Tunables**).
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
      if (W.rows() == n && W.cols() == n) rep.set_residual(lcp_residual(W, q, z));
      return rep;
    };
    if (W.rows() != n || W.cols() != n) return fail(lcp_status::not_applicable);
    if (!tunables_valid() || !q.allFinite() || !W.allFinite()) return fail(lcp_status::bad_input);
    const Eigen::MatrixXd Wd = W;
    const bool symmetric = (Wd - Wd.transpose()).cwiseAbs().maxCoeff() <=
                           1e-12 * std::max(Wd.cwiseAbs().maxCoeff(), 1e-300);
    const Eigen::VectorXd qd = q;
    Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> f;
    const auto solve_free = [&](const auto& free, auto& zz) {
      const Eigen::Index nf = detail::indices_where(free, n, f);
      zz.setZero();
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
    const double q_max = n > 0 ? qd.cwiseAbs().maxCoeff() : 0.0;
    const double data_scale = q_max > 0.0 ? q_max : 1.0;  // ‖q‖∞, 1 when q = 0
    const auto apply = [&](const auto& zz, auto& ww, auto& dd) {
      ww.noalias() = Wd * zz + qd;
      dd.noalias() = Wd.cwiseAbs() * zz.cwiseAbs();
      dd = tolerance * (dd + qd.cwiseAbs()).cwiseMin(data_scale);
    };
    detail::bpp_iterate it;
    Eigen::VectorXd res_w, res_s;
    return finish(W, q, z, it, res_w, res_s, solve_free, apply, rep);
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
    using inner_iterator = detail::sparse_view::InnerIterator;
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (W.rows() != n || W.cols() != n || static_cast<Eigen::Index>(active.size()) != n) {
      z.derived().setZero(n);
      rep.status = lcp_status::not_applicable;
      return rep;
    }
    sparse_workspace& ws = ws_;
    // Every work vector is a view of size k (or n) on grow-only storage: nothing is allocated
    // once a problem of this n has been solved, whatever the number of active indices.
    // Local numbering of the active indices: act(a) is the a-th one, pos(i) its local index
    // (−1 off A).
    const Eigen::Index k = detail::indices_where(active, n, ws.act);
    const auto act = ws.act.head(k);
    detail::grow_to(ws.pos, n);
    ws.pos.head(n).setConstant(-1);
    for (Eigen::Index a = 0; a < k; ++a) ws.pos(act(a)) = a;
    detail::grow_to(ws.qa, n);
    detail::grow_to(ws.za, n);
    detail::grow_to(ws.res_w, n);
    detail::grow_to(ws.res_s, n);
    auto qa = ws.qa.head(k);
    auto za = ws.za.head(k);
    auto res_w = ws.res_w.head(k);
    auto res_s = ws.res_s.head(k);
    for (Eigen::Index a = 0; a < k; ++a) qa(a) = q.coeff(act(a));
    // W_AA, in the local numbering: W itself when every index is active and W is compressed
    // (no copy).
    const Eigen::SparseMatrix<double>* Wc = &W;
    if (!W.isCompressed()) {  // uncompressed input (rare): a compressed copy first
      ws.w_compressed = W;
      ws.w_compressed.makeCompressed();
      Wc = &ws.w_compressed;
    }
    const detail::sparse_view Wfull = detail::view_of(*Wc);
    if (k != n) detail::extract_principal(Wfull, act, k, ws.pos, ws.w_local);
    const detail::sparse_view Wa = k == n ? Wfull : ws.w_local.view();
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
        (Wa.nonZeros() > 0 && !Wa.coeffs().allFinite())) {
      za.setZero();
      rep.status = lcp_status::bad_input;
      rep.set_residual(lcp_residual(Wa, qa, za, res_w, res_s));
      return scatter(rep);
    }
    if (k == 0) return scatter(rep);
    const bool symmetric = detail::sparse_is_symmetric(Wa);
    Eigen::Index band_all = 0;
    for (Eigen::Index j = 0; j < Wa.outerSize(); ++j)
      for (inner_iterator e(Wa, j); e; ++e) band_all = std::max(band_all, std::abs(e.row() - j));
    // Removing rows and columns never widens a band: every W_FF is banded when W_AA is.
    const bool banded = symmetric && band_all <= banded_natural_order;
    detail::grow_to(ws.fmap, n);
    detail::grow_to(ws.r, n);
    detail::grow_to(ws.f, n);
    ws.it.reserve(n);
    if (banded) ws.band.reserve(n, band_all);
    auto fmap = ws.fmap.head(k);
    const auto solve_free = [&](const auto& free, auto& zz) {
      const Eigen::Index nf = detail::indices_where(free, k, ws.f);
      const auto f = ws.f.head(nf);
      fmap.setConstant(-1);
      for (Eigen::Index b = 0; b < nf; ++b) fmap(f(b)) = b;
      zz.setZero();
      if (nf == 0) return true;
      auto r = ws.r.head(nf);
      for (Eigen::Index b = 0; b < nf; ++b) r(b) = -qa(f(b));
      if (banded) {
        // A chain of contacts: the band LDLᵀ in the natural order (no fill outside the band,
        // nothing to order; AMD cost 4x the factorization on a tridiagonal W), loaded from
        // W_AA's columns in F without extracting W_FF.
        ws.band.reset(nf, band_all);
        for (Eigen::Index b = 0; b < nf; ++b)
          for (inner_iterator e(Wa, f(b)); e; ++e) {
            const Eigen::Index i = fmap(e.row());
            if (i >= b) ws.band.lower(i, b) = e.value();
          }
        if (!ws.band.factorize()) return false;
        ws.band.solve_in_place(r);
        if (!r.allFinite()) return false;
        for (Eigen::Index b = 0; b < nf; ++b) zz(f(b)) = r(b);
        return true;
      }
      // General pattern: W_FF extracted (W_AA itself when F is every active index) and
      // factorized by Eigen (simplicial LDLᵀ after AMD, or SparseLU), which allocates.
      if (nf != k) detail::extract_principal(Wa, f, nf, fmap, ws.s_free);
      const Eigen::SparseMatrix<double> S = nf != k ? ws.s_free.view() : Wa;
      Eigen::VectorXd x;
      if (symmetric) {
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
    const double qa_max = qa.cwiseAbs().maxCoeff();  // k > 0 here
    const double data_scale = qa_max > 0.0 ? qa_max : 1.0;
    const auto apply = [&](const auto& zz, auto& ww, auto& dd) {
      ww = qa;
      ww.noalias() += Wa * zz;
      dd.noalias() = Wa.cwiseAbs() * zz.cwiseAbs();
      dd = tolerance * (dd + qa.cwiseAbs()).cwiseMin(data_scale);
    };
    rep = finish(Wa, qa, za, ws.it, res_w, res_s, solve_free, apply, rep);
    return scatter(rep);
  }

 private:
  bool tunables_valid() const {
    return tolerance > 0.0 && lcp_tolerance_valid(tolerance) && max_iterations >= 1 &&
           trials >= 0;
  }

  /// Work storage of solve_active, reused from call to call (see the class comment).
  struct sparse_workspace {
    Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> act, pos, f, fmap;
    Eigen::VectorXd qa, za, r, res_w, res_s;
    detail::sparse_buffer w_local, s_free;
    Eigen::SparseMatrix<double> w_compressed;
    detail::bpp_iterate it;
    detail::banded_ldlt band;
  };
  mutable sparse_workspace ws_{};

  // The iteration from the warm start in z, and the report. z is a plain vector (resized) or a
  // view of q's size; res_w and res_s are the residual's work vectors (the same).
  template <class MatW, class VecQ, class VecZ, class VecWork, class SolveFree, class Apply>
  lcp_report finish(const MatW& W, const VecQ& q, Eigen::MatrixBase<VecZ>& z,
                    detail::bpp_iterate& it, VecWork& res_w, VecWork& res_s,
                    SolveFree&& solve_free, Apply&& apply, lcp_report rep) const {
    if (q.size() == 0 || q.minCoeff() >= 0.0) {  // z = 0 solves, whatever W
      detail::set_zero(z, q.size());
      rep.iterations = 0;
      rep.set_residual(lcp_residual(W, q, z, res_w, res_s));
      rep.status = lcp_status::solved;
      return rep;
    }
    // The start: F = {i : w_i ≤ δ_i} at the warm start z (projected on z ≥ 0; 0 when absent
    // or not finite), see the class comment.
    it.resize(q.size());
    auto z0 = it.z();
    auto w0 = it.w();
    auto delta0 = it.delta();
    z0.setZero();
    if (z.size() == q.size() && z.allFinite()) z0 = z.derived().cwiseMax(0.0);
    apply(z0, w0, delta0);
    it.free() = w0.array() <= delta0.array();
    const lcp_status s = detail::block_pivoting(it, trials, max_iterations, rep.iterations,
                                                solve_free, apply);
    // The feasible basis' z under the shared rule: solved, roundoff_limited (z is kept), or
    // iteration_limit (the final residual misses the tolerance: z = 0).
    rep.status = s == lcp_status::solved ? lcp_status::iteration_limit : s;
    lcp_residual_value r;
    if (s == lcp_status::solved && z0.allFinite()) {
      r = lcp_residual(W, q, z0, res_w, res_s);
      rep.status = lcp_classify(r, tolerance, lcp_status::iteration_limit);
    }
    if (rep.status == lcp_status::solved || rep.status == lcp_status::roundoff_limited) {
      z.derived() = z0;
    } else {
      detail::set_zero(z, q.size());
      r = lcp_residual(W, q, z, res_w, res_s);
    }
    rep.set_residual(r);
    return rep;
  }
};

}  // namespace nsts
