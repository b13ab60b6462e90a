#pragma once
/// @file
/// Lemke's complementary pivoting method: an exact LCP backend for a moderate number of contacts
/// whose matrix is a P-matrix or positive semidefinite (possibly singular: redundant contacts).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/errors.hpp>
#include <nsts/core/types.hpp>
#include <nsts/lcp/lcp_result.hpp>
#include <type_traits>
#include <utility>

namespace nsts {

namespace detail {

/// The grow-only workspace of lemke_lcp<dynamic>: one block of doubles and one of indices, sized
/// for the largest problem solved so far (`capacity`) and mapped onto the work arrays of a solve
/// of any size up to it (lemke_lcp's heap_frame).
struct lemke_workspace {
  Eigen::VectorXd reals;
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> indices;
  Eigen::Index capacity = 0;
};

/// A fixed-MaxN lemke_lcp keeps its work arrays on the stack: no workspace.
struct lemke_no_workspace {};

}  // namespace detail

/// Lemke's complementary pivoting method (Lemke 1965; Cottle, Pang & Stone, *The Linear
/// Complementarity Problem*, 1992, ch. 4) on the augmented problem
///
///     w = W z + d z₀ + q,   0 ≤ z ⊥ w ≥ 0,   z₀ ≥ 0,
///
/// with the covering vector `d > 0` (member `covering`; all ones when left empty). The first
/// pivot brings the artificial variable `z₀` into the basis at the value that makes `w ≥ 0`; each
/// later pivot brings in the complement of the variable that just left, until `z₀` leaves (a
/// solution) or the entering column has no positive entry (a secondary ray: `ray_termination`).
///
/// **Tableau.** Dense, `n × (2n + 2)`: columns `w`, `z`, `z₀`, right-hand side, started as
/// `[I  −W  −d  q]`. Cost `O(n²)` per pivot, typically `O(n)` pivots.
///
/// **Memory.** A fixed `MaxN` never touches the heap: the tableau and the other work arrays are
/// bounded Eigen types on the stack (`MaxRows = MaxN`; about `24·MaxN²` bytes, the tableau's
/// `8·MaxN·(2·MaxN + 2)` of them, which Eigen's `EIGEN_STACK_ALLOCATION_LIMIT` of 128 KiB caps at
/// `MaxN ≤ 90`; use `nsts::dynamic` beyond). A dynamic one keeps them in a grow-only workspace
/// (a `mutable` member, sized for the largest `n` solved or reserved so far, its *capacity* `c`:
/// about `24·c²` bytes held until the object is destroyed), so that `solve` allocates only when
/// `n` exceeds every earlier size, and not at all on a time-stepping scheme's sequence of active
/// sets of varying size once the largest has been seen; `reserve(n)` sets the capacity ahead
/// (the Moreau–Jean steppers reserve the model's contact count at construction). (The caller's
/// `z` is resized to `n`: a plain vector of another size reallocates, the caller's own
/// allocation.) Because of that workspace, a `lemke_lcp` object must not be used by two threads
/// at once, `const` though `solve` is: give each thread its own copy (a copy copies the
/// workspace).
///
/// **Anti-cycling.** Lexicographic minimum ratio test: among the rows with a positive entry `aᵢ`
/// in the entering column, the leaving row minimises lexicographically the row `(bᵢ, (B⁻¹)ᵢ)/aᵢ`
/// (`b` the basic values, `B⁻¹` read from the `w` columns). The first pivot (on `z₀`) takes the
/// lexicographic minimum of `(qᵢ, eᵢ)/dᵢ`, after which every row of `(b, B⁻¹)` is
/// lexicographically positive and stays so; no two rows tie because `B⁻¹` is nonsingular. Each
/// almost-complementary basis then has at most two neighbours on the path and none is visited
/// twice, so in exact arithmetic the method terminates (the lexicographic rule is the symbolic
/// form of perturbing q by (ε, ε², …, εⁿ), which makes every basis nondegenerate). In floating
/// point, basic values below `16 ε ‖b‖∞` and entries of `B⁻¹` below `1e-12 ‖B⁻¹(:, j)‖∞` count as
/// zero, values within a relative `1e-12` as ties, and the pivot bound `max_pivots` is the final
/// safeguard. When the row of `z₀` is among the minimum ratios, it leaves (and the method stops
/// at a solution).
///
/// **Guarantees** (exact arithmetic, `d > 0`):
/// - P-matrices (every principal minor positive, e.g. symmetric positive definite Delassus
///   matrices, nonsymmetric ones with an indefinite symmetric part): the unique solution, for
///   every `q`;
/// - copositive-plus matrices, in particular positive semidefinite ones (symmetric or not:
///   singular Delassus matrices of redundant contacts, skew-symmetric parts): a solution whenever
///   the problem is feasible, and ray termination (`ray_termination`) exactly when it is
///   infeasible — for these matrices `ray_termination` is a proof that there is no solution
///   (Cottle, Pang & Stone, §4.4);
/// - strictly semimonotone matrices (e.g. nonnegative with a positive diagonal): a solution for
///   every `q`;
/// - any other matrix: may end on a ray although a solution exists, so `ray_termination` proves
///   nothing there. Example: W = [[0, 1], [1, 0]] (copositive, not copositive-plus: xᵀWx = 0 at
///   x = e₁ but (W + Wᵀ)e₁ ≠ 0), q = (−1, −1) has the solution z = (1, 1); after the first pivot
///   the entering column is nonpositive and Lemke stops on a ray
///   (`LemkeLcp.RayTerminationOnACopositiveProblemWithASolution`).
/// In floating point a ray can also come from the pivot tolerance on a nearly singular matrix,
/// which is then no proof: W = I − (1 − 10⁻¹²) vvᵀ (v > 0 a unit vector: symmetric positive
/// definite, condition 10¹²) with a q whose solution is about 10¹¹ ends on a ray
/// (`LemkeLcp.NumericalRayOnANearlySingularPositiveDefiniteMatrix`).
///
/// **Pivot bound.** `max_pivots` (0 = automatic, the default): `max(8192, 100·(n + 1))`. Lemke
/// needs about `n` pivots on contact problems, but Murty's upper-triangular P-matrix takes
/// `2ⁿ` pivots for a suitable `q`: the floor of 8192 still lets that worst case finish for
/// `n ≤ 13`. Reaching the bound is reported as `iteration_limit`. `iterations` counts pivots,
/// the first one (on `z₀`) and the last one included.
///
/// **Result check.** At a terminal basis with support `S` (the basic `z`'s), one refinement
/// step solves `W_SS z_S = −q_S` by partial-pivoting LU (that matrix is nonsingular for a
/// complementary basis) and keeps whichever of the tableau's `z` and the refined one has the
/// smaller residual (lcp_residual_value::tolerance_needed: the larger of the data-relative and
/// the componentwise measure); if that still misses the tolerance, support corrections re-solve
/// on `{i : zᵢ > 0} ∪ {i : wᵢ < 0}` of the previous correction until that set repeats (at most
/// n times), keeping the z of smallest residual (near-ties in the ratio test can end one pivot
/// early, and a chain of near-tied contacts one pivot early per link). `solved` is reported only
/// when the shared acceptance rule (lcp_residual_value::within) holds at `tolerance`, whatever
/// the way the pivoting ended; otherwise the terminal z is classified by lcp_classify:
/// `roundoff_limited` when only the data-relative measure misses (the basis is complementary to
/// the round-off of z's own size: a badly conditioned W with a huge solution), else
/// `ray_termination` at a ray, `iteration_limit` at the pivot bound, and `no_solution` at a
/// complementary basis (z₀ left) that misses the componentwise measure too.
/// `q ≥ 0` gives `z = 0` with no pivot.
///
/// **Warm start.** A warm start `z` of size `n` is used only to *guess* the solution's support
/// `S = {i : zᵢ > 0}`: the guess `z_S = −W_SS⁻¹ q_S` is accepted (with `iterations = 0`) when it
/// passes the residual check; otherwise Lemke starts from the usual artificial basis. A warm
/// start therefore never changes which problems are solved, only how fast.
///
/// **Tunables** (each checked at every solve; outside its range: `bad_input`): `tolerance` ∈
/// [0, 1); `max_pivots` ≥ 0 (0: automatic); `pivot_tolerance` ∈ [0, 1); `covering` empty or of
/// size n with positive finite entries.
///
/// **Failure.** `z` is always finite: on `ray_termination`, `roundoff_limited`, `no_solution`
/// or `iteration_limit` it holds the `z` part of the last basis (zero where non-finite); on
/// `bad_input` (non-finite `W` or `q`, `W` not `n × n`, a tunable out of range) it is zero; on
/// `not_applicable` (`n > MaxN`) it is left untouched.
///
/// @tparam MaxN compile-time bound on n (`nsts::dynamic` for none); fixed bounds never allocate,
/// the dynamic one only to grow its workspace (see **Memory**).
template <int MaxN = dynamic>
struct lemke_lcp {
  static_assert(MaxN == dynamic ||
                    (MaxN >= 1 && 8 * MaxN * (2 * MaxN + 2) <= EIGEN_STACK_ALLOCATION_LIMIT),
                "lemke_lcp<MaxN>: the fixed-size tableau (8·MaxN·(2·MaxN + 2) bytes) exceeds "
                "EIGEN_STACK_ALLOCATION_LIMIT; use MaxN ≤ 90 or nsts::dynamic");
  /// Largest problem this backend accepts (compile-time bound used to size active sets).
  static constexpr int max_size = MaxN;
  /// Tolerance of the shared acceptance rule (lcp_residual_value::within), in [0, 1).
  double tolerance = 1e-10;
  /// Pivot bound, ≥ 0; 0 chooses `max(8192, 100·(n + 1))` (see pivot_limit).
  int max_pivots = 0;
  /// An entry `aᵢ` of the entering column is a pivot candidate only when
  /// `aᵢ > pivot_tolerance · max(‖a‖∞, ‖W‖max, ‖d‖∞)`; otherwise it counts as zero. In [0, 1).
  double pivot_tolerance = 1e-12;
  /// Covering vector `d` (size n, every entry positive); empty (the default) means all ones.
  bounded_vector<MaxN> covering;
  /// Whether to refine the terminal basis by an LU solve of `W_SS z_S = −q_S`.
  bool refine = true;

