// Unit tests of lcp/scalar_lcp.hpp: the closed form z = max(0, −q)/W for one contact, checked
// against hand values and the shared residual; infeasible, mis-sized and non-finite problems
// reported (never thrown), z always finite.

#include "nsts/lcp/scalar_lcp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "lcp_test_support.hpp"
#include "nsts_test_support.hpp"
#include "nsts/core/types.hpp"

namespace {

using nsts::lcp_status;
using nsts_test::solves_lcp;
using mat1 = Eigen::Matrix<double, 1, 1>;

using nsts_test::nan;
using nsts_test::inf;

nsts::lcp_report solve1(double W, double q, Eigen::VectorXd& z) {
  return nsts::scalar_lcp{}.solve(mat1(W), mat1(q), z);
}

TEST(ScalarLcp, PositiveWNegativeQ) {
  Eigen::VectorXd z;  // empty on entry: resized to 1
  const auto r = solve1(2.0, -3.0, z);
  ASSERT_EQ(r.status, lcp_status::solved);
  ASSERT_EQ(z.size(), 1);
  EXPECT_EQ(z(0), 1.5);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.residual, 0.0);
  EXPECT_TRUE(solves_lcp(mat1(2.0), mat1(-3.0), z));
  // One third: not exact in binary, within the tolerance.
  const auto r3 = solve1(3.0, -1.0, z);
  EXPECT_EQ(r3.status, lcp_status::solved);
  EXPECT_DOUBLE_EQ(z(0), 1.0 / 3.0);
  EXPECT_LE(r3.residual, 1e-12);
  EXPECT_LE(r3.residual_scaled, 1e-12);
  EXPECT_TRUE(solves_lcp(mat1(3.0), mat1(-1.0), z));
}

// The residual written out for n = 1 is the generic one, in both measures (including q = 0 and
// the no-solution branch, where z = 0 leaves |min(0, q)| = |q|).
TEST(ScalarLcp, InlineResidualIsTheSharedOne) {
  for (double W : {3.0, 1e-3, 0.0, -2.0}) {
    for (double q : {-1.0, -1e-11, 0.0, 2.0}) {
      SCOPED_TRACE(::testing::Message() << "W = " << W << ", q = " << q);
      Eigen::VectorXd z;
      const auto r = solve1(W, q, z);
      const auto shared = nsts::lcp_residual(mat1(W), mat1(q), z);
      EXPECT_EQ(r.residual, shared.relative);
      EXPECT_EQ(r.residual_scaled, shared.scaled);
      EXPECT_EQ(r.ok(), shared.within(nsts::scalar_lcp{}.tolerance));
    }
  }
}

TEST(ScalarLcp, NonNegativeQGivesZero) {
  for (double W : {2.0, 0.0, -1.0}) {
    for (double q : {0.0, 0.5, 1e300}) {
      Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 7.0);  // a stale value is overwritten
      const auto r = solve1(W, q, z);
      EXPECT_EQ(r.status, lcp_status::solved) << W << ' ' << q;
      EXPECT_EQ(z(0), 0.0);
      EXPECT_TRUE(solves_lcp(mat1(W), mat1(q), z));
    }
  }
}

TEST(ScalarLcp, NonPositiveWWithNegativeQHasNoSolution) {
  // w = W z + q < 0 for every z ≥ 0 when W ≤ 0 and q < 0.
  for (double W : {0.0, -1.0, -1e-300}) {
    Eigen::VectorXd z;
    const auto r = solve1(W, -1.0, z);
    EXPECT_EQ(r.status, lcp_status::no_solution) << W;
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(z.size(), 1);
    EXPECT_TRUE(std::isfinite(z(0)));
    EXPECT_EQ(z(0), 0.0);
    EXPECT_TRUE(std::isfinite(r.residual));
    EXPECT_EQ(r.residual, 1.0);  // z = 0: |min(0, q)| / |q|
    EXPECT_GT(nsts::lcp_residual(mat1(W), mat1(-1.0), z).scaled, 1e-12);
  }
}

TEST(ScalarLcp, WrongSizeIsNotApplicable) {
  const nsts::scalar_lcp lcp;
  Eigen::VectorXd z;
  EXPECT_EQ(lcp.solve(Eigen::Matrix2d::Identity(), Eigen::Vector2d(-1.0, -1.0), z).status,
            lcp_status::not_applicable);
  // Mismatched W and q (run-time sizes: with fixed sizes a mismatch need not compile).
  EXPECT_EQ(
      lcp.solve(Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Constant(2, -1.0), z).status,
      lcp_status::not_applicable);
  EXPECT_EQ(
      lcp.solve(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Constant(1, -1.0), z).status,
      lcp_status::not_applicable);
  EXPECT_EQ(lcp.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(), z).status,
            lcp_status::not_applicable);
  EXPECT_EQ(z.size(), 0);  // untouched
}

TEST(ScalarLcp, NonFiniteIsBadInput) {
  for (double W : {nan, inf, -inf, 1.0}) {
    for (double q : {nan, inf, -inf, -1.0}) {
      if (std::isfinite(W) && std::isfinite(q)) continue;
      Eigen::VectorXd z;
      const auto r = solve1(W, q, z);
      EXPECT_EQ(r.status, lcp_status::bad_input) << W << ' ' << q;
      ASSERT_EQ(z.size(), 1);
      EXPECT_EQ(z(0), 0.0);
    }
  }
}

TEST(ScalarLcp, FixedSizeAndBoundedOutputs) {
  const nsts::scalar_lcp lcp;
  mat1 z1;
  EXPECT_TRUE(lcp.solve(mat1(4.0), mat1(-2.0), z1).ok());
  EXPECT_EQ(z1(0), 0.5);
  nsts::bounded_vector<1> zb;
  EXPECT_TRUE(lcp.solve(mat1(4.0), mat1(-1.0), zb).ok());
  ASSERT_EQ(zb.size(), 1);
  EXPECT_EQ(zb(0), 0.25);
  // A block of a larger problem as input.
  const Eigen::Matrix2d W = Eigen::Vector2d(5.0, 8.0).asDiagonal();
  const Eigen::Vector2d q(-1.0, -2.0);
  EXPECT_TRUE(lcp.solve(W.bottomRightCorner<1, 1>(), q.tail<1>(), z1).ok());
  EXPECT_EQ(z1(0), 0.25);
}

// Regression test of a fixed bug: with a tiny positive W the closed form overflows:
// W = 1e-300, q = −1e10 gives z = inf with status no_solution, while lcp_backend.hpp promises
// "on exit [z] holds the backend's answer, always finite". Expected: z finite (e.g. 0 with
// no_solution, as for W ≤ 0).
TEST(ScalarLcp, OverflowingClosedFormLeavesZFinite) {
  Eigen::VectorXd z;
  const auto r = solve1(1e-300, -1e10, z);
  ASSERT_EQ(z.size(), 1);
  EXPECT_TRUE(std::isfinite(z(0))) << nsts::to_string(r.status) << ", z = " << z(0);
}

}  // namespace
