#pragma once
// Shared sweep of the order tests: run a stepper over a range of h on a scene with an exact
// solution and measure the grid errors of the paper's (20), (21) with nsts's public norms.

#include <cmath>
#include <vector>
#include <nsts/nsts.hpp>

namespace convergence {

/// Errors of one run against the exact solution.
struct run_errors : nsts::solution_errors {
  double h = 0.0;
  nsts::integrate_result result;
};

/// h = 2^-k for k = first … last.
inline std::vector<double> dyadic_steps(int first, int last) {
  std::vector<double> hs;
  for (int k = first; k <= last; ++k) hs.push_back(std::ldexp(1.0, -k));
  return hs;
}

/// Integrates `x0` to `T` with constant `h` and measures q (L1, uniform, Hausdorff of the
/// filled-in graphs, exact graph sampled at h/8) and v = v(t⁺) (L1, uniform) against `exact`.
template <class Stepper, class Exact>
run_errors measure(Stepper& stepper, nsts::state<1> x, const Exact& exact, double T, double h) {
  run_errors e;
  e.h = h;
  nsts::trajectory<1> traj;
  e.result = nsts::integrate_const(stepper, x, T, h, traj);
  static_cast<nsts::solution_errors&>(e) =
      nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, h / 8);
  return e;
}

/// Least-squares slope of `field` over the sweep.
template <class Field>
double slope(const std::vector<run_errors>& runs, Field field) {
  std::vector<double> hs, es;
  for (const auto& r : runs) {
    hs.push_back(r.h);
    es.push_back(field(r));
  }
  return nsts::fit_order(hs, es).order;
}

}  // namespace convergence