  /// The pivot bound used for a problem of size `n`.
  int pivot_limit(Eigen::Index n) const noexcept {
    if (max_pivots > 0) return max_pivots;
    const Eigen::Index automatic = std::max<Eigen::Index>(8192, 100 * (n + 1));
    return automatic > std::numeric_limits<int>::max() ? std::numeric_limits<int>::max()
                                                       : static_cast<int>(automatic);
  }

  /// Sizes the workspace for problems of size up to `n` now, so that no later solve of at most
  /// that size allocates (dynamic `MaxN`: its capacity grows to `n`, about `24·n²` bytes, and
  /// never shrinks). A fixed `MaxN` has no workspace: nothing to do. Throws
  /// std::invalid_argument for n < 0.
  void reserve(Eigen::Index n) const {
    detail::require(n >= 0, "n", static_cast<double>(n), "must be >= 0");
    if constexpr (MaxN == dynamic) {
      detail::lemke_workspace& ws = workspace_;
      if (n > ws.capacity) {
        ws.reals.resize(heap_frame::reals(n));
        ws.indices.resize(heap_frame::indices(n));
        ws.capacity = n;
      }
    }
  }

  /// Solves `w = W z + q, 0 ≤ z ⊥ w ≥ 0`. `z` may hold a warm start (size n) or be empty; it is
  /// resized to n and overwritten (except on `not_applicable`).
  template <class MatW, class VecQ, class VecZ>
  lcp_report solve(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                   Eigen::MatrixBase<VecZ>& z) const {
    lcp_report rep;
    const Eigen::Index n = q.size();
    if (MaxN != dynamic && n > MaxN) {
      rep.status = lcp_status::not_applicable;
      return rep;
    }
    if (W.rows() != n || W.cols() != n || !W.allFinite() || !q.allFinite() ||
        !lcp_tolerance_valid(tolerance) || max_pivots < 0 || !(pivot_tolerance >= 0.0) ||
        !(pivot_tolerance < 1.0) ||
        (covering.size() != 0 &&
         (covering.size() != n || !covering.allFinite() || !(covering.array() > 0.0).all()))) {
      z.derived().setZero(n);
      rep.status = lcp_status::bad_input;
      if (n == W.rows() && n == W.cols()) {
        auto f = frame(n);
        rep.set_residual(residual(W, q, z, f));
      } else {
        rep.residual = rep.residual_scaled = std::numeric_limits<double>::infinity();
      }
      return rep;
    }
    if (n == 0 || q.minCoeff() >= 0.0) {  // trivial: z = 0, w = q ≥ 0
      z.derived().setZero(n);
      return rep;
    }
    auto f = frame(n);
    if (z.size() == n && try_warm_start(W, q, z, f, rep)) return rep;
    pivot_on_tableau(W, q, z, f, rep);
    return rep;
  }

