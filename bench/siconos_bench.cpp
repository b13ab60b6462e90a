// The peer ratio: the bouncing ball and the linear oscillator with Siconos's MoreauJeanOSI
// (θ = 1/2, default activation: predicted y + γhẏ ≤ 0 with γ = 1/2, Lemke on the one-contact
// LCP) and with nsts's moreau_jean (θ = γ = 1/2, closed-form LCP), over the same trajectories as
// step_bench's overhead/* runs: 2048 steps per iteration (the ball over [0, 4] with h = 1/512,
// the oscillator over [0, 8] with h = 1/256). Built only when find_package(siconos) succeeds.
//
// check/<scene>: not a timing — both libraries integrate the trajectory once and the largest
// difference in q and v over it is reported (counters max_dq, max_dv); above 1e-10 the benchmark
// reports an error (so the CTest smoke run fails).
//
// Then two multibody scenes of nsts/scenes/ (default parameters, h = 1 ms), column5 (five balls
// on the ground: linear, 5 contacts) and block (the rocking block: nonlinear corner gaps, 2
// contacts), with the same Siconos simulation setup: check/<scene> (the column to 1e-10, the
// block to looser bounds, explained at block_scene), siconos|nsts/<scene>/<start|rest>. See the
// section "Multibody scenes" below.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <SiconosKernel.hpp>
#include <nsts/nsts.hpp>
#include <nsts/scenes/ball_column.hpp>
#include <nsts/scenes/bouncing_ball.hpp>
#include <nsts/scenes/linear_oscillator.hpp>
#include <nsts/scenes/rocking_block.hpp>

namespace {

namespace sc = nsts::scenes;

constexpr int steps_per_run = 2048;

/// The simulation of every Siconos run here: MoreauJeanOSI(θ = 1/2, default activation),
/// a constant step h, TimeStepping, the LCP (Lemke).
SP::TimeStepping moreau_jean_simulation(const SP::NonSmoothDynamicalSystem& nsds, double h) {
  SP::MoreauJeanOSI osi(new MoreauJeanOSI(0.5));
  SP::TimeDiscretisation td(new TimeDiscretisation(0.0, h));
  SP::OneStepNSProblem lcp(new LCP());
  return SP::TimeStepping(new TimeStepping(nsds, td, osi, lcp));
}

void step_simulation(TimeStepping& sim) {
  sim.computeOneStep();
  sim.nextStep();
}

/// One Siconos simulation of a 1-DOF body above the wall q ≥ 0: m q̈ + c q̇ + k q = f + λ.
struct siconos_run {
  SP::LagrangianLinearTIDS body;
  SP::TimeStepping sim;

  siconos_run(double m, double c, double k, double f, double rho, double q0, double v0,
              double h) {
    SP::SiconosVector q(new SiconosVector(1)), v(new SiconosVector(1));
    (*q)(0) = q0;
    (*v)(0) = v0;
    SP::SimpleMatrix M(new SimpleMatrix(1, 1));
    (*M)(0, 0) = m;
    if (c != 0.0 || k != 0.0) {
      SP::SimpleMatrix K(new SimpleMatrix(1, 1)), C(new SimpleMatrix(1, 1));
      (*K)(0, 0) = k;
      (*C)(0, 0) = c;
      body.reset(new LagrangianLinearTIDS(q, v, M, K, C));
    } else {
      body.reset(new LagrangianLinearTIDS(q, v, M));
    }
    if (f != 0.0) {
      SP::SiconosVector fext(new SiconosVector(1));
      (*fext)(0) = f;
      body->setFExtPtr(fext);
    }
    SP::SimpleMatrix H(new SimpleMatrix(1, 1));
    (*H)(0, 0) = 1.0;
    SP::NonSmoothLaw law(new NewtonImpactNSL(rho));
    SP::Relation relation(new LagrangianLinearTIR(H));
    SP::Interaction inter(new Interaction(law, relation));
    SP::NonSmoothDynamicalSystem nsds(
        new NonSmoothDynamicalSystem(0.0, h * (steps_per_run + 16)));
    nsds->insertDynamicalSystem(body);
    nsds->link(inter, body);
    sim = moreau_jean_simulation(nsds, h);
  }

