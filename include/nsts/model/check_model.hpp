#pragma once
/// @file
/// An opt-in check of a user model at one state: every callable evaluated (sizes, finiteness),
/// M(q) tested for symmetry and positive definiteness, and the user Jacobians compared with
/// central finite differences. Nothing here runs inside a stepper: call it once, in a test or
/// before a run.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/types.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/inertia/mass_check.hpp>

namespace nsts {

/// Options of check_model.
struct model_check_options {
  /// A Jacobian passes when its worst relative error (see jacobian_check) is ≤ this. Central
  /// differences with the default step are accurate to about 1e-10 relative on smooth
  /// functions of moderate size, so 1e-6 leaves a wide margin; a wrong sign or a missing term
  /// gives an error of order 1.
  double jacobian_tolerance = 1e-6;
  /// Relative step of the central differences: coordinate j moves by
  /// `relative_step · max(1, |x_j|)` (the default ∛ε balances truncation and round-off).
  double relative_step = std::cbrt(std::numeric_limits<double>::epsilon());
  /// max|M − Mᵀ| ≤ this · max|M| for M(q) to count as symmetric (constant_inertia's rule).
  double symmetry_tolerance = 1e-12;
};

/// The comparison of one user Jacobian with central differences.
struct jacobian_check {
  std::string name;      ///< "G(q)", "dforce/dq" or "dforce/dv"
  bool checked = false;  ///< false: not a user Jacobian (constant H, linear force, or
                         ///< differenced by the library), or its evaluation failed
  /// `max_ij |A_ij − D_ij| / max(max|D|, max|A|)`, A the user Jacobian, D the central
  /// differences (0 when both are zero).
  double max_relative_error = 0.0;
  Eigen::Index row = -1;  ///< where the worst entry is (row of A)
  Eigen::Index col = -1;  ///< and its column
  double step = 0.0;      ///< the difference step of the coordinate of that entry
  double user_value = 0.0, difference_value = 0.0;  ///< A and D at (row, col)
  bool passed = true;     ///< max_relative_error ≤ tolerance (true when not checked)
};

/// What check_model found. `passed()` is true when nothing failed; `message` lists every
/// failure, one per line ("model check passed" otherwise).
struct model_check_report {
  double tolerance = 0.0;        ///< the Jacobian tolerance used
  bool sizes_ok = true;          ///< every callable returned the expected size
  bool finite = true;            ///< every value returned was finite
  bool mass_symmetric = true;    ///< M(q) symmetric (see model_check_options)
  double mass_asymmetry = 0.0;   ///< max|M − Mᵀ| / max|M|
  bool mass_positive_definite = true;  ///< Cholesky of M(q) succeeded
  jacobian_check constraints_jacobian;  ///< G(q) = ∇g(q)
  jacobian_check force_jacobian_q;      ///< ∂force/∂q
  jacobian_check force_jacobian_v;      ///< ∂force/∂v
  std::vector<std::string> problems;    ///< one human-readable line per failure
  std::string message;

  bool passed() const noexcept { return problems.empty(); }
};

namespace detail {

template <class F, class = void>
struct provides_jacobian_q_member : std::true_type {};
template <class F>
struct provides_jacobian_q_member<F, std::void_t<decltype(F::provides_jacobian_q)>>
    : std::bool_constant<F::provides_jacobian_q> {};
template <class F, class = void>
struct provides_jacobian_v_member : std::true_type {};
template <class F>
struct provides_jacobian_v_member<F, std::void_t<decltype(F::provides_jacobian_v)>>
    : std::bool_constant<F::provides_jacobian_v> {};

inline void add_problem(model_check_report& r, std::string text) {
  r.problems.push_back(std::move(text));
}

/// Records a size mismatch; true when the sizes agree.
inline bool check_size(model_check_report& r, const std::string& what, Eigen::Index rows,
                       Eigen::Index cols, Eigen::Index want_rows, Eigen::Index want_cols) {
  if (rows == want_rows && cols == want_cols) return true;
  r.sizes_ok = false;
  add_problem(r, what + " is " + std::to_string(rows) + "x" + std::to_string(cols) +
                     ", expected " + std::to_string(want_rows) + "x" +
                     std::to_string(want_cols));
  return false;
}

/// Records a non-finite coefficient; true when all are finite.
template <class A>
bool check_finite(model_check_report& r, const std::string& what, const A& a) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!std::isfinite(a(i, j))) {
        r.finite = false;
        add_problem(r, what + "(" + std::to_string(i) + ", " + std::to_string(j) +
                           ") = " + format_value(a(i, j)) + ": must be finite");
        return false;
      }
  return true;
}

