// The event-driven integrator at its defaults on the multibody scenes (the ball column, the
// rocking block, the double pendulum against a wall), with and without the rest heuristic: each
// run finishes — at T, or with the documented event_accumulation and the time it reached — and
// with the heuristic the column and the block come to rest with their exact static multipliers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "nsts/integrate/integrate_const.hpp"
#include "nsts/integrate/observers.hpp"
#include "nsts/integrators/rk_moreau.hpp"
#include "nsts/scenes/ball_column.hpp"
#include "nsts/scenes/double_pendulum_wall.hpp"
#include "nsts/scenes/rocking_block.hpp"
#include "nsts/sundials/event_driven.hpp"

namespace {

using nsts::event_driven;
using nsts::event_driven_parameters;
using nsts::step_status;
namespace scenes = nsts::scenes;

struct run_result {
  nsts::step_result r;
  double t = 0.0;
  double speed = 0.0;        // ‖v‖∞ at the end
  double lambda_error = 0.0;  // max |λ − exact| / max |exact| (closed contacts)
  long closed = 0;
  long events = 0;
};

template <class Model, class Exact>
run_result run(const Model& model, nsts::state<Model::dofs_at_compile_time> x, double T,
               bool heuristic, const Exact& exact) {
  event_driven_parameters p;
  p.rest_heuristic = heuristic;
  event_driven<Model> s(model, p);
  run_result o;
  o.r = s.advance_to(x, T);
  o.t = x.t;
  o.speed = x.v.template lpNorm<Eigen::Infinity>();
  o.closed = s.closed_contacts().count();
  o.events = s.events();
  if (exact.size() > 0) {
    o.lambda_error = (s.multiplier() - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff();
  }
  return o;
}

void report(const char* scene, bool heuristic, const run_result& o) {
  std::printf("[%s, event-driven%s] %s at t = %.6f, %ld events, %ld closed, |v|inf = %.2e, "
              "lambda error %.2e, %ld force evaluations\n",
              scene, heuristic ? " + rest heuristic" : "", nsts::to_string(o.r.status), o.t,
              o.events, o.closed, o.speed, o.lambda_error, o.r.work.force_evaluations);
}

// Without the heuristic the guard stops the run at the first accumulation (documented), before
// T; with it the scene comes to rest, every contact closed, with its exact static multipliers.
template <class Model, class Exact>
void expect_accumulation_or_rest(const char* scene, const Model& model,
                                 const nsts::state<Model::dofs_at_compile_time>& x0, double T,
                                 const Exact& exact) {
  SCOPED_TRACE(scene);
  const run_result plain = run(model, x0, T, false, exact);
  report(scene, false, plain);
  EXPECT_EQ(plain.r.status, step_status::event_accumulation);
  EXPECT_LT(plain.t, T);
  const run_result rest = run(model, x0, T, true, exact);
  report(scene, true, rest);
  ASSERT_EQ(rest.r.status, step_status::success);
  EXPECT_EQ(rest.t, T);
  EXPECT_EQ(rest.closed, exact.size());
  EXPECT_LE(rest.speed, 1e-8);
  EXPECT_LE(rest.lambda_error, 1e-8);
}

// The column's balls settle in accumulations (the first one at t ≈ 0.2, after the first impact
// at t = 0.101), and rest with λ_i = (N − i) m g.
TEST(EventDrivenScenes, ColumnStopsAtAnAccumulationOrRestsWithTheHeuristic) {
  const scenes::ball_column_parameters p;
  expect_accumulation_or_rest("column", scenes::make_ball_column<5>(p),
                              scenes::ball_column_initial_state<5>(p), 3.0,
                              scenes::ball_column_static_multipliers<5>(p));
}

// At tight tolerances the column's ball–ball bounces get tiny: ball 1 leaves ball 0 (resting on
// the ground) with U⁺ = 6e-8 at t = 0.21306 (rtol = atol = 1e-8). Their free relative
// acceleration is 0 (both fall at −g when free), but ball 1 falls back onto ball 0 at −g. Judged
// by the free acceleration the bounce escaped the resolution guard and the first-step cap, CVODE
// stepped over its landing and the balls sank through each other: 40 m at T, with status
// success. Checked at every output time: no gap below −1e-12 (the root location's accuracy, a
// few 1e-13 at these speeds); at T, rest with the exact multipliers.
TEST(EventDrivenScenes, ColumnNeverSinksThroughAContactAtTightTolerances) {
  const scenes::ball_column_parameters p;
  const auto model = scenes::make_ball_column<5>(p);
  const auto exact = scenes::ball_column_static_multipliers<5>(p);
  for (const double tol : {1e-8, 1e-10, 1e-12}) {
    SCOPED_TRACE(tol);
    event_driven_parameters ep;
    ep.rtol = tol;
    ep.atol = tol;
    ep.rest_heuristic = true;
    event_driven<scenes::ball_column_model<5>> s(model, ep);
    auto x = scenes::ball_column_initial_state<5>(p);
    double min_gap = 0.0;
    const auto res = nsts::integrate_event_driven(s, x, 3.0, 0x1p-10, [&](const auto& y) {
      min_gap = std::min(min_gap, model.constraints().gap(y.q).minCoeff());
    });
    std::printf("[column, rtol = atol = %.0e] %s, %ld events, min gap %.2e\n", tol,
                nsts::to_string(res.status), s.events(), min_gap);
    ASSERT_EQ(res.status, step_status::success);
    EXPECT_GE(min_gap, -1e-12);
    EXPECT_LE(x.v.lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_LE((s.multiplier() - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff(), 1e-8);
  }
}

// A third method family for the references of the order tests (tests/scenes/scene_order_test.cpp,
// Radau IIA 5's hybrid at h = 2^-14, checked there against half-explicit Dormand–Prince 5):
// CVODE's BDF with root finding and one impact at a time converges to it as its tolerance
// shrinks, on the double pendulum (T = 2) and through the column's cascade, accumulations and
// rest (T = 3, rest heuristic). Measured: max |q − q_ref| on the output grid 2^-10 = 3.8e-7,
// 1.6e-8, 4.1e-10 (pendulum) and 1.3e-6, 1.9e-8, 2.8e-10 (column) at rtol = atol = 1e-8, 1e-10,
// 1e-12; required ≤ 1000 · tol.
template <class Model>
void expect_converges_to_the_radau_reference(const char* scene, const Model& model,
                                             const nsts::state<Model::dofs_at_compile_time>& x0,
                                             double T, bool heuristic) {
  constexpr int N = Model::dofs_at_compile_time;
  const double h_ref = 0x1p-14, h_out = 0x1p-10;
  nsts::rk_moreau<Model, nsts::radau_iia_5> radau(model);
  auto xr = x0;
  nsts::trajectory<N> ref;
  ASSERT_EQ(nsts::integrate_const(radau, xr, T, h_ref, ref).status, step_status::success);
  for (const double tol : {1e-8, 1e-10, 1e-12}) {
    event_driven_parameters ep;
    ep.rtol = tol;
    ep.atol = tol;
    ep.rest_heuristic = heuristic;
    event_driven<Model> s(model, ep);
    auto x = x0;
    nsts::trajectory<N> out;
    ASSERT_EQ(nsts::integrate_event_driven(s, x, T, h_out, out).status, step_status::success);
    double d = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      d = std::max(d, (out.positions()[i] - ref.positions()[16 * i]).cwiseAbs().maxCoeff());
    }
    std::printf("[%s, rtol = atol = %.0e] max |q - q_radau| = %.2e\n", scene, tol, d);
    EXPECT_LE(d, 1000.0 * tol) << scene << ", tol " << tol;
  }
}

TEST(EventDrivenScenes, ConvergesToTheRadauReferenceOfTheOrderTests) {
  expect_converges_to_the_radau_reference("double pendulum", scenes::make_double_pendulum_wall(),
                                          scenes::double_pendulum_wall_initial_state(), 2.0,
                                          false);
  const scenes::ball_column_parameters p;
  expect_converges_to_the_radau_reference("column", scenes::make_ball_column<5>(p),
                                          scenes::ball_column_initial_state<5>(p), 3.0, true);
}

// The block rocks on one corner, then the other, and rests flat with m g / 2 per corner.
TEST(EventDrivenScenes, BlockStopsAtAnAccumulationOrRestsWithTheHeuristic) {
  const scenes::rocking_block_parameters p;
  expect_accumulation_or_rest("block", scenes::make_rocking_block(p),
                              scenes::rocking_block_initial_state(p), 2.0,
                              scenes::rocking_block_rest_multipliers(p));
}

// One impact at a time: no accumulation, both variants reach T through the three impacts.
TEST(EventDrivenScenes, PendulumReachesTheEndThroughItsImpacts) {
  const scenes::double_pendulum_wall_parameters p;
  const auto model = scenes::make_double_pendulum_wall(p);
  for (const bool heuristic : {false, true}) {
    const run_result o =
        run(model, scenes::double_pendulum_wall_initial_state(p), 2.0, heuristic,
            Eigen::VectorXd());
    report("double pendulum", heuristic, o);
    ASSERT_EQ(o.r.status, step_status::success) << heuristic;
    EXPECT_EQ(o.t, 2.0);
    EXPECT_EQ(o.events, 3) << heuristic;
  }
}

}  // namespace
