// The LCP contract (lcp_contract.hpp) for the iterative backends: PSOR (dense, and sparse
// through its Eigen::SparseMatrix entry point) and the semismooth Newton method.

#include "lcp_contract.hpp"

namespace {

using iterative_backends =
    ::testing::Types<nsts::pgs_lcp<>, as_sparse<nsts::sparse_pgs_lcp>, nsts::newton_lcp<>>;
INSTANTIATE_TYPED_TEST_SUITE_P(Iterative, LcpContract, iterative_backends);

}  // namespace
