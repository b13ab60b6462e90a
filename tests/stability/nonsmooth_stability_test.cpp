// Stability atlas, nonsmooth regimes (docs/stability.md): where the position projection,
// adaptive Moreau, the event-driven integrator and the LCP backends stop being stable or right,
// each boundary predicted (formula or argument in the comments), measured, and asserted within
// a stated factor so that a change that moves it fails here. Behaviours already tested elsewhere
// are referenced, not repeated:
//
// - the projected variant never resting after the ball's accumulation (energy ∝ h²):
//   MoreauJeanProjected.NeverComesToRestAfterTheAccumulation; on the column and the block at
//   h = 1e-2: SceneMethods.ColumnProjectedMoreauFinishesWithoutResting,
//   SceneMethods.BlockProjectedMoreauFinishesWithoutResting;
// - the paper's adaptive rule jumping past impacts, its error flat from tol = 1e-3 to 1e-8:
//   AdaptivePrecisionWork.PapersRuleOnTheBallJumpsPastImpactsAndStopsConverging;
//   step_too_small and too_many_rejections: AdaptiveMoreau.RetryBelowHMinEndsWithStepTooSmall,
//   IntegrateAdaptive.StopsWithStepTooSmallWhenHMinWouldBeNeeded,
//   AdaptiveMoreau.TooManyRejectionsIsReported;
// - the event-driven accumulation guard and the rest heuristic (tests/sundials):
//   EventDrivenAccuracy.BallAccumulationEndsOnTheGuardNearThree,
//   EventDrivenAccuracy.BallRestingHeuristicReachesFiveAtRestWithLambdaTwo,
//   EventDrivenAccuracy.LoadedOscillatorAccumulationGuardAndHeuristic;
// - PGS failing the landing of 100 beads: BeadColumn.ProjectedGaussSeidelFailsLoudlyOnTheLanding;
//   Lemke's 2ⁿ pivots for n ≤ 13 and its cap: LemkeLcp.MurtyExampleTakesTwoToTheNPivots,
//   LemkeLcp.PivotBoundReached; no false success of any backend: the LcpContract suite.
//
// Helpers live in namespace nonsmooth_stability (this file is unity-built with
// smooth_stability_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <nsts/integrate/integrate_adaptive.hpp>
#include <nsts/integrators/adaptive_moreau.hpp>
#include <nsts/integrators/moreau_jean.hpp>
#include <nsts/integrators/moreau_jean_projected.hpp>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <nsts/lcp/newton_lcp.hpp>
#include <nsts/lcp/sparse_pgs_lcp.hpp>
#include <nsts/norms/order_fit.hpp>
#include <nsts/scenes/ball_column.hpp>
#include <nsts/scenes/bead_column.hpp>
#include <nsts/scenes/bouncing_ball.hpp>
#include <nsts/scenes/rocking_block.hpp>


// The event-driven case needs the optional sundials component (tests/stability/CMakeLists.txt
// links nsts::sundials when it exists, which defines NSTS_HAS_SUNDIALS=1).
#if defined(NSTS_HAS_SUNDIALS) && NSTS_HAS_SUNDIALS
#include <nsts/scenes/bouncing_ball_exact.hpp>
#include <nsts/sundials/event_driven.hpp>
#define NSTS_STABILITY_EVENT_DRIVEN 1
#endif

namespace nonsmooth_stability {

namespace scenes = nsts::scenes;
using nsts::step_status;

constexpr int balls = 5;
using column_model = scenes::ball_column_model<balls>;
using column_projected = nsts::moreau_jean_projected<column_model>;
using column_plain = nsts::moreau_jean<column_model>;
using block_model = scenes::rocking_block_model;

// ---------------------------------------------------------------------------------------------
// 1. Position projection (moreau_jean_projected): energy gained on the elastic column.
//
// Prediction. With ρ = 1 and θ = ½ Moreau–Jean conserves Σ ½mv² + mgq through impacts to
// round-off (ball_column.hpp), so every change of energy is the projection's: it moves q by
// M⁻¹Hτ and leaves v alone, which changes the potential energy only, by
// ΔE = −fᵀM⁻¹Hτ = g Σᵢ (Hτ)ᵢ = g τ₀ (H's ground column sums to 1, each ball–ball column to 0: a
// ball–ball correction lifts one ball and lowers the other by the same amount). A ball meeting
// the ground at speed V is activated on the step whose prediction g + hγU first is ≤ 0, so with
// γ = ½ the last free step before it may end below the ground, at g ∈ (−hV/2, 0), and the
// projection lifts it by δ = −g there (the elastic impact step then keeps q): the gain is
// m g δ ≤ ½ m g h V per landing (more when balls resting on it are lifted with it), O(h) per
// impact and O(h) over a fixed time, never negative.

struct projection_gains {
  double total = 0.0;         // E(T) − E(0)
  double mean_ground = 0.0;   // mean ΔE over the steps with τ₀ > 0
  double max_ground = 0.0;    // largest such ΔE
  double max_identity = 0.0;  // max over steps of |ΔE − g τ₀|
  double max_speed = 0.0;     // max ‖v‖∞ over the run
  long ground_projections = 0;
};

inline projection_gains elastic_column_gains(double h, double T) {
  scenes::ball_column_parameters p;
  p.rho = 1.0;
  column_projected st(scenes::make_ball_column<balls>(p));
  auto x = scenes::ball_column_initial_state<balls>(p);
  projection_gains s;
  const double e0 = scenes::ball_column_energy(p, x);
  double e = e0, sum = 0.0;
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    const nsts::step_result r = st.step(x, h);
    EXPECT_TRUE(r.ok()) << nsts::to_string(r.status) << " at t = " << x.t << ", h = " << h;
    if (!r.ok()) break;
    const double e1 = scenes::ball_column_energy(p, x);
    const double tau0 = st.projection_multiplier()(0);
    s.max_identity = std::max(s.max_identity, std::abs(e1 - e - p.g * tau0));
    if (tau0 > 0.0) {
      ++s.ground_projections;
      sum += e1 - e;
      s.max_ground = std::max(s.max_ground, e1 - e);
    }
    s.max_speed = std::max(s.max_speed, x.v.lpNorm<Eigen::Infinity>());
    e = e1;
  }
  s.total = e - e0;
  s.mean_ground = sum / static_cast<double>(std::max(1L, s.ground_projections));
  return s;
}

