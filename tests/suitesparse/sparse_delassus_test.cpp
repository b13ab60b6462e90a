// Unit tests of lcp/sparse_delassus.hpp that need no SuiteSparse (this executable links
// nsts::nsts only): the diagonal-mass W = Gᵀ diag(m)⁻¹ G against a dense computation and against
// the hand formula of a column of beads, and the general W = Gᵀ M̂⁻¹ G with Eigen's
// SimplicialLLT against a dense Cholesky. The CHOLMOD variant is in cholmod_llt_test.cpp.

#include "nsts/lcp/sparse_delassus.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <limits>
#include <nsts/scenes/bead_column.hpp>

#include "nsts_test_support.hpp"
#include "sparse_test_matrices.hpp"

namespace {

using nsts_test::sparse;

// The m×m Delassus matrix of a column of N beads with masses m: W(0,0) = 1/m₀,
// W(α,α) = 1/m_{α−1} + 1/m_α, W(α−1,α) = W(α,α−1) = −1/m_{α−1}; nothing else.
Eigen::MatrixXd bead_column_delassus(const Eigen::VectorXd& m) {
  const Eigen::Index N = m.size();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(N, N);
  W(0, 0) = 1.0 / m(0);
  for (Eigen::Index a = 1; a < N; ++a) {
    W(a, a) = 1.0 / m(a - 1) + 1.0 / m(a);
    W(a - 1, a) = W(a, a - 1) = -1.0 / m(a - 1);
  }
  return W;
}

TEST(SparseDelassusDiagonal, MatchesDenseComputation) {
  const sparse G = nsts_test::random_jacobian(9, 6, 3, 11);
  const Eigen::VectorXd m = nsts_test::random_vector(9, 0.5, 3.0, 12);
  const sparse W = nsts::sparse_delassus(G, m);
  const Eigen::MatrixXd Gd(G);
  const Eigen::MatrixXd expected = Gd.transpose() * m.cwiseInverse().asDiagonal() * Gd;
  ASSERT_EQ(W.rows(), 6);
  ASSERT_EQ(W.cols(), 6);
  EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), expected), 1e-14);
  EXPECT_TRUE(nsts_test::bit_symmetric(W));
  EXPECT_TRUE(nsts_test::stores_no_zeros(W));
  EXPECT_TRUE(W.isCompressed());
}

TEST(SparseDelassusDiagonal, BeadColumnIsTridiagonalWithTheHandFormula) {
  for (const Eigen::Index N :
       {Eigen::Index(1), Eigen::Index(2), Eigen::Index(7), Eigen::Index(100000)}) {
    const sparse G = nsts_test::bead_column_jacobian(N);
    const Eigen::VectorXd m = nsts_test::random_vector(N, 0.5, 2.0, 21);
    const sparse W = nsts::sparse_delassus(G, m);
    ASSERT_EQ(W.rows(), N);
    EXPECT_EQ(W.nonZeros(), 3 * N - 2) << "N = " << N;
    EXPECT_TRUE(nsts_test::bit_symmetric(W));
    // Entry by entry against the formula, and nothing outside the three diagonals.
    double worst = 0.0;
    for (Eigen::Index j = 0; j < W.outerSize(); ++j) {
      for (sparse::InnerIterator it(W, j); it; ++it) {
        const Eigen::Index i = it.row();
        ASSERT_LE(std::abs(i - j), 1) << "entry (" << i << ", " << j << ") outside the band";
        double expected = 0.0;
        if (i == j) {
          expected = j == 0 ? 1.0 / m(0) : 1.0 / m(j - 1) + 1.0 / m(j);
        } else {
          expected = -1.0 / m(std::min(i, j));
        }
        worst = std::max(worst, std::abs(it.value() - expected) / std::abs(expected));
      }
    }
    EXPECT_LT(worst, 1e-15) << "N = " << N;
    if (N <= 7) {
      EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), bead_column_delassus(m)),
                1e-15);
    }
  }
}

TEST(SparseDelassusDiagonal, BeadColumnSceneJacobian) {
  // The scene's own H (equal masses): W = (1/m) tridiag(−1, 2, −1) with W(0,0) = 1/m.
  nsts::scenes::bead_column_parameters p;
  p.beads = 12;
  p.m = 0.25;
  const auto model = nsts::scenes::make_bead_column(p);
  const sparse& H = model.constraints().jacobian();
  const Eigen::VectorXd m = Eigen::VectorXd::Constant(p.beads, p.m);
  const sparse W = nsts::sparse_delassus(H, m);
  EXPECT_EQ(W.nonZeros(), 3 * p.beads - 2);
  EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), bead_column_delassus(m)), 1e-15);
}

