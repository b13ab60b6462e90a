// Tests of nsts::scenes::linear_oscillator_exact against answers computed independently here:
// the known facts (π/2 + nπ, halving speeds; π/3, √3 and the 2·arctan V flight law for f = −1),
// hand formulas, and a fine classical RK4 integration with bisection event location for the
// damped cases.

#include "nsts/scenes/linear_oscillator_exact.hpp"

#include <gtest/gtest.h>

#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "nsts/scenes/bouncing_ball_exact.hpp"

namespace {

using nsts_test::expect_invalid;

using nsts::scenes::linear_oscillator_exact;
using nsts::scenes::linear_oscillator_parameters;

using nsts_test::inf;
constexpr double pi = 3.14159265358979323846;

// Properties every solution has: q continuous and ≥ 0 (to round-off), v⁺ = −ρ v⁻ at each
// impact, v⁻ = v⁺ elsewhere, λ = −f exactly at rest.
void expect_consistent(const linear_oscillator_exact& x, std::size_t points = 20000) {
  const linear_oscillator_parameters& p = x.parameters();
  const double T = x.time_horizon();
  const std::vector<double>& impacts = x.impact_times();
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    const double t = impacts[i];
    if (i > 0) {
      EXPECT_LT(impacts[i - 1], t);
    }
    EXPECT_LE(t, T);
    EXPECT_EQ(x.q(t), 0.0);
    EXPECT_LE(x.v_minus(t), 0.0);
    EXPECT_NEAR(x.v_plus(t), -p.rho * x.v_minus(t), 1e-14) << "impact at " << t;
    const double d = 1e-9 * std::max(1.0, t);  // q is Lipschitz with constant |v|
    const double speed = std::max(-x.v_minus(t), x.v_plus(t));
    if (t > d) {
      EXPECT_LE(std::abs(x.q(t - d)), 1.01 * speed * d + 1e-15) << "before " << t;
    }
    if (t + d <= T) {
      EXPECT_LE(std::abs(x.q(t + d)), 1.01 * speed * d + 1e-15) << "after " << t;
    }
  }
  for (double s : nsts_test::uniform_grid(T, points)) {
    EXPECT_GE(x.q(s), -1e-14) << "t = " << s;
    if (!std::binary_search(impacts.begin(), impacts.end(), s)) {
      EXPECT_NEAR(x.v_minus(s), x.v_plus(s), 1e-12) << "t = " << s;
    }
    const bool rest = s >= x.rest_time();
    EXPECT_EQ(x.multiplier(s), rest ? -p.f : 0.0) << "t = " << s;
    if (rest) {
      EXPECT_EQ(x.q(s), 0.0);
      EXPECT_EQ(x.v_plus(s), 0.0);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Independent reference: classical RK4 with step h on (q, v)' = (v, (f − c v − k q)/m); a step
// that ends with q < 0 is shortened by bisection on its length to find the landing, where the
// impact law is applied. Stops at T or once the post-impact speed falls below v_stop.

struct reference_impact {
  double t;
  double v_minus;
};

struct reference_run {
  std::vector<reference_impact> impacts;
  std::vector<double> t;  // sampled times (step ends and impacts)
  std::vector<double> q;
  double t_end = 0.0;
  double v_end = 0.0;  // post-impact speed at t_end when stopped by v_stop
};

reference_run rk4_reference(const linear_oscillator_parameters& p, double T, double h,
                            double v_stop) {
  const auto accel = [&p](double q, double v) { return (p.f - p.c * v - p.k * q) / p.m; };
  const auto step = [&accel](double q, double v, double dt, double& q1, double& v1) {
    const double k1q = v, k1v = accel(q, v);
    const double k2q = v + 0.5 * dt * k1v, k2v = accel(q + 0.5 * dt * k1q, v + 0.5 * dt * k1v);
    const double k3q = v + 0.5 * dt * k2v, k3v = accel(q + 0.5 * dt * k2q, v + 0.5 * dt * k2v);
    const double k4q = v + dt * k3v, k4v = accel(q + dt * k3q, v + dt * k3v);
    q1 = q + dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    v1 = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  };
  reference_run run;
  double t = 0.0, q = p.q0, v = p.v0;
  run.t.push_back(t);
  run.q.push_back(q);
  while (t < T) {
    const double dt = std::min(h, T - t);
    double q1 = 0.0, v1 = 0.0;
    step(q, v, dt, q1, v1);
    if (q1 >= 0.0) {
      t += dt;
      q = q1;
      v = v1;
    } else {
      double lo = 0.0, hi = dt;
      for (int i = 0; i < 200 && hi - lo > 1e-17 * std::max(1.0, t); ++i) {
        const double mid = 0.5 * (lo + hi);
        step(q, v, mid, q1, v1);
        (q1 > 0.0 ? lo : hi) = mid;
      }
      step(q, v, hi, q1, v1);
      t += hi;
      run.impacts.push_back({t, v1});
      q = 0.0;
      v = -p.rho * v1;
      if (v < v_stop) {
        run.t_end = t;
        run.v_end = v;
        run.t.push_back(t);
        run.q.push_back(q);
        return run;
      }
    }
    run.t.push_back(t);
    run.q.push_back(q);
  }
  run.t_end = t;
  return run;
}

// ---------------------------------------------------------------------------------------------

TEST(LinearOscillatorExact, DefaultsImpactAtHalfPiPlusNPiWithHalvingSpeeds) {
  const double T = 40.0;
  const linear_oscillator_exact x(linear_oscillator_parameters{}, T);
  const std::vector<double>& impacts = x.impact_times();
  ASSERT_EQ(impacts.size(), 13u);  // π/2 + nπ ≤ 40
  for (std::size_t n = 0; n < impacts.size(); ++n) {
    const double nd = static_cast<double>(n);
    EXPECT_NEAR(impacts[n], pi / 2.0 + nd * pi, 1e-13) << "impact " << n;
    EXPECT_NEAR(x.v_minus(impacts[n]), -std::pow(0.5, nd), 1e-15) << "impact " << n;
    EXPECT_NEAR(x.v_plus(impacts[n]), std::pow(0.5, nd + 1.0), 1e-15) << "impact " << n;
  }
  EXPECT_EQ(x.accumulation_time(), inf);
  EXPECT_EQ(x.rest_time(), inf);
  for (double s : nsts_test::uniform_grid(T, 100000)) {
    double q = std::cos(s);
    if (s >= pi / 2.0) {
      const double n = std::floor((s - pi / 2.0) / pi);
      q = std::pow(0.5, n + 1.0) * std::sin(s - pi / 2.0 - n * pi);
    }
    EXPECT_NEAR(x.q(s), q, 1e-13) << "t = " << s;
  }
  expect_consistent(x);
}

TEST(LinearOscillatorExact, ConstantLoadAccumulatesThenRests) {
  linear_oscillator_parameters p;
  p.f = -1.0;
  const double T = 6.0;
  const linear_oscillator_exact x(p, T);
  const std::vector<double>& impacts = x.impact_times();
  ASSERT_GE(impacts.size(), 40u);
  EXPECT_NEAR(impacts[0], pi / 3.0, 1e-15);
  EXPECT_NEAR(x.v_minus(impacts[0]), -std::sqrt(3.0), 1e-15);
  // A flight leaving q = 0 at speed V lasts 2·arctan V and lands at speed V.
  double t = pi / 3.0;
  double V = 0.5 * std::sqrt(3.0);
  for (std::size_t n = 1; n < impacts.size(); ++n) {
    t += 2.0 * std::atan(V);
    EXPECT_NEAR(impacts[n], t, 1e-14) << "impact " << n;
    EXPECT_NEAR(x.v_minus(impacts[n]), -V, 1e-15) << "impact " << n;
    V *= 0.5;
  }
  // The remaining flights, summed independently to convergence.
  for (int n = 0; n < 200; ++n, V *= 0.5) t += 2.0 * std::atan(V);
  EXPECT_NEAR(x.accumulation_time(), t, 2e-15);
  EXPECT_LE(x.rest_time(), x.accumulation_time());
  EXPECT_GT(x.rest_time(), x.accumulation_time() - 1e-14);
  // On a flight from the wall at speed V: q = −1 + cos τ + V sin τ.
  for (double s : nsts_test::uniform_grid(T, 60000)) {
    double q = 0.0;
    if (s < pi / 3.0) {
      q = 2.0 * std::cos(s) - 1.0;
    } else if (s < impacts.back()) {
      const auto n = static_cast<std::size_t>(std::upper_bound(impacts.begin(), impacts.end(), s) -
                                              impacts.begin() - 1);
      const double speed = std::sqrt(3.0) * std::pow(0.5, static_cast<double>(n + 1));
      const double tau = s - impacts[n];
      q = -2.0 * std::sin(0.5 * tau) * std::sin(0.5 * tau) + speed * std::sin(tau);
    }
    EXPECT_NEAR(x.q(s), q, 2e-15) << "t = " << s;
  }
  EXPECT_EQ(x.multiplier(5.0), 1.0);
  EXPECT_EQ(x.q(5.0), 0.0);
  EXPECT_EQ(x.v_minus(5.0), 0.0);
  expect_consistent(x);
}

TEST(LinearOscillatorExact, CriticalDampingClosedForm) {
  // c = 2 = 2√(km): x = e^{−t}(1 − 2t) from q₀ = 1, v₀ = −3 lands at t = 1/2 with
  // v⁻ = −2e^{−1/2}; then q = V τ e^{−τ} never comes back.
  linear_oscillator_parameters p;
  p.c = 2.0;
  p.v0 = -3.0;
  const linear_oscillator_exact x(p, 10.0);
  ASSERT_EQ(x.impact_times().size(), 1u);
  EXPECT_NEAR(x.impact_times()[0], 0.5, 1e-15);
  const double V = 2.0 * std::exp(-0.5);
  EXPECT_NEAR(x.v_minus(0.5), -V, 1e-15);
  for (double s : nsts_test::uniform_grid(10.0, 5000)) {
    const double q =
        s < 0.5 ? std::exp(-s) * (1.0 - 2.0 * s) : 0.5 * V * (s - 0.5) * std::exp(-(s - 0.5));
    EXPECT_NEAR(x.q(s), q, 1e-15) << "t = " << s;
  }
  expect_consistent(x);
}

struct damped_case {
  double c;
  double k;
  double f;
  double v0;
  double rho;
};

void PrintTo(const damped_case& d, std::ostream* os) {
  *os << "{c = " << d.c << ", k = " << d.k << ", f = " << d.f << ", v0 = " << d.v0
      << ", rho = " << d.rho << "}";
}

class DampedAgainstRK4 : public ::testing::TestWithParam<damped_case> {};

TEST_P(DampedAgainstRK4, ImpactsAndTrajectoryAgree) {
  const damped_case d = GetParam();
  linear_oscillator_parameters p;
  p.c = d.c;
  p.k = d.k;
  p.f = d.f;
  p.v0 = d.v0;
  p.rho = d.rho;
  const double T = 12.0;
  const linear_oscillator_exact x(p, T);
  // RK4's global error is O(h⁴): on these cases going from h = 2e-3 to 1e-3 to 5e-4 shrinks the
  // worst impact-time error about 14-fold each time (3.6e-10, 2.6e-11, 1.6e-12 for c = 3,
  // f = −1); at h = 1e-3 every case is within 3e-11, the others at 1e-12 and below (the
  // bisection's and round-off's level). 2e-10 leaves a factor of 7.
  const double h = 1e-3;
  const double tol = 2e-10;
  const reference_run ref = rk4_reference(p, T, h, 1e-8);
  const std::vector<double>& impacts = x.impact_times();
  ASSERT_GE(impacts.size(), ref.impacts.size());
  ASSERT_FALSE(ref.impacts.empty());
  for (std::size_t n = 0; n < ref.impacts.size(); ++n) {
    EXPECT_NEAR(impacts[n], ref.impacts[n].t, tol) << "impact " << n;
    EXPECT_NEAR(x.v_minus(impacts[n]), ref.impacts[n].v_minus, tol) << "impact " << n;
  }
  for (std::size_t i = 0; i < ref.t.size(); ++i) {
    EXPECT_NEAR(x.q(ref.t[i]), ref.q[i], tol) << "t = " << ref.t[i];
  }
  if (ref.t_end < T) {
    // Stopped at a speed V < 1e-8 with f < 0: the flights left are a ball's to O(V), lasting
    // 2mV/|f| each with speeds shrinking by ρ; that tail is off by ≈ (2mV/|f|)·cV/|f|/(1 − ρ)²,
    // below 1e-14.
    ASSERT_LT(d.f, 0.0);
    const double tail = 2.0 * p.m * ref.v_end / (-p.f * (1.0 - p.rho));
    EXPECT_NEAR(x.accumulation_time(), ref.t_end + tail, tol);
    EXPECT_EQ(x.multiplier(T), -p.f);
  } else {
    EXPECT_EQ(ref.impacts.size(), impacts.size());
  }
  expect_consistent(x);
}

INSTANTIATE_TEST_SUITE_P(
    LinearOscillatorExact, DampedAgainstRK4,
    ::testing::Values(damped_case{0.1, 1.0, 0.0, 0.0, 0.5},    // underdamped, no load
                      damped_case{0.1, 1.0, -1.0, 0.0, 0.5},   // underdamped, accumulation
                      damped_case{2.0, 1.0, -1.0, 0.0, 0.5},   // critical, accumulation
                      damped_case{2.0, 1.0, 0.0, -3.0, 0.5},   // critical, one overshoot
                      damped_case{3.0, 1.0, -1.0, 0.0, 0.7},   // overdamped, accumulation
                      damped_case{3.0, 1.0, 0.0, -4.0, 0.5},   // overdamped, one overshoot
                      damped_case{2.1, 1.0, -1.0, 0.0, 0.5},   // overdamped near critical
                      damped_case{1.0, 1e-9, -1.0, 0.0, 0.5},  // k ≪ c²/4m: |f/k| = 1e9
                      damped_case{0.5, 0.0, -1.0, 1.0, 0.6},   // k = 0 (drag), accumulation
                      damped_case{0.2, 4.0, 1.0, -5.0, 0.9}),  // load away from the wall
    [](const ::testing::TestParamInfo<damped_case>& param) {
      return "case" + std::to_string(param.index);
    });

TEST(LinearOscillatorExact, KZeroUndampedIsTheBall) {
  linear_oscillator_parameters p;
  p.m = 2.0;
  p.k = 0.0;
  p.f = -4.0;  // acceleration −2, the paper's ball
  const linear_oscillator_exact x(p, 5.0);
  const nsts::scenes::bouncing_ball_exact ball(nsts::scenes::bouncing_ball_parameters{}, 5.0);
  EXPECT_EQ(x.impact_times(), ball.impact_times());
  EXPECT_EQ(x.accumulation_time(), 3.0);
  for (double s : nsts_test::uniform_grid(5.0, 5000)) EXPECT_EQ(x.q(s), ball.q(s));
  EXPECT_EQ(x.multiplier(4.0), 4.0);
}

TEST(LinearOscillatorExact, ImpactAtTimeZero) {
  linear_oscillator_parameters p;
  p.q0 = 0.0;
  p.v0 = -2.0;
  const linear_oscillator_exact x(p, 5.0);
  ASSERT_EQ(x.impact_times().size(), 2u);  // 0 and π
  EXPECT_EQ(x.impact_times()[0], 0.0);
  EXPECT_EQ(x.v_minus(0.0), -2.0);
  EXPECT_EQ(x.v_plus(0.0), 1.0);
  EXPECT_NEAR(x.impact_times()[1], pi, 1e-15);
  EXPECT_NEAR(x.q(1.0), std::sin(1.0), 1e-15);
  expect_consistent(x);
}

TEST(LinearOscillatorExact, AtRestOnTheWall) {
  for (const double f : {-1.0, 0.0}) {
    linear_oscillator_parameters p;
    p.q0 = 0.0;
    p.v0 = 0.0;
    p.f = f;
    const linear_oscillator_exact x(p, 5.0);
    EXPECT_TRUE(x.impact_times().empty());
    EXPECT_EQ(x.rest_time(), 0.0);
    EXPECT_EQ(x.accumulation_time(), inf);
    for (double s : {0.0, 2.0, 5.0}) {
      EXPECT_EQ(x.q(s), 0.0);
      EXPECT_EQ(x.v_plus(s), 0.0);
      EXPECT_EQ(x.multiplier(s), -f);
    }
  }
}

TEST(LinearOscillatorExact, LoadAwayFromTheWallLifts) {
  // From rest on the wall with f > 0: q = (f/k)(1 − cos t) touches q = 0 with v = 0 every 2π
  // (no impact) and stays ≥ 0.
  linear_oscillator_parameters p;
  p.q0 = 0.0;
  p.v0 = 0.0;
  p.f = 1.0;
  const linear_oscillator_exact x(p, 20.0);
  EXPECT_TRUE(x.impact_times().empty());
  EXPECT_EQ(x.rest_time(), inf);
  for (double s : nsts_test::uniform_grid(20.0, 2000)) EXPECT_NEAR(x.q(s), 1.0 - std::cos(s), 1e-14);
  // Overdamped with f > 0 never comes back: one flight to T, settling at q = f/k = 1 (from
  // q₀ = 2, v₀ = 0: q = 1 + (r₂e^{r₁t} − r₁e^{r₂t})/(r₂ − r₁)). c = 2.1 is close to critical
  // and T long enough for sτ > 20 (the two-exponential branch).
  for (const double c : {3.0, 2.1}) {
    p.c = c;
    p.q0 = 2.0;
    const double T = 200.0;
    const linear_oscillator_exact y(p, T);
    EXPECT_TRUE(y.impact_times().empty());
    const double s = std::sqrt(c * c / 4.0 - 1.0);
    const double r1 = -c / 2.0 + s, r2 = -c / 2.0 - s;
    for (double t : nsts_test::uniform_grid(T, 4000)) {
      const double q = 1.0 + (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r2 - r1);
      EXPECT_NEAR(y.q(t), q, 1e-14) << "c = " << c << ", t = " << t;
    }
  }
}

TEST(LinearOscillatorExact, PlasticImpactStops) {
  for (const double f : {-1.0, 0.0}) {
    linear_oscillator_parameters p;
    p.rho = 0.0;
    p.f = f;
    const linear_oscillator_exact x(p, 10.0);
    ASSERT_EQ(x.impact_times().size(), 1u);
    const double t1 = f == 0.0 ? pi / 2.0 : pi / 3.0;
    EXPECT_NEAR(x.impact_times()[0], t1, 1e-15);
    EXPECT_EQ(x.v_plus(x.impact_times()[0]), 0.0);
    EXPECT_EQ(x.rest_time(), x.impact_times()[0]);
    EXPECT_EQ(x.accumulation_time(), inf);
    EXPECT_EQ(x.multiplier(9.0), -f);
    expect_consistent(x);
  }
}

TEST(LinearOscillatorExact, ElasticImpactsNeverAccumulate) {
  linear_oscillator_parameters p;
  p.rho = 1.0;
  p.f = -1.0;
  const double T = 30.0;
  const linear_oscillator_exact x(p, T);
  // Flights from the wall at speed √3 last 2·arctan √3 = 2π/3.
  const std::vector<double>& impacts = x.impact_times();
  ASSERT_EQ(impacts.size(), 14u);  // π/3 + n·2π/3 ≤ 30
  for (std::size_t n = 0; n < impacts.size(); ++n) {
    EXPECT_NEAR(impacts[n], pi / 3.0 + 2.0 * pi / 3.0 * static_cast<double>(n), 1e-13);
    EXPECT_NEAR(x.v_minus(impacts[n]), -std::sqrt(3.0), 1e-14);
  }
  EXPECT_EQ(x.accumulation_time(), inf);
  expect_consistent(x);
}

TEST(LinearOscillatorExact, NoLoadMeansNoAccumulation) {
  // Damped, f = 0: the flights from the wall last π/ω whatever the speed.
  linear_oscillator_parameters p;
  p.c = 0.2;
  p.rho = 0.3;
  const double T = 60.0;
  const linear_oscillator_exact x(p, T);
  const double w = std::sqrt(1.0 - 0.01);
  const std::vector<double>& impacts = x.impact_times();
  ASSERT_GE(impacts.size(), 15u);
  for (std::size_t n = 1; n < impacts.size(); ++n) {
    EXPECT_NEAR(impacts[n] - impacts[n - 1], pi / w, 1e-12) << "impact " << n;
  }
  EXPECT_EQ(x.accumulation_time(), inf);
  expect_consistent(x);
}

TEST(LinearOscillatorExact, TimesOutsideTheHorizonAreRejected) {
  const linear_oscillator_exact x(linear_oscillator_parameters{}, 5.0);
  EXPECT_NO_THROW((void)x.q(5.0 + 1e-13));
  expect_invalid([&] { (void)x.q(6.0); }, "t");
  expect_invalid([&] { (void)x.v_minus(-1.0); }, "t");
  expect_invalid([&] { (void)x.multiplier(std::nan("")); }, "t");
}

TEST(LinearOscillatorExact, RejectsBadParameters) {
  const auto with = [](auto change, double T = 5.0) {
    return [change, T] {
      linear_oscillator_parameters p;
      change(p);
      (void)linear_oscillator_exact(p, T);
    };
  };
  using P = linear_oscillator_parameters;
  expect_invalid(with([](P& p) { p.m = 0.0; }), "m");
  expect_invalid(with([](P& p) { p.m = -1.0; }), "m");
  expect_invalid(with([](P& p) { p.m = inf; }), "m");
  expect_invalid(with([](P& p) { p.c = -0.1; }), "c");
  expect_invalid(with([](P& p) { p.c = std::nan(""); }), "c");
  expect_invalid(with([](P& p) { p.k = -1.0; }), "k");
  expect_invalid(with([](P& p) { p.k = inf; }), "k");
  expect_invalid(with([](P& p) { p.f = -inf; }), "f");
  expect_invalid(with([](P& p) { p.rho = -0.5; }), "rho");
  expect_invalid(with([](P& p) { p.rho = 1.0 + 1e-15; }), "rho");
  expect_invalid(with([](P& p) { p.q0 = -1.0; }), "q0");
  expect_invalid(with([](P& p) { p.v0 = std::nan(""); }), "v0");
  expect_invalid(with([](P&) {}, 0.0), "T");
  expect_invalid(with([](P&) {}, std::nan("")), "T");
  EXPECT_THROW(with([](P& p) { p.m = 0.0; })(), nsts::invalid_argument);
}

// Each parameter finite, but a quantity the closed forms are built from overflows (or a
// positive rate underflows to 0): rejected naming that quantity and the parameters, where it
// ended in a NaN far from its cause ("e[0] = -nan: must be finite" in the examples).
TEST(LinearOscillatorExact, RejectsParametersWhoseDerivedQuantitiesOverflow) {
  const auto with = [](auto change) {
    return [change] {
      linear_oscillator_parameters p;
      change(p);
      (void)linear_oscillator_exact(p, 5.0);
    };
  };
  using P = linear_oscillator_parameters;
  expect_invalid(
      with([](P& p) { p.m = 1e-300, p.k = 1e300; }),
      "k/m = inf: must be finite: the natural frequency sqrt(k/m) overflows (m = 1e-300");
  expect_invalid(with([](P& p) { p.m = 1e-300, p.c = 1e300; }), "c/m = inf");
  expect_invalid(with([](P& p) { p.m = 1e300, p.k = 1e-300; }),
                 "k/m = 0: must be > 0: the natural frequency sqrt(k/m) underflows");
  expect_invalid(with([](P& p) { p.m = 1e-300, p.f = 1e300; }), "f/m = inf");
  expect_invalid(with([](P& p) { p.k = 1e-320, p.f = 1e300; }), "f/k = inf");
  expect_invalid(with([](P& p) { p.c = 1e200; }), "(c^2 - 4mk)/(4m^2) = inf");
  expect_invalid(with([](P& p) { p.k = 1e300, p.q0 = 1e10; }),
                 "(f - c v0 - k q0)/m = -inf: must be finite: the initial acceleration");
  expect_invalid(with([](P& p) { p.v0 = 1e200; }), "v0^2 + (k/m) q0^2 - 2 (f/m) q0 = inf");
  // Tiny data whose quotients are representable are fine (ω = 1 here).
  EXPECT_NO_THROW(with([](P& p) { p.m = 1e-150, p.k = 1e-150; })());
}

// Impacts that never accumulate (ρ = 1) number T / (flight time): past `max_impacts` on
// [0, T] the constructor stops with an error naming T instead of filling the memory (10⁸ / π
// impacts took gigabytes and died of std::bad_alloc).
TEST(LinearOscillatorExact, MoreImpactsThanTheBoundAreRefusedNamingT) {
  linear_oscillator_parameters p;
  p.rho = 1.0;
  // Impacts at π/2 + nπ: 10 on [0, 30] (the last at 29.85).
  EXPECT_EQ(linear_oscillator_exact(p, 30.0, 10).impact_times().size(), 10u);
  expect_invalid([&] { (void)linear_oscillator_exact(p, 33.0, 10); },
                 "T = 33: the solution has more than 10 impacts on [0, T] (impact 11 at t = 32.98");
  expect_invalid([&] { (void)linear_oscillator_exact(p, 1e8); },
                 "T = 100000000: the solution has more than 1000000 impacts");
  EXPECT_EQ(linear_oscillator_exact::default_max_impacts, 1000000u);
}

}  // namespace
