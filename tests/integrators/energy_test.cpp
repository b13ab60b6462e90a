// Energy behaviour of Moreau–Jean (16), (18) on the academic examples, checked against the
// discrete energy balance of the scheme, derived by hand for E = ½mv² + ½kq² − fq:
//
//   θ = 1/2:  ΔE_k = P_{k+1}·(U_k + U_{k+1})/2                  (exact; free flight: ΔE = 0)
//   θ = 1:    ΔE_k = −½m(v_{k+1}−v_k)² − ½k(q_{k+1}−q_k)² + P_{k+1}·U_{k+1}
//
// With the discrete Newton law (P > 0 ⇒ U_{k+1} = −ρU_k):
// - θ = 1/2 adds energy exactly on contact steps whose contact is still separating (U_k > 0: the
//   prediction ḡ = q_k + hγU_k ≤ 0 fired on a penetrated, already separating contact). This
//   happens on the ball and the loaded oscillator near their accumulations, never on the
//   unloaded oscillator.
// - θ = 1 adds at most ρ·P·|U_k| on an impact step: the energy never increases for ρ = 0, but
//   for ρ > 0 it does rise on low-speed impacts under a load (when ½(1−ρ²)|U_k| < ρh|f| on the
//   ball). So "θ = 1 never increases the energy" holds for ρ = 0 only; the tests pin the bound.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nsts/nsts.hpp>

namespace {

using nsts::state;
using nsts::vector;
using osc_model = nsts::scenes::linear_oscillator_model;

struct energy_record {
  int contact_steps = 0;
  int increasing_contact_steps = 0;  // ΔE > round-off
  double max_free_change = 0.0;      // max |ΔE| (θ = 1/2) or max ΔE (θ = 1) on free steps
  double max_balance_defect = 0.0;   // |ΔE − predicted| (θ = 1/2) or max(ΔE − bound) (θ = 1)
  double E0 = 0.0, E_end = 0.0;
};

energy_record run(const nsts::scenes::linear_oscillator_parameters& p, double theta, double h) {
  const osc_model model = nsts::scenes::make_linear_oscillator(p);
  nsts::moreau_jean<osc_model> stepper(model, {theta, 0.5});
  state<1> x = nsts::scenes::linear_oscillator_initial_state(p);
  energy_record rec;
  rec.E0 = model.energy(x.q, x.v);
  const double tiny = 1e-14 * std::max(1.0, rec.E0);
  while (x.t < 5.0 - 1e-12) {
    const state<1> before = x;
    const auto r = stepper.step(x, h);
    EXPECT_TRUE(r.ok());
    const double dE = model.energy(x.q, x.v) - model.energy(before.q, before.v);
    const double P = stepper.impulse()(0);
    const double Uk = before.v(0), U1 = x.v(0);
    if (r.active_contacts > 0) {
      ++rec.contact_steps;
      if (dE > tiny) ++rec.increasing_contact_steps;
    }
    if (theta == 0.5) {
      const double predicted = P * (Uk + U1) / 2;
      rec.max_balance_defect = std::max(rec.max_balance_defect, std::abs(dE - predicted));
      if (r.active_contacts == 0) rec.max_free_change = std::max(rec.max_free_change, std::abs(dE));
    } else {
      const double dv = U1 - Uk, dq = x.q(0) - before.q(0);
      const double predicted = -0.5 * p.m * dv * dv - 0.5 * p.k * dq * dq + P * U1;
      rec.max_balance_defect = std::max(rec.max_balance_defect, std::abs(dE - predicted));
      if (r.active_contacts == 0) rec.max_free_change = std::max(rec.max_free_change, dE);
      EXPECT_LE(dE, p.rho * P * std::abs(Uk) + tiny) << "t = " << x.t;
    }
  }
  rec.E_end = model.energy(x.q, x.v);
  return rec;
}

nsts::scenes::linear_oscillator_parameters scene(double f, double k, double rho) {
  nsts::scenes::linear_oscillator_parameters p;
  p.f = f;
  p.k = k;  // k = 0, f = -2: the bouncing ball with the paper's data
  p.rho = rho;
  return p;
}

TEST(MoreauJeanEnergy, MidpointConservesFreeFlightEnergyToRoundOff) {
  for (double f : {0.0, -1.0, -2.0}) {
    for (double h : {1.0 / 16, 1.0 / 1024}) {
      const auto rec = run(scene(f, f == -2.0 ? 0.0 : 1.0, 0.5), 0.5, h);
      EXPECT_LT(rec.max_free_change, 1e-14) << "f = " << f << " h = " << h;
    }
  }
}

TEST(MoreauJeanEnergy, MidpointImpactStepsFollowTheDiscreteBalance) {
  for (double h : {1.0 / 16, 1.0 / 64, 1.0 / 1024}) {
    const auto ball = run(scene(-2.0, 0.0, 0.5), 0.5, h);
    const auto osc = run(scene(0.0, 1.0, 0.5), 0.5, h);
    const auto loaded = run(scene(-1.0, 1.0, 0.5), 0.5, h);
    std::printf("theta=1/2 h=%-9g contact steps raising E: ball %d/%d, oscillator %d/%d, "
                "loaded %d/%d\n",
                h, ball.increasing_contact_steps, ball.contact_steps, osc.increasing_contact_steps,
                osc.contact_steps, loaded.increasing_contact_steps, loaded.contact_steps);
    for (const auto* r : {&ball, &osc, &loaded}) {
      EXPECT_LT(r->max_balance_defect, 1e-13);
      EXPECT_LT(r->E_end, r->E0);  // impacts dissipate overall
    }
    // The unloaded oscillator never activates a separating contact; the loaded scenes do.
    EXPECT_EQ(osc.increasing_contact_steps, 0);
    EXPECT_GT(ball.increasing_contact_steps, 0);
    EXPECT_GT(loaded.increasing_contact_steps, 0);
  }
}

TEST(MoreauJeanEnergy, ImplicitEulerNeverRaisesEnergyWithoutRestitution) {
  for (double f : {0.0, -1.0, -2.0}) {
    for (double h : {1.0 / 16, 1.0 / 1024}) {
      const auto rec = run(scene(f, f == -2.0 ? 0.0 : 1.0, 0.0), 1.0, h);
      EXPECT_EQ(rec.increasing_contact_steps, 0) << "f = " << f << " h = " << h;
      EXPECT_LE(rec.max_free_change, 1e-15);
      EXPECT_LT(rec.max_balance_defect, 1e-13);
    }
  }
}

TEST(MoreauJeanEnergy, ImplicitEulerRaisesEnergyOnlyWithinRestitutionBound) {
  // ρ = 1/2: rises happen on the loaded scenes (bounded by ρP|U_k|, checked step by step in
  // run()), none on the unloaded oscillator.
  for (double h : {1.0 / 16, 1.0 / 1024}) {
    const auto ball = run(scene(-2.0, 0.0, 0.5), 1.0, h);
    const auto osc = run(scene(0.0, 1.0, 0.5), 1.0, h);
    EXPECT_GT(ball.increasing_contact_steps, 0);
    EXPECT_EQ(osc.increasing_contact_steps, 0);
    EXPECT_LE(ball.max_free_change, 0.0);
    EXPECT_LT(ball.max_balance_defect, 1e-13);
    EXPECT_LT(osc.max_balance_defect, 1e-13);
  }
}

}  // namespace
