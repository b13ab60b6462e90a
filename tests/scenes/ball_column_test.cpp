// Tests of nsts::scenes::ball_column: the model against hand-written matrices, check_model, the
// static multipliers against the equilibrium H λ = m g 1, and Moreau–Jean runs: energy
// conservation for ρ = 1 through impacts, rest with the exact multipliers for ρ = 1/2, and the
// discrete momentum balance of every step.

#include "nsts/scenes/ball_column.hpp"

#include <gtest/gtest.h>

#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/model/check_model.hpp"
#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using nsts::scenes::ball_column_parameters;
using nsts_test::expect_invalid;

constexpr int column_balls = 5;
using column5_model = nsts::scenes::ball_column_model<column_balls>;
using column5_stepper = nsts::moreau_jean<column5_model>;
using column_state = nsts::state<column_balls>;

ball_column_parameters column_parameters(long balls, double rho) {
  ball_column_parameters p;
  p.balls = balls;
  p.rho = rho;
  return p;
}

TEST(BallColumn, ModelMatchesHandWrittenMatrices) {
  ball_column_parameters p = column_parameters(3, 0.5);
  p.r = 0.2;
  p.m = 2.0;
  p.g = 10.0;
  p.rho_per_contact = {0.1, 0.2, 0.3};
  const auto model = nsts::scenes::make_ball_column<nsts::dynamic>(p);
  ASSERT_EQ(model.dofs(), 3);
  ASSERT_EQ(model.contacts(), 3);
  Eigen::MatrixXd M_expected = 2.0 * Eigen::MatrixXd::Identity(3, 3);
  Eigen::VectorXd q(3), v = Eigen::VectorXd::Zero(3);
  q << 0.5, 1.0, 1.2;
  EXPECT_EQ(model.inertia().mass(q), M_expected);
  Eigen::VectorXd f_expected = Eigen::VectorXd::Constant(3, -20.0);
  EXPECT_EQ(model.force()(0.0, q, v), f_expected);
  Eigen::MatrixXd H_expected(3, 3);
  H_expected << 1, -1, 0,  //
      0, 1, -1,            //
      0, 0, 1;
  EXPECT_EQ(model.constraints().jacobian(q), H_expected);
  // g_0 = q_0 − r, g_1 = q_1 − q_0 − 2r, g_2 = q_2 − q_1 − 2r.
  const Eigen::VectorXd gaps = model.constraints().gap(q);
  EXPECT_NEAR(gaps(0), 0.3, 1e-15);
  EXPECT_NEAR(gaps(1), 0.1, 1e-15);
  EXPECT_NEAR(gaps(2), -0.2, 1e-15);
  const Eigen::Vector3d rho(0.1, 0.2, 0.3);
  EXPECT_EQ(Eigen::Vector3d(model.impact_law().restitution()), rho);

  // The fixed-size model is the same.
  const auto fixed = nsts::scenes::make_ball_column<3>(p);
  const nsts::vector<3> q3(0.5, 1.0, 1.2);
  EXPECT_EQ(Eigen::MatrixXd(fixed.constraints().jacobian(q3)), H_expected);
  EXPECT_EQ(Eigen::VectorXd(fixed.constraints().gap(q3)), gaps);
}

TEST(BallColumn, CheckModelPassesAtSeveralStates) {
  const ball_column_parameters p = column_parameters(column_balls, 0.5);
  const auto fixed = nsts::scenes::make_ball_column<column_balls>(p);
  const auto dyn = nsts::scenes::make_ball_column<nsts::dynamic>(p);
  const column_state x0 = nsts::scenes::ball_column_initial_state<column_balls>(p);
  column_state moving = x0;
  moving.v << -1.0, 0.5, 2.0, -3.0, 0.25;
  column_state rest = x0;
  rest.q = nsts::scenes::ball_column_rest_configuration<column_balls>(p);
  for (const column_state& x : {x0, moving, rest}) {
    const auto r = nsts::check_model(fixed, x);
    EXPECT_TRUE(r.passed()) << r.message;
    const nsts::state<nsts::dynamic> xd{x.t, x.q, x.v};
    const auto rd = nsts::check_model(dyn, xd);
    EXPECT_TRUE(rd.passed()) << rd.message;
  }
}

