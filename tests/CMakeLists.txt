find_package(GTest REQUIRED)
include(GoogleTest)

# nsts_add_test(<name> LABEL <label> SOURCES <files...>): one GoogleTest executable, its cases
# discovered into CTest with the label given.
function(nsts_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE nsts::nsts GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  nsts_strict_target(${name})
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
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

# Consumer projects built against nsts (find_package and add_subdirectory); keep last.
add_subdirectory(install)
