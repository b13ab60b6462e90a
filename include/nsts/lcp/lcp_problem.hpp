#pragma once
/// @file
/// One problem type and one result type for every LCP backend, and the free function that
/// solves a problem with any backend.
///
///     find z:  w = M z + q,   0 ≤ z ⊥ w ≥ 0

#include <utility>
#include <Eigen/Core>
#include <nsts/core/errors.hpp>
#include <nsts/lcp/lcp_result.hpp>

namespace nsts {

/// An LCP `(M, q)`. @tparam Matrix a dense Eigen matrix or an `Eigen::SparseMatrix<double>`.
template <class Matrix = Eigen::MatrixXd>
struct lcp_problem {
  Matrix M;
  Eigen::VectorXd q;
};

/// A backend's answer: `z`, `w = Mz + q`, the status, the iterations (pivots, sweeps, bases)
/// and the shared natural-map residual of `z` (lcp_residual) in its three measures: `solved`
/// means `residual` and `residual_scaled` are both within the backend's tolerance
/// (lcp_residual_value::within). `z` and `w` are always finite.
struct lcp_result {
  Eigen::VectorXd z;
  Eigen::VectorXd w;
  lcp_status status = lcp_status::solved;
  int iterations = 0;
  double residual = 0.0;           ///< ‖min(z, w)‖∞ / ‖q‖∞ (data-relative; 1 for ‖q‖∞ when q = 0)
  double residual_scaled = 0.0;    ///< maxᵢ |min(zᵢ, wᵢ)| / (|qᵢ| + Σⱼ |Mᵢⱼ||zⱼ|) (componentwise)
  double residual_absolute = 0.0;  ///< ‖min(z, w)‖∞
  bool ok() const noexcept { return status == lcp_status::solved; }
};

/// Solves `problem` with `backend` (any model of the LcpBackend concept, lcp_backend.hpp),
/// optionally from a warm start `z0`. Throws nsts::invalid_argument when M is not square or
/// q's size differs (naming them); every numerical outcome is in the result's status.
template <class Backend, class Matrix>
lcp_result solve(const Backend& backend, const lcp_problem<Matrix>& problem,
                 const Eigen::VectorXd& z0 = Eigen::VectorXd()) {
  detail::require_size("M (columns)", problem.M.cols(), problem.M.rows());
  detail::require_size("q", problem.q.size(), problem.M.rows());
  if (z0.size() != 0) detail::require_size("z0", z0.size(), problem.q.size());
  lcp_result res;
  res.z = z0;
  const lcp_report rep = backend.solve(problem.M, problem.q, res.z);
  if (res.z.size() != problem.q.size() || !res.z.allFinite()) {
    res.z.setZero(problem.q.size());  // contract: finite output even on failure
  }
  res.w = problem.M * res.z + problem.q;
  res.status = rep.status;
  res.iterations = rep.iterations;
  const lcp_residual_value r = lcp_residual(problem.M, problem.q, res.z);
  res.residual = r.relative;
  res.residual_scaled = r.scaled;
  res.residual_absolute = r.absolute;
  return res;
}

}  // namespace nsts
