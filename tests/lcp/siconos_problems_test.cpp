// enumerative_lcp on the Siconos numerics LCP collection, read at run time from
// NSTS_SHARED_LCP_DIR (the shared directory beside the clone; skipped when it is absent).
// File format (the collection's .lcp files): n, the n×n matrix row by row, then q.
//
// Known properties (the collection's README, and checked by hand where stated below): the
// P-matrices (ortiz, exp_murty, exp_murty2) and SPD matrices (deudeu, trivial) have a unique
// solution, compared here with its value; CPS_1, CPS_5, inf_sol_perturbed have infinitely many
// solutions, CPS_3 has 3; Pang_isolated_sol_perturbed has none. Every answer is checked with
// the shared residual and coefficient by coefficient, never by the backend's flag alone.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "lcp_test_support.hpp"
#include "nsts/lcp/enumerative_lcp.hpp"

#ifndef NSTS_SHARED_LCP_DIR
#error "NSTS_SHARED_LCP_DIR must be defined (tests/lcp/CMakeLists.txt)"
#endif

namespace {

using nsts::lcp_status;
namespace fs = std::filesystem;

struct lcp_problem {
  Eigen::MatrixXd W;
  Eigen::VectorXd q;
};

fs::path shared_dir() { return fs::path(NSTS_SHARED_LCP_DIR); }

// Reads "n, W row-major, q"; a test failure (and an empty problem) on malformed input.
lcp_problem read_lcp(const fs::path& file) {
  lcp_problem p;
  std::ifstream in(file);
  if (!in) {
    ADD_FAILURE() << "cannot open " << file;
    return p;
  }
  long n = 0;
  if (!(in >> n) || n <= 0) {
    ADD_FAILURE() << file << ": bad dimension";
    return p;
  }
  p.W.resize(n, n);
  p.q.resize(n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      if (!(in >> p.W(i, j))) ADD_FAILURE() << file << ": short matrix";
  for (long i = 0; i < n; ++i)
    if (!(in >> p.q(i))) ADD_FAILURE() << file << ": short q";
  double extra = 0.0;
  if (in >> extra) ADD_FAILURE() << file << ": trailing data";
  return p;
}

enum class expect { solved, no_solution, too_large };

struct siconos_case {
  const char* name;  // file siconos_<name>.lcp
  long n;
  expect outcome;
  std::vector<double> unique_solution;  // empty unless the solution is unique and known
};

std::ostream& operator<<(std::ostream& os, const siconos_case& c) { return os << c.name; }

const std::vector<siconos_case>& cases() {
  static const std::vector<siconos_case> all = {
      // P-matrices: unique solutions, verified by hand.
      // ortiz: w = (0, 2/3, 0, 4/3).
      {"ortiz", 4, expect::solved, {2.0 / 3.0, 0.0, 1.0 / 3.0, 0.0}},
      // exp_murty (Murty's exponential example, q = −1): z = e₆, w = (1, 1, 1, 1, 1, 0).
      {"exp_murty", 6, expect::solved, {0, 0, 0, 0, 0, 1}},
      // exp_murty2: z = 64 e₆, w = (2, 4, 8, 16, 32, 0).
      {"exp_murty2", 6, expect::solved, {0, 0, 0, 0, 0, 64}},
      // SPD: deudeu [[2, 1], [1, 2]] z = (5, 6); trivial diag(1..9) z = 1.
      {"deudeu", 2, expect::solved, {4.0 / 3.0, 7.0 / 3.0}},
      {"trivial",
       9,
       expect::solved,
       {1.0, 1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 5, 1.0 / 6, 1.0 / 7, 1.0 / 8, 1.0 / 9}},
      // Solutions exist (not unique, or no matrix class guarantees them).
      {"CPS_1", 2, expect::solved, {}},
      {"CPS_2", 3, expect::solved, {}},
      {"CPS_3", 4, expect::solved, {}},
      {"CPS_4", 4, expect::solved, {}},
      {"CPS_4bis", 4, expect::solved, {}},
      {"CPS_5", 2, expect::solved, {}},
      {"Pang_isolated_sol", 3, expect::solved, {}},
      {"inf_sol_perturbed", 3, expect::solved, {}},
      {"enum_fails", 9, expect::solved, {}},
      // No solution: w₁ = z₀ − 1 ≥ 0 and w₂ = 1 − z₀ ≥ 0 force z₀ = 1, and then
      // w₀ = −z₁ − z₂ − 1e-4 < 0 for every z ≥ 0.
      {"Pang_isolated_sol_perturbed", 3, expect::no_solution, {}},
      // Beyond max_enumerated = 20.
      {"mmc", 26, expect::too_large, {}},
      {"tobenna", 40, expect::too_large, {}},
  };
  return all;
}

fs::path file_of(const siconos_case& c) {
  return shared_dir() / (std::string("siconos_") + c.name + ".lcp");
}

class SiconosLcp : public ::testing::TestWithParam<siconos_case> {
 protected:
  void SetUp() override {
    if (!fs::is_directory(shared_dir())) {
      GTEST_SKIP() << "shared LCP collection not found at " << shared_dir();
    }
  }
};

TEST_P(SiconosLcp, EnumerativeBackend) {
  const siconos_case& c = GetParam();
  const fs::path file = file_of(c);
  ASSERT_TRUE(fs::exists(file)) << file;
  const lcp_problem p = read_lcp(file);
  ASSERT_EQ(p.q.size(), c.n);
  ASSERT_TRUE(p.W.allFinite() && p.q.allFinite());

  const nsts::enumerative_lcp<> lcp;
  Eigen::VectorXd z;
  const nsts::lcp_report r = lcp.solve(p.W, p.q, z);
  switch (c.outcome) {
    case expect::solved: {
      ASSERT_EQ(r.status, lcp_status::solved) << nsts::to_string(r.status);
      EXPECT_TRUE(nsts::lcp_residual(p.W, p.q, z).within(1e-10));
      EXPECT_TRUE(nsts_test::solves_lcp(p.W, p.q, z));
      if (!c.unique_solution.empty()) {
        ASSERT_EQ(static_cast<long>(c.unique_solution.size()), c.n);
        for (long i = 0; i < c.n; ++i) {
          EXPECT_NEAR(z(i), c.unique_solution[static_cast<std::size_t>(i)], 1e-12) << i;
        }
      }
      break;
    }
    case expect::no_solution: {
      EXPECT_FALSE(r.ok());
      EXPECT_EQ(r.status, lcp_status::no_solution);
      ASSERT_EQ(z.size(), c.n);
      EXPECT_TRUE(z.allFinite()) << z.transpose();
      EXPECT_TRUE(std::isfinite(r.residual));
      EXPECT_GT(nsts::lcp_residual(p.W, p.q, z).scaled, lcp.tolerance);
      break;
    }
    case expect::too_large: {
      EXPECT_EQ(r.status, lcp_status::not_applicable);
      EXPECT_TRUE(z.allFinite());
      break;
    }
  }
}

// A warm start from the enumeration's own answer solves the problem again; at once (one basis)
// when the solution is unique (P-matrix: every principal submatrix is nonsingular). With a
// singular W the support {z > 0} of a degenerate solution may not determine it
// (Pang_isolated_sol: z = (1, 0, 0) but W₀₀ = 0), so no count is asserted there.
TEST_P(SiconosLcp, WarmStartFromTheSolution) {
  const siconos_case& c = GetParam();
  if (c.outcome != expect::solved) GTEST_SKIP() << "no solution to restart from";
  const lcp_problem p = read_lcp(file_of(c));
  const nsts::enumerative_lcp<> lcp;
  Eigen::VectorXd z;
  ASSERT_TRUE(lcp.solve(p.W, p.q, z).ok());
  Eigen::VectorXd z2 = z;
  const auto r2 = lcp.solve(p.W, p.q, z2);
  ASSERT_TRUE(r2.ok());
  if (!c.unique_solution.empty()) {
    EXPECT_EQ(r2.iterations, 1);
  }
  EXPECT_TRUE(nsts_test::solves_lcp(p.W, p.q, z2));
}

INSTANTIATE_TEST_SUITE_P(Collection, SiconosLcp, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<siconos_case>& param_info) {
                           return std::string(param_info.param.name);
                         });

// Every problem of the collection has an entry above (a new file is not silently ignored).
TEST(SiconosLcpCollection, EveryFileIsCovered) {
  if (!fs::is_directory(shared_dir())) {
    GTEST_SKIP() << "shared LCP collection not found at " << shared_dir();
  }
  std::set<std::string> known;
  for (const auto& c : cases()) known.insert(std::string("siconos_") + c.name + ".lcp");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(shared_dir())) {
    if (entry.path().extension() != ".lcp") continue;
    ++files;
    EXPECT_TRUE(known.count(entry.path().filename().string()) == 1)
        << entry.path() << " has no expectation in siconos_problems_test.cpp";
  }
  EXPECT_EQ(files, static_cast<int>(cases().size()));
}

}  // namespace
