// Tests of nsts::scenes::double_pendulum_wall: M(q), the force and the energy against values
// computed here from the Cartesian positions of the two masses, check_model, and Moreau–Jean
// (θ = 1/2, ρ = 1): energy error of the flights O(h²) (measured at h and h/2), gap ≥ −C h.

#include "nsts/scenes/double_pendulum_wall.hpp"

#include <gtest/gtest.h>

#include "nsts/integrators/moreau_jean.hpp"
#include "nsts/model/check_model.hpp"
#include "nsts_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace {

using nsts::vector;
using nsts::scenes::double_pendulum_wall_parameters;
using pendulum2_stepper = nsts::moreau_jean<nsts::scenes::double_pendulum_wall_model>;

double_pendulum_wall_parameters pendulum2_parameters() {
  double_pendulum_wall_parameters p;
  p.m1 = 1.5;
  p.m2 = 0.7;
  p.l1 = 0.4;
  p.l2 = 0.3;
  p.g = 9.0;
  p.d = 0.5;
  return p;
}

// Kinetic energy from the velocities of the two point masses (Cartesian), and the potential
// from their heights: independent of the M(q) of the scene.
double cartesian_energy(const double_pendulum_wall_parameters& p, const nsts::state<2>& x) {
  const double t1 = x.q(0), t2 = x.q(1), w1 = x.v(0), w2 = x.v(1);
  const double vx1 = p.l1 * std::cos(t1) * w1, vy1 = p.l1 * std::sin(t1) * w1;
  const double vx2 = vx1 + p.l2 * std::cos(t2) * w2, vy2 = vy1 + p.l2 * std::sin(t2) * w2;
  const double y1 = -p.l1 * std::cos(t1), y2 = y1 - p.l2 * std::cos(t2);
  return 0.5 * p.m1 * (vx1 * vx1 + vy1 * vy1) + 0.5 * p.m2 * (vx2 * vx2 + vy2 * vy2) +
         p.g * (p.m1 * y1 + p.m2 * y2);
}

TEST(DoublePendulumWall, MassForceGapAgainstHandValues) {
  const double_pendulum_wall_parameters p = pendulum2_parameters();
  const auto model = nsts::scenes::make_double_pendulum_wall(p);
  const vector<2> q(0.3, -0.5), v(1.2, -2.0);
  const double c = std::cos(0.8), s = std::sin(0.8);
  nsts::matrix<2, 2> M;
  M << 2.2 * 0.16, 0.7 * 0.12 * c, 0.7 * 0.12 * c, 0.7 * 0.09;
  EXPECT_LT((model.inertia().mass(q) - M).cwiseAbs().maxCoeff(), 1e-15);
  // f = −m2 l1 l2 sin(θ1 − θ2) (θ̇2², −θ̇1²) − ∂V/∂q.
  const vector<2> f(-0.7 * 0.12 * s * 4.0 - 2.2 * 9.0 * 0.4 * std::sin(0.3),
                    0.7 * 0.12 * s * 1.44 - 0.7 * 9.0 * 0.3 * std::sin(-0.5));
  EXPECT_LT((model.force()(0.0, q, v) - f).cwiseAbs().maxCoeff(), 1e-14);
  // Tip at l1 sin θ1 + l2 sin θ2; gap to the wall x = d.
  EXPECT_NEAR(model.constraints().gap(q)(0), 0.5 - 0.4 * std::sin(0.3) - 0.3 * std::sin(-0.5),
              1e-15);
  EXPECT_NEAR(model.constraints().jacobian(q)(1, 0), -0.3 * std::cos(-0.5), 1e-15);
  // Energy: the scene's function and ½ vᵀ M v + V against the Cartesian sum.
  const nsts::state<2> x{0.0, q, v};
  EXPECT_NEAR(nsts::scenes::double_pendulum_wall_energy(p, x), cartesian_energy(p, x), 1e-14);
  EXPECT_NEAR(0.5 * v.dot(M * v) + -2.2 * 9.0 * 0.4 * std::cos(0.3) -
                  0.7 * 9.0 * 0.3 * std::cos(-0.5),
              cartesian_energy(p, x), 1e-14);
}

