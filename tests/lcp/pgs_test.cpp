// Unit tests of lcp/pgs_lcp.hpp and lcp/sparse_pgs_lcp.hpp (projected Gauss–Seidel / PSOR).
// Every answer is checked independently of the backend's flag (solves_lcp: complementarity
// coefficient by coefficient and the shared residual), against hand solutions, and against the
// exact enumerative_lcp on matrices whose solution is unique (symmetric positive definite,
// strictly diagonally dominant). The sparse variant is compared with the dense one iterate by
// iterate, and solve_active with the LCP on the extracted submatrix.

// Both test files of this executable define it, so Eigen's allocation hooks agree (ODR).
#define EIGEN_RUNTIME_NO_MALLOC

#include "nsts/lcp/pgs_lcp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "lcp_test_support.hpp"
#include "nsts/core/types.hpp"
#include "nsts/lcp/enumerative_lcp.hpp"
#include "nsts/lcp/lcp_backend.hpp"
#include "nsts/lcp/lcp_problem.hpp"
#include "nsts/lcp/sparse_pgs_lcp.hpp"

#ifndef NSTS_SHARED_LCP_DIR
#error "NSTS_SHARED_LCP_DIR must be defined (tests/lcp/CMakeLists.txt)"
#endif

namespace {

using nsts::lcp_status;
using nsts_test::solves_lcp;
using sparse = Eigen::SparseMatrix<double>;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

static_assert(nsts::detail::check_lcp_backend<nsts::pgs_lcp<>>());
static_assert(nsts::detail::check_lcp_backend<nsts::pgs_lcp<4>>());
static_assert(nsts::detail::check_lcp_backend<nsts::sparse_pgs_lcp>());

// The exact solution by enumeration (unique for the matrices it is used on here).
Eigen::VectorXd exact(const Eigen::MatrixXd& W, const Eigen::VectorXd& q) {
  Eigen::VectorXd z;
  EXPECT_EQ(nsts::enumerative_lcp<>{}.solve(W, q, z).status, lcp_status::solved);
  return z;
}

// The solution with the support of `z` (its entries > 1e-8), by one linear solve on that support:
// an answer independent of the iteration that produced `z` (checked by solves_lcp after).
Eigen::VectorXd exact_on_support(const Eigen::MatrixXd& W, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& z) {
  std::vector<Eigen::Index> s;
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (z(i) > 1e-8) s.push_back(i);
  const auto k = static_cast<Eigen::Index>(s.size());
  Eigen::MatrixXd Wss(k, k);
  Eigen::VectorXd rhs(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    rhs(a) = -q(s[static_cast<std::size_t>(a)]);
    for (Eigen::Index b = 0; b < k; ++b)
      Wss(a, b) = W(s[static_cast<std::size_t>(a)], s[static_cast<std::size_t>(b)]);
  }
  const Eigen::VectorXd zs = Wss.partialPivLu().solve(rhs);
  Eigen::VectorXd ze = Eigen::VectorXd::Zero(z.size());
  for (Eigen::Index a = 0; a < k; ++a) ze(s[static_cast<std::size_t>(a)]) = zs(a);
  EXPECT_TRUE(solves_lcp(W, q, ze, 1e-12));
  return ze;
}

// Tridiagonal [−1, d, −1] of size n.
sparse tridiagonal(Eigen::Index n, double d) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, d);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  sparse W(n, n);
  W.setFromTriplets(t.begin(), t.end());
  return W;
}

// Random sparse symmetric positive definite matrix: B Bᵀ + ½ I with B sparse (about `fill`
// nonzeros per column).
sparse random_sparse_spd(std::mt19937& rng, Eigen::Index n, int fill) {
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index j = 0; j < n; ++j)
    for (int k = 0; k < fill; ++k) t.emplace_back(pick(rng), j, u(rng));
  sparse B(n, n);
  B.setFromTriplets(t.begin(), t.end());
  sparse I(n, n);
  I.setIdentity();
  sparse W = B * sparse(B.transpose()) + 0.5 * I;
  W.makeCompressed();
  return W;
}

Eigen::VectorXd random_q(std::mt19937& rng, Eigen::Index n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) q(i) = u(rng);
  return q;
}

// ---------------------------------------------------------------------------------------------
// Dense pgs_lcp

