// Unit tests of lcp/enumerative_lcp.hpp. Every answer is checked independently of the backend's
// flag: complementarity coefficient by coefficient and the shared residual (solves_lcp), hand
// solutions, and projected Gauss–Seidel as a second method on matrices whose solution is unique
// (symmetric positive definite, and strictly diagonally dominant P-matrices).

#include "nsts/lcp/enumerative_lcp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>

#include "lcp_test_support.hpp"
#include "nsts_test_support.hpp"
#include "nsts/core/types.hpp"

namespace {

using nsts::lcp_status;
using nsts_test::solves_lcp;

using nsts_test::nan;

// [[4, 1, 0], [1, 4, 1], [0, 1, 4]], q = (−4, 1, −4): z = (1, 0, 1), w = (0, 3, 0).
Eigen::Matrix3d tridiagonal() {
  Eigen::Matrix3d W;
  W << 4, 1, 0, 1, 4, 1, 0, 1, 4;
  return W;
}

TEST(EnumerativeLcp, TwoByTwoHandProblems) {
  Eigen::Matrix2d W;
  W << 2.0, 1.0, 1.0, 2.0;
  const nsts::enumerative_lcp<> lcp;
  Eigen::VectorXd z;
  {  // q = (−1, 1): z = (½, 0), w = (0, 3/2).
    const Eigen::Vector2d q(-1.0, 1.0);
    const auto r = lcp.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(z, Eigen::Vector2d(0.5, 0.0));
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
  {  // q = (−3, −3): both active, z = (1, 1).
    const Eigen::Vector2d q(-3.0, -3.0);
    ASSERT_TRUE(lcp.solve(W, q, z).ok());
    EXPECT_NEAR(z(0), 1.0, 1e-15);
    EXPECT_NEAR(z(1), 1.0, 1e-15);
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
  {               // q ≥ 0: z = 0, found first (the empty support is tried first on a cold start).
    z.resize(0);  // no warm start
    const auto r = lcp.solve(W, Eigen::Vector2d(1.0, 0.0), z);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(z, Eigen::Vector2d::Zero());
    EXPECT_EQ(r.iterations, 1);
  }
}

TEST(EnumerativeLcp, ThreeByThreeHandProblems) {
  const nsts::enumerative_lcp<> lcp;
  Eigen::VectorXd z;
  {
    const Eigen::Vector3d q(-4.0, 1.0, -4.0);
    const auto r = lcp.solve(tridiagonal(), q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(z, Eigen::Vector3d(1.0, 0.0, 1.0));
    EXPECT_EQ(Eigen::Vector3d(tridiagonal() * z + q), Eigen::Vector3d(0.0, 3.0, 0.0));
    EXPECT_LE(r.residual, 1e-15);
  }
  {  // Non-symmetric P-matrix (principal minors 1, 1, 1, 1, 1, 1, 9), q = −1:
     // by cyclic symmetry z = (⅓, ⅓, ⅓), w = 0, and it is the only solution.
    Eigen::Matrix3d W;
    W << 1, 2, 0, 0, 1, 2, 2, 0, 1;
    const Eigen::Vector3d q = -Eigen::Vector3d::Ones();
    ASSERT_TRUE(lcp.solve(W, q, z).ok());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(z(i), 1.0 / 3.0, 1e-15) << i;
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
}

TEST(EnumerativeLcp, ReportedResidualIsTheSharedResidual) {
  const nsts::enumerative_lcp<> lcp;
  Eigen::VectorXd z;
  const Eigen::Vector3d q(-4.0, 1.0, -4.0);
  const auto r = lcp.solve(tridiagonal(), q, z);
  EXPECT_EQ(r.residual, nsts::lcp_residual(tridiagonal(), q, z).relative);
  EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(tridiagonal(), q, z).scaled);
  const Eigen::Matrix<double, 1, 1> Wn(-1.0), qn(-1.0);
  const auto rn = lcp.solve(Wn, qn, z);
  EXPECT_EQ(rn.residual, nsts::lcp_residual(Wn, qn, z).relative);
  EXPECT_EQ(rn.residual_scaled, nsts::lcp_residual(Wn, qn, z).scaled);
}

// Random symmetric positive definite W (unique solution): the enumeration agrees with PGS.
TEST(EnumerativeLcp, RandomSpdAgreesWithProjectedGaussSeidel) {
  std::mt19937 rng(20120301u);
  const nsts::enumerative_lcp<> lcp;
  int active_total = 0;
  for (Eigen::Index n = 2; n <= 8; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE(::testing::Message() << "n = " << n << ", trial " << trial);
      const Eigen::MatrixXd W = nsts_test::random_spd(rng, n);
      const Eigen::VectorXd q = nsts_test::random_matrix(rng, n, 1);
      Eigen::VectorXd z;
      const auto r = lcp.solve(W, q, z);
      ASSERT_EQ(r.status, lcp_status::solved);
      EXPECT_TRUE(solves_lcp(W, q, z));
      EXPECT_GE(z.minCoeff(), 0.0);
      const Eigen::VectorXd z_pgs = nsts_test::pgs(W, q);
      ASSERT_TRUE(solves_lcp(W, q, z_pgs, 1e-9)) << "PGS did not converge";
      EXPECT_LE((z - z_pgs).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LE(r.iterations, 1 << n);
      active_total += static_cast<int>((z.array() > 0.0).count());
    }
  }
  EXPECT_GT(active_total, 0);  // the random problems are not all trivial (z = 0)
}

// Random strictly diagonally dominant W with positive diagonal (a non-symmetric P-matrix).
TEST(EnumerativeLcp, RandomDiagonallyDominantAgreesWithProjectedGaussSeidel) {
  std::mt19937 rng(62u);
  const nsts::enumerative_lcp<> lcp;
  for (Eigen::Index n = 2; n <= 8; ++n) {
    for (int trial = 0; trial < 10; ++trial) {
      SCOPED_TRACE(::testing::Message() << "n = " << n << ", trial " << trial);
      Eigen::MatrixXd W = nsts_test::random_matrix(rng, n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        W(i, i) = W.row(i).cwiseAbs().sum() + 0.25;  // > Σ_{j≠i} |W_ij|
      }
      const Eigen::VectorXd q = nsts_test::random_matrix(rng, n, 1);
      Eigen::VectorXd z;
      ASSERT_EQ(lcp.solve(W, q, z).status, lcp_status::solved);
      EXPECT_TRUE(solves_lcp(W, q, z));
      const Eigen::VectorXd z_pgs = nsts_test::pgs(W, q);
      ASSERT_TRUE(solves_lcp(W, q, z_pgs, 1e-9)) << "PGS did not converge";
      EXPECT_LE((z - z_pgs).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

TEST(EnumerativeLcp, SingularPsdFromRedundantContacts) {
  // W = [[1, 1], [1, 1]] (two identical contacts), q = (−1, −1): every z ≥ 0 with z₀ + z₁ = 1
  // solves it; one must be found.
  Eigen::Matrix2d W;
  W << 1.0, 1.0, 1.0, 1.0;
  const Eigen::Vector2d q(-1.0, -1.0);
  Eigen::VectorXd z;
  const auto r = nsts::enumerative_lcp<>{}.solve(W, q, z);
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  EXPECT_NEAR(z.sum(), 1.0, 1e-14);
  // Same with q = (−1, −2): w₀ = w₁ + 1 > 0 forces z₀ = 0, then z₁ = 2.
  ASSERT_TRUE(nsts::enumerative_lcp<>{}.solve(W, Eigen::Vector2d(-1.0, -2.0), z).ok());
  EXPECT_NEAR(z(0), 0.0, 1e-15);
  EXPECT_NEAR(z(1), 2.0, 1e-14);
}

TEST(EnumerativeLcp, SingularPsdBoxOnAPlane) {
  // A rigid box (6 dofs: x, y, z, rotations about x, y, z) resting on four corners (±a, ±b, −c):
  // the four normals span only 3 directions, so W = Gᵀ M⁻¹ G (4×4) has rank 3. Falling and
  // tumbling velocity v: the impulses z must make every corner's normal velocity U⁺ = Gᵀ v⁺ ≥ 0
  // (ρ = 0), complementary to z.
  const double a = 0.5, b = 0.3;
  Eigen::Matrix<double, 6, 4> G = Eigen::Matrix<double, 6, 4>::Zero();
  const double xs[4] = {a, -a, -a, a}, ys[4] = {b, b, -b, -b};
  for (int k = 0; k < 4; ++k) {
    G(2, k) = 1.0;     // normal (0, 0, 1)
    G(3, k) = ys[k];   // (r × n)_x = y
    G(4, k) = -xs[k];  // (r × n)_y = −x
  }
  Eigen::Matrix<double, 6, 1> Minv;
  Minv << 0.5, 0.5, 0.5, 3.0, 2.0, 1.5;
  const Eigen::Matrix4d W = G.transpose() * Minv.asDiagonal() * G;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(W);
  ASSERT_EQ(lu.rank(), 3);
  Eigen::Matrix<double, 6, 1> v;
  v << 0.2, 0.0, -1.0, 0.3, -0.4, 0.1;
  const Eigen::Vector4d q = G.transpose() * v;
  Eigen::VectorXd z;
  const auto r = nsts::enumerative_lcp<4>{}.solve(W, q, z);
  ASSERT_EQ(r.status, lcp_status::solved);
  EXPECT_TRUE(solves_lcp(W, q, z));
  const Eigen::Matrix<double, 6, 1> v_plus = v + Minv.asDiagonal() * (G * z);
  EXPECT_GE((G.transpose() * v_plus).minCoeff(), -1e-12);
  EXPECT_NEAR(v_plus(2) - v(2), 0.5 * z.sum(), 1e-14);  // the impulse stops the fall
}

TEST(EnumerativeLcp, InfeasibleProblemsReportNoSolutionWithFiniteZ) {
  const nsts::enumerative_lcp<> lcp;
  {  // M = [−1], q = [−1]: w = −z − 1 < 0 for every z ≥ 0.
    Eigen::VectorXd z;
    const auto r =
        lcp.solve(Eigen::Matrix<double, 1, 1>(-1.0), Eigen::Matrix<double, 1, 1>(-1.0), z);
    EXPECT_EQ(r.status, lcp_status::no_solution);
    ASSERT_EQ(z.size(), 1);
    EXPECT_TRUE(z.allFinite());
    EXPECT_TRUE(std::isfinite(r.residual));
    EXPECT_GT(r.residual, lcp.tolerance);
    EXPECT_GT(r.residual_scaled, lcp.tolerance);
  }
  {  // Zero matrix, q < 0 (every principal submatrix singular and inconsistent).
    Eigen::VectorXd z = Eigen::VectorXd::Constant(2, 3.0);
    const auto r = lcp.solve(Eigen::Matrix2d::Zero(), Eigen::Vector2d(-1.0, -1.0), z);
    EXPECT_EQ(r.status, lcp_status::no_solution);
    ASSERT_EQ(z.size(), 2);
    EXPECT_TRUE(z.allFinite());
  }
  {  // The only candidate solution overflows (z₀ = 1e320): reported, not returned as inf.
    Eigen::Matrix2d W;
    W << 1e-320, 0.0, 0.0, 1.0;
    Eigen::VectorXd z;
    const auto r = lcp.solve(W, Eigen::Vector2d(-1.0, -1.0), z);
    EXPECT_EQ(r.status, lcp_status::no_solution);
    EXPECT_TRUE(z.allFinite()) << z.transpose();
  }
}

TEST(EnumerativeLcp, WarmStartSupportIsTriedFirst) {
  const nsts::enumerative_lcp<> lcp;
  const Eigen::Vector3d q(-4.0, 1.0, -4.0);
  Eigen::VectorXd cold;
  const auto rc = lcp.solve(tridiagonal(), q, cold);
  ASSERT_TRUE(rc.ok());
  EXPECT_GT(rc.iterations, 1);  // the support {0, 2} has size 2: at least 1 + 3 bases first
  Eigen::VectorXd warm(3);
  warm << 0.1, 0.0, 7.0;  // support {0, 2}: the solution's; values irrelevant
  const auto rw = lcp.solve(tridiagonal(), q, warm);
  ASSERT_TRUE(rw.ok());
  EXPECT_EQ(rw.iterations, 1);
  EXPECT_EQ(warm, cold);
  // A wrong warm start costs more bases but gives the same answer.
  Eigen::VectorXd wrong(3);
  wrong << 0.0, 1.0, 0.0;
  const auto rx = lcp.solve(tridiagonal(), q, wrong);
  ASSERT_TRUE(rx.ok());
  EXPECT_GT(rx.iterations, 1);
  EXPECT_EQ(wrong, cold);
  // A warm start of the wrong size is ignored.
  Eigen::VectorXd other(5);
  other.setOnes();
  ASSERT_TRUE(lcp.solve(tridiagonal(), q, other).ok());
  EXPECT_EQ(other, cold);
}

TEST(EnumerativeLcp, TooLargeIsNotApplicable) {
  static_assert(nsts::enumerative_lcp<>::max_enumerated == 20);
  static_assert(nsts::enumerative_lcp<>::max_size == nsts::dynamic);
  const Eigen::Index n = nsts::enumerative_lcp<>::max_enumerated + 1;
  Eigen::VectorXd z;
  const auto r = nsts::enumerative_lcp<>{}.solve(Eigen::MatrixXd::Identity(n, n),
                                                 Eigen::VectorXd::Constant(n, -1.0), z);
  EXPECT_EQ(r.status, lcp_status::not_applicable);
}

TEST(EnumerativeLcp, MisSizedIsNotApplicable) {
  Eigen::VectorXd z;
  EXPECT_EQ(nsts::enumerative_lcp<>{}
                .solve(Eigen::MatrixXd::Identity(2, 3), Eigen::Vector2d(-1.0, -1.0), z)
                .status,
            lcp_status::not_applicable);
  EXPECT_EQ(nsts::enumerative_lcp<>{}
                .solve(Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Constant(2, -1.0), z)
                .status,
            lcp_status::not_applicable);
}

TEST(EnumerativeLcp, NonFiniteIsBadInput) {
  const nsts::enumerative_lcp<> lcp;
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  W(0, 1) = nan;
  Eigen::VectorXd z;
  EXPECT_EQ(lcp.solve(W, Eigen::Vector2d(-1.0, -1.0), z).status, lcp_status::bad_input);
  EXPECT_EQ(z, Eigen::Vector2d::Zero());
  EXPECT_EQ(lcp.solve(Eigen::Matrix2d::Identity(),
                      Eigen::Vector2d(-std::numeric_limits<double>::infinity(), 0.0), z)
                .status,
            lcp_status::bad_input);
  EXPECT_TRUE(z.allFinite());
}

TEST(EnumerativeLcp, FixedBound) {
  using lcp3 = nsts::enumerative_lcp<3>;
  static_assert(lcp3::max_size == 3);
  const lcp3 lcp;
  {  // n = 3 with fixed-size inputs and a heap-free bounded output.
    nsts::bounded_vector<3> z;
    const Eigen::Vector3d q(-4.0, 1.0, -4.0);
    ASSERT_EQ(lcp.solve(tridiagonal(), q, z).status, lcp_status::solved);
    EXPECT_EQ(z, Eigen::Vector3d(1.0, 0.0, 1.0));
  }
  {  // n = 2 with dynamic inputs.
    Eigen::MatrixXd W(2, 2);
    W << 2.0, 1.0, 1.0, 2.0;
    Eigen::VectorXd q(2);
    q << -1.0, 1.0;
    nsts::bounded_vector<3> z;
    ASSERT_TRUE(lcp.solve(W, q, z).ok());
    EXPECT_TRUE(solves_lcp(W, q, z));
  }
  {  // n = 4 exceeds the bound.
    Eigen::VectorXd z;
    EXPECT_EQ(lcp.solve(Eigen::Matrix4d::Identity(), -Eigen::Vector4d::Ones(), z).status,
              lcp_status::not_applicable);
  }
}

TEST(EnumerativeLcp, ToleranceIsTheAcceptanceThreshold) {
  // W = [[1, −1], [−1, 1]], q = (−1, 1 − a): w₁ + w₂ = −a < 0 for every z, no solution. The best
  // basis, z = (1, 0), leaves w = (0, −a) with scaled residual a / (|q₂| + 1) ≈ a/2 and
  // data-relative residual a / ‖q‖∞ = a: a solution to any tolerance above a (the problem is
  // infeasible by a margin of a/2 only, e = (1, 1): −eᵀq / (‖e‖₁ ‖q‖∞) = a/2).
  Eigen::Matrix2d W;
  W << 1.0, -1.0, -1.0, 1.0;
  const Eigen::Vector2d q(-1.0, 1.0 - 2e-4);
  const double best = std::abs(-1.0 + q(1)) / (std::abs(q(1)) + 1.0);
  ASSERT_GT(best, 0.9e-4);
  ASSERT_LT(best, 1.1e-4);
  Eigen::VectorXd z;
  nsts::enumerative_lcp<> strict;
  EXPECT_EQ(strict.solve(W, q, z).status, lcp_status::no_solution);
  nsts::enumerative_lcp<> loose;
  loose.tolerance = 1e-3;
  const auto r = loose.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.residual_scaled, best);
  EXPECT_EQ(r.residual, std::abs(-1.0 + q(1)));  // ‖q‖∞ = 1
  EXPECT_EQ(z, Eigen::Vector2d(1.0, 0.0));
  // Between the two measures: the componentwise one passes, the data-relative one does not.
  nsts::enumerative_lcp<> between;
  between.tolerance = 1.5e-4;
  z.resize(0);
  const auto rb = between.solve(W, q, z);
  EXPECT_EQ(rb.status, lcp_status::roundoff_limited);
  EXPECT_EQ(z, Eigen::Vector2d(1.0, 0.0)) << "the candidate closest to passing is returned";
}

TEST(EnumerativeLcp, SmallRightHandSidesAreSolvedNotRoundedToZero) {
  // The critical windows of RK–Moreau solve LCPs with velocities of 1e-11 (a contact closing
  // at the end of an accumulation), next to contacts at speed 1. z = 0 in a component is a
  // 100 % error there, whatever the other components; with a residual floored at 1 the
  // enumeration accepted it (the accumulation then never closed: 10⁵ windows per step).
  const Eigen::Matrix3d W = Eigen::Vector3d(1.0, 2.0, 1.0).asDiagonal();
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(-1e-11, -2e-11, -5e-12),
                                  Eigen::Vector3d(-1.0, -2e-11, 3.0)}) {
    Eigen::VectorXd z;
    const auto r = nsts::enumerative_lcp<3>{}.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved);
    const Eigen::Vector3d exact = (-q).cwiseMax(0.0).cwiseQuotient(W.diagonal());
    EXPECT_LE((z - exact).cwiseAbs().maxCoeff(), 1e-15 * exact.cwiseAbs().maxCoeff())
        << z.transpose();
    EXPECT_GT(z(1), 0.0);
  }
}

TEST(EnumerativeLcp, EmptyProblemIsSolved) {
  Eigen::VectorXd z;
  const auto r = nsts::enumerative_lcp<>{}.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(), z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(z.size(), 0);
}

}  // namespace

// Supports of one and two contacts are solved by a 2 × 2 complete-pivoting elimination written
// out (the most frequent case in a step); larger ones by Eigen::FullPivLU. On problems whose
// solution has both contacts active (q = −W z*, z* > 0), the answer is checked against
// Eigen::FullPivLU's solve of W z = −q, computed here: regular matrices (random, symmetric with
// equal diagonals, so that the pivot choice meets ties, and ill-conditioned), and the singular
// ones of two redundant contacts, where only the residual can be asked for. Fixed and run-time
// bounds run the same code.
template <class Lcp>
void check_two_contact_supports() {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  const Lcp lcp;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix2d W;
    const double a = u(gen), b = u(gen), c = u(gen);
    switch (trial % 4) {
      case 0:  // diagonally dominant, unsymmetric
        W << a + 2.0, b - 1.0, c - 1.0, a + 2.5;
        break;
      case 1:  // symmetric, equal diagonals: ties in the pivot search
        W << a + 1.0, b * 0.5, b * 0.5, a + 1.0;
        break;
      case 2:  // ill-conditioned symmetric positive definite
        W << a, a * (1.0 - 1e-9), a * (1.0 - 1e-9), a;
        break;
      default:  // two redundant contacts: W = a·[1 1; 1 1], singular
        W << a, a, a, a;
        break;
    }
    const Eigen::Vector2d zstar(u(gen), u(gen));
    const Eigen::Vector2d q = -W * zstar;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2, 1> z;
    const auto r = lcp.solve(W, q, z);
    ASSERT_EQ(r.status, lcp_status::solved) << "trial " << trial << "\n" << W;
    EXPECT_TRUE(solves_lcp(W, q, z)) << "trial " << trial;
    if (trial % 4 == 3) continue;  // singular: z is one of a segment of solutions
    const Eigen::Vector2d reference = Eigen::FullPivLU<Eigen::Matrix2d>(W).solve(-q);
    if (reference.minCoeff() <= 0.0) continue;  // the support found may then differ
    const double cond = W.norm() * W.inverse().norm();
    EXPECT_LE((z - reference).lpNorm<Eigen::Infinity>(),
              8.0 * cond * std::numeric_limits<double>::epsilon() *
                  reference.lpNorm<Eigen::Infinity>())
        << "trial " << trial;
  }
  // A zero 2 × 2 support (both contacts without any coupling) with q = 0: z = 0 solves.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2, 1> z(2);
  z << 1.0, 1.0;  // warm start on the zero support
  ASSERT_TRUE(lcp.solve(Eigen::Matrix2d::Zero(), Eigen::Vector2d::Zero(), z).ok());
  EXPECT_TRUE(solves_lcp(Eigen::Matrix2d::Zero(), Eigen::Vector2d::Zero(), z));
}

TEST(EnumerativeLcp, TwoContactSupportsAgreeWithFullPivLU) {
  check_two_contact_supports<nsts::enumerative_lcp<2>>();
  check_two_contact_supports<nsts::enumerative_lcp<>>();
}
