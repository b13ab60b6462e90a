#pragma once
/// @file
/// Moreau–Jean time-stepping: θ-method with γ-prediction of the active contacts (Acary 2012,
/// (16), (18)).

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrators/detail/active_lcp.hpp>
#include <nsts/integrators/default_backend.hpp>
#include <nsts/integrators/nonsmooth_step.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/inertia/mass_check.hpp>

namespace nsts {
namespace detail {

/// True when t and every coefficient of q are finite, with one test: x − x is +0 for a finite
/// x and NaN for ±∞ or NaN, so the sum of those differences is 0 or NaN, and only NaN compares
/// unequal to itself (one compare and one branch in a 1-DOF step).
///
/// For a Moreau–Jean result this is the test of the whole state: its q is
/// `q_k + h((1−θ)v_k + θ v_{k+1})` coefficient by coefficient, so a non-finite coefficient of
/// v_{k+1} makes the same coefficient of q_{k+1} non-finite, for every θ in [0, 1] — at θ = 0 too,
/// since 0·(±∞) and 0·NaN are NaN (h is finite and positive). Testing v_{k+1} as well would cost
/// a 1-DOF step three more instructions and never change the answer.
template <int N>
bool time_and_positions_finite(const state<N>& s) {
  const double d = (s.t - s.t) + (s.q.array() - s.q.array()).sum();
  return d == d;
}

/// dst = src; for run-time sizes a swap of the buffers instead (src then holds dst's old
/// coefficients, of the same size: no copy, no allocation). For the work vectors of a step.
template <class V>
void commit(V& dst, V& src) {
  if constexpr (V::SizeAtCompileTime == dynamic) {
    if (dst.size() == src.size()) {
      dst.swap(src);
      return;
    }
  }
  dst = src;
}

}  // namespace detail

/// Parameters of the Moreau–Jean scheme. Defaults θ = γ = 1/2 (the activation rule of
/// Siconos's MoreauJeanOSI).
struct moreau_jean_parameters {
  /// θ ∈ [0, 1] of the θ-method: 1/2 is the midpoint rule (energy-conserving in free flight of
  /// a linear undamped system), 1 is implicit Euler (dissipative); θ < 1/2 is unstable on stiff
  /// springs.
  double theta = 0.5;
  /// γ ∈ [0, 1] of the gap prediction ḡ = g(q_k) + hγU_k (16e). γ = 0 misses the forecast of
  /// an impact (an O(1) velocity error at the impact step, Prop. 3 case 2).
  double gamma = 0.5;
  /// Nonlinear path: Newton stops when ‖v^{i+1} − v^i‖∞ ≤ tol·(1 + ‖v^{i+1}‖∞).
  double newton_tolerance = 1e-12;
  /// Nonlinear path: iteration cap; reaching it is reported as newton_not_converged.
  int newton_max_iterations = 25;
};

/// One-step Moreau–Jean integrator (the paper's (16), (18)):
///
///     M_{k+θ}(v_{k+1} − v_k) = h·force(t_{k+θ}, q_{k+θ}, v_{k+θ}) + G_{k+θ} P_{k+1}
///     q_{k+1} = q_k + h·v_{k+θ},   x_{k+θ} = (1−θ)x_k + θx_{k+1}
///     U_{k+1} = G_{k+θ}ᵀ v_{k+1},  ḡ = g(q_k) + hγ U_k,  U_k = G(q_k)ᵀ v_k
///     ḡ^α ≤ 0:  0 ≤ U^α_{k+1} + ρ^α U^α_k ⊥ P^α_{k+1} ≥ 0,   else P^α_{k+1} = 0
///
/// **LTI fast path** (`Model::is_lti`: constant M, force f(t) − Cv − Kq, linear constraints
/// g = Hᵀq + w): with `M̂ = M + hθC + h²θ²K`,
/// `v_free = v_k + M̂⁻¹h[f(t_{k+θ}) − Cv_k − K(q_k + hθv_k)]`, `v_{k+1} = v_free + M̂⁻¹HP`, and the
/// LCP `0 ≤ W_AA P_A + H_Aᵀv_free + ρ_A U_{k,A} ⊥ P_A ≥ 0` with `W = HᵀM̂⁻¹H`. `M̂`, its
/// factorization, `M̂⁻¹H` and `W` are computed once and reused while h does not change (terms
/// the model lacks — no damping, no stiffness — are removed at compile time; without C and K,
/// `M̂ = M` uses the inertia's own solve, a division for diagonal masses).
///
/// **Nonlinear path** (otherwise): Newton on `v_{k+1}` with iteration matrix
/// `J = M(q_{k+θ}) − hθ ∂force/∂v − h²θ² ∂force/∂q`, M and G evaluated at the current iterate
/// of `q_{k+θ}` (the derivatives of M and G are left out of J: a quasi-Newton iteration that
/// converges linearly where they matter), one LCP per iteration on the contacts activated at
/// the start of the step (as Siconos does); the iteration count is reported, the cap reached is
/// reported as newton_not_converged. It is nonsmooth_step (nonsmooth_step.hpp) on the
/// γ-predicted active set with e = ρ∘U_k: the step the RK–Moreau hybrids' windows and
/// event_driven's impacts take too.
///
/// Failure (LCP not solved, Newton not converged, a non-finite result) leaves the state as it
/// was and is reported in the step_result. An overflow is non_finite whichever way it shows:
/// in the new state, in the LCP's data (the free velocity, W or the LCP's vector: the LCP then
/// fails, and the step reports non_finite rather than lcp_failed — tested on the failing path
/// only), or in a Newton iterate. Bad input (h ≤ 0, θ or γ outside [0, 1], sizes,
/// non-finite state) throws nsts::invalid_argument naming the parameter, and so does a mass
/// M(q) that is not positive definite at the first Newton iterate of a step ("M(q)", q).
///
/// **Memory.** Compile-time sizes never touch the heap. With run-time sizes the step's vectors
/// and the LTI operators are sized on the first step; the LCP's work storage (the extracted
/// sub-problem for every active-set size, and the backend's workspace when it has a
/// `reserve`) is sized at construction for all m contacts active at once — about 12·m² bytes,
/// and 24·m² more for the default dynamic Lemke backend, next to W's 8·m² — so that, with an
/// LTI model and a backend that allocates nothing beyond its reserve (lemke_lcp, scalar_lcp;
/// tests/perf/allocation_test.cpp), no step after the first allocates. The nonlinear path's
/// Newton storage is nonsmooth_step's (sized at construction: O(n² + nm + m²)).
///
/// @tparam Model a mechanical_system. @tparam Backend an LCP backend (lcp_backend.hpp); the
///   default follows from the model's contact count.
template <class Model, class Backend = default_lcp_backend_t<Model>>
class moreau_jean {
  static_assert(detail::check_lcp_backend<Backend>());

