// The LCP contract (lcp_contract.hpp) for the exact backends (closed form, enumeration, Lemke,
// block principal pivoting, dense and sparse), the catalogue's self-checks, and unit checks of
// lemke_lcp.

#include "lcp_contract.hpp"

namespace {

using exact_backends =
    ::testing::Types<nsts::scalar_lcp, nsts::enumerative_lcp<>, nsts::lemke_lcp<>,
                     nsts::block_pivoting_lcp, as_sparse<nsts::block_pivoting_lcp>>;
INSTANTIATE_TYPED_TEST_SUITE_P(Exact, LcpContract, exact_backends);

// ---------------------------------------------------------------------------------------------
// Catalogue self-checks: the class claims of lcp_catalogue.hpp, verified numerically.

TEST(LcpCatalogue, PlantedSolutionsSolveTheirProblems) {
  std::vector<problem> all = cat::trivial_problems();
  for (auto&& family :
       {cat::diagonal_problems(), cat::p_matrix_problems(), cat::degenerate_spd_problems(),
        std::vector<problem>{cat::delassus_spd(10, 501), cat::delassus_spd(50, 502),
                             cat::ill_conditioned_spd(12, 601), cat::murty(6, true),
                             cat::murty(6, false)}}) {
    all.insert(all.end(), family.begin(), family.end());
  }
  for (const problem& p : all) {
    if (p.solution.size() == 0) continue;
    EXPECT_TRUE(is_solution(p.M, p.q, p.solution, 1e-12)) << p.name;
  }
}

TEST(LcpCatalogue, PMatricesArePWithIndefiniteSymmetricPart) {
  for (const problem& p : cat::p_matrix_problems()) {
    SCOPED_TRACE(p.name);
    ASSERT_TRUE(p.has(cat::p_matrix));
    if (p.n() <= 12) {
      EXPECT_TRUE(all_principal_minors_positive(p.M));
    }
    const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
    EXPECT_LT(ev.minCoeff(), 0.0) << "symmetric part is not indefinite";
    EXPECT_GT(ev.maxCoeff(), 0.0);
    EXPECT_GT((p.M - p.M.transpose()).cwiseAbs().maxCoeff(), 0.1) << "not clearly nonsymmetric";
    if (p.has(cat::diagonally_dominant)) {
      for (Eigen::Index i = 0; i < p.n(); ++i)
        EXPECT_GT(2.0 * p.M(i, i) - p.M.row(i).cwiseAbs().sum(), 0.0);
    }
  }
  for (Eigen::Index n = 4; n <= 10; ++n)
    EXPECT_TRUE(all_principal_minors_positive(cat::murty(n, true).M));
}

TEST(LcpCatalogue, DelassusSpdMatricesArePositiveDefinite) {
  for (Eigen::Index n : {10, 50, 200}) {
    const problem p = cat::delassus_spd(n, static_cast<std::uint32_t>(500 + n));
    SCOPED_TRACE(p.name);
    const Eigen::MatrixXd W = p.G.transpose() * p.mass.cwiseInverse().asDiagonal() * p.G;
    EXPECT_LE((W - p.M).cwiseAbs().maxCoeff(), 1e-12 * W.cwiseAbs().maxCoeff());
    const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
    EXPECT_GT(ev.minCoeff(), 0.0);
    EXPECT_LT(ev.maxCoeff() / ev.minCoeff(), 1e5) << "meant to be well conditioned";
  }
}

TEST(LcpCatalogue, IllConditionedSpdHasConditionNumberAbout1e7) {
  const problem p = cat::ill_conditioned_spd(12, 601);
  EXPECT_LE((p.M - p.M.transpose()).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
  ASSERT_GT(ev.minCoeff(), 0.0);
  const double cond = ev.maxCoeff() / ev.minCoeff();
  EXPECT_GE(cond, 1e6);
  EXPECT_LE(cond, 1e8);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(p.M).info(), Eigen::Success);
}

TEST(LcpCatalogue, RedundantContactsGiveSingularPsdDelassusMatrices) {
  const Eigen::Index expected_rank[] = {2, 6, 6, 3};
  const std::vector<problem> ps = cat::delassus_psd_problems();
  ASSERT_EQ(ps.size(), 4u);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const problem& p = ps[k];
    SCOPED_TRACE(p.name);
    EXPECT_EQ(numerical_rank(p.G), expected_rank[k]);
    EXPECT_LT(numerical_rank(p.G), p.n()) << "contacts are not redundant";
    EXPECT_EQ(numerical_rank(p.M), expected_rank[k]);
    const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
    EXPECT_GE(ev.minCoeff(), -1e-12 * ev.maxCoeff());
  }
  EXPECT_EQ(ps[0].G.rows(), 3);
  EXPECT_EQ(ps[0].G.cols(), 4);
  // The resting stack: ground contacts tie, box–box contacts have q = 0 exactly.
  const problem& resting = ps[2];
  EXPECT_EQ(resting.q.head(4).maxCoeff(), resting.q.head(4).minCoeff());
  EXPECT_LT(resting.q(0), 0.0);
  EXPECT_EQ(resting.q.tail(8).cwiseAbs().maxCoeff(), 0.0);
}

