# One step of the install tests (see CMakeLists.txt beside this file), run as
#   cmake -DSTEP=<install|find_package|version|add_subdirectory|find_package_suitesparse|
#                 suitesparse_absent|find_package_sundials|sundials_absent|eigen_version|
#                 pkg_config> -DNSTS_SOURCE_DIR=... \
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
                    share/cmake/nsts/nstsTargets.cmake share/pkgconfig/nsts.pc
                    share/doc/nsts/LICENSE)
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
  # Real find_package() calls that must accept or reject the install (version_check/).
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
  # The installed file's rule for other releases: the same file with another version written in
  # it, asked for a version. While nsts is 0.x, SameMinorVersion: 0.1 accepts 0.1.x, refuses
  # 0.2; from 1.0 on, SameMajorVersion.
  unset(CMAKE_SIZEOF_VOID_P)
  file(READ "${config_dir}/nstsConfigVersion.cmake" version_file)
  function(check_version installed requested expected)
    string(REPLACE "\"${NSTS_VERSION}\"" "\"${installed}\"" text "${version_file}")
    if(NOT text MATCHES "set\\(PACKAGE_VERSION \"${installed}\"\\)")
      message(FATAL_ERROR "install test: no PACKAGE_VERSION \"${NSTS_VERSION}\" in "
                          "${config_dir}/nstsConfigVersion.cmake")
    endif()
    set(file "${WORK_DIR}/version-rule/nstsConfigVersion.cmake")
    file(WRITE "${file}" "${text}")
    set(PACKAGE_FIND_VERSION "${requested}")
    string(REPLACE "." ";" parts "${requested}.0.0")
    list(GET parts 0 PACKAGE_FIND_VERSION_MAJOR)
    list(GET parts 1 PACKAGE_FIND_VERSION_MINOR)
    list(GET parts 2 PACKAGE_FIND_VERSION_PATCH)
    include("${file}")
    if(PACKAGE_VERSION_COMPATIBLE AND NOT PACKAGE_VERSION_UNSUITABLE)
      set(got TRUE)
    else()
      set(got FALSE)
    endif()
    if(NOT got STREQUAL expected)
      message(FATAL_ERROR "install test: nsts ${installed}'s nstsConfigVersion.cmake asked for "
                          "${requested}: compatible=${got}, expected ${expected}")
    endif()
    message(STATUS "nsts ${installed} asked for ${requested}: compatible=${got}: good")
  endfunction()
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)\\.([0-9]+)" _ "${NSTS_VERSION}")
  set(major "${CMAKE_MATCH_1}")
  set(minor "${CMAKE_MATCH_2}")
  math(EXPR patch "${CMAKE_MATCH_3} + 7")
  math(EXPR next_minor "${minor} + 1")
  math(EXPR next_major "${major} + 1")
  check_version("${major}.${minor}.${patch}" "${major}.${minor}" TRUE)
  check_version("${major}.${minor}.${patch}" "${NSTS_VERSION}" TRUE)
  check_version("${NSTS_VERSION}" "${major}.${minor}.${patch}" FALSE)
  check_version("${NSTS_VERSION}" "${major}.${next_minor}" FALSE)
  check_version("${next_major}.0.0" "${major}.${minor}" FALSE)
  if(major EQUAL 0)
    check_version("${major}.${next_minor}.0" "${major}.${minor}" FALSE)
  else()
    check_version("${major}.${next_minor}.0" "${major}.${minor}" TRUE)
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

