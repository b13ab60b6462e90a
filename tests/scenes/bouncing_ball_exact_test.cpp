// Tests of nsts::scenes::bouncing_ball_exact against answers computed independently here:
// Ballard's closed form (10) for the paper's Example 1 and the geometric-series hand formula
// for other data.

#include "nsts/scenes/bouncing_ball_exact.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

using nsts_test::expect_invalid;

using nsts::scenes::bouncing_ball_exact;
using nsts::scenes::bouncing_ball_parameters;

using nsts_test::inf;

struct position_velocity {
  double q;
  double v;  // v(t⁺)
};

// Ballard's solution for f = −2, ρ = 1/2, q₀ = 1, v₀ = 0: q = 1 − t² on [0, 1); impacts at
// tₙ = 3 − 2^{2−n}; on [tₙ, tₙ₊₁), Vₙ = 2^{1−n}, v = Vₙ − 2(t − tₙ), q = (t − tₙ)(Vₙ − (t − tₙ));
// rest from 3.
position_velocity ballard(double t) {
  if (t < 1.0) return {1.0 - t * t, -2.0 * t};
  if (t >= 3.0) return {0.0, 0.0};
  int n = 1;
  while (3.0 - std::ldexp(1.0, 1 - n) <= t) ++n;  // t_{n+1} = 3 − 2^{1−n}
  const double tn = 3.0 - std::ldexp(1.0, 2 - n);
  const double Vn = std::ldexp(1.0, 1 - n);
  const double s = t - tn;
  return {s * (Vn - s), Vn - 2.0 * s};
}

// Hand formula for any data: first landing τ₁ from the quadratic, then flights of 2Vₙ/|f| with
// Vₙ₊₁ = ρ Vₙ, summed as a geometric series.
struct hand_ball {
  double g;  // |f|
  double rho;
  double tau1;  // first landing
  double V1;    // speed after the first impact

  explicit hand_ball(const bouncing_ball_parameters& p) : g(-p.f), rho(p.rho) {
    tau1 = (p.v0 + std::sqrt(p.v0 * p.v0 + 2.0 * g * p.q0)) / g;
    V1 = rho * std::sqrt(p.v0 * p.v0 + 2.0 * g * p.q0);
  }
  // Duration of the flight after impact n, and time of impact n (n ≥ 1).
  double flight(int n) const { return 2.0 * V1 * std::pow(rho, n - 1) / g; }
  double impact(int n) const {
    return tau1 + (2.0 * V1 / g) * (1.0 - std::pow(rho, n - 1)) / (1.0 - rho);
  }
  double accumulation() const { return tau1 + 2.0 * V1 / (g * (1.0 - rho)); }
};

TEST(BouncingBallExact, PaperDataImpactsAreBallards) {
  const bouncing_ball_exact ball(bouncing_ball_parameters{}, 5.0);
  const std::vector<double>& impacts = ball.impact_times();
  ASSERT_GE(impacts.size(), 45u);
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    const int n = static_cast<int>(i) + 1;
    EXPECT_DOUBLE_EQ(impacts[i], 3.0 - std::ldexp(1.0, 2 - n)) << "impact " << n;
    EXPECT_DOUBLE_EQ(ball.v_minus(impacts[i]), -std::ldexp(1.0, 2 - n)) << "impact " << n;
    if (i + 1 < impacts.size()) {
      EXPECT_DOUBLE_EQ(ball.v_plus(impacts[i]), std::ldexp(1.0, 1 - n)) << "impact " << n;
    }
  }
  // The last listed impact is followed by a flight shorter than the documented threshold.
  EXPECT_LT(std::ldexp(1.0, 1 - static_cast<int>(impacts.size())),
            bouncing_ball_exact::negligible_flight * 3.0);
  EXPECT_EQ(ball.accumulation_time(), 3.0);
  EXPECT_EQ(ball.rest_time(), impacts.back());
  EXPECT_LT(3.0 - ball.rest_time(), 1e-14);
  EXPECT_EQ(ball.time_horizon(), 5.0);
}

