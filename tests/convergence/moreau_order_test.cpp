// Empirical order of Moreau–Jean (16), (18) on the academic examples (the paper's Fig. 2):
// order ≈ 1 in the L1 and Hausdorff norms of q and the L1 norm of v, for θ ∈ {1/2, 1} and
// γ ∈ {1/2, 1}, fitted over h = 2^-4 … 2^-14 (eleven halvings' worth of points, T = 5); no
// convergence of v in the uniform norm.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <tuple>

#include "convergence_support.hpp"

namespace {

enum class scene { ball, oscillator, loaded_oscillator };

const char* name(scene s) {
  switch (s) {
    case scene::ball: return "ball";
    case scene::oscillator: return "oscillator";
    case scene::loaded_oscillator: return "loaded_oscillator";
  }
  return "?";
}

// How GoogleTest prints the parameter in test names and failures.
void PrintTo(scene s, std::ostream* os) { *os << name(s); }

constexpr double T = 5.0;

std::vector<convergence::run_errors> sweep(scene s, double theta, double gamma) {
  const nsts::moreau_jean_parameters p{theta, gamma};
  std::vector<convergence::run_errors> runs;
  for (double h : convergence::dyadic_steps(4, 14)) {
    if (s == scene::ball) {
      const nsts::scenes::bouncing_ball_parameters bp;
      nsts::moreau_jean<nsts::scenes::bouncing_ball_model> mj(nsts::scenes::make_bouncing_ball(bp),
                                                            p);
      runs.push_back(convergence::measure(mj, nsts::scenes::bouncing_ball_initial_state(bp),
                                          nsts::scenes::bouncing_ball_exact(bp, T), T, h));
    } else {
      nsts::scenes::linear_oscillator_parameters op;
      if (s == scene::loaded_oscillator) op.f = -1.0;
      nsts::moreau_jean<nsts::scenes::linear_oscillator_model> mj(
          nsts::scenes::make_linear_oscillator(op), p);
      runs.push_back(convergence::measure(mj, nsts::scenes::linear_oscillator_initial_state(op),
                                          nsts::scenes::linear_oscillator_exact(op, T), T, h));
    }
    EXPECT_TRUE(runs.back().result.ok()) << nsts::to_string(runs.back().result.status);
  }
  return runs;
}

class MoreauOrder : public ::testing::TestWithParam<std::tuple<scene, double, double>> {};

TEST_P(MoreauOrder, FirstOrderInL1AndHausdorffNoneInUniformV) {
  const auto [s, theta, gamma] = GetParam();
  const auto runs = sweep(s, theta, gamma);
  const double o_q1 = convergence::slope(runs, [](const auto& r) { return r.q_L1; });
  const double o_qh = convergence::slope(runs, [](const auto& r) { return r.q_hausdorff; });
  const double o_v1 = convergence::slope(runs, [](const auto& r) { return r.v_L1; });
  const double o_vinf = convergence::slope(runs, [](const auto& r) { return r.v_uniform; });
  std::printf("%-18s theta=%.2g gamma=%.2g  order q_L1 %.3f  q_H %.3f  v_L1 %.3f  v_inf %.3f\n",
              name(s), theta, gamma, o_q1, o_qh, o_v1, o_vinf);
  for (const auto& r : runs) {
    std::printf("   h=2^%-3d q_L1 %.3e q_H %.3e v_L1 %.3e v_inf %.3e\n",
                static_cast<int>(std::lround(std::log2(r.h))), r.q_L1, r.q_hausdorff, r.v_L1,
                r.v_uniform);
  }
  EXPECT_GE(o_q1, 0.8);
  EXPECT_LE(o_q1, 1.25);
  EXPECT_GE(o_qh, 0.8);
  EXPECT_LE(o_qh, 1.25);
  EXPECT_GE(o_v1, 0.8);
  EXPECT_LE(o_v1, 1.25);
  // The uniform norm of v does not converge: an O(1) error at a grid point next to an impact
  // (a jump of the exact v that the scheme makes one step early or late). Whether a given h
  // hits it depends on where the impact falls in its step, so some h escape it (the
  // oscillator at h = 2^-10, θ = 1/2, γ = 1 has a small uniform error), but the error does
  // not shrink: the slope stays below 0.2 and the finest steps still see an O(1) error.
  EXPECT_LT(o_vinf, 0.2);
  double finest_max = 0.0;
  for (const auto& r : runs) {
    if (r.h <= std::ldexp(1.0, -10)) finest_max = std::max(finest_max, r.v_uniform);
  }
  EXPECT_GT(finest_max, 0.5);
}

INSTANTIATE_TEST_SUITE_P(
    AcademicExamples, MoreauOrder,
    ::testing::Combine(::testing::Values(scene::ball, scene::oscillator, scene::loaded_oscillator),
                       ::testing::Values(0.5, 1.0), ::testing::Values(0.5, 1.0)),
    [](const auto& param_info) {
      const auto& prm = param_info.param;
      return std::string(name(std::get<0>(prm))) + "_theta" +
             (std::get<1>(prm) == 0.5 ? "half" : "one") + "_gamma" +
             (std::get<2>(prm) == 0.5 ? "half" : "one");
    });

}  // namespace
