nsts_add_test(model_test LABEL unit UNITY_BATCH 3
              SOURCES inertia_test.cpp impact_law_test.cpp system_test.cpp force_test.cpp
                      constraints_test.cpp model_check_test.cpp)
