#pragma once
/// @file
/// The LCP backend concept and the default backend chosen from a model's traits.
///
/// **LcpBackend concept.** A type `B` with
/// - `B::max_size`: compile-time bound on the problem size it accepts (`nsts::dynamic`: none);
/// - `b.solve(W, q, z) -> lcp_report` for Eigen expressions `W` (n×n), `q` (n) and a
///   resizable vector `z`: on entry `z` may hold a warm start (size n) or be empty, on exit it
///   holds the backend's answer, always finite. The report's status says whether it is a
///   solution (`solved` means the shared acceptance rule of lcp_result.hpp holds at the
///   backend's tolerance: the data-relative and the componentwise natural-map residuals both
///   within it, lcp_residual_value::within); failure is reported, never thrown. A `tolerance`
///   that is NaN, negative or ≥ 1 is `bad_input` (lcp_tolerance_valid);
/// - optionally, `b.reserve(n)` (const): sizes a grow-only workspace for problems up to n, so
///   that no later solve of at most that size allocates. The dense Moreau–Jean steppers call it
///   at construction with the model's contact count (lemke_lcp has it).
/// Models: scalar_lcp (n = 1, closed form), enumerative_lcp (exact for a few contacts),
/// lemke_lcp (pivoting), block_pivoting_lcp (pivoting, dense or sparse), pgs_lcp and
/// sparse_pgs_lcp (PSOR), newton_lcp (semismooth Newton). A backend used on a sparse scene also
/// provides `solve_active(W, q, mask, z)` on an `Eigen::SparseMatrix<double>`.

#include <type_traits>
#include <utility>
#include <Eigen/Core>
#include <nsts/core/types.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>

namespace nsts {
namespace detail {

template <class B, class = void>
struct has_lcp_solve : std::false_type {};
template <class B>
struct has_lcp_solve<
    B, std::void_t<decltype(std::declval<const B&>().solve(
           std::declval<const Eigen::MatrixXd&>(), std::declval<const Eigen::VectorXd&>(),
           std::declval<Eigen::MatrixBase<Eigen::VectorXd>&>()))>>
    : std::is_same<decltype(std::declval<const B&>().solve(
                       std::declval<const Eigen::MatrixXd&>(),
                       std::declval<const Eigen::VectorXd&>(),
                       std::declval<Eigen::MatrixBase<Eigen::VectorXd>&>())),
                   lcp_report> {};

template <class B, class = void>
struct has_max_size : std::false_type {};
template <class B>
struct has_max_size<B, std::void_t<decltype(B::max_size)>> : std::true_type {};

template <class B>
constexpr bool check_lcp_backend() {
  static_assert(has_max_size<B>::value, "LcpBackend concept: missing `static constexpr int max_size`");
  static_assert(has_lcp_solve<B>::value,
                "LcpBackend concept: missing `lcp_report solve(W, q, z) const`");
  return true;
}

}  // namespace detail

/// Largest fixed contact count whose default is enumeration (2⁴ = 16 bases at most).
inline constexpr int default_enumeration_max = 4;
/// Largest fixed contact count whose default is a fixed-size Lemke tableau (on the stack;
/// lemke_lcp.hpp: Eigen's 128 KiB stack limit allows 90).
inline constexpr int default_fixed_lemke_max = 64;

/// Default backend for `Contacts` contacts known at compile time, all exact:
/// - one contact → closed form (scalar_lcp);
/// - 2 … default_enumeration_max → enumeration of the complementary bases (enumerative_lcp,
///   heap-free, the cheapest for so few);
/// - up to default_fixed_lemke_max → Lemke's method on a fixed-size tableau (heap-free);
/// - more, or a count known only at run time → Lemke's method on a dynamic tableau
///   (guaranteed for P-matrices and for feasible positive semidefinite problems: redundant
///   contacts).
template <int Contacts>
using default_lcp_backend_for = std::conditional_t<
    Contacts == 1, scalar_lcp,
    std::conditional_t<
        Contacts != dynamic && Contacts <= default_enumeration_max, enumerative_lcp<Contacts>,
        std::conditional_t<Contacts != dynamic && Contacts <= default_fixed_lemke_max,
                           lemke_lcp<Contacts>, lemke_lcp<dynamic>>>>;

namespace detail {
template <class Model, class = void>
struct model_has_sparse_constraints : std::false_type {};
template <class Model>
struct model_has_sparse_constraints<Model, std::void_t<typename Model::constraints_type>>
    : std::bool_constant<is_sparse_constraints<typename Model::constraints_type>()> {};
}  // namespace detail

/// The default backend of a model: for sparse constraints (many contacts, a sparse Delassus
/// matrix), block principal pivoting on the sparse matrix (block_pivoting_lcp: exact, O(nnz)
/// per iteration and a handful of iterations with the previous impulses as warm start —
/// projected Gauss–Seidel needs O(N²) sweeps on a column of N beads and fails there at
/// N ≥ 100 within 10⁴ sweeps); otherwise default_lcp_backend_for its compile-time contact count.
template <class Model>
using default_lcp_backend_t =
    std::conditional_t<detail::model_has_sparse_constraints<Model>::value, block_pivoting_lcp,
                       default_lcp_backend_for<Model::contacts_at_compile_time>>;

}  // namespace nsts
