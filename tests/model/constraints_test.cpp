// Unit tests of the constraints policies (model/constraints/*.hpp), typed over the sizes {1, 3,
// nsts::dynamic}: gaps g(q) = Hᵀq + w against hand loops, Jacobians, size and finiteness checks,
// and user constraints against linear ones built from the same data (second method).

#include "nsts/model/constraints/linear_constraints.hpp"
#include "nsts/model/constraints/user_constraints.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "model_test_support.hpp"
#include "nsts/model/concepts.hpp"

namespace {

using nsts::matrix;
using nsts::vector;
using nsts_test::test_matrix;
using nsts_test::test_vector;
using nsts_test::throws_with;

using nsts_test::nan;

template <class Tag>
class Constraints : public ::testing::Test {};
TYPED_TEST_SUITE(Constraints, nsts_test::sizes, nsts_test::size_names);

TYPED_TEST(Constraints, LinearGapAndJacobian) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using C = nsts::linear_constraints<N, 2>;
  static_assert(C::size == N && C::contacts == 2 && C::is_linear);
  static_assert(nsts::is_constraints_v<C>);
  const matrix<N, 2> H = test_matrix<N, 2>(n, 2, 1.0);
  const vector<2> w(0.5, -0.25);
  const C c(H, w);
  EXPECT_EQ(c.count(), 2);
  EXPECT_EQ(c.jacobian(), H);
  EXPECT_EQ(c.offset(), w);
  const vector<N> q = test_vector<N>(n, 2.0);
  EXPECT_EQ(c.jacobian(q), H);  // constant G = H
  const vector<2> g = c.gap(q);
  for (Eigen::Index a = 0; a < 2; ++a) {
    double ga = w(a);
    for (Eigen::Index i = 0; i < n; ++i) ga += H(i, a) * q(i);
    EXPECT_NEAR(g(a), ga, 1e-15) << a;
  }
  // The gradient of each gap is its column of H (central differences).
  for (Eigen::Index i = 0; i < n; ++i) {
    vector<N> qp = q, qm = q;
    qp(i) += 1e-4;
    qm(i) -= 1e-4;
    const vector<2> dg = (c.gap(qp) - c.gap(qm)) / 2e-4;
    EXPECT_NEAR(dg(0), H(i, 0), 1e-10);
    EXPECT_NEAR(dg(1), H(i, 1), 1e-10);
  }
}

TYPED_TEST(Constraints, LinearWithRunTimeContactCount) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using C = nsts::linear_constraints<N, nsts::dynamic>;
  static_assert(C::contacts == nsts::dynamic);
  const matrix<N, nsts::dynamic> H = test_matrix<N, nsts::dynamic>(n, 5, 3.0);
  const Eigen::VectorXd w = test_vector<nsts::dynamic>(5, 4.0);
  const C c(H, w);
  EXPECT_EQ(c.count(), 5);
  const vector<N> q = test_vector<N>(n, 5.0);
  const Eigen::VectorXd g = c.gap(q);
  ASSERT_EQ(g.size(), 5);
  EXPECT_LE((g - (H.transpose() * q + w)).cwiseAbs().maxCoeff(), 1e-15);
  // w must have one entry per column of H.
  EXPECT_TRUE(
      throws_with([&] { C bad(H, Eigen::VectorXd::Zero(4)); }, {"w has size 4, expected 5"}));
}

TYPED_TEST(Constraints, LinearRejectsNonFinite) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using C = nsts::linear_constraints<N, 2>;
  matrix<N, 2> H = test_matrix<N, 2>(n, 2);
  vector<2> w(0.0, 0.0);
  w(1) = nan;
  EXPECT_TRUE(throws_with([&] { C c(H, w); }, {"w[1] = ", "nan", "finite"}));
  w(1) = 0.0;
  H(0, 1) = std::numeric_limits<double>::infinity();
  const std::string name = "H[" + std::to_string(n) + "] = inf";  // column-major index of (0, 1)
  EXPECT_TRUE(throws_with([&] { C c(H, w); }, {name.c_str(), "finite"}));
}

// Particle outside the unit disc and above the line q₁ = −2 (for n ≥ 2; n = 1: q ≥ −2 twice):
// g₀ = |q|² − 1, g₁ = q_{n−1} + 2;  G = [2q, e_{n−1}].
template <int N>
struct disc_gap {
  int* calls;
  vector<2> operator()(const vector<N>& q) const {
    ++*calls;
    return vector<2>(q.squaredNorm() - 1.0, q(q.size() - 1) + 2.0);
  }
};
template <int N>
struct disc_jacobian {
  matrix<N, 2> operator()(const vector<N>& q) const {
    matrix<N, 2> G = matrix<N, 2>::Zero(q.size(), 2);
    G.col(0) = 2.0 * q;
    G(q.size() - 1, 1) = 1.0;
    return G;
  }
};

