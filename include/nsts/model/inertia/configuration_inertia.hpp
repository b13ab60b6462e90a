#pragma once
/// @file
/// Inertia policy: configuration-dependent mass matrix `M(q)` given by a callable.

#include <string>
#include <utility>
#include <Eigen/Cholesky>
#include <nsts/core/errors.hpp>
#include <nsts/core/types.hpp>
#include <nsts/model/inertia/mass_check.hpp>

namespace nsts {

/// Configuration-dependent mass `M(q)` (models the Inertia concept), evaluated by a user
/// callable `matrix<N,N> mass_fn(const vector<N>& q)`; each solve factorizes `M(q)` by Cholesky.
/// A mass that is not positive definite at some `q` throws nsts::invalid_argument naming "M(q)"
/// and q from solve (and from every stepper that factors M(q) itself, see
/// integrators/README.md). With a run-time size N, `mass(q)` checks that the callable returned
/// an n×n matrix ("M(q) (rows)", "M(q) (columns)"): a size comparison per call.
/// @tparam N number of degrees of freedom. @tparam MassFn the callable's type.
template <int N, class MassFn>
class configuration_inertia {
 public:
  static constexpr int size = N;
  static constexpr bool is_constant = false;
  using vector_type = vector<N>;
  using matrix_type = matrix<N, N>;

  /// @param dofs number of degrees of freedom (must equal N when N is fixed)
  configuration_inertia(Eigen::Index dofs, MassFn mass_fn) : n_(dofs), fn_(std::move(mass_fn)) {
    detail::require(dofs > 0, "dofs", static_cast<double>(dofs), "must be > 0");
    if (N != dynamic) detail::require_size("dofs", dofs, N);
  }

  Eigen::Index dofs() const noexcept { return n_; }
  matrix_type mass(const vector_type& q) const {
    matrix_type Mq = fn_(q);
    if constexpr (N == dynamic) {  // (a fixed N is guaranteed by the type)
      detail::require_size("M(q) (rows)", Mq.rows(), n_);
      detail::require_size("M(q) (columns)", Mq.cols(), n_);
    }
    return Mq;
  }
  template <class B>
  auto solve(const vector_type& q, const Eigen::MatrixBase<B>& b) const {
    const Eigen::LLT<matrix_type> llt(mass(q));
    detail::require_positive_definite_mass(llt, q);
    return typename B::PlainObject(llt.solve(b));
  }

 private:
  Eigen::Index n_;
  MassFn fn_;
};

/// Deduces the callable's type: `make_configuration_inertia<N>(dofs, fn)`.
template <int N, class MassFn>
configuration_inertia<N, MassFn> make_configuration_inertia(Eigen::Index dofs, MassFn fn) {
  return configuration_inertia<N, MassFn>(dofs, std::move(fn));
}

}  // namespace nsts
