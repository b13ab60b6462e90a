nsts_add_test(scenes_test LABEL unit UNITY_BATCH 3
              SOURCES bouncing_ball_exact_test.cpp linear_oscillator_exact_test.cpp
                      ball_column_test.cpp rocking_block_test.cpp
                      double_pendulum_wall_test.cpp)
# Every stepper on the three multibody scenes (45 stepper types in one file), and the orders on
# two of them (label convergence): one unity batch, so the steppers they share are instantiated
# once.
nsts_add_test(scenes_methods_test LABEL unit NO_SANITIZE UNITY_BATCH 2 CONVERGENCE_FILTER "SceneOrder.*"
              SOURCES scene_methods_test.cpp scene_order_test.cpp)
