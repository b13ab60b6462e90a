// The contract every LCP backend must meet (lcp_backend.hpp), on the catalogue of
// lcp_catalogue.hpp and the Siconos collection: a type-parameterized suite, instantiated for the
// exact backends in contract_test.cpp and for the iterative ones in contract_iterative_test.cpp.
//
// The contract, for every backend and every problem (w = M z + q, 0 ≤ z ⊥ w ≥ 0), from every
// start (empty, a deterministic garbage warm start, the known solution):
// - `solved` is only ever reported for a z that passes the independent check below (the shared
//   acceptance rule lcp_residual_value::within at the backend's tolerance, and z ≥ −tol,
//   w ≥ −tol, |zᵢ wᵢ| ≤ tol · max(1, |zᵢ|, |wᵢ|), with tol scaled by max(1, ‖q‖∞));
// - z has size n and is finite (never NaN) whatever the status, except `not_applicable` (then
//   z is not looked at);
// - the report's residuals are the shared residual of the returned z (where that is finite):
//   `residual` the data-relative measure, `residual_scaled` the componentwise one;
// - a problem without a solution is never `solved` (the infeasible problems of the catalogue,
//   among them a family of 190 positive semidefinite ones built on a Farkas vector);
// - a problem in a class the backend guarantees (backend_traits<B>::guaranteed) is `solved`,
//   and when the problem's solution is unique with a proved error bound, z is within it;
// - a size above the backend's declared maximum is `not_applicable`;
// - a tolerance that is NaN, negative or ≥ 1 is `bad_input`.
// And a property over the whole catalogue at the tolerances 1e-10, 1e-6, 1e-3 and ½: a reported
// `solved` passes a second, independent check written here (independently_solves: w recomputed
// in long double, |min(zᵢ, wᵢ)| ≤ tol · ‖q‖∞ for every i), and no problem without a solution is
// ever `solved` at a tolerance below its infeasibility margin (problem::infeasibility_margin).
//
// Adding a backend: one entry in an instantiation list (contract_test.cpp for exact backends,
// contract_iterative_test.cpp for iterative ones); it is then held to the universal part of
// the contract. Declaring what it guarantees is a backend_traits specialization (a few lines).
//
// Every Eigen assertion in this file is live (also in release builds) and throws, and Eigen's
// run-time no-malloc check is compiled in: the fixed-size Lemke test proves it never touches
// the heap.

#pragma once

#include <stdexcept>
#include <string>

