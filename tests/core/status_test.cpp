// Unit tests of core/status.hpp: status names, step_result::ok, work_counters accumulation.

#include "nsts/core/status.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

namespace {

using nsts::step_status;

TEST(StepStatus, EveryStatusHasItsName) {
  EXPECT_STREQ(nsts::to_string(step_status::success), "success");
  EXPECT_STREQ(nsts::to_string(step_status::lcp_failed), "lcp_failed");
  EXPECT_STREQ(nsts::to_string(step_status::newton_not_converged), "newton_not_converged");
  EXPECT_STREQ(nsts::to_string(step_status::projection_failed), "projection_failed");
  EXPECT_STREQ(nsts::to_string(step_status::non_finite), "non_finite");
  EXPECT_STREQ(nsts::to_string(step_status::step_too_small), "step_too_small");
  EXPECT_STREQ(nsts::to_string(step_status::too_many_rejections), "too_many_rejections");
  EXPECT_STREQ(nsts::to_string(step_status::event_accumulation), "event_accumulation");
  EXPECT_STREQ(nsts::to_string(step_status::ode_solver_failed), "ode_solver_failed");
  EXPECT_STREQ(nsts::to_string(step_status::work_limit_exceeded), "work_limit_exceeded");
}

TEST(StepStatus, NamesAreDistinctAndUsableAtCompileTime) {
  const std::set<std::string> names = {nsts::to_string(step_status::success),
                                       nsts::to_string(step_status::lcp_failed),
                                       nsts::to_string(step_status::newton_not_converged),
                                       nsts::to_string(step_status::projection_failed),
                                       nsts::to_string(step_status::non_finite),
                                       nsts::to_string(step_status::step_too_small),
                                       nsts::to_string(step_status::too_many_rejections),
                                       nsts::to_string(step_status::event_accumulation),
                                       nsts::to_string(step_status::ode_solver_failed),
                                       nsts::to_string(step_status::work_limit_exceeded)};
  EXPECT_EQ(names.size(), 10u);
  static_assert(nsts::to_string(step_status::success)[0] == 's');
  static_assert(noexcept(nsts::to_string(step_status::success)));
}

TEST(StepStatus, OutOfRangeValueIsUnknown) {
  // An enum class with int underlying type may hold any int; the name must not be garbage.
  EXPECT_STREQ(nsts::to_string(static_cast<step_status>(42)), "unknown");
}

TEST(StepResult, DefaultIsSuccessWithNoWork) {
  const nsts::step_result r;
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.status, step_status::success);
  EXPECT_EQ(r.active_contacts, 0);
  EXPECT_EQ(r.work.force_evaluations, 0);
  EXPECT_EQ(r.work.lcp_solves, 0);
  EXPECT_EQ(r.work.lcp_iterations, 0);
  EXPECT_EQ(r.work.newton_iterations, 0);
}

TEST(StepResult, OkOnlyForSuccess) {
  for (step_status s : {step_status::lcp_failed, step_status::newton_not_converged,
                        step_status::projection_failed, step_status::non_finite}) {
    nsts::step_result r;
    r.status = s;
    EXPECT_FALSE(r.ok()) << nsts::to_string(s);
  }
}

// A counter added to work_counters must be added to operator+= and to the test below.
static_assert(sizeof(nsts::work_counters) == 9 * sizeof(long),
              "work_counters changed: extend WorkCounters.PlusEqualsAddsEveryCounter");

TEST(WorkCounters, DefaultIsZero) {
  const nsts::work_counters w;
  EXPECT_EQ(w.force_evaluations, 0);
  EXPECT_EQ(w.lcp_solves, 0);
  EXPECT_EQ(w.lcp_iterations, 0);
  EXPECT_EQ(w.newton_iterations, 0);
  EXPECT_EQ(w.rk_steps, 0);
  EXPECT_EQ(w.rejected_steps, 0);
  EXPECT_EQ(w.event_location_steps, 0);
  EXPECT_EQ(w.critical_windows, 0);
  EXPECT_EQ(w.moreau_fallbacks, 0);
}

TEST(WorkCounters, PlusEqualsAddsEveryCounter) {
  nsts::work_counters a;
  a.force_evaluations = 1;
  a.lcp_solves = 2;
  a.lcp_iterations = 3;
  a.newton_iterations = 4;
  a.rk_steps = 5;
  a.rejected_steps = 6;
  a.event_location_steps = 7;
  a.critical_windows = 8;
  a.moreau_fallbacks = 9;
  nsts::work_counters b;
  b.force_evaluations = 10;
  b.lcp_solves = 20;
  b.lcp_iterations = 30;
  b.newton_iterations = 40;
  b.rk_steps = 50;
  b.rejected_steps = 60;
  b.event_location_steps = 70;
  b.critical_windows = 80;
  b.moreau_fallbacks = 90;
  a += b;
  EXPECT_EQ(a.force_evaluations, 11);
  EXPECT_EQ(a.lcp_solves, 22);
  EXPECT_EQ(a.lcp_iterations, 33);
  EXPECT_EQ(a.newton_iterations, 44);
  EXPECT_EQ(a.rk_steps, 55);
  EXPECT_EQ(a.rejected_steps, 66);
  EXPECT_EQ(a.event_location_steps, 77);
  EXPECT_EQ(a.critical_windows, 88);
  EXPECT_EQ(a.moreau_fallbacks, 99);
  // b is unchanged.
  EXPECT_EQ(b.force_evaluations, 10);
  EXPECT_EQ(b.moreau_fallbacks, 90);
}

TEST(WorkCounters, PlusEqualsChainsAndHandlesSelf) {
  nsts::work_counters a, b;
  a.lcp_solves = 5;
  b.lcp_solves = 7;
  static_assert(std::is_same_v<decltype(a += b), nsts::work_counters&>);
  (a += b) += b;
  EXPECT_EQ(a.lcp_solves, 19);
  a += a;  // self-addition doubles
  EXPECT_EQ(a.lcp_solves, 38);
  EXPECT_EQ(a.force_evaluations, 0);
}

TEST(WorkCounters, CountersAreLong) {
  // Long runs count billions of force evaluations.
  nsts::work_counters a;
  a.force_evaluations = 3'000'000'000L;
  a += a;
  EXPECT_EQ(a.force_evaluations, 6'000'000'000L);
}

}  // namespace
