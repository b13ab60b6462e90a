// nonsmooth_step, the one nonsmooth step of every stepper, checked as a user of its header would
// use it: against the impact law, the θ-method's own residual, the exact multipliers of a
// resting column, and Moreau–Jean's steps (which are built on it).

#include <gtest/gtest.h>

#include <cmath>
#include <nsts/integrators/nonsmooth_step.hpp>
#include <nsts/nsts.hpp>
#include <nsts/scenes/ball_column.hpp>
#include <nsts/scenes/double_pendulum_wall.hpp>
#include <nsts_test_support.hpp>

namespace {

using nsts::step_status;
using nsts_test::expect_invalid;

TEST(NonsmoothStep, ZeroStepIsTheImpactLawAlone) {
  // The ball at the ground moving in at −2, ρ = ½: v⁺ = −ρv⁻ = 1, q unchanged, no force
  // evaluated, one LCP.
  nsts::scenes::bouncing_ball_parameters bp;
  bp.rho = 0.5;
  const auto model = nsts::scenes::make_bouncing_ball(bp);
  nsts::nonsmooth_step<nsts::scenes::bouncing_ball_model, nsts::scalar_lcp> step(model);
  const nsts::state<1> xa{0.25, nsts::vector<1>(0.0), nsts::vector<1>(-2.0)};
  const Eigen::Array<bool, 1, 1> active(true);
  const nsts::vector<1> e(0.5 * -2.0);  // ρ∘U_a
  nsts::state<1> xb = xa;
  nsts::vector<1> P(0.0);
  nsts::step_result r;
  step.step(xa, 0.0, active, e, xb, P, r);
  ASSERT_EQ(r.status, step_status::success);
  EXPECT_EQ(xb.t, 0.25);
  EXPECT_EQ(xb.q(0), 0.0);
  EXPECT_DOUBLE_EQ(xb.v(0), 1.0);
  EXPECT_DOUBLE_EQ(P(0), 3.0);  // m(v⁺ − v⁻), m = 1
  EXPECT_EQ(r.work.force_evaluations, 0);
  EXPECT_EQ(r.work.newton_iterations, 0);
  EXPECT_EQ(r.work.lcp_solves, 1);
  EXPECT_EQ(r.active_contacts, 1);
  expect_invalid([&] { step.step(xa, -1e-3, active, e, xb, P, r); }, "h = -0.001");
  expect_invalid([&] { step.step(xa, NAN, active, e, xb, P, r); }, "h = nan");
}

TEST(NonsmoothStep, NewtonSolvesTheThetaMethodOnThePendulum) {
  // No active contact: the step is the θ-method on m l² v̇ = −m g l sin q. Its residual,
  // computed here from the result, vanishes to the Newton tolerance.
  nsts::scenes::pendulum_wall_parameters pp;
  const auto model = nsts::scenes::make_pendulum_wall(pp);
  for (const double theta : {0.5, 1.0}) {
    nsts::nonsmooth_step_parameters sp;
    sp.theta = theta;
    sp.newton_tolerance = 1e-13;
    nsts::nonsmooth_step<nsts::scenes::pendulum_wall_model, nsts::scalar_lcp> step(model, {}, sp);
    const nsts::state<1> xa{0.0, nsts::vector<1>(0.3), nsts::vector<1>(2.0)};
    const double h = 0.05;
    nsts::state<1> xb = xa;
    nsts::vector<1> P(0.0);
    nsts::step_result r;
    step.step(xa, h, Eigen::Array<bool, 1, 1>(false), nsts::vector<1>(0.0), xb, P, r);
    ASSERT_EQ(r.status, step_status::success);
    const double v_theta = (1 - theta) * xa.v(0) + theta * xb.v(0);
    const double q_theta = xa.q(0) + h * theta * v_theta;
    const double ml2 = pp.m * pp.l * pp.l;
    const double residual = ml2 * (xb.v(0) - xa.v(0)) + h * pp.m * pp.g * pp.l * std::sin(q_theta);
    EXPECT_LT(std::abs(residual), 1e-11) << "theta " << theta;
    EXPECT_DOUBLE_EQ(xb.q(0), xa.q(0) + h * ((1 - theta) * xa.v(0) + theta * xb.v(0)));
    EXPECT_GE(r.work.newton_iterations, 2);  // nonlinear: more than one iteration
    EXPECT_EQ(r.work.lcp_solves, 0);
    EXPECT_EQ(P(0), 0.0);
  }
}

TEST(NonsmoothStep, ClosingLcpGivesTheColumnsStaticMultipliers) {
  // Three balls at rest on each other: the acceleration-level LCP on every contact has the
  // unique solution λ_i = (N − i) m g, and every contact stays closed.
  nsts::scenes::ball_column_parameters cp;
  cp.balls = 3;
  const auto model = nsts::scenes::make_ball_column<3>(cp);
  using model_t = nsts::scenes::ball_column_model<3>;
  nsts::nonsmooth_step<model_t, nsts::enumerative_lcp<3>> step(model);
  const nsts::vector<3> q = nsts::scenes::ball_column_rest_configuration<3>(cp);
  const auto& G = model.constraints().jacobian(q);
  const Eigen::Matrix3d MiG = model.inertia().solve(q, G);
  const Eigen::Matrix3d W = G.transpose() * MiG;
  const nsts::vector<3> F = model.force()(0.0, q, nsts::vector<3>::Zero());
  const nsts::vector<3> a = G.transpose() * model.inertia().solve(q, F);
  const Eigen::Array<bool, 3, 1> candidate(true, true, true);
  nsts::vector<3> z = nsts::vector<3>::Zero(), scale;
  nsts::work_counters work;
  ASSERT_TRUE(step.closing_lcp(W, a, candidate, z, scale, work));
  const nsts::vector<3> exact = nsts::scenes::ball_column_static_multipliers<3>(cp);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(z(k), exact(k), 1e-12 * exact(0)) << k;
    EXPECT_GE(scale(k), std::abs(a(k))) << k;
  }
  Eigen::Array<bool, 3, 1> closed;
  step.keep_closing(candidate, z, scale, W, closed);
  EXPECT_TRUE(closed.all());
  // A candidate whose multiplier is zero (an upper ball lifted off: not a candidate) is not
  // closed, and a contact that is no candidate never is.
  const Eigen::Array<bool, 3, 1> lower_only(true, false, false);
  nsts::vector<3> z1 = nsts::vector<3>::Zero();
  ASSERT_TRUE(step.closing_lcp(W, a, lower_only, z1, scale, work));
  EXPECT_NEAR(z1(0), cp.m * cp.g, 1e-12);  // the lowest ball alone rests on the ground
  step.keep_closing(lower_only, z1, scale, W, closed);
  EXPECT_TRUE(closed(0));
  EXPECT_FALSE(closed(1));
  EXPECT_FALSE(closed(2));
}