// The mechanism, exactly: the first landing (all balls fall together from rest, the lowest
// lands at V = √(2 g ground_gap); θ = ½ is exact in free flight under a constant force, so the
// grid values are known in closed form). Either the prediction g_k + hγU_k ≤ 0 fires while
// g_k ≥ 0 (an impact step from above the ground, which with ρ = 1 keeps q: no gain), or the
// last free step ends below the ground, g_{k+1} ∈ (−hV/2, 0), and the projection lifts the ball
// at the end of that step: the gain is exactly m g·(−g_{k+1}) ≤ ½ m g h V.
TEST(NonsmoothProjection, FirstLandingGainsTheLiftedPenetrationExactly) {
  int lifted = 0;
  for (const double h : {1.0 / 100, 1.0 / 300, 1.0 / 1000, 1.0 / 3000, 1.0 / 10000}) {
    SCOPED_TRACE(h);
    scenes::ball_column_parameters p;
    p.rho = 1.0;
    column_projected st(scenes::make_ball_column<balls>(p));
    auto x = scenes::ball_column_initial_state<balls>(p);
    const auto gap = [&](long k) {
      const double t = static_cast<double>(k) * h;
      return p.ground_gap - 0.5 * p.g * t * t;
    };
    long k = 0;
    double depth = 0.0;  // −g_{k+1} when the free step k → k+1 ends below the ground
    for (;; ++k) {
      if (gap(k) + 0.5 * h * (-p.g * static_cast<double>(k) * h) <= 0.0) break;  // impact step
      if (gap(k + 1) < 0.0) {
        depth = -gap(k + 1);
        break;
      }
    }
    for (long i = 0; i < k; ++i) ASSERT_TRUE(st.step(x, h).ok());
    EXPECT_NEAR(x.q(0) - p.r, gap(k), 1e-13);
    const double e = scenes::ball_column_energy(p, x);
    ASSERT_TRUE(st.step(x, h).ok());
    const double gain = scenes::ball_column_energy(p, x) - e;
    EXPECT_NEAR(gain, p.m * p.g * depth, 1e-12);
    EXPECT_NEAR(st.projection_multiplier()(0), p.m * depth, 1e-13);
    const double V = std::sqrt(2.0 * p.g * p.ground_gap);
    EXPECT_LE(depth, 0.5 * h * V);
    EXPECT_NEAR(x.q(0) - p.r, depth > 0.0 ? 0.0 : gap(k), 1e-13);
    lifted += depth > 0.0 ? 1 : 0;
  }
  EXPECT_GE(lifted, 2) << "the sample of h must include lifted landings";
}

// Over T = 5: ΔE = g τ₀ to round-off on every step; the gain per ground projection is O(h)
// (fitted order 0.8–1.2; measured 1.0; mean 0.38–0.45 m g h, largest 0.45–0.5 m g h·max‖v‖∞ for
// h ≤ 2⁻⁹), so the energy drift over a fixed time is O(h) too (total +0.35, +0.15, +0.097,
// +0.037, +0.019 at h = 2⁻⁹ … 2⁻¹³; +0.139 at h = 1e-3, the "+0.13").
TEST(NonsmoothProjection, ElasticColumnGainsOrderHPerImpact) {
  std::vector<double> hs, means;
  for (int k = 9; k <= 13; ++k) {
    const double h = std::ldexp(1.0, -k);
    const projection_gains s = elastic_column_gains(h, 5.0);
    std::printf("  h = 2^-%d: total gain %.4f, %ld ground projections, mean %.3e (%.3f m g h), "
                "max %.3e (%.3f m g h max|v|)\n",
                k, s.total, s.ground_projections, s.mean_ground, s.mean_ground / (9.81 * h),
                s.max_ground, s.max_ground / (9.81 * h * s.max_speed));
    EXPECT_LE(s.max_identity, 1e-12) << "h = 2^-" << k;
    EXPECT_GE(s.ground_projections, 20) << "h = 2^-" << k;
    EXPECT_GT(s.total, 0.0) << "h = 2^-" << k;
    EXPECT_LE(s.max_ground, 9.81 * h * s.max_speed) << "h = 2^-" << k;
    EXPECT_GE(s.mean_ground, 0.25 * 9.81 * h) << "h = 2^-" << k;
    EXPECT_LE(s.mean_ground, 0.6 * 9.81 * h) << "h = 2^-" << k;
    hs.push_back(h);
    means.push_back(s.mean_ground);
  }
  const double order = nsts::fit_order(hs, means).order;
  std::printf("  fitted order of the gain per ground projection: %.3f\n", order);
  EXPECT_GT(order, 0.8);
  EXPECT_LT(order, 1.2);
}

