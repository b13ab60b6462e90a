// Unit tests of the RK–Moreau hybrids (rk_moreau, half_explicit_rk_moreau): parameters and
// input checks; the smooth step is exactly the RK step of the linear ODE; every tableau brings
// the ball and the loaded oscillator to rest with the right multiplier (the half-explicit Euler
// variant cannot: what it does instead); detachment at t = π/2 under f = −cos t; multi-contact
// models (two independent balls against their exact solutions, fixed and dynamic sizes; a rod
// on two supports with a coupled Delassus matrix); the curvature term on a circular wall; a
// nonlinear model (pendulum against a wall) by self-convergence; failure reporting; counters.


#include "rk_moreau_test_common.hpp"

namespace {

// ---- parameters and input ----------------------------------------------------------------

TEST(RkMoreauParameters, EachInvalidValueIsRejectedByName) {
  const auto model = nsts::scenes::make_bouncing_ball();
  const auto make = [&](auto change) {
    return [&model, change] {
      nsts::rk_moreau_parameters p;
      change(p);
      nsts::rk_moreau<ball_model, nsts::radau_iia_5> s(model, p);
    };
  };
  expect_invalid(make([](auto& p) { p.C = 0.0; }), "C = 0");
  expect_invalid(make([](auto& p) { p.C = -1.0; }), "C = -1");
  expect_invalid(make([](auto& p) { p.window_min_factor = 0.0; }), "window_min_factor");
  expect_invalid(make([](auto& p) { p.window_theta = 1.5; }), "window_theta = 1.5");
  expect_invalid(make([](auto& p) { p.closing_velocity_factor = -2.0; }),
                 "closing_velocity_factor = -2");
  expect_invalid(make([](auto& p) { p.closing_gap_factor = 0.0; }), "closing_gap_factor");
  expect_invalid(make([](auto& p) { p.newton_tolerance = 0.0; }), "newton_tolerance");
  expect_invalid(make([](auto& p) { p.newton_max_iterations = 0; }), "newton_max_iterations");
  expect_invalid(make([](auto& p) { p.projection_tolerance = -1.0; }), "projection_tolerance");
  expect_invalid(make([](auto& p) { p.projection_max_iterations = 0; }),
                 "projection_max_iterations");
  expect_invalid(make([](auto& p) { p.max_location_steps = 0; }), "max_location_steps");
  expect_invalid(make([](auto& p) { p.max_windows_per_step = 0; }), "max_windows_per_step");
  expect_invalid(make([](auto& p) { p.max_force_evaluations_per_step = 0; }),
                 "max_force_evaluations_per_step = 0");
  // The half-explicit stepper validates the same way.
  expect_invalid(
      [&] {
        nsts::rk_moreau_parameters p;
        p.C = std::nan("");
        nsts::half_explicit_rk_moreau<ball_model, nsts::classical_rk4> s(model, p);
      },
      "C = nan");
}

TEST(RkMoreauInput, BadStepInputThrowsNamingIt) {
  nsts::rk_moreau<ball_model, nsts::radau_iia_3> s(nsts::scenes::make_bouncing_ball());
  state<1> x = nsts::scenes::bouncing_ball_initial_state();
  expect_invalid([&] { s.step(x, 0.0); }, "h = 0");
  expect_invalid([&] { s.step(x, -0.5); }, "h = -0.5");
  state<1> bad = x;
  bad.q(0) = std::nan("");
  expect_invalid([&] { s.step(bad, 0.1); }, "q[0]");
  bad = x;
  bad.t = HUGE_VAL;
  expect_invalid([&] { s.step(bad, 0.1); }, "t = inf");
  // Dynamic sizes: a mis-sized state.
  using dyn_model = nsts::mechanical_system<nsts::constant_inertia<nsts::dynamic>,
                                            nsts::constant_force<nsts::dynamic>,
                                            nsts::linear_constraints<nsts::dynamic, nsts::dynamic>>;
  const dyn_model dm(nsts::constant_inertia<nsts::dynamic>(Eigen::MatrixXd::Identity(2, 2)),
                     nsts::constant_force<nsts::dynamic>(Eigen::VectorXd::Constant(2, -1.0)),
                     nsts::linear_constraints<nsts::dynamic, nsts::dynamic>(
                         Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2)),
                     nsts::newton_impact_law<nsts::dynamic>(Eigen::VectorXd::Constant(2, 0.5)));
  nsts::half_explicit_rk_moreau<dyn_model, nsts::heun> hs(dm);
  state<nsts::dynamic> y{0.0, Eigen::VectorXd::Ones(3), Eigen::VectorXd::Zero(3)};
  expect_invalid([&] { hs.step(y, 0.1); }, "q has size 3, expected 2");
}

