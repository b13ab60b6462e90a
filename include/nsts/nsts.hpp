#pragma once
/// @file
/// Umbrella header: everything nsts provides without optional dependencies.

#include <nsts/version.hpp>

#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>

#include <nsts/model/check_model.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/constraints/linear_constraints.hpp>
#include <nsts/model/constraints/user_constraints.hpp>
#include <nsts/model/force/linear_force.hpp>
#include <nsts/model/force/no_force.hpp>
#include <nsts/model/force/user_force.hpp>
#include <nsts/model/inertia/configuration_inertia.hpp>
#include <nsts/model/inertia/constant_inertia.hpp>
#include <nsts/model/inertia/diagonal_inertia.hpp>
#include <nsts/model/mechanical_system.hpp>
#include <nsts/model/newton_impact_law.hpp>

#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lcp_backend.hpp>
#include <nsts/lcp/lcp_file.hpp>
#include <nsts/lcp/lcp_problem.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/newton_lcp.hpp>
#include <nsts/lcp/pgs_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>
#include <nsts/lcp/sparse_delassus.hpp>
#include <nsts/lcp/sparse_pgs_lcp.hpp>

#include <nsts/integrators/adaptive_moreau.hpp>
#include <nsts/integrators/default_backend.hpp>
#include <nsts/integrators/half_explicit_rk_moreau.hpp>
#include <nsts/integrators/moreau_jean.hpp>
#include <nsts/integrators/model_operations.hpp>
#include <nsts/integrators/moreau_jean_projected.hpp>
#include <nsts/integrators/nonsmooth_step.hpp>
#include <nsts/integrators/rk_moreau.hpp>
#include <nsts/integrators/rk_event_stepper.hpp>
#include <nsts/integrators/rk_moreau_hybrid.hpp>
#include <nsts/integrators/rk_moreau_parameters.hpp>
#include <nsts/integrators/tableaux.hpp>

#include <nsts/integrate/integrate_adaptive.hpp>
#include <nsts/integrate/integrate_const.hpp>
#include <nsts/integrate/observers.hpp>

#include <nsts/norms/grid_norms.hpp>
#include <nsts/norms/hausdorff.hpp>
#include <nsts/norms/order_fit.hpp>
#include <nsts/norms/reference_errors.hpp>
#include <nsts/norms/solution_errors.hpp>

#include <nsts/scenes/bouncing_ball.hpp>
#include <nsts/scenes/linear_oscillator.hpp>
#include <nsts/scenes/pendulum_wall.hpp>
