// Unit tests of the in-place LU of the RK hybrids' stage system (rk_stages.hpp: lu_in_place,
// lu_solve_in_place), used with run-time sizes on a view of storage kept for the largest
// closed set. Checked against Eigen::PartialPivLU, whose unblocked elimination it follows:
// the same factors, row swaps and solution to the last bit up to size 16 (where Eigen does not
// block), and to round-off beyond (panels of 16, several of them and a partial last one); the
// residual; pivoting on a zero diagonal; a view of larger storage, whose entries outside the
// view are left alone; a zero column left as is; no heap, under Eigen's guard, up to size 300.

#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include <nsts/integrators/detail/rk_stages.hpp>

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using pivot_vector = Eigen::Matrix<Index, Eigen::Dynamic, 1>;

// A nonsymmetric matrix that needs row swaps (small diagonal), deterministic.
MatrixXd test_matrix(Index n) {
  MatrixXd A(n, n);
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < n; ++j) {
      A(i, j) = std::sin(1.0 + 3.0 * static_cast<double>(i) + 7.0 * static_cast<double>(j * j));
    }
    A(i, i) *= 1e-3;
  }
  return A;
}

VectorXd test_rhs(Index n) {
  VectorXd b(n);
  for (Index i = 0; i < n; ++i) b(i) = std::cos(2.0 * static_cast<double>(i) + 0.5);
  return b;
}

// x = A⁻¹b by lu_in_place on a copy of A (its factors left in `lu`, its row swaps in `piv`)
// and lu_solve_in_place.
VectorXd factor_and_solve(const MatrixXd& A, const VectorXd& b, MatrixXd& lu, pivot_vector& piv) {
  lu = A;
  piv.resize(A.rows());
  nsts::detail::lu_in_place(lu, piv);
  VectorXd x = b;
  nsts::detail::lu_solve_in_place(lu, piv, x);
  return x;
}

// Up to size 16: the same factors, row swaps and solution as PartialPivLU, to the last bit.
// Beyond (panels of 16: one and a bit, several, a partial last one): the solution to round-off
// of the condition number, and a backward-stable residual, at every size.
TEST(RkStageLu, AgreesWithPartialPivLu) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (Index n : {1, 2, 3, 6, 12, 16, 17, 40, 90, 300}) {
    SCOPED_TRACE(n);
    const MatrixXd A = test_matrix(n);
    const VectorXd b = test_rhs(n);
    MatrixXd lu;
    pivot_vector piv;
    const VectorXd x = factor_and_solve(A, b, lu, piv);
    const Eigen::PartialPivLU<MatrixXd> ref(A);
    EXPECT_LT((A * x - b).norm(), 64.0 * eps * A.norm() * x.norm());
    if (n <= 16) {
      EXPECT_TRUE(lu == ref.matrixLU()) << "factors differ";
      // The same permutation: the row swaps applied to the identity give ref's P.
      MatrixXd P = MatrixXd::Identity(n, n);
      for (Index j = 0; j < n; ++j) P.row(j).swap(P.row(piv(j)));
      EXPECT_TRUE(P == ref.permutationP().toDenseMatrix().cast<double>());
      EXPECT_TRUE(x == ref.solve(b)) << "solutions differ";
    } else {
      const VectorXd y = ref.solve(b);
      const double cond = A.norm() * A.inverse().norm();
      EXPECT_LT((x - y).norm(), 64.0 * eps * cond * y.norm());
    }
  }
}

TEST(RkStageLu, PivotsOnAZeroDiagonal) {
  MatrixXd A(3, 3);
  A << 0, 2, 1,  //
      1, 0, 3,   //
      4, 1, 0;
  const VectorXd b = (VectorXd(3) << 1, 2, 3).finished();
  MatrixXd lu;
  pivot_vector piv;
  const VectorXd x = factor_and_solve(A, b, lu, piv);
  EXPECT_EQ(piv(0), 2);
  EXPECT_LT((A * x - b).lpNorm<Eigen::Infinity>(), 1e-14);
}

// The use with run-time sizes: the leading nz × nz block of storage for a larger system and
// the first nz pivots; the storage outside the view is untouched.
TEST(RkStageLu, WorksOnAViewOfLargerStorage) {
  const Index cap = 20;
  MatrixXd storage = MatrixXd::Constant(cap, cap, 7.0);
  pivot_vector pivots = pivot_vector::Constant(cap, -1);
  for (Index nz : {5, 12, 3}) {
    SCOPED_TRACE(nz);
    const MatrixXd A = test_matrix(nz);
    const VectorXd b = test_rhs(nz);
    auto J = storage.topLeftCorner(nz, nz);
    J = A;
    nsts::detail::lu_in_place(J, pivots.head(nz));
    VectorXd x = b;
    nsts::detail::lu_solve_in_place(storage.topLeftCorner(nz, nz), pivots.head(nz), x);
    EXPECT_TRUE(x == A.partialPivLu().solve(b));
    EXPECT_TRUE((storage.rightCols(cap - 12).array() == 7.0).all());
    EXPECT_TRUE((storage.bottomRows(cap - 12).array() == 7.0).all());
    EXPECT_TRUE((pivots.tail(cap - 12).array() == -1).all());
  }
}

// A zero column is left as is (no division by its zero pivot), as in PartialPivLU: the
// factorization completes, and a solve then gives a non-finite answer (what the stage
// Newton's finiteness check catches).
TEST(RkStageLu, ZeroColumnIsLeftAsIs) {
  MatrixXd A(3, 3);
  A << 1, 0, 2,  //
      3, 0, 1,   //
      2, 0, 5;
  MatrixXd lu;
  pivot_vector piv;
  const VectorXd x = factor_and_solve(A, VectorXd::Ones(3), lu, piv);
  EXPECT_TRUE(lu.allFinite());
  EXPECT_EQ(piv(1), 1);
  EXPECT_TRUE(lu == Eigen::PartialPivLU<MatrixXd>(A).matrixLU());
  EXPECT_FALSE(x.allFinite());
}

// Factorization and solve on a view of kept storage allocate nothing (the blocked products'
// buffers are on the stack at these sizes).
TEST(RkStageLu, AllocatesNothing) {
  for (Index nz : {12, 100, 300}) {
    SCOPED_TRACE(nz);
    const MatrixXd A = test_matrix(nz);
    MatrixXd storage(320, 320);
    pivot_vector pivots(320);
    VectorXd x = test_rhs(nz);
    auto J = storage.topLeftCorner(nz, nz);
    J = A;
    Eigen::internal::set_is_malloc_allowed(false);
    nsts::detail::lu_in_place(J, pivots.head(nz));
    nsts::detail::lu_solve_in_place(storage.topLeftCorner(nz, nz), pivots.head(nz), x);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_LT((A * x - test_rhs(nz)).norm(), 1e-12 * A.norm() * x.norm());
  }
}

}  // namespace
