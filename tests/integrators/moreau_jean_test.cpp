// Unit tests of the Moreau–Jean step: the LTI step against hand-derived formulas, the nonlinear
// path against the LTI path, failure reporting, bad input.

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"
#include "test_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <nsts/nsts.hpp>
#include <string>

namespace {

using nsts_test::expect_invalid;

using nsts::matrix;
using nsts::state;
using nsts::vector;

// Oscillator m v' + c v + k q = f + lambda, one contact q >= 0.
nsts::scenes::linear_oscillator_model oscillator(double m, double c, double k, double f,
                                                 double rho) {
  nsts::scenes::linear_oscillator_parameters p;
  p.m = m;
  p.c = c;
  p.k = k;
  p.f = f;
  p.rho = rho;
  return nsts::scenes::make_linear_oscillator(p);
}

struct hand_step {
  double q, v;
};

// One θ-step of m v' + c v + k q = f without contact, written out by hand.
hand_step free_step(double m, double c, double k, double f, double theta, double h, double q,
                    double v) {
  const double mhat = m + h * theta * c + h * h * theta * theta * k;
  const double v1 = v + h * (f - c * v - k * (q + h * theta * v)) / mhat;
  return {q + h * ((1 - theta) * v + theta * v1), v1};
}

TEST(MoreauJeanLti, FreeFlightStepMatchesHandDerivation) {
  const double m = 2.0, c = 0.3, k = 5.0, f = -1.5, h = 0.01;
  for (double theta : {0.0, 0.5, 0.7, 1.0}) {
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj(oscillator(m, c, k, f, 0.5),
                                                              {theta, 0.5});
    state<1> x{0.0, vector<1>(0.8), vector<1>(0.4)};
    const hand_step e = free_step(m, c, k, f, theta, h, 0.8, 0.4);
    const auto r = mj.step(x, h);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.active_contacts, 0);
    EXPECT_EQ(r.work.lcp_solves, 0);
    EXPECT_EQ(r.work.force_evaluations, 1);
    EXPECT_NEAR(x.q(0), e.q, 1e-15);
    EXPECT_NEAR(x.v(0), e.v, 1e-15);
    EXPECT_DOUBLE_EQ(x.t, h);
  }
}

TEST(MoreauJeanLti, ImpactStepAppliesNewtonLawAtVelocityLevel) {
  // Close to the wall and approaching it: the prediction activates the contact, the LCP gives
  // P > 0 and then U_{k+1} = -rho U_k exactly (the discrete Newton law (18)).
  const double m = 2.0, c = 0.3, k = 5.0, f = -1.5, h = 0.01, rho = 0.7;
  for (double theta : {0.5, 1.0}) {
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj(oscillator(m, c, k, f, rho),
                                                              {theta, 1.0});
    const double q0 = 0.002, v0 = -1.0;
    state<1> x{0.0, vector<1>(q0), vector<1>(v0)};
    const hand_step fr = free_step(m, c, k, f, theta, h, q0, v0);
    const double mhat = m + h * theta * c + h * h * theta * theta * k;
    const double P = std::max(0.0, -(fr.v + rho * v0)) * mhat;  // P = max(0, -b)/W, W = 1/mhat
    ASSERT_GT(P, 0.0);
    const double v1 = fr.v + P / mhat;
    const auto r = mj.step(x, h);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.active_contacts, 1);
    EXPECT_EQ(r.work.lcp_solves, 1);
    EXPECT_NEAR(x.v(0), v1, 1e-14);
    EXPECT_NEAR(x.v(0), -rho * v0, 1e-14);
    EXPECT_NEAR(x.q(0), q0 + h * ((1 - theta) * v0 + theta * v1), 1e-15);
    EXPECT_NEAR(mj.impulse()(0), P, 1e-13);
  }
}

TEST(MoreauJeanLti, PredictionUsesGamma) {
  // q0 = 0.004, v0 = -1, h = 0.01: gbar = q0 + h*gamma*v0 is > 0 for gamma = 0 and 0.2, <= 0 for
  // gamma >= 0.4.
  for (double gamma : {0.0, 0.2, 0.4, 1.0}) {
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj(oscillator(1, 0, 1, 0, 0.5),
                                                              {0.5, gamma});
    state<1> x{0.0, vector<1>(0.004), vector<1>(-1.0)};
    const auto r = mj.step(x, 0.01);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.active_contacts, 0.004 - 0.01 * gamma <= 0 ? 1 : 0) << "gamma = " << gamma;
  }
}

