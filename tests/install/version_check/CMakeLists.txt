# find_package(nsts <version>) against the install in CMAKE_PREFIX_PATH, for versions it must
# accept and versions it must reject (saying it considered that install). While the version is
# 0.x the compatibility is SameMinorVersion (0.1 accepts 0.1.x, refuses 0.0 and 0.2), from 1.0
# SameMajorVersion. run_step.cmake checks the same rule for other installed versions.
cmake_minimum_required(VERSION 3.16)
project(nsts_version_check LANGUAGES NONE)

if(NOT EXPECTED_NSTS_VERSION MATCHES "^([0-9]+)\\.([0-9]+)")
  message(FATAL_ERROR "pass -DEXPECTED_NSTS_VERSION=<installed nsts version>")
endif()
set(major "${CMAKE_MATCH_1}")
set(minor "${CMAKE_MATCH_2}")
math(EXPR next_major "${major} + 1")
math(EXPR next_minor "${minor} + 1")

set(accepted "${major}.${minor}" "${major}.${minor}.0" "${EXPECTED_NSTS_VERSION}")
set(rejected "${next_major}.0" "${major}.${next_minor}")
if(minor GREATER 0)
  math(EXPR previous_minor "${minor} - 1")
  if(major EQUAL 0)
    list(APPEND rejected "${major}.${previous_minor}")   # SameMinorVersion
  else()
    list(APPEND accepted "${major}.${previous_minor}")   # SameMajorVersion
  endif()
endif()
if(major GREATER 0)
  math(EXPR previous_major "${major} - 1")
  list(APPEND rejected "${previous_major}.0")
endif()
list(REMOVE_DUPLICATES accepted)

foreach(requested IN LISTS rejected)
  unset(nsts_DIR CACHE)
  find_package(nsts ${requested} CONFIG QUIET)
  if(nsts_FOUND)
    message(FATAL_ERROR "find_package(nsts ${requested}) accepted nsts ${nsts_VERSION}")
  endif()
  if(NOT EXPECTED_NSTS_VERSION IN_LIST nsts_CONSIDERED_VERSIONS)
    message(FATAL_ERROR "find_package(nsts ${requested}) did not consider the installed nsts "
                        "${EXPECTED_NSTS_VERSION} (considered: ${nsts_CONSIDERED_CONFIGS})")
  endif()
  message(STATUS "find_package(nsts ${requested}) rejects nsts ${EXPECTED_NSTS_VERSION}: good")
endforeach()

foreach(requested IN LISTS accepted)
  unset(nsts_DIR CACHE)
  find_package(nsts ${requested} CONFIG QUIET)
  if(NOT nsts_FOUND OR NOT nsts_VERSION VERSION_EQUAL EXPECTED_NSTS_VERSION)
    message(FATAL_ERROR "find_package(nsts ${requested}) did not accept the installed nsts "
                        "${EXPECTED_NSTS_VERSION} (found: '${nsts_VERSION}', considered: "
                        "${nsts_CONSIDERED_CONFIGS} ${nsts_CONSIDERED_VERSIONS})")
  endif()
  message(STATUS "find_package(nsts ${requested}) accepts nsts ${EXPECTED_NSTS_VERSION}: good")
endforeach()

# The consumer-side CTest run must find a test: this one only restates that configure passed.
enable_testing()
add_test(NAME version_checked
         COMMAND "${CMAKE_COMMAND}" -E echo "accepted and rejected as expected")
