# The Moreau–Jean family and the shared pieces, compiled in batches (unity build).
nsts_add_test(integrators_test LABEL unit UNITY_BATCH 3
              SOURCES moreau_jean_test.cpp energy_test.cpp impact_forecast_test.cpp
                      moreau_jean_projected_test.cpp tableaux_test.cpp rk_lu_test.cpp
                      sizes_test.cpp bead_column_test.cpp nonsmooth_step_test.cpp)
# rk_lu_test.cpp defines EIGEN_RUNTIME_NO_MALLOC before including Eigen: a file of its own.
set_source_files_properties(rk_lu_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The RK–Moreau hybrids' typed suite, one file per family (implicit, half-explicit): each file
# is a long translation unit of its own, so no batching there.
nsts_add_test(integrators_rk_moreau_test LABEL unit
              SOURCES rk_moreau_test.cpp rk_moreau_implicit_test.cpp rk_moreau_explicit_test.cpp)
