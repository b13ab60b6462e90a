nsts_add_test(lcp_test LABEL unit UNITY_BATCH 3
              SOURCES lcp_result_test.cpp scalar_lcp_test.cpp lcp_file_test.cpp
                      enumerative_lcp_test.cpp lcp_backend_test.cpp siconos_problems_test.cpp)
# The Siconos collection is read at run time from the shared directory beside the clone (CI has
# it; a user's clone may not: those tests are skipped then). Nothing is copied into the repo.
target_compile_definitions(lcp_test
  PRIVATE "NSTS_SHARED_LCP_DIR=\"${PROJECT_SOURCE_DIR}/../shared/lcp/siconos\"")
nsts_add_test(lcp_iterative_test LABEL unit SOURCES pgs_test.cpp newton_test.cpp)
target_compile_definitions(lcp_iterative_test
  PRIVATE "NSTS_SHARED_LCP_DIR=\"${PROJECT_SOURCE_DIR}/../shared/lcp/siconos\"")
nsts_add_test(lcp_contract_test LABEL unit SOURCES contract_test.cpp)
target_compile_definitions(lcp_contract_test
  PRIVATE "NSTS_SHARED_LCP_DIR=\"${PROJECT_SOURCE_DIR}/../shared/lcp/siconos\"")
nsts_add_test(lcp_contract_iterative_test LABEL unit SOURCES contract_iterative_test.cpp)
target_compile_definitions(lcp_contract_iterative_test
  PRIVATE "NSTS_SHARED_LCP_DIR=\"${PROJECT_SOURCE_DIR}/../shared/lcp/siconos\"")
nsts_add_test(lcp_block_pivoting_test LABEL unit SOURCES block_pivoting_test.cpp)
