#pragma once
/// @file
/// One RK step of the index-1 dynamics with a constant set of closed contacts (SPEC §6, (64)):
/// the fully implicit stage solver (Newton on the stage accelerations and multipliers) and the
/// half-explicit one (explicit stages, multipliers from the acceleration-level problem).

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrators/detail/rk_model_ops.hpp>
#include <nsts/integrators/detail/rk_parameters.hpp>

namespace nsts::detail {

/// A²  (row-major, s×s) and bᵀA of a tableau, at compile time: with V_i = v + τ Σ a_ij K_j,
/// Q_i = q + τ c_i v + τ² (A² K)_i and q₁ = q + τ v + τ² (bᵀA K).
template <class T>
constexpr std::array<double, T::stages * T::stages> tableau_a_squared() {
  std::array<double, T::stages * T::stages> r{};
  for (int i = 0; i < T::stages; ++i) {
    for (int j = 0; j < T::stages; ++j) {
      double sum = 0.0;
      for (int k = 0; k < T::stages; ++k) sum += T::A[i][k] * T::A[k][j];
      r[static_cast<std::size_t>(i * T::stages + j)] = sum;
    }
  }
  return r;
}

template <class T>
constexpr std::array<double, T::stages> tableau_b_a() {
  std::array<double, T::stages> r{};
  for (int j = 0; j < T::stages; ++j) {
    double sum = 0.0;
    for (int i = 0; i < T::stages; ++i) sum += T::b[i] * T::A[i][j];
    r[static_cast<std::size_t>(j)] = sum;
  }
  return r;
}

/// An acceleration and the multipliers of the closed contacts at one state.
template <class Ops>
struct rk_acceleration {
  typename Ops::vec a;
  typename Ops::lsub lambda;
};

/// The end of one RK step; `has_end_acceleration` when the method gave the acceleration and the
/// multipliers at the end state for free (stiffly accurate tableaux: the last stage).
template <class Ops>
struct rk_step_output {
  typename Ops::vec q, v;
  bool has_end_acceleration = false;
  rk_acceleration<Ops> end;
};

/// Fully implicit stages: unknowns z = (K_1 … K_s, λ_1 … λ_s), residual
///     R_i^K = M(Q_i) K_i − force(t_i, Q_i, V_i) − G_I(Q_i) λ_i,
///     R_i^λ = G_I(Q_i)ᵀ K_i + (d/dt G_I)ᵀ V_i,
/// simplified Newton with the iteration matrix at the step's start,
///     [ δ_ij M − τ a_ij ∂f/∂v − τ² (A²)_ij ∂f/∂q    −δ_ij G_I ]
///     [ δ_ij G_Iᵀ                                    0         ],
/// which is the exact Jacobian of an LTI model: one iteration then solves the stages exactly.
/// The factorization is reused while (τ, I) do not change (LTI: always valid; otherwise a
/// Newton failure with a reused matrix retries once with a fresh one).
template <class Model, class Backend, class Tableau>
class rk_implicit_stages {
 public:
  using ops_type = rk_model_ops<Model, Backend>;
  using vec = typename ops_type::vec;
  using lsub = typename ops_type::lsub;
  using mask = typename ops_type::mask;
  using index_list = typename ops_type::index_list;
  using matrix_nn = typename ops_type::matrix_nn;
  using state_type = typename ops_type::state_type;
  static constexpr int s = Tableau::stages;
  static constexpr int N = ops_type::N;
  static constexpr int M = ops_type::M;
  static constexpr int zmax = (N == dynamic || M == dynamic) ? Eigen::Dynamic : s * (N + M);
  using zvec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, zmax, 1>;
  using jmat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, zmax, zmax>;
  static constexpr auto A2 = tableau_a_squared<Tableau>();
  static constexpr auto bA = tableau_b_a<Tableau>();
  /// The implicit solver needs the start acceleration as Newton's initial guess (nonlinear
  /// models only).
  static constexpr bool needs_start_acceleration = !Model::is_lti;

