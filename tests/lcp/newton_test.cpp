// Unit tests of lcp/newton_lcp.hpp (semismooth Newton on the Fischer–Burmeister equation).
// Every answer is checked independently of the backend's flag (solves_lcp: complementarity
// coefficient by coefficient and the shared residual), against hand solutions, and against the
// exact enumerative_lcp on P-matrices (unique solution, so z itself is compared). Problems
// without a solution must never be reported solved, and no output may be NaN.

// Both test files of this executable define it, so Eigen's allocation hooks agree (ODR).
#define EIGEN_RUNTIME_NO_MALLOC

#include "nsts/lcp/newton_lcp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "lcp_test_support.hpp"
#include "nsts/core/types.hpp"
#include "nsts/lcp/enumerative_lcp.hpp"
#include "nsts/lcp/lcp_backend.hpp"
#include "nsts/lcp/lcp_problem.hpp"

#ifndef NSTS_SHARED_LCP_DIR
#error "NSTS_SHARED_LCP_DIR must be defined (tests/lcp/CMakeLists.txt)"
#endif

namespace {

using nsts::lcp_status;
using nsts_test::solves_lcp;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

static_assert(nsts::detail::check_lcp_backend<nsts::newton_lcp<>>());
static_assert(nsts::detail::check_lcp_backend<nsts::newton_lcp<6>>());

Eigen::VectorXd exact(const Eigen::MatrixXd& W, const Eigen::VectorXd& q) {
  Eigen::VectorXd z;
  EXPECT_EQ(nsts::enumerative_lcp<>{}.solve(W, q, z).status, lcp_status::solved);
  return z;
}

TEST(NewtonLcp, FischerBurmeisterFunction) {
  using nsts::detail::fischer_burmeister;
  EXPECT_EQ(fischer_burmeister(0.0, 0.0), 0.0);
  EXPECT_EQ(fischer_burmeister(3.0, 0.0), 0.0);
  EXPECT_EQ(fischer_burmeister(0.0, 2.0), 0.0);
  EXPECT_NEAR(fischer_burmeister(3.0, 4.0), 2.0, 1e-15);      // 7 − 5
  EXPECT_NEAR(fischer_burmeister(-3.0, 4.0), -4.0, 1e-15);    // 1 − 5
  EXPECT_NEAR(fischer_burmeister(-3.0, -4.0), -12.0, 1e-15);  // −7 − 5
  // No cancellation: φ(a, b) ≈ b for a ≫ b > 0 (the naive a + b − √(a² + b²) gives 0 here).
  EXPECT_NEAR(fischer_burmeister(1e8, 1e-9), 1e-9, 1e-24);
  // No overflow of a² + b².
  EXPECT_TRUE(std::isfinite(fischer_burmeister(1e200, -1e200)));
  EXPECT_NEAR(fischer_burmeister(1e200, 1e200) / 1e200, 2.0 - std::sqrt(2.0), 1e-15);
}

TEST(NewtonLcp, HandSolvedProblems) {
  const nsts::newton_lcp<> newton;
  {  // [[2, 1], [1, 2]], q = (−5, −6): z = (4/3, 7/3).
    Eigen::Matrix2d W;
    W << 2.0, 1.0, 1.0, 2.0;
    const Eigen::Vector2d q(-5.0, -6.0);
    Eigen::VectorXd z;
    const auto r = newton.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_NEAR(z(0), 4.0 / 3.0, 1e-9);
    EXPECT_NEAR(z(1), 7.0 / 3.0, 1e-9);
    EXPECT_TRUE(solves_lcp(W, q, z));
    EXPECT_EQ(r.residual, nsts::lcp_residual(W, q, z).relative);
    EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(W, q, z).scaled);
  }
  {  // [[4, 1, 0], [1, 4, 1], [0, 1, 4]], q = (−3, 1, −3): z = (¾, 0, ¾).
    Eigen::Matrix3d W;
    W << 4, 1, 0, 1, 4, 1, 0, 1, 4;
    const Eigen::Vector3d q(-3.0, 1.0, -3.0);
    Eigen::VectorXd z;
    ASSERT_EQ(newton.solve(W, q, z).status, lcp_status::solved);
    EXPECT_NEAR(z(0), 0.75, 1e-9);
    EXPECT_NEAR(z(1), 0.0, 1e-9);
    EXPECT_GE(z(1), 0.0);  // the projection max(z, 0) is preferred when it is as good
    EXPECT_NEAR(z(2), 0.75, 1e-9);
  }
  {  // Non-symmetric P-matrix [[1, 2], [0, 1]], q = (−1, −1): z = (0, 1), w = (1, 0).
    Eigen::Matrix2d W;
    W << 1.0, 2.0, 0.0, 1.0;
    const Eigen::Vector2d q(-1.0, -1.0);
    Eigen::VectorXd z;
    ASSERT_EQ(newton.solve(W, q, z).status, lcp_status::solved);
    EXPECT_NEAR(z(0), 0.0, 1e-9);
    EXPECT_NEAR(z(1), 1.0, 1e-9);
  }
}

