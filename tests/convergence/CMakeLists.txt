# One executable, each file its own translation unit (they define their scenes' constants
# under the same names).
nsts_add_test(convergence_test LABEL convergence
              SOURCES rk_moreau_order_test.cpp moreau_order_test.cpp pendulum_wall_test.cpp)