namespace nsts_test_eigen {
[[noreturn]] inline void assertion_failed(const char* what, const char* file, int line) {
  throw std::logic_error(std::string("eigen_assert failed: ") + what + " at " + file + ":" +
                         std::to_string(line));
}
}  // namespace nsts_test_eigen
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::nsts_test_eigen::assertion_failed(#x, __FILE__, __LINE__))

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "lcp_catalogue.hpp"
#include "nsts/lcp/block_pivoting_lcp.hpp"
#include "nsts/lcp/enumerative_lcp.hpp"
#include "nsts/lcp/lcp_backend.hpp"
#include "nsts/lcp/lcp_problem.hpp"
#include "nsts/lcp/lcp_result.hpp"
#include "nsts/lcp/lemke_lcp.hpp"
#include "nsts/lcp/newton_lcp.hpp"
#include "nsts/lcp/pgs_lcp.hpp"
#include "nsts/lcp/scalar_lcp.hpp"
#include "nsts/lcp/sparse_pgs_lcp.hpp"

namespace {

namespace cat = nsts_test::lcp_catalogue;
using cat::problem;
using nsts::lcp_status;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// What each backend declares.

/// Declared properties of a backend. The primary template is what a backend declaring nothing
/// gets: no size limit, no guarantee, the universal contract only.
template <class Backend>
struct backend_traits {
  /// Problems larger than this must be reported `not_applicable`.
  static constexpr Eigen::Index max_n = std::numeric_limits<Eigen::Index>::max();
  /// Largest problem without a solution the suite gives it (cost, see enumerative_lcp).
  static constexpr Eigen::Index max_n_without_solution = max_n;
  /// Whether the backend promises `solved` on this problem, from any start.
  static bool guaranteed(const problem&) { return false; }
};

/// Closed form for one contact: guaranteed for W > 0 (n = 1 P-matrices) and q ≥ 0.
template <>
struct backend_traits<nsts::scalar_lcp> {
  static constexpr Eigen::Index max_n = 1;
  static constexpr Eigen::Index max_n_without_solution = max_n;
  static bool guaranteed(const problem& p) {
    return p.n() == 1 && (p.has(cat::trivial) || p.has(cat::p_matrix));
  }
};

/// Enumeration: every solvable problem up to its enumeration bound.
template <int MaxN>
struct backend_traits<nsts::enumerative_lcp<MaxN>> {
  static constexpr Eigen::Index max_n = nsts::enumerative_lcp<MaxN>::max_enumerated;
  /// Every one of the 2ⁿ bases is tried when there is no solution: 4096 at n = 12.
  static constexpr Eigen::Index max_n_without_solution = 12;
  static bool guaranteed(const problem& p) {
    return p.n() <= max_n && (p.has(cat::trivial) || p.has(cat::solvable));
  }
};

/// Lemke: q ≥ 0, P-matrices, and positive semidefinite (copositive-plus) problems with a
/// solution (lemke_lcp.hpp).
template <int MaxN>
struct backend_traits<nsts::lemke_lcp<MaxN>> {
  static constexpr Eigen::Index max_n =
      MaxN == nsts::dynamic ? std::numeric_limits<Eigen::Index>::max() : Eigen::Index{MaxN};
  static constexpr Eigen::Index max_n_without_solution = max_n;
  static bool guaranteed(const problem& p) {
    return p.has(cat::trivial) || p.has(cat::p_matrix) ||
           p.has(cat::positive_semidefinite | cat::solvable);
  }
};

/// Block principal pivoting: q ≥ 0 and P-matrices (block_pivoting_lcp.hpp), at the default
/// tolerance as long as the matrix is not ill-conditioned (the final residual of an exact
/// basis is then above 1e-10: reported, not promised).
template <>
struct backend_traits<nsts::block_pivoting_lcp> {
  static constexpr Eigen::Index max_n = std::numeric_limits<Eigen::Index>::max();
  static constexpr Eigen::Index max_n_without_solution = max_n;
  static bool guaranteed(const problem& p) {
    return p.has(cat::trivial) || (p.has(cat::p_matrix) && !p.has(cat::ill_conditioned));
  }
};

/// PSOR (ω = 1 by default): q ≥ 0; symmetric positive definite matrices (convergence from any
/// start) that are well conditioned enough for the default 10⁴ sweeps; strictly diagonally
/// dominant rows with a positive diagonal (a max-norm contraction for ω ≤ 1). The bound on the
/// sweeps is what makes "guaranteed" finite: the Delassus matrices of the catalogue have
/// condition numbers below 1e5; the ill-conditioned one (1e7) is left out.
template <int MaxN>
struct backend_traits<nsts::pgs_lcp<MaxN>> {
  static constexpr Eigen::Index max_n =
      MaxN == nsts::dynamic ? std::numeric_limits<Eigen::Index>::max() : Eigen::Index{MaxN};
  static constexpr Eigen::Index max_n_without_solution = max_n;
  static bool guaranteed(const problem& p) {
    return p.has(cat::trivial) ||
           (p.has(cat::symmetric | cat::positive_definite) && !p.has(cat::ill_conditioned)) ||
           p.has(cat::diagonally_dominant);
  }
};
template <>
struct backend_traits<nsts::sparse_pgs_lcp> : backend_traits<nsts::pgs_lcp<>> {};

/// Semismooth Newton on Fischer–Burmeister: q ≥ 0 and P-matrices (bounded level sets, an
/// R-regular unique solution, newton_lcp.hpp), except the ill-conditioned one.
template <int MaxN>
struct backend_traits<nsts::newton_lcp<MaxN>> {
  static constexpr Eigen::Index max_n =
      MaxN == nsts::dynamic ? std::numeric_limits<Eigen::Index>::max() : Eigen::Index{MaxN};
  static constexpr Eigen::Index max_n_without_solution = max_n;
  static bool guaranteed(const problem& p) {
    return p.has(cat::trivial) || (p.has(cat::p_matrix) && !p.has(cat::ill_conditioned));
  }
};

/// A backend's sparse entry point under the contract: the dense problem converted to an
/// `Eigen::SparseMatrix` (explicit zeros dropped) at each solve. Same tunables and traits.
template <class Backend>
struct as_sparse : Backend {
  template <class MatW, class VecQ, class VecZ>
  nsts::lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                         Eigen::MatrixBase<VecZ>& z) const {
    const Eigen::SparseMatrix<double> S = W.eval().sparseView(1.0, 0.0);
    return Backend::solve(S, q, z);
  }
};
template <class Backend>
struct backend_traits<as_sparse<Backend>> : backend_traits<Backend> {};

// ---------------------------------------------------------------------------------------------
// The independent check and the contract.

/// Success when z solves the LCP to `tol` (scaled by max(1, ‖q‖∞)): componentwise signs and
/// complementarity, and the shared natural-map residual.
inline ::testing::AssertionResult is_solution(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                                              const Eigen::VectorXd& z, double tol) {
  if (z.size() != q.size()) {
    return ::testing::AssertionFailure() << "z has size " << z.size() << ", expected " << q.size();
  }
  if (!z.allFinite()) return ::testing::AssertionFailure() << "z is not finite";
  const double scale = std::max(1.0, q.size() ? q.cwiseAbs().maxCoeff() : 0.0);
  const Eigen::VectorXd w = M * z + q;
  const double t = tol * scale;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (z(i) < -t || w(i) < -t || std::abs(z(i) * w(i)) > t * std::max({1.0, z(i), w(i)})) {
      return ::testing::AssertionFailure()
             << "component " << i << ": z = " << z(i) << ", w = " << w(i) << " (tol " << t << ")";
    }
  }
  const nsts::lcp_residual_value r = nsts::lcp_residual(M, q, z);
  if (!r.within(tol)) {
    return ::testing::AssertionFailure() << "shared residual: relative " << r.relative
                                         << ", scaled " << r.scaled << ", tolerance " << tol;
  }
  return ::testing::AssertionSuccess();
}