// ---------------------------------------------------------------------------------------------
// 1b. Never at rest (ρ = ½): the column and the rocking block.
//
// Prediction, one body on the ground (the block lands flat on both corners: its vertical motion
// is a ball's): at rest on g = 0 with ρ > 0 the impact step leaves U⁺ = ρ|U⁻| and deepens q by
// ½h(1 − ρ)|U⁻|, which the projection removes without touching v; the next step is a free one
// (ḡ = hγU⁺ > 0) ending at U⁺ − hg < 0 below the ground, projected again. U⁻ = hg − U⁺ and
// U⁺ = ρU⁻ give the 2-cycle |v| = hg/(1 + ρ), ρhg/(1 + ρ): for ever, O(h), while Moreau–Jean
// (no projection) rests with v = 0 at its O(h) penetration. For the column the same mechanism
// through five contacts gives an exact 2-cycle with speeds multiples of hg/(1 + ρ)/2 = hg/3,
// the largest 9hg (measured; not derived). The late-time window is [T/2, T].

struct late_speeds {
  double min = HUGE_VAL, max = 0.0;  // of ‖v‖∞ over t ∈ [T/2, T]
  step_status status = step_status::success;
};

template <class Stepper, class State>
late_speeds late_speed_range(Stepper st, State x, double h, double T) {
  late_speeds s;
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    const nsts::step_result r = st.step(x, h);
    if (!r.ok()) {
      s.status = r.status;
      break;
    }
    if (x.t >= 0.5 * T) {
      const double v = x.v.template lpNorm<Eigen::Infinity>();
      s.min = std::min(s.min, v);
      s.max = std::max(s.max, v);
    }
  }
  return s;
}

TEST(NonsmoothProjection, BlockKeepsBouncingAtHgOverOnePlusRho) {
  const scenes::rocking_block_parameters p;  // ρ = ½ at both corners
  const auto model = scenes::make_rocking_block(p);
  const auto x0 = scenes::rocking_block_initial_state(p);
  for (const double h : {1.0 / 128, 1.0 / 256, 1.0 / 512}) {
    SCOPED_TRACE(h);
    const double hg = h * p.g / (1.0 + p.rho_plus);
    const late_speeds proj =
        late_speed_range(nsts::moreau_jean_projected<block_model>(model), x0, h, 4.0);
    const late_speeds plain = late_speed_range(nsts::moreau_jean<block_model>(model), x0, h, 4.0);
    ASSERT_EQ(proj.status, step_status::success);
    ASSERT_EQ(plain.status, step_status::success);
    // measured: exactly the 2-cycle (ratios 1.000 and 0.500)
    EXPECT_GE(proj.min, 0.99 * p.rho_plus * hg);
    EXPECT_LE(proj.max, 1.01 * hg);
    EXPECT_GE(proj.max, 0.99 * hg);
    EXPECT_LE(plain.max, 1e-12) << "Moreau-Jean rests";
  }
}

TEST(NonsmoothProjection, ColumnKeepsBouncingAtOrderHg) {
  const scenes::ball_column_parameters p;  // ρ = ½, five balls
  const auto model = scenes::make_ball_column<balls>(p);
  const auto x0 = scenes::ball_column_initial_state<balls>(p);
  for (const double h : {1.0 / 128, 1.0 / 256, 1.0 / 512}) {
    SCOPED_TRACE(h);
    const late_speeds proj = late_speed_range(column_projected(model), x0, h, 6.0);
    const late_speeds plain = late_speed_range(column_plain(model), x0, h, 6.0);
    ASSERT_EQ(proj.status, step_status::success);
    ASSERT_EQ(plain.status, step_status::success);
    // measured: ‖v‖∞ alternates between 26/3 hg and 9 hg
    EXPECT_GE(proj.min, 8.5 * h * p.g);
    EXPECT_LE(proj.max, 9.1 * h * p.g);
    EXPECT_LE(plain.max, 1e-12) << "Moreau-Jean rests";
  }
}

// Library finding (reported, not fixed here): with ρ = 0 a lone body rests under the projection
// (U⁺ = 0, q projected onto g = 0 exactly), but the default column does not. The projection
// leaves ball–ball gaps at ±1 ulp (5.6e-17: 0.3, 0.5, … are not exact in binary); a contact at
// g = +5.6e-17 with U = 0 has ḡ > 0, so moreau_jean's activation rule (ḡ ≤ 0, no tolerance)
// treats it as open, the ball above falls freely for one step, the projection puts it back
// without removing the −hg it gained, and the chatter never ends (‖v‖∞ up to 4.2 hg at
// h = 1/256). With dyadic data (r = 1/8, gaps 1/16, g = 8: every gap exactly 0) it rests
// exactly. If this test fails because the default column now rests, update docs/stability.md.
TEST(NonsmoothProjection, PlasticColumnChattersOnRoundOffGaps) {
  const double h = 1.0 / 256;
  scenes::ball_column_parameters p;
  p.rho = 0.0;
  const late_speeds chatter =
      late_speed_range(column_projected(scenes::make_ball_column<balls>(p)),
                       scenes::ball_column_initial_state<balls>(p), h, 6.0);
  ASSERT_EQ(chatter.status, step_status::success);
  EXPECT_GE(chatter.max, 2.0 * h * p.g);
  EXPECT_LE(chatter.max, 10.0 * h * p.g);
  p.r = 0.125;
  p.ground_gap = p.gap = 0.0625;
  p.g = 8.0;
  const late_speeds dyadic =
      late_speed_range(column_projected(scenes::make_ball_column<balls>(p)),
                       scenes::ball_column_initial_state<balls>(p), h, 6.0);
  ASSERT_EQ(dyadic.status, step_status::success);
  EXPECT_EQ(dyadic.max, 0.0) << "exact gaps: at rest";
}