// ---- the half-explicit Euler variant after an accumulation -------------------------------

// q₁ = q + hv cannot land inside a trial step, so every bounce lasts a step or more: the
// landing speeds stay O(h|f|), above the closing tolerance, and the ball keeps bouncing at an
// amplitude O(h²|f|) forever. The impulses then carry the weight: their mean over a long time
// is λ = 2 per unit time to O(h), and q is still O(h) accurate (its order is tested in
// convergence_rk_moreau_order_test).
TEST(HalfExplicitEuler, KeepsBouncingAfterTheAccumulationWithTheRightMeanForce) {
  for (double h : {1.0 / 32, 1.0 / 128}) {
    nsts::half_explicit_rk_moreau<ball_model, nsts::explicit_euler> st(
        nsts::scenes::make_bouncing_ball());
    auto x = nsts::scenes::bouncing_ball_initial_state();
    double impulse = 0.0, q_max = 0.0;
    int closed_steps = 0, steps = 0;
    while (x.t < 5.0 - 1e-12) {
      ASSERT_TRUE(st.step(x, h).ok());
      if (x.t > 3.5) {
        impulse += st.impulse()(0);
        q_max = std::max(q_max, std::abs(x.q(0)));
        closed_steps += st.closed_contacts()(0) ? 1 : 0;
        ++steps;
      }
    }
    const double mean = impulse / (5.0 - 3.5);
    std::printf(
        "euler h=%g: mean impulse rate %.6f, max |q| after 3.5 = %.3e (h^2 = %.3e), "
        "closed %d of %d steps\n",
        h, mean, q_max, h * h, closed_steps, steps);
    EXPECT_EQ(closed_steps, 0);
    EXPECT_NEAR(mean, 2.0, 8.0 * h);
    EXPECT_LT(q_max, 4.0 * h * h);
    EXPECT_GT(q_max, 0.0);
  }
}

// ---- multi-contact models ----------------------------------------------------------------

// Two independent balls (diagonal mass, contacts q_0 ≥ 0 and q_1 ≥ 0): each coordinate is a
// bouncing ball with its own data, so the exact solutions are known; the contact sets mix
// (one closed, the other bouncing).
template <int N, int M>
auto two_balls() {
  vector<N> m(2), f(2), rho(2);
  m << 1.0, 3.0;
  f << -2.0, -3.0;  // forces: accelerations −2 and −1
  rho << 0.5, 0.25;
  matrix<N, N> Mm = m.asDiagonal();
  return nsts::make_system(
      nsts::constant_inertia<N>(Mm), nsts::constant_force<N>(f),
      nsts::linear_constraints<N, M>(matrix<N, M>::Identity(2, 2), vector<M>::Zero(2)),
      nsts::newton_impact_law<M>(vector<M>(rho)));
}

template <int N, template <class> class Stepper>
nsts::trajectory<N> run_two_balls(double h, double T, nsts::integrate_result& res,
                                  vector<N>& lambda) {
  const auto model = two_balls<N, N>();
  Stepper<std::decay_t<decltype(model)>> st(model);
  state<N> x;
  x.q.resize(2);
  x.v.resize(2);
  x.q << 1.0, 0.5;
  x.v << 0.0, 0.3;
  nsts::trajectory<N> traj;
  res = nsts::integrate_const(st, x, T, h, traj);
  lambda = st.multiplier();
  return traj;
}

template <class Model>
using radau5_stepper = nsts::rk_moreau<Model, nsts::radau_iia_5>;
template <class Model>
using rk4_stepper = nsts::half_explicit_rk_moreau<Model, nsts::classical_rk4>;

