nsts_add_test(adaptive_test LABEL unit UNITY_BATCH 2
              SOURCES adaptive_moreau_test.cpp integrate_adaptive_test.cpp)
nsts_add_test(adaptive_precision_work_test LABEL convergence SOURCES precision_work_test.cpp)
