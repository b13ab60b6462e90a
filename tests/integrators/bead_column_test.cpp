// The bead column (scenes/bead_column.hpp), the many-contact scene of the sparse path, with
// Moreau–Jean and its default sparse backend (block principal pivoting):
// - every gap stays above the bound the scheme implies, −(2 − ρ)(h/2)·(largest approach speed)
//   − h²g, and the penetration is O(h);
// - the column comes to rest, each contact carrying the weight above it (P_i = h (N − i) m g);
// - the sparse path reproduces the dense path (dense H, Lemke) step for step;
// - projected Gauss–Seidel cannot solve the landing of 100 beads within its sweep cap, and
//   the stepper says so (lcp_failed, the state untouched) — why it is not the default.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include <nsts/nsts.hpp>
#include <nsts/scenes/bead_column.hpp>

#include "nsts_test_support.hpp"

namespace {

using nsts::dynamic;
using bead_model = nsts::scenes::bead_column_model;

static_assert(
    std::is_same_v<nsts::moreau_jean<bead_model>::backend_type, nsts::block_pivoting_lcp>);

struct run_summary {
  double min_gap = HUGE_VAL;           // over every contact and step
  double max_approach = 0.0;           // largest −U_i at the start of a step
  double worst_gap_margin = HUGE_VAL;  // min over steps of g + (2 − ρ)(h/2)·(max approach) + h²g
  long steps = 0;
  long lcp_iterations = 0, lcp_solves = 0;
};

template <class Stepper>
run_summary run(Stepper& st, const nsts::scenes::bead_column_parameters& p, nsts::state<dynamic>& x,
                double T, double h) {
  run_summary s;
  const auto& c = st.model().constraints();
  while (x.t < T - 1e-12) {
    const Eigen::VectorXd U = c.jacobian_transpose() * x.v;
    const double approach = std::max(0.0, -U.minCoeff());
    s.max_approach = std::max(s.max_approach, approach);
    const auto r = st.step(x, h);
    EXPECT_TRUE(r.ok()) << nsts::to_string(r.status) << " at t = " << x.t;
    if (!r.ok()) break;
    const Eigen::VectorXd U1 = c.jacobian_transpose() * x.v;
    s.max_approach = std::max(s.max_approach, -U1.minCoeff());
    const Eigen::VectorXd g = c.gap(x.q);
    s.min_gap = std::min(s.min_gap, g.minCoeff());
    s.worst_gap_margin = std::min(
        s.worst_gap_margin, g.minCoeff() + (2.0 - p.rho) * 0.5 * h * s.max_approach + h * h * p.g);
    s.lcp_iterations += r.work.lcp_iterations;
    s.lcp_solves += r.work.lcp_solves;
    ++s.steps;
  }
  return s;
}

// Lands, bounces and comes to rest: N = 10 and 100 with the scene's defaults (drop 0.2 m, gaps
// 0.02 m, ρ = 0.5) by T = 3; N = 1000 as a compact column (d = 1 cm, gaps 1 mm, 11 m tall).
TEST(BeadColumn, GapsBoundedAndComesToRestWithTheWeightOnEveryContact) {
  struct scene_case {
    long beads;
    double d, gap, T;
  };
  for (const scene_case sc : {scene_case{10, 0.1, 0.02, 3.0}, scene_case{100, 0.1, 0.02, 3.0},
                              scene_case{1000, 0.01, 0.001, 4.0}}) {
    SCOPED_TRACE("N = " + std::to_string(sc.beads));
    nsts::scenes::bead_column_parameters p;
    p.beads = sc.beads;
    p.d = sc.d;
    p.gap = sc.gap;
    const double h = 1e-3;
    nsts::moreau_jean<bead_model> st(nsts::scenes::make_bead_column(p));
    auto x = nsts::scenes::bead_column_initial_state(p);
    const run_summary s = run(st, p, x, sc.T, h);
    ASSERT_EQ(s.steps, std::lround(sc.T / h));
    nsts::moreau_jean<bead_model> half(nsts::scenes::make_bead_column(p));
    auto x_half = nsts::scenes::bead_column_initial_state(p);
    const run_summary s_half = run(half, p, x_half, sc.T, h / 2);
    std::printf("N = %ld: min gap %.4e at h, %.4e at h/2; largest approach speed %.3f, %.3f\n",
                sc.beads, s.min_gap, s_half.min_gap, s.max_approach, s_half.max_approach);
    // Penetration bound of the scheme (θ = 1/2, activation ḡ = g + h/2·U ≤ 0): a contact
    // inactive at a step ends it with g > (h/2)·U_{k+1}; a step where it is active with
    // approach speed u leaves U ≥ ρu (Newton's law), so g falls by at most (h/2)(1 − ρ)u more:
    // g ≥ −(2 − ρ)(h/2)·a, a the largest approach speed at any step boundary, plus O(h²g).
    EXPECT_GE(s.worst_gap_margin, 0.0)
        << "min gap " << s.min_gap << ", max approach speed " << s.max_approach;
    EXPECT_GE(s_half.worst_gap_margin, 0.0)
        << "min gap " << s_half.min_gap << ", max approach speed " << s_half.max_approach;
    EXPECT_LT(s.min_gap, 0.0);  // the bound is not vacuous: contacts do penetrate a little
    // … and the penetration is O(h): halving h at least nearly halves it (0.24–0.50 measured).
    EXPECT_GE(s_half.min_gap, 0.6 * s.min_gap);
    // At rest: every velocity zero, every contact pressed with the weight above it.
    EXPECT_LE(x.v.cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd& P = st.impulse();
    double worst = 0.0;
    for (Eigen::Index i = 0; i < p.beads; ++i) {
      const double weight = static_cast<double>(p.beads - i) * p.m * p.g;
      worst =
          std::max(worst, std::abs(P(i) / h - weight) / (static_cast<double>(p.beads) * p.m * p.g));
    }
    EXPECT_LE(worst, 1e-12);
    // A few factorizations per solve, with the previous impulses as warm start.
    EXPECT_LE(static_cast<double>(s.lcp_iterations) / static_cast<double>(s.lcp_solves), 5.0);
  }
}

// The sparse path's step tests q and v for finiteness through its result (the block pivoting
// backend sees a non-finite b first and reports bad input): each still throws naming the
// coefficient, at rest (every contact in the LCP) and in the fall, and changes nothing.
TEST(BeadColumn, NonFiniteStateThrowsNamingItAndChangesNothing) {
  nsts::scenes::bead_column_parameters p;
  p.beads = 5;
  const double h = 1e-3;
  nsts::moreau_jean<bead_model> st(nsts::scenes::make_bead_column(p));
  auto x = nsts::scenes::bead_column_initial_state(p);
  const auto falling = x;
  run(st, p, x, 3.0, h);
  ASSERT_LE(x.v.cwiseAbs().maxCoeff(), 1e-12);  // at rest: every contact active
  ASSERT_GT(st.impulse().minCoeff(), 0.0);
  nsts_test::expect_non_finite_state_rejected(st, st, x, h);
  nsts_test::expect_non_finite_state_rejected(st, st, falling, h);
}

// The same column with a dense Jacobian, dense Delassus matrix and Lemke's method: the sparse
// path (sparse W, block pivoting on the active set in place) must agree step for step.
TEST(BeadColumn, SparsePathMatchesTheDensePath) {
  nsts::scenes::bead_column_parameters p;
  p.beads = 12;
  const bead_model sparse_model = nsts::scenes::make_bead_column(p);
  using dense_model =
      nsts::mechanical_system<nsts::diagonal_inertia<dynamic>, nsts::constant_force<dynamic>,
                              nsts::linear_constraints<dynamic, dynamic>,
                              nsts::newton_impact_law<dynamic>>;
  const Eigen::MatrixXd H = sparse_model.constraints().jacobian();
  const dense_model dm(
      nsts::diagonal_inertia<dynamic>(Eigen::VectorXd::Constant(p.beads, p.m)),
      nsts::constant_force<dynamic>(Eigen::VectorXd::Constant(p.beads, -p.m * p.g)),
      nsts::linear_constraints<dynamic, dynamic>(H, sparse_model.constraints().offset()),
      nsts::newton_impact_law<dynamic>(p.beads, p.rho));
  nsts::moreau_jean<bead_model> sparse_stepper(sparse_model);
  nsts::moreau_jean<dense_model> dense_stepper(dm);
  static_assert(std::is_same_v<decltype(dense_stepper)::backend_type, nsts::lemke_lcp<dynamic>>);
  auto xs = nsts::scenes::bead_column_initial_state(p);
  auto xd = xs;
  double worst = 0.0;
  long contact_steps = 0;
  for (int k = 0; k < 2500; ++k) {
    const auto rs = sparse_stepper.step(xs, 1e-3);
    const auto rd = dense_stepper.step(xd, 1e-3);
    ASSERT_TRUE(rs.ok() && rd.ok()) << "step " << k;
    ASSERT_EQ(rs.active_contacts, rd.active_contacts) << "step " << k;
    contact_steps += rs.active_contacts > 0 ? 1 : 0;
    worst =
        std::max({worst, (xs.q - xd.q).cwiseAbs().maxCoeff(), (xs.v - xd.v).cwiseAbs().maxCoeff()});
  }
  EXPECT_GT(contact_steps, 1000);
  EXPECT_LE(worst, 1e-10);
}

// PSOR on the landing of 100 beads: the Delassus matrix is tridiagonal with condition number
// ~N², PGS needs O(N²) sweeps and stops at its cap. The step must report it and leave x alone.
TEST(BeadColumn, ProjectedGaussSeidelFailsLoudlyOnTheLanding) {
  nsts::scenes::bead_column_parameters p;
  p.beads = 100;
  nsts::moreau_jean<bead_model, nsts::sparse_pgs_lcp> st(nsts::scenes::make_bead_column(p));
  auto x = nsts::scenes::bead_column_initial_state(p);
  bool failed = false;
  for (int k = 0; k < 3000 && !failed; ++k) {
    const auto before = x;
    const auto r = st.step(x, 1e-3);
    if (!r.ok()) {
      failed = true;
      EXPECT_EQ(r.status, nsts::step_status::lcp_failed);
      EXPECT_EQ(x.t, before.t);
      EXPECT_EQ(x.q, before.q);
      EXPECT_EQ(x.v, before.v);
    }
  }
  EXPECT_TRUE(failed) << "PGS solved every step: the default backend choice should be revisited";
}

}  // namespace
