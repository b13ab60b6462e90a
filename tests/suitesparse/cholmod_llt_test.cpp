// Unit tests of suitesparse/cholmod_llt.hpp (built only with the nsts::suitesparse component):
// solutions against Eigen's SimplicialLLT and by their own residual ‖Ax − b‖/‖b‖ on random
// sparse SPD matrices (n = 10, 1000) and a tridiagonal one (n = 100000), for each CHOLMOD method;
// the sparse right-hand side; refactorization on one pattern; non-SPD and other bad input
// rejected naming M̂; RAII and moves (run under ASan with detect_leaks=1); and sparse_delassus
// with cholmod_llt equal to the Eigen version.

#include "nsts/suitesparse/cholmod_llt.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <limits>
#include <nsts/lcp/sparse_delassus.hpp>
#include <string>
#include <type_traits>

#include "nsts_test_support.hpp"
#include "sparse_test_matrices.hpp"

#ifndef NSTS_HAS_CHOLMOD
#error "nsts::suitesparse must define NSTS_HAS_CHOLMOD"
#endif

namespace {

using nsts::cholmod_llt;
using nsts::cholmod_method;
using nsts_test::sparse;

static_assert(!std::is_copy_constructible<cholmod_llt>::value, "cholmod_llt owns CHOLMOD memory");
static_assert(!std::is_copy_assignable<cholmod_llt>::value, "cholmod_llt owns CHOLMOD memory");
static_assert(std::is_nothrow_move_constructible<cholmod_llt>::value, "movable");
static_assert(std::is_nothrow_move_assignable<cholmod_llt>::value, "movable");

double relative_residual(const sparse& A, const Eigen::MatrixXd& x, const Eigen::MatrixXd& b) {
  return (A * x - b).norm() / b.norm();
}

std::string method_name(const ::testing::TestParamInfo<cholmod_method>& info) {
  switch (info.param) {
    case cholmod_method::automatic: return "automatic";
    case cholmod_method::simplicial: return "simplicial";
    case cholmod_method::supernodal: return "supernodal";
  }
  return "unknown";
}

class CholmodLLT : public ::testing::TestWithParam<cholmod_method> {};

INSTANTIATE_TEST_SUITE_P(Methods, CholmodLLT,
                         ::testing::Values(cholmod_method::automatic, cholmod_method::simplicial,
                                           cholmod_method::supernodal),
                         method_name);

void expect_matches_eigen(const sparse& A, cholmod_method method, std::uint32_t seed) {
  const Eigen::Index n = A.rows();
  const cholmod_llt llt(A, method);
  ASSERT_TRUE(llt.factorized());
  ASSERT_EQ(llt.rows(), n);
  if (method == cholmod_method::supernodal) {
    EXPECT_TRUE(llt.is_supernodal());
  }
  if (method == cholmod_method::simplicial) {
    EXPECT_FALSE(llt.is_supernodal());
  }
  Eigen::SimplicialLLT<sparse> reference(A);
  ASSERT_EQ(reference.info(), Eigen::Success);

  const Eigen::VectorXd b = nsts_test::random_vector(n, -1.0, 1.0, seed);
  const Eigen::VectorXd x = llt.solve(b);
  const Eigen::VectorXd x_ref = reference.solve(b);
  EXPECT_LT(relative_residual(A, x, b), 1e-12) << "n = " << n;
  EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-10) << "n = " << n;

  // Several right-hand sides at once (a dense matrix), and an expression as input.
  Eigen::MatrixXd B(n, 3);
  for (Eigen::Index k = 0; k < 3; ++k) {
    B.col(k) = nsts_test::random_vector(n, -1, 1, seed + 1 + static_cast<std::uint32_t>(k));
  }
  const Eigen::MatrixXd X = llt.solve(B);
  ASSERT_EQ(X.cols(), 3);
  EXPECT_LT(relative_residual(A, X, B), 1e-12);
  const Eigen::VectorXd x2 = llt.solve(2.0 * b);
  EXPECT_LT((x2 - 2.0 * x).norm() / x.norm(), 1e-14);
}

TEST_P(CholmodLLT, SmallRandomMatchesEigen) {
  expect_matches_eigen(nsts_test::random_spd(10, 2, 1), GetParam(), 2);
}

