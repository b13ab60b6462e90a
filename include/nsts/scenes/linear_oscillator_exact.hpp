#pragma once
/// @file
/// Exact solution of the impacting linear oscillator, Example 2 of Acary (2012), eq. (11), with a
/// constant load; the bouncing ball (Example 1) is its special case m = 1, c = k = 0.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "nsts/core/errors.hpp"

namespace nsts::scenes {

/// Data of the impacting linear oscillator
///
///     m v̇ + c v + k q = f + λ,   q̇ = v,   0 ≤ q ⊥ λ ≥ 0,   v⁺ = −ρ v⁻ when q = 0, v⁻ < 0,
///
/// and its initial state. The defaults are the paper's (ρ = 1/2, q₀ = 1, v₀ = 0, no load).
struct linear_oscillator_parameters {
  double m = 1.0;    ///< mass, finite and > 0
  double c = 0.0;    ///< damping coefficient, finite and ≥ 0
  double k = 1.0;    ///< stiffness, finite and ≥ 0
  double f = 0.0;    ///< constant load (f < 0 pushes towards the wall q = 0), finite
  double rho = 0.5;  ///< Newton restitution coefficient ρ, in [0, 1]
  double q0 = 1.0;   ///< initial position, finite and ≥ 0
  double v0 = 0.0;   ///< initial velocity, finite
};

namespace detail {

/// Position and velocity of a free flight.
struct flight_state {
  double q;
  double v;
};

/// First time τ > 0 at which q₀ + v₀ τ + a τ²/2 crosses zero downwards, starting from q₀ ≥ 0;
/// +∞ when it never does. Cancellation-free: the root of larger magnitude is formed from terms of
/// one sign, the other one from the product of the roots 2 q₀ / a.
inline double ballistic_landing(double q0, double v0, double a) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (a == 0.0) return v0 < 0.0 ? q0 / -v0 : inf;
  const double disc = v0 * v0 - 2.0 * a * q0;  // ≥ v₀² when a < 0
  if (a > 0.0 && (v0 >= 0.0 || disc <= 0.0)) return inf;
  const double s = std::sqrt(disc);
  return v0 >= 0.0 ? (v0 + s) / -a : 2.0 * q0 / (s - v0);
}

/// Running sum of flight durations kept as an unevaluated pair hi + lo (Knuth's two-sum), so that
/// the n-th impact time carries one rounding instead of n.
class compensated_sum {
 public:
  void add(double x) {
    const double s = hi_ + x;
    const double b = s - hi_;
    lo_ += (hi_ - (s - b)) + (x - b);
    hi_ = s;
  }
  double value() const { return hi_ + lo_; }

 private:
  double hi_ = 0.0;
  double lo_ = 0.0;
};

/// Unconstrained motion m q̈ + c q̇ + k q = f from (q₀, v₀) at τ = 0, in closed form, with
/// β = c/2m, ω₀² = k/m, a₀ = (f − c v₀ − k q₀)/m the initial acceleration:
///
///   - c = k = 0 (ballistic): q = q₀ + v₀ τ + a₀ τ²/2;
///   - overdamped with well separated rates (s = √(β² − ω₀²) ≥ β/2, which includes k = 0 < c):
///     v = v₀ Φ₀ + a₀ Φ₁ solves the homogeneous equation, and q = q₀ + v₀ Ψ₀ + a₀ Ψ₁ with
///     Φ₀ = (r₁e^{r₂τ} − r₂e^{r₁τ})/(r₁ − r₂), Φ₁ = (e^{r₁τ} − e^{r₂τ})/(r₁ − r₂), Ψ = ∫₀^τ Φ, the
///     rates r₁ = −ω₀²/(β + s) (slow, 0 when k = 0) and r₂ = −(β + s), and Ψ formed from
///     expm1(rτ)/r: no f/k appears, which keeps k ≪ c²/4m accurate;
///   - otherwise (k > 0): with x = q − f/k, x₀ = q₀ − f/k, D = β v₀ + ω₀² x₀,
///       x = e^{−βτ}[x₀ C(τ) + (v₀ + β x₀) S(τ)],   v = e^{−βτ}[v₀ C(τ) − D S(τ)],
///     where (C, S) = (cos ωτ, sin ωτ / ω), ω² = ω₀² − β² > 0 (underdamped); (1, τ) (critical);
///     (cosh sτ, sinh sτ / s) (overdamped, s < β/2). Here |f/k| is at most a few times the
///     displacement over a time 1/Λ, so subtracting it costs a few bits at most.
///
/// For short times (Λτ ≤ 1/2, Λ = c/m + √(k/m)) the Taylor series of the solution is summed
/// instead: the closed forms subtract O(Λ⁻²|a₀|) quantities and would lose the relative accuracy
/// that the short flights of an accumulation need.
class free_motion {
 public:
  free_motion(double m, double c, double k, double f)
      : m_(m), c_(c), k_(k), f_(f), beta_(c / (2.0 * m)), rate_(c / m + std::sqrt(k / m)) {
    if (k == 0.0 && c == 0.0) return;  // ballistic
    omega0_sq_ = k / m;
    q_eq_ = k > 0.0 ? f / k : 0.0;
    const double disc = (c * c - 4.0 * m * k) / (4.0 * m * m);  // β² − ω₀²
    if (disc < 0.0) {
      regime_ = regime::underdamped;
      w_ = std::sqrt(-disc);
    } else if (disc == 0.0) {
      regime_ = regime::critical;
    } else {
      regime_ = regime::overdamped;
      w_ = std::sqrt(disc);
      r_slow_ = -omega0_sq_ / (beta_ + w_);  // s − β without cancellation
      r_fast_ = -(beta_ + w_);
      separated_ = 2.0 * w_ >= beta_;
    }
  }

