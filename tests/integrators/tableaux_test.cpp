// Unit tests of integrators/tableaux.hpp: every order condition (one per rooted tree,
// Σ_i b_i Φ_i(t) = 1/γ(t)) holds up to each tableau's order and one fails at order + 1; the
// row sums give c; the structural flags (explicit, stiffly accurate) match the coefficients.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <nsts/integrators/tableaux.hpp>

namespace {

// Rooted trees up to order 7, each a multiset of children (indices into the list, sorted, so
// every tree appears once), with its order and density γ(t) = |t| Π γ(children).
struct tree {
  int order;
  double density;
  std::vector<std::size_t> children;
};

void add_multisets(const std::vector<tree>& trees, int remaining, std::size_t first,
                   std::vector<std::size_t>& chosen, int order, std::vector<tree>& out) {
  if (remaining == 0) {
    double density = order;
    for (std::size_t c : chosen) density *= trees[c].density;
    out.push_back({order, density, chosen});
    return;
  }
  for (std::size_t i = first; i < trees.size(); ++i) {
    if (trees[i].order > remaining) continue;
    chosen.push_back(i);
    add_multisets(trees, remaining - trees[i].order, i, chosen, order, out);
    chosen.pop_back();
  }
}

std::vector<tree> rooted_trees(int max_order) {
  std::vector<tree> trees{{1, 1.0, {}}};
  for (int n = 2; n <= max_order; ++n) {
    std::vector<tree> fresh;
    std::vector<std::size_t> chosen;
    add_multisets(trees, n - 1, 0, chosen, n, fresh);
    trees.insert(trees.end(), fresh.begin(), fresh.end());
  }
  return trees;
}

// Elementary weights Φ(t)_i = Π_{children u} (A Φ(u))_i, and the residual of every condition.
template <class T>
std::vector<double> condition_residuals(const std::vector<tree>& trees) {
  constexpr int s = T::stages;
  std::vector<std::vector<double>> phi;
  std::vector<double> residual;
  for (const tree& t : trees) {
    std::vector<double> p(s, 1.0);
    for (std::size_t child : t.children) {
      for (int i = 0; i < s; ++i) {
        double a_phi = 0.0;
        for (int j = 0; j < s; ++j) a_phi += T::A[i][j] * phi[child][static_cast<std::size_t>(j)];
        p[static_cast<std::size_t>(i)] *= a_phi;
      }
    }
    double sum = 0.0;
    for (int i = 0; i < s; ++i) sum += T::b[i] * p[static_cast<std::size_t>(i)];
    residual.push_back(sum - 1.0 / t.density);
    phi.push_back(p);
  }
  return residual;
}

TEST(RootedTrees, CountsPerOrderAreTheKnownOnes) {
  const auto trees = rooted_trees(7);
  std::vector<int> count(8, 0);
  for (const auto& t : trees) ++count[static_cast<std::size_t>(t.order)];
  EXPECT_EQ(count[1], 1);
  EXPECT_EQ(count[2], 1);
  EXPECT_EQ(count[3], 2);
  EXPECT_EQ(count[4], 4);
  EXPECT_EQ(count[5], 9);
  EXPECT_EQ(count[6], 20);
  EXPECT_EQ(count[7], 48);
}

template <class T>
class TableauTest : public ::testing::Test {};

using all_tableaux =
    ::testing::Types<nsts::radau_iia_3, nsts::radau_iia_5, nsts::lobatto_iiia_2,
                     nsts::lobatto_iiia_4, nsts::lobatto_iiia_6, nsts::explicit_euler, nsts::heun,
                     nsts::kutta3, nsts::classical_rk4, nsts::dormand_prince_5>;
TYPED_TEST_SUITE(TableauTest, all_tableaux);

TYPED_TEST(TableauTest, OrderConditionsHoldUpToTheOrderAndFailAboveIt) {
  using T = TypeParam;
  const auto trees = rooted_trees(T::order + 1);
  const auto residual = condition_residuals<T>(trees);
  double worst_above = 0.0;
  for (std::size_t k = 0; k < trees.size(); ++k) {
    if (trees[k].order <= T::order) {
      EXPECT_LT(std::abs(residual[k]), 1e-14)
          << T::name << ": tree " << k << " of order " << trees[k].order;
    } else {
      worst_above = std::max(worst_above, std::abs(residual[k]));
    }
  }
  EXPECT_GT(worst_above, 1e-6) << T::name << " is of order > " << T::order;
}

TYPED_TEST(TableauTest, RowSumsAreTheNodesAndFlagsMatchTheCoefficients) {
  using T = TypeParam;
  bool strictly_lower = true;
  bool last_row_is_b = true;
  for (int i = 0; i < T::stages; ++i) {
    double row = 0.0;
    for (int j = 0; j < T::stages; ++j) {
      row += T::A[i][j];
      if (j >= i && T::A[i][j] != 0.0) strictly_lower = false;
    }
    EXPECT_NEAR(row, T::c[i], 1e-15) << T::name << " row " << i;
    if (std::abs(T::A[T::stages - 1][i] - T::b[i]) > 1e-15) last_row_is_b = false;
  }
  EXPECT_EQ(strictly_lower, T::is_explicit) << T::name;
  EXPECT_EQ(last_row_is_b, T::stiffly_accurate) << T::name;
  EXPECT_FALSE(std::string(T::name).empty());
}

TEST(Tableaux, CollocationNodesAreTheTextbookOnes) {
  EXPECT_NEAR(nsts::radau_iia_5::c[0], 0.1550510257216822, 1e-15);
  EXPECT_NEAR(nsts::radau_iia_5::c[1], 0.6449489742783178, 1e-15);
  EXPECT_NEAR(nsts::lobatto_iiia_6::c[1], 0.2763932022500210, 1e-15);
  EXPECT_NEAR(nsts::lobatto_iiia_6::c[2], 0.7236067977499790, 1e-15);
  static_assert(nsts::radau_iia_5::order == 5 && nsts::lobatto_iiia_6::stages == 4);
}

}  // namespace

// The Tableau concept's detection: every tableau of tableaux.hpp models it, a type missing one
// member does not (the hybrids' static_assert then names it: tests/compile_fail).
struct tableau_without_c {
  static constexpr int stages = 1;
  static constexpr int order = 1;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr double A[1][1] = {{0.0}};
  static constexpr double b[1] = {1.0};
};
static_assert(nsts::is_tableau_v<nsts::radau_iia_3> && nsts::is_tableau_v<nsts::radau_iia_5>);
static_assert(nsts::is_tableau_v<nsts::lobatto_iiia_2> && nsts::is_tableau_v<nsts::lobatto_iiia_4>);
static_assert(nsts::is_tableau_v<nsts::lobatto_iiia_6> && nsts::is_tableau_v<nsts::heun>);
static_assert(nsts::is_tableau_v<nsts::explicit_euler> && nsts::is_tableau_v<nsts::kutta3>);
static_assert(nsts::is_tableau_v<nsts::classical_rk4> &&
              nsts::is_tableau_v<nsts::dormand_prince_5>);
static_assert(!nsts::is_tableau_v<tableau_without_c> && !nsts::is_tableau_v<int>);
