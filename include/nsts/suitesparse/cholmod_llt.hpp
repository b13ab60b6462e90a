#pragma once
/// @file
/// Sparse Cholesky factorization `M̂ = L Lᵀ` (fill-reducing permutation included) by CHOLMOD.
/// Optional: needs the `nsts::suitesparse` target (find_package(nsts COMPONENTS suitesparse)),
/// which links CHOLMOD and defines NSTS_HAS_CHOLMOD=1.

#if defined(__has_include)
#if !__has_include(<cholmod.h>)
#error "nsts/suitesparse/cholmod_llt.hpp needs CHOLMOD: link the nsts::suitesparse target"
#endif
#endif

#include <cholmod.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cmath>
#include <cstddef>
#include <memory>
#include <new>
#include <nsts/core/errors.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace nsts {

/// How CHOLMOD organizes the factor: `automatic` lets cholmod_analyze choose from the flop count
/// per nonzero of `L` (simplicial for very sparse factors such as banded ones, supernodal with
/// dense BLAS kernels otherwise); the other two force one kind.
enum class cholmod_method { automatic, simplicial, supernodal };

namespace detail {

inline const char* cholmod_status_name(int status) {
  switch (status) {
    case CHOLMOD_OK: return "CHOLMOD_OK";
    case CHOLMOD_NOT_INSTALLED: return "CHOLMOD_NOT_INSTALLED";
    case CHOLMOD_OUT_OF_MEMORY: return "CHOLMOD_OUT_OF_MEMORY";
    case CHOLMOD_TOO_LARGE: return "CHOLMOD_TOO_LARGE";
    case CHOLMOD_INVALID: return "CHOLMOD_INVALID";
    case CHOLMOD_GPU_PROBLEM: return "CHOLMOD_GPU_PROBLEM";
    case CHOLMOD_NOT_POSDEF: return "CHOLMOD_NOT_POSDEF";
    case CHOLMOD_DSMALL: return "CHOLMOD_DSMALL";
    default: return "unknown status";
  }
}

/// A cholmod_sparse header over an Eigen matrix's arrays (no copy). CHOLMOD's C interface takes
/// non-const pointers; the routines it is passed to (analyze, factorize, spsolve) only read.
inline cholmod_sparse cholmod_view(const Eigen::SparseMatrix<double>& A, int stype) {
  // An Eigen matrix without entries may have null arrays, which CHOLMOD rejects as invalid;
  // it reads nothing through these stand-ins.
  static const int no_index[1] = {0};
  static const double no_value[1] = {0.0};
  cholmod_sparse view{};
  view.nrow = static_cast<std::size_t>(A.rows());
  view.ncol = static_cast<std::size_t>(A.cols());
  view.nzmax = static_cast<std::size_t>(A.nonZeros());
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  view.p = const_cast<int*>(outer != nullptr ? outer : no_index);
  view.i = const_cast<int*>(inner != nullptr ? inner : no_index);
  view.nz = nullptr;
  view.x = const_cast<double*>(values != nullptr ? values : no_value);
  view.z = nullptr;
  view.stype = stype;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;  // Eigen keeps the row indices of each column sorted
  view.packed = 1;  // the caller passes a compressed matrix
  return view;
}

}  // namespace detail

