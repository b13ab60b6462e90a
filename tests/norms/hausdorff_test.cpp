#include "nsts/norms/hausdorff.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace {

using nsts_test::nan;
using nsts_test::throws_naming;

using nsts::graph;
using nsts::hausdorff_distance;

const double tol = nsts::hausdorff_default_tolerance;

// A step from 0 to `height` at time `t_jump` on [0, 2], its jump filled in.
graph step(double t_jump, double height, double offset = 0.0) {
  return {{0.0, offset}, {t_jump, offset}, {t_jump, offset + height}, {2.0, offset + height}};
}

// Brute-force reference: both polylines sampled with max-metric spacing ≤ eta (vertices
// included), then the Hausdorff distance of the two point clouds. Every point of a polyline is
// within eta/2 of its cloud, so the result is within eta/2 of the polylines' distance.
std::vector<nsts::graph_point> densify(const graph& g, double eta) {
  std::vector<nsts::graph_point> cloud{g.front()};
  for (std::size_t k = 0; k + 1 < g.size(); ++k) {
    const double length = std::max(std::abs(g[k + 1].t - g[k].t), std::abs(g[k + 1].x - g[k].x));
    const auto n = static_cast<std::size_t>(std::ceil(length / eta));
    for (std::size_t i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / static_cast<double>(n);
      cloud.push_back({g[k].t + s * (g[k + 1].t - g[k].t), g[k].x + s * (g[k + 1].x - g[k].x)});
    }
  }
  return cloud;
}

double cloud_distance(const nsts::graph_point& p, const std::vector<nsts::graph_point>& cloud) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& q : cloud) {
    d = std::min(d, std::max(std::abs(p.t - q.t), std::abs(p.x - q.x)));
  }
  return d;
}

double directed_cloud_distance(const std::vector<nsts::graph_point>& a,
                               const std::vector<nsts::graph_point>& b) {
  double d = 0.0;
  for (const auto& p : a) {
    d = std::max(d, cloud_distance(p, b));
  }
  return d;
}

graph random_graph(std::mt19937& rng, std::size_t points) {
  std::uniform_real_distribution<double> step_length(0.0, 0.3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::bernoulli_distribution vertical(0.25);
  graph g{{0.0, value(rng)}};
  while (g.size() < points) {
    const double dt = vertical(rng) ? 0.0 : step_length(rng);
    g.push_back({g.back().t + dt, value(rng)});
  }
  return g;
}

TEST(HausdorffDistance, GraphIsAtZeroDistanceFromItself) {
  std::mt19937 rng(7);
  const graph g = random_graph(rng, 50);
  EXPECT_LE(hausdorff_distance(g, g), 1e-15);
}

TEST(HausdorffDistance, OnePointGraphs) {
  EXPECT_DOUBLE_EQ(hausdorff_distance({{0.0, 0.0}}, {{1.0, 0.5}}), 1.0);
  // The point is 0.2 above the segment; the segment's end (0, 0) is max(0.5, 0.2) from it.
  EXPECT_DOUBLE_EQ(hausdorff_distance({{0.5, 0.2}}, {{0.0, 0.0}, {1.0, 0.0}}), 0.5);
}

// A jump at 1 against the same jump at 1 + δ: min(δ, height), by the case analysis of the
// vertical segment's points (1, y): distance min(y, δ).
TEST(HausdorffDistance, JumpShiftedInTime) {
  EXPECT_NEAR(hausdorff_distance(step(1.0, 1.0), step(1.05, 1.0)), 0.05, tol);
  EXPECT_NEAR(hausdorff_distance(step(1.0, 0.02), step(1.05, 0.02)), 0.02, tol);
  EXPECT_NEAR(hausdorff_distance(step(1.0, -1.0), step(0.9, -1.0)), 0.1, tol);
}

// The same step shifted up by c: every point of one is c from the other (the other's vertical
// segment is no closer: it sits at t = 1, with x ≥ c for the points below).
TEST(HausdorffDistance, VerticalOffset) {
  EXPECT_NEAR(hausdorff_distance(step(1.0, 1.0), step(1.0, 1.0, 0.1)), 0.1, tol);
  EXPECT_NEAR(hausdorff_distance({{0.0, 0.0}, {3.0, 0.0}}, {{0.0, 0.25}, {3.0, 0.25}}), 0.25, tol);
}

TEST(HausdorffDistance, IsSymmetric) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const graph a = random_graph(rng, 12);
    const graph b = random_graph(rng, 9);
    EXPECT_NEAR(hausdorff_distance(a, b), hausdorff_distance(b, a), 2 * tol);
  }
}