 public:
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  /// Compile-time bound on the number of active contacts.
  static constexpr int max_active = M != dynamic ? M : Backend::max_size;
  using model_type = Model;
  using backend_type = Backend;
  using state_type = state<N>;
  using vector_type = vector<N>;
  using contact_vector = vector<M>;

  explicit moreau_jean(Model model, moreau_jean_parameters p = {}, Backend backend = {})
      : core_(make_core(std::move(model), std::move(backend), validated(p))), p_(p) {
    P_.setZero(this->model().contacts());
    // The dense path's LCP storage for every active set, now rather than at its first
    // occurrence in a run (see **Memory**); the sparse path solves in place.
    if constexpr (!fixed_sizes && !sparse && Model::is_lti) {
      detail::reserve_active_lcp(this->backend(), ws_.lcp, this->model().contacts());
    }
  }

  const Model& model() const noexcept {
    if constexpr (Model::is_lti) {
      return core_.model;
    } else {
      return core_.model();
    }
  }
  const moreau_jean_parameters& parameters() const noexcept { return p_; }
  /// Impulses `P_{k+1}` of the last successful step (zero on inactive contacts).
  const contact_vector& impulse() const noexcept { return P_; }
  /// Forgets what the stepper carries from one step to the next (the last impulses, which are
  /// the next LCP's warm start), so that the next step is the one a new stepper would take,
  /// bit for bit: for a new run from another state with the same stepper. The LTI path's
  /// constants, functions of h alone, are kept.
  void reset() { P_.setZero(model().contacts()); }

