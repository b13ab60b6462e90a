#pragma once
// Shared command line and run loop of the 1-DOF academic examples (bouncing_ball,
// linear_oscillator). Not part of the library: the examples' own helper.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nsts/nsts.hpp>
#if defined(NSTS_HAS_SUNDIALS)
#include <nsts/sundials/event_driven.hpp>
#endif

namespace example {

/// A validator for a numeric flag: "not a number: X" or "X <requirement>" (CLI11 prefixes the
/// flag's name), so every bad value is reported with the flag and the value.
template <class Pred>
CLI::Validator numeric(const std::string& requirement, const std::string& range, Pred ok) {
  return CLI::Validator(
      [requirement, ok](std::string& s) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(s, x)) return "not a number: " + s;
        return ok(x) ? std::string() : s + " " + requirement;
      },
      range);
}
inline CLI::Validator positive() {
  return numeric("must be > 0", "(0,inf)", [](double x) { return x > 0.0 && x < HUGE_VAL; });
}
inline CLI::Validator non_negative() {
  return numeric("must be >= 0", "[0,inf)", [](double x) { return x >= 0.0 && x < HUGE_VAL; });
}
inline CLI::Validator negative() {
  return numeric("must be < 0", "(-inf,0)", [](double x) { return x < 0.0 && x > -HUGE_VAL; });
}
inline CLI::Validator unit_interval() {
  return numeric("must lie in [0, 1]", "[0,1]", [](double x) { return x >= 0.0 && x <= 1.0; });
}
inline CLI::Validator finite() {
  return numeric("must be finite", "finite", [](double x) { return std::isfinite(x); });
}

/// Options every example takes.
struct run_options {
  std::string integrator = "moreau";
  double theta = 0.5;
  double gamma = 0.5;
  double h = 1.0 / 1024;
  double T = 5.0;
  std::string csv;
  std::string tableau;  ///< RK–Moreau hybrids: empty for the default (radau5, rk4)
  double C = 1.0;       ///< RK–Moreau hybrids: window constant, window length <= C h^(p+1)
  double atol = 1e-6;   ///< adaptive Moreau: absolute tolerance (also the guard's threshold);
                        ///< event-driven: CVODE's absolute tolerance
  double rtol = 1e-6;   ///< adaptive Moreau, event-driven: relative tolerance
  int p = 0;  ///< adaptive Moreau: 0 = the paper's p = 0 everywhere, 1 = p = 1 on steps without events
  bool rest_heuristic = false;  ///< event-driven: close the contact when impacts accumulate
};

/// Whether this build has the event-driven integrator (the sundials component).
#if defined(NSTS_HAS_SUNDIALS)
inline constexpr bool have_event_driven = true;
#else
inline constexpr bool have_event_driven = false;
#endif

/// Tableaux of each RK–Moreau integrator, by their command-line names.
inline const std::vector<std::string>& implicit_tableaux() {
  static const std::vector<std::string> names = {"radau3", "radau5", "lobatto2", "lobatto4",
                                                 "lobatto6"};
  return names;
}
inline const std::vector<std::string>& explicit_tableaux() {
  static const std::vector<std::string> names = {"euler", "heun", "kutta3", "rk4", "dopri5"};
  return names;
}

inline bool is_rk(const run_options& o) {
  return o.integrator == "rk-moreau" || o.integrator == "he-rk-moreau";
}

/// adaptive-moreau (guarded rule) or adaptive-moreau-paper (the paper's rule, no guard).
inline bool is_adaptive(const run_options& o) {
  return o.integrator == "adaptive-moreau" || o.integrator == "adaptive-moreau-paper";
}

/// The event-driven integrator on SUNDIALS CVODE (needs the sundials component).
inline bool is_event_driven(const run_options& o) { return o.integrator == "event-driven"; }

// After parsing: --atol / --rtol only mean something to the adaptive and event-driven
// integrators, --rest-heuristic to the event-driven one, which needs the sundials component.
inline void check_tolerances(const run_options& o, const CLI::Option* atol, const CLI::Option* rtol,
                             const CLI::Option* heuristic, const CLI::Option* order) {
  if (is_event_driven(o) && !have_event_driven) {
    throw CLI::ValidationError("--integrator",
                               "event-driven: not available, this build has no SUNDIALS "
                               "(configure nsts with -DNSTS_WITH_SUNDIALS=ON)");
  }
  if (!is_event_driven(o) && heuristic->count() > 0) {
    throw CLI::ValidationError("--rest-heuristic", "only for --integrator event-driven");
  }
  if (!is_adaptive(o) && order->count() > 0) {
    throw CLI::ValidationError("--p", order->as<std::string>() +
                                          ": only for --integrator adaptive-moreau or "
                                          "adaptive-moreau-paper");
  }
  if (is_adaptive(o) || is_event_driven(o)) return;
  for (const CLI::Option* opt : {atol, rtol}) {
    if (opt->count() > 0) {
      throw CLI::ValidationError(opt->get_name(), opt->as<std::string>() +
                                                      ": only for --integrator adaptive-moreau, "
                                                      "adaptive-moreau-paper or event-driven");
    }
  }
}

