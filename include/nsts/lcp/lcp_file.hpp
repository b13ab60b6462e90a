#pragma once
/// @file
/// The LCP text format that `lcp_solve` reads: how a problem a scene produced is saved,
/// exchanged and debugged.
///
///     n
///     M(0,0) M(0,1) ... M(0,n-1)
///     ...
///     M(n-1,0) ...     M(n-1,n-1)
///     q(0) ... q(n-1)
///
/// Whitespace-separated numbers (line breaks are not significant): the dimension n, a positive
/// integer no larger than lcp_file_max_dimension; then the n×n matrix M row by row; then the n
/// entries of q. Every entry must be a finite decimal number as `std::istream >> double` reads
/// it ("1", "-2.5e-3"; not "nan", "inf", hexadecimal or a trailing comma). write_lcp writes
/// this format with 17 significant digits, so read_lcp(write_lcp(p)) == p bit for bit.

#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <nsts/core/errors.hpp>
#include <nsts/lcp/lcp_problem.hpp>

namespace nsts {

/// The largest dimension read_lcp accepts: M is read and stored dense (n² numbers, 80 GB at
/// the limit).
inline constexpr long lcp_file_max_dimension = 100000;

/// Reads one problem in the format above from `in`. `source` names the input in messages
/// (a file name). Throws nsts::invalid_argument naming the source and what is wrong: an entry
/// that is not a finite number (with its index and text), an empty input, a dimension that is
/// not an integer in [1, lcp_file_max_dimension], or a count of numbers that is not n² + n.
/// Reads the whole stream; memory is that of the numbers read.
inline lcp_problem<> read_lcp(std::istream& in, const std::string& source) {
  std::vector<double> numbers;
  std::string token;
  std::size_t index = 0;
  while (in >> token) {
    std::istringstream ts(token);
    double x = 0.0;
    ts >> x;
    if (!ts || !ts.eof() || !std::isfinite(x)) {
      throw invalid_argument(source + ": entry " + std::to_string(index) +
                             " is not a finite number: '" + token + "'");
    }
    numbers.push_back(x);
    ++index;
  }
  if (numbers.empty()) throw invalid_argument(source + ": empty: expected the dimension n first");
  const double nd = numbers[0];
  if (nd < 1 || nd != std::floor(nd)) {
    throw invalid_argument(source + ": the dimension n = " + detail::format_value(nd) +
                           " must be a positive integer");
  }
  if (nd > static_cast<double>(lcp_file_max_dimension)) {
    throw invalid_argument(source + ": the dimension n = " + detail::format_value(nd) +
                           " is above the limit " + std::to_string(lcp_file_max_dimension) +
                           " (M is stored dense, n*n numbers)");
  }
  const auto n = static_cast<std::size_t>(nd);
  const std::size_t got = numbers.size() - 1, want = n * n + n;
  if (got != want) {
    std::string what = source + ": n = " + std::to_string(n) + " needs " + std::to_string(want) +
                       " numbers (n*n for M, n for q), got " + std::to_string(got);
    if (got > n && (got - n) % n == 0 && (got - n) / n != n) {
      what += " (as many as a non-square " + std::to_string((got - n) / n) + " x " +
              std::to_string(n) + " matrix)";
    }
    throw invalid_argument(what);
  }
  lcp_problem<> p;
  const auto ni = static_cast<Eigen::Index>(n);
  p.M.resize(ni, ni);
  p.q.resize(ni);
  for (Eigen::Index i = 0; i < ni; ++i)
    for (Eigen::Index j = 0; j < ni; ++j) {
      p.M(i, j) = numbers[static_cast<std::size_t>(1 + i * ni + j)];
    }
  for (Eigen::Index i = 0; i < ni; ++i) p.q(i) = numbers[static_cast<std::size_t>(1 + ni * ni + i)];
  return p;
}

/// Writes `p` in the format above (n, then M one row per line, then q on one line; 17 significant digits).
/// Throws nsts::invalid_argument when M is not square, q's size differs, n is outside
/// [1, lcp_file_max_dimension] or an entry is not finite (read_lcp would refuse the output).
/// Stream errors are left in `out`'s state for the caller to check.
inline void write_lcp(std::ostream& out, const lcp_problem<>& p) {
  detail::require_size("M (columns)", p.M.cols(), p.M.rows());
  detail::require_size("q", p.q.size(), p.M.rows());
  const Eigen::Index n = p.q.size();
  if (n < 1 || n > lcp_file_max_dimension) {
    detail::throw_range("n", static_cast<double>(n), 1.0,
                        static_cast<double>(lcp_file_max_dimension));
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(p.M(i, j))) {
        throw invalid_argument("M(" + std::to_string(i) + ", " + std::to_string(j) +
                               ") = " + detail::format_value(p.M(i, j)) + ": must be finite");
      }
  detail::require_finite("q", p.q);
  out << n << '\n';
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) out << (j ? " " : "") << detail::format_value(p.M(i, j));
    out << '\n';
  }
  for (Eigen::Index i = 0; i < n; ++i) out << (i ? " " : "") << detail::format_value(p.q(i));
  out << '\n';
}

}  // namespace nsts