/// The property test's check, independent of lcp_result.hpp: w = Mz + q recomputed in long
/// double, and with t = tol · ‖q‖∞ (tol itself when q = 0): zᵢ ≥ −t, wᵢ ≥ −t and
/// |min(zᵢ, wᵢ)| ≤ t for every i (one max-norm bound, no componentwise scale).
inline ::testing::AssertionResult independently_solves(const Eigen::MatrixXd& M,
                                                       const Eigen::VectorXd& q,
                                                       const Eigen::VectorXd& z, double tol) {
  if (z.size() != q.size()) {
    return ::testing::AssertionFailure() << "z has size " << z.size() << ", expected " << q.size();
  }
  if (!z.allFinite()) return ::testing::AssertionFailure() << "z is not finite";
  long double qmax = 0.0L;
  for (Eigen::Index i = 0; i < q.size(); ++i)
    qmax = std::max(qmax, std::fabs(static_cast<long double>(q(i))));
  const long double t = static_cast<long double>(tol) * (qmax > 0.0L ? qmax : 1.0L);
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    long double w = q(i);
    for (Eigen::Index j = 0; j < q.size(); ++j)
      w += static_cast<long double>(M(i, j)) * static_cast<long double>(z(j));
    const long double zi = z(i), m = std::min(zi, w);
    if (zi < -t || w < -t || std::fabs(m) > t) {
      return ::testing::AssertionFailure()
             << "component " << i << ": z = " << static_cast<double>(zi)
             << ", w = " << static_cast<double>(w) << " (long double), bound "
             << static_cast<double>(t);
    }
  }
  return ::testing::AssertionSuccess();
}

/// A deterministic warm start that is no solution: entries in [−1, 2] (some negative).
inline Eigen::VectorXd garbage_start(Eigen::Index n) {
  cat::rng r(static_cast<std::uint32_t>(977 + n));
  return r.vector(n, -1.0, 2.0);
}

