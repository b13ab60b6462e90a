#pragma once
/// @file
/// A planar rigid rectangular block on the ground, frictionless corner contacts: nonlinear gaps
/// with two contacts, closing together when the block lies flat.

#include <cmath>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/types.hpp>
#include <nsts/model/constraints/user_constraints.hpp>
#include <nsts/model/force/linear_force.hpp>
#include <nsts/model/inertia/diagonal_inertia.hpp>
#include <nsts/model/mechanical_system.hpp>
#include <nsts/model/newton_impact_law.hpp>

namespace nsts::scenes {

/// Parameters of the rocking block: a rectangle of width `2a`, height `2b`, mass `m`, under
/// gravity `g`; restitution `rho_plus`, `rho_minus` at its two bottom corners (body frame
/// `(+a, −b)` and `(−a, −b)`). Initially at angle `phi0`, centre at `x0`, the lower corner
/// `lift` above the ground (0: touching), velocities `(vx0, vy0, omega0)`.
///
/// | parameter | default | valid |
/// |---|---|---|
/// | `a`, `b` | 0.2, 0.5 | finite, > 0 (half-width, half-height) |
/// | `m` | 1 | finite, > 0 |
/// | `g` | 9.81 | finite, > 0 |
/// | `rho_plus`, `rho_minus` | 0.5, 0.5 | [0, 1] |
/// | `x0` | 0 | finite |
/// | `phi0` | 0.1 rad | (−π/2, π/2): the bottom corners are then the lowest points |
/// | `lift` | 0 | finite, ≥ 0 |
/// | `vx0`, `vy0`, `omega0` | 0, 0, 0 | finite |
struct rocking_block_parameters {
  double a = 0.2, b = 0.5, m = 1.0, g = 9.81;
  double rho_plus = 0.5, rho_minus = 0.5;
  double x0 = 0.0, phi0 = 0.1, lift = 0.0;
  double vx0 = 0.0, vy0 = 0.0, omega0 = 0.0;
};

namespace detail {
// Heights of the bottom corners: body point (±a, −b) rotated by φ (counter-clockwise) and
// moved to the centre (x, y) has height y ± a sin φ − b cos φ.
struct rocking_block_corner_gaps {
  double a, b;
  vector<2> operator()(const vector<3>& q) const {
    const double s = std::sin(q(2)), c = std::cos(q(2));
    return vector<2>(q(1) + a * s - b * c, q(1) - a * s - b * c);
  }
};
// G = ∇g (3×2): column ± is (0, 1, ±a cos φ + b sin φ); the x-row is exactly 0.
struct rocking_block_corner_jacobian {
  double a, b;
  matrix<3, 2> operator()(const vector<3>& q) const {
    const double s = std::sin(q(2)), c = std::cos(q(2));
    matrix<3, 2> G;
    G << 0.0, 0.0, 1.0, 1.0, a * c + b * s, -a * c + b * s;
    return G;
  }
};
}  // namespace detail

/// `q = (x, y, φ)`: centre of mass and angle (counter-clockwise, 0 when flat). Inertia
/// `diag(m, m, I)`, `I = m(a² + b²)/3` about the centre of mass; gravity `force = (0, −mg, 0)`;
/// two frictionless contacts, the bottom corners against the ground `y = 0`:
///
///     g_+ = y + a sin φ − b cos φ    (corner (+a, −b): the right one when flat)
///     g_− = y − a sin φ − b cos φ    (corner (−a, −b))
///     G = [∇g_+  ∇g_−] = [(0, 1, a cos φ + b sin φ)ᵀ  (0, 1, −a cos φ + b sin φ)ᵀ]
///
/// (φ > 0 lifts the + corner: at φ0 > 0 the − corner is the lower one.) Contact 0 is `g_+`,
/// contact 1 is `g_−`. The gaps are nonlinear, so Moreau–Jean takes its Newton path; the
/// constraints provide no curvature term (user_constraints takes g and G only; the RK–Moreau
/// hybrids difference G along v where they need `(d/dt G)ᵀ v`).
///
/// Facts a test can check:
/// - Frictionless: G's x-row is 0 and gravity is vertical, so no force acts horizontally:
///   `ẋ` is constant and `x(t) = x0 + vx0·t`, for any scheme that keeps the rows apart (the
///   mass is diagonal: Moreau–Jean keeps `v_x` exactly, `x` to round-off).
/// - A block released tilted (`|φ0| < α`) rocks back and, for ρ < 1, comes to rest flat:
///   `φ = 0`, `y = b`, both corners closed with multipliers `m g / 2` each
///   (rocking_block_rest_multipliers; vertical balance `λ_+ + λ_− = m g`, moments about the
///   centre `a(λ_+ − λ_−) = 0`). Under Moreau–Jean it rests where its last impact left it, up
///   to the O(h) penetration of a velocity-level scheme, with the multipliers of the same
///   balance at that configuration.
/// - Energy `½ m (ẋ² + ẏ²) + ½ I φ̇² + m g y` (rocking_block_energy; also the model's
///   energy()), `m g b` at rest.
/// - Housner's rocking parameters (rocking_block_housner) describe the block **with friction**
///   (a pivot that does not slide, plastic corner impacts); they do not apply to this
///   frictionless model, whose corners slide and whose centre of mass moves vertically only.
using rocking_block_model =
    mechanical_system<diagonal_inertia<3>, constant_force<3>,
                      user_constraints<3, 2, detail::rocking_block_corner_gaps,
                                       detail::rocking_block_corner_jacobian>,
                      newton_impact_law<2>>;

namespace detail {
inline void check_rocking_block_parameters(const rocking_block_parameters& p) {
  nsts::detail::require_positive("a", p.a);
  nsts::detail::require_positive("b", p.b);
  nsts::detail::require_positive("m", p.m);
  nsts::detail::require_positive("g", p.g);
  nsts::detail::require_in_range("rho_plus", p.rho_plus, 0.0, 1.0);
  nsts::detail::require_in_range("rho_minus", p.rho_minus, 0.0, 1.0);
  nsts::detail::require(std::isfinite(p.x0), "x0", p.x0, "must be finite");
  const double half_pi = 2.0 * std::atan(1.0);
  nsts::detail::require(p.phi0 > -half_pi && p.phi0 < half_pi, "phi0", p.phi0,
                        "must lie in (-pi/2, pi/2)");
  nsts::detail::require(std::isfinite(p.lift) && p.lift >= 0.0, "lift", p.lift,
                        "must be finite and >= 0");
  nsts::detail::require(std::isfinite(p.vx0), "vx0", p.vx0, "must be finite");
  nsts::detail::require(std::isfinite(p.vy0), "vy0", p.vy0, "must be finite");
  nsts::detail::require(std::isfinite(p.omega0), "omega0", p.omega0, "must be finite");
}
}  // namespace detail

/// The moment of inertia about the centre of mass, `I = m (a² + b²) / 3`.
inline double rocking_block_inertia(const rocking_block_parameters& p) {
  return p.m * (p.a * p.a + p.b * p.b) / 3.0;
}

/// The block's model; throws nsts::invalid_argument for a parameter outside its range (see
/// rocking_block_parameters), naming it and its value.
inline rocking_block_model make_rocking_block(const rocking_block_parameters& p = {}) {
  detail::check_rocking_block_parameters(p);
  using corner_constraints = user_constraints<3, 2, detail::rocking_block_corner_gaps,
                                       detail::rocking_block_corner_jacobian>;
  return rocking_block_model(
      diagonal_inertia<3>(vector<3>(p.m, p.m, rocking_block_inertia(p))),
      constant_force<3>(vector<3>(0.0, -p.m * p.g, 0.0)),
      corner_constraints(2, {p.a, p.b}, {p.a, p.b}),
      newton_impact_law<2>(vector<2>(p.rho_plus, p.rho_minus)));
}

/// The initial state (t = 0): `q = (x0, b cos φ0 + a |sin φ0| + lift, φ0)`, so that the lower
/// corner is `lift` above the ground (the − corner for φ0 > 0, the + corner for φ0 < 0) and the
/// other `lift + 2a|sin φ0|`; `v = (vx0, vy0, omega0)`.
inline state<3> rocking_block_initial_state(const rocking_block_parameters& p = {}) {
  detail::check_rocking_block_parameters(p);
  const double y0 = p.b * std::cos(p.phi0) + p.a * std::abs(std::sin(p.phi0)) + p.lift;
  return state<3>{0.0, vector<3>(p.x0, y0, p.phi0), vector<3>(p.vx0, p.vy0, p.omega0)};
}

/// The rest configuration reached from the initial state: flat, `(x, b, 0)`, with
/// `x = x0 + vx0·t` at time t.
inline vector<3> rocking_block_rest_configuration(const rocking_block_parameters& p, double t) {
  detail::check_rocking_block_parameters(p);
  return vector<3>(p.x0 + p.vx0 * t, p.b, 0.0);
}

/// The multipliers at rest flat: `(m g / 2, m g / 2)` (contacts +, −).
inline vector<2> rocking_block_rest_multipliers(const rocking_block_parameters& p = {}) {
  detail::check_rocking_block_parameters(p);
  return vector<2>(0.5 * p.m * p.g, 0.5 * p.m * p.g);
}

/// Mechanical energy `½ m (ẋ² + ẏ²) + ½ I φ̇² + m g y`.
inline double rocking_block_energy(const rocking_block_parameters& p, const state<3>& x) {
  const double I = rocking_block_inertia(p);
  return 0.5 * p.m * (x.v(0) * x.v(0) + x.v(1) * x.v(1)) + 0.5 * I * x.v(2) * x.v(2) +
         p.m * p.g * x.q(1);
}

/// Housner's rocking parameters of the rectangular block (G. W. Housner, The behavior of
/// inverted pendulum structures during earthquakes, Bull. Seismol. Soc. Am. 53 (1963) 403–417):
/// rocking about a corner that does not slide, with plastic impacts (no bounce) at the new
/// corner. The angular momentum about the new corner O is conserved through the impact, with
/// `I_O = I + m R² = (4/3) m R²`, which gives `ω⁺/ω⁻ = 1 − (3/2) sin² α`. They apply to the
/// block **with friction** (enough to prevent sliding), not to this frictionless scene; slender
/// blocks follow them, squat ones bounce (Lipscombe and Pellegrino, J. Eng. Mech. 119 (1993)).
struct rocking_block_housner_parameters {
  double alpha = 0.0;  ///< slenderness `atan(a/b)`: a block tilted past α topples
  double R = 0.0;      ///< half-diagonal `√(a² + b²)` (centre to corner)
  double p = 0.0;      ///< frequency parameter `√(m g R / I_O) = √(3g / (4R))`
  double velocity_ratio = 0.0;  ///< `ω⁺/ω⁻ = 1 − (3/2) sin² α` at a corner impact
  double energy_ratio = 0.0;    ///< Housner's coefficient `r = (1 − (3/2) sin² α)²`
};

/// Housner's parameters of the block (see rocking_block_housner_parameters).
inline rocking_block_housner_parameters rocking_block_housner(
    const rocking_block_parameters& p = {}) {
  detail::check_rocking_block_parameters(p);
  rocking_block_housner_parameters h;
  h.alpha = std::atan(p.a / p.b);
  h.R = std::hypot(p.a, p.b);
  h.p = std::sqrt(3.0 * p.g / (4.0 * h.R));
  const double s = std::sin(h.alpha);
  h.velocity_ratio = 1.0 - 1.5 * s * s;
  h.energy_ratio = h.velocity_ratio * h.velocity_ratio;
  return h;
}

}  // namespace nsts::scenes
