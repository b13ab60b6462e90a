#pragma once
/// @file
/// Event-driven integration on SUNDIALS CVODE (needs the optional CMake component
/// `nsts::sundials`, which defines NSTS_HAS_SUNDIALS=1): smooth phases by BDF with dense Newton,
/// events located by CVODE's root finding, impacts by Newton's law through nsts's LCP backend.

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrate/integrate_const.hpp>
#include <nsts/integrators/detail/active_lcp.hpp>
#include <nsts/integrators/nonsmooth_step.hpp>
#include <nsts/integrators/default_backend.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nsts {

/// Parameters of event_driven, validated at its construction (nsts::invalid_argument naming the
/// parameter and its value).
///
/// Contact rules (ε the machine epsilon, U = Gᵀv, a = GᵀM⁻¹force + (d/dt G)ᵀv the free normal
/// acceleration, W = GᵀM⁻¹G):
///
///     impact       an open contact's gap crosses 0 downwards with U⁻ < −ε_U
///     closing      after an event, a contact of the event (or already closed) with
///                  U⁺ ≤ ε_U (plastic impact, grazing, or rest) that the acceleration-level LCP
///                  0 ≤ W λ + a ⊥ λ ≥ 0 keeps with λ > ε_λ
///     detachment   a closed contact's multiplier crosses 0 downwards; the same LCP then opens
///                  it (λ = 0: its free acceleration separates)
///     ε_U = closing_velocity + 64ε·max(1, |U⁻|),   ε_λ = 64ε·(|a| + Σ|W λ|)/W_αα
///
/// With `closing_velocity` = 0 (the default) only plastic impacts (ρ = 0), grazing and rest
/// close a contact: a finite accumulation of impacts (ρ > 0 under a load) is then bounced
/// through one impact at a time until the accumulation guard stops it.
struct event_driven_parameters {
  /// CVODE's relative tolerance (CVodeSStolerances), finite and > 0.
  double rtol = 1e-8;
  /// CVODE's absolute tolerance on every component of (q, v), finite and > 0.
  double atol = 1e-10;
  /// Largest CVODE step (CVodeSetMaxStep), > 0; +∞ (the default) for none.
  double max_step = std::numeric_limits<double>::infinity();
  /// ≥ 1: CVODE steps allowed between two returns (an output time or an event); more ends the
  /// run with step_status::ode_solver_failed (last_cvode_flag() = CV_TOO_MUCH_WORK).
  long max_steps = 100000;
  /// ≥ 1: events (impacts and contact changes) allowed in one run; one more ends it with
  /// step_status::event_accumulation (a run this long is treated as a likely accumulation).
  long max_events = 100000;
  /// The accumulation guard, ≥ 0 (absolute time): an event closer than this to the previous
  /// one is *short*; `accumulation_events` short events in a row end the run with
  /// step_status::event_accumulation (or, with `rest_heuristic`, close the contacts). 0 turns
  /// the guard off (max_events still bounds the run). For a geometric accumulation whose
  /// intervals shrink by a factor r (the ball: r = ρ), the run then stops at most
  /// min_event_interval·r^accumulation_events·r/(1 − r) before the accumulation time of the
  /// computed impact sequence.
  double min_event_interval = 1e-8;
  /// ≥ 1: short events in a row that trip the guard (see min_event_interval). An event that
  /// changes nothing (a root on a separating contact, no impulse, the same closed set) also
  /// counts as short: CVODE's solution dips through the constraint where the motion is below
  /// its accuracy.
  int accumulation_events = 4;
  /// ≥ 0, in units of `atol`: the resolution guard. An impact after which a contact bounces
  /// off with U⁺ > 0 under a held acceleration a_h < 0 towards the constraint (a + Wλ, λ the
  /// acceleration-level multipliers of the contacts that stay closed: a ball bouncing on one
  /// resting on the ground falls back at −g although its free relative acceleration is 0), with
  /// a ballistic height U⁺²/(2|a_h|) below min_bounce_height·atol, trips the guard at once:
  /// CVODE's local errors are of that size, so the next flight is noise (its numerical gap dips
  /// through 0 early or never comes back above it: a missed landing). For a geometric accumulation
  /// (ball: |a| = |f|, r = ρ) the run therefore stops at most 2U⁺/(|a|(1 − r)), U⁺ ≤
  /// √(2|a|·min_bounce_height·atol), before the accumulation time of the computed impacts.
  /// 0 turns this guard off.
  double min_bounce_height = 10.0;
  /// ≥ 0: the velocity part of the closing threshold ε_U (see the struct comment). A value
  /// > 0 closes low-speed impacts (like Moreau's scheme does); it neglects flights of height
  /// ≤ ε_U²/(2|a|) and, for an accumulation, a duration ≤ 2ε_U/(|a|(1 − ρ)).
  double closing_velocity = 0.0;
  /// The resting-contact heuristic (default off). When the accumulation guard trips, instead of
  /// stopping: the contacts of the event and the closed ones go to the acceleration-level LCP,
  /// those it keeps (λ > ε_λ) close, and the state is projected onto their manifold
  /// (g_I = 0, U_I = 0, kinetic metric); the run goes on. This neglects the rest of the
  /// accumulation (a duration below min_event_interval·r/(1 − r), see above). If the LCP keeps
  /// no contact the run ends with event_accumulation as without the heuristic.
  bool rest_heuristic = false;
  /// > 0: the projection onto the closed contacts' manifold (nonlinear constraints) stops when
  /// ‖g_I‖∞ ≤ projection_tolerance·max(1, ‖q‖∞); linear constraints are projected exactly.
  double projection_tolerance = 1e-14;
  /// ≥ 1: iteration cap of that projection (reaching it is reported as projection_failed).
  int projection_max_iterations = 20;
};

