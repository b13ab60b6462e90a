nsts_add_test(integrate_test LABEL unit UNITY_BATCH 3
              SOURCES integrate_const_test.cpp observers_test.cpp long_run_test.cpp)
