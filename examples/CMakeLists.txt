# The examples need CLI11 for their command line (a dependency of the examples only).
find_package(CLI11 REQUIRED CONFIG)

foreach(example bouncing_ball linear_oscillator multibody lcp_solve)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE nsts::nsts CLI11::CLI11)
  nsts_strict_target(${example})
endforeach()
# --integrator event-driven needs the optional sundials component (NSTS_HAS_SUNDIALS); without
# it the examples still build and reject that integrator (exit 2).
if(TARGET nsts::sundials)
  target_link_libraries(bouncing_ball PRIVATE nsts::sundials)
  target_link_libraries(linear_oscillator PRIVATE nsts::sundials)
  target_link_libraries(multibody PRIVATE nsts::sundials)
endif()

if(NSTS_BUILD_TESTS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/examples_tests.cmake)
endif()
