// LCP backends: solve time against the problem size, and the bead column's Moreau–Jean step
// against the number of beads (the sparse path with its default backend, block principal
// pivoting).
//
// BM_solve<Backend>/n: one cold solve (no warm start) of a random symmetric positive definite
// Delassus problem W = Gᵀ M⁻¹ G of n contacts (the test catalogue's delassus_spd, planted
// solution with half the contacts pressing). Counters: iterations (pivots, sweeps, Newton
// steps, factorizations) and the shared residual of the answer (`residual` the data-relative
// measure, `residual_scaled` the componentwise one). A backend that does not solve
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
#include <vector>

#include <nsts/nsts.hpp>
#include <nsts/scenes/bead_column.hpp>
#include "lcp_catalogue.hpp"

namespace {

namespace cat = nsts_test::lcp_catalogue;

/// The timed loop shared by the solve benchmarks: cold solves of `W z + q` (W dense or
/// sparse); a backend that does not solve the problem is reported, not timed as a success.
template <class Backend, class MatW>
void time_solves(benchmark::State& state, const MatW& W, const Eigen::VectorXd& q) {
  const Backend backend{};
  Eigen::VectorXd z;
  nsts::lcp_report rep;
  for (auto _ : state) {
    z.resize(0);
    rep = backend.solve(W, q, z);
    benchmark::DoNotOptimize(z.data());
    benchmark::ClobberMemory();
  }
  if (!rep.ok()) {
    state.SkipWithError((std::string("not solved: ") + nsts::to_string(rep.status)).c_str());
    return;
  }
  state.counters["iterations"] = rep.iterations;
  const nsts::lcp_residual_value r = nsts::lcp_residual(W, q, z);
  state.counters["residual"] = r.relative;
  state.counters["residual_scaled"] = r.scaled;
}

template <class Backend>
void BM_solve(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const cat::problem p = cat::delassus_spd(n, static_cast<std::uint32_t>(9000 + n));
  time_solves<Backend>(state, p.M, p.q);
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

// BM_solve_p<Backend>/n: the same on a random non-symmetric P-matrix with an indefinite
// symmetric part (the catalogue's dominant_p_matrix: strictly diagonally dominant rows, so PGS
// with ω = 1 converges too).
template <class Backend>
void BM_solve_p(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const cat::problem p = cat::dominant_p_matrix(n, static_cast<std::uint32_t>(7000 + n));
  time_solves<Backend>(state, p.M, p.q);
}

BENCHMARK_TEMPLATE(BM_solve_p, nsts::enumerative_lcp<>)->Arg(4)->Arg(10);
BENCHMARK_TEMPLATE(BM_solve_p, nsts::lemke_lcp<>)->RangeMultiplier(4)->Range(4, 256);
BENCHMARK_TEMPLATE(BM_solve_p, nsts::block_pivoting_lcp)->RangeMultiplier(4)->Range(4, 256);
BENCHMARK_TEMPLATE(BM_solve_p, nsts::pgs_lcp<>)->RangeMultiplier(4)->Range(4, 256);
BENCHMARK_TEMPLATE(BM_solve_p, nsts::newton_lcp<>)->RangeMultiplier(4)->Range(4, 256);

// BM_solve_sparse<Backend>/n: a sparse SPD problem of n contacts coupled on a square grid (the
// 5-point stencil W = (4 + σ) I − A_grid, σ = 1/2: an M-matrix, bandwidth √n, like the
// Delassus matrix of a layer of particles), q uniform in [−1, 1]; W stored as an
// Eigen::SparseMatrix. Cold solves.
Eigen::SparseMatrix<double> grid_delassus(Eigen::Index n) {
  const auto side = static_cast<Eigen::Index>(std::lround(std::sqrt(static_cast<double>(n))));
  const Eigen::Index m = side * side;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < side; ++i) {
    for (Eigen::Index j = 0; j < side; ++j) {
      const Eigen::Index k = i * side + j;
      t.emplace_back(k, k, 4.5);
      if (j + 1 < side) {
        t.emplace_back(k, k + 1, -1.0);
        t.emplace_back(k + 1, k, -1.0);
      }
      if (i + 1 < side) {
        t.emplace_back(k, k + side, -1.0);
        t.emplace_back(k + side, k, -1.0);
      }
    }
  }
  Eigen::SparseMatrix<double> W(m, m);
  W.setFromTriplets(t.begin(), t.end());
  return W;
}

template <class Backend>
void BM_solve_sparse(benchmark::State& state) {
  const Eigen::SparseMatrix<double> W = grid_delassus(state.range(0));
  cat::rng r(static_cast<std::uint32_t>(5000 + W.rows()));
  const Eigen::VectorXd q = r.vector(W.rows(), -1.0, 1.0);
  time_solves<Backend>(state, W, q);
  state.counters["n"] = static_cast<double>(W.rows());
}

BENCHMARK_TEMPLATE(BM_solve_sparse, nsts::block_pivoting_lcp)
    ->Arg(100)
    ->Arg(1024)
    ->Arg(10000)
    ->Arg(99856)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_solve_sparse, nsts::sparse_pgs_lcp)
    ->Arg(100)
    ->Arg(1024)
    ->Arg(10000)
    ->Arg(99856)
    ->Unit(benchmark::kMillisecond);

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