  /// Advances `x` by one step of size `h` (x.t += h on success; x untouched on failure). With
  /// run-time sizes the new q and v are swapped in from the stepper's workspace: `x.q.data()`
  /// and `x.v.data()` change from one step to the next (sizes do not). A non-finite q or v
  /// throws as documented; for an LTI model it is detected through the step's result, so the
  /// LCP backend may see it first (a step then costs no finiteness test of its input), and so
  /// is a non-finite t when the force does not read t (no load, or a constant one). A finite
  /// input whose result overflows is reported as step_status::non_finite.
  NSTS_INLINE step_result step(state_type& x, double h) {
    if constexpr (Model::is_lti) {
      check_step_size(x, h);  // q and v: checked through the result (see step_with)
      // t too, unless the force reads it (f(t + θh) must not see a non-finite t).
      if constexpr (!lti_t_checked_through_result) check_step_time(x);
    } else {
      check_step_input(x, h);
    }
    // The step's work vectors: locals for compile-time sizes (registers, no heap), the member
    // workspace for run-time sizes (sized on the first step: they allocate then, not on every
    // step).
    if constexpr (fixed_sizes) {
      workspace w;
      return step_with(x, h, w);
    } else {
      return step_with(x, h, ws_);
    }
  }

  /// Advances `x` by `n` steps of size `h`, with the arithmetic of `n` calls of step(x, h):
  /// the same t, q, v and impulses, bitwise. Stops at the first step that fails: `x` and
  /// impulse() then hold the last good step's, and the result its status. Returns the
  /// successful steps, the status (success when all n were), the time reached and the counters
  /// summed over the successful steps (as integrate_const). Bad input throws before any step,
  /// as step() would on it: h ≤ 0, the sizes, a non-finite t, q or v; and n < 0.
  ///
  /// For compile-time sizes and an LTI model, the operators for h are computed (when h is new)
  /// once per call, and the steps advance a local copy of the state and impulses, written back
  /// once: a loop of steps in registers, where calls of step() reload the stepper's constants
  /// and store the state and impulses at every step. Otherwise it is the loop of step() calls.
  integrate_result step_n(state_type& x, double h, long n) {
    detail::require(n >= 0, "n", static_cast<double>(n), "must be >= 0");
    // Once for the whole call: each step's result is tested, so every later input is finite.
    check_step_input(x, h);
    integrate_result res;  // (res.t is set after the loop, on every path)
    if constexpr (fixed_sizes && Model::is_lti) {
      prepare_lti(h, x.q);
      state_type y = x;
      contact_vector P = P_;
      workspace w;
      for (long k = 0; k < n; ++k) {
        step_result r;
        w.P = P;
        trial_step(y, h, w, r);
        if (!r.ok() || !detail::time_and_positions_finite(w.next)) {
          // (step() reports the same: its input here is finite, so it would not throw)
          if (r.ok()) {
            res.status = step_status::non_finite;
          } else {
            const state_type from = y;  // (a copy: y's address stays out of the loop)
            res.status = r.status == step_status::lcp_failed && !lti_lcp_data_finite(from, h)
                             ? step_status::non_finite
                             : r.status;
          }
          break;
        }
        y = w.next;
        P = w.P;
        ++res.steps;
        res.work += r.work;
      }
      x = y;
      P_ = P;
    } else {
      for (long k = 0; k < n; ++k) {
        const step_result r = step(x, h);
        if (!r.ok()) {
          res.status = r.status;
          break;
        }
        ++res.steps;
        res.work += r.work;
      }
    }
    res.t = x.t;
    return res;
  }

 private:
  // h and the sizes. (An h equal to the one the LTI operators were computed for passed this
  // check then: cached_h_ starts as NaN and is only ever set to a checked h.)
  void check_step_size(const state_type& x, double h) const {
    if (!(h == cached_h_)) detail::require_positive("h", h);
    detail::require_size("q", x.q.size(), model().dofs());
    detail::require_size("v", x.v.size(), model().dofs());
  }
  static void check_step_time(const state_type& x) {
    detail::require(std::isfinite(x.t), "t", x.t, "must be finite");
  }
  void check_step_input(const state_type& x, double h) const {
    check_step_size(x, h);
    check_step_time(x);
    detail::require_finite("q", x.q);
    detail::require_finite("v", x.v);
  }

