// Accuracy of sundials/event_driven.hpp against the exact solutions of the academic examples
// (Examples 1 and 2, (9)–(11)): impact times and q on a uniform grid on the unloaded
// oscillator, the accumulation guard on the ball and the loaded oscillator, and the
// resting-contact heuristic.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nsts/nsts.hpp>
#include <nsts/sundials/event_driven.hpp>
#include <vector>

namespace {

using nsts::event_driven;
using nsts::event_driven_parameters;
using nsts::step_status;

struct run_summary {
  nsts::integrate_result res;
  std::vector<double> impacts;
  double impact_error = 0.0;  // max |t_n − t_n exact| over the common impacts
  double q_error = 0.0;       // max |q − q exact| on the grid
  double final_lambda = 0.0;
  double final_q = 0.0;
  double final_v = 0.0;
};

template <class Model, class Exact>
run_summary run(const Model& model, nsts::state<1> x, const Exact& exact, double T, double h_out,
                const event_driven_parameters& p) {
  event_driven<Model> stepper(model, p);
  run_summary s;
  double qerr = 0.0;
  s.res = nsts::integrate_event_driven(stepper, x, T, h_out, [&](const nsts::state<1>& y) {
    qerr = std::max(qerr, std::abs(y.q(0) - exact.q(y.t)));
  });
  s.q_error = qerr;
  s.impacts = stepper.impact_times();
  const auto& te = exact.impact_times();
  const std::size_t n = std::min(s.impacts.size(), te.size());
  for (std::size_t i = 0; i < n; ++i) {
    s.impact_error = std::max(s.impact_error, std::abs(s.impacts[i] - te[i]));
  }
  s.final_lambda = stepper.multiplier()(0);
  s.final_q = x.q(0);
  s.final_v = x.v(0);
  return s;
}

event_driven_parameters tolerances(double tol) {
  event_driven_parameters p;
  p.rtol = tol;
  p.atol = tol;
  return p;
}

// The unloaded oscillator (f = 0): impacts at π/2 and 3π/2 on [0, 5]. Measured (h_out = 1/64):
//   tol      impact-time error   q error (grid, max)   force evaluations
//   1e-4     4.9e-4              7.3e-4                 80
//   1e-6     3.3e-5              1.7e-5                126
//   1e-8     2.0e-7              1.1e-7                212
//   1e-10    2.1e-9              5.7e-9                309
TEST(EventDrivenAccuracy, OscillatorImpactTimesAndPositionsConvergeWithTheTolerance) {
  const nsts::scenes::linear_oscillator_parameters op;
  const nsts::scenes::linear_oscillator_exact exact(op, 5.0);
  ASSERT_EQ(exact.impact_times().size(), 2u);
  double prev_impact = 1.0, prev_q = 1.0;
  long prev_work = 0;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    const run_summary s = run(nsts::scenes::make_linear_oscillator(op),
                              nsts::scenes::linear_oscillator_initial_state(op), exact, 5.0,
                              1.0 / 64, tolerances(tol));
    ASSERT_TRUE(s.res.ok()) << nsts::to_string(s.res.status);
    EXPECT_DOUBLE_EQ(s.res.t, 5.0);
    ASSERT_EQ(s.impacts.size(), 2u) << "tol " << tol;
    EXPECT_LE(s.impact_error, 50.0 * tol) << "tol " << tol;
    EXPECT_LE(s.q_error, 100.0 * tol) << "tol " << tol;
    EXPECT_LT(s.impact_error, prev_impact);
    EXPECT_LT(s.q_error, prev_q);
    EXPECT_GT(s.res.work.force_evaluations, prev_work);  // more work for tighter tolerances
    EXPECT_EQ(s.res.work.lcp_solves, 2);                 // one impact LCP per impact
    prev_impact = s.impact_error;
    prev_q = s.q_error;
    prev_work = s.res.work.force_evaluations;
  }
}

// The documented bound on how early the accumulation guard stops (event_driven_parameters::
// min_bounce_height): 2U/(|a|(1 − ρ)) with U = √(2|a|·min_bounce_height·atol); 20% margin for
// the computed impact times' own error (measured: up to 1.6% over the bound).
double guard_distance(double a, double rho, double atol) {
  const double U = std::sqrt(2.0 * std::abs(a) * 10.0 * atol);
  return 1.2 * 2.0 * U / (std::abs(a) * (1.0 - rho));
}