TEST(MoreauJeanLti, TwoContactsMatchHandSolvedLcp) {
  // Two lumped masses on the ground, both falling onto it: diagonal M, H = I, no force;
  // W = M^-1 is diagonal so each contact decouples: U_{k+1} = -rho U_k on both.
  using model_t = nsts::mechanical_system<nsts::diagonal_inertia<2>, nsts::no_force<2>,
                                          nsts::linear_constraints<2, 2>,
                                          nsts::newton_impact_law<2>>;
  const model_t model(nsts::diagonal_inertia<2>(vector<2>(1.0, 3.0)), nsts::no_force<2>{},
                      nsts::linear_constraints<2, 2>(matrix<2, 2>::Identity(), vector<2>::Zero()),
                      nsts::newton_impact_law<2>(vector<2>(0.5, 0.25)));
  nsts::moreau_jean<model_t> mj(model, {1.0, 1.0});
  state<2> x{0.0, vector<2>(0.001, 0.002), vector<2>(-1.0, -2.0)};
  const auto r = mj.step(x, 0.01);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.active_contacts, 2);
  EXPECT_NEAR(x.v(0), 0.5, 1e-15);
  EXPECT_NEAR(x.v(1), 0.5, 1e-15);
  EXPECT_NEAR(mj.impulse()(0), 1.0 * 1.5, 1e-14);
  EXPECT_NEAR(mj.impulse()(1), 3.0 * 2.5, 1e-14);
}

TEST(MoreauJeanLti, CoupledContactsSatisfyComplementarity) {
  // A rod (2 dof: height, angle) on two supports, coupled Delassus matrix; check the discrete
  // complementarity 0 <= U_{k+1} + rho U_k  _|_ P >= 0 by an independent computation.
  const matrix<2, 2> M = nsts_test::rod_mass(), H = nsts_test::rod_normals();
  nsts::moreau_jean<nsts_test::rod_model> mj(
      nsts_test::make_rod(vector<2>(-2.0, 0.1), vector<2>(0.3, 0.6)), {0.5, 0.5});
  const vector<2> q0(0.001, 0.0005), v0(-1.0, 0.2);
  state<2> x{0.0, q0, v0};
  const auto r = mj.step(x, 0.01);
  ASSERT_TRUE(r.ok());
  const vector<2> U1 = H.transpose() * x.v, U0 = H.transpose() * v0;
  const vector<2> w = U1 + vector<2>(0.3, 0.6).cwiseProduct(U0);
  const vector<2> P = mj.impulse();
  // the momentum balance of (16a) for this model
  const vector<2> lhs = M * (x.v - v0) - 0.01 * vector<2>(-2.0, 0.1) - H * P;
  EXPECT_LT(lhs.cwiseAbs().maxCoeff(), 1e-14);
  for (int a = 0; a < 2; ++a) {
    EXPECT_GE(P(a), 0.0);
    EXPECT_GE(w(a), -1e-14);
    EXPECT_LT(std::abs(P(a) * w(a)), 1e-14);
  }
}

// ---- failure reporting and bad input ----------------------------------------------------------

struct failing_backend {
  static constexpr int max_size = 1;
  template <class W, class Q, class Z>
  nsts::lcp_report solve(const Eigen::MatrixBase<W>&, const Eigen::MatrixBase<Q>& q,
                         Eigen::MatrixBase<Z>& z) const {
    z.derived().setZero(q.size());
    return {nsts::lcp_status::no_solution, 3, 1.0};
  }
};