// A "U" (verticals at t = 0 and 2 over x ∈ [0, 1], bottom at x = 0, an extra vertex at
// t = 0.3) against a "∩" (verticals over x ∈ [0, 1.5], top at x = 1.5). From the bottom point
// (t, 0) the distance is min(t, 2 − t, 1.5); from the top point (t, 1.5) it is
// min(max(t, 0.5), max(2 − t, 0.5)). Both peak at t = 1 with value 1, in the middle of a
// segment, while every vertex is within 0.5 of the other graph.
TEST(HausdorffDistance, SupremumInsideASegment) {
  const graph u{{0.0, 1.0}, {0.0, 0.0}, {0.3, 0.0}, {2.0, 0.0}, {2.0, 1.0}};
  const graph cap{{0.0, 0.0}, {0.0, 1.5}, {2.0, 1.5}, {2.0, 0.0}};
  EXPECT_NEAR(hausdorff_distance(u, cap), 1.0, tol);
  EXPECT_NEAR(hausdorff_distance(cap, u), 1.0, tol);
  const double coarse = hausdorff_distance(u, cap, 1e-3);
  EXPECT_LE(coarse, 1.0 + 1e-15);
  EXPECT_GE(coarse, 1.0 - 1e-3);
}

// A grid of step h that straddles a jump of height H at the middle of a cell, against the exact
// jump. The ramp point at distance u after the cell start is min(h/2 − u, H u / h) from the exact
// graph, largest at u = (h/2) / (1 + H/h): h H / (2 (h + H)); the exact vertical segment is at
// most as far from the ramp.
TEST(HausdorffDistance, GridRampAgainstExactJump) {
  const double h = 0.1;
  const double height = 1.0;
  const graph exact = step(1.0, height);
  const graph grid = nsts::grid_graph({0.0, 0.95, 1.05, 2.0}, {0.0, 0.0, height, height});
  EXPECT_NEAR(hausdorff_distance(grid, exact), h * height / (2.0 * (h + height)), 1e-12);
}

// A random step function on [0, 2] with its jumps filled in (the exact graph), and its
// piecewise-linear interpolant on a random grid (the numerical graph), in miniature.
struct random_step {
  std::vector<double> jumps;
  std::vector<double> values;  // values[k] on (jumps[k−1], jumps[k])

  double operator()(double t) const {
    const auto k = std::upper_bound(jumps.begin(), jumps.end(), t) - jumps.begin();
    return values[static_cast<std::size_t>(k)];
  }
  graph filled_in() const {
    graph g{{0.0, values.front()}};
    for (std::size_t k = 0; k < jumps.size(); ++k) {
      g.push_back({jumps[k], values[k]});
      g.push_back({jumps[k], values[k + 1]});
    }
    g.push_back({2.0, values.back()});
    return g;
  }
};

random_step make_random_step(std::mt19937& rng, std::size_t jumps) {
  std::uniform_real_distribution<double> time(0.1, 1.9);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  random_step f;
  for (std::size_t k = 0; k < jumps; ++k) {
    f.jumps.push_back(time(rng));
  }
  std::sort(f.jumps.begin(), f.jumps.end());
  for (std::size_t k = 0; k <= jumps; ++k) {
    f.values.push_back(value(rng));
  }
  return f;
}