// Ball (f = −2, ρ = 1/2): accumulation at t = 3. Measured, guard (status event_accumulation):
//   tol 1e-6: t = 2.99122 (9 impacts),  1e-8: 2.99894 (12),  1e-10: 2.99987 (15);
// with the heuristic: success at T = 5, q = v = 0, λ = 2, q error on the grid 6.2e-6, 9.0e-8,
// 1.2e-9; 522, 676, 871 force evaluations.
TEST(EventDrivenAccuracy, BallAccumulationEndsOnTheGuardNearThree) {
  const nsts::scenes::bouncing_ball_parameters bp;
  const nsts::scenes::bouncing_ball_exact exact(bp, 5.0);
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    const run_summary s =
        run(nsts::scenes::make_bouncing_ball(bp), nsts::scenes::bouncing_ball_initial_state(bp),
            exact, 5.0, 1.0 / 64, tolerances(tol));
    EXPECT_EQ(s.res.status, step_status::event_accumulation) << "tol " << tol;
    EXPECT_LT(s.res.t, 3.0);
    EXPECT_GT(s.res.t, 3.0 - guard_distance(-2.0, 0.5, tol)) << "tol " << tol;
    EXPECT_DOUBLE_EQ(s.res.t, s.impacts.back());  // stopped at the impact that tripped it
    EXPECT_LE(s.q_error, 100.0 * tol);            // on the grid up to there
  }
}

TEST(EventDrivenAccuracy, BallRestingHeuristicReachesFiveAtRestWithLambdaTwo) {
  const nsts::scenes::bouncing_ball_parameters bp;
  const nsts::scenes::bouncing_ball_exact exact(bp, 5.0);
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    event_driven_parameters p = tolerances(tol);
    p.rest_heuristic = true;
    const run_summary s =
        run(nsts::scenes::make_bouncing_ball(bp), nsts::scenes::bouncing_ball_initial_state(bp),
            exact, 5.0, 1.0 / 64, p);
    ASSERT_TRUE(s.res.ok()) << nsts::to_string(s.res.status);
    EXPECT_DOUBLE_EQ(s.res.t, 5.0);
    EXPECT_EQ(s.final_q, 0.0);
    EXPECT_EQ(s.final_v, 0.0);
    EXPECT_NEAR(s.final_lambda, 2.0, 1e-12);
    EXPECT_LE(s.q_error, 100.0 * tol) << "tol " << tol;
  }
}

// Loaded oscillator (f = −1): accumulation at 4.15040528; then rest with λ = 1. Measured, guard:
//   tol 1e-6: t = 4.13592,  1e-8: 4.14863,  1e-10: 4.15029; heuristic: λ = 1 at T = 5.
TEST(EventDrivenAccuracy, LoadedOscillatorAccumulationGuardAndHeuristic) {
  nsts::scenes::linear_oscillator_parameters op;
  op.f = -1.0;
  const nsts::scenes::linear_oscillator_exact exact(op, 5.0);
  const double t_acc = exact.accumulation_time();
  ASSERT_NEAR(t_acc, 4.1504052832, 1e-9);
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    for (bool heuristic : {false, true}) {
      event_driven_parameters p = tolerances(tol);
      p.rest_heuristic = heuristic;
      const run_summary s =
          run(nsts::scenes::make_linear_oscillator(op),
              nsts::scenes::linear_oscillator_initial_state(op), exact, 5.0, 1.0 / 64, p);
      EXPECT_LE(s.q_error, 100.0 * tol) << "tol " << tol;
      if (heuristic) {
        ASSERT_TRUE(s.res.ok()) << nsts::to_string(s.res.status);
        EXPECT_DOUBLE_EQ(s.res.t, 5.0);
        EXPECT_NEAR(s.final_lambda, 1.0, 1e-12);
        EXPECT_EQ(s.final_q, 0.0);
      } else {
        EXPECT_EQ(s.res.status, step_status::event_accumulation);
        EXPECT_LT(s.res.t, t_acc);
        EXPECT_GT(s.res.t, t_acc - guard_distance(-1.0, 0.5, tol)) << "tol " << tol;
      }
    }
  }
}

}  // namespace
