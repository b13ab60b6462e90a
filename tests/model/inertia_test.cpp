// Unit tests of the inertia policies (model/inertia/*.hpp), typed over the sizes {1, 3,
// nsts::dynamic}: solves checked against an independent full-pivoting LU and the residual
// ‖M x − b‖, bad masses rejected with messages naming "M", "m[i]" or "M(q)".

#include "nsts/model/inertia/configuration_inertia.hpp"
#include "nsts/model/inertia/constant_inertia.hpp"
#include "nsts/model/inertia/diagonal_inertia.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "model_test_support.hpp"

namespace {

using nsts::matrix;
using nsts::vector;
using nsts_test::spd_matrix;
using nsts_test::test_matrix;
using nsts_test::test_vector;
using nsts_test::throws_with;

using nsts_test::inf;
using nsts_test::nan;
using nsts_test::rel_diff;


// ---------------------------------------------------------------------------------------------
// constant_inertia

template <class Tag>
class ConstantInertia : public ::testing::Test {};
TYPED_TEST_SUITE(ConstantInertia, nsts_test::sizes, nsts_test::size_names);

TYPED_TEST(ConstantInertia, TraitsAndAccessors) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using I = nsts::constant_inertia<N>;
  static_assert(I::size == N);
  static_assert(I::is_constant);
  static_assert(std::is_same_v<typename I::vector_type, vector<N>>);
  const matrix<N, N> M = spd_matrix<N>(n);
  const I inertia(M);
  EXPECT_EQ(inertia.dofs(), n);
  EXPECT_EQ(inertia.mass(), M);
  const vector<N> q = test_vector<N>(n);
  EXPECT_EQ(inertia.mass(q), M);  // independent of q
}

TYPED_TEST(ConstantInertia, SolveAgreesWithLuAndHasSmallResidual) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const matrix<N, N> M = spd_matrix<N>(n, 0.3);
  const nsts::constant_inertia<N> inertia(M);
  const vector<N> q = test_vector<N>(n, 1.0);
  const vector<N> b = test_vector<N>(n, 2.0);
  const vector<N> x = inertia.solve(q, b);
  const vector<N> x_lu = M.fullPivLu().solve(b);
  EXPECT_LE(rel_diff(x, x_lu), 1e-13);
  EXPECT_LE((M * x - b).cwiseAbs().maxCoeff(), 1e-13 * M.cwiseAbs().maxCoeff());

  // A matrix right-hand side: every column solved.
  const matrix<N, 2> B = test_matrix<N, 2>(n, 2, 5.0);
  const matrix<N, 2> X = inertia.solve(q, B);
  const matrix<N, 2> X_lu = M.fullPivLu().solve(B);
  EXPECT_LE(rel_diff(X, X_lu), 1e-13);
}

TYPED_TEST(ConstantInertia, RejectsNonSymmetric) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  if (n == 1) GTEST_SKIP() << "a 1x1 matrix is always symmetric";
  matrix<N, N> M = spd_matrix<N>(n);
  M(0, n - 1) += 1e-3;
  EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(M); }, {"M", "must be symmetric"}));
}

TYPED_TEST(ConstantInertia, AcceptsRoundOffAsymmetry) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  matrix<N, N> M = spd_matrix<N>(n);
  M(0, n - 1) *= 1.0 + 4e-16;  // within the documented relative tolerance 1e-12
  EXPECT_NO_THROW(nsts::constant_inertia<N> i(M));
}

TYPED_TEST(ConstantInertia, RejectsNotPositiveDefinite) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  matrix<N, N> M = spd_matrix<N>(n);
  M(n - 1, n - 1) = -1.0;  // e_nᵀ M e_n < 0: indefinite (or negative for n = 1)
  EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(M); }, {"M", "positive definite"}));
  const matrix<N, N> Z = matrix<N, N>::Zero(n, n);  // semidefinite
  EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(Z); }, {"M", "positive definite"}));
}

TYPED_TEST(ConstantInertia, RejectsNonFinite) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  matrix<N, N> M = spd_matrix<N>(n);
  M(0, 0) = nan;
  EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(M); }, {"M[0] = ", "nan", "finite"}));
  M(0, 0) = inf;
  EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(M); }, {"M[0] = inf", "finite"}));
}