  /// True for c = k = 0: flights are parabolas, self-similar from the wall.
  bool ballistic() const { return regime_ == regime::ballistic; }

  /// State at time τ ≥ 0 of the flight from (q₀, v₀). `duration`, when finite, is the time the
  /// flight lands: ballistic flights are then evaluated in the factored form
  /// (a/2)(τ − duration)(τ − other root), which is ≥ 0 on [0, duration] in floating point too.
  flight_state at(double q0, double v0, double tau,
                  double duration = std::numeric_limits<double>::infinity()) const {
    if (regime_ == regime::ballistic) {
      const double a = f_ / m_;
      double q = q0 + tau * (v0 + 0.5 * a * tau);
      if (duration < std::numeric_limits<double>::infinity()) {
        q = a == 0.0 ? -v0 * (duration - tau)
                     : 0.5 * a * (tau - duration) * (tau - 2.0 * q0 / (a * duration));
      }
      return {q, v0 + a * tau};
    }
    return rate_ * tau <= 0.5 ? series(q0, v0, tau) : closed_form(q0, v0, tau);
  }

  /// First time τ ∈ (0, horizon] at which the flight from (q₀ ≥ 0, v₀) crosses q = 0 downwards,
  /// +∞ when it does not within the horizon. A touching q = 0 with no sign change is not a landing.
  ///
  /// Ballistic flights: the quadratic's root. Otherwise the zeros of v (the turning points of q,
  /// in closed form) cut [0, horizon] into pieces on which q is monotone; the first piece whose end
  /// has q < 0 brackets the landing, which therefore cannot be missed, grazing or not. The root is
  /// refined in that bracket by Newton's method safeguarded by bisection, to machine precision,
  /// from the closed-form root when c = 0 (q − f/k = R cos(ωτ + θ)) or else from the parabola
  /// osculating q at the start of the bracket.
  double landing(double q0, double v0, double horizon) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (regime_ == regime::ballistic) {
      const double tau = ballistic_landing(q0, v0, f_ / m_);
      return tau <= horizon ? tau : inf;
    }
    // Turning points: first + n·spacing (underdamped), or at most one (first).
    constexpr double pi = 3.14159265358979323846;
    const double D = beta_ * v0 + (k_ * q0 - f_) / m_;
    double first = inf;
    double spacing = inf;
    double envelope = 0.0;  // bound on |x| e^{βτ} (underdamped)
    if (regime_ == regime::underdamped) {
      // v ∝ v₀ cos ωτ − (D/ω) sin ωτ vanishes where ωτ ≡ atan2(ω v₀, D) (mod π).
      double theta = std::atan2(w_ * v0, D);
      if (theta <= 0.0) theta += pi;
      if (!(theta > 0.0)) theta = pi;  // v₀ = −0: τ = 0 is not a turning point ahead
      first = theta / w_;
      spacing = pi / w_;
      const double x0 = q0 - q_eq_;
      envelope = std::hypot(x0, (v0 + beta_ * x0) / w_);
    } else if (v0 != 0.0 && D != 0.0) {
      // v ∝ v₀ cosh sτ − D sinh(sτ)/s vanishes where tanh sτ = s v₀ / D (sτ = v₀/D if s = 0).
      const double z = w_ * v0 / D;
      if (w_ == 0.0) {
        if (v0 / D > 0.0) first = v0 / D;
      } else if (z > 0.0 && z < 1.0) {
        first = std::atanh(z) / w_;
      }
    }
    double lo = 0.0;
    for (std::size_t n = 0;; ++n) {
      double hi = n == 0 ? first : first + static_cast<double>(n) * spacing;
      const bool last = !(hi < horizon);
      if (last) hi = horizon;
      if (at(q0, v0, hi).q < 0.0) return refine(q0, v0, lo, hi);
      if (last) return inf;
      if (regime_ == regime::underdamped) {
        // Past this point q stays above q_eq − |x|: no landing if that is positive; with c = 0 the
        // motion is periodic, so one period without a crossing means none at all.
        if (q_eq_ > 0.0 && std::exp(-beta_ * hi) * envelope < q_eq_) return inf;
        if (c_ == 0.0 && n >= 2) return inf;
      }
      lo = hi;
    }
  }

