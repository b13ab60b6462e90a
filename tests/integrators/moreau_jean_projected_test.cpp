// Moreau–Jean with position projection (19): the constraint holds at every step, v is not
// touched, the projection is the kinetic-metric LCP — and where the scheme breaks: after the
// ball's accumulation it never comes to rest (the projection lifts q without removing the
// velocity the next step then bounces with), leaving a parasitic bouncing whose energy scales
// like h², large at large h, where plain Moreau–Jean rests on the ground.

#include <gtest/gtest.h>

#include "test_scenes.hpp"

#include <cmath>
#include <nsts/nsts.hpp>
#include <vector>

namespace {

using nsts::matrix;
using nsts::state;
using nsts::vector;

TEST(MoreauJeanProjected, GapNeverNegativeOnTheAcademicScenes) {
  for (double theta : {0.5, 1.0}) {
    for (double h : {1.0 / 8, 1.0 / 64, 1.0 / 1024}) {
      for (double f : {-2.0, 0.0, -1.0}) {
        nsts::scenes::linear_oscillator_parameters p;  // f = -2, k = 0: the ball
        p.f = f;
        p.k = f == -2.0 ? 0.0 : 1.0;
        const auto model = nsts::scenes::make_linear_oscillator(p);
        nsts::moreau_jean_projected<nsts::scenes::linear_oscillator_model> proj(model,
                                                                               {theta, 0.5});
        nsts::moreau_jean<nsts::scenes::linear_oscillator_model> plain(model, {theta, 0.5});
        state<1> x = nsts::scenes::linear_oscillator_initial_state(p), y = x;
        double gmin = 1.0, gmin_plain = 1.0;
        while (x.t < 5.0 - 1e-12) {
          ASSERT_TRUE(proj.step(x, h).ok());
          ASSERT_TRUE(plain.step(y, h).ok());
          gmin = std::min(gmin, x.q(0));
          gmin_plain = std::min(gmin_plain, y.q(0));
        }
        EXPECT_GE(gmin, -1e-12) << "theta " << theta << " h " << h << " f " << f;
        // plain Moreau–Jean penetrates under a load (the unloaded oscillator may not)
        if (f != 0.0) {
          EXPECT_LT(gmin_plain, -1e-2 * h * h);
        }
      }
    }
  }
}

// A run that starts penetrated (include/nsts/integrators/README.md, "Starting penetrated"):
// the first step projects onto g ≥ 0; the velocity is Moreau–Jean's (v1 = −ρ v0 moving in).
TEST(MoreauJeanProjected, PenetratedStartIsProjectedOnTheFirstStep) {
  const double h = 1e-3, q0 = -0.01;
  using ball = nsts::scenes::bouncing_ball_model;
  for (const double v0 : {0.0, -1.0}) {
    SCOPED_TRACE(v0);
    nsts::moreau_jean_projected<ball> st(nsts::scenes::make_bouncing_ball());
    state<1> x{0.0, vector<1>(q0), vector<1>(v0)};
    ASSERT_TRUE(st.step(x, h).ok());
    EXPECT_EQ(x.q(0), 0.0);
    EXPECT_EQ(x.v(0), v0 == 0.0 ? 0.0 : 0.5);
  }
}

TEST(MoreauJeanProjected, StepEqualsPlainStepThenKineticProjection) {
  // One step from the same state: same v; q = q̃ + M⁻¹Gτ with τ from 0 ≤ g ⊥ τ ≥ 0, which for
  // one contact g = q is q = max(q̃, 0). γ = 0: the contact is not forecast, the step
  // penetrates.
  const auto model = nsts::scenes::make_bouncing_ball();
  nsts::moreau_jean_projected<nsts::scenes::bouncing_ball_model> proj(model, {1.0, 0.0});
  nsts::moreau_jean<nsts::scenes::bouncing_ball_model> plain(model, {1.0, 0.0});
  state<1> x{0.0, vector<1>(0.01), vector<1>(-1.5)}, y = x;
  ASSERT_TRUE(proj.step(x, 0.05).ok());
  ASSERT_TRUE(plain.step(y, 0.05).ok());
  ASSERT_LT(y.q(0), 0.0);  // the plain step penetrates
  EXPECT_EQ(x.v(0), y.v(0));
  EXPECT_EQ(x.q(0), 0.0);
  EXPECT_NEAR(proj.projection_multiplier()(0), -y.q(0), 1e-16);  // M = 1, G = 1
}

TEST(MoreauJeanProjected, CoupledContactsProjectInTheKineticMetric) {
  // A rod (height y, angle phi) on two supports g = y ∓ phi, M = diag(2, 0.5): the projection
  // solves 0 ≤ g(q̃) + HᵀM⁻¹H τ ⊥ τ ≥ 0; check it independently with the residual.
  const matrix<2, 2> M = nsts_test::rod_mass(), H = nsts_test::rod_normals();
  const auto model = nsts_test::make_rod(vector<2>(-9.81, 0.0), vector<2>(0.0, 0.0));
  nsts::moreau_jean_projected<nsts_test::rod_model> proj(model, {0.5, 0.5});
  nsts::moreau_jean<nsts_test::rod_model> plain(model, {0.5, 0.5});
  state<2> x{0.0, vector<2>(0.02, 0.015), vector<2>(-2.0, 1.0)}, y = x;
  ASSERT_TRUE(proj.step(x, 0.05).ok());
  ASSERT_TRUE(plain.step(y, 0.05).ok());
  const vector<2> g = H.transpose() * x.q;
  const vector<2> tau = proj.projection_multiplier();
  EXPECT_GE(g.minCoeff(), -1e-12);
  EXPECT_GE(tau.minCoeff(), 0.0);
  EXPECT_LT(std::abs(g.dot(tau)), 1e-12);
  EXPECT_LT((x.q - (y.q + M.inverse() * H * tau)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(x.v, y.v);
}

TEST(MoreauJeanProjected, NonlinearGapIsProjectedIteratively) {
  const nsts::scenes::pendulum_wall_parameters p;
  nsts::moreau_jean_projected<nsts::scenes::pendulum_wall_model> proj(
      nsts::scenes::make_pendulum_wall(p), {1.0, 0.5});
  auto x = nsts::scenes::pendulum_wall_initial_state(p);
  const auto res = nsts::integrate_const(proj, x, 3.0, 1.0 / 32, [&](const state<1>& s) {
    EXPECT_GE(p.d - p.l * std::sin(s.q(0)), -1e-12) << "t = " << s.t;
  });
  EXPECT_TRUE(res.ok());
  EXPECT_GT(res.work.lcp_solves, 0);
}

TEST(MoreauJeanProjected, NeverComesToRestAfterTheAccumulation) {
  // Ball (paper's data), T = 20: plain Moreau–Jean ends at rest (energy ≤ 0: on or slightly
  // below the ground, v = 0); the projected variant keeps bouncing with an energy ∝ h².
  std::vector<double> hs, energies;
  for (double h : {1.0 / 4, 1.0 / 8, 1.0 / 16, 1.0 / 32}) {
    const auto model = nsts::scenes::make_bouncing_ball();
    nsts::moreau_jean_projected<nsts::scenes::bouncing_ball_model> proj(model, {0.5, 0.5});
    nsts::moreau_jean<nsts::scenes::bouncing_ball_model> plain(model, {0.5, 0.5});
    state<1> x = nsts::scenes::bouncing_ball_initial_state(), y = x;
    double late_max = 0.0;
    nsts::integrate_const(proj, x, 20.0, h, [&](const state<1>& s) {
      if (s.t >= 10.0) late_max = std::max(late_max, model.energy(s.q, s.v));
    });
    nsts::integrate_const(plain, y, 20.0, h);
    EXPECT_LE(model.energy(y.q, y.v), 1e-15) << "plain, h = " << h;
    EXPECT_GT(late_max, 0.1 * h * h) << "projected, h = " << h;
    hs.push_back(h);
    energies.push_back(late_max);
  }
  const double order = nsts::fit_order(hs, energies).order;
  EXPECT_GT(order, 1.5);
  EXPECT_LT(order, 2.5);
  EXPECT_GT(energies.front(), 0.02);  // h = 1/4: over 1% of the initial energy 2, for ever
}

}  // namespace
