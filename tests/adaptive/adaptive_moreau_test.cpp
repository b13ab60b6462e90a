// Unit tests of integrators/adaptive_moreau.hpp: the controller (60), the scaled error (59),
// Runge's estimate (61) on free flight under a constant force (computed by hand), the guard,
// h_min and rejection caps, parameter validation, work counters and failure reporting.
//
// Hand computations used below (constant force f, unit mass, no active contact):
//   θ = 1/2: v₁ = v₀ + hf, q₁ = q₀ + h(v₀ + v₁)/2 = q₀ + hv₀ + h²f/2 — exact, so one step of h
//            and two of h/2 agree: e = 0 (to rounding).
//   θ = 1:   q₁ = q₀ + h(v₀ + hf) = q₀ + hv₀ + h²f; two half-steps give
//            q_{½} = q₀ + hv₀ + 3h²f/4, so e = q_{½} − q₁ = −h²f/4 (= h²/2 for f = −2).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nsts/nsts.hpp>

#include "nsts_test_support.hpp"
#include "test_scenes.hpp"

namespace {

using nsts::adaptive_moreau;
using nsts::adaptive_moreau_parameters;
using nsts::state;
using nsts::step_status;
using nsts::vector;
using nsts_test::expect_invalid;
using ball_model = nsts::scenes::bouncing_ball_model;
using ball_stepper = adaptive_moreau<ball_model>;

ball_model ball() { return nsts::scenes::make_bouncing_ball(); }  // f = −2, ρ = 1/2

using nsts_test::at;

// ---- the controller (60) ---------------------------------------------------------------------

TEST(AdaptiveStepFactor, MatchesHandComputedValues) {
  using nsts::adaptive_step_factor;
  // p = 0: factor = 1/err, clamped to [0.5, 5].
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.25, 0, 1.0, 0.5, 5.0), 4.0);
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.5, 0, 1.0, 0.5, 5.0), 2.0);
  EXPECT_DOUBLE_EQ(adaptive_step_factor(1.0, 0, 1.0, 0.5, 5.0), 1.0);
  EXPECT_DOUBLE_EQ(adaptive_step_factor(1.6, 0, 1.0, 0.5, 5.0), 0.625);
  // p = 1: factor = (1/err)^{1/2}.
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.25, 1, 1.0, 0.5, 5.0), 2.0);
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.1, 1, 1.0, 0.5, 5.0), std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(adaptive_step_factor(2.0, 1, 1.0, 0.5, 5.0), std::sqrt(0.5));
  // α scales before clamping.
  EXPECT_DOUBLE_EQ(adaptive_step_factor(1.0, 0, 0.9, 0.5, 5.0), 0.9);
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.5, 1, 0.8, 0.5, 5.0), 0.8 * std::sqrt(2.0));
}

TEST(AdaptiveStepFactor, ClampsAtAlphaMinAndAlphaMax) {
  using nsts::adaptive_step_factor;
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.01, 0, 1.0, 0.5, 5.0), 5.0);       // 100 → α_max
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.01, 1, 1.0, 0.5, 5.0), 5.0);       // 10 → α_max
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.04, 1, 1.0, 0.5, 5.0), 5.0);       // exactly 5
  EXPECT_DOUBLE_EQ(adaptive_step_factor(4.0, 0, 1.0, 0.5, 5.0), 0.5);        // 0.25 → α_min
  EXPECT_DOUBLE_EQ(adaptive_step_factor(4.0, 1, 1.0, 0.5, 5.0), 0.5);        // exactly 0.5
  EXPECT_DOUBLE_EQ(adaptive_step_factor(16.0, 1, 1.0, 0.5, 5.0), 0.5);       // 0.25 → α_min
  EXPECT_DOUBLE_EQ(adaptive_step_factor(3.0, 0, 1.0, 0.2, 5.0), 1.0 / 3.0);  // other α_min
  EXPECT_DOUBLE_EQ(adaptive_step_factor(0.1, 0, 1.0, 0.5, 8.0), 8.0);        // other α_max
}

