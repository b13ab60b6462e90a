#pragma once
// Test matrices for tests/suitesparse (not part of the library): random sparse SPD matrices,
// well-conditioned tridiagonal ones, and contact Jacobians (a column of beads, random contacts).
// Fixed seeds: every run sees the same matrices.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace nsts_test {

using sparse = Eigen::SparseMatrix<double>;

/// Symmetric, strictly diagonally dominant with a positive diagonal (hence SPD), about
/// `per_column` off-diagonal entries per column at random places; both triangles stored.
inline sparse random_spd(Eigen::Index n, int per_column, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Eigen::Index> row(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd row_sums = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (int k = 0; k < per_column; ++k) {
      const Eigen::Index i = row(rng);
      if (i == j) continue;
      const double v = value(rng);
      entries.emplace_back(i, j, v);
      entries.emplace_back(j, i, v);
      row_sums(i) += std::abs(v);
      row_sums(j) += std::abs(v);
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    entries.emplace_back(j, j, row_sums(j) + 0.5 + std::abs(value(rng)));
  }
  sparse A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());  // duplicates summed: still symmetric
  return A;
}

/// Tridiagonal SPD matrix, diagonal in [3, 4], off-diagonal in [−1, 0): condition number ≤ 4.
inline sparse tridiagonal_spd(Eigen::Index n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(3 * n));
  for (Eigen::Index j = 0; j < n; ++j) {
    entries.emplace_back(j, j, 3.0 + unit(rng));
    if (j + 1 < n) {
      const double off = -unit(rng) - 1e-3;
      entries.emplace_back(j + 1, j, off);
      entries.emplace_back(j, j + 1, off);
    }
  }
  sparse A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

/// The column of N beads on a line (DOF i = height of bead i): contact 0 is ground–bead 0
/// (normal e₀), contact α ≥ 1 is bead α−1–bead α (normal e_α − e_{α−1}). G is N×N with +1 on the
/// diagonal and −1 above it.
inline sparse bead_column_jacobian(Eigen::Index N) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.emplace_back(0, 0, 1.0);
  for (Eigen::Index a = 1; a < N; ++a) {
    entries.emplace_back(a, a, 1.0);
    entries.emplace_back(a - 1, a, -1.0);
  }
  sparse G(N, N);
  G.setFromTriplets(entries.begin(), entries.end());
  return G;
}

/// n×m Jacobian, each contact touching `per_contact` random degrees of freedom.
inline sparse random_jacobian(Eigen::Index n, Eigen::Index m, int per_contact, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Eigen::Index> row(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index a = 0; a < m; ++a) {
    for (int k = 0; k < per_contact; ++k) entries.emplace_back(row(rng), a, value(rng));
  }
  sparse G(n, m);
  G.setFromTriplets(entries.begin(), entries.end());
  return G;
}

/// Random vector of `n` entries in [lo, hi].
inline Eigen::VectorXd random_vector(Eigen::Index n, double lo, double hi, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(lo, hi);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = value(rng);
  return v;
}

/// True when every stored value is nonzero (no explicit zeros kept).
inline bool stores_no_zeros(const sparse& A) {
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) {
    if (A.valuePtr()[k] == 0.0) return false;
  }
  return true;
}

/// True when A equals Aᵀ bit for bit, pattern included.
inline bool bit_symmetric(const sparse& A) {
  const sparse At = A.transpose();
  if (At.nonZeros() != A.nonZeros()) return false;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
    sparse::InnerIterator a(A, j), b(At, j);
    for (; a && b; ++a, ++b) {
      if (a.row() != b.row() || a.value() != b.value()) return false;
    }
    if (a || b) return false;
  }
  return true;
}

/// ‖A − B‖_max / ‖B‖_max on dense copies (small matrices).
inline double relative_max_difference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff();
}

}  // namespace nsts_test
