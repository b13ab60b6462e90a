// LCP backends: solve time against the problem size, and the bead column's Moreau–Jean step
// against the number of beads (the sparse path with its default backend, block principal
// pivoting).
//
// BM_solve<Backend>/n: one cold solve (no warm start) of a random symmetric positive definite
// Delassus problem W = Gᵀ M⁻¹ G of n contacts (the test catalogue's delassus_spd, planted
// solution with half the contacts pressing). Counters: iterations (pivots, sweeps, Newton
// steps, factorizations) and the shared residual of the answer. A backend that does not solve
// the problem is reported with SkipWithError, never timed as if it had.
//
// BM_bead_rest/N: one step of a column of N beads resting on the ground (every contact active,
// the impulses of the previous step as warm start). BM_bead_landing/N: the average step over
// the column's landing — dropped 5 cm as one block (touching beads), the impact wave, the
// bounces and the settling: 400 steps of h = 1 ms per iteration (time_per_step is the average, in
// seconds).

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include <nsts/nsts.hpp>
#include <nsts/scenes/bead_column.hpp>
#include "lcp_catalogue.hpp"

namespace {

namespace cat = nsts_test::lcp_catalogue;

template <class Backend>
void BM_solve(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const cat::problem p = cat::delassus_spd(n, static_cast<std::uint32_t>(9000 + n));
  const Backend backend{};
  Eigen::VectorXd z;
  nsts::lcp_report rep;
  for (auto _ : state) {
    z.resize(0);
    rep = backend.solve(p.M, p.q, z);
    benchmark::DoNotOptimize(z.data());
    benchmark::ClobberMemory();
  }
  if (!rep.ok()) {
    state.SkipWithError((std::string("not solved: ") + nsts::to_string(rep.status)).c_str());
    return;
  }
  state.counters["iterations"] = rep.iterations;
  state.counters["residual"] = nsts::lcp_residual(p.M, p.q, z).scaled;
}

BENCHMARK_TEMPLATE(BM_solve, nsts::scalar_lcp)->Arg(1);
BENCHMARK_TEMPLATE(BM_solve, nsts::enumerative_lcp<>)->Arg(2)->Arg(4)->Arg(10);
BENCHMARK_TEMPLATE(BM_solve, nsts::lemke_lcp<>)
    ->Arg(2)
    ->Arg(4)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000);
BENCHMARK_TEMPLATE(BM_solve, nsts::block_pivoting_lcp)
    ->Arg(2)
    ->Arg(4)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000);
BENCHMARK_TEMPLATE(BM_solve, nsts::pgs_lcp<>)
    ->Arg(2)
    ->Arg(4)
    ->Arg(10)
    ->Arg(50)
    ->Arg(200)
    ->Arg(1000);
BENCHMARK_TEMPLATE(BM_solve, nsts::newton_lcp<>)->Arg(2)->Arg(4)->Arg(10)->Arg(50)->Arg(200);

// ---- the bead column ------------------------------------------------------------------------

using bead_model = nsts::scenes::bead_column_model;

nsts::scenes::bead_column_parameters compact_column(long beads, double drop) {
  nsts::scenes::bead_column_parameters p;
  p.beads = beads;
  p.d = 0.01;
  p.gap = 0.0;
  p.drop = drop;
  return p;
}

void report_work(benchmark::State& state, const nsts::work_counters& work, long steps) {
  state.counters["lcp_iterations_per_step"] =
      static_cast<double>(work.lcp_iterations) / static_cast<double>(steps);
  state.counters["lcp_solves_per_step"] =
      static_cast<double>(work.lcp_solves) / static_cast<double>(steps);
  state.counters["beads"] = static_cast<double>(state.range(0));
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
}

void BM_bead_rest(benchmark::State& state) {
  const auto p = compact_column(state.range(0), 0.0);
  nsts::moreau_jean<bead_model> st(nsts::scenes::make_bead_column(p));
  auto x = nsts::scenes::bead_column_initial_state(p);
  const double h = 1e-3;
  for (int k = 0; k < 3; ++k) st.step(x, h);  // the impulses settle: warm start from here on
  nsts::work_counters work;
  long steps = 0;
  for (auto _ : state) {
    const auto r = st.step(x, h);
    if (!r.ok()) {
      state.SkipWithError(nsts::to_string(r.status));
      break;
    }
    work += r.work;
    ++steps;
  }
  report_work(state, work, steps);
}
BENCHMARK(BM_bead_rest)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMicrosecond);

void BM_bead_landing(benchmark::State& state) {
  const auto p = compact_column(state.range(0), 0.05);
  const bead_model model = nsts::scenes::make_bead_column(p);
  const auto x0 = nsts::scenes::bead_column_initial_state(p);
  const double h = 1e-3;
  const int sequence = 400;
  nsts::work_counters work;
  long steps = 0;
  for (auto _ : state) {  // one iteration: the whole landing, from a fresh stepper
    nsts::moreau_jean<bead_model> st(model);
    auto x = x0;
    for (int k = 0; k < sequence; ++k) {
      const auto r = st.step(x, h);
      if (!r.ok()) {
        state.SkipWithError(nsts::to_string(r.status));
        return;
      }
      work += r.work;
      ++steps;
    }
    benchmark::DoNotOptimize(x.q.data());
  }
  report_work(state, work, steps);
  state.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_bead_landing)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
