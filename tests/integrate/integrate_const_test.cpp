// Unit tests of integrate/integrate_const.hpp with a stub stepper: the step count and the grid
// times t_k = t₀ + k·h (exact, by multiplication), the shortened last step, no tiny extra step
// when h divides T − t₀ up to rounding, observer calls, failure handling, bad input.

#include "nsts/integrate/integrate_const.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "integrate_test_support.hpp"
#include "nsts/core/state.hpp"

namespace {

using nsts::step_status;
using nsts_test::initial_state;
using nsts_test::stub_stepper;
using nsts_test::throws_with;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// Records the times it observes.
struct time_recorder {
  std::vector<double> t;
  void operator()(const nsts::state<1>& x) { t.push_back(x.t); }
};

TEST(IntegrateConst, TenStepsOfOneTenth) {
  stub_stepper s;
  auto x = initial_state(0.0);
  time_recorder obs;
  const nsts::integrate_result r = nsts::integrate_const(s, x, 1.0, 0.1, obs);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.status, step_status::success);
  EXPECT_EQ(r.steps, 10);
  ASSERT_EQ(s.h_seen.size(), 10u);
  for (double h : s.h_seen) EXPECT_EQ(h, 0.1);  // every step exactly h, the last included
  ASSERT_EQ(obs.t.size(), 11u);                 // t₀ and after each step
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(obs.t[k], static_cast<double>(k) * 0.1) << k;
    EXPECT_EQ(s.t_seen[k], static_cast<double>(k) * 0.1) << k;
  }
  EXPECT_EQ(obs.t.back(), 1.0);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_EQ(x.t, 1.0);
  EXPECT_EQ(x.v(0), 10.0);  // the stepper's own count
}

struct grid_case {
  double t0, T, h;
  long n;
};

TEST(IntegrateConst, StepCountWhenHDividesUpToRounding) {
  // (T − t₀)/h in floating point lands just below or just above the integer n:
  // 0.3/0.1 = 2.9999999999999996, 0.7/0.1 = 6.999999999999999 (below: ceil gives n anyway);
  // 0.07/0.01 = 7.000000000000001, 0.28/0.01 = 28.000000000000004 (above: without the slack,
  // ceil would add an empty last step, t₇ = 7·0.01 being already 0.07).
  const grid_case cases[] = {
      {0.0, 0.07, 0.01, 7},     {0.0, 0.14, 0.01, 14},  {0.0, 0.28, 0.01, 28},
      {0.0, 1.1, 0.1, 11},      {0.0, 0.3, 0.1, 3},     {0.0, 0.7, 0.1, 7},
      {2.5, 3.5, 0.1, 10},      {0.0, 5.0, 1e-3, 5000}, {0.0, 1.0, 1.0 / 3.0, 3},
      {0.0, 1.0, 0.015625, 64}, {-1.0, 1.0, 0.2, 10},   {1e3, 1e3 + 1.0, 0.01, 100},
  };
  for (const grid_case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "t0 = " << c.t0 << ", T = " << c.T << ", h = " << c.h);
    stub_stepper s;
    auto x = initial_state(c.t0);
    time_recorder obs;
    const auto r = nsts::integrate_const(s, x, c.T, c.h, obs);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.steps, c.n);
    ASSERT_EQ(obs.t.size(), static_cast<std::size_t>(c.n + 1));
    for (double h : s.h_seen) EXPECT_EQ(h, c.h);
    for (long k = 0; k < c.n; ++k) {
      EXPECT_EQ(obs.t[static_cast<std::size_t>(k)], c.t0 + static_cast<double>(k) * c.h) << k;
    }
    EXPECT_EQ(obs.t.back(), c.T);
    EXPECT_EQ(r.t, c.T);
  }
}

TEST(IntegrateConst, ManyMultiplesOfAHundredth) {
  for (int k = 1; k <= 300; ++k) {
    const double T = static_cast<double>(k) * 0.01;
    stub_stepper s;
    auto x = initial_state(0.0);
    const auto r = nsts::integrate_const(s, x, T, 0.01);
    EXPECT_EQ(r.steps, k) << T;
    EXPECT_EQ(x.t, T);
  }
}

