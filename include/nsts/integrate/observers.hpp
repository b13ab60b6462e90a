#pragma once
/// @file
/// Observers for the integrate loops: in-memory trajectory, CSV writer, energy monitor, and a
/// fan-out to several observers.

#include <algorithm>
#include <cstdio>
#include <limits>
#include <ostream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>
#include <nsts/core/errors.hpp>
#include <nsts/core/state.hpp>
#include <nsts/integrate/integrate_const.hpp>
#include <nsts/model/concepts.hpp>

namespace nsts {

/// Records every observed state in memory (times, q and v per step).
template <int N>
class trajectory {
 public:
  void operator()(const state<N>& x) {
    t_.push_back(x.t);
    q_.push_back(x.q);
    v_.push_back(x.v);
  }
  const std::vector<double>& times() const noexcept { return t_; }
  const std::vector<vector<N>>& positions() const noexcept { return q_; }
  const std::vector<vector<N>>& velocities() const noexcept { return v_; }
  std::size_t size() const noexcept { return t_.size(); }
  /// Coordinate `i` of q over the grid.
  std::vector<double> q(Eigen::Index i = 0) const { return component(q_, i); }
  /// Coordinate `i` of v over the grid.
  std::vector<double> v(Eigen::Index i = 0) const { return component(v_, i); }

 private:
  static std::vector<double> component(const std::vector<vector<N>>& xs, Eigen::Index i) {
    std::vector<double> out;
    out.reserve(xs.size());
    for (const auto& x : xs) out.push_back(x(i));
    return out;
  }
  std::vector<double> t_;
  std::vector<vector<N>> q_, v_;
};

/// Writes one CSV row per observed state, `%.17g` (round-trip exact): header `t,q,v` for one
/// degree of freedom, `t,q0,…,q{n−1},v0,…,v{n−1}` otherwise. The header is written with the
/// first row (the size is known then). Throws nsts::invalid_argument when the stream is bad.
class csv_writer {
 public:
  explicit csv_writer(std::ostream& os) : os_(&os) {
    detail::require(static_cast<bool>(os), "csv stream", 0.0, "is not writable");
  }

  template <int N>
  void operator()(const state<N>& x) {
    const Eigen::Index n = x.q.size();
    if (!header_done_) {
      if (n == 1) {
        *os_ << "t,q,v\n";
      } else {
        *os_ << 't';
        for (Eigen::Index i = 0; i < n; ++i) *os_ << ",q" << i;
        for (Eigen::Index i = 0; i < n; ++i) *os_ << ",v" << i;
        *os_ << '\n';
      }
      header_done_ = true;
    }
    write_number(x.t);
    for (Eigen::Index i = 0; i < n; ++i) (*os_ << ','), write_number(x.q(i));
    for (Eigen::Index i = 0; i < n; ++i) (*os_ << ','), write_number(x.v(i));
    *os_ << '\n';
  }

 private:
  void write_number(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    *os_ << buf;
  }
  std::ostream* os_;
  bool header_done_ = false;
};

/// Records the mechanical energy `½vᵀM(q)v + V(q)` of every observed state (the model's force
/// must have a potential: no_force, constant_force, linear_force with a constant load, or a
/// force given one by with_potential).
template <class Model>
class energy_monitor {
  static constexpr bool has_potential =
      detail::has_potential<typename Model::force_type>::value;
  static_assert(has_potential,
                "energy_monitor: the model's force has no `potential(q)`, so its mechanical "
                "energy is not defined (no_force, constant_force and linear_force with a "
                "constant load have one; nsts::with_potential adds one to a user force)");

 public:
  explicit energy_monitor(const Model& model) : model_(&model) {}
  template <class State>
  void operator()(const State& x) {
    if constexpr (has_potential) energy_.push_back(model_->energy(x.q, x.v));
  }
  const std::vector<double>& energies() const noexcept { return energy_; }
  /// Largest increase of the energy over one step (≤ 0 when the energy never rises).
  double max_increase() const noexcept {
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < energy_.size(); ++k) m = std::max(m, energy_[k] - energy_[k - 1]);
    return m;
  }

 private:
  const Model* model_;
  std::vector<double> energy_;
};

/// Calls every observer it holds, in order: `observe_all(a, b)` (holds references). Returns
/// false, which ends the run, when one of them did (each is called all the same, so that every
/// observer sees the last state).
template <class... Observers>
class observer_list {
 public:
  explicit observer_list(Observers&... obs) : obs_(obs...) {}
  template <class State>
  bool operator()(const State& x) {
    bool go_on = true;
    std::apply([&](auto&... o) { ((go_on = detail::observe(o, x) && go_on), ...); }, obs_);
    return go_on;
  }

 private:
  std::tuple<Observers&...> obs_;
};

/// Fans one observation out to several observers.
template <class... Observers>
observer_list<Observers...> observe_all(Observers&... obs) {
  return observer_list<Observers...>(obs...);
}

}  // namespace nsts
