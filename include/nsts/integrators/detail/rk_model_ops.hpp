#pragma once
/// @file
/// What the RK–Moreau hybrids ask of a model: forces (counted), the index-1 acceleration on a
/// set of closed contacts (62) with the curvature term, the closing rule (docs/rk_moreau.md,
/// "Contact sets and tolerances") with the acceleration-level LCP (63), the projection onto the
/// closed contacts' manifold, and the Moreau step across a critical window with a given set of
/// active contacts.
///
/// The operations write their results into the caller's objects and take their intermediate
/// vectors and matrices from a work_storage: kept, sized at construction and reused with
/// run-time sizes (no step allocates), locals with compile-time sizes.
///
/// Run-time sizes: a plain dynamic Eigen object reallocates whenever its size changes, and many
/// of the hybrids' objects are sized by the number k of closed contacts, which changes at
/// windows. Vectors of length O(n + k) are kept once per k (per_size, sized_work_storage), made
/// and sized for every k = 0 … m at construction: O(m·(n + m)) entries. Matrices sized by k
/// (the closed operator's, the stage system and its factorization) are views of storage sized
/// once for all m contacts closed, factorized in place; k-sized storage for every k would hold
/// O(n·m²) and more.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/integrators/detail/active_lcp.hpp>
#include <nsts/integrators/detail/rk_parameters.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/inertia/mass_check.hpp>
#include <type_traits>
#include <utility>

namespace nsts::detail {

/// Storage order Eigen accepts for a matrix bounded by MaxRows × MaxCols (row vectors must be
/// row-major).
template <int MaxRows, int MaxCols>
constexpr int rk_storage() {
  return (MaxRows == 1 && MaxCols != 1) ? Eigen::RowMajor : Eigen::ColMajor;
}

/// Work storage of a stepper's computations. Run-time sizes (`Local` false): a kept `W` whose
/// members get() returns, reused from call to call — a plain dynamic Eigen object assigned,
/// resized, or multiplied into with `noalias()`, at the size it has does not reallocate.
/// Compile-time sizes (`Local` true): nothing is kept and get() returns a fresh local, the
/// temporary the computation would otherwise declare (on the stack, and in registers: a kept
/// member written through a reference lives in memory, reloaded around every store that might
/// alias it). Bind get()'s result with `auto&&`, once per computation, and pass it on to the
/// functions that share it; a member must not be in use by two computations at once.
template <class W, bool Local>
class work_storage {
 public:
  template <class T>
  decltype(auto) get(T W::*member) {
    if constexpr (Local) {
      return T{};
    } else {
      return (kept_.*member);
    }
  }
  /// The kept W, to size its members ahead (run-time sizes only).
  W& kept() {
    static_assert(!Local, "compile-time sizes keep nothing");
    return kept_;
  }

 private:
  std::conditional_t<Local, char, W> kept_{};
};

/// A T per number k of closed contacts (`Single` false: made the first time k occurs, kept; a
/// deque, so that references to the others stay valid), or one T for every k (`Single` true:
/// bounded objects, which never allocate).
template <class T, bool Single>
class per_size {
 public:
  T& operator()(Eigen::Index k) {
    if constexpr (Single) {
      return one_;
    } else {
      while (static_cast<Eigen::Index>(many_.size()) <= k) many_.emplace_back();
      return many_[static_cast<std::size_t>(k)];
    }
  }
  /// Makes the T of every k = 0 … `last` and calls `size(k, T&)` on each, so that they can be
  /// sized ahead (run-time sizes only).
  template <class F>
  void reserve(Eigen::Index last, F size) {
    static_assert(!Single, "bounded objects need no reserve");
    for (Eigen::Index k = 0; k <= last; ++k) size(k, (*this)(k));
  }

 private:
  std::conditional_t<Single, T, char> one_{};
  std::conditional_t<Single, char, std::deque<T>> many_{};
};

/// work_storage for objects sized by the number k of closed contacts: get(member, k) returns the
/// member of the W kept for k (run-time sizes), or a fresh local (compile-time sizes).
template <class W, bool Local>
class sized_work_storage {
 public:
  template <class T>
  decltype(auto) get(T W::*member, Eigen::Index k) {
    if constexpr (Local) {
      return T{};
    } else {
      return (kept_(k).*member);
    }
  }
  /// The W of every k = 0 … `last`, passed to `size(k, W&)` (see per_size::reserve).
  template <class F>
  void reserve(Eigen::Index last, F size) {
    static_assert(!Local, "compile-time sizes keep nothing");
    kept_.reserve(last, size);
  }

