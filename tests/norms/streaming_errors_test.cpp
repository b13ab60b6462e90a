// The streaming error measurement (streaming_hausdorff.hpp, streaming_errors.hpp) against the
// in-memory one (hausdorff_distance of grid_graph and sampled_graph, measure_errors): the exact
// graph's points in the same order, the same distance on one chunk and within the tolerance on
// many, bounded memory, and the two documented departures (a long smooth piece cut at the
// memory bound, a distance wider than the windows) reported.

#include "nsts/norms/streaming_errors.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "nsts/integrate/integrate_adaptive.hpp"
#include "nsts/integrate/integrate_const.hpp"
#include "nsts/integrate/observers.hpp"
#include "nsts/integrators/adaptive_moreau.hpp"
#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/integrators/rk_moreau.hpp"
#include "nsts/norms/hausdorff.hpp"
#include "nsts/norms/solution_errors.hpp"
#include "nsts/scenes/bouncing_ball.hpp"
#include "nsts/scenes/bouncing_ball_exact.hpp"
#include "nsts/scenes/linear_oscillator.hpp"
#include "nsts/scenes/linear_oscillator_exact.hpp"

namespace {

using nsts::graph;
using nsts::graph_point;
using nsts_test::throws_naming;

const double tol = nsts::hausdorff_default_tolerance;

using function = std::function<double(double)>;

// A numerical graph (t_i, x_i) and an exact solution to sample on [t_0, t_N].
struct measurement {
  std::string name;
  std::vector<double> t, x;
  function x_minus, x_plus;
  std::vector<double> breakpoints;
  double spacing;
};

double in_memory(const measurement& m) {
  return nsts::hausdorff_distance(
      nsts::grid_graph(m.t, m.x),
      nsts::sampled_graph(m.x_minus, m.x_plus, m.breakpoints, m.t.front(), m.t.back(),
                          m.spacing));
}

nsts::streaming_hausdorff<function, function> streamed(
    const measurement& m, const nsts::streaming_hausdorff_parameters& p = {}) {
  nsts::streaming_hausdorff<function, function> s(m.x_minus, m.x_plus, m.breakpoints, m.spacing,
                                                  p);
  for (std::size_t i = 0; i < m.t.size(); ++i) s.add(m.t[i], m.x[i]);
  s.finish();
  return s;
}

nsts::streaming_hausdorff_parameters small_chunks(std::size_t chunk, std::size_t history = 3) {
  nsts::streaming_hausdorff_parameters p;
  p.chunk_segments = chunk;
  p.history_points = history;
  return p;
}

// A step function with its jumps (the left and right limits differ there).
struct step_function {
  std::vector<double> jumps;
  std::vector<double> values;  // values[k] on (jumps[k−1], jumps[k])
  double at(double t, bool right) const {
    const auto k = right ? std::upper_bound(jumps.begin(), jumps.end(), t) - jumps.begin()
                         : std::lower_bound(jumps.begin(), jumps.end(), t) - jumps.begin();
    return values[static_cast<std::size_t>(k)];
  }
};

// The cases: the hausdorff tests' kinds of graphs (random step functions against their
// interpolants on random grids, a sine offset, a square wave with its jumps mid-cell, a ramp
// against a jump, breakpoints on the ends and outside), each as a grid and an exact solution.
std::vector<measurement> cases() {
  std::vector<measurement> out;
  std::mt19937 rng(2012);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    step_function f;
    for (int k = 0; k < 4; ++k) f.jumps.push_back(0.1 + 1.8 * unit(rng));
    std::sort(f.jumps.begin(), f.jumps.end());
    for (int k = 0; k <= 4; ++k) f.values.push_back(2.0 * unit(rng) - 1.0);
    measurement m;
    m.name = "random step " + std::to_string(trial);
    for (double t = 0.0; t < 2.0; t += 0.02 + 0.13 * unit(rng)) {
      m.t.push_back(t);
      m.x.push_back(f.at(t, true) + 0.05 * (unit(rng) - 0.5));
    }
    m.t.push_back(2.0);
    m.x.push_back(f.at(2.0, true));
    m.x_minus = [f](double t) { return f.at(t, false); };
    m.x_plus = [f](double t) { return f.at(t, true); };
    m.breakpoints = f.jumps;
    m.spacing = 0.01;
    out.push_back(m);
  }
  {
    measurement m;
    m.name = "sine + 1e-3";
    for (int i = 0; i <= 2000; ++i) {
      m.t.push_back(10.0 * i / 2000.0);
      m.x.push_back(std::sin(m.t.back()) + 1e-3);
    }
    m.x_minus = m.x_plus = [](double s) { return std::sin(s); };
    m.spacing = 1e-3;
    out.push_back(m);
  }
  {
    const double h = 1e-2;
    step_function wave;
    for (int k = 1; k < 10; ++k) wave.jumps.push_back(k + h / 2);
    for (int k = 0; k < 10; ++k) wave.values.push_back(k % 2 == 0 ? 0.0 : 1.0);
    measurement m;
    m.name = "square wave";
    for (int i = 0; i <= 1000; ++i) {
      m.t.push_back(i * h);
      m.x.push_back(wave.at(m.t.back(), true));
    }
    m.x_minus = [wave](double t) { return wave.at(t, false); };
    m.x_plus = [wave](double t) { return wave.at(t, true); };
    m.breakpoints = wave.jumps;
    m.spacing = h;
    out.push_back(m);
  }
  {
    measurement m;
    m.name = "ramp against a jump";
    m.t = {0.0, 0.95, 1.05, 2.0};
    m.x = {0.0, 0.0, 1.0, 1.0};
    m.x_minus = [](double t) { return t <= 1.0 ? 0.0 : 1.0; };
    m.x_plus = [](double t) { return t < 1.0 ? 0.0 : 1.0; };
    m.breakpoints = {1.0};
    m.spacing = 0.1;
    out.push_back(m);
  }
  {
    // Breakpoints before t0, at t0, at t1 and after: each limit as sampled_graph takes it.
    measurement m;
    m.name = "breakpoints on the ends";
    for (int i = 0; i <= 40; ++i) {
      m.t.push_back(0.5 + 0.025 * i);
      m.x.push_back(std::cos(3.0 * m.t.back()));
    }
    m.x_minus = [](double t) { return std::cos(3.0 * t) - (t >= 0.5 ? 0.25 : 0.0); };
    m.x_plus = [](double t) { return std::cos(3.0 * t) + (t <= 1.5 ? 0.25 : 0.0); };
    m.breakpoints = {0.1, 0.5, 1.0, 1.5, 2.5};
    m.spacing = 0.004;
    out.push_back(m);
  }
  return out;
}