TEST(AdaptiveStepFactor, ZeroAndInfiniteError) {
  using nsts::adaptive_step_factor;
  EXPECT_EQ(adaptive_step_factor(0.0, 0, 1.0, 0.5, 5.0), 5.0);
  EXPECT_EQ(adaptive_step_factor(0.0, 1, 1.0, 0.5, 5.0), 5.0);
  EXPECT_EQ(adaptive_step_factor(1e-320, 0, 1.0, 0.5, 5.0), 5.0);  // 1/err overflows
  EXPECT_EQ(adaptive_step_factor(std::numeric_limits<double>::infinity(), 0, 1.0, 0.5, 5.0), 0.5);
}

// ---- the scaled error (59) -------------------------------------------------------------------

TEST(ScaledError, MaxNormOfTheScaledComponents) {
  const vector<3> e(1e-3, -4e-3, 2e-3);
  const vector<3> q0(0.0, 10.0, -1.0);
  const vector<3> q1(2.0, 1.0, -3.0);
  const vector<3> atol(1e-3, 1e-3, 1e-2);
  const vector<3> rtol(1e-3, 1e-4, 0.0);
  // components: 1e-3/(1e-3 + 1e-3·2) = 1/3,  4e-3/(1e-3 + 1e-4·10) = 2,  2e-3/1e-2 = 0.2
  EXPECT_DOUBLE_EQ(nsts::scaled_error(e, q0, q1, atol, rtol), 2.0);
  const vector<3> e2(1e-3, 0.0, 2e-3);
  EXPECT_DOUBLE_EQ(nsts::scaled_error(e2, q0, q1, atol, rtol), 1.0 / 3.0);
  EXPECT_EQ(nsts::scaled_error(vector<3>::Zero(), q0, q1, atol, rtol), 0.0);
}

// ---- Runge's estimate on free flight ---------------------------------------------------------

TEST(AdaptiveMoreau, MidpointRuleIsExactInFreeFlightSoTheEstimateVanishes) {
  adaptive_moreau_parameters p;  // θ = 1/2
  p.atol = 1e-6;
  p.rtol = 1e-6;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, 10.0, 1.0);
  const auto r = st.advance(x, 0.25);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  // e = 0 up to the rounding of q ≈ 10 (≈ 1e-15), far below atol.
  EXPECT_LE(st.last_error(), 1e-8);
  EXPECT_EQ(st.last_step(), 0.25);
  EXPECT_EQ(st.last_rejections(), 0);
  EXPECT_FALSE(st.last_step_had_event());
  EXPECT_DOUBLE_EQ(st.next_step(), 5.0 * 0.25);  // α_max
  EXPECT_DOUBLE_EQ(x.t, 0.25);
  EXPECT_NEAR(x.q(0), 10.0 + 0.25 - 0.0625, 1e-14);  // exact parabola q₀ + hv₀ + h²f/2
  EXPECT_NEAR(x.v(0), 1.0 - 0.5, 1e-15);
}

// θ = 1, q₀ = 10, v₀ = 0, atol = 1e-3, rtol = 1e-4: scale = 1e-3 + 1e-4·10 = 2e-3 (|q₀| is the
// larger) and e = h²/2. h = 0.1: e = 5e-3, err = 2.5, rejected; retry h·min(0.9,
// max(0.5, 1/2.5)) = 0.05: e = 1.25e-3, err = 0.625, accepted; next h = 0.05·1.6 = 0.08.
adaptive_moreau_parameters implicit_euler_tolerances() {
  adaptive_moreau_parameters p;
  p.moreau.theta = 1.0;
  p.atol = 1e-3;
  p.rtol = 1e-4;
  return p;
}

