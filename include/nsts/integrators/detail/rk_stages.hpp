#pragma once
/// @file
/// One RK step of the index-1 dynamics with a constant set of closed contacts (the paper's (64)):
/// the fully implicit stage solver (Newton on the stage accelerations and multipliers) and the
/// half-explicit one (explicit stages, multipliers from the acceleration-level problem).
/// Their vectors and matrices come from a work_storage (kept and reused with run-time sizes).

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/integrators/model_operations.hpp>
#include <nsts/integrators/rk_moreau_parameters.hpp>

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

/// LU factorization with partial pivoting of the square `A` in place, row j swapped with row
/// `pivots(j)` at step j (the first largest entry of a column as pivot; a zero column is left
/// as is, as in Eigen::PartialPivLU). Up to size 16 it is PartialPivLU's unblocked elimination
/// (the same numbers); beyond, panels of 16 columns (the panel eliminated with its rows swapped
/// in full, then U₁₂ = L₁₁⁻¹A₁₂ and A₂₂ −= L₂₁U₁₂), whose products Eigen runs from stack
/// buffers up to a size of about 1000. Written for run-time sizes, where A is a view of storage
/// kept for the largest size and PartialPivLU would reallocate its permutation at every change
/// of size.
template <class MatA, class Pivots>
void lu_in_place(MatA&& A, Pivots&& pivots) {
  constexpr Eigen::Index panel = 16;
  const Eigen::Index n = A.rows();
  for (Eigen::Index k = 0; k < n; k += panel) {
    const Eigen::Index b = std::min(panel, n - k);
    for (Eigen::Index j = k; j < k + b; ++j) {
      const Eigen::Index below = n - j - 1;
      Eigen::Index p = 0;
      const double biggest = A.col(j).tail(n - j).cwiseAbs().maxCoeff(&p);
      p += j;
      pivots(j) = p;
      if (biggest != 0.0) {
        if (p != j) A.row(j).swap(A.row(p));
        A.col(j).tail(below) /= A(j, j);
      }
      const Eigen::Index right = k + b - j - 1;  // the panel's columns right of j
      if (below > 0 && right > 0) {
        A.block(j + 1, j + 1, below, right).noalias() -=
            A.col(j).tail(below) * A.row(j).segment(j + 1, right);
      }
    }
    const Eigen::Index rest = n - k - b;
    if (rest > 0) {
      A.block(k, k, b, b).template triangularView<Eigen::UnitLower>().solveInPlace(
          A.block(k, k + b, b, rest));
      A.bottomRightCorner(rest, rest).noalias() -=
          A.block(k + b, k, rest, b) * A.block(k, k + b, b, rest);
    }
  }
}

/// `x ← A⁻¹ x` with the factors and row swaps of lu_in_place (PartialPivLU's solve: the swaps,
/// then the unit lower and the upper triangular solves).
template <class MatLU, class Pivots, class Vec>
void lu_solve_in_place(const MatLU& lu, const Pivots& pivots, Vec& x) {
  for (Eigen::Index j = 0; j < lu.rows(); ++j) {
    if (pivots(j) != j) std::swap(x(j), x(pivots(j)));
  }
  lu.template triangularView<Eigen::UnitLower>().solveInPlace(x);
  lu.template triangularView<Eigen::Upper>().solveInPlace(x);
}

/// An acceleration and the multipliers of the closed contacts at one state.
template <class Ops>
struct rk_acceleration {
  typename Ops::vector_type a;
  typename Ops::closed_vector lambda;
};

/// The end of one RK step; `has_end_acceleration` when the method gave the acceleration and the
/// multipliers at the end state for free (stiffly accurate tableaux: the last stage).
template <class Ops>
struct rk_step_output {
  typename Ops::vector_type q, v;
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
  using ops_type = model_operations<Model>;
  using vec = typename ops_type::vector_type;
  using lsub = typename ops_type::closed_vector;
  using mask = typename ops_type::contact_mask;
  using index_list = typename ops_type::index_list;
  using matrix_nn = typename ops_type::matrix_nn;
  using gsub = typename ops_type::closed_jacobian_matrix;
  using cvec = typename ops_type::contact_vector;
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