 private:
  enum class regime { ballistic, underdamped, critical, overdamped };

  double acceleration(double q, double v) const { return (f_ - c_ * v - k_ * q) / m_; }

  // Taylor series with the derivatives from the ODE: q⁽ʲ⁾ = −(c q⁽ʲ⁻¹⁾ + k q⁽ʲ⁻²⁾)/m for j ≥ 3;
  // the terms are formed by their own recurrence (no factorials, no powers).
  flight_state series(double q0, double v0, double tau) const {
    const double a0 = acceleration(q0, v0);
    const double ct = c_ * tau / m_;
    const double kt = k_ * tau * tau / m_;
    double q_prev = v0 * tau;              // term j − 1 of q, starting with j = 2
    double q_term = 0.5 * a0 * tau * tau;  // term j of q
    double v_prev = v0;                    // term j − 2 of v
    double v_term = a0 * tau;              // term j − 1 of v
    double q = q0 + q_prev + q_term;
    double v = v_prev + v_term;
    double q_size = std::abs(q0) + std::abs(q_prev) + std::abs(q_term);
    double v_size = std::abs(v_prev) + std::abs(v_term);
    constexpr double small = 0x1p-56;
    for (int j = 2; j < 64; ++j) {
      const double jd = static_cast<double>(j);
      const double v_next = -ct * v_term / jd - kt * v_prev / ((jd - 1.0) * jd);
      const double q_next = -ct * q_term / (jd + 1.0) - kt * q_prev / (jd * (jd + 1.0));
      v_prev = v_term;
      v_term = v_next;
      q_prev = q_term;
      q_term = q_next;
      q += q_term;
      v += v_term;
      q_size += std::abs(q_term);
      v_size += std::abs(v_term);
      if (std::abs(q_term) + std::abs(q_prev) <= small * q_size &&
          std::abs(v_term) + std::abs(v_prev) <= small * v_size) {
        break;
      }
    }
    return {q, v};
  }

  flight_state closed_form(double q0, double v0, double tau) const {
    if (separated_) {
      const double a0 = acceleration(q0, v0);
      const double e1 = std::exp(r_slow_ * tau);
      const double e2 = std::exp(r_fast_ * tau);
      const double E1 = r_slow_ == 0.0 ? tau : std::expm1(r_slow_ * tau) / r_slow_;  // ∫ e^{r₁τ}
      const double E2 = std::expm1(r_fast_ * tau) / r_fast_;
      const double d = r_slow_ - r_fast_;
      return {q0 + (v0 * (r_slow_ * E2 - r_fast_ * E1) + a0 * (E1 - E2)) / d,
              (v0 * (r_slow_ * e2 - r_fast_ * e1) + a0 * (e1 - e2)) / d};
    }
    const double x0 = q0 - q_eq_;
    double ec = 0.0;  // e^{−βτ} C(τ)
    double es = 0.0;  // e^{−βτ} S(τ)
    const double e = std::exp(-beta_ * tau);
    if (regime_ == regime::underdamped) {
      ec = e * std::cos(w_ * tau);
      es = e * std::sin(w_ * tau) / w_;
    } else if (regime_ == regime::critical) {
      ec = e;
      es = e * tau;
    } else if (w_ * tau < 20.0) {
      ec = e * std::cosh(w_ * tau);
      es = e * std::sinh(w_ * tau) / w_;
    } else {  // e^{−βτ} cosh sτ would overflow before it underflows: use the two exponentials
      const double slow = std::exp(r_slow_ * tau);
      const double fast = std::exp(r_fast_ * tau);
      ec = 0.5 * (slow + fast);
      es = 0.5 * (slow - fast) / w_;
    }
    const double D = beta_ * v0 + omega0_sq_ * x0;
    return {q_eq_ + (x0 * ec + (v0 + beta_ * x0) * es), v0 * ec - D * es};
  }

