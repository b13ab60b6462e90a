# CTest smoke run of the precision-work programs (cmake -P): bench/precision_work.py --quick
# into OUT (wiped first), then bench/precision_charts.py on its JSON; checks that the CSV, the
# JSON, the PNG files and results.md (with its tables and image links) were produced.
#   -DPYTHON=<python3 with matplotlib> -DSOURCE_DIR=<nsts source> -DBIN_DIR=<examples dir>
#   -DOUT=<scratch directory in the build tree>
foreach(var PYTHON SOURCE_DIR BIN_DIR OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "precision_work_test.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

execute_process(COMMAND "${PYTHON}" "${SOURCE_DIR}/bench/precision_work.py" --quick --jobs 1
                        --bin-dir "${BIN_DIR}" --out "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "precision_work.py:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "precision_work.py --quick exited ${rc}")
endif()

execute_process(COMMAND "${PYTHON}" "${SOURCE_DIR}/bench/precision_charts.py"
                        --json "${OUT}/precision_work.json" --figures "${OUT}/figures"
                        --results "${OUT}/results.md" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "precision_charts.py:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "precision_charts.py exited ${rc}")
endif()

set(expected "${OUT}/precision_work.csv" "${OUT}/precision_work.json" "${OUT}/results.md")
foreach(scene ball oscillator loaded_oscillator pendulum column)
  foreach(chart precision_work precision_time order)
    list(APPEND expected "${OUT}/figures/${chart}_${scene}.png")
  endforeach()
endforeach()
foreach(f IN LISTS expected)
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "not produced: ${f}")
  endif()
  file(SIZE "${f}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "empty: ${f}")
  endif()
endforeach()

# Successful runs in the CSV, the multibody scenes' reference runs, and results.md with a table
# per scene and the embedded charts.
foreach(scene pendulum column)
  if(NOT EXISTS "${OUT}/reference_${scene}.csv")
    message(FATAL_ERROR "not produced: ${OUT}/reference_${scene}.csv")
  endif()
endforeach()
file(READ "${OUT}/precision_work.csv" csv)
if(NOT csv MATCHES ",success,")
  message(FATAL_ERROR "precision_work.csv has no successful run:\n${csv}")
endif()
# Numerical failures (exit 1, e.g. step_too_small) are results; a crash, a run without a summary
# line or a timeout is a bug (under the sanitizers, an error report ends the run with a signal).
foreach(bad ",signal [0-9]+," "\\(no summary\\)" ",timeout,")
  if(csv MATCHES "${bad}")
    string(REGEX MATCH "[^\n]*${bad}[^\n]*" line "${csv}")
    message(FATAL_ERROR "precision_work.csv has a crashed or hung run:\n${line}")
  endif()
endforeach()
file(READ "${OUT}/results.md" md)
foreach(pattern "## bouncing ball" "## impacting oscillator" "## loaded oscillator"
                "## double pendulum against a wall" "## column of five balls"
                "against a reference run, Radau IIA 5's hybrid"
                "\\| method \\| order" "\\]\\(figures/precision_work_ball\\.png\\)"
                "\\]\\(figures/order_loaded_oscillator\\.png\\)")
  if(NOT md MATCHES "${pattern}")
    message(FATAL_ERROR "results.md does not match '${pattern}':\n${md}")
  endif()
endforeach()
message(STATUS "precision-work smoke run: all outputs present in ${OUT}")