  /// Run-time sizes: sizes a stage's vectors and matrices (n, n×n), the iteration matrix's
  /// storage for m closed contacts and the Newton vectors of each closed-set size k = 0 … m
  /// (O(s·m·(n + m)) entries, less than the matrix's s²(n + m)²) ahead.
  void reserve(Eigen::Index n, Eigen::Index m) {
    workspace& w = ws_.kept();
    for (vec* x : {&w.Vi, &w.Qi, &w.Ki, &w.F, &w.RK}) x->resize(n);
    for (matrix_nn* x : {&w.M0, &w.Fq, &w.Fv}) x->resize(n, n);
    jac_key_.resize(m);
    lu_data_.resize(s * (n + m), s * (n + m));
    pivots_.resize(s * (n + m));
    g_data_.resize(n, m);
    sized_.reserve(m, [n](Eigen::Index k, sized_workspace& z) {
      for (zvec* x : {&z.z, &z.R, &z.dz}) x->resize(s * (n + k));
      z.li.resize(k);
      z.Rl.resize(k);
    });
  }

  /// One step of length τ from `x` with the closed contacts `idx` (`key` the same set as a
  /// mask). `start` is the acceleration at `x` (used when needs_start_acceleration).
  step_status integrate(const ops_type& ops, const rk_moreau_parameters& p, const state_type& x,
                        const index_list& idx, const mask& key, double tau,
                        const rk_acceleration<ops_type>* start, rk_step_output<ops_type>& out,
                        work_counters& work) {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    const Eigen::Index nz = s * (n + k);
    if constexpr (decoupled_free_stages) {
      if (k == 0) return integrate_free(ops, x, tau, out, work);
    }
    const bool reusable =
        jac_valid_ && jac_tau_ == tau && jac_key_.size() == key.size() && (jac_key_ == key).all();
    bool fresh = false;
    if (!reusable) {
      build_jacobian(ops, x, idx, key, tau, work);
      fresh = true;
    }
    auto&& z = sized_.get(&sized_workspace::z, k);
    auto&& R = sized_.get(&sized_workspace::R, k);
    auto&& dz = sized_.get(&sized_workspace::dz, k);
    for (int attempt = 0; attempt < 2; ++attempt) {
      z.setZero(nz);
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
        residual(ops, x, idx, tau, z, R, work);
        // dz = J⁻¹R, z −= dz: the numbers of z += J⁻¹(−R) (the solve is odd in its right-hand
        // side, rounding included) without a negated copy of R.
        solve(nz, R, dz);
        z -= dz;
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

  /// Drops the cached iteration matrix (the next step factorizes its own).
  void reset() noexcept { jac_valid_ = false; }

 private:
  // A constant inertia and a force of the time alone: with no closed contact the iteration
  // matrix is block diagonal, δ_ij M, and the stages decouple into M K_i = f(t_i). One pass
  // solves them (the one Newton iteration from z = 0 of the general path, without assembling
  // or factorizing the s·n × s·n matrix: for a diagonal inertia the same numbers).
  static constexpr bool decoupled_free_stages =
      Model::inertia_type::is_constant &&
      !force_depends_on_state<typename Model::force_type>();

  step_status integrate_free(const ops_type& ops, const state_type& x, double tau,
                             rk_step_output<ops_type>& out, work_counters& work) {
    const Eigen::Index n = x.q.size();
    auto&& z = sized_.get(&sized_workspace::z, 0);
    auto&& Fi = ws_.get(&workspace::F);
    z.resize(s * n);
    ++work.newton_iterations;
    for (int i = 0; i < s; ++i) {
      ops.force(x.t + Tableau::c[i] * tau, x.q, x.v, Fi, work);
      // (a segment of compile-time size N: see build_jacobian)
      z.template segment<N>(i * n, n) = ops.model().inertia().solve(x.q, Fi);
    }
    if (!z.allFinite()) {
      jac_valid_ = false;
      return step_status::newton_not_converged;
    }
    finish(x, index_list(), tau, z, out);
    return out.q.allFinite() && out.v.allFinite() ? step_status::success
                                                  : step_status::non_finite;
  }

  void build_jacobian(const ops_type& ops, const state_type& x, const index_list& idx,
                      const mask& key, double tau, work_counters& work) {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    const Eigen::Index nz = s * (n + k);
    auto&& M0 = ws_.get(&workspace::M0);
    auto&& Fq = ws_.get(&workspace::Fq);
    auto&& Fv = ws_.get(&workspace::Fv);
    auto&& G0 = g_storage(k);
    auto&& J = jacobian_storage(nz);
    ops.mass(x.q, M0);
    ops.force_jacobians(x.t, x.q, x.v, Fq, Fv, work);
    ops.closed_jacobian(x.q, idx, G0);
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) {
        // n × n, of compile-time size N when N is fixed (GCC 12 reads a dynamic-size block's
        // source through 2-wide packets in code it cannot prove dead: -Warray-bounds on 1×1).
        auto blk = J.template block<N, N>(i * n, j * n, n, n);
        blk = (-tau * Tableau::A[i][j]) * Fv -
              (tau * tau * A2[static_cast<std::size_t>(i * s + j)]) * Fq;
        if (i == j) blk += M0;
      }
      if (k > 0) {
        J.block(i * n, s * n + i * k, n, k) = -G0;
        J.block(s * n + i * k, i * n, k, n) = G0.transpose();
      }
    }
    if constexpr (ops_type::fixed_sizes) {
      lu_.compute(J);
    } else {
      lu_in_place(J, pivots_.head(nz));
    }
    jac_valid_ = true;
    jac_tau_ = tau;
    jac_key_ = key;
  }