// ---------------------------------------------------------------------------------------------
// 1c. Where the projection's correction stops converging: the bead column's landing.
//
// The bead column with the scene's data (bead_column_parameters: 1 kg beads of 0.1 m, dropped
// 0.2 m, gaps 0.02 m, ρ = ½), built as a dense ball column (identical H, w, M, f):
// moreau_jean_projected does not compile on bead_column_model itself (its constructor calls
// inertia().solve(q, G) with the sparse G, which diagonal_inertia does not take). For linear g
// each projection pass solves the LCP on the contacts violated now (or with τ > 0) and the
// correction then violates the next contacts up or down a compressed stack, which join in the
// next pass: the set grows by one or a few contacts per pass (at N = 100, h = 1/8: 86 contacts
// in 55 passes), so a step whose correction runs through many more than max_iterations = 50
// contacts ends with projection_failed (state untouched). The passes needed grow with N and
// with h (the landing compresses more of the column per step): measured for N = 100, at most
// 47–49 passes for h ≤ 0.1 (success) and 50+ from h = 0.11 (projection_failed, 55–62 passes
// needed); N = 50 needs at most 26–49 for h ≤ 0.5, N = 200 47–95 for h = 2⁻⁵ … 2⁻².

inline scenes::ball_column_parameters dense_bead_column(long n) {
  const scenes::bead_column_parameters bead;
  scenes::ball_column_parameters p;
  p.balls = n;
  p.r = 0.5 * bead.d;
  p.m = bead.m;
  p.g = bead.g;
  p.rho = bead.rho;
  p.ground_gap = bead.drop;
  p.gap = bead.gap;
  return p;
}

using dense_bead_model = scenes::ball_column_model<nsts::dynamic>;
using dense_bead_projected = nsts::moreau_jean_projected<dense_bead_model>;

struct projection_run {
  step_status status = step_status::success;
  double t = 0.0;
  long max_lcp_solves = 0;  // in one step: the Moreau–Jean LCP + one per projection pass
  bool untouched = true;    // the failing step left the state as it was
};

// max_iterations = 0: the default projection_parameters (a cap of 50 passes).
inline projection_run run_bead_projection(long n, double h, double T, int max_iterations = 0) {
  const scenes::ball_column_parameters p = dense_bead_column(n);
  nsts::projection_parameters pp;
  if (max_iterations > 0) pp.max_iterations = max_iterations;
  dense_bead_projected st(scenes::make_ball_column<nsts::dynamic>(p), {}, pp);
  auto x = scenes::ball_column_initial_state<nsts::dynamic>(p);
  projection_run run;
  const long steps = std::lround(T / h);
  for (long k = 0; k < steps; ++k) {
    const auto before = x;
    const nsts::step_result r = st.step(x, h);
    run.max_lcp_solves = std::max<long>(run.max_lcp_solves, r.work.lcp_solves);
    if (!r.ok()) {
      run.status = r.status;
      run.untouched = x.t == before.t && x.q == before.q && x.v == before.v;
      break;
    }
  }
  run.t = x.t;
  return run;
}

TEST(NonsmoothProjection, BeadColumnProjectionRunsOutOfPassesAboveATenthOfASecond) {
  EXPECT_EQ(nsts::projection_parameters{}.max_iterations, 50) << "update docs/stability.md";
  const projection_run fine = run_bead_projection(100, 1.0 / 16, 1.5);
  EXPECT_EQ(fine.status, step_status::success);
  EXPECT_LE(fine.max_lcp_solves, 50) << "measured 48";
  EXPECT_GE(fine.max_lcp_solves, 30) << "the correction crosses many contacts";

  const projection_run coarse = run_bead_projection(100, 1.0 / 8, 1.5);
  EXPECT_EQ(coarse.status, step_status::projection_failed);
  EXPECT_TRUE(coarse.untouched);
  EXPECT_EQ(coarse.max_lcp_solves, 51) << "the Moreau-Jean LCP and the 50 passes";
  EXPECT_GE(coarse.t, 0.25) << "after the landing at t = 0.2";
  EXPECT_LE(coarse.t, 0.75);

  // It is the cap, not a divergence: 100 passes are enough (measured 55 LCP solves).
  const projection_run more = run_bead_projection(100, 1.0 / 8, 1.5, 100);
  EXPECT_EQ(more.status, step_status::success);
  EXPECT_GT(more.max_lcp_solves, 51);
  EXPECT_LE(more.max_lcp_solves, 70);
}

