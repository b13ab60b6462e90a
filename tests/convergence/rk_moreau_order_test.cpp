// Empirical orders of the RK–Moreau hybrids (the paper's Section 5, Figs. 4 and 5): for every
// tableau (rk_moreau: Radau IIA 3, 5, Lobatto IIIA 2, 4, 6; half_explicit_rk_moreau: Euler,
// Heun, Kutta 3, RK4, Dormand–Prince 5) and four scenes with exact solutions, T = 5:
//
//   ball       the paper's bouncing ball (f = −2, ρ = 1/2), accumulation at t = 3, then rest;
//   oscillator m = k = 1, f = 0, ρ = 1/2: impacts at π/2, 3π/2;
//   loaded     the oscillator with f = −1: accumulation at t ≈ 4.15, then rest with λ = 1;
//   release    the oscillator at rest on the wall under f(t) = −cos t: released at π/2.
//
// The global error of q on the grid, uniform norm and L1 norm, is fitted over h = 2^-k for the
// ranges of `ranges()` below, chosen per method and scene so that with C = 1 every error lies
// above 5e-13, more than 20 times the round-off floor (≈ 2e-14 on the oscillators, where the
// exact solution itself carries a few ulps; ≈ 3e-15 on the ball and the release). Both the
// default window constant C = 1 and C = 0.01 are fitted; errors ≤ 1e-13 (C = 0.01 gets there
// at the finest h) are left out of the fit, which must keep ≥ 3 points. Required: order ≥ p − 0.3
// everywhere; on the ball ≥ p + 0.5 for p ≥ 2 (every method of order ≥ 2 integrates the parabolic
// flights exactly, only the windows err: order p + 1). With C = 1 the windows' error O(C hᵖ⁺¹) also
// dominates the oscillators at large h (apparent orders up to p + 1); C = 0.01 shows p.
//
// Along the way, for every run: the ball and the loaded oscillator end at rest on the wall with
// λ = 2 and λ = 1 (all methods but half-explicit Euler, which keeps bouncing at an amplitude
// O(h²): checked instead to be open and within 4h² of the wall); the release happens in the
// one critical window of the run, which contains π/2. Plus the accuracy claims for Radau IIA 5
// and the comparison with constant-step Moreau.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include <nsts/nsts.hpp>

