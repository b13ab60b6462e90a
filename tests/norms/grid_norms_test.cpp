#include "nsts/norms/grid_norms.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using nsts_test::throws_naming;

Eigen::VectorXd vec2(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

using nsts_test::nan;
using nsts_test::inf;

// Non-uniform grid t = {0, 1, 3}: weights h = {1, 2, 2} (the last repeats the last step).
TEST(GridLpNorm, HandComputedOnNonUniformGrid) {
  const std::vector<double> t{0.0, 1.0, 3.0};
  const std::vector<double> e{1.0, -2.0, 3.0};
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 1.0), 1.0 + 2.0 * 2.0 + 2.0 * 3.0);
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 2.0), std::sqrt(1.0 + 2.0 * 4.0 + 2.0 * 9.0));
  EXPECT_NEAR(nsts::grid_lp_norm(t, e, 3.0), std::cbrt(1.0 + 2.0 * 8.0 + 2.0 * 27.0), 1e-14);
}

TEST(GridLpNorm, UniformGridIsThePapersFormula) {
  const double h = 0.25;
  const std::vector<double> t{0.0, h, 2 * h, 3 * h, 4 * h};
  const std::vector<double> e{0.5, -1.0, 2.0, 0.0, 1.5};
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 1.0), h * (0.5 + 1.0 + 2.0 + 0.0 + 1.5));
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 2.0), std::sqrt(h * (0.25 + 1.0 + 4.0 + 0.0 + 2.25)));
}

TEST(GridLpNorm, ZeroErrorHasZeroNorm) {
  EXPECT_EQ(nsts::grid_lp_norm({0.0, 0.5, 2.0}, {0.0, -0.0, 0.0}, 2.0), 0.0);
}

TEST(GridLpNorm, LargeValuesAndExponentDoNotOverflow) {
  // (1 · 1e200^4 + 1 · 1e200^4)^{1/4} = 2^{1/4} · 1e200, although 1e200^4 overflows.
  const double norm = nsts::grid_lp_norm({0.0, 1.0}, {1e200, 1e200}, 4.0);
  EXPECT_NEAR(norm / 1e200, std::pow(2.0, 0.25), 1e-14);
}

TEST(GridLpNorm, LargeExponentTendsToUniformNorm) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> e{0.1, -0.7, 0.3, 0.2};
  EXPECT_NEAR(nsts::grid_lp_norm(t, e, 400.0), 0.7, 0.7 * 0.01);
}

TEST(GridLpNorm, VectorValuesUseTheMaxNorm) {
  const std::vector<double> t{0.0, 1.0, 3.0};
  const std::vector<Eigen::VectorXd> e{vec2(1.0, -3.0), vec2(2.0, 0.5), vec2(0.0, 0.0)};
  // |e_i| = 3, 2, 0 with weights 1, 2, 2.
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 1.0), 3.0 + 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(nsts::grid_lp_norm(t, e, 2.0), std::sqrt(9.0 + 2.0 * 4.0));
}

TEST(GridLpNorm, RejectsBadInput) {
  const std::vector<double> t{0.0, 1.0, 2.0};
  const std::vector<double> e{1.0, 2.0, 3.0};
  EXPECT_THROW(nsts::grid_lp_norm(t, e, 0.5), nsts::invalid_argument);
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm(t, e, 0.5); }, "p = 0.5"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm(t, e, inf); }, "p = inf"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm(t, e, nan); }, "p = "));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm(t, {1.0, 2.0}, 1.0); }, "e has size 2"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm({0.0}, std::vector<double>{1.0}, 1.0); },
                            "t.size() = 1"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm({0.0, 1.0, 1.0}, e, 1.0); }, "t[2] = 1"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm({0.0, 2.0, 1.0}, e, 1.0); }, "t[2] = 1"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm({0.0, nan, 1.0}, e, 1.0); }, "t[1] = nan"));
  EXPECT_TRUE(throws_naming([&] { nsts::grid_lp_norm(t, {1.0, inf, 0.0}, 1.0); }, "e[1] = inf"));
}

TEST(GridLpNorm, RejectsBadVectorInput) {
  const std::vector<double> t{0.0, 1.0};
  Eigen::VectorXd three(3);
  three << 1.0, 2.0, 3.0;
  EXPECT_TRUE(throws_naming(
      [&] {
        nsts::grid_lp_norm(t, {vec2(1.0, 2.0), three}, 1.0);
      },
      "e[1] has size 3"));
  EXPECT_TRUE(throws_naming(
      [&] {
        nsts::grid_lp_norm(t, {vec2(1.0, 2.0), vec2(0.0, nan)}, 1.0);
      },
      "e[1][1] = nan"));
}

TEST(GridUniformNorm, IsTheLargestMagnitude) {
  EXPECT_EQ(nsts::grid_uniform_norm({0.5, -4.0, 3.0}), 4.0);
  EXPECT_EQ(nsts::grid_uniform_norm(std::vector<double>{-0.0}), 0.0);
  EXPECT_EQ(nsts::grid_uniform_norm({vec2(1.0, -3.0), vec2(2.5, 0.5)}), 3.0);
}

TEST(GridUniformNorm, RejectsBadInput) {
  EXPECT_TRUE(throws_naming([] { nsts::grid_uniform_norm(std::vector<double>{}); }, "e.size()"));
  EXPECT_TRUE(throws_naming([] { nsts::grid_uniform_norm({1.0, 2.0, nan}); }, "e[2] = nan"));
  EXPECT_TRUE(
      throws_naming([] { nsts::grid_uniform_norm(std::vector<Eigen::VectorXd>{}); }, "e.size()"));
  EXPECT_TRUE(throws_naming([] { nsts::grid_uniform_norm({vec2(inf, 0.0)}); }, "e[0][0] = inf"));
}

TEST(GridError, ScalarIsNumericalMinusExact) {
  const std::vector<double> t{0.0, 0.5, 1.0};
  const std::vector<double> e =
      nsts::grid_error(t, std::vector<double>{1.0, 2.0, 3.0}, [](double s) { return s * s; });
  ASSERT_EQ(e.size(), 3U);
  EXPECT_EQ(e[0], 1.0);
  EXPECT_EQ(e[1], 1.75);
  EXPECT_EQ(e[2], 2.0);
}

TEST(GridError, VectorIsNumericalMinusExact) {
  const std::vector<double> t{0.0, 1.0};
  const std::vector<Eigen::VectorXd> x{vec2(1.0, 1.0), vec2(3.0, -1.0)};
  const auto e = nsts::grid_error(t, x, [](double s) { return vec2(s, 2.0 * s); });
  ASSERT_EQ(e.size(), 2U);
  EXPECT_EQ(e[0], vec2(1.0, 1.0));
  EXPECT_EQ(e[1], vec2(2.0, -3.0));
}

TEST(GridError, RejectsBadInput) {
  const auto exact = [](double s) { return s; };
  EXPECT_TRUE(throws_naming(
      [&] {
        nsts::grid_error(std::vector<double>{0.0}, std::vector<double>{1.0, 2.0}, exact);
      },
      "x has size 2"));
  const std::vector<Eigen::VectorXd> x{vec2(1.0, 1.0)};
  EXPECT_TRUE(throws_naming(
      [&] { nsts::grid_error({0.0}, x, [](double) { return Eigen::VectorXd::Zero(3).eval(); }); },
      "exact(t[0]) has size 3"));
}

}  // namespace
