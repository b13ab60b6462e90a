// Unit tests of lcp/block_pivoting_lcp.hpp beyond the contract suite: solutions against an
// independent backend (enumeration) on random P-matrices, dense and sparse; the warm start's
// effect on the iteration count; Murty's fallback on a problem where block pivoting cycles;
// solve_active against the extracted subproblem; tridiagonal problems of 10⁵ unknowns; failure
// reporting (bad tunables, sizes, singular W_FF).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "lcp_catalogue.hpp"
#include "nsts/lcp/block_pivoting_lcp.hpp"
#include "nsts/lcp/enumerative_lcp.hpp"
#include "nsts/lcp/lcp_backend.hpp"
#include "nsts/lcp/lcp_result.hpp"

namespace {

namespace cat = nsts_test::lcp_catalogue;
using nsts::lcp_status;
using sparse = Eigen::SparseMatrix<double>;

static_assert(nsts::detail::check_lcp_backend<nsts::block_pivoting_lcp>());

// The tridiagonal Delassus matrix of a bead column with unit masses (scenes/bead_column.hpp):
// W = HᵀH, H upper bidiagonal (1 on the diagonal, −1 above): W = tridiag(−1, 2, −1) with
// W₀₀ = 1 (the ground contact touches one bead).
sparse bead_delassus(Eigen::Index n) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, i == 0 ? 1.0 : 2.0);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  sparse W(n, n);
  W.setFromTriplets(t.begin(), t.end());
  return W;
}

// A symmetric positive definite band matrix of half-bandwidth `bw` (strictly diagonally
// dominant, entries of both signs).
sparse spd_band(Eigen::Index n, Eigen::Index bw, cat::rng& r) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j <= std::min(n - 1, i + bw); ++j)
      A(i, j) = A(j, i) = r.uniform(-1.0, 1.0);
  for (Eigen::Index i = 0; i < n; ++i) A(i, i) = A.row(i).cwiseAbs().sum() + 0.5;
  return A.sparseView();
}

// The band LDLᵀ (half-bandwidth ≤ banded_natural_order) and the general factorization (wider)
// against a dense solve: with q = −W z* for z* > 0 the solution is z* (every index free), and
// on a subset A of active indices it is the dense solve of the extracted problem.
TEST(BlockPivoting, BandAndGeneralSparsePathsMatchADenseSolve) {
  cat::rng r(2024);
  const nsts::block_pivoting_lcp bpp;
  const Eigen::Index limit = nsts::block_pivoting_lcp::banded_natural_order;
  for (const Eigen::Index bw : {Eigen::Index{1}, Eigen::Index{2}, limit, limit + 1}) {
    SCOPED_TRACE(bw);
    const Eigen::Index n = 60;
    const sparse W = spd_band(n, bw, r);
    const Eigen::MatrixXd Wd = W;
    const Eigen::VectorXd zstar = r.vector(n, 0.5, 2.0);
    const Eigen::VectorXd q = -(Wd * zstar);
    Eigen::VectorXd z;
    const auto rep = bpp.solve(W, q, z);
    ASSERT_TRUE(rep.ok()) << nsts::to_string(rep.status);
    EXPECT_LE((z - zstar).cwiseAbs().maxCoeff(), 1e-12 * zstar.cwiseAbs().maxCoeff());
    // Every other index active: the extracted W_AA is still banded (or not) the same way.
    Eigen::Array<bool, Eigen::Dynamic, 1> active(n);
    for (Eigen::Index i = 0; i < n; ++i) active(i) = i % 2 == 0;
    Eigen::VectorXd za;
    ASSERT_TRUE(bpp.solve_active(W, q, active, za).ok());
    const Eigen::Index k = active.count();
    Eigen::MatrixXd Wk(k, k);
    Eigen::VectorXd qk(k);
    for (Eigen::Index a = 0; a < k; ++a) {
      qk(a) = q(2 * a);
      for (Eigen::Index b = 0; b < k; ++b) Wk(a, b) = Wd(2 * a, 2 * b);
    }
    Eigen::VectorXd zk;
    ASSERT_TRUE(nsts::block_pivoting_lcp{}.solve(Wk, qk, zk).ok());
    for (Eigen::Index a = 0; a < k; ++a)
      EXPECT_NEAR(za(2 * a), zk(a), 1e-12 * (1.0 + std::abs(zk(a))));
  }
}

