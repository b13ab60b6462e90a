// Unit tests of the force policies (model/force/*.hpp), typed over the sizes {1, 3,
// nsts::dynamic}: values against hand-written loops, Jacobians against finite differences of
// the force (and the finite-difference Jacobian of user_force against an analytic one),
// potentials against their definition and their gradient, the evaluation count of
// finite-difference Jacobians against the calls actually made.

#include "nsts/model/force/linear_force.hpp"
#include "nsts/model/force/no_force.hpp"
#include "nsts/model/force/user_force.hpp"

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
using nsts_test::rel_diff;

template <class Tag>
class Forces : public ::testing::Test {};
TYPED_TEST_SUITE(Forces, nsts_test::sizes, nsts_test::size_names);


// Central-difference Jacobian of f(t, q, v) with respect to q (wrt_q) or v: a second method,
// independent of user_force's forward differences.
template <int N, class F>
matrix<N, N> central_jacobian(const F& f, double t, const vector<N>& q, const vector<N>& v,
                              bool wrt_q, double step = 1e-5) {
  const Eigen::Index n = q.size();
  matrix<N, N> J;
  J.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    vector<N> qp = q, qm = q, vp = v, vm = v;
    (wrt_q ? qp : vp)(j) += step;
    (wrt_q ? qm : vm)(j) -= step;
    J.col(j) = (f(t, qp, vp) - f(t, qm, vm)) / (2.0 * step);
  }
  return J;
}

// ---------------------------------------------------------------------------------------------
// no_force, constant_force

TYPED_TEST(Forces, NoForceIsZeroEverywhere) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using F = nsts::no_force<N>;
  static_assert(F::size == N && F::is_linear);
  static_assert(!F::has_load && !F::has_damping && !F::has_stiffness);
  static_assert(nsts::is_force_v<F>);
  const F f;
  const vector<N> q = test_vector<N>(n, 1.0), v = test_vector<N>(n, 2.0);
  const vector<N> value = f(3.0, q, v);
  ASSERT_EQ(value.size(), n);
  EXPECT_TRUE(value.isZero(0.0));
  const matrix<N, N> Jq = f.jacobian_q(3.0, q, v), Jv = f.jacobian_v(3.0, q, v);
  ASSERT_EQ(Jq.rows(), n);
  ASSERT_EQ(Jq.cols(), n);
  ASSERT_EQ(Jv.rows(), n);
  EXPECT_TRUE(Jq.isZero(0.0));
  EXPECT_TRUE(Jv.isZero(0.0));
  EXPECT_EQ(f.potential(q), 0.0);
}

TYPED_TEST(Forces, ConstantForceValueJacobiansPotential) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using F = nsts::constant_force<N>;
  static_assert(F::is_linear && F::has_load && !F::has_damping && !F::has_stiffness);
  static_assert(nsts::is_force_v<F>);
  const vector<N> f0 = test_vector<N>(n, 0.5);
  const F f(f0);
  const vector<N> q = test_vector<N>(n, 1.0), v = test_vector<N>(n, 2.0);
  EXPECT_EQ(f(0.0, q, v), f0);
  EXPECT_EQ(f(7.0, 2.0 * q, -v), f0);  // independent of t, q, v
  EXPECT_EQ(f.load(5.0), f0);
  EXPECT_TRUE(f.jacobian_q(0.0, q, v).isZero(0.0));
  EXPECT_TRUE(f.jacobian_v(0.0, q, v).isZero(0.0));
  EXPECT_EQ(f.jacobian_q(0.0, q, v).rows(), n);
  double V = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) V -= f0(i) * q(i);
  EXPECT_NEAR(f.potential(q), V, 1e-15);
}

TYPED_TEST(Forces, ConstantForceRejectsNonFinite) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  vector<N> f0 = vector<N>::Ones(n);
  f0(n - 1) = nan;
  const std::string name = "f[" + std::to_string(n - 1) + "] = ";
  EXPECT_TRUE(throws_with([&] { nsts::constant_force<N> f(f0); }, {name.c_str(), "finite"}));
}

// ---------------------------------------------------------------------------------------------
// linear_force

