// Per-step cost of every stepper, the zero-overhead check against hand-written loops, and what
// run-time sizes cost (issue 6; docs/performance.md has the numbers and the machine).
//
// step/<method>/<scene>/<regime>: one iteration is a fixed sequence of 16 steps (h = 1 ms)
// from a reset state (the reset, one state assignment, is inside the timing and negligible);
// `time_per_step` (seconds, kIsRate | kInvert) is the iteration's time over its 16 steps, and
// the work counters are per step. For adaptive_moreau a step is an accepted step (h = 1 ms
// proposed first, h_max = 10 ms; the controller's proposals from there on).
//   scenes: ball (f = −2, ρ = 1/2), oscillator (m = k = 1, f = 0, ρ = 1/2), loaded oscillator
//     (f = −1: pressed on the wall);
//   regimes: free_flight (q = 100 at rest: far from the wall, no contact), impact (q = 7.5 mm,
//     v = −1: the sequence crosses one impact at about its middle), contact (at rest on the
//     wall after the accumulation of impacts — the state each stepper itself reaches from the
//     scene's initial state after 4 s (ball) or 12 s (loaded oscillator); not for the free
//     oscillator, which never comes to rest).
//
// overhead/<hand|nsts>/<scene>/theta=<θ>: Moreau–Jean over a whole trajectory (2048 steps per
// iteration: the ball over [0, 4] with h = 1/512 — bounces, accumulation at 3, rest —, the
// oscillator over [0, 8] with h = 1/256 — three impacts), by nsts and by the hand-written loop
// of tests/perf/perf_scenes.hpp (plain doubles, the same arithmetic; tests/perf checks that
// both give the same trajectory to round-off). The target: nsts within 1.2× of the hand loop.
// overhead/nsts_status_only: the same nsts loop testing only the status, not summing the
// counters (the hand loop counts nothing). overhead/paired/<scene>/theta=<θ>: the status-only
// loop and the hand loop in turn, their ratio taken within each pair (see register_paired);
// overhead/paired_step_n: the same with one moreau_jean::step_n call against the hand loop's
// one-loop counterpart (nsts_perf::hand_run).
//
// sizes/<scene>/<variant>: the same trajectories (and three independent balls, 3 DOF and 3
// contacts, h = 1/512 over [0, 4]) with fixed sizes, with nsts::dynamic sizes and their default
// backend (lemke_lcp<dynamic>), and with dynamic sizes and the fixed model's backend
// (scalar_lcp, enumerative_lcp<3>). sizes/adaptive_<scene>/<fixed|dynamic>: adaptive_moreau
// (h_max = 10 ms; 2048 accepted steps from the scene's start, h = 1/512 or 1/256 proposed).
//
// step/<method>/<column5|block|double_pendulum>/<start|rest>: the multibody scenes
// (scene_steps.cpp).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "perf_scenes.hpp"
#include "step_timing.hpp"

namespace {

namespace sc = nsts::scenes;
using nsts::dynamic;

constexpr int sequence = 16;
constexpr double h_step = 1e-3;

using nsts_bench::report_work;

enum class regime { free_flight, impact, contact };

template <int N>
nsts::state<N> one_dof_state(double q, double v) {
  nsts::state<N> x;
  x.q.setConstant(1, q);
  x.v.setConstant(1, v);
  return x;
}

/// Runs `s` from `x` until t ≥ T (the accumulation of impacts and the rest after it).
template <class Stepper>
bool settle(Stepper& s, typename Stepper::state_type& x, double T) {
  double h = h_step;
  while (x.t < T) {
    if (!nsts_perf::take_step(s, x, h).ok()) return false;
  }
  return true;
}

/// step/<method>/<scene>/<regime>.
template <class Make>
void register_step(const std::string& method, const std::string& scene, regime rg, Make make,
                   const nsts::state<1>& start, double settle_time) {
  static const char* const regime_names[] = {"free_flight", "impact", "contact"};
  const std::string name =
      "step/" + method + "/" + scene + "/" + regime_names[static_cast<int>(rg)];
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& st) {
    auto s = make();
    nsts::state<1> x0 = start;
    if (rg == regime::contact) {
      if (!settle(s, x0, settle_time)) {
        st.SkipWithError("the run to rest failed");
        return;
      }
      x0.t = 0.0;
    }
    // One untimed pass: the sequence must succeed (and cross an impact in the impact regime).
    {
      nsts::state<1> x = x0;
      double h = h_step;
      bool bounced = false;
      for (int k = 0; k < sequence; ++k) {
        const double v_before = x.v(0);
        if (!nsts_perf::take_step(s, x, h).ok()) {
          st.SkipWithError("a step failed");
          return;
        }
        bounced = bounced || (v_before < 0.0 && x.v(0) > 0.0);
      }
      if (rg == regime::impact && !bounced) {
        st.SkipWithError("no impact in the impact sequence");
        return;
      }
      st.counters["end_speed"] = std::abs(x.v(0));
    }
    double h = h_step;  // adaptive: the first proposal, then the stepper's
    nsts_bench::time_steps(st, x0, sequence, [&](nsts::state<1>& x, int k) {
      if (k == 0) h = h_step;
      return nsts_perf::take_step(s, x, h);
    });
  });
}