TYPED_TEST(ConstantInertia, RejectsWrongSize) {
  constexpr int N = TypeParam::value;
  if constexpr (N != nsts::dynamic) {
    GTEST_SKIP() << "a fixed-size matrix cannot have the wrong size";
  } else {
    const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(3, 2);
    EXPECT_TRUE(throws_with([&] { nsts::constant_inertia<N> i(M); },
                            {"M (columns) has size 2, expected 3"}));
  }
}

TEST(ConstantInertiaHand, TwoByTwoSolve) {
  // [[2, 1], [1, 2]] x = (3, 3)  ⇒  x = (1, 1);  [[2, 1], [1, 2]] x = (1, −1)  ⇒  x = (1, −1).
  Eigen::Matrix2d M;
  M << 2.0, 1.0, 1.0, 2.0;
  const nsts::constant_inertia<2> inertia(M);
  const Eigen::Vector2d q = Eigen::Vector2d::Zero();
  const Eigen::Vector2d x = inertia.solve(q, Eigen::Vector2d(3.0, 3.0));
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 1.0, 1e-15);
  const Eigen::Vector2d y = inertia.solve(q, Eigen::Vector2d(1.0, -1.0));
  EXPECT_NEAR(y(0), 1.0, 1e-15);
  EXPECT_NEAR(y(1), -1.0, 1e-15);
}

TEST(ConstantInertiaHand, ScalarMass) {
  const nsts::constant_inertia<1> inertia(2.5);
  EXPECT_EQ(inertia.mass()(0, 0), 2.5);
  const vector<1> x = inertia.solve(vector<1>(0.0), vector<1>(5.0));
  EXPECT_DOUBLE_EQ(x(0), 2.0);
}

TEST(ConstantInertiaHand, ScalarMassRejectsNonPositive) {
  // The value is named; the parameter is "M(0,0)" (the matrix check runs before the check
  // named "m" in the scalar constructor, which is therefore never reached).
  EXPECT_TRUE(throws_with([] { nsts::constant_inertia<1> i(-2.0); }, {"m = -2", "> 0"}));
  EXPECT_TRUE(throws_with([] { nsts::constant_inertia<1> i(0.0); }, {"m = 0", "> 0"}));
  EXPECT_TRUE(throws_with([] { nsts::constant_inertia<1> i(nan); }, {"nan", "finite"}));
}

// Regression test of a fixed bug: constant_inertia<dynamic> with a 0×0 matrix is not rejected:
// the constructor calls maxCoeff() on an empty matrix and reads M_(0, 0) (Eigen assertion in
// Debug, segmentation fault in Release). Expected: nsts::invalid_argument naming "M".
TEST(ConstantInertiaHand, RejectsEmptyMatrix) {
  EXPECT_TRUE(
      throws_with([] { nsts::constant_inertia<nsts::dynamic> i(Eigen::MatrixXd(0, 0)); }, {"M"}));
}

// ---------------------------------------------------------------------------------------------
// diagonal_inertia

template <class Tag>
class DiagonalInertia : public ::testing::Test {};
TYPED_TEST_SUITE(DiagonalInertia, nsts_test::sizes, nsts_test::size_names);

// Masses 1.5, 2.5, 3.5, …
template <int N>
vector<N> masses(Eigen::Index n) {
  vector<N> m;
  m.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) m(i) = 1.5 + static_cast<double>(i);
  return m;
}

TYPED_TEST(DiagonalInertia, TraitsAndAccessors) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using I = nsts::diagonal_inertia<N>;
  static_assert(I::size == N);
  static_assert(I::is_constant);
  const vector<N> m = masses<N>(n);
  const I inertia(m);
  EXPECT_EQ(inertia.dofs(), n);
  EXPECT_EQ(inertia.masses(), m);
  const matrix<N, N> M = inertia.mass();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) EXPECT_EQ(M(i, j), i == j ? m(i) : 0.0);
  EXPECT_EQ(inertia.mass(test_vector<N>(n)), M);
}

