nsts_add_test(norms_test LABEL unit UNITY_BATCH 4
              SOURCES grid_norms_test.cpp hausdorff_test.cpp order_fit_test.cpp
                      reference_errors_test.cpp)
nsts_add_test(norms_streaming_errors_test LABEL unit SOURCES streaming_errors_test.cpp)