// The gyroscopic terms do no work: dE/dt = vᵀ(force + ∇V) + ½ vᵀ Ṁ v = 0 along the free
// motion, Ṁ = dM/dt by central differences of M along v. A sign error in c(q, v) breaks it.
TEST(DoublePendulumWall, ForceConservesTheEnergyOfTheFreeMotion) {
  const double_pendulum_wall_parameters p = pendulum2_parameters();
  const auto model = nsts::scenes::make_double_pendulum_wall(p);
  using state_pair = std::pair<vector<2>, vector<2>>;
  for (const state_pair& qv : {state_pair(vector<2>(0.3, -0.5), vector<2>(1.2, -2.0)),
                               state_pair(vector<2>(-1.0, 2.0), vector<2>(3.0, 0.5))}) {
    const vector<2>& q = qv.first;
    const vector<2>& v = qv.second;
    const double eps = 1e-6;
    const nsts::matrix<2, 2> Mdot =
        (model.inertia().mass(q + eps * v) - model.inertia().mass(q - eps * v)) / (2.0 * eps);
    const vector<2> gradV(2.2 * 9.0 * 0.4 * std::sin(q(0)), 0.7 * 9.0 * 0.3 * std::sin(q(1)));
    const double power = v.dot(model.force()(0.0, q, v) + gradV) + 0.5 * v.dot(Mdot * v);
    EXPECT_NEAR(power, 0.0, 1e-8);
  }
}

