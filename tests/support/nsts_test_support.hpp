#pragma once
// Helpers shared by the test suites (not part of the library).

#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <limits>
#include <nsts/core/errors.hpp>
#include <string>
#include <vector>

namespace nsts_test {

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

/// `n + 1` equispaced times on [0, T], computed by multiplication (no drift).
inline std::vector<double> uniform_grid(double T, std::size_t n) {
  std::vector<double> t(n + 1);
  for (std::size_t i = 0; i <= n; ++i) t[i] = T * static_cast<double>(i) / static_cast<double>(n);
  return t;
}

}  // namespace nsts_test