// After parsing: a --tableau must belong to the chosen integrator (CLI11 reports the
// ValidationError like any bad value: the parse fails and the example exits 2).
inline void check_tableau(run_options& o) {
  const auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : "|") + n;
    return s;
  };
  if (!is_rk(o)) {
    if (!o.tableau.empty()) {
      throw CLI::ValidationError("--tableau", o.tableau +
                                                  ": only for --integrator rk-moreau "
                                                  "or he-rk-moreau");
    }
    return;
  }
  const auto& names = o.integrator == "rk-moreau" ? implicit_tableaux() : explicit_tableaux();
  if (o.tableau.empty()) o.tableau = o.integrator == "rk-moreau" ? "radau5" : "rk4";
  if (std::find(names.begin(), names.end(), o.tableau) == names.end()) {
    throw CLI::ValidationError(
        "--tableau", o.tableau + ": not a tableau of " + o.integrator + " (" + join(names) + ")");
  }
}

inline void add_run_options(CLI::App& app, run_options& o) {
  app.add_option("--integrator", o.integrator,
                 "moreau | moreau-projected | rk-moreau | he-rk-moreau | adaptive-moreau "
                 "(guarded step-size control) | adaptive-moreau-paper (the paper's rule) | "
                 "event-driven (SUNDIALS CVODE with root finding; --h is the output grid)")
      ->check(CLI::IsMember({"moreau", "moreau-projected", "rk-moreau", "he-rk-moreau",
                             "adaptive-moreau", "adaptive-moreau-paper", "event-driven"}))
      ->capture_default_str();
  app.add_option("--tableau", o.tableau,
                 "RK tableau: rk-moreau radau3|radau5|lobatto2|lobatto4|lobatto6 (default "
                 "radau5), he-rk-moreau euler|heun|kutta3|rk4|dopri5 (default rk4)");
  app.add_option("--C", o.C, "RK-Moreau window constant: windows <= C h^(p+1), > 0")
      ->check(positive())
      ->capture_default_str();
  const CLI::Option* atol =
      app.add_option("--atol", o.atol, "adaptive Moreau, event-driven: absolute tolerance, > 0")
          ->check(positive())
          ->capture_default_str();
  const CLI::Option* rtol =
      app.add_option("--rtol", o.rtol,
                     "adaptive Moreau: relative tolerance, >= 0 (event-driven: > 0)")
          ->check(non_negative())
          ->capture_default_str();
  const CLI::Option* heuristic = app.add_flag(
      "--rest-heuristic", o.rest_heuristic,
      "event-driven: when impacts accumulate, close the contact and go on (else stop, exit 1)");
  const CLI::Option* order =
      app.add_option("--p", o.p,
                     "adaptive Moreau: local order p of the step-size controller, 0 (the "
                     "paper's, every step) or 1 (p = 1 on steps without an event, 0 on the others)")
          ->check(CLI::IsMember({0, 1}))
          ->capture_default_str();
  app.parse_complete_callback([&o, atol, rtol, heuristic, order] {
    check_tableau(o);
    check_tolerances(o, atol, rtol, heuristic, order);
  });
  app.add_option("--theta", o.theta, "theta of the theta-method, in [0, 1]")
      ->check(unit_interval())
      ->capture_default_str();
  app.add_option("--gamma", o.gamma, "gamma of the gap prediction, in [0, 1]")
      ->check(unit_interval())
      ->capture_default_str();
  app.add_option("--h", o.h, "time step, > 0 (adaptive Moreau: the initial step h0)")
      ->check(positive())
      ->capture_default_str();
  app.add_option("--T", o.T, "final time, > 0")->check(positive())->capture_default_str();
  app.add_option("--csv", o.csv, "write the trajectory to FILE (header t,q,v; %.17g)");
}

/// Parses the command line; returns -1 to go on, or the exit status (0 after --help, 2 on a bad
/// flag or value, with a message naming it on stderr).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n";
    return 2;
  }
  return -1;
}

