// Every integrator at its defaults on the multibody scenes (the ball column, the rocking block,
// the double pendulum against a wall): each run finishes — success, or the documented status —
// with a bounded amount of work per step, and on the dissipative column and the block every
// method that can rest comes to rest with all contacts closed and the exact static multipliers.
//
// Independent answers: the static multipliers of the scenes (ball i carries the weight of the
// balls from i up; the flat block half its weight per corner), the frictionless block's constant
// horizontal position, and the penetration bound h·V + h²·a of Moreau–Jean
// (include/nsts/integrators/README.md, "Penetration"), V the largest speed of the run.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "nsts/integrators/adaptive_moreau.hpp"
#include "nsts/integrators/half_explicit_rk_moreau.hpp"
#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/integrators/moreau_jean_projected.hpp"
#include "nsts/integrators/rk_moreau.hpp"
#include "nsts/scenes/ball_column.hpp"
#include "nsts/scenes/double_pendulum_wall.hpp"
#include "nsts/scenes/rocking_block.hpp"

namespace {

using nsts::step_result;
using nsts::step_status;
namespace scenes = nsts::scenes;

constexpr int balls = 5;
using column_model = scenes::ball_column_model<balls>;
using block_model = scenes::rocking_block_model;
using pendulum_model = scenes::double_pendulum_wall_model;

/// What a run leaves: its end, its work, and what it saw on the way.
template <int N, int M>
struct outcome {
  step_status status = step_status::success;
  nsts::state<N> x;
  long steps = 0;
  long force_evaluations = 0;
  double max_speed = 0.0;        // max ‖v‖∞ over the run
  double max_acceleration = 0.0;  // max ‖Δv‖∞ / h over steps without impulse (a_max)
  double max_x_drift = 0.0;      // the block: max |x − x0|
  nsts::vector<M> lambda;        // the stepper's multipliers at the end (see each run)
  nsts::vector<M> gap;           // g(q) at the end
};

/// Runs `step(x, h)` from x0 to T on a uniform grid (an adaptive stepper's `step` takes what it
/// can and says how far it got). `multipliers(h_last)` reads the stepper's λ at the end.
template <class Model, class Step, class Multipliers>
outcome<Model::dofs_at_compile_time, Model::contacts_at_compile_time> run(
    const Model& model, nsts::state<Model::dofs_at_compile_time> x, double h, double T,
    Step step, Multipliers multipliers) {
  outcome<Model::dofs_at_compile_time, Model::contacts_at_compile_time> o;
  const double x0 = x.q(0);
  double h_last = h;
  while (x.t < T - 1e-12) {
    const double t_before = x.t;
    const auto v_before = x.v;
    const step_result r = step(x, std::min(h, T - x.t));
    o.force_evaluations += r.work.force_evaluations;
    if (!r.ok()) {
      o.status = r.status;
      break;
    }
    ++o.steps;
    h_last = x.t - t_before;
    o.max_speed = std::max(o.max_speed, x.v.template lpNorm<Eigen::Infinity>());
    if (r.active_contacts == 0 && h_last > 0.0) {
      o.max_acceleration =
          std::max(o.max_acceleration, (x.v - v_before).template lpNorm<Eigen::Infinity>() / h_last);
    }
    o.max_x_drift = std::max(o.max_x_drift, std::abs(x.q(0) - x0));
  }
  o.x = x;
  o.lambda = multipliers(h_last);
  o.gap = model.constraints().gap(x.q);
  return o;
}

template <class Stepper, class Model>
auto run_moreau(const Model& model, const nsts::state<Model::dofs_at_compile_time>& x0, double h,
                double T, Stepper s) {
  return run(model, x0, h, T, [&](auto& x, double hh) { return s.step(x, hh); },
             [&](double hl) { return typename Stepper::contact_vector(s.impulse() / hl); });
}

template <class Stepper, class Model>
auto run_hybrid(const Model& model, const nsts::state<Model::dofs_at_compile_time>& x0, double h,
                double T) {
  Stepper s(model);
  return run(model, x0, h, T, [&](auto& x, double hh) { return s.step(x, hh); },
             [&](double) { return s.multiplier(); });
}

template <class Model>
auto run_adaptive(const Model& model, const nsts::state<Model::dofs_at_compile_time>& x0,
                  double h, double T) {
  nsts::adaptive_moreau<Model> s(model);
  double next = h;
  return run(model, x0, h, T,
             [&](auto& x, double hh) {
               const step_result r = s.advance(x, std::min(next, hh));
               next = s.next_step();
               return r;
             },
             [&](double hl) { return typename nsts::adaptive_moreau<Model>::contact_vector(
                                  s.impulse() / hl); });
}

// The scenes' runs: which method, and whether it must come to rest.
enum class rests { yes, no };

template <class O>
void report(const char* scene, const std::string& method, const O& o) {
  std::printf("[%s] %-22s %-20s t = %.3f, %ld steps, %.1f force evaluations per step, "
              "|v|inf = %.2e, penetration %.2e\n",
              scene, method.c_str(), nsts::to_string(o.status), o.x.t, o.steps,
              static_cast<double>(o.force_evaluations) / static_cast<double>(std::max(1L, o.steps)),
              o.x.v.template lpNorm<Eigen::Infinity>(), std::max(0.0, -o.gap.minCoeff()));
}

/// No stall: the default work bound (rk_moreau_parameters::max_force_evaluations_per_step)
/// stops a step at 10⁶ evaluations; a healthy run of these scenes takes at most a few hundred
/// per step on average (measured: ≤ 120).
constexpr double max_evaluations_per_step = 1000.0;

/// Success at T, with no stall on the way.
template <class O>
void expect_finished(const std::string& method, const O& o, double T) {
  EXPECT_EQ(o.status, step_status::success) << method;
  EXPECT_NEAR(o.x.t, T, 1e-12) << method;
  EXPECT_LE(static_cast<double>(o.force_evaluations),
            max_evaluations_per_step * static_cast<double>(o.steps))
      << method;
}

template <class O, class Exact>
void expect_rest(const char* scene, const std::string& method, const O& o, const Exact& exact,
                 double penetration_bound) {
  SCOPED_TRACE(std::string(scene) + ", " + method);
  EXPECT_LE(o.x.v.template lpNorm<Eigen::Infinity>(), 1e-8);
  const double error = ((o.lambda - exact).cwiseAbs().maxCoeff()) / exact.cwiseAbs().maxCoeff();
  EXPECT_LE(error, 1e-8) << "lambda = " << o.lambda.transpose() << ", exact "
                         << exact.transpose();
  EXPECT_LE(o.gap.maxCoeff(), 1e-10) << "every contact closed";
  EXPECT_LE(-o.gap.minCoeff(), penetration_bound);
}

/// A hybrid (rk_moreau or half_explicit_rk_moreau) with its tableau, as a type to pass around.
template <class Tableau, template <class, class, class> class Hybrid>
struct hybrid_method {
  template <class Model>
  using stepper = Hybrid<Model, Tableau, nsts::default_lcp_backend_t<Model>>;
};

/// Calls `f(method, name, euler)` for each of the ten hybrids; `euler` marks explicit Euler's,
/// which never comes to rest (docs/rk_moreau.md: a bounce lasts at least one step) and
/// amplifies an oscillation's energy by about 1 + (hω)² per step.
template <class F>
void for_each_hybrid(F f) {
  using nsts::half_explicit_rk_moreau;
  using nsts::rk_moreau;
  f(hybrid_method<nsts::radau_iia_3, rk_moreau>{}, "rk-moreau radau3", false);
  f(hybrid_method<nsts::radau_iia_5, rk_moreau>{}, "rk-moreau radau5", false);
  f(hybrid_method<nsts::lobatto_iiia_2, rk_moreau>{}, "rk-moreau lobatto2", false);
  f(hybrid_method<nsts::lobatto_iiia_4, rk_moreau>{}, "rk-moreau lobatto4", false);
  f(hybrid_method<nsts::lobatto_iiia_6, rk_moreau>{}, "rk-moreau lobatto6", false);
  f(hybrid_method<nsts::explicit_euler, half_explicit_rk_moreau>{}, "he-rk-moreau euler", true);
  f(hybrid_method<nsts::heun, half_explicit_rk_moreau>{}, "he-rk-moreau heun", false);
  f(hybrid_method<nsts::kutta3, half_explicit_rk_moreau>{}, "he-rk-moreau kutta3", false);
  f(hybrid_method<nsts::classical_rk4, half_explicit_rk_moreau>{}, "he-rk-moreau rk4", false);
  f(hybrid_method<nsts::dormand_prince_5, half_explicit_rk_moreau>{}, "he-rk-moreau dopri5",
    false);
}

// ---------------------------------------------------------------------------------------------
// The column of five balls, ρ = 1/2, released 0.05 apart: a cascade of impacts, accumulations
// between balls (no free relative acceleration: both fall at −g), then rest.

constexpr double column_h = 1e-2;
constexpr double column_T = 3.0;

struct column_scene {
  scenes::ball_column_parameters p;
  column_model model = scenes::make_ball_column<balls>(p);
  nsts::state<balls> x0 = scenes::ball_column_initial_state<balls>(p);
  nsts::vector<balls> exact = scenes::ball_column_static_multipliers<balls>(p);
};

template <class O>
void check_column(const std::string& method, const O& o, rests r, double penetration_bound) {
  report("column", method, o);
  expect_finished(method, o, column_T);
  if (r == rests::yes) {
    const column_scene s;
    expect_rest("column", method, o, s.exact, penetration_bound);
  }
}

// The hybrids project onto the closed contacts: penetration at rest is round-off.
constexpr double hybrid_penetration = 1e-10;

TEST(SceneMethods, ColumnMoreauJeanRestsWithinItsPenetrationBound) {
  const column_scene s;
  for (const double theta : {0.5, 1.0}) {
    nsts::moreau_jean_parameters mp;
    mp.theta = theta;
    const auto o = run_moreau(s.model, s.x0, column_h, column_T,
                              nsts::moreau_jean<column_model>(s.model, mp));
    const double bound = column_h * o.max_speed + column_h * column_h * s.p.g;
    check_column("moreau theta=" + std::to_string(theta).substr(0, 3), o, rests::yes, bound);
  }
}

// Documented: the position projection adds energy at every impact and never lets the column
// rest (docs/rk_moreau.md); the run still finishes.
TEST(SceneMethods, ColumnProjectedMoreauFinishesWithoutResting) {
  const column_scene s;
  const auto o = run_moreau(s.model, s.x0, column_h, column_T,
                            nsts::moreau_jean_projected<column_model>(s.model));
  check_column("moreau-projected", o, rests::no, 0.0);
  EXPECT_GT(o.x.v.lpNorm<Eigen::Infinity>(), 1e-8) << "it rests now: update the docs";
}

TEST(SceneMethods, ColumnAdaptiveMoreauRests) {
  const column_scene s;
  const auto o = run_adaptive(s.model, s.x0, column_h, column_T);
  const nsts::adaptive_moreau_parameters ap;
  check_column("adaptive-moreau", o, rests::yes, ap.atol + column_h * o.max_speed);
}

TEST(SceneMethods, ColumnHybridsRestButExplicitEuler) {
  const column_scene s;
  for_each_hybrid([&](auto method, const char* name, bool euler) {
    using stepper = typename decltype(method)::template stepper<column_model>;
    check_column(name, run_hybrid<stepper>(s.model, s.x0, column_h, column_T),
                 euler ? rests::no : rests::yes, hybrid_penetration);
  });
}

// A column released touching, at rest but for the top ball sinking at 1e-9: the ball–ball
// contacts have no free relative acceleration (every ball falls at −g), only the one the
// contacts below give them. The closing rule finds it from the multipliers of the contacts
// already candidates (one LCP per contact up the column): every contact closes at the first
// step, with no window, and the multipliers are the static ones. (With the free acceleration as
// the scale, the sinking contact needed |U| ≤ 64ε to close, and the accumulation between the
// top balls ran into the window cap.)
template <class Stepper>
void expect_touching_column_closes_at_once(const char* name) {
  scenes::ball_column_parameters p;
  p.ground_gap = 0.0;
  p.gap = 0.0;
  p.v0 = {0.0, 0.0, 0.0, 0.0, -1e-9};
  const column_model model = scenes::make_ball_column<balls>(p);
  Stepper s(model);
  auto x = scenes::ball_column_initial_state<balls>(p);
  const step_result r = s.step(x, column_h);
  SCOPED_TRACE(name);
  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status);
  EXPECT_TRUE(s.closed_contacts().all());
  EXPECT_EQ(r.work.critical_windows, 0);
  EXPECT_LE(r.work.lcp_solves, balls);
  const nsts::vector<balls> exact = scenes::ball_column_static_multipliers<balls>(p);
  const auto relative = (s.multiplier() - exact).cwiseQuotient(exact);
  EXPECT_LE(relative.template lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LE(x.v.lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(SceneMethods, TouchingColumnClosesEveryContactAtOnce) {
  using lemke = nsts::default_lcp_backend_t<column_model>;
  expect_touching_column_closes_at_once<nsts::rk_moreau<column_model, nsts::radau_iia_5, lemke>>(
      "rk-moreau radau5");
  expect_touching_column_closes_at_once<
      nsts::half_explicit_rk_moreau<column_model, nsts::classical_rk4, lemke>>("he-rk-moreau rk4");
}

// ---------------------------------------------------------------------------------------------
// The rocking block, ρ = 1/2 at both corners, released tilted on one corner: rocks, rests flat
// with half its weight on each corner; its centre of mass never moves sideways.

constexpr double block_h = 1e-2;
constexpr double block_T = 2.0;

struct block_scene {
  scenes::rocking_block_parameters p;
  block_model model = scenes::make_rocking_block(p);
  nsts::state<3> x0 = scenes::rocking_block_initial_state(p);
  nsts::vector<2> exact = scenes::rocking_block_rest_multipliers(p);
};

template <class O>
void check_block(const std::string& method, const O& o, rests r, double penetration_bound) {
  report("block", method, o);
  expect_finished(method, o, block_T);
  EXPECT_LE(o.max_x_drift, 1e-12) << method << ": no horizontal force";
  if (r == rests::yes) {
    const block_scene s;
    expect_rest("block", method, o, s.exact, penetration_bound);
  }
}

TEST(SceneMethods, BlockMoreauJeanRestsWithinItsPenetrationBound) {
  const block_scene s;
  for (const double theta : {0.5, 1.0}) {
    nsts::moreau_jean_parameters mp;
    mp.theta = theta;
    const auto o = run_moreau(s.model, s.x0, block_h, block_T,
                              nsts::moreau_jean<block_model>(s.model, mp));
    const double bound = block_h * o.max_speed + block_h * block_h * s.p.g;
    check_block("moreau theta=" + std::to_string(theta).substr(0, 3), o, rests::no, bound);
    // At rest λ = P/h balances the weight at the configuration reached, which Moreau–Jean
    // leaves O(h) from flat (tests/scenes/rocking_block_test.cpp compares with that balance):
    // against the flat block's m g / 2, the error is O(|φ|).
    EXPECT_LE(o.x.v.lpNorm<Eigen::Infinity>(), 1e-8);
    EXPECT_LE(-o.gap.minCoeff(), bound);
  }
}

TEST(SceneMethods, BlockProjectedMoreauFinishesWithoutResting) {
  const block_scene s;
  const auto o = run_moreau(s.model, s.x0, block_h, block_T,
                            nsts::moreau_jean_projected<block_model>(s.model));
  check_block("moreau-projected", o, rests::no, 0.0);
  EXPECT_GT(o.x.v.lpNorm<Eigen::Infinity>(), 1e-8) << "it rests now: update the docs";
}

TEST(SceneMethods, BlockAdaptiveMoreauRests) {
  const block_scene s;
  const auto o = run_adaptive(s.model, s.x0, block_h, block_T);
  check_block("adaptive-moreau", o, rests::no, 0.0);
  EXPECT_LE(o.x.v.lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(SceneMethods, BlockHybridsRestButExplicitEuler) {
  const block_scene s;
  for_each_hybrid([&](auto method, const char* name, bool euler) {
    using stepper = typename decltype(method)::template stepper<block_model>;
    check_block(name, run_hybrid<stepper>(s.model, s.x0, block_h, block_T),
                euler ? rests::no : rests::yes, hybrid_penetration);
  });
}

// ---------------------------------------------------------------------------------------------
// The double pendulum against a wall: M(q), Coriolis forces, one nonlinear contact, three
// impacts in 2 s (ρ = 0.8). Every method finishes; energy is lost at the impacts only, so it
// ends below its start (except for explicit Euler's hybrid, whose stages amplify it).

constexpr double pendulum_h = 1e-2;
constexpr double pendulum_T = 2.0;

struct pendulum_scene {
  scenes::double_pendulum_wall_parameters p;
  pendulum_model model = scenes::make_double_pendulum_wall(p);
  nsts::state<2> x0 = scenes::double_pendulum_wall_initial_state(p);
};

enum class energy { decays, grows };

template <class O>
void check_pendulum(const std::string& method, const O& o, energy e = energy::decays) {
  report("double pendulum", method, o);
  expect_finished(method, o, pendulum_T);
  const pendulum_scene s;
  const double e0 = scenes::double_pendulum_wall_energy(s.p, s.x0);
  const double e1 = scenes::double_pendulum_wall_energy(s.p, o.x);
  if (e == energy::decays) {
    EXPECT_LT(e1, e0) << method;
  } else {
    EXPECT_GT(e1, e0) << method;
  }
}

TEST(SceneMethods, PendulumMoreauMethodsFinish) {
  const pendulum_scene s;
  for (const double theta : {0.5, 1.0}) {
    nsts::moreau_jean_parameters mp;
    mp.theta = theta;
    check_pendulum("moreau theta=" + std::to_string(theta).substr(0, 3),
                   run_moreau(s.model, s.x0, pendulum_h, pendulum_T,
                              nsts::moreau_jean<pendulum_model>(s.model, mp)));
  }
  check_pendulum("moreau-projected",
                 run_moreau(s.model, s.x0, pendulum_h, pendulum_T,
                            nsts::moreau_jean_projected<pendulum_model>(s.model)));
  check_pendulum("adaptive-moreau", run_adaptive(s.model, s.x0, pendulum_h, pendulum_T));
}

// Explicit Euler's stages gain more energy between the impacts (1 + (hω)² per step) than the
// impacts take.
TEST(SceneMethods, PendulumHybridsFinish) {
  const pendulum_scene s;
  for_each_hybrid([&](auto method, const char* name, bool euler) {
    using stepper = typename decltype(method)::template stepper<pendulum_model>;
    check_pendulum(name, run_hybrid<stepper>(s.model, s.x0, pendulum_h, pendulum_T),
                   euler ? energy::grows : energy::decays);
  });
}


// ---------------------------------------------------------------------------------------------
// reset(): a stepper used for one run and reset takes, from a new start, the steps of a new
// stepper bit for bit, work counters included. The new start is where the first run ended (the
// column at rest, every contact closed) with its clock set back: without reset, Moreau–Jean's
// LCP would start from the resting impulses (Lemke's warm start: fewer pivots than a new
// stepper's), and a hybrid would report the first run's contact set, multipliers and impulses.

template <class Stepper, class Model, class Step>
long steps_differing_after_reset(const Model& model,
                                 const nsts::state<Model::dofs_at_compile_time>& x0, double h,
                                 double T, Step step, bool reset) {
  Stepper used(model);
  auto x = x0;
  while (x.t < T - 1e-12) {
    if (!step(used, x, h).ok()) return -1;
  }
  if (reset) used.reset();
  x.t = 0.0;  // the new start: the first run's end state, its clock set back
  Stepper fresh(model);
  auto a = x, b = x;
  long differing = 0;
  for (int k = 0; k < 50; ++k) {
    const step_result ra = step(used, a, h), rb = step(fresh, b, h);
    differing += ra.status != rb.status || a.q != b.q || a.v != b.v || a.t != b.t ||
                 ra.work.lcp_iterations != rb.work.lcp_iterations ||
                 ra.work.newton_iterations != rb.work.newton_iterations ||
                 ra.work.force_evaluations != rb.work.force_evaluations;
  }
  return differing;
}

TEST(SceneMethods, ResetMakesAUsedStepperStepAsANewOne) {
  const auto step = [](auto& s, auto& x, double h) { return s.step(x, h); };
  const auto advance = [](auto& s, auto& x, double h) { return s.advance(x, h); };
  const column_scene c;
  const auto both = [&](auto stepper, const char* name, auto how, bool warm_start_shows) {
    using S = decltype(stepper);
    EXPECT_EQ(steps_differing_after_reset<S>(c.model, c.x0, column_h, column_T, how, true), 0)
        << name;
    // The check can fail: without reset the warm start shows in the work counters.
    if (warm_start_shows) {
      EXPECT_GT(steps_differing_after_reset<S>(c.model, c.x0, column_h, column_T, how, false),
                0)
          << name;
    }
  };
  both(nsts::moreau_jean<column_model>(c.model), "moreau", step, true);
  // (The projected variant never rests on this column: its end state has no warm start to
  // show.)
  both(nsts::moreau_jean_projected<column_model>(c.model), "moreau-projected", step, false);
  both(nsts::adaptive_moreau<column_model>(c.model), "adaptive-moreau", advance, true);
  for_each_hybrid([&](auto method, const char* name, bool euler) {
    using S = typename decltype(method)::template stepper<column_model>;
    S used(c.model);
    auto x = c.x0;
    while (x.t < column_T - 1e-12) ASSERT_TRUE(used.step(x, column_h).ok()) << name;
    if (!euler) {
      ASSERT_TRUE(used.closed_contacts().all()) << name << ": rests";
    }
    used.reset();
    EXPECT_FALSE(used.closed_contacts().any()) << name;
    EXPECT_EQ(used.multiplier().cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_EQ(used.impulse().cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_EQ(steps_differing_after_reset<S>(c.model, c.x0, column_h, column_T, step, true), 0)
        << name;
  });
}

}  // namespace
