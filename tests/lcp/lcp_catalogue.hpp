#pragma once
// The catalogue of LCP test problems for the backend contract suite (contract_test.cpp):
// deterministic generators, each problem tagged with the matrix classes it belongs to and, where
// known, a solution and an error bound. Every class claim is proved in the generator's comment;
// the contract suite re-checks the cheap ones numerically.
//
// The problem is always  w = M z + q,  0 ≤ z ⊥ w ≥ 0.
//
// Randomness: std::mt19937's output sequence is fixed by the standard, but the standard
// distributions are not, so uniform numbers are made here from the raw 32-bit output: the same
// problems on every platform.

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace nsts_test {
namespace lcp_catalogue {

/// Properties of a catalogue problem (bit flags; a problem carries every one that holds).
enum property : unsigned {
  trivial = 1u << 0,                // q ≥ 0: z = 0 solves whatever M is
  p_matrix = 1u << 1,               // every principal minor > 0: one solution for every q
  symmetric = 1u << 2,              // M = Mᵀ
  positive_definite = 1u << 3,      // xᵀMx > 0 for x ≠ 0 (M symmetric or not)
  positive_semidefinite = 1u << 4,  // xᵀMx ≥ 0 (symmetric or not, possibly singular)
  singular = 1u << 5,               // det M = 0
  ill_conditioned = 1u << 6,        // cond₂(M) ≥ 1e6
  diagonally_dominant = 1u << 7,    // positive diagonal, strictly row diagonally dominant
  degenerate = 1u << 8,             // zero components of q, ties in a ratio test
  solvable = 1u << 9,               // a solution exists (proved by the generator)
  infeasible = 1u << 10,            // no solution exists (proved by the generator)
  delassus = 1u << 11,              // M = Gᵀ M_mass⁻¹ G with G and M_mass stored
};

/// One LCP with what is known about it.
struct problem {
  std::string name;
  Eigen::MatrixXd M;
  Eigen::VectorXd q;
  unsigned properties = 0;
  /// A known solution (the only one when M is a P-matrix), or empty.
  Eigen::VectorXd solution;
  /// When positive: every z satisfies ‖z − z*‖∞ ≤ error_factor · ‖min(z, Mz + q)‖∞ (proved for
  /// the problem's class, see error_factor_spd and error_factor_dominant); 0: no bound known.
  double error_factor = 0.0;
  /// For Delassus problems: the constraint Jacobian G (dof × contacts) and the diagonal mass.
  Eigen::MatrixXd G;
  Eigen::VectorXd mass;
  /// For infeasible problems with a Farkas vector: e ≥ 0, e ≠ 0, Mᵀe = 0, eᵀq < 0
  /// (infeasible_psd); empty otherwise.
  Eigen::VectorXd certificate;
  /// For infeasible problems: the infeasibility margin, proved in the generator — for every
  /// tol below it no z (of any sign) has |min(zᵢ, wᵢ)| ≤ tol ‖q‖∞ for every i, so no acceptance
  /// test of that form may pass. At or above it one may: infeasibility measured by the natural
  /// map is a matter of degree. 0 for feasible problems.
  double infeasibility_margin = 0.0;

  bool has(unsigned p) const { return (properties & p) == p; }
  Eigen::Index n() const { return q.size(); }
};

/// Uniform numbers from mt19937's raw output (portable, unlike std::uniform_real_distribution).
class rng {
 public:
  explicit rng(std::uint32_t seed) : gen_(seed) {}
  /// Uniform on (0, 1).
  double unit() { return (static_cast<double>(gen_()) + 0.5) / 4294967296.0; }
  /// Uniform on (lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Uniform integer in [0, n).
  Eigen::Index index(Eigen::Index n) {
    return std::min<Eigen::Index>(n - 1,
                                  static_cast<Eigen::Index>(unit() * static_cast<double>(n)));
  }
  Eigen::MatrixXd matrix(Eigen::Index rows, Eigen::Index cols, double lo, double hi) {
    Eigen::MatrixXd A(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) A(i, j) = uniform(lo, hi);
    return A;
  }
  Eigen::VectorXd vector(Eigen::Index n, double lo, double hi) { return matrix(n, 1, lo, hi); }

 private:
  std::mt19937 gen_;
};

/// Error bound for a symmetric positive definite M with λ_min(M) ≥ lambda_min. Derivation
/// (after Pang 1987): let r = z − u, u = max(0, z − w) the projection of z − F(z), F(z) = Mz + q.
/// The projection gives (z* − u)ᵀ(F(z) − r) ≥ 0, the solution z* gives (u − z*)ᵀF(z*) ≥ 0; adding,
/// (z − z*)ᵀM(z − z*) ≤ (1 + ‖M‖₂) ‖r‖₂ ‖z − z*‖₂, so ‖z − z*‖₂ ≤ (1 + ‖M‖₂)/λ_min ‖r‖₂. With
/// ‖M‖₂ ≤ ‖M‖∞ (symmetric M) and ‖r‖₂ ≤ √n ‖r‖∞ the factor is √n (1 + ‖M‖∞)/λ_min.
inline double error_factor_spd(const Eigen::MatrixXd& M, double lambda_min) {
  const double norm_inf = M.cwiseAbs().rowwise().sum().maxCoeff();
  return std::sqrt(static_cast<double>(M.rows())) * (1.0 + norm_inf) / lambda_min;
}

/// Error bound for a P-matrix (Mathias & Pang, Linear Algebra Appl. 132 (1990) 123–136):
/// ‖z − z*‖∞ ≤ (1 + ‖M‖∞)/c(M) ‖r‖∞ with c(M) = min_{‖x‖∞=1} max_i xᵢ(Mx)ᵢ. For a strictly row
/// diagonally dominant M with positive diagonal, choosing i with |xᵢ| = 1 gives
/// xᵢ(Mx)ᵢ ≥ mᵢᵢ − Σ_{j≠i} |mᵢⱼ|, so c(M) ≥ δ, the smallest dominance margin.
inline double error_factor_dominant(const Eigen::MatrixXd& M) {
  double delta = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    delta = std::min(delta, 2.0 * M(i, i) - M.row(i).cwiseAbs().sum());
  return (1.0 + M.cwiseAbs().rowwise().sum().maxCoeff()) / delta;
}

/// q from a planted solution: w* = q + M z*, with z* on `support` and w* off it (both
/// uniform in [0.5, 1.5]); `both_zero` indices of the support get z*ᵢ = w*ᵢ = 0 (degenerate).
inline void plant(problem& p, rng& r, double support_fraction, Eigen::Index both_zero = 0) {
  const Eigen::Index n = p.M.rows();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n), w = Eigen::VectorXd::Zero(n);
  Eigen::Index zeros = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (r.unit() < support_fraction) {
      if (zeros < both_zero) {
        ++zeros;  // z*ᵢ = w*ᵢ = 0
      } else {
        z(i) = r.uniform(0.5, 1.5);
      }
    } else {
      w(i) = r.uniform(0.5, 1.5);
    }
  }
  p.q = w - p.M * z;
  p.solution = z;
}