TEST(PgsLcp, HandSolvedTwoByTwo) {
  Eigen::Matrix2d W;
  W << 2.0, 1.0, 1.0, 2.0;
  const nsts::pgs_lcp<> pgs;
  Eigen::VectorXd z;
  {  // q = (−5, −6): both active, z = W⁻¹(5, 6) = (4/3, 7/3), w = 0.
    const Eigen::Vector2d q(-5.0, -6.0);
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_NEAR(z(0), 4.0 / 3.0, 1e-9);
    EXPECT_NEAR(z(1), 7.0 / 3.0, 1e-9);
    EXPECT_TRUE(solves_lcp(W, q, z));
    EXPECT_EQ(r.residual, nsts::lcp_residual(W, q, z).relative);
    EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(W, q, z).scaled);
  }
  {  // q = (−1, 2): z = (½, 0), w = (0, 5/2); Gauss–Seidel from 0 hits it in one sweep.
    const Eigen::Vector2d q(-1.0, 2.0);
    z.resize(0);
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(z, Eigen::Vector2d(0.5, 0.0));
    EXPECT_EQ(r.iterations, 1);
  }
  {  // q ≥ 0: z = 0 at once, whatever the warm start.
    const Eigen::Vector2d q(1.0, 0.0);
    z = Eigen::Vector2d(3.0, 4.0);
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
  }
}

TEST(PgsLcp, HandSolvedThreeByThree) {
  // [[4, 1, 0], [1, 4, 1], [0, 1, 4]], q = (−3, 1, −3): z = (¾, 0, ¾), w = (0, 5/2, 0).
  Eigen::Matrix3d W;
  W << 4, 1, 0, 1, 4, 1, 0, 1, 4;
  const Eigen::Vector3d q(-3.0, 1.0, -3.0);
  for (double omega : {0.5, 1.0, 1.5}) {
    nsts::pgs_lcp<> pgs;
    pgs.omega = omega;
    Eigen::VectorXd z;
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved) << omega;
    EXPECT_NEAR(z(0), 0.75, 1e-9);
    EXPECT_EQ(z(1), 0.0);
    EXPECT_NEAR(z(2), 0.75, 1e-9);
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
}

TEST(PgsLcp, RandomSpdMatchesEnumeration) {
  std::mt19937 rng(20240601);
  int problems = 0;
  for (Eigen::Index n = 1; n <= 8; ++n) {
    for (int rep = 0; rep < 6; ++rep) {
      const Eigen::MatrixXd W = nsts_test::random_spd(rng, n);
      const Eigen::VectorXd q = nsts_test::random_matrix(rng, n, 1);
      const Eigen::VectorXd ze = exact(W, q);
      for (double omega : {0.7, 1.0, 1.4}) {
        nsts::pgs_lcp<> pgs;
        pgs.omega = omega;
        pgs.max_iterations = 200000;
        Eigen::VectorXd z;
        const auto r = pgs.solve(W, q, z);
        ASSERT_EQ(r.status, lcp_status::solved) << "n = " << n << ", ω = " << omega;
        EXPECT_TRUE(solves_lcp(W, q, z));
        EXPECT_LE((z - ze).cwiseAbs().maxCoeff(), 1e-8) << "n = " << n << ", ω = " << omega;
        ++problems;
      }
    }
  }
  EXPECT_EQ(problems, 8 * 6 * 3);
}