  using force_type = typename Model::force_type;
  using matrix_nn = matrix<N, N>;

  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  /// The trial state and impulses of a step, and the LTI step's intermediate vectors.
  struct workspace {
    state_type next;
    contact_vector P, Uk, gbar, b;
    Eigen::Array<bool, M, 1> active;  // the nonlinear path's active set
    vector_type v_free;
    vector_type load, dv_load;  // h·f(t + θh) and M̂⁻¹ of it (a time-dependent load only)
    // The active-set extraction, kept for run-time sizes only: with compile-time sizes it is a
    // local of the LCP call (a 1-contact step never touches it; kept here it would be
    // constructed on every step).
    std::conditional_t<fixed_sizes, char, detail::active_lcp_workspace<max_active>> lcp{};
  };

  // The step proper: writes the trial state into w.next and w.P (every coefficient, on every
  // path that reports success; failure paths leave them unread) and commits them to x and P_
  // on success only.
  NSTS_INLINE step_result step_with(state_type& x, double h, workspace& w) {
    step_result r;
    w.P = P_;  // the warm start of the LCP
    if constexpr (Model::is_lti) prepare_lti(h, x.q);
    trial_step(x, h, w, r);
    if (!r.ok() || !detail::time_and_positions_finite(w.next)) {
      // The LTI step checks x.q and x.v here, off the hot path: a non-finite coefficient of
      // either makes q_{k+1} non-finite (it is q_k + h((1−θ)v_k + θv_{k+1}), and v_{k+1}
      // holds v_k, or B v_k with every entry touched, 0·∞ being NaN) or makes the LCP fail.
      // Likewise x.t when the force does not read it: t_{k+1} = t_k + h is non-finite with
      // it (h is finite). The input is therefore reported as before, by the exception, and x
      // is untouched; a finite input whose result overflows is reported as non_finite.
      if constexpr (fixed_sizes) {
        // On a copy: x's address reaching this out-of-line path would keep x in memory in the
        // caller's loop (its q and v would round-trip through the stack every step).
        const state_type copy = x;
        r.status = failure_status(copy, h, r.status);
      } else {
        r.status = failure_status(x, h, r.status);
      }
      return r;
    }
    x.t = w.next.t;
    detail::commit(x.q, w.next.q);
    detail::commit(x.v, w.next.v);
    detail::commit(P_, w.P);
    return r;
  }

  // The trial step from x, the LCP's warm start in w.P (the LTI operators prepared for h):
  // writes w.next, w.P and r.
  NSTS_INLINE void trial_step(const state_type& x, double h, workspace& w, step_result& r) {
    w.next.t = x.t + h;
    if constexpr (Model::is_lti) {
      step_lti(x, h, w, r);
    } else {
      step_nonlinear(x, h, w, r);
    }
  }

  // A step that failed (status s) or whose result is not finite (s = success): throws for a
  // non-finite input of the LTI step (see step_with), else returns the status to report. (It
  // takes and returns the status, not the step_result: r's address reaching an out-of-line
  // call would keep r in memory in the caller's loop.)
  NSTS_COLD step_status failure_status(const state_type& x, double h, step_status s) const {
    if constexpr (Model::is_lti) {
      check_step_input(x, h);
      if (s == step_status::lcp_failed && !lti_lcp_data_finite(x, h)) {
        return step_status::non_finite;
      }
    }
    return s == step_status::success ? step_status::non_finite : s;
  }

  // Whether the LCP data of the LTI step from x (its free velocity, its vector b, W) are finite,
  // computed again as step_lti computes them (the same operations: the same values). Only for a
  // step whose LCP failed: an overflow there is non_finite, not lcp_failed.
  NSTS_COLD bool lti_lcp_data_finite(const state_type& x, double h) const {
    if constexpr (Model::is_lti) {
      const auto& H = model().constraints().jacobian();
      vector_type v_free;
      if constexpr (lti_has_C || lti_has_K) {
        v_free = B_ * x.v;
      } else {
        v_free = x.v;
      }
      if constexpr (lti_has_K) v_free += D_ * x.q;
      if constexpr (lti_constant_load) {
        v_free += a_;
      } else if constexpr (force_type::has_load) {
        const vector_type load = h * model().force().load(x.t + p_.theta * h);
        vector_type dv_load;
        mhat_solve_into(dv_load, load, x.q);
        v_free += dv_load;
      }
      const contact_vector Uk = H.transpose() * x.v;
      contact_vector b = H.transpose() * v_free;
      b += model().impact_law().restitution().cwiseProduct(Uk);
      return detail::lcp_data_finite(v_free, b, W_);
    } else {
      static_cast<void>(x);
      static_cast<void>(h);
      return true;
    }
  }

