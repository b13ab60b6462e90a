#pragma once
/// @file
/// Adaptive step size for Moreau–Jean (Acary 2012, Section 4, (57)–(61)): Runge's
/// step-doubling estimate of the local error in q, the step-size controller (60), and an
/// optional guard against steps that jump past an impact.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/compiler.hpp>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrators/moreau_jean.hpp>
#include <nsts/integrators/default_backend.hpp>
#include <string>
#include <type_traits>
#include <utility>

namespace nsts {

/// Parameters of adaptive_moreau, validated at its construction (nsts::invalid_argument naming
/// the parameter and its value). Defaults: the paper's controller (α = 1, α_min = 0.5,
/// α_max = 5, p = 0) with the guard on.
struct adaptive_moreau_parameters {
  /// The Moreau–Jean scheme of every sub-step (θ, γ, Newton tolerance and cap; validated by
  /// moreau_jean, whose messages name theta, gamma, …). θ = γ = 1/2 by default.
  moreau_jean_parameters moreau;
  /// Absolute tolerance of (59), finite and > 0, for every coordinate of q unless `atol_i` is
  /// given. Also the guard's threshold on new penetration (a gap is a contact quantity: the
  /// guard always uses this scalar, never `atol_i`).
  double atol = 1e-6;
  /// Relative tolerance of (59), finite and ≥ 0, for every coordinate unless `rtol_i` is given.
  double rtol = 1e-6;
  /// Optional per-coordinate absolute tolerances atol_i (empty: `atol` broadcast); when given,
  /// size = the model's degrees of freedom, every entry finite and > 0.
  Eigen::VectorXd atol_i;
  /// Optional per-coordinate relative tolerances rtol_i (empty: `rtol` broadcast); when given,
  /// size = the model's degrees of freedom, every entry finite and ≥ 0.
  Eigen::VectorXd rtol_i;
  /// Safety factor α of (60), in (0, 1]: ≤ 1 so that a rejected step is always retried with a
  /// smaller h.
  double alpha = 1.0;
  /// Smallest factor α_min of (60), in (0, 1).
  double alpha_min = 0.5;
  /// Largest factor α_max of (60), finite and ≥ 1.
  double alpha_max = 5.0;
  /// Cap on the factor (60) after a rejection, in [α_min, 1]: the retry is h·min(α_reject,
  /// factor). Why: with α = 1 a rejection with err = 1 + ε retries with h/(1 + ε); when err is
  /// affine in h with an offset (a step that inherits a penetration near an accumulation of
  /// impacts) those retries converge to err = 1 from above and never pass (measured on the
  /// bouncing ball at tol = 1e-7: over 1,000 rejections of one step). 1 = (60) unchanged.
  double alpha_reject = 0.9;
  /// Local order p of the estimate in (60) (exponent 1/(p + 1)), ≥ 0. The paper's p = 0 is
  /// Moreau's local order in q across events.
  int order = 0;
  /// When true, a step with no event — no active contact (predicted gap ḡ ≤ 0) in any of its
  /// three sub-steps — uses p = 1 in (60) (the backward-Euler index-2 estimate, the paper's
  /// ref. [2]); steps with an event keep `order`.
  bool p1_without_events = false;
  /// The guarded rule (default): also reject a step whose new penetration exceeds
  /// `atol`, i.e. max over contacts α and over the step's two half-step states s of
  /// max(0, −g^α(q_s)) − max(0, −g^α(q_k)) > atol. Existing penetration is not penalised (that
  /// stalls the run). false: the paper's rule unchanged (error test only).
  bool guard = true;
  /// Smallest step, finite and > 0: a step that would need h < h_min (a retry after a
  /// rejection, or a proposal in integrate_adaptive before the final step) ends with
  /// step_status::step_too_small instead of crawling.
  double h_min = 1e-10;
  /// Largest step, ≥ h_min (+∞ allowed, the default): every trial step and every proposal is
  /// capped at h_max.
  double h_max = std::numeric_limits<double>::infinity();
  /// ≥ 1: rejections allowed in one step; one more ends the step with
  /// step_status::too_many_rejections.
  int max_rejections = 50;
};

/// The controller (60): the factor h_new / h = min(α_max, max(α_min, α (1/err)^{1/(p+1)})),
/// α_max for err = 0 (and for an err so small that the power overflows), α_min for err = +∞.
/// @param err the scaled error (59), ≥ 0. @param p the local order, ≥ 0.
inline double adaptive_step_factor(double err, double p, double alpha, double alpha_min,
                                   double alpha_max) {
  if (err == 0.0) return alpha_max;
  const double raw = alpha * std::pow(1.0 / err, 1.0 / (p + 1.0));
  return std::min(alpha_max, std::max(alpha_min, raw));
}

/// The scaled error (59) in the max-norm:
/// err = max_i |e_i| / (atol_i + rtol_i·max(|q0_i|, |q1_i|)), 0 for empty vectors.
/// Every argument is a vector of the same size; atol_i > 0 keeps the quotient finite.
template <class E, class Q0, class Q1, class A, class R>
double scaled_error(const Eigen::MatrixBase<E>& e, const Eigen::MatrixBase<Q0>& q0,
                    const Eigen::MatrixBase<Q1>& q1, const Eigen::MatrixBase<A>& atol,
                    const Eigen::MatrixBase<R>& rtol) {
  double err = 0.0;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double scale = atol(i) + rtol(i) * std::max(std::abs(q0(i)), std::abs(q1(i)));
    err = std::max(err, std::abs(e(i)) / scale);
  }
  return err;
}

