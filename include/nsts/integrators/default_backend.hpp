#pragma once
/// @file
/// The LCP backend a stepper uses when none is given: chosen at compile time from the model's
/// contact count and the storage of its constraints (the LCP backends themselves know nothing
/// of mechanics: lcp/lcp_backend.hpp is their concept).

#include <type_traits>
#include <nsts/core/types.hpp>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lcp_backend.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>
#include <nsts/model/concepts.hpp>

namespace nsts {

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