// The infeasible family's construction (lcp_catalogue.hpp, infeasible_psd): M = BBᵀ exactly
// symmetric, positive semidefinite and singular, a Farkas vector e ≥ 0, e ≠ 0 with Me = 0 exactly
// (also in long double), eᵀq < 0, and the certificate margin above every tolerance the property
// test uses (½).
TEST(LcpCatalogue, InfeasiblePsdFamilyHasAFarkasCertificate) {
  const std::vector<problem> ps = cat::infeasible_psd_family();
  ASSERT_EQ(ps.size(), 190u);
  Eigen::Index smallest = 100, largest = 0;
  for (const problem& p : ps) {
    SCOPED_TRACE(p.name);
    ASSERT_TRUE(p.has(cat::infeasible | cat::positive_semidefinite | cat::symmetric));
    smallest = std::min(smallest, p.n());
    largest = std::max(largest, p.n());
    const Eigen::VectorXd& e = p.certificate;
    ASSERT_EQ(e.size(), p.n());
    EXPECT_GE(e.minCoeff(), 0.0);
    EXPECT_GE((e.array() > 0.0).count(), 2);
    EXPECT_EQ((p.M - p.M.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((p.M * e).cwiseAbs().maxCoeff(), 0.0) << "Me = 0 exactly";
    for (Eigen::Index i = 0; i < p.n(); ++i) {
      long double row = 0.0L;
      for (Eigen::Index j = 0; j < p.n(); ++j)
        row += static_cast<long double>(p.M(i, j)) * static_cast<long double>(e(j));
      EXPECT_EQ(row, 0.0L) << "row " << i;
    }
    long double etq = 0.0L;
    for (Eigen::Index i = 0; i < p.n(); ++i)
      etq += static_cast<long double>(e(i)) * static_cast<long double>(p.q(i));
    EXPECT_LT(etq, 0.0L);
    EXPECT_GT(p.infeasibility_margin, 0.55);
    EXPECT_EQ(p.infeasibility_margin, cat::certificate_margin(e, p.q));
    EXPECT_LT(p.q.minCoeff(), 0.0);
    const Eigen::VectorXd ev = symmetric_part_eigenvalues(p.M);
    EXPECT_GE(ev.minCoeff(), -1e-12 * std::max(1.0, ev.maxCoeff()));
    EXPECT_LT(numerical_rank(p.M), p.n());
  }
  EXPECT_EQ(smallest, 2);
  EXPECT_EQ(largest, 20);
  // The small infeasible problems: the one with a certificate holds it too.
  for (const problem& p : cat::infeasible_problems()) {
    SCOPED_TRACE(p.name);
    EXPECT_GT(p.infeasibility_margin, 0.0);
    if (p.certificate.size() == 0) continue;
    EXPECT_EQ((p.M.transpose() * p.certificate).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(p.infeasibility_margin, cat::certificate_margin(p.certificate, p.q));
  }
}

// At or above an infeasibility margin the natural map cannot tell: M = [−1], q = [−1] has no
// solution, but z = −½ gives w = −½, |min(z, w)| = ½ = ½ ‖q‖∞, and the shared rule accepts it at
// tolerance ½ (componentwise ½ / (1 + ½) = ⅓). Newton's merit minimisation finds exactly that
// point, and reports `solved`: the rule at work, not a false success of the backend — why the
// property test asserts "never solved" only below each problem's margin.
TEST(LcpCatalogue, AtItsMarginAnInfeasibleProblemHasAToleranceSolution) {
  const problem p = cat::infeasible_problems().front();
  ASSERT_EQ(p.name, "infeasible_minus_one");
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(1, -0.5);
  EXPECT_TRUE(independently_solves(p.M, p.q, z, p.infeasibility_margin));
  EXPECT_FALSE(independently_solves(p.M, p.q, z, 0.999 * p.infeasibility_margin));
  EXPECT_TRUE(nsts::lcp_residual(p.M, p.q, z).within(0.5));
  nsts::newton_lcp<> newton;
  newton.tolerance = 0.5;
  Eigen::VectorXd zn;
  const nsts::lcp_report r = newton.solve(p.M, p.q, zn);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(zn(0), -0.5);
  newton.tolerance = 0.49;
  zn.resize(0);
  EXPECT_NE(newton.solve(p.M, p.q, zn).status, lcp_status::solved);
}

// roundoff_limited on a legitimately ill-conditioned problem: W = I − (1 − δ) vvᵀ with v > 0 a
// unit vector, δ = 1e-10, is symmetric positive definite (eigenvalues 1, …, 1, δ; condition
// 1e10), so the LCP has one solution; q = (−1, …, ½) has vᵀq < 0, and the solution
// z = −(I − vvᵀ) q − (vᵀq / δ) v is positive and about 1e9 against ‖q‖∞ = 1. Computing
// w = W z + q sums terms of 1e9 down to O(1): a round-off of about 1e-7 that no double z avoids.
// The componentwise measure sees 1e-16 (round-off of z's own size), the data-relative one 1e-7 >
// 1e-10: every exact backend reports `roundoff_limited` and returns that z (the old rule called
// it solved).
TEST(RoundoffLimited, HugeSolutionOfAnIllConditionedProblem) {
  const Eigen::Index n = 6;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  v.normalize();
  const double delta = 1e-10;
  const Eigen::MatrixXd W = Eigen::MatrixXd::Identity(n, n) - (1.0 - delta) * v * v.transpose();
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1.0, 0.5);
  ASSERT_LT(v.dot(q), 0.0);
  const Eigen::VectorXd exact =
      -(q - v * v.dot(q)) - (v.dot(q) / delta) * v;  // the unique solution (all positive)
  ASSERT_GT(exact.minCoeff(), 1e8);
  const auto check = [&](const nsts::lcp_report& r, const Eigen::VectorXd& z, const char* who) {
    SCOPED_TRACE(who);
    EXPECT_EQ(r.status, lcp_status::roundoff_limited) << nsts::to_string(r.status);
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(z.size(), n);
    EXPECT_LE(r.residual_scaled, 1e-15);
    EXPECT_GT(r.residual, 1e-9);
    EXPECT_LE((z - exact).cwiseAbs().maxCoeff(), 1e-4 * exact.maxCoeff()) << "z is the candidate";
    EXPECT_FALSE(independently_solves(W, q, z, 1e-10));
  };
  Eigen::VectorXd z;
  check(nsts::enumerative_lcp<>{}.solve(W, q, z), z, "enumerative");
  z.resize(0);
  check(nsts::lemke_lcp<>{}.solve(W, q, z), z, "lemke");
  z.resize(0);
  check(nsts::block_pivoting_lcp{}.solve(W, q, z), z, "block pivoting");
  z.resize(0);
  check(as_sparse<nsts::block_pivoting_lcp>{}.solve(W, q, z), z, "block pivoting, sparse");
  // With a tolerance above that round-off it is a solution.
  nsts::enumerative_lcp<> loose;
  loose.tolerance = 1e-5;
  z.resize(0);
  EXPECT_EQ(loose.solve(W, q, z).status, lcp_status::solved);
}

TEST(SiconosCollection, ClassesMatchTheReadme) {
  if (!shared_dir_present()) GTEST_SKIP() << "no Siconos files in " << NSTS_SHARED_LCP_DIR;
  for (const siconos_file& f : siconos_files) {
    const problem p = siconos_problem(f);
    ASSERT_FALSE(p.name.empty()) << f.file;
    const std::string name = f.file;
    for (const char* s : {"ortiz", "exp_murty.", "exp_murty2"}) {
      if (name.find(s) != std::string::npos) {
        EXPECT_TRUE(p.has(cat::p_matrix)) << name;
      }
    }
    for (const char* s : {"mmc", "deudeu", "trivial"}) {
      if (name.find(s) != std::string::npos) {
        EXPECT_TRUE(p.has(cat::symmetric | cat::positive_definite)) << name;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Unit checks of lemke_lcp.

using lemke = nsts::lemke_lcp<>;

TEST(LemkeLcp, PivotCountsOnHandProblems) {
  lemke solver;
  Eigen::VectorXd z;
  // n = 1, W = 2, q = −3: z₀ enters (w leaves), z enters (z₀ leaves): 2 pivots, z = 1.5.
  nsts::lcp_report r =
      solver.solve(Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::VectorXd::Constant(1, -3.0), z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(z(0), 1.5);
  // W = [[2, 1], [1, 2]], q = (−5, −6): pivot 1, z₀ = 6 enters, w₂ leaves; pivot 2, z₂ enters,
  // w₁ reaches 0 at z₂ = 1 first (z₀ = 6 − 2z₂ is still 4): w₁ leaves; pivot 3, z₁ enters with
  // z₂ = z₁ + 1, z₀ = 4 − 3z₁: z₀ leaves at z₁ = 4/3. 3 pivots, z = (4/3, 7/3).
  Eigen::MatrixXd W(2, 2);
  W << 2.0, 1.0, 1.0, 2.0;
  Eigen::VectorXd q(2);
  q << -5.0, -6.0;
  z.resize(0);
  r = solver.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NEAR(z(0), 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(z(1), 7.0 / 3.0, 1e-15);
  // q ≥ 0: z = 0, no pivot, whatever W.
  z.resize(0);
  r = solver.solve(-W, Eigen::VectorXd::Zero(2), z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(z, Eigen::VectorXd::Zero(2));
  // n = 0.
  z.resize(3);
  r = solver.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(z.size(), 0);
}

// Near-ties in the ratio test: with W diagonal and one qᵢ of round-off size next to an O(1) one,
// the first pivot leaves z₀ = 1.5 and the row of wᵢ at 1.5 − |qᵢ|, within the 1e-12 tie band, so
// z₀ may leave one pivot before wᵢ does and the terminal basis has wᵢ = qᵢ < 0: 100 % of the
// componentwise residual. (Met in a three-ball RK–Moreau run: W = I, q = (−1.5, −2.33e-13).)
// The support correction must solve these; the answer is independent: zᵢ = −qᵢ / Wᵢᵢ.
template <class Solver>
void expect_diagonal_near_ties_solved(const Solver& solver) {
  const double tiny[] = {2.3314683517128287e-13, 1e-13, 5e-16, 1e-300};
  for (const double t : tiny) {
    for (const Eigen::Index big : {0, 1}) {
      SCOPED_TRACE("tiny = " + std::to_string(t) + ", O(1) entry at " + std::to_string(big));
      Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2, 2);
      W.diagonal() << 1.0, 1.0;
      Eigen::VectorXd q = Eigen::VectorXd::Constant(2, -t);
      q(big) = -1.5;
      Eigen::VectorXd z;
      nsts::lcp_report r = solver.solve(W, q, z);
      EXPECT_EQ(r.status, lcp_status::solved) << "residual " << r.residual;
      EXPECT_EQ(z, -q);
      // A non-unit diagonal and a third contact at exactly zero.
      Eigen::MatrixXd W3 = Eigen::MatrixXd::Zero(3, 3);
      W3.diagonal() << 2.0, 0.5, 4.0;
      Eigen::VectorXd q3(3);
      q3 << -t, -t, 0.0;
      q3(big) = -3.0;
      z.resize(0);
      r = solver.solve(W3, q3, z);
      EXPECT_EQ(r.status, lcp_status::solved) << "residual " << r.residual;
      ASSERT_EQ(z.size(), 3);
      for (Eigen::Index i = 0; i < 3; ++i) {
        const double exact = -q3(i) / W3(i, i);
        EXPECT_NEAR(z(i), exact, 1e-15 * std::abs(exact)) << "i = " << i;
      }
    }
  }
}

TEST(LemkeLcp, NearTiesInTheRatioTestStillSolve) {
  expect_diagonal_near_ties_solved(lemke{});
  expect_diagonal_near_ties_solved(nsts::lemke_lcp<3>{});
}

// A chain of near-ties: k resting contacts of a column of balls (W tridiagonal, the ground row
// 1 on the diagonal, the others 2) whose only load is a round-off-size q₀ = −t, next to an
// independent impact (W = 2, q = −0.22). z₀ enters at 0.22, every row of the chain ties with its
// row within 1e-12, and z₀ leaves at once; each support correction then finds one more link of
// the chain (w₁ < 0 once z₀ > 0, and so on), none of the intermediate ones lowering the
// residual. Independent answer: zᵢ = t·(k − i) on the chain (W z = t e₀ by substitution), 0.11
// for the impact. (Met in a five-ball RK–Moreau run: t = 1.02e-13, k = 2.)
template <class Solver>
void expect_near_tie_chain_solved(const Solver& solver) {
  for (const double t : {1.0183354159920555e-13, 1e-15, 1e-300}) {
    for (Eigen::Index k = 2; k <= 6; ++k) {
      SCOPED_TRACE("t = " + std::to_string(t) + ", chain of " + std::to_string(k));
      const Eigen::Index n = k + 1;
      Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
      for (Eigen::Index i = 0; i < k; ++i) {
        W(i, i) = i == 0 ? 1.0 : 2.0;
        if (i + 1 < k) W(i, i + 1) = W(i + 1, i) = -1.0;
      }
      W(k, k) = 2.0;
      Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
      q(0) = -t;
      q(k) = -0.21993973169281347;
      Eigen::VectorXd z;
      const nsts::lcp_report r = solver.solve(W, q, z);
      EXPECT_EQ(r.status, lcp_status::solved) << "residual " << r.residual;
      ASSERT_EQ(z.size(), n);
      for (Eigen::Index i = 0; i < k; ++i) {
        const double exact = t * static_cast<double>(k - i);
        EXPECT_NEAR(z(i), exact, 1e-14 * exact) << "i = " << i;
      }
      EXPECT_NEAR(z(k), -q(k) / 2.0, 1e-16);
    }
  }
}

TEST(LemkeLcp, ChainsOfNearTiesStillSolve) {
  expect_near_tie_chain_solved(lemke{});
  expect_near_tie_chain_solved(nsts::lemke_lcp<7>{});
}

// Murty's matrix M (1 on the diagonal, 2 above), d = e.
//
// q = −e: every ratio of the first pivot ties; the lexicographic rule compares the rows
// (qᵢ, eᵢᵀ)/dᵢ and the smallest is the last row (its first nonzero B⁻¹ entry comes latest), so
// z₀ = 1 enters and wₙ leaves. Then zₙ enters: wₙ = zₙ + z₀ − 1 = 0 gives z₀ = 1 − zₙ, and the
// other rows wᵢ = 2zₙ + z₀ − 1 = zₙ grow, so z₀ leaves at zₙ = 1. Two pivots, z = eₙ.
//
// qᵢ = −(2ⁿ⁺¹ − 2ⁱ): N(n) = 2ⁿ pivots. N(1) = 2. For n > 1 the first pivot is on row 1 (q₁ is
// the most negative) and while zₙ = 0 the row of wₙ reads wₙ = z₀ − 2ⁿ. Writing z₀ = 2ⁿ + z₀',
// rows 1..n−1 become exactly Lemke's tableau for (M_{n−1}, q^{(n−1)}) with artificial variable
// z₀' (since −(2ⁿ⁺¹ − 2ⁱ) + 2ⁿ = −(2ⁿ − 2ⁱ)), and wₙ = z₀'. So the method follows the whole
// (n−1)-path, except that its last pivot, where z₀' would leave at 0, makes wₙ leave instead:
// N(n−1) pivots. Now zₙ enters; wₙ = zₙ + z₀ − 2ⁿ = 0 gives z₀ = 2ⁿ − zₙ, and rows 1..n−1 see
// zₙ in the place of z₀' (2zₙ + z₀ = zₙ + 2ⁿ): the (n−1)-path is retraced backwards, with zₙ
// rising from 0 back to its start value 2ⁿ − 2 (N(n−1) − 1 pivots, the first being the entry
// of zₙ), and one more pivot, on the primary ray of the (n−1)-problem, takes zₙ to 2ⁿ, where z₀
// leaves. N(n) = 2N(n−1) = 2ⁿ, z = 2ⁿ eₙ. (K. G. Murty, Computational complexity of
// complementary pivot methods, Math. Programming Study 7, 1978.)
TEST(LemkeLcp, MurtyExampleTakesTwoToTheNPivots) {
  lemke solver;
  for (Eigen::Index n = 4; n <= 10; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const problem e = cat::murty(n, false), x = cat::murty(n, true);
    Eigen::VectorXd z;
    nsts::lcp_report r = solver.solve(e.M, e.q, z);
    EXPECT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(r.iterations, 2);
    EXPECT_EQ(z, e.solution);
    z.resize(0);
    r = solver.solve(x.M, x.q, z);
    EXPECT_EQ(r.status, lcp_status::solved);
    EXPECT_EQ(r.iterations, 1 << n);
    EXPECT_EQ(z, x.solution);
  }
  // The default pivot bound still lets n = 13 finish.
  const problem x13 = cat::murty(13, true);
  Eigen::VectorXd z;
  const nsts::lcp_report r = solver.solve(x13.M, x13.q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 8192);
  EXPECT_EQ(solver.pivot_limit(13), 8192);
}

TEST(LemkeLcp, DefaultPivotBound) {
  const lemke solver;
  EXPECT_EQ(solver.pivot_limit(1), 8192);
  EXPECT_EQ(solver.pivot_limit(80), 8192);
  EXPECT_EQ(solver.pivot_limit(1000), 100100);
  lemke capped;
  capped.max_pivots = 7;
  EXPECT_EQ(capped.pivot_limit(1000), 7);
}

TEST(LemkeLcp, RayTermination) {
  const lemke solver;
  // M = [−1], q = [−1]: w = −z + z₀ − 1. z₀ = 1 enters (w leaves); then z enters and
  // z₀ = 1 + z + w grows with it, nothing blocks: a ray after 1 pivot.
  Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 5.0);
  nsts::lcp_report r =
      solver.solve(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::VectorXd::Constant(1, -1.0), z);
  EXPECT_EQ(r.status, lcp_status::ray_termination);
  EXPECT_EQ(r.iterations, 1);
  ASSERT_EQ(z.size(), 1);
  EXPECT_TRUE(z.allFinite());
  for (const problem& p : cat::infeasible_problems()) {
    z.resize(0);
    r = solver.solve(p.M, p.q, z);
    EXPECT_EQ(r.status, lcp_status::ray_termination) << p.name;
    EXPECT_TRUE(z.allFinite()) << p.name;
  }
  // Copositive-plus (here positive semidefinite) and infeasible: the ray is the proof, and
  // Lemke finds it on every problem of the infeasible family.
  for (const problem& p : cat::infeasible_psd_family()) {
    z.resize(0);
    r = solver.solve(p.M, p.q, z);
    EXPECT_EQ(r.status, lcp_status::ray_termination) << p.name;
    EXPECT_TRUE(z.allFinite()) << p.name;
  }
}

// A ray proves nothing outside the copositive-plus class. W = [[0, 1], [1, 0]] is copositive
// (xᵀWx = 2x₁x₂ ≥ 0 for x ≥ 0) but not copositive-plus (x = e₁: xᵀWx = 0, (W + Wᵀ)x = (0, 2)
// ≠ 0). With q = (−1, −1) the LCP has the solution z = (1, 1), w = 0 (its only one: z₁ > 0 forces
// w₁ = z₂ − 1 = 0, and z₁ = 0 leaves w₂ = −1). Lemke on w = Wz + z₀e + q: z₀ = 1 enters and
// one of w₁, w₂ leaves (a tie), say w₂, so z₀ = 1 − z₁ + w₂; its complement z₂ enters, and along
// it w₁ = z₂ − z₁ + w₂ = z₂ grows while z₀ stays 1: nothing blocks, a secondary ray after the
// first pivot (the other tie is the mirror image). Enumeration finds the solution.
TEST(LemkeLcp, RayTerminationOnACopositiveProblemWithASolution) {
  Eigen::Matrix2d W;
  W << 0.0, 1.0, 1.0, 0.0;
  const Eigen::Vector2d q(-1.0, -1.0);
  Eigen::VectorXd z;
  const nsts::lcp_report r = lemke{}.solve(W, q, z);
  EXPECT_EQ(r.status, lcp_status::ray_termination);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(z.allFinite());
  Eigen::VectorXd ze;
  ASSERT_EQ(nsts::enumerative_lcp<>{}.solve(W, q, ze).status, lcp_status::solved);
  EXPECT_EQ(ze, Eigen::Vector2d(1.0, 1.0));
  EXPECT_TRUE(independently_solves(W, q, ze, 0.0));
}

// The floating-point caveat of lemke_lcp.hpp: a symmetric positive definite W (a P-matrix,
// which never reaches a ray in exact arithmetic) so nearly singular that the entering column's
// entries fall below the pivot tolerance: W = I − (1 − δ) vvᵀ, δ = 1e-12, v ∝ (1, 1.2, …, 2),
// q = (−1, …, ½) (vᵀq < 0: the solution is about 1e11). Lemke stops on a ray that proves
// nothing; enumeration finds the solution to round-off (roundoff_limited, as in
// RoundoffLimited.HugeSolutionOfAnIllConditionedProblem).
TEST(LemkeLcp, NumericalRayOnANearlySingularPositiveDefiniteMatrix) {
  const Eigen::Index n = 6;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  v.normalize();
  const Eigen::MatrixXd W = Eigen::MatrixXd::Identity(n, n) - (1.0 - 1e-12) * v * v.transpose();
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1.0, 0.5);
  ASSERT_EQ(Eigen::LLT<Eigen::MatrixXd>(W).info(), Eigen::Success);
  Eigen::VectorXd z;
  EXPECT_EQ(lemke{}.solve(W, q, z).status, lcp_status::ray_termination);
  EXPECT_TRUE(z.allFinite());
  Eigen::VectorXd ze;
  EXPECT_EQ(nsts::enumerative_lcp<>{}.solve(W, q, ze).status, lcp_status::roundoff_limited);
  EXPECT_GT(ze.minCoeff(), 1e10);
}

TEST(LemkeLcp, PivotBoundReached) {
  lemke solver;
  solver.max_pivots = 10;
  const problem x = cat::murty(6, true);  // needs 64 pivots
  Eigen::VectorXd z;
  const nsts::lcp_report r = solver.solve(x.M, x.q, z);
  EXPECT_EQ(r.status, lcp_status::iteration_limit);
  EXPECT_EQ(r.iterations, 10);
  ASSERT_EQ(z.size(), 6);
  EXPECT_TRUE(z.allFinite());
  EXPECT_NEAR(r.residual, nsts::lcp_residual(x.M, x.q, z).relative, 1e-15);
  EXPECT_NEAR(r.residual_scaled, nsts::lcp_residual(x.M, x.q, z).scaled, 1e-15);
  solver.max_pivots = 64;  // exactly enough
  z.resize(0);
  EXPECT_EQ(solver.solve(x.M, x.q, z).status, lcp_status::solved);
}

TEST(LemkeLcp, FixedBoundAboveItsSizeIsNotApplicable) {
  const nsts::lemke_lcp<4> solver;
  const problem p = cat::delassus_spd(5, 11);
  Eigen::VectorXd z = Eigen::VectorXd::Constant(2, 3.0);
  const nsts::lcp_report r = solver.solve(p.M, p.q, z);
  EXPECT_EQ(r.status, lcp_status::not_applicable);
  EXPECT_EQ(z, Eigen::VectorXd::Constant(2, 3.0)) << "z is left untouched";
  const problem p4 = cat::delassus_spd(4, 12);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> z4;
  EXPECT_EQ(solver.solve(p4.M, p4.q, z4).status, lcp_status::solved);
  EXPECT_TRUE(is_solution(p4.M, p4.q, z4, 1e-10));
}

/// Forbids Eigen heap allocations while alive (EIGEN_RUNTIME_NO_MALLOC, checked by eigen_assert,
/// which this file makes live and throwing).
struct no_heap {
  no_heap() { Eigen::internal::set_is_malloc_allowed(false); }
  ~no_heap() { Eigen::internal::set_is_malloc_allowed(true); }
  no_heap(const no_heap&) = delete;
  no_heap& operator=(const no_heap&) = delete;
};

TEST(LemkeLcp, FixedBoundNeverAllocates) {
  const problem x = cat::murty(6, true);
  const Eigen::Matrix<double, 6, 6> M = x.M;
  const Eigen::Matrix<double, 6, 1> q = x.q;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> z;
  const nsts::lemke_lcp<6> solver;
  nsts::lcp_report r;
  {
    const no_heap guard;
    r = solver.solve(M, q, z);                            // cold: tableau, ratio tests, refinement
    const nsts::lcp_report warm = solver.solve(M, q, z);  // warm start: LU of the support
    EXPECT_EQ(warm.iterations, 0);
  }
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 64);
  EXPECT_EQ(Eigen::VectorXd(z), x.solution);
  // The guard works: a dynamic allocation under it throws.
  EXPECT_THROW(
      {
        const no_heap guard;
        Eigen::VectorXd v(100);
        v.setZero();
      },
      std::logic_error);
}

// reserve(n) sizes the dynamic workspace ahead: solves of size ≤ n then allocate nothing (z of
// the right size is the caller's); without it the first solve grows the workspace.
TEST(LemkeLcp, ReserveSizesTheDynamicWorkspaceAhead) {
  const problem p = cat::delassus_spd(20, 21);
  const problem small = cat::delassus_spd(7, 8);
  Eigen::VectorXd z(20), zs(7);
  {
    const lemke fresh;
    EXPECT_THROW(
        {
          const no_heap guard;
          fresh.solve(p.M, p.q, z);
        },
        std::logic_error)
        << "an unreserved dynamic Lemke grows its workspace on its first solve";
  }
  const lemke solver;
  solver.reserve(20);
  solver.reserve(5);  // never shrinks
  nsts::lcp_report r, rs;
  {
    const no_heap guard;
    z.setZero();
    r = solver.solve(p.M, p.q, z);
    zs.setZero();
    rs = solver.solve(small.M, small.q, zs);
  }
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_TRUE(is_solution(p.M, p.q, z, 1e-10));
  EXPECT_EQ(rs.status, lcp_status::solved);
  EXPECT_TRUE(is_solution(small.M, small.q, zs, 1e-10));
  // The same answer as a solver that grew on its own.
  Eigen::VectorXd z2;
  EXPECT_EQ(lemke{}.solve(p.M, p.q, z2).status, lcp_status::solved);
  EXPECT_EQ(z, z2);
  EXPECT_THROW(solver.reserve(-1), std::invalid_argument);
  nsts::lemke_lcp<6>{}.reserve(100);  // a fixed bound has no workspace: nothing to do
}

TEST(LemkeLcp, WarmStart) {
  const lemke solver;
  const problem p = cat::delassus_spd(50, 550);
  Eigen::VectorXd cold;
  const nsts::lcp_report rc = solver.solve(p.M, p.q, cold);
  ASSERT_EQ(rc.status, lcp_status::solved);
  EXPECT_GT(rc.iterations, 0);
  // From the solution: its support is verified, no pivot.
  Eigen::VectorXd z = cold;
  nsts::lcp_report r = solver.solve(p.M, p.q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LE((z - cold).cwiseAbs().maxCoeff(), 1e-12);
  // From a wrong support: falls back to the cold run, same answer and pivots.
  z = garbage_start(50);
  r = solver.solve(p.M, p.q, z);
  EXPECT_EQ(r.status, lcp_status::solved);
  EXPECT_EQ(r.iterations, rc.iterations);
  EXPECT_EQ(z, cold);
  // From a NaN or wrong-sized start: ignored.
  z = Eigen::VectorXd::Constant(50, nan);
  EXPECT_EQ(solver.solve(p.M, p.q, z).iterations, rc.iterations);
  z = Eigen::VectorXd::Ones(7);
  EXPECT_EQ(solver.solve(p.M, p.q, z).iterations, rc.iterations);
  EXPECT_EQ(z, cold);
}

TEST(LemkeLcp, CoveringVector) {
  const problem p = cat::dominant_p_matrix(10, 301);
  lemke solver;
  solver.covering = Eigen::VectorXd::LinSpaced(10, 0.5, 5.0);
  Eigen::VectorXd z;
  EXPECT_EQ(solver.solve(p.M, p.q, z).status, lcp_status::solved);
  EXPECT_TRUE(is_solution(p.M, p.q, z, 1e-10));
  EXPECT_LE((z - p.solution).cwiseAbs().maxCoeff(), 1e-9);
  for (const Eigen::VectorXd& bad :
       {Eigen::VectorXd(Eigen::VectorXd::Ones(9)), Eigen::VectorXd(Eigen::VectorXd::Zero(10)),
        Eigen::VectorXd(Eigen::VectorXd::Constant(10, nan))}) {
    solver.covering = bad;
    z = Eigen::VectorXd::Constant(10, 4.0);
    EXPECT_EQ(solver.solve(p.M, p.q, z).status, lcp_status::bad_input);
    EXPECT_EQ(z, Eigen::VectorXd::Zero(10));
  }
}

TEST(LemkeLcp, BadInput) {
  const lemke solver;
  Eigen::VectorXd z = Eigen::VectorXd::Constant(3, nan);
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(3, 3);
  W(1, 2) = nan;
  nsts::lcp_report r = solver.solve(W, -Eigen::VectorXd::Ones(3), z);
  EXPECT_EQ(r.status, lcp_status::bad_input);
  EXPECT_EQ(z, Eigen::VectorXd::Zero(3));
  r = solver.solve(Eigen::MatrixXd::Identity(3, 2), -Eigen::VectorXd::Ones(3), z);
  EXPECT_EQ(r.status, lcp_status::bad_input);
  EXPECT_EQ(z, Eigen::VectorXd::Zero(3));
}

TEST(LemkeLcp, SiconosOutcomes) {
  if (!shared_dir_present()) GTEST_SKIP() << "no Siconos files in " << NSTS_SHARED_LCP_DIR;
  const lemke solver;
  for (const siconos_file& f : siconos_files) {
    const problem p = read_lcp(f.file);
    ASSERT_FALSE(p.name.empty()) << f.file;
    Eigen::VectorXd z;
    const nsts::lcp_report r = solver.solve(p.M, p.q, z);
    EXPECT_EQ(r.status, f.lemke) << f.file << ": " << nsts::to_string(r.status);
    EXPECT_TRUE(z.allFinite()) << f.file;
    if (f.lemke == lcp_status::solved) {
      EXPECT_TRUE(is_solution(p.M, p.q, z, 1e-10)) << f.file;
    }
  }
  // CPS_3: the ray comes right after the first pivot.
  const problem cps3 = read_lcp("siconos_CPS_3.lcp");
  Eigen::VectorXd z;
  EXPECT_EQ(solver.solve(cps3.M, cps3.q, z).iterations, 1);
}

}  // namespace
