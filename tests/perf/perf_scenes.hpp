#pragma once
// Scenes and hand-written loops shared by the performance tests (tests/perf) and the step
// benchmark (bench/step_bench.cpp); not part of the library.
//
// The hand loops do exactly the arithmetic of nsts's Moreau–Jean LTI step on a 1-DOF scene
// with one contact (θ-method, γ-prediction ḡ = q + hγv, closed-form one-contact LCP, Newton's
// impact law), in plain doubles, in the order nsts evaluates it — and nothing else: no input
// checks, no finiteness test of the result, no LCP residual. perf_hand_loop_test checks that
// both produce the same trajectory to round-off; step_bench times both.

#include <algorithm>
#include <type_traits>
#include <utility>

#include <nsts/nsts.hpp>
#include <nsts/scenes/bouncing_ball.hpp>
#include <nsts/scenes/linear_oscillator.hpp>

namespace nsts_perf {

using nsts::dynamic;

/// The oscillator of the benchmarks pressed on its wall: m = k = 1, f = −1 (the equilibrium
/// q = −1 lies behind the wall q = 0, so the impacts accumulate and it comes to rest on it).
inline nsts::scenes::linear_oscillator_parameters loaded_oscillator_parameters() {
  nsts::scenes::linear_oscillator_parameters p;
  p.f = -1.0;
  return p;
}

/// Whether a stepper is adaptive (`advance(x, h)`, AdaptiveStepper) rather than fixed-step.
template <class S, class = void>
struct is_adaptive : std::false_type {};
template <class S>
struct is_adaptive<S, std::void_t<decltype(std::declval<S&>().advance(
                          std::declval<typename S::state_type&>(), 1.0))>> : std::true_type {};

/// One step of a fixed-step stepper (size h), or one accepted step of an adaptive one (h the
/// proposal, replaced by the controller's next proposal).
template <class Stepper>
nsts::step_result take_step(Stepper& s, typename Stepper::state_type& x, double& h) {
  if constexpr (is_adaptive<Stepper>::value) {
    const nsts::step_result r = s.advance(x, h);
    if (r.ok()) h = s.next_step();
    return r;
  } else {
    return s.step(x, h);
  }
}

// ---- the same scenes with run-time sizes ----------------------------------------------------

using dynamic_ball_model =
    nsts::mechanical_system<nsts::constant_inertia<dynamic>, nsts::constant_force<dynamic>,
                            nsts::linear_constraints<dynamic, dynamic>,
                            nsts::newton_impact_law<dynamic>>;
using dynamic_oscillator_model =
    nsts::mechanical_system<nsts::constant_inertia<dynamic>, nsts::linear_force<dynamic>,
                            nsts::linear_constraints<dynamic, dynamic>,
                            nsts::newton_impact_law<dynamic>>;

inline dynamic_ball_model make_dynamic_ball(const nsts::scenes::bouncing_ball_parameters& p = {}) {
  return dynamic_ball_model(nsts::constant_inertia<dynamic>(Eigen::MatrixXd::Identity(1, 1)),
                            nsts::constant_force<dynamic>(Eigen::VectorXd::Constant(1, p.f)),
                            nsts::linear_constraints<dynamic, dynamic>(
                                Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Zero(1)),
                            nsts::newton_impact_law<dynamic>(Eigen::VectorXd::Constant(1, p.rho)));
}

inline dynamic_oscillator_model make_dynamic_oscillator(
    const nsts::scenes::linear_oscillator_parameters& p = {}) {
  return dynamic_oscillator_model(
      nsts::constant_inertia<dynamic>(Eigen::MatrixXd::Constant(1, 1, p.m)),
      nsts::make_linear_force<dynamic>(Eigen::VectorXd::Constant(1, p.f),
                                       Eigen::MatrixXd::Constant(1, 1, p.c),
                                       Eigen::MatrixXd::Constant(1, 1, p.k)),
      nsts::linear_constraints<dynamic, dynamic>(Eigen::MatrixXd::Identity(1, 1),
                                                 Eigen::VectorXd::Zero(1)),
      nsts::newton_impact_law<dynamic>(Eigen::VectorXd::Constant(1, p.rho)));
}

/// Three independent balls (unit masses, f = −2, ρ = 1/2, one wall each): 3 DOF, 3 contacts,
/// a diagonal Delassus matrix; N = 3 or nsts::dynamic.
template <int N>
using three_balls_model =
    nsts::mechanical_system<nsts::constant_inertia<N>, nsts::constant_force<N>,
                            nsts::linear_constraints<N, N>, nsts::newton_impact_law<N>>;

template <int N>
three_balls_model<N> make_three_balls() {
  return three_balls_model<N>(
      nsts::constant_inertia<N>(nsts::matrix<N, N>::Identity(3, 3)),
      nsts::constant_force<N>(nsts::vector<N>::Constant(3, -2.0)),
      nsts::linear_constraints<N, N>(nsts::matrix<N, N>::Identity(3, 3), nsts::vector<N>::Zero(3)),
      nsts::newton_impact_law<N>(nsts::vector<N>::Constant(3, 0.5)));
}

/// Heights 1, 0.7, 0.4 at rest: impacts at different times, then rest on the three walls.
template <int N>
nsts::state<N> three_balls_initial_state() {
  nsts::state<N> x;
  x.q.resize(3);
  x.v.setZero(3);
  x.q << 1.0, 0.7, 0.4;
  return x;
}

// ---- hand-written Moreau–Jean steps ---------------------------------------------------------

/// State of the hand loops.
struct hand_state {
  double t, q, v;
};

/// The ball: mass m, constant force f, wall q ≥ 0, restitution ρ; M̂ = m, W = M⁻¹ = 1/m, and
/// the free velocity's constant a = h f / m computed once per step size (as nsts does).
struct hand_ball {
  double m, f, rho, theta, gamma;
  double cached_h = -1.0, minv = 1.0, a = 0.0;