TEST_P(CholmodLLT, RandomThousandMatchesEigen) {
  expect_matches_eigen(nsts_test::random_spd(1000, 4, 3), GetParam(), 4);
}

TEST_P(CholmodLLT, TridiagonalHundredThousandMatchesEigen) {
  expect_matches_eigen(nsts_test::tridiagonal_spd(100000, 5), GetParam(), 6);
}

TEST_P(CholmodLLT, LowerTriangleOnlyIsEnough) {
  const sparse A = nsts_test::random_spd(200, 3, 7);
  const sparse lower = A.triangularView<Eigen::Lower>();
  const Eigen::VectorXd b = nsts_test::random_vector(200, -1, 1, 8);
  const Eigen::VectorXd x = cholmod_llt(lower, GetParam()).solve(b);
  EXPECT_LT(relative_residual(A, x, b), 1e-12);
}

TEST_P(CholmodLLT, SparseRightHandSide) {
  const Eigen::Index n = 500;
  const sparse A = nsts_test::random_spd(n, 3, 9);
  const sparse B = nsts_test::random_jacobian(n, 40, 2, 10);
  const cholmod_llt llt(A, GetParam());
  const sparse X = llt.solve(B);
  ASSERT_EQ(X.rows(), n);
  ASSERT_EQ(X.cols(), 40);
  EXPECT_TRUE(X.isCompressed());
  EXPECT_TRUE(nsts_test::stores_no_zeros(X));
  const Eigen::MatrixXd Bd(B);
  EXPECT_LT(relative_residual(A, Eigen::MatrixXd(X), Bd), 1e-12);
  Eigen::SimplicialLLT<sparse> reference(A);
  const sparse X_ref = reference.solve(B);
  EXPECT_LT((Eigen::MatrixXd(X) - Eigen::MatrixXd(X_ref)).norm() / Eigen::MatrixXd(X_ref).norm(),
            1e-10);
  // A sparse right-hand side that is not compressed is accepted too.
  sparse uncompressed = B;
  uncompressed.coeffRef(0, 0) += 1.0;  // insert, leaving the matrix uncompressed
  ASSERT_FALSE(uncompressed.isCompressed());
  EXPECT_LT(
      relative_residual(A, Eigen::MatrixXd(llt.solve(uncompressed)), Eigen::MatrixXd(uncompressed)),
      1e-12);
}

TEST_P(CholmodLLT, RefactorizationOnTheSamePattern) {
  const Eigen::Index n = 1000;
  const sparse A1 = nsts_test::random_spd(n, 4, 11);
  sparse A2 = A1;
  // New values on the same pattern: A2 = 2 A1 + I (still SPD, pattern unchanged).
  A2 *= 2.0;
  for (Eigen::Index i = 0; i < n; ++i) A2.coeffRef(i, i) += 1.0;
  ASSERT_EQ(A2.nonZeros(), A1.nonZeros());
  const Eigen::VectorXd b = nsts_test::random_vector(n, -1, 1, 12);

  cholmod_llt llt(GetParam());
  EXPECT_FALSE(llt.factorized());
  llt.analyze_pattern(A1);
  EXPECT_FALSE(llt.factorized());
  EXPECT_GE(llt.factor_nonzeros(), static_cast<double>(n));
  llt.factorize(A1);
  EXPECT_LT(relative_residual(A1, llt.solve(b), b), 1e-12);
  llt.factorize(A2);
  EXPECT_LT(relative_residual(A2, llt.solve(b), b), 1e-12);
  llt.factorize(A1);
  EXPECT_LT(relative_residual(A1, llt.solve(b), b), 1e-12);

  // A different pattern needs a new analysis: factorize refuses it, naming M̂.
  const sparse other = nsts_test::random_spd(n, 4, 13);
  nsts_test::expect_invalid([&] { llt.factorize(other); }, "M̂ has a sparsity pattern");
  nsts_test::expect_invalid([&] { llt.factorize(nsts_test::random_spd(n + 1, 4, 11)); },
                            "M̂ has a sparsity pattern");
  llt.compute(other);
  EXPECT_LT(relative_residual(other, llt.solve(b), b), 1e-12);
}