TEST(PgsLcp, DiagonallyDominantNonSymmetricMatchesEnumeration) {
  // Positive diagonal, strictly dominant rows, ω ≤ 1: a max-norm contraction.
  std::mt19937 rng(7);
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::Index n = 6;
    Eigen::MatrixXd W = nsts_test::random_matrix(rng, n, n);
    for (Eigen::Index i = 0; i < n; ++i) W(i, i) = W.row(i).cwiseAbs().sum() + 0.1;
    const Eigen::VectorXd q = nsts_test::random_matrix(rng, n, 1);
    for (double omega : {0.6, 1.0}) {
      nsts::pgs_lcp<> pgs;
      pgs.omega = omega;
      Eigen::VectorXd z;
      ASSERT_EQ(pgs.solve(W, q, z).status, lcp_status::solved);
      EXPECT_LE((z - exact(W, q)).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

TEST(PgsLcp, SingularPsdRedundantContactsReachASolution) {
  // Four contact points of a box on a plane, two of them redundant: W = Gᵀ G has rank 2
  // (symmetric positive semidefinite, positive diagonal); q = Gᵀ v_free with a downward velocity
  // makes the LCP feasible. Luo–Tseng: PSOR converges to one of the infinitely many solutions.
  Eigen::Matrix<double, 2, 4> G;
  G << 1.0, 1.0, 1.0, 1.0, -1.0, -0.3, 0.4, 1.0;
  const Eigen::Matrix4d W = G.transpose() * G;
  const Eigen::Vector4d q = G.transpose() * Eigen::Vector2d(-1.0, 0.2);
  ASSERT_LT(std::abs(W.determinant()), 1e-12);
  for (double omega : {1.0, 1.5}) {
    nsts::pgs_lcp<> pgs;
    pgs.omega = omega;
    Eigen::VectorXd z;
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved) << omega;
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
}

TEST(PgsLcp, OverRelaxationSpeedsUpATridiagonalSpdExample) {
  // W = tridiag(−1, 2, −1), n = 30 (condition number ≈ 390), q = −1 on the first half and +1 on
  // the second: a slow problem for Gauss–Seidel, where ω = 1.3 and ω = 1.6 take fewer sweeps.
  // This is a property of this example (measured), not a theorem.
  const Eigen::Index n = 30;
  const Eigen::MatrixXd W = Eigen::MatrixXd(tridiagonal(n, 2.0));
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) q(i) = i < n / 2 ? -1.0 : 1.0;
  std::vector<int> sweeps;
  for (double omega : {1.0, 1.3, 1.6}) {
    nsts::pgs_lcp<> pgs;
    pgs.omega = omega;
    Eigen::VectorXd z;
    const auto r = pgs.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved) << omega;
    EXPECT_TRUE(solves_lcp(W, q, z));
    EXPECT_LE((z - exact_on_support(W, q, z)).cwiseAbs().maxCoeff(), 1e-7);
    sweeps.push_back(r.iterations);
    std::cout << "[ measure  ] tridiagonal n = 30, omega = " << omega << ": " << r.iterations
              << " sweeps\n";
  }
  EXPECT_LT(sweeps[1], sweeps[0]);
  EXPECT_LT(sweeps[2], sweeps[1]);
}

TEST(PgsLcp, WarmStartFromTheSolution) {
  std::mt19937 rng(11);
  const Eigen::Index n = 8;
  const Eigen::MatrixXd W = nsts_test::random_spd(rng, n);
  const Eigen::VectorXd q = nsts_test::random_matrix(rng, n, 1);
  Eigen::VectorXd z = exact(W, q);
  const auto r = nsts::pgs_lcp<>{}.solve(W, q, z);
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_LE(r.iterations, 1);
  // From a cold start the same problem takes more sweeps.
  Eigen::VectorXd z0;
  EXPECT_GT(nsts::pgs_lcp<>{}.solve(W, q, z0).iterations, 1);
  // With no sweeps allowed, an exact warm start is still reported as solved.
  nsts::pgs_lcp<> none;
  none.max_iterations = 0;
  Eigen::VectorXd zs = exact(W, q);
  const auto r0 = none.solve(W, q, zs);
  EXPECT_EQ(r0.status, lcp_status::solved);
  EXPECT_EQ(r0.iterations, 0);
}

TEST(PgsLcp, WarmStartIsProjectedAndWrongSizesIgnored) {
  Eigen::Matrix2d W;
  W << 2.0, 1.0, 1.0, 2.0;
  const Eigen::Vector2d q(-1.0, 2.0);
  nsts::pgs_lcp<> one_sweep;
  one_sweep.max_iterations = 0;
  Eigen::VectorXd z = Eigen::Vector2d(-3.0, 0.5);  // projected to (0, 0.5) before any sweep
  EXPECT_EQ(one_sweep.solve(W, q, z).status, lcp_status::iteration_limit);
  EXPECT_EQ(z, Eigen::Vector2d(0.0, 0.5));
  z = Eigen::Vector3d(1.0, 1.0, 1.0);  // wrong size: start from 0
  EXPECT_TRUE(nsts::pgs_lcp<>{}.solve(W, q, z).ok());
  EXPECT_EQ(z, Eigen::Vector2d(0.5, 0.0));
  z = Eigen::Vector2d(nan, 1.0);  // non-finite: start from 0
  EXPECT_TRUE(nsts::pgs_lcp<>{}.solve(W, q, z).ok());
  EXPECT_TRUE(solves_lcp(W, q, z));
}

TEST(PgsLcp, IterationCapReportsIterationLimitWithFiniteZ) {
  const Eigen::MatrixXd W = Eigen::MatrixXd(tridiagonal(30, 2.0));
  const Eigen::VectorXd q = -Eigen::VectorXd::Ones(30);
  nsts::pgs_lcp<> pgs;
  pgs.max_iterations = 5;
  Eigen::VectorXd z;
  const auto r = pgs.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::iteration_limit);
  EXPECT_EQ(r.iterations, 5);
  ASSERT_EQ(z.size(), 30);
  EXPECT_TRUE(z.allFinite());
  EXPECT_GE(z.minCoeff(), 0.0);
  EXPECT_EQ(r.residual, nsts::lcp_residual(W, q, z).relative);
  EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(W, q, z).scaled);
  EXPECT_GT(r.residual, pgs.tolerance);
  EXPECT_GT(r.residual_scaled, pgs.tolerance);
}

