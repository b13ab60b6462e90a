#pragma once
/// @file
/// Moreau–Jean with position projection (the paper's (19)).

#include <limits>
#include <utility>
#include <nsts/integrators/moreau_jean.hpp>

namespace nsts {

/// Parameters of the position projection.
struct projection_parameters {
  /// Accepted constraint violation after the projection: every g^α(q_{k+1}) ≥ −tolerance.
  double tolerance = 1e-12;
  /// Cap on the linearized projections (nonlinear g), and on active-set enlargements.
  int max_iterations = 50;
};

/// Moreau–Jean step followed by a projection of the positions onto the admissible set:
///
///     q_{k+1} = q̃_{k+1} + M⁻¹ G(q̃_{k+1}) τ,   0 ≤ g(q_{k+1}) ⊥ τ ≥ 0
///
/// with `q̃_{k+1}` the Moreau–Jean result. The paper writes `G τ` (identity metric); nsts uses
/// the kinetic metric `M⁻¹` (so the correction is the mass-weighted closest admissible point
/// for linear g). τ has no physical meaning and `v` is not touched. For linear g with constant M
/// this is one LCP `0 ≤ g(q̃) + W₀τ ⊥ τ ≥ 0`, `W₀ = HᵀM⁻¹H` computed once, on the violated
/// contacts (enlarged if the correction violates another); for nonlinear g the linearized LCP
/// `0 ≤ g(q) + G(q)ᵀM(q)⁻¹G(q)Δτ ⊥ Δτ ≥ 0` is iterated until `g ≥ −tolerance`.
/// The scheme has no convergence proof and can be unstable with large h on large scenes.
/// Failure to reach the tolerance is reported as projection_failed, the state left unchanged; an
/// overflow (of the corrected q, or of the projection LCP's data) as non_finite.
template <class Model, class Backend = default_lcp_backend_t<Model>>
class moreau_jean_projected {
 public:
  using base_type = moreau_jean<Model, Backend>;
  using state_type = typename base_type::state_type;
  using vector_type = typename base_type::vector_type;
  using contact_vector = typename base_type::contact_vector;
  static constexpr int N = base_type::N;
  static constexpr int M = base_type::M;

  explicit moreau_jean_projected(Model model, moreau_jean_parameters p = {},
                                 projection_parameters pp = {}, Backend backend = {})
      : base_(std::move(model), p, backend), pp_(pp), backend_(std::move(backend)) {
    detail::require_positive("projection tolerance", pp_.tolerance);
    detail::require(pp_.max_iterations >= 1, "projection max_iterations", pp_.max_iterations,
                    "must be >= 1");
    tau_.setZero(base_.model().contacts());
    if constexpr (constant_metric) {
      const auto& sys = base_.model();
      const vector_type q0 = vector_type::Zero(sys.dofs());
      MinvG_ = sys.inertia().solve(q0, sys.constraints().jacobian());
      W0_ = sys.constraints().jacobian().transpose() * MinvG_;
    }
    // Run-time sizes: the projection's work storage for all m contacts active at once, now
    // (as moreau_jean's, see its **Memory**), so that with a constant metric and a backend
    // with `reserve` no step after the first allocates.
    if constexpr (!fixed_sizes) {
      const Eigen::Index m = base_.model().contacts();
      ws_.g.resize(m);
      ws_.dtau.resize(m);
      ws_.tau.resize(m);
      ws_.active.resize(m);
      detail::reserve_active_lcp(backend_, ws_.lcp, m);
    }
  }

  const Model& model() const noexcept { return base_.model(); }
  const moreau_jean_parameters& parameters() const noexcept { return base_.parameters(); }
  const contact_vector& impulse() const noexcept { return base_.impulse(); }
  /// Projection multipliers τ of the last step.
  const contact_vector& projection_multiplier() const noexcept { return tau_; }
  /// As moreau_jean::reset: the next step is the one a new stepper would take.
  void reset() {
    base_.reset();
    tau_.setZero(base_.model().contacts());
  }

  /// Advances `x` by one step (x untouched on failure). With run-time sizes, as for
  /// moreau_jean, the new q and v are swapped in from a workspace (`x.q.data()` changes).
  step_result step(state_type& x, double h) {
    if constexpr (fixed_sizes) {
      workspace w;
      return step_with(x, h, w);
    } else {
      return step_with(x, h, ws_);
    }
  }

 private:
  // Constant M and G: W₀ = GᵀM⁻¹G and M⁻¹G are constants of the run, computed once.
  static constexpr bool constant_metric =
      Model::inertia_type::is_constant && Model::constraints_type::is_linear;
  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  static constexpr int max_active = base_type::max_active;

  /// The trial state, the multipliers and the projection's work vectors (locals for
  /// compile-time sizes; a member, sized on the first step, for run-time sizes).
  struct workspace {
    state_type trial;
    contact_vector tau, g, dtau;
    Eigen::Array<bool, M, 1> active;
    detail::active_lcp_workspace<max_active> lcp;
  };

  step_result step_with(state_type& x, double h, workspace& w) {
    w.trial.t = x.t;
    w.trial.q = x.q;
    w.trial.v = x.v;
    step_result r = base_.step(w.trial, h);
    if (!r.ok()) return r;
    w.tau.setZero(tau_.size());
    r.status = project(w.trial.q, w, r.work);
    if (!r.ok()) return r;  // base_ keeps its impulse memory, but the state is untouched
    detail::commit(tau_, w.tau);
    x.t = w.trial.t;
    detail::commit(x.q, w.trial.q);
    detail::commit(x.v, w.trial.v);
    return r;
  }

  // Projects q (success, projection_failed, or non_finite when the correction overflowed q or
  // the projection LCP's data: then it is not the projection that failed).
  step_status project(vector_type& q, workspace& w, work_counters& work) {
    const auto& sys = base_.model();
    const auto& cons = sys.constraints();
    for (int it = 0; it < pp_.max_iterations; ++it) {
      detail::gap_into(cons, q, w.g);
      if ((w.g.array() >= -pp_.tolerance).all()) {
        // (a corrected q that overflowed to +∞ passes the gap test: checked once it moved)
        return it == 0 || q.allFinite() ? step_status::success : step_status::non_finite;
      }
      if constexpr (!constant_metric) {
        const auto G = cons.jacobian(q);
        MinvG_ = sys.inertia().solve(q, G);
        W0_ = G.transpose() * MinvG_;
      }
      // Active contacts: those violated now, plus those with a multiplier already (so that an
      // enlargement never releases a contact the previous pass closed).
      w.active = (w.g.array() < 0.0) || (w.tau.array() > 0.0);
      w.dtau.setZero(w.g.size());
      int n_active = 0;
      if (!detail::solve_active_lcp<max_active>(backend_, W0_, w.g, w.active, w.dtau, work,
                                                n_active, w.lcp)) {
        return detail::all_finite(q) && detail::all_finite(w.g) && detail::all_finite(W0_)
                   ? step_status::projection_failed
                   : step_status::non_finite;
      }
      q.noalias() += MinvG_ * w.dtau;
      w.tau += w.dtau;
    }
    detail::gap_into(cons, q, w.g);
    if (!q.allFinite() || !w.g.allFinite()) return step_status::non_finite;
    return (w.g.array() >= -pp_.tolerance).all() ? step_status::success
                                                 : step_status::projection_failed;
  }

  base_type base_;
  projection_parameters pp_;
  Backend backend_;
  contact_vector tau_;
  matrix<N, M> MinvG_;
  matrix<M, M> W0_;
  std::conditional_t<fixed_sizes, char, workspace> ws_{};
};

}  // namespace nsts
