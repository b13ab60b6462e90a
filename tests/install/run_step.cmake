# One step of the install tests (see CMakeLists.txt beside this file), run as
#   cmake -DSTEP=<install|find_package|version|add_subdirectory|find_package_suitesparse|
#                 suitesparse_absent|find_package_sundials|sundials_absent> -DNSTS_SOURCE_DIR=... \
#         -DNSTS_VERSION=... -DTESTS_DIR=... -DWORK_DIR=... -DGENERATOR=... -DBUILD_TYPE=...
#         [-DGENERATOR_PLATFORM=...] [-DGENERATOR_TOOLSET=...] [-DMAKE_PROGRAM=...]
#         [-DCXX_COMPILER=...] [-DEIGEN3_DIR=...] -P run_step.cmake
# Every build directory is made afresh, so a stale cache never hides a packaging bug.
cmake_minimum_required(VERSION 3.16)

foreach(_var STEP NSTS_SOURCE_DIR NSTS_VERSION TESTS_DIR WORK_DIR GENERATOR BUILD_TYPE)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "run_step.cmake: -D${_var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(config_dir "${prefix}/share/cmake/nsts")

# The generator and toolchain of the enclosing build, for every nested configure.
set(toolchain_args --no-warn-unused-cli -G "${GENERATOR}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
if(GENERATOR_PLATFORM)
  list(APPEND toolchain_args -A "${GENERATOR_PLATFORM}")
endif()
if(GENERATOR_TOOLSET)
  list(APPEND toolchain_args -T "${GENERATOR_TOOLSET}")
endif()
if(MAKE_PROGRAM)
  list(APPEND toolchain_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CXX_COMPILER)
  list(APPEND toolchain_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(EIGEN3_DIR)
  list(APPEND toolchain_args "-DEigen3_DIR=${EIGEN3_DIR}")
endif()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc COMMAND_ECHO STDOUT)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test step '${STEP}': command failed (${rc})")
  endif()
endfunction()

# configure + build + run one consumer-side project (its own CTest runs its executable).
function(build_and_run name source_dir)
  set(build_dir "${WORK_DIR}/${name}")
  file(REMOVE_RECURSE "${build_dir}")
  run("${CMAKE_COMMAND}" -S "${source_dir}" -B "${build_dir}" ${toolchain_args} ${ARGN})
  run("${CMAKE_COMMAND}" --build "${build_dir}" --config "${BUILD_TYPE}")
  execute_process(COMMAND "${CMAKE_CTEST_COMMAND}" -C "${BUILD_TYPE}" --output-on-failure
                          --no-tests=error
                  WORKING_DIRECTORY "${build_dir}" RESULT_VARIABLE rc COMMAND_ECHO STDOUT)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test step '${STEP}': the consumer's tests failed (${rc})")
  endif()
endfunction()

function(require_installed)
  foreach(file IN LISTS ARGN)
    if(NOT EXISTS "${prefix}/${file}")
      message(FATAL_ERROR "install test: '${file}' missing from the install prefix ${prefix}")
    endif()
  endforeach()
endfunction()

if(STEP STREQUAL "install")
  set(build_dir "${WORK_DIR}/nsts-build")
  file(REMOVE_RECURSE "${build_dir}" "${prefix}")
  run("${CMAKE_COMMAND}" -S "${NSTS_SOURCE_DIR}" -B "${build_dir}" ${toolchain_args}
      -DNSTS_BUILD_TESTS=OFF -DNSTS_BUILD_EXAMPLES=OFF -DNSTS_BUILD_BENCHMARKS=OFF)
  run("${CMAKE_COMMAND}" --build "${build_dir}" --config "${BUILD_TYPE}")
  run("${CMAKE_COMMAND}" --install "${build_dir}" --config "${BUILD_TYPE}" --prefix "${prefix}")
  require_installed(include/nsts/version.hpp include/nsts/core/types.hpp
                    share/cmake/nsts/nstsConfig.cmake share/cmake/nsts/nstsConfigVersion.cmake
                    share/cmake/nsts/nstsTargets.cmake share/doc/nsts/LICENSE)
  # Header-only: nothing compiled may be installed.
  file(GLOB_RECURSE binaries "${prefix}/*.a" "${prefix}/*.so" "${prefix}/*.so.*" "${prefix}/bin/*")
  if(binaries)
    message(FATAL_ERROR "install test: binaries installed by a header-only library: ${binaries}")
  endif()

elseif(STEP STREQUAL "find_package")
  build_and_run(consumer-find_package "${TESTS_DIR}/consumer" -DCONSUMER_MODE=find_package
                "-DCMAKE_PREFIX_PATH=${prefix}" "-DEXPECTED_NSTS_DIR=${config_dir}"
                "-DEXPECTED_NSTS_VERSION=${NSTS_VERSION}")

elseif(STEP STREQUAL "version")
  # A real find_package() that must reject the install (see version_check/CMakeLists.txt).
  build_and_run(version-check "${TESTS_DIR}/version_check" "-DCMAKE_PREFIX_PATH=${prefix}"
                "-DEXPECTED_NSTS_VERSION=${NSTS_VERSION}")
  # ARCH_INDEPENDENT: a consumer with another pointer size (2 bytes: no real platform) is fine.
  set(CMAKE_SIZEOF_VOID_P 2)
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" PACKAGE_FIND_VERSION "${NSTS_VERSION}")
  set(PACKAGE_FIND_VERSION_MAJOR "${CMAKE_MATCH_1}")
  set(PACKAGE_FIND_VERSION_MINOR "${CMAKE_MATCH_2}")
  include("${config_dir}/nstsConfigVersion.cmake")
  if(NOT PACKAGE_VERSION_COMPATIBLE OR PACKAGE_VERSION_UNSUITABLE)
    message(FATAL_ERROR "install test: nstsConfigVersion.cmake rejects a consumer whose pointer "
                        "size differs (PACKAGE_VERSION=${PACKAGE_VERSION}); it must be "
                        "ARCH_INDEPENDENT")
  endif()

elseif(STEP STREQUAL "add_subdirectory")
  # Strict warnings and sanitizers requested for nsts: they must stay on nsts's own targets.
  build_and_run(consumer-add_subdirectory "${TESTS_DIR}/consumer" -DCONSUMER_MODE=add_subdirectory
                "-DNSTS_SOURCE_DIR=${NSTS_SOURCE_DIR}" "-DEXPECTED_NSTS_VERSION=${NSTS_VERSION}"
                -DNSTS_WARNINGS_AS_ERRORS=ON -DNSTS_SANITIZE=ON)

elseif(STEP STREQUAL "find_package_suitesparse")
  # find_package(nsts CONFIG REQUIRED COMPONENTS suitesparse) on the prefix, SuiteSparse present.
  require_installed(share/cmake/nsts/FindSuiteSparse.cmake)
  build_and_run(consumer-suitesparse "${TESTS_DIR}/suitesparse_consumer" -DSUITESPARSE_EXPECTED=ON
                "-DCMAKE_PREFIX_PATH=${prefix}")

elseif(STEP STREQUAL "suitesparse_absent")
  # The same consumer with SuiteSparse hidden: nsts alone works, the component is reported missing.
  require_installed(share/cmake/nsts/FindSuiteSparse.cmake)
  build_and_run(consumer-suitesparse-absent "${TESTS_DIR}/suitesparse_consumer"
                -DSUITESPARSE_EXPECTED=OFF "-DCMAKE_PREFIX_PATH=${prefix}"
                -DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON)

elseif(STEP STREQUAL "find_package_sundials")
  # find_package(nsts CONFIG REQUIRED COMPONENTS sundials) on the prefix, SUNDIALS present.
  build_and_run(consumer-sundials "${TESTS_DIR}/sundials_consumer" -DSUNDIALS_EXPECTED=ON
                "-DCMAKE_PREFIX_PATH=${prefix}")

elseif(STEP STREQUAL "sundials_absent")
  # The same consumer with SUNDIALS hidden: nsts alone works, the component is reported missing.
  build_and_run(consumer-sundials-absent "${TESTS_DIR}/sundials_consumer"
                -DSUNDIALS_EXPECTED=OFF "-DCMAKE_PREFIX_PATH=${prefix}"
                -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON)

else()
  message(FATAL_ERROR "run_step.cmake: unknown STEP '${STEP}'")
endif()
message(STATUS "install test step '${STEP}': passed")