/// Calls `f(stepper)` with the RK–Moreau stepper of `o` (integrator and tableau).
template <class Model, class F>
void with_rk_stepper(const Model& model, const run_options& o, F&& f) {
  nsts::rk_moreau_parameters p;
  p.C = o.C;
  const auto use = [&](auto stepper) { f(stepper); };
  if (o.integrator == "rk-moreau") {
    if (o.tableau == "radau3") use(nsts::rk_moreau<Model, nsts::radau_iia_3>(model, p));
    if (o.tableau == "radau5") use(nsts::rk_moreau<Model, nsts::radau_iia_5>(model, p));
    if (o.tableau == "lobatto2") use(nsts::rk_moreau<Model, nsts::lobatto_iiia_2>(model, p));
    if (o.tableau == "lobatto4") use(nsts::rk_moreau<Model, nsts::lobatto_iiia_4>(model, p));
    if (o.tableau == "lobatto6") use(nsts::rk_moreau<Model, nsts::lobatto_iiia_6>(model, p));
  } else {
    using nsts::half_explicit_rk_moreau;
    if (o.tableau == "euler") use(half_explicit_rk_moreau<Model, nsts::explicit_euler>(model, p));
    if (o.tableau == "heun") use(half_explicit_rk_moreau<Model, nsts::heun>(model, p));
    if (o.tableau == "kutta3") use(half_explicit_rk_moreau<Model, nsts::kutta3>(model, p));
    if (o.tableau == "rk4") use(half_explicit_rk_moreau<Model, nsts::classical_rk4>(model, p));
    if (o.tableau == "dopri5") {
      use(half_explicit_rk_moreau<Model, nsts::dormand_prince_5>(model, p));
    }
  }
}