// Hand loop for f − C v − K q (no Eigen products).
template <int N>
vector<N> linear_by_hand(const vector<N>& f, const matrix<N, N>& C, const matrix<N, N>& K,
                         const vector<N>& q, const vector<N>& v) {
  vector<N> out = f;
  for (Eigen::Index i = 0; i < f.size(); ++i)
    for (Eigen::Index j = 0; j < f.size(); ++j) out(i) -= C(i, j) * v(j) + K(i, j) * q(j);
  return out;
}

TYPED_TEST(Forces, LinearForceValueAndJacobians) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using F = nsts::linear_force<N>;
  static_assert(F::is_linear && F::has_load && F::has_damping && F::has_stiffness);
  static_assert(nsts::is_force_v<F>);
  const vector<N> f0 = test_vector<N>(n, 0.1);
  // Neither C nor K need be symmetric (only the potential needs a symmetric K).
  const matrix<N, N> C = test_matrix<N, N>(n, n, 1.0);
  const matrix<N, N> K = test_matrix<N, N>(n, n, 2.0);
  const F f = nsts::make_linear_force<N>(f0, C, K);
  const vector<N> q = test_vector<N>(n, 3.0), v = test_vector<N>(n, 4.0);
  EXPECT_LE(rel_diff(f(0.5, q, v), linear_by_hand<N>(f0, C, K, q, v)), 1e-15);
  EXPECT_EQ(f.load(0.5), f0);
  EXPECT_EQ(f.damping(), C);
  EXPECT_EQ(f.stiffness(), K);
  EXPECT_EQ(f.jacobian_q(0.5, q, v), (matrix<N, N>(-K)));
  EXPECT_EQ(f.jacobian_v(0.5, q, v), (matrix<N, N>(-C)));
  // Second method: central differences of the force itself (exact up to rounding: linear).
  EXPECT_LE(rel_diff(central_jacobian<N>(f, 0.5, q, v, true), -K), 1e-9);
  EXPECT_LE(rel_diff(central_jacobian<N>(f, 0.5, q, v, false), -C), 1e-9);
}

TYPED_TEST(Forces, LinearForcePotential) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const vector<N> f0 = test_vector<N>(n, 0.2);
  const matrix<N, N> S = test_matrix<N, N>(n, n, 2.0);
  const matrix<N, N> K = S * S.transpose();
  const auto f = nsts::make_linear_force<N>(f0, matrix<N, N>::Zero(n, n), K);
  const vector<N> q = test_vector<N>(n, 5.0);
  double V = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    V -= f0(i) * q(i);
    for (Eigen::Index j = 0; j < n; ++j) V += 0.5 * q(i) * K(i, j) * q(j);
  }
  EXPECT_NEAR(f.potential(q), V, 1e-14);
  // −∇V = f₀ − K q is the force at v = 0 (central differences of V).
  const vector<N> zero = vector<N>::Zero(n);
  const vector<N> force = f(0.0, q, zero);
  for (Eigen::Index j = 0; j < n; ++j) {
    vector<N> qp = q, qm = q;
    qp(j) += 1e-5;
    qm(j) -= 1e-5;
    EXPECT_NEAR(-(f.potential(qp) - f.potential(qm)) / 2e-5, force(j), 1e-9) << j;
  }
}

// A time-dependent load f(t) = a + t b, as a user Load callable.
template <int N>
struct ramp_load {
  vector<N> a, b;
  vector<N> operator()(double t) const { return a + t * b; }
};