 private:
  static constexpr int max_cols = MaxN == dynamic ? dynamic : 2 * MaxN + 2;
  using tableau_t = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, max_cols>;
  using row_t = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, max_cols>;
  using index_vector = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, 0, MaxN, 1>;

  /// The work arrays of one solve of size `n` (fixed `MaxN`): bounded Eigen types on the stack.
  /// `T` the tableau (n × (2n + 2)), `row` and `col` a pivot's row and column, `num` and
  /// `divisor` the ratio test's, `zt` the tableau's z, `zr` support_solve's, `lu` and `rhs` its
  /// system (it uses their leading k × k and k entries), `w` and `s` the residual's, `basis` the
  /// basic variable of each row, `eligible` the ratio test's rows (then the support
  /// correction's last support), `support` a basis' z's.
  struct stack_frame {
    explicit stack_frame(Eigen::Index n)
        : T(n, 2 * n + 2),
          row(2 * n + 2),
          lu(n, n),
          num(n),
          divisor(n),
          col(n),
          zt(n),
          zr(n),
          rhs(n),
          w(n),
          s(n),
          basis(n),
          eligible(n),
          support(n) {}
    tableau_t T;
    row_t row;
    bounded_matrix<MaxN> lu;
    bounded_vector<MaxN> num, divisor, col, zt, zr, rhs, w, s;
    index_vector basis, eligible, support;
  };