  void prepare(double h) {
    if (h == cached_h) return;
    minv = 1.0 / m;
    a = h * (f / m);
    cached_h = h;
  }

  void step(hand_state& x, double h) {
    prepare(h);
    const double v_free = x.v + a;
    double v_next = v_free;
    if (x.q + (h * gamma) * x.v <= 0.0) {
      const double b = v_free + rho * x.v;
      const double P = b >= 0.0 ? 0.0 : -b / minv;  // W = 1/m
      v_next += minv * P;
    }
    x.q += h * ((1.0 - theta) * x.v + theta * v_next);
    x.v = v_next;
    x.t += h;
  }
};

/// The oscillator m v̇ + c v + k q = f + λ, wall q ≥ 0: M̂ = m + hθc + h²θ²k, W = 1/M̂, and the
/// free velocity v_free = B v + D q + a with B = 1 − h(c + hθk)/M̂, D = −hk/M̂, a = hf/M̂, all
/// computed once per step size (as nsts does).
struct hand_oscillator {
  double m, c, k, f, rho, theta, gamma;
  double cached_h = -1.0, minv = 1.0, B = 1.0, D = 0.0, a = 0.0;

  void prepare(double h) {
    if (h == cached_h) return;
    const double ht = h * theta;
    const double mhat = m + ht * c + ht * ht * k;
    minv = 1.0 / mhat;
    B = 1.0 - h * ((c + ht * k) / mhat);
    D = -h * (k / mhat);
    a = h * (f / mhat);
    cached_h = h;
  }

  void step(hand_state& x, double h) {
    prepare(h);
    const double v_free = B * x.v + D * x.q + a;
    double v_next = v_free;
    if (x.q + (h * gamma) * x.v <= 0.0) {
      const double b = v_free + rho * x.v;
      const double P = b >= 0.0 ? 0.0 : -b / minv;
      v_next += minv * P;
    }
    x.q += h * ((1.0 - theta) * x.v + theta * v_next);
    x.v = v_next;
    x.t += h;
  }
};

/// `n` steps of `hand` from x in one loop on local copies of the state and of the constants:
/// the hand-written counterpart of moreau_jean::step_n (the same arithmetic as n calls of
/// hand.step, with nothing reloaded from or stored to memory between steps).
template <class Hand>
void hand_run(Hand hand, hand_state& x, double h, long n) {
  hand_state y = x;
  for (long k = 0; k < n; ++k) hand.step(y, h);
  x = y;
}

inline hand_ball make_hand_ball(const nsts::scenes::bouncing_ball_parameters& p, double theta,
                                double gamma) {
  return hand_ball{1.0, p.f, p.rho, theta, gamma};
}

inline hand_oscillator make_hand_oscillator(const nsts::scenes::linear_oscillator_parameters& p,
                                            double theta, double gamma) {
  return hand_oscillator{p.m, p.c, p.k, p.f, p.rho, theta, gamma};
}

}  // namespace nsts_perf
