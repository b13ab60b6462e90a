// A consumer of nsts's sparse Delassus matrix, and of nsts::cholmod_llt when the suitesparse
// component was found (NSTS_HAS_CHOLMOD comes with nsts::suitesparse, EXPECT_CHOLMOD from this
// project's CMakeLists.txt: they must agree).
#include <nsts/lcp/sparse_delassus.hpp>
#if defined(NSTS_HAS_CHOLMOD)
#include <nsts/suitesparse/cholmod_llt.hpp>
#endif

#include <cmath>
#include <cstdio>
#include <vector>

#if defined(EXPECT_CHOLMOD) != defined(NSTS_HAS_CHOLMOD)
#error "NSTS_HAS_CHOLMOD must be defined exactly when nsts::suitesparse is linked"
#endif

int main() {
  // Five beads of mass 2 on a line: ground–bead 0 and neighbour contacts.
  const int n = 5;
  std::vector<Eigen::Triplet<double>> entries;
  entries.emplace_back(0, 0, 1.0);
  for (int a = 1; a < n; ++a) {
    entries.emplace_back(a, a, 1.0);
    entries.emplace_back(a - 1, a, -1.0);
  }
  Eigen::SparseMatrix<double> G(n, n);
  G.setFromTriplets(entries.begin(), entries.end());
  const Eigen::VectorXd m = Eigen::VectorXd::Constant(n, 2.0);
  const Eigen::SparseMatrix<double> W = nsts::sparse_delassus(G, m);
  if (W.nonZeros() != 3 * n - 2 || W.coeff(0, 0) != 0.5 || W.coeff(1, 1) != 1.0 ||
      W.coeff(0, 1) != -0.5) {
    std::printf("unexpected Delassus matrix (%ld entries)\n", static_cast<long>(W.nonZeros()));
    return 1;
  }
#if defined(NSTS_HAS_CHOLMOD)
  Eigen::SparseMatrix<double> M(n, n);
  for (int i = 0; i < n; ++i) M.insert(i, i) = m(i);
  M.makeCompressed();
  const nsts::cholmod_llt llt(M);
  const Eigen::VectorXd x = llt.solve(Eigen::VectorXd::Ones(n));
  const Eigen::SparseMatrix<double> W_cholmod = nsts::sparse_delassus(G, llt);
  if (std::abs(x(0) - 0.5) > 1e-15 ||
      (Eigen::MatrixXd(W_cholmod) - Eigen::MatrixXd(W)).cwiseAbs().maxCoeff() > 1e-15) {
    std::printf("CHOLMOD results differ\n");
    return 1;
  }
  std::printf("nsts::suitesparse used: W has %ld entries\n", static_cast<long>(W.nonZeros()));
#else
  std::printf("nsts::nsts used without SuiteSparse: W has %ld entries\n",
              static_cast<long>(W.nonZeros()));
#endif
  return 0;
}