// The cursor yields sampled_graph's points, in order, while t1 is revealed a grid time at a
// time: every point as it becomes final, none that a later t1 could change.
TEST(SampledGraphCursor, YieldsTheSampledGraphWhileT1IsUnknown) {
  for (const measurement& m : cases()) {
    SCOPED_TRACE(m.name);
    const graph reference = nsts::sampled_graph(m.x_minus, m.x_plus, m.breakpoints, m.t.front(),
                                                m.t.back(), m.spacing);
    nsts::detail::sampled_graph_cursor<function, function> cursor(m.x_minus, m.x_plus,
                                                                  m.breakpoints, m.spacing);
    cursor.start(m.t.front());
    graph produced;
    graph_point p{};
    for (std::size_t i = 0; i < m.t.size(); ++i) {
      const bool last = i + 1 == m.t.size();
      while (cursor.next(m.t[i], last, p)) {
        EXPECT_LE(p.t, m.t[i]) << "a point beyond the time reached";
        produced.push_back(p);
      }
    }
    EXPECT_TRUE(cursor.done());
    ASSERT_EQ(produced.size(), reference.size());
    for (std::size_t k = 0; k < reference.size(); ++k) {
      EXPECT_EQ(produced[k].t, reference[k].t) << k;
      EXPECT_EQ(produced[k].x, reference[k].x) << k;
    }
  }
}

// One chunk (the default size holds these graphs): the same computation, the same bits.
TEST(StreamingHausdorff, EqualsTheInMemoryDistanceOnOneChunk) {
  for (const measurement& m : cases()) {
    SCOPED_TRACE(m.name);
    const auto s = streamed(m);
    EXPECT_EQ(s.value(), in_memory(m));
    EXPECT_EQ(s.chunks(), 1u);
    EXPECT_TRUE(s.exact());
    EXPECT_EQ(s.lower_bound(), s.value());
  }
}

