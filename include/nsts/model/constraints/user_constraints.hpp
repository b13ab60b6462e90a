#pragma once
/// @file
/// Constraints policy: user gap function `g(q)` and Jacobian `G(q) = ∇g(q)`.

#include <utility>
#include <nsts/core/errors.hpp>
#include <nsts/core/types.hpp>

namespace nsts {

/// `m` unilateral constraints `g(q) ≥ 0` given by callables (models the Constraints concept,
/// nonlinear category).
/// @tparam N degrees of freedom; @tparam M contacts.
/// @tparam GapFn `vector<M> (const vector<N>& q)`.
/// @tparam JacFn `matrix<N,M> (const vector<N>& q)`: `G(q) = ∇g(q)`, column α the gradient of
///   `g^α`, so that the local velocity is `U = Gᵀ v`.
/// With run-time sizes, gap() and jacobian() check the sizes the callables return (m, and
/// n×m with n = q.size()): nsts::invalid_argument naming "g(q) (size)", "G(q) (rows)" or
/// "G(q) (columns)" and both sizes, at the cost of a size comparison per call (compile-time
/// sizes are guaranteed by the types). Whether G is the gradient of g is not checked on the
/// hot path: nsts::check_model (model/check_model.hpp) compares it with finite differences.
template <int N, int M, class GapFn, class JacFn>
class user_constraints {
 public:
  static constexpr int size = N;
  static constexpr int contacts = M;
  static constexpr bool is_linear = false;
  using vector_type = vector<N>;
  using gap_type = vector<M>;
  using jacobian_type = matrix<N, M>;

  user_constraints(Eigen::Index count, GapFn gap_fn, JacFn jac_fn)
      : m_(count), gap_(std::move(gap_fn)), jac_(std::move(jac_fn)) {
    detail::require(count > 0, "contacts", static_cast<double>(count), "must be > 0");
    if (M != dynamic) detail::require_size("contacts", count, M);
  }

  Eigen::Index count() const noexcept { return m_; }
  gap_type gap(const vector_type& q) const {
    gap_type g = gap_(q);
    if constexpr (M == dynamic) detail::require_size("g(q) (size)", g.size(), m_);
    return g;
  }
  jacobian_type jacobian(const vector_type& q) const {
    jacobian_type G = jac_(q);
    if constexpr (N == dynamic) detail::require_size("G(q) (rows)", G.rows(), q.size());
    if constexpr (M == dynamic) detail::require_size("G(q) (columns)", G.cols(), m_);
    return G;
  }

 private:
  Eigen::Index m_;
  GapFn gap_;
  JacFn jac_;
};

/// Deduces the callables: `make_user_constraints<N, M>(m, g, G)`.
template <int N, int M, class GapFn, class JacFn>
user_constraints<N, M, GapFn, JacFn> make_user_constraints(Eigen::Index count, GapFn g,
                                                           JacFn G) {
  return user_constraints<N, M, GapFn, JacFn>(count, std::move(g), std::move(G));
}

}  // namespace nsts
