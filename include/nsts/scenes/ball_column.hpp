#pragma once
/// @file
/// A vertical column of N balls on the ground: a linear multi-contact scene (dense path), with
/// the exact static multipliers at rest.

#include <cmath>
#include <string>
#include <vector>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/types.hpp>
#include <nsts/model/constraints/linear_constraints.hpp>
#include <nsts/model/force/linear_force.hpp>
#include <nsts/model/inertia/diagonal_inertia.hpp>
#include <nsts/model/mechanical_system.hpp>
#include <nsts/model/newton_impact_law.hpp>

namespace nsts::scenes {

/// Parameters of the ball column: `balls` balls of radius `r` and mass `m` on a vertical line
/// under gravity `g`, Newton restitution at every contact; initially the lowest ball
/// `ground_gap` above the ground and a gap `gap` between neighbours.
///
/// | parameter | default | valid |
/// |---|---|---|
/// | `balls` | 5 | ≥ 1; equal to N for a fixed-size `ball_column_model<N>` |
/// | `r` | 0.1 | finite, > 0 |
/// | `m` | 1 | finite, > 0 (every ball) |
/// | `g` | 9.81 | finite, ≥ 0 (0: no gravity, e.g. for Newton's-cradle experiments) |
/// | `rho` | 0.5 | [0, 1], every contact (when `rho_per_contact` is empty) |
/// | `rho_per_contact` | empty | empty, or `balls` values in [0, 1]: contact i (0 = ground) |
/// | `ground_gap`, `gap` | 0.05, 0.05 | finite, ≥ 0 (initial gaps) |
/// | `v0` | empty (at rest) | empty, or `balls` finite initial velocities |
struct ball_column_parameters {
  long balls = 5;
  double r = 0.1, m = 1.0, g = 9.81, rho = 0.5;
  std::vector<double> rho_per_contact;
  double ground_gap = 0.05, gap = 0.05;
  std::vector<double> v0;
};

/// 1-D, one degree of freedom per ball (the height `q_i` of its centre, i = 0 the lowest);
/// contact 0 is the ground, `g_0 = q_0 − r`, contact i ≥ 1 the pair (i−1, i),
/// `g_i = q_i − q_{i−1} − 2r`: `M = m I`, `force = −m g (1, …, 1)`, `g = Hᵀq + w` with `H`
/// upper bidiagonal (`H_ii = 1`, `H_{i−1,i} = −1`), `w = (−r, −2r, …, −2r)`, and the
/// tridiagonal Delassus matrix `W = HᵀH/m`. Every policy is linear, so Moreau–Jean takes its
/// LTI fast path. @tparam N the number of balls at compile time, or `nsts::dynamic`.
///
/// Facts a test can check: at rest (ρ < 1 makes the column come to rest) contact i carries the
/// weight of the balls from i up, `λ_i = (N − i) m g` (ball_column_static_multipliers); the
/// energy `Σ ½ m v_i² + m g q_i` (ball_column_energy) is conserved by Moreau–Jean with θ = ½ and
/// ρ = 1 through impacts (on a contact step `ΔE = Σ_α P_α (U_k + U_{k+1})_α / 2`, and
/// `U_{k+1} = −U_k` wherever `P_α > 0`); the ball–ball impulses cancel in the total momentum,
/// so `Σ m Δv = h Σ force + P_0` on every step. Newton's law on simultaneous impacts of
/// touching balls is not Newton's cradle (three touching balls hit at speed v leave with
/// (−⅓, ⅔, ⅔)·v for ρ = 1, not (0, 0, v)): a property of the impact law, not of the scheme.
template <int N = dynamic>
using ball_column_model = mechanical_system<diagonal_inertia<N>, constant_force<N>,
                                            linear_constraints<N, N>, newton_impact_law<N>>;

namespace detail {

/// Checks the parameters (nsts::invalid_argument naming the parameter and its value).
template <int N>
void check_ball_column_parameters(const ball_column_parameters& p) {
  nsts::detail::require(p.balls >= 1, "balls", static_cast<double>(p.balls), "must be >= 1");
  if constexpr (N != dynamic) {
    nsts::detail::require(p.balls == N, "balls", static_cast<double>(p.balls),
                          "must equal the model's compile-time size N");
  }
  nsts::detail::require_positive("r", p.r);
  nsts::detail::require_positive("m", p.m);
  nsts::detail::require(std::isfinite(p.g) && p.g >= 0.0, "g", p.g, "must be finite and >= 0");
  nsts::detail::require_in_range("rho", p.rho, 0.0, 1.0);
  if (!p.rho_per_contact.empty()) {
    nsts::detail::require_size("rho_per_contact", static_cast<long>(p.rho_per_contact.size()),
                               p.balls);
    for (std::size_t i = 0; i < p.rho_per_contact.size(); ++i) {
      const std::string name = "rho_per_contact[" + std::to_string(i) + "]";
      nsts::detail::require_in_range(name.c_str(), p.rho_per_contact[i], 0.0, 1.0);
    }
  }
  nsts::detail::require(std::isfinite(p.ground_gap) && p.ground_gap >= 0.0, "ground_gap",
                        p.ground_gap, "must be finite and >= 0");
  nsts::detail::require(std::isfinite(p.gap) && p.gap >= 0.0, "gap", p.gap,
                        "must be finite and >= 0");
  if (!p.v0.empty()) {
    nsts::detail::require_size("v0", static_cast<long>(p.v0.size()), p.balls);
    for (std::size_t i = 0; i < p.v0.size(); ++i) {
      const std::string name = "v0[" + std::to_string(i) + "]";
      nsts::detail::require(std::isfinite(p.v0[i]), name.c_str(), p.v0[i], "must be finite");
    }
  }
}

}  // namespace detail

/// The column's model; throws nsts::invalid_argument for a parameter outside its range (see
/// ball_column_parameters), naming it and its value.
template <int N = dynamic>
ball_column_model<N> make_ball_column(const ball_column_parameters& p = {}) {
  detail::check_ball_column_parameters<N>(p);
  const Eigen::Index n = p.balls;
  matrix<N, N> H = matrix<N, N>::Zero(n, n);
  vector<N> w = vector<N>::Constant(n, -2.0 * p.r);
  H(0, 0) = 1.0;
  w(0) = -p.r;
  for (Eigen::Index i = 1; i < n; ++i) {
    H(i, i) = 1.0;
    H(i - 1, i) = -1.0;
  }
  vector<N> rho = vector<N>::Constant(n, p.rho);
  for (Eigen::Index i = 0; i < n && !p.rho_per_contact.empty(); ++i) {
    rho(i) = p.rho_per_contact[static_cast<std::size_t>(i)];
  }
  return ball_column_model<N>(diagonal_inertia<N>(vector<N>::Constant(n, p.m)),
                              constant_force<N>(vector<N>::Constant(n, -p.m * p.g)),
                              linear_constraints<N, N>(H, w), newton_impact_law<N>(rho));
}

/// The initial state (t = 0): `q_0 = r + ground_gap`, `q_i = q_{i−1} + 2r + gap`; `v = v0`
/// (at rest when v0 is empty). Throws as make_ball_column for bad parameters.
template <int N = dynamic>
state<N> ball_column_initial_state(const ball_column_parameters& p = {}) {
  detail::check_ball_column_parameters<N>(p);
  const Eigen::Index n = p.balls;
  state<N> x;
  x.q = vector<N>::Zero(n);
  x.v = vector<N>::Zero(n);
  x.q(0) = p.r + p.ground_gap;
  for (Eigen::Index i = 1; i < n; ++i) x.q(i) = x.q(i - 1) + 2.0 * p.r + p.gap;
  for (Eigen::Index i = 0; i < n && !p.v0.empty(); ++i) {
    x.v(i) = p.v0[static_cast<std::size_t>(i)];
  }
  return x;
}

/// The rest configuration: every gap 0, `q_i = (2i + 1) r`.
template <int N = dynamic>
vector<N> ball_column_rest_configuration(const ball_column_parameters& p = {}) {
  detail::check_ball_column_parameters<N>(p);
  vector<N> q = vector<N>::Zero(p.balls);
  for (Eigen::Index i = 0; i < p.balls; ++i) q(i) = static_cast<double>(2 * i + 1) * p.r;
  return q;
}

/// The exact multipliers at rest: contact i carries the weight of the balls i, …, N−1,
/// `λ_i = (N − i) m g` (the unique solution of `H λ = m g (1, …, 1)`, H being invertible).
template <int N = dynamic>
vector<N> ball_column_static_multipliers(const ball_column_parameters& p = {}) {
  detail::check_ball_column_parameters<N>(p);
  vector<N> lambda = vector<N>::Zero(p.balls);
  for (Eigen::Index i = 0; i < p.balls; ++i) {
    lambda(i) = static_cast<double>(p.balls - i) * p.m * p.g;
  }
  return lambda;
}

/// Total mechanical energy `Σ ½ m v_i² + m g q_i` (kinetic + potential, heights from the ground).
template <int N>
double ball_column_energy(const ball_column_parameters& p, const state<N>& x) {
  double e = 0.0;
  for (Eigen::Index i = 0; i < x.q.size(); ++i) {
    e += 0.5 * p.m * x.v(i) * x.v(i) + p.m * p.g * x.q(i);
  }
  return e;
}

}  // namespace nsts::scenes
