// Unit tests of integrate/integrate_adaptive.hpp with adaptive_moreau: the run ends exactly at
// T, the accepted step sizes are observable, h_min and h_max are honoured, the work counters
// add up, bad arguments are named.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nsts/nsts.hpp>
#include <vector>

#include "nsts_test_support.hpp"

namespace {

using nsts::adaptive_moreau_parameters;
using nsts::state;
using nsts::step_status;
using nsts::vector;
using ball_stepper = nsts::adaptive_moreau<nsts::scenes::bouncing_ball_model>;

using nsts_test::at;

adaptive_moreau_parameters tolerance(double tol) {
  adaptive_moreau_parameters p;
  p.atol = tol;
  p.rtol = tol;
  return p;
}

// Records each accepted step: the observed time and the stepper's own account of the step.
struct step_log {
  const ball_stepper* stepper;
  std::vector<double> t, h, q;
  std::vector<int> rejections;
  void operator()(const state<1>& x) {
    t.push_back(x.t);
    q.push_back(x.q(0));
    if (t.size() > 1) {
      h.push_back(stepper->last_step());
      rejections.push_back(stepper->last_rejections());
    }
  }
};

TEST(IntegrateAdaptive, EndsExactlyAtTAndTheStepsAreObservable) {
  for (double T : {5.0, 1.234567, 0.3}) {
    ball_stepper st(nsts::scenes::make_bouncing_ball(), tolerance(1e-5));
    state<1> x = nsts::scenes::bouncing_ball_initial_state();
    step_log log{&st, {}, {}, {}, {}};
    const auto res = nsts::integrate_adaptive(st, x, T, 1e-3, log);
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_EQ(x.t, T);
    EXPECT_EQ(res.t, T);
    ASSERT_EQ(log.t.size(), static_cast<std::size_t>(res.steps) + 1);  // t₀ and every step
    EXPECT_EQ(log.t.front(), 0.0);
    EXPECT_EQ(log.t.back(), T);
    for (std::size_t k = 0; k < log.h.size(); ++k) {
      // the observed grid is made of the accepted steps (the last one ends at T exactly)
      EXPECT_NEAR(log.t[k + 1] - log.t[k], log.h[k], 1e-12 * T) << "step " << k;
      EXPECT_GT(log.h[k], 0.0);
    }
    // the steps really vary: tiny near the impacts, large in flight and at rest
    const auto [hmin, hmax] = std::minmax_element(log.h.begin(), log.h.end());
    if (T == 5.0) {
      EXPECT_GT(*hmax / *hmin, 1e3);
    }
    // rejections reported per step add up to the run's counter
    long rejected = 0;
    for (int r : log.rejections) rejected += r;
    EXPECT_EQ(res.work.rejected_steps, rejected);
    // LTI ball: one force evaluation per sub-step, three sub-steps per attempt
    EXPECT_EQ(res.work.force_evaluations, 3 * (res.steps + res.work.rejected_steps));
    EXPECT_LE(res.work.lcp_solves, res.work.force_evaluations);
    EXPECT_EQ(res.work.lcp_solves > 0, T > 1.0);  // contact only after the impact at t = 1
  }
}

// An observer returning false ends the run at the accepted step where it did (here the first
// state past the ball's first impact at t = 1): success, stopped_by_observer, x that state.
TEST(IntegrateAdaptive, ObserverReturningFalseEndsTheRun) {
  ball_stepper st(nsts::scenes::make_bouncing_ball(), tolerance(1e-6));
  state<1> x = nsts::scenes::bouncing_ball_initial_state();
  long seen = 0;
  const auto until_the_impact = [&seen](const state<1>& y) {
    ++seen;
    return y.t < 1.0;
  };
  const auto res = nsts::integrate_adaptive(st, x, 5.0, 1e-3, until_the_impact);
  ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
  EXPECT_TRUE(res.stopped_by_observer);
  EXPECT_GE(x.t, 1.0);
  EXPECT_LT(x.t, 1.1);
  EXPECT_EQ(res.t, x.t);
  EXPECT_EQ(seen, res.steps + 1);  // t₀ and every accepted step, none after the stop
}

TEST(IntegrateAdaptive, StepGrowsByAlphaMaxInFreeFlight) {
  // θ = 1/2 is exact in free flight: every step in the air is 5 times the previous one.
  ball_stepper st(nsts::scenes::make_bouncing_ball(), tolerance(1e-6));
  state<1> x = at(0.0, 1e6, 0.0);  // far above the ground
  step_log log{&st, {}, {}, {}, {}};
  const auto res = nsts::integrate_adaptive(st, x, 1.0, 1e-4, log);
  ASSERT_TRUE(res.ok());
  ASSERT_GE(log.h.size(), 5u);
  EXPECT_EQ(res.work.rejected_steps, 0);
  for (std::size_t k = 1; k + 1 < log.h.size(); ++k) {
    EXPECT_DOUBLE_EQ(log.h[k], 5.0 * log.h[k - 1]) << "step " << k;
  }
  EXPECT_LE(log.h.back(), 5.0 * log.h[log.h.size() - 2]);  // shortened to end at T
}

TEST(IntegrateAdaptive, NoSliverBelowHMinIsLeftBeforeT) {
  // From t = 0 with h0 = 0.3 in free flight and h_min = 0.05, T = 0.34: the first step would
  // leave 0.04 < h_min, so the run takes one step of 0.34.
  adaptive_moreau_parameters p = tolerance(1e-6);
  p.h_min = 0.05;
  ball_stepper st(nsts::scenes::make_bouncing_ball(), p);
  state<1> x = at(0.0, 100.0, 0.0);
  const auto res = nsts::integrate_adaptive(st, x, 0.34, 0.3);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.steps, 1);
  EXPECT_EQ(x.t, 0.34);
  EXPECT_DOUBLE_EQ(st.last_step(), 0.34);
}