TEST_P(CholmodLLT, NotPositiveDefiniteThrowsNamingTheMatrixAndColumn) {
  // Diagonally dominant but with a negative diagonal entry at column 37: indefinite.
  const Eigen::Index n = 300;
  sparse A = nsts_test::random_spd(n, 3, 14);
  A.coeffRef(37, 37) = -A.coeff(37, 37);
  cholmod_llt llt(GetParam());
  llt.analyze_pattern(A);
  try {
    llt.factorize(A);
    ADD_FAILURE() << "an indefinite M̂ was factorized";
  } catch (const nsts::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("M̂ is not positive definite (CHOLMOD status 1"), std::string::npos)
        << message;
    // Columns before 37 in the elimination order form a diagonally dominant (SPD) block, so
    // the first non-positive pivot is column 37's, reported in M̂'s own numbering.
    EXPECT_NE(message.find("column 37)"), std::string::npos) << message;
  }
  EXPECT_FALSE(llt.factorized());
  nsts_test::expect_invalid([&] { llt.solve(Eigen::VectorXd::Ones(n)); }, "no factorization");
  // The analysis survives: an SPD matrix on the same pattern factorizes.
  A.coeffRef(37, 37) = -A.coeff(37, 37);
  llt.factorize(A);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  EXPECT_LT(relative_residual(A, llt.solve(b), b), 1e-12);
}

