# tests/sundials: the optional event-driven integrator on CVODE (sundials/event_driven.hpp);
# only when the sundials component is enabled.
#   sundials_event_driven_test        parameters, failure reporting, counters, contact logic
#   sundials_event_driven_accuracy_test
#                                     impact times and q on a grid against the exact solutions,
#                                     the accumulation guard and the resting-contact heuristic
#   sundials_event_driven_scenes_test the multibody scenes (column, block, double pendulum)
if(TARGET nsts::sundials)
  nsts_add_test(sundials_event_driven_test LABEL unit SOURCES event_driven_test.cpp
                LINK nsts::sundials)
  nsts_add_test(sundials_event_driven_accuracy_test LABEL convergence
                SOURCES event_driven_accuracy_test.cpp LINK nsts::sundials)
  nsts_add_test(sundials_event_driven_scenes_test LABEL unit SOURCES event_driven_scenes_test.cpp
                LINK nsts::sundials)
endif()