TEST(NewtonLcp, KinksAndDegenerateSolutions) {
  const nsts::newton_lcp<> newton;
  {  // Start at a kink: z = 0, w₀ = q₀ = 0 (index 0 in β). Solution (0, 1).
    const Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d q(0.0, -1.0);
    Eigen::VectorXd z;
    const auto r = newton.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_TRUE(solves_lcp(W, q, z));
    EXPECT_NEAR(z(1), 1.0, 1e-9);
  }
  {  // Every index a kink at the start, and z = 0 solves: 0 iterations.
    Eigen::VectorXd z;
    const auto r = newton.solve(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), z);
    EXPECT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(z, Eigen::Vector3d::Zero());
  }
  {  // Degenerate solution: [[2, 1], [1, 2]], q = (−2, −1): z = (1, 0), w = (0, 0).
    Eigen::Matrix2d W;
    W << 2.0, 1.0, 1.0, 2.0;
    const Eigen::Vector2d q(-2.0, -1.0);
    Eigen::VectorXd z;
    const auto r = newton.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_TRUE(solves_lcp(W, q, z));
    EXPECT_NEAR(z(0), 1.0, 1e-8);
    EXPECT_NEAR(z(1), 0.0, 1e-8);
  }
}

TEST(NewtonLcp, NonNegativeQGivesZeroAtOnce) {
  // z = 0 solves whenever q ≥ 0, for any W (here one that is not even P₀), from any start.
  std::mt19937 rng(12);
  const Eigen::MatrixXd W = nsts_test::random_matrix(rng, 6, 6);
  Eigen::VectorXd q = nsts_test::random_matrix(rng, 6, 1).cwiseAbs();
  q(2) = 0.0;
  Eigen::VectorXd z = Eigen::VectorXd::Constant(6, 2.0);
  const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(z, Eigen::VectorXd::Zero(6));
}

TEST(NewtonLcp, RandomPMatricesMatchEnumeration) {
  std::mt19937 rng(314159);
  int problems = 0, worst_iterations = 0;
  for (Eigen::Index n = 1; n <= 10; ++n) {
    for (int rep = 0; rep < 9; ++rep) {
      Eigen::MatrixXd W;
      switch (rep % 3) {
        case 0: W = nsts_test::random_spd(rng, n); break;
        case 1: {  // positive definite, non-symmetric: SPD + skew-symmetric
          const Eigen::MatrixXd K = nsts_test::random_matrix(rng, n, n);
          W = nsts_test::random_spd(rng, n) + 2.0 * (K - K.transpose());
          break;
        }
        default: {  // upper triangular with positive diagonal: every principal minor > 0
          W = nsts_test::random_matrix(rng, n, n).triangularView<Eigen::Upper>();
          W *= 3.0;
          for (Eigen::Index i = 0; i < n; ++i) W(i, i) = 0.2 + std::abs(W(i, i));
          break;
        }
      }
      const Eigen::VectorXd q = 2.0 * nsts_test::random_matrix(rng, n, 1);
      const Eigen::VectorXd ze = exact(W, q);
      Eigen::VectorXd z;
      const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
      ASSERT_EQ(r.status, lcp_status::solved) << "n = " << n << ", kind " << rep % 3;
      EXPECT_TRUE(solves_lcp(W, q, z));
      EXPECT_LE((z - ze).cwiseAbs().maxCoeff(), 1e-8) << "n = " << n << ", kind " << rep % 3;
      worst_iterations = std::max(worst_iterations, r.iterations);
      ++problems;
    }
  }
  std::cout << "[ measure  ] " << problems << " random P-matrix problems, n ≤ 10: at most "
            << worst_iterations << " Newton iterations\n";
  EXPECT_EQ(problems, 90);
  EXPECT_LE(worst_iterations, 40);
}

