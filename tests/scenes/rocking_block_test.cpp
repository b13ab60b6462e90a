// Tests of nsts::scenes::rocking_block: the corner gaps against the rotated corners computed
// here, check_model, Housner's parameters against an angular-momentum balance done here, and
// Moreau–Jean runs: x(t) = x0 + vx0 t (no horizontal force), and rest flat with m g / 2 per
// corner.

#include "nsts/scenes/rocking_block.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/model/check_model.hpp"
#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace {

using nsts::vector;
using nsts::scenes::rocking_block_parameters;
using block_stepper = nsts::moreau_jean<nsts::scenes::rocking_block_model>;

// World coordinates of the body point (bx, by) of the block at q = (x, y, φ): rotation by φ.
Eigen::Vector2d block_point(const vector<3>& q, double bx, double by) {
  const Eigen::Rotation2Dd R(q(2));
  return Eigen::Vector2d(q(0), q(1)) + R * Eigen::Vector2d(bx, by);
}

TEST(RockingBlock, CornerGapsAreTheHeightsOfTheRotatedCorners) {
  rocking_block_parameters p;
  p.a = 0.3;
  p.b = 0.7;
  const auto model = nsts::scenes::make_rocking_block(p);
  for (const double phi : {-0.4, -0.1, 0.0, 0.05, 0.3, 1.2}) {
    const vector<3> q(0.25, 0.9, phi);
    const vector<2> g = model.constraints().gap(q);
    EXPECT_NEAR(g(0), block_point(q, +p.a, -p.b).y(), 1e-15) << phi;
    EXPECT_NEAR(g(1), block_point(q, -p.a, -p.b).y(), 1e-15) << phi;
    // G: the x-row is exactly 0 (frictionless corners push vertically only).
    const nsts::matrix<3, 2> G = model.constraints().jacobian(q);
    EXPECT_EQ(G(0, 0), 0.0);
    EXPECT_EQ(G(0, 1), 0.0);
    EXPECT_EQ(G(1, 0), 1.0);
    EXPECT_EQ(G(1, 1), 1.0);
    // ∂(corner height)/∂φ: the x-offset of the corner from the centre, by hand.
    EXPECT_NEAR(G(2, 0), block_point(q, +p.a, -p.b).x() - q(0), 1e-15);
    EXPECT_NEAR(G(2, 1), block_point(q, -p.a, -p.b).x() - q(0), 1e-15);
  }
  // φ > 0 lifts the + corner.
  const vector<2> g = model.constraints().gap(vector<3>(0.0, p.b, 0.2));
  EXPECT_GT(g(0), g(1));
  // Mass diag(m, m, m(a² + b²)/3) and gravity.
  const vector<3> q(0.0, 1.0, 0.0);
  nsts::matrix<3, 3> M = nsts::matrix<3, 3>::Zero();
  M.diagonal() << 1.0, 1.0, (0.09 + 0.49) / 3.0;
  EXPECT_LT((model.inertia().mass(q) - M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(model.force()(0.0, q, q), vector<3>(0.0, -9.81, 0.0));
}

TEST(RockingBlock, CheckModelPassesAtSeveralStates) {
  const rocking_block_parameters p;
  const auto model = nsts::scenes::make_rocking_block(p);
  const nsts::state<3> states[] = {
      nsts::scenes::rocking_block_initial_state(p),
      {0.0, vector<3>(0.1, 0.6, 0.3), vector<3>(0.2, -1.0, 0.5)},
      {1.0, vector<3>(-2.0, 0.5, 0.0), vector<3>(0.0, 0.0, 0.0)},
      {0.0, vector<3>(0.0, 0.4, -1.1), vector<3>(1.0, 2.0, -3.0)}};
  for (const auto& x : states) {
    const auto r = nsts::check_model(model, x);
    EXPECT_TRUE(r.passed()) << r.message;
    EXPECT_TRUE(r.constraints_jacobian.checked);
    EXPECT_LT(r.constraints_jacobian.max_relative_error, 1e-9);
  }
}

TEST(RockingBlock, InitialStateTouchesOnTheLowerCorner) {
  rocking_block_parameters p;
  const auto model = nsts::scenes::make_rocking_block(p);
  const auto x = nsts::scenes::rocking_block_initial_state(p);
  EXPECT_EQ(x.q(2), 0.1);
  EXPECT_EQ(x.v, vector<3>::Zero());
  const vector<2> g = model.constraints().gap(x.q);
  EXPECT_NEAR(g(1), 0.0, 1e-15);                                  // − corner touches
  EXPECT_NEAR(g(0), 2.0 * p.a * std::sin(p.phi0), 1e-15);         // + corner above
  p.phi0 = -0.2;
  p.lift = 0.05;
  const vector<2> g2 = model.constraints().gap(nsts::scenes::rocking_block_initial_state(p).q);
  EXPECT_NEAR(g2(0), 0.05, 1e-15);
  EXPECT_NEAR(g2(1), 0.05 + 2.0 * p.a * std::sin(0.2), 1e-15);
  // Energy: by hand and the model's energy().
  p = {};
  p.vx0 = 0.3;
  p.vy0 = -0.2;
  p.omega0 = 1.5;
  const auto x3 = nsts::scenes::rocking_block_initial_state(p);
  const double I = (0.04 + 0.25) / 3.0;
  const double e = 0.5 * (0.09 + 0.04) + 0.5 * I * 2.25 + 9.81 * x3.q(1);
  EXPECT_NEAR(nsts::scenes::rocking_block_energy(p, x3), e, 1e-14);
  EXPECT_NEAR(model.energy(x3.q, x3.v), e, 1e-14);
}

TEST(RockingBlock, RejectsBadParametersNamingThem) {
  const auto make = [](const rocking_block_parameters& p) {
    return [p] { static_cast<void>(nsts::scenes::make_rocking_block(p)); };
  };
  rocking_block_parameters p;
  p.a = 0.0;
  nsts_test::expect_invalid(make(p), "a = 0");
  p = {};
  p.b = -1.0;
  nsts_test::expect_invalid(make(p), "b = -1");
  p = {};
  p.m = nsts_test::inf;
  nsts_test::expect_invalid(make(p), "m = inf");
  p = {};
  p.g = 0.0;
  nsts_test::expect_invalid(make(p), "g = 0");
  p = {};
  p.rho_plus = 2.0;
  nsts_test::expect_invalid(make(p), "rho_plus = 2");
  p = {};
  p.rho_minus = -0.5;
  nsts_test::expect_invalid(make(p), "rho_minus = -0.5");
  p = {};
  p.phi0 = 1.6;
  nsts_test::expect_invalid([p] { nsts::scenes::rocking_block_initial_state(p); }, "phi0 = 1.6");
  p = {};
  p.lift = -0.1;
  nsts_test::expect_invalid([p] { nsts::scenes::rocking_block_initial_state(p); }, "lift = -0.1");
  p = {};
  p.omega0 = nsts_test::nan;
  nsts_test::expect_invalid([p] { nsts::scenes::rocking_block_initial_state(p); }, "omega0 = nan");
}

// Housner's ω⁺/ω⁻ = 1 − (3/2) sin² α against the angular momentum about the new corner,
// computed here from the geometry: before the impact the block turns about O = (−a, −b) (body
// frame) at ω; the momentum about O' = (+a, −b) is I ω + m (r_G − r_O') × v_G with
// v_G = ω × (r_G − r_O); after it, I_O' ω⁺ = (I + m R²) ω⁺.
TEST(RockingBlock, HousnerParametersMatchAnAngularMomentumBalance) {
  rocking_block_parameters p;
  p.a = 0.15;
  p.b = 0.6;
  p.m = 2.5;
  const auto h = nsts::scenes::rocking_block_housner(p);
  EXPECT_NEAR(h.alpha, std::atan2(0.15, 0.6), 1e-15);
  EXPECT_NEAR(h.R, std::sqrt(0.15 * 0.15 + 0.36), 1e-15);
  const double I = nsts::scenes::rocking_block_inertia(p);
  EXPECT_NEAR(I, 2.5 * (0.0225 + 0.36) / 3.0, 1e-15);
  const double I_O = I + p.m * h.R * h.R;
  EXPECT_NEAR(h.p, std::sqrt(p.m * p.g * h.R / I_O), 1e-13);
  const double omega = -1.0;
  const Eigen::Vector2d rG(0.0, 0.0), rO(-p.a, -p.b), rO2(p.a, -p.b);
  const Eigen::Vector2d d = rG - rO;
  const Eigen::Vector2d vG(-omega * d.y(), omega * d.x());
  const Eigen::Vector2d e = rG - rO2;
  const double L = I * omega + p.m * (e.x() * vG.y() - e.y() * vG.x());
  const double omega_plus = L / I_O;
  EXPECT_NEAR(h.velocity_ratio, omega_plus / omega, 1e-14);
  EXPECT_NEAR(h.energy_ratio, std::pow(omega_plus / omega, 2), 1e-14);
  // Defaults: a = 0.2, b = 0.5.
  const auto hd = nsts::scenes::rocking_block_housner();
  const double s2 = 0.04 / 0.29;  // sin² α = a²/R²
  EXPECT_NEAR(hd.velocity_ratio, 1.0 - 1.5 * s2, 1e-15);
}

struct block_run {
  nsts::state<3> x;
  vector<2> lambda;  // impulse / h of the last step
  double max_x_error = 0.0;
  double worst_vx_change = 0.0;
  double min_gap = 0.0;
  double rest_time = -1.0;
  long newton_iterations = 0;
  bool ok = true;
};

block_run run_block(const rocking_block_parameters& p, double theta, double h, long steps) {
  block_stepper stepper(nsts::scenes::make_rocking_block(p), {theta, 0.5});
  block_run run;
  nsts::state<3> x = nsts::scenes::rocking_block_initial_state(p);
  const double x0 = x.q(0), vx0 = x.v(0);
  for (long k = 0; k < steps; ++k) {
    const auto r = stepper.step(x, h);
    if (!r.ok()) {
      run.ok = false;
      break;
    }
    run.newton_iterations += r.work.newton_iterations;
    run.max_x_error = std::max(run.max_x_error, std::abs(x.q(0) - (x0 + vx0 * x.t)));
    run.worst_vx_change = std::max(run.worst_vx_change, std::abs(x.v(0) - vx0));
    run.min_gap = std::min(run.min_gap, stepper.model().constraints().gap(x.q).minCoeff());
    const bool at_rest = std::abs(x.v(1)) + std::abs(x.v(2)) < 1e-12;
    if (!at_rest) {
      run.rest_time = -1.0;
    } else if (run.rest_time < 0.0) {
      run.rest_time = x.t;
    }
  }
  run.x = x;
  run.lambda = stepper.impulse() / h;
  return run;
}

// No horizontal force (G's x-row is 0, gravity vertical, M diagonal): ẋ is kept exactly and
// x(t) = x0 + vx0 t to round-off, through every impact.
TEST(RockingBlock, HorizontalMotionIsUniform) {
  rocking_block_parameters p;
  p.x0 = 0.7;
  p.vx0 = 0.3;
  p.omega0 = -0.5;
  const block_run run = run_block(p, 0.5, 1e-3, 1500);
  ASSERT_TRUE(run.ok);
  std::printf("[rocking block] |x - (x0 + vx0 t)| <= %.3e, |vx - vx0| <= %.3e\n", run.max_x_error,
              run.worst_vx_change);
  EXPECT_EQ(run.worst_vx_change, 0.0);
  EXPECT_LT(run.max_x_error, 1e-13);
}

// Released tilted on one corner (the defaults), ρ = 1/2: rests flat with m g / 2 per corner.
// Run with θ = 1/2 and θ = 1 (one stepper type). At rest the step solves
// P = h·(equilibrium multipliers at q_{k+θ} = q_k), so λ = P/h is compared with the exact
// balance at the configuration reached (to 1e-8), and with m g / 2 within the O(|φ|) that the
// scheme's O(h) penetration leaves.
TEST(RockingBlock, ComesToRestFlatWithHalfTheWeightPerCorner) {
  const rocking_block_parameters p;
  const double h = 1e-3;
  for (const double theta : {0.5, 1.0}) {
    const block_run run = run_block(p, theta, h, 3000);
    ASSERT_TRUE(run.ok) << theta;
    const vector<3>& q = run.x.q;
    // Exact balance at q: λ_+ + λ_− = m g and G's φ-row moments: λ_+ G_φ+ + λ_− G_φ− = 0.
    const double gp = p.a * std::cos(q(2)) + p.b * std::sin(q(2));
    const double gm = -p.a * std::cos(q(2)) + p.b * std::sin(q(2));
    const double weight = p.m * p.g;
    const vector<2> balance(-weight * gm / (gp - gm), weight * gp / (gp - gm));
    const vector<2> flat = nsts::scenes::rocking_block_rest_multipliers(p);
    const double balance_error = (run.lambda - balance).cwiseAbs().maxCoeff() / weight;
    const double flat_error = (run.lambda - flat).cwiseAbs().maxCoeff() / weight;
    std::printf("[rocking block theta=%.1f] rest from t = %.3f, phi = %.3e, y - b = %.3e, "
                "min gap %.3e, lambda = (%.9f, %.9f), vs balance %.3e, vs mg/2 %.3e, "
                "%ld Newton iterations\n",
                theta, run.rest_time, q(2), q(1) - p.b, run.min_gap, run.lambda(0),
                run.lambda(1), balance_error, flat_error, run.newton_iterations);
    EXPECT_GT(run.rest_time, 0.0) << theta;
    const vector<3> flat_q = nsts::scenes::rocking_block_rest_configuration(p, run.x.t);
    EXPECT_LT((q - flat_q).cwiseAbs().maxCoeff(), 2.0 * h) << theta;  // x: x0 = vx0 = 0 here
    EXPECT_LT(balance_error, 1e-8) << theta;
    EXPECT_LT(flat_error, 2.0 * p.b / p.a * std::abs(q(2)) + 1e-8) << theta;
  }
}

}  // namespace
