#pragma once
/// @file
/// Exceptions for bad input. Numerical failure is never thrown: it is reported in step results.

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <nsts/core/compiler.hpp>

namespace nsts {

/// Thrown at the boundary of the library when an argument is invalid (h ≤ 0, θ outside [0, 1],
/// a dimension mismatch, a non-finite state, a mass matrix that is not positive definite, …).
/// The message names the parameter and the offending value.
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {

inline std::string format_value(double value) {
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

// The throwing halves of the checks below: out of line and cold (NSTS_COLD, compiler.hpp), so
// that a check on a hot path (every step checks h and the state) is a comparison and a branch,
// and the function around it stays small enough to inline (an inlined throw — string building,
// the exception object — kept Moreau–Jean's step out of line and cost a third of a 1-DOF step).

[[noreturn]] NSTS_COLD inline void throw_requirement(const char* parameter, double value,
                                                     const char* requirement) {
  throw invalid_argument(std::string(parameter) + " = " + format_value(value) + ": " +
                         requirement);
}

[[noreturn]] NSTS_COLD inline void throw_range(const char* parameter, double value, double lo,
                                               double hi) {
  throw invalid_argument(std::string(parameter) + " = " + format_value(value) + ": must lie in [" +
                         format_value(lo) + ", " + format_value(hi) + "]");
}

[[noreturn]] NSTS_COLD inline void throw_size(const char* parameter, long actual, long expected) {
  throw invalid_argument(std::string(parameter) + " has size " + std::to_string(actual) +
                         ", expected " + std::to_string(expected));
}

[[noreturn]] NSTS_COLD inline void throw_not_finite(const char* parameter, Eigen::Index i,
                                                    double value) {
  throw invalid_argument(std::string(parameter) + "[" + std::to_string(i) +
                         "] = " + format_value(value) + ": must be finite");
}

/// Throws nsts::invalid_argument "<parameter> = <value>: <requirement>" unless `ok`.
inline void require(bool ok, const char* parameter, double value, const char* requirement) {
  if (!ok) throw_requirement(parameter, value, requirement);
}

/// Throws unless `value` lies in [lo, hi] (and is not NaN).
inline void require_in_range(const char* parameter, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) throw_range(parameter, value, lo, hi);
}

/// Throws unless `value` is finite and strictly positive.
inline void require_positive(const char* parameter, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw_requirement(parameter, value, "must be finite and > 0");
  }
}

/// Throws unless a dimension matches the expected one.
inline void require_size(const char* parameter, long actual, long expected) {
  if (actual != expected) throw_size(parameter, actual, expected);
}

/// Throws unless every coefficient of `x` is finite.
template <class Derived>
void require_finite(const char* parameter, const Eigen::MatrixBase<Derived>& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double xi = x.derived().coeff(i);
    if (!std::isfinite(xi)) throw_not_finite(parameter, i, xi);
  }
}

}  // namespace detail
}  // namespace nsts