// Lagrange's equations from the Cartesian energy alone: with T(q, v) the kinetic energy of the
// two point masses and V their potential (cartesian_energy), force = ∂T/∂q − (d/dt ∂T/∂v − M v̇)
// − ∂V/∂q, i.e. force = ∂T/∂q − Ṁ v − ∂V/∂q, Ṁ v = D_q(∂T/∂v)·v. ∂T/∂v by central differences in
// v (exact up to round-off: T is quadratic in v), the q-derivatives by central differences;
// M(q) by polarization of T in v. Nothing here uses the scene's formulas.
TEST(DoublePendulumWall, ForceAndMassFollowFromTheCartesianEnergy) {
  const double_pendulum_wall_parameters p = pendulum2_parameters();
  double_pendulum_wall_parameters no_gravity = p;
  no_gravity.g = 0.0;
  const auto model = nsts::scenes::make_double_pendulum_wall(p);
  const auto T = [&](const vector<2>& q, const vector<2>& v) {
    return cartesian_energy(no_gravity, nsts::state<2>{0.0, q, v});
  };
  const auto V = [&](const vector<2>& q) {
    return cartesian_energy(p, nsts::state<2>{0.0, q, vector<2>::Zero()});
  };
  const auto dT_dv = [&](const vector<2>& q, const vector<2>& v) {
    const double d = 0.01;
    vector<2> g;
    for (int i = 0; i < 2; ++i) {
      const vector<2> e = d * vector<2>::Unit(i);
      g(i) = (T(q, v + e) - T(q, v - e)) / (2.0 * d);
    }
    return g;
  };
  using qv_pair = std::pair<vector<2>, vector<2>>;
  for (const qv_pair& qv : {qv_pair(vector<2>(0.3, -0.5), vector<2>(1.2, -2.0)),
                            qv_pair(vector<2>(-1.0, 2.0), vector<2>(3.0, 0.5)),
                            qv_pair(vector<2>(2.5, 2.4), vector<2>(-4.0, 1.0))}) {
    const vector<2>& q = qv.first;
    const vector<2>& v = qv.second;
    const double eps = 1e-5;
    const vector<2> Mdot_v = (dT_dv(q + eps * v, v) - dT_dv(q - eps * v, v)) / (2.0 * eps);
    vector<2> dT_dq, dV_dq;
    for (int i = 0; i < 2; ++i) {
      const vector<2> e = eps * vector<2>::Unit(i);
      dT_dq(i) = (T(q + e, v) - T(q - e, v)) / (2.0 * eps);
      dV_dq(i) = (V(q + e) - V(q - e)) / (2.0 * eps);
    }
    const vector<2> expected = dT_dq - Mdot_v - dV_dq;
    EXPECT_LT((model.force()(0.0, q, v) - expected).cwiseAbs().maxCoeff(), 1e-7)
        << model.force()(0.0, q, v).transpose() << " vs " << expected.transpose();
    // M_ii = 2 T(e_i), M_ij = T(e_i + e_j) − T(e_i) − T(e_j).
    const vector<2> e0 = vector<2>::Unit(0), e1 = vector<2>::Unit(1);
    nsts::matrix<2, 2> M;
    M(0, 0) = 2.0 * T(q, e0);
    M(1, 1) = 2.0 * T(q, e1);
    M(0, 1) = M(1, 0) = T(q, e0 + e1) - T(q, e0) - T(q, e1);
    EXPECT_LT((model.inertia().mass(q) - M).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(DoublePendulumWall, CheckModelPassesAtSeveralStates) {
  const double_pendulum_wall_parameters p;
  const auto model = nsts::scenes::make_double_pendulum_wall(p);
  const nsts::state<2> states[] = {nsts::scenes::double_pendulum_wall_initial_state(p),
                                   {0.0, vector<2>(0.4, 0.5), vector<2>(-1.0, 3.0)},
                                   {0.0, vector<2>(-2.0, 1.0), vector<2>(0.5, -0.25)},
                                   {0.0, vector<2>(0.7, 0.7), vector<2>(2.0, 2.0)}};
  for (const auto& x : states) {
    const auto r = nsts::check_model(model, x);
    EXPECT_TRUE(r.passed()) << r.message;
    EXPECT_TRUE(r.constraints_jacobian.checked && r.force_jacobian_q.checked &&
                r.force_jacobian_v.checked);
    EXPECT_LT(r.force_jacobian_q.max_relative_error, 1e-8);
    EXPECT_LT(r.force_jacobian_v.max_relative_error, 1e-8);
    EXPECT_LT(r.constraints_jacobian.max_relative_error, 1e-8);
  }
}

TEST(DoublePendulumWall, RejectsBadParametersNamingThem) {
  const auto make = [](const double_pendulum_wall_parameters& p) {
    return [p] { static_cast<void>(nsts::scenes::make_double_pendulum_wall(p)); };
  };
  double_pendulum_wall_parameters p;
  p.m1 = 0.0;
  nsts_test::expect_invalid(make(p), "m1 = 0");
  p = {};
  p.m2 = -1.0;
  nsts_test::expect_invalid(make(p), "m2 = -1");
  p = {};
  p.l1 = nsts_test::nan;
  nsts_test::expect_invalid(make(p), "l1 = nan");
  p = {};
  p.l2 = 0.0;
  nsts_test::expect_invalid(make(p), "l2 = 0");
  p = {};
  p.g = -1.0;
  nsts_test::expect_invalid(make(p), "g = -1");
  p = {};
  p.d = 0.5;  // l1 + l2 = 0.5: never reached
  nsts_test::expect_invalid(make(p), "d = 0.5");
  p = {};
  p.d = 0.0;
  nsts_test::expect_invalid(make(p), "d = 0");
  p = {};
  p.rho = 1.25;
  nsts_test::expect_invalid(make(p), "rho = 1.25");
  p = {};
  p.omega2_0 = nsts_test::inf;
  nsts_test::expect_invalid([p] { nsts::scenes::double_pendulum_wall_initial_state(p); },
                            "omega2_0 = inf");
}

struct pendulum2_run {
  long impacts = 0;            // steps that start an impact (impulse > 0 after a free step)
  double flight_error = 0.0;   // max |E − E(start of the flight)| within the flights
  double total_drift = 0.0;    // max |E − E0| over the run
  double min_gap = 0.0;
  double max_impact_speed = 0.0;  // max |U_k| at the impact steps
  std::vector<double> impact_times;  // end of each impact's first contact step
  long newton_iterations = 0;
  bool ok = true;
};

pendulum2_run run_pendulum2(const double_pendulum_wall_parameters& p, double h, double T) {
  pendulum2_stepper stepper(nsts::scenes::make_double_pendulum_wall(p), {0.5, 0.5});
  pendulum2_run run;
  nsts::state<2> x = nsts::scenes::double_pendulum_wall_initial_state(p);
  const double e0 = nsts::scenes::double_pendulum_wall_energy(p, x);
  double flight_start = e0;
  bool in_contact = false;
  const long steps = std::lround(T / h);
  for (long k = 0; k < steps; ++k) {
    const double U = stepper.model().constraints().jacobian(x.q).col(0).dot(x.v);
    const auto r = stepper.step(x, h);
    if (!r.ok()) {
      run.ok = false;
      break;
    }
    run.newton_iterations += r.work.newton_iterations;
    const double e = nsts::scenes::double_pendulum_wall_energy(p, x);
    const bool contact = stepper.impulse()(0) > 0.0;
    if (contact && !in_contact) {
      ++run.impacts;
      run.impact_times.push_back(x.t);
      run.max_impact_speed = std::max(run.max_impact_speed, std::abs(U));
    }
    if (contact) {
      flight_start = e;  // the next flight starts from the energy after the contact steps
    } else {
      run.flight_error = std::max(run.flight_error, std::abs(e - flight_start));
    }
    in_contact = contact;
    run.total_drift = std::max(run.total_drift, std::abs(e - e0));
    run.min_gap = std::min(run.min_gap, stepper.model().constraints().gap(x.q)(0));
  }
  return run;
}

// ρ = 1, θ = 1/2 over 2 s (three impacts). The midpoint rule keeps the energy of the flights
// up to O(h²): halving h divides the error by about 4 (measured from h = 8e-3 to 1.25e-4: the
// flight error is 7.8–8.5 h² throughout). The impacts are not energy-neutral to round-off as on
// the linear column: the impact law compares U_{k+1} = G(q_{k+θ})ᵀv_{k+1} with
// U_k = G(q_k)ᵀv_k (the paper's (16c), (16d)), and the step's energy balance has
// P·G(q_{k+θ})ᵀ(v_k + v_{k+1})/2, so each impact changes E by P·(G(q_{k+θ}) − G(q_k))ᵀv_k/2 =
// O(h) (measured: 1.5–1.9 h over the run, first order).
TEST(DoublePendulumWall, ElasticEnergyErrorOfTheFlightsIsSecondOrder) {
  double_pendulum_wall_parameters p;
  p.rho = 1.0;
  const double T = 2.0;
  const double h = 2e-3;
  const pendulum2_run coarse = run_pendulum2(p, h, T);
  const pendulum2_run fine = run_pendulum2(p, h / 2, T);
  ASSERT_TRUE(coarse.ok && fine.ok);
  const double e0 = std::abs(nsts::scenes::double_pendulum_wall_energy(
      p, nsts::scenes::double_pendulum_wall_initial_state(p)));
  const double ratio = coarse.flight_error / fine.flight_error;
  const double drift_ratio = coarse.total_drift / fine.total_drift;
  std::printf("[double pendulum rho=1] h = %.0e: %ld impacts, flight energy error %.3e "
              "(%.2f h^2), drift %.3e (%.2f h), min gap %.3e (V = %.3f); h/2: %ld impacts, "
              "%.3e, %.3e, min gap %.3e; ratios %.2f, %.2f; |E0| = %.3f; %ld + %ld Newton "
              "iterations\n",
              h, coarse.impacts, coarse.flight_error, coarse.flight_error / (h * h),
              coarse.total_drift, coarse.total_drift / h, coarse.min_gap,
              coarse.max_impact_speed, fine.impacts, fine.flight_error, fine.total_drift,
              fine.min_gap, ratio, drift_ratio, e0, coarse.newton_iterations,
              fine.newton_iterations);
  ASSERT_EQ(coarse.impacts, 3);
  ASSERT_EQ(fine.impacts, 3);
  // Second order in flight: the ratio is 4 up to higher-order terms, the constant 7.8.
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
  EXPECT_LT(coarse.flight_error, 10.0 * h * h);
  EXPECT_LT(fine.flight_error, 10.0 * (h / 2) * (h / 2));
  // First order through the impacts.
  EXPECT_GT(drift_ratio, 1.5);
  EXPECT_LT(drift_ratio, 3.0);
  EXPECT_LT(coarse.total_drift, 2.5 * h);
  // Impact times against an independent reference: classical RK4 (h = 2e-5, agreeing with
  // h = 4e-5 to 5e-12) with the landing located by bisection and the impact applied in closed
  // form, P = −(1 + ρ)U/(GᵀM⁻¹G). Moreau–Jean reports the end of the step that applies the
  // impulse, one step late at most, plus its O(h) drift of the trajectory.
  const double reference[3] = {0.0910107244355, 0.946135389112, 1.80248452695};
  for (int i = 0; i < 3; ++i) {
    const std::size_t j = static_cast<std::size_t>(i);
    EXPECT_NEAR(coarse.impact_times[j], reference[i], 5.0 * h) << i;
    EXPECT_NEAR(fine.impact_times[j], reference[i], 5.0 * (h / 2)) << i;
  }
  // The velocity-level scheme's penetration: −g ≤ h·V (+ O(h²)), V the impact speed.
  EXPECT_GT(coarse.min_gap, -h * coarse.max_impact_speed);
  EXPECT_GT(fine.min_gap, -(h / 2) * fine.max_impact_speed);
}

}  // namespace