/// Event-driven integration of a mechanical_system with few contacts (dense algebra): the
/// classical alternative to event capturing, after Pfeiffer–Glocker.
///
/// Smooth phases: CVODE (BDF, variable order ≤ 5, dense Newton with CVODE's difference-quotient
/// Jacobian, `rtol`/`atol`) on y = (q, v) with a constant set I of closed contacts, in the
/// index-1 form of the paper's (62)–(64), with the curvature term:
///
///     q̇ = v,   M(q) v̇ = force(t, q, v) + G_I λ_I,   G_Iᵀ v̇ + (d/dt G_I)ᵀ v = 0
///
/// (I empty: the free ODE; λ_I from a Cholesky solve with W_II = G_IᵀM⁻¹G_I, which needs G_I of
/// full column rank — model_operations::acceleration).
///
/// Events: CVODE's root finding (CVodeRootInit, direction −1) on one function per contact, the
/// gap g^α(q) of an open contact and the multiplier λ^α of a closed one. At an event
/// (t*, q, v⁻) — CVODE's root, located to about 100·ε·(|t*| + h) in time, with the state from
/// its dense output:
///
///     impact (some impacting contact): the Newton impact LCP on S = closed ∪ event contacts,
///         0 ≤ U⁺ + ρ∘min(U⁻, 0) ⊥ P ≥ 0,   U⁺ = U⁻ + W P,   W = G_SᵀM⁻¹G_S,
///         v⁺ = v⁻ + M⁻¹ G_S P      (nsts's LCP backend; U⁺ = −ρU⁻ where P > 0)
///     then the closing / detachment rule of event_driven_parameters (acceleration-level LCP on
///     closed ∪ event contacts with U⁺ ≤ ε_U), projection of (q, v) onto g_I = 0, U_I = 0 for
///     the new closed set (model_operations::project), and CVodeReInit at (t*, q, v⁺). After an
///     impact the first CVODE step is capped at a quarter of the shortest bounce's ballistic
///     flight U⁺/(2|a_h|), a_h the held acceleration of event_driven_parameters::
///     min_bounce_height, so that the next landing cannot hide inside one step.
///
/// The state at the start of a run (or whenever `advance_to` receives a state other than the
/// one it returned last) is resolved the same way: contacts with g ≤ 64ε·max(1, ‖q‖∞) are the
/// event's (an approaching one impacts at t₀, a resting one closes).
///
/// Accumulations of impacts (ball, loaded oscillator): each impact is one event, so a finite
/// accumulation needs infinitely many. The guard of event_driven_parameters stops the run with
/// step_status::event_accumulation at the event that trips it (the time reached is the
/// accumulation time up to the guard's tail and CVODE's error), or, with `rest_heuristic`,
/// closes the contact there and carries on.
///
/// Interface: `advance_to(x, t_out)` integrates from the state x (t = x.t) to t_out, crossing
/// every event in between, and returns the state at t_out (CVODE in one-step mode and its dense
/// output: it steps past t_out and interpolates, so output times neither constrain the steps
/// nor cost evaluations); consecutive calls continue one CVODE integration. With a stop time
/// (integrate_event_driven sets T) the steps do not depend on the output times at all; without
/// one, CVODE's first step after an event is bounded by the distance to the next t_out.
/// `set_stop_time(T)` forbids stepping past T (CVodeSetStopTime), for forces undefined beyond.
/// Drive it with integrate_event_driven.
///
/// Work (step_result::work, per call): `force_evaluations` counts every evaluation of
/// force(t, q, v): CVODE's right-hand side calls (CVodeGetNumRhsEvals), those of its
/// difference-quotient Jacobian (CVodeGetNumLinRhsEvals), root functions of closed contacts
/// and the events' own evaluations; `lcp_solves`, `lcp_iterations` the impact and
/// acceleration-level LCPs; `newton_iterations` CVODE's (CVodeGetNumNonlinSolvIters);
/// `rejected_steps` CVODE's error-test failures. `steps()` counts CVODE's steps
/// (CVodeGetNumSteps, summed over re-initializations).
///
/// Failure (reported, never thrown): CVODE's errors map to step_status — convergence or linear
/// solver failures to newton_not_converged, error-test failures and steps below round-off to
/// step_too_small, a right-hand side that cannot be evaluated (W_II not positive definite,
/// NaN) to non_finite, anything else (max_steps reached, …) to ode_solver_failed
/// (`last_cvode_flag()`, `last_message()` keep CVODE's own report); an impact or
/// acceleration-level LCP not solved to lcp_failed; a failed projection to projection_failed;
/// the accumulation guard to event_accumulation. On failure x holds the last consistent state
/// reached (the last output time or event; for event_accumulation the state after the event
/// that tripped the guard). Bad input (parameters, sizes, non-finite state, t_out < x.t) throws
/// nsts::invalid_argument naming it; a failed allocation inside SUNDIALS throws
/// std::runtime_error.
///
/// The stepper owns CVODE's memory and hands CVODE a pointer to itself: it is neither copyable
/// nor movable.
///
/// @tparam Model a mechanical_system (any inertia, force and constraints policies; dense).
/// @tparam Backend an LCP backend (lcp_backend.hpp) for the impact and acceleration-level LCPs;
///   the default follows from the model's contact count.
template <class Model, class Backend = default_lcp_backend_t<Model>>
class event_driven {
  using core_type = nonsmooth_step<Model, Backend>;
  using ops_type = model_operations<Model>;

