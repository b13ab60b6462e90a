#pragma once
/// @file
/// Detection traits for the model concepts (Inertia, Force, Constraints), and compile-time
/// checks whose `static_assert` messages name the missing expression. The concepts themselves
/// are documented in model/README.md.

#include <Eigen/Core>
#include <type_traits>
#include <utility>

namespace nsts {
namespace detail {

template <class T>
using vec_t = typename T::vector_type;

#define NSTS_DETECT(trait, expr)                                  \
  template <class T, class = void>                                \
  struct trait : std::false_type {};                              \
  template <class T>                                              \
  struct trait<T, std::void_t<decltype(expr)>> : std::true_type {}

NSTS_DETECT(has_size, T::size);
NSTS_DETECT(has_vector_type, std::declval<typename T::vector_type>());
NSTS_DETECT(has_dofs, std::declval<const T&>().dofs());
NSTS_DETECT(has_mass, std::declval<const T&>().mass(std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_solve, std::declval<const T&>().solve(std::declval<const vec_t<T>&>(),
                                                      std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_is_constant, T::is_constant);
NSTS_DETECT(has_is_linear, T::is_linear);
NSTS_DETECT(has_force_call, std::declval<const T&>()(0.0, std::declval<const vec_t<T>&>(),
                                                     std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_jacobian_q,
            std::declval<const T&>().jacobian_q(0.0, std::declval<const vec_t<T>&>(),
                                                std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_jacobian_v,
            std::declval<const T&>().jacobian_v(0.0, std::declval<const vec_t<T>&>(),
                                                std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_contacts, T::contacts);
NSTS_DETECT(has_count, std::declval<const T&>().count());
NSTS_DETECT(has_gap, std::declval<const T&>().gap(std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_jacobian, std::declval<const T&>().jacobian(std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_restitution, std::declval<const T&>().restitution());
NSTS_DETECT(has_potential, std::declval<const T&>().potential(std::declval<const vec_t<T>&>()));
NSTS_DETECT(has_jacobian_evaluations, std::declval<const T&>().jacobian_evaluations(0));

#undef NSTS_DETECT

}  // namespace detail

/// True when `T` provides every expression of the Inertia concept.
template <class T>
inline constexpr bool is_inertia_v =
    detail::has_size<T>::value && detail::has_vector_type<T>::value &&
    detail::has_dofs<T>::value && detail::has_mass<T>::value && detail::has_solve<T>::value &&
    detail::has_is_constant<T>::value;

/// True when `T` provides every expression of the Force concept.
template <class T>
inline constexpr bool is_force_v =
    detail::has_size<T>::value && detail::has_vector_type<T>::value &&
    detail::has_is_linear<T>::value && detail::has_force_call<T>::value &&
    detail::has_jacobian_q<T>::value && detail::has_jacobian_v<T>::value;

/// True when `T` provides every expression of the Constraints concept.
template <class T>
inline constexpr bool is_constraints_v =
    detail::has_size<T>::value && detail::has_vector_type<T>::value &&
    detail::has_contacts<T>::value && detail::has_is_linear<T>::value &&
    detail::has_count<T>::value && detail::has_gap<T>::value && detail::has_jacobian<T>::value;

namespace detail {

/// Fires one static_assert per missing expression, each naming it.
template <class I>
constexpr bool check_inertia() {
  static_assert(has_size<I>::value, "Inertia concept: missing `static constexpr int size`");
  static_assert(has_vector_type<I>::value, "Inertia concept: missing `vector_type`");
  if constexpr (has_size<I>::value && has_vector_type<I>::value) {
    static_assert(has_is_constant<I>::value,
                  "Inertia concept: missing `static constexpr bool is_constant`");
    static_assert(has_dofs<I>::value, "Inertia concept: missing `dofs()`");
    static_assert(has_mass<I>::value, "Inertia concept: missing `mass(q)`");
    static_assert(has_solve<I>::value, "Inertia concept: missing `solve(q, b)` (M(q)^-1 b)");
  }
  return true;
}

template <class F>
constexpr bool check_force() {
  static_assert(has_size<F>::value, "Force concept: missing `static constexpr int size`");
  static_assert(has_vector_type<F>::value, "Force concept: missing `vector_type`");
  if constexpr (has_size<F>::value && has_vector_type<F>::value) {
    static_assert(has_is_linear<F>::value,
                  "Force concept: missing `static constexpr bool is_linear`");
    static_assert(has_force_call<F>::value, "Force concept: missing `operator()(t, q, v)`");
    static_assert(has_jacobian_q<F>::value, "Force concept: missing `jacobian_q(t, q, v)`");
    static_assert(has_jacobian_v<F>::value, "Force concept: missing `jacobian_v(t, q, v)`");
  }
  return true;
}

template <class C>
constexpr bool check_constraints() {
  static_assert(has_size<C>::value, "Constraints concept: missing `static constexpr int size`");
  static_assert(has_vector_type<C>::value, "Constraints concept: missing `vector_type`");
  if constexpr (has_size<C>::value && has_vector_type<C>::value) {
    static_assert(has_contacts<C>::value,
                  "Constraints concept: missing `static constexpr int contacts`");
    static_assert(has_is_linear<C>::value,
                  "Constraints concept: missing `static constexpr bool is_linear`");
    static_assert(has_count<C>::value, "Constraints concept: missing `count()`");
    static_assert(has_gap<C>::value, "Constraints concept: missing `gap(q)`");
    static_assert(has_jacobian<C>::value, "Constraints concept: missing `jacobian(q)`");
  }
  return true;
}

template <class L>
constexpr bool check_impact_law() {
  static_assert(has_contacts<L>::value,
                "ImpactLaw concept: missing `static constexpr int contacts`");
  static_assert(has_restitution<L>::value, "ImpactLaw concept: missing `restitution()`");
  return true;
}

}  // namespace detail
}  // namespace nsts

namespace nsts::detail {

template <class F, class = void>
struct load_is_constant_member : std::false_type {};
template <class F>
struct load_is_constant_member<F, std::void_t<decltype(F::load_is_constant)>>
    : std::bool_constant<F::load_is_constant> {};

/// Whether a linear force's load f(t) is a constant (the policy says so with
/// `static constexpr bool load_is_constant = true`; false when it does not say).
template <class F>
constexpr bool force_load_is_constant() {
  if constexpr (F::is_linear) {
    if constexpr (F::has_load) return load_is_constant_member<F>::value;
  }
  return false;
}

/// Whether a force may depend on v (true unless it is linear without damping).
template <class F>
constexpr bool force_has_damping() {
  if constexpr (F::is_linear) {
    return F::has_damping;
  } else {
    return true;
  }
}

/// Whether a force may depend on q (true unless it is linear without stiffness).
template <class F>
constexpr bool force_has_stiffness() {
  if constexpr (F::is_linear) {
    return F::has_stiffness;
  } else {
    return true;
  }
}

/// Whether the force's Jacobians can be non-zero.
template <class F>
constexpr bool force_depends_on_state() {
  return force_has_damping<F>() || force_has_stiffness<F>();
}

}  // namespace nsts::detail

namespace nsts::detail {

template <class T, class = void>
struct has_is_sparse : std::false_type {};
template <class T>
struct has_is_sparse<T, std::void_t<decltype(T::is_sparse)>> : std::true_type {};

/// Whether a constraints policy stores a sparse Jacobian (`static constexpr bool is_sparse`).
template <class C>
constexpr bool is_sparse_constraints() {
  if constexpr (has_is_sparse<C>::value) {
    return C::is_sparse;
  } else {
    return false;
  }
}

template <class T, class = void>
struct has_masses : std::false_type {};
template <class T>
struct has_masses<T, std::void_t<decltype(std::declval<const T&>().masses())>> : std::true_type {};

template <class C, class = void>
struct has_offset : std::false_type {};
template <class C>
struct has_offset<C, std::void_t<decltype(std::declval<const C&>().offset())>> : std::true_type {};

/// out = g(q) for constraints `c`; linear ones (g = Hᵀq + w, with `offset()`) without the
/// vector `gap` returns (no temporary for run-time sizes).
/// Always inlined: a call costs about 5 % of an RK step of a two-contact scene (GCC 12 does not
/// inline it on its own there).
template <class C, class VecQ, class VecG>
EIGEN_ALWAYS_INLINE void gap_into(const C& c, const VecQ& q, VecG& out) {
  if constexpr (has_offset<C>::value) {
    out.noalias() = c.jacobian().transpose() * q;
    out += c.offset();
  } else {
    out = c.gap(q);
  }
}

}  // namespace nsts::detail