/// Every stepper on one scene, in the given regimes.
template <class Model>
void register_scene(const std::string& scene, const Model& model, const nsts::state<1>& initial,
                    double settle_time, bool with_contact) {
  const nsts::state<1> far = one_dof_state<1>(100.0, 0.0);
  const nsts::state<1> near = one_dof_state<1>(0.0075, -1.0);
  const auto each_regime = [&](const std::string& method, auto make) {
    register_step(method, scene, regime::free_flight, make, far, 0.0);
    register_step(method, scene, regime::impact, make, near, 0.0);
    if (with_contact) register_step(method, scene, regime::contact, make, initial, settle_time);
  };
  each_regime("moreau_jean_theta=0.5", [model] { return nsts::moreau_jean<Model>(model); });
  each_regime("moreau_jean_theta=1", [model] {
    return nsts::moreau_jean<Model>(model, {1.0, 0.5});
  });
  each_regime("moreau_jean_projected",
              [model] { return nsts::moreau_jean_projected<Model>(model); });
  each_regime("rk_moreau_radau3",
              [model] { return nsts::rk_moreau<Model, nsts::radau_iia_3>(model); });
  each_regime("rk_moreau_radau5",
              [model] { return nsts::rk_moreau<Model, nsts::radau_iia_5>(model); });
  each_regime("rk_moreau_lobatto4",
              [model] { return nsts::rk_moreau<Model, nsts::lobatto_iiia_4>(model); });
  each_regime("half_explicit_heun",
              [model] { return nsts::half_explicit_rk_moreau<Model, nsts::heun>(model); });
  each_regime("half_explicit_rk4",
              [model] { return nsts::half_explicit_rk_moreau<Model, nsts::classical_rk4>(model); });
  each_regime("adaptive_moreau", [model] {
    nsts::adaptive_moreau_parameters p;
    p.h_max = 1e-2;
    return nsts::adaptive_moreau<Model>(model, p);
  });
}

// ---- zero overhead: nsts against the hand-written loop --------------------------------------

constexpr int trajectory_steps = 2048;

// One trajectory of `trajectory_steps` Moreau–Jean steps from x0 (false, with the error
// reported to `st`, when a step fails). `Sum`: add every step's counters up into `work`, as
// integrate_const does (overhead/nsts), or only test the status (overhead/nsts_status_only:
// the counters the loop never reads are not computed — what the abstraction costs when they
// are not wanted).
// `StepN`: the whole trajectory by one call of moreau_jean::step_n (overhead/paired_step_n).
template <bool Sum, bool StepN = false, class Stepper>
bool nsts_trajectory(Stepper& mj, const nsts::state<1>& x0, double h, nsts::work_counters& work,
                     benchmark::State& st) {
  nsts::state<1> x = x0;
  // The values, as the hand loop's DoNotOptimize(y): DoNotOptimize(x.q.data()) escapes x's
  // storage to an asm with a memory clobber, after which GCC keeps x in memory across every
  // step (any call in the loop, the step's cold throws, might read it).
  benchmark::DoNotOptimize(x.q(0));
  benchmark::DoNotOptimize(x.v(0));
  // The trajectory's counters in a local (registers), added to the total after it, as
  // integrate_const's result: `work` itself is read outside the loop (report_work), and summed
  // into directly it would be a read-modify-write of memory at every step.
  if constexpr (StepN) {
    const nsts::integrate_result res = mj.step_n(x, h, trajectory_steps);
    if (!res.ok()) {
      st.SkipWithError(nsts::to_string(res.status));
      return false;
    }
    if constexpr (Sum) work += res.work;
    benchmark::DoNotOptimize(x.q(0));
    benchmark::DoNotOptimize(x.v(0));
    return true;
  }
  nsts::work_counters trajectory_work;
  for (int k = 0; k < trajectory_steps; ++k) {
    const nsts::step_result r = mj.step(x, h);
    if (!r.ok()) {
      st.SkipWithError(nsts::to_string(r.status));
      return false;
    }
    if constexpr (Sum) trajectory_work += r.work;
  }
  work += trajectory_work;
  benchmark::DoNotOptimize(x.q(0));
  benchmark::DoNotOptimize(x.v(0));
  return true;
}