TEST(AdaptiveMoreau, ImplicitEulerEstimateIsMinusQuarterHSquaredF) {
  ball_stepper st(ball(), implicit_euler_tolerances());
  state<1> x = at(0.0, 10.0, 0.0);
  const auto r = st.advance(x, 0.1);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_EQ(st.last_rejections(), 1);
  EXPECT_EQ(r.work.rejected_steps, 1);
  EXPECT_DOUBLE_EQ(st.last_step(), 0.05);
  EXPECT_NEAR(st.last_error(), 0.625, 1e-9);
  EXPECT_NEAR(st.next_step(), 0.08, 1e-12);  // e is a difference of q ≈ 10: ~1e-15 rounding
  // the accepted state is the two-half-step result: q₀ + 3h²f/4, v₀ + hf
  EXPECT_DOUBLE_EQ(x.t, 0.05);
  EXPECT_NEAR(x.q(0), 10.0 - 0.75 * 0.0025 * 2.0, 1e-14);
  EXPECT_NEAR(x.v(0), -0.1, 1e-15);
  // 2 attempts × 3 sub-steps, one force evaluation each (LTI path); no active contact
  EXPECT_EQ(r.work.force_evaluations, 6);
  EXPECT_EQ(r.work.lcp_solves, 0);
  EXPECT_EQ(r.active_contacts, 0);
}

TEST(AdaptiveMoreau, OrderOneWithoutEventsUsesTheSquareRoot) {
  auto p = implicit_euler_tolerances();
  p.p1_without_events = true;
  p.alpha = 0.9;  // with α = 1 and e ∝ h², the p = 1 retry lands exactly on err = 1
  ball_stepper st(ball(), p);
  EXPECT_DOUBLE_EQ(st.step_factor(0.25, false), 0.9 * 2.0);  // p = 1 without an event
  EXPECT_DOUBLE_EQ(st.step_factor(0.25, true), 0.9 * 4.0);   // p = order = 0 with one
  state<1> x = at(0.0, 10.0, 0.0);
  ASSERT_TRUE(st.advance(x, 0.1).ok());
  // Rejection at err = 2.5 (no event): factor 0.9·(1/2.5)^{1/2} = 0.569 → h₁ = 0.0569,
  // e = h₁²/2, err₁ = e/2e-3 = 0.81: accepted, next = h₁·0.9·(1/err₁)^{1/2} = h₁.
  const double h1 = 0.1 * 0.9 * std::sqrt(0.4);
  const double err1 = h1 * h1 / 2 / 2e-3;
  EXPECT_EQ(st.last_rejections(), 1);
  EXPECT_NEAR(st.last_step(), h1, 1e-12);
  EXPECT_NEAR(st.last_error(), err1, 1e-9);
  EXPECT_NEAR(err1, 0.81, 1e-12);
  EXPECT_NEAR(st.next_step(), h1 * 0.9 * std::sqrt(1.0 / err1), 1e-12);
  // the same with p = 0 throughout: retry factor max(0.5, 0.9/2.5) = 0.5, h = 0.05, err 0.625
  p.p1_without_events = false;
  ball_stepper p0(ball(), p);
  state<1> y = at(0.0, 10.0, 0.0);
  ASSERT_TRUE(p0.advance(y, 0.1).ok());
  EXPECT_DOUBLE_EQ(p0.last_step(), 0.05);
  EXPECT_NEAR(p0.next_step(), 0.05 * 0.9 / 0.625, 1e-12);
}

TEST(AdaptiveMoreau, PerCoordinateTolerances) {
  // The rod of test_scenes.hpp (M = diag(2, 1/2)) high above its supports with f = (−4, −1):
  // acceleration (−2, −2), so with θ = 1 both coordinates have e = h²/2.
  const auto rod = nsts_test::make_rod(vector<2>(-4.0, -1.0), vector<2>(0.5, 0.5));
  adaptive_moreau_parameters p;
  p.moreau.theta = 1.0;
  p.rtol = 0.0;
  p.atol_i = Eigen::Vector2d(1e-2, 1e-1);
  adaptive_moreau<nsts_test::rod_model> st(rod, p);
  state<2> x{0.0, vector<2>(10.0, 0.0), vector<2>::Zero()};
  ASSERT_TRUE(st.advance(x, 0.1).ok());
  EXPECT_NEAR(st.last_error(), 0.005 / 1e-2, 1e-9);  // coordinate 0 dominates
  p.atol_i = Eigen::Vector2d(1e-1, 2e-2);
  adaptive_moreau<nsts_test::rod_model> swapped(rod, p);
  state<2> y{0.0, vector<2>(10.0, 0.0), vector<2>::Zero()};
  ASSERT_TRUE(swapped.advance(y, 0.1).ok());
  EXPECT_NEAR(swapped.last_error(), 0.005 / 2e-2, 1e-9);  // now coordinate 1
  // rtol_i: coordinate 0 (|q| = 10) gets scale 1e-2 + 0.1·10 ≈ 1, coordinate 1 (q = 0) 1e-1
  p.atol_i = Eigen::Vector2d(1e-2, 1e-1);
  p.rtol_i = Eigen::Vector2d(0.1, 0.0);
  adaptive_moreau<nsts_test::rod_model> relative(rod, p);
  state<2> z{0.0, vector<2>(10.0, 0.0), vector<2>::Zero()};
  ASSERT_TRUE(relative.advance(z, 0.1).ok());
  const double q0_end = 10.0 - 0.75 * 0.01 * 2.0;
  EXPECT_NEAR(relative.last_error(), std::max(0.005 / (1e-2 + 0.1 * 10.0), 0.005 / 1e-1), 1e-9);
  EXPECT_NEAR(z.q(0), q0_end, 1e-14);
}