// Many chunks (down to one segment each) against windows of the other graph: the value has
// the in-memory guarantee, so the two agree to the tolerance. (The history kept, 500 points,
// holds what the windows need when the distance found jumps; see the bounds test below for
// what happens when it does not.)
TEST(StreamingHausdorff, AgreesWithTheInMemoryDistanceOnManyChunks) {
  for (const measurement& m : cases()) {
    SCOPED_TRACE(m.name);
    const double reference = in_memory(m);
    for (std::size_t chunk : {1u, 3u, 17u, 200u}) {
      const auto s = streamed(m, small_chunks(chunk, 500));
      EXPECT_NEAR(s.value(), reference, tol) << "chunk " << chunk;
      EXPECT_TRUE(s.exact()) << "chunk " << chunk;
      if (chunk < 17) {
        EXPECT_GT(s.chunks(), 3u) << "chunk " << chunk;
      }
    }
  }
}

// The points held stay within the memory bound whatever the length of the graphs: 10⁴ and
// 4·10⁴ grid points hold the same at most (a chunk, the windows, the history).
TEST(StreamingHausdorff, MemoryDoesNotGrowWithTheNumberOfPoints) {
  std::vector<std::size_t> peaks;
  for (int n : {10000, 40000}) {
    measurement m;
    m.name = "sine, " + std::to_string(n) + " points";
    for (int i = 0; i <= n; ++i) {
      m.t.push_back(1e-2 * i);
      m.x.push_back(std::sin(m.t.back()) + 1e-4 * std::cos(37.0 * m.t.back()));
    }
    m.x_minus = m.x_plus = [](double s) { return std::sin(s); };
    for (int k = 1; k < n / 500; ++k) m.breakpoints.push_back(5.0 * k + 0.123);  // kinks
    m.spacing = 1e-2 / 8;
    nsts::streaming_hausdorff_parameters p = small_chunks(256, 64);
    p.max_buffered_points = 4096;
    p.kept_points = 4096;
    const auto s = streamed(m, p);
    EXPECT_NEAR(s.value(), in_memory(m), tol) << m.name;
    EXPECT_TRUE(s.exact());
    EXPECT_EQ(s.forced_knots(), 0u);
    EXPECT_LE(s.peak_buffered_points(), 2 * p.max_buffered_points + p.kept_points) << m.name;
    peaks.push_back(s.peak_buffered_points());
  }
  EXPECT_LE(peaks[1], peaks[0] + 4096) << "the peak grew with the number of points";
}

// A smooth piece of the exact solution longer than the numerical points held (the ball at rest,
// say): it is cut at the memory bound, the exact graph sampled at other points there, and the
// distance agrees to the chord error of the sampling (spacing²/8 · max|x''|).
TEST(StreamingHausdorff, ALongSmoothPieceIsCutAtTheMemoryBound) {
  measurement m;
  m.name = "one long piece";
  for (int i = 0; i <= 20000; ++i) {
    m.t.push_back(1e-2 * i);
    m.x.push_back(std::sin(m.t.back()) + 1e-3);
  }
  m.x_minus = m.x_plus = [](double s) { return std::sin(s); };
  m.spacing = 2.5e-3;
  nsts::streaming_hausdorff_parameters p = small_chunks(64, 16);
  p.max_buffered_points = 1024;
  p.kept_points = 1024;
  const auto s = streamed(m, p);
  EXPECT_GT(s.forced_knots(), 5u);
  EXPECT_TRUE(s.exact());
  EXPECT_NEAR(s.value(), in_memory(m), m.spacing * m.spacing / 8 + tol);
  EXPECT_LE(s.peak_buffered_points(), 2 * p.max_buffered_points + p.kept_points);
}

// A distance wider in time than the windows can hold: a jump at t = 50 in the exact solution,
// 20 later in the numerical one (d_H = 20 − the ramp's half cell, the vertical segment's middle
// to the delayed ramp). With 256 points held (25 time units of grid, 3 of exact samples) no
// window reaches: the value is reported as an upper bound, with a lower bound below the truth.
TEST(StreamingHausdorff, ADistanceWiderThanTheWindowsIsReportedAsBounds) {
  measurement m;
  m.name = "delayed jump";
  for (int i = 0; i <= 1000; ++i) {
    m.t.push_back(0.1 * i);
    m.x.push_back(m.t.back() < 70.0 - 1e-9 ? 0.0 : 100.0);
  }
  m.x_minus = [](double t) { return t <= 50.0 ? 0.0 : 100.0; };
  m.x_plus = [](double t) { return t < 50.0 ? 0.0 : 100.0; };
  m.breakpoints = {50.0};
  m.spacing = 0.0125;
  const double reference = in_memory(m);
  EXPECT_GT(reference, 19.0);
  nsts::streaming_hausdorff_parameters p = small_chunks(32, 8);
  p.max_buffered_points = 256;
  const auto s = streamed(m, p);
  EXPECT_FALSE(s.exact());
  EXPECT_GE(s.value(), reference - tol);
  EXPECT_LE(s.lower_bound(), reference + tol);
  EXPECT_GT(s.lower_bound(), 0.0);
  // With room for the windows (and the history they reach back to) the same stream is
  // measured exactly.
  p.max_buffered_points = 1 << 16;
  p.history_points = 1 << 14;
  const auto wide = streamed(m, p);
  EXPECT_TRUE(wide.exact());
  EXPECT_NEAR(wide.value(), reference, tol);
}