/// Moreau–Jean with automatic step size (the paper's Section 4). From the state
/// `(t_k, q_k, v_k)` and a trial step h, Runge's device (61):
///
///     q₁    = one Moreau–Jean step of h                      (the "full" step)
///     q_{½} = two Moreau–Jean steps of h/2                   (the accepted candidate)
///     e     = q_{½} − q₁
///     err   = max_i |e_i| / (atol_i + rtol_i·max(|q_{k,i}|, |q_{½,i}|))        (59), max-norm
///     accept when err ≤ 1 (and, guarded rule, no new penetration > atol): the state becomes
///       the two-half-step result (t_k + h, q_{½}, v_{½})
///     h_new = h·min(α_max, max(α_min, α (1/err)^{1/(p+1)}))    (60), α_max when err = 0
///
/// A rejected step is retried from the same state with h·min(α_reject, factor (60)) (< h:
/// α ≤ 1, err > 1, α_reject ≤ 1); a guard rejection uses max(err, new penetration / atol) in
/// (60). p = `order` (0, the paper's), or 1 on steps with no event when `p1_without_events` is
/// set. Only q enters the estimate (e_v = O(1) at impacts, Section 4.2 of the paper).
///
/// Why a guard: with θ = 1/2 Moreau–Jean is exact in free flight under a constant
/// force, so e = 0 there and h grows by α_max per step until a step jumps past an impact with
/// every sub-step's prediction ḡ = g + hγU still > 0: no sub-step sees the ground, e = 0, and
/// the step is accepted with a deep penetration (measured on the bouncing ball: 0.41 at
/// tol = 1e-5, and an error that stops shrinking with tol). The guarded rule rejects a step
/// whose new penetration, max(0, −g) at either half-step state minus max(0, −g(q_k)), exceeds
/// atol for some contact; the paper's rule (`guard = false`) is kept to show where it fails
/// (tests/adaptive).
///
/// Interface (the AdaptiveStepper concept of integrate_adaptive): `advance(x, h)` takes ONE
/// accepted step of size `last_step()` ≤ min(h, h_max) (h is a proposal; rejections shrink it)
/// and proposes `next_step()`; `min_step()`, `max_step()` are h_min, h_max. It is not a
/// fixed-step Stepper (integrate_const must not drive it: x.t advances by last_step(), not h).
///
/// Work: `step_result::work` sums every sub-step of every attempt (3 Moreau–Jean steps per
/// attempt: force evaluations, LCP solves, LCP and Newton iterations); `rejected_steps` counts
/// the rejected attempts. `active_contacts` is the larger count of the two accepted half-steps.
///
/// Failure: a sub-step that fails (LCP not solved, Newton not converged, non-finite) ends the
/// step with that status; a retry that would need h < h_min ends it with step_too_small; more
/// than max_rejections rejections with too_many_rejections. In every failure `x` and the
/// stepper's observable state (last_step(), impulse(), …) are as before the call. Bad input
/// (h ≤ 0, sizes, non-finite state) throws nsts::invalid_argument naming it.
///
/// @tparam Model a mechanical_system. @tparam Backend an LCP backend (lcp_backend.hpp); the
///   default follows from the model's contact count.
template <class Model, class Backend = default_lcp_backend_t<Model>>
class adaptive_moreau {
 public:
  using base_type = moreau_jean<Model, Backend>;
  using model_type = Model;
  using backend_type = Backend;
  using state_type = typename base_type::state_type;
  using vector_type = typename base_type::vector_type;
  using contact_vector = typename base_type::contact_vector;
  static constexpr int N = base_type::N;
  static constexpr int M = base_type::M;

