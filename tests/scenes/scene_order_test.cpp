// Empirical orders on two multibody scenes without an exact solution (label `convergence`):
//
//   pendulum  the double pendulum against a wall, T = 2: three impacts, one at a time, with
//             configuration-dependent inertia, gyroscopic forces and a nonlinear gap;
//   column    the column of five balls, ρ = 1/2, T = 3: a cascade of impacts, accumulations
//             between balls, then rest.
//
// The reference is Radau IIA 5's hybrid at h_ref = 2^-14. It is checked against a second
// family: half-explicit Dormand–Prince 5 at the same h_ref (explicit stages, no Newton), and
// the distance between the two, measured in each norm below, is that norm's floor. (A third,
// the event-driven integrator, CVODE's BDF with root finding and one impact at a time,
// converges to the same reference as its tolerance shrinks: tests/sundials.)
//
// Errors of a run with step h = 2^-k against the reference on the run's own grid (h_ref
// divides h): the grid L1 norm (the paper's (21), max-norm over the coordinates) of q and of v,
// and the Hausdorff distance (20) between the filled-in graphs of the run's grid function and
// of the reference's on the same grid, q and v, the largest over the coordinates. (Against the
// reference's fine graph the Hausdorff distance of any grid method is O(h): the chord across
// an impact's step misses the kink of q by up to h·|[q̇]|/4. On the run's own grid it measures
// the error of the values, jumps shifted in time included.)
//
// The order is the least-squares slope over the points whose error exceeds 20 times the norm's
// floor, at least 3 of them, over the ranges given in the tests below (chosen where each method
// runs: the implicit tableaux end in newton_not_converged at h ≥ 2^-4 on the pendulum). Required:
// order ≥ p − 0.3 in each of the four norms, p the method's order (1 for Moreau–Jean and its
// projected variant), for every method on the pendulum and for the hybrids but explicit Euler's
// on the column. Explicit Euler's hybrid never comes to rest (a bounce lasts at least one step)
// and Moreau–Jean resolves the column's cascade only at small h: both are measured and shown,
// and Moreau–Jean's regime is pinned by its own test below. docs/rk_moreau.md, "Orders on the
// multibody scenes", has the measured orders.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "nsts/integrate/integrate_const.hpp"
#include "nsts/integrate/observers.hpp"
#include "nsts/integrators/half_explicit_rk_moreau.hpp"
#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/integrators/moreau_jean_projected.hpp"
#include "nsts/integrators/rk_moreau.hpp"
#include "nsts/norms/order_fit.hpp"
#include "nsts/norms/reference_errors.hpp"
#include "nsts/scenes/ball_column.hpp"
#include "nsts/scenes/double_pendulum_wall.hpp"

namespace {
namespace scene_order {

namespace scenes = nsts::scenes;

constexpr int balls = 5;
using column_model = scenes::ball_column_model<balls>;
using pendulum_model = scenes::double_pendulum_wall_model;

constexpr int k_ref = 14;  // h_ref = 2^-14

/// A run's grid values and how it ended.
template <int N>
struct grid_run {
  std::vector<double> t;
  std::vector<nsts::vector<N>> q, v;
  nsts::integrate_result result;
};

template <class Stepper, int N>
grid_run<N> run(Stepper& stepper, nsts::state<N> x, double T, double h) {
  nsts::trajectory<N> traj;
  grid_run<N> out;
  out.result = nsts::integrate_const(stepper, x, T, h, traj);
  out.t = traj.times();
  out.q = traj.positions();
  out.v = traj.velocities();
  return out;
}

/// The four norms of an error, in this order.
enum norm : std::size_t { q_L1, v_L1, q_hausdorff, v_hausdorff, norms };
const char* const norm_names[norms] = {"q L1", "v L1", "q Hausdorff", "v Hausdorff"};
using errors = std::array<double, norms>;

/// The errors of `a` against `ref` on a's grid (its step a multiple of ref's).
template <int N>
errors measure(const grid_run<N>& a, const grid_run<N>& ref) {
  const nsts::reference_errors e =
      nsts::measure_against_reference(a.t, a.q, a.v, ref.t, ref.q, ref.v);
  return {e.q_L1, e.v_L1, e.q_hausdorff, e.v_hausdorff};
}

/// A scene: its model, initial state, horizon, and the reference with its floors.
template <class Model>
struct scene {
  static constexpr int N = Model::dofs_at_compile_time;
  const char* name;
  Model model;
  nsts::state<N> x0;
  double T;
  grid_run<N> ref;
  errors floor{};
  double ref_difference = 0.0;  // max |q_radau5 − q_dopri5| over the reference grid

