// Unit tests of lcp/lcp_backend.hpp (the backend concept's detection), of
// integrators/default_backend.hpp (the default backend chosen from the contact count), and a
// contract every backend must meet on one-contact problems (status "solved" exactly when a solution exists, z always finite, a solved z passes
// the shared residual, the reported residual is the shared one).

#include "nsts/lcp/lcp_backend.hpp"
#include "nsts/integrators/default_backend.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "lcp_test_support.hpp"

namespace {

using nsts::lcp_status;

static_assert(std::is_same_v<nsts::default_lcp_backend_for<1>, nsts::scalar_lcp>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<2>, nsts::enumerative_lcp<2>>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<4>, nsts::enumerative_lcp<4>>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<5>, nsts::lemke_lcp<5>>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<64>, nsts::lemke_lcp<64>>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<65>, nsts::lemke_lcp<nsts::dynamic>>);
static_assert(std::is_same_v<nsts::default_lcp_backend_for<nsts::dynamic>,
                             nsts::lemke_lcp<nsts::dynamic>>);

struct one_contact_model {
  static constexpr int contacts_at_compile_time = 1;
};
struct three_contact_model {
  static constexpr int contacts_at_compile_time = 3;
};
static_assert(std::is_same_v<nsts::default_lcp_backend_t<one_contact_model>, nsts::scalar_lcp>);
static_assert(
    std::is_same_v<nsts::default_lcp_backend_t<three_contact_model>, nsts::enumerative_lcp<3>>);
// A sparse scene gets block principal pivoting on the sparse Delassus matrix.
struct sparse_constraints {
  static constexpr bool is_sparse = true;
};
struct sparse_model {
  static constexpr int contacts_at_compile_time = nsts::dynamic;
  using constraints_type = sparse_constraints;
};
static_assert(std::is_same_v<nsts::default_lcp_backend_t<sparse_model>, nsts::block_pivoting_lcp>);

// Concept detection: the library's backends pass; structs missing a part do not.
static_assert(nsts::detail::check_lcp_backend<nsts::scalar_lcp>());
static_assert(nsts::detail::check_lcp_backend<nsts::enumerative_lcp<>>());
static_assert(nsts::detail::check_lcp_backend<nsts::enumerative_lcp<5>>());

struct backend_without_max_size {
  template <class W, class Q, class Z>
  nsts::lcp_report solve(const Eigen::MatrixBase<W>&, const Eigen::MatrixBase<Q>&,
                         Eigen::MatrixBase<Z>&) const;
};
struct backend_with_wrong_return {
  static constexpr int max_size = 1;
  template <class W, class Q, class Z>
  bool solve(const Eigen::MatrixBase<W>&, const Eigen::MatrixBase<Q>&, Eigen::MatrixBase<Z>&) const;
};
struct backend_with_mutable_solve {  // solve must be const
  static constexpr int max_size = 1;
  template <class W, class Q, class Z>
  nsts::lcp_report solve(const Eigen::MatrixBase<W>&, const Eigen::MatrixBase<Q>&,
                         Eigen::MatrixBase<Z>&);
};
struct complete_backend {
  static constexpr int max_size = 1;
  template <class W, class Q, class Z>
  nsts::lcp_report solve(const Eigen::MatrixBase<W>&, const Eigen::MatrixBase<Q>&,
                         Eigen::MatrixBase<Z>&) const;
};
static_assert(!nsts::detail::has_max_size<backend_without_max_size>::value);
static_assert(nsts::detail::has_lcp_solve<backend_without_max_size>::value);
static_assert(!nsts::detail::has_lcp_solve<backend_with_wrong_return>::value);
static_assert(!nsts::detail::has_lcp_solve<backend_with_mutable_solve>::value);
static_assert(nsts::detail::has_lcp_solve<complete_backend>::value &&
              nsts::detail::has_max_size<complete_backend>::value);

// ---------------------------------------------------------------------------------------------
// Contract suite over the backends, on one-contact problems whose answer is known in closed
// form: a solution exists iff q ≥ 0 or W > 0, and then z = max(0, −q)/W (z = 0 when q ≥ 0).

template <class Backend>
class LcpBackendContract : public ::testing::Test {};
using backends =
    ::testing::Types<nsts::scalar_lcp, nsts::enumerative_lcp<1>, nsts::enumerative_lcp<>>;
TYPED_TEST_SUITE(LcpBackendContract, backends);

TYPED_TEST(LcpBackendContract, OneContactGrid) {
  const TypeParam backend;
  for (double W : {-1.0, 0.0, 1e-3, 1.0, 1e3}) {
    for (double q : {-2.0, -1e-3, 0.0, 1.0}) {
      SCOPED_TRACE(::testing::Message() << "W = " << W << ", q = " << q);
      const Eigen::Matrix<double, 1, 1> Wm(W), qm(q);
      Eigen::VectorXd z;
      const nsts::lcp_report r = backend.solve(Wm, qm, z);
      ASSERT_EQ(z.size(), 1);
      EXPECT_TRUE(z.allFinite());
      EXPECT_EQ(r.residual, nsts::lcp_residual(Wm, qm, z).relative);
      EXPECT_EQ(r.residual_scaled, nsts::lcp_residual(Wm, qm, z).scaled);
      const bool exists = q >= 0.0 || W > 0.0;
      EXPECT_EQ(r.status, exists ? lcp_status::solved : lcp_status::no_solution);
      if (exists) {
        EXPECT_TRUE(nsts_test::solves_lcp(Wm, qm, z));
        EXPECT_DOUBLE_EQ(z(0), q >= 0.0 ? 0.0 : -q / W);
      }
    }
  }
}

TYPED_TEST(LcpBackendContract, NonFiniteIsReportedNotThrown) {
  const TypeParam backend;
  Eigen::VectorXd z;
  nsts::lcp_report r;
  EXPECT_NO_THROW(r = backend.solve(Eigen::Matrix<double, 1, 1>(std::nan("")),
                                    Eigen::Matrix<double, 1, 1>(-1.0), z));
  EXPECT_EQ(r.status, lcp_status::bad_input);
  EXPECT_TRUE(z.allFinite());
}

TYPED_TEST(LcpBackendContract, TooLargeForTheBoundIsNotApplicable) {
  const TypeParam backend;
  if constexpr (TypeParam::max_size == nsts::dynamic) {
    GTEST_SKIP() << "no compile-time bound";
  } else {
    const Eigen::Index n = TypeParam::max_size + 1;
    Eigen::VectorXd z;
    const auto r = backend.solve(Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Ones(n), z);
    EXPECT_EQ(r.status, lcp_status::not_applicable);
  }
}

}  // namespace