  // R = the residual (R^K, R^λ) of the class comment at the unknowns z.
  void residual(const ops_type& ops, const state_type& x, const index_list& idx, double tau,
                const zvec& z, zvec& R, work_counters& work) {
    const Eigen::Index n = x.q.size();
    const Eigen::Index k = idx.size();
    auto&& Vi = ws_.get(&workspace::Vi);
    auto&& Qi = ws_.get(&workspace::Qi);
    auto&& Ki = ws_.get(&workspace::Ki);
    auto&& Fi = ws_.get(&workspace::F);
    auto&& RK = ws_.get(&workspace::RK);
    auto&& Gi = g_storage(k);
    auto&& li = sized_.get(&sized_workspace::li, k);
    auto&& Rl = sized_.get(&sized_workspace::Rl, k);
    R.resize(s * (n + k));
    for (int i = 0; i < s; ++i) {
      Vi = x.v;
      Qi = x.q + (tau * Tableau::c[i]) * x.v;
      for (int j = 0; j < s; ++j) {
        Vi += (tau * Tableau::A[i][j]) * z.segment(j * n, n);
        Qi += (tau * tau * A2[static_cast<std::size_t>(i * s + j)]) * z.segment(j * n, n);
      }
      ops.force(x.t + Tableau::c[i] * tau, Qi, Vi, Fi, work);
      Ki = z.segment(i * n, n);
      ops.mass_times(Qi, Ki, RK);
      RK -= Fi;
      if (k > 0) {
        ops.closed_jacobian(Qi, idx, Gi);
        li = z.segment(s * n + i * k, k);
        RK.noalias() -= Gi * li;
        Rl.noalias() = Gi.transpose() * Ki;
        if constexpr (!Model::constraints_type::is_linear) {
          const cvec c = ops.curvature(Qi, Vi);
          for (Eigen::Index a = 0; a < k; ++a) Rl(a) += c(idx(a));
        }
        R.segment(s * n + i * k, k) = Rl;
      }
      R.segment(i * n, n) = RK;
    }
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

  // Compile-time sizes: the iteration matrix (zeroed) and G_I as locals of the system's size,
  // factorized by Eigen::PartialPivLU. Run-time sizes: views of storage for the largest closed
  // set (reserve), the matrix factorized in place (lu_in_place), since PartialPivLU
  // reallocates its permutation whenever the size changes.
  auto jacobian_storage(Eigen::Index nz) {
    if constexpr (ops_type::fixed_sizes) {
      return jmat(jmat::Zero(nz, nz));
    } else {
      auto J = lu_data_.topLeftCorner(nz, nz);
      J.setZero();
      return J;
    }
  }
  auto g_storage(Eigen::Index k) {
    if constexpr (ops_type::fixed_sizes) {
      return gsub();  // closed_jacobian sizes it
    } else {
      return g_data_.leftCols(k);
    }
  }
  // dz = J⁻¹R with the factorization of the last build_jacobian (of size nz).
  void solve(Eigen::Index nz, const zvec& R, zvec& dz) const {
    if constexpr (ops_type::fixed_sizes) {
      dz = lu_.solve(R);
    } else {
      dz = R;
      lu_solve_in_place(lu_data_.topLeftCorner(nz, nz), pivots_.head(nz), dz);
    }
  }

  /// A stage's state, acceleration, force and residual (fixed-size copies of z's and R's
  /// segments: the stage arithmetic then stays fixed-size, inlined, for compile-time sizes), the
  /// parts of the iteration matrix.
  struct workspace {
    vec Vi, Qi, Ki, F, RK;
    matrix_nn M0, Fq, Fv;
  };
  /// Those sized by the closed set: the Newton unknowns, residual and update, the iteration
  /// matrix, G_I, a stage's multipliers and their residual.
  struct sized_workspace {
    zvec z, R, dz;
    lsub li, Rl;
  };

  // The factorization of the iteration matrix, valid for (jac_tau_, jac_key_) only: Eigen's
  // with compile-time sizes; with run-time sizes the factors in lu_data_ (s(n + m) square) and
  // the row swaps in pivots_, and G_I in the first k columns of g_data_ (n × m).
  using matrix_nm = typename ops_type::matrix_nm;
  using pivot_vector = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1>;
  static constexpr bool fixed = ops_type::fixed_sizes;
  std::conditional_t<fixed, Eigen::PartialPivLU<jmat>, char> lu_{};
  std::conditional_t<fixed, char, Eigen::MatrixXd> lu_data_{};
  std::conditional_t<fixed, char, pivot_vector> pivots_{};
  std::conditional_t<fixed, char, matrix_nm> g_data_{};
  bool jac_valid_ = false;
  double jac_tau_ = 0.0;
  mask jac_key_;
  work_storage<workspace, ops_type::fixed_sizes> ws_;
  sized_work_storage<sized_workspace, ops_type::fixed_sizes> sized_;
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
  using ops_type = model_operations<Model>;
  using vec = typename ops_type::vector_type;
  using lsub = typename ops_type::closed_vector;
  using mask = typename ops_type::contact_mask;
  using index_list = typename ops_type::index_list;
  using state_type = typename ops_type::state_type;
  static constexpr int s = Tableau::stages;
  static constexpr bool needs_start_acceleration = true;

  /// Nothing is cached between steps (the start acceleration is the caller's).
  void reset() noexcept {}

  /// Run-time sizes: sizes the stage vectors (n) and the multipliers of each closed-set size
  /// k = 0 … m ahead.
  void reserve(Eigen::Index n, Eigen::Index m) {
    workspace& w = ws_.kept();
    for (auto* stage : {&w.K, &w.V}) {
      for (vec& x : *stage) x.resize(n);
    }
    w.Qi.resize(n);
    sized_.reserve(m, [](Eigen::Index k, sized_workspace& z) { z.lambda.resize(k); });
  }

  step_status integrate(const ops_type& ops, const rk_moreau_parameters& /*p*/, const state_type& x,
                        const index_list& idx, const mask& /*key*/, double tau,
                        const rk_acceleration<ops_type>* start, rk_step_output<ops_type>& out,
                        work_counters& work) {
    auto&& K = ws_.get(&workspace::K);
    auto&& V = ws_.get(&workspace::V);
    auto&& lambda = sized_.get(&sized_workspace::lambda, idx.size());
    auto&& Qi = ws_.get(&workspace::Qi);
    K[0] = start->a;
    lambda = start->lambda;
    V[0] = x.v;
    for (int i = 1; i < s; ++i) {
      vec& Vi = V[static_cast<std::size_t>(i)];
      Vi = x.v;
      Qi = x.q;
      for (int j = 0; j < i; ++j) {
        Vi += (tau * Tableau::A[i][j]) * K[static_cast<std::size_t>(j)];
        Qi += (tau * Tableau::A[i][j]) * V[static_cast<std::size_t>(j)];
      }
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

 private:
  /// The stage accelerations K_i and velocities V_i, a stage's position; its multipliers.
  struct workspace {
    std::array<vec, static_cast<std::size_t>(s)> K, V;
    vec Qi;
  };
  struct sized_workspace {
    lsub lambda;
  };

  work_storage<workspace, ops_type::fixed_sizes> ws_;
  sized_work_storage<sized_workspace, ops_type::fixed_sizes> sized_;
};

}  // namespace nsts::detail
