#pragma once
/// @file
/// Parameters of the RK–Moreau hybrids (rk_moreau, half_explicit_rk_moreau), validated at
/// construction, and the critical window they report (rk_window).

#include <limits>
#include <nsts/core/errors.hpp>

namespace nsts {

/// Parameters of Algorithm 1 (the paper's Section 5; docs/rk_moreau.md). With
/// `w = max(min(C hᵖ⁺¹, h), window_min_factor·ε·max(1, |t|))` the critical window length (h the
/// step passed to step(), p the tableau's order, ε the machine epsilon), the closing rule for a
/// contact α at a state (q, v) is
///
///     g^α ≤ ε_g^α,  |U^α| ≤ ε_U^α,  λ^α > ε_λ^α  (the acceleration-level LCP (63) keeps it),
///     ε_U^α = max(closing_velocity_factor · w · s^α, √(2 s^α δ_q)) + 64ε·max(1, ‖v‖∞),
///     ε_g^α = closing_gap_factor · w · (w s^α + |U^α|) + δ_q,   δ_q = 64ε·max(1, ‖q‖∞),
///     ε_λ^α = 64ε · s^α / W_αα,
///
/// with `W = Gᵀ M⁻¹ G`, `a = Gᵀ M⁻¹ force + (d/dt G)ᵀ v` the free normal acceleration and
/// `s^α = |a^α| + Σ_β |W_αβ λ^β|` the contact's acceleration scale, λ the LCP's multipliers on
/// the candidates (`s = |a|` before the first LCP; each LCP may raise the scales and admit more
/// candidates, at most one LCP per contact). The multipliers enter s because a contact's
/// relative acceleration may come from the other contacts only: two balls of a falling column
/// have none of their own (both fall at −g), but a ball resting on a resting ball gets −g
/// relative to it from the lower contact's force.
///
/// Why these: a Moreau step over a window of length w leaves a velocity error O(w s) and a gap
/// O(w² s + w|U|) (the paper's Section 5: without the gap term the accumulation never ends);
/// speeds below that are noise, and the motion neglected by closing then (height ≤ ε_U²/(2s),
/// duration ≤ 2ε_U/(s(1 − ρ))) is far below the window's own error. The √(2 s δ_q) term: a
/// rebound at speed U rises U²/(2s), and below δ_q, the round-off of the gap, that flight cannot
/// be resolved (the event location sees only noise; a Radau IIA 5 column at h = 1e-2 cycled at
/// U ≈ 6e-9 for 10⁵ windows per step): it is rest within round-off. The 64ε terms are round-off
/// floors, nsts::roundoff_floor (absolute for a state of unit size, relative beyond).
///
/// Caps: a step stops locating events after `max_windows_per_step` windows (the rest of the
/// step is then one Moreau step, order 1 there, counted in work_counters::moreau_fallbacks), and
/// fails with step_status::work_limit_exceeded after `max_force_evaluations_per_step` force
/// evaluations (state untouched). Measured on the multibody scenes at h = 1e-2 (a column of 5
/// and of 20 balls, the rocking block, the double pendulum; every tableau): at most 72 windows
/// and 1.7·10⁴ force evaluations in one step, so the defaults stop only a stall.
struct rk_moreau_parameters {
  /// C > 0: the critical window has length ≤ C hᵖ⁺¹ (the paper's user constant). Smaller C
  /// shrinks the windows' error O(C hᵖ⁺¹) at no cost in RK steps (the secant location
  /// converges superlinearly), but more bounces of an accumulation are resolved before the
  /// closing rule ends it (about log₂(U₀/ε_U) windows per contact): C trades accuracy inside
  /// accumulations against windows. C = 1 is the default on every scene measured.
  ///
  /// A window is capped at the step: w ≤ h, and a window never reaches past what is left of
  /// its step. With C hᵖ⁺¹ ≥ h (C ≥ h⁻ᵖ, e.g. C = 1e20) no event is located: a step whose
  /// trial RK step shows an event is replaced by one Moreau step over the whole of it
  /// (θ = window_theta; counted in critical_windows), and the closing rule's tolerances are
  /// those of a window of length h. That is a valid Moreau–Jean step, but of order 1: the run
  /// keeps the tableau's order on its smooth phases only, and its error is O(h) wherever events
  /// are: 1.7–4 times Moreau–Jean's at the same h on the ball, since a rebound slower than about
  /// closing_velocity_factor·h·|a| is then taken for rest (docs/stability.md). The examples say
  /// so on stderr when they are given such a C.
  double C = 1.0;
  /// > 0: lower bound on the window, window_min_factor·ε·max(1, |t|) (below it the event time
  /// is not representable to better than a few ulps of t).
  double window_min_factor = 100.0;
  /// θ ∈ [0, 1] of the Moreau step across the window. 1/2 (the default): for a window
  /// centred on the event its first-order position error (1 + ρ)|U|(s − h̄/2) cancels; θ = 1
  /// also ends accumulations here but with 2–3 times the windows' error (docs/rk_moreau.md).
  double window_theta = 0.5;
  /// > 0: κ_U of the closing rule above.
  double closing_velocity_factor = 10.0;
  /// > 0: κ_g of the closing rule above.
  double closing_gap_factor = 10.0;
  /// > 0: Newton on the implicit stage system stops when ‖δK‖∞ ≤ tol·(1 + ‖K‖∞), K the stage
  /// accelerations (also the Moreau window's Newton on v, nonlinear models). Linear (LTI)
  /// models take exactly one Newton iteration, which is exact.
  double newton_tolerance = 1e-12;
  /// ≥ 1: Newton iteration cap (reaching it, after one retry with a fresh Jacobian, is reported
  /// as newton_not_converged).
  int newton_max_iterations = 20;
  /// > 0: projection onto g_I = 0 (nonlinear constraints) stops when ‖g_I‖∞ ≤
  /// tol·max(1, ‖q‖∞); linear constraints are projected exactly in one iteration.
  double projection_tolerance = 1e-14;
  /// ≥ 1: iteration cap of the projection (reaching it is reported as projection_failed).
  int projection_max_iterations = 20;
  /// ≥ 1: RK re-integrations allowed to locate one event (secant with a bisection safeguard
  /// needs about 3–6; the safeguard guarantees ≤ 2 log₂(h/w) + 6). The bracket reached is used
  /// as the window if the cap is hit.
  int max_location_steps = 200;
  /// ≥ 1: critical windows allowed in one step; beyond, the rest of the step is crossed by one
  /// Moreau step (counted in work_counters::moreau_fallbacks; order 1 there). Smaller values
  /// trade the tableau's order inside dense accumulations for a bounded cost per step.
  int max_windows_per_step = 10000;
  /// ≥ 1: force evaluations allowed in one step (its trial, location and window steps);
  /// beyond, the step stops with step_status::work_limit_exceeded, the state and the contact
  /// set untouched (a smaller h, or a larger bound, is the user's choice then). At about
  /// 0.4 µs per evaluation on the small scenes, the default bounds a step to under a second.
  long max_force_evaluations_per_step = 1000000;
};

/// A critical window `[start, end]` crossed by a Moreau step (NaN before the first one).
struct rk_window {
  double start = std::numeric_limits<double>::quiet_NaN();
  double end = std::numeric_limits<double>::quiet_NaN();
};

namespace detail {

inline void validate(const rk_moreau_parameters& p) {
  require_positive("C", p.C);
  require_positive("window_min_factor", p.window_min_factor);
  require_in_range("window_theta", p.window_theta, 0.0, 1.0);
  require_positive("closing_velocity_factor", p.closing_velocity_factor);
  require_positive("closing_gap_factor", p.closing_gap_factor);
  require_positive("newton_tolerance", p.newton_tolerance);
  require(p.newton_max_iterations >= 1, "newton_max_iterations", p.newton_max_iterations,
          "must be >= 1");
  require_positive("projection_tolerance", p.projection_tolerance);
  require(p.projection_max_iterations >= 1, "projection_max_iterations",
          p.projection_max_iterations, "must be >= 1");
  require(p.max_location_steps >= 1, "max_location_steps", p.max_location_steps, "must be >= 1");
  require(p.max_windows_per_step >= 1, "max_windows_per_step", p.max_windows_per_step,
          "must be >= 1");
  require(p.max_force_evaluations_per_step >= 1, "max_force_evaluations_per_step",
          static_cast<double>(p.max_force_evaluations_per_step), "must be >= 1");
}

}  // namespace detail
}  // namespace nsts
