// Unit tests of lcp/lcp_result.hpp: status names, the report's defaults, the shared
// natural-map residual on hand-computed examples (including NaN and infinity in z), and the
// acceptance rule and classification every backend uses.

#include "nsts/lcp/lcp_result.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <set>
#include <string>

#include "nsts_test_support.hpp"

namespace {

using nsts::lcp_residual;
using nsts::lcp_status;

using nsts_test::nan;
using nsts_test::inf;

TEST(LcpStatus, EveryStatusHasItsName) {
  EXPECT_STREQ(nsts::to_string(lcp_status::solved), "solved");
  EXPECT_STREQ(nsts::to_string(lcp_status::roundoff_limited), "roundoff_limited");
  EXPECT_STREQ(nsts::to_string(lcp_status::iteration_limit), "iteration_limit");
  EXPECT_STREQ(nsts::to_string(lcp_status::ray_termination), "ray_termination");
  EXPECT_STREQ(nsts::to_string(lcp_status::no_solution), "no_solution");
  EXPECT_STREQ(nsts::to_string(lcp_status::not_applicable), "not_applicable");
  EXPECT_STREQ(nsts::to_string(lcp_status::bad_input), "bad_input");
  EXPECT_STREQ(nsts::to_string(static_cast<lcp_status>(17)), "unknown");
  static_assert(nsts::to_string(lcp_status::solved)[0] == 's');
}

TEST(LcpReport, DefaultAndOk) {
  nsts::lcp_report r;
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.residual, 0.0);
  EXPECT_EQ(r.residual_scaled, 0.0);
  for (lcp_status s : {lcp_status::roundoff_limited, lcp_status::iteration_limit,
                       lcp_status::ray_termination, lcp_status::no_solution,
                       lcp_status::not_applicable, lcp_status::bad_input}) {
    r.status = s;
    EXPECT_FALSE(r.ok()) << nsts::to_string(s);
  }
  // set_residual: `residual` is the data-relative measure, `residual_scaled` the componentwise.
  nsts::lcp_residual_value v;
  v.absolute = 3.0;
  v.relative = 1.5;
  v.scaled = 0.25;
  r.set_residual(v);
  EXPECT_EQ(r.residual, 1.5);
  EXPECT_EQ(r.residual_scaled, 0.25);
  // Aggregate initialisation of the first three members still works (test backends use it).
  const nsts::lcp_report a{lcp_status::no_solution, 3, 1.0};
  EXPECT_EQ(a.residual, 1.0);
  EXPECT_EQ(a.residual_scaled, 0.0);
}