  scene(const char* scene_name, Model m, nsts::state<N> x, double horizon)
      : name(scene_name), model(std::move(m)), x0(std::move(x)), T(horizon) {
    const double h_ref = std::ldexp(1.0, -k_ref);
    nsts::rk_moreau<Model, nsts::radau_iia_5> radau(model);
    ref = run(radau, x0, T, h_ref);
    nsts::half_explicit_rk_moreau<Model, nsts::dormand_prince_5> dopri(model);
    const grid_run<N> second = run(dopri, x0, T, h_ref);
    EXPECT_EQ(ref.result.status, nsts::step_status::success);
    EXPECT_EQ(second.result.status, nsts::step_status::success);
    floor = measure(second, ref);
    for (std::size_t i = 0; i < ref.t.size(); ++i) {
      ref_difference = std::max(ref_difference, (ref.q[i] - second.q[i]).cwiseAbs().maxCoeff());
    }
    std::printf("[%s] reference: Radau IIA 5 and Dormand-Prince 5 at h = 2^-%d differ by %.2e "
                "(max |q|); floors", name, k_ref, ref_difference);
    for (std::size_t n = 0; n < norms; ++n) std::printf(" %s %.2e", norm_names[n], floor[n]);
    std::printf("\n");
  }
};

const scene<pendulum_model>& pendulum() {
  static const scene<pendulum_model> s("pendulum", scenes::make_double_pendulum_wall(),
                                       scenes::double_pendulum_wall_initial_state(), 2.0);
  return s;
}

const scene<column_model>& column() {
  static const scenes::ball_column_parameters p;
  static const scene<column_model> s("column", scenes::make_ball_column<balls>(p),
                                     scenes::ball_column_initial_state<balls>(p), 3.0);
  return s;
}

/// Sweeps `Stepper` over h = 2^-k, k = lo … hi, and checks the order in every norm: the fit
/// over the errors above 20 × floor must have ≥ 3 points and reach `order − 0.3`, unless
/// `claimed` is false (measured and shown only).
template <class Stepper, class Model>
void check_order(const scene<Model>& s, const char* method, int order, int lo, int hi,
                 bool claimed) {
  SCOPED_TRACE(std::string(s.name) + ", " + method);
  ASSERT_LE(hi, k_ref) << "the reference's grid must contain the run's";
  std::vector<double> hs;
  std::vector<errors> es;
  for (int k = lo; k <= hi; ++k) {
    const double h = std::ldexp(1.0, -k);
    Stepper stepper(s.model);
    const auto a = run(stepper, s.x0, s.T, h);
    ASSERT_EQ(a.result.status, nsts::step_status::success) << "h = 2^-" << k;
    hs.push_back(h);
    es.push_back(measure(a, s.ref));
  }
  std::printf("[%s] %-20s p = %d, h = 2^-%d .. 2^-%d:", s.name, method, order, lo, hi);
  for (std::size_t n = 0; n < norms; ++n) {
    std::vector<double> e;
    for (const auto& x : es) e.push_back(x[n]);
    const nsts::order_fit fit = nsts::fit_order(hs, e, 20.0 * s.floor[n]);
    std::printf(" %s %.2f (%zu pts, %.1e..%.1e)", norm_names[n], fit.order, fit.points, e.front(),
                e.back());
    if (!claimed) continue;
    EXPECT_GE(fit.points, 3u) << norm_names[n] << ": too few errors above the floor";
    EXPECT_GE(fit.order, order - 0.3) << norm_names[n];
  }
  std::printf("%s\n", claimed ? "" : "  (not claimed)");
}

template <class Model>
using mj = nsts::moreau_jean<Model>;

/// Moreau–Jean with θ = 1 (the default is ½).
template <class Model>
struct mj_theta1 : nsts::moreau_jean<Model> {
  explicit mj_theta1(const Model& m) : nsts::moreau_jean<Model>(m, params()) {}
  static nsts::moreau_jean_parameters params() {
    nsts::moreau_jean_parameters p;
    p.theta = 1.0;
    return p;
  }
};

template <class Model, class Tab>
using radau = nsts::rk_moreau<Model, Tab>;
template <class Model, class Tab>
using explicit_hybrid = nsts::half_explicit_rk_moreau<Model, Tab>;

TEST(SceneOrder, PendulumEveryMethodAtItsOrder) {
  const auto& s = pendulum();
  using M = pendulum_model;
  EXPECT_LE(s.ref_difference, 1e-11);
  check_order<mj<M>>(s, "moreau theta=1/2", 1, 6, 14, true);
  check_order<mj_theta1<M>>(s, "moreau theta=1", 1, 6, 14, true);
  check_order<nsts::moreau_jean_projected<M>>(s, "moreau-projected", 1, 6, 14, true);
  check_order<radau<M, nsts::radau_iia_3>>(s, "rk-moreau radau3", 3, 5, 10, true);
  check_order<radau<M, nsts::radau_iia_5>>(s, "rk-moreau radau5", 5, 5, 9, true);
  check_order<radau<M, nsts::lobatto_iiia_2>>(s, "rk-moreau lobatto2", 2, 5, 10, true);
  check_order<radau<M, nsts::lobatto_iiia_4>>(s, "rk-moreau lobatto4", 4, 5, 9, true);
  check_order<radau<M, nsts::lobatto_iiia_6>>(s, "rk-moreau lobatto6", 6, 5, 8, true);
  check_order<explicit_hybrid<M, nsts::explicit_euler>>(s, "he-rk-moreau euler", 1, 6, 14, true);
  check_order<explicit_hybrid<M, nsts::heun>>(s, "he-rk-moreau heun", 2, 5, 10, true);
  check_order<explicit_hybrid<M, nsts::kutta3>>(s, "he-rk-moreau kutta3", 3, 5, 10, true);
  check_order<explicit_hybrid<M, nsts::classical_rk4>>(s, "he-rk-moreau rk4", 4, 5, 9, true);
  check_order<explicit_hybrid<M, nsts::dormand_prince_5>>(s, "he-rk-moreau dopri5", 5, 5, 9,
                                                          true);
}

// The column's flights are parabolas, which every tableau of order ≥ 2 integrates exactly: only
// the critical windows err, and the orders come out above p (as on the bouncing ball). From
// h = 2^-3 down: on a coarser grid every point but t = 0 falls after t ≈ 0.4, where the column
// is at rest, and the errors are round-off whatever the method did in between.
TEST(SceneOrder, ColumnHybridsAtTheirOrders) {
  const auto& s = column();
  using M = column_model;
  EXPECT_LE(s.ref_difference, 1e-11);
  check_order<radau<M, nsts::radau_iia_3>>(s, "rk-moreau radau3", 3, 3, 10, true);
  check_order<radau<M, nsts::radau_iia_5>>(s, "rk-moreau radau5", 5, 3, 7, true);
  check_order<radau<M, nsts::lobatto_iiia_2>>(s, "rk-moreau lobatto2", 2, 3, 10, true);
  check_order<radau<M, nsts::lobatto_iiia_4>>(s, "rk-moreau lobatto4", 4, 3, 8, true);
  check_order<radau<M, nsts::lobatto_iiia_6>>(s, "rk-moreau lobatto6", 6, 3, 6, true);
  check_order<explicit_hybrid<M, nsts::explicit_euler>>(s, "he-rk-moreau euler", 1, 4, 14,
                                                        false);
  check_order<explicit_hybrid<M, nsts::heun>>(s, "he-rk-moreau heun", 2, 3, 10, true);
  check_order<explicit_hybrid<M, nsts::kutta3>>(s, "he-rk-moreau kutta3", 3, 3, 10, true);
  check_order<explicit_hybrid<M, nsts::classical_rk4>>(s, "he-rk-moreau rk4", 4, 3, 8, true);
  check_order<explicit_hybrid<M, nsts::dormand_prince_5>>(s, "he-rk-moreau dopri5", 5, 3, 7,
                                                          true);
  check_order<mj<M>>(s, "moreau theta=1/2", 1, 4, 14, false);
  check_order<mj_theta1<M>>(s, "moreau theta=1", 1, 4, 14, false);
  check_order<nsts::moreau_jean_projected<M>>(s, "moreau-projected", 1, 4, 14, false);
}

// Moreau–Jean on the column, t ≤ 0.5: the top ball lands at t ≈ 0.224 on the fourth, which is
// then in a run of small impacts on the third (in the reference it is still 1e-5 above its rest
// at t = 0.25). Moreau–Jean lumps those impacts into single steps until h resolves them, and its
// impact LCP then sends the top ball 7 mm higher than the reference's sequence of impacts does
// (q₄(0.25) = 0.9076 at h = 2^-14 against 0.9004): the uniform error stays near 1e-2 from
// h = 2^-8 to 2^-14 and falls only below 2^-16. Pinned: above 5e-3 at h = 2^-12 and 2^-14, below
// 1e-3 at h = 2^-18 (measured 1.4e-2, 9.8e-3 and 3.8e-4 for θ = ½; 8.2e-3, 8.8e-3 and 4.4e-6 for
// θ = 1), on the reference's grid.
template <class Stepper>
double column_cascade_error(int k) {
  const auto& s = column();
  Stepper stepper(s.model);
  const auto a = run(stepper, s.x0, 0.5, std::ldexp(1.0, -k));
  EXPECT_EQ(a.result.status, nsts::step_status::success);
  const std::size_t stride = k > k_ref ? std::size_t{1} << (k - k_ref) : 1;
  const std::size_t ref_stride = k < k_ref ? std::size_t{1} << (k_ref - k) : 1;
  double e = 0.0;
  for (std::size_t i = 0; i * stride < a.t.size(); ++i) {
    e = std::max(e, (a.q[i * stride] - s.ref.q[i * ref_stride]).cwiseAbs().maxCoeff());
  }
  std::printf("[column, t <= 0.5] h = 2^-%d: max |q - q_ref| = %.2e\n", k, e);
  return e;
}

TEST(SceneOrder, ColumnMoreauJeanResolvesTheCascadeOnlyBelow2tominus16) {
  using M = column_model;
  EXPECT_GT(column_cascade_error<mj<M>>(12), 5e-3);
  EXPECT_GT(column_cascade_error<mj<M>>(14), 5e-3);
  EXPECT_LT(column_cascade_error<mj<M>>(18), 1e-3);
  EXPECT_GT(column_cascade_error<mj_theta1<M>>(12), 5e-3);
  EXPECT_GT(column_cascade_error<mj_theta1<M>>(14), 5e-3);
  EXPECT_LT(column_cascade_error<mj_theta1<M>>(18), 1e-3);
}

}  // namespace scene_order
}  // namespace
