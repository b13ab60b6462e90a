// One template for fixed and dynamic sizes: the same scene written with fixed-size policies
// (N = 1, 3) and with nsts::dynamic gives the same trajectory, on the LTI path and on the Newton
// path.

#include <gtest/gtest.h>

#include <type_traits>

#include <nsts/nsts.hpp>

#include "nsts_test_support.hpp"

namespace {

using nsts::dynamic;

// Three masses on a line above the ground, coupled by springs, falling: contacts
// ground–mass 0 and mass 0–mass 1 (g = q1 − q0 − gap).
template <int N, int M>
auto chain_model() {
  nsts::vector<N> m(3), f(3);
  m << 1.0, 2.0, 3.0;
  f << -1.0, -2.0, -3.0;
  nsts::matrix<N, N> K = nsts::matrix<N, N>::Zero(3, 3);
  K << 2, -1, 0, -1, 2, -1, 0, -1, 1;
  nsts::matrix<N, M> H = nsts::matrix<N, M>::Zero(3, 2);
  H << 1, -1, 0, 1, 0, 0;
  nsts::vector<M> w(2);
  w << 0.0, -0.2;
  nsts::vector<M> rho(2);
  rho << 0.5, 0.2;
  nsts::matrix<N, N> Mm = m.asDiagonal();
  return nsts::make_system(nsts::constant_inertia<N>(Mm),
                           nsts::make_linear_force<N>(f, nsts::matrix<N, N>::Zero(3, 3) + 0.1 * K,
                                                      K),
                           nsts::linear_constraints<N, M>(H, w), nsts::newton_impact_law<M>(rho));
}

template <int N, class Model>
nsts::trajectory<N> run(const Model& model, double theta) {
  nsts::moreau_jean<Model> mj(model, {theta, 0.5});
  nsts::state<N> x;
  x.q.resize(3);
  x.v.resize(3);
  x.q << 0.5, 0.8, 1.2;
  x.v << 0.0, -1.0, 0.5;
  nsts::trajectory<N> traj;
  const auto res = nsts::integrate_const(mj, x, 4.0, 1.0 / 128, traj);
  EXPECT_TRUE(res.ok());
  EXPECT_GT(res.work.lcp_solves, 10);
  return traj;
}

// step_n against n calls of step() (nsts_test::expect_step_n_equals_steps): the chain with
// fixed sizes (the loop in registers) and with run-time sizes (the loop of steps).
TEST(Sizes, StepNEqualsRepeatedStepsForFixedAndDynamicChains) {
  const auto check = [](const auto& model, auto x) {
    using model_t = std::decay_t<decltype(model)>;
    x.q.resize(3);
    x.v.resize(3);
    x.q << 0.5, 0.8, 1.2;
    x.v << 0.0, -1.0, 0.5;
    for (double theta : {0.5, 1.0}) {
      SCOPED_TRACE(theta);
      nsts::moreau_jean<model_t> a(model, {theta, 0.5}), b(model, {theta, 0.5});
      const auto r = nsts_test::expect_step_n_equals_steps(a, b, x, 1.0 / 128, 512);
      EXPECT_TRUE(r.ok());
      EXPECT_GT(r.work.lcp_solves, 10);
    }
  };
  check(chain_model<3, 2>(), nsts::state<3>{});
  check(chain_model<dynamic, dynamic>(), nsts::state<dynamic>{});
}

TEST(Sizes, FixedAndDynamicChainAgree) {
  for (double theta : {0.5, 1.0}) {
    const auto a = run<3>(chain_model<3, 2>(), theta);
    const auto b = run<dynamic>(chain_model<dynamic, dynamic>(), theta);
    ASSERT_EQ(a.size(), b.size());
    double d = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      d = std::max(d, (a.positions()[i] - b.positions()[i]).cwiseAbs().maxCoeff());
      d = std::max(d, (a.velocities()[i] - b.velocities()[i]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(d, 1e-12) << "theta " << theta;
  }
}

// The LTI step tests q and v for finiteness through its result (moreau_jean::step): every
// non-finite coefficient must still throw naming it, in flight and in contact (the LCP then
// sees it first), with fixed and run-time sizes, and leave the stepper as it was.
template <int N, int M>
void check_non_finite_state_rejected() {
  const double h = 1.0 / 128;
  nsts::moreau_jean<decltype(chain_model<N, M>())> mj(chain_model<N, M>(), {0.5, 0.5});
  nsts::state<N> flight, contact;
  flight.q.resize(3);
  flight.v.resize(3);
  flight.q << 0.5, 0.8, 1.2;
  flight.v << 0.0, -1.0, 0.5;
  contact.q.resize(3);
  contact.v.resize(3);
  contact.q << 0.0, 0.2, 1.2;  // both contacts closed and approaching: both in the LCP
  contact.v << -1.0, -1.5, 0.0;
  nsts::state<N> y = contact;
  const auto r = mj.step(y, h);  // the per-h operators and nonzero impulses exist
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.active_contacts, 2);
  ASSERT_GT(mj.impulse().minCoeff(), 0.0);
  nsts_test::expect_non_finite_state_rejected(mj, mj, contact, h);
  nsts_test::expect_non_finite_state_rejected(mj, mj, flight, h);
  // h is still checked after a step with a valid one
  nsts_test::expect_invalid([&] { mj.step(y, 0.0); }, "h = 0");
  nsts_test::expect_invalid([&] { mj.step(y, -h); }, "h = -0.0078125");
}

TEST(Sizes, NonFiniteStateThrowsNamingItAndChangesNothing) {
  check_non_finite_state_rejected<3, 2>();
  check_non_finite_state_rejected<dynamic, dynamic>();
}

TEST(Sizes, FixedAndDynamicBallAgreeOnTheNewtonPath) {
  // The ball written with callables (Newton path), N = 1 and N = dynamic.
  const auto make = [](auto n_tag) {
    constexpr int N = decltype(n_tag)::value;
    using vec = nsts::vector<N>;
    using mat = nsts::matrix<N, N>;
    return nsts::make_system(
        nsts::make_configuration_inertia<N>(1, [](const vec&) { return mat::Identity(1, 1); }),
        nsts::make_user_force<N>([](double, const vec&, const vec&) { return vec::Constant(1, -2.0); }),
        nsts::make_user_constraints<N, N>(
            1, [](const vec& q) { return vec(q); },
            [](const vec&) { return nsts::matrix<N, N>::Identity(1, 1); }),
        nsts::newton_impact_law<N>(vec::Constant(1, 0.5)));
  };
  const auto fixed = make(std::integral_constant<int, 1>{});
  const auto dyn = make(std::integral_constant<int, dynamic>{});
  nsts::moreau_jean<std::decay_t<decltype(fixed)>> a(fixed);
  nsts::moreau_jean<std::decay_t<decltype(dyn)>> b(dyn);
  nsts::state<1> x{0.0, nsts::vector<1>(1.0), nsts::vector<1>(0.0)};
  nsts::state<dynamic> y{0.0, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1)};
  for (int k = 0; k < 5 * 64; ++k) {
    ASSERT_TRUE(a.step(x, 1.0 / 64).ok());
    ASSERT_TRUE(b.step(y, 1.0 / 64).ok());
    ASSERT_NEAR(x.q(0), y.q(0), 1e-14);
    ASSERT_NEAR(x.v(0), y.v(0), 1e-14);
  }
}

// Three unit masses over their own walls (W = I), released from 1, 0.7, 0.4: bounces, then
// rest, with impacts of one ball while another rests. RK–Moreau's critical steps then meet
// LCPs such as W = I, q = (−1.5, −2.3e-13) (the resting ball's round-off), which Lemke (the
// run-time-size default) once ended one pivot early and reported unsolved, at t = 2 of 4.
template <int N>
auto three_balls() {
  return nsts::make_system(
      nsts::constant_inertia<N>(nsts::matrix<N, N>::Identity(3, 3)),
      nsts::constant_force<N>(nsts::vector<N>::Constant(3, -2.0)),
      nsts::linear_constraints<N, N>(nsts::matrix<N, N>::Identity(3, 3), nsts::vector<N>::Zero(3)),
      nsts::newton_impact_law<N>(nsts::vector<N>::Constant(3, 0.5)));
}

template <class Tableau>
void expect_rk_three_balls_agree() {
  using fixed_model = decltype(three_balls<3>());
  using dynamic_model = decltype(three_balls<dynamic>());
  nsts::rk_moreau<fixed_model, Tableau> a(three_balls<3>());      // enumerative_lcp<3>
  nsts::rk_moreau<dynamic_model, Tableau> b(three_balls<dynamic>());  // lemke_lcp<dynamic>
  nsts::state<3> x{0.0, nsts::vector<3>(1.0, 0.7, 0.4), nsts::vector<3>::Zero()};
  nsts::state<dynamic> y{0.0, x.q, x.v};
  double d = 0.0;
  long contact_steps = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto ra = a.step(x, 1e-3);
    const auto rb = b.step(y, 1e-3);
    ASSERT_TRUE(ra.ok()) << "fixed sizes, step " << k << ": " << nsts::to_string(ra.status);
    ASSERT_TRUE(rb.ok()) << "run-time sizes, step " << k << ": " << nsts::to_string(rb.status);
    contact_steps += rb.active_contacts > 0;
    d = std::max(d, (x.q - y.q).cwiseAbs().maxCoeff());
    d = std::max(d, (x.v - y.v).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(contact_steps, 100);
  EXPECT_EQ(x.q.minCoeff() >= 0.0 && x.v.cwiseAbs().maxCoeff() < 1e-9, true)
      << "the balls end at rest";
  EXPECT_LT(d, 1e-12);
}

TEST(Sizes, RkMoreauFixedAndDynamicThreeBallsAgree) {
  expect_rk_three_balls_agree<nsts::radau_iia_3>();
  expect_rk_three_balls_agree<nsts::radau_iia_5>();
  expect_rk_three_balls_agree<nsts::lobatto_iiia_4>();
}

}  // namespace
