# The stability atlas (docs/stability.md): one test per regime where a method stops being
# stable or right, asserting the predicted boundary and the status a user sees. Label
# `stability` (ctest -L stability). With the optional sundials component the event-driven
# case of nonsmooth_stability_test.cpp is compiled too (nsts::sundials defines
# NSTS_HAS_SUNDIALS=1); without it that case is left out and the rest runs unchanged.
set(_nsts_stability_link)
if(TARGET nsts::sundials)
  set(_nsts_stability_link nsts::sundials)
endif()
# Not under the sanitizers: the code paths these boundary measurements enter (overflow to
# non_finite, LCP failures, the closing rule) are each run under ASan + UBSan by the unit tests,
# and the asan preset's compile of this batch would add a minute to CI for no new path.
nsts_add_test(stability_test LABEL stability NO_SANITIZE UNITY_BATCH 2
              SOURCES smooth_stability_test.cpp nonsmooth_stability_test.cpp
              LINK ${_nsts_stability_link})