/// Compares A with D (same shape) into c; `steps(k)` the step of coordinate k, `by_row` when
/// the differenced coordinate indexes A's rows (G = ∇g: row j is ∂g/∂q_j) rather than its
/// columns (∂force/∂x: column j).
template <class A, class D, class S>
void compare_jacobian(jacobian_check& c, const A& a, const D& d, const S& steps, bool by_row,
                      double tolerance) {
  c.checked = true;
  const double scale = std::max(a.cwiseAbs().maxCoeff(), d.cwiseAbs().maxCoeff());
  c.max_relative_error = 0.0;
  if (scale > 0.0) {
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      for (Eigen::Index i = 0; i < a.rows(); ++i) {
        const double e = std::abs(a(i, j) - d(i, j)) / scale;
        if (e > c.max_relative_error || c.row < 0) {
          c.max_relative_error = e;
          c.row = i;
          c.col = j;
        }
      }
  } else {
    c.row = 0;
    c.col = 0;
  }
  c.step = steps(by_row ? c.row : c.col);
  c.user_value = a(c.row, c.col);
  c.difference_value = d(c.row, c.col);
  c.passed = c.max_relative_error <= tolerance;
}

inline void report_jacobian(model_check_report& r, const jacobian_check& c) {
  if (!c.checked || c.passed) return;
  add_problem(r, c.name + " differs from central differences: relative error " +
                     format_value(c.max_relative_error) + " > tolerance " +
                     format_value(r.tolerance) + " at (" + std::to_string(c.row) + ", " +
                     std::to_string(c.col) + "): user " + format_value(c.user_value) +
                     ", differences " + format_value(c.difference_value) + " (step " +
                     format_value(c.step) + ")");
}

}  // namespace detail