/// Sparse Cholesky factorization of a symmetric positive definite matrix `M̂` (an iteration
/// matrix, a mass matrix) with CHOLMOD: `P M̂ Pᵀ = L Lᵀ`, `P` a fill-reducing ordering (AMD, or
/// METIS when CHOLMOD judges AMD poor). Owns a `cholmod_common` and a `cholmod_factor`
/// (RAII: freed by the destructor; non-copyable, movable).
///
/// Use: `compute(M̂)` = `analyze_pattern(M̂)` (ordering and symbolic factorization, once per
/// sparsity pattern) + `factorize(M̂)` (numeric; call it again for new values on the same
/// pattern, e.g. `M̂ = M + h²K` after a change of `h`); then `solve(b)` for a dense vector or
/// matrix, `solve(B)` for a sparse right-hand side (cholmod_spsolve).
///
/// Preconditions: `M̂` is a square `Eigen::SparseMatrix<double>` (column-major, `int` indices)
/// whose lower triangle (diagonal included) holds the matrix; the strict upper triangle is not
/// read, so it may be stored or not. Sizes must fit CHOLMOD's `int` interface.
///
/// Failure: a non-square `M̂`, a non-finite stored entry, a pattern other than the analyzed one
/// in `factorize`, or a matrix that is not positive definite throws nsts::invalid_argument naming
/// `M̂` ("M̂ is not positive definite (CHOLMOD status 1 CHOLMOD_NOT_POSDEF, column j)", `j` the
/// column of `M̂` at which the elimination broke down). After a matrix that is not positive
/// definite the object holds no factorization (the analysis is kept); the other checks throw
/// before anything changes. Out of memory throws std::bad_alloc, other CHOLMOD
/// errors std::runtime_error. Always a true `L Lᵀ` factorization, never `L D Lᵀ`: CHOLMOD's
/// simplicial `L D Lᵀ` accepts some indefinite matrices (diag(1, −1)) without a warning.
///
/// Thread safety: `solve` is const but uses the object's CHOLMOD workspace; do not call it on
/// one object from several threads at once.
class cholmod_llt {
 public:
  /// The matrix type factorized.
  using matrix_type = Eigen::SparseMatrix<double>;

  /// An empty factorization (call compute, or analyze_pattern and factorize).
  explicit cholmod_llt(cholmod_method method = cholmod_method::automatic) : method_(method) {
    common();
  }

  /// Factorizes `A` (compute(A)); throws as compute does.
  explicit cholmod_llt(const matrix_type& A, cholmod_method method = cholmod_method::automatic)
      : method_(method) {
    compute(A);
  }

  cholmod_llt(const cholmod_llt&) = delete;
  cholmod_llt& operator=(const cholmod_llt&) = delete;

  cholmod_llt(cholmod_llt&& other) noexcept
      : common_(std::move(other.common_)),
        factor_(std::move(other.factor_)),
        method_(other.method_),
        n_(std::exchange(other.n_, 0)),
        pattern_outer_(std::move(other.pattern_outer_)),
        pattern_inner_(std::move(other.pattern_inner_)),
        factorized_(std::exchange(other.factorized_, false)) {}

  cholmod_llt& operator=(cholmod_llt&& other) noexcept {
    if (this != &other) {
      release_factor();  // before its cholmod_common goes
      common_ = std::move(other.common_);
      factor_ = std::move(other.factor_);
      method_ = other.method_;
      n_ = std::exchange(other.n_, 0);
      pattern_outer_ = std::move(other.pattern_outer_);
      pattern_inner_ = std::move(other.pattern_inner_);
      factorized_ = std::exchange(other.factorized_, false);
    }
    return *this;
  }

  ~cholmod_llt() = default;  // the factor goes first (declared after the cholmod_common)

  /// analyze_pattern(A) then factorize(A).
  cholmod_llt& compute(const matrix_type& A) {
    analyze_pattern(A);
    return factorize(A);
  }

  /// Ordering and symbolic factorization for the pattern of `A`'s lower triangle (values are
  /// not read). Replaces any earlier analysis and factorization.
  cholmod_llt& analyze_pattern(const matrix_type& A) {
    require_square(A);
    const matrix_type* a = &A;
    matrix_type compressed;
    if (!A.isCompressed()) {
      compressed = A;
      compressed.makeCompressed();
      a = &compressed;
    }
    release_factor();
    pattern_outer_.clear();
    pattern_inner_.clear();
    cholmod_common* c = common();
    c->supernodal = method_ == cholmod_method::simplicial   ? CHOLMOD_SIMPLICIAL
                    : method_ == cholmod_method::supernodal ? CHOLMOD_SUPERNODAL
                                                            : CHOLMOD_AUTO;
    cholmod_sparse view = detail::cholmod_view(*a, -1);
    factor_ = factor_ptr(cholmod_analyze(&view, c), factor_deleter{c});
    if (!factor_) {
      fail("cholmod_analyze");
    }
    n_ = A.rows();
    store_lower_pattern(*a);
    return *this;
  }

