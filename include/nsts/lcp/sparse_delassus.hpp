#pragma once
/// @file
/// Sparse Delassus matrix `W = Gᵀ M̂⁻¹ G` of many contacts (Eigen only; no SuiteSparse needed).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cmath>
#include <nsts/core/errors.hpp>
#include <string>
#include <type_traits>
#include <utility>

namespace nsts {

namespace detail {

template <class Factorization, class = void>
struct has_sparse_solve : std::false_type {};
template <class Factorization>
struct has_sparse_solve<Factorization,
                        std::enable_if_t<std::is_constructible<
                            Eigen::SparseMatrix<double>,
                            decltype(std::declval<const Factorization&>().solve(
                                std::declval<const Eigen::SparseMatrix<double>&>()))>::value>>
    : std::true_type {};

template <class Factorization, class = void>
struct has_rows : std::false_type {};
template <class Factorization>
struct has_rows<Factorization,
                std::void_t<decltype(Eigen::Index(std::declval<const Factorization&>().rows()))>>
    : std::true_type {};

// Eigen's factorizations report failure through info(); nsts::cholmod_llt throws instead.
template <class Factorization, class = void>
struct has_info : std::false_type {};
template <class Factorization>
struct has_info<Factorization, std::void_t<decltype(std::declval<const Factorization&>().info() ==
                                                    Eigen::Success)>> : std::true_type {};

inline void require_finite_entries(const char* name, const Eigen::SparseMatrix<double>& A) {
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      if (!std::isfinite(it.value())) {
        throw invalid_argument(std::string(name) + "(" + std::to_string(it.row()) + ", " +
                               std::to_string(j) + ") = " + format_value(it.value()) +
                               ": must be finite");
      }
    }
  }
}

// W ← ½(W + Wᵀ), then drop the exact zeros. Floating-point products make W(i, j) and W(j, i)
// differ in the last bits; the mean is symmetric bit for bit (a + b = b + a), so the pattern and
// the values of the result are symmetric, which the LCP backends may rely on.
inline Eigen::SparseMatrix<double> symmetric_without_zeros(const Eigen::SparseMatrix<double>& W) {
  const Eigen::SparseMatrix<double> Wt = W.transpose();
  Eigen::SparseMatrix<double> S = 0.5 * (W + Wt);
  S.prune([](Eigen::Index, Eigen::Index, double value) { return value != 0.0; });
  S.makeCompressed();
  return S;
}

}  // namespace detail

/// Delassus matrix `W = Gᵀ diag(m)⁻¹ G` for a diagonal mass: `G` is the n×m sparse constraint
/// Jacobian of m contacts (column α is the normal of contact α in generalized coordinates, as in
/// `U = Gᵀ v`), `m_diag` the n diagonal entries of `M` (called `m` in error messages); `W` is
/// m×m.
///
/// Cost: O(nnz(G)) to scale the rows of `G`, plus the sparse product, O(Σ_k r_k²) with `r_k` the
/// number of contacts touching degree of freedom k — O(nnz(G)) when each degree of freedom has
/// a bounded number of contacts (a column of N beads: r_k ≤ 2, `W` tridiagonal with 3N − 2
/// entries). `W(α, β) ≠ 0` only for contacts α, β sharing a degree of freedom: no fill-in.
///
/// Guarantees: `W` is symmetric bit for bit, stores no exact zeros (a cancellation such as two
/// orthogonal normals on one body leaves no entry) and is compressed.
/// Throws nsts::invalid_argument naming `m` (size other than `G.rows()`, an entry not finite
/// and > 0) or `G` (a non-finite stored entry).
inline Eigen::SparseMatrix<double> sparse_delassus(const Eigen::SparseMatrix<double>& G,
                                                   const Eigen::VectorXd& m_diag) {
  if (m_diag.size() != G.rows()) {
    throw invalid_argument("m has size " + std::to_string(m_diag.size()) + ", expected " +
                           std::to_string(G.rows()) + " (the rows of G)");
  }
  for (Eigen::Index k = 0; k < m_diag.size(); ++k) {
    if (!(m_diag(k) > 0.0) || !std::isfinite(m_diag(k))) {
      detail::require_positive(("m[" + std::to_string(k) + "]").c_str(), m_diag(k));
    }
  }
  detail::require_finite_entries("G", G);
  Eigen::SparseMatrix<double> MinvG = G;  // diag(m)⁻¹ G: row k of G divided by m_k
  for (Eigen::Index j = 0; j < MinvG.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(MinvG, j); it; ++it) {
      it.valueRef() /= m_diag(it.row());
    }
  }
  const Eigen::SparseMatrix<double> W = G.transpose() * MinvG;
  return detail::symmetric_without_zeros(W);
}

