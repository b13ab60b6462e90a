# Install tests (label `install`): a small consumer project built against nsts the two ways a
# user would, each as a fresh CMake project driven by run_step.cmake:
#   install.install           configure nsts alone (tests/examples/benchmarks OFF), install it
#                             into a prefix inside this build tree            (fixture setup)
#   install.find_package      consumer with find_package(nsts 0.1 CONFIG REQUIRED) on that prefix
#   install.version           find_package(nsts <version>) accepts and rejects the install as
#                             SameMinorVersion while nsts is 0.x (0.1 accepts 0.1.x, refuses 0.0
#                             and 0.2; SameMajorVersion from 1.0), the installed version file
#                             applies the same rule to other versions, and ignores the
#                             consumer's pointer size
#   install.add_subdirectory  consumer with add_subdirectory(<nsts source>): builds none of
#                             nsts's tests/examples/benchmarks, inherits none of its warnings
#   install.find_package_suitesparse
#                             consumer with find_package(nsts CONFIG REQUIRED COMPONENTS
#                             suitesparse): nsts::suitesparse links CHOLMOD (only when this build
#                             found SuiteSparse)
#   install.suitesparse_absent
#                             the same consumer with SuiteSparse hidden
#                             (CMAKE_DISABLE_FIND_PACKAGE_SuiteSparse): nsts without the component
#                             still works, asking for it fails cleanly
#   install.find_package_sundials, install.sundials_absent
#                             the same two for the optional sundials component
#                             (sundials_consumer: nsts::event_driven on CVODE, or SUNDIALS hidden
#                             with CMAKE_DISABLE_FIND_PACKAGE_SUNDIALS)
#   install.eigen_version     find_package(nsts) with stand-ins for Eigen 5.0 (accepted, though
#                             its version file refuses a request for 3.3) and Eigen 3.2 (refused,
#                             naming it): see eigen_version_check/CMakeLists.txt
#   install.pkg_config        pkg_config_consumer/main.cpp compiled by one compiler call with
#                             `pkg-config --cflags nsts` on that prefix (skipped, saying so, when
#                             pkg-config is not installed)
# The consumer keeps its own CMAKE_CXX_STANDARD 20, which nsts must leave alone.

set(_nsts_install_work "${CMAKE_CURRENT_BINARY_DIR}/work")
set(_nsts_install_build_type "${CMAKE_BUILD_TYPE}")
if(NOT _nsts_install_build_type)
  set(_nsts_install_build_type Release)
endif()

set(_nsts_install_args
    "-DNSTS_SOURCE_DIR=${nsts_SOURCE_DIR}"
    "-DNSTS_VERSION=${nsts_VERSION}"
    "-DTESTS_DIR=${CMAKE_CURRENT_SOURCE_DIR}"
    "-DWORK_DIR=${_nsts_install_work}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DGENERATOR_PLATFORM=${CMAKE_GENERATOR_PLATFORM}"
    "-DGENERATOR_TOOLSET=${CMAKE_GENERATOR_TOOLSET}"
    "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DBUILD_TYPE=${_nsts_install_build_type}"
    "-DEIGEN3_DIR=${Eigen3_DIR}")

foreach(_step install find_package version eigen_version add_subdirectory)
  add_test(NAME install.${_step}
           COMMAND "${CMAKE_COMMAND}" ${_nsts_install_args} -DSTEP=${_step}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_step.cmake")
  set_tests_properties(install.${_step} PROPERTIES LABELS install TIMEOUT 300)
endforeach()
set_tests_properties(install.install PROPERTIES FIXTURES_SETUP nsts_installed)
set_tests_properties(install.find_package install.version install.eigen_version
                     PROPERTIES FIXTURES_REQUIRED nsts_installed)

# A build without CMake through nsts.pc.
add_test(NAME install.pkg_config
         COMMAND "${CMAKE_COMMAND}" ${_nsts_install_args} -DSTEP=pkg_config
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/run_step.cmake")
set_tests_properties(install.pkg_config PROPERTIES LABELS install TIMEOUT 300
                     FIXTURES_REQUIRED nsts_installed
                     SKIP_REGULAR_EXPRESSION "install test step 'pkg_config': skipped")

# The optional suitesparse component (see suitesparse_consumer/CMakeLists.txt).
set(_nsts_install_suitesparse_steps suitesparse_absent)
if(TARGET nsts::suitesparse)
  list(APPEND _nsts_install_suitesparse_steps find_package_suitesparse)
endif()
foreach(_step IN LISTS _nsts_install_suitesparse_steps)
  add_test(NAME install.${_step}
           COMMAND "${CMAKE_COMMAND}" ${_nsts_install_args} -DSTEP=${_step}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_step.cmake")
  set_tests_properties(install.${_step} PROPERTIES LABELS install TIMEOUT 300
                       FIXTURES_REQUIRED nsts_installed)
endforeach()

# The optional sundials component (see sundials_consumer/CMakeLists.txt).
set(_nsts_install_sundials_steps sundials_absent)
if(TARGET nsts::sundials)
  list(APPEND _nsts_install_sundials_steps find_package_sundials)
endif()
foreach(_step IN LISTS _nsts_install_sundials_steps)
  add_test(NAME install.${_step}
           COMMAND "${CMAKE_COMMAND}" ${_nsts_install_args} -DSTEP=${_step}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_step.cmake")
  set_tests_properties(install.${_step} PROPERTIES LABELS install TIMEOUT 300
                       FIXTURES_REQUIRED nsts_installed)
endforeach()
