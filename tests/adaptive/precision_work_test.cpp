// Accuracy of adaptive Moreau–Jean (the paper's Section 4, Fig. 3) against the exact solutions,
// T = 5, the scenes' default data, θ = γ = 1/2, atol = rtol = tol, h0 = 1e-3:
//
// - bouncing ball, guarded rule: the L1 error of q falls with tol, and beats constant-step
//   Moreau–Jean run with as many force evaluations (and with twice as many);
// - bouncing ball, the paper's rule unchanged (no guard): how it fails — a step grown by α_max
//   in free flight jumps past an impact with an estimate of zero, is accepted with a deep
//   penetration, and the error stops shrinking with tol;
// - impacting oscillator (f = 0) and loaded oscillator (f = −1): the guarded rule's error falls
//   with tol.
//
// Errors are nsts::measure_errors' q_L1 (the weighted grid L1 norm (21) with the local steps,
// the convergence tests' measure); the constant-step runs use tests/convergence's measure().

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nsts/nsts.hpp>
#include <vector>

#include "../convergence/convergence_support.hpp"

namespace {

constexpr double T = 5.0;
constexpr double h0 = 1e-3;

// One adaptive run and what its accepted steps looked like.
struct adaptive_run {
  double tol = 0.0;
  nsts::integrate_result result;
  double q_L1 = 0.0;
  double min_gap = 0.0;        // min over the accepted grid of g = q
  double max_new_pen = 0.0;    // max over accepted steps of max(0, −q_{k+1}) − max(0, −q_k)
  bool jump_no_event = false;  // that step had no active contact in any sub-step
  double jump_error = 0.0;     // its scaled error (59)
  double jump_growth = 0.0;    // its h over the previous accepted h
  double rest_share = 0.0;     // share of q_L1 from the grid points in [3, T] (ball: at rest)
};

template <class Model, class Exact>
adaptive_run run_adaptive(const Model& model, nsts::state<1> x, const Exact& exact, double tol,
                          bool guard, bool p1_without_events = false) {
  nsts::adaptive_moreau_parameters p;
  p.atol = tol;
  p.rtol = tol;
  p.guard = guard;
  p.p1_without_events = p1_without_events;
  nsts::adaptive_moreau<Model> stepper(model, p);
  nsts::trajectory<1> traj;
  adaptive_run r;
  r.tol = tol;
  double prev_h = h0;
  const auto watch = [&](const nsts::state<1>& s) {
    if (traj.size() > 0) {
      const double q_old = traj.positions().back()(0);
      const double new_pen = std::max(0.0, -s.q(0)) - std::max(0.0, -q_old);
      if (new_pen > r.max_new_pen) {
        r.max_new_pen = new_pen;
        r.jump_no_event = !stepper.last_step_had_event();
        r.jump_error = stepper.last_error();
        r.jump_growth = stepper.last_step() / prev_h;
      }
      prev_h = stepper.last_step();
    }
    traj(s);
  };
  r.result = nsts::integrate_adaptive(stepper, x, T, h0, watch);
  r.q_L1 = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, 1e-3).q_L1;
  const auto q = traj.q();
  r.min_gap = *std::min_element(q.begin(), q.end());
  // the rest phase's share of the L1 sum (same weights as grid_lp_norm)
  const auto& t = traj.times();
  double rest = 0.0, total = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double w = i + 1 < t.size() ? t[i + 1] - t[i] : t[i] - t[i - 1];
    const double term = w * std::abs(q[i] - exact.q(t[i]));
    total += term;
    if (t[i] >= 3.0) rest += term;
  }
  r.rest_share = total > 0.0 ? rest / total : 0.0;
  return r;
}

// Constant-step Moreau–Jean with at least `evaluations` force evaluations (one per step on the
// LTI path: N steps of h = T/N).
template <class Model, class Exact>
double constant_step_L1(const Model& model, const nsts::state<1>& x0, const Exact& exact,
                        long evaluations) {
  nsts::moreau_jean<Model> mj(model);
  const auto e = convergence::measure(mj, x0, exact, T, T / static_cast<double>(evaluations));
  EXPECT_TRUE(e.result.ok());
  EXPECT_GE(e.result.work.force_evaluations, evaluations);
  return e.q_L1;
}