/// Runs `backend` on `p` from `start` and checks the contract; returns the status.
template <class Backend>
lcp_status check_contract(const Backend& backend, const problem& p, const Eigen::VectorXd& start,
                          const char* start_name) {
  using traits = backend_traits<Backend>;
  SCOPED_TRACE(p.name + " (n = " + std::to_string(p.n()) + ") from " + start_name);
  Eigen::VectorXd z = start;
  const nsts::lcp_report rep = backend.solve(p.M, p.q, z);
  if (p.n() > traits::max_n) {
    EXPECT_EQ(rep.status, lcp_status::not_applicable) << nsts::to_string(rep.status);
    return rep.status;
  }
  if (rep.status == lcp_status::not_applicable) {
    EXPECT_FALSE(traits::guaranteed(p)) << "not_applicable on a guaranteed problem";
    return rep.status;
  }
  EXPECT_EQ(z.size(), p.n());
  EXPECT_TRUE(z.allFinite()) << nsts::to_string(rep.status) << ", z = " << z.transpose();
  if (z.size() != p.n() || !z.allFinite()) return rep.status;
  const nsts::lcp_residual_value shared = nsts::lcp_residual(p.M, p.q, z);
  const double r = shared.scaled;
  if (std::isfinite(r)) {
    EXPECT_NEAR(rep.residual_scaled, r, 1e-12 + 1e-9 * r)
        << "the report's residual_scaled is not that of z";
  }
  if (std::isfinite(shared.relative)) {
    EXPECT_NEAR(rep.residual, shared.relative, 1e-12 + 1e-9 * shared.relative)
        << "the report's residual is not the data-relative residual of z";
  }
  if (rep.status == lcp_status::solved) {
    EXPECT_TRUE(is_solution(p.M, p.q, z, backend.tolerance));
  }
  if (p.has(cat::infeasible)) {
    EXPECT_NE(rep.status, lcp_status::solved) << "solved a problem without a solution";
  }
  if (traits::guaranteed(p)) {
    EXPECT_EQ(rep.status, lcp_status::solved)
        << nsts::to_string(rep.status) << " on a guaranteed problem, residual " << shared.relative
        << " (scaled " << r << ") after " << rep.iterations << " iterations";
  }
  if (rep.status == lcp_status::solved && p.error_factor > 0.0 && p.solution.size() == p.n()) {
    // ‖z − z*‖∞ ≤ factor · ‖min(z, w)‖∞, with the round-off of computing w on top.
    const double absolute = nsts::lcp_residual(p.M, p.q, z).absolute;
    const double eps = std::numeric_limits<double>::epsilon();
    const double rounding =
        4.0 * eps * static_cast<double>(p.n()) *
        (p.M.cwiseAbs().maxCoeff() * z.cwiseAbs().maxCoeff() + p.q.cwiseAbs().maxCoeff());
    EXPECT_LE((z - p.solution).cwiseAbs().maxCoeff(),
              p.error_factor * (absolute + rounding) + 1e-15 * p.solution.cwiseAbs().maxCoeff())
        << "z is not the unique solution";
  }
  return rep.status;
}

/// The contract from the three starts (the known solution only when there is one).
template <class Backend>
void check_all_starts(const Backend& backend, const problem& p) {
  check_contract(backend, p, Eigen::VectorXd(), "an empty start");
  check_contract(backend, p, garbage_start(p.n()), "a garbage warm start");
  if (p.solution.size() == p.n()) check_contract(backend, p, p.solution, "the solution");
}

template <class Backend>
void check_all_starts(const Backend& backend, const std::vector<problem>& ps) {
  for (const problem& p : ps) check_all_starts(backend, p);
}

/// The statuses a backend may end with on a problem without a solution: a failure with finite
/// output (no solution found or proved, Lemke's ray, the cap, a diverging iterate that only
/// the data-relative measure rejects, or not applicable to the matrix class, e.g. PGS for
/// W_ii ≤ 0).
inline bool is_failure_on_infeasible(lcp_status s) {
  return s == lcp_status::no_solution || s == lcp_status::ray_termination ||
         s == lcp_status::iteration_limit || s == lcp_status::roundoff_limited ||
         s == lcp_status::not_applicable;
}

/// The infeasible positive semidefinite family (lcp_catalogue.hpp, infeasible_psd_family) with
/// the problems this backend can afford: all of them, except for enumeration, which tries all
/// 2ⁿ bases on a problem without a solution (n ≤ 12 here: 4096 bases).
template <class Backend>
std::vector<problem> affordable_infeasible_family() {
  std::vector<problem> out;
  for (problem& p : cat::infeasible_psd_family())
    if (p.n() <= backend_traits<Backend>::max_n_without_solution) out.push_back(std::move(p));
  return out;
}

