// Unit tests of model/mechanical_system.hpp and model/concepts.hpp: the compile-time traits
// (is_lti, the concept detection traits, positive and negative), energy() against its
// definition ½vᵀM(q)v + V(q) written out by hand, and the run-time size checks.

#include "nsts/model/mechanical_system.hpp"

#include <gtest/gtest.h>

#include <type_traits>
#include <utility>

#include "model_test_support.hpp"
#include "nsts/model/concepts.hpp"
#include "nsts/model/constraints/linear_constraints.hpp"
#include "nsts/model/constraints/user_constraints.hpp"
#include "nsts/model/force/linear_force.hpp"
#include "nsts/model/force/no_force.hpp"
#include "nsts/model/force/user_force.hpp"
#include "nsts/model/inertia/configuration_inertia.hpp"
#include "nsts/model/inertia/constant_inertia.hpp"
#include "nsts/model/inertia/diagonal_inertia.hpp"
#include "nsts/model/newton_impact_law.hpp"

namespace {

using nsts::matrix;
using nsts::vector;
using nsts_test::throws_with;

// Named callables, so that the policy types can be spelled in static_asserts.
struct mass2 {
  matrix<2, 2> operator()(const vector<2>& q) const {
    matrix<2, 2> M;
    M << 2.0 + q(1) * q(1), 0.5, 0.5, 1.0;
    return M;
  }
};
struct force2 {
  vector<2> operator()(double, const vector<2>& q, const vector<2>& v) const {
    return -q - v.cwiseAbs2();
  }
};
struct gap2 {
  vector<1> operator()(const vector<2>& q) const { return vector<1>(q(1) - q(0) * q(0)); }
};
struct jac2 {
  matrix<2, 1> operator()(const vector<2>& q) const { return matrix<2, 1>(-2.0 * q(0), 1.0); }
};

using const_i = nsts::constant_inertia<2>;
using diag_i = nsts::diagonal_inertia<2>;
using conf_i = nsts::configuration_inertia<2, mass2>;
using no_f = nsts::no_force<2>;
using const_f = nsts::constant_force<2>;
using lin_f = nsts::linear_force<2>;
using user_f = nsts::user_force<2, force2>;
using lin_c = nsts::linear_constraints<2, 1>;
using user_c = nsts::user_constraints<2, 1, gap2, jac2>;

// ---------------------------------------------------------------------------------------------
// Concept detection traits: true for every library policy...

static_assert(nsts::is_inertia_v<const_i> && nsts::is_inertia_v<diag_i> &&
              nsts::is_inertia_v<conf_i>);
static_assert(nsts::is_inertia_v<nsts::constant_inertia<nsts::dynamic>>);
static_assert(nsts::is_force_v<no_f> && nsts::is_force_v<const_f> && nsts::is_force_v<lin_f> &&
              nsts::is_force_v<user_f>);
static_assert(nsts::is_force_v<nsts::linear_force<nsts::dynamic>>);
static_assert(nsts::is_constraints_v<lin_c> && nsts::is_constraints_v<user_c>);
static_assert(nsts::is_constraints_v<nsts::linear_constraints<nsts::dynamic, nsts::dynamic>>);
// ... and the roles are not interchangeable.
static_assert(!nsts::is_force_v<const_i> && !nsts::is_constraints_v<const_i>);
static_assert(!nsts::is_inertia_v<lin_f> && !nsts::is_constraints_v<lin_f>);
static_assert(!nsts::is_inertia_v<lin_c> && !nsts::is_force_v<lin_c>);
static_assert(!nsts::is_inertia_v<int> && !nsts::is_force_v<double>);

// A complete user inertia (declarations suffice for the traits), then the same with one member
// missing at a time: the trait must be true for the first only.
struct my_inertia {
  static constexpr int size = 1;
  static constexpr bool is_constant = true;
  using vector_type = vector<1>;
  Eigen::Index dofs() const;
  matrix<1, 1> mass(const vector_type&) const;
  vector_type solve(const vector_type&, const vector_type&) const;
};
struct inertia_without_solve {
  static constexpr int size = 1;
  static constexpr bool is_constant = true;
  using vector_type = vector<1>;
  Eigen::Index dofs() const;
  matrix<1, 1> mass(const vector_type&) const;
};
struct inertia_without_is_constant {
  static constexpr int size = 1;
  using vector_type = vector<1>;
  Eigen::Index dofs() const;
  matrix<1, 1> mass(const vector_type&) const;
  vector_type solve(const vector_type&, const vector_type&) const;
};
struct inertia_with_wrong_solve {  // solve(b) without q
  static constexpr int size = 1;
  static constexpr bool is_constant = true;
  using vector_type = vector<1>;
  Eigen::Index dofs() const;
  matrix<1, 1> mass(const vector_type&) const;
  vector_type solve(const vector_type&) const;
};
static_assert(nsts::is_inertia_v<my_inertia>);
static_assert(!nsts::is_inertia_v<inertia_without_solve>);
static_assert(!nsts::is_inertia_v<inertia_without_is_constant>);
static_assert(!nsts::is_inertia_v<inertia_with_wrong_solve>);

struct my_force {
  static constexpr int size = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  vector_type operator()(double, const vector_type&, const vector_type&) const;
  matrix<1, 1> jacobian_q(double, const vector_type&, const vector_type&) const;
  matrix<1, 1> jacobian_v(double, const vector_type&, const vector_type&) const;
};
struct force_without_jacobian_v {
  static constexpr int size = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  vector_type operator()(double, const vector_type&, const vector_type&) const;
  matrix<1, 1> jacobian_q(double, const vector_type&, const vector_type&) const;
};
struct force_without_call {
  static constexpr int size = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  matrix<1, 1> jacobian_q(double, const vector_type&, const vector_type&) const;
  matrix<1, 1> jacobian_v(double, const vector_type&, const vector_type&) const;
};
static_assert(nsts::is_force_v<my_force>);
static_assert(!nsts::is_force_v<force_without_jacobian_v>);
static_assert(!nsts::is_force_v<force_without_call>);
static_assert(!nsts::detail::has_potential<my_force>::value);
static_assert(!nsts::detail::has_jacobian_evaluations<my_force>::value);
static_assert(nsts::detail::has_jacobian_evaluations<user_f>::value);

struct my_constraints {
  static constexpr int size = 1;
  static constexpr int contacts = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  Eigen::Index count() const;
  vector<1> gap(const vector_type&) const;
  matrix<1, 1> jacobian(const vector_type&) const;
};
struct constraints_without_count {
  static constexpr int size = 1;
  static constexpr int contacts = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  vector<1> gap(const vector_type&) const;
  matrix<1, 1> jacobian(const vector_type&) const;
};
struct constraints_without_contacts {
  static constexpr int size = 1;
  static constexpr bool is_linear = false;
  using vector_type = vector<1>;
  Eigen::Index count() const;
  vector<1> gap(const vector_type&) const;
  matrix<1, 1> jacobian(const vector_type&) const;
};
static_assert(nsts::is_constraints_v<my_constraints>);
static_assert(!nsts::is_constraints_v<constraints_without_count>);
static_assert(!nsts::is_constraints_v<constraints_without_contacts>);

// Force classification used by the steppers.
static_assert(!nsts::detail::force_depends_on_state<no_f>());
static_assert(!nsts::detail::force_depends_on_state<const_f>());
static_assert(nsts::detail::force_has_damping<lin_f>() &&
              nsts::detail::force_has_stiffness<lin_f>());
static_assert(nsts::detail::force_has_damping<user_f>() &&
              nsts::detail::force_has_stiffness<user_f>());

// ---------------------------------------------------------------------------------------------
// is_lti: constant mass ∧ linear force ∧ linear constraints.

template <class I, class F, class C>
constexpr bool lti = nsts::mechanical_system<I, F, C>::is_lti;

static_assert(lti<const_i, lin_f, lin_c>);
static_assert(lti<const_i, no_f, lin_c>);
static_assert(lti<diag_i, const_f, lin_c>);
static_assert(lti<diag_i, lin_f, lin_c>);
static_assert(!lti<conf_i, lin_f, lin_c>);    // M(q)
static_assert(!lti<const_i, user_f, lin_c>);  // nonlinear force
static_assert(!lti<const_i, lin_f, user_c>);  // nonlinear constraints
static_assert(!lti<diag_i, no_f, user_c>);
static_assert(!lti<conf_i, user_f, user_c>);

// energy() exists exactly when the force has a potential.
template <class S, class = void>
struct has_energy : std::false_type {};
template <class S>
struct has_energy<S, std::void_t<decltype(std::declval<const S&>().energy(
                         std::declval<const vector<2>&>(), std::declval<const vector<2>&>()))>>
    : std::true_type {};
static_assert(has_energy<nsts::mechanical_system<const_i, lin_f, lin_c>>::value);
static_assert(has_energy<nsts::mechanical_system<conf_i, no_f, user_c>>::value);
static_assert(!has_energy<nsts::mechanical_system<const_i, user_f, lin_c>>::value);

lin_c wall() { return lin_c(matrix<2, 1>(0.0, 1.0), vector<1>(0.0)); }
nsts::newton_impact_law<1> law() { return nsts::newton_impact_law<1>(1, 0.5); }

TEST(MechanicalSystem, IsLtiAtRunTime) {
  // The same combinations, through make_system's deduction.
  Eigen::Matrix2d M;
  M << 2.0, 0.5, 0.5, 1.0;
  const auto lti_sys = nsts::make_system(const_i(M), no_f{}, wall(), law());
  EXPECT_TRUE(lti_sys.is_lti);
  const auto nl_sys = nsts::make_system(conf_i(2, mass2{}), no_f{}, wall(), law());
  EXPECT_FALSE(nl_sys.is_lti);
  const auto nl_force = nsts::make_system(const_i(M), user_f(force2{}), wall(), law());
  EXPECT_FALSE(nl_force.is_lti);
  const auto nl_gap = nsts::make_system(
      const_i(M), no_f{}, nsts::make_user_constraints<2, 1>(1, gap2{}, jac2{}), law());
  EXPECT_FALSE(nl_gap.is_lti);
}

TEST(MechanicalSystem, AccessorsAndSizes) {
  Eigen::Matrix2d M;
  M << 2.0, 0.5, 0.5, 1.0;
  const auto sys = nsts::make_system(const_i(M), const_f(vector<2>(0.0, -9.81)), wall(), law());
  using S = std::decay_t<decltype(sys)>;
  static_assert(
      std::is_same_v<S,
                     nsts::mechanical_system<const_i, const_f, lin_c, nsts::newton_impact_law<1>>>);
  static_assert(S::dofs_at_compile_time == 2 && S::contacts_at_compile_time == 1);
  static_assert(std::is_same_v<S::vector_type, vector<2>>);
  static_assert(std::is_same_v<S::contact_vector, vector<1>>);
  // The default impact law follows the contact count.
  static_assert(std::is_same_v<nsts::mechanical_system<const_i, no_f, lin_c>::impact_law_type,
                               nsts::newton_impact_law<1>>);
  EXPECT_EQ(sys.dofs(), 2);
  EXPECT_EQ(sys.contacts(), 1);
  EXPECT_EQ(sys.inertia().mass(), M);
  EXPECT_EQ(sys.force().load(0.0), vector<2>(0.0, -9.81));
  EXPECT_EQ(sys.constraints().jacobian(), (matrix<2, 1>(0.0, 1.0)));
  EXPECT_EQ(sys.impact_law().restitution()(0), 0.5);
}

TEST(MechanicalSystem, EnergyOfLinearForce) {
  Eigen::Matrix2d M, C, K;
  M << 2.0, 0.5, 0.5, 1.0;
  C << 0.1, 0.0, 0.0, 0.2;
  K << 3.0, -1.0, -1.0, 2.0;
  const vector<2> f(0.5, -1.0);
  const auto sys =
      nsts::make_system(const_i(M), nsts::make_linear_force<2>(f, C, K), wall(), law());
  const vector<2> q(0.3, -0.7), v(1.1, 0.4);
  double T = 0.0, V = 0.0;
  for (int i = 0; i < 2; ++i) {
    V -= f(i) * q(i);
    for (int j = 0; j < 2; ++j) {
      T += 0.5 * v(i) * M(i, j) * v(j);
      V += 0.5 * q(i) * K(i, j) * q(j);
    }
  }
  EXPECT_NEAR(sys.energy(q, v), T + V, 1e-15);
  // Hand value: T = ½(2·1.21 + 2·0.5·0.44 + 0.16) = 1.51, V = ½(0.27 + 0.42 + 0.98) − (0.15 + 0.7).
  EXPECT_NEAR(sys.energy(q, v), 1.51 + 0.835 - 0.85, 1e-14);
}

// A user force has no potential, hence no energy(), unless with_potential adds one: then the
// force is the user's (every member forwarded) and energy() is ½vᵀMv + V(q).
struct quartic_spring {  // f = −k q³ (componentwise), V = k Σ q⁴/4
  double k;
  vector<2> operator()(double, const vector<2>& q, const vector<2>&) const {
    return -k * q.cwiseProduct(q).cwiseProduct(q);
  }
};
struct quartic_potential {
  double k;
  double operator()(const vector<2>& q) const { return 0.25 * k * q.array().pow(4).sum(); }
};
using quartic_f =
    nsts::force_with_potential<nsts::user_force<2, quartic_spring>, quartic_potential>;
static_assert(!has_energy<nsts::mechanical_system<const_i, nsts::user_force<2, quartic_spring>,
                                                  lin_c>>::value);
static_assert(has_energy<nsts::mechanical_system<const_i, quartic_f, lin_c>>::value);
static_assert(nsts::is_force_v<quartic_f> && !quartic_f::is_linear);

TEST(MechanicalSystem, EnergyOfAUserForceWithPotential) {
  Eigen::Matrix2d M;
  M << 2.0, 0.5, 0.5, 1.0;
  const auto force = nsts::with_potential(nsts::make_user_force<2>(quartic_spring{3.0}),
                                          quartic_potential{3.0});
  const auto sys = nsts::make_system(const_i(M), force, wall(), law());
  const vector<2> q(0.5, -2.0), v(1.0, 0.2);
  // T = ½(2·1 + 2·0.5·0.2 + 0.04) = 1.12, V = 3·(0.0625 + 16)/4 = 12.046875.
  EXPECT_NEAR(sys.energy(q, v), 1.12 + 12.046875, 1e-13);
  EXPECT_EQ(sys.force()(0.0, q, v), quartic_spring{3.0}(0.0, q, v));  // the user's force
}

TEST(MechanicalSystem, EnergyOfBallUnderGravity) {
  // Diagonal mass m = (2, 3), gravity f = (0, −2m₁): E = ½Σ m_i v_i² − fᵀq.
  const auto sys =
      nsts::make_system(diag_i(vector<2>(2.0, 3.0)), const_f(vector<2>(0.0, -6.0)), wall(), law());
  EXPECT_DOUBLE_EQ(sys.energy(vector<2>(0.0, 1.5), vector<2>(1.0, -2.0)),
                   0.5 * (2.0 * 1.0 + 3.0 * 4.0) + 6.0 * 1.5);
  // Free fall from rest at height 1 to height 0 with speed v: energy conserved, v = 2 (q̈ = −2).
  EXPECT_DOUBLE_EQ(sys.energy(vector<2>(0.0, 1.0), vector<2>(0.0, 0.0)),
                   sys.energy(vector<2>(0.0, 0.0), vector<2>(0.0, -2.0)));
}

TEST(MechanicalSystem, EnergyWithConfigurationDependentMassAndNoForce) {
  const auto sys = nsts::make_system(conf_i(2, mass2{}), no_f{}, wall(), law());
  const vector<2> q(0.0, 2.0), v(1.0, -1.0);
  // M(q) = [[6, 0.5], [0.5, 1]]: ½(6 − 2·0.5 + 1) = 3.
  EXPECT_DOUBLE_EQ(sys.energy(q, v), 3.0);
}

TEST(MechanicalSystem, RejectsImpactLawOfWrongContactCount) {
  using C = nsts::linear_constraints<2, nsts::dynamic>;
  using L = nsts::newton_impact_law<nsts::dynamic>;
  const C two(Eigen::Matrix<double, 2, Eigen::Dynamic>::Identity(2, 2), Eigen::VectorXd::Zero(2));
  EXPECT_TRUE(throws_with(
      [&] {
        nsts::mechanical_system<const_i, no_f, C, L> s(const_i(Eigen::Matrix2d::Identity()), no_f{},
                                                       two, L(3, 0.5));
      },
      {"impact law (contacts) has size 3, expected 2"}));
  EXPECT_NO_THROW(nsts::make_system(const_i(Eigen::Matrix2d::Identity()), no_f{}, two, L(2, 0.5)));
}

// Regression test of a fixed bug: mechanical_system's documentation says "the construction
// checks run-time sizes", but it checks only the contact count: with dynamic sizes, an inertia
// of 3 dofs and constraints on 2 dofs are accepted (Eigen asserts later, inside a step).
// Expected: nsts::invalid_argument naming the mismatched sizes.
TEST(MechanicalSystem, RejectsMismatchedRunTimeDofs) {
  using I = nsts::constant_inertia<nsts::dynamic>;
  using F = nsts::no_force<nsts::dynamic>;
  using C = nsts::linear_constraints<nsts::dynamic, nsts::dynamic>;
  using L = nsts::newton_impact_law<nsts::dynamic>;
  EXPECT_TRUE(throws_with(
      [] {
        nsts::mechanical_system<I, F, C, L> s(
            I(Eigen::MatrixXd::Identity(3, 3)), F{},
            C(Eigen::MatrixXd::Ones(2, 1), Eigen::VectorXd::Zero(1)), L(1, 0.5));
      },
      {"size"}));
}

// Every size known without evaluating a callable is checked at construction. Before, a
// constant force of 2 entries on a 3-dof model was accepted and the step read past its end.
TEST(MechanicalSystem, RejectsForceVectorOfWrongSize) {
  using I = nsts::constant_inertia<nsts::dynamic>;
  using C = nsts::linear_constraints<nsts::dynamic, nsts::dynamic>;
  using L = nsts::newton_impact_law<nsts::dynamic>;
  const I inertia(Eigen::MatrixXd::Identity(3, 3));
  const C floor(Eigen::MatrixXd::Ones(3, 1), Eigen::VectorXd::Zero(1));
  using CF = nsts::constant_force<nsts::dynamic>;
  EXPECT_TRUE(throws_with(
      [&] {
        nsts::mechanical_system<I, CF, C, L> s(inertia, CF(Eigen::VectorXd::Ones(2)), floor,
                                               L(1, 0.5));
      },
      {"force f (size) has size 2, expected 3"}));
  EXPECT_NO_THROW(nsts::make_system(inertia, CF(Eigen::VectorXd::Ones(3)), floor, L(1, 0.5)));
  // A linear force whose f is too short (its C and K agree with the model).
  const Eigen::MatrixXd Z3 = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_TRUE(throws_with(
      [&] {
        (void)nsts::make_system(
            inertia, nsts::make_linear_force<nsts::dynamic>(Eigen::VectorXd::Ones(2), Z3, Z3),
            floor, L(1, 0.5));
      },
      {"force f (size) has size 2, expected 3"}));
  // C and K of 2 dofs on a 3-dof model: C is named first.
  const Eigen::MatrixXd Z2 = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_TRUE(throws_with(
      [&] {
        (void)nsts::make_system(
            inertia, nsts::make_linear_force<nsts::dynamic>(Eigen::VectorXd::Ones(2), Z2, Z2),
            floor, L(1, 0.5));
      },
      {"size 2, expected 3"}));
}

// A user-written policy whose run-time size contradicts its compile-time one is rejected.
struct lying_inertia {
  static constexpr int size = 2;
  static constexpr bool is_constant = true;
  using vector_type = vector<2>;
  Eigen::Index dofs() const { return 3; }
  matrix<2, 2> mass(const vector_type&) const { return matrix<2, 2>::Identity(); }
  vector_type solve(const vector_type&, const vector_type& b) const { return b; }
};
TEST(MechanicalSystem, RejectsPolicyContradictingItsCompileTimeSize) {
  EXPECT_TRUE(throws_with([] { (void)nsts::make_system(lying_inertia{}, no_f{}, wall(), law()); },
                          {"inertia (dofs) has size 3, expected 2"}));
}

}  // namespace
