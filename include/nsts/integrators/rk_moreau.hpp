#pragma once
/// @file
/// The RK–Moreau hybrid (Acary 2012, Section 5, Algorithm 1) with a fully implicit
/// Runge–Kutta method (Radau IIA, Lobatto IIIA) for the smooth phases.

#include <nsts/integrators/rk_moreau_hybrid.hpp>

namespace nsts {

/// Higher-order event capturing (Algorithm 1): smooth phases by an RK method of order p on the
/// index-1 dynamics with a constant set I of closed contacts (62)–(64),
///
///     M(q) v̇ = force(t, q, v) + G_I λ_I,   q̇ = v,   G_Iᵀ v̇ + (d/dt G_I)ᵀ v = 0,
///     V_i = v + h Σ a_ij V'_j,   Q_i = q + h Σ a_ij V_j,
///     M(Q_i) V'_i = force(t_i, Q_i, V_i) + G_I λ_i,   G_Iᵀ V'_i + (d/dt G_I)ᵀ V_i = 0,
///
/// and every event crossed by one Moreau step over a critical window of length
/// `w = max(C hᵖ⁺¹, window_min_factor·ε·max(1, |t|))`, so that the local error in q stays
/// O(hᵖ⁺¹) through impacts, finite accumulations and detachments (Theorem 1; global order p).
///
/// One step from (t_k, q, v) to t_k + h, closed set I (the closing rule of
/// rk_moreau_parameters, re-evaluated after every window), t ← t_k:
///
///     while t < t_k + h:
///       trial RK step to the end of the step with I constant;
///       events: an open contact's gap below its level (0, or the start gap if that was
///         negative: a contact that just bounced), or a closed contact's multiplier below
///         −ε_λ (detachment; with the set held, λ_I < 0 is exactly when the LCP (63) on I
///         would open a contact);
///       no event: accept;
///       else: locate the first event in a bracket [a, b], b − a ≤ w, a an RK step from t
///         with no event, b one with the event (secant on re-integrated steps from the cubic
///         Hermite guess, bisection safeguard; 1.5–3.5 re-integrations per event measured);
///         Moreau step over [a, b] (θ = window_theta = 1/2, the closed and the event's
///         contacts active, plus those the γ = 1 prediction activates), t ← b;
///         update I (closing rule, LCP (63)), project (q, v) onto g_I = 0, U_I = 0.
///
/// An open contact already on or below its level and approaching (g ≤ 0, U < 0) is an event
/// at t (a window [t, t + w] with no RK step). The stage system is solved by Newton on the
/// stage accelerations and multipliers (rk_implicit_stages: one exact iteration for LTI
/// models; simplified Newton with Jacobian reuse otherwise). The curvature term
/// `(d/dt G)ᵀ v` is included for nonlinear constraints (the policy's `curvature(q, v)` if it
/// has one, else a fourth-order central difference), and after each smooth step the state is
/// projected back onto the closed contacts' manifold (nonlinear constraints only: for linear
/// ones the stages keep g_I and U_I constant exactly).
///
/// Limits: G_I must have full column rank on the closed set (the index-1 solve uses a
/// Cholesky factor of G_IᵀM⁻¹G_I); events are detected from the sign of the event functions
/// at the end of each trial step, so a gap that dips below zero and recovers inside one step
/// is missed (h must resolve the motion between events).
///
/// Failure (Newton not converged, an LCP or the acceleration-level solve failing, a failed
/// projection, a non-finite result) leaves the state and the stepper's contact set as they were
/// and is reported in the step_result. Bad parameters throw nsts::invalid_argument naming them.
/// The work_counters carry force evaluations, LCP solves, Newton iterations, RK steps
/// (`rk_steps`, of which `event_location_steps` re-integrations and `rejected_steps` trial
/// steps with an event) and `critical_windows`; `step_result::active_contacts` is the number
/// of closed contacts at the end of the step. The stepper remembers its closed set between
/// steps (re-derived by the closing rule when the state passed in is not the one it returned).
///
/// Heap: none with compile-time sizes. With run-time sizes the constructor sizes every work
/// vector and matrix for n degrees of freedom and any k ≤ m closed contacts, and no step
/// allocates, the first one included, beyond what the model's policies (user callables
/// returning new vectors, a configuration-dependent inertia's solve) and the LCP backend
/// allocate themselves (lemke_lcp and scalar_lcp: nothing; the former is reserved for m
/// contacts), and beyond the sizes where Eigen's blocked products keep their buffers on the
/// stack (a stage system of size about 1000, a few hundred closed contacts; measured in
/// docs/performance.md). Memory: the stage system's s(n + m) × s(n + m) matrix, factorized in
/// place (the size it has when all m contacts are closed), n × m and m × m matrices, and
/// vectors of O(s·m·(n + m)) entries in all for the closed-set sizes 0 … m.
///
/// @tparam Model a mechanical_system. @tparam Tableau a tableau of tableaux.hpp (any tableau
///   works; the collocation methods radau_iia_3/5, lobatto_iiia_2/4/6 are the intended ones).
/// @tparam Backend an LCP backend for the impact and acceleration-level LCPs (default from the
///   model's contact count).
template <class Model, class Tableau, class Backend = default_lcp_backend_t<Model>>
using rk_moreau = rk_moreau_hybrid<Model, implicit_rk_stages<Tableau>, Backend>;

}  // namespace nsts
