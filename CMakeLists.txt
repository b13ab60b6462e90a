cmake_minimum_required(VERSION 3.16)

# The version lives in include/nsts/version.hpp only.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/nsts/version.hpp" _nsts_version_lines
     REGEX "#define NSTS_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define NSTS_VERSION_${_part} ([0-9]+).*" "\\1" _nsts_${_part}
                       "${_nsts_version_lines}")
endforeach()

project(nsts VERSION ${_nsts_MAJOR}.${_nsts_MINOR}.${_nsts_PATCH}
        DESCRIPTION "Time integration of nonsmooth multibody systems (header-only)"
        LANGUAGES CXX)

# Top level when nsts's source dir is the build's source dir (CMake < 3.21 has no
# PROJECT_IS_TOP_LEVEL; comparing project names misfires for a parent project also named nsts).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(NSTS_IS_TOP_LEVEL ON)
else()
  set(NSTS_IS_TOP_LEVEL OFF)
endif()

option(NSTS_BUILD_TESTS "Build the nsts test suite" ${NSTS_IS_TOP_LEVEL})
option(NSTS_BUILD_EXAMPLES "Build the nsts examples" ${NSTS_IS_TOP_LEVEL})
option(NSTS_BUILD_BENCHMARKS "Build the nsts benchmarks" ${NSTS_IS_TOP_LEVEL})
option(NSTS_WARNINGS_AS_ERRORS "Treat warnings as errors on nsts's own targets" OFF)
option(NSTS_SANITIZE "Build nsts's own targets with AddressSanitizer + UBSan" OFF)
option(NSTS_INSTALL "Generate the install target" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GNUInstallDirs)

add_library(nsts INTERFACE)
add_library(nsts::nsts ALIAS nsts)
target_include_directories(nsts INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(nsts INTERFACE cxx_std_17)
target_link_libraries(nsts INTERFACE Eigen3::Eigen)

# Optional component `suitesparse`: target nsts::suitesparse = nsts::nsts + CHOLMOD, with
# NSTS_HAS_CHOLMOD=1, for the headers in include/nsts/suitesparse/. NSTS_WITH_SUITESPARSE is
#   AUTO  look for CHOLMOD, enable the component if found (default when nsts is the top level)
#   ON    require CHOLMOD: configuring fails without it
#   OFF   do not look (default when nsts is a subproject: its parent pays nothing and gets no
#         extra target unless it asks)
# CHOLMOD is found config-first (SuiteSparse >= 7's CHOLMODConfig.cmake, target
# SuiteSparse::CHOLMOD), else by headers and libraries (Debian 12's SuiteSparse 5.12 ships no
# CMake files): see cmake/FindSuiteSparse.cmake. -DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON
# configures as if SuiteSparse were absent. The installed package does not record this choice:
# find_package(nsts COMPONENTS suitesparse) looks for CHOLMOD on the consumer's machine.
if(NSTS_IS_TOP_LEVEL)
  set(_nsts_suitesparse_default AUTO)
else()
  set(_nsts_suitesparse_default OFF)
endif()
set(NSTS_WITH_SUITESPARSE "${_nsts_suitesparse_default}" CACHE STRING
    "nsts::suitesparse (CHOLMOD): AUTO (if found), ON (required) or OFF")
set_property(CACHE NSTS_WITH_SUITESPARSE PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${NSTS_WITH_SUITESPARSE}" _nsts_with_suitesparse)
if(_nsts_with_suitesparse STREQUAL "AUTO")
  set(_nsts_find_suitesparse QUIET)
elseif(_nsts_with_suitesparse MATCHES "^(ON|YES|TRUE|Y|1)$")
  set(_nsts_find_suitesparse REQUIRED)
elseif(_nsts_with_suitesparse MATCHES "^(OFF|NO|FALSE|N|0|)$")
  set(_nsts_find_suitesparse NONE)
else()
  message(FATAL_ERROR "NSTS_WITH_SUITESPARSE = '${NSTS_WITH_SUITESPARSE}': use AUTO, ON or OFF")
endif()
if(NOT _nsts_find_suitesparse STREQUAL "NONE")
  # Ours first, also ahead of a parent's own FindSuiteSparse.cmake (nsts's directory scope only).
  list(INSERT CMAKE_MODULE_PATH 0 "${PROJECT_SOURCE_DIR}/cmake")
  find_package(SuiteSparse MODULE ${_nsts_find_suitesparse} COMPONENTS CHOLMOD)
  if(SuiteSparse_CHOLMOD_FOUND)
    add_library(nsts_suitesparse INTERFACE)
    add_library(nsts::suitesparse ALIAS nsts_suitesparse)
    target_link_libraries(nsts_suitesparse INTERFACE nsts::nsts SuiteSparse::CHOLMOD)
    target_compile_definitions(nsts_suitesparse INTERFACE NSTS_HAS_CHOLMOD=1)
    message(STATUS "nsts: component suitesparse enabled (CHOLMOD ${SuiteSparse_CHOLMOD_VERSION})")
  else()
    message(STATUS "nsts: CHOLMOD not found, component suitesparse disabled "
                   "(NSTS_WITH_SUITESPARSE=${NSTS_WITH_SUITESPARSE})")
  endif()
endif()

if(NSTS_INSTALL)
  include(CMakePackageConfigHelpers)
  set(NSTS_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/nsts")
  install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/include/nsts"
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS nsts EXPORT nstsTargets)
  install(EXPORT nstsTargets NAMESPACE nsts:: DESTINATION ${NSTS_CMAKE_DIR})
  configure_package_config_file(cmake/nstsConfig.cmake.in
                                "${CMAKE_CURRENT_BINARY_DIR}/nstsConfig.cmake"
                                INSTALL_DESTINATION ${NSTS_CMAKE_DIR})
  # Header-only: the version file must not check the consumer's pointer size.
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/nstsConfigVersion.cmake"
                                   COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/nstsConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/nstsConfigVersion.cmake"
          DESTINATION ${NSTS_CMAKE_DIR})
  # Always installed (whatever NSTS_WITH_SUITESPARSE): nstsConfig.cmake uses it when a consumer
  # asks for the suitesparse component.
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake"
          DESTINATION ${NSTS_CMAKE_DIR})
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/LICENSE"
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/nsts)
endif()

