// The typed RK–Moreau tests (rk_moreau_methods.hpp) instantiated for the fully implicit RK–Moreau
// (Radau IIA, Lobatto IIIA).

#include "rk_moreau_methods.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(Implicit, RkMoreauMethod, implicit_methods, method_names);
}  // namespace
