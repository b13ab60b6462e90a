#pragma once
/// @file
/// Projected Gauss–Seidel with over-relaxation (PSOR) on a sparse column-major matrix, with a
/// variant restricted to an active index set (no submatrix extracted).
///
///     find z:  w = W z + q,   0 ≤ z ⊥ w ≥ 0

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <nsts/lcp/pgs_lcp.hpp>
#include <type_traits>

namespace nsts {
namespace detail {

/// The mask of sparse_pgs_lcp::solve: every index is active.
struct all_indices_active {
  constexpr bool operator()(Eigen::Index) const noexcept { return true; }
};

/// `W` with its inactive rows zeroed, as an operator `z ↦ D_A W z` (D_A the 0/1 diagonal of the
/// mask): with it and `D_A q`, the shared lcp_residual measures the LCP restricted to the
/// active set without a submatrix being formed.
template <class Mask>
struct active_rows_operator {
  const Eigen::SparseMatrix<double>& W;
  const Mask& active;

  template <class VecZ>
  Eigen::VectorXd operator*(const Eigen::MatrixBase<VecZ>& z) const {
    Eigen::VectorXd y = W * z;
    for (Eigen::Index i = 0; i < y.size(); ++i)
      if (!active(i)) y(i) = 0.0;
    return y;
  }

  /// |W| |z| with the rows off A zeroed (the scale of the shared residual).
  template <class VecZ>
  Eigen::VectorXd abs_product(const Eigen::MatrixBase<VecZ>& z) const {
    Eigen::VectorXd y = W.cwiseAbs() * z.cwiseAbs();
    for (Eigen::Index i = 0; i < y.size(); ++i)
      if (!active(i)) y(i) = 0.0;
    return y;
  }
};

}  // namespace detail

/// PSOR on an `Eigen::SparseMatrix<double>` (column-major), the algorithm, stopping test,
/// guarantees and failure reporting of pgs_lcp (see pgs_lcp.hpp), at O(nnz) per sweep:
///
///     for i = 1..n:  z_i ← max(0, z_i − ω (W z + q)_i / W_ii)
///
/// `w = W z + q` is kept up to date by adding `Δz_i · W(:, i)` after each change (a column of
/// the column-major storage), so W need **not** be symmetric and no row-major copy is made; the
/// natural-map residual of each iterate is read off that w, and the final status comes from the
/// shared lcp_residual.
///
/// `solve_active` solves the LCP restricted to the indices A = {i : active(i)}: z_i = 0 and w_i
/// unconstrained for i ∉ A, i.e. `0 ≤ W_AA z_A + q_A ⊥ z_A ≥ 0`, sweeping only over A and
/// forming no submatrix (the Moreau–Jean step of a scene with 10⁵ contacts); its residual is
/// the shared one of the restricted problem (rows off A dropped). Only W_ii for i ∈ A must
/// be positive. The guarantees of pgs_lcp apply to W_AA.
///
/// Failure reporting as pgs_lcp (`bad_input` for bad tunables — ω ∉ (0, 2), tolerance ∉ [0, 1),
/// max_iterations < 0 — or non-finite W or q anywhere; `roundoff_limited` as there;
/// `not_applicable` for a non-square W, a mask of the wrong size, or W_ii ≤ 0 on an active
/// index unless q_A ≥ 0, which returns z = 0 at once; `iteration_limit` otherwise when not
/// solved). A row-major sparse matrix (or a sparse
/// expression) converts implicitly to a column-major temporary at every call: store W
/// column-major. Dense matrices are accepted too and delegate to pgs_lcp<dynamic> with the same
/// tunables, so this type models LcpBackend. Work vectors (w, the inverse diagonal) are
/// allocated per call: O(n) memory besides W.
struct sparse_pgs_lcp {
  /// Largest problem this backend accepts (any).
  static constexpr int max_size = dynamic;
  /// Relaxation factor ω ∈ (0, 2): 1 is Gauss–Seidel, above 1 over-relaxation.
  double omega = 1.0;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-10;
  /// Cap on the number of sweeps.
  int max_iterations = 10000;

  /// Solves `w = W z + q, 0 ≤ z ⊥ w ≥ 0` for sparse W. On entry `z` may hold a warm start
  /// (size n) or be empty; on exit it holds the answer (size n, finite, ≥ 0).
  template <class VecQ, class VecZ>
  lcp_report solve(const Eigen::SparseMatrix<double>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    return run(W, q, detail::all_indices_active{}, z);
  }

  /// Dense W: delegates to pgs_lcp<dynamic> with the same ω, tolerance and sweep cap.
  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    pgs_lcp<dynamic> dense;
    dense.omega = omega;
    dense.tolerance = tolerance;
    dense.max_iterations = max_iterations;
    return dense.solve(W, q, z);
  }