TEST_P(CholmodLLT, NotPositiveDefiniteColumnIsTheOriginalOne) {
  // Diagonal matrix, one negative entry: the failure is at that column whatever the ordering.
  const Eigen::Index n = 8;
  sparse A(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    A.insert(i, i) = i == 5 ? -1.0 : 1.0 + static_cast<double>(i);
  A.makeCompressed();
  nsts_test::expect_invalid([&] { cholmod_llt(A, GetParam()); },
                            "M̂ is not positive definite (CHOLMOD status 1 CHOLMOD_NOT_POSDEF, "
                            "column 5)");
}

TEST_P(CholmodLLT, ZeroMatrixIsNotPositiveDefinite) {
  nsts_test::expect_invalid([&] { cholmod_llt(sparse(3, 3), GetParam()); },
                            "M̂ is not positive definite");
}

TEST_P(CholmodLLT, IndefiniteThatLDLtWouldAcceptIsRejected) {
  // diag(1, −1) has an L D Lᵀ factorization; CHOLMOD's default simplicial LDLᵀ takes it silently.
  sparse A(2, 2);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = -1.0;
  A.makeCompressed();
  nsts_test::expect_invalid([&] { cholmod_llt(A, GetParam()); }, "M̂ is not positive definite");
}

TEST(CholmodLLTInput, RejectsBadInput) {
  sparse rectangular(3, 4);
  rectangular.insert(0, 0) = 1.0;
  nsts_test::expect_invalid([&] { cholmod_llt{rectangular}; }, "M̂ must be square, is 3×4");
  sparse A = nsts_test::tridiagonal_spd(5, 15);
  A.coeffRef(2, 1) = std::numeric_limits<double>::quiet_NaN();
  nsts_test::expect_invalid([&] { cholmod_llt{A}; }, "M̂(2, 1) = nan");
  const cholmod_llt llt(nsts_test::tridiagonal_spd(5, 16));
  nsts_test::expect_invalid([&] { llt.solve(Eigen::VectorXd::Ones(4)); },
                            "b (rows) has size 4, expected 5");
  nsts_test::expect_invalid([&] { llt.solve(sparse(6, 2)); }, "B (rows) has size 6, expected 5");
  cholmod_llt empty;
  nsts_test::expect_invalid([&] { empty.solve(Eigen::VectorXd::Ones(5)); }, "no factorization");
  nsts_test::expect_invalid([&] { empty.factorize(nsts_test::tridiagonal_spd(5, 16)); },
                            "no analysis");
}

TEST(CholmodLLTInput, EmptyAndZeroColumnCases) {
  const cholmod_llt none{sparse(0, 0)};
  EXPECT_TRUE(none.factorized());
  EXPECT_EQ(none.solve(Eigen::VectorXd(0)).size(), 0);
  EXPECT_EQ(none.solve(sparse(0, 3)).cols(), 3);
  const cholmod_llt llt(nsts_test::tridiagonal_spd(4, 17));
  EXPECT_EQ(llt.solve(Eigen::MatrixXd(4, 0)).cols(), 0);
  EXPECT_EQ(llt.solve(sparse(4, 0)).cols(), 0);
}

TEST(CholmodLLTOwnership, MovesTransferTheFactorization) {
  const sparse A = nsts_test::random_spd(100, 3, 18);
  const Eigen::VectorXd b = nsts_test::random_vector(100, -1, 1, 19);
  cholmod_llt first(A);
  const Eigen::VectorXd x = first.solve(b);

  cholmod_llt second(std::move(first));
  EXPECT_TRUE(second.factorized());
  EXPECT_EQ(second.solve(b), x);
  EXPECT_FALSE(first.factorized());  // NOLINT(bugprone-use-after-move): moved-from is empty
  EXPECT_EQ(first.rows(), 0);        // NOLINT(bugprone-use-after-move)

  // Move-assigning over a factorized object frees its factor (ASan's leak check sees it).
  cholmod_llt third(nsts_test::tridiagonal_spd(50, 20));
  third = std::move(second);
  EXPECT_EQ(third.solve(b), x);

  // A moved-from object can be used again.
  first.compute(nsts_test::tridiagonal_spd(30, 21));  // NOLINT(bugprone-use-after-move)
  const Eigen::VectorXd c = Eigen::VectorXd::Ones(30);
  EXPECT_LT(relative_residual(nsts_test::tridiagonal_spd(30, 21), first.solve(c), c), 1e-12);

  // Many objects created and destroyed, some after a failure: nothing may leak.
  sparse indefinite = nsts_test::tridiagonal_spd(40, 22);
  indefinite.coeffRef(10, 10) = -1.0;
  for (int k = 0; k < 20; ++k) {
    cholmod_llt scratch(A);
    EXPECT_THROW(scratch.compute(indefinite), nsts::invalid_argument);
  }
}

TEST(CholmodSparseDelassus, EqualsTheEigenVersion) {
  // A column of 300 beads with springs (tridiagonal M̂, dense W) and random contacts on a
  // random SPD M̂: the CHOLMOD and the SimplicialLLT Delassus matrices agree to 1e-12.
  struct problem {
    sparse M, G;
  };
  const problem problems[] = {
      {nsts_test::tridiagonal_spd(300, 23), nsts_test::bead_column_jacobian(300)},
      {nsts_test::random_spd(400, 3, 24), nsts_test::random_jacobian(400, 60, 3, 25)},
  };
  for (const auto& [M, G] : problems) {
    for (const cholmod_method method :
         {cholmod_method::automatic, cholmod_method::simplicial, cholmod_method::supernodal}) {
      const cholmod_llt llt(M, method);
      Eigen::SimplicialLLT<sparse> reference(M);
      const sparse W = nsts::sparse_delassus(G, llt);
      const sparse W_ref = nsts::sparse_delassus(G, reference);
      EXPECT_TRUE(nsts_test::bit_symmetric(W));
      EXPECT_TRUE(nsts_test::stores_no_zeros(W));
      EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), Eigen::MatrixXd(W_ref)),
                1e-12);
    }
  }
  // Diagonal M̂ through CHOLMOD equals the diagonal overload (and keeps W tridiagonal).
  const Eigen::VectorXd m = nsts_test::random_vector(1000, 0.5, 2.0, 26);
  sparse M(1000, 1000);
  for (Eigen::Index i = 0; i < 1000; ++i) M.insert(i, i) = m(i);
  M.makeCompressed();
  const sparse G = nsts_test::bead_column_jacobian(1000);
  const sparse W = nsts::sparse_delassus(G, cholmod_llt(M));
  const sparse W_diag = nsts::sparse_delassus(G, m);
  EXPECT_EQ(W.nonZeros(), 3 * 1000 - 2);
  EXPECT_LT(nsts_test::relative_max_difference(Eigen::MatrixXd(W), Eigen::MatrixXd(W_diag)), 1e-14);
  nsts_test::expect_invalid(
      [&] { nsts::sparse_delassus(nsts_test::bead_column_jacobian(999), cholmod_llt(M)); },
      "G has 999 rows, expected 1000");
}

}  // namespace