elseif(STEP STREQUAL "eigen_version")
  # Stand-ins for Eigen packages this machine does not have (a config file defining Eigen3::Eigen
  # and a SameMajorVersion version file, as Eigen 3.4.90 and 5.x ship): 5.0.0 must be accepted,
  # 3.2.10 refused by nstsConfig.cmake with its version named (eigen_version_check/).
  include(CMakePackageConfigHelpers)
  foreach(version 5.0.0 3.2.10)
    set(eigen_dir "${WORK_DIR}/eigen-${version}/share/eigen3/cmake")
    file(REMOVE_RECURSE "${WORK_DIR}/eigen-${version}")
    write_basic_package_version_file("${eigen_dir}/Eigen3ConfigVersion.cmake" VERSION ${version}
                                     COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
    file(WRITE "${eigen_dir}/Eigen3Config.cmake"
         "if(NOT TARGET Eigen3::Eigen)\n  add_library(Eigen3::Eigen INTERFACE IMPORTED)\nendif()\n"
         "set(EIGEN3_VERSION_STRING ${version})\n")
  endforeach()
  build_and_run(eigen-5 "${TESTS_DIR}/eigen_version_check" "-DCMAKE_PREFIX_PATH=${prefix}"
                "-DEigen3_DIR=${WORK_DIR}/eigen-5.0.0/share/eigen3/cmake"
                -DEXPECTED_EIGEN_VERSION=5.0.0)
  set(build_dir "${WORK_DIR}/eigen-3.2")
  file(REMOVE_RECURSE "${build_dir}")
  execute_process(COMMAND "${CMAKE_COMMAND}" -S "${TESTS_DIR}/eigen_version_check"
                          -B "${build_dir}" ${toolchain_args} "-DCMAKE_PREFIX_PATH=${prefix}"
                          "-DEigen3_DIR=${WORK_DIR}/eigen-3.2.10/share/eigen3/cmake"
                          -DEXPECTED_EIGEN_VERSION=3.2.10
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "[ \t\r\n]+" " " err "${err}")
  if(rc EQUAL 0 OR NOT err MATCHES "nsts needs Eigen 3.3 or newer; found Eigen '3.2.10'")
    message(FATAL_ERROR "install test: find_package(nsts REQUIRED) with Eigen 3.2.10 did not "
                        "fail naming it (exit ${rc}):\n${out}${err}")
  endif()
  message(STATUS "find_package(nsts REQUIRED) with Eigen 3.2.10 fails: ${err}")

elseif(STEP STREQUAL "pkg_config")
  # A build without CMake: pkg_config_consumer/main.cpp compiled by one compiler call with
  # `pkg-config --cflags nsts` on the prefix's nsts.pc (whose `Requires: eigen3` adds Eigen's).
  find_program(pkg_config NAMES pkg-config pkgconf)
  if(NOT pkg_config)
    message(STATUS "install test step '${STEP}': skipped: pkg-config not found (Debian: "
                   "pkgconf, which tools/setup installs)")
    return()
  endif()
  require_installed(share/pkgconfig/nsts.pc)
  if(DEFINED ENV{PKG_CONFIG_PATH} AND NOT "$ENV{PKG_CONFIG_PATH}" STREQUAL "")
    set(ENV{PKG_CONFIG_PATH} "${prefix}/share/pkgconfig:$ENV{PKG_CONFIG_PATH}")
  else()
    set(ENV{PKG_CONFIG_PATH} "${prefix}/share/pkgconfig")
  endif()
  foreach(query modversion cflags)
    execute_process(COMMAND "${pkg_config}" --${query} nsts RESULT_VARIABLE rc
                    OUTPUT_VARIABLE ${query} OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ECHO STDOUT)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "install test: pkg-config --${query} nsts failed (${rc})")
    endif()
  endforeach()
  message(STATUS "pkg-config --cflags nsts: ${cflags}")
  if(NOT modversion STREQUAL NSTS_VERSION)
    message(FATAL_ERROR "install test: pkg-config says nsts ${modversion}, expected "
                        "${NSTS_VERSION}")
  endif()
  # The include directory must be the prefix's (nsts.pc is relocatable: `cmake --install
  # --prefix` chooses where it goes).
  separate_arguments(cflags UNIX_COMMAND "${cflags}")
  get_filename_component(expected_include "${prefix}/include" REALPATH)
  set(found_include FALSE)
  foreach(flag IN LISTS cflags)
    if(flag MATCHES "^-I(.+)")
      get_filename_component(dir "${CMAKE_MATCH_1}" REALPATH)
      if(dir STREQUAL expected_include)
        set(found_include TRUE)
      endif()
    endif()
  endforeach()
  if(NOT found_include)
    message(FATAL_ERROR "install test: pkg-config --cflags nsts has no -I${prefix}/include")
  endif()
  set(compiler "${CXX_COMPILER}")
  if(NOT compiler)
    set(compiler c++)
  endif()
  set(build_dir "${WORK_DIR}/consumer-pkg_config")
  file(REMOVE_RECURSE "${build_dir}")
  file(MAKE_DIRECTORY "${build_dir}")
  run("${compiler}" -std=c++17 ${cflags} "-DEXPECTED_NSTS_VERSION=\"${NSTS_VERSION}\""
      "${TESTS_DIR}/pkg_config_consumer/main.cpp" -o "${build_dir}/consumer")
  run("${build_dir}/consumer")

else()
  message(FATAL_ERROR "run_step.cmake: unknown STEP '${STEP}'")
endif()
message(STATUS "install test step '${STEP}': passed")