// A run that starts penetrated (include/nsts/integrators/README.md, "Starting penetrated"):
// Moreau–Jean acts at the velocity level only (16)–(18). At rest the penetration is kept
// exactly (an impulse h|f| per step holds the ball where it is); moving in, the first step
// applies the impact law (v1 = −ρ v0) and deepens the penetration by h(v0 + v1)/2 (θ = 1/2);
// the ball then flies off and lands as from any flight.
TEST(MoreauJean, PenetratedStartIsKeptAtRestAndDeepenedByOneStepMovingIn) {
  const double h = 1e-3, q0 = -0.01;
  using ball = nsts::scenes::bouncing_ball_model;
  {
    nsts::moreau_jean<ball> st(nsts::scenes::make_bouncing_ball());
    state<1> x{0.0, vector<1>(q0), vector<1>(0.0)};
    const auto res = nsts::integrate_const(st, x, 1.0, h);
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_EQ(x.q(0), q0);
    EXPECT_EQ(x.v(0), 0.0);
    EXPECT_DOUBLE_EQ(st.impulse()(0), 2.0 * h);
  }
  {
    nsts::moreau_jean<ball> st(nsts::scenes::make_bouncing_ball());
    state<1> x{0.0, vector<1>(q0), vector<1>(-1.0)};
    ASSERT_TRUE(st.step(x, h).ok());
    EXPECT_EQ(x.v(0), 0.5);
    const double q1 = q0 + h * (-1.0 + 0.5) / 2;
    EXPECT_DOUBLE_EQ(x.q(0), q1);
    double q_min = x.q(0);
    const auto res = nsts::integrate_const(st, x, 2.0, h, [&](const state<1>& y) {
      q_min = std::min(q_min, y.q(0));
    });
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_EQ(q_min, q1);
    // At rest after the flights (to round-off: v = −4e-19), within the penetration bound
    // h·V + h²|f| of a landing at V ≤ 0.5 (README, "Penetration").
    EXPECT_LE(std::abs(x.v(0)), 1e-15);
    EXPECT_LE(std::abs(x.q(0)), h * 0.5 + h * h * 2.0);
  }
}

TEST(MoreauJean, OverflowingResultIsReportedNotThrown) {
  // Finite input whose result overflows: a numerical failure (status non_finite), not bad
  // input; the state is left as it was. The ball's force does not read t, so t's finiteness
  // is tested through t + h with q and v (moreau_jean::step_with): t = DBL_MAX must pass.
  const double big = std::numeric_limits<double>::max();
  nsts::moreau_jean<nsts::scenes::bouncing_ball_model> mj(nsts::scenes::make_bouncing_ball());
  // q + h((1−θ)v + θv') overflows; t + h overflows (with h f, hence v').
  const std::pair<state<1>, double> overflows[] = {
      {state<1>{0.0, vector<1>(0.9 * big), vector<1>(0.9 * big)}, 1.0},
      {state<1>{big, vector<1>(1.0), vector<1>(0.0)}, big}};
  for (const auto& [start, h] : overflows) {
    state<1> x = start;
    const auto r = mj.step(x, h);
    EXPECT_EQ(r.status, nsts::step_status::non_finite) << "t = " << start.t << ", h = " << h;
    EXPECT_TRUE(nsts_test::same_bits(x, start));
  }
  // t = DBL_MAX with an h too small to move it: a finite result, a successful step.
  state<1> x{big, vector<1>(1.0), vector<1>(0.0)};
  EXPECT_TRUE(mj.step(x, 1e-3).ok());
  EXPECT_EQ(x.t, big);
}

TEST(MoreauJean, OverflowOfTheVelocityAloneIsReported) {
  // The result test reads t and q only (detail::time_and_positions_finite): q_{k+1} =
  // q_k + h((1−θ)v_k + θv_{k+1}) carries a non-finite v_{k+1} into q_{k+1}, at θ = 0 through
  // 0·∞ = NaN. Here v_{k+1} = h f overflows in free flight (no contact is predicted: the ball is
  // high above the ground and at rest) while q_k, v_k and h·v_k are finite: at every θ the step
  // must report non_finite and leave the state as it was, by step() and by step_n().
  const double big = std::numeric_limits<double>::max();
  nsts::scenes::bouncing_ball_parameters p;
  p.f = -0.9 * big;
  const state<1> start{0.0, vector<1>(1e300), vector<1>(0.0)};
  for (double theta : {0.0, 0.5, 1.0}) {
    SCOPED_TRACE("theta " + std::to_string(theta));
    nsts::moreau_jean<nsts::scenes::bouncing_ball_model> mj(nsts::scenes::make_bouncing_ball(p),
                                                             {theta, 0.5});
    state<1> x = start;
    const auto r = mj.step(x, 4.0);
    EXPECT_EQ(r.status, nsts::step_status::non_finite);
    EXPECT_EQ(r.active_contacts, 0);
    EXPECT_TRUE(nsts_test::same_bits(x, start));
    const auto res = mj.step_n(x, 4.0, 3);
    EXPECT_EQ(res.status, nsts::step_status::non_finite);
    EXPECT_EQ(res.steps, 0);
    EXPECT_TRUE(nsts_test::same_bits(x, start));
    // With h = 1, v_{k+1} = h·f = −0.9·DBL_MAX is finite, and so is the step's result.
    EXPECT_TRUE(mj.step(x, 1.0).ok());
    EXPECT_TRUE(std::isfinite(x.v(0)));
  }
}

