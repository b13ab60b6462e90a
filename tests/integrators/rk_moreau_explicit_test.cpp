// The typed RK–Moreau tests (rk_moreau_methods.hpp) instantiated for the half-explicit RK–Moreau
// (Euler, Heun, Kutta 3, RK4, Dormand–Prince 5).

#include "rk_moreau_methods.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(Explicit, RkMoreauMethod, explicit_methods, method_names);
}  // namespace
