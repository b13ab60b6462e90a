# Google Benchmark micro-benchmarks. Always -O3 -DNDEBUG (whatever the build type: the test
# presets build them too, so that CTest can smoke-run each one briefly, label `bench`).
# Timings worth quoting come from the release preset:
#   cmake --preset release && cmake --build --preset release --target lcp_bench
#   build/release/bench/lcp_bench --benchmark_format=json > lcp.json
find_package(benchmark 1.7 CONFIG REQUIRED)

# nsts_add_benchmark(<name> SOURCES <files...> [SMOKE_FILTER <regex>]): one benchmark
# executable and its smoke test (SMOKE_FILTER: the benchmarks the smoke run keeps, Google
# Benchmark's --benchmark_filter syntax, `-` negates; default all).
function(nsts_add_benchmark name)
  cmake_parse_arguments(ARG "" "SMOKE_FILTER" "SOURCES" ${ARGN})
  if(NOT ARG_SMOKE_FILTER)
    set(ARG_SMOKE_FILTER ".")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE nsts::nsts benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                             ${PROJECT_SOURCE_DIR}/tests/lcp)
  nsts_strict_target(${name})
  target_compile_options(${name} PRIVATE -O3 -DNDEBUG)
  # The smoke run: every benchmark once, as briefly as Google Benchmark allows.
  add_test(NAME bench.${name}
           COMMAND ${name} --benchmark_min_time=0.000001 --benchmark_repetitions=1
                   "--benchmark_filter=${ARG_SMOKE_FILTER}")
  # A benchmark that reports an error (SkipWithError: a solver failed) fails the smoke run.
  set_tests_properties(bench.${name} PROPERTIES LABELS bench TIMEOUT 600
                                               FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endfunction()

# The smoke run leaves out the longest runs (seconds each in an optimized build, a minute
# under the sanitizers): the dense n = 1000 solves, the sparse n = 10⁵ ones and the 10⁵-bead
# landing.
nsts_add_benchmark(lcp_bench SOURCES lcp_bench.cpp
                   SMOKE_FILTER "-(BM_bead_landing/100000|BM_solve.*/1000|BM_solve_sparse.*/99856)$")

# Per-step cost of every stepper, the zero-overhead check against hand-written loops (their
# header is shared with tests/perf, which checks that they compute what nsts computes), fixed
# against dynamic sizes (docs/performance.md), and the multibody scenes (scene_steps.cpp).
nsts_add_benchmark(step_bench SOURCES step_bench.cpp scene_steps.cpp)
target_include_directories(step_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/perf)

# The chart script on hand-made benchmark JSON (bench/perf_charts_test.cmake): its charts and
# its --table output. Needs NSTS_PYTHON3 with matplotlib (found by the top-level CMakeLists.txt).
if(NSTS_PYTHON3 AND NSTS_PYTHON3_HAS_MATPLOTLIB)
  add_test(NAME bench.perf_charts
           COMMAND ${CMAKE_COMMAND} "-DPYTHON=${NSTS_PYTHON3}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/perf_charts_test"
                   -P ${PROJECT_SOURCE_DIR}/bench/perf_charts_test.cmake)
  set_tests_properties(bench.perf_charts PROPERTIES LABELS bench TIMEOUT 120)
endif()

# Optional peer ratio against Siconos (Debian: libsiconos-kernel-dev; never required, not in
# tools/setup). Debian 12's package ships a CMake config that cannot be loaded on its own: it
# stops configuration with a FATAL_ERROR unless /usr/bin/siconos (package `siconos`) and the
# control, mechanics and io libraries (other packages) are installed, and it sets
# CMAKE_CXX_STANDARD to 11 and appends to CMAKE_MODULE_PATH. So the config is tried only when
# everything it checks is present, in a function scope with CMAKE_CXX_STANDARD saved and
# restored before the one target is created; otherwise the kernel and numerics libraries and
# headers are found directly (an INTERFACE target, nsts_siconos, that only siconos_bench uses).
function(nsts_add_siconos_bench)
  find_package(Boost QUIET)
  if(NOT Boost_FOUND)
    return()
  endif()
  find_path(NSTS_SICONOS_KERNEL_INCLUDE SiconosKernel.hpp PATH_SUFFIXES siconos/kernel)
  find_library(NSTS_SICONOS_KERNEL_LIBRARY siconos_kernel)
  find_library(NSTS_SICONOS_NUMERICS_LIBRARY siconos_numerics)
  find_library(NSTS_SICONOS_CONTROL_LIBRARY siconos_control)
  find_program(NSTS_SICONOS_SCRIPT siconos)
  set(siconos_target "")
  if(NSTS_SICONOS_SCRIPT AND NSTS_SICONOS_CONTROL_LIBRARY)
    if(DEFINED CMAKE_CXX_STANDARD)
      set(saved_standard "${CMAKE_CXX_STANDARD}")
    endif()
    find_package(siconos CONFIG QUIET)
    if(DEFINED saved_standard)
      set(CMAKE_CXX_STANDARD "${saved_standard}")
    else()
      unset(CMAKE_CXX_STANDARD)
    endif()
    if(siconos_FOUND AND TARGET Siconos::kernel)
      set(siconos_target Siconos::kernel Siconos::numerics)
    endif()
  endif()
  if(NOT siconos_target AND NSTS_SICONOS_KERNEL_INCLUDE AND NSTS_SICONOS_KERNEL_LIBRARY
     AND NSTS_SICONOS_NUMERICS_LIBRARY)
    get_filename_component(siconos_include "${NSTS_SICONOS_KERNEL_INCLUDE}" DIRECTORY)
    add_library(nsts_siconos INTERFACE)
    target_include_directories(nsts_siconos SYSTEM INTERFACE
                               "${siconos_include}" "${siconos_include}/kernel"
                               "${siconos_include}/numerics")
    target_link_libraries(nsts_siconos INTERFACE "${NSTS_SICONOS_KERNEL_LIBRARY}"
                                                 "${NSTS_SICONOS_NUMERICS_LIBRARY}" Boost::boost)
    set(siconos_target nsts_siconos)
  endif()
  if(siconos_target)
    message(STATUS "nsts: Siconos found (${NSTS_SICONOS_KERNEL_LIBRARY}), building siconos_bench")
    nsts_add_benchmark(siconos_bench SOURCES siconos_bench.cpp)
    target_link_libraries(siconos_bench PRIVATE ${siconos_target})
  endif()
endfunction()
# Not with the sanitizers: Siconos is not instrumented, and LeakSanitizer reports its own
# allocations at exit (the smoke run then aborts).
if(NOT NSTS_SANITIZE)
  nsts_add_siconos_bench()
endif()