// ---------------------------------------------------------------------------------------------
// Trivial and diagonal problems.

/// q ≥ 0 (with zero components) and an arbitrary M (entries in [−1, 1]: in general neither P nor
/// PSD), and a variant q = 0 with two equal rows of M: z = 0 solves both.
inline std::vector<problem> trivial_problems() {
  std::vector<problem> out;
  std::uint32_t seed = 101;
  for (Eigen::Index n : {1, 3, 8, 30}) {
    rng r(seed++);
    problem p;
    p.name = "trivial_n" + std::to_string(n);
    p.M = r.matrix(n, n, -1.0, 1.0);
    p.q = r.vector(n, 0.0, 1.0);
    p.q(0) = 0.0;
    p.properties = trivial | solvable | degenerate;
    p.solution = Eigen::VectorXd::Zero(n);
    out.push_back(p);
  }
  rng r(seed);
  problem p;
  p.name = "trivial_zero_q_equal_rows";
  p.M = r.matrix(5, 5, -1.0, 1.0);
  p.M.row(3) = p.M.row(1);
  p.q = Eigen::VectorXd::Zero(5);
  p.properties = trivial | solvable | degenerate | singular;
  p.solution = Eigen::VectorXd::Zero(5);
  out.push_back(p);
  return out;
}

