#pragma once
/// @file
/// Exact solution of the bouncing ball, Example 1 of Acary (2012), eq. (9).

#include <cmath>
#include <cstddef>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/scenes/linear_oscillator_exact.hpp"

namespace nsts::scenes {

/// Data of the bouncing ball (unit mass)
///
///     v̇ = f + λ,   q̇ = v,   0 ≤ q ⊥ λ ≥ 0,   v⁺ = −ρ v⁻ when q = 0, v⁻ < 0,
///
/// and its initial state. The defaults are the paper's: f = −2, ρ = 1/2, q₀ = 1, v₀ = 0.
struct bouncing_ball_parameters {
  double f = -2.0;   ///< constant force (gravity), finite and < 0
  double rho = 0.5;  ///< Newton restitution coefficient ρ, in [0, 1]
  double q0 = 1.0;   ///< initial height, finite and ≥ 0
  double v0 = 0.0;   ///< initial velocity, finite
};

/// Exact solution of the bouncing ball on [0, T], computed event by event.
///
/// A flight from (q, v) is the parabola q + v τ + f τ²/2; it lands at the positive root of the
/// quadratic, formed without cancellation (detail::ballistic_landing), with velocity v + f τ, and
/// the impact sends it off at −ρ times that. From the wall the flights are self-similar (a flight
/// at speed V lasts 2V/|f| and lands at speed V), so for 0 < ρ < 1 the impacts accumulate at
///
///     t∞ = t₁ + (2 V₁/|f|) / (1 − ρ)      (t₁ the first impact, V₁ the speed it leaves with),
///
/// summed in closed form; then the ball rests on the ground with λ = −f. Impacts are listed one
/// by one while the flights last at least 1e-15·max(t, τ₁) (τ₁ the first flight); the flights
/// after the last listed impact (total duration < 1e-15·max(t, τ₁)/(1 − ρ), height < 1e-30·|f|
/// max(t, τ₁)²/8) are reported as rest. With the paper's data this is Ballard's solution: impacts
/// at tₙ = 3 − 2^{2−n}, q = (t − tₙ)(Vₙ − (t − tₙ)) on [tₙ, tₙ₊₁) with Vₙ = 2^{1−n}, rest from 3.
///
/// The ball is the linear oscillator with m = 1, c = k = 0: this class is a linear_oscillator_exact
/// with those data, which documents the edge cases (ρ = 0, q₀ = 0 with v₀ < 0, starting at rest,
/// ρ = 1) and the accuracy; q ≥ 0 holds exactly (flights are evaluated in factored form).
class bouncing_ball_exact {
 public:
  /// Ratio of the shortest flight listed to max(t, τ₁).
  static constexpr double negligible_flight = linear_oscillator_exact::negligible_flight;

  /// Default bound on the impacts listed on [0, T] (linear_oscillator_exact's **Memory**: with
  /// ρ = 1 the ball bounces forever, every 2|v|/|f|).
  static constexpr std::size_t default_max_impacts = linear_oscillator_exact::default_max_impacts;

  /// Computes the solution on [0, T].
  /// @throws nsts::invalid_argument naming the parameter unless f < 0, ρ ∈ [0, 1], q₀ ≥ 0,
  ///         T > 0, all finite (v₀ finite); naming the initial energy v₀² − 2 f q₀ when it
  ///         overflows; naming T when the ball has more than `max_impacts` impacts on [0, T].
  bouncing_ball_exact(const bouncing_ball_parameters& parameters, double T,
                      std::size_t max_impacts = default_max_impacts)
      : parameters_(parameters), motion_(as_oscillator(parameters), T, max_impacts) {}

  /// Height q(t), continuous, for t ∈ [0, T] (see linear_oscillator_exact::q).
  /// @throws nsts::invalid_argument for t outside [0, T].
  double q(double t) const { return motion_.q(t); }

  /// Velocity just before t, v(t⁻) (v₀ at t = 0).
  double v_minus(double t) const { return motion_.v_minus(t); }

  /// Velocity just after t, v(t⁺); equal to v_minus away from the impacts.
  double v_plus(double t) const { return motion_.v_plus(t); }

  /// Contact force density λ(t): −f at rest on the ground, 0 in flight (impulses excluded).
  double multiplier(double t) const { return motion_.multiplier(t); }

  /// Impact times in [0, T], increasing (0 first when q₀ = 0 and v₀ < 0).
  const std::vector<double>& impact_times() const { return motion_.impact_times(); }

  /// Time t∞ at which the impacts accumulate; +∞ when they do not before T (ρ = 0, ρ = 1, or
  /// t∞ > T).
  double accumulation_time() const { return motion_.accumulation_time(); }

  /// Time from which the ball is reported at rest (+∞ if never on [0, T]).
  double rest_time() const { return motion_.rest_time(); }

  /// The horizon T.
  double time_horizon() const { return motion_.time_horizon(); }

  /// The parameters the solution was built from.
  const bouncing_ball_parameters& parameters() const { return parameters_; }

 private:
  static linear_oscillator_parameters as_oscillator(const bouncing_ball_parameters& p) {
    nsts::detail::require(p.f < 0.0 && std::isfinite(p.f), "f", p.f, "must be finite and < 0");
    linear_oscillator_parameters o;
    o.m = 1.0;
    o.c = 0.0;
    o.k = 0.0;
    o.f = p.f;
    o.rho = p.rho;
    o.q0 = p.q0;
    o.v0 = p.v0;
    return o;
  }

  bouncing_ball_parameters parameters_;
  linear_oscillator_exact motion_;
};

}  // namespace nsts::scenes