  /// One step of length τ from `x` with the closed contacts `idx` (`key` the same set as a
  /// mask). `start` is the acceleration at `x` (used when needs_start_acceleration).
  step_status integrate(const ops_type& ops, const rk_moreau_parameters& p, const state_type& x,
                        const index_list& idx, const mask& key, double tau,
                        const rk_acceleration<ops_type>* start, rk_step_output<ops_type>& out,
                        work_counters& work) {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    const Eigen::Index nz = s * (n + k);
    const bool reusable =
        jac_valid_ && jac_tau_ == tau && jac_key_.size() == key.size() && (jac_key_ == key).all();
    bool fresh = false;
    if (!reusable) {
      build_jacobian(ops, x, idx, key, tau, work);
      fresh = true;
    }
    for (int attempt = 0; attempt < 2; ++attempt) {
      zvec z = zvec::Zero(nz);
      if constexpr (!Model::is_lti) {
        if (start != nullptr) {
          for (int i = 0; i < s; ++i) {
            z.segment(i * n, n) = start->a;
            if (k > 0) z.segment(s * n + i * k, k) = start->lambda;
          }
        }
      }
      bool converged = false;
      double prev = std::numeric_limits<double>::infinity();
      for (int it = 1; it <= p.newton_max_iterations; ++it) {
        ++work.newton_iterations;
        const zvec R = residual(ops, x, idx, tau, z, work);
        const zvec dz = lu_.solve(-R);
        z += dz;
        if (!dz.allFinite()) break;
        if constexpr (Model::is_lti) {
          converged = true;
          break;
        } else {
          const double d = dz.head(s * n).template lpNorm<Eigen::Infinity>();
          if (d <= p.newton_tolerance * (1.0 + z.head(s * n).template lpNorm<Eigen::Infinity>())) {
            converged = true;
            break;
          }
          if (it > 1 && d > prev) break;  // diverging
          prev = d;
        }
      }
      if (converged && z.allFinite()) {
        finish(x, idx, tau, z, out);
        return out.q.allFinite() && out.v.allFinite() ? step_status::success
                                                      : step_status::non_finite;
      }
      if (fresh) break;
      build_jacobian(ops, x, idx, key, tau, work);
      fresh = true;
    }
    jac_valid_ = false;
    return step_status::newton_not_converged;
  }

 private:
  void build_jacobian(const ops_type& ops, const state_type& x, const index_list& idx,
                      const mask& key, double tau, work_counters& work) {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    const Eigen::Index nz = s * (n + k);
    const matrix_nn M0 = ops.mass(x.q);
    matrix_nn Fq, Fv;
    ops.force_jacobians(x.t, x.q, x.v, Fq, Fv, work);
    const auto G0 = ops.closed_jacobian(x.q, idx);
    jmat J = jmat::Zero(nz, nz);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) {
        auto blk = J.block(i * n, j * n, n, n);
        blk = (-tau * Tableau::A[i][j]) * Fv -
              (tau * tau * A2[static_cast<std::size_t>(i * s + j)]) * Fq;
        if (i == j) blk += M0;
      }
      if (k > 0) {
        J.block(i * n, s * n + i * k, n, k) = -G0;
        J.block(s * n + i * k, i * n, k, n) = G0.transpose();
      }
    }
    lu_.compute(J);
    jac_valid_ = true;
    jac_tau_ = tau;
    jac_key_ = key;
  }

  zvec residual(const ops_type& ops, const state_type& x, const index_list& idx, double tau,
                const zvec& z, work_counters& work) const {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    zvec R(s * (n + k));
    for (int i = 0; i < s; ++i) {
      vec Vi = x.v;
      vec Qi = x.q + (tau * Tableau::c[i]) * x.v;
      for (int j = 0; j < s; ++j) {
        Vi += (tau * Tableau::A[i][j]) * z.segment(j * n, n);
        Qi += (tau * tau * A2[static_cast<std::size_t>(i * s + j)]) * z.segment(j * n, n);
      }
      const vec Fi = ops.force(x.t + Tableau::c[i] * tau, Qi, Vi, work);
      const vec Ki = z.segment(i * n, n);
      vec RK = ops.mass(Qi) * Ki - Fi;
      if (k > 0) {
        const auto Gi = ops.closed_jacobian(Qi, idx);
        const lsub li = z.segment(s * n + i * k, k);
        RK -= Gi * li;
        lsub Rl = Gi.transpose() * Ki;
        if constexpr (!Model::constraints_type::is_linear) {
          Rl += ops_type::entries(ops.curvature(Qi, Vi), idx);
        }
        R.segment(s * n + i * k, k) = Rl;
      }
      R.segment(i * n, n) = RK;
    }
    return R;
  }

  void finish(const state_type& x, const index_list& idx, double tau, const zvec& z,
              rk_step_output<ops_type>& out) const {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    out.q = x.q + tau * x.v;
    out.v = x.v;
    for (int i = 0; i < s; ++i) {
      out.q += (tau * tau * bA[static_cast<std::size_t>(i)]) * z.segment(i * n, n);
      out.v += (tau * Tableau::b[i]) * z.segment(i * n, n);
    }
    out.has_end_acceleration = Tableau::stiffly_accurate;
    if constexpr (Tableau::stiffly_accurate) {
      out.end.a = z.segment((s - 1) * n, n);
      out.end.lambda = z.segment(s * n + (s - 1) * k, k);
    }
  }

  Eigen::PartialPivLU<jmat> lu_;
  bool jac_valid_ = false;
  double jac_tau_ = 0.0;
  mask jac_key_;
};

