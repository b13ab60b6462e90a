#pragma once
/// @file
/// model_operations: what the steppers ask of a mechanical_system beyond its policies (the
/// counted force, the index-1 acceleration on closed contacts, the projection onto their
/// manifold), written once for all of them.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nsts/core/compiler.hpp>
#include <nsts/core/state.hpp>
#include <nsts/core/status.hpp>
#include <nsts/core/types.hpp>
#include <nsts/integrators/detail/work_storage.hpp>
#include <nsts/model/concepts.hpp>
#include <nsts/model/inertia/mass_check.hpp>
#include <type_traits>
#include <utility>

namespace nsts {
namespace detail {

template <class T, class = void>
struct has_curvature : std::false_type {};
template <class T>
struct has_curvature<T, std::void_t<decltype(std::declval<const T&>().curvature(
                            std::declval<const vec_t<T>&>(), std::declval<const vec_t<T>&>()))>>
    : std::true_type {};

}  // namespace detail

/// The operations on a mechanical_system that the steppers share, written once: the force
/// (counted in work_counters), gaps, Jacobians and normal velocities, the curvature term
/// `(d/dt G)ᵀ v`, the mass matrix and the force's Jacobians, the index-1 acceleration on a set
/// of closed contacts (62)–(64), and the projection onto the closed contacts' manifold. The
/// layer under nonsmooth_step (the Moreau step and the closing rule), the RK–Moreau hybrids'
/// stages and event_driven's smooth phases; it solves no LCP.
///
/// The operations write their results into the caller's objects and take their intermediate
/// vectors and matrices from a work storage (docs/performance.md, "Memory"): kept and sized at
/// construction with run-time sizes (no call allocates), locals with compile-time sizes.
///
/// @tparam Model a mechanical_system with dense constraints.
template <class Model>
class model_operations {
 public:
  static constexpr int N = Model::dofs_at_compile_time;
  static constexpr int M = Model::contacts_at_compile_time;
  using vector_type = vector<N>;
  using contact_vector = vector<M>;
  using contact_mask = Eigen::Array<bool, M, 1>;
  using index_list = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, 0, M, 1>;
  using closed_jacobian_matrix = Eigen::Matrix<double, N, Eigen::Dynamic, detail::bounded_storage_order<N, M>(), N, M>;
  using closed_vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, M, 1>;
  using closed_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, M, M>;
  using matrix_nn = matrix<N, N>;
  using matrix_nm = matrix<N, M>;
  using matrix_mm = matrix<M, M>;
  using state_type = state<N>;
  using inertia_type = typename Model::inertia_type;
  using force_type = typename Model::force_type;
  using constraints_type = typename Model::constraints_type;
  static constexpr bool constant_geometry =
      inertia_type::is_constant && constraints_type::is_linear;
  /// Both sizes known at compile time: work storage is then local (see detail::work_storage).
  static constexpr bool fixed_sizes = N != dynamic && M != dynamic;
  static constexpr double eps = std::numeric_limits<double>::epsilon();

  explicit model_operations(Model model) : model_(std::move(model)) {
    if constexpr (detail::force_load_is_constant<force_type>()) load_ = model_.force().load(0.0);
    if constexpr (!fixed_sizes) reserve();
  }

  const Model& model() const noexcept { return model_; }
  Eigen::Index dofs() const noexcept { return model_.dofs(); }
  Eigen::Index contacts() const noexcept { return model_.contacts(); }

  /// `out = force(t, q, v)`, counted. A linear force `f(t) − C v − K q` (the contract of
  /// `is_linear`, as in moreau_jean's LTI path) is assembled in `out`: its operator() returns a
  /// new vector, and so does linear_force's load(t) (a constant load is read once, here kept in
  /// `load_`). Other forces: their operator()'s result is moved in.
  NSTS_INLINE void force(double t, const vector_type& q, const vector_type& v, vector_type& out,
                         work_counters& w) const {
    ++w.force_evaluations;
    if constexpr (force_type::is_linear) {
      if constexpr (detail::force_load_is_constant<force_type>()) {
        out = load_;
      } else if constexpr (force_type::has_load) {
        out = model_.force().load(t);
      } else {
        out.setZero(q.size());
      }
      if constexpr (detail::force_has_damping<force_type>()) {
        out.noalias() -= model_.force().damping() * v;
      }
      if constexpr (detail::force_has_stiffness<force_type>()) {
        out.noalias() -= model_.force().stiffness() * q;
      }
    } else {
      out = model_.force()(t, q, v);
    }
  }
  vector_type force(double t, const vector_type& q, const vector_type& v, work_counters& w) const {
    vector_type out;
    force(t, q, v, out, w);
    return out;
  }
  /// `out = g(q)` (see detail::gap_into).
  template <class Out>
  void gap(const vector_type& q, Out& out) const {
    detail::gap_into(model_.constraints(), q, out);
  }
  contact_vector gap(const vector_type& q) const { return model_.constraints().gap(q); }
  /// `G(q)`: a reference for constraints that keep it (linear ones), else the policy's value.
  NSTS_INLINE decltype(auto) jacobian(const vector_type& q) const { return model_.constraints().jacobian(q); }
  /// `out = G(q)ᵀ v`.
  template <class Out>
  void local_velocity(const vector_type& q, const vector_type& v, Out& out) const {
    out.noalias() = jacobian(q).transpose() * v;
  }