// ---- the guard -------------------------------------------------------------------------------

// From q₀ = 0.1 at rest with θ = γ = 1/2 and h = 0.4 (q₀ < h² < 2q₀): the flight is exact, the
// full step's prediction ḡ = 0.1 and the second half-step's ḡ = 0.06 − 0.2·0.5·0.4 = 0.02 are
// positive, so no sub-step sees the ground: e = 0 and all three land at q = 0.1 − 0.16 = −0.06.
TEST(AdaptiveMoreau, PapersRuleAcceptsAStepThatJumpsPastTheImpact) {
  adaptive_moreau_parameters p;
  p.atol = 1e-3;
  p.rtol = 1e-3;
  p.guard = false;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, 0.1, 0.0);
  const auto r = st.advance(x, 0.4);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(st.last_rejections(), 0);
  EXPECT_DOUBLE_EQ(st.last_step(), 0.4);
  EXPECT_LE(st.last_error(), 1e-10);
  EXPECT_FALSE(st.last_step_had_event());
  EXPECT_NEAR(x.q(0), -0.06, 1e-15);  // 60·atol below the ground, accepted
  EXPECT_DOUBLE_EQ(st.next_step(), 2.0);
}

TEST(AdaptiveMoreau, GuardRejectsTheStepThatJumpsPastTheImpact) {
  adaptive_moreau_parameters p;
  p.atol = 1e-3;
  p.rtol = 1e-3;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, 0.1, 0.0);
  const auto r = st.advance(x, 0.4);
  ASSERT_TRUE(r.ok());
  // new penetration 0.06 = 60·atol: factor max(0.5, 1/60) = 0.5, h = 0.2 stays in the air.
  EXPECT_EQ(st.last_rejections(), 1);
  EXPECT_EQ(r.work.rejected_steps, 1);
  EXPECT_DOUBLE_EQ(st.last_step(), 0.2);
  EXPECT_NEAR(x.q(0), 0.1 - 0.04, 1e-15);
  EXPECT_GE(x.q(0), 0.0);
}

TEST(AdaptiveMoreau, GuardDoesNotPenaliseExistingPenetration) {
  // Resting 0.01 below the ground (100·atol) with v = 0: persistent contact keeps q, no new
  // penetration, so the guard accepts at once.
  adaptive_moreau_parameters p;
  p.atol = 1e-4;
  p.rtol = 1e-4;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, -0.01, 0.0);
  const auto r = st.advance(x, 0.1);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_EQ(st.last_rejections(), 0);
  EXPECT_TRUE(st.last_step_had_event());
  EXPECT_NEAR(x.q(0), -0.01, 1e-15);
  EXPECT_NEAR(x.v(0), 0.0, 1e-15);
  // the impulse over the step is the sum of the half-steps': |f|·h = 0.2
  EXPECT_NEAR(st.impulse()(0), 0.2, 1e-14);
}

