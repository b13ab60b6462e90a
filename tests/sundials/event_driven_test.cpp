// Unit tests of sundials/event_driven.hpp: parameter validation, bad input, failure reporting,
// work counters, contact logic (start at rest, plastic impact, detachment, two contacts), the
// guards, and continuation across calls.

#include <gtest/gtest.h>

#include <cmath>
#include <nsts/nsts.hpp>
#include <nsts/sundials/event_driven.hpp>

#include "nsts_test_support.hpp"
#include "test_scenes.hpp"

namespace {

using nsts::event_driven;
using nsts::event_driven_parameters;
using nsts::state;
using nsts::step_status;
using nsts::vector;
using nsts_test::expect_invalid;
using ball_model = nsts::scenes::bouncing_ball_model;

ball_model ball(double rho = 0.5) {
  nsts::scenes::bouncing_ball_parameters p;
  p.rho = rho;
  return nsts::scenes::make_bouncing_ball(p);
}
state<1> at(double t, double q, double v) { return state<1>{t, vector<1>(q), vector<1>(v)}; }

TEST(EventDrivenParameters, EachBadValueIsNamed) {
  const auto with = [](auto set) {
    return [set] {
      event_driven_parameters p;
      set(p);
      event_driven<ball_model> s(ball(), p);
    };
  };
  expect_invalid(with([](auto& p) { p.rtol = 0.0; }), "rtol = 0");
  expect_invalid(with([](auto& p) { p.rtol = NAN; }), "rtol");
  expect_invalid(with([](auto& p) { p.atol = -1e-3; }), "atol = -0.001");
  expect_invalid(with([](auto& p) { p.max_step = 0.0; }), "max_step = 0");
  expect_invalid(with([](auto& p) { p.max_steps = 0; }), "max_steps = 0");
  expect_invalid(with([](auto& p) { p.max_events = 0; }), "max_events = 0");
  expect_invalid(with([](auto& p) { p.min_event_interval = -1.0; }), "min_event_interval = -1");
  expect_invalid(with([](auto& p) { p.accumulation_events = 0; }), "accumulation_events = 0");
  expect_invalid(with([](auto& p) { p.min_bounce_height = -2.0; }), "min_bounce_height = -2");
  expect_invalid(with([](auto& p) { p.closing_velocity = INFINITY; }), "closing_velocity");
  expect_invalid(with([](auto& p) { p.projection_tolerance = 0.0; }), "projection_tolerance = 0");
  expect_invalid(with([](auto& p) { p.projection_max_iterations = 0; }),
                 "projection_max_iterations = 0");
  // Valid edge values.
  event_driven_parameters p;
  p.min_event_interval = 0.0;
  p.min_bounce_height = 0.0;
  p.closing_velocity = 0.0;
  EXPECT_NO_THROW((event_driven<ball_model>(ball(), p)));
}

TEST(EventDriven, BadInputThrowsNamingIt) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 1.0, 0.0);
  expect_invalid([&] { s.advance_to(x, -1.0); }, "t_out = -1");
  expect_invalid([&] { s.advance_to(x, NAN); }, "t_out");
  state<1> bad = at(0.0, NAN, 0.0);
  expect_invalid([&] { s.advance_to(bad, 1.0); }, "x.q[0]");
  expect_invalid([&] { nsts::integrate_event_driven(s, x, 1.0, 0.0); }, "h_out = 0");
  expect_invalid([&] { nsts::integrate_event_driven(s, x, -1.0, 0.1); }, "T = -1");
}

TEST(EventDriven, CountersAddUp) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 1.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 2.25, 0.25);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_EQ(s.impact_times().size(), 2u);  // t = 1, 2
  EXPECT_EQ(r.work.lcp_solves, 2);
  EXPECT_EQ(r.steps, s.steps());
  EXPECT_GT(r.steps, 0);
  EXPECT_GT(r.work.newton_iterations, 0);
  // Every CVODE right-hand side call is a force evaluation; events add their own.
  EXPECT_GE(r.work.force_evaluations, s.cvode_rhs_evaluations());
  EXPECT_GT(s.cvode_rhs_evaluations(), r.steps);
  EXPECT_LE(r.work.force_evaluations, s.cvode_rhs_evaluations() + 4 * s.events() + 4);
  EXPECT_EQ(r.work.critical_windows, 0);
}