// ---------------------------------------------------------------------------------------------
// 2. Adaptive Moreau, the guarded rule.
//
// (a) At loose tolerances the ball rests about atol below the ground. The guard bounds the new
// penetration of each accepted step by atol, not the penetration itself: around the
// accumulation at t = 3 the steps are of the size the error test allows, the contact is
// activated while the ball still sinks, and each of the last few bounces may add up to atol.
// Measured −q at t = 5 (paper's ball, atol = rtol = tol, h0 = 1e-3): 1.01, 1.07, 1.00, 0.15,
// 0.90, 1.25, 1.34 atol at tol = 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5, 1e-6 — most of the L1 error
// at tol = 1e-2 (AdaptivePrecisionWork.GuardedRuleOnTheBallBeatsConstantSteps prints its share).

inline nsts::integrate_result adaptive_ball(double tol, double h_min, nsts::state<1>& x,
                                            double* smallest_step = nullptr) {
  nsts::adaptive_moreau_parameters p;
  p.atol = tol;
  p.rtol = tol;
  p.h_min = h_min;
  nsts::adaptive_moreau<scenes::bouncing_ball_model> st(scenes::make_bouncing_ball(), p);
  double smallest = HUGE_VAL;
  const nsts::integrate_result res =
      nsts::integrate_adaptive(st, x, 5.0, 1e-3, [&](const nsts::state<1>& s) {
        if (s.t > 0.0 && s.t < 4.99) smallest = std::min(smallest, st.last_step());
      });
  if (smallest_step != nullptr) *smallest_step = smallest;
  return res;
}

TEST(NonsmoothAdaptive, GuardedBallRestsAboutAtolBelowTheGround) {
  for (const double tol : {3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5, 1e-6}) {
    SCOPED_TRACE(tol);
    auto x = scenes::bouncing_ball_initial_state();
    const nsts::integrate_result res = adaptive_ball(tol, 1e-10, x);
    ASSERT_TRUE(res.ok()) << nsts::to_string(res.status);
    const double depth = -x.q(0);
    std::printf("  tol %.0e: rests %.3e below the ground (%.2f atol)\n", tol, depth, depth / tol);
    EXPECT_GT(depth, 0.1 * tol);
    EXPECT_LE(depth, 1.5 * tol);
    if (tol >= 3e-3) {
      EXPECT_GE(depth, 0.9 * tol) << "loose tolerances: about atol";
    }
  }
}