TEST(AdaptiveMoreau, PenetratedStartMovingInDeepensByAtMostAtol) {
  // Moving in from 0.01 below the ground: the first accepted step applies the impact law at
  // its first half-step and adds at most atol of penetration (the guard shrinks it until it
  // does); the existing penetration is kept, as by Moreau–Jean (README, "Starting penetrated").
  adaptive_moreau_parameters p;
  p.atol = 1e-4;
  p.rtol = 1e-4;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, -0.01, -1.0);
  const auto r = st.advance(x, 1e-3);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_GT(st.last_rejections(), 0);
  EXPECT_GE(x.q(0), -0.01 - p.atol);
  EXPECT_NEAR(x.v(0), 0.5, 2.0 * x.t + 1e-12);  // −ρ v0, then at most x.t of flight under f = −2
}

// ---- h_min and the rejection cap -------------------------------------------------------------

TEST(AdaptiveMoreau, RetryBelowHMinEndsWithStepTooSmall) {
  adaptive_moreau_parameters p;
  p.atol = 1e-3;
  p.rtol = 1e-3;
  p.h_min = 0.3;  // the guard's retry would be 0.2
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, 0.1, 0.0);
  const auto r = st.advance(x, 0.4);
  EXPECT_EQ(r.status, step_status::step_too_small);
  EXPECT_STREQ(nsts::to_string(r.status), "step_too_small");
  EXPECT_EQ(r.work.rejected_steps, 1);
  EXPECT_EQ(r.work.force_evaluations, 3);
  EXPECT_EQ(x.t, 0.0);
  EXPECT_EQ(x.q(0), 0.1);
  EXPECT_EQ(x.v(0), 0.0);
  EXPECT_TRUE(std::isnan(st.last_step()));
}

TEST(AdaptiveMoreau, TooManyRejectionsIsReported) {
  // θ = 1 from q₀ = 10 (e = h²/2, scale 2e-3): h = 0.4 → err 40, 0.2 → 10, 0.1 → 2.5, all
  // rejected with factor α_min = 0.5; 0.05 → 0.625 accepted: three rejections.
  auto p = implicit_euler_tolerances();
  p.max_rejections = 2;
  ball_stepper capped(ball(), p);
  state<1> x = at(0.0, 10.0, 0.0);
  const auto r = capped.advance(x, 0.4);
  EXPECT_EQ(r.status, step_status::too_many_rejections);
  EXPECT_STREQ(nsts::to_string(r.status), "too_many_rejections");
  EXPECT_EQ(r.work.rejected_steps, 3);
  EXPECT_EQ(r.work.force_evaluations, 9);
  EXPECT_EQ(x.q(0), 10.0);
  EXPECT_EQ(x.t, 0.0);
  p.max_rejections = 3;
  ball_stepper enough(ball(), p);
  const auto ok = enough.advance(x, 0.4);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(enough.last_rejections(), 3);
  EXPECT_DOUBLE_EQ(enough.last_step(), 0.05);
}

TEST(AdaptiveMoreau, HMaxCapsTheTrialAndTheProposal) {
  adaptive_moreau_parameters p;
  p.h_max = 0.1;
  ball_stepper st(ball(), p);
  state<1> x = at(0.0, 10.0, 0.0);
  ASSERT_TRUE(st.advance(x, 1.0).ok());
  EXPECT_DOUBLE_EQ(st.last_step(), 0.1);
  EXPECT_DOUBLE_EQ(st.next_step(), 0.1);  // α_max·0.1 capped
  EXPECT_DOUBLE_EQ(x.t, 0.1);
}

// ---- counters and failure reporting ----------------------------------------------------------

