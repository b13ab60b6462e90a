# Runs EXE with ARGS (a ;-list) in WORKDIR; checks the exit status equals STATUS and the output
# (stdout + stderr, plus a CSV summary when --csv was given) matches REGEX.
#
# Optional: CSV_BEFORE, a line written to the --csv file before the run (to check that a failed
# run leaves it as it was); VMEM_KB, a cap on the program's virtual memory (ulimit -v, through
# /bin/sh); STDOUT_FILE, where the program's standard output goes instead of the check (e.g.
# /dev/full).
#
# The CSV summary is "CSV <header> <first row> rows <n>" for a regular file, "CSV absent" when
# there is none, nothing for a device (/dev/full is not read).
list(FIND ARGS --csv i)
set(csv "")
if(NOT i EQUAL -1)
  math(EXPR j "${i} + 1")
  list(GET ARGS ${j} csv)
  if(NOT IS_ABSOLUTE "${csv}")
    set(csv "${WORKDIR}/${csv}")
  endif()
  if(DEFINED CSV_BEFORE)
    file(WRITE "${csv}" "${CSV_BEFORE}\n")
  elseif(NOT csv MATCHES "^/dev/")
    file(REMOVE "${csv}")
  endif()
endif()
set(command ${EXE} ${ARGS})
if(DEFINED VMEM_KB)
  set(command /bin/sh -c "ulimit -v ${VMEM_KB} && exec \"$0\" \"$@\"" ${EXE} ${ARGS})
endif()
if(DEFINED STDOUT_FILE)
  execute_process(COMMAND ${command} WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc
                  OUTPUT_FILE ${STDOUT_FILE} ERROR_VARIABLE err)
  set(out "")
else()
  execute_process(COMMAND ${command} WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
set(all "${out}${err}")
if(NOT csv STREQUAL "" AND NOT csv MATCHES "^/dev/")
  if(EXISTS "${csv}")
    file(STRINGS "${csv}" lines)
    list(LENGTH lines n)
    list(GET lines 0 header)
    set(first "")
    if(n GREATER 1)
      list(GET lines 1 first)
    endif()
    string(APPEND all "\nCSV ${header} ${first} rows ${n}")
  else()
    string(APPEND all "\nCSV absent")
  endif()
  # No temporary file may be left next to it.
  get_filename_component(dir "${csv}" DIRECTORY)
  get_filename_component(base "${csv}" NAME)
  file(GLOB leftovers "${dir}/.${base}.*")
  if(leftovers)
    string(APPEND all "\nleft behind: ${leftovers}")
    file(REMOVE ${leftovers})
  endif()
endif()
if(NOT rc STREQUAL "${STATUS}")
  message(FATAL_ERROR "exit status ${rc}, expected ${STATUS}\n${all}")
endif()
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}':\n${all}")
endif()
if(all MATCHES "left behind: ")
  message(FATAL_ERROR "a temporary file was left behind:\n${all}")
endif()
message(STATUS "${all}")