TEST(NewtonLcp, SingularPsdRedundantContacts) {
  // Rank-2 Delassus matrix of four contact points (P₀, not P); feasible q.
  Eigen::Matrix<double, 2, 4> G;
  G << 1.0, 1.0, 1.0, 1.0, -1.0, -0.3, 0.4, 1.0;
  const Eigen::Matrix4d W = G.transpose() * G;
  const Eigen::Vector4d q = G.transpose() * Eigen::Vector2d(-1.0, 0.2);
  Eigen::VectorXd z;
  const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
}

TEST(NewtonLcp, RestingStackOfShiftedBoxes) {
  // Three planar boxes (unknowns y, θ each; mass 1, inertia 1.16/12) stacked with horizontal
  // shifts 0, 0.25, −0.2, four contacts spread over each interface's overlap: 12 contacts, rank
  // 6. Resting: b = −h g on every y, q = Gᵀ b. Near the solution set every z_i > 0 and w ≈ 0,
  // so H ≈ W is (nearly) singular, the Newton step fails the descent test, and only gradient
  // steps remained before the Levenberg–Marquardt direction: 100 iterations stuck at a
  // residual of about 6e-9. With it: a few iterations.
  const double shift[3] = {0.0, 0.25, -0.2};
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 12);
  for (Eigen::Index k = 0; k < 3; ++k) {
    const double xu = shift[k], xl = k > 0 ? shift[k - 1] : xu;
    const double left = std::max(xu, xl) - 0.5, right = std::min(xu, xl) + 0.5;
    for (Eigen::Index i = 0; i < 4; ++i) {
      const double p = left + (right - left) * static_cast<double>(i) / 3.0;
      const Eigen::Index c = 4 * k + i;
      G(2 * k, c) = 1.0;
      G(2 * k + 1, c) = p - xu;
      if (k > 0) {
        G(2 * k - 2, c) = -1.0;
        G(2 * k - 1, c) = -(p - xl);
      }
    }
  }
  Eigen::VectorXd minv(6), b = Eigen::VectorXd::Zero(6);
  for (Eigen::Index k = 0; k < 3; ++k) {
    minv(2 * k) = 1.0;
    minv(2 * k + 1) = 12.0 / 1.16;
    b(2 * k) = -9.81e-3;
  }
  const Eigen::MatrixXd W = G.transpose() * minv.asDiagonal() * G;
  const Eigen::VectorXd q = G.transpose() * b;
  Eigen::VectorXd z;
  const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
  ASSERT_EQ(r.status, lcp_status::solved) << r.iterations << " iterations, residual " << r.residual;
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_LE(r.iterations, 10);
}

TEST(NewtonLcp, WarmStartFromTheSolutionTakesNoIteration) {
  std::mt19937 rng(2);
  const Eigen::MatrixXd W = nsts_test::random_spd(rng, 7);
  const Eigen::VectorXd q = nsts_test::random_matrix(rng, 7, 1);
  Eigen::VectorXd z = exact(W, q);
  const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 0);
  // A slightly perturbed warm start converges in a couple of (quadratic) steps.
  Eigen::VectorXd zp = exact(W, q) + Eigen::VectorXd::Constant(7, 1e-4);
  const auto rp = nsts::newton_lcp<>{}.solve(W, q, zp);
  EXPECT_EQ(rp.status, lcp_status::solved);
  EXPECT_LE(rp.iterations, 4);
  Eigen::VectorXd zc;
  EXPECT_GT(nsts::newton_lcp<>{}.solve(W, q, zc).iterations, rp.iterations);
}

TEST(NewtonLcp, IterationCapReportsIterationLimitWithFiniteZ) {
  Eigen::MatrixXd W(6, 6);  // Murty's matrix: 1 on the diagonal, 2 above
  W.setZero();
  for (Eigen::Index i = 0; i < 6; ++i) {
    W(i, i) = 1.0;
    for (Eigen::Index j = i + 1; j < 6; ++j) W(i, j) = 2.0;
  }
  const Eigen::VectorXd q = -Eigen::VectorXd::Ones(6);
  nsts::newton_lcp<> newton;
  newton.max_iterations = 1;
  Eigen::VectorXd z;
  const auto r = newton.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::iteration_limit);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_TRUE(z.allFinite());
  EXPECT_EQ(r.residual, nsts::lcp_residual(W, q, z).relative);
  EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(W, q, z).scaled);
  newton.max_iterations = 0;
  EXPECT_EQ(newton.solve(W, q, z).status, lcp_status::iteration_limit);
  EXPECT_TRUE(z.allFinite());
}

