#pragma once
/// @file
/// Empirical order of convergence: the least-squares slope of log(error) against log(h) over the
/// points above the round-off floor (norms/README.md).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "nsts/core/errors.hpp"
#include "nsts/norms/grid_norms.hpp"

namespace nsts {

/// Result of fit_order: log(error) ≈ intercept + order · log(h), natural logarithms, i.e.
/// error ≈ exp(intercept) · h^order.
struct order_fit {
  double order;        ///< least-squares slope of log(error) against log(h): the empirical order
  double intercept;    ///< least-squares intercept (log of the error constant)
  double r_squared;    ///< coefficient of determination of the fit, in [0, 1]; 1 for an exact
                       ///< power law (and when all errors used are equal)
  std::size_t points;  ///< number of (h, error) pairs used: those with error > floor
};

/// Least-squares fit of log(error) = intercept + order · log(h) over the pairs with
/// error > floor (pairs at or below the round-off floor are dropped, as are zero errors).
/// @param h step sizes, finite and > 0.
/// @param error errors at those step sizes (same size as h), finite and ≥ 0.
/// @param floor round-off floor, finite and ≥ 0 (0 keeps every positive error).
/// @throws nsts::invalid_argument naming the parameter (and index) on a size mismatch, h ≤ 0,
///         a negative or non-finite error or floor, fewer than 2 pairs above the floor, or when
///         the pairs above the floor all have the same h.
inline order_fit fit_order(const std::vector<double>& h, const std::vector<double>& error,
                           double floor = 0.0) {
  detail::require_same_size("error", error.size(), h.size());
  detail::require(std::isfinite(floor) && floor >= 0.0, "floor", floor, "must be finite and >= 0");
  std::vector<double> log_h;
  std::vector<double> log_e;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(std::isfinite(h[i]) && h[i] > 0.0)) {
      detail::reject(detail::indexed_name("h", i), h[i], "must be finite and > 0");
    }
    if (!(std::isfinite(error[i]) && error[i] >= 0.0)) {
      detail::reject(detail::indexed_name("error", i), error[i], "must be finite and >= 0");
    }
    if (error[i] > floor) {
      log_h.push_back(std::log(h[i]));
      log_e.push_back(std::log(error[i]));
    }
  }
  const std::size_t n = log_h.size();
  if (n < 2) {
    throw invalid_argument(
        "error: only " + std::to_string(n) + " of " + std::to_string(error.size()) +
        " values lie above floor = " + detail::format_value(floor) + ", the fit needs at least 2");
  }

  // Centred sums: the slope of an exact power law comes out to rounding.
  double mean_x = 0.0;
  double mean_y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_x += log_h[i];
    mean_y += log_e[i];
  }
  mean_x /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double sxx = 0.0;
  double sxy = 0.0;
  double syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = log_h[i] - mean_x;
    const double dy = log_e[i] - mean_y;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0.0)) {
    throw invalid_argument("h: the " + std::to_string(n) +
                           " values used (error > floor) all equal " +
                           detail::format_value(std::exp(mean_x)) + ", the fit needs 2 distinct");
  }

  order_fit fit{};
  fit.order = sxy / sxx;
  fit.intercept = mean_y - fit.order * mean_x;
  double ss_res = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double residual = log_e[i] - (fit.intercept + fit.order * log_h[i]);
    ss_res += residual * residual;
  }
  fit.r_squared = syy > 0.0 ? std::max(0.0, 1.0 - ss_res / syy) : 1.0;
  fit.points = n;
  return fit;
}

}  // namespace nsts