TEST(IntegrateAdaptive, HMaxBoundsEveryStep) {
  adaptive_moreau_parameters p = tolerance(1e-4);
  p.h_max = 0.05;
  ball_stepper st(nsts::scenes::make_bouncing_ball(), p);
  state<1> x = nsts::scenes::bouncing_ball_initial_state();
  step_log log{&st, {}, {}, {}, {}};
  const auto res = nsts::integrate_adaptive(st, x, 5.0, 1.0, log);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(x.t, 5.0);
  EXPECT_GE(res.steps, 100);  // 5 / 0.05
  for (double h : log.h) EXPECT_LE(h, 0.05);
}

TEST(IntegrateAdaptive, StopsWithStepTooSmallWhenHMinWouldBeNeeded) {
  // The guard's first retry at the first impact needs h below h_min = 1e-2: the run stops
  // there, with the last good state, not crawling.
  adaptive_moreau_parameters p = tolerance(1e-6);
  p.h_min = 1e-2;
  ball_stepper st(nsts::scenes::make_bouncing_ball(), p);
  state<1> x = nsts::scenes::bouncing_ball_initial_state();
  step_log log{&st, {}, {}, {}, {}};
  const auto res = nsts::integrate_adaptive(st, x, 5.0, 1e-2, log);
  EXPECT_EQ(res.status, step_status::step_too_small);
  EXPECT_LT(res.t, 1.0);  // before the first impact at t = 1
  EXPECT_EQ(x.t, res.t);
  EXPECT_EQ(log.t.back(), res.t);
  EXPECT_GE(x.q(0), 0.0);  // the last good state is in the air
  EXPECT_GT(res.work.rejected_steps, 0);
  // the work of the failed step is counted: 3 evaluations per attempt
  EXPECT_EQ(res.work.force_evaluations, 3 * (res.steps + res.work.rejected_steps));
}

TEST(IntegrateAdaptive, ProposalBelowHMinStopsTheRun) {
  adaptive_moreau_parameters p = tolerance(1e-6);
  p.h_min = 1e-3;
  ball_stepper st(nsts::scenes::make_bouncing_ball(), p);
  state<1> x = nsts::scenes::bouncing_ball_initial_state();
  const auto res = nsts::integrate_adaptive(st, x, 5.0, 1e-4);
  EXPECT_EQ(res.status, step_status::step_too_small);
  EXPECT_EQ(res.steps, 0);
  EXPECT_EQ(res.work.force_evaluations, 0);
  EXPECT_EQ(x.t, 0.0);
  EXPECT_EQ(x.q(0), 1.0);
  // but a final step shorter than h_min is allowed: it is what reaching T needs
  state<1> y = nsts::scenes::bouncing_ball_initial_state();
  const auto short_run = nsts::integrate_adaptive(st, y, 1e-4, 1e-4);
  ASSERT_TRUE(short_run.ok());
  EXPECT_EQ(short_run.steps, 1);
  EXPECT_EQ(y.t, 1e-4);
}

TEST(IntegrateAdaptive, ZeroLengthRunObservesTheInitialStateOnly) {
  ball_stepper st(nsts::scenes::make_bouncing_ball());
  state<1> x = at(2.0, 1.0, 0.0);
  int calls = 0;
  const auto res = nsts::integrate_adaptive(st, x, 2.0, 0.1, [&](const state<1>&) { ++calls; });
  EXPECT_TRUE(res.ok());
  EXPECT_EQ(res.steps, 0);
  EXPECT_EQ(res.t, 2.0);
  EXPECT_EQ(calls, 1);
}

TEST(IntegrateAdaptive, RejectsBadArgumentsNamingThem) {
  ball_stepper st(nsts::scenes::make_bouncing_ball());
  state<1> x = at(1.0, 1.0, 0.0);
  nsts_test::expect_invalid([&] { nsts::integrate_adaptive(st, x, 2.0, 0.0); }, "h0 = 0");
  nsts_test::expect_invalid([&] { nsts::integrate_adaptive(st, x, 2.0, -1.0); }, "h0 = -1");
  nsts_test::expect_invalid([&] { nsts::integrate_adaptive(st, x, 0.5, 0.1); }, "T = 0.5");
  nsts_test::expect_invalid([&] { nsts::integrate_adaptive(st, x, std::nan(""), 0.1); }, "T = nan");
}

}  // namespace
