#pragma once
// Helpers shared by the LCP tests: an independent check of complementarity (not the backends'
// own flag), projected Gauss–Seidel as a second solution method, and random test matrices.
//
// The problem is always  w = W z + q,  0 ≤ z ⊥ w ≥ 0.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "nsts/lcp/lcp_result.hpp"

namespace nsts_test {

/// Success when z solves the LCP to `tol`, checked coefficient by coefficient (z ≥ −tol,
/// w ≥ −tol, |z_i w_i| ≤ tol·max(1, |z_i|, |w_i|), tol scaled by max(1, ‖q‖∞)) and by the
/// shared acceptance rule (lcp_residual_value::within).
template <class MatW, class VecQ, class VecZ>
::testing::AssertionResult solves_lcp(const MatW& W, const VecQ& q, const VecZ& z,
                                      double tol = 1e-10) {
  if (z.size() != q.size()) {
    return ::testing::AssertionFailure() << "z has size " << z.size() << ", expected " << q.size();
  }
  if (!z.allFinite()) return ::testing::AssertionFailure() << "z is not finite: " << z.transpose();
  const double scale = std::max(1.0, q.cwiseAbs().maxCoeff());
  const Eigen::VectorXd w = W * z + q;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double zi = z(i), wi = w(i);
    if (zi < -tol * scale || wi < -tol * scale ||
        std::abs(zi * wi) > tol * scale * std::max({1.0, std::abs(zi), std::abs(wi)})) {
      return ::testing::AssertionFailure() << "component " << i << ": z = " << zi << ", w = " << wi
                                           << " (z = " << z.transpose() << ")";
    }
  }
  const nsts::lcp_residual_value r = nsts::lcp_residual(W, q, z);
  if (!r.within(tol)) {
    return ::testing::AssertionFailure()
           << "shared residual: relative " << r.relative << ", scaled " << r.scaled;
  }
  return ::testing::AssertionSuccess();
}

/// Projected Gauss–Seidel: z_i ← max(0, z_i − w_i / W_ii), to convergence. Converges for
/// symmetric positive definite W and for W with positive diagonal and strict diagonal
/// dominance; used only as an independent second method.
inline Eigen::VectorXd pgs(const Eigen::MatrixXd& W, const Eigen::VectorXd& q,
                           int max_sweeps = 200000) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(q.size());
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    double change = 0.0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double wi = W.row(i).dot(z) + q(i);
      const double zi = std::max(0.0, z(i) - wi / W(i, i));
      change = std::max(change, std::abs(zi - z(i)));
      z(i) = zi;
    }
    if (change <= 1e-14 * std::max(1.0, z.cwiseAbs().maxCoeff())) break;
  }
  return z;
}

/// Random matrix with entries uniform in [−1, 1].
inline Eigen::MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) A(i, j) = u(rng);
  return A;
}

/// Random symmetric positive definite matrix B Bᵀ + ½ I.
inline Eigen::MatrixXd random_spd(std::mt19937& rng, Eigen::Index n) {
  const Eigen::MatrixXd B = random_matrix(rng, n, n);
  return B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace nsts_test