// (b) The minimum step. At a landing the local error of q is O(h·V) (the impact is not on the
// grid), so the error test (59) alone shrinks the step there to h = O(atol/V); the guard asks
// the same order: a step of h landing at speed V penetrates by at most (1 − γ)(h/2)V on the
// half-step before the contact is seen and ½(h/2)(1 − ρ)V on the impact's half-step, within
// atol for h ≤ h_g = atol / (V((1 − γ)/2 + (1 − ρ)/4)) (= 4/3 atol for the ball: V = 2,
// γ = ρ = ½). With h_min above what the landing needs, the retry that would need h < h_min ends
// the run with step_too_small at the first impact (t = 1), x the last accepted state. Measured
// for tol = 1e-4 … 1e-8: the smallest accepted step is 0.90–0.94 h_g (unchanged with the
// guard's threshold doubled: the error test binds); success for h_min ≤ 0.75 h_g,
// step_too_small from h_min = 1.05 h_g.
TEST(NonsmoothAdaptive, MinimumStepBoundaryIsTheLandingStepAtolOverV) {
  for (const double tol : {1e-4, 1e-6, 1e-8}) {
    SCOPED_TRACE(tol);
    const double V = 2.0, h_g = tol / (V * (0.25 + 0.125));
    auto x = scenes::bouncing_ball_initial_state();
    double smallest = 0.0;
    const nsts::integrate_result ok = adaptive_ball(tol, 0.5 * h_g, x, &smallest);
    EXPECT_TRUE(ok.ok()) << nsts::to_string(ok.status);
    EXPECT_GE(smallest, 0.5 * h_g);
    EXPECT_LE(smallest, h_g);
    auto y = scenes::bouncing_ball_initial_state();
    const nsts::integrate_result stop = adaptive_ball(tol, 1.5 * h_g, y);
    EXPECT_EQ(stop.status, step_status::step_too_small);
    EXPECT_NEAR(stop.t, 1.0, 1e-3) << "at the first impact";
    EXPECT_EQ(y.t, stop.t) << "the state is the last accepted one";
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Event-driven (optional component sundials): what the rest heuristic trades.
//
// The ball's impacts accumulate at t∞ = 3. The resolution guard stops the run with
// event_accumulation at the first bounce lower than min_bounce_height·atol (10 atol), i.e. at
// most 2U⁺/(|a|(1 − ρ)), U⁺ = √(2|a|·10·atol), before t∞ (status, time reached and the bound:
// EventDrivenAccuracy.BallAccumulationEndsOnTheGuardNearThree). The rest heuristic closes the
// contact at that same event and carries on to T: it neglects bounces of height ≤ 10 atol and
// speed ≤ U⁺ (landing at ≤ U⁺/ρ), so over the window [t_close, t∞] of length
// ≤ 2U⁺/(|a|(1 − ρ)) = O(√atol) it is wrong by ≤ 10 atol in q and ≤ U⁺/ρ = O(√atol) in v, and
// the rest starts that early; in exchange it reaches T, at rest with λ = −f, for a handful of
// force evaluations. Measured (grid 2⁻¹²), tol = 1e-6 / 1e-8: closes at 2.991220 / 2.998936
// (0.69 / 0.84 of the bound); from there q error 5.2 / 6.0 atol, v error 1.16 / 0.77 U⁺
// (U⁺ = 6.3e-3 / 6.3e-4); q error over the whole run 8.2 / 9.7 atol; 13 more force evaluations
// than the guarded run (261 / 248, 415 / 402).
#ifdef NSTS_STABILITY_EVENT_DRIVEN
struct event_driven_run {
  nsts::integrate_result res;
  double last_impact = 0.0, lambda = 0.0;
  double q_error = 0.0;                      // max over the whole grid
  double q_error_rest = 0.0, v_error_rest = 0.0;  // max over t ≥ the closing (window + rest)
};

// Output grid 2⁻¹² (it does not change CVODE's steps): fine enough to sample the neglected
// window [t_close, 3] (about 36 points at tol = 1e-6, 4 at 1e-8).
inline event_driven_run event_driven_ball(double tol, bool heuristic) {
  const scenes::bouncing_ball_parameters bp;
  const scenes::bouncing_ball_exact exact(bp, 5.0);
  nsts::event_driven_parameters p;
  p.atol = tol;
  p.rtol = tol;
  p.rest_heuristic = heuristic;
  nsts::event_driven<scenes::bouncing_ball_model> st(scenes::make_bouncing_ball(bp), p);
  auto x = scenes::bouncing_ball_initial_state(bp);
  event_driven_run run;
  std::vector<double> ts, q_err, v_err;
  run.res = nsts::integrate_event_driven(st, x, 5.0, 1.0 / 4096, [&](const nsts::state<1>& y) {
    ts.push_back(y.t);
    q_err.push_back(std::abs(y.q(0) - exact.q(y.t)));
    v_err.push_back(std::min(std::abs(y.v(0) - exact.v_minus(y.t)),
                             std::abs(y.v(0) - exact.v_plus(y.t))));
  });
  run.last_impact = st.impact_times().empty() ? 0.0 : st.impact_times().back();
  run.lambda = st.multiplier()(0);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    run.q_error = std::max(run.q_error, q_err[i]);
    if (ts[i] > run.last_impact) {
      run.q_error_rest = std::max(run.q_error_rest, q_err[i]);
      run.v_error_rest = std::max(run.v_error_rest, v_err[i]);
    }
  }
  return run;
}

TEST(NonsmoothEventDriven, RestHeuristicNeglectsBouncesBelowTenAtolForReachingT) {
  for (const double tol : {1e-6, 1e-8}) {
    SCOPED_TRACE(tol);
    const double a = 2.0, rho = 0.5;
    const double U = std::sqrt(2.0 * a * 10.0 * tol);
    const double early = 2.0 * U / (a * (1.0 - rho));
    const event_driven_run guard = event_driven_ball(tol, false);
    const event_driven_run rest = event_driven_ball(tol, true);
    EXPECT_EQ(guard.res.status, step_status::event_accumulation);
    ASSERT_TRUE(rest.res.ok()) << nsts::to_string(rest.res.status);
    EXPECT_EQ(rest.res.t, 5.0);
    EXPECT_NEAR(rest.lambda, 2.0, 1e-12);
    // The contact closes at the event where the guard stops, up to `early` before t∞ = 3.
    EXPECT_EQ(rest.last_impact, guard.res.t);
    EXPECT_LT(rest.last_impact, 3.0);
    EXPECT_GT(rest.last_impact, 3.0 - 1.2 * early);
    std::printf("  tol %.0e: closes at %.6f (%.2f of the bound); after it q error %.2e "
                "(%.1f atol), v error %.2e (%.2f U+); whole run q error %.2e; %ld against %ld "
                "force evaluations\n",
                tol, rest.last_impact, (3.0 - rest.last_impact) / early, rest.q_error_rest,
                rest.q_error_rest / tol, rest.v_error_rest, rest.v_error_rest / U, rest.q_error,
                rest.res.work.force_evaluations, guard.res.work.force_evaluations);
    // What the heuristic neglects: bounces at most 10 atol high, leaving at most U+ (landing at
    // U+/ρ: near the closing the exact ball may still be on its previous flight).
    EXPECT_LE(rest.q_error_rest, 10.0 * tol);
    EXPECT_LE(rest.v_error_rest, U / rho);
    EXPECT_GE(rest.v_error_rest, 0.1 * U) << "the neglected speed is O(sqrt(atol))";
    EXPECT_LE(rest.q_error, 20.0 * tol);
    EXPECT_LE(rest.res.work.force_evaluations, guard.res.work.force_evaluations + 50);
  }
}
#endif

// ---------------------------------------------------------------------------------------------
// 4. LCP backends at their boundaries.
//
// (a) PGS on the bead column's landing. W = HᵀM⁻¹H is tridiag(−1, 2, −1)/m with W₀₀ = 1/m (the
// ground contact has one bead): its eigenvalues are (2 − 2cos θₖ)/m, θₖ = (2k − 1)π/(2N + 1),
// so Gauss–Seidel's contraction on the all-active problem is cos²(π/(2N + 1)) ≈ 1 − π²/(4N²)
// and a reduction by 1e-10 takes ln(1e10)·4N²/π² ≈ 9.3 N² sweeps: the cap of 10⁴ sweeps is
// reached from N ≈ √(10⁴/9.3) ≈ 33. Measured (h = 1e-3, T = 3, the scene's data): the worst
// step takes 7.3–8.8 N² sweeps (N = 5 … 35); N ≤ 35 lands and rests, N ≥ 36 fails with
// lcp_failed during the landing (t ≈ 0.46–0.75), N = 100 too (the test cited above).

using bead_model = scenes::bead_column_model;

struct pgs_run {
  step_status status = step_status::success;
  long max_sweeps = 0;  // in one step
};

inline pgs_run pgs_landing(long n) {
  scenes::bead_column_parameters p;
  p.beads = n;
  nsts::moreau_jean<bead_model, nsts::sparse_pgs_lcp> st(scenes::make_bead_column(p));
  auto x = scenes::bead_column_initial_state(p);
  pgs_run run;
  for (int k = 0; k < 3000; ++k) {
    const auto before = x;
    const nsts::step_result r = st.step(x, 1e-3);
    run.max_sweeps = std::max<long>(run.max_sweeps, r.work.lcp_iterations);
    if (!r.ok()) {
      run.status = r.status;
      EXPECT_EQ(x.q, before.q);
      EXPECT_EQ(x.v, before.v);
      break;
    }
  }
  return run;
}

TEST(NonsmoothLcp, PgsLandsSmallBeadColumnsAndFailsAboveThePredictedSize) {
  const double pi = std::acos(-1.0);
  const double predicted_n = std::sqrt(1e4 / (std::log(1e10) * 4.0 / (pi * pi)));
  EXPECT_NEAR(predicted_n, 33.0, 0.5);
  for (const long n : {10L, 24L}) {
    SCOPED_TRACE(n);
    const pgs_run run = pgs_landing(n);
    EXPECT_EQ(run.status, step_status::success);
    const double per_n2 = static_cast<double>(run.max_sweeps) / static_cast<double>(n * n);
    std::printf("  N = %ld: worst step %ld sweeps (%.2f N^2)\n", n, run.max_sweeps, per_n2);
    EXPECT_GE(per_n2, 0.5 * 9.3);  // measured 8.6, 8.0
    EXPECT_LE(per_n2, 1.2 * 9.3);
  }
  const pgs_run big = pgs_landing(48);  // √2 × the predicted boundary
  EXPECT_EQ(big.status, step_status::lcp_failed);
  EXPECT_EQ(big.max_sweeps, 10000) << "the sweep cap";
}

// (b) Lemke on Murty's problem (M upper triangular, 1 on the diagonal, 2 above; qᵢ =
// −(2ⁿ⁺¹ − 2ⁱ)): exactly 2ⁿ pivots (derived at LemkeLcp.MurtyExampleTakesTwoToTheNPivots),
// against the default cap max(8192, 100(n + 1)): solved for n ≤ 13 (8192 = 2¹³ pivots), and for
// every n ≥ 14 the cap is reached (2ⁿ > 100(n + 1) for all n ≥ 10): iteration_limit after
// exactly the cap's pivots, a finite z and its residual, never solved. Raising the cap to 2ⁿ
// solves it.
TEST(NonsmoothLcp, LemkeReachesItsCapOnMurtysProblemFromFourteen) {
  for (const int n : {14, 15}) {
    SCOPED_TRACE(n);
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) M(i, j) = 2.0;
      q(i) = -(std::ldexp(1.0, n + 1) - std::ldexp(1.0, i + 1));
    }
    nsts::lemke_lcp<> lemke;
    ASSERT_EQ(lemke.pivot_limit(n), 8192);
    Eigen::VectorXd z;
    const nsts::lcp_report r = lemke.solve(M, q, z);
    EXPECT_EQ(r.status, nsts::lcp_status::iteration_limit);
    EXPECT_EQ(r.iterations, 8192);
    ASSERT_EQ(z.size(), n);
    EXPECT_TRUE(z.allFinite());
    EXPECT_EQ(r.residual, nsts::lcp_residual(M, q, z).relative);
    EXPECT_GT(r.residual, lemke.tolerance);
    lemke.max_pivots = 1 << n;
    z.resize(0);
    const nsts::lcp_report full = lemke.solve(M, q, z);
    EXPECT_EQ(full.status, nsts::lcp_status::solved);
    EXPECT_EQ(full.iterations, 1 << n);
    EXPECT_EQ(z(n - 1), std::ldexp(1.0, n));
  }
}

