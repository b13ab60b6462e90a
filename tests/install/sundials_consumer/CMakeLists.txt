# A user's project asking for nsts's optional `sundials` component, in one of two settings
# (SUNDIALS_EXPECTED):
#   ON   SUNDIALS installed: find_package(nsts) without the component must not look for it;
#        find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS sundials) must then define
#        nsts::sundials (nsts::nsts + CVODE, NSTS_HAS_SUNDIALS=1); main.cpp integrates the
#        bouncing ball with nsts::event_driven up to its first impact
#   OFF  configured with -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON, as on a machine without it:
#        find_package(nsts) without the component works, OPTIONAL_COMPONENTS reports it
#        missing, COMPONENTS (required) makes find_package fail; main.cpp uses nsts::nsts alone
# Either way nsts's config leaves the project's variables alone.
cmake_minimum_required(VERSION 3.16)
project(nsts_sundials_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/consumer-modules")
set(module_path_before "${CMAKE_MODULE_PATH}")

option(SUNDIALS_EXPECTED "SUNDIALS is installed (ON) or hidden (OFF)" ON)

find_package(nsts 0.1 CONFIG REQUIRED)
if(TARGET nsts::sundials OR TARGET SUNDIALS::cvode)
  message(FATAL_ERROR "find_package(nsts) without components looked for SUNDIALS")
endif()

if(SUNDIALS_EXPECTED)
  find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS sundials)
  if(NOT nsts_sundials_FOUND OR NOT TARGET nsts::sundials)
    message(FATAL_ERROR "COMPONENTS sundials: nsts_sundials_FOUND='${nsts_sundials_FOUND}', "
                        "nsts::sundials not defined")
  endif()
  get_target_property(definitions nsts::sundials INTERFACE_COMPILE_DEFINITIONS)
  get_target_property(libraries nsts::sundials INTERFACE_LINK_LIBRARIES)
  if(NOT "NSTS_HAS_SUNDIALS=1" IN_LIST definitions OR NOT "nsts::nsts" IN_LIST libraries
     OR NOT TARGET SUNDIALS::cvode)
    message(FATAL_ERROR "nsts::sundials: definitions '${definitions}', links '${libraries}'")
  endif()
  # Asked again (another find_package in the same directory): the target is reused.
  find_package(nsts 0.1 CONFIG REQUIRED COMPONENTS sundials)
  set(nsts_library nsts::sundials)
else()
  find_package(nsts 0.1 CONFIG OPTIONAL_COMPONENTS sundials)
  if(NOT nsts_FOUND OR nsts_sundials_FOUND OR TARGET nsts::sundials)
    message(FATAL_ERROR "OPTIONAL_COMPONENTS sundials without SUNDIALS: nsts_FOUND="
                        "'${nsts_FOUND}', nsts_sundials_FOUND='${nsts_sundials_FOUND}'")
  endif()
  find_package(nsts 0.1 CONFIG QUIET COMPONENTS sundials)
  if(nsts_FOUND OR NOT nsts_NOT_FOUND_MESSAGE MATCHES "sundials.*CVODE")
    message(FATAL_ERROR "COMPONENTS sundials without SUNDIALS: nsts_FOUND='${nsts_FOUND}', "
                        "message '${nsts_NOT_FOUND_MESSAGE}'")
  endif()
  set(nsts_library nsts::nsts)
endif()

if(NOT CMAKE_MODULE_PATH STREQUAL module_path_before)
  message(FATAL_ERROR "nsts changed CMAKE_MODULE_PATH to '${CMAKE_MODULE_PATH}'")
endif()
foreach(variable SUNDIALS_FOUND SUNDIALS_DIR_FOUND SUNDIALS_cvode_FOUND SUNDIALS_VERSION
                 _installed_components)
  if(DEFINED ${variable})
    message(FATAL_ERROR "nsts's config left ${variable} = '${${variable}}' in the consumer's scope")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ${nsts_library})
if(SUNDIALS_EXPECTED)
  target_compile_definitions(consumer PRIVATE EXPECT_SUNDIALS=1)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
elseif(MSVC)
  target_compile_options(consumer PRIVATE /W4 /WX)
endif()

enable_testing()
add_test(NAME consumer_runs COMMAND consumer)