  // Undamped closed form: q = q_eq + R cos(ωτ + θ), x₀ = R cos θ, v₀/ω = −R sin θ; the landing
  // phase α ∈ [0, π] has cos α = −q_eq/R, sin α ∝ √(R² − q_eq²) = √(q₀(q₀ − 2q_eq) + (v₀/ω)²).
  double undamped_root(double q0, double v0) const {
    constexpr double pi = 3.14159265358979323846;
    const double b = v0 / w_;
    const double disc = q0 * (q0 - 2.0 * q_eq_) + b * b;
    if (!(disc > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    double phase = std::atan2(std::sqrt(disc), -q_eq_) - std::atan2(-b, q0 - q_eq_);
    if (phase <= 0.0) phase += 2.0 * pi;
    return phase / w_;
  }

  // q(lo) ≥ 0 > q(hi), q monotone on [lo, hi].
  double refine(double q0, double v0, double lo, double hi) const {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double tau = std::numeric_limits<double>::quiet_NaN();
    if (regime_ == regime::underdamped && c_ == 0.0) tau = undamped_root(q0, v0);
    if (!(tau > lo && tau < hi)) {
      const flight_state s = at(q0, v0, lo);
      tau = lo + ballistic_landing(s.q, s.v, acceleration(s.q, s.v));
    }
    if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
    double step = hi - lo;
    double step_before = step;
    for (int iteration = 0; iteration < 200; ++iteration) {
      const flight_state s = at(q0, v0, tau);
      if (s.q == 0.0) return tau;
      (s.q > 0.0 ? lo : hi) = tau;
      double next = tau - s.q / s.v;
      if (std::abs(next - tau) <= 2.0 * eps * tau) return next;
      // Newton only while it stays inside the bracket and converges (steps halve at least
      // every other iteration); else bisection.
      if (next > lo && next < hi && std::abs(next - tau) < 0.5 * std::abs(step_before)) {
        step_before = step;
        step = next - tau;
      } else {
        next = 0.5 * (lo + hi);
        step_before = step;
        step = next - lo;
      }
      if (hi - lo <= 4.0 * eps * hi) return next;
      tau = next;
    }
    return tau;
  }

  double m_;
  double c_;
  double k_;
  double f_;
  double beta_;             // c / 2m
  double rate_;             // Λ = c/m + √(k/m): the series is used for Λτ ≤ 1/2
  double omega0_sq_ = 0.0;  // k / m
  double q_eq_ = 0.0;       // f / k (k > 0)
  double w_ = 0.0;          // ω (underdamped), s (overdamped)
  double r_slow_ = 0.0;     // r₁ = s − β (overdamped)
  double r_fast_ = 0.0;     // r₂ = −(β + s) (overdamped)
  bool separated_ = false;  // overdamped with s ≥ β/2: the (Φ, Ψ) form
  regime regime_ = regime::ballistic;
};

}  // namespace detail

/// Exact solution of the impacting linear oscillator on [0, T] (Acary 2012, Example 2, eq. (11)):
///
///     m v̇ + c v + k q = f + λ,   q̇ = v,   0 ≤ q ⊥ λ ≥ 0,   v⁺ = −ρ v⁻ at an impact,
///
/// computed event by event. Each flight is the closed-form solution of the linear ODE (see
/// detail::free_motion for the cases: c = k = 0, k = 0 < c, under-, critically, overdamped); its
/// landing is the first downward root of q (closed form for c = 0, otherwise bracketed between
/// the turning points of q and refined to machine precision); the impact law gives the next
/// flight's speed −ρ v⁻. A flight that never comes back runs to T. Impact times are summed with
/// a compensated sum.
///
/// Accumulation (f < 0, ρ < 1): the flights from the wall shrink geometrically. They are followed
/// one by one until a flight is shorter than `negligible_flight`·max(t, τ₁) (τ₁ the first
/// flight's duration, t the flight's start); that impact is the last one listed. For such a small
/// speed V the flight is a ball's with acceleration f/m (duration 2mV/|f|, the next speed ρV),
/// so the remaining flights sum to the geometric tail τ/(1 − ρ), τ the first unlisted flight,
/// which gives the accumulation time (in closed form, from the first flight off the wall, when
/// c = k = 0). From the last listed impact on the state is reported at rest, q = v = 0 and
/// λ = −f: that neglects, before the accumulation time, motion of duration ≤ τ/(1 − ρ), height
/// ≤ |f| τ²/(8m) and speed ≤ |f| τ/(2m), with τ < 1e-15·max(t, τ₁); the last listed impact is
/// therefore reported plastic (v⁺ = 0, instead of a post-impact speed ≤ ρ|f|τ/(2m)). With
/// ρ = 1 such a vanishing bouncing is treated as rest too, with no accumulation time.
///
/// Persistent contact: the mass at rest on the wall stays there when f ≤ 0, with λ = −f (k q = 0
/// there); with f > 0 it leaves. With f = 0 the impacts never accumulate (the flights from the
/// wall last the same time whatever the speed).
///
/// Accuracy: impact times, q and v to a few units of round-off relative to the motion's scale
/// (|q₀|, |v₀|/√(k/m), |f|/k); q may dip below 0 by that much next to a landing (the ballistic
/// case c = k = 0 keeps q ≥ 0 exactly). Cost: O(number of impacts) to build (about
/// log(1e-15)/log ρ impacts before an accumulation), O(log(number of impacts)) per evaluation
/// (binary search over the flights).
///
/// Memory: every flight is kept (56 bytes an impact). Impacts that never accumulate (ρ = 1, no
/// load, the oscillator's rebounds) number about T / (a flight's duration): the constructor
/// stops with an error past `max_impacts` impacts on [0, T] (10⁶ by default, about 60 MB)
/// instead of filling the memory.
class linear_oscillator_exact {
 public:
  /// Ratio of the shortest flight listed to max(t, τ₁) (see the class comment).
  static constexpr double negligible_flight = 1e-15;
  /// Default bound on the impacts listed on [0, T] (see **Memory**).
  static constexpr std::size_t default_max_impacts = 1000000;

