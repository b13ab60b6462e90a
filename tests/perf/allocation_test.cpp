// No heap allocation per step (ARCHITECTURE.md: "fixed-size scenes never touch the heap;
// dynamic scenes allocate once and reuse"). Two independent counts over runs through impacts,
// accumulations and persistent contact:
//
// - a counting replacement of the global operator new/delete (std:: containers, strings);
// - every malloc of this executable (the link wraps malloc: -Wl,--wrap=malloc), which is where
//   Eigen's heap storage comes from (Eigen calls std::malloc, never operator new), plus Eigen's
//   own guard: EIGEN_RUNTIME_NO_MALLOC with set_is_malloc_allowed(false) around the steps, its
//   eigen_assert made live and throwing (as tests/lcp/lcp_contract.hpp does).
//
// Fixed sizes: zero allocations on every step, the first included. Dynamic sizes: Moreau–Jean's
// LTI step with a non-allocating backend allocates on its first step only (its workspace); the
// other steppers and the dynamic backends build their temporaries as fresh Eigen objects on
// every step, measured and pinned (docs/performance.md).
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
  double per_later_step_malloc() const {
    return steps > 1 ? static_cast<double>(later_malloc) / static_cast<double>(steps - 1) : 0.0;
  }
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
// free oscillator (bounces) and, for the Moreau–Jean steppers, the rod (two coupled contacts)
// and three balls (three contacts; both with enumerative LCPs). The RK–Moreau hybrids run the
// 1-DOF scenes only: rk_moreau<radau_iia_3> on the rod and on the three balls did not finish
// its 3000–4000 steps in a minute (inside the closing rule's projection; a finding of
// docs/performance.md, not investigated here).
struct scene_runs {
  template <class Body>
  static void each(Body&& body, bool multi_contact = true) {
    namespace sc = nsts::scenes;
    const auto loaded = nsts_perf::loaded_oscillator_parameters();
    body(sc::make_bouncing_ball(), sc::bouncing_ball_initial_state(), 1e-3, 4000L, "ball");
    body(sc::make_linear_oscillator(), sc::linear_oscillator_initial_state(), 1.0 / 256, 4096L,
         "oscillator");
    body(sc::make_linear_oscillator(loaded), sc::linear_oscillator_initial_state(loaded), 1.0 / 256,
         4096L, "loaded oscillator");
    if (multi_contact) {
      body(nsts_test::make_rod(nsts::vector<2>(-2.0, 0.3), nsts::vector<2>(0.5, 0.5)),
           nsts::state<2>{0.0, nsts::vector<2>(0.5, 0.1), nsts::vector<2>::Zero()}, 1e-3, 3000L,
           "rod");
      body(nsts_perf::make_three_balls<3>(), nsts_perf::three_balls_initial_state<3>(), 1e-3, 4000L,
           "three balls");
    }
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
  scene_runs::each(
      [](const auto& model, const auto& x0, double h, long steps, const char* name) {
        using model_t = std::decay_t<decltype(model)>;
        expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::radau_iia_3>(model); }, x0, h,
                         steps, 3, std::string(name) + ", radau3");
        expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::radau_iia_5>(model); }, x0, h,
                         steps, 3, std::string(name) + ", radau5");
        expect_heap_free([&] { return nsts::rk_moreau<model_t, nsts::lobatto_iiia_4>(model); }, x0,
                         h, steps, 3, std::string(name) + ", lobatto4");
      },
      false);
}

TEST(NoAllocation, HalfExplicitRkMoreauFixedSizes) {
  scene_runs::each(
      [](const auto& model, const auto& x0, double h, long steps, const char* name) {
        using model_t = std::decay_t<decltype(model)>;
        expect_heap_free([&] { return nsts::half_explicit_rk_moreau<model_t, nsts::heun>(model); },
                         x0, h, steps, 3, std::string(name) + ", heun");
        expect_heap_free(
            [&] { return nsts::half_explicit_rk_moreau<model_t, nsts::classical_rk4>(model); }, x0,
            h, steps, 3, std::string(name) + ", rk4");
      },
      false);
}

// Dynamic sizes: measured, not heap-free. The numbers pinned here are the ones reported in
// docs/performance.md; a change in either direction should update both.
template <class Make>
allocation_count dynamic_run(Make make, const typename std::invoke_result_t<Make>::state_type& x0,
                             double h, long steps) {
  auto s = make();
  auto copy = make();
  const allocation_count c = count_allocations(s, x0, h, steps, false);
  EXPECT_EQ(c.failure, "");
  EXPECT_EQ(c.steps, steps);
  const allocation_count g = count_allocations(copy, x0, h, steps, true);
  EXPECT_TRUE(g.eigen_guard_fired) << "a dynamic model stepped without Eigen heap";
  EXPECT_EQ(g.steps, 0) << "the guard fires on the first step";
  return c;
}

void report(const allocation_count& c, const std::string& what) {
  std::printf(
      "[ alloc    ] %-34s first step: %ld new, %ld malloc; later: %.2f malloc/step "
      "(%ld new in total), %ld of %ld steps in contact\n",
      what.c_str(), c.first_step_new, c.first_step_malloc, c.per_later_step_malloc(), c.later_new,
      c.contact_steps, c.steps);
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
  // Moreau–Jean's LTI step keeps its work vectors in a workspace sized on the first step: with a
  // backend that does not allocate (scalar_lcp, whose problem is 1×1), nothing after it.
  EXPECT_GT(b.first_step_malloc, 0);
  EXPECT_EQ(b.later_malloc, 0);
  EXPECT_EQ(b.later_new, 0);
  // The others still allocate on every step (Lemke's tableau and the active-set extraction with
  // run-time bounds; the projection's and the RK hybrids' temporaries): pinned, so that a fix
  // fails here and docs/performance.md is updated with it.
  for (const auto* r : {&a, &c, &d, &e, &f, &g}) {
    EXPECT_GT(r->later_malloc, r->steps - 1) << "fewer than one allocation per step: update "
                                                "docs/performance.md";
  }
}

}  // namespace