double fitted_slope(const std::vector<adaptive_run>& runs) {
  std::vector<double> tol, err;
  for (const auto& r : runs) {
    tol.push_back(r.tol);
    err.push_back(r.q_L1);
  }
  return nsts::fit_order(tol, err).order;
}

const std::vector<double> ball_tols = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};

std::vector<adaptive_run> ball_sweep(bool guard) {
  const nsts::scenes::bouncing_ball_parameters bp;
  const auto model = nsts::scenes::make_bouncing_ball(bp);
  const nsts::scenes::bouncing_ball_exact exact(bp, T);
  std::vector<adaptive_run> runs;
  for (double tol : ball_tols) {
    runs.push_back(
        run_adaptive(model, nsts::scenes::bouncing_ball_initial_state(bp), exact, tol, guard));
    EXPECT_TRUE(runs.back().result.ok())
        << "tol " << tol << ": " << nsts::to_string(runs.back().result.status);
  }
  return runs;
}

TEST(AdaptivePrecisionWork, GuardedRuleOnTheBallBeatsConstantSteps) {
  const nsts::scenes::bouncing_ball_parameters bp;
  const auto model = nsts::scenes::make_bouncing_ball(bp);
  const nsts::scenes::bouncing_ball_exact exact(bp, T);
  const auto x0 = nsts::scenes::bouncing_ball_initial_state(bp);
  const auto runs = ball_sweep(true);
  std::printf(
      "ball, guarded: tol  q_L1  force_evals  steps  rejected  min_gap | constant-step "
      "q_L1 at N = evals, 2N\n");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const long n = r.result.work.force_evaluations;
    const double c1 = constant_step_L1(model, x0, exact, n);
    const double c2 = constant_step_L1(model, x0, exact, 2 * n);
    std::printf("  %.0e  %.3e  %5ld  %4ld  %4ld  %.2e | %.3e  %.3e  (%.2gx)  rest share %.2f\n",
                r.tol, r.q_L1, n, r.result.steps, r.result.work.rejected_steps, r.min_gap, c1, c2,
                std::min(c1, c2) / r.q_L1, r.rest_share);
    // The guard's guarantee, seen on the grid: no accepted step adds more than atol of
    // penetration.
    EXPECT_LE(r.max_new_pen, r.tol * (1 + 1e-9)) << "tol " << r.tol;
    // The error falls as tol decreases, about in proportion.
    if (k > 0) {
      EXPECT_LT(r.q_L1, runs[k - 1].q_L1) << "tol " << r.tol;
    }
    if (r.tol <= 1e-3) {
      EXPECT_LE(r.q_L1, 20 * r.tol) << "tol " << r.tol;
      // Fig. 3: smaller than constant steps at equal work, and at twice the work.
      EXPECT_LT(r.q_L1, c1) << "tol " << r.tol << ", N = " << n;
      EXPECT_LT(r.q_L1, c2) << "tol " << r.tol << ", N = " << 2 * n;
    }
    // tol = 1e-2 does NOT beat constant steps (measured 4.2e-2 with 210 evaluations against
    // 1.8e-2 at N = 210 and 9.3e-3 at 420): after the accumulation at t = 3 the ball rests
    // about tol below the ground (steps of order 1 at rest, each allowed up to atol of new
    // penetration while the activated, separating contact lets it sink), and that offset over
    // [3, 5] is most of the L1 error (the printed rest share). Reported, not asserted.
  }
  std::vector<adaptive_run> fine(runs.begin() + 1, runs.end());  // tol ≤ 1e-3
  const double slope = fitted_slope(fine);
  std::printf("  fitted slope of log q_L1 against log tol (tol <= 1e-3): %.3f\n", slope);
  EXPECT_GT(slope, 0.8);
  EXPECT_LT(slope, 1.3);
}