// The sparse solve keeps a grow-only workspace from call to call (buffers larger than the
// problem at hand, read through views): one backend object solving a sequence of problems of
// different sizes, masks and patterns (band paths of half-bandwidth 1 to 4, the general path at
// half-bandwidth 10, an uncompressed W) answers each exactly as a fresh object.
TEST(BlockPivoting, WorkspaceReuseAcrossSizesAndMasksChangesNothing) {
  cat::rng r(99);
  const nsts::block_pivoting_lcp reused;
  for (int trial = 0; trial < 16; ++trial) {
    SCOPED_TRACE(trial);
    const Eigen::Index n = trial % 3 == 0 ? 30 : (trial % 3 == 1 ? 7 : 18);
    const Eigen::Index bw = trial % 4 == 3 ? 10 : trial % 4 + 1;
    sparse W = trial % 2 == 0 ? bead_delassus(n) : spd_band(n, bw, r);
    if (trial % 5 == 4) W.uncompress();
    const Eigen::VectorXd q = r.vector(n, -1.0, 1.0);
    Eigen::Array<bool, Eigen::Dynamic, 1> active(n);
    for (Eigen::Index i = 0; i < n; ++i) active(i) = r.uniform(0.0, 1.0) < 0.7;
    Eigen::VectorXd z1, z2;
    const auto a = reused.solve_active(W, q, active, z1);
    const auto b = nsts::block_pivoting_lcp{}.solve_active(W, q, active, z2);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.residual, b.residual);
    ASSERT_EQ(z1.size(), z2.size());
    EXPECT_EQ((z1 - z2).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(BlockPivoting, MatchesEnumerationOnRandomPMatrices) {
  const nsts::block_pivoting_lcp bpp;
  const nsts::enumerative_lcp<> reference;
  for (const cat::problem& p : cat::p_matrix_problems()) {
    if (p.n() > 10) continue;
    SCOPED_TRACE(p.name);
    Eigen::VectorXd z, zs, zr;
    const auto rd = bpp.solve(p.M, p.q, z);
    const auto rs = bpp.solve(sparse(p.M.sparseView()), p.q, zs);
    const auto rr = reference.solve(p.M, p.q, zr);
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE(rd.ok()) << nsts::to_string(rd.status);
    ASSERT_TRUE(rs.ok()) << nsts::to_string(rs.status);
    EXPECT_LE((z - zr).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE((zs - zr).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(BlockPivoting, WarmStartAtTheSolutionTakesOneIteration) {
  const cat::problem p = cat::delassus_spd(50, 550);
  const nsts::block_pivoting_lcp bpp;
  Eigen::VectorXd cold, warm = p.solution;
  const auto rc = bpp.solve(p.M, p.q, cold);
  const auto rw = bpp.solve(p.M, p.q, warm);
  ASSERT_TRUE(rc.ok());
  ASSERT_TRUE(rw.ok());
  EXPECT_EQ(rw.iterations, 1);
  EXPECT_GT(rc.iterations, 1);
  EXPECT_LE((warm - cold).cwiseAbs().maxCoeff(), 1e-10);
}

// Murty's matrix (1 on the diagonal, 2 above) with q = −e, solution z = eₙ: from F = {all},
// z = M⁻¹e alternates in sign (1, −1, 1, … from the bottom). With trials = 0 the least-index
// rule takes over whenever a block flip does not reduce the number of infeasible indices.
TEST(BlockPivoting, MurtyFallbackEndsTheBlockCycle) {
  for (Eigen::Index n = 3; n <= 10; ++n) {
    const cat::problem p = cat::murty(n, false);
    nsts::block_pivoting_lcp bpp;
    bpp.trials = 0;
    Eigen::VectorXd z;
    const auto r = bpp.solve(p.M, p.q, z);
    ASSERT_TRUE(r.ok()) << "n = " << n << ": " << nsts::to_string(r.status);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(n);
    expected(n - 1) = 1.0;
    EXPECT_LE((z - expected).cwiseAbs().maxCoeff(), 1e-12) << "n = " << n;
    EXPECT_TRUE(nsts::lcp_residual(p.M, p.q, z).within(1e-12));
  }
}

TEST(BlockPivoting, SolveActiveIsTheExtractedSubproblem) {
  const Eigen::Index n = 40;
  const sparse W = bead_delassus(n);
  cat::rng r(77);
  const Eigen::VectorXd q = r.vector(n, -1.0, 1.0);
  Eigen::Array<bool, Eigen::Dynamic, 1> active(n);
  for (Eigen::Index i = 0; i < n; ++i) active(i) = (i % 3) != 1;
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < n; ++i)
    if (active(i)) idx.push_back(i);
  const auto k = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd Wk(k, k);
  Eigen::VectorXd qk(k);
  const Eigen::MatrixXd Wd = W;
  for (Eigen::Index a = 0; a < k; ++a) {
    qk(a) = q(idx[static_cast<std::size_t>(a)]);
    for (Eigen::Index b = 0; b < k; ++b)
      Wk(a, b) = Wd(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
  }
  const nsts::block_pivoting_lcp bpp;
  Eigen::VectorXd z = Eigen::VectorXd::Constant(n, 5.0), zk;  // garbage off A is ignored
  const auto ra = bpp.solve_active(W, q, active, z);
  const auto rk = bpp.solve(Wk, qk, zk);
  ASSERT_TRUE(ra.ok()) << nsts::to_string(ra.status);
  ASSERT_TRUE(rk.ok());
  ASSERT_EQ(z.size(), n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!active(i)) {
      EXPECT_EQ(z(i), 0.0) << i;
    }
  }
  for (Eigen::Index a = 0; a < k; ++a)
    EXPECT_NEAR(z(idx[static_cast<std::size_t>(a)]), zk(a), 1e-12);
  EXPECT_NEAR(ra.residual, rk.residual, 1e-12);
  // A mask of the wrong size.
  Eigen::VectorXd z2;
  EXPECT_EQ(bpp.solve_active(W, q, Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(n - 1, true), z2)
                .status,
            lcp_status::not_applicable);
  EXPECT_EQ(z2.size(), n);
}

// A column of 10⁵ beads at rest on the ground (one step h of gravity g, unit masses): q = Hᵀ(−hg e)
// is −hg on the ground contact and 0 between neighbours, and contact i carries the n − i beads
// above it: z_i = (n − i)·hg. From a cold start (F = every index) one iteration.
TEST(BlockPivoting, LargeTridiagonalColumnInFewIterations) {
  const Eigen::Index n = 100000;
  const sparse W = bead_delassus(n);
  const double hg = 0.01 * 9.81;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  q(0) = -hg;
  const nsts::block_pivoting_lcp bpp;
  Eigen::VectorXd z;
  const auto r = bpp.solve(W, q, z);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status) << " residual " << r.residual << ", scaled "
                      << r.residual_scaled;
  EXPECT_EQ(r.iterations, 1);
  // The data-relative measure: w = W z + q has round-off of about ε ‖W‖ ‖z‖∞ ≈ 1e-11 against
  // ‖q‖∞ = hg ≈ 0.1 here (z reaches n·hg ≈ 1e4): within 1e-10, but this is the size where the
  // condition of the column starts to tell.
  std::cout << "[ measure  ] bead column n = 1e5 at rest: residual " << r.residual
            << ", residual_scaled " << r.residual_scaled << "\n";
  double err = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    err = std::max(err, std::abs(z(i) - static_cast<double>(n - i) * hg));
  // cond(W) ≈ 4n²/π² ≈ 4e9 bounds the forward error by about cond·ε ≈ 1e-6 relative; the
  // factorization does much better (2.4e-9 measured).
  EXPECT_LE(err, 1e-7 * static_cast<double>(n) * hg);
  // A mixed problem: the column pressed down on every other contact, pulled apart on the others.
  Eigen::VectorXd q2 = Eigen::VectorXd::Constant(n, -hg);
  for (Eigen::Index i = 1; i < n; i += 2) q2(i) = hg;
  Eigen::VectorXd z2;
  const auto r2 = bpp.solve(W, q2, z2);
  ASSERT_TRUE(r2.ok()) << nsts::to_string(r2.status);
  EXPECT_LE(r2.iterations, 10);
}

TEST(BlockPivoting, FailureIsReportedWithFiniteOutput) {
  const Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d q(-1.0, 0.5);
  Eigen::VectorXd z;
  for (int which = 0; which < 6; ++which) {
    nsts::block_pivoting_lcp bpp;
    if (which == 0) bpp.tolerance = 0.0;
    if (which == 1) bpp.tolerance = std::nan("");
    if (which == 2) bpp.max_iterations = 0;
    if (which == 3) bpp.trials = -1;
    if (which == 4) bpp.tolerance = 1.0;  // would accept z = 0 on an infeasible problem
    if (which == 5) bpp.tolerance = -1e-10;
    EXPECT_EQ(bpp.solve(M, q, z).status, lcp_status::bad_input) << which;
    EXPECT_EQ(z.size(), 2);
    EXPECT_TRUE(z.allFinite());
    EXPECT_EQ(bpp.solve(sparse(M.sparseView()), q, z).status, lcp_status::bad_input) << which;
  }
  const nsts::block_pivoting_lcp bpp;
  EXPECT_EQ(bpp.solve(Eigen::MatrixXd::Identity(2, 3), q, z).status, lcp_status::not_applicable);
  // A singular W (redundant contacts) and an infeasible q: W_FF = W is singular at the start.
  Eigen::Matrix2d S;
  S << 1.0, -1.0, -1.0, 1.0;
  for (const bool use_sparse : {false, true}) {
    const auto r = use_sparse ? bpp.solve(sparse(S.sparseView()), Eigen::Vector2d(-1.0, -1.0), z)
                              : bpp.solve(S, Eigen::Vector2d(-1.0, -1.0), z);
    EXPECT_NE(r.status, lcp_status::solved) << nsts::to_string(r.status);
    EXPECT_EQ(z.size(), 2);
    EXPECT_TRUE(z.allFinite());
  }
  // The iteration cap: Murty's problem needs more than one iteration from a cold start.
  nsts::block_pivoting_lcp capped;
  capped.max_iterations = 1;
  const cat::problem p = cat::murty(6, false);
  const auto rc = capped.solve(p.M, p.q, z);
  EXPECT_EQ(rc.status, lcp_status::iteration_limit);
  EXPECT_EQ(rc.iterations, 1);
  EXPECT_TRUE(z.allFinite());
}

}  // namespace
