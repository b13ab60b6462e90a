// Unit tests of model/newton_impact_law.hpp: ρ ∈ [0, 1] per contact, each bad coefficient
// named "rho[i]" with its value.

#include "nsts/model/newton_impact_law.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "model_test_support.hpp"
#include "nsts/model/concepts.hpp"

namespace {

using nsts_test::nan;
using nsts_test::throws_with;

TEST(NewtonImpactLaw, StoresCoefficients) {
  const nsts::newton_impact_law<3> law(Eigen::Vector3d(0.0, 0.5, 1.0));
  static_assert(nsts::newton_impact_law<3>::contacts == 3);
  static_assert(nsts::detail::has_restitution<nsts::newton_impact_law<3>>::value);
  EXPECT_EQ(law.count(), 3);
  EXPECT_EQ(law.restitution(), Eigen::Vector3d(0.0, 0.5, 1.0));
}

TEST(NewtonImpactLaw, SameCoefficientOnEveryContact) {
  const nsts::newton_impact_law<nsts::dynamic> law(4, 0.25);
  EXPECT_EQ(law.count(), 4);
  EXPECT_EQ(law.restitution(), Eigen::VectorXd::Constant(4, 0.25));
  const nsts::newton_impact_law<1> one(1, 1.0);
  EXPECT_EQ(one.restitution()(0), 1.0);
}

TEST(NewtonImpactLaw, BoundsAreInclusive) {
  EXPECT_NO_THROW(nsts::newton_impact_law<2>(Eigen::Vector2d(0.0, 1.0)));
}

TEST(NewtonImpactLaw, RejectsOutOfRangeNamingTheContact) {
  EXPECT_TRUE(throws_with([] { nsts::newton_impact_law<2> l(Eigen::Vector2d(0.5, 1.5)); },
                          {"rho[1] = 1.5: must lie in [0, 1]"}));
  EXPECT_TRUE(throws_with([] { nsts::newton_impact_law<2> l(Eigen::Vector2d(-0.25, 0.5)); },
                          {"rho[0] = -0.25: must lie in [0, 1]"}));
  EXPECT_TRUE(throws_with([] { nsts::newton_impact_law<2> l(Eigen::Vector2d(1.0, 1.0 + 1e-15)); },
                          {"rho[1] = 1.0"}));
  EXPECT_TRUE(throws_with([&] { nsts::newton_impact_law<2> l(Eigen::Vector2d(0.5, nan)); },
                          {"rho[1] = ", "nan", "[0, 1]"}));
  EXPECT_TRUE(throws_with([] { nsts::newton_impact_law<nsts::dynamic> l(3, 2.0); },
                          {"rho[0] = 2: must lie in [0, 1]"}));
}

// Regression test of a fixed bug: newton_impact_law<M>(count, rho) with a fixed M and
// count != M builds vector_type::Constant(count, rho) before any size check: an Eigen
// assertion aborts in Debug, and in Release the law silently has M contacts (count() == 2
// below). Expected: nsts::invalid_argument "rho has size 3, expected 2".
TEST(NewtonImpactLaw, CountConstructorChecksFixedSize) {
  EXPECT_TRUE(
      throws_with([] { nsts::newton_impact_law<2> l(3, 0.5); }, {"rho has size 3, expected 2"}));
}

}  // namespace