  // ---- LTI fast path ------------------------------------------------------------------------
  static constexpr bool lti_has_C = Model::is_lti && detail::force_has_damping<force_type>();
  static constexpr bool lti_has_K = Model::is_lti && detail::force_has_stiffness<force_type>();
  static constexpr bool lti_mhat_is_m = !lti_has_C && !lti_has_K;
  static constexpr bool lti_constant_load =
      Model::is_lti && detail::force_load_is_constant<force_type>();
  // The LTI step reads t only through a time-dependent load: otherwise a non-finite t is
  // detected through t_{k+1} in the result test (see step_with), not by a test of its own.
  static constexpr bool lti_reads_t() {
    if constexpr (Model::is_lti) {
      return force_type::has_load && !lti_constant_load;
    } else {
      return true;
    }
  }
  static constexpr bool lti_t_checked_through_result = Model::is_lti && !lti_reads_t();
  // Sparse constraints (many contacts): sparse M⁻¹H and W, LCP on the active set in place.
  static constexpr bool sparse = detail::is_sparse_constraints<typename Model::constraints_type>();
  static_assert(!sparse || (Model::is_lti && lti_mhat_is_m &&
                            detail::has_masses<typename Model::inertia_type>::value),
                "sparse constraints need a diagonal_inertia and a force without damping or "
                "stiffness (M̂ = M diagonal) in this release");
  using minvh_type = std::conditional_t<sparse, Eigen::SparseMatrix<double>, matrix<N, M>>;
  using delassus_type = std::conditional_t<sparse, Eigen::SparseMatrix<double>, matrix<M, M>>;

  // dst = M̂⁻¹ b, written into dst's storage (no temporary: with run-time sizes nothing is
  // allocated once dst has b's shape). dst must not alias b.
  template <class Dst, class B>
  void mhat_solve_into(Dst& dst, const Eigen::MatrixBase<B>& b, const vector_type& q) const {
    if constexpr (lti_mhat_is_m) {
      dst.noalias() = model().inertia().solve(q, b);
    } else {
      dst.noalias() = lu_.solve(b);
    }
  }

  // The LTI operators for step size h, recomputed only when h changes (an adaptive driver
  // changes it at almost every step: every product and solve here writes into kept storage, so
  // with run-time sizes a new h allocates nothing once the operators have their shapes).
  NSTS_INLINE void prepare_lti(double h, const vector_type& q) {
    if (!(h == cached_h_)) compute_lti(h, q);
  }
  NSTS_NOINLINE void compute_lti(double h, const vector_type& q) {
    const auto& H = model().constraints().jacobian();
    if constexpr (sparse) {
      // W = Hᵀ M⁻¹ H does not depend on h here (M̂ = M): assembled on the first step only.
      // M⁻¹H by scaling H's rows in place: O(nnz). (Eigen's diagonal × sparse product
      // assigned to a sparse matrix moved memory quadratically: 1e5 beads took seconds.)
      if (!(cached_h_ == cached_h_)) {  // NaN: no step yet
        MinvH_ = H;
        MinvH_.makeCompressed();
        const auto& masses = model().inertia().masses();
        for (Eigen::Index j = 0; j < MinvH_.outerSize(); ++j)
          for (typename minvh_type::InnerIterator e(MinvH_, j); e; ++e)
            e.valueRef() /= masses(e.row());
        W_ = (H.transpose() * MinvH_).pruned();
      }
    } else {
      if constexpr (!lti_mhat_is_m) {
        // M̂ = M + hθC + h²θ²K, factorized in place (scratch_ then serves prepare_free_map).
        const double ht = h * p_.theta;
        matrix_nn& Mhat = scratch_;
        if constexpr (detail::has_masses<typename Model::inertia_type>::value) {
          const auto& m = model().inertia().masses();
          Mhat.setZero(m.size(), m.size());
          Mhat.diagonal() = m;
        } else {
          Mhat = model().inertia().mass(q);
        }
        if constexpr (lti_has_C) Mhat += ht * model().force().damping();
        if constexpr (lti_has_K) Mhat += ht * ht * model().force().stiffness();
        lu_.compute(Mhat);
      }
      // With M̂ = M, M̂⁻¹H and W do not depend on h: computed on the first step only (an
      // adaptive driver changes h at almost every step; then only the load's term is new).
      if (!lti_mhat_is_m || !(cached_h_ == cached_h_)) {
        mhat_solve_into(MinvH_, H, q);
        W_.noalias() = H.transpose() * MinvH_;
      }
    }
    prepare_free_map(h, q);
    h_gamma_ = h * p_.gamma;
    cached_h_ = h;
  }

