#pragma once
/// @file
/// Algorithm 1 of Acary (2012) — event capturing with critical windows — shared by rk_moreau
/// (fully implicit stages) and half_explicit_rk_moreau (explicit stages). The vectors of a step
/// come from a work_storage: kept with run-time sizes, sized at construction for every
/// closed-set size (reserve), so that no step allocates; locals with compile-time sizes.

#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrators/model_operations.hpp>
#include <nsts/integrators/rk_moreau_parameters.hpp>
#include <nsts/integrators/nonsmooth_step.hpp>
#include <nsts/integrators/detail/rk_stages.hpp>
#include <nsts/integrators/detail/work_storage.hpp>
#include <utility>

namespace nsts {

namespace detail {

/// First root in (0, T) of the cubic Hermite interpolant of values p0 ≥ 0, p1 < 0 and slopes
/// d0, d1 at 0 and T (no model evaluation: the initial guess of the event location).
inline double hermite_root(double p0, double d0, double p1, double d1, double T) {
  const auto value = [&](double s) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * d0 + (-2 * s3 + 3 * s2) * p1 +
           (s3 - s2) * T * d1;
  };
  constexpr int n = 32;
  double a = 0.0;
  for (int i = 1; i <= n; ++i) {
    double b = static_cast<double>(i) / n;
    if (value(b) < 0.0) {
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b);
        (value(m) < 0.0 ? b : a) = m;
      }
      return T * 0.5 * (a + b);
    }
    a = b;
  }
  return T * p0 / (p0 - p1);
}

}  // namespace detail

/// The event-capturing part of Algorithm 1, the public base of rk_moreau_hybrid (rk_moreau,
/// half_explicit_rk_moreau: the scheme, parameters and failures are documented there). A step:
/// the closing rule on the start state; RK steps on the closed set, each checked for events
/// (an open contact's gap, a closed one's multiplier crossing its level); an event located by
/// secant re-integrations to within a window and crossed by one nonsmooth_step; the closing
/// rule again after each window. The RK step itself is the derived class's
/// `integrate_stages` (one virtual call per RK step), so this class is instantiated once per
/// model and backend, not once per tableau.
template <class Model, class Backend>
class rk_event_stepper {
 public:
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  using model_type = Model;
  using backend_type = Backend;
  using state_type = state<N>;
  using vector_type = vector<N>;
  using contact_vector = vector<M>;
  /// Per-contact flags (closed contacts).
  using contact_mask = Eigen::Array<bool, M, 1>;

  rk_event_stepper(Model model, const rk_moreau_parameters& p, Backend backend, int order,
                   bool needs_start_acceleration)
      : core_(std::move(model), std::move(backend), window_step(p)),
        p_(p),
        order_(order),
        needs_start_acceleration_(needs_start_acceleration) {
    const Eigen::Index m = ops().contacts();
    closed_.setConstant(m, false);
    multiplier_.setZero(m);
    lambda_scale_.setZero(m);
    impulse_.setZero(m);
    if constexpr (!ops_type::fixed_sizes) reserve();
  }

  const Model& model() const noexcept { return ops().model(); }
  const rk_moreau_parameters& parameters() const noexcept { return p_; }
  /// Closed contacts at the end of the last successful step.
  const contact_mask& closed_contacts() const noexcept { return closed_; }
  /// Multipliers λ of the closed contacts at the end of the last successful step (the
  /// acceleration-level problem on the closed set; zero on open contacts).
  const contact_vector& multiplier() const noexcept { return multiplier_; }
  /// Sum of the impulses P of the critical windows of the last successful step.
  const contact_vector& impulse() const noexcept { return impulse_; }
  /// The last critical window crossed (any step).
  rk_window last_window() const noexcept { return last_window_; }