TYPED_TEST(Constraints, UserGapAndJacobianFromTheCallables) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  int calls = 0;
  const auto c = nsts::make_user_constraints<N, 2>(2, disc_gap<N>{&calls}, disc_jacobian<N>{});
  using C = std::decay_t<decltype(c)>;
  static_assert(C::size == N && C::contacts == 2 && !C::is_linear);
  static_assert(nsts::is_constraints_v<C>);
  EXPECT_EQ(c.count(), 2);
  const vector<N> q = test_vector<N>(n, 1.0);
  const vector<2> g = c.gap(q);
  EXPECT_EQ(calls, 1);
  double r2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) r2 += q(i) * q(i);
  EXPECT_NEAR(g(0), r2 - 1.0, 1e-15);
  EXPECT_EQ(g(1), q(n - 1) + 2.0);
  const matrix<N, 2> G = c.jacobian(q);
  EXPECT_EQ(G, disc_jacobian<N>{}(q));
  // G = ∇g (column α the gradient of g^α), checked by central differences of the gap.
  for (Eigen::Index i = 0; i < n; ++i) {
    vector<N> qp = q, qm = q;
    qp(i) += 1e-5;
    qm(i) -= 1e-5;
    const vector<2> dg = (c.gap(qp) - c.gap(qm)) / 2e-5;
    EXPECT_NEAR(dg(0), G(i, 0), 1e-9) << i;
    EXPECT_NEAR(dg(1), G(i, 1), 1e-9) << i;
  }
}

TYPED_TEST(Constraints, UserReproducesLinear) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const matrix<N, 2> H = test_matrix<N, 2>(n, 2, 7.0);
  const vector<2> w(-0.5, 1.5);
  const nsts::linear_constraints<N, 2> lin(H, w);
  const auto usr = nsts::make_user_constraints<N, 2>(
      2, [H, w](const vector<N>& q) -> vector<2> { return H.transpose() * q + w; },
      [H](const vector<N>&) -> matrix<N, 2> { return H; });
  for (double s : {-1.0, 0.0, 2.0}) {
    const vector<N> q = s * test_vector<N>(n, 8.0);
    EXPECT_EQ(usr.gap(q), lin.gap(q));
    EXPECT_EQ(usr.jacobian(q), lin.jacobian(q));
  }
}

TYPED_TEST(Constraints, UserRejectsBadCount) {
  constexpr int N = TypeParam::value;
  int calls = 0;
  using C = nsts::user_constraints<N, 2, disc_gap<N>, disc_jacobian<N>>;
  EXPECT_TRUE(throws_with([&] { C c(0, disc_gap<N>{&calls}, disc_jacobian<N>{}); },
                          {"contacts = 0: must be > 0"}));
  EXPECT_TRUE(throws_with([&] { C c(3, disc_gap<N>{&calls}, disc_jacobian<N>{}); },
                          {"contacts has size 3, expected 2"}));
  using D = nsts::user_constraints<N, nsts::dynamic, disc_gap<N>, disc_jacobian<N>>;
  EXPECT_TRUE(
      throws_with([&] { D d(-1, disc_gap<N>{&calls}, disc_jacobian<N>{}); }, {"contacts = -1"}));
  EXPECT_NO_THROW(D(7, disc_gap<N>{&calls}, disc_jacobian<N>{}));
  EXPECT_EQ(calls, 0);
}

// Run-time sizes: a gap or Jacobian callable returning the wrong size is caught where it
// returns, naming the callable and both sizes (before, gap() and jacobian() returned it and the
// stepper read past its end, or Eigen asserted in a Debug build).
TEST(UserConstraintsSizes, RejectsWrongSizesReturnedByTheCallables) {
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;
  const Vec q = Vec::Zero(3);
  // Two contacts declared; the gap returns one value.
  const auto short_gap = nsts::make_user_constraints<nsts::dynamic, nsts::dynamic>(
      2, [](const Vec&) -> Vec { return Vec::Zero(1); },
      [](const Vec& x) -> Mat { return Mat::Zero(x.size(), 2); });
  EXPECT_TRUE(throws_with([&] { (void)short_gap.gap(q); }, {"g(q) (size) has size 1, expected 2"}));
  EXPECT_NO_THROW((void)short_gap.jacobian(q));
  // The Jacobian with a row too few (2 × 2 for 3 dofs), then a column too many.
  const auto bad_rows = nsts::make_user_constraints<nsts::dynamic, nsts::dynamic>(
      2, [](const Vec&) -> Vec { return Vec::Zero(2); },
      [](const Vec&) -> Mat { return Mat::Zero(2, 2); });
  EXPECT_NO_THROW((void)bad_rows.gap(q));
  EXPECT_TRUE(
      throws_with([&] { (void)bad_rows.jacobian(q); }, {"G(q) (rows) has size 2, expected 3"}));
  const auto bad_cols = nsts::make_user_constraints<nsts::dynamic, nsts::dynamic>(
      2, [](const Vec&) -> Vec { return Vec::Zero(2); },
      [](const Vec&) -> Mat { return Mat::Zero(3, 3); });
  EXPECT_TRUE(throws_with([&] { (void)bad_cols.jacobian(q); },
                          {"G(q) (columns) has size 3, expected 2"}));
  // Fixed contacts, run-time dofs: the rows are still checked.
  const auto fixed_m = nsts::make_user_constraints<nsts::dynamic, 1>(
      1, [](const Vec& x) -> vector<1> { return vector<1>(x(0)); },
      [](const Vec&) -> matrix<nsts::dynamic, 1> { return Vec::Zero(4); });
  EXPECT_TRUE(
      throws_with([&] { (void)fixed_m.jacobian(q); }, {"G(q) (rows) has size 4, expected 3"}));
}

}  // namespace