TYPED_TEST(Forces, LinearForceWithTimeDependentLoad) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  using F = nsts::linear_force<N, ramp_load<N>>;
  static_assert(nsts::is_force_v<F>);
  // A potential is only defined for a constant load.
  static_assert(!nsts::detail::has_potential<F>::value);
  static_assert(nsts::detail::has_potential<nsts::linear_force<N>>::value);
  const ramp_load<N> load{test_vector<N>(n, 1.0), test_vector<N>(n, 2.0)};
  const matrix<N, N> C = test_matrix<N, N>(n, n, 3.0), K = test_matrix<N, N>(n, n, 4.0);
  const F f(load, C, K);
  const vector<N> q = test_vector<N>(n, 5.0), v = test_vector<N>(n, 6.0);
  for (double t : {0.0, 0.25, 3.0}) {
    const vector<N> ft = load.a + t * load.b;
    EXPECT_EQ(f.load(t), ft);
    EXPECT_LE(rel_diff(f(t, q, v), linear_by_hand<N>(ft, C, K, q, v)), 1e-15) << t;
  }
  EXPECT_NE(f(0.0, q, v), f(1.0, q, v));
  EXPECT_EQ(f.jacobian_q(2.0, q, v), (matrix<N, N>(-K)));
  EXPECT_EQ(f.jacobian_v(2.0, q, v), (matrix<N, N>(-C)));
}

TYPED_TEST(Forces, LinearForceRejectsNonFinite) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const matrix<N, N> I = matrix<N, N>::Identity(n, n);
  matrix<N, N> bad = I;
  bad(0, 0) = nan;
  const vector<N> f0 = vector<N>::Zero(n);
  EXPECT_TRUE(throws_with([&] { nsts::make_linear_force<N>(f0, bad, I); }, {"C[0] = ", "nan"}));
  EXPECT_TRUE(throws_with([&] { nsts::make_linear_force<N>(f0, I, bad); }, {"K[0] = ", "nan"}));
  vector<N> fbad = f0;
  fbad(0) = nan;
  EXPECT_TRUE(throws_with([&] { nsts::make_linear_force<N>(fbad, I, I); }, {"f[0] = ", "nan"}));
}

TEST(LinearForceSizes, RejectsMismatchedMatrices) {
  using F = nsts::linear_force<nsts::dynamic>;
  const Eigen::VectorXd f0 = Eigen::VectorXd::Zero(3);
  const Eigen::MatrixXd I3 = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_TRUE(throws_with([&] { F f({f0}, Eigen::MatrixXd::Zero(3, 2), I3); },
                          {"C (columns) has size 2, expected 3"}));
  EXPECT_TRUE(throws_with([&] { F f({f0}, I3, Eigen::MatrixXd::Zero(2, 3)); },
                          {"K (rows) has size 2, expected 3"}));
  EXPECT_TRUE(throws_with([&] { F f({f0}, I3, Eigen::MatrixXd::Zero(3, 4)); },
                          {"K (columns) has size 4, expected 3"}));
}

TEST(LinearForceHand, OneDofOscillator) {
  // m v' = f − c v − k q with f = 2, c = 0.5, k = 4 at q = 0.25, v = −2:  2 + 1 − 1 = 2.
  const auto f = nsts::make_linear_force<1>(vector<1>(2.0), matrix<1, 1>(0.5), matrix<1, 1>(4.0));
  EXPECT_EQ(f(0.0, vector<1>(0.25), vector<1>(-2.0))(0), 2.0);
  // V = ½·4·0.25² − 2·0.25 = 0.125 − 0.5.
  EXPECT_EQ(f.potential(vector<1>(0.25)), -0.375);
}

// ---------------------------------------------------------------------------------------------
// user_force

// A nonlinear coupled force, j = (i + 1) mod n:
//   f_i = −q_i³ − ½ sin(q_j) − 0.3 v_i² v_j + cos(t)
template <int N>
struct nonlinear_force {
  long* calls = nullptr;
  vector<N> operator()(double t, const vector<N>& q, const vector<N>& v) const {
    if (calls) ++*calls;
    const Eigen::Index n = q.size();
    vector<N> f;
    f.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      f(i) = -q(i) * q(i) * q(i) - 0.5 * std::sin(q(j)) - 0.3 * v(i) * v(i) * v(j) + std::cos(t);
    }
    return f;
  }
};

template <int N>
struct nonlinear_dq {
  matrix<N, N> operator()(double, const vector<N>& q, const vector<N>&) const {
    const Eigen::Index n = q.size();
    matrix<N, N> J = matrix<N, N>::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      J(i, i) += -3.0 * q(i) * q(i);
      J(i, j) += -0.5 * std::cos(q(j));
    }
    return J;
  }
};