// An observer returning false ends the run at that output time: success, stopped_by_observer,
// the steps CVODE took up to there; the first impact (t = 1) is behind it.
TEST(EventDriven, ObserverReturningFalseEndsTheRun) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 1.0, 0.0);
  const auto until_one_and_a_half = [](const state<1>& y) { return y.t < 1.5; };
  const nsts::integrate_result r =
      nsts::integrate_event_driven(s, x, 5.0, 0.25, until_one_and_a_half);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_TRUE(r.stopped_by_observer);
  EXPECT_EQ(r.t, 1.5);
  EXPECT_EQ(x.t, 1.5);
  EXPECT_EQ(r.steps, s.steps());
  EXPECT_EQ(s.impact_times().size(), 1u);
}

// Output times come from CVODE's dense output and cost nothing: the ball through its
// accumulation and at rest (rest heuristic, its closed contact's root function λ needs a force
// evaluation) on a 1/64 and a 2⁻¹⁰ grid takes the same CVODE steps and the same evaluations,
// and agrees at the common output times to the interpolation's accuracy. (Driven with
// CV_NORMAL it took 522 and 2,371 evaluations: CVODE checks the roots at every output time.)
TEST(EventDriven, OutputGridDoesNotChangeTheWork) {
  event_driven_parameters p;
  p.atol = p.rtol = 1e-6;
  p.rest_heuristic = true;
  nsts::integrate_result res[2];
  nsts::trajectory<1> traj[2];
  long steps[2];
  const double grid[2] = {1.0 / 64, 1.0 / 1024};
  for (int k = 0; k < 2; ++k) {
    event_driven<ball_model> s(ball(), p);
    state<1> x = at(0.0, 1.0, 0.0);
    res[k] = nsts::integrate_event_driven(s, x, 5.0, grid[k], traj[k]);
    ASSERT_TRUE(res[k].ok()) << nsts::to_string(res[k].status);
    ASSERT_TRUE(s.closed_contacts()(0));
    steps[k] = s.steps();
  }
  EXPECT_EQ(steps[0], steps[1]);
  EXPECT_EQ(res[0].work.force_evaluations, res[1].work.force_evaluations);
  EXPECT_EQ(res[0].work.lcp_solves, res[1].work.lcp_solves);
  ASSERT_EQ(traj[1].size(), 16 * (traj[0].size() - 1) + 1);
  double d = 0.0;
  for (std::size_t i = 0; i < traj[0].size(); ++i) {
    EXPECT_EQ(traj[0].times()[i], traj[1].times()[16 * i]);
    d = std::max(d, std::abs(traj[0].positions()[i](0) - traj[1].positions()[16 * i](0)));
  }
  EXPECT_LT(d, 1e-12);
}

TEST(EventDriven, CvodeFailureIsReportedWithTheLastConsistentState) {
  event_driven_parameters p;
  p.max_steps = 2;  // far too few for one output interval
  event_driven<ball_model> s(ball(), p);
  state<1> x = at(0.0, 1.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 5.0, 5.0);
  EXPECT_EQ(r.status, step_status::ode_solver_failed);
  EXPECT_EQ(s.last_cvode_flag(), CV_TOO_MUCH_WORK);
  EXPECT_NE(s.last_message().find("mxstep"), std::string::npos) << s.last_message();
  EXPECT_EQ(r.t, 0.0);
  EXPECT_EQ(x.t, 0.0);
  EXPECT_EQ(x.q(0), 1.0);
  EXPECT_EQ(x.v(0), 0.0);
}

TEST(EventDriven, StartingAtRestClosesTheContact) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 0.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 1.0, 0.5);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(s.closed_contacts()(0));
  EXPECT_DOUBLE_EQ(s.multiplier()(0), 2.0);
  EXPECT_EQ(x.q(0), 0.0);
  EXPECT_EQ(x.v(0), 0.0);
  EXPECT_TRUE(s.impact_times().empty());
}