template <template <class> class Stepper>
void check_two_balls(double tolerance) {
  const double T = 6.0;
  nsts::scenes::bouncing_ball_parameters a, b;
  b.f = -1.0;
  b.rho = 0.25;
  b.q0 = 0.5;
  b.v0 = 0.3;
  const nsts::scenes::bouncing_ball_exact ea(a, T), eb(b, T);
  ASSERT_LT(std::max(ea.accumulation_time(), eb.accumulation_time()), T - 1.0);
  nsts::integrate_result res;
  vector<2> lambda;
  const auto traj = run_two_balls<2, Stepper>(1.0 / 16, T, res, lambda);
  ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
  double err = 0.0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const double t = traj.times()[i];
    err = std::max(err, std::abs(traj.positions()[i](0) - ea.q(t)));
    err = std::max(err, std::abs(traj.positions()[i](1) - eb.q(t)));
  }
  EXPECT_LT(err, tolerance);
  EXPECT_NEAR(lambda(0), 2.0, 1e-12);
  EXPECT_NEAR(lambda(1), 3.0, 1e-12);
  // Dynamic sizes give the same trajectory.
  nsts::integrate_result rd;
  vector<nsts::dynamic> ld;
  const auto dyn = run_two_balls<nsts::dynamic, Stepper>(1.0 / 16, T, rd, ld);
  ASSERT_TRUE(rd.ok());
  ASSERT_EQ(dyn.size(), traj.size());
  double d = 0.0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    d = std::max(d, (dyn.positions()[i] - traj.positions()[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(d, 1e-13);
  EXPECT_EQ(rd.work.critical_windows, res.work.critical_windows);
}

TEST(RkMoreauMultiContact, TwoIndependentBallsMatchTheirExactSolutions) {
  check_two_balls<radau5_stepper>(1e-7);
  check_two_balls<rk4_stepper>(1e-6);
}

// Three independent balls (unit masses, weight 2, ρ = 1/2) dropped from 1, 0.7 and 0.4 at
// h = 1e-3: windows of C h⁴ = 1e-12 with Radau IIA 3. Each accumulation takes a bounce per
// window until the landing speed is below the closing tolerance ε_U = κ_U·w·|a| (rk_moreau.md), at
// most ⌈log₂(U₀/ε_U)⌉ + 1 bounces from a landing speed U₀ ≤ 2 — 38 here. Every window solves
// one LCP on the three contacts, where the closing ball's velocity of 1e-11 sits next to
// contacts at rest or at speed 1: an LCP that rounds it to zero drops the impulse, the ball
// sinks below ε_U without closing and the step ran into the window cap (10⁵ windows, 0.1 s
// per step) before the LCP residual became componentwise.
template <template <class> class Stepper>
void check_three_balls_at_small_steps(const char* what) {
  const auto model = nsts::make_system(
      nsts::constant_inertia<3>(matrix<3, 3>::Identity()),
      nsts::constant_force<3>(vector<3>::Constant(-2.0)),
      nsts::linear_constraints<3, 3>(matrix<3, 3>::Identity(), vector<3>::Zero()),
      nsts::newton_impact_law<3>(vector<3>::Constant(0.5)));
  Stepper<std::decay_t<decltype(model)>> st(model);
  state<3> x{0.0, vector<3>(1.0, 0.7, 0.4), vector<3>::Zero()};
  const double h = 1e-3;
  const int order = std::decay_t<decltype(st)>::tableau_type::order;
  const double w = st.parameters().C * std::pow(h, order + 1);
  const double eps_u = st.parameters().closing_velocity_factor * w * 2.0;
  const long per_ball = static_cast<long>(std::ceil(std::log2(2.0 / eps_u))) + 1;
  nsts::work_counters total;
  long most = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto r = st.step(x, h);
    ASSERT_TRUE(r.ok()) << what << ": " << nsts::to_string(r.status) << " at t = " << x.t;
    total += r.work;
    most = std::max(most, r.work.critical_windows);
  }
  std::printf("three balls %s, h = 1e-3: %ld windows (bound %ld), at most %ld in one step, %ld "
              "location steps\n",
              what, total.critical_windows, 3 * per_ball, most, total.event_location_steps);
  EXPECT_EQ(total.moreau_fallbacks, 0) << what;
  EXPECT_LE(total.critical_windows, 3 * per_ball) << what;
  EXPECT_TRUE(st.closed_contacts().all()) << what;
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(x.q(a), 0.0) << what;
    EXPECT_NEAR(st.multiplier()(a), 2.0, 1e-12) << what;
  }
}

template <class Model>
using radau3_stepper = nsts::rk_moreau<Model, nsts::radau_iia_3>;
template <class Model>
using heun_stepper = nsts::half_explicit_rk_moreau<Model, nsts::heun>;

TEST(RkMoreauMultiContact, AccumulationsAtSmallStepsTakeABounceEachWindow) {
  check_three_balls_at_small_steps<radau3_stepper>("radau3");
  check_three_balls_at_small_steps<heun_stepper>("heun");
}