  /// Numeric factorization of `A`, whose lower-triangle pattern must be the analyzed one
  /// (refactorization: new values, same pattern). Throws nsts::invalid_argument naming `M̂` for a
  /// different pattern, a non-finite entry, or a matrix that is not positive definite.
  cholmod_llt& factorize(const matrix_type& A) {
    if (!factor_) {
      throw invalid_argument(
          "cholmod_llt::factorize: no analysis (call analyze_pattern or compute first)");
    }
    require_square(A);
    const matrix_type* a = &A;
    matrix_type compressed;
    if (!A.isCompressed()) {
      compressed = A;
      compressed.makeCompressed();
      a = &compressed;
    }
    require_analyzed_pattern_and_finite(*a);
    factorized_ = false;
    cholmod_common* c = common();
    cholmod_sparse view = detail::cholmod_view(*a, -1);
    cholmod_factor* L = factor_.get();
    const int ok = cholmod_factorize(&view, L, c);
    if (!ok || c->status < CHOLMOD_OK) {
      fail("cholmod_factorize");
    }
    if (c->status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
      // L->minor is a column of P M̂ Pᵀ; Perm maps it back to M̂'s numbering.
      std::size_t column = L->minor;
      if (column < L->n && L->Perm != nullptr) {
        column = static_cast<std::size_t>(static_cast<const int*>(L->Perm)[column]);
      }
      throw invalid_argument(
          "M̂ is not positive definite (CHOLMOD status " + std::to_string(c->status) + " " +
          detail::cholmod_status_name(c->status) + ", column " + std::to_string(column) + ")");
    }
    factorized_ = true;
    return *this;
  }

  /// `M̂⁻¹ b` for a dense vector or matrix `b` with rows() rows; returns a vector for a vector.
  /// Throws nsts::invalid_argument without a factorization or for a size mismatch (naming `b`).
  template <class Derived>
  Eigen::Matrix<double, Eigen::Dynamic, Derived::ColsAtCompileTime> solve(
      const Eigen::MatrixBase<Derived>& b) const {
    using result_type = Eigen::Matrix<double, Eigen::Dynamic, Derived::ColsAtCompileTime>;
    require_factorized("solve");
    detail::require_size("b (rows)", b.rows(), n_);
    result_type rhs = b;  // column-major, contiguous: CHOLMOD reads it in place
    if (rhs.size() == 0) {
      return rhs;
    }
    cholmod_dense view{};
    view.nrow = static_cast<std::size_t>(rhs.rows());
    view.ncol = static_cast<std::size_t>(rhs.cols());
    view.nzmax = view.nrow * view.ncol;
    view.d = view.nrow;
    view.x = rhs.data();
    view.z = nullptr;
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    cholmod_common* c = common_.get();
    dense_ptr x(cholmod_solve(CHOLMOD_A, factor_.get(), &view, c), dense_deleter{c});
    if (!x) {
      fail("cholmod_solve");
    }
    const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> solution(
        static_cast<const double*>(x->x), rhs.rows(), rhs.cols(),
        Eigen::OuterStride<>(static_cast<Eigen::Index>(x->d)));
    rhs = solution;
    return rhs;
  }

