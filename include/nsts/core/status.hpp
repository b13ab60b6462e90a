#pragma once
/// @file
/// Status codes of one-step integrators and integration loops, and the work counters that travel
/// with every step result.

namespace nsts {

/// Outcome of one step (or of an integration loop: the status of the step that stopped it).
enum class step_status {
  success,               ///< the step was taken and the state advanced
  lcp_failed,            ///< the one-step LCP was not solved to tolerance (state untouched)
  newton_not_converged,  ///< Newton on v_{k+1} hit its iteration cap (state untouched)
  projection_failed,     ///< the position projection did not reach its tolerance (untouched)
  non_finite,            ///< the step produced a NaN or infinity (state untouched)
  step_too_small,        ///< an adaptive step would need h < h_min (state untouched)
  too_many_rejections,   ///< an adaptive step was rejected max_rejections times (untouched)
  event_accumulation,    ///< event-driven: events accumulate (guard of event_driven_parameters)
  ode_solver_failed,     ///< event-driven: the ODE solver (CVODE) stopped with an error
  work_limit_exceeded,   ///< RK–Moreau: the step exceeded its work bound (state untouched)
};

/// Human-readable name of a status ("success", "lcp_failed", …).
constexpr const char* to_string(step_status s) noexcept {
  switch (s) {
    case step_status::success: return "success";
    case step_status::lcp_failed: return "lcp_failed";
    case step_status::newton_not_converged: return "newton_not_converged";
    case step_status::projection_failed: return "projection_failed";
    case step_status::non_finite: return "non_finite";
    case step_status::step_too_small: return "step_too_small";
    case step_status::too_many_rejections: return "too_many_rejections";
    case step_status::event_accumulation: return "event_accumulation";
    case step_status::ode_solver_failed: return "ode_solver_failed";
    case step_status::work_limit_exceeded: return "work_limit_exceeded";
  }
  return "unknown";
}

/// Work done by a step or a run. A force evaluation is one evaluation of the right-hand side of
/// (16) (`force(t, q, v)`, and each column of a finite-difference Jacobian counts as one).
/// The last five counters are the RK–Moreau hybrids' (Algorithm 1; zero for the other steppers),
/// except `rejected_steps`, which adaptive_moreau (the paper's Section 4) also fills.
struct work_counters {
  long force_evaluations = 0;
  long lcp_solves = 0;
  long lcp_iterations = 0;  ///< pivots or sweeps, as the backend counts them
  long newton_iterations = 0;
  long rk_steps = 0;              ///< RK steps integrated (trial, location and accepted ones)
  long rejected_steps = 0;        ///< trial RK steps rejected because they contain an event;
                                  ///< adaptive_moreau: steps rejected by the error test or guard
  long event_location_steps = 0;  ///< RK steps re-integrated to locate events (in rk_steps)
  long critical_windows = 0;      ///< critical windows crossed with a Moreau step
  long moreau_fallbacks = 0;      ///< step remainders crossed by one Moreau step (event cap)

  work_counters& operator+=(const work_counters& o) noexcept {
    force_evaluations += o.force_evaluations;
    lcp_solves += o.lcp_solves;
    lcp_iterations += o.lcp_iterations;
    newton_iterations += o.newton_iterations;
    rk_steps += o.rk_steps;
    rejected_steps += o.rejected_steps;
    event_location_steps += o.event_location_steps;
    critical_windows += o.critical_windows;
    moreau_fallbacks += o.moreau_fallbacks;
    return *this;
  }
};

/// Result of one step of a one-step integrator.
struct step_result {
  // (Member order: no padding. With a hole between members GCC clears the whole object as one
  // block, a `rep stos` of 88 bytes costing ~10 ns — most of a 1-DOF step; without one it
  // stores the fields, or drops them when they are never read.)
  step_status status = step_status::success;
  int active_contacts = 0;  ///< contacts in the step's LCP (predicted gap ḡ ≤ 0)
  work_counters work;
  bool ok() const noexcept { return status == step_status::success; }
};

/// Result of an integration loop (integrate_const, integrate_adaptive, moreau_jean::step_n).
struct integrate_result {
  step_status status = step_status::success;  ///< status of the step that ended the run
  long steps = 0;                             ///< successful steps
  double t = 0.0;                             ///< time reached
  work_counters work;  ///< summed over the successful steps (integrate_adaptive: every attempt)
  /// An observer returned false: the run ended early, at `t`, with status success.
  bool stopped_by_observer = false;
  bool ok() const noexcept { return status == step_status::success; }
};

}  // namespace nsts