// A rod (height y, angle φ) dropped tilted onto two supports g = y ∓ φ, M = diag(2, 1/2),
// weight 4: it bounces and rocks, then rests on both supports with λ = (2, 2).
TEST(RkMoreauMultiContact, RodComesToRestOnBothSupports) {
  const auto model = nsts_test::make_rod(vector<2>(-4.0, 0.0), vector<2>(0.5, 0.5));
  for (int variant = 0; variant < 2; ++variant) {
    state<2> x{0.0, vector<2>(0.6, 0.2), vector<2>(0.0, 0.0)};
    nsts::integrate_result res;
    vector<2> lambda;
    bool both_closed = false;
    if (variant == 0) {
      nsts::rk_moreau<nsts_test::rod_model, nsts::radau_iia_5> st(model);
      res = nsts::integrate_const(st, x, 6.0, 1.0 / 32);
      lambda = st.multiplier();
      both_closed = st.closed_contacts().all();
    } else {
      nsts::half_explicit_rk_moreau<nsts_test::rod_model, nsts::kutta3> st(model);
      res = nsts::integrate_const(st, x, 6.0, 1.0 / 32);
      lambda = st.multiplier();
      both_closed = st.closed_contacts().all();
    }
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    EXPECT_TRUE(both_closed) << variant;
    EXPECT_NEAR(lambda(0), 2.0, 1e-10) << variant;
    EXPECT_NEAR(lambda(1), 2.0, 1e-10) << variant;
    EXPECT_NEAR(x.q(0), 0.0, 1e-14);
    EXPECT_NEAR(x.q(1), 0.0, 1e-14);
    EXPECT_GT(res.work.critical_windows, 10);
    std::printf("rod variant %d: windows %ld, rk steps %ld, force evaluations %ld\n", variant,
                res.work.critical_windows, res.work.rk_steps, res.work.force_evaluations);
  }
}

// ---- nonlinear constraints: the curvature term --------------------------------------------

// A particle (unit mass, no force) inside a circular wall of radius R, g = R − |q| ≥ 0,
// G = −q/|q|, launched along the wall: it stays in persistent contact, uniform circular
// motion with λ = |v|²/R, held only by the curvature term (d/dt G)ᵀ v = −|v|²/R.
struct circle_gap {
  double R;
  vector<1> operator()(const vector<2>& q) const { return vector<1>(R - q.norm()); }
};
struct circle_normal {
  matrix<2, 1> operator()(const vector<2>& q) const { return -q / q.norm(); }
};

// The same wall with its curvature written out: vᵀ∇²g v = −(|v|² − (q·v)²/|q|²)/|q|.
struct circle_wall {
  static constexpr int size = 2;
  static constexpr int contacts = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<2>;
  double R;
  Eigen::Index count() const { return 1; }
  vector<1> gap(const vector<2>& q) const { return vector<1>(R - q.norm()); }
  matrix<2, 1> jacobian(const vector<2>& q) const { return -q / q.norm(); }
  vector<1> curvature(const vector<2>& q, const vector<2>& v) const {
    const double r = q.norm();
    const double qv = q.dot(v) / r;
    return vector<1>(-(v.squaredNorm() - qv * qv) / r);
  }
};

// Errors after one revolution with n steps: position, the largest |g|, the largest error of λ.
template <class Constraints, template <class> class Stepper>
std::array<double, 3> circle_errors(const Constraints& walls, int n) {
  const double R = 2.0, omega = 1.5, T = 2 * pi / omega;
  const auto model =
      nsts::make_system(nsts::constant_inertia<2>(matrix<2, 2>::Identity()), nsts::no_force<2>(),
                        walls, nsts::newton_impact_law<1>(vector<1>(0.5)));
  Stepper<std::decay_t<decltype(model)>> st(model);
  state<2> x{0.0, vector<2>(R, 0.0), vector<2>(0.0, omega * R)};
  std::array<double, 3> e{0.0, 0.0, 0.0};
  for (int k = 0; k < n; ++k) {
    const auto r = st.step(x, T / n);
    EXPECT_TRUE(r.ok()) << nsts::to_string(r.status);
    EXPECT_TRUE(st.closed_contacts()(0));
    EXPECT_EQ(r.work.critical_windows, 0);
    const double t = T * (k + 1) / n;
    const vector<2> exact(R * std::cos(omega * t), R * std::sin(omega * t));
    e[0] = std::max(e[0], (x.q - exact).cwiseAbs().maxCoeff());
    e[1] = std::max(e[1], std::abs(R - x.q.norm()));
    e[2] = std::max(e[2], std::abs(st.multiplier()(0) - omega * omega * R));
  }
  return e;
}

