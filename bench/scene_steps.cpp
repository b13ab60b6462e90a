// Per-step cost on the multibody scenes (part of step_bench; see step_bench.cpp for the
// counters): step/<method>/<scene>/<regime>, one iteration a fixed sequence of 16 steps of
// h = 1 ms from a reset state, `time_per_step` the iteration's time over its 16 steps.
//   scenes (nsts/scenes/, default parameters, fixed sizes): column5 (five balls on the ground,
//     ρ = 1/2: 5 DOF, 5 contacts, LTI), block (the rocking block: 3 DOF, 2 nonlinear corner
//     gaps), double_pendulum (M(q), Coriolis forces, one nonlinear contact);
//   regimes: start (the scene's initial state: the column's balls falling apart, the block
//     released on one corner, the pendulum swinging), rest (column and block: the state each
//     stepper itself reaches after 3 s, every contact closed).
//   methods: moreau_jean_theta=0.5, rk_moreau_radau5, half_explicit_rk4 (the names of
//     step_bench.cpp), each at its defaults.

#include <benchmark/benchmark.h>

#include <string>

#include "nsts/nsts.hpp"
#include "nsts/scenes/ball_column.hpp"
#include "nsts/scenes/double_pendulum_wall.hpp"
#include "nsts/scenes/rocking_block.hpp"
#include "step_timing.hpp"

namespace {

namespace sc = nsts::scenes;

constexpr int sequence = 16;
constexpr double h_step = 1e-3;
constexpr double settle_time = 3.0;

template <class Make, int N>
void register_scene_step(const std::string& name, Make make, const nsts::state<N>& start,
                         bool rest) {
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& st) {
    auto s = make();
    nsts::state<N> x0 = start;
    if (rest) {
      while (x0.t < settle_time) {
        if (!s.step(x0, h_step).ok()) {
          st.SkipWithError("the run to rest failed");
          return;
        }
      }
      x0.t = 0.0;
    }
    nsts_bench::time_steps(st, x0, sequence,
                           [&](nsts::state<N>& x, int) { return s.step(x, h_step); });
  });
}

/// The three methods on one scene, in its regimes.
template <class Model, int N>
void register_methods(const std::string& scene, const Model& model, const nsts::state<N>& x0,
                      bool has_rest) {
  const auto both = [&](const std::string& method, auto make) {
    register_scene_step("step/" + method + "/" + scene + "/start", make, x0, false);
    if (has_rest) register_scene_step("step/" + method + "/" + scene + "/rest", make, x0, true);
  };
  both("moreau_jean_theta=0.5", [model] { return nsts::moreau_jean<Model>(model); });
  both("rk_moreau_radau5", [model] { return nsts::rk_moreau<Model, nsts::radau_iia_5>(model); });
  both("half_explicit_rk4",
       [model] { return nsts::half_explicit_rk_moreau<Model, nsts::classical_rk4>(model); });
}

}  // namespace

/// Registers the multibody scenes' benchmarks (called by step_bench's main).
void register_scene_steps() {
  const sc::ball_column_parameters cp;
  register_methods("column5", sc::make_ball_column<5>(cp), sc::ball_column_initial_state<5>(cp),
                   true);
  const sc::rocking_block_parameters bp;
  register_methods("block", sc::make_rocking_block(bp), sc::rocking_block_initial_state(bp), true);
  const sc::double_pendulum_wall_parameters pp;
  register_methods("double_pendulum", sc::make_double_pendulum_wall(pp),
                   sc::double_pendulum_wall_initial_state(pp), false);
}