  /// Advances `x` by `h` (x.t += h on success; x, and the stepper's contact set, untouched on
  /// failure). Throws nsts::invalid_argument on h ≤ 0, sizes, a non-finite state.
  step_result step(state_type& x, double h) {
    check_input(x, h);
    step_result r;
    work_counters& w = r.work;
    const double t_end = x.t + h;
    const double wbase = window_base(h);
    auto&& cur = ws_.get(&workspace::cur);
    auto&& I = ws_.get(&workspace::I);
    auto&& lam = ws_.get(&workspace::lam);
    auto&& lam_scale = ws_.get(&workspace::lam_scale);
    auto&& impulse = ws_.get(&workspace::impulse);
    auto&& g = ws_.get(&workspace::g);
    auto&& U = ws_.get(&workspace::U);
    auto&& level = ws_.get(&workspace::level);
    auto&& lam_eps = ws_.get(&workspace::lam_eps);
    auto&& E = ws_.get(&workspace::E);
    auto&& xa = ws_.get(&workspace::xa);
    auto&& xb = ws_.get(&workspace::xb);
    auto&& P = ws_.get(&workspace::P);
    auto&& phi = ws_.get(&workspace::phi);
    auto&& forced = ws_.get(&workspace::forced);
    cur = x;
    if (set_valid_ && cur.q.size() == last_q_.size() && cur.q == last_q_ && cur.v == last_v_ &&
        std::abs(cur.t - last_t_) <= roundoff_floor(std::max(1.0, std::abs(cur.t)))) {
      I = closed_;
      lam = multiplier_;
      lam_scale = lambda_scale_;
    } else {
      r.status = classify(cur, width(wbase, cur.t), I, lam, lam_scale, w);
      if (!r.ok()) return r;
    }
    impulse.setZero(ops().contacts());
    rk_window last = last_window_;
    int windows = 0;
    for (;;) {
      const double tau = t_end - cur.t;
      if (!(tau > 0.0)) break;
      if (w.force_evaluations > p_.max_force_evaluations_per_step) {
        r.status = step_status::work_limit_exceeded;
        return r;
      }
      const double wk = width(wbase, cur.t);
      const Eigen::Index n_closed = I.count();
      auto&& idx = sized_.get(&sized_workspace::idx, n_closed);
      ops_type::indices(I, idx);
      ops().gap(cur.q, g);
      ops().local_velocity(cur.q, cur.v, U);
      level = g.cwiseMin(0.0);
      lam_eps = roundoff_floor(1.0) * lam_scale;
      E = (!I) && (g.array() <= 0.0) && (U.array() < 0.0);
      double t_b = 0.0;
      if (E.any()) {
        // An open contact on or below its level and approaching: the event is now.
        xa = cur;
        t_b = cur.t + std::min(wk, tau);
      } else {
        auto&& out = sized_.get(&sized_workspace::out, n_closed);
        r.status = integrate(cur, idx, I, tau, out, w);
        if (!r.ok()) return r;
        event_values(out, idx, level, lam_eps, phi);
        if (!(phi.array() < 0.0).any()) {
          cur.t = t_end;
          cur.q = out.q;
          cur.v = out.v;
          lam.setZero();
          for (Eigen::Index k = 0; k < idx.size(); ++k) lam(idx(k)) = out.end.lambda(k);
          if constexpr (!Model::constraints_type::is_linear) {
            r.status = ops().project(cur.q, cur.v, idx, p_.projection_tolerance,
                                   p_.projection_max_iterations);
            if (!r.ok()) return r;
          }
          if (out.has_end_acceleration) remember(cur, I, out.end);
          break;
        }
        ++w.rejected_steps;
        double tau_lo = 0.0, tau_hi = tau;
        r.status = locate(cur, idx, I, level, lam, lam_eps, out, phi, wk, xa, tau_lo, tau_hi, E, w);
        if (!r.ok()) return r;
        t_b = cur.t + tau_hi;
      }
      const double wmin = width(0.0, cur.t);
      if (t_end - t_b < wmin) t_b = t_end;
      if (!(t_b - xa.t > 0.0)) t_b = std::min(t_end, xa.t + wmin);
      forced = I || E;
      r.status = window(xa, t_b, forced, xb, P, w);
      if (!r.ok()) return r;
      impulse += P;
      last = rk_window{xa.t, t_b};
      cur = xb;
      r.status = classify(cur, width(wbase, cur.t), I, lam, lam_scale, w);
      if (!r.ok()) return r;
      if (++windows >= p_.max_windows_per_step && cur.t < t_end) {
        // Event cap: the rest of the step in one Moreau step (order 1 there), reported.
        r.status = window(cur, t_end, I, xb, P, w);
        if (!r.ok()) return r;
        --w.critical_windows;
        ++w.moreau_fallbacks;
        impulse += P;
        cur = xb;
        r.status = classify(cur, width(wbase, cur.t), I, lam, lam_scale, w);
        if (!r.ok()) return r;
        break;
      }
    }
    cur.t = t_end;
    x = cur;
    closed_ = I;
    multiplier_ = lam;
    lambda_scale_ = lam_scale;
    impulse_ = impulse;
    last_window_ = last;
    last_q_ = x.q;
    last_v_ = x.v;
    last_t_ = x.t;
    set_valid_ = true;
    r.active_contacts = static_cast<int>(I.count());
    return r;
  }

