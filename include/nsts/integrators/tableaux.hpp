#pragma once
/// @file
/// Butcher tableaux as compile-time data, for the smooth phases of the RK–Moreau hybrids
/// (Acary 2012, Section 5): Radau IIA (orders 3, 5) and Lobatto IIIA (orders 2, 4, 6)
/// collocation methods for rk_moreau; explicit Euler, Heun, Kutta's third-order method, the
/// classical RK4 and Dormand–Prince 5 for half_explicit_rk_moreau.
///
/// **Tableau concept.** A type `T` with
/// - `T::stages` (s), `T::order` (p): compile-time ints;
/// - `T::is_explicit`: A strictly lower triangular;
/// - `T::stiffly_accurate`: the last row of A equals b (so c_s = 1 and the last stage is the
///   step's end state);
/// - `T::name`: the short name the command line uses ("radau5", "rk4", …);
/// - `T::A[i][j]`, `T::b[i]`, `T::c[i]` (`static constexpr double` arrays), with
///   `c_i = Σ_j a_ij`.
/// `nsts::is_tableau_v<T>` tests it; the RK–Moreau hybrids reject a type that misses a member
/// with one static_assert naming it.
/// tests/integrators/tableaux_test.cpp checks every order condition (rooted trees) up to `order`
/// and that at least one of order `order + 1` fails.

#include <type_traits>