TEST(AdaptiveMoreau, WorkIsTheSumOfTheThreeSubSteps) {
  // An impacting step (all three sub-steps active), accepted at once with loose tolerances:
  // its work must equal three plain Moreau–Jean steps' (h, h/2, h/2).
  adaptive_moreau_parameters p;
  p.atol = 1.0;
  p.rtol = 0.0;
  ball_stepper st(ball(), p);
  const state<1> x0 = at(0.0, 1e-3, -1.0);
  state<1> x = x0;
  const auto r = st.advance(x, 0.01);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(st.last_rejections(), 0);
  nsts::moreau_jean<ball_model> mj(ball());
  state<1> full = x0, half = x0;
  nsts::work_counters w;
  w += mj.step(full, 0.01).work;
  const auto r2 = mj.step(half, 0.005);
  w += r2.work;
  const nsts::vector<1> P2 = mj.impulse();
  const auto r3 = mj.step(half, 0.005);
  w += r3.work;
  EXPECT_EQ(r.work.force_evaluations, w.force_evaluations);
  EXPECT_EQ(r.work.lcp_solves, w.lcp_solves);
  EXPECT_EQ(r.work.lcp_iterations, w.lcp_iterations);
  EXPECT_EQ(r.work.newton_iterations, w.newton_iterations);
  EXPECT_EQ(r.work.force_evaluations, 3);
  EXPECT_GE(r.work.lcp_solves, 2);  // the full step and the first half-step see the ground
  EXPECT_EQ(r.active_contacts, 1);
  EXPECT_TRUE(st.last_step_had_event());
  EXPECT_EQ(x.q(0), half.q(0));  // the accepted state is the two-half-step result
  EXPECT_EQ(x.v(0), half.v(0));
  EXPECT_NEAR(st.impulse()(0), P2(0) + mj.impulse()(0), 1e-15);
  // and the estimate is the difference with the full step, scaled by atol = 1
  EXPECT_NEAR(st.last_error(), std::abs(half.q(0) - full.q(0)), 1e-15);
}

// Fails the n-th LCP solve (counted over every copy: the stepper holds two Moreau–Jean
// instances).
struct failing_on_call {
  static constexpr int max_size = 1;
  std::shared_ptr<int> calls = std::make_shared<int>(0);
  int fail_at = 3;
  template <class W, class Q, class Z>
  nsts::lcp_report solve(const Eigen::MatrixBase<W>& Wm, const Eigen::MatrixBase<Q>& q,
                         Eigen::MatrixBase<Z>& z) const {
    if (++*calls == fail_at) {
      z.derived().setZero(q.size());
      return {nsts::lcp_status::no_solution, 1, 1.0};
    }
    return nsts::scalar_lcp{}.solve(Wm, q, z);
  }
};

TEST(AdaptiveMoreau, SubStepFailureLeavesEverythingAsItWas) {
  adaptive_moreau_parameters p;
  p.atol = 1.0;
  failing_on_call backend;
  backend.fail_at = 6;  // the second half-step of the second call
  adaptive_moreau<ball_model, failing_on_call> st(ball(), p, backend);
  state<1> x = at(0.0, 0.0, 0.0);         // at rest on the ground: every sub-step solves an LCP
  ASSERT_TRUE(st.advance(x, 0.01).ok());  // solves 1–3
  const state<1> before = x;
  const double h_before = st.last_step();
  const double P_before = st.impulse()(0);
  const auto r = st.advance(x, 0.01);  // solves 4, 5 succeed, 6 fails
  EXPECT_EQ(r.status, step_status::lcp_failed);
  EXPECT_EQ(r.work.lcp_solves, 3);
  EXPECT_EQ(x.t, before.t);
  EXPECT_EQ(x.q(0), before.q(0));
  EXPECT_EQ(x.v(0), before.v(0));
  EXPECT_EQ(st.last_step(), h_before);
  EXPECT_EQ(st.impulse()(0), P_before);
  // the loop surfaces it with the time reached
  backend.fail_at = *backend.calls + 1;
  adaptive_moreau<ball_model, failing_on_call> again(ball(), p, backend);
  const auto res = nsts::integrate_adaptive(again, x, 1.0, 0.01);
  EXPECT_EQ(res.status, step_status::lcp_failed);
  EXPECT_EQ(res.steps, 0);
  EXPECT_EQ(res.t, before.t);
}

// ---- sizes and the nonlinear path -------------------------------------------------------------