/// Delassus matrix `W = Gᵀ M̂⁻¹ G` (m×m) for a general symmetric positive definite `M̂`, given
/// its factorization.
///
/// @tparam Factorization provides `rows()` (the size n of `M̂`) and `solve(B)` for a sparse
/// `Eigen::SparseMatrix<double>` right-hand side, returning `M̂⁻¹ B` as something an
/// `Eigen::SparseMatrix<double>` can be built from. Models: `Eigen::SimplicialLLT<
/// Eigen::SparseMatrix<double>>` (and LDLT), `nsts::cholmod_llt` (cholmod_spsolve; optional
/// component nsts::suitesparse). If it has `info()`, it must report `Eigen::Success`.
///
/// Fill-in: `X = M̂⁻¹ G` is formed explicitly (n×m). Column α of `X` is nonzero on every degree
/// of freedom coupled to contact α through `M̂`'s graph (the rows reachable from G's column in
/// the elimination tree of `L`), so `X` and `W` fill in: for a block-diagonal `M̂` (rigid
/// bodies) W(α, β) ≠ 0 only for contacts on a common body, as with a diagonal mass; for an
/// irreducible `M̂` (`M + h²K` with springs between all beads of a column) `M̂⁻¹` is dense and
/// so are `X` (n·m entries) and `W` (m² entries). Keep this for moderate sizes, or for masses
/// whose blocks do not couple many contacts; for a diagonal mass use the overload above.
/// Memory and time grow with nnz(X) and with the flops of the product `Gᵀ X`.
///
/// Guarantees as for the diagonal overload: bit-symmetric, no exact zeros, compressed.
/// Throws nsts::invalid_argument naming `G` (rows other than `llt.rows()`, a non-finite stored
/// entry) or `M̂` (a factorization whose `info()` reports failure).
template <class Factorization,
          // A dense vector expression (VectorXd::Ones(n), 1 / v, ...) is a diagonal mass.
          std::enable_if_t<!std::is_base_of<Eigen::MatrixBase<Factorization>, Factorization>::value,
                           int> = 0>
Eigen::SparseMatrix<double> sparse_delassus(const Eigen::SparseMatrix<double>& G,
                                            const Factorization& llt) {
  static_assert(detail::has_rows<Factorization>::value,
                "sparse_delassus: the Factorization must provide rows() (the size of M̂)");
  static_assert(detail::has_sparse_solve<Factorization>::value,
                "sparse_delassus: the Factorization must provide solve(const "
                "Eigen::SparseMatrix<double>&) returning M̂⁻¹B convertible to "
                "Eigen::SparseMatrix<double>");
  if constexpr (detail::has_info<Factorization>::value) {
    if (llt.info() != Eigen::Success) {
      throw invalid_argument(
          "M̂: its factorization failed (not positive definite?); sparse_delassus needs a "
          "successful one");
    }
  }
  if (Eigen::Index(llt.rows()) != G.rows()) {
    throw invalid_argument("G has " + std::to_string(G.rows()) + " rows, expected " +
                           std::to_string(Eigen::Index(llt.rows())) +
                           " (the size of the factorized M̂)");
  }
  detail::require_finite_entries("G", G);
  const Eigen::SparseMatrix<double> X = llt.solve(G);  // M̂⁻¹ G
  const Eigen::SparseMatrix<double> W = G.transpose() * X;
  return detail::symmetric_without_zeros(W);
}

}  // namespace nsts
