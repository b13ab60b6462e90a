// The bouncing ball (the paper's Example 1) integrated by Moreau's scheme (constant or adaptive
// steps) or an RK–Moreau hybrid, compared with its exact solution.
//
//   bouncing_ball [--integrator moreau|moreau-projected|rk-moreau|he-rk-moreau
//                              |adaptive-moreau|adaptive-moreau-paper
//                              |event-driven]
//                 [--atol A] [--rtol R]                  (adaptive-moreau*: --h is h0)
//                 [--rest-heuristic]                    (event-driven: --h is the output grid;
//                                                        needs the sundials component)
//                 [--tableau radau3|radau5|lobatto2|lobatto4|lobatto6   (rk-moreau)
//                           |euler|heun|kutta3|rk4|dopri5]              (he-rk-moreau)
//                 [--C C] [--theta θ] [--gamma γ] [--h H] [--T T]
//                 [--rho ρ] [--q0 Q] [--v0 V] [--f F] [--csv FILE]
//
// Prints one summary line: steps, work, wall time, errors of q and v against the exact solution
// (measured while the run goes, in memory independent of the number of steps).
// Exit status: 0 success, 1 numerical failure (event-driven: also an accumulation of impacts
// stopped by its guard), a failed write of the CSV or the summary, or any other error (out of
// memory), 2 bad flag or value (every one checked before the CSV is written).

#include "example_support.hpp"

int main(int argc, char** argv) {
  // Any exception gives a message and exit 1 or 2 (example::guarded), never an abort.
  return example::guarded("bouncing_ball", [&] {
    CLI::App app{"Bouncing ball (v' = f + lambda, 0 <= q _|_ lambda >= 0, v+ = -rho v-)",
                 "bouncing_ball"};
    example::run_options opt;
    nsts::scenes::bouncing_ball_parameters p;  // the paper's data: f = -2, rho = 1/2, q0 = 1
    example::add_run_options(app, opt);
    app.add_option("--rho", p.rho, "restitution coefficient, in [0, 1]")
        ->check(example::unit_interval())
        ->capture_default_str();
    app.add_option("--q0", p.q0, "initial height, >= 0")
        ->check(example::non_negative())
        ->capture_default_str();
    app.add_option("--v0", p.v0, "initial velocity")
        ->check(example::finite())
        ->capture_default_str();
    app.add_option("--f", p.f, "constant force (gravity), < 0")
        ->check(example::negative())
        ->capture_default_str();
    if (const int status = example::parse(app, argc, argv); status >= 0) return status;
    const nsts::scenes::bouncing_ball_exact exact(p, opt.T);
    return example::run("bouncing_ball", nsts::scenes::make_bouncing_ball(p),
                        nsts::scenes::bouncing_ball_initial_state(p), exact, opt);
  });
}
