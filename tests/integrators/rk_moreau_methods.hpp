// The typed tests every RK–Moreau method must pass, as a type-parameterized suite: the
// implicit and half-explicit tableaux instantiate it in two translation units, so that each
// compiles in reasonable time and memory.

#pragma once

#include "rk_moreau_test_common.hpp"

namespace {

// ---- every method ------------------------------------------------------------------------

template <class T>
class RkMoreauMethod : public ::testing::Test {};
TYPED_TEST_SUITE_P(RkMoreauMethod);

// Away from the wall one step is the RK step of y' = L y, y = (q, v), L = [[0, 1], [−k/m,
// −c/m]] plus the load: y₁ = y₀ + h (bᵀ ⊗ I)(I − h A ⊗ L)⁻¹ (1 ⊗ (L y₀ + f) + h (A c ⊗ 0) …),
// written here for a constant load f: the stage derivatives Y'_i = L(y₀ + h Σ a_ij Y'_j) + f.
TYPED_TEST_P(RkMoreauMethod, FreeStepIsTheRkStepOfTheLinearOde) {
  using Tab = typename TypeParam::tableau;
  constexpr int s = Tab::stages;
  const double m = 2.0, c = 0.3, k = 5.0, f = -1.5, h = 0.1, q0 = 10.0, v0 = 0.7;
  nsts::scenes::linear_oscillator_parameters p;
  p.m = m;
  p.c = c;
  p.k = k;
  p.f = f;
  typename TypeParam::template stepper<oscillator_model> st(
      nsts::scenes::make_linear_oscillator(p));
  Eigen::Matrix2d L;
  L << 0.0, 1.0, -k / m, -c / m;
  const Eigen::Vector2d g(0.0, f / m), y0(q0, v0);
  Eigen::MatrixXd big = Eigen::MatrixXd::Identity(2 * s, 2 * s);
  Eigen::VectorXd rhs(2 * s);
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) big.block(2 * i, 2 * j, 2, 2) -= h * Tab::A[i][j] * L;
    rhs.segment(2 * i, 2) = L * y0 + g;
  }
  const Eigen::VectorXd Y = big.partialPivLu().solve(rhs);
  Eigen::Vector2d y1 = y0;
  for (int i = 0; i < s; ++i) y1 += h * Tab::b[i] * Y.segment(2 * i, 2);
  state<1> x{0.0, vector<1>(q0), vector<1>(v0)};
  const auto r = st.step(x, h);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(x.q(0), y1(0), 1e-13);
  EXPECT_NEAR(x.v(0), y1(1), 1e-13);
  EXPECT_EQ(x.t, h);
  EXPECT_EQ(r.work.rk_steps, 1);
  EXPECT_EQ(r.work.critical_windows, 0);
  EXPECT_EQ(r.work.rejected_steps, 0);
  EXPECT_EQ(r.active_contacts, 0);
}

// The ball (the paper's data) through its accumulation at t = 3: at rest on the ground
// afterwards, closed, λ = 2; every critical window is at most C h^{p+1} long (or the machine
// precision floor).
TYPED_TEST_P(RkMoreauMethod, BallComesToRestWithLambdaTwo) {
  if constexpr (TypeParam::can_rest) {
    const double h = 1.0 / 16;
    typename TypeParam::template stepper<ball_model> st(nsts::scenes::make_bouncing_ball());
    auto x = nsts::scenes::bouncing_ball_initial_state();
    nsts::trajectory<1> traj;
    const auto res = nsts::integrate_const(st, x, 5.0, h, traj);
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_TRUE(st.closed_contacts()(0));
    EXPECT_NEAR(st.multiplier()(0), 2.0, 1e-12);
    EXPECT_EQ(x.q(0), 0.0);
    EXPECT_EQ(x.v(0), 0.0);
    for (std::size_t i = 0; i < traj.size(); ++i) {
      if (traj.times()[i] >= 3.1) {
        EXPECT_EQ(traj.q()[i], 0.0) << "t = " << traj.times()[i];
        EXPECT_EQ(traj.v()[i], 0.0) << "t = " << traj.times()[i];
      }
    }
    EXPECT_GE(res.work.critical_windows, 5);
    EXPECT_GE(res.work.rk_steps, res.steps);
    // Windows follow a rejected trial step, or an immediate event (approaching from g ≤ 0).
    EXPECT_LE(res.work.rejected_steps, res.work.critical_windows);
    EXPECT_GT(res.work.event_location_steps, 0);
    EXPECT_EQ(res.work.moreau_fallbacks, 0);
  }
}