/// Every problem of the catalogue up to n = 200 (the n = 1000 one is left to the contract
/// test: a few seconds per solve for some backends, and the property test solves each problem
/// at four tolerances), feasible and infeasible.
template <class Backend>
std::vector<problem> property_catalogue() {
  std::vector<problem> all = cat::trivial_problems();
  for (auto&& family : {cat::diagonal_problems(), cat::p_matrix_problems(),
                        cat::delassus_psd_problems(), cat::degenerate_spd_problems(),
                        cat::infeasible_problems(), affordable_infeasible_family<Backend>()}) {
    all.insert(all.end(), family.begin(), family.end());
  }
  for (Eigen::Index n = 4; n <= 10; ++n) {
    all.push_back(cat::murty(n, true));
    all.push_back(cat::murty(n, false));
  }
  all.push_back(cat::delassus_spd(10, 510));
  all.push_back(cat::delassus_spd(50, 550));
  all.push_back(cat::delassus_spd(200, 700));
  all.push_back(cat::ill_conditioned_spd(12, 601));
  return all;
}

// ---------------------------------------------------------------------------------------------
// Catalogue self-checks: the class claims of lcp_catalogue.hpp, verified numerically.

inline bool all_principal_minors_positive(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  for (std::uint32_t s = 1; s < (std::uint32_t{1} << n); ++s) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < n; ++i)
      if (s >> i & 1u) idx.push_back(i);
    const auto k = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd A(k, k);
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b < k; ++b)
        A(a, b) = M(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
    if (!(Eigen::PartialPivLU<Eigen::MatrixXd>(A).determinant() > 0.0)) return false;
  }
  return true;
}