  void step() { step_simulation(*sim); }
  double q() const { return (*body->q())(0); }
  double v() const { return (*body->velocity())(0); }
};

struct scene {
  std::string name;
  double m, c, k, f, rho, q0, v0, h;
};

std::vector<scene> scenes() {
  const sc::bouncing_ball_parameters b;
  const sc::linear_oscillator_parameters o;
  return {{"ball", 1.0, 0.0, 0.0, b.f, b.rho, b.q0, b.v0, 1.0 / 512},
          {"oscillator", o.m, o.c, o.k, o.f, o.rho, o.q0, o.v0, 1.0 / 256}};
}

// The nsts model of a scene (the linear oscillator model covers both: the ball is m = 1,
// c = k = 0; the ball's own model, constant_force, is what step_bench times, so use it there).
template <class Body>
void with_nsts(const scene& s, Body&& body) {
  if (s.name == "ball") {
    sc::bouncing_ball_parameters p;
    p.f = s.f;
    p.rho = s.rho;
    p.q0 = s.q0;
    p.v0 = s.v0;
    body(nsts::moreau_jean<sc::bouncing_ball_model>(sc::make_bouncing_ball(p)));
  } else {
    sc::linear_oscillator_parameters p{s.m, s.c, s.k, s.f, s.rho, s.q0, s.v0};
    body(nsts::moreau_jean<sc::linear_oscillator_model>(sc::make_linear_oscillator(p)));
  }
}

// The counter time_per_step: the iterations' time per step of the `steps` taken.
void report_time_per_step(benchmark::State& st, long steps) {
  st.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Times steps_per_run Siconos steps per iteration, each iteration on a fresh simulation from
// `make()` (built outside the timing).
template <class MakeRun>
void time_siconos_steps(benchmark::State& st, MakeRun make) {
  long steps = 0;
  for (auto _ : st) {
    st.PauseTiming();
    auto run = make();
    st.ResumeTiming();
    for (int i = 0; i < steps_per_run; ++i) run.step();
    steps += steps_per_run;
    benchmark::DoNotOptimize((*run.body->q())(0));
  }
  report_time_per_step(st, steps);
}

// Times steps_per_run steps of `mj` per iteration, each from x0.
template <class Stepper, class State>
void time_nsts_steps(benchmark::State& st, Stepper& mj, const State& x0, double h) {
  long steps = 0;
  for (auto _ : st) {
    State x = x0;
    benchmark::DoNotOptimize(x.q.data());
    for (int i = 0; i < steps_per_run; ++i) {
      if (!mj.step(x, h).ok()) {
        st.SkipWithError("nsts step failed");
        return;
      }
    }
    steps += steps_per_run;
    benchmark::DoNotOptimize(x.q.data());
    benchmark::ClobberMemory();
  }
  report_time_per_step(st, steps);
}

void BM_siconos(benchmark::State& st, const scene& s) {
  time_siconos_steps(st, [&] { return siconos_run(s.m, s.c, s.k, s.f, s.rho, s.q0, s.v0, s.h); });
}

void BM_nsts(benchmark::State& st, const scene& s) {
  with_nsts(s, [&](auto mj) {
    const nsts::state<1> x0{0.0, nsts::vector<1>(s.q0), nsts::vector<1>(s.v0)};
    time_nsts_steps(st, mj, x0, s.h);
  });
}

void BM_check(benchmark::State& st, const scene& s) {
  double dq = 0.0, dv = 0.0;
  for (auto _ : st) {
    siconos_run run(s.m, s.c, s.k, s.f, s.rho, s.q0, s.v0, s.h);
    with_nsts(s, [&](auto mj) {
      nsts::state<1> x{0.0, nsts::vector<1>(s.q0), nsts::vector<1>(s.v0)};
      for (int i = 0; i < steps_per_run; ++i) {
        run.step();
        mj.step(x, s.h);
        dq = std::max(dq, std::abs(run.q() - x.q(0)));
        dv = std::max(dv, std::abs(run.v() - x.v(0)));
      }
    });
  }
  st.counters["max_dq"] = dq;
  st.counters["max_dv"] = dv;
  if (!(dq <= 1e-10 && dv <= 1e-10)) {
    st.SkipWithError(("trajectories differ: max |dq| = " + std::to_string(dq) +
                      ", max |dv| = " + std::to_string(dv))
                         .c_str());
  }
}

// ---- Multibody scenes: the column of five balls (linear) and the rocking block (nonlinear) ----
//
// Both are one Siconos LagrangianLinearTIDS (the diagonal mass matrix, the constant gravity
// force as FExt) with one Interaction per nsts contact (NewtonImpactNSL with that contact's ρ),
// its relation's output y equal to nsts's gap g; the same MoreauJeanOSI(θ = 1/2, default
// activation), TimeStepping and LCP (Lemke) as siconos_run above. h = 1 ms on both.
//   check/<scene>: both libraries integrate once from the scene's initial state through the
//     settle time and the 2048 steps after it (the trajectories of both timed phases).
//   siconos/<scene>/<phase>, nsts/<scene>/<phase>: 2048 steps per iteration, time_per_step as
//     above; start: from the scene's initial state (impacts); rest: from the state nsts reaches
//     after the settle time (3 s for the column, 2 s for the block; every contact closed),
//     given to both libraries as their initial state (Moreau–Jean's step depends on (q, v)
//     only, and the forces are constant, so restarting at t = 0 changes nothing).

constexpr double mb_h = 1e-3;

/// A Siconos relation y = g(q) for one corner of the rocking block, g_± = y ± a sin φ − b cos φ
/// and its row of G, (0, 1, ±a cos φ + b sin φ): the formulas of nsts's rocking_block.hpp. The
/// relation's only state is _jachq (1×3), allocated by LagrangianScleronomousR::initialize.
class block_corner_relation : public LagrangianScleronomousR {
 public:
  block_corner_relation(double a, double b, double side) : a_(a), b_(b), side_(side) {}

  void computeh(const BlockVector& q, BlockVector&, SiconosVector& y) override {
    y(0) = q(1) + side_ * a_ * std::sin(q(2)) - b_ * std::cos(q(2));
  }
  void computeJachq(const BlockVector& q, BlockVector&) override {
    (*_jachq)(0, 0) = 0.0;
    (*_jachq)(0, 1) = 1.0;
    (*_jachq)(0, 2) = side_ * a_ * std::cos(q(2)) + b_ * std::sin(q(2));
  }

 private:
  double a_, b_, side_;
};

/// One contact of a Siconos scene: its relation and its restitution coefficient.
struct siconos_contact {
  SP::Relation relation;
  double rho;
};

/// One Siconos simulation of a multibody scene: M = diag(mass), FExt = force, the contacts,
/// from x0 (at t = 0), for at most `steps` steps of h.
template <int N>
struct siconos_body_run {
  SP::LagrangianLinearTIDS body;
  SP::TimeStepping sim;

  siconos_body_run(const nsts::vector<N>& mass, const nsts::vector<N>& force,
                   const std::vector<siconos_contact>& contacts, const nsts::state<N>& x0,
                   double h, long steps) {
    const auto n = static_cast<unsigned>(N);
    SP::SiconosVector q(new SiconosVector(n)), v(new SiconosVector(n)),
        fext(new SiconosVector(n));
    SP::SimpleMatrix M(new SimpleMatrix(n, n));
    M->zero();
    for (unsigned i = 0; i < n; ++i) {
      (*q)(i) = x0.q(i);
      (*v)(i) = x0.v(i);
      (*fext)(i) = force(i);
      (*M)(i, i) = mass(i);
    }
    body.reset(new LagrangianLinearTIDS(q, v, M));
    body->setFExtPtr(fext);
    SP::NonSmoothDynamicalSystem nsds(
        new NonSmoothDynamicalSystem(0.0, h * static_cast<double>(steps + 16)));
    nsds->insertDynamicalSystem(body);
    for (const siconos_contact& c : contacts) {
      SP::NonSmoothLaw law(new NewtonImpactNSL(c.rho));
      SP::Interaction inter(new Interaction(law, c.relation));
      nsds->link(inter, body);
    }
    sim = moreau_jean_simulation(nsds, h);
  }

  void step() { step_simulation(*sim); }
  double q(int i) const { return (*body->q())(static_cast<unsigned>(i)); }
  double v(int i) const { return (*body->velocity())(static_cast<unsigned>(i)); }
};

/// The column of five balls (ball_column.hpp, default parameters): contact 0 the ground,
/// y_0 = q_0 − r, contact i ≥ 1 the pair (i−1, i), y_i = q_i − q_{i−1} − 2r, each a
/// LagrangianLinearTIR y = H q + b with H a 1×5 row. Linear: the same scheme in both libraries
/// (nsts's LTI fast path), so the trajectories agree to round-off.
struct column_scene {
  static constexpr int N = 5;
  using model = sc::ball_column_model<N>;
  static constexpr const char* name = "column5";
  static constexpr double settle_time = 3.0;
  // Exactly the same scheme: any difference above round-off is a bug, on the whole run (max)
  // as on its rest phase.
  static constexpr double max_dq_bound = 1e-10, max_dv_bound = 1e-10;
  static constexpr double rest_dq_bound = 1e-10, rest_dv_bound = 1e-10;

  sc::ball_column_parameters p;

  model make() const { return sc::make_ball_column<N>(p); }
  nsts::state<N> initial() const { return sc::ball_column_initial_state<N>(p); }
  nsts::vector<N> mass() const { return nsts::vector<N>::Constant(p.m); }
  nsts::vector<N> force() const { return nsts::vector<N>::Constant(-p.m * p.g); }
  std::vector<siconos_contact> contacts() const {
    std::vector<siconos_contact> c;
    for (unsigned i = 0; i < static_cast<unsigned>(N); ++i) {
      SP::SimpleMatrix H(new SimpleMatrix(1, static_cast<unsigned>(N)));
      H->zero();
      SP::SiconosVector b(new SiconosVector(1));
      (*H)(0, i) = 1.0;
      if (i > 0) (*H)(0, i - 1) = -1.0;
      (*b)(0) = i == 0 ? -p.r : -2.0 * p.r;
      c.push_back({SP::Relation(new LagrangianLinearTIR(H, b)), p.rho});
    }
    return c;
  }
};

/// The rocking block (rocking_block.hpp, default parameters): q = (x, y, φ), M = diag(m, m, I),
/// contacts 0 (+ corner) and 1 (− corner) as block_corner_relation. The schemes differ in where
/// G is evaluated on a step: nsts's Newton path iterates to G at q_{k+θ} (G_{k+θ} P in the
/// dynamics, U_{k+1} = G_{k+θ}ᵀ v_{k+1}); Siconos's TimeStepping ends its Newton loop after one
/// iteration on this linear dynamical system (getNewtonNbIterations() is 1 on every step), so
/// it uses the Jacobian computed at the start of the step, G(q_k). That is an O(h) difference
/// in G on every contact step: the trajectories agree to O(h), not to round-off (measured
/// before the first impact: the differences halve with h, 2e-3 to 5e-4).
struct block_scene {
  static constexpr int N = 3;
  using model = sc::rocking_block_model;
  static constexpr const char* name = "block";
  static constexpr double settle_time = 2.0;
  // Sanity bounds, not equality tests (see above). Positions: the O(h) difference in G
  // accumulates over the rocking phase (about 5e-4 measured); the block's lengths are 0.2 and
  // 0.5, so above 1e-2 the dynamics differ, not the evaluation point of G. Velocities: where
  // the two runs resolve an impact one step apart (the O(h) position difference moves the step
  // on which the predicted gap crosses 0), they differ by O(1) on that step (about 0.7
  // measured) and agree again after it, so max_dv is reported, not bounded. At rest (the last
  // 2048 steps, both runs lying flat with every contact closed) v is 0 in both, up to
  // round-off, and q differs by the O(h) penetration where each run's last impact left it.
  static constexpr double max_dq_bound = 1e-2;
  static constexpr double max_dv_bound = std::numeric_limits<double>::infinity();
  static constexpr double rest_dq_bound = 1e-3, rest_dv_bound = 1e-6;

  sc::rocking_block_parameters p;

  model make() const { return sc::make_rocking_block(p); }
  nsts::state<N> initial() const { return sc::rocking_block_initial_state(p); }
  nsts::vector<N> mass() const { return nsts::vector<N>(p.m, p.m, sc::rocking_block_inertia(p)); }
  nsts::vector<N> force() const { return nsts::vector<N>(0.0, -p.m * p.g, 0.0); }
  std::vector<siconos_contact> contacts() const {
    return {{SP::Relation(new block_corner_relation(p.a, p.b, 1.0)), p.rho_plus},
            {SP::Relation(new block_corner_relation(p.a, p.b, -1.0)), p.rho_minus}};
  }
};

/// The settle time / h, rounded: the number of steps before the rest phase.
template <class Scene>
long settle_steps() {
  return std::lround(Scene::settle_time / mb_h);
}

/// The phase's initial state x: the scene's, or (rest) the one nsts reaches after the settle
/// time, its time reset to 0. False when an nsts step on the way failed.
template <class Scene>
bool phase_start(const Scene& s, bool rest, nsts::state<Scene::N>& x) {
  x = s.initial();
  if (!rest) return true;
  nsts::moreau_jean<typename Scene::model> mj(s.make());
  for (long i = 0; i < settle_steps<Scene>(); ++i) {
    if (!mj.step(x, mb_h).ok()) return false;
  }
  x.t = 0.0;
  return true;
}

template <class Scene>
void BM_mb_siconos(benchmark::State& st, bool rest) {
  const Scene s;
  nsts::state<Scene::N> x0;
  if (!phase_start(s, rest, x0)) {
    st.SkipWithError("the nsts run to rest failed");
    return;
  }
  const nsts::vector<Scene::N> mass = s.mass(), force = s.force();
  time_siconos_steps(st, [&] {
    return siconos_body_run<Scene::N>(mass, force, s.contacts(), x0, mb_h, steps_per_run);
  });
}

template <class Scene>
void BM_mb_nsts(benchmark::State& st, bool rest) {
  const Scene s;
  nsts::state<Scene::N> x0;
  if (!phase_start(s, rest, x0)) {
    st.SkipWithError("the nsts run to rest failed");
    return;
  }
  nsts::moreau_jean<typename Scene::model> mj(s.make());
  time_nsts_steps(st, mj, x0, mb_h);
}

template <class Scene>
void BM_mb_check(benchmark::State& st) {
  const Scene s;
  const long rest_from = settle_steps<Scene>(), steps = rest_from + steps_per_run;
  double dq = 0.0, dv = 0.0, rest_dq = 0.0, rest_dv = 0.0;
  for (auto _ : st) {
    nsts::state<Scene::N> x = s.initial();
    siconos_body_run<Scene::N> run(s.mass(), s.force(), s.contacts(), x, mb_h, steps);
    nsts::moreau_jean<typename Scene::model> mj(s.make());
    for (long k = 0; k < steps; ++k) {
      run.step();
      if (!mj.step(x, mb_h).ok()) {
        st.SkipWithError("nsts step failed");
        return;
      }
      for (int i = 0; i < Scene::N; ++i) {
        const double eq = std::abs(run.q(i) - x.q(i)), ev = std::abs(run.v(i) - x.v(i));
        dq = std::max(dq, eq);
        dv = std::max(dv, ev);
        if (k >= rest_from) {
          rest_dq = std::max(rest_dq, eq);
          rest_dv = std::max(rest_dv, ev);
        }
      }
    }
  }
  st.counters["max_dq"] = dq;
  st.counters["max_dv"] = dv;
  st.counters["rest_dq"] = rest_dq;
  st.counters["rest_dv"] = rest_dv;
  if (!(dq <= Scene::max_dq_bound && dv <= Scene::max_dv_bound &&
        rest_dq <= Scene::rest_dq_bound && rest_dv <= Scene::rest_dv_bound)) {
    st.SkipWithError(("trajectories differ: max |dq| = " + std::to_string(dq) +
                      ", max |dv| = " + std::to_string(dv) + ", at rest max |dq| = " +
                      std::to_string(rest_dq) + ", max |dv| = " + std::to_string(rest_dv))
                         .c_str());
  }
}

template <class Scene>
void register_multibody() {
  const std::string name = Scene::name;
  benchmark::RegisterBenchmark(("check/" + name).c_str(), BM_mb_check<Scene>)->Iterations(1);
  for (const bool rest : {false, true}) {
    const std::string phase = rest ? "/rest" : "/start";
    benchmark::RegisterBenchmark(("siconos/" + name + phase).c_str(), BM_mb_siconos<Scene>,
                                 rest);
    benchmark::RegisterBenchmark(("nsts/" + name + phase).c_str(), BM_mb_nsts<Scene>, rest);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const scene& s : scenes()) {
    benchmark::RegisterBenchmark(("check/" + s.name).c_str(), BM_check, s)->Iterations(1);
    benchmark::RegisterBenchmark(("siconos/" + s.name + "/theta=0.5").c_str(), BM_siconos, s);
    benchmark::RegisterBenchmark(("nsts/" + s.name + "/theta=0.5").c_str(), BM_nsts, s);
  }
  register_multibody<column_scene>();
  register_multibody<block_scene>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
