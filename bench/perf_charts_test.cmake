# CTest check of bench/perf_charts.py (cmake -P) on hand-made Google Benchmark JSON: two
# step_bench-like runs and one bead-column run, written into OUT (wiped first). Checks that the
# charts are drawn and that --table prints the medians (not the means), a range where the runs
# differ, one value where they agree or only one run has the benchmark, and "—" for a cell no
# run has.
#   -DPYTHON=<python3 with matplotlib> -DSOURCE_DIR=<nsts source> -DOUT=<scratch directory>
foreach(var PYTHON SOURCE_DIR OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "perf_charts_test.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

# One aggregate entry of a benchmark (time_per_step in seconds).
function(entry out name aggregate seconds)
  set(${out} "{\"name\": \"${name}_${aggregate}\", \"run_name\": \"${name}\", \"run_type\": \"aggregate\", \"aggregate_name\": \"${aggregate}\", \"cpu_time\": 1.0, \"time_unit\": \"ns\", \"time_per_step\": ${seconds}}" PARENT_SCOPE)
endfunction()

entry(a1 step/m1/ball/free_flight median 1.0e-8)
entry(a2 step/m1/ball/free_flight mean 9.9e-8)
entry(a3 step/m1/ball/contact median 2.5e-7)
entry(a4 step/m2/ball/free_flight median 5.0e-9)
file(WRITE "${OUT}/a.json" "{\"benchmarks\": [${a1}, ${a2}, ${a3}, ${a4}]}")
entry(b1 step/m1/ball/free_flight median 1.2e-8)
entry(b2 step/m1/ball/contact median 2.5e-7)
file(WRITE "${OUT}/b.json" "{\"benchmarks\": [${b1}, ${b2}]}")
entry(c1 BM_bead_rest/100 median 1.0e-5)
entry(c2 BM_bead_rest/1000 median 1.0e-4)
file(WRITE "${OUT}/c.json" "{\"benchmarks\": [${c1}, ${c2}]}")

execute_process(COMMAND "${PYTHON}" "${SOURCE_DIR}/bench/perf_charts.py" "${OUT}/a.json"
                        "${OUT}/b.json" "${OUT}/c.json" --out "${OUT}/figures" --table
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "perf_charts.py:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "perf_charts.py exited ${rc}")
endif()
foreach(f perf_steps.png perf_bead_scaling.png)
  if(NOT EXISTS "${OUT}/figures/${f}")
    message(FATAL_ERROR "not drawn: ${OUT}/figures/${f}")
  endif()
endforeach()
set(expected
    "| method | ball free flight | ball contact |\n|---|---|---|\n| m1 | 10.0–12.0 | 250 |\n| m2 | 5.0 | — |\n")
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "--table printed\n${out}\ninstead of\n${expected}")
endif()