TEST(LcpResidual, ZeroAtAnExactSolution) {
  // W = diag(2, 4), q = (−1, 2): z = (½, 0), w = (0, 2).
  const Eigen::Matrix2d W = Eigen::Vector2d(2.0, 4.0).asDiagonal();
  const Eigen::Vector2d q(-1.0, 2.0);
  const auto r = lcp_residual(W, q, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(r.absolute, 0.0);
  EXPECT_EQ(r.scaled, 0.0);
  EXPECT_EQ(r.relative, 0.0);
  EXPECT_TRUE(r.within(0.0));
}

TEST(LcpResidual, HandExamples) {
  // scaled = max_i |min(z_i, w_i)| / s_i with s_i = |q_i| + Σ_j |W_ij| |z_j|.
  const Eigen::Matrix2d W = Eigen::Vector2d(2.0, 4.0).asDiagonal();
  const Eigen::Vector2d q(-1.0, 2.0);
  // relative = ‖min(z, w)‖∞ / ‖q‖∞, here ‖q‖∞ = 2.
  {  // z = (1, ¼): w = (1, 3), min = (1, ¼), s = (1 + 2, 2 + 1) = (3, 3).
    const auto r = lcp_residual(W, q, Eigen::Vector2d(1.0, 0.25));
    EXPECT_EQ(r.absolute, 1.0);
    EXPECT_EQ(r.scaled, 1.0 / 3.0);
    EXPECT_EQ(r.relative, 0.5);
  }
  {  // z = (−½, 0): w = (−2, 2), min = (−2, 0), s₁ = 1 + 1: a negative z is penalised by |min|.
    const auto r = lcp_residual(W, q, Eigen::Vector2d(-0.5, 0.0));
    EXPECT_EQ(r.absolute, 2.0);
    EXPECT_EQ(r.scaled, 1.0);
    EXPECT_EQ(r.relative, 1.0);
  }
  {  // z = 0: w = q, min = (−1, 0), s₁ = |q₁| = 1: z = 0 is no solution at any scale.
    const auto r = lcp_residual(W, q, Eigen::Vector2d::Zero());
    EXPECT_EQ(r.absolute, 1.0);
    EXPECT_EQ(r.scaled, 1.0);
    EXPECT_EQ(r.relative, 0.5);
  }
  {  // Small q is not floored at 1. W = [[1, 1], [0, 1]], q = (−¼, ⅛), z = (⅛, 0):
     // w = (−⅛, ⅛), min = (−⅛, 0), s₁ = ¼ + ⅛.
    Eigen::Matrix2d U;
    U << 1.0, 1.0, 0.0, 1.0;
    const auto r = lcp_residual(U, Eigen::Vector2d(-0.25, 0.125), Eigen::Vector2d(0.125, 0.0));
    EXPECT_EQ(r.absolute, 0.125);
    EXPECT_EQ(r.scaled, 0.125 / 0.375);
    EXPECT_EQ(r.relative, 0.5);  // ‖q‖∞ = ¼
  }
  {  // Off-diagonal coupling: W = [[2, 1], [1, 2]], q = (−3, −3), z = (1, 1): w = 0.
    Eigen::Matrix2d S;
    S << 2.0, 1.0, 1.0, 2.0;
    const auto r = lcp_residual(S, Eigen::Vector2d(-3.0, -3.0), Eigen::Vector2d(1.0, 1.0));
    EXPECT_EQ(r.absolute, 0.0);
    EXPECT_EQ(r.scaled, 0.0);
    // z = (1, 0): w = (−1, −2), min = (−1, −2), s = (3 + 2, 3 + 1).
    const auto r2 = lcp_residual(S, Eigen::Vector2d(-3.0, -3.0), Eigen::Vector2d(1.0, 0.0));
    EXPECT_EQ(r2.absolute, 2.0);
    EXPECT_EQ(r2.scaled, 0.5);
    EXPECT_EQ(r2.relative, 2.0 / 3.0);
  }
  {  // q = 0, z = 0: w = 0, residual 0 (0/0 is not a residual).
    const auto r = lcp_residual(W, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    EXPECT_EQ(r.scaled, 0.0);
    EXPECT_EQ(r.relative, 0.0);
  }
  {  // q = 0, z = (−¼, 0): w = (−½, 0), min = (−½, 0). ‖q‖∞ = 0 is replaced by 1: the
     // data-relative measure is the absolute one.
    const auto r = lcp_residual(W, Eigen::Vector2d::Zero(), Eigen::Vector2d(-0.25, 0.0));
    EXPECT_EQ(r.absolute, 0.5);
    EXPECT_EQ(r.relative, 0.5);
    EXPECT_EQ(r.scaled, 1.0);  // s₁ = |W₁₁||z₁| = ½
  }
}

// The false success, in miniature: W = [[1, −1], [−1, 1]] (PSD, singular), q = (−1, −1)
// has no solution (w₁ + w₂ = −2 for every z). Along the ray z = (t, t) w stays (−1, −1): the
// componentwise measure falls like 1/(2t) and passes any tolerance for t large enough, the
// data-relative one stays 1.
TEST(LcpResidual, DivergingIterateOnAnInfeasibleProblemNeverPasses) {
  Eigen::Matrix2d W;
  W << 1.0, -1.0, -1.0, 1.0;
  const Eigen::Vector2d q(-1.0, -1.0);
  for (double t : {1e3, 1e6, 1e12, 1e15}) {
    const auto r = lcp_residual(W, q, Eigen::Vector2d(t, t));
    EXPECT_EQ(r.absolute, 1.0) << t;
    EXPECT_EQ(r.relative, 1.0) << t;
    EXPECT_NEAR(r.scaled, 1.0 / (1.0 + 2.0 * t), 1e-16) << t;
    EXPECT_FALSE(r.within(0.5)) << t;
    EXPECT_FALSE(r.within(1e-10)) << t;
  }
  const auto big = lcp_residual(W, q, Eigen::Vector2d(1e15, 1e15));
  EXPECT_LE(big.scaled, 1e-15);  // the old test, scaled alone, accepted it at 1e-10
  EXPECT_EQ(nsts::lcp_classify(big, 1e-10, lcp_status::iteration_limit),
            lcp_status::roundoff_limited);
}

TEST(LcpResidual, AcceptanceNeedsBothMeasures) {
  nsts::lcp_residual_value r;
  r.absolute = 1e-3;
  r.relative = 1e-11;
  r.scaled = 1e-11;
  EXPECT_TRUE(r.within(1e-10));
  EXPECT_TRUE(r.within(1e-11));
  EXPECT_FALSE(r.within(0.9e-11));
  EXPECT_EQ(r.tolerance_needed(), 1e-11);
  r.relative = 2e-10;  // data-relative fails
  EXPECT_FALSE(r.within(1e-10));
  EXPECT_EQ(r.tolerance_needed(), 2e-10);
  r.relative = 1e-11;
  r.scaled = 3e-10;  // componentwise fails
  EXPECT_FALSE(r.within(1e-10));
  EXPECT_EQ(r.tolerance_needed(), 3e-10);
  r.scaled = 0.0;
  EXPECT_FALSE(r.within(nan));  // a NaN tolerance accepts nothing
}

TEST(LcpResidual, ClassifyMapsTheTerminalCandidate) {
  using nsts::lcp_classify;
  nsts::lcp_residual_value r;
  r.absolute = 1e-12;
  r.relative = 1e-12;
  r.scaled = 1e-12;
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::iteration_limit), lcp_status::solved);
  r.relative = 1e-3;  // finite, componentwise fine, data-relative not
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::iteration_limit), lcp_status::roundoff_limited);
  r.scaled = 1e-3;  // both fail: the backend's own status
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::iteration_limit), lcp_status::iteration_limit);
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::ray_termination), lcp_status::ray_termination);
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::no_solution), lcp_status::no_solution);
  r.absolute = r.relative = r.scaled = inf;  // non-finite z or w
  EXPECT_EQ(lcp_classify(r, 1e-10, lcp_status::iteration_limit), lcp_status::iteration_limit);
}