// (c) Block pivoting on redundant contacts, Newton and Lemke where it stops. Block pivoting
// (the sparse scenes' default) factorizes W_FF on its current set F; on a singular positive
// semidefinite W (more contacts than the body has degrees of freedom to constrain: a box on
// four points, a contact listed twice) F = {every pressing contact} makes W_FF singular at the
// first iteration: not_applicable (nothing proved), z finite — when the factorization's pivot
// test sees the singularity, which round-off decides (below). These problems have a solution
// (the catalogue's delassus_from: the optimality system of a feasible projection): Lemke
// (guaranteed on feasible PSD problems) and semismooth Newton (Levenberg–Marquardt fallback on
// the singular Jacobian; degenerate solutions converge in 5–6 iterations as nondegenerate ones
// do) solve them. Without a solution Newton spends its whole cap: iteration_limit after 100
// iterations (on all 190 problems of the infeasible PSD family), block pivoting iteration_limit
// (95), not_applicable (85) or roundoff_limited (10), Lemke ray_termination (190, a proof);
// no solved (the contract suite: LcpContract.InfeasiblePsdFamilyIsNeverSolved).

// Two redundant-contact problems of the LCP catalogue (tests/lcp/lcp_catalogue.hpp, rebuilt
// here): W = GᵀM⁻¹G, q = Gᵀb, solvable (the optimality system of a feasible projection).
struct redundant_problem {
  const char* name;
  Eigen::MatrixXd W;
  Eigen::VectorXd q;
};