  /// Solves the LCP restricted to the indices with `active(i)` true (see the class comment).
  /// @tparam Mask any type with `size()` and `operator()(Eigen::Index)` convertible to bool,
  ///   e.g. an Eigen array of bool or an expression such as `(gbar.array() <= 0.0)` (evaluated
  ///   once per visit, so an evaluated array is cheaper). On entry `z` may hold a warm start
  ///   (size n: its entries off A are ignored); on exit z has size n, is zero off A, finite and
  ///   ≥ 0.
  template <class VecQ, class Mask, class VecZ>
  lcp_report solve_active(const Eigen::SparseMatrix<double>& W, const Eigen::MatrixBase<VecQ>& q,
                          const Mask& active, Eigen::MatrixBase<VecZ>& z) const {
    if (static_cast<Eigen::Index>(active.size()) != q.size()) {
      lcp_report rep;
      rep.status = lcp_status::not_applicable;
      z.derived().setZero(q.size());
      return rep;
    }
    return run(W, q, active, z);
  }

 private:
  template <class VecQ, class Mask, class VecZ>
  lcp_report run(const Eigen::SparseMatrix<double>& W, const Eigen::MatrixBase<VecQ>& q,
                 const Mask& active, Eigen::MatrixBase<VecZ>& z) const {
    using inner_iterator = Eigen::SparseMatrix<double>::InnerIterator;
    constexpr bool masked = !std::is_same<Mask, detail::all_indices_active>::value;
    lcp_report rep;
    const Eigen::Index n = q.size();
    // The shared residual: of the whole problem, or of the problem restricted to A (zero rows
    // off A in both W z and q, with z = 0 there).
    Eigen::VectorXd q_active;
    if constexpr (masked) {
      q_active = q;
      for (Eigen::Index i = 0; i < n; ++i)
        if (!active(i)) q_active(i) = 0.0;
    }
    const auto shared_residual = [&](const auto& zz) {
      if constexpr (masked) {
        return lcp_residual(detail::active_rows_operator<Mask>{W, active}, q_active, zz);
      } else {
        return lcp_residual(W, q, zz);
      }
    };
    const auto fail = [&](lcp_status s) {
      z.derived().setZero(n);
      rep.status = s;
      rep.set_residual(shared_residual(z));
      return rep;
    };
    if (W.rows() != n || W.cols() != n) {
      rep.status = lcp_status::not_applicable;
      z.derived().setZero(n);
      return rep;
    }
    const detail::psor_params p{omega, tolerance, max_iterations};
    if (!detail::psor_params_valid(p) || !q.allFinite()) return fail(lcp_status::bad_input);
    // One pass over the nonzeros: finiteness and the diagonal.
    Eigen::VectorXd inv_diag = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (inner_iterator it(W, j); it; ++it) {
        if (!std::isfinite(it.value())) return fail(lcp_status::bad_input);
        if (it.row() == j) inv_diag(j) += it.value();
      }
    }
    bool trivial = true;  // q_A ≥ 0: z = 0 solves, whatever W
    for (Eigen::Index i = 0; i < n; ++i)
      if (active(i) && q.coeff(i) < 0.0) trivial = false;
    if (trivial) {
      z.derived().setZero(n);
      rep.set_residual(shared_residual(z));
      return rep;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!active(i)) continue;
      if (!(inv_diag(i) > 0.0)) return fail(lcp_status::not_applicable);
      inv_diag(i) = 1.0 / inv_diag(i);
    }
    detail::projected_warm_start(z, n);
    double qmax = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (active(i)) {
        qmax = std::max(qmax, std::abs(q.coeff(i)));
      } else {
        z.coeffRef(i) = 0.0;
      }
    }
    Eigen::VectorXd w(n);
    const auto refresh = [&](const auto& zz, Eigen::VectorXd& ww) {
      ww.noalias() = W * zz;
      ww += q;
    };
    refresh(z, w);
    const auto axpy = [&](Eigen::Index i, double delta, Eigen::VectorXd& ww) {
      for (inner_iterator it(W, i); it; ++it) ww(it.row()) += delta * it.value();
    };
    detail::psor_sweeps(p, z, w, inv_diag, active, qmax, axpy, refresh,
                        shared_residual, rep.iterations);
    lcp_residual_value r = shared_residual(z);
    if (!(r.absolute < Eigen::NumTraits<double>::infinity())) {
      z.derived().setZero(n);  // diverged until W z + q overflows: give back z = 0
      r = shared_residual(z);
    }
    rep.set_residual(r);
    rep.status = lcp_classify(r, tolerance, lcp_status::iteration_limit);
    return rep;
  }
};

}  // namespace nsts