if(NSTS_BUILD_TESTS OR NSTS_BUILD_EXAMPLES OR NSTS_BUILD_BENCHMARKS)
  include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/nstsWarnings.cmake")
  # Examples and benchmark smoke runs are CTest tests too, so testing is enabled for any of the
  # three, not only for the test suite.
  enable_testing()
endif()

if(NSTS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(NSTS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(NSTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The main job (`cmake --workflow --preset main`): build the examples, then let
# bench/order_table.py run them and write the order table and figures.
if(NSTS_IS_TOP_LEVEL AND NSTS_BUILD_EXAMPLES AND TARGET bouncing_ball AND TARGET linear_oscillator)
  # Figures are drawn with matplotlib, which tools/setup installs for Debian's /usr/bin/python3;
  # a python3 earlier on PATH (pyenv, a venv) may lack it, so take the first interpreter that
  # imports it, else the first python3 found. -DNSTS_PYTHON3=<interpreter> chooses another.
  if(NOT NSTS_PYTHON3)
    find_package(Python3 COMPONENTS Interpreter QUIET)
    set(_nsts_python3 "${Python3_EXECUTABLE}")
    foreach(_nsts_python IN ITEMS "${Python3_EXECUTABLE}" /usr/bin/python3)
      if(_nsts_python AND EXISTS "${_nsts_python}")
        execute_process(COMMAND "${_nsts_python}" -c "import matplotlib"
                        RESULT_VARIABLE _nsts_python_rc OUTPUT_QUIET ERROR_QUIET)
        if(_nsts_python_rc EQUAL 0)
          set(_nsts_python3 "${_nsts_python}")
          break()
        endif()
      endif()
    endforeach()
    if(_nsts_python3)
      set(NSTS_PYTHON3 "${_nsts_python3}" CACHE FILEPATH "Python 3 for the main job")
    endif()
  endif()
  if(NSTS_PYTHON3)
    add_custom_target(main-job
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/order_table.py"
              --bin-dir "$<TARGET_FILE_DIR:bouncing_ball>"
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
      USES_TERMINAL
      COMMENT "Running bench/order_table.py on the examples")
  else()
    add_custom_target(main-job
      COMMAND "${CMAKE_COMMAND}" -E echo
              "main-job: no python3 found; run tools/setup or set NSTS_PYTHON3"
      COMMAND "${CMAKE_COMMAND}" -E false)
  endif()
  add_dependencies(main-job bouncing_ball linear_oscillator)
endif()
