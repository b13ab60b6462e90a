#pragma once
/// @file
/// The LCP backend concept. (The default backend of a model, which needs the model's traits,
/// is the steppers' choice: integrators/default_backend.hpp.)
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
#include <nsts/lcp/lcp_result.hpp>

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

}  // namespace nsts
