#pragma once
/// @file
/// Adaptive-step integration loop (for adaptive_moreau and any AdaptiveStepper).

#include <algorithm>
#include <cmath>
#include <nsts/core/errors.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrate/integrate_const.hpp>

namespace nsts {

/// Integrates from `x.t` to `T` with the step sizes an adaptive stepper chooses, ending exactly
/// at `T`.
///
/// Loop: with `h` the current proposal (`h0` first, then `stepper.next_step()` after each
/// accepted step) capped at `stepper.max_step()` and `r = T − t` the time left, the step tried
/// is `r` when `h ≥ r` or when `r − h < stepper.min_step()` (the last step is shortened — or
/// stretched by less than h_min — so that no sliver below h_min is left), else `h`; after an
/// accepted step that was meant to be the last one `x.t` is set to `T` exactly. The stepper
/// may accept a shorter step than tried (rejections); the loop goes on from where it ended.
/// `observer(x)` is called at `t_0` and after every accepted step (the accepted step sizes are
/// the differences of the observed times, and `stepper.last_step()`); an observer returning
/// false ends the run there (`stopped_by_observer`, status success; see integrate_const).
///
/// Stops with a status (x holds the last good state, the result the time reached): the
/// stepper's failure (step_too_small, too_many_rejections, lcp_failed, …), or step_too_small
/// when a proposal below `min_step()` would have to be tried before the last step, or when a
/// step would not advance `t` in floating point. `res.work` sums the work of every attempt,
/// the failed step's included (`rejected_steps` counts the rejected attempts).
///
/// @tparam Stepper models AdaptiveStepper: `step_result advance(state&, double h)` (one
///   accepted step of size ≤ h), `double last_step()`, `double next_step()`,
///   `double min_step()`, `double max_step()` (adaptive_moreau).
/// Throws nsts::invalid_argument for h0 ≤ 0 or T < t_0 (naming them).
template <class Stepper, class State, class Observer = null_observer>
integrate_result integrate_adaptive(Stepper& stepper, State& x, double T, double h0,
                                    Observer&& observer = {}) {
  detail::require_positive("h0", h0);
  detail::require(std::isfinite(T) && T >= x.t, "T", T, "must be finite and >= the initial time");
  integrate_result res;
  res.t = x.t;
  if (!detail::observe(observer, static_cast<const State&>(x))) {
    res.stopped_by_observer = true;
    return res;
  }
  double h = h0;
  while (x.t < T) {
    const double left = T - x.t;
    double ht = std::min(h, stepper.max_step());
    const bool last = ht >= left || left - ht < stepper.min_step();
    if (last) {
      ht = left;
    } else if (ht < stepper.min_step() || !(x.t + ht > x.t)) {
      res.status = step_status::step_too_small;
      break;
    }
    const step_result r = stepper.advance(x, ht);
    res.work += r.work;
    if (!r.ok()) {
      res.status = r.status;
      break;
    }
    if (last && stepper.last_step() == ht) x.t = T;
    ++res.steps;
    res.t = x.t;
    if (!detail::observe(observer, static_cast<const State&>(x))) {
      res.stopped_by_observer = true;
      break;
    }
    h = stepper.next_step();
  }
  return res;
}

}  // namespace nsts
