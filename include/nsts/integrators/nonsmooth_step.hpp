#pragma once
/// @file
/// nonsmooth_step: the one nonsmooth step every stepper takes — the free velocity, the LCP on a
/// set of active contacts, the update — and the closing rule's acceleration-level LCP, written
/// once. moreau_jean (on models that are not LTI) and its projection, the RK–Moreau hybrids'
/// critical windows and event_driven's impacts and contact closing are built on it.

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <nsts/core/compiler.hpp>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/integrators/detail/active_lcp.hpp>
#include <nsts/integrators/detail/work_storage.hpp>
#include <nsts/integrators/model_operations.hpp>
#include <nsts/lcp/lcp_backend.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/inertia/mass_check.hpp>
#include <type_traits>
#include <utility>

namespace nsts {
namespace detail {

/// Whether every coefficient of a dense or sparse matrix (or vector) is finite.
template <class M>
bool all_finite(const M& m) {
  if constexpr (std::is_base_of_v<Eigen::SparseMatrixBase<M>, M>) {
    return m.coeffs().allFinite();
  } else {
    return m.allFinite();
  }
}

/// Whether the data of a step's LCP is finite: the free velocity, the LCP's vector b and its
/// matrix W. A step whose LCP was not solved reports non_finite when it is not — a run blowing
/// up (θ = 0 on a stiff spring: the state grows until the LCP sees ±∞ or NaN) — and lcp_failed
/// (a genuine failure of the backend) when it is. Called on the failing path only.
template <class V, class B, class W>
bool lcp_data_finite(const V& v_free, const B& b, const W& w) {
  return all_finite(v_free) && all_finite(b) && all_finite(w);
}

}  // namespace detail

/// Settings of a nonsmooth_step: θ of the step and the stopping rule of its Newton iteration.
struct nonsmooth_step_parameters {
  /// θ ∈ [0, 1] of the θ-method (the paper's (16)): q_{k+θ} = q_k + hθ v_{k+θ},
  /// v_{k+θ} = (1 − θ) v_k + θ v_{k+1}.
  double theta = 0.5;
  /// > 0: Newton on v stops when ‖v^{i+1} − v^i‖∞ ≤ tol·(1 + ‖v^{i+1}‖∞).
  double newton_tolerance = 1e-10;
  /// ≥ 1: iteration cap; reaching it is reported as newton_not_converged.
  int newton_max_iterations = 50;
};

/// One nonsmooth θ-step of the paper's (16) on a set A of active contacts chosen by the caller,
/// from x_a over h:
///
///     J (v_free − v) = −(M(q_θ)(v − v_a) − h·force(t_θ, q_θ, v_θ)),
///     0 ≤ W_AA P_A + G_Aᵀ v_free + e_A ⊥ P_A ≥ 0,   P = 0 off A,
///     v_b = v_free + J⁻¹ G P,   q_b = q_a + h((1 − θ) v_a + θ v_b),
///
/// with `t_θ = t_a + θh`, `v_θ = (1 − θ) v_a + θ v`, `q_θ = q_a + hθ v_θ` at the Newton iterate
/// v (v = v_a first), `G = G(q_θ)`, `W = GᵀJ⁻¹G`, the iteration matrix
/// `J = M(q_θ) − hθ ∂force/∂v − h²θ² ∂force/∂q` (the derivatives of M and G are left out: a
/// quasi-Newton iteration, linear where they matter), and `e` the restitution term of the
/// impact law, chosen by the caller: `ρ∘U_a` for Newton's law (Moreau–Jean, the hybrids'
/// windows), `ρ∘min(U_a, 0)` for event_driven's impacts.
///
/// - With a constant inertia and a force of t alone, J = M: the inertia's own solve serves (a
///   division for diagonal_inertia), v_free is computed once, and without an active contact
///   it is the step's exact answer (one iteration).
/// - LTI models: the first iteration is exact (the system is linear in v), and taken alone.
/// - h = 0 is the impact law alone: `v_b = v_a + M⁻¹G P` at q_a (no force evaluation, one
///   LCP).
///
/// step() reports in a step_result: the status (success, lcp_failed, newton_not_converged,
/// non_finite when an iterate, the LCP's data or the result overflowed), the contacts in the
/// LCP and the work (force evaluations, Newton iterations, LCP solves). On failure x_b and P
/// are unspecified; the caller keeps its state. On entry P is the LCP's warm start.
///
/// closing_lcp() and keep_closing() are the closing rule's acceleration-level LCP (63), shared
/// by the hybrids' closing rule (rk_moreau_parameters) and event_driven's rest.
///
/// Memory: with run-time sizes the Newton iteration's vectors and matrices (O(n² + nm + m²))
/// are sized at construction and reused, so that no step allocates; with compile-time sizes
/// they are locals of the step.
///
/// @tparam Model a mechanical_system with dense constraints. @tparam Backend an LCP backend.
template <class Model, class Backend>
class nonsmooth_step {
 public:
  using ops_type = model_operations<Model>;
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  /// Compile-time bound on the contacts of an LCP.
  static constexpr int max_active = M != dynamic ? M : Backend::max_size;
  using state_type = state<N>;
  using vector_type = vector<N>;
  using contact_vector = vector<M>;
  using contact_mask = Eigen::Array<bool, M, 1>;
  using matrix_nn = matrix<N, N>;
  using matrix_nm = matrix<N, M>;
  using matrix_mm = matrix<M, M>;