/// Positive diagonal M: zᵢ = max(0, −qᵢ)/mᵢᵢ, unique (a diagonal matrix with positive diagonal
/// is symmetric positive definite, hence P).
inline std::vector<problem> diagonal_problems() {
  std::vector<problem> out;
  std::uint32_t seed = 201;
  for (Eigen::Index n : {1, 3, 10}) {
    rng r(seed++);
    problem p;
    p.name = "diagonal_n" + std::to_string(n);
    const Eigen::VectorXd d = r.vector(n, 0.1, 10.0);
    p.M = d.asDiagonal();
    p.q = r.vector(n, -1.0, 1.0);
    if (n == 1) p.q(0) = -0.75;  // the one-contact problem has an active contact
    p.solution = (-p.q).cwiseMax(0.0).cwiseQuotient(d);
    p.properties = p_matrix | symmetric | positive_definite | diagonally_dominant | solvable;
    p.error_factor = error_factor_dominant(p.M);
    out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Nonsymmetric P-matrices whose symmetric part is indefinite.

/// Strictly row diagonally dominant M with positive diagonal spread over [0.1, 100] (log-
/// uniform) and off-diagonal rows summing to 0.9 mᵢᵢ in absolute value: 0.7 mᵢᵢ on the column
/// with the smallest diagonal, the rest spread with random signs. Proof of P: every principal
/// submatrix is again strictly diagonally dominant with positive diagonal, so by Gershgorin its
/// eigenvalues have positive real parts; the real ones are positive and the complex ones come in
/// conjugate pairs, hence the determinant is positive. The symmetric part is indefinite: for the
/// row i with the largest diagonal and j the smallest, ((mᵢⱼ + mⱼᵢ)/2)² ≥ (0.35 mᵢᵢ − 0.45 mⱼⱼ)²
/// exceeds mᵢᵢ mⱼⱼ once mᵢᵢ/mⱼⱼ is large (asserted in the suite). q is planted.
inline problem dominant_p_matrix(Eigen::Index n, std::uint32_t seed) {
  rng r(seed);
  problem p;
  p.name = "p_matrix_dominant_n" + std::to_string(n);
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::pow(10.0, r.uniform(-1.0, 2.0));
  p.M.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index weakest = i == 0 ? 1 : 0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i && d(j) < d(weakest)) weakest = j;
    Eigen::VectorXd off = r.vector(n, -1.0, 1.0);
    off(i) = 0.0;
    off(weakest) = 0.0;
    const double rest = off.cwiseAbs().sum();
    if (rest > 0.0) off *= 0.2 * d(i) / rest;
    off(weakest) = 0.7 * d(i);
    p.M.row(i) = off.transpose();
    p.M(i, i) = d(i);
  }
  p.properties = p_matrix | diagonally_dominant | solvable;
  p.error_factor = error_factor_dominant(p.M);
  plant(p, r, 0.5);
  return p;
}