TYPED_TEST(DiagonalInertia, SolveIsADivision) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const vector<N> m = masses<N>(n);
  const nsts::diagonal_inertia<N> inertia(m);
  const vector<N> q = test_vector<N>(n);
  const vector<N> b = test_vector<N>(n, 3.0);
  const vector<N> x = inertia.solve(q, b);
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(x(i), b(i) / m(i)) << i;

  // Powers of two: the division is exact.
  vector<N> m2;
  m2.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) m2(i) = std::ldexp(1.0, static_cast<int>(i) - 1);
  const vector<N> y = nsts::diagonal_inertia<N>(m2).solve(q, b);
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(y(i), b(i) / m2(i)) << i;

  // A matrix right-hand side, and agreement with the dense constant_inertia (second method).
  const matrix<N, 2> B = test_matrix<N, 2>(n, 2, 1.0);
  const matrix<N, 2> X = inertia.solve(q, B);
  const matrix<N, 2> X_dense = nsts::constant_inertia<N>(inertia.mass()).solve(q, B);
  EXPECT_LE(rel_diff(X, X_dense), 1e-15);
}

TYPED_TEST(DiagonalInertia, RejectsNonPositiveMassNamingIt) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const Eigen::Index k = n > 1 ? 1 : 0;
  const std::string name = "m[" + std::to_string(k) + "] = ";
  for (double bad : {0.0, -3.0, -0.0}) {
    vector<N> m = masses<N>(n);
    m(k) = bad;
    EXPECT_TRUE(throws_with([&] { nsts::diagonal_inertia<N> i(m); },
                            {name.c_str(), "must be finite and > 0"}))
        << bad;
  }
  vector<N> m = masses<N>(n);
  m(k) = nan;
  EXPECT_TRUE(throws_with([&] { nsts::diagonal_inertia<N> i(m); }, {name.c_str(), "nan"}));
  m(k) = inf;
  EXPECT_TRUE(throws_with([&] { nsts::diagonal_inertia<N> i(m); }, {(name + "inf").c_str()}));
}

TEST(DiagonalInertiaHand, MessageNamesMOne) {
  EXPECT_TRUE(throws_with([] { nsts::diagonal_inertia<3> i(Eigen::Vector3d(1.0, 0.0, 2.0)); },
                          {"m[1] = 0: must be finite and > 0"}));
  EXPECT_TRUE(throws_with([] { nsts::diagonal_inertia<3> i(Eigen::Vector3d(1.0, -4.0, 2.0)); },
                          {"m[1] = -4: must be finite and > 0"}));
  // The first bad mass is the one named.
  EXPECT_TRUE(throws_with([] { nsts::diagonal_inertia<3> i(Eigen::Vector3d(-1.0, -4.0, 2.0)); },
                          {"m[0] = -1"}));
}

// Regression test of a fixed bug: diagonal_inertia<dynamic> accepts an empty mass vector
// (dofs() == 0), while configuration_inertia rejects dofs <= 0 ("dofs = 0: must be > 0").
// Expected: nsts::invalid_argument naming "m".
TEST(DiagonalInertiaHand, RejectsEmptyMassVector) {
  EXPECT_TRUE(
      throws_with([] { nsts::diagonal_inertia<nsts::dynamic> i{Eigen::VectorXd()}; }, {"m"}));
}

// ---------------------------------------------------------------------------------------------
// configuration_inertia

template <class Tag>
class ConfigurationInertia : public ::testing::Test {};
TYPED_TEST_SUITE(ConfigurationInertia, nsts_test::sizes, nsts_test::size_names);

// M(q) = S + diag(q²) with S symmetric positive definite: SPD for every q, depends on q.
template <int N>
struct mass_of_q {
  int* calls;
  matrix<N, N> operator()(const vector<N>& q) const {
    ++*calls;
    matrix<N, N> M = spd_matrix<N>(q.size(), 0.7);
    M.diagonal() += q.cwiseAbs2();
    return M;
  }
};

TYPED_TEST(ConfigurationInertia, MassComesFromTheCallable) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  int calls = 0;
  const auto inertia = nsts::make_configuration_inertia<N>(n, mass_of_q<N>{&calls});
  using I = std::decay_t<decltype(inertia)>;
  static_assert(I::size == N);
  static_assert(!I::is_constant);
  EXPECT_EQ(inertia.dofs(), n);
  const vector<N> q1 = test_vector<N>(n, 1.0);
  const vector<N> q2 = 2.0 * q1;
  int dummy = 0;
  const mass_of_q<N> reference{&dummy};
  EXPECT_EQ(inertia.mass(q1), reference(q1));
  EXPECT_EQ(inertia.mass(q2), reference(q2));
  EXPECT_NE(inertia.mass(q1), inertia.mass(q2));
  EXPECT_EQ(calls, 4);
}