  /// `M̂⁻¹ B` for a sparse `B` with rows() rows (cholmod_spsolve: dense panels of columns of `B`,
  /// stored back sparse without their exact zeros). The result is in general much denser than
  /// `B`: column j holds every row reachable from B's column j in the elimination tree.
  /// Throws as the dense solve does.
  matrix_type solve(const matrix_type& B) const {
    require_factorized("solve");
    detail::require_size("B (rows)", B.rows(), n_);
    if (B.cols() == 0 || n_ == 0) {
      return matrix_type(n_, B.cols());
    }
    const matrix_type* b = &B;
    matrix_type compressed;
    if (!B.isCompressed()) {
      compressed = B;
      compressed.makeCompressed();
      b = &compressed;
    }
    cholmod_common* c = common_.get();
    cholmod_sparse view = detail::cholmod_view(*b, 0);
    sparse_ptr x(cholmod_spsolve(CHOLMOD_A, factor_.get(), &view, c), sparse_deleter{c});
    if (!x) {
      fail("cholmod_spsolve");
    }
    return to_eigen(*x);
  }

  /// Size of the factorized matrix (0 before any analysis).
  Eigen::Index rows() const noexcept { return n_; }
  Eigen::Index cols() const noexcept { return n_; }
  /// True after a successful factorize (or compute).
  bool factorized() const noexcept { return factorized_; }
  /// True when the analysis chose (or was told to use) a supernodal factor.
  bool is_supernodal() const noexcept { return factor_ && factor_->is_super != 0; }
  /// Nonzeros of `L` predicted by the last analysis (fill-in: compare with M̂'s lower triangle).
  double factor_nonzeros() const noexcept { return common_ ? common_->lnz : 0.0; }

 private:
  struct common_deleter {
    void operator()(cholmod_common* c) const noexcept {
      cholmod_finish(c);
      delete c;
    }
  };
  // Every CHOLMOD object is freed through the cholmod_common that made it; that one lives on the
  // heap, so the pointer held by a deleter stays valid when the cholmod_llt moves.
  struct factor_deleter {
    cholmod_common* c;
    void operator()(cholmod_factor* L) const noexcept { cholmod_free_factor(&L, c); }
  };
  struct dense_deleter {
    cholmod_common* c;
    void operator()(cholmod_dense* x) const noexcept { cholmod_free_dense(&x, c); }
  };
  struct sparse_deleter {
    cholmod_common* c;
    void operator()(cholmod_sparse* x) const noexcept { cholmod_free_sparse(&x, c); }
  };
  using factor_ptr = std::unique_ptr<cholmod_factor, factor_deleter>;
  using dense_ptr = std::unique_ptr<cholmod_dense, dense_deleter>;
  using sparse_ptr = std::unique_ptr<cholmod_sparse, sparse_deleter>;

  // The workspace, created on first use (so that a moved-from object can be reused).
  cholmod_common* common() {
    if (!common_) {
      std::unique_ptr<cholmod_common, common_deleter> c(new cholmod_common{});
      if (!cholmod_start(c.get())) {
        throw std::runtime_error("CHOLMOD: cholmod_start failed");
      }
      c->print = 0;     // errors are reported by exceptions, not on stderr
      c->final_ll = 1;  // L Lᵀ: a simplicial L D Lᵀ would not detect indefiniteness
      c->error_handler = nullptr;
      common_ = std::move(c);
    }
    return common_.get();
  }

  void release_factor() noexcept {
    factor_.reset();
    factorized_ = false;
    n_ = 0;
  }

  [[noreturn]] void fail(const char* routine) const {
    const int status = common_ ? common_->status : CHOLMOD_INVALID;
    if (status == CHOLMOD_OUT_OF_MEMORY) {
      throw std::bad_alloc();
    }
    const std::string what = std::string("CHOLMOD ") + routine + " failed (status " +
                             std::to_string(status) + " " + detail::cholmod_status_name(status) +
                             ")";
    if (status == CHOLMOD_TOO_LARGE) {
      throw invalid_argument("M̂ is too large for CHOLMOD's int interface: " + what);
    }
    throw std::runtime_error(what);
  }