TEST(BallColumn, InitialStateRestConfigurationAndEnergy) {
  ball_column_parameters p = column_parameters(4, 0.5);
  p.ground_gap = 0.3;
  p.gap = 0.07;
  p.v0 = {1.0, -2.0, 0.0, 0.5};
  const auto x = nsts::scenes::ball_column_initial_state<nsts::dynamic>(p);
  ASSERT_EQ(x.q.size(), 4);
  // q_0 = r + ground_gap; each next centre 2r + gap higher.
  const double expected[4] = {0.4, 0.67, 0.94, 1.21};
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_NEAR(x.q(i), expected[i], 1e-15);
    EXPECT_EQ(x.v(i), p.v0[static_cast<std::size_t>(i)]);
  }
  const auto model = nsts::scenes::make_ball_column<nsts::dynamic>(p);
  const Eigen::VectorXd g0 = model.constraints().gap(x.q);
  EXPECT_NEAR(g0(0), 0.3, 1e-15);
  for (Eigen::Index i = 1; i < 4; ++i) EXPECT_NEAR(g0(i), 0.07, 1e-15);

  // The rest configuration closes every gap exactly.
  const Eigen::VectorXd qr = nsts::scenes::ball_column_rest_configuration<nsts::dynamic>(p);
  EXPECT_LT(model.constraints().gap(qr).lpNorm<Eigen::Infinity>(), 1e-15);

  // Energy: Σ ½ m v² + m g q by hand, and the model's own energy().
  double e = 0.0;
  for (int i = 0; i < 4; ++i) e += 0.5 * p.v0[static_cast<std::size_t>(i)] *
                                       p.v0[static_cast<std::size_t>(i)] + 9.81 * expected[i];
  EXPECT_NEAR(nsts::scenes::ball_column_energy(p, x), e, 1e-13);
  EXPECT_NEAR(model.energy(x.q, x.v), e, 1e-13);

  // Default: at rest, gaps 0.05.
  const auto xd = nsts::scenes::ball_column_initial_state<column_balls>();
  EXPECT_EQ(xd.v, nsts::vector<column_balls>::Zero());
  EXPECT_NEAR(xd.q(0), 0.15, 1e-15);
  EXPECT_NEAR(xd.q(4), 0.15 + 4 * 0.25, 1e-14);
}

TEST(BallColumn, StaticMultipliersBalanceTheWeights) {
  ball_column_parameters p = column_parameters(6, 0.5);
  p.m = 0.3;
  p.g = 9.0;
  const Eigen::VectorXd lambda = nsts::scenes::ball_column_static_multipliers<nsts::dynamic>(p);
  ASSERT_EQ(lambda.size(), 6);
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_NEAR(lambda(i), static_cast<double>(6 - i) * 2.7, 1e-13);
  }
  // Equilibrium at rest: force + H λ = 0 (H invertible, so λ is the only one).
  const auto model = nsts::scenes::make_ball_column<nsts::dynamic>(p);
  const Eigen::VectorXd q = nsts::scenes::ball_column_rest_configuration<nsts::dynamic>(p);
  const Eigen::VectorXd residual =
      model.force()(0.0, q, Eigen::VectorXd::Zero(6)) + model.constraints().jacobian(q) * lambda;
  EXPECT_LT(residual.lpNorm<Eigen::Infinity>(), 1e-13);
}

TEST(BallColumn, RejectsBadParametersNamingThem) {
  const auto make = [](const ball_column_parameters& p) {
    return [p] { static_cast<void>(nsts::scenes::make_ball_column<nsts::dynamic>(p)); };
  };
  ball_column_parameters p;
  p.balls = 0;
  expect_invalid(make(p), "balls = 0");
  p = {};
  p.r = 0.0;
  expect_invalid(make(p), "r = 0");
  p = {};
  p.m = -1.0;
  expect_invalid(make(p), "m = -1");
  p = {};
  p.g = -9.81;
  expect_invalid(make(p), "g = -9.81");
  p = {};
  p.rho = 1.5;
  expect_invalid(make(p), "rho = 1.5");
  p = {};
  p.rho_per_contact = {0.5, 0.5};
  expect_invalid(make(p), "rho_per_contact has size 2, expected 5");
  p = {};
  p.rho_per_contact = {0.5, 0.5, -0.1, 0.5, 0.5};
  expect_invalid(make(p), "rho_per_contact[2] = -0.1");
  p = {};
  p.gap = -0.01;
  expect_invalid([p] { nsts::scenes::ball_column_initial_state<nsts::dynamic>(p); },
                 "gap = -0.01");
  p = {};
  p.ground_gap = nsts_test::nan;
  expect_invalid(make(p), "ground_gap = nan");
  p = {};
  p.v0 = {1.0};
  expect_invalid([p] { nsts::scenes::ball_column_initial_state<nsts::dynamic>(p); }, "v0");
  // A fixed size N must equal `balls`.
  p = {};
  p.balls = 4;
  expect_invalid([p] { static_cast<void>(nsts::scenes::make_ball_column<column_balls>(p)); },
                 "balls = 4");
  expect_invalid([p] { nsts::scenes::ball_column_static_multipliers<column_balls>(p); },
                 "balls = 4");
}

