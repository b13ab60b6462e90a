nsts_add_test(core_test LABEL unit UNITY_BATCH 3 SOURCES errors_test.cpp status_test.cpp types_test.cpp)