graph on_random_grid(std::mt19937& rng, const random_step& f) {
  std::uniform_real_distribution<double> step_length(0.02, 0.15);
  graph g;
  for (double t = 0.0; t < 2.0; t += step_length(rng)) {
    g.push_back({t, f(t)});
  }
  g.push_back({2.0, f(2.0)});
  return g;
}

// Random general polylines, and random step functions against their grid interpolants. The
// directed distances (internal, detail::directed_hausdorff) are checked too: their suprema lie
// inside segments far more often than the symmetric distance's, which ties with a vertex.
TEST(HausdorffDistance, AgreesWithBruteForceOnRandomPolylines) {
  const double eta = 4e-3;
  std::mt19937 rng(2012);
  int interior_cases = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const random_step f = make_random_step(rng, 4);
    const graph a = trial % 2 == 0 ? random_graph(rng, 8) : f.filled_in();
    const graph b = trial % 2 == 0 ? random_graph(rng, 6) : on_random_grid(rng, f);
    const auto cloud_a = densify(a, eta);
    const auto cloud_b = densify(b, eta);
    const double a_to_b = directed_cloud_distance(cloud_a, cloud_b);
    const double b_to_a = directed_cloud_distance(cloud_b, cloud_a);
    EXPECT_NEAR(hausdorff_distance(a, b), std::max(a_to_b, b_to_a), eta / 2 + tol) << trial;
    const nsts::detail::segment_index index_a(a);
    const nsts::detail::segment_index index_b(b);
    EXPECT_NEAR(nsts::detail::directed_hausdorff(a, index_b, 0.0, tol), a_to_b, eta / 2 + tol)
        << trial;
    EXPECT_NEAR(nsts::detail::directed_hausdorff(b, index_a, 0.0, tol), b_to_a, eta / 2 + tol)
        << trial;
    // What the vertices alone give, at least (the cloud distance overestimates by ≤ eta/2).
    for (const auto& [from, to, reference] :
         {std::tuple{&a, &cloud_b, a_to_b}, std::tuple{&b, &cloud_a, b_to_a}}) {
      double vertices_only = 0.0;
      for (const auto& p : *from) {
        vertices_only = std::max(vertices_only, cloud_distance(p, *to));
      }
      if (vertices_only < reference - eta) {
        ++interior_cases;
      }
    }
  }
  // The sample must exercise suprema inside segments, or the check above proves little.
  EXPECT_GE(interior_cases, 5);
}

// A chord of t² over Δ lies at most Δ²/8 · max|x''| = Δ²/4 above the curve; in the max metric
// the gap shrinks by about the slope, 1 + 2t, so the first chord is about Δ²/(4(1 + Δ)) away.
TEST(SampledGraph, ParabolaChordErrorBound) {
  const auto square = [](double s) { return s * s; };
  const double spacing = 0.05;
  const double fine_spacing = 1e-4;
  const graph coarse = nsts::sampled_graph(square, square, {}, 0.0, 1.0, spacing);
  const graph fine = nsts::sampled_graph(square, square, {}, 0.0, 1.0, fine_spacing);
  EXPECT_EQ(coarse.size(), 21U);
  const double d = hausdorff_distance(coarse, fine);
  EXPECT_LE(d, spacing * spacing / 4 + fine_spacing * fine_spacing / 4);
  EXPECT_GE(d, 0.9 * spacing * spacing / (4 * (1 + spacing)));
}

TEST(SampledGraph, FillsJumpsAndSamplesPieces) {
  const auto left = [](double s) { return s <= 1.0 ? 0.0 : 1.0; };
  const auto right = [](double s) { return s < 1.0 ? 0.0 : 1.0; };
  const graph g = nsts::sampled_graph(left, right, {-1.0, 1.0, 5.0}, 0.0, 2.0, 0.5);
  const graph expected{{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {1.5, 1.0}, {2.0, 1.0}};
  ASSERT_EQ(g.size(), expected.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k].t, expected[k].t) << k;
    EXPECT_EQ(g[k].x, expected[k].x) << k;
  }
}

