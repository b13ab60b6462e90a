# A user's project asking for nsts's optional `suitesparse` component, in one of two settings
# (SUITESPARSE_EXPECTED):
#   ON   SuiteSparse installed: find_package(nsts) without the component must not look for it;
#        find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS suitesparse) must then define
#        nsts::suitesparse (nsts::nsts + CHOLMOD, NSTS_HAS_CHOLMOD=1); main.cpp factorizes with
#        nsts::cholmod_llt
#   OFF  configured with -DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON, as on a machine without
#        it: find_package(nsts) without the component works, OPTIONAL_COMPONENTS reports it
#        missing, COMPONENTS (required) makes find_package fail; main.cpp uses nsts::nsts alone
# Either way nsts's config leaves the project's variables alone, CMAKE_MODULE_PATH included.
cmake_minimum_required(VERSION 3.16)
project(nsts_suitesparse_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The consumer's own module path: nsts's config may search its FindSuiteSparse.cmake first, but
# must give this back unchanged.
set(CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/consumer-modules")
set(module_path_before "${CMAKE_MODULE_PATH}")

option(SUITESPARSE_EXPECTED "SuiteSparse is installed (ON) or hidden (OFF)" ON)

find_package(nsts 0.1 CONFIG REQUIRED)
if(TARGET nsts::suitesparse OR TARGET SuiteSparse::CHOLMOD)
  message(FATAL_ERROR "find_package(nsts) without components looked for SuiteSparse")
endif()

if(SUITESPARSE_EXPECTED)
  find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS suitesparse)
  if(NOT nsts_suitesparse_FOUND OR NOT TARGET nsts::suitesparse)
    message(FATAL_ERROR "COMPONENTS suitesparse: nsts_suitesparse_FOUND="
                        "'${nsts_suitesparse_FOUND}', nsts::suitesparse not defined")
  endif()
  get_target_property(definitions nsts::suitesparse INTERFACE_COMPILE_DEFINITIONS)
  get_target_property(libraries nsts::suitesparse INTERFACE_LINK_LIBRARIES)
  if(NOT "NSTS_HAS_CHOLMOD=1" IN_LIST definitions OR NOT "nsts::nsts" IN_LIST libraries
     OR NOT TARGET SuiteSparse::CHOLMOD)
    message(FATAL_ERROR "nsts::suitesparse: definitions '${definitions}', links '${libraries}'")
  endif()
  # Asked again (another find_package in the same directory): the target is reused.
  find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS suitesparse)
  set(nsts_library nsts::suitesparse)
else()
  find_package(nsts 0.1 CONFIG OPTIONAL_COMPONENTS suitesparse)
  if(NOT nsts_FOUND OR nsts_suitesparse_FOUND OR TARGET nsts::suitesparse)
    message(FATAL_ERROR "OPTIONAL_COMPONENTS suitesparse without SuiteSparse: nsts_FOUND="
                        "'${nsts_FOUND}', nsts_suitesparse_FOUND='${nsts_suitesparse_FOUND}'")
  endif()
  find_package(nsts 0.1 CONFIG QUIET COMPONENTS suitesparse)
  if(nsts_FOUND OR NOT nsts_NOT_FOUND_MESSAGE MATCHES "suitesparse.*CHOLMOD")
    message(FATAL_ERROR "COMPONENTS suitesparse without SuiteSparse: nsts_FOUND='${nsts_FOUND}', "
                        "message '${nsts_NOT_FOUND_MESSAGE}'")
  endif()
  find_package(nsts 0.1 CONFIG QUIET COMPONENTS no_such_component)
  if(nsts_FOUND OR NOT nsts_NOT_FOUND_MESSAGE MATCHES "unknown component 'no_such_component'")
    message(FATAL_ERROR "an unknown required component was accepted")
  endif()
  set(nsts_library nsts::nsts)
endif()

if(NOT CMAKE_MODULE_PATH STREQUAL module_path_before)
  message(FATAL_ERROR "nsts changed CMAKE_MODULE_PATH to '${CMAKE_MODULE_PATH}'")
endif()
foreach(variable SuiteSparse_FOUND SuiteSparse_LIBRARIES SuiteSparse_INCLUDE_DIRS
                 SuiteSparse_CHOLMOD_FOUND CHOLMOD_FOUND _SuiteSparse_components)
  if(DEFINED ${variable})
    message(FATAL_ERROR "nsts's config left ${variable} = '${${variable}}' in the consumer's scope")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ${nsts_library})
if(SUITESPARSE_EXPECTED)
  target_compile_definitions(consumer PRIVATE EXPECT_CHOLMOD=1)
endif()
# nsts's public headers must compile cleanly under a consumer's common warning flags (their own
# dependencies' headers come in as system headers).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
elseif(MSVC)
  target_compile_options(consumer PRIVATE /W4 /WX)
endif()

enable_testing()
add_test(NAME consumer_runs COMMAND consumer)