// Three masses on springs with two contacts (the scene of tests/integrators/sizes_test.cpp),
// written with fixed and with dynamic sizes: the adaptive runs must agree step for step.
template <int N, int M>
auto chain_model() {
  nsts::vector<N> m(3), f(3);
  m << 1.0, 2.0, 3.0;
  f << -1.0, -2.0, -3.0;
  nsts::matrix<N, N> K = nsts::matrix<N, N>::Zero(3, 3);
  K << 2, -1, 0, -1, 2, -1, 0, -1, 1;
  nsts::matrix<N, M> H = nsts::matrix<N, M>::Zero(3, 2);
  H << 1, -1, 0, 1, 0, 0;
  nsts::vector<M> w(2);
  w << 0.0, -0.2;
  nsts::vector<M> rho(2);
  rho << 0.5, 0.2;
  nsts::matrix<N, N> Mm = m.asDiagonal();
  return nsts::make_system(nsts::constant_inertia<N>(Mm), nsts::make_linear_force<N>(f, 0.1 * K, K),
                           nsts::linear_constraints<N, M>(H, w), nsts::newton_impact_law<M>(rho));
}

template <int N, class Model>
nsts::trajectory<N> run_chain(const Model& model, double T = 3.0) {
  adaptive_moreau_parameters p;
  p.atol = 1e-5;
  p.rtol = 1e-5;
  adaptive_moreau<Model> st(model, p);
  state<N> x;
  x.q.resize(3);
  x.v.resize(3);
  x.q << 0.5, 0.8, 1.2;
  x.v << 0.0, -1.0, 0.5;
  nsts::trajectory<N> traj;
  const auto res = nsts::integrate_adaptive(st, x, T, 1e-3, traj);
  EXPECT_TRUE(res.ok()) << nsts::to_string(res.status);
  EXPECT_EQ(x.t, T);
  EXPECT_GT(res.work.lcp_solves, 10);
  EXPECT_GT(res.work.rejected_steps, 0);
  return traj;
}

