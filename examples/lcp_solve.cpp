// lcp_solve: solve one LCP  w = M z + q,  0 <= z _|_ w >= 0  read from a file — how users debug a
// problem a scene produced.
//
//   lcp_solve [--solver lemke|bpp|pgs|enumerative|newton|scalar] [--tol T] [--max-iter K]
//             [--omega W] FILE
//
// FILE: the dimension n (1 ... 100000), then the n x n matrix M row by row, then the n entries
// of q, all whitespace-separated (the format of nsts/lcp/lcp_file.hpp, whose write_lcp saves a
// problem for this program). Prints z (one value per line, %.17g) on standard output and one
// status line (status, iterations or pivots, the residuals of z) on standard error. Without
// --solver: the library's default for a run-time size (closed form for n = 1, Lemke
// otherwise). --tol T in (0, 1) is the tolerance of the library's acceptance rule (the
// data-relative and the componentwise natural-map residuals both within T, docs/lcp.md);
// --omega W in (0, 2); --max-iter K a positive integer. Exit status 0 when solved to
// tolerance, 1 when the backend reports failure, 2 on bad input (naming the flag or the file
// and the value).

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>
#include <nsts/lcp/enumerative_lcp.hpp>
#include <nsts/lcp/lcp_file.hpp>
#include <nsts/lcp/lcp_problem.hpp>
#include <nsts/lcp/block_pivoting_lcp.hpp>
#include <nsts/lcp/lemke_lcp.hpp>
#include <nsts/lcp/newton_lcp.hpp>
#include <nsts/lcp/pgs_lcp.hpp>
#include <nsts/lcp/scalar_lcp.hpp>

namespace {

struct bad_input {
  std::string message;
};

// A flag's value as a number: the whole text must be one (strtod: also "nan", "inf" and
// overflow to inf, which the range checks below then reject). Throws bad_input naming the flag
// and the text.
double number_of(const std::string& flag, const std::string& text, const std::string& range) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw bad_input{flag + " = " + text + ": not a number (expected " + range + ")"};
  }
  return x;
}

// --tol: in (0, 1). A tolerance of 1 or more would accept z = 0 on a problem without a solution;
// 0 is refused by block pivoting (its feasibility slack) and asks for exact round-off elsewhere.
double tolerance_of(const std::string& text) {
  const std::string range = "a number in (0, 1)";
  const double x = number_of("--tol", text, range);
  if (!(x > 0.0 && x < 1.0)) throw bad_input{"--tol = " + text + ": must be " + range};
  return x;
}

// --omega: PSOR's relaxation, in (0, 2).
double omega_of(const std::string& text) {
  const std::string range = "a number in (0, 2)";
  const double x = number_of("--omega", text, range);
  if (!(x > 0.0 && x < 2.0)) throw bad_input{"--omega = " + text + ": must be " + range};
  return x;
}

// --max-iter: a positive integer (an int).
int max_iter_of(const std::string& text) {
  const std::string range = "an integer in [1, " + std::to_string(INT_MAX) + "]";
  const double x = number_of("--max-iter", text, range);
  if (!(x >= 1.0 && x <= static_cast<double>(INT_MAX) && x == std::floor(x))) {
    throw bad_input{"--max-iter = " + text + ": must be " + range};
  }
  return static_cast<int>(x);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solve the LCP w = M z + q, 0 <= z _|_ w >= 0 read from FILE", "lcp_solve"};
  std::string solver, file, tol_text, omega_text, max_iter_text;
  app.add_option("--solver", solver,
                 "lemke | bpp (block principal pivoting) | pgs | enumerative | newton | scalar "
                 "(default: scalar for n = 1, lemke otherwise)")
      ->check(CLI::IsMember({"lemke", "bpp", "pgs", "enumerative", "newton", "scalar"}));
  // The numbers are checked here, not by CLI11's validators: those let NaN through (every
  // comparison with it is false) and print their bounds with std::to_string (309 digits for
  // DBL_MAX).
  auto* tol_opt = app.add_option("--tol", tol_text,
                                 "tolerance in (0, 1) of the acceptance rule: data-relative and "
                                 "componentwise natural-map residuals both within it");
  auto* iter_opt =
      app.add_option("--max-iter", max_iter_text, "iteration (or pivot) cap, a positive integer");
  auto* omega_opt = app.add_option("--omega", omega_text, "relaxation of pgs (PSOR), in (0, 2)");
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
  const bool set_tol = tol_opt->count() > 0, set_iter = iter_opt->count() > 0;
  double tol = 0.0, omega = 1.0;
  int max_iter = 0;
  try {
    if (set_tol) tol = tolerance_of(tol_text);
    if (set_iter) max_iter = max_iter_of(max_iter_text);
    if (omega_opt->count() > 0) omega = omega_of(omega_text);
  } catch (const bad_input& e) {
    std::cerr << "lcp_solve: " << e.message << "\n";
    return 2;
  }
  if (omega_opt->count() > 0 && solver != "pgs") {
    std::cerr << "lcp_solve: --omega = " << omega_text << " applies to --solver pgs only\n";
    return 2;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    std::cerr << "lcp_solve: FILE = " << file << ": is a directory, not a problem file\n";
    return 2;
  }
  std::ifstream in(file);
  if (!in) {
    std::cerr << "lcp_solve: FILE = " << file << ": cannot be opened\n";
    return 2;
  }
  nsts::lcp_problem<> problem;
  try {
    problem = nsts::read_lcp(in, file);
  } catch (const nsts::invalid_argument& e) {
    std::cerr << "lcp_solve: " << e.what() << "\n";
    return 2;
  }
  if (solver.empty()) solver = problem.q.size() == 1 ? "scalar" : "lemke";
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
  std::fprintf(stderr,
               "solver=%s status=%s iterations=%d residual=%.3e residual_scaled=%.3e "
               "residual_absolute=%.3e\n",
               solver.c_str(), nsts::to_string(res.status), res.iterations, res.residual,
               res.residual_scaled, res.residual_absolute);
  return res.ok() ? 0 : 1;
}