  /// Computes the solution on [0, T].
  /// @throws nsts::invalid_argument naming the parameter unless m > 0, c ≥ 0, k ≥ 0, ρ ∈ [0, 1],
  ///         q₀ ≥ 0, T > 0, all finite (f and v₀ finite); naming the derived quantity and the
  ///         parameters when one the closed forms use overflows (k/m, c/m, f/m, f/k, the
  ///         discriminant (c² − 4mk)/(4m²), the initial acceleration and energy: e.g. m = 1e-300,
  ///         k = 1e300 gives k/m = inf) or a positive c/m or k/m underflows to 0; naming T when
  ///         the solution has more than `max_impacts` impacts on [0, T].
  linear_oscillator_exact(const linear_oscillator_parameters& parameters, double T,
                          std::size_t max_impacts = default_max_impacts)
      : parameters_(validated(parameters, T)),
        T_(T),
        t_slack_(1e-12 * std::max(1.0, T)),
        max_impacts_(max_impacts),
        motion_(parameters.m, parameters.c, parameters.k, parameters.f) {
    simulate();
  }

  /// Position q(t), continuous. Every query takes t ∈ [0, T] (times past T by up to
  /// 1e-12·max(1, T), a time grid's rounding, continue the last flight).
  /// @throws nsts::invalid_argument for t outside that range.
  double q(double t) const { return evaluate(segment_from(checked(t)), t).q; }

  /// Velocity just before t, v(t⁻) (v₀ at t = 0); differs from v_plus only at an impact.
  double v_minus(double t) const {
    if (checked(t) == 0.0) return parameters_.v0;
    const auto j = static_cast<std::size_t>(std::lower_bound(starts_.begin(), starts_.end(), t) -
                                            starts_.begin());
    if (j < starts_.size() && starts_[j] == t) return segments_[j - 1].v_land;
    return evaluate(j - 1, t).v;
  }