TEST(StreamingHausdorff, RejectsBadInputNamingIt) {
  const function zero = [](double) { return 0.0; };
  using S = nsts::streaming_hausdorff<function, function>;
  EXPECT_TRUE(throws_naming([&] { S s(zero, zero, {}, 0.0); }, "max_spacing = 0"));
  EXPECT_TRUE(throws_naming([&] { S s(zero, zero, {0.5, 0.2}, 0.1); }, "breakpoints[1]"));
  EXPECT_TRUE(throws_naming([&] { S s(zero, zero, {}, 0.1, small_chunks(0)); }, "chunk_segments"));
  nsts::streaming_hausdorff_parameters p;
  p.max_buffered_points = 10;
  EXPECT_TRUE(throws_naming([&] { S s(zero, zero, {}, 0.1, p); }, "max_buffered_points"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(zero, zero, {}, 0.1);
        s.add(1.0, 0.0);
        s.add(0.5, 0.0);
      },
      "t[1] = 0.5: must be >= t[0] = 1"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(zero, zero, {}, 0.1);
        s.add(0.0, std::nan(""));
      },
      "x[0] = nan"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(zero, zero, {}, 0.1);
        s.add(1.0, 0.0);
        s.finish();
      },
      "t1 = 1"));
  EXPECT_TRUE(throws_naming(
      [&] {
        const function bad = [](double t) { return t > 0.5 ? std::nan("") : 0.0; };
        S s(bad, bad, {}, 0.1);
        s.add(0.0, 0.0);
        s.add(1.0, 0.0);
        s.finish();
      },
      "x_plus("));
}

// ---- the solution errors -----------------------------------------------------------------

TEST(StreamingGridNorms, AreTheGridNorms) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> t{0.0}, e{0.3};
  while (t.size() < 5000) {
    t.push_back(t.back() + 1e-3 * (0.1 + unit(rng)));
    e.push_back(unit(rng) - 0.5);
  }
  nsts::streaming_grid_norms s;
  for (std::size_t i = 0; i < t.size(); ++i) s.add(t[i], e[i]);
  EXPECT_NEAR(s.l1(), nsts::grid_lp_norm(t, e, 1.0), 1e-14 * s.l1());
  EXPECT_EQ(s.uniform(), nsts::grid_uniform_norm(e));
  nsts::streaming_grid_norms bad;
  bad.add(1.0, 0.0);
  EXPECT_TRUE(throws_naming([&] { bad.add(1.0, 0.0); }, "t[1] = 1: must be > t[0] = 1"));
  EXPECT_TRUE(throws_naming([&] { bad.add(2.0, HUGE_VAL, "e_q"); }, "e_q[1] = inf"));
  EXPECT_TRUE(throws_naming([&] { (void)nsts::streaming_grid_norms().l1(); }, "t.size()"));
}

