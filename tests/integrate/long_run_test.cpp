// Long runs at the API level, as a user writes them: 10⁷ steps of integrate_const with
// Moreau–Jean (θ = 1/2, γ = 1/2, the defaults) on the bouncing ball and the linear oscillator,
// elastic (ρ = 1: impacts for ever) and dissipative (ρ = 1/2: the ball comes to rest, the
// oscillator's amplitude halves at every impact and decays through the subnormals).
//
// Checked over every step, by an observer written here:
// - the run succeeds and every state is finite;
// - memory is constant: the resident set after 10⁷ steps is that after 10⁶ within 1 MiB
//   (a run that kept one double per step would add 72 MiB);
// - the penetration stays within the bound of include/nsts/integrators/README.md
//   ("Penetration"): −g ≤ h·V + h²·a_max, with V the largest impact speed (from the energy)
//   and a_max the largest free acceleration near the contact;
// - elastic runs conserve the energy: θ = 1/2 conserves it in flight and, with ρ = 1, across
//   every impact step (ΔE = P(U_k + U_{k+1})/2 = 0), so only round-off accumulates.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <unistd.h>

#include "nsts/integrate/integrate_const.hpp"
#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/scenes/bouncing_ball.hpp"
#include "nsts/scenes/linear_oscillator.hpp"

namespace {

// Resident set size in bytes (Linux: /proc/self/statm's second field, in pages); -1 if unread.
long resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  long size = 0, resident = -1;
  if (std::fscanf(f, "%ld %ld", &size, &resident) != 2) resident = -1;
  std::fclose(f);
  return resident < 0 ? -1 : resident * sysconf(_SC_PAGESIZE);
}

constexpr long steps = 10000000;
constexpr long rss_mark = 1000000;  // resident set measured here and at the end

struct long_run_observer {
  double k_half = 0.0;  // energy E = v²/2 + k q²/2 − f q (unit mass)
  double f = 0.0;
  long calls = 0;
  long first_non_finite = -1;
  double min_q = std::numeric_limits<double>::infinity();
  double e0 = 0.0, e_drift = 0.0;
  long rss_at_mark = -1;

  void operator()(const nsts::state<1>& x) {
    const double q = x.q(0), v = x.v(0);
    if (!(std::isfinite(q) && std::isfinite(v)) && first_non_finite < 0) first_non_finite = calls;
    min_q = std::min(min_q, q);
    const double e = 0.5 * v * v + k_half * q * q - f * q;
    if (calls == 0) e0 = e;
    e_drift = std::max(e_drift, std::abs(e - e0));
    if (calls == rss_mark) rss_at_mark = resident_bytes();
    ++calls;
  }
};

struct long_case {
  const char* name;
  double k, f, rho;  // unit mass, q0 = 1
  double h;
  double speed;      // V: the largest impact speed, from the initial energy
  double accel_max;  // the largest |free acceleration| near q = 0
};

template <class Model, class State>
void run_long(const long_case& c, Model model, State x) {
  SCOPED_TRACE(c.name);
  nsts::moreau_jean<Model> stepper(std::move(model));
  long_run_observer obs;
  obs.k_half = 0.5 * c.k;
  obs.f = c.f;
  const long rss_before = resident_bytes();
  const nsts::integrate_result r =
      nsts::integrate_const(stepper, x, static_cast<double>(steps) * c.h, c.h, obs);
  const long rss_after = resident_bytes();

  ASSERT_TRUE(r.ok()) << nsts::to_string(r.status) << " at t = " << r.t;
  EXPECT_EQ(r.steps, steps);
  EXPECT_EQ(obs.calls, steps + 1);
  EXPECT_EQ(obs.first_non_finite, -1) << "first non-finite state at observation "
                                      << obs.first_non_finite;

  ASSERT_GT(rss_before, 0) << "/proc/self/statm unreadable";
  ASSERT_GT(obs.rss_at_mark, 0);
  EXPECT_LE(rss_after - obs.rss_at_mark, 1L << 20)
      << "resident set " << obs.rss_at_mark << " B after " << rss_mark << " steps, " << rss_after
      << " B after " << steps;

  const double bound = c.h * c.speed + c.h * c.h * c.accel_max;
  EXPECT_GE(obs.min_q, -bound) << "penetration " << -obs.min_q << " beyond h V + h^2 a = "
                               << bound;
  ::testing::Test::RecordProperty("penetration", std::to_string(-obs.min_q));
  ::testing::Test::RecordProperty("energy_drift", std::to_string(obs.e_drift));
  std::printf("%s: penetration %.3g (bound %.3g), energy drift %.3g of %.3g\n", c.name,
              -obs.min_q, bound, obs.e_drift, obs.e0);
  if (c.rho == 1.0) {
    // Round-off only: 10⁷ steps of a few ulps of the energy each, at most.
    EXPECT_LE(obs.e_drift, 1e-8 * obs.e0) << "elastic run: energy drift " << obs.e_drift;
  }
}

// The ball scene: f = −2, q0 = 1, v0 = 0.5 (V = √4.25), h = 1e-4, T = 1000. Elastic, θ = 1/2
// is time-reversible and the impact step keeps q, so every bounce repeats the first one's grid
// positions: v0 = 0.5 makes that first one penetrate (from v0 = 0 the impacts fall on the grid
// t = k·h, from v0 = 0.1 the contact fires before g < 0).
void run_ball(const char* name, double rho) {
  nsts::scenes::bouncing_ball_parameters p;
  p.rho = rho;
  p.v0 = 0.5;
  run_long({name, 0.0, p.f, rho, 1e-4, std::sqrt(4.25), 2.0}, nsts::scenes::make_bouncing_ball(p),
           nsts::scenes::bouncing_ball_initial_state(p));
}

// The unloaded oscillator scene: k = m = 1, q0 = 1 (V = 1), h = 1e-3, T = 10⁴ (3183 impacts).
void run_oscillator(const char* name, double rho) {
  nsts::scenes::linear_oscillator_parameters p;
  p.rho = rho;
  run_long({name, p.k, p.f, rho, 1e-3, 1.0, 1e-3}, nsts::scenes::make_linear_oscillator(p),
           nsts::scenes::linear_oscillator_initial_state(p));
}

TEST(LongRun, ElasticBallTenMillionSteps) { run_ball("ball, rho = 1", 1.0); }
TEST(LongRun, BallComingToRestTenMillionSteps) { run_ball("ball, rho = 1/2", 0.5); }
TEST(LongRun, ElasticOscillatorTenMillionSteps) { run_oscillator("oscillator, rho = 1", 1.0); }
TEST(LongRun, OscillatorDecayingThroughSubnormalsTenMillionSteps) {
  run_oscillator("oscillator, rho = 1/2", 0.5);
}

}  // namespace