TEST(NewtonLcp, InfeasibleProblemsAreNeverSolvedNorNaN) {
  const nsts::newton_lcp<> newton;
  const auto check = [&](const Eigen::MatrixXd& W, const Eigen::VectorXd& q, const char* what) {
    for (int start = 0; start < 3; ++start) {
      Eigen::VectorXd z;
      if (start == 1) z = Eigen::VectorXd::Constant(q.size(), 10.0);
      if (start == 2) z = Eigen::VectorXd::Constant(q.size(), -1e6);
      const auto r = newton.solve(W, q, z);
      EXPECT_NE(r.status, lcp_status::solved) << what;
      EXPECT_TRUE(r.status == lcp_status::iteration_limit || r.status == lcp_status::no_solution)
          << what << ": " << nsts::to_string(r.status);
      ASSERT_EQ(z.size(), q.size());
      EXPECT_TRUE(z.allFinite()) << what;
      EXPECT_FALSE(std::isnan(r.residual)) << what;
      EXPECT_GT(nsts::lcp_residual(W, q, z).scaled, newton.tolerance) << what;
    }
  };
  check(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::VectorXd::Constant(1, -1.0), "[-1], [-1]");
  check(Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd::Constant(1, -1.0), "[0], [-1]");
  Eigen::MatrixXd W(2, 2);
  W << 1.0, -1.0, -1.0, 1.0;  // PSD; w₁ + w₂ = −2 for every z
  check(W, Eigen::Vector2d(-1.0, -1.0), "PSD infeasible");
  W << 1.0, -3.0, -3.0, 1.0;
  check(W, Eigen::Vector2d(-1.0, -1.0), "indefinite infeasible");
}

TEST(NewtonLcp, BadInputAndNotApplicable) {
  Eigen::Matrix2d W;
  W << 2.0, 1.0, 1.0, 2.0;
  const Eigen::Vector2d q(-1.0, 2.0);
  const auto expect_bad = [&](const nsts::newton_lcp<>& n, const char* what) {
    Eigen::VectorXd z = Eigen::Vector2d(4.0, 4.0);
    EXPECT_EQ(n.solve(W, q, z).status, lcp_status::bad_input) << what;
    EXPECT_EQ(z, Eigen::Vector2d::Zero()) << what;
  };
  nsts::newton_lcp<> n;
  for (double t : {-1.0, 1.0, 3.0, nan, inf}) {
    n = {};
    n.tolerance = t;
    expect_bad(n, "tolerance");
  }
  n = {};
  n.max_iterations = -2;
  expect_bad(n, "max_iterations");
  for (double s : {0.0, 0.5, -0.1, nan}) {
    n = {};
    n.armijo_sigma = s;
    expect_bad(n, "armijo_sigma");
  }
  for (double b : {0.0, 1.0, nan}) {
    n = {};
    n.backtrack_factor = b;
    expect_bad(n, "backtrack_factor");
  }
  n = {};
  n.max_backtracks = 0;
  expect_bad(n, "max_backtracks");
  n = {};
  n.descent_rho = 0.0;
  expect_bad(n, "descent_rho");
  n = {};
  n.descent_p = 2.0;
  expect_bad(n, "descent_p");
  Eigen::VectorXd z;
  Eigen::Matrix2d Wn = W;
  Wn(1, 0) = inf;
  EXPECT_EQ(nsts::newton_lcp<>{}.solve(Wn, q, z).status, lcp_status::bad_input);
  EXPECT_EQ(nsts::newton_lcp<>{}.solve(W, Eigen::Vector2d(nan, 1.0), z).status,
            lcp_status::bad_input);
  EXPECT_TRUE(z.allFinite());
  EXPECT_EQ(nsts::newton_lcp<>{}.solve(Eigen::MatrixXd::Identity(3, 3), q, z).status,
            lcp_status::not_applicable);
  z = Eigen::Vector2d(nan, nan);  // a stale non-finite value is overwritten
  EXPECT_EQ(nsts::newton_lcp<1>{}.solve(W, q, z).status, lcp_status::not_applicable);
  EXPECT_EQ(z, Eigen::Vector2d::Zero());
  // Empty problem: solved, nothing to do.
  EXPECT_EQ(nsts::newton_lcp<>{}.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), z).status,
            lcp_status::solved);
  EXPECT_EQ(z.size(), 0);
}