// Every error of measure_errors on runs of the ball and the oscillators (constant steps of
// Moreau–Jean and Radau IIA 5, adaptive steps): the uniform norms and the Hausdorff distance
// bit for bit (one chunk), the L1 norms to round-off; on many chunks the Hausdorff distance to
// its tolerance.
template <class Exact, class Run>
void expect_same_errors(const Exact& exact, double spacing, Run run, const std::string& name) {
  SCOPED_TRACE(name);
  nsts::trajectory<1> traj;
  nsts::streaming_solution_errors<Exact> one(exact, spacing);
  nsts::streaming_solution_errors<Exact> many(exact, spacing, small_chunks(50, 1000));
  run([&](const nsts::state<1>& x) {
    traj(x);
    one.add(x.t, x.q(0), x.v(0));
    many.add(x.t, x.q(0), x.v(0));
  });
  const nsts::solution_errors e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact,
                                                       spacing);
  const nsts::solution_errors s = one.finish();
  const nsts::solution_errors c = many.finish();
  // (measure_errors' plain sum has a rounding error of up to about N ε relative)
  const double round_off = 1e-16 * static_cast<double>(traj.size());
  EXPECT_NEAR(s.q_L1, e.q_L1, round_off * e.q_L1);
  EXPECT_NEAR(s.v_L1, e.v_L1, round_off * e.v_L1);
  EXPECT_EQ(s.q_uniform, e.q_uniform);
  EXPECT_EQ(s.v_uniform, e.v_uniform);
  EXPECT_EQ(s.q_hausdorff, e.q_hausdorff);
  EXPECT_EQ(one.hausdorff().chunks(), 1u);
  EXPECT_TRUE(one.hausdorff_exact());
  EXPECT_NEAR(c.q_hausdorff, e.q_hausdorff, tol);
  EXPECT_GT(many.hausdorff().chunks(), 5u);
  EXPECT_EQ(c.q_uniform, e.q_uniform);
}

TEST(StreamingSolutionErrors, AreMeasureErrorsOnBallAndOscillatorRuns) {
  namespace sc = nsts::scenes;
  const double T = 5.0;
  const sc::bouncing_ball_exact ball(sc::bouncing_ball_parameters{}, T);
  sc::linear_oscillator_parameters loaded;
  loaded.f = -1.0;
  const sc::linear_oscillator_exact oscillator(sc::linear_oscillator_parameters{}, T);
  const sc::linear_oscillator_exact loaded_oscillator(loaded, T);
  for (double h : {1.0 / 16, 1.0 / 256, 1.0 / 1024}) {
    for (double theta : {0.5, 1.0}) {
      const std::string what = "h = " + std::to_string(h) + ", theta = " + std::to_string(theta);
      const double spacing = std::min(h, 1e-3) / 8;
      const auto moreau = [&](const auto& model, auto x) {
        return [model, x, h, theta, T](auto observer) mutable {
          nsts::moreau_jean<std::decay_t<decltype(model)>> st(model, {theta, 0.5});
          nsts::integrate_const(st, x, T, h, observer);
        };
      };
      expect_same_errors(ball, spacing,
                         moreau(sc::make_bouncing_ball(), sc::bouncing_ball_initial_state()),
                         "ball, " + what);
      expect_same_errors(
          oscillator, spacing,
          moreau(sc::make_linear_oscillator(), sc::linear_oscillator_initial_state()),
          "oscillator, " + what);
      expect_same_errors(
          loaded_oscillator, spacing,
          moreau(sc::make_linear_oscillator(loaded), sc::linear_oscillator_initial_state(loaded)),
          "loaded oscillator, " + what);
    }
  }
  expect_same_errors(
      ball, 1.0 / 128,
      [&](auto observer) {
        nsts::rk_moreau<sc::bouncing_ball_model, nsts::radau_iia_5> st(sc::make_bouncing_ball());
        auto x = sc::bouncing_ball_initial_state();
        nsts::integrate_const(st, x, T, 1.0 / 16, observer);
      },
      "ball, radau5");
  expect_same_errors(
      ball, 1e-3 / 8,
      [&](auto observer) {
        nsts::adaptive_moreau_parameters ap;
        ap.atol = ap.rtol = 1e-5;
        nsts::adaptive_moreau<sc::bouncing_ball_model> st(sc::make_bouncing_ball(), ap);
        auto x = sc::bouncing_ball_initial_state();
        nsts::integrate_adaptive(st, x, T, 1e-3, observer);
      },
      "ball, adaptive");
}

