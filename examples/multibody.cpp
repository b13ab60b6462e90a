// The multibody scenes integrated by Moreau's scheme (constant or adaptive steps), an RK–Moreau
// hybrid or the event-driven integrator: a column of balls on the ground (linear, one contact
// per ball), a rocking block on its two corners (nonlinear gaps) and a double pendulum striking a
// wall (configuration-dependent mass, gyroscopic force).
//
//   multibody [--scene column|block|double-pendulum]
//             [--n N]                                   (column only: balls, 1 to 1000; 5)
//             [--rho ρ]                                 (every contact; default the scene's:
//                                                        column 0.5, block 0.5, pendulum 0.8)
//             [--integrator moreau|moreau-projected|rk-moreau|he-rk-moreau
//                          |adaptive-moreau|adaptive-moreau-paper
//                          |event-driven]
//             [--atol A] [--rtol R]                     (adaptive-moreau*: --h is h0)
//             [--rest-heuristic]                        (event-driven: --h is the output grid;
//                                                        needs the sundials component)
//             [--tableau radau3|radau5|lobatto2|lobatto4|lobatto6   (rk-moreau)
//                       |euler|heun|kutta3|rk4|dopri5]              (he-rk-moreau)
//             [--C C] [--theta θ] [--gamma γ] [--h H] [--T T] [--csv FILE]
//             [--reference FILE]                        (errors against a reference run)
//
// The scenes are nsts/scenes/ball_column.hpp, rocking_block.hpp and double_pendulum_wall.hpp
// with their default parameters (but for --n and --rho). There is no exact solution: the
// summary line reports work, wall time, the energy at the start and at the end, the deepest
// penetration of a contact over the observed states and the speed at the end (see run_scene).
// --csv FILE writes one row per observed state (%.17g): header t,q0,…,q{n-1},v0,…,v{n-1}
// (nsts::csv_writer; for a column of one ball t,q,v, as the 1-DOF examples). --reference FILE
// reads such a CSV, written by a more accurate run of the same scene (e.g. --integrator
// rk-moreau --tableau radau5 --h 2^-14), and adds the errors of this run against it to the
// summary (nsts::measure_against_reference): its grid must contain this run's, so only the
// constant-step and event-driven integrators, with --h a multiple of its spacing and --T at
// most its end.
// Exit status: 0 success, 1 numerical failure (event-driven: also an accumulation of impacts
// stopped by its guard, as on the column and the block without --rest-heuristic), a failed
// write of the CSV or the summary, or any other error (out of memory), 2 bad flag or value
// (every one checked before the CSV is written).

#include <nsts/scenes/ball_column.hpp>
#include <nsts/scenes/double_pendulum_wall.hpp>
#include <nsts/scenes/rocking_block.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nsts/norms/reference_errors.hpp>

#include "example_support.hpp"