template <class Constraints, template <class> class Stepper>
void check_circle(const Constraints& walls, int order, const char* what) {
  const auto a = circle_errors<Constraints, Stepper>(walls, 32);
  const auto b = circle_errors<Constraints, Stepper>(walls, 64);
  const double o = std::log2(a[0] / b[0]);
  std::printf("circle %s: error n=32 %.3e n=64 %.3e (order %.2f), |g| %.1e, lambda error %.2e\n",
              what, a[0], b[0], o, b[1], b[2]);
  EXPECT_GT(o, order - 0.5) << what;
  EXPECT_LT(b[1], 1e-13) << what;  // projected back onto the wall after each step
  // λ = |v|²/R follows the speed, whose error is that of the method.
  EXPECT_LT(b[2], 10.0 * b[0]) << what;
}

TEST(RkMoreauNonlinear, CurvatureKeepsAParticleOnACircularWall) {
  const auto fd = nsts::make_user_constraints<2, 1>(1, circle_gap{2.0}, circle_normal{});
  check_circle<decltype(fd), radau5_stepper>(fd, 5, "radau5, curvature by differences");
  check_circle<decltype(fd), rk4_stepper>(fd, 4, "rk4, curvature by differences");
  check_circle<circle_wall, radau5_stepper>(circle_wall{2.0}, 5, "radau5, exact curvature");
  check_circle<circle_wall, rk4_stepper>(circle_wall{2.0}, 4, "rk4, exact curvature");
}

// The pendulum against a wall (nonlinear force and gap; Newton path with the policy's
// Jacobians): self-convergence of q at T = 1.5 against h_ref = 2^-10.
TEST(RkMoreauNonlinear, PendulumAgainstTheWallConverges) {
  const nsts::scenes::pendulum_wall_parameters p;
  using model_t = nsts::scenes::pendulum_wall_model;
  const auto final_q = [&](double h, nsts::integrate_result* out) {
    nsts::rk_moreau<model_t, nsts::radau_iia_5> st(nsts::scenes::make_pendulum_wall(p));
    auto x = nsts::scenes::pendulum_wall_initial_state(p);
    const auto r = nsts::integrate_const(st, x, 1.5, h);
    EXPECT_TRUE(r.ok()) << nsts::to_string(r.status);
    if (out) *out = r;
    return x.q(0);
  };
  nsts::integrate_result rr;
  const double ref = final_q(std::ldexp(1.0, -10), &rr);
  EXPECT_GT(rr.work.critical_windows, 0);
  EXPECT_GT(rr.work.newton_iterations, 2 * rr.work.rk_steps);  // nonlinear: > 1 per RK step
  const double e4 = std::abs(final_q(1.0 / 16, nullptr) - ref);
  const double e6 = std::abs(final_q(1.0 / 64, nullptr) - ref);
  std::printf("pendulum radau5: e(1/16) %.3e e(1/64) %.3e order %.2f\n", e4, e6,
              std::log(e4 / e6) / std::log(4.0));
  EXPECT_LT(e6, 1e-7);
  EXPECT_GT(std::log(e4 / e6) / std::log(4.0), 4.0);
}

// ---- failure reporting -------------------------------------------------------------------

TEST(RkMoreauFailure, NewtonCapIsReportedAndTheStateIsUntouched) {
  const nsts::scenes::pendulum_wall_parameters pp;
  nsts::rk_moreau_parameters p;
  p.newton_max_iterations = 1;
  nsts::rk_moreau<nsts::scenes::pendulum_wall_model, nsts::radau_iia_5> st(
      nsts::scenes::make_pendulum_wall(pp), p);
  auto x = nsts::scenes::pendulum_wall_initial_state(pp);
  const auto before = x;
  const auto r = st.step(x, 0.1);
  EXPECT_EQ(r.status, nsts::step_status::newton_not_converged);
  EXPECT_EQ(x.t, before.t);
  EXPECT_EQ(x.q, before.q);
  EXPECT_EQ(x.v, before.v);
  EXPECT_GE(r.work.newton_iterations, 1);
}

