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