 private:
  std::conditional_t<Local, char, per_size<W, false>> kept_{};
};

template <class T, class = void>
struct has_curvature : std::false_type {};
template <class T>
struct has_curvature<T, std::void_t<decltype(std::declval<const T&>().curvature(
                            std::declval<const vec_t<T>&>(), std::declval<const vec_t<T>&>()))>>
    : std::true_type {};

/// Model operations of the hybrids (not part of the public API).
template <class Model, class Backend>
class rk_model_ops {
 public:
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  static constexpr int max_active = M != dynamic ? M : Backend::max_size;
  using vec = vector<N>;
  using cvec = vector<M>;
  using mask = Eigen::Array<bool, M, 1>;
  using index_list = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, 0, M, 1>;
  using gsub = Eigen::Matrix<double, N, Eigen::Dynamic, rk_storage<N, M>(), N, M>;
  using lsub = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, M, 1>;
  using wsub = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, M, M>;
  using matrix_nn = matrix<N, N>;
  using matrix_nm = matrix<N, M>;
  using matrix_mm = matrix<M, M>;
  using state_type = state<N>;
  using inertia_type = typename Model::inertia_type;
  using force_type = typename Model::force_type;
  using constraints_type = typename Model::constraints_type;
  static constexpr bool constant_geometry =
      inertia_type::is_constant && constraints_type::is_linear;
  /// Both sizes known at compile time: work storage is then local (see work_storage).
  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  rk_model_ops(Model model, Backend backend)
      : model_(std::move(model)), backend_(std::move(backend)) {
    if constexpr (force_load_is_constant<force_type>()) load_ = model_.force().load(0.0);
    if constexpr (!fixed_sizes) reserve();
  }

  const Model& model() const noexcept { return model_; }
  Eigen::Index dofs() const noexcept { return model_.dofs(); }
  Eigen::Index contacts() const noexcept { return model_.contacts(); }

  /// `out = force(t, q, v)`, counted. A linear force `f(t) − C v − K q` (the contract of
  /// `is_linear`, as in moreau_jean's LTI path) is assembled in `out`: its operator() returns a
  /// new vector, and so does linear_force's load(t) (a constant load is read once, here kept in
  /// `load_`). Other forces: their operator()'s result is moved in.
  void force(double t, const vec& q, const vec& v, vec& out, work_counters& w) const {
    ++w.force_evaluations;
    if constexpr (force_type::is_linear) {
      if constexpr (force_load_is_constant<force_type>()) {
        out = load_;
      } else if constexpr (force_type::has_load) {
        out = model_.force().load(t);
      } else {
        out.setZero(q.size());
      }
      if constexpr (force_has_damping<force_type>()) {
        out.noalias() -= model_.force().damping() * v;
      }
      if constexpr (force_has_stiffness<force_type>()) {
        out.noalias() -= model_.force().stiffness() * q;
      }
    } else {
      out = model_.force()(t, q, v);
    }
  }
  vec force(double t, const vec& q, const vec& v, work_counters& w) const {
    vec out;
    force(t, q, v, out, w);
    return out;
  }
  /// `out = g(q)` (see gap_into).
  template <class Out>
  void gap(const vec& q, Out& out) const {
    gap_into(model_.constraints(), q, out);
  }
  cvec gap(const vec& q) const { return model_.constraints().gap(q); }
  /// `G(q)`: a reference for constraints that keep it (linear ones), else the policy's value.
  decltype(auto) jacobian(const vec& q) const { return model_.constraints().jacobian(q); }
  /// `out = G(q)ᵀ v`.
  template <class Out>
  void local_velocity(const vec& q, const vec& v, Out& out) const {
    out.noalias() = jacobian(q).transpose() * v;
  }

