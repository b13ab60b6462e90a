#pragma once
/// @file
/// The positive-definiteness check of a configuration-dependent mass matrix M(q), shared by
/// configuration_inertia::solve, the steppers that factor M(q) themselves, and check_model.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <nsts/core/compiler.hpp>
#include <nsts/core/errors.hpp>

namespace nsts::detail {

/// "(q0, q1, …)" with at most 8 coordinates, for error messages.
inline std::string format_vector(const Eigen::Ref<const Eigen::VectorXd>& q) {
  std::string s = "(";
  const Eigen::Index shown = q.size() < 8 ? q.size() : 8;
  for (Eigen::Index i = 0; i < shown; ++i) {
    if (i > 0) s += ", ";
    s += format_value(q(i));
  }
  if (shown < q.size()) s += ", ...";
  return s + ")";
}

[[noreturn]] NSTS_COLD inline void throw_mass_not_positive_definite(
    const Eigen::Ref<const Eigen::VectorXd>& q) {
  throw invalid_argument("M(q) at q = " + format_vector(q) +
                         ": mass matrix must be positive definite (Cholesky failed)");
}

/// Throws nsts::invalid_argument naming "M(q)" and q unless the Cholesky factorization `llt` of
/// M(q) succeeded (a non-finite M(q) fails it too).
template <class LLT, class Q>
void require_positive_definite_mass(const LLT& llt, const Q& q) {
  if (llt.info() != Eigen::Success) throw_mass_not_positive_definite(q);
}

/// The same for a mass matrix not yet factored: one Cholesky factorization of `Mq`.
template <class MatM, class Q>
void require_positive_definite_mass_matrix(const Eigen::MatrixBase<MatM>& Mq, const Q& q) {
  const Eigen::LLT<typename MatM::PlainObject> llt(Mq.derived());
  require_positive_definite_mass(llt, q);
}

}  // namespace nsts::detail