namespace {

using nsts::matrix;
using nsts::state;
using nsts::vector;

constexpr double pi = 3.14159265358979323846;
constexpr double T = 5.0;

enum scene { ball, oscillator, loaded, release };
const char* const scene_names[] = {"ball", "oscillator", "loaded", "release"};

// h = 2^-k, k = lo … hi, per scene (ball, oscillator, loaded, release).
struct range {
  int lo, hi;
};
struct ranges_t {
  range r[4];
};

template <class Tab>
constexpr ranges_t ranges() {
  if constexpr (std::is_same_v<Tab, nsts::radau_iia_3>) return {{{3, 9}, {3, 9}, {3, 9}, {3, 9}}};
  if constexpr (std::is_same_v<Tab, nsts::radau_iia_5>) return {{{3, 6}, {2, 6}, {2, 6}, {2, 6}}};
  if constexpr (std::is_same_v<Tab, nsts::lobatto_iiia_2>) {
    return {{{3, 10}, {3, 10}, {3, 10}, {3, 10}}};
  }
  if constexpr (std::is_same_v<Tab, nsts::lobatto_iiia_4>) {
    return {{{2, 7}, {2, 7}, {2, 7}, {2, 8}}};
  }
  if constexpr (std::is_same_v<Tab, nsts::lobatto_iiia_6>) {
    return {{{2, 5}, {2, 5}, {2, 5}, {1, 4}}};
  }
  if constexpr (std::is_same_v<Tab, nsts::explicit_euler>) {
    return {{{4, 11}, {4, 11}, {4, 11}, {4, 11}}};
  }
  if constexpr (std::is_same_v<Tab, nsts::heun>) return {{{3, 10}, {3, 10}, {3, 10}, {3, 10}}};
  if constexpr (std::is_same_v<Tab, nsts::kutta3>) return {{{3, 9}, {3, 9}, {3, 9}, {3, 9}}};
  if constexpr (std::is_same_v<Tab, nsts::classical_rk4>) {
    return {{{2, 7}, {2, 8}, {2, 8}, {2, 8}}};
  }
  return {{{2, 6}, {2, 6}, {2, 6}, {2, 6}}};  // dormand_prince_5
}

template <class Tab>
struct implicit_method {
  template <class Model>
  using stepper = nsts::rk_moreau<Model, Tab>;
  using tableau = Tab;
  static constexpr const char* family = "rk-moreau";
  static constexpr bool can_rest = true;
};
template <class Tab>
struct explicit_method {
  template <class Model>
  using stepper = nsts::half_explicit_rk_moreau<Model, Tab>;
  using tableau = Tab;
  static constexpr const char* family = "he-rk-moreau";
  static constexpr bool can_rest = !std::is_same_v<Tab, nsts::explicit_euler>;
};

using all_methods =
    ::testing::Types<implicit_method<nsts::radau_iia_3>, implicit_method<nsts::radau_iia_5>,
                     implicit_method<nsts::lobatto_iiia_2>, implicit_method<nsts::lobatto_iiia_4>,
                     implicit_method<nsts::lobatto_iiia_6>, explicit_method<nsts::explicit_euler>,
                     explicit_method<nsts::heun>, explicit_method<nsts::kutta3>,
                     explicit_method<nsts::classical_rk4>, explicit_method<nsts::dormand_prince_5>>;

struct method_names {
  template <class T>
  static std::string GetName(int) {
    return std::string(T::family[0] == 'r' ? "rk_" : "he_") + T::tableau::name;
  }
};

// The release scene: f(t) = −cos t, q0 = v0 = 0, m = k = 1.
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

// q = 0 until π/2, then −½ cos t + ½ (π/2 − t) sin t (the next impact is at π/2 + 4.4934 > T).
struct released_exact {
  double q(double t) const {
    return t <= pi / 2 ? 0.0 : -0.5 * std::cos(t) + 0.5 * (pi / 2 - t) * std::sin(t);
  }
};

struct run_result {
  double h = 0.0;
  double q_uniform = 0.0;
  double q_L1 = 0.0;
  nsts::integrate_result res;
  state<1> end;
};

template <class Stepper, class Exact>
run_result measure(Stepper& st, state<1> x, const Exact& exact, double h) {
  nsts::trajectory<1> traj;
  run_result r;
  r.h = h;
  r.res = nsts::integrate_const(st, x, T, h, traj);
  r.end = x;
  EXPECT_TRUE(r.res.ok()) << nsts::to_string(r.res.status);
  const auto& t = traj.times();
  const auto q = traj.q();
  std::vector<double> e(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) e[i] = q[i] - exact.q(t[i]);
  r.q_uniform = nsts::grid_uniform_norm(e);
  r.q_L1 = nsts::grid_lp_norm(t, e, 1.0);
  return r;
}

// Runs the sweep of one method on one scene with window constant C, checking the state after
// each run (rest, release), and returns the runs.
template <class Method>
std::vector<run_result> sweep(scene s, double C) {
  using Tab = typename Method::tableau;
  const range k = ranges<Tab>().r[s];
  nsts::rk_moreau_parameters p;
  p.C = C;
  std::vector<run_result> runs;
  for (int i = k.lo; i <= k.hi; ++i) {
    const double h = std::ldexp(1.0, -i);
    if (s == ball) {
      const nsts::scenes::bouncing_ball_parameters bp;
      typename Method::template stepper<nsts::scenes::bouncing_ball_model> st(
          nsts::scenes::make_bouncing_ball(bp), p);
      runs.push_back(measure(st, nsts::scenes::bouncing_ball_initial_state(bp),
                             nsts::scenes::bouncing_ball_exact(bp, T), h));
      if constexpr (Method::can_rest) {
        EXPECT_TRUE(st.closed_contacts()(0)) << "h = " << h;
        EXPECT_NEAR(st.multiplier()(0), 2.0, 1e-12) << "h = " << h;
      } else {
        EXPECT_FALSE(st.closed_contacts()(0)) << "h = " << h;
        EXPECT_LT(std::abs(runs.back().end.q(0)), 4.0 * h * h) << "h = " << h;
      }
    } else if (s == release) {
      typename Method::template stepper<released_model> st(make_released(), p);
      runs.push_back(
          measure(st, state<1>{0.0, vector<1>(0.0), vector<1>(0.0)}, released_exact{}, h));
      EXPECT_EQ(runs.back().res.work.critical_windows, 1) << "h = " << h;
      // The RK solution's multiplier is cos t to round-off here (q = v = 0 while closed), so its
      // event is π/2, shifted by the detachment threshold ε_λ = 64ε·2 (≈ 3e-14).
      EXPECT_LE(st.last_window().start, pi / 2 + 1e-13) << "h = " << h;
      EXPECT_GE(st.last_window().end, pi / 2 - 1e-13) << "h = " << h;
      EXPECT_FALSE(st.closed_contacts()(0));
    } else {
      nsts::scenes::linear_oscillator_parameters op;
      if (s == loaded) op.f = -1.0;
      typename Method::template stepper<nsts::scenes::linear_oscillator_model> st(
          nsts::scenes::make_linear_oscillator(op), p);
      runs.push_back(measure(st, nsts::scenes::linear_oscillator_initial_state(op),
                             nsts::scenes::linear_oscillator_exact(op, T), h));
      if (s == loaded) {
        if constexpr (Method::can_rest) {
          EXPECT_TRUE(st.closed_contacts()(0)) << "h = " << h;
          EXPECT_NEAR(st.multiplier()(0), 1.0, 1e-12) << "h = " << h;
        } else {
          EXPECT_FALSE(st.closed_contacts()(0)) << "h = " << h;
        }
      }
    }
  }
  return runs;
}

// Round-off floor of the fits: errors at or below it are not used (≥ 5 times the floor of the
// oscillators' exact solution, 30 times the ball's).
constexpr double fit_floor = 1e-13;

nsts::order_fit order(const std::vector<run_result>& runs, bool uniform) {
  std::vector<double> hs, es;
  for (const auto& r : runs) {
    hs.push_back(r.h);
    es.push_back(uniform ? r.q_uniform : r.q_L1);
  }
  return nsts::fit_order(hs, es, fit_floor);
}

template <class Method>
void check_orders(scene s) {
  using Tab = typename Method::tableau;
  constexpr int p = Tab::order;
  for (double C : {1.0, 0.01}) {
    const auto runs = sweep<Method>(s, C);
    const auto o_inf = order(runs, true);
    const auto o_1 = order(runs, false);
    const range k = ranges<Tab>().r[s];
    std::printf("ORDER %s %s %s C=%g k=%d..%d points=%zu/%zu uniform %.2f L1 %.2f\n",
                Method::family, Tab::name, scene_names[s], C, k.lo, k.hi, o_inf.points, o_1.points,
                o_inf.order, o_1.order);
    for (const auto& r : runs) {
      std::printf(
          "RUN %s %s %s C=%g h=2^%d q_inf=%.3e q_L1=%.3e force_evaluations=%ld "
          "lcp_solves=%ld newton_iterations=%ld rk_steps=%ld rejected=%ld "
          "location=%ld windows=%ld\n",
          Method::family, Tab::name, scene_names[s], C,
          static_cast<int>(std::lround(std::log2(r.h))), r.q_uniform, r.q_L1,
          r.res.work.force_evaluations, r.res.work.lcp_solves, r.res.work.newton_iterations,
          r.res.work.rk_steps, r.res.work.rejected_steps, r.res.work.event_location_steps,
          r.res.work.critical_windows);
      EXPECT_EQ(r.res.work.moreau_fallbacks, 0);
    }
    // At least 3 points above the floor, the first 3 of the range at least.
    EXPECT_GE(o_inf.points, 3u) << scene_names[s] << " C " << C;
    EXPECT_GE(o_1.points, 3u) << scene_names[s] << " C " << C;
    EXPECT_GE(o_inf.order, p - 0.3) << scene_names[s] << " C " << C;
    EXPECT_GE(o_1.order, p - 0.3) << scene_names[s] << " C " << C;
    if (s == ball && p >= 2) {
      EXPECT_GE(o_inf.order, p + 0.5) << "ball C " << C;
      EXPECT_GE(o_1.order, p + 0.5) << "ball C " << C;
    }
  }
}

template <class T>
class RkMoreauOrder : public ::testing::Test {};
TYPED_TEST_SUITE(RkMoreauOrder, all_methods, method_names);

TYPED_TEST(RkMoreauOrder, BouncingBallThroughTheAccumulation) { check_orders<TypeParam>(ball); }
TYPED_TEST(RkMoreauOrder, Oscillator) { check_orders<TypeParam>(oscillator); }
TYPED_TEST(RkMoreauOrder, LoadedOscillatorAccumulationThenRest) { check_orders<TypeParam>(loaded); }
TYPED_TEST(RkMoreauOrder, ReleaseAtHalfPiThenFlight) { check_orders<TypeParam>(release); }

// Radau IIA 5: a uniform error below 1e-10 on the oscillator at h = 2^-6; an L1 error below
// 1e-6 on the ball with at most 2,000 force evaluations.
TEST(RkMoreauAccuracy, RadauIIA5OnTheOscillatorAndTheBall) {
  using stepper = nsts::rk_moreau<nsts::scenes::linear_oscillator_model, nsts::radau_iia_5>;
  const nsts::scenes::linear_oscillator_parameters op;
  stepper st(nsts::scenes::make_linear_oscillator(op));
  const auto osc = measure(st, nsts::scenes::linear_oscillator_initial_state(op),
                           nsts::scenes::linear_oscillator_exact(op, T), std::ldexp(1.0, -6));
  std::printf("radau5 oscillator h=2^-6: uniform error %.3e\n", osc.q_uniform);
  EXPECT_LT(osc.q_uniform, 1e-10);

  const nsts::scenes::bouncing_ball_parameters bp;
  for (int k : {3, 4}) {
    nsts::rk_moreau<nsts::scenes::bouncing_ball_model, nsts::radau_iia_5> sb(
        nsts::scenes::make_bouncing_ball(bp));
    const auto b = measure(sb, nsts::scenes::bouncing_ball_initial_state(bp),
                           nsts::scenes::bouncing_ball_exact(bp, T), std::ldexp(1.0, -k));
    std::printf("radau5 ball h=2^-%d: L1 error %.3e with %ld force evaluations\n", k, b.q_L1,
                b.res.work.force_evaluations);
    EXPECT_LT(b.q_L1, 1e-6);
    EXPECT_LE(b.res.work.force_evaluations, 2000);
  }
}

// For comparison: constant-step Moreau (θ = γ = 1/2) at h = 2^-17 spends 5·2^17 = 655,360
// force evaluations for an L1 error still above 1e-6 on the same ball.
TEST(RkMoreauAccuracy, ConstantStepMoreauNeedsFarMoreWork) {
  const nsts::scenes::bouncing_ball_parameters bp;
  nsts::moreau_jean<nsts::scenes::bouncing_ball_model> mj(nsts::scenes::make_bouncing_ball(bp));
  const auto m = measure(mj, nsts::scenes::bouncing_ball_initial_state(bp),
                         nsts::scenes::bouncing_ball_exact(bp, T), std::ldexp(1.0, -17));
  std::printf("moreau ball h=2^-17: L1 error %.3e with %ld force evaluations\n", m.q_L1,
              m.res.work.force_evaluations);
  EXPECT_GT(m.res.work.force_evaluations, 600000);
  EXPECT_GT(m.q_L1, 1e-6);
}

}  // namespace