// A window constant so large that C hᵖ⁺¹ exceeds the step (C = 1e20: 87 steps long at
// h = 2⁻¹⁰ with Radau IIA 5) is capped at the step (rk_moreau_parameters::C). Uncapped, the
// closing rule's tolerances, which grow with the window, closed the contact of the ball 1 above
// the ground at t = 0 and projected it onto the ground (q jumped to 0, the run "succeeded").
// Capped, the smooth phases keep their RK steps (the first step is the exact parabola), each
// step with an event is one Moreau step, and the run has Moreau–Jean's error, O(h).
TEST(RkMoreauWindow, WindowLongerThanTheStepIsCappedAtTheStep) {
  namespace sc = nsts::scenes;
  const double h = 1.0 / 1024, T = 5.0;
  const sc::bouncing_ball_exact exact(sc::bouncing_ball_parameters{}, T);
  nsts::rk_moreau_parameters p;
  p.C = 1e20;
  const auto check = [&](auto stepper, const char* name) {
    SCOPED_TRACE(name);
    auto x = sc::bouncing_ball_initial_state();
    const auto r = stepper.step(x, h);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(x.q(0), 1.0 - h * h, 1e-15) << "q = 1 + f h²/2 in free flight";
    EXPECT_FALSE(stepper.closed_contacts()(0));
    nsts::trajectory<1> traj;
    const auto res = nsts::integrate_const(stepper, x, T, h, traj);
    ASSERT_TRUE(res.ok());
    EXPECT_GT(res.work.critical_windows, 5) << "the bounces go through Moreau steps";
    const auto e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, h / 8);
    EXPECT_LT(e.q_L1, 2e-3);         // Moreau–Jean's at this h: 7.2e-4
    EXPECT_LT(e.q_uniform, 4e-3);    // 1.5e-3
  };
  check(nsts::rk_moreau<ball_model, nsts::radau_iia_5>(sc::make_bouncing_ball(), p), "radau5");
  check(nsts::half_explicit_rk_moreau<ball_model, nsts::classical_rk4>(sc::make_bouncing_ball(), p),
        "rk4");
}

// The work bound: a step that needs more force evaluations than
// max_force_evaluations_per_step stops with work_limit_exceeded, the state and the contact set
// as they were; the same step with the default bound succeeds.
TEST(RkMoreauFailure, WorkBoundStopsTheStepAndLeavesTheStateUntouched) {
  const auto ball = nsts::scenes::make_bouncing_ball();
  auto x = nsts::scenes::bouncing_ball_initial_state();
  x.q(0) = 0.01;
  x.v(0) = -1.0;  // lands within the step: a trial, its location and a window
  nsts::rk_moreau<ball_model, nsts::radau_iia_5> free_run(ball);
  auto y = x;
  const auto ok = free_run.step(y, 0.1);
  ASSERT_TRUE(ok.ok()) << nsts::to_string(ok.status);
  ASSERT_GT(ok.work.critical_windows, 0);
  nsts::rk_moreau_parameters p;
  p.max_force_evaluations_per_step = 1;  // exceeded by the trial step, before the location
  nsts::rk_moreau<ball_model, nsts::radau_iia_5> bounded(ball, p);
  const auto before = x;
  const auto r = bounded.step(x, 0.1);
  EXPECT_EQ(r.status, nsts::step_status::work_limit_exceeded);
  EXPECT_EQ(x.t, before.t);
  EXPECT_EQ(x.q, before.q);
  EXPECT_EQ(x.v, before.v);
  EXPECT_FALSE(bounded.closed_contacts().any());
  EXPECT_GT(r.work.force_evaluations, 1);
  EXPECT_LT(r.work.force_evaluations, ok.work.force_evaluations);
  EXPECT_EQ(r.work.critical_windows, 0);
}

TEST(RkMoreauFailure, WindowCapFallsBackToOneMoreauStepAndSaysSo) {
  nsts::rk_moreau_parameters p;
  p.max_windows_per_step = 2;
  p.C = 1e-3;
  nsts::rk_moreau<ball_model, nsts::radau_iia_3> st(nsts::scenes::make_bouncing_ball(), p);
  auto x = nsts::scenes::bouncing_ball_initial_state();
  const auto res = nsts::integrate_const(st, x, 5.0, 0.5);
  ASSERT_TRUE(res.ok());
  EXPECT_GT(res.work.moreau_fallbacks, 0);
  EXPECT_GE(x.q(0), -0.1);
}

}  // namespace