TEST(PgsLcp, InfeasibleProblemsAreNeverSolvedNorNaN) {
  {  // W = [−1], q = [−1]: no solution; a negative diagonal is outside PGS's domain.
    Eigen::VectorXd z;
    const auto r = nsts::pgs_lcp<>{}.solve(Eigen::Matrix<double, 1, 1>(-1.0),
                                           Eigen::Matrix<double, 1, 1>(-1.0), z);
    EXPECT_EQ(r.status, lcp_status::not_applicable);
    ASSERT_EQ(z.size(), 1);
    EXPECT_EQ(z(0), 0.0);
  }
  {  // q ≥ 0 needs no sweep, so a non-positive diagonal does not matter then.
    Eigen::VectorXd z;
    Eigen::Matrix2d W;
    W << -1.0, 2.0, 3.0, 0.0;
    EXPECT_EQ(nsts::pgs_lcp<>{}.solve(W, Eigen::Vector2d(0.0, 1.0), z).status, lcp_status::solved);
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
    EXPECT_EQ(
        nsts::sparse_pgs_lcp{}.solve(sparse(W.sparseView()), Eigen::Vector2d(0.0, 1.0), z).status,
        lcp_status::solved);
  }
  {  // W = [0], q = [−1]: zero diagonal.
    Eigen::VectorXd z;
    const auto r = nsts::pgs_lcp<>{}.solve(Eigen::Matrix<double, 1, 1>(0.0),
                                           Eigen::Matrix<double, 1, 1>(-1.0), z);
    EXPECT_EQ(r.status, lcp_status::not_applicable);
    EXPECT_TRUE(z.allFinite());
  }
  {  // PSD with positive diagonal, infeasible (w₁ + w₂ = −2 for every z): the iterates drift.
    Eigen::Matrix2d W;
    W << 1.0, -1.0, -1.0, 1.0;
    const Eigen::Vector2d q(-1.0, -1.0);
    Eigen::VectorXd z;
    const auto r = nsts::pgs_lcp<>{}.solve(W, q, z);
    EXPECT_EQ(r.status, lcp_status::iteration_limit);
    EXPECT_TRUE(z.allFinite());
    // Some w_i ≤ −1 whatever z: the absolute and data-relative residuals stay ≥ 1, while the
    // componentwise one falls like 1/‖z‖ as z drifts (5e-5 after the 10⁴ sweeps), still far
    // above the tolerance.
    EXPECT_GE(nsts::lcp_residual(W, q, z).absolute, 1.0 - 1e-12);
    EXPECT_GE(r.residual, 1.0 - 1e-12);
    EXPECT_GT(r.residual_scaled, 1e4 * nsts::pgs_lcp<>{}.tolerance);
    // At a looser tolerance the componentwise measure alone passes (z ≈ (2e4, 2e4),
    // w = (−2, 0): 2 / (1 + 2‖z‖∞) ≈ 5e-5 ≤ 1e-3; the old rule returned `solved` here). The
    // data-relative one (2) does not: roundoff_limited, the iterate returned.
    nsts::pgs_lcp<> loose;
    loose.tolerance = 1e-3;
    z.resize(0);
    const auto rl = loose.solve(W, q, z);
    EXPECT_EQ(rl.status, lcp_status::roundoff_limited);
    EXPECT_EQ(rl.iterations, loose.max_iterations) << "it sweeps on: the rule never holds";
    EXPECT_LE(rl.residual_scaled, 1e-3);
    EXPECT_GE(rl.residual, 1.0 - 1e-12);
    EXPECT_GT(z.minCoeff(), 1e3);
    EXPECT_TRUE(z.allFinite());
  }
  {  // Symmetric indefinite with no solution: the iterates grow geometrically until w
     // overflows; the sweeps stop early and z = 0 comes back (W z + q stays finite).
    Eigen::Matrix2d W;
    W << 1.0, -3.0, -3.0, 1.0;
    const Eigen::Vector2d q(-1.0, -1.0);
    Eigen::VectorXd z;
    const auto r = nsts::pgs_lcp<>{}.solve(W, q, z);
    EXPECT_EQ(r.status, lcp_status::iteration_limit);
    EXPECT_LT(r.iterations, 10000);
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
    EXPECT_EQ(r.residual, 1.0);
    Eigen::VectorXd zs;
    const auto rs = nsts::sparse_pgs_lcp{}.solve(sparse(W.sparseView()), q, zs);
    EXPECT_EQ(rs.status, lcp_status::iteration_limit);
    EXPECT_EQ(rs.iterations, r.iterations);
    EXPECT_EQ(zs, Eigen::Vector2d::Zero());
    // Stopped before the overflow: the last iterate is returned, huge but with finite w.
    nsts::pgs_lcp<> capped;
    capped.max_iterations = 100;
    const auto rc = capped.solve(W, q, z);
    EXPECT_EQ(rc.status, lcp_status::iteration_limit);
    EXPECT_GT(z.maxCoeff(), 1e50);
    EXPECT_TRUE((W * z + q).allFinite());
  }
}

