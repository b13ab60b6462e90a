// No heap allocation per step (docs/performance.md, "Heap allocations per step": fixed-size
// scenes never touch the heap; dynamic scenes allocate once and reuse). Two independent counts
// over runs through impacts, accumulations and persistent contact:
//
// - a counting replacement of the global operator new/delete (std:: containers, strings);
// - every malloc of this executable (the link wraps malloc: -Wl,--wrap=malloc), which is where
//   Eigen's heap storage comes from (Eigen calls std::malloc, never operator new), plus Eigen's
//   own guard: EIGEN_RUNTIME_NO_MALLOC with set_is_malloc_allowed(false) around the steps, its
//   eigen_assert made live and throwing (as tests/lcp/lcp_contract.hpp does).
//
// Fixed sizes: zero allocations on every step, the first included, the nonlinear Moreau–Jean
// path too. Dynamic sizes: the steppers' and the dynamic backends' workspaces are sized on the
// first step and grow only when an active-set size occurs for the first time; a second run over
// the same trajectory allocates nothing (docs/performance.md).
//
// Not built with the sanitizers (tests/perf/CMakeLists.txt).

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace nsts_perf_eigen {
[[noreturn]] inline void assertion_failed(const char* what, const char* file, int line) {
  throw std::logic_error(std::string("eigen_assert failed: ") + what + " at " + file + ":" +
                         std::to_string(line));
}
}  // namespace nsts_perf_eigen
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::nsts_perf_eigen::assertion_failed(#x, __FILE__, __LINE__))

#include <gtest/gtest.h>

#include "perf_scenes.hpp"
#include "test_scenes.hpp"

#include <nsts/scenes/bead_column.hpp>
#include <nsts/scenes/double_pendulum_wall.hpp>
#include <nsts/scenes/rocking_block.hpp>

// ---- counting allocators (single-threaded test: plain counters) -----------------------------

namespace {
long g_operator_new = 0;  // calls of any operator new
long g_malloc = 0;        // calls of malloc from this executable (operator new's included)
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* __wrap_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* __wrap_malloc(std::size_t size) {
  ++g_malloc;
  return __real_malloc(size);
}
}

void* operator new(std::size_t n) {
  ++g_operator_new;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_operator_new;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_operator_new;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_operator_new;
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

using nsts::dynamic;

/// Allocations over a run of steps, and where they happened.
struct allocation_count {
  long steps = 0;
  long first_step_new = 0, first_step_malloc = 0;  // the first step
  long later_new = 0, later_malloc = 0;            // every later step, summed
  long contact_steps = 0;          // steps with an active (or closed) contact or a bounce
  bool eigen_guard_fired = false;  // Eigen's no-malloc assertion threw
  std::string failure;             // a step that did not succeed
};

/// Runs `steps` steps of `s` from `x0` (step size h; the adaptive stepper's first proposal),
/// counting allocations; `guard` forbids Eigen's heap (the first allocation then throws and
/// ends the run).
template <class Stepper>
allocation_count count_allocations(Stepper& s, typename Stepper::state_type x, double h, long steps,
                                   bool guard) {
  allocation_count c;
  for (long k = 0; k < steps; ++k) {
    const auto v_before = x.v;  // before the counters: a dynamic copy allocates
    const long n0 = g_operator_new, m0 = g_malloc;
    nsts::step_result r;
    try {
      if (guard) Eigen::internal::set_is_malloc_allowed(false);
      r = nsts_perf::take_step(s, x, h);
      Eigen::internal::set_is_malloc_allowed(true);
    } catch (const std::logic_error&) {
      Eigen::internal::set_is_malloc_allowed(true);
      c.eigen_guard_fired = true;
      break;
    }
    const long dn = g_operator_new - n0, dm = g_malloc - m0;
    if (k == 0) {
      c.first_step_new = dn;
      c.first_step_malloc = dm;
    } else {
      c.later_new += dn;
      c.later_malloc += dm;
    }
    ++c.steps;
    if (!r.ok()) {
      c.failure = nsts::to_string(r.status);
      break;
    }
    if (r.active_contacts > 0 || ((v_before.array() < 0.0) && (x.v.array() > 0.0)).any()) {
      ++c.contact_steps;
    }
  }
  return c;
}

// `make()` builds a fresh stepper (steppers are not copied: a copy before the first step reads
// the uninitialized LTI cache).
template <class Make>
void expect_heap_free(Make make, const typename std::invoke_result_t<Make>::state_type& x0,
                      double h, long steps, long min_active, const std::string& what) {
  SCOPED_TRACE(what);
  auto s = make();
  auto copy = make();
  const allocation_count c = count_allocations(s, x0, h, steps, false);
  EXPECT_EQ(c.failure, "");
  EXPECT_EQ(c.steps, steps);
  EXPECT_GE(c.contact_steps, min_active) << "the run must go through contact";
  EXPECT_EQ(c.first_step_new, 0);
  EXPECT_EQ(c.first_step_malloc, 0);
  EXPECT_EQ(c.later_new, 0);
  EXPECT_EQ(c.later_malloc, 0);
  const allocation_count g = count_allocations(copy, x0, h, steps, true);
  EXPECT_FALSE(g.eigen_guard_fired) << "Eigen's no-malloc guard fired at step " << g.steps;
  EXPECT_EQ(g.steps, steps);
}

// The scenes: the ball and the loaded oscillator (bounces, accumulation, rest on the wall), the
// free oscillator (bounces), the rod (two coupled contacts) and three balls (three contacts;
// both with enumerative LCPs).
struct scene_runs {
  template <class Body>
  static void each(Body&& body) {
    namespace sc = nsts::scenes;
    const auto loaded = nsts_perf::loaded_oscillator_parameters();
    body(sc::make_bouncing_ball(), sc::bouncing_ball_initial_state(), 1e-3, 4000L, "ball");
    body(sc::make_linear_oscillator(), sc::linear_oscillator_initial_state(), 1.0 / 256, 4096L,
         "oscillator");
    body(sc::make_linear_oscillator(loaded), sc::linear_oscillator_initial_state(loaded), 1.0 / 256,
         4096L, "loaded oscillator");
    body(nsts_test::make_rod(nsts::vector<2>(-2.0, 0.3), nsts::vector<2>(0.5, 0.5)),
         nsts::state<2>{0.0, nsts::vector<2>(0.5, 0.1), nsts::vector<2>::Zero()}, 1e-3, 3000L,
         "rod");
    body(nsts_perf::make_three_balls<3>(), nsts_perf::three_balls_initial_state<3>(), 1e-3, 4000L,
         "three balls");
  }
};

// The counters themselves: an operator new and an Eigen heap vector are seen (so a zero below
// means no allocation, not a counter that does not count).
TEST(NoAllocation, CountersSeeAllocations) {
  const long n0 = g_operator_new, m0 = g_malloc;
  auto p = std::make_unique<double>(1.0);
  EXPECT_EQ(g_operator_new - n0, 1);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(16, *p);
  EXPECT_GE(g_malloc - m0, 2) << "operator new's malloc and the vector's";
  bool fired = false;
  Eigen::internal::set_is_malloc_allowed(false);
  try {
    const Eigen::VectorXd w = v;
    EXPECT_EQ(w.size(), 16);
  } catch (const std::logic_error&) {
    fired = true;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(fired) << "Eigen's no-malloc guard";
}

TEST(NoAllocation, MoreauJeanFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long steps, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    for (double theta : {0.5, 1.0}) {
      expect_heap_free(
          [&] {
            return nsts::moreau_jean<model_t>(model, {theta, 0.5});
          },
          x0, h, steps, 3, std::string(name) + ", theta " + std::to_string(theta));
    }
  });
}

// The nonlinear path (Newton on v with M, G at q_{k+θ} and the force's Jacobians): the rocking
// block (nonlinear gaps: rocking, impacts of both corners, rest on them) and the double pendulum
// (M(q), gyroscopic forces, its impacts on the wall).
TEST(NoAllocation, MoreauJeanNonlinearFixedSizes) {
  namespace sc = nsts::scenes;
  const auto block = sc::make_rocking_block();
  const auto pendulum = sc::make_double_pendulum_wall();
  for (double theta : {0.5, 1.0}) {
    const std::string th = ", theta " + std::to_string(theta);
    expect_heap_free(
        [&] { return nsts::moreau_jean<sc::rocking_block_model>(block, {theta, 0.5}); },
        sc::rocking_block_initial_state(), 1e-3, 3000L, 1000, "block" + th);
    expect_heap_free(
        [&] { return nsts::moreau_jean<sc::double_pendulum_wall_model>(pendulum, {theta, 0.5}); },
        sc::double_pendulum_wall_initial_state(), 1e-3, 2000L, 1, "double pendulum" + th);
  }
}

// The whole run by one step_n call (its loop on local copies), under the counters and Eigen's
// guard.
TEST(NoAllocation, MoreauJeanStepNFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long steps, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    SCOPED_TRACE(name);
    nsts::moreau_jean<model_t> mj(model);
    auto x = x0;
    const long n0 = g_operator_new, m0 = g_malloc;
    nsts::integrate_result r;
    bool fired = false;
    Eigen::internal::set_is_malloc_allowed(false);
    try {
      r = mj.step_n(x, h, steps);
    } catch (const std::logic_error&) {
      fired = true;
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_FALSE(fired) << "Eigen's no-malloc guard";
    EXPECT_EQ(g_operator_new - n0, 0);
    EXPECT_EQ(g_malloc - m0, 0);
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.steps, steps);
    EXPECT_GE(r.work.lcp_solves, 3) << "the run must go through contact";
  });
}