TYPED_TEST_P(RkMoreauMethod, LoadedOscillatorComesToRestWithLambdaOne) {
  if constexpr (TypeParam::can_rest) {
    const auto p = oscillator(-1.0);
    const nsts::scenes::linear_oscillator_exact exact(p, 5.0);
    ASSERT_LT(exact.accumulation_time(), 4.5);
    typename TypeParam::template stepper<oscillator_model> st(
        nsts::scenes::make_linear_oscillator(p));
    auto x = nsts::scenes::linear_oscillator_initial_state(p);
    nsts::trajectory<1> traj;
    const auto res = nsts::integrate_const(st, x, 5.0, 1.0 / 16, traj);
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_TRUE(st.closed_contacts()(0));
    EXPECT_NEAR(st.multiplier()(0), 1.0, 1e-12);
    // Projected to 0 when it closed; the Newton solve of the stages then leaves round-off.
    EXPECT_LT(std::abs(x.q(0)), 1e-15);
    EXPECT_LT(std::abs(x.v(0)), 1e-15);
  }
}

// Oscillator at rest on the wall, f(t) = −cos t: λ = cos t reaches 0 at π/2, the mass is
// released and flies, q = −½ cos t + ½ (π/2 − t) sin t (next impact at π/2 + 4.4934 > T).
struct cos_load {
  vector<1> operator()(double t) const { return vector<1>(-std::cos(t)); }
};
using released_model =
    nsts::mechanical_system<nsts::constant_inertia<1>, nsts::linear_force<1, cos_load>,
                            nsts::linear_constraints<1, 1>, nsts::newton_impact_law<1>>;

released_model make_released() {
  return released_model(
      nsts::constant_inertia<1>(1.0),
      nsts::linear_force<1, cos_load>(cos_load{}, matrix<1, 1>(0.0), matrix<1, 1>(1.0)),
      nsts::linear_constraints<1, 1>(matrix<1, 1>(1.0), vector<1>(0.0)),
      nsts::newton_impact_law<1>(vector<1>(0.5)));
}

double released_q(double t) {
  return t <= pi / 2 ? 0.0 : -0.5 * std::cos(t) + 0.5 * (pi / 2 - t) * std::sin(t);
}

template <class Stepper>
double released_error(double h, Stepper& st, nsts::rk_window* window) {
  state<1> x{0.0, vector<1>(0.0), vector<1>(0.0)};
  nsts::trajectory<1> traj;
  const auto res = nsts::integrate_const(st, x, 4.0, h, traj);
  EXPECT_TRUE(res.ok()) << nsts::to_string(res.status);
  EXPECT_EQ(res.work.critical_windows, 1);
  double err = 0.0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    err = std::max(err, std::abs(traj.q()[i] - released_q(traj.times()[i])));
  }
  *window = st.last_window();
  return err;
}

TYPED_TEST_P(RkMoreauMethod, DetachmentAtHalfPiUnderMinusCosLoad) {
  constexpr int p = TypeParam::tableau::order;
  const double h = 1.0 / 16;
  typename TypeParam::template stepper<released_model> st(make_released());
  // Closed from the start: the first step keeps the mass on the wall with λ = cos t.
  state<1> x{0.0, vector<1>(0.0), vector<1>(0.0)};
  ASSERT_TRUE(st.step(x, h).ok());
  EXPECT_TRUE(st.closed_contacts()(0));
  EXPECT_NEAR(st.multiplier()(0), std::cos(h), 1e-13);
  nsts::rk_window w;
  typename TypeParam::template stepper<released_model> st1(make_released());
  const double e1 = released_error(h, st1, &w);
  // The RK solution's multiplier is exact here (q = v = 0 while closed), so its event is π/2:
  // the window must contain it.
  EXPECT_LE(w.start, pi / 2 + 1e-14);
  EXPECT_GE(w.end, pi / 2 - 1e-14);
  EXPECT_LE(w.end - w.start, std::max(std::pow(h, p + 1), 1e-12));
  EXPECT_FALSE(st1.closed_contacts()(0));  // flying at T = 4
  typename TypeParam::template stepper<released_model> st2(make_released());
  const double e2 = released_error(h / 4, st2, &w);
  std::printf("%s: release error h=1/16 %.3e, h=1/64 %.3e, order %.2f\n", TypeParam::tableau::name,
              e1, e2, std::log(e1 / e2) / std::log(4.0));
  // The flight converges with the method's order (two points, a generous band; the order
  // tests fit the academic examples properly).
  if (e2 > 1e-13) {
    EXPECT_GT(std::log(e1 / e2) / std::log(4.0), p - 0.5);
  }
  EXPECT_LT(e1, std::pow(h, p));
}