// A run that starts penetrated (include/nsts/integrators/README.md, "Starting penetrated"):
// at rest the contact closes and is projected onto g = 0; moving in, the impact is at t0 and
// the flight starts from the penetrated position (no projection).
TEST(EventDriven, PenetratedStartIsProjectedAtRestAndBouncesOffMovingIn) {
  {
    event_driven<ball_model> s(ball());
    state<1> x = at(0.0, -0.01, 0.0);
    ASSERT_TRUE(nsts::integrate_event_driven(s, x, 1.0, 0.5).ok());
    EXPECT_TRUE(s.closed_contacts()(0));
    EXPECT_EQ(x.q(0), 0.0);
    EXPECT_EQ(x.v(0), 0.0);
  }
  {
    event_driven<ball_model> s(ball());
    state<1> x = at(0.0, -0.01, -1.0);
    ASSERT_TRUE(s.advance_to(x, 0.1).ok());
    ASSERT_FALSE(s.impact_times().empty());
    EXPECT_EQ(s.impact_times()[0], 0.0);
    // Flight from (−0.01, 0.5) under f = −2 for 0.1: no projection.
    EXPECT_NEAR(x.q(0), -0.01 + 0.05 - 0.01, 1e-7);
    EXPECT_NEAR(x.v(0), 0.5 - 0.2, 1e-7);
  }
}

TEST(EventDriven, PlasticImpactClosesAtOnce) {
  event_driven<ball_model> s(ball(0.0));
  state<1> x = at(0.0, 1.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 3.0, 0.5);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  ASSERT_EQ(s.impact_times().size(), 1u);
  EXPECT_NEAR(s.impact_times()[0], 1.0, 1e-6);
  EXPECT_TRUE(s.closed_contacts()(0));
  EXPECT_DOUBLE_EQ(s.multiplier()(0), 2.0);
  EXPECT_EQ(x.q(0), 0.0);
}

TEST(EventDriven, ApproachingAtTheStartImpactsAtTheStart) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 0.0, -1.0);
  ASSERT_TRUE(s.advance_to(x, 0.4).ok());
  ASSERT_EQ(s.impact_times().size(), 1u);
  EXPECT_EQ(s.impact_times()[0], 0.0);
  // Leaves with 0.5: q(t) = 0.5 t − t² (lands again at 0.5).
  EXPECT_NEAR(x.q(0), 0.5 * 0.4 - 0.16, 1e-7);
  EXPECT_NEAR(x.v(0), 0.5 - 2.0 * 0.4, 1e-7);
}

// A unit mass at rest on the ground under force(t) = t − 1: λ = 1 − t until it detaches at
// t = 1, then q = (t − 1)³/6.
TEST(EventDriven, DetachesWhenTheMultiplierReachesZero) {
  auto model =
      nsts::make_system(nsts::constant_inertia<1>(1.0),
                        nsts::make_user_force<1>([](double t, const vector<1>&, const vector<1>&) {
                          return vector<1>(t - 1.0);
                        }),
                        nsts::linear_constraints<1, 1>(nsts::matrix<1, 1>(1.0), vector<1>(0.0)),
                        nsts::newton_impact_law<1>(vector<1>(0.5)));
  event_driven_parameters p;
  p.rtol = p.atol = 1e-10;
  event_driven<decltype(model)> s(model, p);
  state<1> x = at(0.0, 0.0, 0.0);
  ASSERT_TRUE(s.advance_to(x, 0.5).ok());
  EXPECT_TRUE(s.closed_contacts()(0));
  EXPECT_NEAR(s.multiplier()(0), 0.5, 1e-9);
  ASSERT_TRUE(s.advance_to(x, 2.0).ok());
  EXPECT_FALSE(s.closed_contacts()(0));
  EXPECT_NEAR(x.q(0), 1.0 / 6.0, 1e-7);
  EXPECT_NEAR(x.v(0), 0.5, 1e-7);
  EXPECT_TRUE(s.impact_times().empty());
}