// A long run at rest (the ball after its accumulation, to T = 200): with a small memory bound
// the rest phase is cut at it, the points held stay within it, and the errors are those of
// the in-memory measurement (the rest is q = 0 whatever the sampling).
TEST(StreamingSolutionErrors, MemoryIsBoundedOnALongRun) {
  namespace sc = nsts::scenes;
  const double T = 200.0, h = 1.0 / 256;
  const sc::bouncing_ball_exact ball(sc::bouncing_ball_parameters{}, T);
  nsts::streaming_hausdorff_parameters p = small_chunks(1024, 256);
  p.max_buffered_points = 8192;
  p.kept_points = 8192;
  nsts::streaming_solution_errors<sc::bouncing_ball_exact> s(ball, h / 8, p);
  nsts::trajectory<1> traj;
  nsts::moreau_jean<sc::bouncing_ball_model> st(sc::make_bouncing_ball());
  auto x = sc::bouncing_ball_initial_state();
  nsts::integrate_const(st, x, T, h, [&](const nsts::state<1>& y) {
    traj(y);
    s.add(y.t, y.q(0), y.v(0));
  });
  const auto e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), ball, h / 8);
  const auto r = s.finish();
  EXPECT_EQ(r.q_uniform, e.q_uniform);
  EXPECT_NEAR(r.q_L1, e.q_L1, 1e-16 * static_cast<double>(traj.size()) * e.q_L1);
  EXPECT_NEAR(r.q_hausdorff, e.q_hausdorff, tol);
  EXPECT_TRUE(s.hausdorff_exact());
  EXPECT_GT(s.hausdorff().forced_knots(), 0u);
  EXPECT_LE(s.hausdorff().peak_buffered_points(), 2 * p.max_buffered_points + p.kept_points);
  // In memory: the trajectory and 8 samples of the exact graph per step.
  EXPECT_LT(20 * s.hausdorff().peak_buffered_points(), 9 * traj.size());
}

// A run that blew up (θ = 0 on the oscillator with h = 3: |q| reaches 4e307 at t = 2163): its
// distances are far wider in time than the windows, and the measurement must still finish with
// the in-memory value, reported as an upper bound with a lower one below it (it once waited
// for points that could not come and returned 0). The L1 norm overflows to +∞, not NaN.
TEST(StreamingSolutionErrors, ARunThatBlewUpIsMeasuredAsBounds) {
  namespace sc = nsts::scenes;
  const double T = 3000.0, h = 3.0, spacing = 0.01;
  const sc::linear_oscillator_exact exact(sc::linear_oscillator_parameters{}, T);
  nsts::moreau_jean<sc::linear_oscillator_model> st(sc::make_linear_oscillator(), {0.0, 0.5});
  auto x = sc::linear_oscillator_initial_state();
  nsts::trajectory<1> traj;
  nsts::streaming_hausdorff_parameters p;
  p.window_points = 1024;  // (the default's windows would hold the whole of this short run)
  nsts::streaming_solution_errors<sc::linear_oscillator_exact> s(exact, spacing, p);
  const auto res = nsts::integrate_const(st, x, T, h, [&](const nsts::state<1>& y) {
    traj(y);
    s.add(y.t, y.q(0), y.v(0));
  });
  ASSERT_EQ(res.status, nsts::step_status::non_finite);
  const auto e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, spacing);
  const auto r = s.finish();
  EXPECT_GT(e.q_hausdorff, 1e300);
  EXPECT_FALSE(s.hausdorff_exact());
  EXPECT_GE(r.q_hausdorff, e.q_hausdorff * (1 - 1e-15));
  EXPECT_LE(r.q_hausdorff, e.q_hausdorff * (1 + 1e-15));
  EXPECT_GT(s.hausdorff_lower_bound(), 0.0);
  EXPECT_LE(s.hausdorff_lower_bound(), e.q_hausdorff);
  EXPECT_EQ(r.q_uniform, e.q_uniform);
  EXPECT_EQ(r.q_L1, HUGE_VAL);
  EXPECT_EQ(e.q_L1, HUGE_VAL);
}

TEST(StreamingSolutionErrors, RejectsBadInputNamingIt) {
  const nsts::scenes::bouncing_ball_exact ball(nsts::scenes::bouncing_ball_parameters{}, 5.0);
  using S = nsts::streaming_solution_errors<nsts::scenes::bouncing_ball_exact>;
  EXPECT_TRUE(throws_naming([&] { S s(ball, 0.0); }, "sample_spacing = 0"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(ball, 0.01);
        s.add(0.0, 1.0, 0.0);
        s.finish();
      },
      "t.size() = 1"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(ball, 0.01);
        s.add(0.5, 1.0, 0.0);
        s.add(0.25, 1.0, 0.0);
      },
      "t[1] = 0.25: must be > t[0] = 0.5"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(ball, 0.01);
        s.add(0.0, HUGE_VAL, 0.0);
      },
      "q[0] = inf"));
  EXPECT_TRUE(throws_naming(
      [&] {
        S s(ball, 0.01);
        s.add(0.0, 1.0, std::nan(""));
      },
      "v[0] = nan"));
}

}  // namespace
