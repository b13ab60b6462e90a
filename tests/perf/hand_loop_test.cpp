// The zero-overhead baseline of bench/step_bench.cpp is only meaningful if the hand-written
// loop computes what nsts computes: over a few thousand steps through impacts (and, for the
// ball and the loaded oscillator, the accumulation and the rest on the wall) both give the same
// trajectory to round-off.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "perf_scenes.hpp"

namespace {

struct comparison {
  double max_dq = 0.0, max_dv = 0.0;
  int active_steps = 0;  // steps whose LCP was active (nsts's count)
  int impacts = 0;       // steps where the velocity changed sign upwards (hand loop)
  bool ok = true;
};

template <class Model, class Hand>
comparison compare(const Model& model, Hand hand, const nsts::state<1>& x0, double theta,
                   double gamma, double h, int steps) {
  const Hand hand_n = hand;  // (before its first step: hand_run gets it unprepared)
  nsts::moreau_jean<Model> mj(model, {theta, gamma});
  nsts::state<1> x = x0;
  nsts_perf::hand_state y{x0.t, x0.q(0), x0.v(0)};
  comparison c;
  for (int k = 0; k < steps; ++k) {
    const double v_before = y.v;
    const auto r = mj.step(x, h);
    hand.step(y, h);
    if (!r.ok()) {
      c.ok = false;
      break;
    }
    if (r.active_contacts > 0) ++c.active_steps;
    if (v_before < 0.0 && y.v > 0.0) ++c.impacts;
    c.max_dq = std::max(c.max_dq, std::abs(x.q(0) - y.q));
    c.max_dv = std::max(c.max_dv, std::abs(x.v(0) - y.v));
    EXPECT_EQ(x.t, y.t);
  }
  // The one-call loops of overhead/paired_step_n end where the step-by-step ones do.
  if (c.ok) {
    nsts::moreau_jean<Model> mj_n(model, {theta, gamma});
    nsts::state<1> xn = x0;
    nsts_perf::hand_state yn{x0.t, x0.q(0), x0.v(0)};
    EXPECT_TRUE(mj_n.step_n(xn, h, steps).ok());
    nsts_perf::hand_run(hand_n, yn, h, steps);
    EXPECT_TRUE(xn.t == x.t && xn.q(0) == x.q(0) && xn.v(0) == x.v(0));
    EXPECT_TRUE(yn.t == y.t && yn.q == y.q && yn.v == y.v);
  }
  return c;
}

TEST(HandLoop, BouncingBallMatchesMoreauJean) {
  const nsts::scenes::bouncing_ball_parameters p;
  for (double theta : {0.5, 1.0}) {
    // h = 1 ms over [0, 4]: 3 000 steps of bounces (the accumulation at t = 3), then rest.
    const comparison c =
        compare(nsts::scenes::make_bouncing_ball(p), nsts_perf::make_hand_ball(p, theta, 0.5),
                nsts::scenes::bouncing_ball_initial_state(p), theta, 0.5, 1e-3, 4000);
    ASSERT_TRUE(c.ok);
    EXPECT_GE(c.impacts, 5) << "theta " << theta;
    EXPECT_GT(c.active_steps, 900) << "theta " << theta << ": the rest phase is in contact";
    EXPECT_LE(c.max_dq, 1e-13) << "theta " << theta;
    EXPECT_LE(c.max_dv, 1e-13) << "theta " << theta;
  }
}

// The oscillator with parameters p: nsts against the hand loop, 4096 steps of 1/256.
comparison compare_oscillator(const nsts::scenes::linear_oscillator_parameters& p, double theta) {
  return compare(nsts::scenes::make_linear_oscillator(p),
                 nsts_perf::make_hand_oscillator(p, theta, 0.5),
                 nsts::scenes::linear_oscillator_initial_state(p), theta, 0.5, 1.0 / 256, 4096);
}

TEST(HandLoop, OscillatorMatchesMoreauJean) {
  const nsts::scenes::linear_oscillator_parameters p;  // f = 0: bounces that never end
  for (double theta : {0.5, 1.0}) {
    const comparison c = compare_oscillator(p, theta);
    ASSERT_TRUE(c.ok);
    EXPECT_GE(c.impacts, 4) << "theta " << theta;
    EXPECT_LE(c.max_dq, 1e-13) << "theta " << theta;
    EXPECT_LE(c.max_dv, 1e-13) << "theta " << theta;
  }
}

TEST(HandLoop, LoadedOscillatorMatchesMoreauJean) {
  const auto p = nsts_perf::loaded_oscillator_parameters();  // f = −1: accumulation, rest
  for (double theta : {0.5, 1.0}) {
    const comparison c = compare_oscillator(p, theta);
    ASSERT_TRUE(c.ok);
    EXPECT_GE(c.impacts, 4) << "theta " << theta;
    EXPECT_GT(c.active_steps, 1000) << "theta " << theta << ": the rest phase is in contact";
    EXPECT_LE(c.max_dq, 1e-13) << "theta " << theta;
    EXPECT_LE(c.max_dv, 1e-13) << "theta " << theta;
  }
}

}  // namespace
