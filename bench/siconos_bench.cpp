// The peer ratio: the bouncing ball and the linear oscillator with Siconos's MoreauJeanOSI
// (θ = 1/2, default activation: predicted y + γhẏ ≤ 0 with γ = 1/2, Lemke on the one-contact
// LCP) and with nsts's moreau_jean (θ = γ = 1/2, closed-form LCP), over the same trajectories as
// step_bench's overhead/* runs: 2048 steps per iteration (the ball over [0, 4] with h = 1/512,
// the oscillator over [0, 8] with h = 1/256). Built only when find_package(siconos) succeeds.
//
// check/<scene>: not a timing — both libraries integrate the trajectory once and the largest
// difference in q and v over it is reported (counters max_dq, max_dv); above 1e-10 the benchmark
// reports an error (so the CTest smoke run fails).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <SiconosKernel.hpp>
#include <nsts/nsts.hpp>
#include <nsts/scenes/bouncing_ball.hpp>
#include <nsts/scenes/linear_oscillator.hpp>

namespace {

namespace sc = nsts::scenes;

constexpr int steps_per_run = 2048;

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
    SP::MoreauJeanOSI osi(new MoreauJeanOSI(0.5));
    SP::TimeDiscretisation td(new TimeDiscretisation(0.0, h));
    SP::OneStepNSProblem lcp(new LCP());
    sim.reset(new TimeStepping(nsds, td, osi, lcp));
  }

  void step() {
    sim->computeOneStep();
    sim->nextStep();
  }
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

void BM_siconos(benchmark::State& st, const scene& s) {
  long steps = 0;
  for (auto _ : st) {
    st.PauseTiming();
    siconos_run run(s.m, s.c, s.k, s.f, s.rho, s.q0, s.v0, s.h);
    st.ResumeTiming();
    for (int i = 0; i < steps_per_run; ++i) run.step();
    steps += steps_per_run;
    benchmark::DoNotOptimize(run.q());
  }
  st.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_nsts(benchmark::State& st, const scene& s) {
  with_nsts(s, [&](auto mj) {
    long steps = 0;
    const nsts::state<1> x0{0.0, nsts::vector<1>(s.q0), nsts::vector<1>(s.v0)};
    for (auto _ : st) {
      nsts::state<1> x = x0;
      benchmark::DoNotOptimize(x.q.data());
      for (int i = 0; i < steps_per_run; ++i) {
        if (!mj.step(x, s.h).ok()) {
          st.SkipWithError("nsts step failed");
          return;
        }
      }
      steps += steps_per_run;
      benchmark::DoNotOptimize(x.q.data());
      benchmark::ClobberMemory();
    }
    st.counters["time_per_step"] = benchmark::Counter(
        static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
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

}  // namespace

int main(int argc, char** argv) {
  for (const scene& s : scenes()) {
    benchmark::RegisterBenchmark(("check/" + s.name).c_str(), BM_check, s)->Iterations(1);
    benchmark::RegisterBenchmark(("siconos/" + s.name + "/theta=0.5").c_str(), BM_siconos, s);
    benchmark::RegisterBenchmark(("nsts/" + s.name + "/theta=0.5").c_str(), BM_nsts, s);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