  /// Forgets the contact set, multipliers, impulses, last window and cached accelerations the
  /// stepper carries between steps (rk_moreau_hybrid::reset also the stage solver's cached
  /// iteration matrix).
  void reset() {
    set_valid_ = false;
    closed_.setConstant(ops().contacts(), false);
    multiplier_.setZero(ops().contacts());
    lambda_scale_.setZero(ops().contacts());
    impulse_.setZero(ops().contacts());
    last_window_ = rk_window{};
    for (cache_entry& e : cache_) e.valid = false;
    next_entry_ = 0;
  }

  virtual ~rk_event_stepper() = default;
  rk_event_stepper(const rk_event_stepper&) = default;
  rk_event_stepper(rk_event_stepper&&) noexcept = default;
  rk_event_stepper& operator=(const rk_event_stepper&) = default;
  rk_event_stepper& operator=(rk_event_stepper&&) noexcept = default;

 protected:
  using ops_type = model_operations<Model>;
  using vec = typename ops_type::vector_type;
  using lsub = typename ops_type::closed_vector;
  using index_list = typename ops_type::index_list;
  using acceleration_type = detail::rk_acceleration<ops_type>;

  /// One RK step of length τ from x on the closed contacts `idx` (`key` as a mask); `start` is
  /// the acceleration at x when the stage solver asked for it.
  virtual step_status integrate_stages(const ops_type& ops, const rk_moreau_parameters& p,
                                       const state_type& x, const index_list& idx,
                                       const contact_mask& key, double tau,
                                       const acceleration_type* start,
                                       detail::rk_step_output<ops_type>& out, work_counters& w) = 0;

 private:
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  struct probe {
    double tau = 0.0;
    vec q, v;
    contact_vector phi;
    bool triggered = false;
  };

  struct cache_entry {
    bool valid = false;
    double t = 0.0;
    vec q, v;
    contact_mask key;
    detail::per_size<acceleration_type, ops_type::fixed_sizes> acc;  // for key's count of contacts
  };