TEST(AdaptivePrecisionWork, PapersRuleOnTheBallJumpsPastImpactsAndStopsConverging) {
  const auto paper = ball_sweep(false);
  const auto guarded = ball_sweep(true);
  std::printf(
      "ball, paper's rule (no guard): tol  q_L1  force_evals  min_gap | deepest new "
      "penetration: size  no_event  err  h/h_prev\n");
  for (std::size_t k = 0; k < paper.size(); ++k) {
    const auto& r = paper[k];
    std::printf("  %.0e  %.3e  %5ld  %.3e | %.3e  %d  %.1e  %.2f   (guarded q_L1 %.3e)\n", r.tol,
                r.q_L1, r.result.work.force_evaluations, r.min_gap, r.max_new_pen, r.jump_no_event,
                r.jump_error, r.jump_growth, guarded[k].q_L1);
    if (r.tol > 1e-3) continue;
    // Accepted deep penetrations, far below −atol (≥ 5·atol at 1e-3, ≥ 5e5·atol at 1e-8).
    EXPECT_LT(r.min_gap, -5e-3) << "tol " << r.tol;
    EXPECT_GT(r.max_new_pen, 5e-3) << "tol " << r.tol;
    // The worst one was a free-flight step (no sub-step saw the ground) whose estimate was
    // blind to the impact it jumped past.
    EXPECT_TRUE(r.jump_no_event) << "tol " << r.tol;
    EXPECT_LT(r.jump_error, 1e-6) << "tol " << r.tol;
    // The guarded rule is far better at the same tolerance (measured 34x at 1e-3, more than
    // 1e4 below 1e-5).
    EXPECT_GT(r.q_L1, 10 * guarded[k].q_L1) << "tol " << r.tol;
  }
  // The error stops shrinking with tol: five decades of tol buy less than one of error.
  const auto at = [&](double tol) {
    for (const auto& r : paper) {
      if (r.tol == tol) return r.q_L1;
    }
    ADD_FAILURE() << "no run at tol " << tol;
    return 0.0;
  };
  EXPECT_GT(at(1e-6), 0.1 * at(1e-3));
  EXPECT_GT(at(1e-8), 0.1 * at(1e-3));
  EXPECT_GT(at(1e-8), 1e-3);  // 1e5·tol
}

// The oscillators: impacts at π/2 + nπ with no accumulation (f = 0), or accumulating then
// resting on the wall (f = −1).
void oscillator_sweep(double f, bool p1_without_events = false) {
  nsts::scenes::linear_oscillator_parameters op;
  op.f = f;
  const auto model = nsts::scenes::make_linear_oscillator(op);
  const nsts::scenes::linear_oscillator_exact exact(op, T);
  const auto x0 = nsts::scenes::linear_oscillator_initial_state(op);
  std::vector<adaptive_run> runs;
  std::printf(
      "oscillator f = %g, guarded: tol  q_L1  force_evals  steps  rejected | "
      "constant-step q_L1 at N = evals\n",
      f);
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
    runs.push_back(run_adaptive(model, x0, exact, tol, true, p1_without_events));
    const auto& r = runs.back();
    ASSERT_TRUE(r.result.ok()) << "tol " << tol << ": " << nsts::to_string(r.result.status);
    const long n = r.result.work.force_evaluations;
    std::printf("  %.0e  %.3e  %5ld  %4ld  %4ld | %.3e\n", tol, r.q_L1, n, r.result.steps,
                r.result.work.rejected_steps, constant_step_L1(model, x0, exact, n));
    EXPECT_LE(r.max_new_pen, tol * (1 + 1e-9)) << "tol " << tol;
    if (runs.size() > 1) {
      EXPECT_LT(r.q_L1, runs[runs.size() - 2].q_L1) << "tol " << tol;
    }
  }
  const double slope = fitted_slope(runs);
  std::printf("  fitted slope of log q_L1 against log tol: %.3f\n", slope);
  EXPECT_GT(slope, 0.5);
}

TEST(AdaptivePrecisionWork, GuardedRuleOnTheOscillatorConvergesWithTol) { oscillator_sweep(0.0); }

TEST(AdaptivePrecisionWork, GuardedRuleOnTheLoadedOscillatorConvergesWithTol) {
  oscillator_sweep(-1.0);
}

// The variant with p = 1 on steps without events (smooth flights of the oscillator).
TEST(AdaptivePrecisionWork, OrderOneVariantOnTheOscillatorsConvergesWithTol) {
  oscillator_sweep(0.0, true);
  oscillator_sweep(-1.0, true);
}

}  // namespace