namespace {

constexpr const char* program = "multibody";

// The largest column: its model holds dense n × n matrices (the constraints' H, the Delassus
// matrix) and a contact step solves a dense LCP of up to n contacts.
constexpr long max_balls = 1000;

// --n: an integer in [1, max_balls] ("X must be an integer in [1, 1000]"; CLI11 prefixes the
// flag's name).
CLI::Validator ball_count() {
  const std::string range = "[1," + std::to_string(max_balls) + "]";
  return CLI::Validator(
      [](std::string& s) -> std::string {
        long n = 0;
        if (CLI::detail::lexical_cast(s, n) && n >= 1 && n <= max_balls) return std::string();
        return s + " must be an integer in [1, " + std::to_string(max_balls) + "]";
      },
      range);
}

// A trajectory read back from a CSV of --csv (the reference of --reference).
struct reference_run {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, v;
};

// Reads `path` as a CSV of --csv for `dofs` degrees of freedom; throws nsts::invalid_argument
// naming --reference, the file and what is wrong (exit 2).
reference_run read_reference(const std::string& path, Eigen::Index dofs) {
  const auto bad = [&](const std::string& why) {
    throw nsts::invalid_argument("--reference = " + path + ": " + why);
  };
  std::ifstream in(path);
  if (!in) bad("cannot be opened");
  std::string line;
  if (!std::getline(in, line)) bad("is empty");
  std::string expected = "t";
  if (dofs == 1) {
    expected += ",q,v";
  } else {
    for (const char* c : {"q", "v"}) {
      for (Eigen::Index k = 0; k < dofs; ++k) expected += "," + std::string(c) + std::to_string(k);
    }
  }
  if (line != expected) bad("header '" + line + "', expected '" + expected + "' (this scene)");
  reference_run r;
  const auto width = static_cast<std::size_t>(1 + 2 * dofs);
  std::vector<double> row;
  for (long number = 2; std::getline(in, line); ++number) {
    row.clear();
    const char* p = line.c_str();
    while (*p != '\0') {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p || (*end != ',' && *end != '\0')) {
        bad("line " + std::to_string(number) + " is not a row of numbers");
      }
      p = *end == ',' ? end + 1 : end;
    }
    if (row.size() != width) {
      bad("line " + std::to_string(number) + " has " + std::to_string(row.size()) +
          " values, expected " + std::to_string(width));
    }
    r.t.push_back(row[0]);
    r.q.emplace_back(Eigen::Map<const Eigen::VectorXd>(row.data() + 1, dofs));
    r.v.emplace_back(Eigen::Map<const Eigen::VectorXd>(row.data() + 1 + dofs, dofs));
  }
  if (r.t.size() < 2) bad("holds fewer than 2 states");
  return r;
}

// --reference needs this run's times on the reference's grid: a constant step (or the
// event-driven output grid) h that is a multiple of the reference's spacing, T at most its end.
void check_reference_grid(const reference_run& r, const example::run_options& o) {
  if (example::is_adaptive(o)) {
    throw nsts::invalid_argument("--reference: needs a run on a grid (the constant-step and "
                                 "event-driven integrators), not --integrator " + o.integrator);
  }
  const double spacing = r.t[1] - r.t[0];
  const double ratio = o.h / spacing;
  if (!(std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio && ratio >= 0.5)) {
    throw nsts::invalid_argument("--h = " + nsts::detail::format_value(o.h) +
                                 ": must be a multiple of the reference's spacing " +
                                 nsts::detail::format_value(spacing) + " (--reference)");
  }
  if (!(o.T <= r.t.back() * (1.0 + 1e-12))) {
    throw nsts::invalid_argument("--T = " + nsts::detail::format_value(o.T) +
                                 ": must be at most the reference's end " +
                                 nsts::detail::format_value(r.t.back()) + " (--reference)");
  }
}

// The observer of a run: writes each observed state to the CSV (when it is open and no write
// has failed) and keeps the deepest penetration max(0, −min_k g_k(q)) and the smallest and
// largest step between observations; with --reference, the states too.
template <class Model>
class scene_recorder {
 public:
  scene_recorder(const Model& model, example::csv_output& csv, bool keep)
      : model_(&model), csv_(&csv), keep_(keep) {
    if (csv.is_open()) writer_.emplace(csv.stream());
  }

  template <class State>
  void operator()(const State& x) {
    if (writer_ && csv_->good()) (*writer_)(x);
    if (keep_) {
      kept_.t.push_back(x.t);
      kept_.q.emplace_back(x.q);
      kept_.v.emplace_back(x.v);
    }
    const double min_gap = model_->constraints().gap(x.q).minCoeff();
    max_penetration_ = std::max(max_penetration_, -min_gap);
    if (observed_ > 0) {
      h_lo_ = std::min(h_lo_, x.t - last_t_);
      h_hi_ = std::max(h_hi_, x.t - last_t_);
    }
    last_t_ = x.t;
    ++observed_;
  }

  double max_penetration() const { return max_penetration_; }
  /// The observed states (with `keep`).
  const reference_run& kept() const { return kept_; }
  /// Smallest and largest step between observations (NaN before 2 states).
  double h_min() const { return observed_ >= 2 ? h_lo_ : nan; }
  double h_max() const { return observed_ >= 2 ? h_hi_ : nan; }