TEST(BouncingBallExact, PaperDataTrajectoryIsBallards) {
  const bouncing_ball_exact ball(bouncing_ball_parameters{}, 5.0);
  std::vector<double> t = nsts_test::uniform_grid(5.0, 100000);
  for (int j = 1; j <= 40; ++j) t.push_back(3.0 - std::ldexp(1.0, -j) / 3.0);  // near t∞
  for (double s : t) {
    const position_velocity exact = ballard(s);
    EXPECT_NEAR(ball.q(s), exact.q, 1e-15) << "t = " << s;
    EXPECT_NEAR(ball.v_plus(s), exact.v, 1e-15) << "t = " << s;
    EXPECT_GE(ball.q(s), 0.0) << "t = " << s;
    EXPECT_EQ(ball.multiplier(s), s >= ball.rest_time() ? 2.0 : 0.0) << "t = " << s;
  }
  EXPECT_EQ(ball.q(5.0), 0.0);
  EXPECT_EQ(ball.v_minus(4.0), 0.0);
}

TEST(BouncingBallExact, BallardsFormAgreesWithPrintedFormAndEvents) {
  // Cross-check of the closed form used: against the event-by-event hand formula,
  // and against the paper's printed (10), on [3 − 2^{1−n}, 3 − 2^{−n}), n ≥ 0:
  // q = −(t − 3)² − 3·2^{−n}(t − 1) + 2^{1−n}(3 − 2^{−n}), v = −2(t − 3) − 3·2^{−n}
  // (i.e. q = (t − tₙ₊₁)(Vₙ₊₁ − (t − tₙ₊₁)) with tₙ₊₁ = 3 − 2^{1−n}, Vₙ₊₁ = 2^{−n}).
  const hand_ball hand(bouncing_ball_parameters{});
  for (int n = 1; n <= 20; ++n) EXPECT_DOUBLE_EQ(hand.impact(n), 3.0 - std::ldexp(1.0, 2 - n));
  for (int n = 0; n <= 20; ++n) {
    const double e = std::ldexp(1.0, -n);
    for (int j = 0; j < 10; ++j) {
      const double t = 3.0 - 2.0 * e + e * j / 10.0;
      const double q = -(t - 3.0) * (t - 3.0) - 3.0 * e * (t - 1.0) + 2.0 * e * (3.0 - e);
      EXPECT_NEAR(ballard(t).q, q, 1e-14) << "t = " << t;
      EXPECT_NEAR(ballard(t).v, -2.0 * (t - 3.0) - 3.0 * e, 1e-14) << "t = " << t;
    }
  }
}

TEST(BouncingBallExact, OtherDataMatchHandFormula) {
  bouncing_ball_parameters p;
  p.f = -9.81;
  p.rho = 0.8;
  p.q0 = 2.0;
  p.v0 = 1.0;
  const double T = 10.0;
  const bouncing_ball_exact ball(p, T);
  const hand_ball hand(p);
  const std::vector<double>& impacts = ball.impact_times();
  ASSERT_GE(impacts.size(), 100u);
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    const int n = static_cast<int>(i) + 1;
    EXPECT_NEAR(impacts[i], hand.impact(n), 1e-13) << "impact " << n;
    const double landing_speed = n == 1 ? hand.V1 / p.rho : hand.V1 * std::pow(p.rho, n - 2);
    EXPECT_NEAR(ball.v_minus(impacts[i]), -landing_speed, 1e-12) << "impact " << n;
  }
  EXPECT_LT(hand.flight(static_cast<int>(impacts.size())),
            bouncing_ball_exact::negligible_flight * hand.accumulation());
  EXPECT_NEAR(ball.accumulation_time(), hand.accumulation(), 1e-14);
  for (double s : nsts_test::uniform_grid(T, 20000)) {
    double q = 0.0;
    if (s < hand.tau1) {
      q = p.q0 + p.v0 * s + 0.5 * p.f * s * s;
    } else if (s < hand.accumulation()) {
      int n = 1;
      while (hand.impact(n + 1) <= s && n < 400) ++n;
      const double V = hand.V1 * std::pow(p.rho, n - 1);
      const double r = s - hand.impact(n);
      q = V * r + 0.5 * p.f * r * r;
    }
    EXPECT_NEAR(ball.q(s), q, 1e-12) << "t = " << s;
    EXPECT_GE(ball.q(s), 0.0) << "t = " << s;
  }
  EXPECT_EQ(ball.multiplier(9.0), 9.81);
}