TEST(SampledGraph, KinkIsOnePointAndSpacingIsRespected) {
  const auto kink = [](double s) { return std::abs(s - 1.0); };
  const graph g = nsts::sampled_graph(kink, kink, {1.0}, 0.0, 2.0, 0.3);
  // Each piece of length 1 is cut into ⌈1/0.3⌉ = 4 intervals; the kink appears once.
  ASSERT_EQ(g.size(), 9U);
  EXPECT_EQ(g[4].t, 1.0);
  EXPECT_EQ(g[4].x, 0.0);
  for (std::size_t k = 0; k + 1 < g.size(); ++k) {
    EXPECT_GT(g[k + 1].t, g[k].t);
    EXPECT_LE(g[k + 1].t - g[k].t, 0.3);
  }
}

TEST(SampledGraph, BreakpointsAtTheEndsContributeBothLimits) {
  const auto minus = [](double s) { return s; };
  const auto plus = [](double s) { return s + 10.0; };
  const graph g = nsts::sampled_graph(minus, plus, {0.0, 1.0}, 0.0, 1.0, 2.0);
  const graph expected{{0.0, 0.0}, {0.0, 10.0}, {1.0, 1.0}, {1.0, 11.0}};
  ASSERT_EQ(g.size(), expected.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k].t, expected[k].t) << k;
    EXPECT_EQ(g[k].x, expected[k].x) << k;
  }
}

TEST(SampledGraph, RejectsBadInput) {
  const auto f = [](double s) { return s; };
  const auto bad = [](double s) { return s > 0.5 ? std::numeric_limits<double>::quiet_NaN() : s; };
  EXPECT_THROW(nsts::sampled_graph(f, f, {}, 0.0, 1.0, 0.0), nsts::invalid_argument);
  EXPECT_TRUE(
      throws_naming([&] { nsts::sampled_graph(f, f, {}, 0.0, 1.0, -1.0); }, "max_spacing = -1"));
  EXPECT_TRUE(throws_naming([&] { nsts::sampled_graph(f, f, {}, 0.0, 1.0, 1e-12); },
                            "max_spacing = 9.9999999999999998e-13"));
  EXPECT_TRUE(throws_naming([&] { nsts::sampled_graph(f, f, {}, 1.0, 1.0, 0.1); }, "t1 = 1"));
  EXPECT_TRUE(throws_naming(
      [&] {
        nsts::sampled_graph(f, f, {0.5, 0.2}, 0.0, 1.0, 0.1);
      },
      "breakpoints[1] = 0.2"));
  EXPECT_TRUE(throws_naming([&] { nsts::sampled_graph(bad, f, {0.75}, 0.0, 1.0, 0.1); },
                            "x_minus(0.75) = nan"));
  EXPECT_TRUE(throws_naming([&] { nsts::sampled_graph(f, bad, {}, 0.0, 1.0, 0.1); }, "x_plus("));
}

TEST(GridGraph, IsTheInterpolantOfTheGridValues) {
  const graph g = nsts::grid_graph({0.0, 1.0, 1.0, 2.5}, {1.0, 2.0, -1.0, 0.0});
  ASSERT_EQ(g.size(), 4U);
  EXPECT_EQ(g[2].t, 1.0);
  EXPECT_EQ(g[2].x, -1.0);
  // Against the interpolant's own graph: on the segments, not only at the grid points.
  EXPECT_LE(hausdorff_distance(g, {{0.0, 1.0}, {0.5, 1.5}, {1.0, 2.0}, {1.0, -1.0}, {2.5, 0.0}}),
            1e-15);
}