 public:
  using model_type = Model;
  using backend_type = Backend;
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  using state_type = state<N>;
  using vector_type = vector<N>;
  using contact_vector = vector<M>;
  using contact_mask = Eigen::Array<bool, M, 1>;

  /// Validates `p` (nsts::invalid_argument naming the parameter and its value) and creates the
  /// CVODE solver (std::runtime_error if SUNDIALS cannot allocate it).
  explicit event_driven(Model model, const event_driven_parameters& p = {}, Backend backend = {})
      : core_(std::move(model), std::move(backend)), p_(p) {
    detail::require_positive("rtol", p_.rtol);
    detail::require_positive("atol", p_.atol);
    detail::require(p_.max_step > 0.0, "max_step", p_.max_step, "must be > 0 (+inf for none)");
    detail::require(p_.max_steps >= 1, "max_steps", static_cast<double>(p_.max_steps),
                    "must be >= 1");
    detail::require(p_.max_events >= 1, "max_events", static_cast<double>(p_.max_events),
                    "must be >= 1");
    detail::require(p_.min_event_interval >= 0.0 && std::isfinite(p_.min_event_interval),
                    "min_event_interval", p_.min_event_interval, "must be finite and >= 0");
    detail::require(p_.accumulation_events >= 1, "accumulation_events", p_.accumulation_events,
                    "must be >= 1");
    detail::require(p_.min_bounce_height >= 0.0 && std::isfinite(p_.min_bounce_height),
                    "min_bounce_height", p_.min_bounce_height, "must be finite and >= 0");
    detail::require(p_.closing_velocity >= 0.0 && std::isfinite(p_.closing_velocity),
                    "closing_velocity", p_.closing_velocity, "must be finite and >= 0");
    detail::require_positive("projection_tolerance", p_.projection_tolerance);
    detail::require(p_.projection_max_iterations >= 1, "projection_max_iterations",
                    p_.projection_max_iterations, "must be >= 1");
    const Eigen::Index m = ops().contacts();
    closed_.setConstant(m, false);
    lambda_.setZero(m);
    create_solver();
  }

  event_driven(const event_driven&) = delete;
  event_driven& operator=(const event_driven&) = delete;
  event_driven(event_driven&&) = delete;
  event_driven& operator=(event_driven&&) = delete;
  ~event_driven() { free_solver(); }

  const Model& model() const noexcept { return ops().model(); }
  const event_driven_parameters& parameters() const noexcept { return p_; }

  /// Forbids CVODE to step past `T` from now on (CVodeSetStopTime; re-applied after every
  /// event). T must be finite.
  void set_stop_time(double T) {
    detail::require(std::isfinite(T), "T", T, "must be finite");
    stop_time_ = T;
    has_stop_time_ = true;
    if (initialized_ && T > cur_.t) CVodeSetStopTime(mem_, T);
  }

  /// Integrates from `x` to `t_out ≥ x.t` (see the class comment). On success x is the state at
  /// t_out (x.t = t_out exactly); on failure the last consistent state reached (see the class
  /// comment) and the status says why. `work` holds this call's work.
  step_result advance_to(state_type& x, double t_out) {
    detail::require(std::isfinite(t_out) && t_out >= x.t, "t_out", t_out,
                    ("must be finite and >= x.t = " + detail::format_value(x.t)).c_str());
    const work_counters before = totals();
    step_result out;
    out.status = run_to(x, t_out);
    out.work = difference(totals(), before);
    out.active_contacts = static_cast<int>(closed_.count());
    return out;
  }