namespace nsts {

namespace detail {

#define NSTS_DETECT_TABLEAU(trait, member) \
  template <class T, class = void>        \
  struct trait : std::false_type {};      \
  template <class T>                      \
  struct trait<T, std::void_t<decltype(T::member)>> : std::true_type {};
NSTS_DETECT_TABLEAU(has_tableau_stages, stages)
NSTS_DETECT_TABLEAU(has_tableau_order, order)
NSTS_DETECT_TABLEAU(has_tableau_is_explicit, is_explicit)
NSTS_DETECT_TABLEAU(has_tableau_stiffly_accurate, stiffly_accurate)
NSTS_DETECT_TABLEAU(has_tableau_a, A)
NSTS_DETECT_TABLEAU(has_tableau_b, b)
NSTS_DETECT_TABLEAU(has_tableau_c, c)
#undef NSTS_DETECT_TABLEAU

}  // namespace detail

/// True when `T` has every member of the Tableau concept (tableaux.hpp).
template <class T>
inline constexpr bool is_tableau_v =
    detail::has_tableau_stages<T>::value && detail::has_tableau_order<T>::value &&
    detail::has_tableau_is_explicit<T>::value &&
    detail::has_tableau_stiffly_accurate<T>::value &&
    detail::has_tableau_a<T>::value && detail::has_tableau_b<T>::value &&
    detail::has_tableau_c<T>::value;

namespace detail {

/// One static_assert per missing member of the Tableau concept, each naming it.
template <class T>
constexpr bool check_tableau() {
  static_assert(has_tableau_stages<T>::value,
                "Tableau concept: missing `static constexpr int stages`");
  static_assert(has_tableau_order<T>::value,
                "Tableau concept: missing `static constexpr int order`");
  static_assert(has_tableau_is_explicit<T>::value,
                "Tableau concept: missing `static constexpr bool is_explicit`");
  static_assert(has_tableau_stiffly_accurate<T>::value,
                "Tableau concept: missing `static constexpr bool stiffly_accurate`");
  static_assert(has_tableau_a<T>::value,
                "Tableau concept: missing `static constexpr double A[s][s]`");
  static_assert(has_tableau_b<T>::value,
                "Tableau concept: missing `static constexpr double b[s]`");
  static_assert(has_tableau_c<T>::value,
                "Tableau concept: missing `static constexpr double c[s]`");
  return true;
}

inline constexpr double sqrt5 = 2.236067977499789696409173668731276235441;
inline constexpr double sqrt6 = 2.449489742783178098197284074705891391966;
}  // namespace detail

/// Radau IIA, 2 stages, order 3 (collocation at c = 1/3, 1; stiffly accurate, L-stable).
struct radau_iia_3 {
  static constexpr int stages = 2;
  static constexpr int order = 3;
  static constexpr bool is_explicit = false;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "radau3";
  static constexpr double A[2][2] = {{5.0 / 12, -1.0 / 12}, {3.0 / 4, 1.0 / 4}};
  static constexpr double b[2] = {3.0 / 4, 1.0 / 4};
  static constexpr double c[2] = {1.0 / 3, 1.0};
};

/// Radau IIA, 3 stages, order 5 (collocation at c = (4 ∓ √6)/10, 1; stiffly accurate).
struct radau_iia_5 {
  static constexpr int stages = 3;
  static constexpr int order = 5;
  static constexpr bool is_explicit = false;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "radau5";
  static constexpr double A[3][3] = {
      {(88.0 - 7.0 * detail::sqrt6) / 360, (296.0 - 169.0 * detail::sqrt6) / 1800,
       (-2.0 + 3.0 * detail::sqrt6) / 225},
      {(296.0 + 169.0 * detail::sqrt6) / 1800, (88.0 + 7.0 * detail::sqrt6) / 360,
       (-2.0 - 3.0 * detail::sqrt6) / 225},
      {(16.0 - detail::sqrt6) / 36, (16.0 + detail::sqrt6) / 36, 1.0 / 9}};
  static constexpr double b[3] = {(16.0 - detail::sqrt6) / 36, (16.0 + detail::sqrt6) / 36,
                                  1.0 / 9};
  static constexpr double c[3] = {(4.0 - detail::sqrt6) / 10, (4.0 + detail::sqrt6) / 10, 1.0};
};

/// Lobatto IIIA, 2 stages, order 2: the trapezoidal rule (collocation at c = 0, 1).
struct lobatto_iiia_2 {
  static constexpr int stages = 2;
  static constexpr int order = 2;
  static constexpr bool is_explicit = false;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "lobatto2";
  static constexpr double A[2][2] = {{0.0, 0.0}, {0.5, 0.5}};
  static constexpr double b[2] = {0.5, 0.5};
  static constexpr double c[2] = {0.0, 1.0};
};

/// Lobatto IIIA, 3 stages, order 4 (collocation at c = 0, 1/2, 1; Hermite–Simpson).
struct lobatto_iiia_4 {
  static constexpr int stages = 3;
  static constexpr int order = 4;
  static constexpr bool is_explicit = false;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "lobatto4";
  static constexpr double A[3][3] = {
      {0.0, 0.0, 0.0}, {5.0 / 24, 1.0 / 3, -1.0 / 24}, {1.0 / 6, 2.0 / 3, 1.0 / 6}};
  static constexpr double b[3] = {1.0 / 6, 2.0 / 3, 1.0 / 6};
  static constexpr double c[3] = {0.0, 0.5, 1.0};
};

/// Lobatto IIIA, 4 stages, order 6 (collocation at c = 0, (5 ∓ √5)/10, 1).
struct lobatto_iiia_6 {
  static constexpr int stages = 4;
  static constexpr int order = 6;
  static constexpr bool is_explicit = false;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "lobatto6";
  static constexpr double A[4][4] = {
      {0.0, 0.0, 0.0, 0.0},
      {(11.0 + detail::sqrt5) / 120, (25.0 - detail::sqrt5) / 120,
       (25.0 - 13.0 * detail::sqrt5) / 120, (-1.0 + detail::sqrt5) / 120},
      {(11.0 - detail::sqrt5) / 120, (25.0 + 13.0 * detail::sqrt5) / 120,
       (25.0 + detail::sqrt5) / 120, (-1.0 - detail::sqrt5) / 120},
      {1.0 / 12, 5.0 / 12, 5.0 / 12, 1.0 / 12}};
  static constexpr double b[4] = {1.0 / 12, 5.0 / 12, 5.0 / 12, 1.0 / 12};
  static constexpr double c[4] = {0.0, (5.0 - detail::sqrt5) / 10, (5.0 + detail::sqrt5) / 10, 1.0};
};

/// Explicit Euler, order 1.
struct explicit_euler {
  static constexpr int stages = 1;
  static constexpr int order = 1;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr const char* name = "euler";
  static constexpr double A[1][1] = {{0.0}};
  static constexpr double b[1] = {1.0};
  static constexpr double c[1] = {0.0};
};

/// Heun's method (explicit trapezoidal rule), order 2.
struct heun {
  static constexpr int stages = 2;
  static constexpr int order = 2;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr const char* name = "heun";
  static constexpr double A[2][2] = {{0.0, 0.0}, {1.0, 0.0}};
  static constexpr double b[2] = {0.5, 0.5};
  static constexpr double c[2] = {0.0, 1.0};
};

/// Kutta's third-order method (c = 0, 1/2, 1; b = 1/6, 2/3, 1/6).
struct kutta3 {
  static constexpr int stages = 3;
  static constexpr int order = 3;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr const char* name = "kutta3";
  static constexpr double A[3][3] = {{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, {-1.0, 2.0, 0.0}};
  static constexpr double b[3] = {1.0 / 6, 2.0 / 3, 1.0 / 6};
  static constexpr double c[3] = {0.0, 0.5, 1.0};
};

/// The classical fourth-order Runge–Kutta method.
struct classical_rk4 {
  static constexpr int stages = 4;
  static constexpr int order = 4;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr const char* name = "rk4";
  static constexpr double A[4][4] = {
      {0.0, 0.0, 0.0, 0.0}, {0.5, 0.0, 0.0, 0.0}, {0.0, 0.5, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}};
  static constexpr double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
};

/// Dormand–Prince 5(4), the fifth-order solution (7 stages, first same as last: the seventh
/// stage is the step's end state, so it doubles as the next step's first).
struct dormand_prince_5 {
  static constexpr int stages = 7;
  static constexpr int order = 5;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = true;
  static constexpr const char* name = "dopri5";
  static constexpr double A[7][7] = {
      {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {1.0 / 5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {3.0 / 40, 9.0 / 40, 0.0, 0.0, 0.0, 0.0, 0.0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0.0, 0.0, 0.0, 0.0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0.0, 0.0, 0.0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0.0, 0.0},
      {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0.0}};
  static constexpr double b[7] = {35.0 / 384,     0.0,       500.0 / 1113, 125.0 / 192,
                                  -2187.0 / 6784, 11.0 / 84, 0.0};
  static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
};

}  // namespace nsts