  /// Throws nsts::invalid_argument on θ outside [0, 1], a tolerance ≤ 0 or an iteration cap < 1.
  explicit nonsmooth_step(Model model, Backend backend = {}, nonsmooth_step_parameters p = {})
      : ops_(std::move(model)), backend_(std::move(backend)), p_(p) {
    detail::require_in_range("theta", p_.theta, 0.0, 1.0);
    detail::require_positive("newton_tolerance", p_.newton_tolerance);
    detail::require(p_.newton_max_iterations >= 1, "newton_max_iterations",
                    p_.newton_max_iterations, "must be >= 1");
    if constexpr (!fixed_sizes) reserve();
  }

  const ops_type& ops() const noexcept { return ops_; }
  const Model& model() const noexcept { return ops_.model(); }
  const Backend& backend() const noexcept { return backend_; }
  const nonsmooth_step_parameters& parameters() const noexcept { return p_; }

  /// The step above: writes x_b (t_b = t_a + h), the impulses P (zero off `active`) and r
  /// (status, active_contacts; the work is added to r.work). Throws nsts::invalid_argument on
  /// h < 0 or NaN; the state's sizes and finiteness are the caller's to check.
  void step(const state_type& xa, double h, const contact_mask& active, const contact_vector& e,
            state_type& xb, contact_vector& P, step_result& r) const {
    work_counters& work = r.work;
    const double th = p_.theta;
    const double t_theta = xa.t + th * h;
    if (!(h > 0.0)) {
      detail::require(h == 0.0, "h", h, "must be >= 0");
      impact(xa, active, e, xb, P, r);
      return;
    }
    const bool any_active = active.any();
    auto&& v = scratch_.get(&scratch::v);
    auto&& F = scratch_.get(&scratch::F);
    auto&& v_free = scratch_.get(&scratch::v_free);
    auto&& v_next = scratch_.get(&scratch::v_next);
    auto&& lu = scratch_.get(&scratch::lu);
    r.active_contacts = 0;
    v = xa.v;
    // One Newton iteration at the θ-point (vt, qt); true when the step is over (r says how).
    const auto iteration = [&](int it, const auto& vt, const auto& qt)
                               __attribute__((always_inline)) {
      if constexpr (j_is_m) {
        if (it == 1) {
          auto&& MiF = scratch_.get(&scratch::res);
          ops_.force(t_theta, qt, vt, F, work);
          MiF = model().inertia().solve(qt, F);  // (into storage: no temporary)
          v_free = xa.v;
          v_free += h * MiF;
          if (!any_active) {
            P.setZero(ops_.contacts());
            finish(xa, h, v_free, xb, r);
            return true;
          }
        }
      } else {
        free_velocity(xa, h, it, v, vt, qt, v_free, lu, work);
      }
      v_next = v_free;
      if (any_active) {
        if (!impulse(qt, v_free, e, active, lu, P, v_next, r)) return true;
      } else {
        P.setZero(ops_.contacts());
      }
      const double dv = (v_next - v).template lpNorm<Eigen::Infinity>();
      v = v_next;
      if (!std::isfinite(dv)) {
        // The iterate overflowed (v, the previous iterate, was finite): not a slow Newton.
        r.status = step_status::non_finite;
        return true;
      }
      if (Model::is_lti ||
          dv <= p_.newton_tolerance * (1.0 + v.template lpNorm<Eigen::Infinity>())) {
        finish(xa, h, v, xb, r);
        return true;
      }
      return false;
    };
    for (int it = 1; it <= p_.newton_max_iterations; ++it) {
      ++work.newton_iterations;
      if constexpr (fixed_sizes) {
        // Const locals: the model's callables at q_θ (M, the force and its Jacobians, G) then
        // share their common subexpressions (a pendulum's sines and cosines), which they cannot
        // when q_θ is storage that a call in between might have changed.
        const vector_type vt = (1.0 - th) * xa.v + th * v;
        const vector_type qt = xa.q + (h * th) * vt;
        if (iteration(it, vt, qt)) return;
      } else {
        auto&& vt = scratch_.get(&scratch::vt);
        auto&& qt = scratch_.get(&scratch::qt);
        vt = (1.0 - th) * xa.v + th * v;
        qt = xa.q + (h * th) * vt;
        if (iteration(it, vt, qt)) return;
      }
    }
    r.status = step_status::newton_not_converged;
  }

