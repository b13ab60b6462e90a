#include "nsts/norms/order_fit.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using nsts_test::nan;
using nsts_test::throws_naming;

std::vector<double> halvings(int count) {
  std::vector<double> h;
  for (int k = 1; k <= count; ++k) {
    h.push_back(std::ldexp(1.0, -k));
  }
  return h;
}

std::vector<double> power_law(const std::vector<double>& h, double constant, double order) {
  std::vector<double> e;
  for (double hk : h) {
    e.push_back(constant * std::pow(hk, order));
  }
  return e;
}

TEST(FitOrder, RecoversExactPowerLaws) {
  const std::vector<double> h = halvings(12);
  for (double order : {0.5, 1.0, 2.0, 5.0}) {
    const nsts::order_fit fit = nsts::fit_order(h, power_law(h, 3.0, order));
    EXPECT_NEAR(fit.order, order, 1e-12);
    EXPECT_NEAR(fit.intercept, std::log(3.0), 1e-11);
    EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
    EXPECT_EQ(fit.points, h.size());
  }
}

TEST(FitOrder, NonUniformStepSizes) {
  const std::vector<double> h{0.3, 0.11, 0.05, 0.013, 0.002};
  const nsts::order_fit fit = nsts::fit_order(h, power_law(h, 0.7, 1.5));
  EXPECT_NEAR(fit.order, 1.5, 1e-12);
  EXPECT_NEAR(fit.intercept, std::log(0.7), 1e-12);
}

// Points (log h, log e) = (0, 0), (1, 1), (2, 3): slope 3/2, intercept 4/3 − 3/2 = −1/6,
// residuals 1/6, −1/3, 1/6, SS_res = 1/6, SS_tot = 14/3, r² = 1 − 1/28.
TEST(FitOrder, HandComputedRegression) {
  const nsts::order_fit fit =
      nsts::fit_order({1.0, std::exp(1.0), std::exp(2.0)}, {1.0, std::exp(1.0), std::exp(3.0)});
  EXPECT_NEAR(fit.order, 1.5, 1e-14);
  EXPECT_NEAR(fit.intercept, -1.0 / 6.0, 1e-14);
  EXPECT_NEAR(fit.r_squared, 27.0 / 28.0, 1e-14);
  EXPECT_EQ(fit.points, 3U);
}

TEST(FitOrder, FloorDropsRoundOffPoints) {
  std::vector<double> h = halvings(8);
  std::vector<double> e = power_law(h, 1.0, 4.0);  // 2.3e-10 at h = 1/256
  h.insert(h.end(), {1.0 / 512, 1.0 / 1024, 1.0 / 2048});
  e.insert(e.end(), {3e-15, 1e-15, 0.0});  // stagnation at the round-off floor
  const nsts::order_fit with_floor = nsts::fit_order(h, e, 1e-14);
  EXPECT_EQ(with_floor.points, 8U);
  EXPECT_NEAR(with_floor.order, 4.0, 1e-12);
  // Without the floor the stagnating points (but not the zero) enter and spoil the slope.
  const nsts::order_fit without_floor = nsts::fit_order(h, e);
  EXPECT_EQ(without_floor.points, 10U);
  EXPECT_GT(std::abs(without_floor.order - 4.0), 0.1);
  EXPECT_LT(without_floor.r_squared, with_floor.r_squared);
}

TEST(FitOrder, EqualErrorsGiveOrderZero) {
  const nsts::order_fit fit = nsts::fit_order({0.1, 0.01}, {0.5, 0.5});
  EXPECT_EQ(fit.order, 0.0);
  EXPECT_EQ(fit.r_squared, 1.0);
}

TEST(FitOrder, RejectsBadInput) {
  const std::vector<double> h{0.1, 0.05, 0.025};
  const std::vector<double> e{1e-2, 5e-3, 2.5e-3};
  EXPECT_THROW(nsts::fit_order(h, {1.0}), nsts::invalid_argument);
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order(h, {1.0, 2.0}); }, "error has size 2"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order({0.1, 0.0, 0.01}, e); }, "h[1] = 0"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order({0.1, 0.05, -0.01}, e); }, "h[2] = -0.01"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order({nan, 0.05, 0.01}, e); }, "h[0] = nan"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order(h, {1e-2, -1e-3, 1e-4}); }, "error[1] = -0.001"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order(h, {1e-2, 1e-3, nan}); }, "error[2] = nan"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order(h, e, -1.0); }, "floor = -1"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order(h, e, 5e-3); }, "floor = 0.005"));
  EXPECT_TRUE(throws_naming([&] { nsts::fit_order({0.1, 0.1, 0.01}, {1e-2, 2e-2, 0.0}); }, "h:"));
}

}  // namespace
