#pragma once
// Shared command line, stepper selection and run loop of the examples: the 1-DOF academic
// examples (bouncing_ball, linear_oscillator: run) and the multibody scenes (multibody, which
// has its own run on with_integrator). Not part of the library: the examples' own helper.

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <nsts/norms/streaming_errors.hpp>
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
  app.add_option("--csv", o.csv,
                 "write the trajectory to FILE (header t,q,v; %.17g), through a temporary file "
                 "renamed over FILE at the end (a failed write leaves FILE as it was)");
}

/// Parses the command line, then calls `check()`, which may throw CLI::ValidationError for a
/// combination of flags that no single option can check; returns -1 to go on, or the exit status
/// (0 after --help, 2 on a bad flag or value, with a message naming it on stderr).
template <class Check>
int parse(CLI::App& app, int argc, char** argv, Check&& check) {
  try {
    app.parse(argc, argv);
    check();
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n";
    return 2;
  }
  return -1;
}
inline int parse(CLI::App& app, int argc, char** argv) {
  return parse(app, argc, argv, [] {});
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

/// The most points at which the error measurement may sample the exact solution (spacing
/// min(h, 1e-3)/8 over [0, T]): beyond, the run is refused up front (exit 2) rather than
/// measured for hours (about 0.1 µs a sample: 10⁸ samples, 10⁷ steps at h = 1e-4, take 10 s).
inline constexpr double max_measured_samples = 1e10;

/// The exact solution's sampling step of the error measurement.
inline double sample_spacing(const run_options& o) { return std::min(o.h, 1e-3) / 8; }

/// A --csv file that cannot be opened (exit 2, as a bad flag value).
struct csv_open_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The --csv output, written only by a run that has passed every check. A regular file (or a
/// new one) is written through a temporary file next to it, renamed over it by commit(): a run
/// that fails before (a bad value found late, a write error) leaves the file as it was, and no
/// partial file. Anything else (a device such as /dev/full, a pipe) is written directly.
class csv_output {
 public:
  csv_output() = default;
  csv_output(const csv_output&) = delete;
  csv_output& operator=(const csv_output&) = delete;
  ~csv_output() { discard(); }

  /// Opens `path`; returns an empty string, or why it cannot be written.
  std::string open(const std::string& path) {
    path_ = path;
    struct stat st {};
    std::string target = path;
    mode_t mode = 0;
    if (::stat(path.c_str(), &st) == 0) {
      if (!S_ISREG(st.st_mode)) {
        os_.open(path, std::ios::out | std::ios::trunc);
        return os_ ? std::string() : "cannot open for writing" + errno_text();
      }
      if (char* real = ::realpath(path.c_str(), nullptr)) {  // keep a symbolic link a link
        target = real;
        std::free(real);
      }
      mode = st.st_mode & 07777;
    } else {
      const mode_t mask = ::umask(0);
      ::umask(mask);
      mode = static_cast<mode_t>(0666 & ~mask);
    }
    const std::size_t slash = target.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : target.substr(0, slash + 1);
    const std::string base = slash == std::string::npos ? target : target.substr(slash + 1);
    std::string name = dir + (slash == std::string::npos ? "/." : ".") + base + ".XXXXXX";
    std::vector<char> buffer(name.begin(), name.end());
    buffer.push_back('\0');
    const int fd = ::mkstemp(buffer.data());
    if (fd < 0) return "cannot open for writing" + errno_text();
    temp_ = buffer.data();
    final_ = target;
    const bool moded = ::fchmod(fd, mode) == 0;
    ::close(fd);
    os_.open(temp_, std::ios::out | std::ios::trunc);
    if (!moded || !os_) {
      const std::string why = "cannot open for writing" + errno_text();
      discard();
      return why;
    }
    return std::string();
  }

  bool is_open() const { return os_.is_open(); }
  std::ostream& stream() { return os_; }
  /// False once a write has failed (later rows are not written).
  bool good() const { return !os_.fail(); }

  /// Flushes and closes the file and renames the temporary file over `path`; returns an empty
  /// string, or the error (the temporary file is then removed, `path` left as it was).
  std::string commit() {
    errno = 0;
    os_.flush();
    os_.close();
    if (os_.fail()) {
      const std::string why =
          "write failed" + errno_text() + (temp_.empty() ? "" : ": the file is left as it was");
      discard();
      return why;
    }
    if (!temp_.empty()) {
      if (std::rename(temp_.c_str(), final_.c_str()) != 0) {
        const std::string why = "cannot replace " + path_ + errno_text();
        discard();
        return why;
      }
      temp_.clear();
    }
    return std::string();
  }

 private:
  static std::string errno_text() {
    return errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string();
  }
  void discard() {
    if (os_.is_open()) os_.close();
    if (!temp_.empty()) {
      std::remove(temp_.c_str());
      temp_.clear();
    }
  }

  std::string path_, temp_, final_;
  std::ofstream os_;
};

/// The observer of a run: keeps the observed states in a block of fixed size and, when it is
/// full, measures them against the exact solution (streaming, in memory independent of the
/// number of steps), writes them to the CSV and keeps the adaptive runs' extremes. The time
/// spent measuring is kept apart so that the run's wall time is the integration's (with the
/// recording of the states and the CSV writing, as when the trajectory was kept in memory).
template <class Exact>
class run_recorder {
 public:
  run_recorder(const Exact& exact, double spacing, csv_output* csv)
      : errors_(exact, spacing), csv_(csv) {
    block_.reserve(block_size);
    if (csv_ != nullptr && csv_->is_open()) writer_.emplace(csv_->stream());
  }

  void operator()(const nsts::state<1>& x) {
    block_.push_back({x.t, x.q(0), x.v(0)});
    if (block_.size() == block_size) flush();
  }

  /// Processes the states kept (call once more after the run).
  void flush() {
    if (writer_ && csv_->good()) {
      nsts::state<1> s;
      for (const observation& b : block_) {
        s.t = b.t;
        s.q(0) = b.q;
        s.v(0) = b.v;
        (*writer_)(s);
        if (!csv_->good()) break;  // a failed write: the rest is not written (reported later)
      }
    }
    const auto start = std::chrono::steady_clock::now();
    for (const observation& b : block_) {
      errors_.add(b.t, b.q, b.v);
      if (have_last_) {
        const double hk = b.t - last_t_;
        h_lo_ = std::min(h_lo_, hk);
        h_hi_ = std::max(h_hi_, hk);
      }
      min_q_ = std::min(min_q_, b.q);
      last_t_ = b.t;
      have_last_ = true;
    }
    block_.clear();
    measuring_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  nsts::streaming_solution_errors<Exact>& errors() { return errors_; }
  double measuring_seconds() const { return measuring_; }
  /// Smallest and largest step between observations, most negative q (NaN before 2 states).
  double h_min() const { return errors_.size() >= 2 ? h_lo_ : nan; }
  double h_max() const { return errors_.size() >= 2 ? h_hi_ : nan; }
  double min_q() const { return errors_.size() >= 1 ? min_q_ : nan; }

 private:
  struct observation {
    double t, q, v;
  };
  static constexpr std::size_t block_size = 4096;
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  nsts::streaming_solution_errors<Exact> errors_;
  csv_output* csv_;
  std::optional<nsts::csv_writer> writer_;
  std::vector<observation> block_;
  double measuring_ = 0.0;
  double last_t_ = 0.0;
  bool have_last_ = false;
  double h_lo_ = std::numeric_limits<double>::infinity();
  double h_hi_ = -std::numeric_limits<double>::infinity();
  double min_q_ = std::numeric_limits<double>::infinity();
};

/// The event-driven integrator's counters, read from its stepper after the run (0 for the other
/// integrators): events crossed and impacts among them.
struct event_counts {
  long events = 0;
  long impacts = 0;
};

/// Builds the stepper that `o` selects for `model` (--integrator, --tableau, --C, --theta,
/// --gamma, --atol, --rtol, --p, --rest-heuristic), checks its loop's own arguments (the step
/// count of a constant-step loop or of the event-driven output grid) and calls `go(loop)` once:
/// `loop(observer)` runs that stepper's loop on `x` up to --T — integrate_const with --h
/// (moreau, moreau-projected, the RK–Moreau hybrids), integrate_adaptive from h0 = --h
/// (adaptive-moreau*) or integrate_event_driven on an output grid of spacing --h
/// (event-driven) — and returns its nsts::integrate_result. `go` runs its own checks and
/// opens its outputs before calling `loop`, so that every bad value the stepper or the loop
/// finds up front (nsts::invalid_argument) comes before any output. An RK–Moreau window
/// constant whose window exceeds the step is said on stderr, naming `program`.
template <class Model, class State, class Go>
event_counts with_integrator(const char* program, const Model& model, State& x,
                             const run_options& o, Go&& go) {
  nsts::moreau_jean_parameters p;
  p.theta = o.theta;
  p.gamma = o.gamma;
  event_counts counts;
  const auto constant = [&](auto& stepper) {
    (void)nsts::constant_step_count(x.t, o.T, o.h);
    go([&](auto& observer) { return nsts::integrate_const(stepper, x, o.T, o.h, observer); });
  };
  if (o.integrator == "moreau") {
    nsts::moreau_jean<Model> stepper(model, p);
    constant(stepper);
  } else if (is_adaptive(o)) {
    nsts::adaptive_moreau_parameters ap;
    ap.moreau = p;
    ap.atol = o.atol;
    ap.rtol = o.rtol;
    ap.guard = o.integrator == "adaptive-moreau";
    ap.p1_without_events = o.p == 1;
    nsts::adaptive_moreau<Model> stepper(model, ap);
    go([&](auto& observer) { return nsts::integrate_adaptive(stepper, x, o.T, o.h, observer); });
  } else if (is_event_driven(o)) {
#if defined(NSTS_HAS_SUNDIALS)
    nsts::event_driven_parameters ep;
    ep.atol = o.atol;
    ep.rtol = o.rtol;
    ep.rest_heuristic = o.rest_heuristic;
    nsts::event_driven<Model> stepper(model, ep);
    (void)nsts::constant_step_count(x.t, o.T, o.h, "h_out");
    go([&](auto& observer) {
      return nsts::integrate_event_driven(stepper, x, o.T, o.h, observer);
    });
    counts.events = stepper.events();
    counts.impacts = static_cast<long>(stepper.impact_times().size());
#endif
  } else if (o.integrator == "moreau-projected") {
    nsts::moreau_jean_projected<Model> stepper(model, p);
    constant(stepper);
  } else {
    with_rk_stepper(model, o, [&](auto& stepper) {
      // A window longer than the step is capped at the step (rk_moreau_parameters::C): say so.
      constexpr int order = std::decay_t<decltype(stepper)>::tableau_type::order;
      const double window = o.C * std::pow(o.h, order + 1);
      if (!(window <= o.h)) {
        std::fprintf(stderr,
                     "%s: note: --C = %.6g: the critical window C h^%d = %.6g exceeds the step "
                     "h = %.6g and is capped at the step's remainder: every event is crossed "
                     "by one Moreau step over it (order 1 there; C <= h^-%d keeps order %d)\n",
                     program, o.C, order + 1, window, o.h, order, order);
      }
      constant(stepper);
    });
  }
  return counts;
}

/// The integrator's own fields of a summary line: `head` follows `integrator=`, `tail` ends
/// the line (each empty, or starting with a space).
struct integrator_fields {
  std::string head, tail;
};

/// The fields of `o`'s integrator. RK–Moreau: `tableau=`, `C=`; then `rk_steps`,
/// `rejected_steps`, `event_location_steps`, `critical_windows`. Adaptive Moreau: `atol=`,
/// `rtol=`, `guard=`, `p=`; then `rejected_steps`, the smallest and largest step between
/// observations `h_min_used`, `h_max_used` and, when given, `min_q`. Event-driven: `atol=`,
/// `rtol=`, `heuristic=`; then `events`, `impacts`, `rejected_steps` (CVODE's error-test
/// failures). None for moreau and moreau-projected.
inline integrator_fields summary_fields(const run_options& o, const nsts::integrate_result& res,
                                        const event_counts& counts, double h_min, double h_max,
                                        std::optional<double> min_q = std::nullopt) {
  integrator_fields f;
  char buf[256];
  if (is_rk(o)) {
    std::snprintf(buf, sizeof buf, " tableau=%s C=%.17g", o.tableau.c_str(), o.C);
    f.head = buf;
    std::snprintf(buf, sizeof buf,
                  " rk_steps=%ld rejected_steps=%ld event_location_steps=%ld critical_windows=%ld",
                  res.work.rk_steps, res.work.rejected_steps, res.work.event_location_steps,
                  res.work.critical_windows);
    f.tail = buf;
  }
  if (is_adaptive(o)) {
    std::snprintf(buf, sizeof buf, " atol=%.17g rtol=%.17g guard=%d p=%d", o.atol, o.rtol,
                  o.integrator == "adaptive-moreau" ? 1 : 0, o.p);
    f.head = buf;
    std::snprintf(buf, sizeof buf, " rejected_steps=%ld h_min_used=%.6g h_max_used=%.6g",
                  res.work.rejected_steps, h_min, h_max);
    f.tail = buf;
    if (min_q) {
      std::snprintf(buf, sizeof buf, " min_q=%.6e", *min_q);
      f.tail += buf;
    }
  }
  if (is_event_driven(o)) {
    std::snprintf(buf, sizeof buf, " atol=%.17g rtol=%.17g heuristic=%d", o.atol, o.rtol,
                  o.rest_heuristic ? 1 : 0);
    f.head = buf;
    std::snprintf(buf, sizeof buf, " events=%ld impacts=%ld rejected_steps=%ld", counts.events,
                  counts.impacts, res.work.rejected_steps);
    f.tail = buf;
  }
  return f;
}

/// The exit status of a run whose summary line has been printed: 0, or 1 with a message on
/// stderr when the integration stopped on a numerical failure ("integration stopped at t = …:
/// status"), when writing the CSV failed (`csv_error`, from csv_output::commit) or when the
/// summary could not be written to standard output.
inline int finish_run(const char* program, const run_options& o,
                      const nsts::integrate_result& res, const std::string& csv_error) {
  int status = 0;
  if (!res.ok()) {
    std::fprintf(stderr, "integration stopped at t = %.17g: %s\n", res.t,
                 nsts::to_string(res.status));
    status = 1;
  }
  if (!csv_error.empty()) {
    std::fprintf(stderr, "%s: --csv = %s: %s\n", program, o.csv.c_str(), csv_error.c_str());
    status = 1;
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "%s: writing the summary to standard output failed\n", program);
    status = 1;
  }
  return status;
}

/// Integrates the 1-DOF scene with the chosen integrator (with_integrator), writes the CSV if
/// asked, and prints one summary line of key=value pairs: work, wall time, and the errors
/// against the exact solution (L1 and uniform norms of q and v on the grid, Hausdorff distance
/// of q's graphs), measured while the run goes (memory independent of the number of steps; the
/// values of nsts::measure_errors, see nsts/norms/streaming_errors.hpp), followed by the
/// integrator's fields (summary_fields; the adaptive integrators' `min_q` is the most negative
/// gap on the grid); for event-driven `steps` are CVODE's steps.
///
/// Every check comes first (the stepper's parameters, the step count, the measurement's
/// size): a bad value throws nsts::invalid_argument (exit 2, see guarded) before the CSV is
/// opened. Exit status 0 on success; 1 when the integration reported a numerical failure
/// (step_too_small included; the CSV then holds the states up to it) — for event-driven also
/// when the accumulation guard stopped it (status=event_accumulation, with the time reached on
/// stderr and the errors measured up to that time) — or when writing the CSV or the summary
/// failed (a message names the file; the CSV is then not written); 2 when the CSV cannot be
/// opened.
template <class Model, class Exact>
int run(const char* program, const Model& model, nsts::state<1> x, const Exact& exact,
        const run_options& o) {
  const double spacing = sample_spacing(o);
  const auto start_clock = [] { return std::chrono::steady_clock::now(); };
  nsts::integrate_result res;
  csv_output csv;
  std::optional<run_recorder<Exact>> recorder;
  double wall = 0.0;
  // Called with the loop once the stepper is built and the loop's own arguments are checked:
  // checks the measurement's size, opens the CSV, runs `loop(recorder)` and times it.
  const auto go = [&](auto&& loop) {
    const double samples = (o.T - x.t) / spacing;
    if (!(samples <= max_measured_samples)) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "the error measurement samples the exact solution every min(h, 1e-3)/8 = "
                    "%.6g up to T: %.3g points, more than its limit of %.3g (choose a shorter T)",
                    spacing, samples, max_measured_samples);
      nsts::detail::require(false, "T", o.T, buf);
    }
    if (!o.csv.empty()) {
      const std::string why = csv.open(o.csv);
      if (!why.empty()) throw csv_open_error("--csv = " + o.csv + ": " + why);
    }
    recorder.emplace(exact, spacing, &csv);
    const auto start = start_clock();
    res = loop(*recorder);
    recorder->flush();
    wall = std::chrono::duration<double>(start_clock() - start).count() -
           recorder->measuring_seconds();
  };
  const event_counts counts = with_integrator(program, model, x, o, go);

  // A run that failed on its first step has no grid to measure: its errors print as nan.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  nsts::solution_errors e{nan, nan, nan, nan, nan};
  if (recorder->errors().size() >= 2) {
    e = recorder->errors().finish();
    if (!recorder->errors().hausdorff_exact()) {
      std::fprintf(stderr,
                   "%s: note: err_q_hausdorff is an upper bound: the distance is wider in time "
                   "than the points the measurement holds (it is at least %.6e)\n",
                   program, recorder->errors().hausdorff_lower_bound());
    }
  }
  std::string csv_error;
  if (csv.is_open()) csv_error = csv.commit();
  const integrator_fields f = summary_fields(o, res, counts, recorder->h_min(),
                                             recorder->h_max(), recorder->min_q());
  std::printf(
      "integrator=%s%s theta=%.17g gamma=%.17g h=%.17g T=%.17g status=%s steps=%ld "
      "force_evaluations=%ld lcp_solves=%ld newton_iterations=%ld wall_s=%.6g "
      "err_q_L1=%.6e err_q_inf=%.6e err_v_L1=%.6e err_v_inf=%.6e err_q_hausdorff=%.6e%s\n",
      o.integrator.c_str(), f.head.c_str(), o.theta, o.gamma, o.h, o.T,
      nsts::to_string(res.status), res.steps, res.work.force_evaluations, res.work.lcp_solves,
      res.work.newton_iterations, wall, e.q_L1, e.q_uniform, e.v_L1, e.v_uniform, e.q_hausdorff,
      f.tail.c_str());
  return finish_run(program, o, res, csv_error);
}

/// Runs `body`: a nsts::invalid_argument (a parameter the scene, a stepper or the run rejects)
/// or a CSV that cannot be opened gives exit 2, any other exception (out of memory, say) exit
/// 1, each with a message on stderr naming the program — never an abort.
template <class Body>
int guarded(const char* program, Body&& body) {
  try {
    return body();
  } catch (const nsts::invalid_argument& e) {
    std::cerr << program << ": invalid parameter: " << e.what() << "\n";
    return 2;
  } catch (const csv_open_error& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << program << ": error: unknown exception\n";
    return 1;
  }
}

}  // namespace example