  // The free velocity of the LTI step is affine in (v, q) with constant coefficients,
  //     v_free = v + h M̂⁻¹ (f(t + θh) − C v − K (q + hθ v)) = B v + D q + a,
  //     B = I − h M̂⁻¹ (C + hθ K),  D = −h M̂⁻¹ K,  a = h M̂⁻¹ f  (when f is constant),
  // computed here once per h: a step is then two mat-vecs and no solve.
  void prepare_free_map(double h, const vector_type& q) {
    if constexpr (lti_has_C || lti_has_K) {
      matrix_nn& S = scratch_;  // M̂ is factorized (prepare_lti): its storage holds S = C + hθK
      if constexpr (lti_has_C) {
        S = model().force().damping();
        if constexpr (lti_has_K) S += (h * p_.theta) * model().force().stiffness();
      } else {
        S = (h * p_.theta) * model().force().stiffness();
      }
      mhat_solve_into(B_, S, q);
      B_ *= -h;
      B_.diagonal().array() += 1.0;
      if constexpr (lti_has_K) {
        mhat_solve_into(D_, model().force().stiffness(), q);
        D_ *= -h;
      }
    }
    if constexpr (lti_constant_load) {
      mhat_solve_into(a_, model().force().load(0.0), q);
      a_ *= h;
    }
  }

  NSTS_INLINE void step_lti(const state_type& x, double h, workspace& w, step_result& r) {
    const auto& H = model().constraints().jacobian();
    const auto& rho = model().impact_law().restitution();
    const double th = p_.theta;
    // Products into the workspace (noalias: no temporaries).
    vector_type& v_free = w.v_free;  // = B v + D q + a (prepare_free_map)
    if constexpr (lti_has_C || lti_has_K) {
      v_free.noalias() = B_ * x.v;
    } else {
      v_free = x.v;
    }
    if constexpr (lti_has_K) v_free.noalias() += D_ * x.q;
    if constexpr (lti_constant_load) {
      v_free += a_;
    } else if constexpr (force_type::has_load) {
      w.load = h * model().force().load(x.t + th * h);
      mhat_solve_into(w.dv_load, w.load, x.q);
      v_free += w.dv_load;
    }
    r.work.force_evaluations = 1;
    contact_vector& Uk = w.Uk;
    contact_vector& gbar = w.gbar;
    contact_vector& b = w.b;
    contact_vector& P = w.P;
    state_type& next = w.next;
    Uk.noalias() = H.transpose() * x.v;
    detail::gap_into(model().constraints(), x.q, gbar);
    gbar += h_gamma_ * Uk;  // h·γ, of compute_lti
    b.noalias() = H.transpose() * v_free;
    b += rho.cwiseProduct(Uk);
    if (!solve_lcp(W_, b, (gbar.array() <= 0.0), P, w, r)) {
      // (non_finite when the LCP's data overflowed: told apart off the hot path, by
      // failure_status, so that this step keeps v_free and b in no register for it)
      r.status = step_status::lcp_failed;
      return;
    }
    next.v = v_free;
    if (r.active_contacts > 0) next.v.noalias() += MinvH_ * P;
    next.q = x.q + h * (one_minus_theta_ * x.v + th * next.v);
  }