// One run of the 5-ball column: every state, and the impulse of every step.
struct column_run {
  std::vector<column_state> states;
  std::vector<nsts::vector<column_balls>> impulses;
  bool ok = true;
};

column_run run_column(const ball_column_parameters& p, double theta, double h, long steps) {
  column5_stepper stepper(nsts::scenes::make_ball_column<column_balls>(p), {theta, 0.5});
  column_run run;
  column_state x = nsts::scenes::ball_column_initial_state<column_balls>(p);
  run.states.reserve(static_cast<std::size_t>(steps + 1));
  run.impulses.reserve(static_cast<std::size_t>(steps));
  run.states.push_back(x);
  for (long k = 0; k < steps; ++k) {
    if (!stepper.step(x, h).ok()) {
      run.ok = false;
      break;
    }
    run.states.push_back(x);
    run.impulses.push_back(stepper.impulse());
  }
  return run;
}

// θ = 1/2, ρ = 1: on a contact step ΔE = Σ P (U_k + U_{k+1})/2 with U_{k+1} = −U_k wherever
// P > 0, and the free flight under constant gravity conserves E exactly: the energy is
// conserved to round-off through every impact.
TEST(BallColumn, ElasticColumnConservesEnergyThroughImpacts) {
  const ball_column_parameters p = column_parameters(column_balls, 1.0);
  const double h = 1e-3;
  const column_run run = run_column(p, 0.5, h, 2000);
  ASSERT_TRUE(run.ok);
  const double e0 = nsts::scenes::ball_column_energy(p, run.states.front());
  double drift = 0.0;
  long contact_steps = 0;
  std::vector<int> contacts_hit(static_cast<std::size_t>(column_balls), 0);
  for (std::size_t k = 0; k < run.impulses.size(); ++k) {
    drift = std::max(drift, std::abs(nsts::scenes::ball_column_energy(p, run.states[k + 1]) - e0));
    if (run.impulses[k].maxCoeff() > 0.0) ++contact_steps;
    for (int i = 0; i < column_balls; ++i) contacts_hit[static_cast<std::size_t>(i)] +=
        run.impulses[k](i) > 0.0 ? 1 : 0;
  }
  std::printf("[ball column rho=1] E0 = %.6f, max |E - E0| = %.3e (relative %.3e), %ld contact "
              "steps\n",
              e0, drift, drift / e0, contact_steps);
  // Every contact takes part (the impacts travel up the column and back).
  for (int i = 0; i < column_balls; ++i) {
    EXPECT_GT(contacts_hit[static_cast<std::size_t>(i)], 0) << i;
  }
  EXPECT_LT(drift, 1e-12 * e0);
}

// ρ = 1/2: the column comes to rest; the impulses per step are then h times the weights above
// each contact, λ_i = (N − i) m g.
TEST(BallColumn, DissipativeColumnRestsWithTheStaticMultipliers) {
  const ball_column_parameters p = column_parameters(column_balls, 0.5);
  const double h = 1e-3;
  const column_run run = run_column(p, 0.5, h, 3000);
  ASSERT_TRUE(run.ok);
  const column_state& last = run.states.back();
  EXPECT_LT(last.v.lpNorm<Eigen::Infinity>(), 1e-12);
  const nsts::vector<column_balls> exact =
      nsts::scenes::ball_column_static_multipliers<column_balls>(p);
  const nsts::vector<column_balls> lambda = run.impulses.back() / h;
  const double error = ((lambda - exact).cwiseQuotient(exact)).lpNorm<Eigen::Infinity>();
  // When did it come to rest (velocities 0 from then on)?
  std::size_t rest_from = run.states.size() - 1;
  while (rest_from > 0 && run.states[rest_from - 1].v.lpNorm<Eigen::Infinity>() < 1e-12) {
    --rest_from;
  }
  const nsts::vector<column_balls> gaps =
      nsts::scenes::make_ball_column<column_balls>(p).constraints().gap(last.q);
  std::printf("[ball column rho=1/2] at rest from t = %.3f; multipliers' relative error %.3e; "
              "gaps at rest min %.3e max %.3e\n",
              run.states[rest_from].t, error, gaps.minCoeff(), gaps.maxCoeff());
  EXPECT_LT(error, 1e-8);
  EXPECT_LT(run.states[rest_from].t, 2.5);
  // At rest every gap is closed (≤ 0: Moreau–Jean keeps the O(h) penetration of the landing).
  EXPECT_LE(gaps.maxCoeff(), 0.0);
  EXPECT_GT(gaps.minCoeff(), -h * 5.0);
}

