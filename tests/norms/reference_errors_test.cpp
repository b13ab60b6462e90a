// measure_against_reference: the errors of a run against a reference trajectory on the run's
// grid, checked against values worked out by hand, and its input checks.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/core/types.hpp"
#include "nsts/norms/reference_errors.hpp"

namespace {

using point2 = nsts::vector<2>;

struct case_data {
  std::vector<double> t{0.0, 0.5, 1.0};
  std::vector<point2> q{point2(1.0, 2.0), point2(1.0, 2.0), point2(1.0, 2.0)};
  std::vector<point2> v{point2(0.0, 0.0), point2(0.0, 0.0), point2(0.0, 0.0)};
  std::vector<double> t_ref{0.0, 0.25, 0.5, 0.75, 1.0};
  std::vector<point2> q_ref = std::vector<point2>(5, point2(1.0, 2.5));
  std::vector<point2> v_ref = std::vector<point2>(5, point2(0.0, 1.0));
};

// Constant errors 0.5 (q, second coordinate) and 1 (v): the grid L1 norm (21) is
// h Σ_{i=0}^{N} |e_i| = 0.5 · 3 · e, and the graphs are parallel segments e apart.
TEST(ReferenceErrors, ConstantOffsetsGiveTheirNorms) {
  const case_data c;
  const auto e = nsts::measure_against_reference(c.t, c.q, c.v, c.t_ref, c.q_ref, c.v_ref);
  EXPECT_DOUBLE_EQ(e.q_L1, 0.75);
  EXPECT_DOUBLE_EQ(e.v_L1, 1.5);
  EXPECT_NEAR(e.q_hausdorff, 0.5, 1e-12);
  EXPECT_NEAR(e.v_hausdorff, 1.0, 1e-12);
}

// A jump one grid step late: the reference's v rises from 0 to 1 between t = 0.25 and 0.5, the
// run's between 0.5 and 0.75. The values differ by 1 at t = 0.5 (L1 = 0.25 · 1); the graphs are
// ramps of slope 4 a quarter apart in time, which a move of 0.2 in time and 0.2 in value joins
// (4 · 0.2 + 0.2 = 1): the Hausdorff distance is 0.2, at most the shift, far below the value
// error.
TEST(ReferenceErrors, AJumpShiftedInTimeCountsByTheShift) {
  const std::vector<double> t{0.0, 0.25, 0.5, 0.75, 1.0};
  const std::vector<point2> q(5, point2(0.0, 0.0));
  std::vector<point2> v_run, v_ref;
  for (const double s : t) {
    v_ref.emplace_back(s >= 0.5 ? 1.0 : 0.0, 0.0);
    v_run.emplace_back(s >= 0.75 ? 1.0 : 0.0, 0.0);
  }
  const auto e = nsts::measure_against_reference(t, q, v_run, t, q, v_ref);
  EXPECT_DOUBLE_EQ(e.q_L1, 0.0);
  EXPECT_DOUBLE_EQ(e.v_L1, 0.25);
  EXPECT_NEAR(e.v_hausdorff, 0.2, 1e-12);
}

template <class F>
std::string message_of(F f) {
  try {
    f();
  } catch (const nsts::invalid_argument& ex) {
    return ex.what();
  }
  return "no exception";
}

TEST(ReferenceErrors, BadInputNamesTheParameter) {
  const case_data c;
  const auto measure = [](const case_data& d) {
    return nsts::measure_against_reference(d.t, d.q, d.v, d.t_ref, d.q_ref, d.v_ref);
  };
  case_data off = c;
  off.t[1] = 0.3;
  EXPECT_NE(message_of([&] { measure(off); }).find("t[1] = 0.2999"), std::string::npos);
  EXPECT_NE(message_of([&] { measure(off); }).find("nearest t_ref[1] = 0.25"), std::string::npos);
  case_data not_finite = c;
  not_finite.v_ref[2](1) = std::nan("");
  EXPECT_NE(message_of([&] { measure(not_finite); }).find("v_ref[2](1) = nan"), std::string::npos);
  case_data sizes = c;
  sizes.v.pop_back();
  EXPECT_NE(message_of([&] { measure(sizes); }).find("v"), std::string::npos);
  case_data one = c;
  one.t = {0.0};
  one.q.resize(1);
  one.v.resize(1);
  EXPECT_NE(message_of([&] { measure(one); }).find("t.size()"), std::string::npos);
  case_data no_reference = c;
  no_reference.t_ref.clear();
  no_reference.q_ref.clear();
  no_reference.v_ref.clear();
  EXPECT_NE(message_of([&] { measure(no_reference); }).find("t_ref.size() = 0"),
            std::string::npos);
  case_data decreasing = c;
  decreasing.t = {0.0, 1.0, 0.5};
  EXPECT_NE(message_of([&] { measure(decreasing); }).find("t[2]"), std::string::npos);
}

}  // namespace