  /// `(d/dt G)ᵀ v` per contact, i.e. `vᵀ ∇²g^α v`: zero for linear constraints, the policy's
  /// `curvature(q, v)` when it has one, else a fourth-order central difference of G along v
  /// (step ε^{1/5}·max(1, ‖q‖∞) along v/‖v‖∞, four Jacobian evaluations, relative error about
  /// ε^{4/5} ≈ 3e-13: below the Newton tolerance of the stages).
  cvec curvature(const vec& q, const vec& v) const {
    if constexpr (constraints_type::is_linear) {
      return cvec::Zero(contacts());
    } else if constexpr (has_curvature<constraints_type>::value) {
      return model_.constraints().curvature(q, v);
    } else {
      // Along the unit direction u = v/‖v‖∞, scaled back by ‖v‖∞² (quadratic in v): a step
      // d/‖v‖∞ along v would overflow for the subnormal velocities of a body at rest.
      const double vn = v.template lpNorm<Eigen::Infinity>();
      if (!(vn > 0.0)) return cvec::Zero(contacts());
      const vec u = v / vn;
      const double d = std::pow(eps, 0.2) * std::max(1.0, q.template lpNorm<Eigen::Infinity>());
      const matrix_nm D = 8.0 * (jacobian(q + d * u) - jacobian(q - d * u)) -
                          (jacobian(q + 2.0 * d * u) - jacobian(q - 2.0 * d * u));
      return (D.transpose() * u) * (vn * vn / (12.0 * d));
    }
  }

  /// `idx` = the indices of the set contacts of `m` (reallocates only when their count
  /// changes, i.e. when a contact opens or closes).
  static void indices(const mask& m, index_list& idx) {
    idx.resize(m.count());
    Eigen::Index k = 0;
    for (Eigen::Index a = 0; a < m.size(); ++a)
      if (m(a)) idx(k++) = a;
  }
  static index_list indices(const mask& m) {
    index_list idx;
    indices(m, idx);
    return idx;
  }

  /// `out = x_I`.
  template <class V>
  static void entries(const V& x, const index_list& idx, lsub& out) {
    out.resize(idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) out(k) = x(idx(k));
  }