/// Integrates the scene with the chosen integrator, writes the CSV if asked, and prints one
/// summary line of key=value pairs: work, wall time, and the errors against the exact solution
/// (L1 and uniform norms of q and v on the grid, Hausdorff distance of q's graphs). The
/// RK–Moreau integrators add `tableau=`, `C=` after the integrator and their counters
/// (rk_steps, rejected_steps, event_location_steps, critical_windows) at the end. The adaptive
/// integrators (integrate_adaptive from h0 = --h) add `atol=`, `rtol=`, `guard=`, `p=` after the
/// integrator and `rejected_steps`, the smallest and largest accepted step and the most
/// negative gap on the grid (`min_q`) at the end. The event-driven integrator
/// (integrate_event_driven, output grid of spacing --h) adds `atol=`, `rtol=`, `heuristic=`
/// after the integrator and `events`, `impacts`, `rejected_steps` (CVODE's error-test
/// failures) at the end; `steps` are CVODE's steps. Exit status 0 on success, 1 when the
/// integration reported a numerical failure (step_too_small included) — for event-driven also
/// when the accumulation guard stopped it (status=event_accumulation, with the time reached on
/// stderr and the errors measured up to that time).
template <class Model, class Exact>
int run(const Model& model, nsts::state<1> x, const Exact& exact, const run_options& o) {
  nsts::moreau_jean_parameters p;
  p.theta = o.theta;
  p.gamma = o.gamma;
  nsts::trajectory<1> traj;
  std::ofstream csv_file;
  if (!o.csv.empty()) {
    csv_file.open(o.csv);
    if (!csv_file) {
      std::cerr << "--csv = " << o.csv << ": cannot open for writing\n";
      return 2;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  nsts::integrate_result res;
  long events = 0, impacts = 0;  // event-driven only
  const auto integrate = [&](auto& stepper) {
    if (csv_file.is_open()) {
      nsts::csv_writer writer(csv_file);
      res = nsts::integrate_const(stepper, x, o.T, o.h, nsts::observe_all(traj, writer));
    } else {
      res = nsts::integrate_const(stepper, x, o.T, o.h, traj);
    }
  };
  if (o.integrator == "moreau") {
    nsts::moreau_jean<Model> stepper(model, p);
    integrate(stepper);
  } else if (is_adaptive(o)) {
    nsts::adaptive_moreau_parameters ap;
    ap.moreau = p;
    ap.atol = o.atol;
    ap.rtol = o.rtol;
    ap.guard = o.integrator == "adaptive-moreau";
    ap.p1_without_events = o.p == 1;
    nsts::adaptive_moreau<Model> stepper(model, ap);
    if (csv_file.is_open()) {
      nsts::csv_writer writer(csv_file);
      res = nsts::integrate_adaptive(stepper, x, o.T, o.h, nsts::observe_all(traj, writer));
    } else {
      res = nsts::integrate_adaptive(stepper, x, o.T, o.h, traj);
    }
  } else if (is_event_driven(o)) {
#if defined(NSTS_HAS_SUNDIALS)
    nsts::event_driven_parameters ep;
    ep.atol = o.atol;
    ep.rtol = o.rtol;
    ep.rest_heuristic = o.rest_heuristic;
    nsts::event_driven<Model> stepper(model, ep);
    if (csv_file.is_open()) {
      nsts::csv_writer writer(csv_file);
      res = nsts::integrate_event_driven(stepper, x, o.T, o.h, nsts::observe_all(traj, writer));
    } else {
      res = nsts::integrate_event_driven(stepper, x, o.T, o.h, traj);
    }
    events = stepper.events();
    impacts = static_cast<long>(stepper.impact_times().size());
#endif
  } else if (o.integrator == "moreau-projected") {
    nsts::moreau_jean_projected<Model> stepper(model, p);
    integrate(stepper);
  } else {
    with_rk_stepper(model, o, integrate);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // A run that failed on its first step has no grid to measure: its errors print as nan.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  nsts::solution_errors e{nan, nan, nan, nan, nan};
  if (traj.size() >= 2) {
    e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, std::min(o.h, 1e-3) / 8);
  }
  std::string rk_head, rk_tail;
  if (is_rk(o)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, " tableau=%s C=%.17g", o.tableau.c_str(), o.C);
    rk_head = buf;
    std::snprintf(buf, sizeof buf,
                  " rk_steps=%ld rejected_steps=%ld event_location_steps=%ld critical_windows=%ld",
                  res.work.rk_steps, res.work.rejected_steps, res.work.event_location_steps,
                  res.work.critical_windows);
    rk_tail = buf;
  }
  if (is_adaptive(o)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, " atol=%.17g rtol=%.17g guard=%d p=%d", o.atol, o.rtol,
                  o.integrator == "adaptive-moreau" ? 1 : 0, o.p);
    rk_head = buf;
    const auto& t = traj.times();
    double h_lo = nan, h_hi = nan;
    for (std::size_t k = 1; k < t.size(); ++k) {
      const double hk = t[k] - t[k - 1];
      h_lo = k == 1 ? hk : std::min(h_lo, hk);
      h_hi = k == 1 ? hk : std::max(h_hi, hk);
    }
    const auto q = traj.q();
    const double min_q = q.empty() ? nan : *std::min_element(q.begin(), q.end());
    std::snprintf(buf, sizeof buf, " rejected_steps=%ld h_min_used=%.6g h_max_used=%.6g min_q=%.6e",
                  res.work.rejected_steps, h_lo, h_hi, min_q);
    rk_tail = buf;
  }
  if (is_event_driven(o)) {
    char buf[256];
    std::snprintf(buf, sizeof buf, " atol=%.17g rtol=%.17g heuristic=%d", o.atol, o.rtol,
                  o.rest_heuristic ? 1 : 0);
    rk_head = buf;
    std::snprintf(buf, sizeof buf, " events=%ld impacts=%ld rejected_steps=%ld", events, impacts,
                  res.work.rejected_steps);
    rk_tail = buf;
  }
  std::printf(
      "integrator=%s%s theta=%.17g gamma=%.17g h=%.17g T=%.17g status=%s steps=%ld "
      "force_evaluations=%ld lcp_solves=%ld newton_iterations=%ld wall_s=%.6g "
      "err_q_L1=%.6e err_q_inf=%.6e err_v_L1=%.6e err_v_inf=%.6e err_q_hausdorff=%.6e%s\n",
      o.integrator.c_str(), rk_head.c_str(), o.theta, o.gamma, o.h, o.T,
      nsts::to_string(res.status), res.steps, res.work.force_evaluations, res.work.lcp_solves,
      res.work.newton_iterations, wall, e.q_L1, e.q_uniform, e.v_L1, e.v_uniform, e.q_hausdorff,
      rk_tail.c_str());
  if (!res.ok()) {
    std::fprintf(stderr, "integration stopped at t = %.17g: %s\n", res.t,
                 nsts::to_string(res.status));
    return 1;
  }
  return 0;
}

/// Runs `body`, turning a nsts::invalid_argument (a parameter the scene rejects) into exit 2.
template <class Body>
int guarded(const char* program, Body&& body) {
  try {
    return body();
  } catch (const nsts::invalid_argument& e) {
    std::cerr << program << ": invalid parameter: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace example
