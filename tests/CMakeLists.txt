find_package(GTest REQUIRED)
include(GoogleTest)

# nsts_add_test(<name> LABEL <label> [UNITY_BATCH <n>] [NO_SANITIZE] [CONVERGENCE_FILTER <f>]
#               SOURCES <files...> [LINK <targets...>]): one GoogleTest executable (linked to
# nsts, GoogleTest and the LINK targets), its cases discovered into CTest with the label given.
# With UNITY_BATCH its sources are compiled n at a time as one translation unit (a CMake unity build, in the order listed):
# the Eigen and GoogleTest code they share is parsed, instantiated and optimized once per batch
# instead of once per file, which is most of a test file's compile time (measured in the
# README's development section). -DNSTS_UNITY_TESTS=OFF compiles every file on its own (to
# check that each one includes what it uses).
#
# CONVERGENCE_FILTER <gtest filter> (e.g. "SceneOrder.*"): the tests it matches get the label
# `convergence` (and are skipped under NSTS_SANITIZE with the rest of that label), the others
# LABEL. An order sweep can so share a unity batch, and its template instantiations, with the
# unit tests of the same steppers.
#
# Not built under the sanitizers (NSTS_SANITIZE, the asan preset): the `convergence` label's
# sweeps, and a test marked NO_SANITIZE. They run the steppers of the unit tests over many step
# sizes or every method on one scene — the same code paths, which the unit tests cover under
# the sanitizers — and cost the asan build more than 3 minutes of compiling.
option(NSTS_UNITY_TESTS "Compile the test files of one executable in batches (unity build)" ON)

function(nsts_add_test name)
  cmake_parse_arguments(ARG "NO_SANITIZE" "LABEL;TIMEOUT;UNITY_BATCH;CONVERGENCE_FILTER"
                        "SOURCES;LINK" ${ARGN})
  if(NSTS_SANITIZE AND (ARG_NO_SANITIZE OR ARG_LABEL STREQUAL "convergence"))
    return()
  endif()
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE nsts::nsts GTest::gtest_main ${ARG_LINK})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(ARG_UNITY_BATCH AND NSTS_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON
                                             UNITY_BUILD_BATCH_SIZE ${ARG_UNITY_BATCH})
  endif()
  nsts_strict_target(${name})
  if(ARG_CONVERGENCE_FILTER)
    gtest_discover_tests(${name} TEST_PREFIX "${name}." TEST_FILTER "-${ARG_CONVERGENCE_FILTER}"
                         PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
    if(NOT NSTS_SANITIZE)
      gtest_discover_tests(${name} TEST_PREFIX "${name}." TEST_FILTER "${ARG_CONVERGENCE_FILTER}"
                           PROPERTIES LABELS convergence TIMEOUT ${ARG_TIMEOUT}
                           DISCOVERY_TIMEOUT 60)
    endif()
  else()
    gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(lcp)
add_subdirectory(norms)
add_subdirectory(scenes)
add_subdirectory(integrators)
add_subdirectory(integrate)
add_subdirectory(convergence)
add_subdirectory(compile_fail)

add_subdirectory(suitesparse)
add_subdirectory(adaptive)
add_subdirectory(perf)
add_subdirectory(sundials)
add_subdirectory(stability)

# Consumer projects built against nsts (find_package and add_subdirectory); keep last.
add_subdirectory(install)