  /// The objects of a step (step), of an event's location (locate, run_probe) and of a window
  /// (window); nothing in them carries over from one step to the next.
  struct workspace {
    state_type cur, xa, xb;                  // the sub-step's start, a window's ends
    contact_mask I, E, forced, active;       // closed set, events, a window's contacts
    contact_vector lam, lam_scale, lam_eps;  // closed multipliers, their round-off
    contact_vector impulse, P;               // the step's and a window's impulses
    contact_vector g, U, level, phi;         // gaps, normal velocities, event values
    contact_vector pred, Ua, U0, U1;         // a window's prediction, the location's U
    probe lo, hi, prev, trial;               // the location's bracket and secant
  };
  /// The closing rule's (classify): gaps, normal velocities, the force, the free normal
  /// accelerations, the scales, the candidates, M⁻¹G, W and the LCP's multipliers.
  struct closing_workspace {
    contact_vector g, U, a, scale, z;
    vector_type F, MiF;
    contact_mask candidate;
    matrix<N, M> MiG;
    matrix<M, M> W;
  };
  /// Those sized by the closed set: its indices, the trial step and a location probe (their
  /// end multipliers).
  struct sized_workspace {
    index_list idx;
    detail::rk_step_output<ops_type> out, probe_out;
  };

  // Run-time sizes: a step's vectors at their sizes, and those of each closed-set size
  // k = 0 … m (O(m·(n + m)) entries), so that later steps find them sized.
  void reserve() {
    const Eigen::Index n = ops().dofs();
    const Eigen::Index m = ops().contacts();
    const auto size_acceleration = [n](Eigen::Index k, acceleration_type& a) {
      a.a.resize(n);
      a.lambda.resize(k);
    };
    const auto size_output = [&](Eigen::Index k, detail::rk_step_output<ops_type>& o) {
      o.q.resize(n);
      o.v.resize(n);
      size_acceleration(k, o.end);
    };
    workspace& s = ws_.kept();
    for (state_type* x : {&s.cur, &s.xa, &s.xb}) {
      x->q.resize(n);
      x->v.resize(n);
    }
    for (contact_mask* x : {&s.I, &s.E, &s.forced, &s.active}) x->resize(m);
    for (contact_vector* x : {&s.lam, &s.lam_scale, &s.lam_eps, &s.impulse, &s.P, &s.g, &s.U,
                              &s.level, &s.phi, &s.pred, &s.Ua, &s.U0, &s.U1}) {
      x->resize(m);
    }
    closing_workspace& c = closing_ws_.kept();
    for (contact_vector* x : {&c.g, &c.U, &c.a, &c.scale, &c.z}) x->resize(m);
    c.F.resize(n);
    c.MiF.resize(n);
    c.candidate.resize(m);
    c.MiG.resize(n, m);
    c.W.resize(m, m);
    for (probe* p : {&s.lo, &s.hi, &s.prev, &s.trial}) {
      p->q.resize(n);
      p->v.resize(n);
      p->phi.resize(m);
    }
    sized_.reserve(m, [&](Eigen::Index k, sized_workspace& z) {
      z.idx.resize(k);
      size_output(k, z.out);
      size_output(k, z.probe_out);
    });
    for (cache_entry& e : cache_) {
      e.q.resize(n);
      e.v.resize(n);
      e.key.resize(m);
      e.acc.reserve(m, size_acceleration);
    }
    last_q_.resize(n);
    last_v_.resize(n);
  }

  // The settings of the windows' Moreau step, from p once p is validated (so that a bad value
  // is reported under its name in rk_moreau_parameters).
  static nonsmooth_step_parameters window_step(const rk_moreau_parameters& p) {
    detail::validate(p);
    return {p.window_theta, p.newton_tolerance, p.newton_max_iterations};
  }

  void check_input(const state_type& x, double h) const {
    detail::require_positive("h", h);
    detail::require_size("q", x.q.size(), ops().dofs());
    detail::require_size("v", x.v.size(), ops().dofs());
    detail::require_finite("q", x.q);
    detail::require_finite("v", x.v);
    detail::require(std::isfinite(x.t), "t", x.t, "must be finite");
  }

