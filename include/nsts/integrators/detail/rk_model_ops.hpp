#pragma once
/// @file
/// What the RK–Moreau hybrids ask of a model: forces (counted), the index-1 acceleration on a
/// set of closed contacts (62) with the curvature term, the closing rule of SPEC §6 with the
/// acceleration-level LCP (63), the projection onto the closed contacts' manifold, and the
/// Moreau step across a critical window with a given set of active contacts.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/integrators/detail/active_lcp.hpp>
#include <nsts/integrators/detail/rk_parameters.hpp>
#include <nsts/model/concepts.hpp>
#include <type_traits>
#include <utility>

namespace nsts::detail {

/// Storage order Eigen accepts for a matrix bounded by MaxRows × MaxCols (row vectors must be
/// row-major).
template <int MaxRows, int MaxCols>
constexpr int rk_storage() {
  return (MaxRows == 1 && MaxCols != 1) ? Eigen::RowMajor : Eigen::ColMajor;
}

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
  using state_type = state<N>;
  using force_type = typename Model::force_type;
  using constraints_type = typename Model::constraints_type;
  static constexpr bool constant_geometry =
      Model::inertia_type::is_constant && constraints_type::is_linear;
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  rk_model_ops(Model model, Backend backend)
      : model_(std::move(model)), backend_(std::move(backend)) {}

  const Model& model() const noexcept { return model_; }
  Eigen::Index dofs() const noexcept { return model_.dofs(); }
  Eigen::Index contacts() const noexcept { return model_.contacts(); }

  vec force(double t, const vec& q, const vec& v, work_counters& w) const {
    ++w.force_evaluations;
    return model_.force()(t, q, v);
  }
  cvec gap(const vec& q) const { return model_.constraints().gap(q); }
  matrix_nm jacobian(const vec& q) const { return model_.constraints().jacobian(q); }
  cvec local_velocity(const vec& q, const vec& v) const {
    return model_.constraints().jacobian(q).transpose() * v;
  }

  /// `(d/dt G)ᵀ v` per contact, i.e. `vᵀ ∇²g^α v`: zero for linear constraints, the policy's
  /// `curvature(q, v)` when it has one, else a fourth-order central difference of G along v
  /// (step ε^{1/5}·max(1, ‖q‖∞)/‖v‖∞, four Jacobian evaluations, relative error about
  /// ε^{4/5} ≈ 3e-13: below the Newton tolerance of the stages).
  cvec curvature(const vec& q, const vec& v) const {
    if constexpr (constraints_type::is_linear) {
      return cvec::Zero(contacts());
    } else if constexpr (has_curvature<constraints_type>::value) {
      return model_.constraints().curvature(q, v);
    } else {
      const double vn = v.template lpNorm<Eigen::Infinity>();
      if (!(vn > 0.0)) return cvec::Zero(contacts());
      const double d =
          std::pow(eps, 0.2) * std::max(1.0, q.template lpNorm<Eigen::Infinity>()) / vn;
      const matrix_nm D = 8.0 * (jacobian(q + d * v) - jacobian(q - d * v)) -
                          (jacobian(q + 2.0 * d * v) - jacobian(q - 2.0 * d * v));
      return D.transpose() * v / (12.0 * d);
    }
  }

  static index_list indices(const mask& m) {
    index_list idx(m.count());
    Eigen::Index k = 0;
    for (Eigen::Index a = 0; a < m.size(); ++a)
      if (m(a)) idx(k++) = a;
    return idx;
  }

  static gsub columns(const matrix_nm& G, const index_list& idx) {
    gsub Gi(G.rows(), idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) Gi.col(k) = G.col(idx(k));
    return Gi;
  }

  template <class V>
  static lsub entries(const V& x, const index_list& idx) {
    lsub r(idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) r(k) = x(idx(k));
    return r;
  }

