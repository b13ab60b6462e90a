#pragma once
/// @file
/// Constant-step integration loop.

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <nsts/core/errors.hpp>
#include <nsts/core/status.hpp>

namespace nsts {

/// The most steps a constant-step loop takes, 2⁴⁸ (2.8·10¹⁴: weeks of 1-DOF steps). Up to it the
/// step count below is ⌈(T − t0)/h⌉ exactly when h divides T − t0 (its slack of 8 ulps of the
/// ratio is at most half a step) and the grid t0 + k·h resolves every step; beyond, the slack
/// would merge the last steps into one longer than h, and at 2⁶³ the count would not even fit
/// the loop's counter.
inline constexpr long max_constant_steps = 281474976710656L;  // 2^48

/// The step count n = ⌈(T − t0)/h⌉ of a constant-step loop over [t0, T] (integrate_const,
/// integrate_event_driven's output grid), with a slack of a few ulps so that T = t0 + n·h up to
/// rounding gives n steps, not n + 1; 0 when T = t0.
/// @param h_name the step's name in the messages ("h", "h_out").
/// @throws nsts::invalid_argument naming h (and T) for h ≤ 0 or non-finite, T non-finite or
///   before t0, or a count beyond max_constant_steps (e.g. h = 1e-300 over [0, 5], whose count
///   5e300 does not even fit the loop's counter: its conversion was undefined behaviour, in
///   practice a run of 0 steps reported as success).
inline long constant_step_count(double t0, double T, double h, const char* h_name = "h") {
  detail::require_positive(h_name, h);
  detail::require(std::isfinite(T) && T >= t0, "T", T, "must be finite and >= the initial time");
  const double span = T - t0;
  if (span <= 0.0) return 0;
  const double steps = std::ceil(span / h * (1.0 - 8 * std::numeric_limits<double>::epsilon()));
  if (!(steps <= static_cast<double>(max_constant_steps))) {  // (an infinite ratio included)
    const std::string why = "gives (T - t0)/" + std::string(h_name) + " = " +
                            detail::format_value(span / h) + " steps over [t0, T] = [" +
                            detail::format_value(t0) + ", " + detail::format_value(T) +
                            "]: more than the limit of " + std::to_string(max_constant_steps);
    detail::require(false, h_name, h, why.c_str());
  }
  return static_cast<long>(steps);
}

/// Observer that does nothing.
struct null_observer {
  template <class State>
  void operator()(const State&) const noexcept {}
};

namespace detail {

/// Calls `observer(x)` and tells whether the run goes on. An observer returning void always
/// lets it go on; one returning bool (or anything convertible to it) ends the run early by
/// returning false (the loops then return with `stopped_by_observer` set).
template <class Observer, class State>
bool observe(Observer& observer, const State& x) {
  if constexpr (std::is_void_v<decltype(observer(x))>) {
    observer(x);
    return true;
  } else {
    return static_cast<bool>(observer(x));
  }
}

}  // namespace detail

/// Integrates from `x.t` to `T` with constant steps: `t_k = t_0 + k·h`, computed by
/// multiplication (no drift), for `k = 0 … n` with `n = ⌈(T − t_0)/h⌉` (a slack of a few ulps
/// keeps `T = t_0 + n·h` from adding a tiny last step); the last step is shortened to end
/// exactly at `T` when `h` does not divide `T − t_0`. Every other step is taken with exactly
/// `h`, and the state's time is reset to the grid time `t_k` after each step. `observer(x)` is
/// called at `t_0` and after each successful step; an observer that returns bool ends the run
/// by returning false (the result then has `stopped_by_observer`, status success, `t` and
/// `steps` where it stopped, `x` the state it saw last). A failed step ends the run: `x` holds
/// the last good state and the result carries the failure status and the time reached.
///
/// @tparam Stepper models the Stepper concept: `step_result step(state&, double h)`.
/// Throws nsts::invalid_argument for h ≤ 0 or T < t_0 (naming them), and for a step count
/// beyond max_constant_steps (naming h, T and the limit; see constant_step_count), before any
/// step or observation.
template <class Stepper, class State, class Observer = null_observer>
integrate_result integrate_const(Stepper& stepper, State& x, double T, double h,
                                 Observer&& observer = {}) {
  const double t0 = x.t;
  const long n = constant_step_count(t0, T, h);
  integrate_result res;
  res.t = t0;
  if (!detail::observe(observer, static_cast<const State&>(x))) {
    res.stopped_by_observer = true;
    return res;
  }
  for (long k = 0; k < n; ++k) {
    const double t_next = k + 1 == n ? T : t0 + static_cast<double>(k + 1) * h;
    // Every step but a shortened last one is exactly h, so steppers that cache h-dependent
    // constants (the LTI Moreau–Jean step) compute them once per run.
    const double last = T - x.t;
    const double hk = k + 1 == n && std::abs(last - h) > 1e-9 * h ? last : h;
    const step_result r = stepper.step(x, hk);
    if (!r.ok()) {
      res.status = r.status;
      break;
    }
    x.t = t_next;  // exact grid time, whatever rounding t + h carried
    ++res.steps;
    res.work += r.work;
    res.t = x.t;
    if (!detail::observe(observer, static_cast<const State&>(x))) {
      res.stopped_by_observer = true;
      break;
    }
  }
  return res;
}

}  // namespace nsts
