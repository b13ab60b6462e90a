# Performance contracts that are not timings: no heap allocation per step with fixed sizes, and
# the hand-written baseline of bench/step_bench.cpp computing what nsts computes.
#
# The allocation test replaces the global operator new and wraps malloc (every malloc of the
# executable goes through its counting __wrap_malloc: Eigen's heap storage comes from
# std::malloc, which the replaced operator new does not see). It is not built with the
# sanitizers, which intercept the same functions, and whose instrumentation of this one file
# (every stepper on fixed and dynamic models) took over 15 minutes to compile.
if(NOT NSTS_SANITIZE)
  nsts_add_test(perf_allocation_test LABEL unit SOURCES allocation_test.cpp)
  target_link_options(perf_allocation_test PRIVATE "LINKER:--wrap=malloc")
  # GCC 12 flags the replaced operator delete's std::free as mismatched with operator new,
  # not seeing that the replaced operator new allocates with std::malloc.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(perf_allocation_test PRIVATE -Wno-mismatched-new-delete)
  endif()
endif()
nsts_add_test(perf_hand_loop_test LABEL unit SOURCES hand_loop_test.cpp)
