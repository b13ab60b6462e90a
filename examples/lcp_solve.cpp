// lcp_solve: solve one LCP  w = M z + q,  0 <= z _|_ w >= 0  read from a file — how users debug a
// problem a scene produced.
//
//   lcp_solve [--solver lemke|bpp|pgs|enumerative|newton|scalar] [--tol T] [--max-iter K]
//             [--omega W] FILE
//
// FILE: the dimension n, then the n x n matrix M row by row, then the n entries of q, all
// whitespace-separated. Prints z (one value per line, %.17g) on standard output and one status
// line (status, iterations or pivots, residual) on standard error. Without --solver: the
// library's default for a run-time size (closed form for n = 1, Lemke otherwise). Exit status
// 0 when solved to tolerance, 1 when the backend reports failure, 2 on bad input.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lcp_problem.hpp>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/newton_lcp.hpp>
#include <nsts/lcp/pgs_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>

namespace {

std::string token_of(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

struct bad_input {
  std::string message;
};

// Reads "n, M (row-major), q"; throws bad_input naming what is wrong.
nsts::lcp_problem<> read_problem(std::istream& in, const std::string& file) {
  std::vector<double> numbers;
  std::string token;
  std::size_t index = 0;
  while (in >> token) {
    std::istringstream ts(token);
    double x = 0.0;
    ts >> x;
    if (!ts || !ts.eof() || !std::isfinite(x)) {
      throw bad_input{file + ": entry " + std::to_string(index) + " is not a finite number: '" +
                      token + "'"};
    }
    numbers.push_back(x);
    ++index;
  }
  if (numbers.empty()) throw bad_input{file + ": empty: expected the dimension n first"};
  const double nd = numbers[0];
  if (nd < 1 || nd != std::floor(nd) || nd > 1e5) {
    throw bad_input{file + ": the dimension n = " + token_of(nd) + " must be a positive integer"};
  }
  const auto n = static_cast<std::size_t>(nd);
  const std::size_t got = numbers.size() - 1, want = n * n + n;
  if (got != want) {
    std::string what = file + ": n = " + std::to_string(n) + " needs " + std::to_string(want) +
                       " numbers (n*n for M, n for q), got " + std::to_string(got);
    if (got > n && (got - n) % n == 0 && (got - n) / n != n) {
      what += " (as many as a non-square " + std::to_string((got - n) / n) + " x " +
              std::to_string(n) + " matrix)";
    }
    throw bad_input{what};
  }
  nsts::lcp_problem<> p;
  const auto ni = static_cast<Eigen::Index>(n);
  p.M.resize(ni, ni);
  p.q.resize(ni);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      p.M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = numbers[1 + i * n + j];
  for (std::size_t i = 0; i < n; ++i) p.q(static_cast<Eigen::Index>(i)) = numbers[1 + n * n + i];
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solve the LCP w = M z + q, 0 <= z _|_ w >= 0 read from FILE", "lcp_solve"};
  std::string solver, file;
  double tol = 0.0, omega = 1.0;
  int max_iter = 0;
  app.add_option("--solver", solver,
                 "lemke | bpp (block principal pivoting) | pgs | enumerative | newton | scalar "
                 "(default: scalar for n = 1, lemke otherwise)")
      ->check(CLI::IsMember({"lemke", "bpp", "pgs", "enumerative", "newton", "scalar"}));
  auto* tol_opt = app.add_option("--tol", tol, "tolerance on the scaled natural-map residual")
                      ->check(CLI::PositiveNumber);
  auto* iter_opt = app.add_option("--max-iter", max_iter, "iteration (or pivot) cap")
                       ->check(CLI::PositiveNumber);
  auto* omega_opt =
      app.add_option("--omega", omega, "relaxation of pgs (PSOR), in (0, 2)")
          ->check(CLI::Range(1e-12, 2.0 - 1e-12));
  app.add_option("FILE", file, "problem file: n, then M row by row, then q")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "lcp_solve: " << e.what() << "\n";
    return 2;
  }
  if (omega_opt->count() > 0 && solver != "pgs") {
    std::cerr << "lcp_solve: --omega = " << omega << " applies to --solver pgs only\n";
    return 2;
  }
  std::ifstream in(file);
  if (!in) {
    std::cerr << "lcp_solve: FILE = " << file << ": cannot be opened\n";
    return 2;
  }
  nsts::lcp_problem<> problem;
  try {
    problem = read_problem(in, file);
  } catch (const bad_input& e) {
    std::cerr << "lcp_solve: " << e.message << "\n";
    return 2;
  }
  if (solver.empty()) solver = problem.q.size() == 1 ? "scalar" : "lemke";
  const bool set_tol = tol_opt->count() > 0, set_iter = iter_opt->count() > 0;
  nsts::lcp_result res;
  if (solver == "scalar") {
    nsts::scalar_lcp b;
    if (set_tol) b.tolerance = tol;
    res = nsts::solve(b, problem);
  } else if (solver == "enumerative") {
    nsts::enumerative_lcp<> b;
    if (set_tol) b.tolerance = tol;
    res = nsts::solve(b, problem);
  } else if (solver == "lemke") {
    nsts::lemke_lcp<> b;
    if (set_tol) b.tolerance = tol;
    if (set_iter) b.max_pivots = max_iter;
    res = nsts::solve(b, problem);
  } else if (solver == "bpp") {
    nsts::block_pivoting_lcp b;
    if (set_tol) b.tolerance = tol;
    if (set_iter) b.max_iterations = max_iter;
    res = nsts::solve(b, problem);
  } else if (solver == "pgs") {
    nsts::pgs_lcp<> b;
    if (set_tol) b.tolerance = tol;
    if (set_iter) b.max_iterations = max_iter;
    b.omega = omega;
    res = nsts::solve(b, problem);
  } else {
    nsts::newton_lcp<> b;
    if (set_tol) b.tolerance = tol;
    if (set_iter) b.max_iterations = max_iter;
    res = nsts::solve(b, problem);
  }
  for (Eigen::Index i = 0; i < res.z.size(); ++i) std::printf("%.17g\n", res.z(i));
  std::fprintf(stderr, "solver=%s status=%s iterations=%d residual=%.3e residual_absolute=%.3e\n",
               solver.c_str(), nsts::to_string(res.status), res.iterations, res.residual,
               res.residual_absolute);
  return res.ok() ? 0 : 1;
}