// θ = 0 (explicit) on the impacting oscillator with a large step is unstable: the state grows
// by about (h ω)² a period until the step's data overflow. The last steps are contact steps,
// so the overflow reaches the LCP first (b = Hᵀv_free + ρU_k is ±∞ or NaN, and the LCP is not
// solved): that is a non-finite step, reported as such (it was lcp_failed), with the state the
// last finite one — by step(), by step_n(), through integrate_const, and by the projected
// variant, whose Moreau–Jean step it is.
TEST(MoreauJeanOverflow, ThroughTheLcpIsNonFinite) {
  struct overflow_case {
    double k, h;
  };
  for (const overflow_case c : {overflow_case{1.0, 3.0}, overflow_case{10.0, 0.5}}) {
    SCOPED_TRACE("k = " + std::to_string(c.k) + ", h = " + std::to_string(c.h));
    const auto model = oscillator(1.0, 0.0, c.k, 0.0, 0.5);
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj(model, {0.0, 0.5});
    state<1> x{0.0, vector<1>(1.0), vector<1>(0.0)};
    state<1> last_good = x;
    nsts::step_result r;
    long steps = 0;
    for (; steps < 100000; ++steps) {
      last_good = x;
      r = mj.step(x, c.h);
      if (!r.ok()) break;
    }
    EXPECT_EQ(r.status, nsts::step_status::non_finite);
    EXPECT_GE(r.work.lcp_solves, 1) << "the overflow must reach the LCP";
    EXPECT_TRUE(nsts_test::same_bits(x, last_good));
    EXPECT_TRUE(std::isfinite(x.q(0)) && std::isfinite(x.v(0)));
    EXPECT_GT(std::max(std::abs(x.q(0)), std::abs(x.v(0))), 1e300) << "it blew up first";
    // step_n stops at the same step with the same state.
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj_n(model, {0.0, 0.5});
    state<1> y{0.0, vector<1>(1.0), vector<1>(0.0)};
    const auto res_n = mj_n.step_n(y, c.h, 100000);
    EXPECT_EQ(res_n.status, nsts::step_status::non_finite);
    EXPECT_EQ(res_n.steps, steps);
    EXPECT_TRUE(nsts_test::same_bits(y, last_good));
    // integrate_const reports it with the time reached.
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj_i(model, {0.0, 0.5});
    state<1> z{0.0, vector<1>(1.0), vector<1>(0.0)};
    const auto res = nsts::integrate_const(mj_i, z, 1e6, c.h);
    EXPECT_EQ(res.status, nsts::step_status::non_finite);
    EXPECT_EQ(res.steps, steps);
    EXPECT_EQ(z.q(0), last_good.q(0));
    EXPECT_EQ(z.v(0), last_good.v(0));
    // The projected variant takes the same Moreau–Jean step.
    nsts::moreau_jean_projected<nsts::scenes::linear_oscillator_model> projected(model,
                                                                                {0.0, 0.5});
    state<1> w{0.0, vector<1>(1.0), vector<1>(0.0)};
    nsts::step_result rp;
    for (long k = 0; k < 100000 && rp.ok(); ++k) rp = projected.step(w, c.h);
    EXPECT_EQ(rp.status, nsts::step_status::non_finite);
  }
}