TYPED_TEST(ConfigurationInertia, SolveAgreesWithLu) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  int calls = 0;
  const nsts::configuration_inertia<N, mass_of_q<N>> inertia(n, mass_of_q<N>{&calls});
  const vector<N> q = test_vector<N>(n, 2.0);
  const vector<N> b = test_vector<N>(n, 4.0);
  const vector<N> x = inertia.solve(q, b);
  EXPECT_EQ(calls, 1);  // one evaluation of M(q) per solve
  const matrix<N, N> M = inertia.mass(q);
  EXPECT_LE(rel_diff(x, vector<N>(M.fullPivLu().solve(b))), 1e-13);
  EXPECT_LE((M * x - b).cwiseAbs().maxCoeff(), 1e-13 * M.cwiseAbs().maxCoeff());
  const matrix<N, 2> B = test_matrix<N, 2>(n, 2, 6.0);
  const matrix<N, 2> X = inertia.solve(q, B);
  EXPECT_LE(rel_diff(X, matrix<N, 2>(M.fullPivLu().solve(B))), 1e-13);
}

TYPED_TEST(ConfigurationInertia, NotPositiveDefiniteThrowsNamingMq) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  // SPD for q(0) < 10, negative definite beyond.
  const auto fn = [](const vector<N>& q) -> matrix<N, N> {
    const double s = q(0) < 10.0 ? 1.0 : -1.0;
    return s * spd_matrix<N>(q.size());
  };
  const auto inertia = nsts::make_configuration_inertia<N>(n, fn);
  vector<N> q = vector<N>::Zero(n);
  const vector<N> b = vector<N>::Ones(n);
  EXPECT_NO_THROW(inertia.solve(q, b));
  q(0) = 11.0;
  EXPECT_TRUE(
      throws_with([&] { inertia.solve(q, b); }, {"M(q) at q = (11", "positive definite"}));
}

// A run-time-size M(q) callable that returns a matrix of the wrong shape is caught where it
// returns (before any Eigen operation on it: in a Debug build Eigen would assert instead),
// naming M(q) and both sizes. (Before this check, mass(q) returned it and solve factored it.)
TEST(ConfigurationInertiaSizes, RejectsWrongSizeOfMq) {
  const auto rows = nsts::make_configuration_inertia<nsts::dynamic>(
      3, [](const Eigen::VectorXd&) -> Eigen::MatrixXd { return Eigen::MatrixXd::Identity(2, 2); });
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  EXPECT_TRUE(throws_with([&] { (void)rows.mass(q); }, {"M(q) (rows) has size 2, expected 3"}));
  EXPECT_TRUE(throws_with([&] { (void)rows.solve(q, Eigen::VectorXd::Ones(3)); },
                          {"M(q) (rows) has size 2, expected 3"}));
  const auto cols = nsts::make_configuration_inertia<nsts::dynamic>(
      3, [](const Eigen::VectorXd&) -> Eigen::MatrixXd { return Eigen::MatrixXd::Identity(3, 4); });
  EXPECT_TRUE(throws_with([&] { (void)cols.mass(q); }, {"M(q) (columns) has size 4, expected 3"}));
  const auto good = nsts::make_configuration_inertia<nsts::dynamic>(
      3, [](const Eigen::VectorXd&) -> Eigen::MatrixXd { return Eigen::MatrixXd::Identity(3, 3); });
  EXPECT_NO_THROW((void)good.mass(q));
}

TYPED_TEST(ConfigurationInertia, RejectsBadDofs) {
  constexpr int N = TypeParam::value;
  int calls = 0;
  using I = nsts::configuration_inertia<N, mass_of_q<N>>;
  EXPECT_TRUE(throws_with([&] { I i(0, mass_of_q<N>{&calls}); }, {"dofs = 0: must be > 0"}));
  EXPECT_TRUE(throws_with([&] { I i(-2, mass_of_q<N>{&calls}); }, {"dofs = -2"}));
  if constexpr (N != nsts::dynamic) {
    EXPECT_TRUE(
        throws_with([&] { I i(N + 1, mass_of_q<N>{&calls}); }, {"dofs has size", "expected"}));
  }
  EXPECT_EQ(calls, 0);
}

}  // namespace