TEST(SparseDelassusDiagonal, DropsExactZeros) {
  // Two contacts on one body with orthogonal normals (1, 1) and (1, −1), unit masses:
  // W(0,1) = 1·1 + 1·(−1) = 0 exactly, so only the diagonal is stored.
  sparse G(2, 2);
  G.insert(0, 0) = 1.0;
  G.insert(1, 0) = 1.0;
  G.insert(0, 1) = 1.0;
  G.insert(1, 1) = -1.0;
  G.makeCompressed();
  const sparse W = nsts::sparse_delassus(G, Eigen::VectorXd::Ones(2));
  EXPECT_EQ(W.nonZeros(), 2);
  EXPECT_EQ(W.coeff(0, 0), 2.0);
  EXPECT_EQ(W.coeff(1, 1), 2.0);
  EXPECT_TRUE(nsts_test::stores_no_zeros(W));
}

TEST(SparseDelassusDiagonal, NoContacts) {
  const sparse G(5, 0);
  const sparse W = nsts::sparse_delassus(G, Eigen::VectorXd::Ones(5));
  EXPECT_EQ(W.rows(), 0);
  EXPECT_EQ(W.cols(), 0);
}

TEST(SparseDelassusDiagonal, RejectsBadInput) {
  const sparse G = nsts_test::bead_column_jacobian(4);
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(G, Eigen::VectorXd::Ones(3)); },
                            "m has size 3, expected 4");
  Eigen::VectorXd m = Eigen::VectorXd::Ones(4);
  m(2) = 0.0;
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(G, m); }, "m[2] = 0");
  m(2) = -1.0;
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(G, m); }, "m[2] = -1");
  m(2) = std::numeric_limits<double>::quiet_NaN();
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(G, m); }, "m[2]");
  sparse bad = G;
  bad.coeffRef(1, 1) = std::numeric_limits<double>::infinity();
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(bad, Eigen::VectorXd::Ones(4)); },
                            "G(1, 1) = inf");
}

// M̂ = M + h²K for a column of beads joined by springs: tridiagonal, irreducible (M̂⁻¹ dense).
sparse spring_column_iteration_matrix(Eigen::Index N) { return nsts_test::tridiagonal_spd(N, 31); }

TEST(SparseDelassusGeneral, SimplicialLLTMatchesDenseCholesky) {
  const Eigen::Index n = 30;
  const sparse M = spring_column_iteration_matrix(n);
  const sparse G = nsts_test::random_jacobian(n, 12, 2, 32);
  Eigen::SimplicialLLT<sparse> llt(M);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const sparse W = nsts::sparse_delassus(G, llt);
  const Eigen::MatrixXd Gd(G);
  const Eigen::MatrixXd expected = Gd.transpose() * Eigen::MatrixXd(M).llt().solve(Gd);
  EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), expected), 1e-12);
  EXPECT_TRUE(nsts_test::bit_symmetric(W));
  EXPECT_TRUE(nsts_test::stores_no_zeros(W));
}

TEST(SparseDelassusGeneral, DiagonalMassAgreesWithTheDiagonalOverload) {
  const Eigen::Index n = 50;
  const Eigen::VectorXd m = nsts_test::random_vector(n, 0.5, 2.0, 41);
  sparse M(n, n);
  for (Eigen::Index i = 0; i < n; ++i) M.insert(i, i) = m(i);
  M.makeCompressed();
  const sparse G = nsts_test::bead_column_jacobian(n);
  Eigen::SimplicialLDLT<sparse> ldlt(M);
  const sparse general = nsts::sparse_delassus(G, ldlt);
  const sparse diagonal = nsts::sparse_delassus(G, m);
  EXPECT_EQ(general.nonZeros(), diagonal.nonZeros());
  EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(general), Eigen::MatrixXd(diagonal)),
            1e-14);
}

TEST(SparseDelassusGeneral, IrreducibleMassFillsIn) {
  // The documented fill-in: a tridiagonal (irreducible) M̂ gives a dense W for the bead column.
  const Eigen::Index n = 20;
  Eigen::SimplicialLLT<sparse> llt(spring_column_iteration_matrix(n));
  const sparse W = nsts::sparse_delassus(nsts_test::bead_column_jacobian(n), llt);
  EXPECT_EQ(W.nonZeros(), n * n);
}

TEST(SparseDelassusGeneral, RejectsBadInput) {
  Eigen::SimplicialLLT<sparse> llt(spring_column_iteration_matrix(6));
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(nsts_test::bead_column_jacobian(5), llt); },
                            "G has 5 rows, expected 6");
  sparse G = nsts_test::bead_column_jacobian(6);
  G.coeffRef(0, 0) = std::numeric_limits<double>::quiet_NaN();
  nsts_test::expect_invalid([&] { nsts::sparse_delassus(G, llt); }, "G(0, 0) = nan");
  // A failed factorization (indefinite M̂) is refused, naming M̂.
  sparse indefinite = spring_column_iteration_matrix(6);
  indefinite.coeffRef(3, 3) = -5.0;
  Eigen::SimplicialLLT<sparse> failed(indefinite);
  ASSERT_NE(failed.info(), Eigen::Success);
  nsts_test::expect_invalid(
      [&] { nsts::sparse_delassus(nsts_test::bead_column_jacobian(6), failed); }, "M̂");
}

}  // namespace