TEST(IntegrateConst, LastStepShortenedWhenHDoesNotDivide) {
  {  // T = 1, h = 0.3: 0.3, 0.6, 0.9, then 0.1 to end at 1.
    stub_stepper s;
    auto x = initial_state(0.0);
    time_recorder obs;
    const auto r = nsts::integrate_const(s, x, 1.0, 0.3, obs);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.steps, 4);
    ASSERT_EQ(s.h_seen.size(), 4u);
    EXPECT_EQ(s.h_seen[0], 0.3);
    EXPECT_EQ(s.h_seen[1], 0.3);
    EXPECT_EQ(s.h_seen[2], 0.3);
    EXPECT_EQ(s.h_seen[3], 1.0 - 3.0 * 0.3);  // T minus the grid time t₃
    EXPECT_NEAR(s.h_seen[3], 0.1, 1e-15);
    ASSERT_EQ(obs.t.size(), 5u);
    EXPECT_EQ(obs.t[1], 0.3);
    EXPECT_EQ(obs.t[2], 2.0 * 0.3);
    EXPECT_EQ(obs.t[3], 3.0 * 0.3);
    EXPECT_EQ(obs.t[4], 1.0);
    EXPECT_EQ(x.t, 1.0);
  }
  {  // h longer than the whole span: one step of T − t₀.
    stub_stepper s;
    auto x = initial_state(2.0);
    const auto r = nsts::integrate_const(s, x, 2.5, 1.0);
    EXPECT_EQ(r.steps, 1);
    ASSERT_EQ(s.h_seen.size(), 1u);
    EXPECT_EQ(s.h_seen[0], 0.5);
    EXPECT_EQ(x.t, 2.5);
  }
  {  // A remainder of a few percent of h is a real (short) step, not rounding.
    stub_stepper s;
    auto x = initial_state(0.0);
    const auto r = nsts::integrate_const(s, x, 1.02, 0.1);
    EXPECT_EQ(r.steps, 11);
    EXPECT_NEAR(s.h_seen.back(), 0.02, 1e-15);
    EXPECT_EQ(x.t, 1.02);
  }
}

TEST(IntegrateConst, SlackOfAFewUlpsOnTheStepCount) {
  {  // T − t₀ exceeds 10 h by one ulp of T: rounding, no extra step; the run ends exactly at T.
    stub_stepper s;
    auto x = initial_state(0.0);
    const double T = std::nextafter(1.0, 2.0);
    const auto r = nsts::integrate_const(s, x, T, 0.1);
    EXPECT_EQ(r.steps, 10);
    EXPECT_EQ(x.t, T);
  }
  {  // An excess of 5e-10 (far more than rounding) is a tiny step of its own.
    stub_stepper s;
    auto x = initial_state(0.0);
    const double T = 1.0 + 5e-10;
    const auto r = nsts::integrate_const(s, x, T, 0.1);
    EXPECT_EQ(r.steps, 11);
    EXPECT_NEAR(s.h_seen.back(), 5e-10, 1e-15);
    EXPECT_EQ(x.t, T);
  }
}

// A stepper that records only the longest step (for long runs).
struct longest_step {
  double h_max = 0.0;
  long calls = 0;
  nsts::step_result step(nsts::state<1>& x, double h) {
    h_max = std::max(h_max, h);
    ++calls;
    x.t += h;
    return {};
  }
};

// Regression test of a fixed bug: the slack 1e-9 is relative to the number of steps, so on a
// long run a genuine remainder smaller than n·1e-9 steps is folded into the last step, which is
// then LONGER than h — the documentation says the last step is shortened. Here n = 10⁷ steps
// and T − t₀ = (n + 0.005) h: the last step is 1.005 h (for n ≥ 10⁹ even whole steps merge).
// Expected: n + 1 steps, none longer than h (up to rounding).
TEST(IntegrateConst, NoStepLongerThanHOnLongRuns) {
  longest_step s;
  auto x = initial_state(0.0);
  const double h = 1e-3, n = 1e7;
  const auto r = nsts::integrate_const(s, x, (n + 0.005) * h, h);
  EXPECT_EQ(r.steps, static_cast<long>(n) + 1);
  EXPECT_LE(s.h_max, h * (1.0 + 1e-12));
}

TEST(IntegrateConst, StateTimeIsResetToTheGrid) {
  stub_stepper s;
  s.time_jitter = 1e-6;  // a stepper whose t + h drifts
  auto x = initial_state(0.0);
  time_recorder obs;
  nsts::integrate_const(s, x, 0.5, 0.1, obs);
  ASSERT_EQ(obs.t.size(), 6u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(obs.t[k], static_cast<double>(k) * 0.1);
  EXPECT_EQ(x.t, 0.5);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(s.t_seen[k], static_cast<double>(k) * 0.1);
}

TEST(IntegrateConst, EmptySpan) {
  stub_stepper s;
  auto x = initial_state(3.0);
  time_recorder obs;
  const auto r = nsts::integrate_const(s, x, 3.0, 0.1, obs);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.t, 3.0);
  EXPECT_TRUE(s.h_seen.empty());
  ASSERT_EQ(obs.t.size(), 1u);
  EXPECT_EQ(obs.t[0], 3.0);
}

