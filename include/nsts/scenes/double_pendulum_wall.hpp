#pragma once
/// @file
/// A planar double pendulum whose tip strikes a vertical wall: configuration-dependent mass,
/// nonlinear (gyroscopic) force and a nonlinear gap.

#include <cmath>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/types.hpp>
#include <nsts/model/constraints/user_constraints.hpp>
#include <nsts/model/force/user_force.hpp>
#include <nsts/model/inertia/configuration_inertia.hpp>
#include <nsts/model/mechanical_system.hpp>
#include <nsts/model/newton_impact_law.hpp>

namespace nsts::scenes {

/// Parameters of the double pendulum: point masses `m1` (elbow) and `m2` (tip) on massless
/// rods of lengths `l1`, `l2`, gravity `g`; a vertical wall at horizontal distance `d` from the
/// pivot, on the side of positive angles; restitution `rho`; initial angles `theta1_0`,
/// `theta2_0` (from the downward vertical) and angular velocities `omega1_0`, `omega2_0`.
///
/// | parameter | default | valid |
/// |---|---|---|
/// | `m1`, `m2` | 1, 0.5 | finite, > 0 |
/// | `l1`, `l2` | 0.2, 0.3 | finite, > 0 |
/// | `g` | 9.81 | finite, ≥ 0 |
/// | `d` | 0.22 | (0, l1 + l2) |
/// | `rho` | 0.8 | [0, 1] |
/// | `theta1_0`, `theta2_0` | 0, 0 | finite |
/// | `omega1_0`, `omega2_0` | 4, 6 | finite |
///
/// The defaults hit the wall three times in the first 2 s (t ≈ 0.091, 0.98, 1.91; with ρ = 1
/// at t ≈ 0.091, 0.946, 1.80, speeds ≈ 2.1 each), one impact at a time (there is one contact).
/// Only the tip touches the wall: with `d > l1` (the defaults) the elbow can never reach it;
/// with `d ≤ l1` the elbow passes through the wall unhindered.
struct double_pendulum_wall_parameters {
  double m1 = 1.0, m2 = 0.5, l1 = 0.2, l2 = 0.3, g = 9.81, d = 0.22, rho = 0.8;
  double theta1_0 = 0.0, theta2_0 = 0.0, omega1_0 = 4.0, omega2_0 = 6.0;
};

namespace detail {
struct double_pendulum_mass {
  double m12l1l1, m2l1l2, m2l2l2;  // (m1 + m2) l1², m2 l1 l2, m2 l2²
  matrix<2, 2> operator()(const vector<2>& q) const {
    const double c = m2l1l2 * std::cos(q(0) - q(1));
    matrix<2, 2> M;
    M << m12l1l1, c, c, m2l2l2;
    return M;
  }
};
// force = −c(q, v) − ∂V/∂q, c = m2 l1 l2 sin(θ1 − θ2) (v2², −v1²),
// V = −(m1 + m2) g l1 cos θ1 − m2 g l2 cos θ2.
struct double_pendulum_force {
  double m2l1l2, m12gl1, m2gl2;  // m2 l1 l2, (m1 + m2) g l1, m2 g l2
  vector<2> operator()(double, const vector<2>& q, const vector<2>& v) const {
    const double s = m2l1l2 * std::sin(q(0) - q(1));
    return vector<2>(-s * v(1) * v(1) - m12gl1 * std::sin(q(0)),
                     s * v(0) * v(0) - m2gl2 * std::sin(q(1)));
  }
};
struct double_pendulum_force_dq {
  double m2l1l2, m12gl1, m2gl2;
  matrix<2, 2> operator()(double, const vector<2>& q, const vector<2>& v) const {
    const double c = m2l1l2 * std::cos(q(0) - q(1));
    const double v1s = v(0) * v(0), v2s = v(1) * v(1);
    matrix<2, 2> J;
    J << -c * v2s - m12gl1 * std::cos(q(0)), c * v2s,  //
        c * v1s, -c * v1s - m2gl2 * std::cos(q(1));
    return J;
  }
};
struct double_pendulum_force_dv {
  double m2l1l2;
  matrix<2, 2> operator()(double, const vector<2>& q, const vector<2>& v) const {
    const double s = m2l1l2 * std::sin(q(0) - q(1));
    matrix<2, 2> J;
    J << 0.0, -2.0 * s * v(1), 2.0 * s * v(0), 0.0;
    return J;
  }
};
struct double_pendulum_wall_gap {
  double l1, l2, d;
  vector<1> operator()(const vector<2>& q) const {
    return vector<1>(d - l1 * std::sin(q(0)) - l2 * std::sin(q(1)));
  }
};
struct double_pendulum_wall_gap_jacobian {
  double l1, l2;
  matrix<2, 1> operator()(const vector<2>& q) const {
    return matrix<2, 1>(-l1 * std::cos(q(0)), -l2 * std::cos(q(1)));
  }
};

inline void check_double_pendulum_wall_parameters(const double_pendulum_wall_parameters& p) {
  nsts::detail::require_positive("m1", p.m1);
  nsts::detail::require_positive("m2", p.m2);
  nsts::detail::require_positive("l1", p.l1);
  nsts::detail::require_positive("l2", p.l2);
  nsts::detail::require(std::isfinite(p.g) && p.g >= 0.0, "g", p.g, "must be finite and >= 0");
  nsts::detail::require(p.d > 0.0 && p.d < p.l1 + p.l2, "d", p.d, "must lie in (0, l1 + l2)");
  nsts::detail::require_in_range("rho", p.rho, 0.0, 1.0);
  nsts::detail::require(std::isfinite(p.theta1_0), "theta1_0", p.theta1_0, "must be finite");
  nsts::detail::require(std::isfinite(p.theta2_0), "theta2_0", p.theta2_0, "must be finite");
  nsts::detail::require(std::isfinite(p.omega1_0), "omega1_0", p.omega1_0, "must be finite");
  nsts::detail::require(std::isfinite(p.omega2_0), "omega2_0", p.omega2_0, "must be finite");
}
}  // namespace detail

/// `q = (θ1, θ2)`, angles of the rods from the downward vertical (positive towards the wall);
/// the elbow is at `l1 (sin θ1, −cos θ1)`, the tip at `l1 (sin θ1, −cos θ1) + l2 (sin θ2,
/// −cos θ2)`. Lagrange's equations with `T = ½ vᵀ M(q) v`:
///
///     M(q) = [[(m1 + m2) l1²,            m2 l1 l2 cos(θ1 − θ2)],
///             [m2 l1 l2 cos(θ1 − θ2),    m2 l2²              ]]
///     force = −c(q, v) − ∂V/∂q,   c = m2 l1 l2 sin(θ1 − θ2) (θ̇2², −θ̇1²),
///     V = −(m1 + m2) g l1 cos θ1 − m2 g l2 cos θ2
///     g(q) = d − l1 sin θ1 − l2 sin θ2 ≥ 0   (the tip against the wall x = d),
///     G(q) = (−l1 cos θ1, −l2 cos θ2)ᵀ
///
/// with the exact Jacobians of the force,
/// `∂f/∂q = [[−C θ̇2² − (m1+m2) g l1 cos θ1, C θ̇2²], [C θ̇1², −C θ̇1² − m2 g l2 cos θ2]]`,
/// `∂f/∂v = [[0, −2S θ̇2], [2S θ̇1, 0]]` (`C`, `S` = `m2 l1 l2 cos`, `sin(θ1 − θ2)`). The wall is
/// on the side of positive angles; a wall on the other side at `x = −d` is the same scene with the
/// angles mirrored (`θ → −θ`). Configuration-dependent inertia, nonlinear force and
/// constraint: Moreau–Jean takes its Newton path (with M and G at `q_{k+θ}`). The energy
/// `½ vᵀ M(q) v + V(q)` (double_pendulum_wall_energy) is the invariant of the flights, and of
/// the exact impacts for ρ = 1 (Moreau–Jean's impact steps change it by O(h): scenes/README.md);
/// `vᵀ c(q, v) = ½ vᵀ Ṁ v`, so the force does no work beyond −∇V.
using double_pendulum_wall_model = mechanical_system<
    configuration_inertia<2, detail::double_pendulum_mass>,
    user_force<2, detail::double_pendulum_force, detail::double_pendulum_force_dq,
               detail::double_pendulum_force_dv>,
    user_constraints<2, 1, detail::double_pendulum_wall_gap,
                     detail::double_pendulum_wall_gap_jacobian>,
    newton_impact_law<1>>;

/// The double pendulum's model; throws nsts::invalid_argument for a parameter outside its
/// range (see double_pendulum_wall_parameters), naming it and its value.
inline double_pendulum_wall_model make_double_pendulum_wall(
    const double_pendulum_wall_parameters& p = {}) {
  detail::check_double_pendulum_wall_parameters(p);
  const double m2l1l2 = p.m2 * p.l1 * p.l2;
  const double m12gl1 = (p.m1 + p.m2) * p.g * p.l1;
  const double m2gl2 = p.m2 * p.g * p.l2;
  using inertia = configuration_inertia<2, detail::double_pendulum_mass>;
  using force = user_force<2, detail::double_pendulum_force, detail::double_pendulum_force_dq,
                           detail::double_pendulum_force_dv>;
  using wall = user_constraints<2, 1, detail::double_pendulum_wall_gap,
                                detail::double_pendulum_wall_gap_jacobian>;
  return double_pendulum_wall_model(
      inertia(2, {(p.m1 + p.m2) * p.l1 * p.l1, m2l1l2, p.m2 * p.l2 * p.l2}),
      force({m2l1l2, m12gl1, m2gl2}, {m2l1l2, m12gl1, m2gl2}, {m2l1l2}),
      wall(1, {p.l1, p.l2, p.d}, {p.l1, p.l2}), newton_impact_law<1>(vector<1>(p.rho)));
}

/// The initial state `(0, (theta1_0, theta2_0), (omega1_0, omega2_0))`.
inline state<2> double_pendulum_wall_initial_state(
    const double_pendulum_wall_parameters& p = {}) {
  detail::check_double_pendulum_wall_parameters(p);
  return state<2>{0.0, vector<2>(p.theta1_0, p.theta2_0), vector<2>(p.omega1_0, p.omega2_0)};
}

/// Mechanical energy `½ vᵀ M(q) v + V(q)`, heights measured from the pivot.
inline double double_pendulum_wall_energy(const double_pendulum_wall_parameters& p,
                                          const state<2>& x) {
  const double c = std::cos(x.q(0) - x.q(1));
  const double w1 = x.v(0), w2 = x.v(1);
  const double kinetic =
      0.5 * ((p.m1 + p.m2) * p.l1 * p.l1 * w1 * w1 + 2.0 * p.m2 * p.l1 * p.l2 * c * w1 * w2 +
             p.m2 * p.l2 * p.l2 * w2 * w2);
  const double potential =
      -(p.m1 + p.m2) * p.g * p.l1 * std::cos(x.q(0)) - p.m2 * p.g * p.l2 * std::cos(x.q(1));
  return kinetic + potential;
}

}  // namespace nsts::scenes