template <int N>
struct nonlinear_dv {
  matrix<N, N> operator()(double, const vector<N>&, const vector<N>& v) const {
    const Eigen::Index n = v.size();
    matrix<N, N> J = matrix<N, N>::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      J(i, i) += -0.6 * v(i) * v(j);
      J(i, j) += -0.3 * v(i) * v(i);
    }
    return J;
  }
};

TYPED_TEST(Forces, UserForceValueFromTheCallable) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  long calls = 0;
  const auto f = nsts::make_user_force<N>(nonlinear_force<N>{&calls});
  using F = std::decay_t<decltype(f)>;
  static_assert(F::size == N && !F::is_linear && !F::has_jacobians);
  static_assert(nsts::is_force_v<F>);
  static_assert(!nsts::detail::has_potential<F>::value);
  const vector<N> q = test_vector<N>(n, 1.0), v = test_vector<N>(n, 2.0);
  EXPECT_EQ(f(0.7, q, v), nonlinear_force<N>{}(0.7, q, v));
  EXPECT_EQ(calls, 1);
}

TYPED_TEST(Forces, UserForceExactJacobians) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  long calls = 0;
  const auto f =
      nsts::make_user_force<N>(nonlinear_force<N>{&calls}, nonlinear_dq<N>{}, nonlinear_dv<N>{});
  static_assert(std::decay_t<decltype(f)>::has_jacobians);
  const vector<N> q = test_vector<N>(n, 1.0), v = test_vector<N>(n, 2.0);
  EXPECT_EQ(f.jacobian_q(0.3, q, v), nonlinear_dq<N>{}(0.3, q, v));
  EXPECT_EQ(f.jacobian_v(0.3, q, v), nonlinear_dv<N>{}(0.3, q, v));
  EXPECT_EQ(calls, 0);  // no force evaluation for user Jacobians
  EXPECT_EQ(f.jacobian_evaluations(n), 0);
  // The hand-derived Jacobians are right (second method: central differences).
  const nonlinear_force<N> fn{};
  EXPECT_LE(rel_diff(central_jacobian<N>(fn, 0.3, q, v, true), f.jacobian_q(0.3, q, v)), 1e-8);
  EXPECT_LE(rel_diff(central_jacobian<N>(fn, 0.3, q, v, false), f.jacobian_v(0.3, q, v)), 1e-8);
}

TYPED_TEST(Forces, UserForceFiniteDifferenceJacobiansAgreeWithAnalytic) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const auto f = nsts::make_user_force<N>(nonlinear_force<N>{});
  for (double scale : {0.1, 1.0, 3.0}) {
    const vector<N> q = scale * test_vector<N>(n, 1.0), v = scale * test_vector<N>(n, 2.0);
    const matrix<N, N> Jq = nonlinear_dq<N>{}(1.1, q, v), Jv = nonlinear_dv<N>{}(1.1, q, v);
    EXPECT_LE(rel_diff(f.jacobian_q(1.1, q, v), Jq), 1e-6) << scale;
    EXPECT_LE(rel_diff(f.jacobian_v(1.1, q, v), Jv), 1e-6) << scale;
  }
}

TYPED_TEST(Forces, UserForceFiniteDifferenceStepScalesWithTheCoordinate) {
  // f = −q² at |q| = 1e8: an absolute step √ε ≈ 1.5e-8 would vanish in q + step and give a
  // zero derivative; the documented step √ε·max(1, |q|) gives −2q to ~1e-8 relative.
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const auto fn = [](double, const vector<N>& q, const vector<N>&) -> vector<N> {
    return -q.cwiseAbs2();
  };
  const auto f = nsts::make_user_force<N>(fn);
  const vector<N> q = vector<N>::Constant(n, 1e8), v = vector<N>::Zero(n);
  const matrix<N, N> J = f.jacobian_q(0.0, q, v);
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_NEAR(J(i, i), -2e8, 1e-6 * 2e8) << i;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i) {
        EXPECT_EQ(J(i, j), 0.0);
      }
    }
  }
}