// Σ_i m (v_{k+1} − v_k)_i = h Σ force + (H P)·1 = h Σ force + P_0: the columns of H of the
// ball–ball contacts sum to 0, so only the ground's impulse changes the total momentum.
TEST(BallColumn, DiscreteMomentumBalanceOfEveryStep) {
  const ball_column_parameters p = column_parameters(column_balls, 0.5);
  const double h = 1e-3;
  const column_run run = run_column(p, 0.5, h, 1500);
  ASSERT_TRUE(run.ok);
  const double weight = column_balls * p.m * p.g;
  double worst = 0.0;
  double ground_impulse = 0.0;
  for (std::size_t k = 0; k < run.impulses.size(); ++k) {
    const double dp = p.m * (run.states[k + 1].v - run.states[k].v).sum();
    const double balance = dp - (-h * weight + run.impulses[k](0));
    worst = std::max(worst, std::abs(balance));
    ground_impulse += run.impulses[k](0);
  }
  std::printf("[ball column momentum] worst |sum m dv - h sum f - P_0| = %.3e over %zu steps\n",
              worst, run.impulses.size());
  // Round-off of the momentum of 5 balls moving at a few m/s.
  EXPECT_LT(worst, 1e-12);
  // Over the whole run the ground's impulse balances the lost momentum and the weight.
  const double total_dp =
      p.m * (run.states.back().v - run.states.front().v).sum();
  EXPECT_NEAR(total_dp, -h * weight * static_cast<double>(run.impulses.size()) + ground_impulse,
              1e-10);
}

// Newton's law on a simultaneous impact is not Newton's cradle: ball 0 moving up at v = 1 hits
// balls 1 and 2, which touch (gap 0 exactly: binary positions), without gravity, ρ = 1. Both
// contacts close together and the LCP (0 ≤ U⁺ + U⁻ ⊥ P ≥ 0 on each) gives, by hand,
// P = (4/3, 2/3) and velocities (−1/3, 2/3, 2/3), energy conserved — not (0, 0, 1).
TEST(BallColumn, NewtonLawOnTouchingBallsIsNotNewtonsCradle) {
  ball_column_parameters p = column_parameters(column_balls, 1.0);
  p.g = 0.0;
  p.r = 0.125;
  column5_stepper stepper(nsts::scenes::make_ball_column<column_balls>(p), {0.5, 0.5});
  column_state x;
  x.q << 1.0, 1.3125, 1.5625, 2.5, 3.5;  // gaps: 0.875, 1/16, 0, 0.6875, 0.75
  x.v << 1.0, 0.0, 0.0, 0.0, 0.0;
  const double h = 1.0 / 1024;
  long steps = 0;
  while (stepper.impulse().maxCoeff() == 0.0 && steps < 200) {
    ASSERT_TRUE(stepper.step(x, h).ok());
    ++steps;
  }
  ASSERT_LT(steps, 200);
  // The impact step: the first whose prediction closes contact 1 (gap 0 exactly after 64 steps).
  EXPECT_EQ(steps, 65);
  const nsts::vector<column_balls> expected_v(-1.0 / 3, 2.0 / 3, 2.0 / 3, 0.0, 0.0);
  EXPECT_LT((x.v - expected_v).lpNorm<Eigen::Infinity>(), 1e-14) << x.v.transpose();
  EXPECT_NEAR(stepper.impulse()(1), 4.0 / 3, 1e-14);
  EXPECT_NEAR(stepper.impulse()(2), 2.0 / 3, 1e-14);
  EXPECT_NEAR(nsts::scenes::ball_column_energy(p, x), 0.5, 1e-14);
  // And it stays so: the pair (1, 2) leaves together.
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(stepper.step(x, h).ok());
  EXPECT_LT((x.v - expected_v).lpNorm<Eigen::Infinity>(), 1e-14) << x.v.transpose();
}

}  // namespace