  /// `(d/dt G)ᵀ v` per contact, i.e. `vᵀ ∇²g^α v`: zero for linear constraints, the policy's
  /// `curvature(q, v)` when it has one, else a fourth-order central difference of G along v
  /// (step ε^{1/5}·max(1, ‖q‖∞) along v/‖v‖∞, four Jacobian evaluations, relative error about
  /// ε^{4/5} ≈ 3e-13: below the Newton tolerance of the stages).
  contact_vector curvature(const vector_type& q, const vector_type& v) const {
    if constexpr (constraints_type::is_linear) {
      return contact_vector::Zero(contacts());
    } else if constexpr (detail::has_curvature<constraints_type>::value) {
      return model_.constraints().curvature(q, v);
    } else {
      // Along the unit direction u = v/‖v‖∞, scaled back by ‖v‖∞² (quadratic in v): a step
      // d/‖v‖∞ along v would overflow for the subnormal velocities of a body at rest.
      const double vn = v.template lpNorm<Eigen::Infinity>();
      if (!(vn > 0.0)) return contact_vector::Zero(contacts());
      const vector_type u = v / vn;
      const double d = std::pow(eps, 0.2) * std::max(1.0, q.template lpNorm<Eigen::Infinity>());
      const matrix_nm D = 8.0 * (jacobian(q + d * u) - jacobian(q - d * u)) -
                          (jacobian(q + 2.0 * d * u) - jacobian(q - 2.0 * d * u));
      return (D.transpose() * u) * (vn * vn / (12.0 * d));
    }
  }

  /// `idx` = the indices of the set contacts of `m` (reallocates only when their count
  /// changes, i.e. when a contact opens or closes).
  static void indices(const contact_mask& m, index_list& idx) {
    idx.resize(m.count());
    Eigen::Index k = 0;
    for (Eigen::Index a = 0; a < m.size(); ++a)
      if (m(a)) idx(k++) = a;
  }
  static index_list indices(const contact_mask& m) {
    index_list idx;
    indices(m, idx);
    return idx;
  }

  /// `out = x_I`.
  template <class V>
  static void entries(const V& x, const index_list& idx, closed_vector& out) {
    out.resize(idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) out(k) = x(idx(k));
  }