// An observer returning false ends the run where it saw the state: success, stopped_by_observer,
// the time and step count of that state; a void observer never stops it.
struct stop_at {
  double t_stop;
  std::vector<double> t;
  bool operator()(const nsts::state<1>& x) {
    t.push_back(x.t);
    return x.t < t_stop;
  }
};

TEST(IntegrateConst, ObserverReturningFalseEndsTheRun) {
  stub_stepper s;
  auto x = initial_state(0.0);
  stop_at obs{0.35, {}};
  const nsts::integrate_result r = nsts::integrate_const(s, x, 1.0, 0.1, obs);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.stopped_by_observer);
  EXPECT_EQ(r.steps, 4);  // t = 0.4 is the first state at or past 0.35
  EXPECT_EQ(r.t, 0.4);
  EXPECT_EQ(x.t, 0.4);
  EXPECT_EQ(s.h_seen.size(), 4u);  // no step after the stop
  EXPECT_EQ(obs.t.back(), 0.4);
  EXPECT_EQ(r.work.force_evaluations, 4 * 2);
  // Refused at t0: no step at all.
  stub_stepper s0;
  auto x0 = initial_state(0.0);
  stop_at at_start{-1.0, {}};
  const nsts::integrate_result r0 = nsts::integrate_const(s0, x0, 1.0, 0.1, at_start);
  EXPECT_TRUE(r0.ok());
  EXPECT_TRUE(r0.stopped_by_observer);
  EXPECT_EQ(r0.steps, 0);
  EXPECT_EQ(r0.t, 0.0);
  EXPECT_TRUE(s0.h_seen.empty());
  // A run that no observer stops does not say it was stopped.
  stub_stepper s1;
  auto x1 = initial_state(0.0);
  stop_at never{2.0, {}};
  const nsts::integrate_result r1 = nsts::integrate_const(s1, x1, 1.0, 0.1, never);
  EXPECT_FALSE(r1.stopped_by_observer);
  EXPECT_EQ(r1.steps, 10);
}

TEST(IntegrateConst, FailureStopsTheLoop) {
  stub_stepper s;
  s.fail_at = 3;  // the fourth step fails
  auto x = initial_state(0.0);
  time_recorder obs;
  const auto r = nsts::integrate_const(s, x, 1.0, 0.1, obs);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, step_status::lcp_failed);
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(r.t, 3.0 * 0.1);  // time reached: the last good grid time
  EXPECT_EQ(x.t, 3.0 * 0.1);  // x is the last good state
  EXPECT_EQ(x.v(0), 3.0);
  EXPECT_EQ(s.h_seen.size(), 4u);  // no step after the failure
  ASSERT_EQ(obs.t.size(), 4u);     // t₀ and the three good steps; not the failed one
  EXPECT_EQ(obs.t.back(), 3.0 * 0.1);
  // Work summed over the successful steps only.
  EXPECT_EQ(r.work.force_evaluations, 6);
  EXPECT_EQ(r.work.lcp_solves, 3);
  EXPECT_EQ(r.work.lcp_iterations, 9);
  EXPECT_EQ(r.work.newton_iterations, 12);
}

TEST(IntegrateConst, FailureOnTheFirstStepAndEveryStatusPropagates) {
  for (step_status st : {step_status::lcp_failed, step_status::newton_not_converged,
                         step_status::projection_failed, step_status::non_finite}) {
    stub_stepper s;
    s.fail_at = 0;
    s.failure = st;
    auto x = initial_state(0.5);
    time_recorder obs;
    const auto r = nsts::integrate_const(s, x, 1.0, 0.1, obs);
    EXPECT_EQ(r.status, st) << nsts::to_string(st);
    EXPECT_EQ(r.steps, 0);
    EXPECT_EQ(r.t, 0.5);
    EXPECT_EQ(x.t, 0.5);
    EXPECT_EQ(obs.t.size(), 1u);
    EXPECT_EQ(r.work.force_evaluations, 0);
  }
}

TEST(IntegrateConst, WorkIsSummed) {
  stub_stepper s;
  auto x = initial_state(0.0);
  const auto r = nsts::integrate_const(s, x, 2.0, 0.25);
  EXPECT_EQ(r.steps, 8);
  EXPECT_EQ(r.work.force_evaluations, 16);
  EXPECT_EQ(r.work.lcp_solves, 8);
  EXPECT_EQ(r.work.lcp_iterations, 24);
  EXPECT_EQ(r.work.newton_iterations, 32);
  EXPECT_DOUBLE_EQ(x.q(0), 2.0);  // the stepper integrated q' = 1
}