TEST(NewtonLcp, FixedSizeNeverAllocates) {
  Eigen::Matrix<double, 6, 6> W = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i) {
    W(i, i) = 1.0;
    for (int j = i + 1; j < 6; ++j) W(i, j) = 2.0;
  }
  Eigen::Matrix<double, 6, 1> q;
  q << -126, -124, -120, -112, -96, -64;  // exp_murty2
  Eigen::Matrix<double, 6, 1> z = Eigen::Matrix<double, 6, 1>::Zero();
  nsts::bounded_vector<8> zb;
  nsts::lcp_report r, rb;
  Eigen::internal::set_is_malloc_allowed(false);
  r = nsts::newton_lcp<6>{}.solve(W, q, z);
  rb = nsts::newton_lcp<8>{}.solve(W, q, zb);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(rb.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_TRUE(solves_lcp(W, q, zb));
}

TEST(NewtonLcp, ThroughTheFreeSolveFunction) {
  nsts::lcp_problem<> p;
  p.M = Eigen::Matrix2d::Identity();
  p.q = Eigen::Vector2d(-3.0, 2.0);
  const nsts::lcp_result res = nsts::solve(nsts::newton_lcp<>{}, p);
  ASSERT_TRUE(res.ok());
  EXPECT_NEAR(res.z(0), 3.0, 1e-10);
  EXPECT_NEAR(res.z(1), 0.0, 1e-10);
}

// ---------------------------------------------------------------------------------------------
// The Siconos collection.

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

TEST(NewtonLcpSiconos, PMatrixAndSpdProblemsAreSolved) {
  const fs::path dir(NSTS_SHARED_LCP_DIR);
  if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  for (const std::string name : {"ortiz", "exp_murty", "exp_murty2", "mmc", "deudeu", "trivial"}) {
    Eigen::MatrixXd W;
    Eigen::VectorXd q;
    ASSERT_TRUE(read_lcp(dir / ("siconos_" + name + ".lcp"), W, q)) << name;
    Eigen::VectorXd z;
    const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
    std::cout << "[ measure  ] " << name << " (n = " << q.size() << "): " << r.iterations
              << " Newton iterations, residual " << r.residual << "\n";
    ASSERT_EQ(r.status, lcp_status::solved) << name;
    EXPECT_TRUE(solves_lcp(W, q, z)) << name;
    if (q.size() <= nsts::enumerative_lcp<>::max_enumerated) {  // unique: compare z itself
      EXPECT_LE((z - exact(W, q)).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, z.norm())) << name;
    }
  }
}

TEST(NewtonLcpSiconos, NoFalseSuccessAndNoNaNOnAnyFile) {
  const fs::path dir(NSTS_SHARED_LCP_DIR);
  if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".lcp") continue;
    Eigen::MatrixXd W;
    Eigen::VectorXd q;
    const std::string name = entry.path().stem().string();
    ASSERT_TRUE(read_lcp(entry.path(), W, q)) << name;
    Eigen::VectorXd z;
    const auto r = nsts::newton_lcp<>{}.solve(W, q, z);
    std::cout << "[ measure  ] " << name << " (n = " << q.size()
              << "): " << nsts::to_string(r.status) << " after " << r.iterations << " iterations\n";
    ASSERT_EQ(z.size(), q.size()) << name;
    EXPECT_TRUE(z.allFinite()) << name;
    EXPECT_FALSE(std::isnan(r.residual)) << name;
    if (r.ok()) {  // never a false success
      EXPECT_TRUE(solves_lcp(W, q, z)) << name;
    }
    if (name == "siconos_Pang_isolated_sol_perturbed") {  // no solution exists
      EXPECT_NE(r.status, lcp_status::solved);
    }
    ++files;
  }
  EXPECT_GE(files, 17);
}

}  // namespace