TEST(PgsLcp, BadInputAndNotApplicable) {
  Eigen::Matrix2d W;
  W << 2.0, 1.0, 1.0, 2.0;
  const Eigen::Vector2d q(-1.0, 2.0);
  for (double omega : {0.0, 2.0, -0.5, 2.5, nan, inf}) {
    nsts::pgs_lcp<> pgs;
    pgs.omega = omega;
    Eigen::VectorXd z = Eigen::Vector2d(5.0, 5.0);
    EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input) << omega;
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
  }
  {
    nsts::pgs_lcp<> pgs;
    pgs.tolerance = -1.0;
    Eigen::VectorXd z;
    EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input);
    pgs.tolerance = nan;
    EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input);
    pgs.tolerance = 1.0;  // would accept z = 0 on a problem without a solution
    EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input);
    pgs.tolerance = 1e-10;
    pgs.max_iterations = -1;
    EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input);
  }
  {
    Eigen::Matrix2d Wn = W;
    Wn(0, 1) = nan;
    Eigen::VectorXd z;
    EXPECT_EQ(nsts::pgs_lcp<>{}.solve(Wn, q, z).status, lcp_status::bad_input);
    EXPECT_TRUE(z.allFinite());
    EXPECT_EQ(nsts::pgs_lcp<>{}.solve(W, Eigen::Vector2d(inf, 0.0), z).status,
              lcp_status::bad_input);
  }
  {
    Eigen::VectorXd z;
    EXPECT_EQ(nsts::pgs_lcp<>{}.solve(Eigen::MatrixXd::Identity(3, 3), q, z).status,
              lcp_status::not_applicable);
    z = Eigen::Vector2d(nan, nan);  // a stale non-finite value is overwritten
    EXPECT_EQ(nsts::pgs_lcp<1>{}.solve(W, q, z).status, lcp_status::not_applicable);
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
    nsts::bounded_vector<1> small;  // cannot hold n = 2: left as it is
    EXPECT_EQ(nsts::pgs_lcp<1>{}.solve(W, q, small).status, lcp_status::not_applicable);
  }
}