inline redundant_problem delassus(const char* name, const Eigen::MatrixXd& G,
                                  const Eigen::VectorXd& mass, const Eigen::VectorXd& b) {
  return {name, G.transpose() * mass.cwiseInverse().asDiagonal() * G, G.transpose() * b};
}

// A planar box (x, y, θ; 1 × 0.4, mass 1) falling on four points of its bottom edge: rank 2.
// `inertia` its moment of inertia, (1² + 0.4²)/12 as the catalogue computes it by default.
inline redundant_problem box_on_four_points(double inertia = (1.0 * 1.0 + 0.4 * 0.4) / 12.0) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, 4);
  const double a[4] = {-0.5, -1.0 / 6.0, 1.0 / 6.0, 0.5};
  for (Eigen::Index i = 0; i < 4; ++i) {
    G(1, i) = 1.0;
    G(2, i) = a[i];
  }
  const Eigen::Vector3d mass(1.0, 1.0, inertia), b(0.3, -2.0, 0.7);
  return delassus("box on four points", G, mass, b);
}

// A planar body against the ground, a wall and a slanted wall, every contact listed twice.
inline redundant_problem duplicated_contacts() {
  Eigen::MatrixXd G(3, 6);
  const double columns[3][3] = {{0.0, 1.0, 0.3}, {1.0, 0.0, -0.2}, {-0.6, 0.8, 0.1}};
  for (Eigen::Index c = 0; c < 3; ++c) {
    for (Eigen::Index twin = 0; twin < 2; ++twin) {
      for (Eigen::Index d = 0; d < 3; ++d) G(d, 2 * c + twin) = columns[c][d];
    }
  }
  const Eigen::Vector3d mass(2.0, 2.0, 0.25), b(-1.0, -2.0, 0.5);
  return delassus("duplicated contacts", G, mass, b);
}

TEST(NonsmoothLcp, BlockPivotingIsNotApplicableOnRedundantContactsThatLemkeAndNewtonSolve) {
  for (const redundant_problem& p : {box_on_four_points(), duplicated_contacts()}) {
    SCOPED_TRACE(p.name);
    Eigen::VectorXd z;
    const nsts::lcp_report bpp = nsts::block_pivoting_lcp{}.solve(p.W, p.q, z);
    EXPECT_EQ(bpp.status, nsts::lcp_status::not_applicable);
    EXPECT_EQ(bpp.iterations, 1);
    ASSERT_EQ(z.size(), p.q.size());
    EXPECT_TRUE(z.allFinite());
    z.resize(0);
    const nsts::lcp_report lemke = nsts::lemke_lcp<>{}.solve(p.W, p.q, z);
    EXPECT_EQ(lemke.status, nsts::lcp_status::solved);
    EXPECT_TRUE(nsts::lcp_residual(p.W, p.q, z).within(1e-10));
    z.resize(0);
    const nsts::lcp_report newton = nsts::newton_lcp<>{}.solve(p.W, p.q, z);
    EXPECT_EQ(newton.status, nsts::lcp_status::solved);
    EXPECT_LE(newton.iterations, 10);
    EXPECT_TRUE(nsts::lcp_residual(p.W, p.q, z).within(1e-10));
  }
  // The singularity is found by the factorization's pivot test, so round-off decides: with the
  // inertia 1.4e-17 lower ((1 + 0.16)/12: 0.4·0.4 − 0.16 = 2.8e-17 in binary) the singular
  // W_FF goes unnoticed and block pivoting returns a z that passes the shared residual, i.e. a true
  // solution: never a false success either way, but no guarantee.
  {
    const redundant_problem p = box_on_four_points((1.0 + 0.16) / 12.0);
    Eigen::VectorXd z;
    const nsts::lcp_report bpp = nsts::block_pivoting_lcp{}.solve(p.W, p.q, z);
    EXPECT_EQ(bpp.status, nsts::lcp_status::solved) << "the knife edge moved: update the docs";
    EXPECT_TRUE(nsts::lcp_residual(p.W, p.q, z).within(1e-10));
    EXPECT_GE(z.minCoeff(), 0.0);
  }
  // Without a solution (W = [[1, −1], [−1, 1]], q = (−1, −1): w₁ + w₂ = −2 for every z).
  Eigen::Matrix2d S;
  S << 1.0, -1.0, -1.0, 1.0;
  const Eigen::Vector2d q(-1.0, -1.0);
  Eigen::VectorXd z;
  const nsts::lcp_report newton = nsts::newton_lcp<>{}.solve(S, q, z);
  EXPECT_EQ(newton.status, nsts::lcp_status::iteration_limit);
  EXPECT_EQ(newton.iterations, nsts::newton_lcp<>{}.max_iterations);
  EXPECT_TRUE(z.allFinite());
  z.resize(0);
  EXPECT_EQ(nsts::lemke_lcp<>{}.solve(S, q, z).status, nsts::lcp_status::ray_termination);
}

}  // namespace nonsmooth_stability