TEST(NonsmoothStep, IsMoreauJeansStepOnANonlinearModel) {
  // The double pendulum against the wall, 400 steps: the component driven with Moreau–Jean's
  // active set (γ-prediction) and e = ρ∘U_k, warm-started with the previous impulses,
  // reproduces moreau_jean's states bit for bit, impacts included.
  using model_t = nsts::scenes::double_pendulum_wall_model;
  const auto model = nsts::scenes::make_double_pendulum_wall();
  nsts::moreau_jean<model_t> mj(model);
  nsts::nonsmooth_step_parameters sp;
  sp.theta = mj.parameters().theta;
  sp.newton_tolerance = mj.parameters().newton_tolerance;
  sp.newton_max_iterations = mj.parameters().newton_max_iterations;
  nsts::nonsmooth_step<model_t, nsts::default_lcp_backend_t<model_t>> step(model, {}, sp);
  nsts::state<2> x = nsts::scenes::double_pendulum_wall_initial_state();
  nsts::state<2> y = x;
  nsts::vector<1> P = nsts::vector<1>::Zero();
  const double h = 2e-3;
  int impacts = 0;
  for (int k = 0; k < 400; ++k) {
    const auto& c = model.constraints();
    const nsts::vector<1> U = c.jacobian(y.q).transpose() * y.v;
    const nsts::vector<1> gbar = c.gap(y.q) + (h * mj.parameters().gamma) * U;
    const Eigen::Array<bool, 1, 1> active = gbar.array() <= 0.0;
    const nsts::vector<1> e = model.impact_law().restitution().cwiseProduct(U);
    nsts::state<2> next = y;
    nsts::step_result r;
    step.step(y, h, active, e, next, P, r);
    ASSERT_EQ(r.status, step_status::success) << k;
    y = next;
    ASSERT_TRUE(mj.step(x, h).ok()) << k;
    ASSERT_EQ(x.q, y.q) << k;
    ASSERT_EQ(x.v, y.v) << k;
    ASSERT_EQ(P, mj.impulse()) << k;
    if (P(0) > 0.0) ++impacts;
  }
  EXPECT_GE(impacts, 1);
}

TEST(NonsmoothStep, BadParametersAreNamed) {
  const auto model = nsts::scenes::make_bouncing_ball();
  using step_t = nsts::nonsmooth_step<nsts::scenes::bouncing_ball_model, nsts::scalar_lcp>;
  const auto with = [&](auto set) {
    return [&, set] {
      nsts::nonsmooth_step_parameters p;
      set(p);
      step_t s(model, {}, p);
    };
  };
  expect_invalid(with([](auto& p) { p.theta = 1.5; }), "theta = 1.5");
  expect_invalid(with([](auto& p) { p.newton_tolerance = 0.0; }), "newton_tolerance = 0");
  expect_invalid(with([](auto& p) { p.newton_max_iterations = 0; }), "newton_max_iterations = 0");
}

}  // namespace