TEST(NoAllocation, MoreauJeanProjectedFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long steps, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    expect_heap_free([&] { return nsts::moreau_jean_projected<model_t>(model); }, x0, h, steps, 3,
                     name);
  });
}

TEST(NoAllocation, AdaptiveMoreauFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    nsts::adaptive_moreau_parameters p;
    p.h_max = 1e-2;
    expect_heap_free([&] { return nsts::adaptive_moreau<model_t>(model, p); }, x0, h, 400, 1, name);
  });
}

TEST(NoAllocation, RkMoreauFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long steps, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::radau_iia_3>(model); }, x0, h,
                     steps, 3, std::string(name) + ", radau3");
    expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::radau_iia_5>(model); }, x0, h,
                     steps, 3, std::string(name) + ", radau5");
    expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::lobatto_iiia_4>(model); }, x0, h,
                     steps, 3, std::string(name) + ", lobatto4");
  });
}

TEST(NoAllocation, HalfExplicitRkMoreauFixedSizes) {
  scene_runs::each([](const auto& model, const auto& x0, double h, long steps, const char* name) {
    using model_t = std::decay_t<decltype(model)>;
    expect_heap_free([&] { return nsts::half_explicit_rk_moreau<model_t, nsts::heun>(model); }, x0,
                     h, steps, 3, std::string(name) + ", heun");
    expect_heap_free(
        [&] { return nsts::half_explicit_rk_moreau<model_t, nsts::classical_rk4>(model); }, x0, h,
        steps, 3, std::string(name) + ", rk4");
  });
}