  // min(C h^(p+1), h), the window width's h-dependent part: a pow per step was a fifth of a
  // 1-DOF RK step, so it is kept for the last h. Capped at h (rk_moreau_parameters::C): a
  // window never reaches past its step (the event is located inside the rest of the step,
  // and crossed by a Moreau step over that rest at most), and the closing rule's tolerances,
  // which scale with the window, stay those of a window the step holds (C = 1e20 made them
  // so wide that the ball, 1 above the ground, was closed onto it at t = 0).
  double window_base(double h) {
    if (!(h == wbase_h_)) {
      wbase_ = std::min(p_.C * std::pow(h, order_ + 1), h);
      wbase_h_ = h;
    }
    return wbase_;
  }

  double width(double wbase, double t) const {
    return std::max(wbase, p_.window_min_factor * eps * std::max(1.0, std::abs(t)));
  }

  // The acceleration at (t, q, v) on the closed set `key` (two-entry cache: a step's start and
  // end).
  step_status acceleration_at(double t, const vec& q, const vec& v, const index_list& idx,
                              const contact_mask& key, const acceleration_type*& out,
                              work_counters& w) {
    for (auto& e : cache_) {
      if (e.valid && e.t == t && e.q == q && e.v == v && (e.key == key).all()) {
        out = &e.acc(idx.size());
        return step_status::success;
      }
    }
    cache_entry& e = cache_[next_entry_];
    next_entry_ = 1 - next_entry_;
    e.valid = false;
    acceleration_type& acc = e.acc(idx.size());
    if (!ops().acceleration(t, q, v, idx, acc.a, acc.lambda, w)) {
      return step_status::lcp_failed;
    }
    e.valid = true;
    e.t = t;
    e.q = q;
    e.v = v;
    e.key = key;
    out = &acc;
    return step_status::success;
  }

  void remember(const state_type& x, const contact_mask& key, const acceleration_type& acc) {
    cache_entry& e = cache_[next_entry_];
    next_entry_ = 1 - next_entry_;
    e.valid = true;
    e.t = x.t;
    e.q = x.q;
    e.v = x.v;
    e.key = key;
    e.acc(key.count()) = acc;
  }

  // One RK step of length τ from x on the closed set; with closed contacts, the end
  // multipliers are always produced (the detachment check needs them).
  step_status integrate(const state_type& x, const index_list& idx, const contact_mask& key,
                        double tau, detail::rk_step_output<ops_type>& out, work_counters& w) {
    const acceleration_type* start = nullptr;
    if (needs_start_acceleration_) {
      const step_status st = acceleration_at(x.t, x.q, x.v, idx, key, start, w);
      if (st != step_status::success) return st;
    }
    ++w.rk_steps;
    const step_status st = integrate_stages(ops(), p_, x, idx, key, tau, start, out, w);
    if (st != step_status::success) return st;
    if (idx.size() > 0 && !out.has_end_acceleration) {
      const acceleration_type* acc = nullptr;
      const step_status se = acceleration_at(x.t + tau, out.q, out.v, idx, key, acc, w);
      if (se != step_status::success) return se;
      out.end = *acc;
      out.has_end_acceleration = true;
    } else if (idx.size() == 0) {
      out.end.lambda.resize(0);
    }
    return step_status::success;
  }

  // Event functions: g − level for open contacts (level = min(0, g at the sub-step's start),
  // so a contact that just bounced with a slightly negative gap starts at 0), λ + ε_λ for
  // closed ones. An event is a negative value.
  void event_values(const detail::rk_step_output<ops_type>& out, const index_list& idx,
                    const contact_vector& level, const contact_vector& lam_eps,
                    contact_vector& phi) const {
    ops().gap(out.q, phi);
    phi -= level;
    for (Eigen::Index k = 0; k < idx.size(); ++k) {
      phi(idx(k)) = out.end.lambda(k) + lam_eps(idx(k));
    }
  }

