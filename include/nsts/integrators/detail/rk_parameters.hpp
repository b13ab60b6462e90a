#pragma once
/// @file
/// Parameters of the RK–Moreau hybrids (rk_moreau, half_explicit_rk_moreau), validated at
/// construction. Included by rk_moreau.hpp and half_explicit_rk_moreau.hpp.

#include <nsts/core/errors.hpp>

namespace nsts {

/// Parameters of Algorithm 1 (the paper's Section 5; docs/rk_moreau.md). With
/// `w = max(min(C hᵖ⁺¹, h), window_min_factor·ε·max(1, |t|))` the critical window length (h the
/// step passed to step(), p the tableau's order, ε the machine epsilon), the closing rule for a
/// contact α at a state (q, v) is
///
///     g^α ≤ ε_g^α,  |U^α| ≤ ε_U^α,  λ^α > ε_λ^α  (the acceleration-level LCP (63) keeps it),
///     ε_U^α = closing_velocity_factor · w · |a^α| + 64ε·max(1, ‖v‖∞),
///     ε_g^α = closing_gap_factor · w · (w|a^α| + |U^α|) + 64ε·max(1, ‖q‖∞),
///     ε_λ^α = 64ε · (|a^α| + Σ_β |W_αβ λ^β|) / W_αα,
///
/// with `a = Gᵀ M⁻¹ force + (d/dt G)ᵀ v` the free normal acceleration and `W = Gᵀ M⁻¹ G`.
/// Why these: a Moreau step over a window of length w leaves a velocity error O(w|a|) and a gap
/// O(w² |a| + w|U|) (SPEC §6: without the gap term the accumulation never ends); speeds below
/// that are noise, and the motion neglected by closing then (height ≤ ε_U²/(2|a|), duration
/// ≤ 2ε_U/(|a|(1 − ρ))) is far below the window's own error. The 64ε terms are round-off floors
/// (absolute for a state of unit size, relative beyond).
struct rk_moreau_parameters {
  /// C > 0: the critical window has length ≤ C hᵖ⁺¹ (the paper's user constant). Smaller C
  /// shrinks the windows' error O(C hᵖ⁺¹) at no cost in RK steps (the secant location
  /// converges superlinearly).
  ///
  /// A window is capped at the step: w ≤ h, and a window never reaches past what is left of
  /// its step. With C hᵖ⁺¹ ≥ h (C ≥ h⁻ᵖ, e.g. C = 1e20) no event is located: a step whose
  /// trial RK step shows an event is replaced by one Moreau step over the whole of it
  /// (θ = window_theta; counted in critical_windows), and the closing rule's tolerances are
  /// those of a window of length h. That is a valid Moreau–Jean step, but of order 1: the run
  /// keeps the tableau's order on its smooth phases only, and its error is O(h) (Moreau–Jean's)
  /// wherever events are. The examples say so on stderr when they are given such a C.
  double C = 1.0;
  /// > 0: lower bound on the window, window_min_factor·ε·max(1, |t|) (below it the event time
  /// is not representable to better than a few ulps of t).
  double window_min_factor = 100.0;
  /// θ ∈ [0, 1] of the Moreau step across the window. 1/2 (the default, SPEC §6): for a window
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
  /// Moreau step (counted in work_counters::moreau_fallbacks; order 1 there).
  int max_windows_per_step = 100000;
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
}

}  // namespace detail
}  // namespace nsts