  /// Index-1 acceleration on the closed contacts `idx` (62)–(64):
  ///     M a = force + G_I λ,   G_Iᵀ a + (d/dt G_I)ᵀ v = 0,
  /// i.e. `W λ = −(G_Iᵀ M⁻¹ force + c_I)` with `W = G_Iᵀ M⁻¹ G_I` (Cholesky; G_I must have full
  /// column rank). Returns false when W is not positive definite.
  bool acceleration(double t, const vector_type& q, const vector_type& v, const index_list& idx, vector_type& a,
                    closed_vector& lambda, work_counters& w) const {
    auto&& F = scratch_.get(&scratch::F);
    auto&& MiF = scratch_.get(&scratch::MiF);
    force(t, q, v, F, w);
    MiF = model_.inertia().solve(q, F);
    lambda.resize(idx.size());
    if (idx.size() == 0) {
      a = MiF;
      return true;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return false;
    auto&& GtMiF = scratch_.get(&scratch::c);
    auto&& rhs = sized_.get(&sized_scratch::li, idx.size());
    GtMiF.noalias() = jacobian(q).transpose() * MiF;
    rhs.resize(idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) rhs(k) = -GtMiF(idx(k));
    if constexpr (!constraints_type::is_linear) {
      const contact_vector c = curvature(q, v);
      for (Eigen::Index k = 0; k < idx.size(); ++k) rhs(k) -= c(idx(k));
    }
    op.solve(rhs, lambda);
    a = MiF;
    a.noalias() += op.mig() * lambda;
    return lambda.allFinite() && a.allFinite();
  }

  /// Projects (q, v) onto `g_I(q) = 0`, `G_Iᵀ v = 0` in the kinetic metric:
  /// `q ← q − M⁻¹G_I W⁻¹ g_I` (exact in one pass for linear g; for nonlinear g iterated until
  /// `‖g_I‖∞ ≤ tolerance·max(1, ‖q‖∞)`, at most `max_iterations` passes), then
  /// `v ← v − M⁻¹G_I W⁻¹ G_Iᵀ v`. Returns projection_failed when W_I is not positive definite
  /// or the cap is reached, non_finite when the result overflowed.
  step_status project(vector_type& q, vector_type& v, const index_list& idx, double tolerance,
                      int max_iterations) const {
    if (idx.size() == 0) return step_status::success;
    auto&& c = scratch_.get(&scratch::c);  // g or Gᵀv, all contacts
    auto&& ci = sized_.get(&sized_scratch::li, idx.size());
    auto&& y = sized_.get(&sized_scratch::y, idx.size());
    if constexpr (constraints_type::is_linear) {
      const closed_operator& op = closed(q, idx);
      if (!op.ok) return step_status::projection_failed;
      gap(q, c);
      entries(c, idx, ci);
      op.solve(ci, y);
      q.noalias() -= op.mig() * y;
    } else {
      bool converged = false;
      for (int it = 0; it < max_iterations; ++it) {
        gap(q, c);
        entries(c, idx, ci);
        double gmax = 0.0;  // (a loop: GCC 12 misreads Eigen's reduction on bounded vectors)
        for (Eigen::Index k = 0; k < ci.size(); ++k) gmax = std::max(gmax, std::abs(ci(k)));
        if (gmax <= tolerance * std::max(1.0, q.template lpNorm<Eigen::Infinity>())) {
          converged = true;
          break;
        }
        const closed_operator& op = closed(q, idx);
        if (!op.ok) return step_status::projection_failed;
        op.solve(ci, y);
        q.noalias() -= op.mig() * y;
      }
      if (!converged) return step_status::projection_failed;
    }
    const closed_operator& op = closed(q, idx);
    if (!op.ok) return step_status::projection_failed;
    local_velocity(q, v, c);
    entries(c, idx, ci);
    op.solve(ci, y);
    v.noalias() -= op.mig() * y;
    return q.allFinite() && v.allFinite() ? step_status::success : step_status::non_finite;
  }

  /// `∂f/∂q`, `∂f/∂v` at (t, q, v): the linear force's −K, −C (no evaluation; zero when
  /// absent), or the policy's Jacobians (counted with jacobian_evaluations when it reports it).
  NSTS_INLINE void force_jacobians(double t, const vector_type& q, const vector_type& v, matrix_nn& Fq, matrix_nn& Fv,
                       work_counters& work) const {
    const Eigen::Index n = q.size();
    if constexpr (force_type::is_linear) {
      Fq.setZero(n, n);
      Fv.setZero(n, n);
      if constexpr (detail::force_has_damping<force_type>()) Fv = -model_.force().damping();
      if constexpr (detail::force_has_stiffness<force_type>()) Fq = -model_.force().stiffness();
    } else {
      Fq = model_.force().jacobian_q(t, q, v);
      Fv = model_.force().jacobian_v(t, q, v);
      if constexpr (detail::has_jacobian_evaluations<force_type>::value) {
        work.force_evaluations += model_.force().jacobian_evaluations(n);
      }
    }
  }

  /// `out = M(q)`; a diagonal inertia from its masses (its mass() returns a new matrix).
  NSTS_INLINE void mass(const vector_type& q, matrix_nn& out) const {
    if constexpr (detail::has_masses<inertia_type>::value) {
      out = model_.inertia().masses().asDiagonal();
    } else {
      out = model_.inertia().mass(q);
    }
  }
  /// `out = M(q) x`; a diagonal inertia by its masses.
  template <class X, class Out>
  void mass_times(const vector_type& q, const X& x, Out& out) const {
    if constexpr (detail::has_masses<inertia_type>::value) {
      out = model_.inertia().masses().cwiseProduct(x);
    } else {
      out.noalias() = model_.inertia().mass(q) * x;
    }
  }
  /// `out = G_I(q)` (a closed_jacobian_matrix, sized here, or a view of G_I's size).
  template <class Out>
  void closed_jacobian(const vector_type& q, const index_list& idx, Out&& out) const {
    const auto& G = jacobian(q);
    out.resize(G.rows(), idx.size());
    for (Eigen::Index k = 0; k < idx.size(); ++k) out.col(k) = G.col(idx(k));
  }

 private:
  // M⁻¹G_I and the Cholesky factor of W = G_IᵀM⁻¹G_I, for the closed set `idx`; cached when M
  // and G are constant (the last closed set), recomputed at each q otherwise (into the same
  // storage: G_I is kept too). Compile-time sizes: bounded objects of the set's size.
  struct bounded_operator {
    closed_jacobian_matrix Gi, MiG;
    closed_matrix W;
    Eigen::LLT<closed_matrix> llt;
    bool ok = false;
    index_list idx;
    bool valid = false;
    const closed_jacobian_matrix& mig() const { return MiG; }
    template <class R, class Y>
    void solve(const R& r, Y& y) const {
      y = llt.solve(r);
    }
  };
  // Run-time sizes: n × m and m × m storage sized once (reserve), of which the set's k columns
  // and k × k block are used — factorized in place, the same Cholesky as Eigen::LLT (which
  // would reallocate whenever k changes) — and the set in the first k entries of `set`.
  struct stored_operator {
    matrix_nm Gi, MiG;
    matrix_mm L;
    Eigen::Matrix<Eigen::Index, M, 1> set;
    Eigen::Index k = 0;
    bool ok = false;
    bool valid = false;
    auto mig() const { return MiG.leftCols(k); }
    template <class R, class Y>
    void solve(const R& r, Y& y) const {
      y = r;
      const auto Lk = L.topLeftCorner(k, k);
      Lk.template triangularView<Eigen::Lower>().solveInPlace(y);
      Lk.template triangularView<Eigen::Lower>().adjoint().solveInPlace(y);
    }
  };
  using closed_operator = std::conditional_t<fixed_sizes, bounded_operator, stored_operator>;

  const closed_operator& closed(const vector_type& q, const index_list& idx) const {
    closed_operator& op = cache_;
    const Eigen::Index k = idx.size();
    if constexpr (fixed_sizes) {
      if constexpr (constant_geometry) {
        if (op.valid && op.idx.size() == k && op.idx == idx) return op;
      }
      closed_jacobian(q, idx, op.Gi);
      op.MiG = model_.inertia().solve(q, op.Gi);
      op.W.noalias() = op.Gi.transpose() * op.MiG;
      op.llt.compute(op.W);
      op.ok = op.llt.info() == Eigen::Success;
      op.idx = idx;
    } else {
      if constexpr (constant_geometry) {
        if (op.valid && op.k == k && op.set.head(k) == idx) return op;
      }
      op.valid = false;
      op.k = k;
      auto Gi = op.Gi.leftCols(k);
      auto MiG = op.MiG.leftCols(k);
      auto W = op.L.topLeftCorner(k, k);
      closed_jacobian(q, idx, Gi);
      MiG = model_.inertia().solve(q, Gi);
      W.noalias() = Gi.transpose() * MiG;
      const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(W);  // in place: W holds the factor
      op.ok = llt.info() == Eigen::Success;
      op.set.head(k) = idx;
    }
    op.valid = true;
    return op;
  }

  // Run-time sizes: the scratch of every operation at its size, the closed operator's storage
  // (n × m, m × m), and the vectors of each closed-set size k = 0 … m (O(m²) entries), so that
  // no later call allocates.
  void reserve() {
    const Eigen::Index n = dofs();
    const Eigen::Index m = contacts();
    scratch& s = scratch_.kept();
    s.F.resize(n);
    s.MiF.resize(n);
    s.c.resize(m);
    cache_.Gi.resize(n, m);
    cache_.MiG.resize(n, m);
    cache_.L.resize(m, m);
    cache_.set.resize(m);
    sized_.reserve(m, [](Eigen::Index k, sized_scratch& z) {
      z.li.resize(k);
      z.y.resize(k);
      z.idx.resize(k);
    });
  }

  /// The intermediate results of the operations above (see detail::work_storage); a member is
  /// used by one operation at a time.
  struct scratch {
    vector_type F, MiF;  // force and M⁻¹ force (acceleration)
    contact_vector c;    // per contact: GᵀM⁻¹F (acceleration), g or Gᵀv (project)
  };
  /// Those sized by the closed set: its entries of a vector, W_I⁻¹ times them, its indices.
  struct sized_scratch {
    closed_vector li, y;
    index_list idx;
  };

  Model model_;
  // The constant load of a linear force (see force()).
  std::conditional_t<detail::force_load_is_constant<force_type>(), vector_type, char> load_{};
  mutable detail::work_storage<scratch, fixed_sizes> scratch_;
  mutable detail::sized_work_storage<sized_scratch, fixed_sizes> sized_;
  mutable closed_operator cache_;
};

}  // namespace nsts