  /// CVODE steps since construction (summed over re-initializations).
  long steps() const {
    long n = 0;
    if (initialized_) CVodeGetNumSteps(mem_, &n);
    return steps_base_ + n;
  }
  /// Right-hand side evaluations CVODE reports (CVodeGetNumRhsEvals + CVodeGetNumLinRhsEvals,
  /// summed over re-initializations); work's force_evaluations adds the root functions' and
  /// the events' evaluations to these.
  long cvode_rhs_evaluations() const {
    long a = 0, b = 0;
    if (initialized_) {
      CVodeGetNumRhsEvals(mem_, &a);
      CVodeGetNumLinRhsEvals(mem_, &b);
    }
    return rhs_base_ + a + b;
  }
  /// Events handled since the last reset (impacts, closings, detachments, spurious roots).
  long events() const noexcept { return events_; }
  /// Times of the impacts (events with a non-zero impulse) since the last reset.
  const std::vector<double>& impact_times() const noexcept { return impact_times_; }
  /// Contacts closed at the state returned last.
  const contact_mask& closed_contacts() const noexcept { return closed_; }
  /// Multipliers λ of the closed contacts at the state returned last (0 for open contacts).
  /// At output times between events they are computed here, on the first call for that state
  /// (one acceleration-level solve, not counted in the run's work: output, not integration).
  const contact_vector& multiplier() const {
    if (lambda_stale_) {
      work_counters scratch;
      compute_multiplier(scratch);
      lambda_stale_ = false;
    }
    return lambda_;
  }
  /// CVODE's flag of the last CVode call (CV_SUCCESS, CV_ROOT_RETURN, or its error flag).
  int last_cvode_flag() const noexcept { return last_flag_; }
  /// CVODE's last error or warning message ("" if none).
  const std::string& last_message() const noexcept { return message_; }

 private:
  using vec = typename ops_type::vector_type;
  using cvec = typename ops_type::contact_vector;
  using index_list = typename ops_type::index_list;
  using lsub = typename ops_type::closed_vector;
  using matrix_nm = typename ops_type::matrix_nm;
  static constexpr int max_active = core_type::max_active;
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  // ---- SUNDIALS objects --------------------------------------------------------------------

  void create_solver() {
    const Eigen::Index n = ops().dofs();
    const auto ny = static_cast<sunindextype>(2 * n);
    if (SUNContext_Create(nullptr, &ctx_) != 0) fail_alloc("SUNContext_Create");
    y_ = N_VNew_Serial(ny, ctx_);
    if (y_ == nullptr) fail_alloc("N_VNew_Serial");
    N_VConst(0.0, y_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (mem_ == nullptr) fail_alloc("CVodeCreate");
    CVodeSetErrHandlerFn(mem_, &event_driven::on_error, this);
    if (CVodeInit(mem_, &event_driven::rhs_callback, 0.0, y_) != CV_SUCCESS)
      fail_alloc("CVodeInit");
    CVodeSetUserData(mem_, this);
    CVodeSStolerances(mem_, p_.rtol, p_.atol);
    A_ = SUNDenseMatrix(ny, ny, ctx_);
    if (A_ == nullptr) fail_alloc("SUNDenseMatrix");
    LS_ = SUNLinSol_Dense(y_, A_, ctx_);
    if (LS_ == nullptr) fail_alloc("SUNLinSol_Dense");
    if (CVodeSetLinearSolver(mem_, LS_, A_) != 0) fail_alloc("CVodeSetLinearSolver");
    CVodeSetMaxNumSteps(mem_, p_.max_steps);
    if (std::isfinite(p_.max_step)) CVodeSetMaxStep(mem_, p_.max_step);
    const int m = static_cast<int>(ops().contacts());
    if (m > 0) {
      CVodeRootInit(mem_, m, &event_driven::root_callback);
      CVodeSetNoInactiveRootWarn(mem_);
    }
  }

  [[noreturn]] void fail_alloc(const char* what) {
    free_solver();
    throw std::runtime_error(std::string("nsts::event_driven: SUNDIALS ") + what + " failed");
  }

  void free_solver() noexcept {
    if (mem_ != nullptr) CVodeFree(&mem_);
    if (LS_ != nullptr) SUNLinSolFree(LS_);
    if (A_ != nullptr) SUNMatDestroy(A_);
    if (y_ != nullptr) N_VDestroy(y_);
    if (ctx_ != nullptr) SUNContext_Free(&ctx_);
    mem_ = nullptr;
    LS_ = nullptr;
    A_ = nullptr;
    y_ = nullptr;
    ctx_ = nullptr;
  }

  static void on_error(int code, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<event_driven*>(data);
    self->message_ = std::string(module ? module : "") + "::" + (function ? function : "") + " (" +
                     std::to_string(code) + "): " + (msg ? msg : "");
  }

  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<event_driven*>(data);
    const Eigen::Index n = self->ops().dofs();
    const Eigen::Map<const Eigen::VectorXd> Y(N_VGetArrayPointer(y), 2 * n);
    Eigen::Map<Eigen::VectorXd> D(N_VGetArrayPointer(ydot), 2 * n);
    const vec q = Y.head(n);
    const vec v = Y.tail(n);
    vec a(n);
    lsub lambda;
    if (!self->ops().acceleration(t, q, v, self->closed_idx_, a, lambda, self->own_)) {
      self->rhs_failure_ = step_status::non_finite;
      return -1;
    }
    D.head(n) = v;
    D.tail(n) = a;
    return 0;
  }