  step_status run_probe(const state_type& x0, const index_list& idx, const contact_mask& key,
                        const contact_vector& level, const contact_vector& lam_eps, double tau,
                        probe& p, work_counters& w) {
    auto&& out = sized_.get(&sized_workspace::probe_out, idx.size());
    const step_status st = integrate(x0, idx, key, tau, out, w);
    ++w.event_location_steps;
    if (st != step_status::success) return st;
    p.tau = tau;
    p.q = out.q;
    p.v = out.v;
    event_values(out, idx, level, lam_eps, p.phi);
    p.triggered = (p.phi.array() < 0.0).any();
    return step_status::success;
  }

  // Locates the first event of the trial step [0, τ] inside a bracket [lo, hi] of width ≤ wk:
  // lo is an RK step with no event (its state starts the window), hi one with an event.
  // Initial guess: the root of the cubic Hermite interpolant of the gap (q and v at both ends)
  // or the linear interpolant of λ; then secant steps on the tracked event function (the one
  // with the earliest estimate) until two successive estimates agree to 0.1 wk; then the
  // bracket is closed around the estimate with probes at ∓0.45 wk. Bisection whenever four
  // probes did not halve the bracket.
  step_status locate(const state_type& x0, const index_list& idx, const contact_mask& key,
                     const contact_vector& level, const contact_vector& lam0,
                     const contact_vector& lam_eps, const detail::rk_step_output<ops_type>& trial,
                     const contact_vector& phi_end, double wk, state_type& xa, double& tau_lo,
                     double& tau_hi, contact_mask& E, work_counters& w) {
    const Eigen::Index m = ops().contacts();
    auto&& lo = ws_.get(&workspace::lo);
    auto&& hi = ws_.get(&workspace::hi);
    auto&& prev = ws_.get(&workspace::prev);
    auto&& p = ws_.get(&workspace::trial);
    auto&& U0 = ws_.get(&workspace::U0);
    auto&& U1 = ws_.get(&workspace::U1);
    lo.tau = 0.0;
    lo.q = x0.q;
    lo.v = x0.v;
    ops().gap(x0.q, lo.phi);
    lo.phi -= level;
    for (Eigen::Index k = 0; k < idx.size(); ++k) lo.phi(idx(k)) = lam0(idx(k)) + lam_eps(idx(k));
    lo.phi = lo.phi.cwiseMax(0.0);
    lo.triggered = false;
    hi.tau = tau_hi;
    hi.q = trial.q;
    hi.v = trial.v;
    hi.phi = phi_end;
    hi.triggered = true;
    ops().local_velocity(x0.q, x0.v, U0);
    ops().local_velocity(trial.q, trial.v, U1);
    Eigen::Index tracked = -1;
    double r = std::numeric_limits<double>::infinity();
    for (Eigen::Index a = 0; a < m; ++a) {
      if (!(phi_end(a) < 0.0)) continue;
      const double est = key(a) ? hi.tau * lo.phi(a) / (lo.phi(a) - phi_end(a))
                                : detail::hermite_root(lo.phi(a), U0(a), phi_end(a), U1(a), hi.tau);
      if (est < r || tracked < 0) {
        r = est;
        tracked = a;
      }
    }
    prev = hi;
    bool trusted = false;
    double width_mark = hi.tau - lo.tau;
    int since_mark = 0;
    for (int probes = 0; hi.tau - lo.tau > wk && probes < p_.max_location_steps; ++probes) {
      if (w.force_evaluations > p_.max_force_evaluations_per_step) {
        return step_status::work_limit_exceeded;
      }
      const double span = hi.tau - lo.tau;
      bool bisect = false;
      if (since_mark >= 4) {
        bisect = span > 0.5 * width_mark;
        width_mark = span;
        since_mark = 0;
      }
      double x = 0.0;
      if (bisect || !std::isfinite(r)) {
        x = lo.tau + 0.5 * span;
      } else if (trusted) {
        x = r - lo.tau > 0.5 * wk ? r - 0.45 * wk : r + 0.45 * wk;
      } else {
        const double mu = std::min(0.05 * wk, 0.25 * span);
        x = std::clamp(r, lo.tau + mu, hi.tau - mu);
      }
      if (!(x > lo.tau && x < hi.tau)) x = lo.tau + 0.5 * span;
      const step_status st = run_probe(x0, idx, key, level, lam_eps, x, p, w);
      if (st != step_status::success) return st;
      ++since_mark;
      (p.triggered ? hi : lo) = p;
      if (!(hi.phi(tracked) < 0.0)) {
        // Another contact triggered first: track the earliest one crossing in [lo, hi].
        double best = std::numeric_limits<double>::infinity();
        for (Eigen::Index a = 0; a < m; ++a) {
          if (!(hi.phi(a) < 0.0)) continue;
          const double est = falsi(lo, hi, a);
          if (est < best) {
            best = est;
            tracked = a;
          }
        }
        prev = p.triggered ? lo : hi;
      }
      double r_new = secant(p, prev, tracked);
      if (!(r_new > lo.tau && r_new < hi.tau)) r_new = falsi(lo, hi, tracked);
      trusted = std::abs(r_new - r) <= 0.1 * wk;
      r = r_new;
      prev = p;
    }
    xa.t = x0.t + lo.tau;
    xa.q = lo.q;
    xa.v = lo.v;
    tau_lo = lo.tau;
    tau_hi = hi.tau;
    E = hi.phi.array() < 0.0;
    return step_status::success;
  }

