// libFuzzer target: every LCP backend on small problems decoded from the input, every outcome
// checked against the contract of lcp_backend.hpp and lcp_result.hpp by code written here:
//
// - no crash, no sanitizer report, no exception (failure is a status, never thrown);
// - on exit z has size n and is finite, whatever the status;
// - `bad_input` exactly when the data is not finite or a tunable is outside its documented
//   range (tolerance in [0, 1), (0, 1) for block pivoting; ω in (0, 2) for PSOR);
// - every `solved` is a solution: w = Mz + q recomputed in long double, and with
//   t = tol · ‖q‖∞ (tol when q = 0), zᵢ ≥ −t, wᵢ ≥ −t and |min(zᵢ, wᵢ)| ≤ t + δᵢ for every i,
//   where δᵢ = 2(n + 1)ε(|qᵢ| + Σⱼ |Mᵢⱼ||zⱼ|) + (n + 1)η bounds the rounding of the backend's
//   own evaluation of wᵢ in double (it decides in double; without δ a tolerance of 0 could not
//   be checked), η the smallest subnormal: a product below it underflows to 0 in double, so a
//   wᵢ of 4e-325 (M = 2.3e-304 times z = 1.8e-21) is 0 to the backend and to any double code.
//
// Input layout: byte 0 gives n = 1 + b % 8; byte 1 the tolerance, byte 2 the warm start and
// PSOR's ω; then n² entries of M (row-major) and n of q, each one selector byte followed by
// its payload: a small integer grid value (ties, singular and degenerate matrices), a wide
// mantissa-exponent value, or 8 raw bytes (NaN, ±inf, subnormals, ±DBL_MAX). Missing bytes
// read as zero, so every input decodes.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/newton_lcp.hpp>
#include <nsts/lcp/pgs_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>
#include <nsts/lcp/sparse_pgs_lcp.hpp>

namespace {

struct reader {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos = 0;
  std::uint8_t byte() { return pos < size ? data[pos++] : 0; }
  double number() {
    const std::uint8_t sel = byte();
    if (sel < 160) {  // a grid value in [-8, 8) by eighths
      return static_cast<double>(static_cast<std::int8_t>(byte())) / 16.0;
    }
    if (sel < 240) {  // ±m · 2^e, m < 2^16, e in [-64, 63]
      const int m = static_cast<std::int16_t>(byte() | (byte() << 8));
      const int e = static_cast<int>(byte() % 128) - 64;
      return std::ldexp(static_cast<double>(m), e);
    }
    std::uint64_t bits = 0;  // raw: every double, NaN and infinities included
    for (int k = 0; k < 8; ++k) bits |= static_cast<std::uint64_t>(byte()) << (8 * k);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
};

[[noreturn]] void fail(const char* backend, const char* what, double tol, Eigen::Index i,
                       double value) {
  std::fprintf(stderr, "lcp_backends_fuzz: %s (tolerance %.17g): %s (component %ld, value %.17g)\n",
               backend, tol, what, static_cast<long>(i), value);
  std::abort();
}

// The check of the file comment for a `solved` z.
void check_solution(const char* backend, const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                    const Eigen::VectorXd& z, double tol) {
  const Eigen::Index n = q.size();
  long double qmax = 0.0L;
  for (Eigen::Index i = 0; i < n; ++i) qmax = std::fmax(qmax, std::fabs((long double)q(i)));
  const long double t = static_cast<long double>(tol) * (qmax > 0.0L ? qmax : 1.0L);
  const long double eps = std::numeric_limits<double>::epsilon();
  const long double eta = std::numeric_limits<double>::denorm_min();
  for (Eigen::Index i = 0; i < n; ++i) {
    long double w = q(i), s = std::fabs((long double)q(i));
    for (Eigen::Index j = 0; j < n; ++j) {
      w += (long double)M(i, j) * (long double)z(j);
      s += std::fabs((long double)M(i, j) * (long double)z(j));
    }
    const long double slack = t + 2.0L * (n + 1) * eps * s + (n + 1) * eta;
    if (z(i) < -slack) fail(backend, "solved, but z_i < -t", tol, i, z(i));
    if (w < -slack) fail(backend, "solved, but w_i < -t", tol, i, static_cast<double>(w));
    if (std::fabs(std::fmin((long double)z(i), w)) > slack) {
      fail(backend, "solved, but |min(z_i, w_i)| > t", tol, i, static_cast<double>(w));
    }
  }
}

struct fuzz_case {
  Eigen::MatrixXd M;
  Eigen::SparseMatrix<double> S;
  Eigen::VectorXd q;
  Eigen::VectorXd start;  // empty or a warm start of size n (finite or not)
  double tol;
  double omega;
  bool data_finite;
};

// Runs `b` on the dense or sparse matrix and checks the outcome; `valid_tunables` says whether
// the backend's documented ranges hold for the tunables set.
template <class Backend, class Matrix>
void run(const char* name, const Backend& b, const Matrix& W, const fuzz_case& c,
         bool valid_tunables) {
  Eigen::VectorXd z = c.start;
  const nsts::lcp_report rep = b.solve(W, c.q, z);
  const Eigen::Index n = c.q.size();
  if (z.size() != n) fail(name, "z has the wrong size on exit", c.tol, z.size(), 0.0);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(z(i))) fail(name, "z is not finite on exit", c.tol, i, z(i));
  const bool expect_bad = !c.data_finite || !valid_tunables;
  if ((rep.status == nsts::lcp_status::bad_input) != expect_bad) {
    fail(name, expect_bad ? "bad data or tunable not reported as bad_input"
                          : "bad_input on valid data and tunables",
         c.tol, -1, static_cast<double>(static_cast<int>(rep.status)));
  }
  if (rep.status == nsts::lcp_status::solved) check_solution(name, c.M, c.q, z, c.tol);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  reader in{data, size};
  const Eigen::Index n = 1 + in.byte() % 8;
  static constexpr double tolerances[] = {1e-10, 1e-6,  1e-3, 0.5, 0.0,
                                          1e-14, 0.999, -1.0, 1.0, std::numeric_limits<double>::quiet_NaN()};
  const std::uint8_t tb = in.byte(), sb = in.byte();
  fuzz_case c;
  c.tol = tolerances[tb % 10];
  static constexpr double omegas[] = {1.0, 0.5, 1.5, 1.9, 0.0, 2.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  c.omega = omegas[(sb >> 4) % 8];
  c.M.resize(n, n);
  c.q.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) c.M(i, j) = in.number();
  for (Eigen::Index i = 0; i < n; ++i) c.q(i) = in.number();
  switch (sb % 4) {
    case 0: break;                                   // no warm start
    case 1: c.start = Eigen::VectorXd::Zero(n); break;
    default:                                         // a warm start from the input (any value)
      c.start.resize(n);
      for (Eigen::Index i = 0; i < n; ++i) c.start(i) = in.number();
  }
  c.data_finite = c.M.allFinite() && c.q.allFinite();
  c.S = c.M.sparseView(1.0, 0.0);

