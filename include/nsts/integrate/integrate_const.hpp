#pragma once
/// @file
/// Constant-step integration loop.

#include <cmath>
#include <limits>
#include <nsts/core/errors.hpp>
#include <nsts/core/status.hpp>

namespace nsts {

/// Observer that does nothing.
struct null_observer {
  template <class State>
  void operator()(const State&) const noexcept {}
};

/// Integrates from `x.t` to `T` with constant steps: `t_k = t_0 + k·h`, computed by
/// multiplication (no drift), for `k = 0 … n` with `n = ⌈(T − t_0)/h⌉` (a slack of a few ulps
/// keeps `T = t_0 + n·h` from adding a tiny last step); the last step is shortened to end
/// exactly at `T` when `h` does not divide `T − t_0`. Every other step is taken with exactly
/// `h`, and the state's time is reset to the grid time `t_k` after each step. `observer(x)` is called at `t_0` and
/// after each successful step. A failed step ends the run: `x` holds the last good state and
/// the result carries the failure status and the time reached.
///
/// @tparam Stepper models the Stepper concept: `step_result step(state&, double h)`.
/// Throws nsts::invalid_argument for h ≤ 0 or T < t_0 (naming them).
template <class Stepper, class State, class Observer = null_observer>
integrate_result integrate_const(Stepper& stepper, State& x, double T, double h,
                                 Observer&& observer = {}) {
  detail::require_positive("h", h);
  detail::require(std::isfinite(T) && T >= x.t, "T", T, "must be finite and >= the initial time");
  const double t0 = x.t;
  const double span = T - t0;
  // A few ulps of slack: T = t0 + n·h up to rounding gives n steps, not n + 1.
  const double ratio = span / h;
  const long n = span <= 0.0 ? 0
                             : static_cast<long>(std::ceil(
                                   ratio * (1.0 - 8 * std::numeric_limits<double>::epsilon())));
  integrate_result res;
  res.t = t0;
  observer(static_cast<const State&>(x));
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
    observer(static_cast<const State&>(x));
  }
  return res;
}

}  // namespace nsts