  /// The impact law alone (h = 0): v_b = v_a + M⁻¹G P at q_a, one LCP, no force evaluation.
  void impact(const state_type& xa, const contact_mask& active, const contact_vector& e,
              state_type& xb, contact_vector& P, step_result& r) const {
    r.active_contacts = 0;
    xb.t = xa.t;
    xb.q = xa.q;
    xb.v = xa.v;
    if (!active.any()) {
      P.setZero(ops_.contacts());
      return;
    }
    const auto& G = ops_.jacobian(xa.q);
    auto&& MiG = scratch_.get(&scratch::JiG);
    auto&& W = scratch_.get(&scratch::W);
    auto&& b = scratch_.get(&scratch::b);
    auto&& lcp = scratch_.get(&scratch::lcp);
    MiG = model().inertia().solve(xa.q, G);
    W.noalias() = G.transpose() * MiG;
    b.noalias() = G.transpose() * xa.v;
    b += e;
    if (!detail::solve_active_lcp<max_active>(backend_, W, b, active, P, r.work,
                                              r.active_contacts, lcp)) {
      r.status = detail::lcp_data_finite(xa.v, b, W) ? step_status::lcp_failed
                                                     : step_status::non_finite;
      return;
    }
    xb.v.noalias() += MiG * P;
    if (!xb.v.allFinite()) r.status = step_status::non_finite;
  }

  /// The closing rule's LCP `0 ≤ W z + a ⊥ z ≥ 0` on the contacts `candidate` (z = 0
  /// elsewhere; on entry z is the warm start), `a` the contacts' free normal acceleration and
  /// `W = GᵀM⁻¹G`. Writes each contact's acceleration scale `s_k = |a_k| + Σ_j |W_kj z_j|`, its
  /// relative acceleration's size with the candidates' multipliers acting. Returns false when
  /// the backend did not solve the LCP (z and s unspecified).
  template <class MatW>
  bool closing_lcp(const MatW& W, const contact_vector& a, const contact_mask& candidate,
                   contact_vector& z, contact_vector& scale, work_counters& work) const {
    auto&& lcp = scratch_.get(&scratch::lcp);
    int count = 0;
    if (!detail::solve_active_lcp<max_active>(backend_, W, a, candidate, z, work, count, lcp)) {
      return false;
    }
    const Eigen::Index m = a.size();
    scale.resize(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      double row = std::abs(a(k));
      for (Eigen::Index j = 0; j < m; ++j) row += std::abs(W(k, j) * z(j));
      scale(k) = row;
    }
    return true;
  }

  /// The contacts the closing LCP keeps: the candidates whose multiplier is above its
  /// round-off, `z_k > roundoff_floor(s_k) / W_kk` (a multiplier below it is the noise of an
  /// acceleration of size s_k, not a force holding the contact).
  template <class MatW>
  static void keep_closing(const contact_mask& candidate, const contact_vector& z,
                           const contact_vector& scale, const MatW& W, contact_mask& closed) {
    const Eigen::Index m = z.size();
    closed.setConstant(m, false);
    for (Eigen::Index k = 0; k < m; ++k) {
      closed(k) = candidate(k) && z(k) > roundoff_floor(scale(k)) / W(k, k);
    }
  }

 private:
  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  // J = M: a constant inertia and a force that does not depend on the state.
  static constexpr bool j_is_m = Model::inertia_type::is_constant &&
                                 !detail::force_depends_on_state<typename Model::force_type>();
  using lu_type = std::conditional_t<j_is_m, char, Eigen::PartialPivLU<matrix_nn>>;