TEST(IntegrateConst, BadStepThrowsNamingH) {
  for (double h : {0.0, -1.0, nan, inf, -inf}) {
    stub_stepper s;
    auto x = initial_state(0.0);
    time_recorder obs;
    EXPECT_TRUE(throws_with([&] { nsts::integrate_const(s, x, 1.0, h, obs); },
                            {"h = ", "must be finite and > 0"}))
        << h;
    EXPECT_TRUE(s.h_seen.empty());
    EXPECT_TRUE(obs.t.empty());
  }
  stub_stepper s;
  auto x = initial_state(0.0);
  EXPECT_TRUE(throws_with([&] { nsts::integrate_const(s, x, 1.0, -1.0); },
                          {"h = -1: must be finite and > 0"}));
}

TEST(IntegrateConst, BadEndTimeThrowsNamingT) {
  for (double T : {0.5, nan, inf, -inf}) {
    stub_stepper s;
    auto x = initial_state(1.0);
    time_recorder obs;
    EXPECT_TRUE(throws_with([&] { nsts::integrate_const(s, x, T, 0.1, obs); },
                            {"T = ", "must be finite and >= the initial time"}))
        << T;
    EXPECT_TRUE(s.h_seen.empty());
    EXPECT_TRUE(obs.t.empty());
    EXPECT_EQ(x.t, 1.0);
  }
  stub_stepper s;
  auto x = initial_state(1.0);
  EXPECT_TRUE(throws_with([&] { nsts::integrate_const(s, x, 0.5, 0.1); }, {"T = 0.5"}));
}

// A step count beyond max_constant_steps = 2⁴⁸ (T/h = 5e300 did not even fit the loop's counter:
// its conversion to long was undefined, in practice a run of 0 steps reported as success) is
// rejected before any step or observation, naming h, T and the limit; up to the limit the count
// is exact, the last steps included (the 8-ulp slack stays below half a step).
TEST(IntegrateConst, StepCountBeyondTheLimitIsRejectedNamingHAndT) {
  for (const auto& [T, h] : {std::pair{5.0, 1e-300}, std::pair{0x1p63, 1.0},
                             std::pair{0x1p48 + 1.0, 1.0}, std::pair{1e300, 1e-10}}) {
    stub_stepper s;
    auto x = initial_state(0.0);
    time_recorder obs;
    EXPECT_TRUE(throws_with([&] { nsts::integrate_const(s, x, T, h, obs); },
                            {"h = ", "steps over [t0, T] = [0, ",
                             "more than the limit of 281474976710656"}))
        << T << " " << h;
    EXPECT_TRUE(s.h_seen.empty());
    EXPECT_TRUE(obs.t.empty());
    EXPECT_EQ(x.t, 0.0);
  }
  EXPECT_TRUE(throws_with([] { (void)nsts::constant_step_count(0.0, 5.0, 1e-300); },
                          {"h = 1e-300: gives (T - t0)/h = 4.9999999999999997e+300 steps over "
                           "[t0, T] = [0, 5]: more than the limit of 281474976710656"}));
  EXPECT_TRUE(throws_with([] { (void)nsts::constant_step_count(0.0, 5.0, 1e-300, "h_out"); },
                          {"h_out = 1e-300: gives (T - t0)/h_out"}));
  EXPECT_EQ(nsts::max_constant_steps, 1L << 48);
  EXPECT_EQ(nsts::constant_step_count(0.0, 0x1p48, 1.0), 1L << 48);
  EXPECT_EQ(nsts::constant_step_count(0.0, 0x1p48 - 1.0, 1.0), (1L << 48) - 1);
  EXPECT_EQ(nsts::constant_step_count(0.0, 0x1p47 + 0.5, 1.0), (1L << 47) + 1);
  EXPECT_EQ(nsts::constant_step_count(1.0, 1.0, 0.1), 0);
  EXPECT_EQ(nsts::constant_step_count(0.0, 1.0, 0.1), 10);
}

TEST(IntegrateConst, ObserverByValueByReferenceAndDefault) {
  stub_stepper s;
  auto x = initial_state(0.0);
  int calls = 0;
  nsts::integrate_const(s, x, 0.3, 0.1, [&calls](const nsts::state<1>&) { ++calls; });
  EXPECT_EQ(calls, 4);
  x = initial_state(0.0);
  time_recorder rec;
  nsts::integrate_const(s, x, 0.3, 0.1, rec);  // an lvalue observer is used, not copied
  EXPECT_EQ(rec.t.size(), 4u);
  x = initial_state(0.0);
  const auto r = nsts::integrate_const(s, x, 0.3, 0.1);  // null_observer
  EXPECT_EQ(r.steps, 3);
  nsts::null_observer{}(x);
}

}  // namespace
