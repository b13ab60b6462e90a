// Must NOT compile: energy_monitor on a model whose force has no potential is rejected with
// one static_assert saying why (checked by CTest on the compiler's output).

#include <nsts/nsts.hpp>

int main() {
  const auto force = nsts::make_user_force<1>(
      [](double, const nsts::vector<1>&, const nsts::vector<1>& v) -> nsts::vector<1> {
        return -v;
      });
  const auto model = nsts::make_system(
      nsts::diagonal_inertia<1>(nsts::vector<1>(1.0)), force,
      nsts::linear_constraints<1, 1>(nsts::matrix<1, 1>(1.0), nsts::vector<1>(0.0)),
      nsts::newton_impact_law<1>(nsts::vector<1>(0.5)));
  nsts::energy_monitor<std::decay_t<decltype(model)>> energy(model);
  energy(nsts::state<1>{});
  return static_cast<int>(energy.energies().size());
}