  /// The same arrays (dynamic `MaxN`) as maps onto the workspace's storage, each right after the
  /// previous one (so that the storage of a size serves every smaller size): `reals(n)` doubles
  /// and `indices(n)` indices, both increasing in n.
  struct heap_frame {
    using matrix_map = Eigen::Map<Eigen::MatrixXd>;
    using vector_map = Eigen::Map<Eigen::VectorXd>;
    using index_map = Eigen::Map<Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1>>;
    static Eigen::Index reals(Eigen::Index n) { return (n + 1) * (2 * n + 2) + n * n + 8 * n; }
    static Eigen::Index indices(Eigen::Index n) { return 3 * n; }
    template <class M>
    static auto* after(M& m) {
      return m.data() + m.size();
    }
    heap_frame(double* d, Eigen::Index* i, Eigen::Index n)
        : T(d, n, 2 * n + 2),
          row(after(T), 2 * n + 2),
          lu(after(row), n, n),
          num(after(lu), n),
          divisor(after(num), n),
          col(after(divisor), n),
          zt(after(col), n),
          zr(after(zt), n),
          rhs(after(zr), n),
          w(after(rhs), n),
          s(after(w), n),
          basis(i, n),
          eligible(after(basis), n),
          support(after(eligible), n) {
      eigen_assert(after(s) == d + reals(n) && after(support) == i + indices(n));
    }
    matrix_map T;
    Eigen::Map<Eigen::RowVectorXd> row;
    matrix_map lu;
    vector_map num, divisor, col, zt, zr, rhs, w, s;
    index_map basis, eligible, support;
  };

  /// The work arrays for a problem of size `n`; a dynamic `MaxN` grows its workspace to `n`
  /// first when `n` exceeds its capacity (the only allocation of a solve).
  auto frame(Eigen::Index n) const {
    if constexpr (MaxN == dynamic) {
      reserve(n);
      detail::lemke_workspace& ws = workspace_;
      return heap_frame(ws.reals.data(), ws.indices.data(), n);
    } else {
      return stack_frame(n);
    }
  }