// A genuine LCP failure with finite data stays lcp_failed (LcpFailureLeavesStateUntouched);
// an overflow inside the nonlinear path's Newton iteration is non_finite too (it was reported
// as newton_not_converged): a user force of 1e200 q² at q = 1e60 is +∞ at the first iterate.
TEST(MoreauJeanOverflow, InTheNewtonIterationIsNonFinite) {
  auto model = nsts::make_system(
      nsts::constant_inertia<1>(1.0),
      nsts::make_user_force<1>([](double, const vector<1>& q, const vector<1>&) {
        return vector<1>(1e200 * q(0) * q(0));
      }),
      nsts::make_user_constraints<1, 1>(
          1, [](const vector<1>& q) { return vector<1>(q(0)); },
          [](const vector<1>&) { return matrix<1, 1>(1.0); }),
      nsts::newton_impact_law<1>(vector<1>(0.5)));
  nsts::moreau_jean<decltype(model)> mj(model, {1.0, 0.5});
  const state<1> start{0.0, vector<1>(1e60), vector<1>(0.0)};
  state<1> x = start;
  const auto r = mj.step(x, 0.1);
  EXPECT_EQ(r.status, nsts::step_status::non_finite);
  EXPECT_TRUE(nsts_test::same_bits(x, start));
}

TEST(MoreauJean, LcpFailureLeavesStateUntouched) {
  nsts::moreau_jean<nsts::scenes::linear_oscillator_model, failing_backend> mj(
      oscillator(1, 0, 1, 0, 0.5));
  state<1> x{1.5, vector<1>(0.001), vector<1>(-1.0)};
  const auto r = mj.step(x, 0.01);
  EXPECT_EQ(r.status, nsts::step_status::lcp_failed);
  EXPECT_EQ(r.work.lcp_solves, 1);
  EXPECT_EQ(x.t, 1.5);
  EXPECT_EQ(x.q(0), 0.001);
  EXPECT_EQ(x.v(0), -1.0);
  // and the loop surfaces it with the time reached
  const auto res = nsts::integrate_const(mj, x, 2.0, 0.01);
  EXPECT_EQ(res.status, nsts::step_status::lcp_failed);
  EXPECT_EQ(res.steps, 0);
  EXPECT_EQ(res.t, 1.5);
}

// ---- step_n: n steps in one call --------------------------------------------------------------

// Against n calls of step() (nsts_test::expect_step_n_equals_steps), for both θ: the ball over
// [0, 4] (bounces, the accumulation at 3, rest on the ground), the free and the loaded
// oscillator (impacts; pressed on the wall), the rod (two coupled contacts, enumerative LCP),
// the pendulum against its wall (nonlinear: the step-by-step path), a damped oscillator under
// a time-dependent load, each with impacts on the way.
TEST(MoreauJeanStepN, EqualsRepeatedStepsBitwise) {
  namespace sc = nsts::scenes;
  const auto check = [](const auto& model, const auto& x0, double h, long n, long min_lcp,
                        const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    for (double theta : {0.5, 1.0}) {
      SCOPED_TRACE(std::string(name) + ", theta " + std::to_string(theta));
      nsts::moreau_jean<model_t> a(model, {theta, 0.5}), b(model, {theta, 0.5});
      const auto r = nsts_test::expect_step_n_equals_steps(a, b, x0, h, n);
      EXPECT_TRUE(r.ok());
      EXPECT_EQ(r.steps, n);
      EXPECT_GE(r.work.lcp_solves, min_lcp) << "the run must go through contact";
    }
  };
  sc::linear_oscillator_parameters loaded;
  loaded.f = -1.0;
  check(sc::make_bouncing_ball(), sc::bouncing_ball_initial_state(), 1.0 / 512, 2048, 500,
        "ball");
  check(sc::make_linear_oscillator(), sc::linear_oscillator_initial_state(), 1.0 / 256, 2048, 3,
        "oscillator");
  check(sc::make_linear_oscillator(loaded), sc::linear_oscillator_initial_state(loaded),
        1.0 / 256, 4096, 100, "loaded oscillator");
  check(nsts_test::make_rod(vector<2>(-2.0, 0.3), vector<2>(0.5, 0.5)),
        state<2>{0.0, vector<2>(0.5, 0.1), vector<2>::Zero()}, 1e-3, 3000, 100, "rod");
  check(sc::make_pendulum_wall(), sc::pendulum_wall_initial_state(), 1e-2, 500, 3, "pendulum");
  // A time-dependent load (the LTI step reads t: f(t + θh) at every step), pressing the
  // damped oscillator on its wall and pulling it off again.
  const auto load = [](double t) { return vector<1>(-1.0 + 1.5 * std::cos(3.0 * t)); };
  const auto forced = nsts::make_system(
      nsts::constant_inertia<1>(1.0),
      nsts::linear_force<1, decltype(load)>(load, matrix<1, 1>(0.1), matrix<1, 1>(1.0)),
      nsts::linear_constraints<1, 1>(matrix<1, 1>(1.0), vector<1>(0.0)),
      nsts::newton_impact_law<1>(vector<1>(0.5)));
  check(forced, state<1>{0.0, vector<1>(0.5), vector<1>(0.0)}, 1.0 / 256, 4096, 50,
        "time-dependent load");
}

