#pragma once
// The timed loop and the counters shared by step_bench's files (step_bench.cpp,
// scene_steps.cpp).

#include <benchmark/benchmark.h>

#include "nsts/core/state.hpp"
#include "nsts/core/status.hpp"

namespace nsts_bench {

/// The work counters per step, and `time_per_step` (seconds, kIsRate | kInvert: the
/// iterations' time over their `steps`).
inline void report_work(benchmark::State& st, const nsts::work_counters& w, long steps) {
  const auto per = [steps](long n) { return static_cast<double>(n) / static_cast<double>(steps); };
  st.counters["force_evaluations_per_step"] = per(w.force_evaluations);
  st.counters["lcp_solves_per_step"] = per(w.lcp_solves);
  st.counters["lcp_iterations_per_step"] = per(w.lcp_iterations);
  st.counters["newton_iterations_per_step"] = per(w.newton_iterations);
  st.counters["rk_steps_per_step"] = per(w.rk_steps);
  st.counters["rejected_per_step"] = per(w.rejected_steps);
  st.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// The benchmark's iterations: each resets the state to `x0` (an assignment into one kept
/// state: no allocation for run-time sizes) and takes `count` steps, `step(x, k)` the k-th;
/// a failed step ends the benchmark with SkipWithError. Then report_work.
template <int N, class Step>
void time_steps(benchmark::State& st, const nsts::state<N>& x0, int count, Step step) {
  nsts::work_counters work;
  long steps = 0;
  nsts::state<N> x = x0;
  for (auto _ : st) {
    x = x0;
    for (int k = 0; k < count; ++k) {
      const nsts::step_result r = step(x, k);
      if (!r.ok()) {
        st.SkipWithError(nsts::to_string(r.status));
        return;
      }
      work += r.work;
    }
    steps += count;
    benchmark::DoNotOptimize(x.q.data());
    benchmark::ClobberMemory();
  }
  report_work(st, work, steps);
}

}  // namespace nsts_bench
