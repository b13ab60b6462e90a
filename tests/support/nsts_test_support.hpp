#pragma once
// Helpers shared by the test suites (not part of the library).

#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <limits>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <string>
#include <vector>

namespace nsts_test {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();

/// The 1-DOF state (t, q, v).
inline nsts::state<1> at(double t, double q, double v) {
  return nsts::state<1>{t, nsts::vector<1>(q), nsts::vector<1>(v)};
}

/// Success when `f()` throws nsts::invalid_argument whose message contains `needle` (the
/// parameter's name, and its value where the caller gives it).
template <class F>
::testing::AssertionResult throws_naming(F&& f, const std::string& needle) {
  try {
    f();
  } catch (const nsts::invalid_argument& e) {
    if (std::string(e.what()).find(needle) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "message \"" << e.what() << "\" does not name "
                                         << needle;
  }
  return ::testing::AssertionFailure() << "no nsts::invalid_argument thrown (expected one naming "
                                       << needle << ")";
}

/// EXPECT form of throws_naming.
template <class F>
void expect_invalid(F&& f, const std::string& needle) {
  EXPECT_TRUE(throws_naming(f, needle));
}

/// Whether two states hold the same bits (t, and q and v coefficient by coefficient: NaN
/// included).
template <class State>
bool same_bits(const State& a, const State& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<std::size_t>(x.size())) ==
               0;
  };
  return std::memcmp(&a.t, &b.t, sizeof(double)) == 0 && same(a.q, b.q) && same(a.v, b.v);
}

/// A step from `good` with t or one coefficient of q or v made non-finite (NaN, +∞, −∞ in each
/// in turn) throws nsts::invalid_argument naming it ("t = ", "q[i]", "v[i]") and changes neither
/// the state passed nor the stepper: the step from `good` that follows gives, bit for bit, the
/// state, status and impulses of `reference`, a copy of the stepper taken before (it never
/// saw the bad input).
template <class Stepper, class State>
void expect_non_finite_state_rejected(Stepper& stepper, Stepper reference, const State& good,
                                      double h) {
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  // t (the LTI Moreau–Jean step of a force that does not read t detects it through t + h in
  // its result test, not by a test of its own: the same exception must come out of both).
  for (const double b : bad_values) {
    State bad = good;
    bad.t = b;
    const State before = bad;
    EXPECT_TRUE(throws_naming([&] { stepper.step(bad, h); }, "t = ")) << "t = " << b;
    EXPECT_TRUE(same_bits(bad, before)) << "t = " << b;
  }
  for (int which = 0; which < 2; ++which) {
    for (long i = 0; i < static_cast<long>(good.q.size()); ++i) {
      for (const double b : bad_values) {
        State bad = good;
        (which == 0 ? bad.q : bad.v)(i) = b;
        const State before = bad;
        const std::string name = std::string(which == 0 ? "q[" : "v[") + std::to_string(i) + "]";
        EXPECT_TRUE(throws_naming([&] { stepper.step(bad, h); }, name)) << "value " << b;
        EXPECT_TRUE(same_bits(bad, before)) << name << " = " << b;
      }
    }
  }
  State a = good, r = good;
  const auto ra = stepper.step(a, h);
  const auto rr = reference.step(r, h);
  EXPECT_EQ(ra.status, rr.status);
  EXPECT_TRUE(same_bits(a, r));
  EXPECT_TRUE(stepper.impulse() == reference.impulse());
}

/// Whether two vectors hold the same bits (sizes included).
template <class V>
bool same_bits_vector(const V& a, const V& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// Whether two sets of work counters are equal, counter by counter.
inline bool same_work(const nsts::work_counters& a, const nsts::work_counters& b) {
  return a.force_evaluations == b.force_evaluations && a.lcp_solves == b.lcp_solves &&
         a.lcp_iterations == b.lcp_iterations && a.newton_iterations == b.newton_iterations &&
         a.rk_steps == b.rk_steps && a.rejected_steps == b.rejected_steps &&
         a.event_location_steps == b.event_location_steps &&
         a.critical_windows == b.critical_windows && a.moreau_fallbacks == b.moreau_fallbacks;
}

/// `a.step_n(x, h, n)` against `n` calls of `b.step(x, h)` (up to the first that fails), two
/// steppers built alike and in the same state: the same status, steps, time reached, t, q, v
/// and impulses bit for bit, and the same counters (summed over the successful steps). When
/// all n succeeded both then take one more step, to the same bits (step_n left the stepper as
/// the steps did). Returns the step-by-step result.
template <class Stepper, class State>
nsts::integrate_result expect_step_n_equals_steps(Stepper& a, Stepper& b, const State& x0,
                                                  double h, long n) {
  State xa = x0, xb = x0;
  const nsts::integrate_result ra = a.step_n(xa, h, n);
  nsts::integrate_result rb;
  for (long k = 0; k < n; ++k) {
    const nsts::step_result r = b.step(xb, h);
    if (!r.ok()) {
      rb.status = r.status;
      break;
    }
    ++rb.steps;
    rb.work += r.work;
  }
  rb.t = xb.t;
  EXPECT_EQ(ra.status, rb.status);
  EXPECT_EQ(ra.steps, rb.steps);
  EXPECT_EQ(std::memcmp(&ra.t, &rb.t, sizeof(double)), 0) << ra.t << " vs " << rb.t;
  EXPECT_TRUE(same_bits(xa, xb));
  EXPECT_TRUE(same_bits_vector(a.impulse(), b.impulse()));
  EXPECT_TRUE(same_work(ra.work, rb.work));
  if (rb.ok()) {
    const nsts::step_result sa = a.step(xa, h);
    const nsts::step_result sb = b.step(xb, h);
    EXPECT_EQ(sa.status, sb.status);
    EXPECT_TRUE(same_bits(xa, xb));
    EXPECT_TRUE(same_bits_vector(a.impulse(), b.impulse()));
  }
  return rb;
}

/// `n + 1` equispaced times on [0, T], computed by multiplication (no drift).
inline std::vector<double> uniform_grid(double T, std::size_t n) {
  std::vector<double> t(n + 1);
  for (std::size_t i = 0; i <= n; ++i) t[i] = T * static_cast<double>(i) / static_cast<double>(n);
  return t;
}

}  // namespace nsts_test