TEST(MoreauJeanStepN, StopsAtTheFailingStepWithTheLastGoodState) {
  // A numerical failure (q overflows at the fourth step: 0.3, 0.6, 0.9, 1.2 × DBL_MAX) and an
  // LCP failure (at the first contact, some steps in): step_n stops where the step-by-step loop
  // does, with its state, impulses and counters.
  const double big = std::numeric_limits<double>::max();
  {
    nsts::moreau_jean<nsts::scenes::bouncing_ball_model> a(nsts::scenes::make_bouncing_ball()),
        b(nsts::scenes::make_bouncing_ball());
    const state<1> x0{0.0, vector<1>(0.0), vector<1>(0.3 * big)};
    const auto r = nsts_test::expect_step_n_equals_steps(a, b, x0, 1.0, 10);
    EXPECT_EQ(r.status, nsts::step_status::non_finite);
    EXPECT_EQ(r.steps, 3);
  }
  {
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model, failing_backend> a(
        oscillator(1, 0, 1, 0, 0.5)),
        b(oscillator(1, 0, 1, 0, 0.5));
    const state<1> x0{1.5, vector<1>(0.05), vector<1>(-1.0)};
    const auto r = nsts_test::expect_step_n_equals_steps(a, b, x0, 0.01, 100);
    EXPECT_EQ(r.status, nsts::step_status::lcp_failed);
    EXPECT_GE(r.steps, 3);
    EXPECT_LT(r.steps, 10);
  }
}

TEST(MoreauJeanStepN, RejectsBadInputBeforeAnyStep) {
  // n < 0, h ≤ 0 or non-finite, a non-finite t, q or v: nsts::invalid_argument naming it, the
  // state untouched, the stepper too (its next call gives the bits of a reference stepper that
  // never saw the bad input). n = 0: a successful call that does nothing.
  const auto model = oscillator(1, 0.1, 1, -0.5, 0.5);
  using mj_t = nsts::moreau_jean<nsts::scenes::linear_oscillator_model>;
  const state<1> good{0.25, vector<1>(0.01), vector<1>(-1.0)};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Both steppers past their first steps (the LTI operators cached for h = 0.01).
  mj_t mj(model), ref(model);
  state<1> xm = good, xr = good;
  ASSERT_TRUE(mj.step_n(xm, 0.01, 4).ok());
  ASSERT_TRUE(ref.step_n(xr, 0.01, 4).ok());
  struct bad_case {
    state<1> x;
    double h;
    long n;
    const char* needle;
  };
  const bad_case cases[] = {
      {good, 0.01, -1, "n = -1"},
      {good, 0.0, 4, "h = 0"},
      {good, -0.01, 4, "h = -0.01"},
      {good, nan, 4, "h = nan"},
      {good, inf, 0, "h = inf"},
      {state<1>{nan, vector<1>(0.01), vector<1>(-1.0)}, 0.01, 4, "t = "},
      {state<1>{inf, vector<1>(0.01), vector<1>(-1.0)}, 0.01, 0, "t = "},
      {state<1>{0.25, vector<1>(-inf), vector<1>(-1.0)}, 0.01, 4, "q[0]"},
      {state<1>{0.25, vector<1>(0.01), vector<1>(nan)}, 0.01, 4, "v[0]"},
  };
  for (const auto& c : cases) {
    state<1> x = c.x;
    expect_invalid([&] { mj.step_n(x, c.h, c.n); }, c.needle);
    EXPECT_TRUE(nsts_test::same_bits(x, c.x)) << c.needle;
  }
  state<1> x = good;
  const auto r0 = mj.step_n(x, 0.01, 0);
  EXPECT_TRUE(r0.ok());
  EXPECT_EQ(r0.steps, 0);
  EXPECT_EQ(r0.t, good.t);
  EXPECT_TRUE(nsts_test::same_bits(x, good));
  // The stepper saw none of it: the same steps as the reference from here on.
  const auto rm = mj.step_n(xm, 0.01, 50);
  const auto rr = ref.step_n(xr, 0.01, 50);
  EXPECT_TRUE(rm.ok() && rr.ok());
  EXPECT_TRUE(nsts_test::same_bits(xm, xr));
  EXPECT_TRUE(nsts_test::same_bits_vector(mj.impulse(), ref.impulse()));
}