  /// Validates `p` (nsts::invalid_argument naming the parameter and its value).
  explicit adaptive_moreau(Model model, const adaptive_moreau_parameters& p = {},
                           Backend backend = {})
      : full_(model, p.moreau, backend),
        half_(std::move(model), p.moreau, std::move(backend)),
        p_(p) {
    const Eigen::Index n = full_.model().dofs();
    detail::require_positive("atol", p_.atol);
    detail::require(p_.rtol >= 0.0 && std::isfinite(p_.rtol), "rtol", p_.rtol,
                    "must be finite and >= 0");
    atol_ = vector_type::Constant(n, p_.atol);
    rtol_ = vector_type::Constant(n, p_.rtol);
    if (p_.atol_i.size() != 0) {
      detail::require_size("atol_i", static_cast<long>(p_.atol_i.size()), static_cast<long>(n));
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string name = "atol_i[" + std::to_string(i) + "]";
        detail::require_positive(name.c_str(), p_.atol_i(i));
      }
      atol_ = p_.atol_i;
    }
    if (p_.rtol_i.size() != 0) {
      detail::require_size("rtol_i", static_cast<long>(p_.rtol_i.size()), static_cast<long>(n));
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string name = "rtol_i[" + std::to_string(i) + "]";
        detail::require(p_.rtol_i(i) >= 0.0 && std::isfinite(p_.rtol_i(i)), name.c_str(),
                        p_.rtol_i(i), "must be finite and >= 0");
      }
      rtol_ = p_.rtol_i;
    }
    detail::require(p_.alpha > 0.0 && p_.alpha <= 1.0, "alpha", p_.alpha,
                    "must lie in (0, 1] (a rejected step must be retried with a smaller h)");
    detail::require(p_.alpha_min > 0.0 && p_.alpha_min < 1.0, "alpha_min", p_.alpha_min,
                    "must lie in (0, 1)");
    detail::require(p_.alpha_max >= 1.0 && std::isfinite(p_.alpha_max), "alpha_max", p_.alpha_max,
                    "must be finite and >= 1");
    detail::require(
        p_.alpha_reject >= p_.alpha_min && p_.alpha_reject <= 1.0, "alpha_reject", p_.alpha_reject,
        ("must lie in [alpha_min = " + detail::format_value(p_.alpha_min) + ", 1]").c_str());
    detail::require(p_.order >= 0, "order", p_.order, "must be >= 0");
    detail::require_positive("h_min", p_.h_min);
    detail::require(p_.h_max >= p_.h_min, "h_max", p_.h_max,
                    ("must be >= h_min = " + detail::format_value(p_.h_min)).c_str());
    detail::require(p_.max_rejections >= 1, "max_rejections", p_.max_rejections, "must be >= 1");
    impulse_.setZero(full_.model().contacts());
  }

  const Model& model() const noexcept { return full_.model(); }
  const adaptive_moreau_parameters& parameters() const noexcept { return p_; }
  /// Smallest step h_min (see adaptive_moreau_parameters::h_min).
  double min_step() const noexcept { return p_.h_min; }
  /// Largest step h_max.
  double max_step() const noexcept { return p_.h_max; }
  /// Size of the last accepted step (NaN before the first).
  double last_step() const noexcept { return last_step_; }
  /// The controller's proposal for the step after the last accepted one (NaN before the first).
  double next_step() const noexcept { return next_step_; }
  /// Scaled error (59) of the last accepted step.
  double last_error() const noexcept { return last_error_; }
  /// Rejections before the last accepted step.
  int last_rejections() const noexcept { return last_rejections_; }
  /// Whether the last accepted step had an event (an active contact in one of its sub-steps).
  bool last_step_had_event() const noexcept { return last_event_; }
  /// Impulse over the last accepted step: the sum of its two half-steps' P.
  const contact_vector& impulse() const noexcept { return impulse_; }
  /// Forgets the last steps (the warm starts of both Moreau–Jean steppers, the last step, its
  /// error and the controller's proposal): the next call is the one a new stepper would make.
  void reset() {
    full_.reset();
    half_.reset();
    impulse_.setZero(full_.model().contacts());
    last_step_ = next_step_ = last_error_ = std::numeric_limits<double>::quiet_NaN();
    last_rejections_ = 0;
    last_event_ = false;
  }

  /// The factor (60) with this stepper's α, α_min, α_max, for a step with or without an event.
  double step_factor(double err, bool event) const noexcept {
    return adaptive_step_factor(err, order_for(event), p_.alpha, p_.alpha_min, p_.alpha_max);
  }

  /// Takes one accepted step from `x`, trying min(h, h_max) first (see the class comment).
  /// On success x = (t_k + last_step(), q_{½}, v_{½}); on failure x is unchanged. With
  /// run-time sizes the new q and v are swapped in from the stepper's workspace (as in
  /// moreau_jean::step): `x.q.data()` and `x.v.data()` change, their sizes do not.
  step_result advance(state_type& x, double h) {
    detail::require_positive("h", h);
    // The attempts' states and gaps: locals for compile-time sizes, the kept workspace for
    // run-time sizes (sized on the first step; no allocation in later steps).
    if constexpr (fixed_sizes) {
      workspace w;
      return advance_with(x, h, w);
    } else {
      return advance_with(x, h, ws_);
    }
  }

 private:
  // One Moreau–Jean sub-step, out of line: moreau_jean::step is always inlined (for a
  // caller's loop of fixed-size steps), and inlined three times into advance it made the
  // adaptive step slower than three calls (the ball: 88–98 ns per accepted step inlined,
  // 71–84 ns out of line, in alternated runs; docs/performance.md, stop 13).
  NSTS_NOINLINE static step_result sub_step(base_type& stepper, state_type& x, double h) {
    return stepper.step(x, h);
  }

  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  // One attempt's trial states: the full step, the first half-step and the candidate (the
  // second half-step), its impulse, and the gaps the guard compares.
  struct workspace {
    state_type full, mid, end;
    contact_vector impulse, g0, g_mid, g_end;
  };
  struct attempt {
    double err = 0.0;
    double excess = 0.0;  // largest new penetration (guard)
    bool guard_ok = true;
    bool event = false;
    int active_contacts = 0;
  };

  step_result advance_with(state_type& x, double h, workspace& w) {
    step_result out;
    double ht = std::min(h, p_.h_max);
    const double t0 = x.t;
    for (int rejections = 0;; ++rejections) {
      attempt a;
      if (!try_step(x, ht, w, a, out)) {
        out.work.rejected_steps += rejections;
        return out;
      }
      const bool accepted = a.err <= 1.0 && a.guard_ok;
      if (accepted) {
        out.work.rejected_steps += rejections;
        out.active_contacts = a.active_contacts;
        x.t = t0 + ht;
        detail::commit(x.q, w.end.q);  // run-time sizes: buffers swapped, not copied
        detail::commit(x.v, w.end.v);
        detail::commit(impulse_, w.impulse);
        last_step_ = ht;
        last_error_ = a.err;
        last_rejections_ = rejections;
        last_event_ = a.event;
        next_step_ = std::min(p_.h_max, ht * step_factor(a.err, a.event));
        return out;
      }
      const double err_eff = a.guard_ok ? a.err : std::max(a.err, a.excess / p_.atol);
      const double h_new = ht * std::min(p_.alpha_reject, step_factor(err_eff, a.event));
      const bool exhausted = rejections + 1 > p_.max_rejections;
      if (exhausted || !(h_new >= p_.h_min)) {
        out.work.rejected_steps += rejections + 1;
        out.status = exhausted ? step_status::too_many_rejections : step_status::step_too_small;
        return out;
      }
      ht = h_new;
    }
  }

  double order_for(bool event) const noexcept {
    return p_.p1_without_events && !event ? 1.0 : static_cast<double>(p_.order);
  }

  // One attempt of size h: the full step and the two half-steps, their estimate and guard.
  // false (out.status set) when a sub-step fails; x is never modified.
  bool try_step(const state_type& x, double h, workspace& w, attempt& a, step_result& out) {
    w.full = x;  // into the workspace's storage (same sizes: a copy, no allocation)
    const step_result r1 = sub_step(full_, w.full, h);
    out.work += r1.work;
    if (!r1.ok()) {
      out.status = r1.status;
      return false;
    }
    w.mid = x;
    const step_result r2 = sub_step(half_, w.mid, 0.5 * h);
    out.work += r2.work;
    if (!r2.ok()) {
      out.status = r2.status;
      return false;
    }
    w.impulse = half_.impulse();
    w.end = w.mid;
    const step_result r3 = sub_step(half_, w.end, 0.5 * h);
    out.work += r3.work;
    if (!r3.ok()) {
      out.status = r3.status;
      return false;
    }
    w.impulse += half_.impulse();
    a.event = r1.active_contacts > 0 || r2.active_contacts > 0 || r3.active_contacts > 0;
    a.active_contacts = std::max(r2.active_contacts, r3.active_contacts);
    a.err = scaled_error(w.end.q - w.full.q, x.q, w.end.q, atol_, rtol_);
    if (p_.guard) {
      // New penetration: max over contacts of max(0, −g(q_mid), −g(q_end)) − max(0, −g(q_k)).
      const auto& c = model().constraints();
      detail::gap_into(c, x.q, w.g0);
      detail::gap_into(c, w.mid.q, w.g_mid);
      detail::gap_into(c, w.end.q, w.g_end);
      double excess = w.g0.size() == 0 ? 0.0 : -std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < w.g0.size(); ++i) {
        const double pen0 = std::max(-w.g0(i), 0.0);
        const double pen = std::max(std::max(-w.g_mid(i), 0.0), std::max(-w.g_end(i), 0.0));
        excess = std::max(excess, pen - pen0);
      }
      a.excess = excess;
      a.guard_ok = a.excess <= p_.atol;
    }
    return true;
  }

  base_type full_;  // steps of h; a second instance for h/2 keeps each one's LTI cache (M̂, W)
  base_type half_;  // valid for its own step size while h does not change
  adaptive_moreau_parameters p_;
  vector_type atol_, rtol_;
  contact_vector impulse_;
  double last_step_ = std::numeric_limits<double>::quiet_NaN();
  double next_step_ = std::numeric_limits<double>::quiet_NaN();
  double last_error_ = std::numeric_limits<double>::quiet_NaN();
  int last_rejections_ = 0;
  bool last_event_ = false;
  std::conditional_t<fixed_sizes, char, workspace> ws_{};  // run-time sizes (see advance())
};

}  // namespace nsts
