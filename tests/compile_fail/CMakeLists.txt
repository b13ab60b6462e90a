# Each case must fail to compile with the static_assert message given: the test passes when the
# compiler's output matches it (a case that compiles, or fails for another reason, fails).
function(nsts_compile_fail name message)
  get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME compile_fail.${name}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                   -isystem ${_eigen_inc} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  set_tests_properties(compile_fail.${name} PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "${message}")
endfunction()

nsts_compile_fail(inertia_without_solve "Inertia concept: missing `solve\\(q, b\\)`")
nsts_compile_fail(tableau_without_order "Tableau concept: missing `static constexpr int order`")
nsts_compile_fail(implicit_tableau_half_explicit
                  "half_explicit_rk_moreau needs an explicit tableau")
nsts_compile_fail(energy_monitor_without_potential
                  "energy_monitor: the model's force has no `potential\\(q\\)`")
