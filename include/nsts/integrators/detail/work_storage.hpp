#pragma once
/// @file
/// Work storage of the steppers' computations (model_operations, nonsmooth_step, the RK–Moreau
/// hybrids): kept, sized at construction and reused with run-time sizes (no step allocates),
/// locals with compile-time sizes.
///
/// Run-time sizes: a plain dynamic Eigen object reallocates whenever its size changes, and many
/// of the hybrids' objects are sized by the number k of closed contacts, which changes at
/// windows. Vectors of length O(n + k) are kept once per k (per_size, sized_work_storage), made
/// and sized for every k = 0 … m at construction: O(m·(n + m)) entries. Matrices sized by k
/// (the closed operator's, the stage system and its factorization) are views of storage sized
/// once for all m contacts closed, factorized in place; k-sized storage for every k would hold
/// O(n·m²) and more.

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <type_traits>

namespace nsts::detail {

/// Storage order Eigen accepts for a matrix bounded by MaxRows × MaxCols (row vectors must be
/// row-major).
template <int MaxRows, int MaxCols>
constexpr int bounded_storage_order() {
  return (MaxRows == 1 && MaxCols != 1) ? Eigen::RowMajor : Eigen::ColMajor;
}

/// Work storage of a stepper's computations. Run-time sizes (`Local` false): a kept `W` whose
/// members get() returns, reused from call to call — a plain dynamic Eigen object assigned,
/// resized, or multiplied into with `noalias()`, at the size it has does not reallocate.
/// Compile-time sizes (`Local` true): nothing is kept and get() returns a fresh local, the
/// temporary the computation would otherwise declare (on the stack, and in registers: a kept
/// member written through a reference lives in memory, reloaded around every store that might
/// alias it). Bind get()'s result with `auto&&`, once per computation, and pass it on to the
/// functions that share it; a member must not be in use by two computations at once.
template <class W, bool Local>
class work_storage {
 public:
  template <class T>
  decltype(auto) get(T W::*member) {
    if constexpr (Local) {
      return T{};
    } else {
      return (kept_.*member);
    }
  }
  /// The kept W, to size its members ahead (run-time sizes only).
  W& kept() {
    static_assert(!Local, "compile-time sizes keep nothing");
    return kept_;
  }

 private:
  std::conditional_t<Local, char, W> kept_{};
};

/// A T per number k of closed contacts (`Single` false: made the first time k occurs, kept; a
/// deque, so that references to the others stay valid), or one T for every k (`Single` true:
/// bounded objects, which never allocate).
template <class T, bool Single>
class per_size {
 public:
  T& operator()(Eigen::Index k) {
    if constexpr (Single) {
      return one_;
    } else {
      while (static_cast<Eigen::Index>(many_.size()) <= k) many_.emplace_back();
      return many_[static_cast<std::size_t>(k)];
    }
  }
  /// Makes the T of every k = 0 … `last` and calls `size(k, T&)` on each, so that they can be
  /// sized ahead (run-time sizes only).
  template <class F>
  void reserve(Eigen::Index last, F size) {
    static_assert(!Single, "bounded objects need no reserve");
    for (Eigen::Index k = 0; k <= last; ++k) size(k, (*this)(k));
  }

 private:
  std::conditional_t<Single, T, char> one_{};
  std::conditional_t<Single, char, std::deque<T>> many_{};
};

/// work_storage for objects sized by the number k of closed contacts: get(member, k) returns the
/// member of the W kept for k (run-time sizes), or a fresh local (compile-time sizes).
template <class W, bool Local>
class sized_work_storage {
 public:
  template <class T>
  decltype(auto) get(T W::*member, Eigen::Index k) {
    if constexpr (Local) {
      return T{};
    } else {
      return (kept_(k).*member);
    }
  }
  /// The W of every k = 0 … `last`, passed to `size(k, W&)` (see per_size::reserve).
  template <class F>
  void reserve(Eigen::Index last, F size) {
    static_assert(!Local, "compile-time sizes keep nothing");
    kept_.reserve(last, size);
  }

 private:
  std::conditional_t<Local, char, per_size<W, false>> kept_{};
};
}  // namespace nsts::detail