// Dynamic sizes: the step's vectors and operators are sized on the first step at the latest.
// Moreau–Jean, its projection and adaptive_moreau (made of two Moreau–Jean steppers) size their
// LCP storage for every active set at construction (the extraction's z of each size, Lemke's
// capacity); the RK hybrids size their storage at construction, for every closed-set size (the
// closed operator and the stage system as views of storage for all contacts closed). No later
// step allocates, in the first run too (asserted). Each case runs a trajectory, then the same
// trajectory again with the same stepper: the second run must not allocate at all (every step,
// the first one included, also under Eigen's guard).
struct dynamic_counts {
  allocation_count first, again;
  allocation_count fresh_guarded;  // a fresh stepper under Eigen's guard from its first step
};

template <class Make>
dynamic_counts dynamic_run(Make make, const typename std::invoke_result_t<Make>::state_type& x0,
                           double h, long steps) {
  dynamic_counts d;
  auto s = make();
  d.first = count_allocations(s, x0, h, steps, false);
  EXPECT_EQ(d.first.failure, "");
  EXPECT_EQ(d.first.steps, steps);
  d.again = count_allocations(s, x0, h, steps, false);
  EXPECT_EQ(d.again.failure, "");
  EXPECT_EQ(d.again.steps, steps);
  const allocation_count guarded = count_allocations(s, x0, h, steps, true);
  EXPECT_FALSE(guarded.eigen_guard_fired)
      << "Eigen's no-malloc guard fired on the third run, step " << guarded.steps;
  auto fresh = make();
  d.fresh_guarded = count_allocations(fresh, x0, h, steps, true);
  return d;
}