TEST(BouncingBallExact, AccumulationLaterThanTheHorizonIsNotReported) {
  const bouncing_ball_exact ball(bouncing_ball_parameters{}, 2.9);
  EXPECT_EQ(ball.accumulation_time(), inf);
  EXPECT_EQ(ball.rest_time(), inf);
  ASSERT_EQ(ball.impact_times().size(), 5u);  // 1, 2, 2.5, 2.75, 2.875
  EXPECT_EQ(ball.impact_times().back(), 2.875);
  EXPECT_NEAR(ball.q(2.9), ballard(2.9).q, 1e-15);
}

TEST(BouncingBallExact, PlasticImpactStopsTheBall) {
  bouncing_ball_parameters p;
  p.rho = 0.0;
  const bouncing_ball_exact ball(p, 5.0);
  ASSERT_EQ(ball.impact_times(), std::vector<double>{1.0});
  EXPECT_EQ(ball.v_minus(1.0), -2.0);
  EXPECT_EQ(ball.v_plus(1.0), 0.0);
  EXPECT_EQ(ball.accumulation_time(), inf);
  EXPECT_EQ(ball.rest_time(), 1.0);
  EXPECT_DOUBLE_EQ(ball.q(0.5), 0.75);
  EXPECT_EQ(ball.q(1.5), 0.0);
  EXPECT_EQ(ball.multiplier(0.5), 0.0);
  EXPECT_EQ(ball.multiplier(1.0), 2.0);
  EXPECT_EQ(ball.multiplier(4.0), 2.0);
}

TEST(BouncingBallExact, ImpactAtTimeZero) {
  bouncing_ball_parameters p;
  p.q0 = 0.0;
  p.v0 = -1.0;
  const bouncing_ball_exact ball(p, 5.0);
  const std::vector<double>& impacts = ball.impact_times();
  ASSERT_GE(impacts.size(), 3u);
  EXPECT_EQ(impacts[0], 0.0);
  EXPECT_EQ(ball.v_minus(0.0), -1.0);
  EXPECT_EQ(ball.v_plus(0.0), 0.5);
  EXPECT_EQ(ball.q(0.0), 0.0);
  // Flights 2Vₙ/|f| = 0.5, 0.25, …: impacts at 0.5, 0.75, …, accumulation at 1.
  EXPECT_DOUBLE_EQ(impacts[1], 0.5);
  EXPECT_DOUBLE_EQ(impacts[2], 0.75);
  EXPECT_DOUBLE_EQ(ball.q(0.25), 0.25 * (0.5 - 0.25));
  EXPECT_DOUBLE_EQ(ball.accumulation_time(), 1.0);
}

TEST(BouncingBallExact, AtRestFromTheStart) {
  bouncing_ball_parameters p;
  p.q0 = 0.0;
  p.v0 = 0.0;
  const bouncing_ball_exact ball(p, 5.0);
  EXPECT_TRUE(ball.impact_times().empty());
  EXPECT_EQ(ball.rest_time(), 0.0);
  EXPECT_EQ(ball.accumulation_time(), inf);
  for (double s : {0.0, 1.0, 5.0}) {
    EXPECT_EQ(ball.q(s), 0.0);
    EXPECT_EQ(ball.v_minus(s), 0.0);
    EXPECT_EQ(ball.v_plus(s), 0.0);
    EXPECT_EQ(ball.multiplier(s), 2.0);
  }
}

TEST(BouncingBallExact, ElasticBallNeverAccumulates) {
  bouncing_ball_parameters p;
  p.rho = 1.0;
  const bouncing_ball_exact ball(p, 20.0);
  const std::vector<double>& impacts = ball.impact_times();
  ASSERT_EQ(impacts.size(), 10u);  // 1, 3, …, 19
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    EXPECT_DOUBLE_EQ(impacts[i], 1.0 + 2.0 * static_cast<double>(i));
    EXPECT_DOUBLE_EQ(ball.v_minus(impacts[i]), -2.0);
    EXPECT_DOUBLE_EQ(ball.v_plus(impacts[i]), 2.0);
  }
  EXPECT_EQ(ball.accumulation_time(), inf);
  EXPECT_EQ(ball.rest_time(), inf);
  for (double s : nsts_test::uniform_grid(20.0, 4000)) {
    const double r = std::fmod(s + 1.0, 2.0) - 1.0;  // time from the nearest apex t = 2j
    EXPECT_NEAR(ball.q(s), 1.0 - r * r, 1e-13) << "t = " << s;
    EXPECT_EQ(ball.multiplier(s), 0.0);
  }
}

