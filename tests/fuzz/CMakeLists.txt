# libFuzzer targets (the `fuzz` preset: -DNSTS_BUILD_FUZZERS=ON with clang++, which has
# libFuzzer; Debian: clang and libclang-rt-14-dev, installed by tools/setup). Each target is a
# CTest test (label `fuzz`) that first replays its seed corpus in tests/fuzz/corpus/<target>/,
# then fuzzes for NSTS_FUZZ_SECONDS from a fixed seed under AddressSanitizer and UBSan; a
# crash, a sanitizer report or a broken property (the targets abort) fails the test and leaves
# the input in <build>/tests/fuzz/artifacts/. Crashers are kept: copy the artifact into the
# target's corpus directory (then it is replayed on every run) and write the unit test that
# pins the fix. Inputs found along the way go to <build>/tests/fuzz/corpus/<target>/ and are
# reused by the next run of the same build directory.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "NSTS_BUILD_FUZZERS=ON needs clang (libFuzzer), got CMAKE_CXX_COMPILER = "
                      "${CMAKE_CXX_COMPILER} (${CMAKE_CXX_COMPILER_ID}): run tools/setup and use "
                      "the fuzz preset (cmake --workflow --preset fuzz)")
endif()
set(NSTS_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target fuzzes in its CTest test")
set(NSTS_FUZZ_SEED 1 CACHE STRING "libFuzzer's -seed for the CTest runs (fixed: reproducible)")
foreach(_var NSTS_FUZZ_SECONDS NSTS_FUZZ_SEED)
  if(NOT ${_var} MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "${_var} = ${${_var}}: must be a positive integer")
  endif()
endforeach()

# The backends' target reads at most 1 + 2 + 72·9 bytes (n = 8, raw entries, a warm start):
# its inputs are capped at 512 bytes, and used at full length from the start (libFuzzer would
# otherwise grow the length slowly, and a minute would not reach n = 8). The parser's may be
# longer.
set(_nsts_fuzz_args_lcp_file_fuzz -max_len=4096)
set(_nsts_fuzz_args_lcp_backends_fuzz -max_len=512 -len_control=0)
foreach(target lcp_file_fuzz lcp_backends_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE nsts::nsts)
  nsts_strict_target(${target})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined
                                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  set(_found "${CMAKE_CURRENT_BINARY_DIR}/corpus/${target}")
  file(MAKE_DIRECTORY "${_found}" "${CMAKE_CURRENT_BINARY_DIR}/artifacts")
  # The found corpus first: libFuzzer writes new inputs to its first directory.
  add_test(NAME fuzz.${target}
           COMMAND ${target} -seed=${NSTS_FUZZ_SEED} -max_total_time=${NSTS_FUZZ_SECONDS}
                   -timeout=30 -rss_limit_mb=2048 ${_nsts_fuzz_args_${target}}
                   -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}-
                   "${_found}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz
                       TIMEOUT 600
                       ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
