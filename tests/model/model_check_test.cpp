// Tests of model/check_model.hpp (the opt-in model checker: sizes, finiteness, symmetry and
// positive definiteness of M(q), user Jacobians against central differences) and of the
// steppers' positive-definiteness check of a configuration-dependent M(q).

#include "nsts/model/check_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model_test_support.hpp"
#include "nsts/integrators/adaptive_moreau.hpp"
#include "nsts/integrators/half_explicit_rk_moreau.hpp"
#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/integrators/moreau_jean_projected.hpp"
#include "nsts/integrators/rk_moreau.hpp"
#include "nsts/integrators/tableaux.hpp"
#include "nsts/model/constraints/linear_constraints.hpp"
#include "nsts/model/constraints/user_constraints.hpp"
#include "nsts/model/force/linear_force.hpp"
#include "nsts/model/force/no_force.hpp"
#include "nsts/model/force/user_force.hpp"
#include "nsts/model/inertia/configuration_inertia.hpp"
#include "nsts/model/inertia/constant_inertia.hpp"
#include "nsts/model/mechanical_system.hpp"
#include "nsts/model/newton_impact_law.hpp"
#include "nsts/scenes/bouncing_ball.hpp"
#include "nsts/scenes/pendulum_wall.hpp"

namespace {

using nsts::matrix;
using nsts::vector;
using nsts_test::throws_with;

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

// ---------------------------------------------------------------------------------------------
// A rocking block's corner: q = (x, y, φ), g = y − a sin φ − b cos φ, ∂g/∂q = (0, 1, −a cos φ +
// b sin φ). `sign` = −1 flips the third entry (the user's mistake).

constexpr double half_width = 0.5, half_height = 0.3;

struct corner_gap {
  vector<1> operator()(const vector<3>& q) const {
    return vector<1>(q(1) - half_width * std::sin(q(2)) - half_height * std::cos(q(2)));
  }
};
struct corner_jacobian {
  double sign = 1.0;
  matrix<3, 1> operator()(const vector<3>& q) const {
    return matrix<3, 1>(0.0, 1.0,
                        sign * (-half_width * std::cos(q(2)) + half_height * std::sin(q(2))));
  }
};

auto rocking_block(double sign) {
  return nsts::make_system(
      nsts::constant_inertia<3>(vector<3>(1.0, 1.0, 0.1).asDiagonal().toDenseMatrix()),
      nsts::constant_force<3>(vector<3>(0.0, -9.81, 0.0)),
      nsts::make_user_constraints<3, 1>(1, corner_gap{}, corner_jacobian{sign}),
      nsts::newton_impact_law<1>(1, 0.5));
}

nsts::state<3> block_state() {
  return nsts::state<3>{0.0, vector<3>(0.1, 0.6, 0.3), vector<3>(0.2, -1.0, 0.5)};
}

TEST(CheckModel, PassesTheCorrectCornerJacobian) {
  const nsts::model_check_report r = nsts::check_model(rocking_block(1.0), block_state());
  EXPECT_TRUE(r.passed()) << r.message;
  EXPECT_EQ(r.message, "model check passed");
  EXPECT_TRUE(r.constraints_jacobian.checked);
  EXPECT_TRUE(r.constraints_jacobian.passed);
  // Central differences of this smooth gap agree to round-off, far below the tolerance.
  EXPECT_LT(r.constraints_jacobian.max_relative_error, 1e-9);
  EXPECT_EQ(r.tolerance, nsts::model_check_options{}.jacobian_tolerance);
  // A constant force: its Jacobians are not user code, hence not compared.
  EXPECT_FALSE(r.force_jacobian_q.checked);
  EXPECT_FALSE(r.force_jacobian_v.checked);
}

TEST(CheckModel, FlagsWrongSignCornerJacobian) {
  const nsts::state<3> x = block_state();
  const nsts::model_check_report r = nsts::check_model(rocking_block(-1.0), x);
  EXPECT_FALSE(r.passed());
  const nsts::jacobian_check& c = r.constraints_jacobian;
  EXPECT_TRUE(c.checked);
  EXPECT_FALSE(c.passed);
  // The worst entry is ∂g/∂φ (row 2 of the 3×1 G), wrong by twice its value relative to the
  // largest entry (1, the ∂g/∂y).
  EXPECT_EQ(c.row, 2);
  EXPECT_EQ(c.col, 0);
  const double dg_dphi = -half_width * std::cos(x.q(2)) + half_height * std::sin(x.q(2));
  EXPECT_NEAR(c.user_value, -dg_dphi, 1e-15);
  EXPECT_NEAR(c.difference_value, dg_dphi, 1e-9);
  EXPECT_NEAR(c.max_relative_error, 2.0 * std::abs(dg_dphi), 1e-9);
  EXPECT_DOUBLE_EQ(c.step, nsts::model_check_options{}.relative_step);  // |φ| < 1
  EXPECT_TRUE(contains(r.message, "G(q) differs from central differences")) << r.message;
  EXPECT_TRUE(contains(r.message, "at (2, 0)")) << r.message;
}

// The pendulum against a wall (nonlinear force with user Jacobians, nonlinear gap): all three
// Jacobians are compared and pass; a wrong-sign G(φ) = +l cos φ is flagged.
TEST(CheckModel, PendulumAgainstWall) {
  const nsts::scenes::pendulum_wall_parameters p;
  const nsts::state<1> x{0.0, vector<1>(0.4), vector<1>(1.5)};
  const auto r = nsts::check_model(nsts::scenes::make_pendulum_wall(p), x);
  EXPECT_TRUE(r.passed()) << r.message;
  EXPECT_TRUE(r.constraints_jacobian.checked && r.force_jacobian_q.checked &&
              r.force_jacobian_v.checked);
  EXPECT_LT(r.force_jacobian_q.max_relative_error, 1e-9);
  EXPECT_LT(r.constraints_jacobian.max_relative_error, 1e-9);

  const double l = p.l, d = p.d;
  const auto wrong = nsts::make_system(
      nsts::constant_inertia<1>(1.0), nsts::constant_force<1>(vector<1>(0.0)),
      nsts::make_user_constraints<1, 1>(
          1, [=](const vector<1>& q) { return vector<1>(d - l * std::sin(q(0))); },
          [=](const vector<1>& q) { return matrix<1, 1>(l * std::cos(q(0))); }),
      nsts::newton_impact_law<1>(1, 0.5));
  const auto rw = nsts::check_model(wrong, x);
  EXPECT_FALSE(rw.passed());
  EXPECT_FALSE(rw.constraints_jacobian.passed);
  EXPECT_NEAR(rw.constraints_jacobian.max_relative_error, 2.0, 1e-9);  // A = −D
}

// A user ∂force/∂q with a term missing is flagged; an absent one (forward differences by the
// library) is not compared.
TEST(CheckModel, FlagsWrongForceJacobianAndSkipsAbsentOnes) {
  using V = vector<2>;
  using Mat = matrix<2, 2>;
  const auto force = [](double, const V& q, const V& v) -> V {
    return V(-q(0) * q(1) - v(0), -std::sin(q(1)) - 0.5 * v(1) * v(1));
  };
  const auto dq_wrong = [](double, const V& q, const V&) -> Mat {
    Mat J;
    J << -q(1), 0.0,  // missing −q(0) in (0, 1)
        0.0, -std::cos(q(1));
    return J;
  };
  const auto dv = [](double, const V&, const V& v) -> Mat {
    Mat J;
    J << -1.0, 0.0, 0.0, -v(1);
    return J;
  };
  const nsts::linear_constraints<2, 1> wall(matrix<2, 1>(0.0, 1.0), vector<1>(0.0));
  const auto model =
      nsts::make_system(nsts::constant_inertia<2>(Mat::Identity()),
                        nsts::make_user_force<2>(force, dq_wrong, dv), wall,
                        nsts::newton_impact_law<1>(1, 0.0));
  const nsts::state<2> x{0.0, V(0.7, 1.2), V(0.3, -0.4)};
  const auto r = nsts::check_model(model, x);
  EXPECT_FALSE(r.passed());
  EXPECT_FALSE(r.force_jacobian_q.passed);
  EXPECT_EQ(r.force_jacobian_q.row, 0);
  EXPECT_EQ(r.force_jacobian_q.col, 1);
  EXPECT_TRUE(r.force_jacobian_v.checked && r.force_jacobian_v.passed);
  EXPECT_FALSE(r.constraints_jacobian.checked);  // linear constraints: G = H by construction
  EXPECT_TRUE(contains(r.message, "dforce/dq differs")) << r.message;

  const auto differenced = nsts::make_system(nsts::constant_inertia<2>(Mat::Identity()),
                                             nsts::make_user_force<2>(force), wall,
                                             nsts::newton_impact_law<1>(1, 0.0));
  const auto rd = nsts::check_model(differenced, x);
  EXPECT_TRUE(rd.passed()) << rd.message;
  EXPECT_FALSE(rd.force_jacobian_q.checked);
  EXPECT_FALSE(rd.force_jacobian_v.checked);
}

// M(q) of the wrong size (run-time sizes), not positive definite, not symmetric: each flagged
// in the report, with a message naming M(q).
TEST(CheckModel, FlagsBadMassMatrices) {
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;
  const nsts::linear_constraints<nsts::dynamic, nsts::dynamic> floor(Mat::Ones(3, 1),
                                                                     Vec::Zero(1));
  const nsts::newton_impact_law<nsts::dynamic> law(1, 0.5);
  const nsts::state<nsts::dynamic> x{0.0, Vec::Constant(3, 0.5), Vec::Zero(3)};
  const auto model_with = [&](auto mass_fn) {
    return nsts::make_system(nsts::make_configuration_inertia<nsts::dynamic>(3, mass_fn),
                             nsts::no_force<nsts::dynamic>{}, floor, law);
  };

  const auto small = nsts::check_model(
      model_with([](const Vec&) -> Mat { return Mat::Identity(2, 2); }), x);
  EXPECT_FALSE(small.passed());
  EXPECT_FALSE(small.sizes_ok);
  EXPECT_TRUE(contains(small.message, "M(q) (rows) has size 2, expected 3")) << small.message;

  // diag(1, 1, q₂ − 1): negative at q₂ = 0.5.
  const auto indefinite = nsts::check_model(model_with([](const Vec& q) -> Mat {
                                              Mat M = Mat::Identity(3, 3);
                                              M(2, 2) = q(2) - 1.0;
                                              return M;
                                            }),
                                            x);
  EXPECT_FALSE(indefinite.passed());
  EXPECT_TRUE(indefinite.sizes_ok);
  EXPECT_TRUE(indefinite.mass_symmetric);
  EXPECT_FALSE(indefinite.mass_positive_definite);
  EXPECT_TRUE(contains(indefinite.message, "M(q) is not positive definite")) << indefinite.message;
  EXPECT_TRUE(contains(indefinite.message, "q = (0.5, 0.5, 0.5)")) << indefinite.message;

  const auto asymmetric = nsts::check_model(model_with([](const Vec&) -> Mat {
                                              Mat M = 2.0 * Mat::Identity(3, 3);
                                              M(0, 1) = 0.1;
                                              return M;
                                            }),
                                            x);
  EXPECT_FALSE(asymmetric.passed());
  EXPECT_FALSE(asymmetric.mass_symmetric);
  EXPECT_NEAR(asymmetric.mass_asymmetry, 0.05, 1e-15);
  EXPECT_TRUE(asymmetric.mass_positive_definite);  // (LLT reads the lower triangle)

  const auto good = nsts::check_model(
      model_with([](const Vec& q) -> Mat { return Mat::Identity(3, 3) * (1.0 + q.squaredNorm()); }),
      x);
  EXPECT_TRUE(good.passed()) << good.message;
}

// Wrong sizes and non-finite values from the gap and Jacobian callables (run-time sizes).
TEST(CheckModel, FlagsWrongSizeAndNonFiniteGaps) {
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;
  const nsts::state<nsts::dynamic> x{0.0, Vec::Zero(2), Vec::Zero(2)};
  const auto model_with = [](auto g, auto G) {
    return nsts::make_system(nsts::constant_inertia<nsts::dynamic>(Mat::Identity(2, 2)),
                             nsts::no_force<nsts::dynamic>{},
                             nsts::make_user_constraints<nsts::dynamic, nsts::dynamic>(1, g, G),
                             nsts::newton_impact_law<nsts::dynamic>(1, 0.5));
  };
  const auto good_G = [](const Vec&) -> Mat { return Mat::Ones(2, 1); };
  const auto good_g = [](const Vec& q) -> Vec { return Vec::Constant(1, q.sum()); };
  const auto wrong_g = nsts::check_model(
      model_with([](const Vec&) -> Vec { return Vec::Zero(2); }, good_G), x);
  EXPECT_FALSE(wrong_g.sizes_ok);
  EXPECT_TRUE(contains(wrong_g.message, "g(q) (size) has size 2, expected 1")) << wrong_g.message;
  const auto wrong_G = nsts::check_model(
      model_with(good_g, [](const Vec&) -> Mat { return Mat::Ones(1, 1); }), x);
  EXPECT_FALSE(wrong_G.sizes_ok);
  EXPECT_TRUE(contains(wrong_G.message, "G(q) (rows) has size 1, expected 2")) << wrong_G.message;
  const auto nan_g = nsts::check_model(
      model_with([](const Vec&) -> Vec { return Vec::Constant(1, nsts_test::nan); }, good_G), x);
  EXPECT_FALSE(nan_g.finite);
  EXPECT_TRUE(contains(nan_g.message, "g(q)(0, 0) = nan: must be finite")) << nan_g.message;
  const auto fine = nsts::check_model(model_with(good_g, good_G), x);
  EXPECT_TRUE(fine.passed()) << fine.message;
}

TEST(CheckModel, LinearSceneAndBadInput) {
  const auto ball = nsts::scenes::make_bouncing_ball();
  const auto r = nsts::check_model(ball, nsts::scenes::bouncing_ball_initial_state());
  EXPECT_TRUE(r.passed()) << r.message;
  EXPECT_FALSE(r.constraints_jacobian.checked);
  // The state is input: bad sizes or values throw, naming them.
  nsts::state<1> x = nsts::scenes::bouncing_ball_initial_state();
  x.q(0) = nsts_test::nan;
  EXPECT_TRUE(throws_with([&] { (void)nsts::check_model(ball, x); }, {"q[0] = ", "finite"}));
  nsts::model_check_options o;
  o.jacobian_tolerance = 0.0;
  EXPECT_TRUE(throws_with(
      [&] { (void)nsts::check_model(ball, nsts::scenes::bouncing_ball_initial_state(), o); },
      {"jacobian_tolerance = 0"}));
}

// ---------------------------------------------------------------------------------------------
// Steppers on a mass M(q) = q − 1, not positive definite at q = 0.5: every stepper throws
// nsts::invalid_argument naming M(q) and q, and leaves the state as it was. (Before, the Newton
// path of moreau_jean — and through it moreau_jean_projected and adaptive_moreau — took the
// step: with f = −9.81 the ball accelerated upwards, v ≈ +19.6 h.)

struct signed_mass {
  matrix<1, 1> operator()(const vector<1>& q) const { return matrix<1, 1>(q(0) - 1.0); }
};
using ball_on_bad_mass =
    nsts::mechanical_system<nsts::configuration_inertia<1, signed_mass>, nsts::constant_force<1>,
                            nsts::linear_constraints<1, 1>, nsts::newton_impact_law<1>>;

ball_on_bad_mass bad_mass_ball() {
  return ball_on_bad_mass(nsts::make_configuration_inertia<1>(1, signed_mass{}),
                          nsts::constant_force<1>(vector<1>(-9.81)),
                          nsts::linear_constraints<1, 1>(matrix<1, 1>(1.0), vector<1>(0.0)),
                          nsts::newton_impact_law<1>(1, 0.5));
}

template <class Step>
void expect_rejects_bad_mass(Step&& step, double q0) {
  nsts::state<1> x{0.0, vector<1>(q0), vector<1>(0.0)};
  EXPECT_TRUE(throws_with([&] { step(x); }, {"M(q) at q = (", "positive definite"}));
  EXPECT_EQ(x.t, 0.0);
  EXPECT_EQ(x.q(0), q0);
  EXPECT_EQ(x.v(0), 0.0);
}

TEST(MassPositiveDefinite, EveryStepperRejectsIndefiniteMq) {
  const double q0 = 0.5, h = 1e-3;
  nsts::moreau_jean<ball_on_bad_mass> mj(bad_mass_ball());
  expect_rejects_bad_mass([&](nsts::state<1>& x) { (void)mj.step(x, h); }, q0);
  nsts::moreau_jean_projected<ball_on_bad_mass> mjp(bad_mass_ball());
  expect_rejects_bad_mass([&](nsts::state<1>& x) { (void)mjp.step(x, h); }, q0);
  nsts::adaptive_moreau<ball_on_bad_mass> am(bad_mass_ball());
  expect_rejects_bad_mass([&](nsts::state<1>& x) { (void)am.advance(x, h); }, q0);
  nsts::rk_moreau<ball_on_bad_mass, nsts::radau_iia_3> rk(bad_mass_ball());
  expect_rejects_bad_mass([&](nsts::state<1>& x) { (void)rk.step(x, h); }, q0);
  nsts::half_explicit_rk_moreau<ball_on_bad_mass, nsts::heun> he(bad_mass_ball());
  expect_rejects_bad_mass([&](nsts::state<1>& x) { (void)he.step(x, h); }, q0);
}

TEST(MassPositiveDefinite, PositiveDefiniteMqStepsNormally) {
  // q = 2: M = 1, free fall: moreau_jean's step is v = −9.81 h exactly.
  nsts::moreau_jean<ball_on_bad_mass> mj(bad_mass_ball());
  nsts::state<1> x{0.0, vector<1>(2.0), vector<1>(0.0)};
  const auto r = mj.step(x, 1e-3);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(x.v(0), -9.81e-3, 1e-7);  // (M(q_{k+θ}) = 1 − O(h²))
}

}  // namespace