  const bool tol_ok = nsts::lcp_tolerance_valid(c.tol);
  const bool tol_open = tol_ok && c.tol > 0.0;  // block pivoting: (0, 1)
  const bool omega_ok = c.omega > 0.0 && c.omega < 2.0;

  if (n == 1) {
    nsts::scalar_lcp b;
    b.tolerance = c.tol;
    run("scalar_lcp", b, c.M, c, tol_ok);
  }
  {
    nsts::enumerative_lcp<> b;
    b.tolerance = c.tol;
    run("enumerative_lcp<>", b, c.M, c, tol_ok);
  }
  {
    nsts::lemke_lcp<> b;
    b.tolerance = c.tol;
    run("lemke_lcp<>", b, c.M, c, tol_ok);
  }
  {
    nsts::lemke_lcp<8> b;
    b.tolerance = c.tol;
    run("lemke_lcp<8>", b, c.M, c, tol_ok);
  }
  {
    nsts::block_pivoting_lcp b;
    b.tolerance = c.tol;
    run("block_pivoting_lcp (dense)", b, c.M, c, tol_open);
    run("block_pivoting_lcp (sparse)", b, c.S, c, tol_open);
  }
  {
    nsts::pgs_lcp<> b;
    b.tolerance = c.tol;
    b.omega = c.omega;
    b.max_iterations = 2000;
    run("pgs_lcp<>", b, c.M, c, tol_ok && omega_ok);
  }
  {
    nsts::sparse_pgs_lcp b;
    b.tolerance = c.tol;
    b.omega = c.omega;
    b.max_iterations = 2000;
    run("sparse_pgs_lcp", b, c.S, c, tol_ok && omega_ok);
  }
  {
    nsts::newton_lcp<> b;
    b.tolerance = c.tol;
    run("newton_lcp<>", b, c.M, c, tol_ok);
  }
  return 0;
}