  // The step's LCP on the active contacts: extracted dense sub-problem, or in place on the
  // sparse W with the backend's solve_active (no extraction, O(nnz) per sweep).
  template <class MatW, class Mask>
  NSTS_INLINE bool solve_lcp(const MatW& W, const contact_vector& b, const Mask& active,
                             contact_vector& P, workspace& w, step_result& r) const {
    if constexpr (sparse) {
      static_cast<void>(w);  // no extraction: the backend works in place
      r.active_contacts = static_cast<int>(active.count());
      if (r.active_contacts == 0) {
        P.setZero();
        return true;
      }
      const lcp_report rep = backend().solve_active(W, b, active, P);
      ++r.work.lcp_solves;
      r.work.lcp_iterations += rep.iterations;
      return rep.ok();
    } else if constexpr (fixed_sizes) {
      return detail::solve_active_lcp<max_active>(backend(), W, b, active, P, r.work,
                                                  r.active_contacts);
    } else {
      return detail::solve_active_lcp<max_active>(backend(), W, b, active, P, r.work,
                                                  r.active_contacts, w.lcp);
    }
  }

  // ---- nonlinear path: the shared nonsmooth step on the γ-predicted active set ---------------
  void step_nonlinear(const state_type& x, double h, workspace& w, step_result& r) {
    const auto& cons = model().constraints();
    const auto& rho = model().impact_law().restitution();
    if constexpr (fixed_sizes) {
      // Fresh locals, not the workspace: g(q_k) and G(q_k) then share their common
      // subexpressions (the sines and cosines of a rigid body's angle), which they cannot
      // once a store to the workspace might have changed x.q in between.
      const contact_vector Uk = cons.jacobian(x.q).transpose() * x.v;
      const contact_vector gbar = cons.gap(x.q) + (h * p_.gamma) * Uk;
      w.active = (gbar.array() <= 0.0);
      w.b = rho.cwiseProduct(Uk);  // e = ρ∘U_k
    } else {
      w.Uk.noalias() = cons.jacobian(x.q).transpose() * x.v;
      detail::gap_into(cons, x.q, w.gbar);
      w.gbar += (h * p_.gamma) * w.Uk;
      w.active = (w.gbar.array() <= 0.0);
      w.b = rho.cwiseProduct(w.Uk);
    }
    core_.step(x, h, w.active, w.b, w.next, w.P, r);
  }

  // The LTI path's model and backend, or the nonsmooth step holding them (nonlinear path).
  struct lti_parts {
    Model model;
    Backend backend;
  };
  using core_type = std::conditional_t<Model::is_lti, lti_parts, nonsmooth_step<Model, Backend>>;
  static const moreau_jean_parameters& validated(const moreau_jean_parameters& p) {
    detail::require_in_range("theta", p.theta, 0.0, 1.0);
    detail::require_in_range("gamma", p.gamma, 0.0, 1.0);
    detail::require_positive("newton_tolerance", p.newton_tolerance);
    detail::require(p.newton_max_iterations >= 1, "newton_max_iterations",
                    p.newton_max_iterations, "must be >= 1");
    return p;
  }
  static core_type make_core(Model model, Backend backend, const moreau_jean_parameters& p) {
    if constexpr (Model::is_lti) {
      return lti_parts{std::move(model), std::move(backend)};
    } else {
      return core_type(std::move(model), std::move(backend),
                       nonsmooth_step_parameters{p.theta, p.newton_tolerance,
                                                 p.newton_max_iterations});
    }
  }
  const Backend& backend() const noexcept {
    if constexpr (Model::is_lti) {
      return core_.backend;
    } else {
      return core_.backend();
    }
  }

  core_type core_;
  moreau_jean_parameters p_;
  contact_vector P_;
  // LTI cache (constants of the run for a constant h).
  double cached_h_ = std::numeric_limits<double>::quiet_NaN();
  double h_gamma_ = 0.0;  // h·γ for cached_h_ (the same product as computed in the step)
  double one_minus_theta_ = 1.0 - p_.theta;  // (a constant of the run: not recomputed per step)
  std::conditional_t<lti_mhat_is_m, char, Eigen::PartialPivLU<matrix_nn>> lu_{};
  std::conditional_t<lti_mhat_is_m || sparse, char, matrix_nn> scratch_{};  // M̂, then C + hθK
  minvh_type MinvH_;
  delassus_type W_;
  // Per-step work vectors of run-time sizes (see step()).
  std::conditional_t<fixed_sizes, char, workspace> ws_{};
  // The free-velocity map of prepare_free_map (empty placeholders when unused).
  std::conditional_t<lti_has_C || lti_has_K, matrix_nn, char> B_{};
  std::conditional_t<lti_has_K, matrix_nn, char> D_{};
  std::conditional_t<lti_constant_load, vector_type, char> a_{};
};

}  // namespace nsts