inline Eigen::VectorXd symmetric_part_eigenvalues(const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd S = 0.5 * (M + M.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
}

inline Eigen::Index numerical_rank(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const Eigen::VectorXd s = svd.singularValues();
  const double cut = 1e-12 * std::max(1.0, s.size() ? s(0) : 0.0);
  return (s.array() > cut).count();
}
// ---------------------------------------------------------------------------------------------
// The typed contract suite.

template <class Backend>
class LcpContract : public ::testing::Test {
 protected:
  Backend backend_{};
};
TYPED_TEST_SUITE_P(LcpContract);

TYPED_TEST_P(LcpContract, Trivial) { check_all_starts(this->backend_, cat::trivial_problems()); }

TYPED_TEST_P(LcpContract, Diagonal) { check_all_starts(this->backend_, cat::diagonal_problems()); }

TYPED_TEST_P(LcpContract, NonsymmetricPMatrices) {
  check_all_starts(this->backend_, cat::p_matrix_problems());
}

TYPED_TEST_P(LcpContract, MurtyUpperTriangular) {
  for (Eigen::Index n = 4; n <= 10; ++n) {
    check_all_starts(this->backend_, cat::murty(n, true));
    check_all_starts(this->backend_, cat::murty(n, false));
  }
}

TYPED_TEST_P(LcpContract, DelassusSpd10) {
  check_all_starts(this->backend_, cat::delassus_spd(10, 510));
}
TYPED_TEST_P(LcpContract, DelassusSpd50) {
  check_all_starts(this->backend_, cat::delassus_spd(50, 550));
}
TYPED_TEST_P(LcpContract, DelassusSpd200) {
  check_all_starts(this->backend_, cat::delassus_spd(200, 700));
}
// n = 1000 once, from a cold start only (each Lemke run is O(n³)); other starts are exercised
// on the smaller sizes.
TYPED_TEST_P(LcpContract, DelassusSpd1000) {
  check_contract(this->backend_, cat::delassus_spd(1000, 1500), Eigen::VectorXd(),
                 "an empty start");
}

TYPED_TEST_P(LcpContract, IllConditionedSpd) {
  check_all_starts(this->backend_, cat::ill_conditioned_spd(12, 601));
}

TYPED_TEST_P(LcpContract, RedundantContacts) {
  check_all_starts(this->backend_, cat::delassus_psd_problems());
}

TYPED_TEST_P(LcpContract, Degenerate) {
  check_all_starts(this->backend_, cat::degenerate_spd_problems());
}

TYPED_TEST_P(LcpContract, InfeasibleIsNeverSolved) {
  for (const problem& p : cat::infeasible_problems()) {
    check_all_starts(this->backend_, p);
    Eigen::VectorXd z;
    const nsts::lcp_report rep = this->backend_.solve(p.M, p.q, z);
    EXPECT_TRUE(is_failure_on_infeasible(rep.status))
        << p.name << ": " << nsts::to_string(rep.status);
    if (p.n() <= backend_traits<TypeParam>::max_n) {
      EXPECT_EQ(z.size(), p.n()) << p.name;
      EXPECT_TRUE(z.allFinite()) << p.name << ": " << z.transpose();
    }
  }
}

// The family the old acceptance rule failed on (the componentwise measure alone: a diverging
// z ≈ 1e15 passed it): 190 infeasible positive semidefinite problems, n = 2 … 20, from every
// start, at the backend's default tolerance.
TYPED_TEST_P(LcpContract, InfeasiblePsdFamilyIsNeverSolved) {
  std::map<std::string, int> outcomes;
  for (const problem& p : affordable_infeasible_family<TypeParam>()) {
    check_all_starts(this->backend_, p);
    Eigen::VectorXd z;
    const nsts::lcp_report rep = this->backend_.solve(p.M, p.q, z);
    EXPECT_TRUE(is_failure_on_infeasible(rep.status))
        << p.name << ": " << nsts::to_string(rep.status);
    ++outcomes[nsts::to_string(rep.status)];
  }
  std::string summary;
  for (const auto& [status, count] : outcomes) {
    summary += " " + status + " " + std::to_string(count);
  }
  std::cout << "[ measure  ] infeasible PSD family, cold starts:" << summary << "\n";
}

// The property: at every tolerance of `tolerances`, on every problem of the catalogue (feasible
// or not, n ≤ 200), a reported `solved` passes independently_solves, and a problem without a
// solution is never `solved` below its infeasibility margin (above it some z does pass the
// independent check, so the rule may accept it: see lcp_catalogue.hpp).
TYPED_TEST_P(LcpContract, SolvedAlwaysPassesAnIndependentCheck) {
  constexpr double tolerances[] = {1e-10, 1e-6, 1e-3, 0.5};
  const std::vector<problem> ps = property_catalogue<TypeParam>();
  int solved = 0, refused = 0;
  for (const double tol : tolerances) {
    TypeParam backend = this->backend_;
    backend.tolerance = tol;
    for (const problem& p : ps) {
      for (int start = 0; start < 2; ++start) {
        SCOPED_TRACE(p.name + " (n = " + std::to_string(p.n()) + "), tolerance " +
                     std::to_string(tol) + (start == 0 ? ", empty start" : ", garbage start"));
        Eigen::VectorXd z = start == 0 ? Eigen::VectorXd() : garbage_start(p.n());
        const nsts::lcp_report rep = backend.solve(p.M, p.q, z);
        if (rep.status == lcp_status::not_applicable) continue;
        ASSERT_EQ(z.size(), p.n());
        EXPECT_TRUE(z.allFinite()) << nsts::to_string(rep.status);
        if (rep.ok()) {
          ++solved;
          EXPECT_TRUE(independently_solves(p.M, p.q, z, tol));
        }
        if (p.has(cat::infeasible)) {
          ASSERT_GT(p.infeasibility_margin, 0.0) << "an infeasible problem without its margin";
          if (tol < p.infeasibility_margin) {
            EXPECT_FALSE(rep.ok()) << "solved a problem without a solution";
            ++refused;
          }
        }
      }
    }
  }
  EXPECT_GT(solved, 0);
  EXPECT_GT(refused, 0);
}

// A tolerance outside [0, 1) is bad input, whatever the problem (the q ≥ 0 shortcut included);
// z comes back finite. (Block pivoting also refuses 0, its feasibility slack: its own test.)
TYPED_TEST_P(LcpContract, ToleranceOutsideItsRangeIsBadInput) {
  const Eigen::Index n = std::min<Eigen::Index>(3, backend_traits<TypeParam>::max_n);
  const Eigen::MatrixXd M = 2.0 * Eigen::MatrixXd::Identity(n, n);
  for (const double tol : {nan, -1e-12, -1.0, 1.0, 1.5, inf}) {
    for (const double sign : {-1.0, 1.0}) {
      SCOPED_TRACE("tolerance " + std::to_string(tol) + (sign < 0 ? ", q < 0" : ", q > 0"));
      TypeParam backend = this->backend_;
      backend.tolerance = tol;
      const Eigen::VectorXd q = Eigen::VectorXd::Constant(n, sign);
      Eigen::VectorXd z = Eigen::VectorXd::Constant(n, 4.0);
      const nsts::lcp_report rep = backend.solve(M, q, z);
      EXPECT_EQ(rep.status, lcp_status::bad_input) << nsts::to_string(rep.status);
      EXPECT_EQ(z.size(), n);
      EXPECT_TRUE(z.allFinite());
    }
  }
}

TYPED_TEST_P(LcpContract, NonFiniteInputIsReportedWithFiniteOutput) {
  for (Eigen::Index n : {1, 3}) {
    for (int which = 0; which < 3; ++which) {
      Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd q = -Eigen::VectorXd::Ones(n);
      if (which == 0) q(n - 1) = nan;
      if (which == 1) M(0, n - 1) = inf;
      if (which == 2) M(n - 1, 0) = nan;
      Eigen::VectorXd z = Eigen::VectorXd::Constant(n, nan);  // a NaN warm start, too
      const nsts::lcp_report rep = this->backend_.solve(M, q, z);
      SCOPED_TRACE("n = " + std::to_string(n) + ", case " + std::to_string(which));
      EXPECT_NE(rep.status, lcp_status::solved);
      if (rep.status != lcp_status::not_applicable) {
        EXPECT_TRUE(z.allFinite()) << z.transpose();
      }
    }
  }
}

TYPED_TEST_P(LcpContract, AcceptsEigenExpressions) {
  // W and q as blocks of larger objects, through the free function nsts::solve too.
  const problem p = cat::delassus_spd(10, 510);
  Eigen::MatrixXd big = Eigen::MatrixXd::Constant(12, 13, 7.0);
  big.block(1, 2, 10, 10) = p.M;
  Eigen::VectorXd qbig = Eigen::VectorXd::Constant(14, 7.0);
  qbig.segment(3, 10) = p.q;
  Eigen::VectorXd z_plain, z_expr;
  const nsts::lcp_report a = this->backend_.solve(p.M, p.q, z_plain);
  const nsts::lcp_report b =
      this->backend_.solve(big.block(1, 2, 10, 10), qbig.segment(3, 10), z_expr);
  EXPECT_EQ(a.status, b.status);
  if (a.status != lcp_status::not_applicable) {
    EXPECT_EQ(z_plain, z_expr);
  }
  const nsts::lcp_result res = nsts::solve(this->backend_, nsts::lcp_problem<>{p.M, p.q});
  EXPECT_EQ(res.status, a.status);
  EXPECT_EQ(res.iterations, a.iterations);
  if (a.status != lcp_status::not_applicable) {
    EXPECT_EQ(res.z, z_plain);
  }
}
// ---------------------------------------------------------------------------------------------
// The Siconos collection (read at run time; skipped when the shared directory is absent).

#ifndef NSTS_SHARED_LCP_DIR
#error "NSTS_SHARED_LCP_DIR must name the directory of the Siconos .lcp files"
#endif

/// Reads the row-major `.lcp` format: n, the n × n matrix row by row, q. Empty name on failure.
inline problem read_lcp(const std::string& file) {
  problem p;
  std::ifstream in(std::string(NSTS_SHARED_LCP_DIR) + "/" + file);
  Eigen::Index n = 0;
  if (!(in >> n) || n <= 0) return p;
  p.M.resize(n, n);
  p.q.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) in >> p.M(i, j);
  for (Eigen::Index i = 0; i < n; ++i) in >> p.q(i);
  if (!in) return problem{};
  p.name = file;
  return p;
}

