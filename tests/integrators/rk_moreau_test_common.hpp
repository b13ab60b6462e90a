// Shared by the RK–Moreau unit tests: the methods under test (every tableau with its
// stepper), the scenes and small helpers.

#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "nsts_test_support.hpp"
#include "test_scenes.hpp"

#include <nsts/nsts.hpp>

namespace {

using nsts::matrix;
using nsts::state;
using nsts::vector;
using nsts_test::expect_invalid;

constexpr double pi = 3.14159265358979323846;

template <class Tab>
struct implicit_method {
  template <class Model>
  using stepper = nsts::rk_moreau<Model, Tab>;
  using tableau = Tab;
  static constexpr bool can_rest = true;
};
template <class Tab>
struct explicit_method {
  template <class Model>
  using stepper = nsts::half_explicit_rk_moreau<Model, Tab>;
  using tableau = Tab;
  static constexpr bool can_rest = !std::is_same_v<Tab, nsts::explicit_euler>;
};

using implicit_methods =
    ::testing::Types<implicit_method<nsts::radau_iia_3>, implicit_method<nsts::radau_iia_5>,
                     implicit_method<nsts::lobatto_iiia_2>, implicit_method<nsts::lobatto_iiia_4>,
                     implicit_method<nsts::lobatto_iiia_6>>;
using explicit_methods =
    ::testing::Types<explicit_method<nsts::explicit_euler>, explicit_method<nsts::heun>,
                     explicit_method<nsts::kutta3>, explicit_method<nsts::classical_rk4>,
                     explicit_method<nsts::dormand_prince_5>>;

struct method_names {
  template <class T>
  static std::string GetName(int) {
    return std::string(std::is_same_v<T, implicit_method<typename T::tableau>> ? "rk_" : "he_") +
           T::tableau::name;
  }
};

using ball_model = nsts::scenes::bouncing_ball_model;
using oscillator_model = nsts::scenes::linear_oscillator_model;

inline nsts::scenes::linear_oscillator_parameters oscillator(double f, double q0 = 1.0,
                                                             double v0 = 0.0) {
  nsts::scenes::linear_oscillator_parameters p;
  p.f = f;
  p.q0 = q0;
  p.v0 = v0;
  return p;
}

}  // namespace