  static void require_square(const matrix_type& A) {
    if (A.rows() != A.cols()) {
      throw invalid_argument("M̂ must be square, is " + std::to_string(A.rows()) + "×" +
                             std::to_string(A.cols()));
    }
  }

  void require_factorized(const char* what) const {
    if (!factorized_) {
      throw invalid_argument(std::string("cholmod_llt::") + what +
                             ": no factorization (call compute or factorize first)");
    }
  }

  // The pattern CHOLMOD reads (lower triangle), kept to check refactorizations.
  void store_lower_pattern(const matrix_type& A) {
    pattern_outer_.assign(static_cast<std::size_t>(A.cols()) + 1, 0);
    pattern_inner_.clear();
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
      for (matrix_type::InnerIterator it(A, j); it; ++it) {
        if (it.row() >= j) {
          pattern_inner_.push_back(static_cast<int>(it.row()));
        }
      }
      pattern_outer_[static_cast<std::size_t>(j) + 1] = static_cast<int>(pattern_inner_.size());
    }
  }

  void require_analyzed_pattern_and_finite(const matrix_type& A) const {
    bool same = A.rows() == n_;
    std::size_t k = 0;
    for (Eigen::Index j = 0; same && j < A.outerSize(); ++j) {
      for (matrix_type::InnerIterator it(A, j); it; ++it) {
        if (it.row() < j) {
          continue;
        }
        if (!std::isfinite(it.value())) {
          throw invalid_argument("M̂(" + std::to_string(it.row()) + ", " + std::to_string(j) +
                                 ") = " + detail::format_value(it.value()) + ": must be finite");
        }
        if (k >= pattern_inner_.size() || pattern_inner_[k] != it.row()) {
          same = false;
          break;
        }
        ++k;
      }
      same = same && static_cast<int>(k) == pattern_outer_[static_cast<std::size_t>(j) + 1];
    }
    if (!same || k != pattern_inner_.size()) {
      throw invalid_argument(
          "M̂ has a sparsity pattern other than the analyzed one (call analyze_pattern or "
          "compute for a new pattern)");
    }
  }

  static matrix_type to_eigen(const cholmod_sparse& x) {
    const auto rows = static_cast<Eigen::Index>(x.nrow);
    const auto cols = static_cast<Eigen::Index>(x.ncol);
    const int* p = static_cast<const int*>(x.p);
    const int* i = static_cast<const int*>(x.i);
    const double* v = static_cast<const double*>(x.x);
    const int* nz = x.packed ? nullptr : static_cast<const int*>(x.nz);
    matrix_type result(rows, cols);
    Eigen::Index total = 0;
    for (Eigen::Index j = 0; j < cols; ++j) {
      total += nz ? nz[j] : p[j + 1] - p[j];
    }
    result.resizeNonZeros(total);
    int* outer = result.outerIndexPtr();
    int* inner = result.innerIndexPtr();
    double* values = result.valuePtr();
    int k = 0;
    outer[0] = 0;
    for (Eigen::Index j = 0; j < cols; ++j) {
      const int begin = p[j];
      const int end = nz ? p[j] + nz[j] : p[j + 1];
      for (int q = begin; q < end; ++q, ++k) {
        inner[k] = i[q];
        values[k] = v[q];
      }
      outer[j + 1] = k;
    }
    if (!x.sorted) {
      const matrix_type transposed = result.transpose();  // a transposed copy sorts each column
      result = transposed.transpose();
    }
    return result;
  }

  // Declared in this order so that the factor is destroyed before its cholmod_common, also when
  // a constructor throws (no destructor then: only the members' own).
  std::unique_ptr<cholmod_common, common_deleter> common_;
  factor_ptr factor_{nullptr, factor_deleter{nullptr}};
  cholmod_method method_ = cholmod_method::automatic;
  Eigen::Index n_ = 0;
  std::vector<int> pattern_outer_;
  std::vector<int> pattern_inner_;
  bool factorized_ = false;
};

}  // namespace nsts
