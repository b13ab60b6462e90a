#pragma once
/// @file
/// Force policy: a user callable `force(t, q, v)`, with optional Jacobians.

#include <cmath>
#include <type_traits>
#include <utility>
#include <nsts/core/errors.hpp>
#include <nsts/core/types.hpp>

namespace nsts {

/// Marks an absent Jacobian: user_force then differentiates by forward differences.
struct no_jacobian {};

/// General force `force(t, q, v)` given by a callable (models the Force concept, nonlinear
/// category: the Moreau–Jean stepper uses Newton on `v_{k+1}`).
///
/// @tparam N degrees of freedom.
/// @tparam Fn `vector<N> (double t, const vector<N>& q, const vector<N>& v)`.
/// @tparam Dq, Dv callables returning `∂force/∂q`, `∂force/∂v` as `matrix<N,N>` with the same
///   arguments, or `no_jacobian` (the default): forward differences with step
///   `√ε·max(1, |x_j|)`, costing one force evaluation per column (counted by the stepper via
///   `jacobian_evaluations()`).
/// With a run-time size N, the force and the Jacobians check the sizes the callables return
/// (n and n×n, n = q.size()): nsts::invalid_argument naming "force(t, q, v) (size)",
/// "dforce/dq (rows)", … and both sizes, a size comparison per call. Whether the Jacobians
/// are the derivatives of the force is checked by nsts::check_model (model/check_model.hpp).
template <int N, class Fn, class Dq = no_jacobian, class Dv = no_jacobian>
class user_force {
 public:
  static constexpr int size = N;
  static constexpr bool is_linear = false;
  static constexpr bool has_jacobians =
      !std::is_same_v<Dq, no_jacobian> && !std::is_same_v<Dv, no_jacobian>;
  using vector_type = vector<N>;
  using matrix_type = matrix<N, N>;
  /// Whether ∂force/∂q, ∂force/∂v are user callables (false: forward differences).
  static constexpr bool provides_jacobian_q = !std::is_same_v<Dq, no_jacobian>;
  static constexpr bool provides_jacobian_v = !std::is_same_v<Dv, no_jacobian>;

  explicit user_force(Fn fn, Dq dq = {}, Dv dv = {})
      : fn_(std::move(fn)), dq_(std::move(dq)), dv_(std::move(dv)) {}

  vector_type operator()(double t, const vector_type& q, const vector_type& v) const {
    vector_type f = fn_(t, q, v);
    if constexpr (N == dynamic) detail::require_size("force(t, q, v) (size)", f.size(), q.size());
    return f;
  }
  matrix_type jacobian_q(double t, const vector_type& q, const vector_type& v) const {
    if constexpr (std::is_same_v<Dq, no_jacobian>) {
      return differentiate(t, q, v, true);
    } else {
      matrix_type J = dq_(t, q, v);
      require_square("dforce/dq (rows)", "dforce/dq (columns)", J, q.size());
      return J;
    }
  }
  matrix_type jacobian_v(double t, const vector_type& q, const vector_type& v) const {
    if constexpr (std::is_same_v<Dv, no_jacobian>) {
      return differentiate(t, q, v, false);
    } else {
      matrix_type J = dv_(t, q, v);
      require_square("dforce/dv (rows)", "dforce/dv (columns)", J, q.size());
      return J;
    }
  }
  /// Force evaluations one call of jacobian_q plus one of jacobian_v costs.
  long jacobian_evaluations(Eigen::Index dofs) const noexcept {
    return (std::is_same_v<Dq, no_jacobian> ? dofs + 1 : 0) +
           (std::is_same_v<Dv, no_jacobian> ? dofs + 1 : 0);
  }

 private:
  static void require_square(const char* rows, const char* cols, const matrix_type& J,
                             Eigen::Index n) {
    if constexpr (N == dynamic) {  // (a fixed N is guaranteed by the type)
      detail::require_size(rows, J.rows(), n);
      detail::require_size(cols, J.cols(), n);
    } else {
      static_cast<void>(rows), static_cast<void>(cols), static_cast<void>(J), static_cast<void>(n);
    }
  }

  matrix_type differentiate(double t, const vector_type& q, const vector_type& v,
                            bool wrt_q) const {
    const Eigen::Index n = q.size();
    const vector_type f0 = (*this)(t, q, v);  // (size-checked)
    matrix_type J(n, n);
    vector_type x = wrt_q ? q : v;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double xj = x(j);
      const double step = std::sqrt(Eigen::NumTraits<double>::epsilon()) *
                          std::max(1.0, std::abs(xj));
      x(j) = xj + step;
      J.col(j) = ((wrt_q ? (*this)(t, x, v) : (*this)(t, q, x)) - f0) / step;
      x(j) = xj;
    }
    return J;
  }

  Fn fn_;
  Dq dq_;
  Dv dv_;
};

/// Deduces the callables: `make_user_force<N>(fn)` or `make_user_force<N>(fn, dq, dv)`.
template <int N, class Fn, class Dq = no_jacobian, class Dv = no_jacobian>
user_force<N, Fn, Dq, Dv> make_user_force(Fn fn, Dq dq = {}, Dv dv = {}) {
  return user_force<N, Fn, Dq, Dv>(std::move(fn), std::move(dq), std::move(dv));
}

/// A force policy with a potential added: every member of `Force` (it derives from it), plus
/// `potential(q)` from the callable `V` (`double (const vector<N>& q)`), so that a model with a
/// user force has an energy (mechanical_system::energy, energy_monitor). V must be the potential
/// of the force's conservative part (f = −∇V + the non-conservative rest); that is the user's
/// statement, not checked here.
template <class Force, class PotentialFn>
class force_with_potential : public Force {
 public:
  force_with_potential(Force force, PotentialFn potential)
      : Force(std::move(force)), potential_(std::move(potential)) {}
  double potential(const typename Force::vector_type& q) const {
    return static_cast<double>(potential_(q));
  }

 private:
  PotentialFn potential_;
};

/// `with_potential(force, V)`: `force` (a user_force, or any force policy) with the potential
/// `V(q)` (see force_with_potential).
template <class Force, class PotentialFn>
force_with_potential<Force, PotentialFn> with_potential(Force force, PotentialFn potential) {
  return force_with_potential<Force, PotentialFn>(std::move(force), std::move(potential));
}

}  // namespace nsts