// The rod on two supports (coupled Delassus matrix), dropped level: both supports land
// together at t = 1 (g = 1 − t², the same for both), plastically, and stay closed.
TEST(EventDriven, TwoContactsLandTogetherAndRest) {
  const auto model = nsts_test::make_rod(vector<2>(-4.0, 0.0), vector<2>(0.0, 0.0));
  event_driven<nsts_test::rod_model> s(model);
  state<2> x{0.0, vector<2>(1.0, 0.0), vector<2>::Zero()};
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 2.0, 0.25);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_TRUE(s.closed_contacts().all());
  EXPECT_NEAR(x.q(0), 0.0, 1e-12);
  EXPECT_NEAR(x.v.norm(), 0.0, 1e-12);
  // Weight 4 shared by the two supports.
  EXPECT_NEAR(s.multiplier()(0), 2.0, 1e-9);
  EXPECT_NEAR(s.multiplier()(1), 2.0, 1e-9);
}

TEST(EventDriven, MaxEventsEndsTheRunWithEventAccumulation) {
  event_driven_parameters p;
  p.max_events = 3;
  event_driven<ball_model> s(ball(), p);
  state<1> x = at(0.0, 1.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 5.0, 0.125);
  EXPECT_EQ(r.status, step_status::event_accumulation);
  EXPECT_EQ(s.events(), 4);
  EXPECT_NEAR(r.t, 2.75, 1e-5);  // the fourth impact
  EXPECT_EQ(x.t, r.t);
  EXPECT_GT(x.v(0), 0.0);  // after the impact that tripped the guard
}

// With the resolution guard off, the interval guard (short events in a row) still ends the
// accumulation without hanging.
TEST(EventDriven, IntervalGuardAloneStopsTheAccumulation) {
  event_driven_parameters p;
  p.min_bounce_height = 0.0;
  event_driven<ball_model> s(ball(), p);
  state<1> x = at(0.0, 1.0, 0.0);
  const nsts::integrate_result r = nsts::integrate_event_driven(s, x, 5.0, 0.125);
  EXPECT_EQ(r.status, step_status::event_accumulation);
  EXPECT_LT(r.t, 3.0);
  EXPECT_GT(r.t, 2.99);
  EXPECT_LT(s.events(), 100000);
}

TEST(EventDriven, ContinuesAcrossCallsAndResetsOnAForeignState) {
  event_driven<ball_model> a(ball());
  state<1> xa = at(0.0, 1.0, 0.0);
  ASSERT_TRUE(a.advance_to(xa, 1.5).ok());
  const long steps_mid = a.steps();
  ASSERT_TRUE(a.advance_to(xa, 2.25).ok());
  EXPECT_GT(a.steps(), steps_mid);
  EXPECT_EQ(a.impact_times().size(), 2u);
  EXPECT_NEAR(xa.q(0), 0.25 * (0.5 - 0.25), 1e-6);  // q = (t − 2)(1/2 − (t − 2))
  // A state the stepper did not return: a fresh start (impact log cleared).
  state<1> xb = at(0.0, 1.0, 0.0);
  ASSERT_TRUE(a.advance_to(xb, 0.5).ok());
  EXPECT_TRUE(a.impact_times().empty());
  EXPECT_NEAR(xb.q(0), 0.75, 1e-7);
}

TEST(EventDriven, StopTimeAndZeroLengthIntervals) {
  event_driven<ball_model> s(ball());
  state<1> x = at(0.0, 1.0, 0.0);
  s.set_stop_time(0.5);
  ASSERT_TRUE(s.advance_to(x, 0.5).ok());
  EXPECT_EQ(x.t, 0.5);
  ASSERT_TRUE(s.advance_to(x, 0.5).ok());  // nothing to do
  EXPECT_EQ(x.t, 0.5);
  EXPECT_NEAR(x.q(0), 0.75, 1e-7);
  expect_invalid([&] { s.set_stop_time(INFINITY); }, "T");
}

}  // namespace
