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
option(NSTS_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (needs clang: the fuzz preset)" OFF)
option(NSTS_MAIN_JOB_UPDATE_DOCS
       "The main job writes docs/results.md and docs/figures/ (else <build>/main-job/)" OFF)

# Eigen >= 3.3, requested without a version and checked here: the version file of Eigen 3.4.90
# and 5.x declares SameMajorVersion, so find_package(Eigen3 3.3) would refuse Eigen 5.
find_package(Eigen3 REQUIRED NO_MODULE)
if(Eigen3_VERSION)
  set(_nsts_eigen_version "${Eigen3_VERSION}")
else()
  set(_nsts_eigen_version "${EIGEN3_VERSION_STRING}")
endif()
if(NOT _nsts_eigen_version OR _nsts_eigen_version VERSION_LESS 3.3)
  message(FATAL_ERROR "nsts needs Eigen 3.3 or newer; found Eigen '${_nsts_eigen_version}' "
                      "(${Eigen3_DIR}): install a newer one or point Eigen3_DIR at it")
endif()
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
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/nstsComponents.cmake")
nsts_component_option(NSTS_WITH_SUITESPARSE "nsts::suitesparse (CHOLMOD)" _nsts_find_suitesparse)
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

# Optional component `sundials`: target nsts::sundials = nsts::nsts + CVODE (SUNDIALS::cvode with
# the serial N_Vector, dense matrix and dense linear solver), with NSTS_HAS_SUNDIALS=1, for the
# headers in include/nsts/sundials/ (the event-driven integrator). NSTS_WITH_SUNDIALS is
#   AUTO  look for SUNDIALS, enable the component if found (default when nsts is the top level)
#   ON    require SUNDIALS: configuring fails without it
#   OFF   do not look (default when nsts is a subproject)
# SUNDIALS (>= 6, for SUNContext) is found by its own SUNDIALSConfig.cmake (Debian 12:
# libsundials-dev 6.4); -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON configures as if it were absent.
# The installed package does not record this choice: find_package(nsts COMPONENTS sundials)
# looks for SUNDIALS on the consumer's machine.
nsts_component_option(NSTS_WITH_SUNDIALS "nsts::sundials (CVODE)" _nsts_find_sundials)
if(NOT _nsts_find_sundials STREQUAL "NONE")
  find_package(SUNDIALS 6 CONFIG ${_nsts_find_sundials}
               COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
  if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvode)
    add_library(nsts_sundials INTERFACE)
    add_library(nsts::sundials ALIAS nsts_sundials)
    target_link_libraries(nsts_sundials INTERFACE nsts::nsts SUNDIALS::cvode SUNDIALS::nvecserial
                                                  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
    target_compile_definitions(nsts_sundials INTERFACE NSTS_HAS_SUNDIALS=1)
    message(STATUS "nsts: component sundials enabled (SUNDIALS ${SUNDIALS_VERSION})")
  else()
    message(STATUS "nsts: SUNDIALS (CVODE) not found, component sundials disabled "
                   "(NSTS_WITH_SUNDIALS=${NSTS_WITH_SUNDIALS})")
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
  # Header-only: the version file must not check the consumer's pointer size. While the version
  # is 0.x, a minor release may break the API: 0.1 accepts 0.1.x only.
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(_nsts_compatibility SameMinorVersion)
  else()
    set(_nsts_compatibility SameMajorVersion)
  endif()
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/nstsConfigVersion.cmake"
                                   COMPATIBILITY ${_nsts_compatibility} ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/nstsConfig.cmake"
                "${CMAKE_CURRENT_BINARY_DIR}/nstsConfigVersion.cmake"
          DESTINATION ${NSTS_CMAKE_DIR})
  # pkg-config file for builds without CMake (`pkg-config --cflags nsts`: the include directory
  # and, through `Requires: eigen3`, Eigen's). Relocatable: its paths are relative to the .pc
  # file's own directory, so `cmake --install --prefix DIR` gives a correct file.
  set(_nsts_pc_dir "${CMAKE_INSTALL_DATAROOTDIR}/pkgconfig")
  if(IS_ABSOLUTE "${CMAKE_INSTALL_DATAROOTDIR}")
    set(_nsts_pc_prefix "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH _nsts_pc_up "/nsts-prefix/${_nsts_pc_dir}" "/nsts-prefix")
    string(REGEX REPLACE "/$" "" _nsts_pc_up "${_nsts_pc_up}")
    set(_nsts_pc_prefix "\${pcfiledir}/${_nsts_pc_up}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(_nsts_pc_includedir "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(_nsts_pc_includedir "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file(cmake/nsts.pc.in "${CMAKE_CURRENT_BINARY_DIR}/nsts.pc" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/nsts.pc" DESTINATION ${_nsts_pc_dir})
  # Always installed (whatever NSTS_WITH_SUITESPARSE): nstsConfig.cmake uses it when a consumer
  # asks for the suitesparse component.
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake"
          DESTINATION ${NSTS_CMAKE_DIR})
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/LICENSE"
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/nsts)
endif()

if(NSTS_BUILD_TESTS OR NSTS_BUILD_EXAMPLES OR NSTS_BUILD_BENCHMARKS OR NSTS_BUILD_FUZZERS)
  include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/nstsWarnings.cmake")
  # Examples and benchmark smoke runs are CTest tests too, so testing is enabled for any of the
  # three, not only for the test suite.
  enable_testing()
endif()

# Python 3 for the main job and the precision-work smoke test (found before the subdirectories,
# whose tests use it). Figures are drawn with matplotlib, which tools/setup installs for Debian's
# /usr/bin/python3; a python3 earlier on PATH (pyenv, a venv) may lack it, so take the first
# interpreter that imports it, else the first python3 found. -DNSTS_PYTHON3=<interpreter>
# chooses another. NSTS_PYTHON3_HAS_MATPLOTLIB says whether NSTS_PYTHON3 imports matplotlib.
if(NSTS_IS_TOP_LEVEL AND NSTS_BUILD_EXAMPLES)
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
  set(NSTS_PYTHON3_HAS_MATPLOTLIB OFF)
  if(NSTS_PYTHON3)
    execute_process(COMMAND "${NSTS_PYTHON3}" -c "import matplotlib"
                    RESULT_VARIABLE _nsts_python_rc OUTPUT_QUIET ERROR_QUIET)
    if(_nsts_python_rc EQUAL 0)
      set(NSTS_PYTHON3_HAS_MATPLOTLIB ON)
    else()
      message(STATUS "nsts: ${NSTS_PYTHON3} cannot import matplotlib: no precision-work charts "
                     "(run tools/setup or set NSTS_PYTHON3)")
    endif()
  endif()
endif()

if(NSTS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(NSTS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(NSTS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(NSTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The main job (`cmake --workflow --preset main`): build the examples, then let
# bench/order_table.py run them and print the order table, and bench/precision_work.py +
# bench/precision_charts.py sweep every integrator and draw the precision-work charts, and
# bench/stability_maps.py + bench/stability_projection.py draw the stability atlas's figures.
# Its figures go to ${_nsts_figures_dir} and its report to ${_nsts_results_md}, beside them (the
# report links figures/<name>.png): <build>/main-job/ by default, so that building the target
# leaves the checkout alone; docs/ (the tracked docs/figures/ and docs/results.md) with
# -DNSTS_MAIN_JOB_UPDATE_DOCS=ON, which the main workflow preset sets.
if(NSTS_MAIN_JOB_UPDATE_DOCS)
  set(_nsts_main_job_dir "${PROJECT_SOURCE_DIR}/docs")
else()
  set(_nsts_main_job_dir "${CMAKE_BINARY_DIR}/main-job")
endif()
set(_nsts_figures_dir "${_nsts_main_job_dir}/figures")
set(_nsts_results_md "${_nsts_main_job_dir}/results.md")
if(NSTS_IS_TOP_LEVEL AND NSTS_BUILD_EXAMPLES AND TARGET bouncing_ball AND TARGET linear_oscillator
   AND TARGET multibody)
  # After the order table: the precision-work sweep of every integrator (about 2 minutes on
  # 2 cores; CSV and JSON in <build>/precision_work/), then its charts and the generated
  # report, whose tables precision_charts.py prints.
  set(_nsts_pw_dir "${CMAKE_BINARY_DIR}/precision_work")
  if(NSTS_PYTHON3 AND NSTS_PYTHON3_HAS_MATPLOTLIB)
    set(_nsts_charts
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/precision_charts.py"
              --json "${_nsts_pw_dir}/precision_work.json"
              --figures "${_nsts_figures_dir}" --results "${_nsts_results_md}"
      # The stability atlas's figures (docs/stability.md), from the examples too (seconds).
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/stability_maps.py" --quiet
              --bin-dir "$<TARGET_FILE_DIR:bouncing_ball>" --figures "${_nsts_figures_dir}"
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/stability_projection.py" --quiet
              --bin-dir "$<TARGET_FILE_DIR:bouncing_ball>" --figures "${_nsts_figures_dir}")
  else()
    set(_nsts_charts
      COMMAND "${CMAKE_COMMAND}" -E echo
              "main-job: ${NSTS_PYTHON3} cannot import matplotlib: no charts; run tools/setup"
      COMMAND "${CMAKE_COMMAND}" -E false)
  endif()
  if(NSTS_PYTHON3)
    add_custom_target(main-job
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/order_table.py"
              --bin-dir "$<TARGET_FILE_DIR:bouncing_ball>"
      COMMAND "${NSTS_PYTHON3}" "${PROJECT_SOURCE_DIR}/bench/precision_work.py"
              --bin-dir "$<TARGET_FILE_DIR:bouncing_ball>" --out "${_nsts_pw_dir}" --jobs 2
      ${_nsts_charts}
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
      USES_TERMINAL
      COMMENT "Main job: order table, precision-work sweep and charts (into ${_nsts_main_job_dir})")
  else()
    add_custom_target(main-job
      COMMAND "${CMAKE_COMMAND}" -E echo
              "main-job: no python3 found; run tools/setup or set NSTS_PYTHON3"
      COMMAND "${CMAKE_COMMAND}" -E false)
  endif()
  add_dependencies(main-job bouncing_ball linear_oscillator multibody lcp_solve)
endif()