  // (free_velocity and impulse are inlined into step(): the model's callables at q_θ — M, the
  // force and its Jacobians, G — then meet in one function, where the compiler shares their
  // common subexpressions, the sines and cosines of a pendulum's angles.)
  // v_free = v − J⁻¹(M(q_θ)(v − v_a) − h·force) at the iterate v, J factorized into lu (J = M at
  // Not for J = M (step() computes v_free once then).
  template <class V, class VF>
  NSTS_INLINE void free_velocity(const state_type& xa, double h, int it, const V& v,
                     const V& vt, const V& qt, VF& v_free, lu_type& lu, work_counters& work) const {
    {
      auto&& Mq = scratch_.get(&scratch::Mq);
      auto&& J = scratch_.get(&scratch::J);
      auto&& res = scratch_.get(&scratch::res);
      ops_.mass(qt, Mq);
      // M(q) positive definite: checked once per step, at the first iterate of q_θ (the LU of J
      // would accept an indefinite M and accelerate the body the wrong way); a constant
      // inertia checked its M when built.
      if constexpr (!Model::inertia_type::is_constant) {
        if (it == 1) detail::require_positive_definite_mass_matrix(Mq, qt);
      }
      J = Mq;
      auto&& F = scratch_.get(&scratch::F);
      const double th = p_.theta;
      const double t_theta = xa.t + th * h;
      ops_.force(t_theta, qt, vt, F, work);
      if constexpr (detail::force_depends_on_state<typename Model::force_type>()) {
        auto&& Fq = scratch_.get(&scratch::Fq);
        auto&& Fv = scratch_.get(&scratch::Fv);
        ops_.force_jacobians(t_theta, qt, vt, Fq, Fv, work);
        J -= (h * th) * Fv + (h * h * th * th) * Fq;
      }
      lu.compute(J);
      v_free = v - xa.v;
      res.noalias() = Mq * v_free;
      res -= h * F;
      v_free = v;
      v_free.noalias() -= lu.solve(res);
    }
  }

  // The LCP on the active contacts at q_θ and its impulse: v_next += J⁻¹G P. False (r.status
  // set) when the LCP was not solved.
  template <class V, class VN>
  NSTS_INLINE bool impulse(const V& qt, const V& v_free, const contact_vector& e, const contact_mask& active,
               const lu_type& lu, contact_vector& P, VN& v_next, step_result& r) const {
    const auto& G = ops_.jacobian(qt);
    auto&& JiG = scratch_.get(&scratch::JiG);
    auto&& W = scratch_.get(&scratch::W);
    auto&& b = scratch_.get(&scratch::b);
    auto&& lcp = scratch_.get(&scratch::lcp);
    if constexpr (j_is_m) {
      static_cast<void>(lu);
      JiG = model().inertia().solve(qt, G);
    } else {
      JiG = lu.solve(G);
    }
    W.noalias() = G.transpose() * JiG;
    b.noalias() = G.transpose() * v_free;
    b += e;
    if (!detail::solve_active_lcp<max_active>(backend_, W, b, active, P, r.work,
                                              r.active_contacts, lcp)) {
      r.status = detail::lcp_data_finite(v_free, b, W) ? step_status::lcp_failed
                                                       : step_status::non_finite;
      return false;
    }
    v_next.noalias() += JiG * P;
    return true;
  }

  // The update of the converged v: x_b, and non_finite when it overflowed.
  template <class V>
  NSTS_INLINE void finish(const state_type& xa, double h, const V& v, state_type& xb, step_result& r) const {
    const double th = p_.theta;
    xb.t = xa.t + h;
    xb.v = v;
    xb.q = xa.q + h * ((1.0 - th) * xa.v + th * xb.v);
    // x − x is +0 for a finite x and NaN otherwise: one sum, one compare.
    const double d = (xb.q.array() - xb.q.array()).sum() + (xb.v.array() - xb.v.array()).sum();
    if (!(d == d)) r.status = step_status::non_finite;
  }

  void reserve() {
    const Eigen::Index n = ops_.dofs();
    const Eigen::Index m = ops_.contacts();
    scratch& s = scratch_.kept();
    for (vector_type* x : {&s.v, &s.vt, &s.qt, &s.F, &s.v_free, &s.v_next, &s.res}) x->resize(n);
    s.b.resize(m);
    s.JiG.resize(n, m);
    s.W.resize(m, m);
    if constexpr (!j_is_m) {
      for (matrix_nn* x : {&s.Mq, &s.J, &s.Fq, &s.Fv}) x->resize(n, n);
      s.lu = Eigen::PartialPivLU<matrix_nn>(n);
    }
    detail::reserve_active_lcp(backend_, s.lcp, m);
  }

  /// The step's intermediate results (see detail::work_storage).
  struct scratch {
    vector_type v, vt, qt, F, v_free, v_next, res;  // Newton on v: iterate, θ-point, residual
    contact_vector b;                               // the LCP's vector
    matrix_nm JiG;                                  // J⁻¹G
    matrix_mm W;                                    // GᵀJ⁻¹G
    std::conditional_t<j_is_m, char, matrix_nn> Mq, J, Fq, Fv;  // the iteration matrix
    lu_type lu;                                     // and its factorization
    detail::active_lcp_workspace<max_active> lcp;   // the LCPs' active-set extraction
  };

  ops_type ops_;
  Backend backend_;
  nonsmooth_step_parameters p_;
  mutable detail::work_storage<scratch, fixed_sizes> scratch_;
};

}  // namespace nsts