// The same trajectory by the hand-written loop; `Run`: by its one-loop counterpart of step_n
// (nsts_perf::hand_run).
template <bool Run = false, class Hand>
void hand_trajectory(Hand& hand, const nsts::state<1>& x0, double h) {
  nsts_perf::hand_state y{x0.t, x0.q(0), x0.v(0)};
  benchmark::DoNotOptimize(y);
  if constexpr (Run) {
    nsts_perf::hand_run(hand, y, h, trajectory_steps);
  } else {
    for (int k = 0; k < trajectory_steps; ++k) hand.step(y, h);
  }
  benchmark::DoNotOptimize(y);
}

std::string overhead_suffix(const std::string& scene, double theta) {
  return "/" + scene + "/theta=" + (theta == 0.5 ? "0.5" : "1");
}

template <class Model>
void register_overhead(const std::string& scene, const Model& model, const nsts::state<1>& x0,
                       double h, double theta, bool sum_work) {
  const std::string name = sum_work ? "overhead/nsts" : "overhead/nsts_status_only";
  benchmark::RegisterBenchmark((name + overhead_suffix(scene, theta)).c_str(),
                               [=](benchmark::State& st) {
    nsts::moreau_jean<Model> mj(model, {theta, 0.5});
    nsts::work_counters work;
    long steps = 0;
    // (the choice made at compile time, outside the timed loop)
    const auto run = [&](auto sum) {
      for (auto _ : st) {
        if (!nsts_trajectory<decltype(sum)::value>(mj, x0, h, work, st)) return;
        steps += trajectory_steps;
        benchmark::ClobberMemory();
      }
    };
    if (sum_work) {
      run(std::true_type{});
    } else {
      run(std::false_type{});
    }
    report_work(st, work, steps);
  });
}