inline bool shared_dir_present() {
  return static_cast<bool>(
      std::ifstream(std::string(NSTS_SHARED_LCP_DIR) + "/siconos_trivial.lcp"));
}

/// A Siconos file with what is known about it (README.md of the collection, and proofs here).
struct siconos_file {
  const char* file;
  unsigned properties;  // beyond the ones computed (symmetric, PD, PSD, P for n ≤ 12, trivial)
  lcp_status lemke;     // what lemke_lcp<> reports
};

// Solvability: a P-matrix or SPD problem always has a solution; CPS_1 (z = (1, 0)), CPS_5
// (z = (0, 1)), inf_sol_perturbed, CPS_3 (3 solutions) have solutions by the README;
// Pang_isolated_sol has z = (1, 0, 0) (w = (0, 0, 0)). Pang_isolated_sol_perturbed has none:
// w₁ = −z₂ − z₃ − 10⁻⁴ < 0 for every z ≥ 0. The remaining files (CPS_2, CPS_4, CPS_4bis,
// enum_fails, tobenna) are solvable because a backend returns a z that passes the independent
// check (a verified solution is a certificate), which the Lemke test below asserts.
// Lemke's outcomes: it solves every file with a solution except CPS_3, whose M ≥ 0 has a zero
// diagonal: after the first pivot (on z₀, row r), z_r enters with column −M(:, r) +
// (d / d_r) M_rr = −M(:, r) ≤ 0, a ray, for every covering vector d > 0 — CPS_3 is outside the
// classes Lemke guarantees (it is copositive, not copositive-plus), so its `ray_termination`
// proves nothing (it has three solutions); on Pang_isolated_sol_perturbed, which has none, the
// same status.
const siconos_file siconos_files[] = {
    {"siconos_CPS_1.lcp", cat::solvable, lcp_status::solved},
    {"siconos_CPS_2.lcp", cat::solvable, lcp_status::solved},
    {"siconos_CPS_3.lcp", cat::solvable, lcp_status::ray_termination},
    {"siconos_CPS_4.lcp", cat::solvable, lcp_status::solved},
    {"siconos_CPS_4bis.lcp", cat::solvable, lcp_status::solved},
    {"siconos_CPS_5.lcp", cat::solvable, lcp_status::solved},
    {"siconos_Pang_isolated_sol.lcp", cat::solvable, lcp_status::solved},
    {"siconos_Pang_isolated_sol_perturbed.lcp", cat::infeasible, lcp_status::ray_termination},
    {"siconos_deudeu.lcp", cat::solvable, lcp_status::solved},
    {"siconos_enum_fails.lcp", cat::solvable, lcp_status::solved},
    {"siconos_exp_murty.lcp", cat::solvable, lcp_status::solved},
    {"siconos_exp_murty2.lcp", cat::solvable, lcp_status::solved},
    {"siconos_inf_sol_perturbed.lcp", cat::solvable, lcp_status::solved},
    {"siconos_mmc.lcp", cat::solvable, lcp_status::solved},
    {"siconos_ortiz.lcp", cat::solvable, lcp_status::solved},
    {"siconos_tobenna.lcp", cat::solvable, lcp_status::solved},
    {"siconos_trivial.lcp", cat::solvable, lcp_status::solved},
};