/// Principal pivot transform of a permuted unit upper-triangular matrix: T = I + U (U strictly
/// upper triangular, entries in [−2, 2]) has every principal minor equal to 1 (its principal
/// submatrices are unit triangular); a symmetric permutation ΠTΠᵀ keeps that (its principal
/// submatrices are permuted ones of T); and the principal pivot transform on an index set α
/// (M_αα⁻¹, −M_αα⁻¹M_αᾱ; M_ᾱαM_αα⁻¹, M_ᾱᾱ − M_ᾱαM_αα⁻¹M_αᾱ) of a P-matrix is a P-matrix (Tucker
/// 1963; Cottle, Pang & Stone, Thm 4.1.3). The result is dense, neither triangular nor
/// diagonally dominant; the suite checks all 2ⁿ principal minors for n ≤ 12. q is planted.
inline problem pivot_transform_p_matrix(Eigen::Index n, std::uint32_t seed) {
  rng r(seed);
  problem p;
  p.name = "p_matrix_pivot_transform_n" + std::to_string(n);
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) T(i, j) = r.uniform(-2.0, 2.0);
  std::vector<Eigen::Index> perm(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  for (Eigen::Index i = n - 1; i > 0; --i)
    std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(r.index(i + 1))]);
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      A(i, j) = T(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
  // Pivot on α = the first ⌈n/2⌉ indices (after the permutation, a random set of T's).
  const Eigen::Index a = (n + 1) / 2, b = n - a;
  const Eigen::MatrixXd Aaa_inv = A.topLeftCorner(a, a).inverse();
  p.M.resize(n, n);
  p.M.topLeftCorner(a, a) = Aaa_inv;
  p.M.topRightCorner(a, b) = -Aaa_inv * A.topRightCorner(a, b);
  p.M.bottomLeftCorner(b, a) = A.bottomLeftCorner(b, a) * Aaa_inv;
  p.M.bottomRightCorner(b, b) =
      A.bottomRightCorner(b, b) - A.bottomLeftCorner(b, a) * Aaa_inv * A.topRightCorner(a, b);
  p.properties = p_matrix | solvable;
  plant(p, r, 0.5);
  return p;
}

inline std::vector<problem> p_matrix_problems() {
  return {dominant_p_matrix(10, 301), dominant_p_matrix(50, 302), pivot_transform_p_matrix(6, 303),
          pivot_transform_p_matrix(12, 304)};
}

// ---------------------------------------------------------------------------------------------
// Murty's exponential example.

/// Murty's upper-triangular matrix (1 on the diagonal, 2 above): every principal minor is 1
/// (unit triangular), so it is a P-matrix; M + Mᵀ = 2eeᵀ, so it is also positive semidefinite
/// (xᵀMx = (Σxᵢ)²). With `exponential`, qᵢ = −(2ⁿ⁺¹ − 2ⁱ) (i = 1..n), whose solution is
/// z = 2ⁿ eₙ (wₙ = 0, wᵢ = 2ⁱ for i < n); otherwise q = −e (all ratios tie), solution z = eₙ.
/// Lemke's pivot counts on both are derived in contract_test.cpp.
inline problem murty(Eigen::Index n, bool exponential) {
  problem p;
  p.name = std::string(exponential ? "murty_exponential_n" : "murty_minus_e_n") + std::to_string(n);
  p.M = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) p.M(i, j) = 2.0;
  p.q.resize(n);
  const double top = std::ldexp(1.0, static_cast<int>(n) + 1);
  for (Eigen::Index i = 0; i < n; ++i)
    p.q(i) = exponential ? -(top - std::ldexp(1.0, static_cast<int>(i) + 1)) : -1.0;
  p.solution = Eigen::VectorXd::Zero(n);
  p.solution(n - 1) = exponential ? std::ldexp(1.0, static_cast<int>(n)) : 1.0;
  p.properties = p_matrix | positive_semidefinite | solvable | (exponential ? 0u : degenerate);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Delassus matrices W = Gᵀ M_mass⁻¹ G.

