#pragma once
/// @file
/// The half-explicit RK–Moreau hybrid (the paper's Section 5, Fig. 5): explicit RK stages for
/// the smooth phases, the multipliers of each stage from the acceleration-level problem on the
/// closed contacts; the event handling of rk_moreau.

#include <nsts/integrators/rk_moreau_hybrid.hpp>

namespace nsts {

/// Algorithm 1 with a half-explicit RK method: for i = 1 … s,
///
///     V_i = v + h Σ_{j<i} a_ij V'_j,   Q_i = q + h Σ_{j<i} a_ij V_j,
///     M(Q_i) V'_i = force(t_i, Q_i, V_i) + G_I(Q_i) λ_i,   G_Iᵀ V'_i + (d/dt G_I)ᵀ V_i = 0,
///
/// (one force evaluation and one small Cholesky solve per stage; the first stage is the end
/// acceleration of the previous step, cached), then `q₁ = q + h Σ b_i V_i`,
/// `v₁ = v + h Σ b_i V'_i`. Order p of the explicit tableau (explicit_euler 1, heun 2, kutta3 3,
/// classical_rk4 4, dormand_prince_5 5). Events, windows, contact sets, tolerances, failure
/// reporting, counters and heap use: as rk_moreau.
///
/// Known behaviour: with explicit Euler the position update `q₁ = q + hv` ignores the
/// acceleration, so a ball that leaves the ground with a small speed cannot land again inside
/// the same trial step; each bounce lasts at least one step, the landing speeds settle at
/// O(h|a|) instead of decaying below the closing tolerance, and the contact never closes
/// after an accumulation. It keeps bouncing with an amplitude O(h²|a|), the mean impulse per
/// unit time equal to the resting multiplier to O(h); the error in q is still O(h).
///
/// @tparam Model a mechanical_system. @tparam Tableau an explicit tableau of tableaux.hpp
///   (A strictly lower triangular; checked at compile time). @tparam Backend an LCP backend.
template <class Model, class Tableau, class Backend = default_lcp_backend_t<Model>>
using half_explicit_rk_moreau = rk_moreau_hybrid<Model, half_explicit_rk_stages<Tableau>, Backend>;

}  // namespace nsts