TEST(PgsLcp, FixedSizeNeverAllocates) {
  Eigen::Matrix3d W;
  W << 4, 1, 0, 1, 4, 1, 0, 1, 4;
  const Eigen::Vector3d q(-3.0, 1.0, -3.0);
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  nsts::bounded_vector<4> zb;
  nsts::lcp_report r, rb;
  Eigen::internal::set_is_malloc_allowed(false);
  r = nsts::pgs_lcp<3>{}.solve(W, q, z);
  rb = nsts::pgs_lcp<4>{}.solve(W, q, zb);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(rb.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_EQ(zb.size(), 3);
  EXPECT_NEAR(zb(0), 0.75, 1e-9);
}

TEST(PgsLcp, ThroughTheFreeSolveFunction) {
  nsts::lcp_problem<> p;
  p.M = Eigen::Matrix2d(Eigen::Vector2d(2.0, 2.0).asDiagonal());
  p.q = Eigen::Vector2d(-2.0, 1.0);
  const nsts::lcp_result res = nsts::solve(nsts::pgs_lcp<>{}, p);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.z, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(res.w, Eigen::Vector2d(0.0, 1.0));
}

// ---------------------------------------------------------------------------------------------
// sparse_pgs_lcp

TEST(SparsePgsLcp, TridiagonalSpdWithAHundredThousandUnknowns) {
  // tridiag(−1, 4, −1) (symmetric positive definite, Gauss–Seidel rate about ¼ per sweep),
  // q uniform in [−1, 1]: about half of the unknowns end up positive.
  const Eigen::Index n = 100000;
  const sparse W = tridiagonal(n, 4.0);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = random_q(rng, n);
  const nsts::sparse_pgs_lcp pgs;
  Eigen::VectorXd z;
  const auto r = pgs.solve(W, q, z);
  std::cout << "[ measure  ] sparse tridiagonal n = 1e5, tolerance 1e-10: " << r.iterations
            << " sweeps, residual " << r.residual << "\n";
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_LE(r.iterations, 30);
  const Eigen::Index positive = (z.array() > 0.0).count();
  EXPECT_GT(positive, n / 4);
  EXPECT_LT(positive, 3 * n / 4);
  // Warm start from that answer: one sweep.
  const auto rw = pgs.solve(W, q, z);
  EXPECT_EQ(rw.status, lcp_status::solved);
  EXPECT_LE(rw.iterations, 1);
}

TEST(SparsePgsLcp, SameIteratesAsDensePgs) {
  std::mt19937 rng(99);
  for (int rep = 0; rep < 4; ++rep) {
    const Eigen::Index n = 30;
    const sparse W = random_sparse_spd(rng, n, 2);
    const Eigen::MatrixXd Wd = Eigen::MatrixXd(W);
    const Eigen::VectorXd q = random_q(rng, n);
    for (double omega : {1.0, 1.4}) {
      for (int sweeps = 1; sweeps <= 12; ++sweeps) {
        nsts::sparse_pgs_lcp sp;
        nsts::pgs_lcp<> de;
        sp.omega = de.omega = omega;
        sp.max_iterations = de.max_iterations = sweeps;
        Eigen::VectorXd zs, zd;
        const auto rs = sp.solve(W, q, zs);
        const auto rd = de.solve(Wd, q, zd);
        EXPECT_EQ(rs.iterations, rd.iterations);
        EXPECT_LE((zs - zd).cwiseAbs().maxCoeff(), 1e-13 * std::max(1.0, zd.cwiseAbs().maxCoeff()))
            << "sweep " << sweeps << ", ω = " << omega;
      }
      nsts::sparse_pgs_lcp sp;
      sp.omega = omega;
      Eigen::VectorXd z;
      ASSERT_EQ(sp.solve(W, q, z).status, lcp_status::solved);
      EXPECT_TRUE(solves_lcp(W, q, z));
    }
  }
}

TEST(SparsePgsLcp, NonSymmetricMatrixNeedsNoRowAccess) {
  // The column update handles a non-symmetric W: strictly diagonally dominant rows, ω = 1.
  std::mt19937 rng(3);
  const Eigen::Index n = 10;
  Eigen::MatrixXd Wd = nsts_test::random_matrix(rng, n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if ((i * 7 + j * 3) % 4 == 0 && i != j) Wd(i, j) = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) Wd(i, i) = Wd.row(i).cwiseAbs().sum() + 0.2;
  const sparse W = Wd.sparseView();
  const Eigen::VectorXd q = random_q(rng, n);
  Eigen::VectorXd z;
  ASSERT_EQ(nsts::sparse_pgs_lcp{}.solve(W, q, z).status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_LE((z - exact(Wd, q)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SparsePgsLcp, SolveActiveMatchesTheExtractedSubproblem) {
  std::mt19937 rng(17);
  std::bernoulli_distribution coin(0.5);
  for (int rep = 0; rep < 10; ++rep) {
    const Eigen::Index n = 14;
    const sparse W = random_sparse_spd(rng, n, 2);
    const Eigen::VectorXd q = random_q(rng, n);
    Eigen::Array<bool, Eigen::Dynamic, 1> active(n);
    for (Eigen::Index i = 0; i < n; ++i) active(i) = coin(rng);
    // The restricted problem, extracted, solved exactly.
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < n; ++i)
      if (active(i)) idx.push_back(i);
    const auto k = static_cast<Eigen::Index>(idx.size());
    const Eigen::MatrixXd Wd = Eigen::MatrixXd(W);
    Eigen::MatrixXd Waa(k, k);
    Eigen::VectorXd qa(k);
    for (Eigen::Index a = 0; a < k; ++a) {
      qa(a) = q(idx[static_cast<std::size_t>(a)]);
      for (Eigen::Index b = 0; b < k; ++b)
        Waa(a, b) = Wd(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
    }
    Eigen::VectorXd z = Eigen::VectorXd::Constant(n, 3.0);  // warm start off A is ignored
    const auto r = nsts::sparse_pgs_lcp{}.solve_active(W, q, active, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    ASSERT_EQ(z.size(), n);
    Eigen::VectorXd za(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!active(i)) {
        EXPECT_EQ(z(i), 0.0);
      }
    }
    for (Eigen::Index a = 0; a < k; ++a) za(a) = z(idx[static_cast<std::size_t>(a)]);
    EXPECT_TRUE(solves_lcp(Waa, qa, za));
    if (k > 0) {
      EXPECT_LE((za - exact(Waa, qa)).cwiseAbs().maxCoeff(), 1e-8);
      const auto shared = nsts::lcp_residual(Waa, qa, za);
      EXPECT_LE(std::abs(r.residual_scaled - shared.scaled), 1e-15);
      EXPECT_LE(std::abs(r.residual - shared.relative), 1e-15);
    }
  }
}

TEST(SparsePgsLcp, SolveActiveWithAnExpressionMaskAndAnInactiveZeroDiagonal) {
  // Index 1 has W_11 = 0 but is inactive: allowed. Active diagonal zero: not applicable.
  Eigen::MatrixXd Wd(3, 3);
  Wd << 2, 1, 0, 1, 0, 1, 0, 1, 2;
  const sparse W = Wd.sparseView();
  const Eigen::Vector3d q(-2.0, -5.0, 2.0);
  const Eigen::Vector3d gap(-1.0, 1.0, -0.5);  // active where the gap is ≤ 0
  Eigen::VectorXd z;
  const auto r = nsts::sparse_pgs_lcp{}.solve_active(W, q, (gap.array() <= 0.0), z);
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_NEAR(z(0), 1.0, 1e-12);
  EXPECT_EQ(z(1), 0.0);
  EXPECT_EQ(z(2), 0.0);
  const Eigen::Array<bool, 3, 1> all = Eigen::Array<bool, 3, 1>::Constant(true);
  EXPECT_EQ(nsts::sparse_pgs_lcp{}.solve_active(W, q, all, z).status, lcp_status::not_applicable);
  EXPECT_EQ(nsts::sparse_pgs_lcp{}.solve(W, q, z).status, lcp_status::not_applicable);
  EXPECT_TRUE(z.allFinite());
  const Eigen::Array<bool, 2, 1> short_mask = Eigen::Array<bool, 2, 1>::Constant(true);
  EXPECT_EQ(nsts::sparse_pgs_lcp{}.solve_active(W, q, short_mask, z).status,
            lcp_status::not_applicable);
  // No active index: z = 0, solved.
  const Eigen::Array<bool, 3, 1> none = Eigen::Array<bool, 3, 1>::Constant(false);
  const auto r0 = nsts::sparse_pgs_lcp{}.solve_active(W, q, none, z);
  EXPECT_EQ(r0.status, lcp_status::solved);
  EXPECT_EQ(z, Eigen::Vector3d::Zero());
}

TEST(SparsePgsLcp, LargeSolveActive) {
  // Every third unknown of the 10⁵ tridiagonal problem inactive.
  const Eigen::Index n = 100000;
  const sparse W = tridiagonal(n, 4.0);
  std::mt19937 rng(8);
  const Eigen::VectorXd q = random_q(rng, n);
  Eigen::Array<bool, Eigen::Dynamic, 1> active(n);
  for (Eigen::Index i = 0; i < n; ++i) active(i) = i % 3 != 0;
  Eigen::VectorXd z;
  const auto r = nsts::sparse_pgs_lcp{}.solve_active(W, q, active, z);
  std::cout << "[ measure  ] sparse tridiagonal n = 1e5, 2/3 active: " << r.iterations
            << " sweeps\n";
  ASSERT_EQ(r.status, lcp_status::solved);
  const Eigen::VectorXd w = W * z + q;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (active(i)) {
      worst = std::max(worst, std::abs(std::min(z(i), w(i))));
    } else {
      ASSERT_EQ(z(i), 0.0);
    }
  }
  EXPECT_LE(worst, 1e-10);
}

TEST(SparsePgsLcp, BadInputAndDenseDelegation) {
  const sparse W = tridiagonal(3, 4.0);
  const Eigen::Vector3d q(-1.0, -1.0, -1.0);
  nsts::sparse_pgs_lcp pgs;
  Eigen::VectorXd z;
  pgs.omega = 2.0;
  EXPECT_EQ(pgs.solve(W, q, z).status, lcp_status::bad_input);
  EXPECT_EQ(z, Eigen::Vector3d::Zero());
  pgs.omega = 1.0;
  sparse Wn = W;
  Wn.coeffRef(0, 1) = nan;
  EXPECT_EQ(pgs.solve(Wn, q, z).status, lcp_status::bad_input);
  EXPECT_EQ(pgs.solve(sparse(2, 3), q, z).status, lcp_status::not_applicable);
  // Dense input: delegated to pgs_lcp with the same tunables.
  pgs.max_iterations = 2;
  const Eigen::MatrixXd Wd = Eigen::MatrixXd(tridiagonal(30, 2.0));
  const auto rd = pgs.solve(Wd, Eigen::VectorXd(-Eigen::VectorXd::Ones(30)), z);
  EXPECT_EQ(rd.status, lcp_status::iteration_limit);
  EXPECT_EQ(rd.iterations, 2);
  // Empty problem: solved, nothing to do.
  EXPECT_EQ(pgs.solve(sparse(0, 0), Eigen::VectorXd(0), z).status, lcp_status::solved);
  EXPECT_EQ(z.size(), 0);
  EXPECT_EQ(nsts::pgs_lcp<>{}.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), z).iterations, 0);
  // A row-major matrix converts to a column-major temporary.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Wr = W;
  const auto rr = nsts::sparse_pgs_lcp{}.solve(Wr, q, z);
  EXPECT_EQ(rr.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  // Through the free solve function with a sparse problem.
  nsts::lcp_problem<sparse> p{W, q};
  const nsts::lcp_result res = nsts::solve(nsts::sparse_pgs_lcp{}, p);
  ASSERT_TRUE(res.ok());
  EXPECT_TRUE(solves_lcp(W, q, res.z));
}

// ---------------------------------------------------------------------------------------------
// The Siconos collection: the symmetric positive definite problems.

namespace fs = std::filesystem;

bool read_lcp(const fs::path& file, Eigen::MatrixXd& W, Eigen::VectorXd& q) {
  std::ifstream in(file);
  long n = 0;
  if (!(in >> n) || n <= 0) return false;
  W.resize(n, n);
  q.resize(n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      if (!(in >> W(i, j))) return false;
  for (long i = 0; i < n; ++i)
    if (!(in >> q(i))) return false;
  return true;
}

TEST(PgsLcpSiconos, SymmetricPositiveDefiniteProblems) {
  const fs::path dir(NSTS_SHARED_LCP_DIR);
  if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  for (const std::string name : {"mmc", "deudeu", "trivial"}) {
    Eigen::MatrixXd W;
    Eigen::VectorXd q;
    ASSERT_TRUE(read_lcp(dir / ("siconos_" + name + ".lcp"), W, q)) << name;
    ASSERT_LE((W - W.transpose()).cwiseAbs().maxCoeff(), 1e-12 * W.cwiseAbs().maxCoeff());
    for (double omega : {1.0, 1.5}) {
      nsts::pgs_lcp<> pgs;
      pgs.omega = omega;
      Eigen::VectorXd z;
      const auto r = pgs.solve(W, q, z);
      std::cout << "[ measure  ] " << name << " (n = " << q.size() << "), omega = " << omega << ": "
                << r.iterations << " sweeps\n";
      ASSERT_EQ(r.status, lcp_status::solved) << name;
      EXPECT_TRUE(solves_lcp(W, q, z)) << name;
      Eigen::VectorXd zs;  // same answer from the sparse variant
      ASSERT_EQ(nsts::sparse_pgs_lcp{}.solve(sparse(W.sparseView()), q, zs).status,
                lcp_status::solved);
      EXPECT_TRUE(solves_lcp(W, q, zs)) << name;
    }
  }
  // Hand answers: deudeu z = W⁻¹(5, 6) = (4/3, 7/3); trivial W = diag(1..9), q = −1: z_i = 1/i.
  Eigen::MatrixXd W;
  Eigen::VectorXd q, z;
  ASSERT_TRUE(read_lcp(dir / "siconos_deudeu.lcp", W, q));
  ASSERT_TRUE(nsts::pgs_lcp<>{}.solve(W, q, z).ok());
  EXPECT_NEAR(z(0), 4.0 / 3.0, 1e-9);
  EXPECT_NEAR(z(1), 7.0 / 3.0, 1e-9);
  ASSERT_TRUE(read_lcp(dir / "siconos_trivial.lcp", W, q));
  ASSERT_TRUE(nsts::pgs_lcp<>{}.solve(W, q, z).ok());
  for (Eigen::Index i = 0; i < 9; ++i) EXPECT_NEAR(z(i), 1.0 / static_cast<double>(i + 1), 1e-12);
}

}  // namespace