TYPED_TEST(Forces, UserForceJacobianEvaluationsCountTheCallsMade) {
  constexpr int N = TypeParam::value;
  const Eigen::Index n = TypeParam::runtime;
  const vector<N> q = test_vector<N>(n, 1.0), v = test_vector<N>(n, 2.0);
  {  // both Jacobians by forward differences: n + 1 evaluations each
    long calls = 0;
    const auto f = nsts::make_user_force<N>(nonlinear_force<N>{&calls});
    EXPECT_EQ(f.jacobian_evaluations(n), 2 * (n + 1));
    (void)f.jacobian_q(0.0, q, v);
    EXPECT_EQ(calls, n + 1);
    (void)f.jacobian_v(0.0, q, v);
    EXPECT_EQ(calls, 2 * (n + 1));
  }
  {  // ∂f/∂q given, ∂f/∂v by differences
    long calls = 0;
    const auto f = nsts::make_user_force<N>(nonlinear_force<N>{&calls}, nonlinear_dq<N>{});
    static_assert(!std::decay_t<decltype(f)>::has_jacobians);
    EXPECT_EQ(f.jacobian_evaluations(n), n + 1);
    (void)f.jacobian_q(0.0, q, v);
    (void)f.jacobian_v(0.0, q, v);
    EXPECT_EQ(calls, n + 1);
  }
  {  // ∂f/∂v given, ∂f/∂q by differences
    long calls = 0;
    const auto f = nsts::make_user_force<N>(nonlinear_force<N>{&calls}, nsts::no_jacobian{},
                                            nonlinear_dv<N>{});
    EXPECT_EQ(f.jacobian_evaluations(n), n + 1);
    (void)f.jacobian_q(0.0, q, v);
    (void)f.jacobian_v(0.0, q, v);
    EXPECT_EQ(calls, n + 1);
    EXPECT_EQ(f.jacobian_v(0.0, q, v), nonlinear_dv<N>{}(0.0, q, v));
  }
}

// Run-time sizes: a force or Jacobian callable returning the wrong size is caught where it
// returns, naming it and both sizes (before, it was returned as is).
TEST(UserForceSizes, RejectsWrongSizesReturnedByTheCallables) {
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;
  const Vec q = Vec::Zero(3), v = Vec::Zero(3);
  const auto short_force = [](double, const Vec&, const Vec&) -> Vec { return Vec::Zero(2); };
  const auto good_force = [](double, const Vec& x, const Vec&) -> Vec { return -x; };
  const auto square = [](double, const Vec& x, const Vec&) -> Mat {
    return Mat::Zero(x.size(), x.size());
  };
  const auto wide = [](double, const Vec& x, const Vec&) -> Mat {
    return Mat::Zero(x.size(), x.size() + 1);
  };
  const auto tall = [](double, const Vec& x, const Vec&) -> Mat {
    return Mat::Zero(x.size() + 1, x.size());
  };
  const auto f1 = nsts::make_user_force<nsts::dynamic>(short_force);
  EXPECT_TRUE(throws_with([&] { (void)f1(0.0, q, v); },
                          {"force(t, q, v) (size) has size 2, expected 3"}));
  // The library's own differences evaluate the force through the same check.
  EXPECT_TRUE(throws_with([&] { (void)f1.jacobian_q(0.0, q, v); },
                          {"force(t, q, v) (size) has size 2, expected 3"}));
  const auto f2 = nsts::make_user_force<nsts::dynamic>(good_force, tall, square);
  EXPECT_NO_THROW((void)f2(0.0, q, v));
  EXPECT_TRUE(throws_with([&] { (void)f2.jacobian_q(0.0, q, v); },
                          {"dforce/dq (rows) has size 4, expected 3"}));
  EXPECT_NO_THROW((void)f2.jacobian_v(0.0, q, v));
  const auto f3 = nsts::make_user_force<nsts::dynamic>(good_force, square, wide);
  EXPECT_NO_THROW((void)f3.jacobian_q(0.0, q, v));
  EXPECT_TRUE(throws_with([&] { (void)f3.jacobian_v(0.0, q, v); },
                          {"dforce/dv (columns) has size 4, expected 3"}));
}

}  // namespace