/// Symmetric positive definite Delassus matrix of n contacts: dof = n + k (k = max(3, n/10)),
/// M_mass diagonal with masses in [1, 10], G = [D; R] with D (n × n) diagonal in [0.5, 1.5] (each
/// contact moves a light private dof) and R (k × n) dense in [−1, 1] (k shared heavy dofs couple
/// every contact). W = D M₁⁻¹ D + Rᵀ M₂⁻¹ R is dense and λ_min(W) ≥ min Dᵢᵢ²/M₁ᵢᵢ > 0 (the second
/// term is PSD): SPD by construction. q is planted (the solution is unique).
inline problem delassus_spd(Eigen::Index n, std::uint32_t seed) {
  rng r(seed);
  problem p;
  p.name = "delassus_spd_n" + std::to_string(n);
  const Eigen::Index k = std::max<Eigen::Index>(3, n / 10);
  p.mass = r.vector(n + k, 1.0, 10.0);
  p.G = Eigen::MatrixXd::Zero(n + k, n);
  double lambda_lower = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    p.G(i, i) = r.uniform(0.5, 1.5);
    lambda_lower = std::min(lambda_lower, p.G(i, i) * p.G(i, i) / p.mass(i));
  }
  p.G.bottomRows(k) = r.matrix(k, n, -1.0, 1.0);
  const Eigen::MatrixXd R = p.G.bottomRows(k);
  p.M = p.G.topRows(n).diagonal().cwiseAbs2().cwiseQuotient(p.mass.head(n)).asDiagonal();
  p.M.noalias() += R.transpose() * p.mass.tail(k).cwiseInverse().asDiagonal() * R;
  p.properties =
      p_matrix | symmetric | positive_definite | positive_semidefinite | solvable | delassus;
  p.error_factor = error_factor_spd(p.M, lambda_lower);
  plant(p, r, 0.5);
  return p;
}

/// Symmetric positive definite with condition number 1e7: W = Q diag(λ) Qᵀ, Q orthogonal (QR of a
/// random matrix), λᵢ = 10^(−7 i/(n − 1)) (the suite computes and asserts the condition number).
/// q is planted with solution entries of order one.
inline problem ill_conditioned_spd(Eigen::Index n, std::uint32_t seed) {
  rng r(seed);
  problem p;
  p.name = "ill_conditioned_spd_n" + std::to_string(n);
  const Eigen::MatrixXd Q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(r.matrix(n, n, -1.0, 1.0)).householderQ() *
      Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd lambda(n);
  for (Eigen::Index i = 0; i < n; ++i)
    lambda(i) = std::pow(10.0, -7.0 * static_cast<double>(i) / static_cast<double>(n - 1));
  p.M = Q * lambda.asDiagonal() * Q.transpose();
  p.M = 0.5 * (p.M + p.M.transpose()).eval();
  p.properties =
      p_matrix | symmetric | positive_definite | positive_semidefinite | ill_conditioned | solvable;
  p.error_factor = error_factor_spd(p.M, 0.5 * lambda.minCoeff());  // ½: round-off margin
  plant(p, r, 0.5);
  return p;
}

/// Why the redundant-contact problems below are solvable: with W = GᵀM⁻¹G and q = Gᵀb the LCP is
/// the optimality system of the projection min ½‖v − b‖²_M subject to Gᵀv ≥ 0 (v = b + M⁻¹Gz,
/// w = Gᵀv), a strictly convex problem that is feasible (v = 0) with linear constraints: it has
/// a minimiser with multipliers z ≥ 0, which solve the LCP.
inline problem delassus_from(std::string name, const Eigen::MatrixXd& G,
                             const Eigen::VectorXd& mass, const Eigen::VectorXd& b,
                             unsigned extra) {
  problem p;
  p.name = std::move(name);
  p.G = G;
  p.mass = mass;
  p.M = G.transpose() * mass.cwiseInverse().asDiagonal() * G;
  p.q = G.transpose() * b;
  p.properties = symmetric | positive_semidefinite | solvable | delassus | extra;
  return p;
}