  static int root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* data) {
    auto* self = static_cast<event_driven*>(data);
    const Eigen::Index n = self->ops().dofs();
    const Eigen::Map<const Eigen::VectorXd> Y(N_VGetArrayPointer(y), 2 * n);
    const vec q = Y.head(n);
    const cvec g = self->ops().gap(q);
    for (Eigen::Index k = 0; k < g.size(); ++k) gout[k] = g(k);
    if (self->closed_idx_.size() > 0) {
      const vec v = Y.tail(n);
      vec a(n);
      lsub lambda;
      if (!self->ops().acceleration(t, q, v, self->closed_idx_, a, lambda, self->own_)) {
        self->rhs_failure_ = step_status::non_finite;
        return -1;
      }
      for (Eigen::Index k = 0; k < self->closed_idx_.size(); ++k) {
        gout[self->closed_idx_(k)] = lambda(k);
      }
    }
    return 0;
  }

  // ---- work --------------------------------------------------------------------------------

  work_counters totals() const {
    work_counters w = own_;
    long nl = 0, ef = 0;
    if (initialized_) {
      CVodeGetNumNonlinSolvIters(mem_, &nl);
      CVodeGetNumErrTestFails(mem_, &ef);
    }
    w.newton_iterations += newton_base_ + nl;
    w.rejected_steps += errfail_base_ + ef;
    return w;
  }

  static work_counters difference(const work_counters& a, const work_counters& b) {
    work_counters d;
    d.force_evaluations = a.force_evaluations - b.force_evaluations;
    d.lcp_solves = a.lcp_solves - b.lcp_solves;
    d.lcp_iterations = a.lcp_iterations - b.lcp_iterations;
    d.newton_iterations = a.newton_iterations - b.newton_iterations;
    d.rejected_steps = a.rejected_steps - b.rejected_steps;
    return d;
  }

  // Folds CVODE's counters into the bases before CVodeReInit resets them.
  void snapshot() {
    if (!initialized_) return;
    long s = 0, r = 0, l = 0, nl = 0, ef = 0;
    CVodeGetNumSteps(mem_, &s);
    CVodeGetNumRhsEvals(mem_, &r);
    CVodeGetNumLinRhsEvals(mem_, &l);
    CVodeGetNumNonlinSolvIters(mem_, &nl);
    CVodeGetNumErrTestFails(mem_, &ef);
    steps_base_ += s;
    rhs_base_ += r + l;
    newton_base_ += nl;
    errfail_base_ += ef;
  }

  // ---- the run -----------------------------------------------------------------------------

  bool in_sync(const state_type& x) const {
    return initialized_ && x.t == cur_.t && x.q.size() == cur_.q.size() && x.q == cur_.q &&
           x.v == cur_.v;
  }

  step_status run_to(state_type& x, double t_out) {
    if (!in_sync(x)) {
      const Eigen::Index n = ops().dofs();
      detail::require_size("x.q", static_cast<long>(x.q.size()), static_cast<long>(n));
      detail::require_size("x.v", static_cast<long>(x.v.size()), static_cast<long>(n));
      detail::require_finite("x.q", x.q);
      detail::require_finite("x.v", x.v);
      detail::require(std::isfinite(x.t), "x.t", x.t, "must be finite");
      events_ = 0;
      short_events_ = 0;
      pending_root_ = false;
      impact_times_.clear();
      last_event_t_ = -std::numeric_limits<double>::infinity();
      closed_.setConstant(ops().contacts(), false);
      closed_idx_ = ops_type::indices(closed_);
      state_type s = x;
      const cvec g = ops().gap(s.q);
      const double floor_g = roundoff_floor(std::max(1.0, s.q.template lpNorm<Eigen::Infinity>()));
      contact_mask touching = (g.array() <= floor_g);
      const step_status st = resolve(s, touching, false);
      if (st != step_status::success) return st;
      x = s;
    }
    // CVODE runs in one-step mode; an output time it has stepped past comes from its dense
    // output (CVodeGetDky, no evaluation). CV_NORMAL would also interpolate, but it checks the
    // root functions at every output time, and the root function of a closed contact (λ) costs
    // a force evaluation: the ball at rest took 2 per output time. CVODE's own mxstep test
    // counts steps per call, one here: max_steps is counted in this loop instead.
    long steps = 0;
    for (;;) {
      if (pending_root_ && root_state_.t <= t_out) {
        // A root CVODE found beyond an earlier output time: the event comes now.
        pending_root_ = false;
        state_type s = root_state_;
        const step_status st = resolve(s, root_touching_, true);
        x = cur_;
        if (st != step_status::success) return st;
        steps = 0;
        continue;
      }
      if (!needs_reinit_ && t_out <= cvode_t_) {
        const step_status st = interpolate(t_out);
        x = cur_;
        return st;
      }
      if (needs_reinit_ && t_out - cur_.t <= 4.0 * eps * std::max(1.0, std::abs(t_out))) {
        x = cur_;
        x.t = t_out;  // below CVODE's resolution: the state does not change
        if (t_out != cur_.t) cur_.t = t_out;
        return step_status::success;
      }
      if (needs_reinit_) reinit();
      if (steps >= p_.max_steps) {
        last_flag_ = CV_TOO_MUCH_WORK;
        message_ = "nsts::event_driven: at t = " + detail::format_value(cvode_t_) + ", mxstep = " +
                   std::to_string(p_.max_steps) + " CVODE steps taken (max_steps) before t_out = " +
                   detail::format_value(t_out);
        x = cur_;
        return step_status::ode_solver_failed;
      }
      ++steps;
      sunrealtype tret = cur_.t;
      rhs_failure_ = step_status::success;
      // In one-step mode tout only bounds CVODE's first step after a (re)initialization: the
      // stop time, when set, so that the step sequence does not depend on the output grid.
      const double horizon = has_stop_time_ && stop_time_ > t_out ? stop_time_ : t_out;
      const int flag = CVode(mem_, horizon, y_, &tret, CV_ONE_STEP);
      last_flag_ = flag;
      if (flag < 0) {
        x = cur_;
        return map_flag(flag);
      }
      sunrealtype tn = tret;
      CVodeGetCurrentTime(mem_, &tn);
      cvode_t_ = tn;
      if (flag != CV_ROOT_RETURN) continue;  // a step (or the stop time) reached: go on
      const Eigen::Index n = ops().dofs();
      const Eigen::Map<const Eigen::VectorXd> Y(N_VGetArrayPointer(y_), 2 * n);
      state_type s;
      s.t = tret;
      s.q = Y.head(n);
      s.v = Y.tail(n);
      contact_mask touching(ops().contacts());
      {
        std::vector<int> info(static_cast<std::size_t>(ops().contacts()), 0);
        CVodeGetRootInfo(mem_, info.data());
        for (Eigen::Index k = 0; k < touching.size(); ++k) {
          touching(k) = info[static_cast<std::size_t>(k)] != 0;
        }
      }
      if (tret > t_out) {
        // The root lies beyond t_out, inside the step just taken: t_out first.
        pending_root_ = true;
        root_state_ = s;
        root_touching_ = touching;
        const step_status st = interpolate(t_out);
        x = cur_;
        return st;
      }
      const step_status st = resolve(s, touching, true);
      x = cur_;
      if (st != step_status::success) return st;
      steps = 0;  // an event is a return too (max_steps counts between two)
    }
  }

  // cur_ ← CVODE's dense output at t (inside its last step), x.t = t exactly.
  step_status interpolate(double t) {
    const int flag = CVodeGetDky(mem_, t, 0, y_);
    if (flag != CV_SUCCESS) {
      last_flag_ = flag;
      return step_status::ode_solver_failed;
    }
    const Eigen::Index n = ops().dofs();
    const Eigen::Map<const Eigen::VectorXd> Y(N_VGetArrayPointer(y_), 2 * n);
    cur_.t = t;
    cur_.q = Y.head(n);
    cur_.v = Y.tail(n);
    lambda_stale_ = true;  // computed on request (multiplier()), not at every output time
    return step_status::success;
  }

  // Handles an event at s (touching: the contacts whose root function fired, or that touch at
  // a reset): impact LCP, closing/detachment, the guards, projection. On success cur_ = the
  // resolved state and CVODE is re-initialized at it before the next integration.
  step_status resolve(state_type& s, const contact_mask& touching, bool counts_as_event) {
    const Eigen::Index m = ops().contacts();
    cur_ = s;  // the pre-event state is the consistent one if anything below fails
    needs_reinit_ = true;
    initialized_ = true;
    if (m == 0) return step_status::success;
    if (counts_as_event) ++events_;
    const auto& rho = model().impact_law().restitution();
    const matrix_nm G = ops().jacobian(s.q);
    const auto MiG = model().inertia().solve(s.q, G).eval();
    const auto W = (G.transpose() * MiG).eval();
    const cvec U = G.transpose() * s.v;
    cvec eps_u(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      eps_u(k) = p_.closing_velocity + roundoff_floor(std::max(1.0, std::abs(U(k))));
    }
    // Impact: some open contact of the event approaching; the LCP on closed ∪ event contacts.
    const contact_mask impact_set = closed_ || touching;
    bool approaching = false;
    for (Eigen::Index k = 0; k < m; ++k) {
      if (touching(k) && !closed_(k) && U(k) < -eps_u(k)) approaching = true;
    }
    cvec P = cvec::Zero(m);
    bool bounced = false;
    if (approaching) {
      // The impact law alone: the nonsmooth step with h = 0, e = ρ∘min(U⁻, 0).
      cvec e(m);
      for (Eigen::Index k = 0; k < m; ++k) e(k) = rho(k) * std::min(U(k), 0.0);
      state_type after = s;
      step_result r;
      core_.step(s, 0.0, impact_set, e, after, P, r);
      own_ += r.work;
      if (!r.ok()) return r.status;
      if (P.maxCoeff() > 0.0) {
        s.v = after.v;
        impact_times_.push_back(s.t);
        bounced = true;
      }
    }
    const cvec Up = G.transpose() * s.v;
    const vec F = ops().force(s.t, s.q, s.v, own_);
    const cvec a = G.transpose() * model().inertia().solve(s.q, F) + ops().curvature(s.q, s.v);
    contact_mask candidate = closed_;
    for (Eigen::Index k = 0; k < m; ++k) {
      if (impact_set(k) && Up(k) <= eps_u(k)) candidate(k) = true;
    }
    contact_mask closed_new = closed_;
    cvec lambda = cvec::Zero(m);
    step_status st = close_contacts(candidate, W, a, closed_new, lambda);
    if (st != step_status::success) return st;
    // Each contact's relative acceleration with the candidates' multipliers acting: the scale
    // of a bounce. The free one can be 0 where the held one is not: two balls of a column both
    // fall at −g, but the upper one accelerates at −g towards the lower once the ground holds
    // that. A bounce judged by the free 0 escaped the resolution guard and the first-step cap,
    // and its flight, far below CVODE's accuracy, ended in a missed root.
    const cvec a_held = a + W * lambda;
    // The guards (see event_driven_parameters).
    if (counts_as_event) {
      bool trip = events_ > p_.max_events;
      for (Eigen::Index k = 0; k < m; ++k) {
        if (!bounced || closed_new(k) || !impact_set(k) || !(Up(k) > 0.0) ||
            !(a_held(k) < 0.0)) {
          continue;
        }
        if (Up(k) * Up(k) / (-2.0 * a_held(k)) < p_.min_bounce_height * p_.atol) trip = true;
      }
      const bool changed = bounced || (closed_new != closed_).any();
      const bool is_short =
          !changed || (p_.min_event_interval > 0.0 && s.t - last_event_t_ < p_.min_event_interval);
      short_events_ = is_short ? short_events_ + 1 : 0;
      last_event_t_ = s.t;
      if (short_events_ >= p_.accumulation_events) trip = true;
      if (trip) {
        bool rescued = false;
        if (p_.rest_heuristic && events_ <= p_.max_events) {
          contact_mask closed_heur = closed_new;
          cvec lambda_heur = cvec::Zero(m);
          st = close_contacts(closed_new || impact_set, W, a, closed_heur, lambda_heur);
          if (st != step_status::success) return st;
          if ((closed_heur && !closed_new).any()) {
            closed_new = closed_heur;
            rescued = true;
            short_events_ = 0;
          }
        }
        if (!rescued) {
          st = commit(s, closed_new, bounced, Up, a_held);
          return st != step_status::success ? st : step_status::event_accumulation;
        }
      }
    }
    return commit(s, closed_new, bounced, Up, a_held);
  }

  // Acceleration-level LCP 0 ≤ W λ + a ⊥ λ ≥ 0 on `candidate`: closed = the candidates it
  // keeps with λ > ε_λ; z = its λ (0 off the candidates).
  template <class MatW, class MaskC>
  step_status close_contacts(const MaskC& candidate, const MatW& W, const cvec& a,
                             contact_mask& closed, cvec& z) {
    const Eigen::Index m = ops().contacts();
    closed.setConstant(m, false);
    z.setZero(m);
    const contact_mask cand = candidate;
    if (!cand.any()) return step_status::success;
    cvec scale(m);
    if (!core_.closing_lcp(W, a, cand, z, scale, own_)) return step_status::lcp_failed;
    core_.keep_closing(cand, z, scale, W, closed);
    return step_status::success;
  }

  // Installs the resolved state: projection onto the closed set, the first-step cap after a
  // bounce (a quarter of the shortest ballistic flight U⁺/(2|a|), a the held acceleration),
  // and the multipliers.
  step_status commit(state_type& s, const contact_mask& closed, bool bounced, const cvec& Up,
                     const cvec& a) {
    const index_list idx = ops_type::indices(closed);
    const step_status st =
        ops().project(s.q, s.v, idx, p_.projection_tolerance, p_.projection_max_iterations);
    if (st != step_status::success) return st;
    closed_ = closed;
    closed_idx_ = idx;
    first_step_ = 0.0;
    if (bounced) {
      for (Eigen::Index k = 0; k < a.size(); ++k) {
        if (closed_(k) || !(Up(k) > 0.0) || !(a(k) < 0.0)) continue;
        const double quarter = 0.5 * Up(k) / -a(k);
        if (first_step_ == 0.0 || quarter < first_step_) first_step_ = quarter;
      }
    }
    cur_ = s;
    update_multiplier();
    needs_reinit_ = true;
    return step_status::success;
  }

  void update_multiplier() {
    compute_multiplier(own_);
    lambda_stale_ = false;
  }

  void compute_multiplier(work_counters& work) const {
    lambda_.setZero(ops().contacts());
    if (closed_idx_.size() == 0) return;
    vec a(ops().dofs());
    lsub l;
    if (!ops().acceleration(cur_.t, cur_.q, cur_.v, closed_idx_, a, l, work)) return;
    for (Eigen::Index k = 0; k < closed_idx_.size(); ++k) lambda_(closed_idx_(k)) = l(k);
  }

  void reinit() {
    snapshot();
    const Eigen::Index n = ops().dofs();
    Eigen::Map<Eigen::VectorXd> Y(N_VGetArrayPointer(y_), 2 * n);
    Y.head(n) = cur_.q;
    Y.tail(n) = cur_.v;
    CVodeReInit(mem_, cur_.t, y_);
    cvode_t_ = cur_.t;
    CVodeSetInitStep(mem_, first_step_);
    if (has_stop_time_ && stop_time_ > cur_.t) CVodeSetStopTime(mem_, stop_time_);
    if (ops().contacts() > 0) {
      std::vector<int> dir(static_cast<std::size_t>(ops().contacts()), -1);
      CVodeSetRootDirection(mem_, dir.data());
    }
    needs_reinit_ = false;
  }

  step_status map_flag(int flag) const {
    switch (flag) {
      case CV_RHSFUNC_FAIL:
      case CV_FIRST_RHSFUNC_ERR:
      case CV_REPTD_RHSFUNC_ERR:
      case CV_UNREC_RHSFUNC_ERR:
      case CV_RTFUNC_FAIL:
        return rhs_failure_ != step_status::success ? rhs_failure_ : step_status::non_finite;
      case CV_CONV_FAILURE:
      case CV_LSETUP_FAIL:
      case CV_LSOLVE_FAIL:
      case CV_NLS_FAIL:
      case CV_NLS_SETUP_FAIL: return step_status::newton_not_converged;
      case CV_ERR_FAILURE:
      case CV_TOO_MUCH_ACC:
      case CV_TOO_CLOSE: return step_status::step_too_small;
      default: return step_status::ode_solver_failed;
    }
  }

  const ops_type& ops() const noexcept { return core_.ops(); }

  core_type core_;  // the impacts and the closing LCPs; its ops() the model's operations
  event_driven_parameters p_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;

  state_type cur_;
  bool initialized_ = false;
  bool needs_reinit_ = true;
  double cvode_t_ = 0.0;        // CVODE's internal time (the end of its last step)
  bool pending_root_ = false;   // a root beyond the last output time, not yet resolved
  state_type root_state_;
  contact_mask root_touching_;
  double first_step_ = 0.0;
  bool has_stop_time_ = false;
  double stop_time_ = 0.0;
  contact_mask closed_;
  index_list closed_idx_;
  mutable contact_vector lambda_;
  mutable bool lambda_stale_ = false;
  step_status rhs_failure_ = step_status::success;
  int last_flag_ = CV_SUCCESS;
  std::string message_;

  long events_ = 0;
  int short_events_ = 0;
  double last_event_t_ = -std::numeric_limits<double>::infinity();
  std::vector<double> impact_times_;

  work_counters own_;
  long steps_base_ = 0, rhs_base_ = 0, newton_base_ = 0, errfail_base_ = 0;
};