TEST(BouncingBallExact, ContinuityJumpsAndNonnegativity) {
  for (const double rho : {0.0, 0.3, 0.5, 0.9, 1.0}) {
    bouncing_ball_parameters p;
    p.rho = rho;
    p.f = -9.81;
    p.q0 = 0.7;
    p.v0 = 2.0;
    const bouncing_ball_exact ball(p, 8.0);
    for (double t : ball.impact_times()) {
      EXPECT_EQ(ball.q(t), 0.0);
      EXPECT_NEAR(ball.v_plus(t), -rho * ball.v_minus(t), 1e-13) << "rho " << rho << " t " << t;
      EXPECT_LE(ball.v_minus(t), 0.0);
      const double d = 1e-9;
      if (t > d) {
        EXPECT_NEAR(ball.q(t - d), 0.0, 1e-8);
      }
      EXPECT_NEAR(ball.q(t + d), 0.0, 1e-8);
    }
    for (double s : nsts_test::uniform_grid(8.0, 20000)) {
      EXPECT_GE(ball.q(s), 0.0) << "rho " << rho << " t " << s;
      EXPECT_NEAR(ball.v_minus(s), ball.v_plus(s), 1e-12) << "rho " << rho << " t " << s;
    }
  }
}

TEST(BouncingBallExact, TimesSlightlyPastTheHorizonAreAccepted) {
  const bouncing_ball_exact ball(bouncing_ball_parameters{}, 5.0);
  EXPECT_EQ(ball.q(5.0 + 1e-13), 0.0);
  expect_invalid([&] { (void)ball.q(5.1); }, "t");
  expect_invalid([&] { (void)ball.v_minus(-1e-300); }, "t");
  expect_invalid([&] { (void)ball.v_plus(std::nan("")); }, "t");
  expect_invalid([&] { (void)ball.multiplier(inf); }, "t");
}

TEST(BouncingBallExact, RejectsBadParameters) {
  const auto with = [](auto change, double T = 5.0) {
    return [change, T] {
      bouncing_ball_parameters p;
      change(p);
      (void)bouncing_ball_exact(p, T);
    };
  };
  expect_invalid(with([](bouncing_ball_parameters& p) { p.f = 0.0; }), "f");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.f = 1.0; }), "f");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.f = -inf; }), "f");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.f = std::nan(""); }), "f");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.rho = -0.1; }), "rho");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.rho = 1.5; }), "rho");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.rho = std::nan(""); }), "rho");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.q0 = -1e-3; }), "q0");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.q0 = inf; }), "q0");
  expect_invalid(with([](bouncing_ball_parameters& p) { p.v0 = inf; }), "v0");
  expect_invalid(with([](bouncing_ball_parameters&) {}, 0.0), "T");
  expect_invalid(with([](bouncing_ball_parameters&) {}, -1.0), "T");
  expect_invalid(with([](bouncing_ball_parameters&) {}, inf), "T");
  EXPECT_THROW(with([](bouncing_ball_parameters& p) { p.rho = 2.0; })(), nsts::invalid_argument);
  // Finite data whose initial energy v0² − 2 f q0 overflows.
  expect_invalid(with([](bouncing_ball_parameters& p) { p.f = -1e300, p.q0 = 1e300; }),
                 "v0^2 + (k/m) q0^2 - 2 (f/m) q0 = inf");
}

// The elastic ball bounces every 2 time units forever: past max_impacts impacts on [0, T] the
// constructor stops naming T (T = 1e8 died of std::bad_alloc).
TEST(BouncingBallExact, MoreImpactsThanTheBoundAreRefusedNamingT) {
  bouncing_ball_parameters p;
  p.rho = 1.0;
  EXPECT_EQ(bouncing_ball_exact(p, 20.0, 10).impact_times().size(), 10u);  // 1, 3, …, 19
  expect_invalid([&] { (void)bouncing_ball_exact(p, 21.0, 10); },
                 "T = 21: the solution has more than 10 impacts on [0, T] (impact 11 at t = 21)");
  expect_invalid([&] { (void)bouncing_ball_exact(p, 1e8); },
                 "T = 100000000: the solution has more than 1000000 impacts");
}

}  // namespace