TEST(MoreauJean, RejectsBadParametersNamingThem) {
  const auto model = oscillator(1, 0, 1, 0, 0.5);
  using mj_t = nsts::moreau_jean<nsts::scenes::linear_oscillator_model>;
  expect_invalid([&] { mj_t(model, {1.5, 0.5}); }, "theta = 1.5");
  expect_invalid([&] { mj_t(model, {0.5, -0.25}); }, "gamma = -0.25");
  mj_t mj(model);
  state<1> x{0.0, vector<1>(1.0), vector<1>(0.0)};
  expect_invalid([&] { mj.step(x, 0.0); }, "h = 0");
  expect_invalid([&] { mj.step(x, -1e-3); }, "h = -0.001");
  state<1> bad{0.0, vector<1>(std::nan("")), vector<1>(0.0)};
  expect_invalid([&] { mj.step(bad, 0.1); }, "q[0]");
  // In contact (the scalar LCP sees a bad value first), after a step: q and v, NaN and ±∞.
  const state<1> c{0.0, vector<1>(0.0), vector<1>(-1.0)};
  state<1> y = c;
  ASSERT_EQ(mj.step(y, 0.1).active_contacts, 1);
  nsts_test::expect_non_finite_state_rejected(mj, mj, c, 0.1);
  expect_invalid([&] { nsts::integrate_const(mj, x, -1.0, 0.1); }, "T = -1");
  expect_invalid([&] { oscillator(1, 0, 1, 0, 1.5); }, "rho");
  expect_invalid([&] { nsts::constant_inertia<1>(-1.0); }, "m = -1");
}

// ---- the nonlinear path on the LTI scenes -----------------------------------------------------

template <bool WithJacobians>
auto callable_oscillator(double m, double c, double k, double f, double rho) {
  const auto force = [=](double, const vector<1>& q, const vector<1>& v) {
    return vector<1>(f - c * v(0) - k * q(0));
  };
  const auto constraints = nsts::make_user_constraints<1, 1>(
      1, [](const vector<1>& q) { return vector<1>(q); },
      [](const vector<1>&) { return matrix<1, 1>(1.0); });
  const auto inertia = nsts::make_configuration_inertia<1>(
      1, [m](const vector<1>&) { return matrix<1, 1>(m); });
  if constexpr (WithJacobians) {
    auto F = nsts::make_user_force<1>(
        force, [k](double, const vector<1>&, const vector<1>&) { return matrix<1, 1>(-k); },
        [c](double, const vector<1>&, const vector<1>&) { return matrix<1, 1>(-c); });
    return nsts::make_system(inertia, F, constraints, nsts::newton_impact_law<1>(vector<1>(rho)));
  } else {
    return nsts::make_system(inertia, nsts::make_user_force<1>(force), constraints,
                             nsts::newton_impact_law<1>(vector<1>(rho)));
  }
}