TEST(GridGraph, RejectsBadInput) {
  EXPECT_TRUE(throws_naming([] { nsts::grid_graph({}, {}); }, "t.size() = 0"));
  EXPECT_TRUE(throws_naming([] { nsts::grid_graph({0.0, 1.0}, {1.0}); }, "x has size 1"));
  EXPECT_TRUE(throws_naming([] { nsts::grid_graph({0.0, -1.0}, {1.0, 2.0}); }, "t[1] = -1"));
  EXPECT_TRUE(throws_naming(
      [] {
        nsts::grid_graph({0.0, 1.0}, {1.0, std::numeric_limits<double>::infinity()});
      },
      "x[1] = inf"));
}

TEST(HausdorffDistance, RejectsBadInput) {
  const graph ok{{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_THROW(hausdorff_distance({}, ok), nsts::invalid_argument);
  EXPECT_TRUE(throws_naming([&] { hausdorff_distance({}, ok); }, "a is empty"));
  EXPECT_TRUE(throws_naming(
      [&] {
        hausdorff_distance(ok, {{0.0, 0.0}, {1.0, nan}});
      },
      "b[1].x = nan"));
  EXPECT_TRUE(throws_naming([&] { hausdorff_distance({{nan, 0.0}}, ok); }, "a[0].t = nan"));
  EXPECT_TRUE(throws_naming(
      [&] {
        hausdorff_distance({{0.0, 0.0}, {1.0, 0.0}, {0.5, 0.0}}, ok);
      },
      "a[2].t = 0.5"));
  EXPECT_TRUE(throws_naming([&] { hausdorff_distance(ok, ok, 0.0); }, "abs_tol = 0"));
}

// 10⁵-point graphs (no timing assertion). sin + c on a grid against the sampled sin: the
// continuous graphs are exactly c apart (a vertical translate; the crest of sin + c is c above
// every point of sin), and each polyline is within (10⁻⁴)²/8 of its curve.
TEST(HausdorffDistance, LargeSmoothGraphs) {
  const double c = 1e-3;
  const std::size_t n = 100000;
  std::vector<double> t(n + 1);
  std::vector<double> x(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    t[i] = 10.0 * static_cast<double>(i) / static_cast<double>(n);
    x[i] = std::sin(t[i]) + c;
  }
  const auto sine = [](double s) { return std::sin(s); };
  const graph exact = nsts::sampled_graph(sine, sine, {}, 0.0, 10.0, 1e-4);
  ASSERT_EQ(exact.size(), n + 1);
  EXPECT_NEAR(hausdorff_distance(nsts::grid_graph(t, x), exact), c, 2.6e-9);
}

// 10⁵-point grid of a square wave with 99 jumps, each at the middle of a grid cell, against the
// exact graph sampled as densely: every jump gives the ramp distance h H / (2 (h + H)).
TEST(HausdorffDistance, LargeGraphsWithManyJumps) {
  const double h = 1e-3;
  const std::size_t n = 100000;
  std::vector<double> jumps;
  for (int k = 1; k < 100; ++k) {
    jumps.push_back(k + h / 2);
  }
  const auto wave = [&](double s, bool right_limit) {
    const auto before = static_cast<std::size_t>(
        right_limit ? std::upper_bound(jumps.begin(), jumps.end(), s) - jumps.begin()
                    : std::lower_bound(jumps.begin(), jumps.end(), s) - jumps.begin());
    return before % 2 == 0 ? 0.0 : 1.0;
  };
  std::vector<double> t(n + 1);
  std::vector<double> x(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    t[i] = static_cast<double>(i) * h;
    x[i] = wave(t[i], true);
  }
  const graph exact =
      nsts::sampled_graph([&](double s) { return wave(s, false); },
                          [&](double s) { return wave(s, true); }, jumps, 0.0, 100.0, h);
  EXPECT_GT(exact.size(), n);
  EXPECT_NEAR(hausdorff_distance(nsts::grid_graph(t, x), exact), h / (2.0 * (h + 1.0)), 1e-11);
}

}  // namespace