  /// The shared natural-map residual of `z` (lcp_residual), its work vectors in the frame.
  template <class MatW, class VecQ, class VecZ, class Frame>
  static lcp_residual_value residual(const Eigen::MatrixBase<MatW>& W,
                                     const Eigen::MatrixBase<VecQ>& q,
                                     const Eigen::MatrixBase<VecZ>& z, Frame& f) {
    return lcp_residual(W, q, z, f.w, f.s);
  }

  /// Solves `A x = b` in place (`A` overwritten by its LU factors, `b` by `x`) by Gaussian
  /// elimination with partial pivoting, each row swap applied to `b` as it is made (no
  /// permutation to store). Written here because Eigen::PartialPivLU allocates its permutation
  /// on every compute for run-time sizes; it keeps that class's handling of singular matrices,
  /// which decides whether a warm start's support is accepted: an exactly zero pivot column is
  /// skipped, and back substitution leaves a component zero where its right-hand side is
  /// exactly zero instead of dividing it by the diagonal, so that a consistent singular system
  /// (e.g. duplicated contacts) gets a finite solution and an inconsistent one an infinite one.
  /// Returns whether the solution is finite.
  template <class MatA, class VecB>
  static bool lu_solve_in_place(MatA& A, VecB& b) {
    const Eigen::Index k = A.rows();
    for (Eigen::Index j = 0; j < k; ++j) {
      Eigen::Index p = 0;
      const double biggest = A.col(j).tail(k - j).cwiseAbs().maxCoeff(&p);
      if (!(biggest >= 0.0)) return false;  // NaN
      if (biggest == 0.0) continue;         // the column below the diagonal is zero already
      p += j;
      if (p != j) {
        A.row(j).swap(A.row(p));
        std::swap(b(j), b(p));
      }
      const Eigen::Index m = k - j - 1;
      A.col(j).tail(m) /= A(j, j);
      A.bottomRightCorner(m, m).noalias() -= A.col(j).tail(m) * A.row(j).tail(m);
      b.tail(m) -= A.col(j).tail(m) * b(j);
    }
    for (Eigen::Index i = k - 1; i >= 0; --i) {
      if (b(i) == 0.0) continue;
      b(i) /= A(i, i);
      b.head(i) -= A.col(i).head(i) * b(i);
    }
    return b.allFinite();
  }

  /// Solves `W_SS z_S = −q_S` on the support `S = f.support(0..k−1)` (sorted indices),
  /// `z_{S^c} = 0`, into `f.zr`; returns its residual (infinite, with `f.zr` zero, when the
  /// solve is not finite).
  template <class MatW, class VecQ, class Frame>
  static lcp_residual_value support_solve(const Eigen::MatrixBase<MatW>& W,
                                          const Eigen::MatrixBase<VecQ>& q, Eigen::Index k,
                                          Frame& f) {
    f.zr.setZero();
    if (k > 0) {
      auto Wss = f.lu.topLeftCorner(k, k);
      auto rhs = f.rhs.head(k);
      for (Eigen::Index a = 0; a < k; ++a) {
        for (Eigen::Index b = 0; b < k; ++b) Wss(a, b) = W.coeff(f.support(a), f.support(b));
        rhs(a) = -q.coeff(f.support(a));
      }
      if (!lu_solve_in_place(Wss, rhs)) {  // f.zr is still zero
        constexpr double inf = std::numeric_limits<double>::infinity();
        return lcp_residual_value{inf, inf, inf};
      }
      for (Eigen::Index a = 0; a < k; ++a) f.zr(f.support(a)) = rhs(a);
    }
    return residual(W, q, f.zr, f);
  }

  template <class MatW, class VecQ, class VecZ, class Frame>
  bool try_warm_start(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                      Eigen::MatrixBase<VecZ>& z, Frame& f, lcp_report& rep) const {
    const Eigen::Index n = q.size();
    if (!z.allFinite()) return false;
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (z.coeff(i) > 0.0) f.support(k++) = i;
    if (k == 0) return false;
    const lcp_residual_value r = support_solve(W, q, k, f);
    if (!r.within(tolerance)) return false;
    z.derived() = f.zr;
    rep.iterations = 0;
    rep.set_residual(r);
    rep.status = lcp_status::solved;
    return true;
  }