/// Integrates from `x.t` to `T` with an event-driven stepper (event_driven), reporting on a
/// uniform output grid: `observer(x)` is called at t₀ and at t_k = t₀ + k·h_out (by
/// multiplication; the last output is T exactly, as in integrate_const), each state from
/// CVODE's dense output (the events in between are crossed, not observed). CVODE's steps are
/// independent of h_out. The stepper's stop time is set to T. An observer returning false ends
/// the run there (`stopped_by_observer`, status success; see integrate_const).
///
/// Returns the status of the call that stopped the run (x then holds the last consistent state
/// and `res.t` its time: for event_accumulation, the event that tripped the guard), `steps` =
/// CVODE's steps, `work` the summed work.
/// Throws nsts::invalid_argument for h_out ≤ 0 or T < t₀ (naming them), or an output grid of
/// more than max_constant_steps points (constant_step_count), before any step.
template <class Stepper, class State, class Observer = null_observer>
integrate_result integrate_event_driven(Stepper& stepper, State& x, double T, double h_out,
                                        Observer&& observer = {}) {
  const double t0 = x.t;
  const long n = constant_step_count(t0, T, h_out, "h_out");
  integrate_result res;
  res.t = t0;
  stepper.set_stop_time(T);
  const long steps0 = stepper.steps();
  if (!detail::observe(observer, static_cast<const State&>(x))) {
    res.stopped_by_observer = true;
    return res;
  }
  for (long k = 0; k < n; ++k) {
    const double t_next = k + 1 == n ? T : t0 + static_cast<double>(k + 1) * h_out;
    const step_result r = stepper.advance_to(x, t_next);
    res.work += r.work;
    if (!r.ok()) {
      res.status = r.status;
      res.t = x.t;
      break;
    }
    res.t = x.t;
    if (!detail::observe(observer, static_cast<const State&>(x))) {
      res.stopped_by_observer = true;
      break;
    }
  }
  res.steps = stepper.steps() - steps0;
  return res;
}

}  // namespace nsts
