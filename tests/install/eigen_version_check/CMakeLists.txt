# find_package(nsts) with the Eigen package at Eigen3_DIR (run_step.cmake, step eigen_version,
# writes stand-ins for Eigen 5.0 and 3.2): nsts asks for Eigen without a version, so Eigen 5,
# whose version file (SameMajorVersion) refuses a request for 3.3, is accepted; an Eigen older
# than 3.3 makes find_package(nsts REQUIRED) fail with a message naming its version.
cmake_minimum_required(VERSION 3.16)
project(nsts_eigen_version_check LANGUAGES NONE)

find_package(nsts CONFIG REQUIRED)
if(NOT TARGET nsts::nsts OR NOT Eigen3_VERSION STREQUAL EXPECTED_EIGEN_VERSION)
  message(FATAL_ERROR "nsts found with Eigen '${Eigen3_VERSION}' (${Eigen3_DIR}), expected "
                      "${EXPECTED_EIGEN_VERSION}")
endif()
message(STATUS "nsts found with Eigen ${Eigen3_VERSION}: good")

enable_testing()
add_test(NAME eigen_accepted COMMAND "${CMAKE_COMMAND}" -E echo "Eigen ${Eigen3_VERSION} accepted")