  /// Velocity just after t, v(t⁺) (right-continuous).
  double v_plus(double t) const { return evaluate(segment_from(checked(t)), t).v; }

  /// Contact force density λ(t): −f while at rest on the wall (persistent contact), 0 in flight.
  /// The impulses of the impacts, −(1 + ρ) m v⁻, are not included.
  double multiplier(double t) const {
    return segments_[segment_from(checked(t))].rest ? 0.0 - parameters_.f : 0.0;
  }

  /// Impact times in [0, T] in increasing order (0 first when q₀ = 0 and v₀ < 0).
  const std::vector<double>& impact_times() const { return impacts_; }

  /// Time at which the impacts accumulate, +∞ when they do not before T (ρ = 0, ρ = 1, f ≥ 0, or
  /// an accumulation later than T; it may exceed T by the neglected tail, < 1e-15·T/(1 − ρ)).
  double accumulation_time() const { return accumulation_; }

  /// Time from which the state is reported at rest on the wall (+∞ if never on [0, T]): 0 when
  /// starting at rest, the impact for ρ = 0, the last listed impact before an accumulation.
  double rest_time() const { return rest_time_; }

  /// The horizon T.
  double time_horizon() const { return T_; }

  /// The parameters the solution was built from.
  const linear_oscillator_parameters& parameters() const { return parameters_; }

 private:
  // A flight from (q0, v0) lasting `duration` and landing with v_land (duration = +∞ for the
  // last one), or rest on the wall.
  struct segment {
    double q0;
    double v0;
    double duration;
    double v_land;
    bool rest;
  };

  static linear_oscillator_parameters validated(const linear_oscillator_parameters& p, double T) {
    using nsts::detail::require;
    nsts::detail::require_positive("m", p.m);
    require(p.c >= 0.0 && std::isfinite(p.c), "c", p.c, "must be finite and >= 0");
    require(p.k >= 0.0 && std::isfinite(p.k), "k", p.k, "must be finite and >= 0");
    require(std::isfinite(p.f), "f", p.f, "must be finite");
    nsts::detail::require_in_range("rho", p.rho, 0.0, 1.0);
    require(p.q0 >= 0.0 && std::isfinite(p.q0), "q0", p.q0, "must be finite and >= 0");
    require(std::isfinite(p.v0), "v0", p.v0, "must be finite");
    nsts::detail::require_positive("T", T);
    // The quantities the closed forms are built from (free_motion, landing): an overflow would
    // surface as a NaN in q(t) far from its cause, so each is checked here, by name.
    const std::string given = " (m = " + nsts::detail::format_value(p.m) +
                              ", c = " + nsts::detail::format_value(p.c) +
                              ", k = " + nsts::detail::format_value(p.k) +
                              ", f = " + nsts::detail::format_value(p.f) +
                              ", q0 = " + nsts::detail::format_value(p.q0) +
                              ", v0 = " + nsts::detail::format_value(p.v0) + ")";
    const auto derived = [&given](const char* name, double value, const char* what) {
      if (!std::isfinite(value)) {
        require(false, name, value, ("must be finite: " + std::string(what) + " overflows" + given)
                                        .c_str());
      }
    };
    const auto rate = [&given, &derived](const char* name, double coefficient, double value,
                                         const char* what) {
      derived(name, value, what);
      if (coefficient > 0.0 && value == 0.0) {
        require(false, name, value, ("must be > 0: " + std::string(what) + " underflows" + given)
                                        .c_str());
      }
    };
    rate("c/m", p.c, p.c / p.m, "the damping rate c/m");
    rate("k/m", p.k, p.k / p.m, "the natural frequency sqrt(k/m)");
    derived("f/m", p.f / p.m, "the load's acceleration f/m");
    if (p.k > 0.0) derived("f/k", p.f / p.k, "the equilibrium position f/k");
    derived("(c^2 - 4mk)/(4m^2)", (p.c * p.c - 4.0 * p.m * p.k) / (4.0 * p.m * p.m),
            "the discriminant (c^2 - 4mk)/(4m^2)");
    derived("(f - c v0 - k q0)/m", (p.f - p.c * p.v0 - p.k * p.q0) / p.m,
            "the initial acceleration (f - c v0 - k q0)/m");
    derived("v0^2 + (k/m) q0^2 - 2 (f/m) q0",
            p.v0 * p.v0 + (p.k / p.m) * p.q0 * p.q0 - 2.0 * (p.f / p.m) * p.q0,
            "the initial energy per unit mass v0^2 + (k/m) q0^2 - 2 (f/m) q0");
    return p;
  }

