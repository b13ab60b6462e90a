#pragma once
/// @file
/// The one-step nonsmooth problem restricted to a set of active contacts, shared by the
/// Moreau–Jean step (velocity level) and its position projection.

#include <Eigen/Core>
#include <cstddef>
#include <nsts/core/compiler.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <type_traits>
#include <utility>
#include <vector>

namespace nsts::detail {

/// Work storage of solve_active_lcp: the active indices and the extracted sub-problem.
/// - A compile-time bound on |A| (`MaxActive` fixed): bounded Eigen objects, on the stack
///   where the workspace lives; nothing is allocated.
/// - A run-time bound (`MaxActive = dynamic`): grow-only buffers, sized to the full contact
///   count the first time they are needed; the sub-problem is a view of their top-left
///   corner, and its z (which a backend resizes to |A|) is kept per active-set size (`z[k−1]`,
///   allocated the first time k contacts are active, or by reserve()). Once every size that
///   occurs has occurred, a solve allocates nothing here.
template <int MaxActive>
struct active_lcp_workspace {
  static constexpr bool grow_only = MaxActive == dynamic;
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, 0, MaxActive, 1> idx;
  bounded_matrix<MaxActive> W;
  bounded_vector<MaxActive> b;
  std::conditional_t<grow_only, std::vector<Eigen::VectorXd>, bounded_vector<MaxActive>> z;

  /// Sizes the buffers for `m` contacts, every active-set size 1 … m included (grow-only: about
  /// 12·m² bytes), so that no solve on them allocates here. Nothing to do for a compile-time
  /// bound.
  void reserve(Eigen::Index m) {
    if constexpr (grow_only) {
      if (idx.size() < m) idx.resize(m);
      if (W.rows() < m) W.resize(m, m);
      if (b.size() < m) b.resize(m);
      if (static_cast<Eigen::Index>(z.size()) < m) z.resize(static_cast<std::size_t>(m));
      for (Eigen::Index k = 1; k <= m; ++k) {
        Eigen::VectorXd& zk = z[static_cast<std::size_t>(k - 1)];
        if (zk.size() != k) zk.resize(k);
      }
    } else {
      static_cast<void>(m);
    }
  }
};

template <class B, class = void>
struct has_lcp_reserve : std::false_type {};
template <class B>
struct has_lcp_reserve<B, std::void_t<decltype(std::declval<const B&>().reserve(Eigen::Index{}))>>
    : std::true_type {};

/// Sizes the LCP work storage of a stepper for `m` contacts active at once: the extraction
/// `ws` and, when the backend has one (an optional `reserve(n) const` of the LcpBackend
/// concept), the backend's workspace. After it, a step's LCP allocates nothing.
template <int MaxActive, class Backend>
void reserve_active_lcp(const Backend& backend, active_lcp_workspace<MaxActive>& ws,
                        Eigen::Index m) {
  ws.reserve(m);
  if constexpr (has_lcp_reserve<Backend>::value) backend.reserve(m);
}

/// Solves `0 ≤ W_AA z_A + b_A ⊥ z_A ≥ 0` on the contacts with `active(α) != 0`, writes the full
/// vector `z` (zero off A; on entry `z` holds the previous answer, used as a warm start), and
/// counts the solve in `work`. Returns false when the backend did not solve the problem (z is
/// then unspecified: callers discard it). `ws` holds the extraction (see active_lcp_workspace).
/// @tparam MaxActive compile-time bound on |A| (no heap when fixed).
template <int MaxActive, class Backend, class MatW, class VecB, class Mask, class VecZ>
NSTS_INLINE bool solve_active_lcp(const Backend& backend, const MatW& W, const VecB& b,
                                  const Mask& active, VecZ& z, work_counters& work,
                                  int& active_count, active_lcp_workspace<MaxActive>& ws) {
  if constexpr (VecB::SizeAtCompileTime == 1) {
    // One contact: no index list, no extraction (the whole call inlines into a 1-DOF step).
    active_count = active(0) ? 1 : 0;
    if (!active(0)) {
      z.setZero();
      return true;
    }
    const Eigen::Matrix<double, 1, 1> W1(W(0, 0)), b1(b(0));
    Eigen::Matrix<double, 1, 1> z1(z(0));
    // (Not const: the backend's result is written into it in place, and GCC keeps a const
    // object written that way in memory — its scalar replacement refuses stores to a
    // read-only object.)
    lcp_report rep = backend.solve(W1, b1, z1);
    ++work.lcp_solves;
    work.lcp_iterations += rep.iterations;
    if (!rep.ok()) return false;
    z(0) = z1(0);
    return true;
  }
  const Eigen::Index m = b.size();
  if (!ws.grow_only || ws.idx.size() < m) ws.idx.resize(m);
  Eigen::Index k = 0;
  for (Eigen::Index a = 0; a < m; ++a)
    if (active(a)) ws.idx(k++) = a;
  active_count = static_cast<int>(k);
  if (k == 0) {
    z.setZero();
    return true;
  }
  const auto& idx = ws.idx;
  const auto solve = [&](auto& Waa, auto& baa, auto& zaa) {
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
  };
  if constexpr (active_lcp_workspace<MaxActive>::grow_only) {
    if (ws.W.rows() < k) ws.W.resize(m, m);
    if (ws.b.size() < k) ws.b.resize(m);
    if (static_cast<Eigen::Index>(ws.z.size()) < k) ws.z.resize(static_cast<std::size_t>(m));
    Eigen::VectorXd& zaa = ws.z[static_cast<std::size_t>(k - 1)];
    if (zaa.size() != k) zaa.resize(k);
    auto Waa = ws.W.topLeftCorner(k, k);
    auto baa = ws.b.head(k);
    return solve(Waa, baa, zaa);
  } else {
    ws.W.resize(k, k);
    ws.b.resize(k);
    ws.z.resize(k);
    return solve(ws.W, ws.b, ws.z);
  }
}

/// solve_active_lcp with a workspace of its own (run-time bounds allocate on every call).
template <int MaxActive, class Backend, class MatW, class VecB, class Mask, class VecZ>
NSTS_INLINE bool solve_active_lcp(const Backend& backend, const MatW& W, const VecB& b,
                                  const Mask& active, VecZ& z, work_counters& work,
                                  int& active_count) {
  active_lcp_workspace<MaxActive> ws;
  return solve_active_lcp<MaxActive>(backend, W, b, active, z, work, active_count, ws);
}

}  // namespace nsts::detail