template <class Hand>
void register_hand(const std::string& scene, Hand hand, const nsts::state<1>& x0, double h,
                   double theta) {
  benchmark::RegisterBenchmark(
      ("overhead/hand" + overhead_suffix(scene, theta)).c_str(),
      [=](benchmark::State& st) mutable {
        long steps = 0;
        for (auto _ : st) {
          hand_trajectory(hand, x0, h);
          steps += trajectory_steps;
          benchmark::ClobberMemory();
        }
        st.counters["time_per_step"] = benchmark::Counter(
            static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
      });
}

// overhead/paired: one nsts trajectory (status only) and one hand trajectory in turn, each
// timed with steady_clock. Counters: the medians over the pairs of each one's ns per step and
// of the ratio nsts / hand within a pair, with its 10 % and 90 % quantiles. (The machines this
// was measured on drift between speed modes that last seconds and slow the two loops by
// different factors: a ratio of two benchmarks' medians taken seconds apart mixes modes, a
// ratio within a pair does not.) The benchmark's own time is the pair's.
// overhead/paired_step_n: the same with the nsts trajectory taken by one step_n call and the
// hand trajectory by its one-loop counterpart (nsts_perf::hand_run).
template <bool StepN, class Model, class Hand>
void register_paired(const std::string& scene, const Model& model, Hand hand,
                     const nsts::state<1>& x0, double h, double theta) {
  benchmark::RegisterBenchmark(
      (std::string(StepN ? "overhead/paired_step_n" : "overhead/paired") +
       overhead_suffix(scene, theta))
          .c_str(),
      [=](benchmark::State& st) mutable {
        using clock = std::chrono::steady_clock;
        nsts::moreau_jean<Model> mj(model, {theta, 0.5});
        nsts::work_counters work;
        std::vector<double> t_nsts, t_hand, ratio;
        for (auto _ : st) {
          const auto t0 = clock::now();
          if (!nsts_trajectory<false, StepN>(mj, x0, h, work, st)) return;
          const auto t1 = clock::now();
          hand_trajectory<StepN>(hand, x0, h);
          const auto t2 = clock::now();
          benchmark::ClobberMemory();
          const double a = std::chrono::duration<double, std::nano>(t1 - t0).count();
          const double b = std::chrono::duration<double, std::nano>(t2 - t1).count();
          t_nsts.push_back(a / trajectory_steps);
          t_hand.push_back(b / trajectory_steps);
          ratio.push_back(a / b);
        }
        const auto quantile = [](std::vector<double>& v, double f) {
          const auto k = static_cast<std::ptrdiff_t>(f * static_cast<double>(v.size() - 1));
          std::nth_element(v.begin(), v.begin() + k, v.end());
          return v[static_cast<std::size_t>(k)];
        };
        if (ratio.empty()) return;
        st.counters["nsts_ns_per_step"] = quantile(t_nsts, 0.5);
        st.counters["hand_ns_per_step"] = quantile(t_hand, 0.5);
        st.counters["ratio"] = quantile(ratio, 0.5);
        st.counters["ratio_q10"] = quantile(ratio, 0.1);
        st.counters["ratio_q90"] = quantile(ratio, 0.9);
      });
}

// ---- fixed against dynamic sizes ------------------------------------------------------------

// `make()` builds the stepper inside the benchmark (a stepper is not copied before its first
// step: its LTI cache is not initialized until then).
template <class Make, int N>
void register_sizes(const std::string& name, Make make, const nsts::state<N>& x0, double h) {
  benchmark::RegisterBenchmark(("sizes/" + name).c_str(), [=](benchmark::State& st) {
    auto stepper = make();
    double hk = h;  // adaptive: the first proposal, then the stepper's
    nsts_bench::time_steps(st, x0, trajectory_steps, [&](nsts::state<N>& x, int k) {
      if (k == 0) hk = h;
      return nsts_perf::take_step(stepper, x, hk);
    });
  });
}

void register_all() {
  const sc::bouncing_ball_parameters bp;
  const sc::linear_oscillator_parameters op;
  const auto lp = nsts_perf::loaded_oscillator_parameters();

  register_scene("ball", sc::make_bouncing_ball(bp), sc::bouncing_ball_initial_state(bp), 4.0,
                 true);
  register_scene("oscillator", sc::make_linear_oscillator(op),
                 sc::linear_oscillator_initial_state(op), 0.0, false);
  register_scene("loaded_oscillator", sc::make_linear_oscillator(lp),
                 sc::linear_oscillator_initial_state(lp), 12.0, true);

  const double h_ball = 1.0 / 512, h_osc = 1.0 / 256;
  for (double theta : {0.5, 1.0}) {
    for (bool sum_work : {true, false}) {
      register_overhead("ball", sc::make_bouncing_ball(bp), sc::bouncing_ball_initial_state(bp),
                        h_ball, theta, sum_work);
      register_overhead("oscillator", sc::make_linear_oscillator(op),
                        sc::linear_oscillator_initial_state(op), h_osc, theta, sum_work);
    }
    register_hand("ball", nsts_perf::make_hand_ball(bp, theta, 0.5),
                  sc::bouncing_ball_initial_state(bp), h_ball, theta);
    register_hand("oscillator", nsts_perf::make_hand_oscillator(op, theta, 0.5),
                  sc::linear_oscillator_initial_state(op), h_osc, theta);
    const auto paired = [&](auto step_n) {
      constexpr bool StepN = decltype(step_n)::value;
      register_paired<StepN>("ball", sc::make_bouncing_ball(bp),
                             nsts_perf::make_hand_ball(bp, theta, 0.5),
                             sc::bouncing_ball_initial_state(bp), h_ball, theta);
      register_paired<StepN>("oscillator", sc::make_linear_oscillator(op),
                             nsts_perf::make_hand_oscillator(op, theta, 0.5),
                             sc::linear_oscillator_initial_state(op), h_osc, theta);
    };
    paired(std::false_type{});
    paired(std::true_type{});
  }

  using ball_d = nsts_perf::dynamic_ball_model;
  using osc_d = nsts_perf::dynamic_oscillator_model;
  using balls_f = nsts_perf::three_balls_model<3>;
  using balls_d = nsts_perf::three_balls_model<dynamic>;
  const nsts::state<dynamic> ball0 = one_dof_state<dynamic>(bp.q0, bp.v0);
  const nsts::state<dynamic> osc0 = one_dof_state<dynamic>(op.q0, op.v0);
  register_sizes(
      "ball/fixed",
      [=] { return nsts::moreau_jean<sc::bouncing_ball_model>(sc::make_bouncing_ball(bp)); },
      sc::bouncing_ball_initial_state(bp), h_ball);
  register_sizes(
      "ball/dynamic", [=] { return nsts::moreau_jean<ball_d>(nsts_perf::make_dynamic_ball(bp)); },
      ball0, h_ball);
  register_sizes(
      "ball/dynamic_scalar_lcp",
      [=] { return nsts::moreau_jean<ball_d, nsts::scalar_lcp>(nsts_perf::make_dynamic_ball(bp)); },
      ball0, h_ball);
  register_sizes(
      "oscillator/fixed",
      [=] {
        return nsts::moreau_jean<sc::linear_oscillator_model>(sc::make_linear_oscillator(op));
      },
      sc::linear_oscillator_initial_state(op), h_osc);
  register_sizes(
      "oscillator/dynamic",
      [=] { return nsts::moreau_jean<osc_d>(nsts_perf::make_dynamic_oscillator(op)); }, osc0,
      h_osc);
  register_sizes(
      "oscillator/dynamic_scalar_lcp",
      [=] {
        return nsts::moreau_jean<osc_d, nsts::scalar_lcp>(nsts_perf::make_dynamic_oscillator(op));
      },
      osc0, h_osc);
  register_sizes(
      "three_balls/fixed",
      [=] { return nsts::moreau_jean<balls_f>(nsts_perf::make_three_balls<3>()); },
      nsts_perf::three_balls_initial_state<3>(), h_ball);
  register_sizes(
      "three_balls/dynamic",
      [=] { return nsts::moreau_jean<balls_d>(nsts_perf::make_three_balls<dynamic>()); },
      nsts_perf::three_balls_initial_state<dynamic>(), h_ball);
  register_sizes(
      "three_balls/dynamic_enumerative_lcp",
      [=] {
        return nsts::moreau_jean<balls_d, nsts::enumerative_lcp<3>>(
            nsts_perf::make_three_balls<dynamic>());
      },
      nsts_perf::three_balls_initial_state<dynamic>(), h_ball);
  // Adaptive Moreau (a step is an accepted step; h_max = 10 ms): its two inner steppers'
  // operators are recomputed at almost every step (h changes), into kept storage.
  nsts::adaptive_moreau_parameters ap;
  ap.h_max = 1e-2;
  register_sizes(
      "adaptive_ball/fixed",
      [=] {
        return nsts::adaptive_moreau<sc::bouncing_ball_model>(sc::make_bouncing_ball(bp), ap);
      },
      sc::bouncing_ball_initial_state(bp), h_ball);
  register_sizes(
      "adaptive_ball/dynamic",
      [=] { return nsts::adaptive_moreau<ball_d>(nsts_perf::make_dynamic_ball(bp), ap); }, ball0,
      h_ball);
  register_sizes(
      "adaptive_oscillator/fixed",
      [=] {
        return nsts::adaptive_moreau<sc::linear_oscillator_model>(sc::make_linear_oscillator(op),
                                                                  ap);
      },
      sc::linear_oscillator_initial_state(op), h_osc);
  register_sizes(
      "adaptive_oscillator/dynamic",
      [=] { return nsts::adaptive_moreau<osc_d>(nsts_perf::make_dynamic_oscillator(op), ap); },
      osc0, h_osc);
}

}  // namespace

void register_scene_steps();  // scene_steps.cpp

int main(int argc, char** argv) {
  register_all();
  register_scene_steps();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
