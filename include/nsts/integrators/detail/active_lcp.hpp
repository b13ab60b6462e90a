#pragma once
/// @file
/// The one-step nonsmooth problem restricted to a set of active contacts, shared by the
/// Moreau–Jean step (velocity level) and its position projection.

#include <Eigen/Core>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts::detail {

/// Solves `0 ≤ W_AA z_A + b_A ⊥ z_A ≥ 0` on the contacts with `active(α) != 0`, writes the full
/// vector `z` (zero off A; on entry `z` holds the previous answer, used as a warm start), and
/// counts the solve in `work`. Returns false when the backend did not solve the problem (z is
/// then unspecified: callers discard it).
/// @tparam MaxActive compile-time bound on |A| (no heap when fixed).
template <int MaxActive, class Backend, class MatW, class VecB, class Mask, class VecZ>
bool solve_active_lcp(const Backend& backend, const MatW& W, const VecB& b, const Mask& active,
                      VecZ& z, work_counters& work, int& active_count) {
  if constexpr (VecB::SizeAtCompileTime == 1) {
    // One contact: no index list, no extraction (the whole call inlines into a 1-DOF step).
    active_count = active(0) ? 1 : 0;
    if (!active(0)) {
      z.setZero();
      return true;
    }
    const Eigen::Matrix<double, 1, 1> W1(W(0, 0)), b1(b(0));
    Eigen::Matrix<double, 1, 1> z1(z(0));
    const lcp_report rep = backend.solve(W1, b1, z1);
    ++work.lcp_solves;
    work.lcp_iterations += rep.iterations;
    if (!rep.ok()) return false;
    z(0) = z1(0);
    return true;
  }
  const Eigen::Index m = b.size();
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, 0, MaxActive, 1> idx(m);
  Eigen::Index k = 0;
  for (Eigen::Index a = 0; a < m; ++a)
    if (active(a)) idx(k++) = a;
  active_count = static_cast<int>(k);
  if (k == 0) {
    z.setZero();
    return true;
  }
  bounded_matrix<MaxActive> Waa(k, k);
  bounded_vector<MaxActive> baa(k), zaa(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    baa(i) = b(idx(i));
    zaa(i) = z(idx(i));
    for (Eigen::Index j = 0; j < k; ++j) Waa(i, j) = W(idx(i), idx(j));
  }
  const lcp_report rep = backend.solve(Waa, baa, zaa);
  ++work.lcp_solves;
  work.lcp_iterations += rep.iterations;
  if (!rep.ok()) return false;
  z.setZero();
  for (Eigen::Index i = 0; i < k; ++i) z(idx(i)) = zaa(i);
  return true;
}

}  // namespace nsts::detail