// Over [0, 1]: the chain's impacts amplify round-off (measured: changing q₀ by 1e-15 changes q
// by 1e-13 at t = 0.2, 1e-10 at 0.55, 1e-6 at 1.5 and 1e-2 at 2, with a different number of
// accepted steps by t = 3), and Eigen's fixed- and dynamic-size kernels round differently (the
// two runs first differ by more than 1e-14 at t = 1.19), so agreement to 1e-12 means the same
// algorithm only before that.
TEST(AdaptiveMoreau, FixedAndDynamicSizesAgree) {
  const auto a = run_chain<3>(chain_model<3, 2>(), 1.0);
  const auto b = run_chain<nsts::dynamic>(chain_model<nsts::dynamic, nsts::dynamic>(), 1.0);
  ASSERT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a.times()[i] - b.times()[i]));
    d = std::max(d, (a.positions()[i] - b.positions()[i]).cwiseAbs().maxCoeff());
    d = std::max(d, (a.velocities()[i] - b.velocities()[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(d, 1e-12);
}

TEST(AdaptiveMoreau, NonlinearPathSumsNewtonWork) {
  // The pendulum against a wall (nonlinear force and gap): Moreau–Jean's Newton path, one force
  // evaluation per Newton iteration, summed over every sub-step of every attempt.
  const nsts::scenes::pendulum_wall_parameters pp;
  adaptive_moreau_parameters p;
  p.atol = 1e-5;
  p.rtol = 1e-5;
  adaptive_moreau<nsts::scenes::pendulum_wall_model> st(nsts::scenes::make_pendulum_wall(pp), p);
  state<1> x = nsts::scenes::pendulum_wall_initial_state(pp);
  long attempts = 0;
  const auto res = nsts::integrate_adaptive(st, x, 2.0, 1e-3, [&](const state<1>& s) {
    if (s.t > 0.0) attempts += 1 + st.last_rejections();
  });
  ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
  EXPECT_EQ(x.t, 2.0);
  EXPECT_EQ(attempts, res.steps + res.work.rejected_steps);
  EXPECT_GE(res.work.newton_iterations, 3 * attempts);  // at least one per sub-step
  EXPECT_GE(res.work.force_evaluations, res.work.newton_iterations);
  EXPECT_GT(res.work.lcp_solves, 0);
}

// ---- parameter validation --------------------------------------------------------------------

TEST(AdaptiveMoreau, RejectsBadParametersNamingThem) {
  const auto model = ball();
  const auto with = [&](auto edit) {
    return [model, edit] {
      adaptive_moreau_parameters p;
      edit(p);
      ball_stepper st(model, p);
    };
  };
  using P = adaptive_moreau_parameters;
  expect_invalid(with([](P& p) { p.atol = 0.0; }), "atol = 0");
  expect_invalid(with([](P& p) { p.atol = -1e-3; }), "atol = -0.001");
  expect_invalid(with([](P& p) { p.rtol = -1.0; }), "rtol = -1");
  expect_invalid(with([](P& p) { p.rtol = std::nan(""); }), "rtol = nan");
  expect_invalid(with([](P& p) { p.atol_i = Eigen::Vector2d(1e-3, 1e-3); }),
                 "atol_i has size 2, expected 1");
  expect_invalid(with([](P& p) { p.atol_i = Eigen::VectorXd::Constant(1, 0.0); }), "atol_i[0] = 0");
  expect_invalid(with([](P& p) { p.rtol_i = Eigen::Vector3d::Zero(); }),
                 "rtol_i has size 3, expected 1");
  expect_invalid(with([](P& p) { p.rtol_i = Eigen::VectorXd::Constant(1, -0.5); }),
                 "rtol_i[0] = -0.5");
  expect_invalid(with([](P& p) { p.alpha = 1.5; }), "alpha = 1.5");
  expect_invalid(with([](P& p) { p.alpha = 0.0; }), "alpha = 0");
  expect_invalid(with([](P& p) { p.alpha_min = 1.0; }), "alpha_min = 1");
  expect_invalid(with([](P& p) { p.alpha_min = 0.0; }), "alpha_min = 0");
  expect_invalid(with([](P& p) { p.alpha_max = 0.5; }), "alpha_max = 0.5");
  expect_invalid(with([](P& p) { p.alpha_max = std::numeric_limits<double>::infinity(); }),
                 "alpha_max = inf");
  expect_invalid(with([](P& p) { p.alpha_reject = 0.4; }), "alpha_reject = 0.4");
  expect_invalid(with([](P& p) { p.alpha_reject = 1.1; }), "alpha_reject = 1.1");
  expect_invalid(with([](P& p) { p.order = -1; }), "order = -1");
  expect_invalid(with([](P& p) { p.h_min = 0.0; }), "h_min = 0");
  expect_invalid(with([](P& p) { p.h_min = -1e-3; }), "h_min = -0.001");
  expect_invalid(with([](P& p) { p.h_max = 1e-12; }), "h_max = 9.9999999999999998e-13");
  expect_invalid(with([](P& p) { p.max_rejections = 0; }), "max_rejections = 0");
  expect_invalid(with([](P& p) { p.moreau.theta = 2.0; }), "theta = 2");
  expect_invalid(with([](P& p) { p.moreau.gamma = -0.5; }), "gamma = -0.5");
  // the requirement is stated
  expect_invalid(with([](P& p) { p.alpha_reject = 0.4; }), "must lie in [alpha_min = 0.5, 1]");
  expect_invalid(with([](P& p) { p.h_max = 1e-12; }), "must be >= h_min = 1e-10");
  // and so is bad input to advance
  ball_stepper st(model);
  state<1> x = at(0.0, 1.0, 0.0);
  expect_invalid([&] { st.advance(x, 0.0); }, "h = 0");
  expect_invalid([&] { st.advance(x, -1.0); }, "h = -1");
  state<1> bad = at(0.0, std::nan(""), 0.0);
  expect_invalid([&] { st.advance(bad, 0.1); }, "q[0] = nan");
}

TEST(AdaptiveMoreau, DefaultsAreThePapersControllerWithTheGuard) {
  const adaptive_moreau_parameters p;
  EXPECT_EQ(p.alpha, 1.0);
  EXPECT_EQ(p.alpha_min, 0.5);
  EXPECT_EQ(p.alpha_max, 5.0);
  EXPECT_EQ(p.order, 0);
  EXPECT_FALSE(p.p1_without_events);
  EXPECT_TRUE(p.guard);
  EXPECT_EQ(p.moreau.theta, 0.5);
  EXPECT_EQ(p.moreau.gamma, 0.5);
}

}  // namespace