TEST(LcpResidual, ToleranceRange) {
  EXPECT_TRUE(nsts::lcp_tolerance_valid(0.0));
  EXPECT_TRUE(nsts::lcp_tolerance_valid(1e-10));
  EXPECT_TRUE(nsts::lcp_tolerance_valid(0.999));
  EXPECT_FALSE(nsts::lcp_tolerance_valid(1.0));  // z = 0 would pass on an infeasible problem
  EXPECT_FALSE(nsts::lcp_tolerance_valid(2.0));
  EXPECT_FALSE(nsts::lcp_tolerance_valid(-1e-10));
  EXPECT_FALSE(nsts::lcp_tolerance_valid(nan));
  EXPECT_FALSE(nsts::lcp_tolerance_valid(inf));
  // Why 1 is excluded: z = 0 on W = [−1], q = [−1] has both measures exactly 1.
  const auto r = lcp_residual(Eigen::Matrix<double, 1, 1>(-1.0), Eigen::Matrix<double, 1, 1>(-1.0),
                              Eigen::Matrix<double, 1, 1>(0.0));
  EXPECT_EQ(r.relative, 1.0);
  EXPECT_EQ(r.scaled, 1.0);
  EXPECT_TRUE(r.within(1.0));
}

TEST(LcpResidual, ScaledResidualIsScaleInvariant) {
  // (W, c q, c z) has c times the absolute residual and the same scaled one, for every c > 0.
  Eigen::Matrix2d S;
  S << 2.0, 1.0, 1.0, 2.0;
  const Eigen::Vector2d q(-3.0, 1.0), z(1.25, 0.5);
  const auto ref = lcp_residual(S, q, z);
  ASSERT_GT(ref.scaled, 0.0);
  for (double c : {1e-12, 1e-6, 1.0, 1e6}) {
    const auto r = lcp_residual(S, Eigen::Vector2d(c * q), Eigen::Vector2d(c * z));
    EXPECT_NEAR(r.absolute, c * ref.absolute, 1e-15 * c) << c;
    EXPECT_NEAR(r.scaled, ref.scaled, 1e-15) << c;
    EXPECT_NEAR(r.relative, ref.relative, 1e-15) << c;
  }
}

