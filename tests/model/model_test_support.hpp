#pragma once
// Helpers shared by the model tests: the size tags of the typed tests, message checks for
// nsts::invalid_argument, and deterministic test matrices.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <initializer_list>
#include <string>

#include "nsts/core/errors.hpp"
#include "nsts/core/types.hpp"
#include "nsts_test_support.hpp"  // nan, inf

namespace nsts_test {

/// Size tag of the typed tests: the compile-time size `N` and the run-time size used with it
/// (4 for `nsts::dynamic`, so that no test can pass by confusing it with the fixed 3).
template <int N>
struct size_tag {
  static constexpr int value = N;
  static constexpr Eigen::Index runtime = N == nsts::dynamic ? 4 : N;
};

using sizes = ::testing::Types<size_tag<1>, size_tag<3>, size_tag<nsts::dynamic>>;

struct size_names {
  template <class T>
  static std::string GetName(int /*index*/) {
    return T::value == nsts::dynamic ? std::string("dynamic") : "N" + std::to_string(T::value);
  }
};

/// Success when `f` throws nsts::invalid_argument whose message contains every one of `parts`.
template <class F>
::testing::AssertionResult throws_with(F&& f, std::initializer_list<const char*> parts) {
  try {
    f();
  } catch (const nsts::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* p : parts) {
      if (what.find(p) == std::string::npos) {
        return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << p << '"';
      }
    }
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

/// Max-norm of A − B relative to max(1, ‖B‖).
template <class A, class B>
double rel_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// A deterministic n×m matrix with entries in [−1, 1] that are not "nice" numbers.
template <int R, int C>
nsts::matrix<R, C> test_matrix(Eigen::Index rows, Eigen::Index cols, double seed = 0.0) {
  nsts::matrix<R, C> A;
  A.resize(rows, cols);  // (rows, cols) as constructor arguments would fill a fixed 2-vector
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      A(i, j) = std::sin(1.3 * static_cast<double>(i) + 2.7 * static_cast<double>(j) + seed + 0.4);
  return A;
}

/// A symmetric positive definite n×n matrix: A Aᵀ + n I (eigenvalues ≥ n).
template <int N>
nsts::matrix<N, N> spd_matrix(Eigen::Index n, double seed = 0.0) {
  const nsts::matrix<N, N> A = test_matrix<N, N>(n, n, seed);
  nsts::matrix<N, N> M = A * A.transpose();
  M.diagonal().array() += static_cast<double>(n);
  return M;
}

/// A deterministic vector of size n with entries in [−1, 1].
template <int N>
nsts::vector<N> test_vector(Eigen::Index n, double seed = 0.0) {
  return test_matrix<N, 1>(n, 1, seed + 0.9);
}

}  // namespace nsts_test