  static double secant(const probe& a, const probe& b, Eigen::Index k) {
    const double d = a.phi(k) - b.phi(k);
    if (!(d != 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return a.tau - a.phi(k) * (a.tau - b.tau) / d;
  }

  static double falsi(const probe& lo, const probe& hi, Eigen::Index k) {
    const double d = lo.phi(k) - hi.phi(k);
    if (!(d > 0.0)) return lo.tau + 0.5 * (hi.tau - lo.tau);
    return lo.tau + (hi.tau - lo.tau) * (lo.phi(k) / d);
  }

  // The closing rule (see rk_moreau_parameters): sets `closed`, the multipliers `lambda` of the
  // closed contacts (zero elsewhere) and their round-off scale, and projects `x` onto
  // `g_I = 0, U_I = 0`. `w` is the critical window length.
  step_status classify(state_type& x, double w, contact_mask& closed, contact_vector& lambda,
                       contact_vector& lambda_scale, work_counters& work) {
    const ops_type& ops = this->ops();
    const Eigen::Index m = ops.contacts();
    closed.setConstant(m, false);
    lambda.setZero(m);
    lambda_scale.setZero(m);
    auto&& g = closing_ws_.get(&closing_workspace::g);
    auto&& U = closing_ws_.get(&closing_workspace::U);
    auto&& F = closing_ws_.get(&closing_workspace::F);
    auto&& a = closing_ws_.get(&closing_workspace::a);
    ops.gap(x.q, g);
    const auto& G = ops.jacobian(x.q);
    U.noalias() = G.transpose() * x.v;
    ops.force(x.t, x.q, x.v, F, work);
    auto&& MiF = closing_ws_.get(&closing_workspace::MiF);
    MiF = ops.model().inertia().solve(x.q, F);
    a.noalias() = G.transpose() * MiF;
    if constexpr (!Model::constraints_type::is_linear) a += ops.curvature(x.q, x.v);
    const double floor_u = roundoff_floor(std::max(1.0, x.v.template lpNorm<Eigen::Infinity>()));
    const double floor_g = roundoff_floor(std::max(1.0, x.q.template lpNorm<Eigen::Infinity>()));
    // The rule on contact k with the acceleration scale s (see rk_moreau_parameters).
    const auto closable = [&](Eigen::Index k, double s) {
      const double u = std::abs(U(k));
      const double eps_u =
          std::max(p_.closing_velocity_factor * w * s, std::sqrt(2.0 * s * floor_g)) + floor_u;
      const double eps_g = p_.closing_gap_factor * w * (w * s + u) + floor_g;
      return g(k) <= eps_g && u <= eps_u;
    };
    auto&& scale = closing_ws_.get(&closing_workspace::scale);
    auto&& candidate = closing_ws_.get(&closing_workspace::candidate);
    scale = a.cwiseAbs();
    candidate.resize(m);
    for (Eigen::Index k = 0; k < m; ++k) candidate(k) = closable(k, scale(k));
    if (!candidate.any()) return step_status::success;
    auto&& MiG = closing_ws_.get(&closing_workspace::MiG);
    auto&& W = closing_ws_.get(&closing_workspace::W);
    auto&& z = closing_ws_.get(&closing_workspace::z);
    MiG = ops.model().inertia().solve(x.q, G);
    W.noalias() = G.transpose() * MiG;
    z.setZero(m);
    // The candidates' multipliers act on the other contacts too (a ball resting on a resting
    // ball has no free relative acceleration, only the one the lower contact's force gives it):
    // each LCP raises the scales, which may admit more candidates; the set only grows, so at
    // most m solves.
    for (;;) {
      if (!core_.closing_lcp(W, a, candidate, z, scale, work)) return step_status::lcp_failed;
      bool grown = false;
      for (Eigen::Index k = 0; k < m; ++k) {
        if (!candidate(k) && closable(k, scale(k))) candidate(k) = grown = true;
      }
      if (!grown) break;
    }
    core_.keep_closing(candidate, z, scale, W, closed);
    for (Eigen::Index k = 0; k < m; ++k) {
      if (!closed(k)) continue;
      lambda(k) = z(k);
      lambda_scale(k) = scale(k) / W(k, k);
    }
    auto&& idx = sized_.get(&sized_workspace::idx, closed.count());
    ops_type::indices(closed, idx);
    return ops.project(x.q, x.v, idx, p_.projection_tolerance, p_.projection_max_iterations);
  }

  // The Moreau step across [xa.t, t_b]: θ = window_theta, active = the forced set ∪ the
  // contacts the γ = 1 prediction g + h̄U ≤ 0 activates.
  step_status window(const state_type& xa, double t_b, const contact_mask& forced, state_type& xb,
                     contact_vector& P, work_counters& w) {
    const double hbar = t_b - xa.t;
    auto&& pred = ws_.get(&workspace::pred);
    auto&& Ua = ws_.get(&workspace::Ua);
    auto&& active = ws_.get(&workspace::active);
    ops().gap(xa.q, pred);
    ops().local_velocity(xa.q, xa.v, Ua);
    pred += hbar * Ua;
    active = forced || (pred.array() <= 0.0);
    ++w.critical_windows;
    P.setZero(ops().contacts());  // (no warm start: a window's impulses are its own)
    Ua = core_.model().impact_law().restitution().cwiseProduct(Ua);  // e = ρ∘U_a
    step_result r;
    core_.step(xa, hbar, active, Ua, xb, P, r);
    w += r.work;
    xb.t = t_b;
    return r.status;
  }

  const ops_type& ops() const noexcept { return core_.ops(); }

  nonsmooth_step<Model, Backend> core_;
  rk_moreau_parameters p_;
  int order_;
  bool needs_start_acceleration_;
  contact_mask closed_;
  contact_vector multiplier_, lambda_scale_, impulse_;
  rk_window last_window_;
  vec last_q_, last_v_;
  double last_t_ = 0.0;
  bool set_valid_ = false;
  cache_entry cache_[2];
  int next_entry_ = 0;
  double wbase_h_ = std::numeric_limits<double>::quiet_NaN(), wbase_ = 0.0;
  detail::work_storage<workspace, ops_type::fixed_sizes> ws_;
  detail::work_storage<closing_workspace, ops_type::fixed_sizes> closing_ws_;
  detail::sized_work_storage<sized_workspace, ops_type::fixed_sizes> sized_;
};

}  // namespace nsts