  /// Index-1 acceleration on the closed contacts `idx` (62)–(64):
  ///     M a = force + G_I λ,   G_Iᵀ a + (d/dt G_I)ᵀ v = 0,
  /// i.e. `W λ = −(G_Iᵀ M⁻¹ force + c_I)` with `W = G_Iᵀ M⁻¹ G_I` (Cholesky; G_I must have full
  /// column rank). Returns false when W is not positive definite.
  bool acceleration(double t, const vec& q, const vec& v, const index_list& idx, vec& a,
                    lsub& lambda, work_counters& w) const {
    const vec F = force(t, q, v, w);
    const vec MiF = model_.inertia().solve(q, F);
    lambda.resize(idx.size());
    if (idx.size() == 0) {
      a = MiF;
      return true;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return false;
    lsub rhs = -entries(vec_t_G(q, MiF), idx);
    if constexpr (!constraints_type::is_linear) rhs -= entries(curvature(q, v), idx);
    lambda = op.llt.solve(rhs);
    a = MiF + op.MiG * lambda;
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
    const cvec g = gap(x.q);
    const matrix_nm G = jacobian(x.q);
    const cvec U = G.transpose() * x.v;
    const vec F = force(x.t, x.q, x.v, work);
    const cvec a = G.transpose() * model_.inertia().solve(x.q, F) + curvature(x.q, x.v);
    const double floor_u = 64.0 * eps * std::max(1.0, x.v.template lpNorm<Eigen::Infinity>());
    const double floor_g = 64.0 * eps * std::max(1.0, x.q.template lpNorm<Eigen::Infinity>());
    mask candidate(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      const double an = std::abs(a(k));
      const double eps_u = p.closing_velocity_factor * w * an + floor_u;
      const double eps_g = p.closing_gap_factor * w * (w * an + std::abs(U(k))) + floor_g;
      candidate(k) = g(k) <= eps_g && std::abs(U(k)) <= eps_u;
    }
    if (!candidate.any()) return step_status::success;
    const auto W = (G.transpose() * model_.inertia().solve(x.q, G)).eval();
    cvec z = cvec::Zero(m);
    int count = 0;
    if (!solve_active_lcp<max_active>(backend_, W, a, candidate, z, work, count)) {
      return step_status::lcp_failed;
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      if (!candidate(k)) continue;
      double row = std::abs(a(k));
      for (Eigen::Index j = 0; j < m; ++j) row += std::abs(W(k, j) * z(j));
      const double scale = row / W(k, k);
      if (z(k) > 64.0 * eps * scale) {
        closed(k) = true;
        lambda(k) = z(k);
        lambda_scale(k) = scale;
      }
    }
    return project(x.q, x.v, indices(closed), p);
  }

  /// Projects (q, v) onto `g_I(q) = 0`, `G_Iᵀ v = 0` in the kinetic metric:
  /// `q ← q − M⁻¹G_I W⁻¹ g_I` (iterated for nonlinear g), then `v ← v − M⁻¹G_I W⁻¹ G_Iᵀ v`.
  step_status project(vec& q, vec& v, const index_list& idx, const rk_moreau_parameters& p) const {
    if (idx.size() == 0) return step_status::success;
    if constexpr (constraints_type::is_linear) {
      const closed_operator& op = closed(q, idx);
      if (!op.ok) return step_status::projection_failed;
      q -= op.MiG * op.llt.solve(entries(gap(q), idx));
    } else {
      bool converged = false;
      for (int it = 0; it < p.projection_max_iterations; ++it) {
        const lsub gi = entries(gap(q), idx);
        double gmax = 0.0;  // (a loop: GCC 12 misreads Eigen's reduction on bounded vectors)
        for (Eigen::Index k = 0; k < gi.size(); ++k) gmax = std::max(gmax, std::abs(gi(k)));
        if (gmax <= p.projection_tolerance * std::max(1.0, q.template lpNorm<Eigen::Infinity>())) {
          converged = true;
          break;
        }
        const closed_operator& op = closed(q, idx);
        if (!op.ok) return step_status::projection_failed;
        q -= op.MiG * op.llt.solve(gi);
      }
      if (!converged) return step_status::projection_failed;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return step_status::projection_failed;
    const lsub Ui = entries(local_velocity(q, v), idx);
    v -= op.MiG * op.llt.solve(Ui);
    return q.allFinite() && v.allFinite() ? step_status::success : step_status::non_finite;
  }

  /// One Moreau–Jean step (SPEC §2) from `xa` over `hbar` with θ = `theta` and the contacts
  /// `active` in the impact LCP `0 ≤ U_b + ρ U_a ⊥ P ≥ 0` (forced: no gap prediction here, the
  /// caller chose the set). Newton on v_b with J = M − hθ ∂f/∂v − h²θ² ∂f/∂q at the θ-point
  /// (exact, hence one iteration, for LTI models). Writes `xb` and the impulses `P`.
  step_status moreau_window(const state_type& xa, double hbar, double theta, const mask& active,
                            const rk_moreau_parameters& p, state_type& xb, cvec& P,
                            work_counters& work) const {
    const cvec Ua = local_velocity(xa.q, xa.v);
    const auto& rho = model_.impact_law().restitution();
    const double tt = xa.t + theta * hbar;
    P.setZero(contacts());
    vec v = xa.v;
    for (int it = 1; it <= p.newton_max_iterations; ++it) {
      ++work.newton_iterations;
      const vec vt = (1.0 - theta) * xa.v + theta * v;
      const vec qt = xa.q + (hbar * theta) * vt;
      const matrix_nn Mq = model_.inertia().mass(qt);
      const vec F = force(tt, qt, vt, work);
      matrix_nn J = Mq;
      if constexpr (force_depends_on_state<force_type>()) {
        matrix_nn Fq, Fv;
        force_jacobians(tt, qt, vt, Fq, Fv, work);
        J -= (hbar * theta) * Fv + (hbar * hbar * theta * theta) * Fq;
      }
      const Eigen::PartialPivLU<matrix_nn> lu(J);
      const vec v_free = v - lu.solve(vec(Mq * (v - xa.v) - hbar * F));
      vec v_next = v_free;
      if (active.any()) {
        const matrix_nm G = jacobian(qt);
        const matrix_nm JiG = lu.solve(G);
        const auto W = (G.transpose() * JiG).eval();
        const cvec b = G.transpose() * v_free + rho.cwiseProduct(Ua);
        int count = 0;
        if (!solve_active_lcp<max_active>(backend_, W, b, active, P, work, count)) {
          return step_status::lcp_failed;
        }
        v_next += JiG * P;
      } else {
        P.setZero();
      }
      const double dv = (v_next - v).template lpNorm<Eigen::Infinity>();
      v = v_next;
      if (!std::isfinite(dv)) return step_status::non_finite;
      if (Model::is_lti ||
          dv <= p.newton_tolerance * (1.0 + v.template lpNorm<Eigen::Infinity>())) {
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

  /// `M(q)`.
  matrix_nn mass(const vec& q) const { return model_.inertia().mass(q); }
  /// `G_I(q)`.
  gsub closed_jacobian(const vec& q, const index_list& idx) const {
    return columns(jacobian(q), idx);
  }

 private:
  // M⁻¹G_I and the Cholesky factor of W = G_IᵀM⁻¹G_I; cached per closed set when M and G are
  // constant, recomputed at each q otherwise.
  struct closed_operator {
    gsub MiG;
    Eigen::LLT<wsub> llt;
    bool ok = false;
  };

  // Gᵀ x for all contacts.
  cvec vec_t_G(const vec& q, const vec& x) const { return jacobian(q).transpose() * x; }

  const closed_operator& closed(const vec& q, const index_list& idx) const {
    if constexpr (constant_geometry) {
      if (cache_valid_ && cache_idx_.size() == idx.size() && cache_idx_ == idx) return cache_;
    }
    const gsub Gi = columns(jacobian(q), idx);
    cache_.MiG = model_.inertia().solve(q, Gi);
    const wsub W = Gi.transpose() * cache_.MiG;
    cache_.llt.compute(W);
    cache_.ok = cache_.llt.info() == Eigen::Success;
    cache_idx_ = idx;
    cache_valid_ = true;
    return cache_;
  }

  Model model_;
  Backend backend_;
  mutable closed_operator cache_;
  mutable index_list cache_idx_;
  mutable bool cache_valid_ = false;
};

}  // namespace nsts::detail