/// Planar box (dof x, y, θ; half-width 0.5, height 0.4, mass 1) resting on the ground on 4 points
/// of its bottom edge at x-offsets aᵢ ∈ {−0.5, −1/6, 1/6, 0.5}: gᵢ = y + aᵢ sin θ − 0.2 cos θ, so
/// at θ = 0 the columns of G are (0, 1, aᵢ): rank 2 < 4 contacts, W (4 × 4) singular PSD. b is a
/// falling, sliding, spinning velocity.
inline problem box_on_ground() {
  const double width = 1.0, height = 0.4, m = 1.0;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, 4);
  const double a[4] = {-0.5, -1.0 / 6.0, 1.0 / 6.0, 0.5};
  for (Eigen::Index i = 0; i < 4; ++i) {
    G(1, i) = 1.0;
    G(2, i) = a[i];
  }
  Eigen::VectorXd mass(3);
  mass << m, m, m * (width * width + height * height) / 12.0;
  Eigen::VectorXd b(3);
  b << 0.3, -2.0, 0.7;
  return delassus_from("box_4_points", G, mass, b, singular);
}

/// Three planar boxes stacked on the ground (9 dof: x, y, θ per box), 4 contact points on each of
/// the 3 interfaces (ground–1, 1–2, 2–3): 12 contacts. Box k is shifted horizontally by sₖ; an
/// interface's points pᵢ lie where the two boxes overlap, and the gap's gradient is
/// (0, 1, pᵢ − x_upper) for the upper box and −(0, 1, pᵢ − x_lower) for the lower one. The x rows
/// of G vanish, so rank G ≤ 6 (2 per interface; the suite computes and asserts 6). With
/// `resting`, b is the velocity after one step of gravity from rest (−h g for every box): the
/// ground contacts tie (qᵢ = −h g) and the box–box ones are exactly zero (degenerate).
inline problem box_stack(bool resting) {
  const double width = 1.0, height = 0.4, m = 1.0;
  const double shift[3] = {0.0, 0.15, -0.1};
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(9, 12);
  for (Eigen::Index interface = 0; interface < 3; ++interface) {
    const Eigen::Index upper = interface, lower = interface - 1;  // lower = −1: the ground
    const double xu = shift[upper];
    const double xl = lower >= 0 ? shift[lower] : xu;
    const double left = std::max(xu, xl) - 0.5 * width, right = std::min(xu, xl) + 0.5 * width;
    for (Eigen::Index k = 0; k < 4; ++k) {
      const double pk = left + (right - left) * static_cast<double>(k) / 3.0;
      const Eigen::Index c = 4 * interface + k;
      G(3 * upper + 1, c) = 1.0;
      G(3 * upper + 2, c) = pk - xu;
      if (lower >= 0) {
        G(3 * lower + 1, c) = -1.0;
        G(3 * lower + 2, c) = -(pk - xl);
      }
    }
  }
  Eigen::VectorXd mass(9);
  for (Eigen::Index k = 0; k < 3; ++k) {
    mass.segment(3 * k, 3) << m, m, m * (width * width + height * height) / 12.0;
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(9);
  if (resting) {
    const double h_g = 1e-3 * 9.81;
    for (Eigen::Index k = 0; k < 3; ++k) b(3 * k + 1) = -h_g;
  } else {
    b << 0.1, -1.0, 0.3, -0.2, -0.4, -0.5, 0.05, 0.2, 0.8;
  }
  return delassus_from(resting ? "box_stack_resting" : "box_stack_moving", G, mass, b,
                       singular | (resting ? degenerate : 0u));
}

/// A planar body (dof x, y, θ) touching the ground, a wall and a slanted wall, each contact
/// listed twice (a contact detector reporting the same point twice): G has pairs of equal
/// columns (normal, lever arm), so W has pairs of equal rows and q pairs of equal entries: exact
/// ties in every ratio test between the twins. W (6 × 6) has rank 3.
inline problem duplicated_contacts() {
  Eigen::MatrixXd G(3, 6);
  const double columns[3][3] = {{0.0, 1.0, 0.3}, {1.0, 0.0, -0.2}, {-0.6, 0.8, 0.1}};
  for (Eigen::Index c = 0; c < 3; ++c) {
    for (Eigen::Index twin = 0; twin < 2; ++twin) {
      for (Eigen::Index d = 0; d < 3; ++d) G(d, 2 * c + twin) = columns[c][d];
    }
  }
  Eigen::VectorXd mass(3);
  mass << 2.0, 2.0, 0.25;
  Eigen::VectorXd b(3);
  b << -1.0, -2.0, 0.5;
  return delassus_from("duplicated_contacts", G, mass, b, singular | degenerate);
}

inline std::vector<problem> delassus_psd_problems() {
  return {box_on_ground(), box_stack(false), box_stack(true), duplicated_contacts()};
}

/// Degenerate problems with a positive definite M = BBᵀ + ½I (B entries in [−1, 1], n = 8):
/// q = (−1, −1, −1, −1, 0, 0, 0, 0) (four-way tie in the first ratio test, zero components), and
/// a planted solution with two indices where zᵢ = wᵢ = 0 (no strict complementarity).
inline std::vector<problem> degenerate_spd_problems() {
  std::vector<problem> out;
  rng r(401);
  const Eigen::Index n = 8;
  const Eigen::MatrixXd B = r.matrix(n, n, -1.0, 1.0);
  problem p;
  p.M = B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  p.properties =
      p_matrix | symmetric | positive_definite | positive_semidefinite | degenerate | solvable;
  p.error_factor = error_factor_spd(p.M, 0.5);
  p.name = "degenerate_spd_ties";
  p.q = Eigen::VectorXd::Zero(n);
  p.q.head(4).setConstant(-1.0);
  out.push_back(p);
  p.name = "degenerate_spd_weak_complementarity";
  plant(p, r, 0.75, 2);
  out.push_back(p);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Infeasible problems.

/// Problems without a solution, with their infeasibility margins (problem::infeasibility_margin;
/// t = tol ‖q‖∞ = tol here):
/// - M = [−1], q = [−1]: w = −z − 1 < 0 for every z ≥ 0. Margin ½: z ≥ −t and w = −z − 1 ≥ −t
///   need t − 1 ≥ −t; at tol = ½, z = −½ has w = −½ and passes.
/// - M = [[0, 1], [−1, 0]] (skew-symmetric, so positive semidefinite: xᵀMx = 0), q = (−1, −1):
///   w₂ = −z₁ − 1 ≤ −1 < 0 for every z ≥ 0. Margin ½, the same way from z₁ and w₂.
/// - M = [[1, −1], [−1, 1]] (symmetric PSD, singular), q = (−1, −1): w₁ + w₂ = −2 for every z, so
///   w ≥ 0 is impossible. Farkas vector e = (1, 1): margin −eᵀq / (‖e‖₁ ‖q‖∞) = 1
///   (certificate_margin).
inline std::vector<problem> infeasible_problems() {
  std::vector<problem> out;
  problem p;
  p.name = "infeasible_minus_one";
  p.M = Eigen::MatrixXd::Constant(1, 1, -1.0);
  p.q = Eigen::VectorXd::Constant(1, -1.0);
  p.properties = symmetric | infeasible;
  p.infeasibility_margin = 0.5;
  out.push_back(p);
  p.name = "infeasible_skew";
  p.M.resize(2, 2);
  p.M << 0.0, 1.0, -1.0, 0.0;
  p.q = Eigen::VectorXd::Constant(2, -1.0);
  p.properties = positive_semidefinite | infeasible;
  p.infeasibility_margin = 0.5;
  out.push_back(p);
  p.name = "infeasible_psd_symmetric";
  p.M << 1.0, -1.0, -1.0, 1.0;
  p.properties = symmetric | positive_semidefinite | singular | infeasible;
  p.certificate = Eigen::VectorXd::Ones(2);
  p.infeasibility_margin = 1.0;
  out.push_back(p);
  return out;
}

/// The certificate margin μ = −eᵀq / (‖e‖₁ ‖q‖∞) of a Farkas vector e ≥ 0 with Mᵀe = 0. With it,
/// no z (of any sign) satisfies |min(zᵢ, wᵢ)| ≤ t for every i, t = tol ‖q‖∞, once tol < μ:
/// that bound gives wᵢ ≥ −t, so eᵀw ≥ −t ‖e‖₁, while eᵀw = (Mᵀe)ᵀz + eᵀq = eᵀq = −μ ‖e‖₁ ‖q‖∞.
inline double certificate_margin(const Eigen::VectorXd& e, const Eigen::VectorXd& q) {
  return -e.dot(q) / (e.lpNorm<1>() * q.cwiseAbs().maxCoeff());
}

/// An infeasible positive semidefinite problem built on a Farkas vector (the family a user
/// measured false successes on): M = BBᵀ with B (n × r, r < n) whose columns are orthogonal to a
/// vector e ≥ 0, e ≠ 0, so that Me = B(Bᵀe) = 0, and q with eᵀq < 0. Then no z ≥ 0 has
/// w = Mz + q ≥ 0: eᵀw = eᵀMz + eᵀq = eᵀq < 0 (M symmetric, eᵀM = 0). Exactness: eᵢ ∈ {0, 1, 2, 4}
/// and B's entries are multiples of 1/8 (the last entry of each column on e's support solves
/// eᵀb = 0 by a division by a power of two), so B, BᵀB-type sums and M are computed without
/// rounding and Me = 0 holds exactly for the stored M — a rounded Me ≈ 1e-16 would make the stored
/// problem feasible for z ≈ 1e16. q: entries in (−1, 1) off e's support, in (−1, 0.2) on it, drawn
/// again until the certificate margin μ (certificate_margin) exceeds 0.55, so that no z passes
/// a natural-map test at any tolerance below ½ (the contract suite's largest is ½).
/// M is singular (rank ≤ r < n) and not a P-matrix; the suite re-checks every claim.
inline problem infeasible_psd(Eigen::Index n, std::uint32_t seed) {
  rng r(seed);
  problem p;
  p.name = "infeasible_psd_farkas_n" + std::to_string(n) + "_s" + std::to_string(seed);
  // e: at least two positive entries (one would make a zero row of M: infeasible but trivial).
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  const double weights[3] = {1.0, 2.0, 4.0};
  while ((e.array() > 0.0).count() < 2) {
    for (Eigen::Index i = 0; i < n; ++i)
      e(i) = r.unit() < 0.3 ? 0.0 : weights[static_cast<std::size_t>(r.index(3))];
  }
  Eigen::Index last = 0;  // the last index of e's support: solves eᵀb = 0 for each column
  for (Eigen::Index i = 0; i < n; ++i)
    if (e(i) > 0.0) last = i;
  const Eigen::Index rank = 1 + r.index(n - 1);  // 1 ≤ r ≤ n − 1
  Eigen::MatrixXd B(n, rank);
  for (Eigen::Index j = 0; j < rank; ++j) {
    for (Eigen::Index i = 0; i < n; ++i)
      B(i, j) = static_cast<double>(static_cast<int>(r.index(17)) - 8) / 8.0;  // k/8, |k| ≤ 8
    double dot = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != last) dot += e(i) * B(i, j);
    B(last, j) = -dot / e(last);
  }
  p.M = B * B.transpose();
  p.q.resize(n);
  do {
    for (Eigen::Index i = 0; i < n; ++i)
      p.q(i) = e(i) > 0.0 ? r.uniform(-1.0, 0.2) : r.uniform(-1.0, 1.0);
  } while (!(certificate_margin(e, p.q) > 0.55));
  p.certificate = e;
  p.infeasibility_margin = certificate_margin(e, p.q);
  p.properties = symmetric | positive_semidefinite | singular | infeasible;
  return p;
}

/// The infeasible family: sizes 2 … 20, `seeds` problems each.
inline std::vector<problem> infeasible_psd_family(Eigen::Index max_n = 20, int seeds = 10) {
  std::vector<problem> out;
  for (Eigen::Index n = 2; n <= max_n; ++n)
    for (int s = 0; s < seeds; ++s)
      out.push_back(infeasible_psd(n, static_cast<std::uint32_t>(7000 + 100 * n + s)));
  return out;
}

}  // namespace lcp_catalogue
}  // namespace nsts_test