TEST(LcpResidual, EachComponentIsMeasuredAtItsOwnScale) {
  // Two uncoupled contacts, one hitting at speed 1 and one creeping at 1e-11: dropping the
  // creeping one's impulse (z₂ = 0) is a relative error of 1 in that component.
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d q(-1.0, -1e-11);
  EXPECT_EQ(lcp_residual(I, q, Eigen::Vector2d(1.0, 0.0)).scaled, 1.0);
  EXPECT_EQ(lcp_residual(I, q, Eigen::Vector2d(1.0, 1e-11)).scaled, 0.0);
  // The data-relative measure alone would accept the dropped impulse: 1e-11 / 1. The rule
  // needs both, so it is rejected.
  const auto dropped = lcp_residual(I, q, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(dropped.relative, 1e-11);
  EXPECT_FALSE(dropped.within(1e-10));
}

TEST(LcpResidual, NaNInZIsInfinite) {
  const Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d q(-1.0, 1.0);
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d z(1.0, 0.0);
    z(i) = nan;
    const auto r = lcp_residual(W, q, z);
    EXPECT_EQ(r.absolute, inf) << i;
    EXPECT_EQ(r.scaled, inf) << i;
    EXPECT_EQ(r.relative, inf) << i;
    EXPECT_FALSE(r.within(0.999));  // can never pass a tolerance check
  }
  // Also when W decouples the NaN coefficient from the others.
  const Eigen::Vector3d z3(0.0, nan, 0.0);
  EXPECT_EQ(lcp_residual(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Ones(), z3).absolute, inf);
}

TEST(LcpResidual, NaNInWIsInfinite) {
  // A finite z with w = W z + q NaN (NaN in W or q): min(z_i, NaN) may return z_i, the residual
  // must not.
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  W(0, 1) = nan;
  EXPECT_EQ(lcp_residual(W, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(0.0, 0.0)).absolute, inf);
  EXPECT_EQ(lcp_residual(Eigen::Matrix2d::Identity(), Eigen::Vector2d(nan, 1.0),
                         Eigen::Vector2d(0.0, 0.0))
                .absolute,
            inf);
}

TEST(LcpResidual, InfinityInZIsInfinite) {
  const Eigen::Matrix<double, 1, 1> W(1.0), q(-1.0);
  EXPECT_EQ(lcp_residual(W, q, Eigen::Matrix<double, 1, 1>(inf)).absolute, inf);
  EXPECT_EQ(lcp_residual(W, q, Eigen::Matrix<double, 1, 1>(-inf)).absolute, inf);
}

TEST(LcpResidual, OverflowInWIsInfinite) {
  // A diverged iterate: W z overflows in one component while the scale |W||z| overflows too
  // (inf / inf must not come out as NaN, which would pass as "no larger than" any residual).
  Eigen::Matrix2d W;
  W << 1.0, -3.0, -3.0, 1.0;
  const auto r = lcp_residual(W, Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(2.8e307, 8.3e307));
  EXPECT_EQ(r.absolute, inf);
  EXPECT_EQ(r.scaled, inf);
  EXPECT_EQ(r.relative, inf);
}

TEST(LcpResidual, WorksOnExpressionsAndDynamicSizes) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd q(3), z(3);
  q << -1.0, 2.0, -3.0;
  z << 1.0, 0.0, 3.0;
  EXPECT_EQ(lcp_residual(W, q, z).absolute, 0.0);
  // Blocks and scaled expressions are accepted without copies.
  EXPECT_EQ(lcp_residual(W.topLeftCorner(2, 2), q.head(2), z.head(2)).absolute, 0.0);
  EXPECT_EQ(lcp_residual(2.0 * W, 2.0 * q, z).absolute, 0.0);
  // Empty problem: residual zero.
  EXPECT_EQ(lcp_residual(Eigen::MatrixXd(0, 0), Eigen::VectorXd(), Eigen::VectorXd()).absolute,
            0.0);
}

}  // namespace
