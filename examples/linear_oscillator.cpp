// The impacting linear oscillator (the paper's Example 2) integrated by Moreau's scheme
// (constant or adaptive steps) or an RK–Moreau hybrid, compared with its exact solution.
//
//   linear_oscillator [--integrator moreau|moreau-projected|rk-moreau|he-rk-moreau
//                                  |adaptive-moreau|adaptive-moreau-paper
//                                  |event-driven]
//                     [--atol A] [--rtol R]                  (adaptive-moreau*: --h is h0)
//                     [--rest-heuristic]                    (event-driven: --h is the output grid;
//                                                            needs the sundials component)
//                     [--tableau radau3|radau5|lobatto2|lobatto4|lobatto6   (rk-moreau)
//                               |euler|heun|kutta3|rk4|dopri5]              (he-rk-moreau)
//                     [--C C (window constant)] [--theta θ] [--gamma γ] [--h H]
//                     [--T T] [--m M] [--c C] [--k K] [--f F] [--rho ρ] [--q0 Q] [--v0 V]
//                     [--csv FILE]
//
// m v' + c v + k q = f + lambda, 0 <= q _|_ lambda >= 0, v+ = -rho v-. Defaults m = 1, c = 0,
// k = 1, f = 0, rho = 1/2, q0 = 1, v0 = 0; f = -1 gives a finite accumulation, then rest.
// Prints one summary line; exit status 0 success, 1 numerical failure, a failed write or any
// other error, 2 bad flag or value (as bouncing_ball).

#include "example_support.hpp"

int main(int argc, char** argv) {
  // Any exception gives a message and exit 1 or 2 (example::guarded), never an abort.
  return example::guarded("linear_oscillator", [&] {
    CLI::App app{"Impacting linear oscillator", "linear_oscillator"};
    example::run_options opt;
    nsts::scenes::linear_oscillator_parameters p;
    example::add_run_options(app, opt);
    app.add_option("--m", p.m, "mass, > 0")->check(example::positive())->capture_default_str();
    app.add_option("--c", p.c, "damping, >= 0")
        ->check(example::non_negative())
        ->capture_default_str();
    app.add_option("--k", p.k, "stiffness, >= 0")
        ->check(example::non_negative())
        ->capture_default_str();
    app.add_option("--f", p.f, "constant load")->check(example::finite())->capture_default_str();
    app.add_option("--rho", p.rho, "restitution coefficient, in [0, 1]")
        ->check(example::unit_interval())
        ->capture_default_str();
    app.add_option("--q0", p.q0, "initial position, >= 0")
        ->check(example::non_negative())
        ->capture_default_str();
    app.add_option("--v0", p.v0, "initial velocity")
        ->check(example::finite())
        ->capture_default_str();
    if (const int status = example::parse(app, argc, argv); status >= 0) return status;
    const nsts::scenes::linear_oscillator_exact exact(p, opt.T);
    return example::run("linear_oscillator", nsts::scenes::make_linear_oscillator(p),
                        nsts::scenes::linear_oscillator_initial_state(p), exact, opt);
  });
}