  /// Lexicographic minimum ratio test over the `m` rows `rows(0..m−1)` (each with
  /// `divisor(i) > 0`): the minimiser of `(num(i), T(i, 0..n−1)) / divisor(i)`. `preferred` (a
  /// row or −1) wins any tie on the first component. Returns −1 when `m = 0`. `rows` is scratch.
  template <class Tableau, class Vector, class Indices>
  static Eigen::Index lex_min_ratio(const Tableau& T, const Vector& num, const Vector& divisor,
                                    Indices& rows, Eigen::Index m, Eigen::Index preferred) {
    if (m == 0) return -1;
    constexpr double tie = 1e-12;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < m; ++k) best = std::min(best, num(rows(k)) / divisor(rows(k)));
    Eigen::Index t = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index i = rows(k);
      if (num(i) / divisor(i) <= best + tie * std::abs(best)) rows(t++) = i;
    }
    for (Eigen::Index k = 0; k < t; ++k)
      if (rows(k) == preferred) return preferred;
    // Break the remaining ties on the columns of B⁻¹ (the w columns), in order. Entries below
    // `tie · ‖T(:, j)‖∞` are round-off of exact zeros and count as zero: without that, noise
    // decides exact ties, lexicographic positivity is lost and Lemke cycles (it did, with period
    // 6, on the degenerate Siconos problem `tobenna`, which it now solves in 127 pivots).
    const Eigen::Index n = T.rows();
    for (Eigen::Index j = 0; j < n && t > 1; ++j) {
      const double noise = tie * T.col(j).cwiseAbs().maxCoeff();
      const auto value = [&](Eigen::Index i) {
        const double x = T(i, j);
        return (x > noise || x < -noise) ? x / divisor(i) : 0.0;
      };
      double lo = std::numeric_limits<double>::infinity(), big = 0.0;
      for (Eigen::Index k = 0; k < t; ++k) {
        const double v = value(rows(k));
        lo = std::min(lo, v);
        big = std::max(big, std::abs(v));
      }
      Eigen::Index kept = 0;
      for (Eigen::Index k = 0; k < t; ++k) {
        if (value(rows(k)) <= lo + tie * big) rows(kept++) = rows(k);
      }
      t = kept;
    }
    return rows(0);
  }

  template <class Tableau, class Vector, class Row>
  static void pivot(Tableau& T, Eigen::Index r, Eigen::Index e, Vector& col, Row& row) {
    row = T.row(r) / T(r, e);
    col = T.col(e);
    col(r) = 0.0;
    T.row(r) = row;
    T.noalias() -= col * row;
    T.col(e).setZero();
    T(r, e) = 1.0;
  }

  template <class MatW, class VecQ, class VecZ, class Frame>
  void pivot_on_tableau(const Eigen::MatrixBase<MatW>& W, const Eigen::MatrixBase<VecQ>& q,
                        Eigen::MatrixBase<VecZ>& z, Frame& f, lcp_report& rep) const {
    const Eigen::Index n = q.size();
    const Eigen::Index z0 = 2 * n, rhs = 2 * n + 1;
    auto& T = f.T;
    T.leftCols(n).setIdentity();
    T.middleCols(n, n) = -W;
    if (covering.size() == n) {
      T.col(z0) = -covering;
    } else {
      T.col(z0).setConstant(-1.0);
    }
    T.col(rhs) = q;
    const double scale = std::max(W.cwiseAbs().maxCoeff(), T.col(z0).cwiseAbs().maxCoeff());
    const int limit = pivot_limit(n);

    auto &basis = f.basis, &eligible = f.eligible;
    for (Eigen::Index i = 0; i < n; ++i) basis(i) = i;  // w basic
    auto &num = f.num, &divisor = f.divisor;

    // First pivot: z₀ enters at the lexicographic minimum of (qᵢ, eᵢ)/dᵢ.
    num = T.col(rhs);
    divisor = -T.col(z0);
    for (Eigen::Index i = 0; i < n; ++i) eligible(i) = i;
    Eigen::Index r = lex_min_ratio(T, num, divisor, eligible, n, -1);
    Eigen::Index leaving = basis(r);
    pivot(T, r, z0, f.col, f.row);
    basis(r) = z0;
    int pivots = 1;
    Eigen::Index z0_row = r;
    bool at_solution = false;

    while (true) {
      const Eigen::Index entering = leaving < n ? leaving + n : leaving - n;  // complement
      if (pivots >= limit) {
        rep.status = lcp_status::iteration_limit;
        break;
      }
      const double amax = T.col(entering).cwiseAbs().maxCoeff();
      const double threshold = pivot_tolerance * std::max(amax, scale);
      const double bmax = T.col(rhs).cwiseAbs().maxCoeff();
      const double bzero = 16.0 * std::numeric_limits<double>::epsilon() * bmax;
      Eigen::Index m = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double a = T(i, entering);
        if (a > threshold) {
          eligible(m++) = i;
          divisor(i) = a;
          num(i) = T(i, rhs) > bzero ? T(i, rhs) : 0.0;
        }
      }
      r = lex_min_ratio(T, num, divisor, eligible, m, z0_row);
      if (r < 0) {  // secondary ray
        rep.status = lcp_status::ray_termination;
        break;
      }
      leaving = basis(r);
      pivot(T, r, entering, f.col, f.row);
      basis(r) = entering;
      ++pivots;
      if (leaving == z0) {
        at_solution = true;
        break;
      }
    }
    rep.iterations = pivots;

    // Extract z from the basis (the last basis on failure).
    auto& zt = f.zt;
    zt.setZero();
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (basis(i) >= n && basis(i) < 2 * n) {
        zt(basis(i) - n) = T(i, rhs);
        f.support(k++) = basis(i) - n;
      }
    }
    if (!zt.allFinite()) zt.setZero();
    lcp_residual_value res = residual(W, q, zt, f);
    if (at_solution && refine && !(res.tolerance_needed() == 0.0)) {
      std::sort(f.support.data(), f.support.data() + k);
      const lcp_residual_value rr = support_solve(W, q, k, f);
      if (rr.tolerance_needed() < res.tolerance_needed()) {
        zt = f.zr;
        res = rr;
      }
    }
    // Support correction, on a terminal basis that still misses the tolerance: the ratio test
    // takes ratios within 1e-12 (relative) for ties and lets z₀ leave first, so a basic wᵢ that
    // was about to reach zero may stay at −1e-12·z₀. Absolute round-off, but 100 % of the
    // componentwise residual when |qᵢ| is that small (met: W = I, q = (−1.5, −2.3e−13), a
    // ball hitting its wall at t ≈ 2 next to one at rest). Each pass re-solves on
    // S = {i : zᵢ > 0} ∪ {i : wᵢ < 0} of the previous pass's z (a block-pivoting step) and keeps
    // the z of smallest residual. A chain of such contacts needs one pass per link, the
    // intermediate ones no better than the start (met: a column of resting balls with q =
    // (−1e-13, 0, …) next to an impact, whose second link only the second pass finds): the
    // passes go on until S repeats, at most n of them.
    auto& last = f.eligible;  // the previous pass's support
    Eigen::Index last_size = -1;
    if (at_solution && refine && !res.within(tolerance)) f.zr = zt;
    for (Eigen::Index pass = 0; at_solution && refine && !res.within(tolerance) && pass < n;
         ++pass) {
      residual(W, q, f.zr, f);  // f.w = W z + q
      Eigen::Index m = 0;
      for (Eigen::Index i = 0; i < n; ++i)
        if (f.zr(i) > 0.0 || f.w(i) < 0.0) f.support(m++) = i;
      if (m == last_size && last.head(m) == f.support.head(m)) break;
      last.head(m) = f.support.head(m);
      last_size = m;
      const lcp_residual_value rr = support_solve(W, q, m, f);
      if (!std::isfinite(rr.tolerance_needed())) break;
      if (rr.tolerance_needed() < res.tolerance_needed()) {
        zt = f.zr;
        res = rr;
      }
    }
    z.derived() = zt;
    rep.set_residual(res);
    // The terminal z under the shared rule, whatever ended the pivoting (rep.status holds
    // ray_termination or iteration_limit, or solved when z₀ left).
    rep.status = lcp_classify(res, tolerance,
                              at_solution ? lcp_status::no_solution : rep.status);
  }

  /// Grow-only work storage (dynamic `MaxN` only): behind the `const` solve, hence `mutable`.
  mutable std::conditional_t<MaxN == dynamic, detail::lemke_workspace, detail::lemke_no_workspace>
      workspace_;
};

}  // namespace nsts