template <class Model>
void expect_reproduces_lti(const Model& model, double tol) {
  static_assert(!Model::is_lti);
  const double m = 1.5, c = 0.2, k = 3.0, f = -1.0, rho = 0.6;
  for (double theta : {0.5, 1.0}) {
    nsts::moreau_jean<nsts::scenes::linear_oscillator_model> lti(oscillator(m, c, k, f, rho),
                                                               {theta, 0.5});
    nsts::moreau_jean<Model> nl(model, {theta, 0.5});
    state<1> a{0.0, vector<1>(1.0), vector<1>(0.5)}, b = a;
    nsts::trajectory<1> ta, tb;
    const auto ra = nsts::integrate_const(lti, a, 5.0, 1.0 / 256, ta);
    const auto rb = nsts::integrate_const(nl, b, 5.0, 1.0 / 256, tb);
    ASSERT_TRUE(ra.ok());
    ASSERT_TRUE(rb.ok());
    EXPECT_GE(ra.work.lcp_solves, 3);  // several impacts on the way
    EXPECT_EQ(ra.work.lcp_solves * 2 >= rb.work.lcp_solves, true);
    EXPECT_GE(rb.work.newton_iterations, rb.steps);
    double dq = 0, dv = 0;
    for (std::size_t i = 0; i < ta.size(); ++i) {
      dq = std::max(dq, std::abs(ta.q()[i] - tb.q()[i]));
      dv = std::max(dv, std::abs(ta.v()[i] - tb.v()[i]));
    }
    EXPECT_LT(dq, tol) << "theta " << theta;
    EXPECT_LT(dv, tol) << "theta " << theta;
  }
}

TEST(MoreauJeanNonlinear, ReproducesLtiPathWithExactJacobians) {
  expect_reproduces_lti(callable_oscillator<true>(1.5, 0.2, 3.0, -1.0, 0.6), 1e-11);
}

TEST(MoreauJeanNonlinear, ReproducesLtiPathWithFiniteDifferenceJacobians) {
  // The force is linear, so forward differences are exact up to rounding of the difference
  // quotient; Newton still converges to its tolerance.
  expect_reproduces_lti(callable_oscillator<false>(1.5, 0.2, 3.0, -1.0, 0.6), 1e-9);
}

TEST(MoreauJeanNonlinear, CountsWorkAndReportsNonConvergence) {
  // Pendulum (angle phi) with a wall: g(phi) = d - l sin(phi), nonlinear in phi.
  const double l = 1.0, grav = 9.81, d = 0.5;
  auto model = nsts::make_system(
      nsts::constant_inertia<1>(1.0),
      nsts::make_user_force<1>([=](double, const vector<1>& q, const vector<1>&) {
        return vector<1>(-grav / l * std::sin(q(0)));
      }),
      nsts::make_user_constraints<1, 1>(
          1, [=](const vector<1>& q) { return vector<1>(d - l * std::sin(q(0))); },
          [=](const vector<1>& q) { return matrix<1, 1>(-l * std::cos(q(0))); }),
      nsts::newton_impact_law<1>(vector<1>(0.5)));
  nsts::moreau_jean_parameters p;
  p.theta = 1.0;
  nsts::moreau_jean<decltype(model)> mj(model, p);
  state<1> x{0.0, vector<1>(0.0), vector<1>(3.0)};
  const auto r = mj.step(x, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_GE(r.work.newton_iterations, 3);  // genuinely nonlinear: more than the linear 2
  // each iteration: one force evaluation + 2 forward-difference Jacobians of 2 evaluations
  EXPECT_EQ(r.work.force_evaluations, 5 * r.work.newton_iterations);

  p.newton_max_iterations = 1;
  nsts::moreau_jean<decltype(model)> capped(model, p);
  state<1> y{0.0, vector<1>(0.0), vector<1>(3.0)};
  const auto rc = capped.step(y, 0.05);
  EXPECT_EQ(rc.status, nsts::step_status::newton_not_converged);
  EXPECT_EQ(rc.work.newton_iterations, 1);
  EXPECT_EQ(y.t, 0.0);
  EXPECT_EQ(y.q(0), 0.0);
  EXPECT_EQ(y.v(0), 3.0);
}

}  // namespace
