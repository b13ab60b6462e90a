#pragma once
/// @file
/// The model: inertia × force × constraints × impact law, composed at compile time.

#include <utility>
#include <nsts/core/errors.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/newton_impact_law.hpp>

namespace nsts {

/// A mechanical system with unilateral constraints (Acary 2012, (1)–(3), (8)):
///
///     q̇ = v,   M(q) v̇ = force(t, q, v) + G(q) λ,   0 ≤ g(q) ⊥ λ ≥ 0,
///     U⁺ = −ρ U⁻ at impacts (Newton),  G = ∇g, U = Gᵀ v.
///
/// @tparam Inertia models the Inertia concept (constant_inertia, diagonal_inertia,
///   configuration_inertia). @tparam Force models the Force concept (no_force, constant_force,
///   linear_force, user_force). @tparam Constraints models the Constraints concept
///   (linear_constraints, user_constraints). @tparam ImpactLaw newton_impact_law.
/// The sizes must agree at compile time; the construction checks every run-time size known
/// without evaluating a user callable (nsts::invalid_argument naming it and both sizes), and
/// the policies check the sizes their callables return, for run-time sizes
/// (model/README.md, "Checking a model").
/// `is_lti` (constant mass, linear force, linear constraints) selects the stepper's fast path.
template <class Inertia, class Force, class Constraints,
          class ImpactLaw = newton_impact_law<Constraints::contacts>>
class mechanical_system {
  static_assert(detail::check_inertia<Inertia>());
  static_assert(detail::check_force<Force>());
  static_assert(detail::check_constraints<Constraints>());
  static_assert(detail::check_impact_law<ImpactLaw>());

 public:
  using inertia_type = Inertia;
  using force_type = Force;
  using constraints_type = Constraints;
  using impact_law_type = ImpactLaw;
  static constexpr int dofs_at_compile_time = Inertia::size;
  static constexpr int contacts_at_compile_time = Constraints::contacts;
  static constexpr bool is_lti = Inertia::is_constant && Force::is_linear &&
                                 Constraints::is_linear;
  using vector_type = vector<dofs_at_compile_time>;
  using contact_vector = vector<contacts_at_compile_time>;

  static_assert(Force::size == Inertia::size, "Force::size must equal Inertia::size");
  static_assert(Constraints::size == Inertia::size,
                "Constraints::size must equal Inertia::size");
  static_assert(ImpactLaw::contacts == Constraints::contacts,
                "ImpactLaw::contacts must equal Constraints::contacts");

  mechanical_system(Inertia inertia, Force force, Constraints constraints, ImpactLaw law)
      : inertia_(std::move(inertia)),
        force_(std::move(force)),
        constraints_(std::move(constraints)),
        law_(std::move(law)) {
    // Every size that is known without evaluating a user callable (the sizes a callable
    // returns are checked where it returns: user_constraints, user_force,
    // configuration_inertia). First each policy against its own compile-time size (a
    // user-written policy may report a run-time size that contradicts it)...
    if constexpr (Inertia::size != dynamic) {
      detail::require_size("inertia (dofs)", inertia_.dofs(), Inertia::size);
    }
    if constexpr (Constraints::contacts != dynamic) {
      detail::require_size("constraints (contacts)", constraints_.count(), Constraints::contacts);
    }
    // ... then against each other: the impact law's coefficients, the constant Jacobian H and
    // the linear force's f, C and K must match the contacts and the inertia's dofs.
    detail::require_size("impact law (contacts)", law_.restitution().size(),
                         constraints_.count());
    if constexpr (Constraints::is_linear) {
      detail::require_size("constraint Jacobian (rows)", constraints_.jacobian().rows(), dofs());
      detail::require_size("constraint Jacobian (columns)", constraints_.jacobian().cols(),
                           contacts());
    }
    if constexpr (Force::is_linear) {
      if constexpr (detail::force_load_is_constant<Force>()) {
        // (a constant load is stored, not computed: reading it evaluates nothing)
        detail::require_size("force f (size)", force_.load(0.0).size(), dofs());
      }
      if constexpr (detail::force_has_damping<Force>()) {
        detail::require_size("C (rows)", force_.damping().rows(), dofs());
        detail::require_size("C (columns)", force_.damping().cols(), dofs());
      }
      if constexpr (detail::force_has_stiffness<Force>()) {
        detail::require_size("K (rows)", force_.stiffness().rows(), dofs());
        detail::require_size("K (columns)", force_.stiffness().cols(), dofs());
      }
    }
  }

  const Inertia& inertia() const noexcept { return inertia_; }
  const Force& force() const noexcept { return force_; }
  const Constraints& constraints() const noexcept { return constraints_; }
  const ImpactLaw& impact_law() const noexcept { return law_; }
  Eigen::Index dofs() const noexcept { return inertia_.dofs(); }
  Eigen::Index contacts() const noexcept { return constraints_.count(); }

  /// Mechanical energy `½ vᵀ M(q) v + V(q)`, when the force has a potential `V`.
  template <class F = Force, class = std::enable_if_t<detail::has_potential<F>::value>>
  double energy(const vector_type& q, const vector_type& v) const {
    return 0.5 * v.dot(inertia_.mass(q) * v) + force_.potential(q);
  }

 private:
  Inertia inertia_;
  Force force_;
  Constraints constraints_;
  ImpactLaw law_;
};

/// Deduces the policies: `make_system(inertia, force, constraints, impact_law)`.
template <class I, class F, class C, class L>
mechanical_system<I, F, C, L> make_system(I inertia, F force, C constraints, L law) {
  return mechanical_system<I, F, C, L>(std::move(inertia), std::move(force),
                                       std::move(constraints), std::move(law));
}

}  // namespace nsts