TYPED_TEST_P(RkMoreauMethod, CountersAddUpOverARun) {
  typename TypeParam::template stepper<oscillator_model> st(
      nsts::scenes::make_linear_oscillator(oscillator(-1.0)));
  auto x = nsts::scenes::linear_oscillator_initial_state(oscillator(-1.0));
  nsts::work_counters sum;
  long steps = 0;
  while (x.t < 5.0 - 1e-12) {
    const auto r = st.step(x, 1.0 / 8);
    ASSERT_TRUE(r.ok());
    sum += r.work;
    ++steps;
  }
  EXPECT_GE(sum.rk_steps, steps);
  EXPECT_LE(sum.rejected_steps + sum.event_location_steps, sum.rk_steps);
  EXPECT_GE(sum.critical_windows, sum.rejected_steps);
  EXPECT_GT(sum.lcp_solves, 0);
  EXPECT_GE(sum.force_evaluations, sum.rk_steps);
}

// A run that starts penetrated (include/nsts/integrators/README.md, "Starting penetrated"):
// at rest, the contact closes on the first step and is projected onto g = 0; moving in, the
// impact law applies at t0 and the ball flies off from where it is, never deeper, and comes
// to rest on g = 0. (Explicit Euler has no rest: its BallComesToRest is skipped too.)
TYPED_TEST_P(RkMoreauMethod, PenetratedStartIsProjectedAtRestAndBouncesOffMovingIn) {
  if constexpr (TypeParam::can_rest) {
    const double h = 1e-3, q0 = -0.01;
    {
      typename TypeParam::template stepper<ball_model> st(nsts::scenes::make_bouncing_ball());
      state<1> x{0.0, vector<1>(q0), vector<1>(0.0)};
      ASSERT_TRUE(st.step(x, h).ok());
      EXPECT_TRUE(st.closed_contacts()(0));
      EXPECT_EQ(x.q(0), 0.0);
      EXPECT_EQ(x.v(0), 0.0);
      const auto res = nsts::integrate_const(st, x, 1.0, h);
      ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
      EXPECT_EQ(x.q(0), 0.0);
      EXPECT_EQ(x.v(0), 0.0);
    }
    {
      typename TypeParam::template stepper<ball_model> st(nsts::scenes::make_bouncing_ball());
      state<1> x{0.0, vector<1>(q0), vector<1>(-1.0)};
      ASSERT_TRUE(st.step(x, h).ok());
      // v = −ρ v0 at t0, then flight under f = −2 for (at most) the step.
      EXPECT_LE(x.v(0), 0.5);
      EXPECT_GE(x.v(0), 0.5 - 2.0 * h - 1e-12);
      EXPECT_GT(x.q(0), q0);
      double q_min = x.q(0);
      const auto res = nsts::integrate_const(st, x, 2.0, h, [&](const state<1>& y) {
        q_min = std::min(q_min, y.q(0));
      });
      ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
      EXPECT_GE(q_min, q0);
      EXPECT_EQ(x.q(0), 0.0);
      EXPECT_EQ(x.v(0), 0.0);
    }
  }
}

REGISTER_TYPED_TEST_SUITE_P(RkMoreauMethod, FreeStepIsTheRkStepOfTheLinearOde,
                            BallComesToRestWithLambdaTwo, LoadedOscillatorComesToRestWithLambdaOne,
                            DetachmentAtHalfPiUnderMinusCosLoad, CountersAddUpOverARun,
                            PenetratedStartIsProjectedAtRestAndBouncesOffMovingIn);

}  // namespace