  // The event loop: one flight (or the final rest) per iteration, from the post-impact state.
  void simulate() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const double rho = parameters_.rho;
    const double f = parameters_.f;
    double q = parameters_.q0;
    double v = parameters_.v0;
    if (q == 0.0 && v < 0.0) {
      impacts_.push_back(0.0);
      v = -rho * v;
    }
    detail::compensated_sum clock;
    double first_flight = 0.0;
    double self_similar_accumulation = inf;
    const auto later = [&clock](double dt) {
      detail::compensated_sum sum = clock;
      sum.add(dt);
      return sum.value();
    };
    for (;;) {
      const double now = std::min(clock.value(), T_);  // a flight lasts ≤ T − t, up to rounding
      if (q == 0.0 && v == 0.0 && f <= 0.0) {
        rest_from(now);
        return;
      }
      const double tau = motion_.landing(q, v, T_ - now);
      if (tau == inf) {  // no landing before T: the last flight
        push(now, {q, v, inf, nan, false});
        return;
      }
      if (first_flight == 0.0) first_flight = tau;
      const bool from_wall = q == 0.0;
      if (from_wall && f < 0.0 && tau < negligible_flight * std::max(now, first_flight)) {
        if (rho < 1.0) {
          accumulation_ = self_similar_accumulation < inf ? self_similar_accumulation
                                                          : later(tau / (1.0 - rho));
        }
        rest_from(now);
        return;
      }
      if (from_wall && motion_.ballistic() && f < 0.0 && rho < 1.0 &&
          self_similar_accumulation == inf) {
        self_similar_accumulation = later(tau / (1.0 - rho));
      }
      // A landing velocity is ≤ 0 by construction; a positive value is rounding at a tangency.
      const double v_land = std::min(motion_.at(q, v, tau).v, 0.0);
      clock.add(tau);
      const double end = std::min(clock.value(), T_);
      if (impacts_.size() >= max_impacts_) too_many_impacts(end);
      push(now, {q, v, end - now, v_land, false});
      impacts_.push_back(end);
      q = 0.0;
      v = -rho * v_land;
    }
  }

  [[noreturn]] void too_many_impacts(double t) const {
    throw nsts::invalid_argument(
        "T = " + nsts::detail::format_value(T_) + ": the solution has more than " +
        std::to_string(max_impacts_) + " impacts on [0, T] (impact " +
        std::to_string(max_impacts_ + 1) + " at t = " + nsts::detail::format_value(t) +
        "), more than max_impacts = " + std::to_string(max_impacts_) +
        " (each flight is kept in memory): shorten T");
  }

  void push(double start, const segment& s) {
    starts_.push_back(start);
    segments_.push_back(s);
  }

  void rest_from(double start) {
    rest_time_ = start;
    push(start, {0.0, 0.0, std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::quiet_NaN(), true});
  }

  double checked(double t) const {
    if (!(t >= 0.0 && t <= T_ + t_slack_)) {
      throw nsts::invalid_argument("t = " + nsts::detail::format_value(t) +
                                   ": must lie in [0, T], T = " + nsts::detail::format_value(T_));
    }
    return t;
  }

  // The segment that contains t, the last one starting at or before t.
  std::size_t segment_from(double t) const {
    return static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), t) -
                                    starts_.begin()) -
           1;
  }

  detail::flight_state evaluate(std::size_t i, double t) const {
    const segment& s = segments_[i];
    if (s.rest) return {0.0, 0.0};
    return motion_.at(s.q0, s.v0, t - starts_[i], s.duration);
  }

  linear_oscillator_parameters parameters_;
  double T_;
  double t_slack_;
  std::size_t max_impacts_;
  detail::free_motion motion_;
  std::vector<double> starts_;  // start time of each segment, increasing, starts_[0] = 0
  std::vector<segment> segments_;
  std::vector<double> impacts_;
  double accumulation_ = std::numeric_limits<double>::infinity();
  double rest_time_ = std::numeric_limits<double>::infinity();
};

}  // namespace nsts::scenes
