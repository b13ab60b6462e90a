#pragma once
/// @file
/// Force policies of the linear category: `force(t, q, v) = f(t) − C v − K q` with constant
/// `C`, `K`; `constant_force` is the special case `C = K = 0`, `f` constant.

#include <type_traits>
#include <utility>
#include <nsts/core/errors.hpp>
#include <nsts/core/types.hpp>

namespace nsts {

/// A constant load `f(t) = f₀` (the default load of linear_force).
template <int N>
struct constant_load {
  vector<N> value;
  const vector<N>& operator()(double /*t*/) const noexcept { return value; }
};

/// `force(t, q, v) = f(t) − C v − K q` (models the Force concept, linear category: with a
/// constant mass and linear constraints the Moreau–Jean stepper takes its LTI fast path).
///
/// Sign convention (once for the whole library): force is on the right-hand side,
/// `M v̇ = force(t, q, v) + G λ`; the paper's `F` is `−force`.
/// @tparam N degrees of freedom. @tparam Load callable `f(t)` (default: constant load).
template <int N, class Load = constant_load<N>>
class linear_force {
 public:
  static constexpr int size = N;
  static constexpr bool is_linear = true;
  static constexpr bool has_load = true;
  /// The load does not depend on t (steppers may then compute what it contributes once).
  static constexpr bool load_is_constant = std::is_same_v<Load, constant_load<N>>;
  static constexpr bool has_damping = true;
  static constexpr bool has_stiffness = true;
  static constexpr bool has_jacobians = true;
  using vector_type = vector<N>;
  using matrix_type = matrix<N, N>;

  /// @param load `f(t)`; @param C damping; @param K stiffness (square, finite, same size).
  linear_force(Load load, const matrix_type& C, const matrix_type& K)
      : load_(std::move(load)), C_(C), K_(K) {
    detail::require_size("C (columns)", C.cols(), C.rows());
    detail::require_size("K (rows)", K.rows(), C.rows());
    detail::require_size("K (columns)", K.cols(), C.rows());
    detail::require_finite("C", C_.reshaped());
    detail::require_finite("K", K_.reshaped());
  }

  /// `f(t)`: a reference to f₀ for the constant load (no copy: steppers read it when h
  /// changes), a vector otherwise.
  std::conditional_t<load_is_constant, const vector_type&, vector_type> load(double t) const {
    return load_(t);
  }
  const matrix_type& damping() const noexcept { return C_; }
  const matrix_type& stiffness() const noexcept { return K_; }

  vector_type operator()(double t, const vector_type& q, const vector_type& v) const {
    return load_(t) - C_ * v - K_ * q;
  }
  matrix_type jacobian_q(double, const vector_type&, const vector_type&) const { return -K_; }
  matrix_type jacobian_v(double, const vector_type&, const vector_type&) const { return -C_; }

  /// Potential energy `½ qᵀ K q − f₀ᵀ q` (only with a constant load and symmetric K).
  template <class L = Load, class = std::enable_if_t<std::is_same_v<L, constant_load<N>>>>
  double potential(const vector_type& q) const {
    return 0.5 * q.dot(K_ * q) - load_.value.dot(q);
  }

 private:
  Load load_;
  matrix_type C_, K_;
};

/// `linear_force` with a constant load `f₀`.
template <int N>
linear_force<N> make_linear_force(const vector<N>& f0, const matrix<N, N>& C,
                                  const matrix<N, N>& K) {
  detail::require_finite("f", f0);
  return linear_force<N>(constant_load<N>{f0}, C, K);
}

/// `force(t, q, v) = f₀` (models the Force concept, linear category without damping or
/// stiffness: gravity on a ball).
template <int N>
class constant_force {
 public:
  static constexpr int size = N;
  static constexpr bool is_linear = true;
  static constexpr bool has_load = true;
  static constexpr bool load_is_constant = true;
  static constexpr bool has_damping = false;
  static constexpr bool has_stiffness = false;
  static constexpr bool has_jacobians = true;
  using vector_type = vector<N>;
  using matrix_type = matrix<N, N>;

  explicit constant_force(const vector_type& f0) : f_(f0) { detail::require_finite("f", f0); }

  const vector_type& load(double /*t*/) const noexcept { return f_; }
  vector_type operator()(double, const vector_type&, const vector_type&) const { return f_; }
  matrix_type jacobian_q(double, const vector_type& q, const vector_type&) const {
    return matrix_type::Zero(q.size(), q.size());
  }
  matrix_type jacobian_v(double, const vector_type& q, const vector_type&) const {
    return matrix_type::Zero(q.size(), q.size());
  }
  /// Potential energy `−f₀ᵀ q`.
  double potential(const vector_type& q) const { return -f_.dot(q); }

 private:
  vector_type f_;
};

}  // namespace nsts