void report(const dynamic_counts& d, const std::string& what) {
  const allocation_count& c = d.first;
  std::printf(
      "[ alloc    ] %-34s first step: %ld new, %ld malloc; later steps: %ld malloc, %ld new in "
      "all (%ld of %ld steps in contact); the same run again: %ld malloc, %ld new\n",
      what.c_str(), c.first_step_new, c.first_step_malloc, c.later_malloc, c.later_new,
      c.contact_steps, c.steps, d.again.first_step_malloc + d.again.later_malloc,
      d.again.first_step_new + d.again.later_new);
}

TEST(Allocation, DynamicSizes) {
  const nsts::scenes::bouncing_ball_parameters bp;
  const auto ball = nsts_perf::make_dynamic_ball(bp);
  const nsts::state<dynamic> ball0{0.0, Eigen::VectorXd::Constant(1, bp.q0),
                                   Eigen::VectorXd::Constant(1, bp.v0)};
  const auto lp = nsts_perf::loaded_oscillator_parameters();
  const auto osc = nsts_perf::make_dynamic_oscillator(lp);
  const nsts::state<dynamic> osc0{0.0, Eigen::VectorXd::Constant(1, lp.q0),
                                  Eigen::VectorXd::Constant(1, lp.v0)};
  const auto balls = nsts_perf::make_three_balls<dynamic>();
  const auto balls0 = nsts_perf::three_balls_initial_state<dynamic>();
  using ball_t = nsts_perf::dynamic_ball_model;
  using osc_t = nsts_perf::dynamic_oscillator_model;
  using balls_t = nsts_perf::three_balls_model<dynamic>;

  const auto a = dynamic_run([&] { return nsts::moreau_jean<ball_t>(ball); }, ball0, 1e-3, 4000);
  report(a, "moreau_jean, ball (lemke)");
  const auto b = dynamic_run([&] { return nsts::moreau_jean<ball_t, nsts::scalar_lcp>(ball); },
                             ball0, 1e-3, 4000);
  report(b, "moreau_jean, ball (scalar_lcp)");
  const auto c = dynamic_run([&] { return nsts::moreau_jean<osc_t>(osc); }, osc0, 1.0 / 256, 4096);
  report(c, "moreau_jean, loaded oscillator");
  const auto d = dynamic_run([&] { return nsts::moreau_jean<balls_t>(balls); }, balls0, 1e-3, 4000);
  report(d, "moreau_jean, three balls");
  const auto e =
      dynamic_run([&] { return nsts::moreau_jean_projected<ball_t>(ball); }, ball0, 1e-3, 4000);
  report(e, "moreau_jean_projected, ball");
  const auto f = dynamic_run([&] { return nsts::rk_moreau<ball_t, nsts::radau_iia_5>(ball); },
                             ball0, 1e-3, 4000);
  report(f, "rk_moreau radau5, ball");
  const auto g = dynamic_run(
      [&] { return nsts::half_explicit_rk_moreau<ball_t, nsts::heun>(ball); }, ball0, 1e-3, 4000);
  report(g, "half_explicit heun, ball");
  const auto i = dynamic_run([&] { return nsts::rk_moreau<ball_t, nsts::radau_iia_3>(ball); },
                             ball0, 1e-3, 4000);
  report(i, "rk_moreau radau3, ball");
  const auto j = dynamic_run([&] { return nsts::rk_moreau<ball_t, nsts::lobatto_iiia_4>(ball); },
                             ball0, 1e-3, 4000);
  report(j, "rk_moreau lobatto4, ball");
  const auto k = dynamic_run(
      [&] { return nsts::half_explicit_rk_moreau<ball_t, nsts::classical_rk4>(ball); }, ball0,
      1e-3, 4000);
  report(k, "half_explicit rk4, ball");
  // Three balls: closed sets of every size 0 … 3 in turn, and LCPs on several contacts.
  const auto o = dynamic_run([&] { return nsts::rk_moreau<balls_t, nsts::radau_iia_5>(balls); },
                             balls0, 1e-3, 3000);
  report(o, "rk_moreau radau5, three balls");
  const auto p = dynamic_run(
      [&] { return nsts::half_explicit_rk_moreau<balls_t, nsts::heun>(balls); }, balls0, 1e-3,
      3000);
  report(p, "half_explicit heun, three balls");
  // Adaptive: h changes at almost every accepted step (new LTI operators in both inner
  // steppers), the attempts copy the state; 400 accepted steps go through the bounces and the
  // accumulation onto the ground.
  nsts::adaptive_moreau_parameters ap;
  ap.h_max = 1e-2;
  const auto l = dynamic_run([&] { return nsts::adaptive_moreau<ball_t>(ball, ap); }, ball0, 1e-3,
                             400);
  report(l, "adaptive_moreau, ball");
  const auto m = dynamic_run([&] { return nsts::adaptive_moreau<osc_t>(osc, ap); }, osc0,
                             1.0 / 256, 400);
  report(m, "adaptive_moreau, loaded oscillator");
  const auto n = dynamic_run([&] { return nsts::adaptive_moreau<balls_t>(balls, ap); }, balls0,
                             1e-3, 400);
  report(n, "adaptive_moreau, three balls");
  for (const auto* r : {&l, &m, &n}) EXPECT_GE(r->first.contact_steps, 1);
  using labelled = std::pair<const dynamic_counts*, const char*>;
  const labelled moreau[] = {{&a, "moreau_jean, ball (lemke)"},
                             {&b, "moreau_jean, ball (scalar_lcp)"},
                             {&c, "moreau_jean, loaded oscillator"},
                             {&d, "moreau_jean, three balls"},
                             {&e, "moreau_jean_projected, ball"},
                             {&l, "adaptive_moreau, ball"},
                             {&m, "adaptive_moreau, loaded oscillator"},
                             {&n, "adaptive_moreau, three balls"}};
  const labelled hybrids[] = {{&f, "rk_moreau radau5, ball"},
                              {&g, "half_explicit heun, ball"},
                              {&i, "rk_moreau radau3, ball"},
                              {&j, "rk_moreau lobatto4, ball"},
                              {&k, "half_explicit rk4, ball"},
                              {&o, "rk_moreau radau5, three balls"},
                              {&p, "half_explicit heun, three balls"}};
  // Every case allocates on its first step only, through bounces, accumulations and contact
  // with every backend here (Lemke reserved at construction, scalar_lcp), and not at all again.
  const auto first_step_only = [](const labelled& entry) {
    const auto& [r, what] = entry;
    EXPECT_GE(r->first.contact_steps, 1) << what;
    EXPECT_EQ(r->first.later_malloc, 0) << what << ": only the first step allocates";
    EXPECT_EQ(r->first.later_new, 0) << what;
    EXPECT_EQ(r->again.first_step_malloc + r->again.later_malloc, 0) << what;
    EXPECT_EQ(r->again.first_step_new + r->again.later_new, 0) << what;
  };
  // The Moreau–Jean family sizes the rest of its step (W, the iteration matrix) on the first
  // step: a fresh stepper trips Eigen's guard there.
  for (const auto& entry : moreau) {
    first_step_only(entry);
    const auto& [r, what] = entry;
    EXPECT_GT(r->first.first_step_malloc, 0) << what;
    EXPECT_TRUE(r->fresh_guarded.eigen_guard_fired) << what;
    EXPECT_EQ(r->fresh_guarded.steps, 0) << what << ": the guard fires on the first step";
  }
  // The RK hybrids size everything at construction: their first step allocates nothing
  // either, and a fresh stepper runs the whole trajectory under Eigen's guard.
  for (const auto& entry : hybrids) {
    first_step_only(entry);
    const auto& [r, what] = entry;
    EXPECT_EQ(r->first.first_step_malloc, 0) << what;
    EXPECT_EQ(r->first.first_step_new, 0) << what;
    EXPECT_FALSE(r->fresh_guarded.eigen_guard_fired)
        << what << ": Eigen's guard fired at step " << r->fresh_guarded.steps;
    EXPECT_EQ(r->fresh_guarded.steps, r->first.steps) << what;
  }
}