/// Half-explicit stages (explicit tableau): for i = 1 … s,
///     V_i = v + τ Σ_{j<i} a_ij K_j,  Q_i = q + τ Σ_{j<i} a_ij V_j,
///     (K_i, λ_i) from the acceleration-level problem on I at (t_i, Q_i, V_i),
/// then q₁ = q + τ Σ b_i V_i, v₁ = v + τ Σ b_i K_i. The first stage is the acceleration at the
/// start (c₁ = 0), which the caller caches from the previous step's end.
template <class Model, class Backend, class Tableau>
class rk_explicit_stages {
  static_assert(Tableau::is_explicit,
                "half_explicit_rk_moreau needs an explicit tableau (A strictly lower triangular)");

 public:
  using ops_type = rk_model_ops<Model, Backend>;
  using vec = typename ops_type::vec;
  using lsub = typename ops_type::lsub;
  using mask = typename ops_type::mask;
  using index_list = typename ops_type::index_list;
  using state_type = typename ops_type::state_type;
  static constexpr int s = Tableau::stages;
  static constexpr bool needs_start_acceleration = true;

  step_status integrate(const ops_type& ops, const rk_moreau_parameters& /*p*/, const state_type& x,
                        const index_list& idx, const mask& /*key*/, double tau,
                        const rk_acceleration<ops_type>* start, rk_step_output<ops_type>& out,
                        work_counters& work) {
    std::array<vec, static_cast<std::size_t>(s)> K;
    std::array<vec, static_cast<std::size_t>(s)> V;
    lsub lambda;
    K[0] = start->a;
    lambda = start->lambda;
    V[0] = x.v;
    for (int i = 1; i < s; ++i) {
      vec Vi = x.v;
      vec Qi = x.q;
      for (int j = 0; j < i; ++j) {
        Vi += (tau * Tableau::A[i][j]) * K[static_cast<std::size_t>(j)];
        Qi += (tau * Tableau::A[i][j]) * V[static_cast<std::size_t>(j)];
      }
      V[static_cast<std::size_t>(i)] = Vi;
      if (!ops.acceleration(x.t + Tableau::c[i] * tau, Qi, Vi, idx, K[static_cast<std::size_t>(i)],
                            lambda, work)) {
        return step_status::lcp_failed;
      }
    }
    out.q = x.q;
    out.v = x.v;
    for (int i = 0; i < s; ++i) {
      out.q += (tau * Tableau::b[i]) * V[static_cast<std::size_t>(i)];
      out.v += (tau * Tableau::b[i]) * K[static_cast<std::size_t>(i)];
    }
    out.has_end_acceleration = Tableau::stiffly_accurate;
    if constexpr (Tableau::stiffly_accurate) {
      out.end.a = K[static_cast<std::size_t>(s - 1)];
      out.end.lambda = lambda;
    }
    return out.q.allFinite() && out.v.allFinite() ? step_status::success : step_status::non_finite;
  }
};

}  // namespace nsts::detail