/// Checks `model` at the state `x` (its t, q and v); never runs a step. Evaluates every callable:
/// M(q) (size n×n, finite, symmetric, positive definite by Cholesky), force(t, q, v) (size n,
/// finite) and its Jacobians (n×n, finite), g(q) (size m, finite) and G(q) (n×m, finite); then
/// compares the user Jacobians — G(q) of nonlinear constraints, and ∂force/∂q, ∂force/∂v of a
/// nonlinear force when the user provides them (user_force differentiates absent ones itself) —
/// with central differences of g and of the force, step `relative_step·max(1, |x_j|)`. A
/// callable that throws nsts::invalid_argument (the policies' own size checks, for run-time
/// sizes) is reported, not propagated.
///
/// Throws nsts::invalid_argument only for a bad `x` (sizes other than the model's dofs, a
/// non-finite coordinate) or bad options.
/// @return the report: `passed()`, the per-Jacobian worst errors, and `message`.
template <class Model>
model_check_report check_model(const Model& model,
                               const state<Model::dofs_at_compile_time>& x,
                               const model_check_options& options = {}) {
  using vec = vector<Model::dofs_at_compile_time>;
  using force_type = typename Model::force_type;
  using constraints_type = typename Model::constraints_type;
  detail::require_size("q", x.q.size(), model.dofs());
  detail::require_size("v", x.v.size(), model.dofs());
  detail::require(std::isfinite(x.t), "t", x.t, "must be finite");
  detail::require_finite("q", x.q);
  detail::require_finite("v", x.v);
  detail::require_positive("jacobian_tolerance", options.jacobian_tolerance);
  detail::require_positive("relative_step", options.relative_step);
  detail::require_positive("symmetry_tolerance", options.symmetry_tolerance);

  model_check_report r;
  r.tolerance = options.jacobian_tolerance;
  r.constraints_jacobian.name = "G(q)";
  r.force_jacobian_q.name = "dforce/dq";
  r.force_jacobian_v.name = "dforce/dv";
  const Eigen::Index n = model.dofs();
  const Eigen::Index m = model.contacts();
  const double t = x.t;
  const auto step_of = [&](double xj) {
    return options.relative_step * std::max(1.0, std::abs(xj));
  };

  // Runs `f`, recording an nsts::invalid_argument it throws; true when it did not throw.
  const auto guarded = [&](const char* what, auto&& f) {
    try {
      f();
      return true;
    } catch (const invalid_argument& e) {
      r.sizes_ok = false;  // what the policies throw for from a callable: a size
      detail::add_problem(r, std::string(what) + ": " + e.what());
      return false;
    }
  };

  // ---- M(q)
  guarded("M(q)", [&] {
    const auto Mq = model.inertia().mass(x.q);
    if (!detail::check_size(r, "M(q)", Mq.rows(), Mq.cols(), n, n)) return;
    if (!detail::check_finite(r, "M(q)", Mq)) {
      r.mass_positive_definite = false;
      return;
    }
    const double big = Mq.cwiseAbs().maxCoeff();
    r.mass_asymmetry = big > 0.0 ? (Mq - Mq.transpose()).cwiseAbs().maxCoeff() / big : 0.0;
    r.mass_symmetric = r.mass_asymmetry <= options.symmetry_tolerance;
    if (!r.mass_symmetric) {
      detail::add_problem(r, "M(q) is not symmetric: max|M - M^T| / max|M| = " +
                                 detail::format_value(r.mass_asymmetry) + " at q = " +
                                 detail::format_vector(x.q));
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(Mq);
    r.mass_positive_definite = llt.info() == Eigen::Success;
    if (!r.mass_positive_definite) {
      detail::add_problem(r, "M(q) is not positive definite (Cholesky failed) at q = " +
                                 detail::format_vector(x.q));
    }
  });

  // ---- force and its Jacobians
  vec f0;
  bool force_ok = guarded("force(t, q, v)", [&] {
    f0 = model.force()(t, x.q, x.v);
  });
  force_ok = force_ok && detail::check_size(r, "force(t, q, v)", f0.rows(), f0.cols(), n, 1) &&
             detail::check_finite(r, "force(t, q, v)", f0);
  const auto check_force_jacobian = [&](jacobian_check& c, bool wrt_q, bool compare) {
    Eigen::MatrixXd A;
    const bool ok = guarded(c.name.c_str(), [&] {
      A = wrt_q ? model.force().jacobian_q(t, x.q, x.v) : model.force().jacobian_v(t, x.q, x.v);
    });
    if (!ok || !detail::check_size(r, c.name, A.rows(), A.cols(), n, n) ||
        !detail::check_finite(r, c.name, A) || !compare || !force_ok) {
      return;
    }
    Eigen::MatrixXd D(n, n);
    Eigen::VectorXd steps(n);
    vec xp = wrt_q ? x.q : x.v;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double xj = xp(j);
      const double s = step_of(xj);
      steps(j) = s;
      bool eval_ok = true;
      vec fp, fm;
      xp(j) = xj + s;
      eval_ok = eval_ok && guarded(c.name.c_str(), [&] {
                  fp = wrt_q ? model.force()(t, xp, x.v) : model.force()(t, x.q, xp);
                });
      xp(j) = xj - s;
      eval_ok = eval_ok && guarded(c.name.c_str(), [&] {
                  fm = wrt_q ? model.force()(t, xp, x.v) : model.force()(t, x.q, xp);
                });
      xp(j) = xj;
      if (!eval_ok) return;
      D.col(j) = (fp - fm) / (2.0 * s);
    }
    detail::compare_jacobian(c, A, D, steps, false, options.jacobian_tolerance);
    detail::report_jacobian(r, c);
  };
  constexpr bool nonlinear_force = !force_type::is_linear;
  check_force_jacobian(r.force_jacobian_q, true,
                       nonlinear_force && detail::provides_jacobian_q_member<force_type>::value);
  check_force_jacobian(r.force_jacobian_v, false,
                       nonlinear_force && detail::provides_jacobian_v_member<force_type>::value);

  // ---- g(q) and G(q)
  Eigen::VectorXd g0;
  bool gap_ok = guarded("g(q)", [&] { g0 = model.constraints().gap(x.q); });
  gap_ok = gap_ok && detail::check_size(r, "g(q)", g0.rows(), g0.cols(), m, 1) &&
           detail::check_finite(r, "g(q)", g0);
  if constexpr (!constraints_type::is_linear) {
    jacobian_check& c = r.constraints_jacobian;
    Eigen::MatrixXd A;
    const bool ok = guarded("G(q)", [&] { A = model.constraints().jacobian(x.q); });
    if (ok && detail::check_size(r, "G(q)", A.rows(), A.cols(), n, m) &&
        detail::check_finite(r, "G(q)", A) && gap_ok) {
      // G = ∇g is n×m: row j holds ∂g/∂q_j.
      Eigen::MatrixXd D(n, m);
      Eigen::VectorXd steps(n);
      vec qp = x.q;
      bool eval_ok = true;
      for (Eigen::Index j = 0; j < n && eval_ok; ++j) {
        const double qj = qp(j);
        const double s = step_of(qj);
        steps(j) = s;
        Eigen::VectorXd gp, gm;
        qp(j) = qj + s;
        eval_ok = eval_ok && guarded("g(q)", [&] { gp = model.constraints().gap(qp); });
        qp(j) = qj - s;
        eval_ok = eval_ok && guarded("g(q)", [&] { gm = model.constraints().gap(qp); });
        qp(j) = qj;
        if (eval_ok) D.row(j) = ((gp - gm) / (2.0 * s)).transpose();
      }
      if (eval_ok) {
        detail::compare_jacobian(c, A, D, steps, true, options.jacobian_tolerance);
        detail::report_jacobian(r, c);
      }
    }
  }

  if (r.problems.empty()) {
    r.message = "model check passed";
  } else {
    for (const std::string& p : r.problems) r.message += p + "\n";
  }
  return r;
}

}  // namespace nsts