 private:
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  const Model* model_;
  example::csv_output* csv_;
  std::optional<nsts::csv_writer> writer_;
  bool keep_;
  reference_run kept_;
  double max_penetration_ = 0.0;
  double last_t_ = 0.0;
  long observed_ = 0;
  double h_lo_ = std::numeric_limits<double>::infinity();
  double h_hi_ = -std::numeric_limits<double>::infinity();
};

// Integrates the scene from `x` with the integrator of `o` (example::with_integrator), writes
// the CSV if asked and prints one summary line of key=value pairs:
//
//   scene=S n=N integrator=I[head] theta= gamma= h= T= status= t_end= steps=
//   force_evaluations= lcp_solves= newton_iterations= wall_s= energy0= energy=
//   max_penetration= final_speed=[tail]
//
// n the degrees of freedom (the balls of the column); t_end the time reached; wall_s the
// loop's time (with the observation and the CSV writing); energy0 and energy the scene's
// energy `energy(x)` at the start and at the end (the last state reached when the run failed);
// max_penetration the largest max(0, −min_k g_k(q)) over the observed states; final_speed
// ‖v‖∞ at the end; head and tail the integrator's fields (example::summary_fields: RK–Moreau,
// adaptive and event-driven counters; for event-driven `steps` are CVODE's steps).
//
// Every bad value the stepper or the loop finds up front throws nsts::invalid_argument (exit
// 2, example::guarded) before the CSV is opened. Exit status as example::finish_run: 0, or 1
// on a numerical failure (the CSV then holds the states up to it) or a failed write.
template <class Model, class State, class Energy>
int run_scene(const char* scene, const Model& model, State x, const Energy& energy,
              const example::run_options& o, const std::string& reference_path) {
  const double energy0 = energy(x);
  std::optional<reference_run> reference;
  if (!reference_path.empty()) {
    reference = read_reference(reference_path, static_cast<Eigen::Index>(x.q.size()));
    check_reference_grid(*reference, o);
  }
  nsts::integrate_result res;
  example::csv_output csv;
  std::optional<scene_recorder<Model>> recorder;
  double wall = 0.0;
  // Called with the loop once the stepper is built and the loop's own arguments are checked:
  // opens the CSV, runs `loop(recorder)` and times it.
  const auto go = [&](auto&& loop) {
    if (!o.csv.empty()) {
      const std::string why = csv.open(o.csv);
      if (!why.empty()) throw example::csv_open_error("--csv = " + o.csv + ": " + why);
    }
    recorder.emplace(model, csv, reference.has_value());
    const auto start = std::chrono::steady_clock::now();
    res = loop(*recorder);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const example::event_counts counts = example::with_integrator(program, model, x, o, go);

  std::string csv_error;
  if (csv.is_open()) csv_error = csv.commit();
  const example::integrator_fields f =
      example::summary_fields(o, res, counts, recorder->h_min(), recorder->h_max());
  std::string errors;
  if (reference) {
    // The states reached (up to a failure), at least the initial one and one more.
    const reference_run& run = recorder->kept();
    nsts::reference_errors e;
    e.q_L1 = e.v_L1 = e.q_hausdorff = e.v_hausdorff = std::numeric_limits<double>::quiet_NaN();
    if (run.t.size() >= 2) {
      e = nsts::measure_against_reference(run.t, run.q, run.v, reference->t, reference->q,
                                          reference->v);
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, " err_q_L1=%.6e err_v_L1=%.6e err_q_hausdorff=%.6e "
                  "err_v_hausdorff=%.6e", e.q_L1, e.v_L1, e.q_hausdorff, e.v_hausdorff);
    errors = buf;
  }
  std::printf(
      "scene=%s n=%ld integrator=%s%s theta=%.17g gamma=%.17g h=%.17g T=%.17g status=%s "
      "t_end=%.17g steps=%ld force_evaluations=%ld lcp_solves=%ld newton_iterations=%ld "
      "wall_s=%.6g energy0=%.17g energy=%.17g max_penetration=%.6e final_speed=%.6e%s%s\n",
      scene, static_cast<long>(x.q.size()), o.integrator.c_str(), f.head.c_str(), o.theta,
      o.gamma, o.h, o.T, nsts::to_string(res.status), res.t, res.steps,
      res.work.force_evaluations, res.work.lcp_solves, res.work.newton_iterations, wall,
      energy0, energy(x), recorder->max_penetration(), x.v.template lpNorm<Eigen::Infinity>(),
      errors.c_str(), f.tail.c_str());
  return example::finish_run(program, o, res, csv_error);
}

}  // namespace

