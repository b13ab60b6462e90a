# tests/suitesparse: sparse Delassus matrices and the optional CHOLMOD backend.
#   suitesparse_sparse_delassus_test  lcp/sparse_delassus.hpp with Eigen's factorizations; links
#                                     nsts::nsts only, so it runs on machines without SuiteSparse
#   suitesparse_cholmod_llt_test      suitesparse/cholmod_llt.hpp and sparse_delassus with it;
#                                     only when the suitesparse component is enabled
nsts_add_test(suitesparse_sparse_delassus_test LABEL unit SOURCES sparse_delassus_test.cpp)

if(TARGET nsts::suitesparse)
  nsts_add_test(suitesparse_cholmod_llt_test LABEL unit SOURCES cholmod_llt_test.cpp)
  target_link_libraries(suitesparse_cholmod_llt_test PRIVATE nsts::suitesparse)
endif()
