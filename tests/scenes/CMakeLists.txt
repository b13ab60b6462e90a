nsts_add_test(scenes_test LABEL unit UNITY_BATCH 2
              SOURCES bouncing_ball_exact_test.cpp linear_oscillator_exact_test.cpp)