int main(int argc, char** argv) {
  // Any exception gives a message and exit 1 or 2 (example::guarded), never an abort.
  return example::guarded(program, [&] {
    CLI::App app{"Multibody scenes: a column of balls, a rocking block, a double pendulum "
                 "against a wall",
                 program};
    example::run_options opt;
    std::string scene = "column";
    long balls = 5;
    double rho = 0.0;
    app.add_option("--scene", scene,
                   "column (balls on the ground) | block (rocking block on its corners) | "
                   "double-pendulum (its tip against a wall)")
        ->check(CLI::IsMember({"column", "block", "double-pendulum"}))
        ->capture_default_str();
    const CLI::Option* n_option =
        app.add_option("--n", balls, "column: the number of balls, an integer in [1, 1000]")
            ->check(ball_count())
            ->capture_default_str();
    const CLI::Option* rho_option =
        app.add_option("--rho", rho,
                       "restitution coefficient of every contact, in [0, 1] (default: the "
                       "scene's, column 0.5, block 0.5, double-pendulum 0.8)")
            ->check(example::unit_interval());
    example::add_run_options(app, opt);
    std::string reference_path;
    app.add_option("--reference", reference_path,
                   "CSV of a reference run of the same scene (as written by --csv, e.g. "
                   "--integrator rk-moreau --tableau radau5 --h 6.103515625e-05): adds "
                   "err_q_L1, err_v_L1, err_q_hausdorff, err_v_hausdorff on this run's grid "
                   "(nsts::measure_against_reference) to the summary; constant-step and "
                   "event-driven integrators, --h a multiple of its spacing, --T at most its end");
    app.get_option("--csv")->description(
        "write the trajectory to FILE (header t,q0,...,q{n-1},v0,...,v{n-1}, t,q,v for one "
        "ball; %.17g), through a temporary file renamed over FILE at the end (a failed write "
        "leaves FILE as it was)");
    const auto check = [&] {
      if (scene != "column" && n_option->count() > 0) {
        throw CLI::ValidationError("--n", n_option->as<std::string>() +
                                              ": only for --scene column (not " + scene + ")");
      }
    };
    if (const int status = example::parse(app, argc, argv, check); status >= 0) return status;
    const bool set_rho = rho_option->count() > 0;

    if (scene == "block") {
      nsts::scenes::rocking_block_parameters p;
      if (set_rho) p.rho_plus = p.rho_minus = rho;
      return run_scene(
          "block", nsts::scenes::make_rocking_block(p),
          nsts::scenes::rocking_block_initial_state(p),
          [&p](const auto& x) { return nsts::scenes::rocking_block_energy(p, x); }, opt,
          reference_path);
    }
    if (scene == "double-pendulum") {
      nsts::scenes::double_pendulum_wall_parameters p;
      if (set_rho) p.rho = rho;
      return run_scene(
          "double-pendulum", nsts::scenes::make_double_pendulum_wall(p),
          nsts::scenes::double_pendulum_wall_initial_state(p),
          [&p](const auto& x) { return nsts::scenes::double_pendulum_wall_energy(p, x); }, opt,
          reference_path);
    }
    nsts::scenes::ball_column_parameters p;
    p.balls = balls;
    if (set_rho) p.rho = rho;
    return run_scene("column", nsts::scenes::make_ball_column<nsts::dynamic>(p),
                     nsts::scenes::ball_column_initial_state<nsts::dynamic>(p),
                     [&p](const auto& x) { return nsts::scenes::ball_column_energy(p, x); },
                     opt, reference_path);
  });
}