// The bead column (the sparse path: sparse M⁻¹H and W, the LCP solved in place on the active
// set by block pivoting, the default backend): a compact column of 60 beads dropped 5 cm lands
// (the impact wave runs up the column, the active set changes from step to step) and comes to
// rest with every contact active. The beads touch from the start, so the first step already
// solves an LCP: the stepper's vectors and the backend's grow-only workspace are sized there,
// and no later step allocates, in the first run or again.
TEST(Allocation, BeadColumnSparsePath) {
  nsts::scenes::bead_column_parameters p;
  p.beads = 60;
  p.d = 0.01;
  p.gap = 0.0;
  p.drop = 0.05;
  const auto column = nsts::scenes::make_bead_column(p);
  const auto x0 = nsts::scenes::bead_column_initial_state(p);
  using column_t = nsts::scenes::bead_column_model;
  const auto a = dynamic_run([&] { return nsts::moreau_jean<column_t>(column); }, x0, 1e-3, 600);
  report(a, "moreau_jean, bead column (60 beads)");
  EXPECT_GE(a.first.contact_steps, 400) << "the run must land and rest";
  // The run must exercise changing active sets (the allocations this test rules out came from
  // a new active-set length): the number of steps whose active count differs from the last.
  {
    nsts::moreau_jean<column_t> s(column);
    auto x = x0;
    int last = -1;
    long changes = 0;
    for (int k = 0; k < 600; ++k) {
      const auto r = s.step(x, 1e-3);
      ASSERT_TRUE(r.ok());
      if (k > 0 && r.active_contacts != last) ++changes;
      last = r.active_contacts;
    }
    EXPECT_GE(changes, 20) << "the active set must change along the run";
    EXPECT_EQ(last, p.beads) << "the column must end at rest on every contact";
  }
  EXPECT_GT(a.first.first_step_malloc, 0) << "the workspaces are sized on the first step";
  EXPECT_TRUE(a.fresh_guarded.eigen_guard_fired);
  EXPECT_EQ(a.fresh_guarded.steps, 0) << "the guard fires on the first step";
  EXPECT_EQ(a.first.later_malloc, 0) << "only the first step allocates";
  EXPECT_EQ(a.first.later_new, 0);
  EXPECT_EQ(a.again.first_step_malloc + a.again.later_malloc, 0);
  EXPECT_EQ(a.again.first_step_new + a.again.later_new, 0);
}

