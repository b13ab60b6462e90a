#pragma once
/// @file
/// The RK–Moreau hybrid of Algorithm 1 as one template over its stage kind, and the two stage
/// kinds. `rk_moreau` (fully implicit stages, rk_moreau.hpp) and
/// `half_explicit_rk_moreau` (half-explicit stages, half_explicit_rk_moreau.hpp) are its two
/// aliases; the scheme, its parameters, failures and heap use are documented with them.

#include <type_traits>
#include <utility>
#include <nsts/integrators/rk_event_stepper.hpp>
#include <nsts/integrators/rk_moreau_parameters.hpp>
#include <nsts/integrators/detail/rk_stages.hpp>
#include <nsts/integrators/tableaux.hpp>
#include <nsts/integrators/default_backend.hpp>

namespace nsts {
namespace detail {

/// `T::is_explicit`, or true when T lacks it (check_tableau reports that).
template <class T>
constexpr bool tableau_is_explicit() {
  if constexpr (has_tableau_is_explicit<T>::value) {
    return T::is_explicit;
  } else {
    return true;
  }
}

/// Stands in for the stage solver of a type that is not a tableau, so that the one
/// static_assert of check_tableau is the only error (nothing else is instantiated with it).
struct no_stages {
  static constexpr bool needs_start_acceleration = false;
  void reset() noexcept {}
  template <class... A>
  void reserve(A&&...) {}
  template <class... A>
  step_status integrate(A&&...) {
    return step_status::success;
  }
};

}  // namespace detail

/// Stage kind of rk_moreau: the s stages solved together (Newton on the stage accelerations
/// and multipliers; detail::rk_implicit_stages), for any tableau — the collocation methods
/// (Radau IIA, Lobatto IIIA) are the intended ones.
template <class Tableau>
struct implicit_rk_stages {
  static_assert(detail::check_tableau<Tableau>());
  using tableau_type = Tableau;
  template <class Model, class Backend>
  using solver = std::conditional_t<is_tableau_v<Tableau>,
                                    detail::rk_implicit_stages<Model, Backend, Tableau>,
                                    detail::no_stages>;
};

/// Stage kind of half_explicit_rk_moreau: the stages one after the other, each with its
/// acceleration-level problem on the closed contacts (detail::rk_explicit_stages), for an
/// explicit tableau (A strictly lower triangular).
template <class Tableau>
struct half_explicit_rk_stages {
  static_assert(detail::check_tableau<Tableau>());
  static_assert(detail::tableau_is_explicit<Tableau>(),
                "half_explicit_rk_moreau needs an explicit tableau (A strictly lower triangular)");
  using tableau_type = Tableau;
  template <class Model, class Backend>
  using solver = std::conditional_t<is_tableau_v<Tableau> && detail::tableau_is_explicit<Tableau>(),
                                    detail::rk_explicit_stages<Model, Backend, Tableau>,
                                    detail::no_stages>;
};

/// The RK–Moreau hybrid over a stage kind (`implicit_rk_stages<Tableau>` or
/// `half_explicit_rk_stages<Tableau>`): the event handling of Algorithm 1 (critical windows,
/// closing rule, detachment; rk_event_stepper, instantiated once per model and backend)
/// with the stage kind's RK step on the smooth phases. Use it through its aliases rk_moreau
/// and half_explicit_rk_moreau.
template <class Model, class Stages, class Backend = default_lcp_backend_t<Model>>
class rk_moreau_hybrid final : public rk_event_stepper<Model, Backend> {
  using base = rk_event_stepper<Model, Backend>;
  using stages_type = typename Stages::template solver<Model, Backend>;

 public:
  using stages_kind = Stages;
  using tableau_type = typename Stages::tableau_type;

  /// Validates `p` (nsts::invalid_argument naming the parameter).
  explicit rk_moreau_hybrid(Model model, const rk_moreau_parameters& p = {}, Backend backend = {})
      : base(std::move(model), p, std::move(backend), order(),
             stages_type::needs_start_acceleration) {
    if constexpr (!base::ops_type::fixed_sizes) {
      stages_.reserve(this->model().dofs(), this->model().contacts());
    }
  }

  /// Forgets what the stepper carries from one step to the next (contact set, multipliers,
  /// impulses, last window, cached accelerations and iteration matrix): the next step is the
  /// one a new stepper would take, bit for bit. For a new run from another state.
  void reset() {
    base::reset();
    stages_.reset();
  }

 private:
  static constexpr int order() {
    if constexpr (is_tableau_v<tableau_type>) {
      return tableau_type::order;
    } else {
      return 1;
    }
  }

  step_status integrate_stages(const typename base::ops_type& ops, const rk_moreau_parameters& p,
                               const typename base::state_type& x,
                               const typename base::index_list& idx,
                               const typename base::contact_mask& key, double tau,
                               const typename base::acceleration_type* start,
                               detail::rk_step_output<typename base::ops_type>& out,
                               work_counters& w) override {
    return stages_.integrate(ops, p, x, idx, key, tau, start, out, w);
  }

  stages_type stages_;
};

}  // namespace nsts