/// Reads a Siconos file and tags it with the classes that can be checked numerically.
inline problem siconos_problem(const siconos_file& f) {
  problem p = read_lcp(f.file);
  if (p.name.empty()) return p;
  p.properties = f.properties;
  const Eigen::Index n = p.n();
  const double scale = std::max(1.0, p.M.cwiseAbs().maxCoeff());
  if (p.q.minCoeff() >= 0.0) p.properties |= cat::trivial;
  if ((p.M - p.M.transpose()).cwiseAbs().maxCoeff() == 0.0) p.properties |= cat::symmetric;
  const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
  if (ev.minCoeff() >= -1e-12 * scale) p.properties |= cat::positive_semidefinite;
  if (ev.minCoeff() > 1e-12 * scale) p.properties |= cat::positive_definite | cat::p_matrix;
  if (n <= 12 && all_principal_minors_positive(p.M)) p.properties |= cat::p_matrix;
  return p;
}
TYPED_TEST_P(LcpContract, SiconosCollection) {
  if (!shared_dir_present()) GTEST_SKIP() << "no Siconos files in " << NSTS_SHARED_LCP_DIR;
  for (const siconos_file& f : siconos_files) {
    const problem p = siconos_problem(f);
    ASSERT_FALSE(p.name.empty()) << "cannot read " << f.file;
    check_all_starts(this->backend_, p);
  }
}

REGISTER_TYPED_TEST_SUITE_P(LcpContract, Trivial, Diagonal, NonsymmetricPMatrices,
                            MurtyUpperTriangular, DelassusSpd10, DelassusSpd50, DelassusSpd200,
                            DelassusSpd1000, IllConditionedSpd, RedundantContacts, Degenerate,
                            InfeasibleIsNeverSolved, InfeasiblePsdFamilyIsNeverSolved,
                            SolvedAlwaysPassesAnIndependentCheck,
                            ToleranceOutsideItsRangeIsBadInput,
                            NonFiniteInputIsReportedWithFiniteOutput, AcceptsEigenExpressions,
                            SiconosCollection);

}  // namespace