  /// Index-1 acceleration on the closed contacts `idx` (62)–(64):
  ///     M a = force + G_I λ,   G_Iᵀ a + (d/dt G_I)ᵀ v = 0,
  /// i.e. `W λ = −(G_Iᵀ M⁻¹ force + c_I)` with `W = G_Iᵀ M⁻¹ G_I` (Cholesky; G_I must have full
  /// column rank). Returns false when W is not positive definite.
  bool acceleration(double t, const vec& q, const vec& v, const index_list& idx, vec& a,
                    lsub& lambda, work_counters& w) const {
    auto&& F = scratch_.get(&scratch::F);
    auto&& MiF = scratch_.get(&scratch::MiF);
    force(t, q, v, F, w);
    MiF = model_.inertia().solve(q, F);
    lambda.resize(idx.size());
    if (idx.size() == 0) {
      a = MiF;
      return true;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return false;
    auto&& GtMiF = scratch_.get(&scratch::c);
    auto&& rhs = sized_.get(&sized_scratch::li, idx.size());
    GtMiF.noalias() = jacobian(q).transpose() * MiF;
    rhs.resize(idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) rhs(k) = -GtMiF(idx(k));
    if constexpr (!constraints_type::is_linear) {
      const cvec c = curvature(q, v);
      for (Eigen::Index k = 0; k < idx.size(); ++k) rhs(k) -= c(idx(k));
    }
    op.solve(rhs, lambda);
    a = MiF;
    a.noalias() += op.mig() * lambda;
    return lambda.allFinite() && a.allFinite();
  }

  /// The closing rule (see rk_moreau_parameters): sets `closed`, the multipliers `lambda` of
  /// the closed contacts (zero elsewhere) and their round-off scale, and projects `x` onto
  /// `g_I = 0, U_I = 0`. `w` is the critical window length.
  step_status classify(state_type& x, double w, const rk_moreau_parameters& p, mask& closed,
                       cvec& lambda, cvec& lambda_scale, work_counters& work) const {
    const Eigen::Index m = contacts();
    closed.setConstant(m, false);
    lambda.setZero(m);
    lambda_scale.setZero(m);
    auto&& g = scratch_.get(&scratch::g);
    auto&& U = scratch_.get(&scratch::U);
    auto&& F = scratch_.get(&scratch::F);
    auto&& MiF = scratch_.get(&scratch::MiF);
    auto&& a = scratch_.get(&scratch::a);
    gap(x.q, g);
    const auto& G = jacobian(x.q);
    U.noalias() = G.transpose() * x.v;
    force(x.t, x.q, x.v, F, work);
    MiF = model_.inertia().solve(x.q, F);
    a.noalias() = G.transpose() * MiF;
    if constexpr (!constraints_type::is_linear) a += curvature(x.q, x.v);
    const double floor_u = roundoff_floor(std::max(1.0, x.v.template lpNorm<Eigen::Infinity>()));
    const double floor_g = roundoff_floor(std::max(1.0, x.q.template lpNorm<Eigen::Infinity>()));
    // The rule on contact k with the acceleration scale s (see rk_moreau_parameters).
    const auto closable = [&](Eigen::Index k, double s) {
      const double u = std::abs(U(k));
      const double eps_u =
          std::max(p.closing_velocity_factor * w * s, std::sqrt(2.0 * s * floor_g)) + floor_u;
      const double eps_g = p.closing_gap_factor * w * (w * s + u) + floor_g;
      return g(k) <= eps_g && u <= eps_u;
    };
    auto&& scale = scratch_.get(&scratch::scale);
    auto&& candidate = scratch_.get(&scratch::candidate);
    scale = a.cwiseAbs();
    candidate.resize(m);
    for (Eigen::Index k = 0; k < m; ++k) candidate(k) = closable(k, scale(k));
    if (!candidate.any()) return step_status::success;
    auto&& MiG = scratch_.get(&scratch::MiG);
    auto&& W = scratch_.get(&scratch::W);
    auto&& z = scratch_.get(&scratch::z);
    MiG = model_.inertia().solve(x.q, G);
    W.noalias() = G.transpose() * MiG;
    auto&& lcp = scratch_.get(&scratch::lcp);
    z.setZero(m);
    // The candidates' multipliers act on the other contacts too (a ball resting on a resting
    // ball has no free relative acceleration, only the one the lower contact's force gives it):
    // each LCP raises the scales to |a_k| + Σ_j |W_kj z_j|, which may admit more candidates;
    // the set only grows, so at most m solves.
    for (;;) {
      int count = 0;
      if (!solve_active_lcp<max_active>(backend_, W, a, candidate, z, work, count, lcp)) {
        return step_status::lcp_failed;
      }
      bool grown = false;
      for (Eigen::Index k = 0; k < m; ++k) {
        double row = std::abs(a(k));
        for (Eigen::Index j = 0; j < m; ++j) row += std::abs(W(k, j) * z(j));
        scale(k) = row;
        if (!candidate(k) && closable(k, row)) candidate(k) = grown = true;
      }
      if (!grown) break;
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      if (!candidate(k)) continue;
      const double threshold = roundoff_floor(scale(k)) / W(k, k);
      if (z(k) > threshold) {
        closed(k) = true;
        lambda(k) = z(k);
        lambda_scale(k) = scale(k) / W(k, k);
      }
    }
    auto&& idx = sized_.get(&sized_scratch::idx, closed.count());
    indices(closed, idx);
    return project(x.q, x.v, idx, p);
  }

  /// Projects (q, v) onto `g_I(q) = 0`, `G_Iᵀ v = 0` in the kinetic metric:
  /// `q ← q − M⁻¹G_I W⁻¹ g_I` (iterated for nonlinear g), then `v ← v − M⁻¹G_I W⁻¹ G_Iᵀ v`.
  step_status project(vec& q, vec& v, const index_list& idx, const rk_moreau_parameters& p) const {
    if (idx.size() == 0) return step_status::success;
    auto&& c = scratch_.get(&scratch::c);  // g or Gᵀv, all contacts
    auto&& ci = sized_.get(&sized_scratch::li, idx.size());
    auto&& y = sized_.get(&sized_scratch::y, idx.size());
    if constexpr (constraints_type::is_linear) {
      const closed_operator& op = closed(q, idx);
      if (!op.ok) return step_status::projection_failed;
      gap(q, c);
      entries(c, idx, ci);
      op.solve(ci, y);
      q.noalias() -= op.mig() * y;
    } else {
      bool converged = false;
      for (int it = 0; it < p.projection_max_iterations; ++it) {
        gap(q, c);
        entries(c, idx, ci);
        double gmax = 0.0;  // (a loop: GCC 12 misreads Eigen's reduction on bounded vectors)
        for (Eigen::Index k = 0; k < ci.size(); ++k) gmax = std::max(gmax, std::abs(ci(k)));
        if (gmax <= p.projection_tolerance * std::max(1.0, q.template lpNorm<Eigen::Infinity>())) {
          converged = true;
          break;
        }
        const closed_operator& op = closed(q, idx);
        if (!op.ok) return step_status::projection_failed;
        op.solve(ci, y);
        q.noalias() -= op.mig() * y;
      }
      if (!converged) return step_status::projection_failed;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return step_status::projection_failed;
    local_velocity(q, v, c);
    entries(c, idx, ci);
    op.solve(ci, y);
    v.noalias() -= op.mig() * y;
    return q.allFinite() && v.allFinite() ? step_status::success : step_status::non_finite;
  }

  /// One Moreau–Jean step (16) from `xa` over `hbar` with θ = `theta` and the contacts
  /// `active` in the impact LCP `0 ≤ U_b + ρ U_a ⊥ P ≥ 0` (forced: no gap prediction here, the
  /// caller chose the set). Newton on v_b with J = M − hθ ∂f/∂v − h²θ² ∂f/∂q at the θ-point
  /// (exact, hence one iteration, for LTI models). Writes `xb` and the impulses `P`.
  step_status moreau_window(const state_type& xa, double hbar, double theta, const mask& active,
                            const rk_moreau_parameters& p, state_type& xb, cvec& P,
                            work_counters& work) const {
    auto&& Ua = scratch_.get(&scratch::U);
    local_velocity(xa.q, xa.v, Ua);
    const auto& rho = model_.impact_law().restitution();
    const double tt = xa.t + theta * hbar;
    P.setZero(contacts());
    auto&& v = scratch_.get(&scratch::v);
    auto&& vt = scratch_.get(&scratch::vt);
    auto&& qt = scratch_.get(&scratch::qt);
    auto&& F = scratch_.get(&scratch::F);
    auto&& dv = scratch_.get(&scratch::dv);
    auto&& r = scratch_.get(&scratch::r);
    auto&& v_free = scratch_.get(&scratch::v_free);
    auto&& v_next = scratch_.get(&scratch::v_next);
    auto&& Mq = scratch_.get(&scratch::Mq);
    auto&& J = scratch_.get(&scratch::J);
    auto&& lu = scratch_.get(&scratch::lu);
    v = xa.v;
    for (int it = 1; it <= p.newton_max_iterations; ++it) {
      ++work.newton_iterations;
      vt = (1.0 - theta) * xa.v + theta * v;
      qt = xa.q + (hbar * theta) * vt;
      mass(qt, Mq);
      // M(q) positive definite: once per window step (the LU of J would accept an indefinite
      // M); the RK stages meet M(q) through the inertia's solve, which checks it.
      if constexpr (!inertia_type::is_constant) {
        if (it == 1) require_positive_definite_mass_matrix(Mq, qt);
      }
      force(tt, qt, vt, F, work);
      J = Mq;
      if constexpr (force_depends_on_state<force_type>()) {
        auto&& Fq = scratch_.get(&scratch::Fq);
        auto&& Fv = scratch_.get(&scratch::Fv);
        force_jacobians(tt, qt, vt, Fq, Fv, work);
        J -= (hbar * theta) * Fv + (hbar * hbar * theta * theta) * Fq;
      }
      lu.compute(J);
      dv = v - xa.v;
      r.noalias() = Mq * dv;
      r -= hbar * F;
      dv = lu.solve(r);
      v_free = v - dv;
      v_next = v_free;
      if (active.any()) {
        const auto& G = jacobian(qt);
        auto&& JiG = scratch_.get(&scratch::JiG);
        auto&& W = scratch_.get(&scratch::W);
        auto&& b = scratch_.get(&scratch::b);
        JiG = lu.solve(G);
        W.noalias() = G.transpose() * JiG;
        b.noalias() = G.transpose() * v_free;
        b += rho.cwiseProduct(Ua);
        auto&& lcp = scratch_.get(&scratch::lcp);
        int count = 0;
        if (!solve_active_lcp<max_active>(backend_, W, b, active, P, work, count, lcp)) {
          return step_status::lcp_failed;
        }
        v_next.noalias() += JiG * P;
      } else {
        P.setZero();
      }
      const double dv_max = (v_next - v).template lpNorm<Eigen::Infinity>();
      v = v_next;
      if (!std::isfinite(dv_max)) return step_status::non_finite;
      if (Model::is_lti ||
          dv_max <= p.newton_tolerance * (1.0 + v.template lpNorm<Eigen::Infinity>())) {
        xb.t = xa.t + hbar;
        xb.v = v;
        xb.q = xa.q + hbar * ((1.0 - theta) * xa.v + theta * v);
        return xb.q.allFinite() && xb.v.allFinite() ? step_status::success
                                                    : step_status::non_finite;
      }
    }
    return step_status::newton_not_converged;
  }

  /// `∂f/∂q`, `∂f/∂v` at (t, q, v): the linear force's −K, −C (no evaluation; zero when
  /// absent), or the policy's Jacobians (counted with jacobian_evaluations when it reports it).
  void force_jacobians(double t, const vec& q, const vec& v, matrix_nn& Fq, matrix_nn& Fv,
                       work_counters& work) const {
    const Eigen::Index n = q.size();
    if constexpr (force_type::is_linear) {
      Fq.setZero(n, n);
      Fv.setZero(n, n);
      if constexpr (force_has_damping<force_type>()) Fv = -model_.force().damping();
      if constexpr (force_has_stiffness<force_type>()) Fq = -model_.force().stiffness();
    } else {
      Fq = model_.force().jacobian_q(t, q, v);
      Fv = model_.force().jacobian_v(t, q, v);
      if constexpr (has_jacobian_evaluations<force_type>::value) {
        work.force_evaluations += model_.force().jacobian_evaluations(n);
      }
    }
  }

  /// `out = M(q)`; a diagonal inertia from its masses (its mass() returns a new matrix).
  void mass(const vec& q, matrix_nn& out) const {
    if constexpr (has_masses<inertia_type>::value) {
      out = model_.inertia().masses().asDiagonal();
    } else {
      out = model_.inertia().mass(q);
    }
  }
  /// `out = M(q) x`; a diagonal inertia by its masses.
  template <class X, class Out>
  void mass_times(const vec& q, const X& x, Out& out) const {
    if constexpr (has_masses<inertia_type>::value) {
      out = model_.inertia().masses().cwiseProduct(x);
    } else {
      out.noalias() = model_.inertia().mass(q) * x;
    }
  }
  /// `out = G_I(q)` (a gsub, sized here, or a view of G_I's size).
  template <class Out>
  void closed_jacobian(const vec& q, const index_list& idx, Out&& out) const {
    const auto& G = jacobian(q);
    out.resize(G.rows(), idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) out.col(k) = G.col(idx(k));
  }

 private:
  // M⁻¹G_I and the Cholesky factor of W = G_IᵀM⁻¹G_I, for the closed set `idx`; cached when M
  // and G are constant (the last closed set), recomputed at each q otherwise (into the same
  // storage: G_I is kept too). Compile-time sizes: bounded objects of the set's size.
  struct bounded_operator {
    gsub Gi, MiG;
    wsub W;
    Eigen::LLT<wsub> llt;
    bool ok = false;
    index_list idx;
    bool valid = false;
    const gsub& mig() const { return MiG; }
    template <class R, class Y>
    void solve(const R& r, Y& y) const {
      y = llt.solve(r);
    }
  };
  // Run-time sizes: n × m and m × m storage sized once (reserve), of which the set's k columns
  // and k × k block are used — factorized in place, the same Cholesky as Eigen::LLT (which
  // would reallocate whenever k changes) — and the set in the first k entries of `set`.
  struct stored_operator {
    matrix_nm Gi, MiG;
    matrix_mm L;
    Eigen::Matrix<Eigen::Index, M, 1> set;
    Eigen::Index k = 0;
    bool ok = false;
    bool valid = false;
    auto mig() const { return MiG.leftCols(k); }
    template <class R, class Y>
    void solve(const R& r, Y& y) const {
      y = r;
      const auto Lk = L.topLeftCorner(k, k);
      Lk.template triangularView<Eigen::Lower>().solveInPlace(y);
      Lk.template triangularView<Eigen::Lower>().adjoint().solveInPlace(y);
    }
  };
  using closed_operator = std::conditional_t<fixed_sizes, bounded_operator, stored_operator>;

  const closed_operator& closed(const vec& q, const index_list& idx) const {
    closed_operator& op = cache_;
    const Eigen::Index k = idx.size();
    if constexpr (fixed_sizes) {
      if constexpr (constant_geometry) {
        if (op.valid && op.idx.size() == k && op.idx == idx) return op;
      }
      closed_jacobian(q, idx, op.Gi);
      op.MiG = model_.inertia().solve(q, op.Gi);
      op.W.noalias() = op.Gi.transpose() * op.MiG;
      op.llt.compute(op.W);
      op.ok = op.llt.info() == Eigen::Success;
      op.idx = idx;
    } else {
      if constexpr (constant_geometry) {
        if (op.valid && op.k == k && op.set.head(k) == idx) return op;
      }
      op.valid = false;
      op.k = k;
      auto Gi = op.Gi.leftCols(k);
      auto MiG = op.MiG.leftCols(k);
      auto W = op.L.topLeftCorner(k, k);
      closed_jacobian(q, idx, Gi);
      MiG = model_.inertia().solve(q, Gi);
      W.noalias() = Gi.transpose() * MiG;
      const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(W);  // in place: W holds the factor
      op.ok = llt.info() == Eigen::Success;
      op.set.head(k) = idx;
    }
    op.valid = true;
    return op;
  }

  // Run-time sizes: the scratch of every operation at its size (n, m, n×m, m×m; the LCPs' for
  // all m contacts active at once), the closed operator's storage, and the vectors of each
  // closed-set size k = 0 … m (O(m²) entries), so that no later step allocates.
  void reserve() {
    const Eigen::Index n = dofs();
    const Eigen::Index m = contacts();
    scratch& s = scratch_.kept();
    for (vec* x : {&s.F, &s.MiF, &s.v, &s.vt, &s.qt, &s.dv, &s.r, &s.v_free, &s.v_next}) {
      x->resize(n);
    }
    for (cvec* x : {&s.g, &s.U, &s.a, &s.z, &s.b, &s.c, &s.scale}) x->resize(m);
    s.candidate.resize(m);
    s.MiG.resize(n, m);
    s.JiG.resize(n, m);
    s.W.resize(m, m);
    for (matrix_nn* x : {&s.Mq, &s.J, &s.Fq, &s.Fv}) x->resize(n, n);
    s.lu = Eigen::PartialPivLU<matrix_nn>(n);
    reserve_active_lcp(backend_, s.lcp, m);
    cache_.Gi.resize(n, m);
    cache_.MiG.resize(n, m);
    cache_.L.resize(m, m);
    cache_.set.resize(m);
    sized_.reserve(m, [](Eigen::Index k, sized_scratch& z) {
      z.li.resize(k);
      z.y.resize(k);
      z.idx.resize(k);
    });
  }

  /// The intermediate results of the operations above (see work_storage); a member is used by
  /// one operation at a time (classify calls project, which uses only `c` and sized ones).
  struct scratch {
    vec F, MiF;                            // force and M⁻¹ force
    cvec g, U, a, z, b, c;                 // per contact: gap, Gᵀv, free acceleration, LCP
    cvec scale;                            // classify's acceleration scales
    mask candidate;                        // classify's closing candidates
    matrix_nm MiG, JiG;                    // M⁻¹G (classify), J⁻¹G (moreau_window)
    matrix_mm W;                           // the Delassus matrix of an LCP
    vec v, vt, qt, dv, r, v_free, v_next;  // moreau_window's Newton on v
    matrix_nn Mq, J, Fq, Fv;               // its iteration matrix
    Eigen::PartialPivLU<matrix_nn> lu;     // and its factorization (compute() reuses storage)
    active_lcp_workspace<max_active> lcp;  // the LCPs' active-set extraction
  };
  /// Those sized by the closed set: its entries of a vector, W_I⁻¹ times them, its indices.
  struct sized_scratch {
    lsub li, y;
    index_list idx;
  };

  Model model_;
  Backend backend_;
  // The constant load of a linear force (see force()).
  std::conditional_t<force_load_is_constant<force_type>(), vec, char> load_{};
  mutable work_storage<scratch, fixed_sizes> scratch_;
  mutable sized_work_storage<sized_scratch, fixed_sizes> sized_;
  mutable closed_operator cache_;
};

}  // namespace nsts::detail