// lemke_lcp<dynamic> keeps its work arrays in a grow-only workspace: once it has solved a problem
// of the largest size, it solves problems of any size up to that one without allocating, as a
// time-stepping scheme's active sets of varying size need. Cold starts (pivoting, then the LU
// refinement of the terminal basis), an accepted warm start and a rejected one (pivoting after
// the warm start's LU), against independent answers.
TEST(NoAllocation, LemkeDynamicAcrossSizes) {
  enum class start { cold, solution, all_positive };
  struct lcp_case {
    Eigen::MatrixXd W;
    Eigen::VectorXd q, start_z, z, answer;
    start kind = start::cold;
    nsts::lcp_report fixed, report;
  };
  const std::pair<Eigen::Index, start> specs[] = {{5, start::cold},     {2, start::cold},
                                                  {5, start::solution}, {3, start::cold},
                                                  {1, start::cold},     {4, start::all_positive}};
  std::vector<lcp_case> cases;
  const nsts::enumerative_lcp<> enumeration;
  nsts::lemke_lcp<8> fixed;  // the fixed-size path, for the pivot counts
  nsts::lemke_lcp<8> fixed_unrefined;
  fixed_unrefined.refine = false;
  bool refinement_needed = false;
  for (std::size_t c = 0; c < std::size(specs); ++c) {
    const Eigen::Index n = specs[c].first;
    lcp_case p;
    p.kind = specs[c].second;
    Eigen::MatrixXd A(n, n);  // W = A Aᵀ + I: symmetric positive definite, a P-matrix
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        A(i, j) = std::sin(1.0 + static_cast<double>(3 * i + 7 * j + 11 * static_cast<long>(c)));
    p.W = A * A.transpose() + Eigen::MatrixXd::Identity(n, n);
    p.q.resize(n);
    for (Eigen::Index i = 0; i < n; ++i)
      p.q(i) = std::cos(2.0 + static_cast<double>(5 * i + 13 * static_cast<long>(c)));
    p.q(0) = -std::abs(p.q(0)) - 0.5;  // at least one contact pushed in: Lemke pivots
    if (n > 2) p.q(n - 1) = std::abs(p.q(n - 1)) + 0.5;  // and one pulled away
    Eigen::VectorXd e;
    ASSERT_TRUE(enumeration.solve(p.W, p.q, e).ok());
    p.answer = e;
    if (p.kind == start::cold) {
      p.start_z = Eigen::VectorXd::Zero(n);  // no positive entry: no warm start
    } else if (p.kind == start::solution) {
      p.start_z = p.answer;
    } else {
      p.start_z = Eigen::VectorXd::Ones(n);
    }
    Eigen::VectorXd zf = p.start_z;
    p.fixed = fixed.solve(p.W, p.q, zf);
    ASSERT_TRUE(p.fixed.ok());
    if (p.kind == start::cold) {
      Eigen::VectorXd zu;
      const nsts::lcp_report u = fixed_unrefined.solve(p.W, p.q, zu);
      refinement_needed = refinement_needed || (u.ok() && u.residual > 0.0);
    }
    p.z = p.start_z;
    cases.push_back(std::move(p));
  }
  ASSERT_TRUE(refinement_needed) << "no cold start whose tableau z the LU refinement improves on";
  ASSERT_EQ(cases[2].fixed.iterations, 0) << "the warm start from the solution is accepted";
  ASSERT_GT(cases[5].fixed.iterations, 0) << "the all-positive warm start is rejected";

  const nsts::lemke_lcp<dynamic> lemke;
  for (lcp_case& p : cases) {  // warm-up: the workspace grows to n = 5 on the first problem
    p.z = p.start_z;
    EXPECT_TRUE(lemke.solve(p.W, p.q, p.z).ok());
  }
  bool guard_fired = false;
  const long n0 = g_operator_new, m0 = g_malloc;
  try {
    Eigen::internal::set_is_malloc_allowed(false);
    for (lcp_case& p : cases) {
      p.z = p.start_z;  // same size: no allocation
      p.report = lemke.solve(p.W, p.q, p.z);
    }
    Eigen::internal::set_is_malloc_allowed(true);
  } catch (const std::logic_error&) {
    Eigen::internal::set_is_malloc_allowed(true);
    guard_fired = true;
  }
  const long new_calls = g_operator_new - n0, malloc_calls = g_malloc - m0;
  EXPECT_FALSE(guard_fired) << "Eigen's no-malloc guard fired";
  EXPECT_EQ(new_calls, 0);
  EXPECT_EQ(malloc_calls, 0);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const lcp_case& p = cases[c];
    SCOPED_TRACE("problem " + std::to_string(c) + ", n = " + std::to_string(p.q.size()));
    EXPECT_EQ(p.report.status, nsts::lcp_status::solved);
    EXPECT_EQ(p.report.iterations, p.fixed.iterations) << "same pivots as lemke_lcp<8>";
    ASSERT_EQ(p.z.size(), p.q.size());
    EXPECT_LE((p.z - p.answer).lpNorm<Eigen::Infinity>(),
              1e-12 * p.answer.lpNorm<Eigen::Infinity>());
    EXPECT_LE(nsts::lcp_residual(p.W, p.q, p.z).scaled, 1e-10);
  }
}

}  // namespace
