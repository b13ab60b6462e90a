// A consumer of nsts::event_driven when the sundials component was found (NSTS_HAS_SUNDIALS
// comes with nsts::sundials, EXPECT_SUNDIALS from this project's CMakeLists.txt: they must
// agree); otherwise of nsts::nsts alone.
#include <nsts/scenes/bouncing_ball.hpp>
#if defined(NSTS_HAS_SUNDIALS)
#include <nsts/sundials/event_driven.hpp>
#endif

#include <cmath>
#include <cstdio>

#if defined(EXPECT_SUNDIALS) != defined(NSTS_HAS_SUNDIALS)
#error "NSTS_HAS_SUNDIALS must be defined exactly when nsts::sundials is linked"
#endif

int main() {
  const auto model = nsts::scenes::make_bouncing_ball();
  auto x = nsts::scenes::bouncing_ball_initial_state();
#if defined(NSTS_HAS_SUNDIALS)
  nsts::event_driven<nsts::scenes::bouncing_ball_model> stepper(model);
  const nsts::integrate_result r = nsts::integrate_event_driven(stepper, x, 1.5, 0.5);
  // First impact at t = 1 (q = 1 − t²), leaves with speed 1: q(1.5) = 0.5·(1 − 0.5) = 0.25.
  if (!r.ok() || stepper.impact_times().size() != 1 ||
      std::abs(stepper.impact_times()[0] - 1.0) > 1e-6 || std::abs(x.q(0) - 0.25) > 1e-6) {
    std::printf("unexpected event-driven run: %s, q = %.17g\n", nsts::to_string(r.status), x.q(0));
    return 1;
  }
  std::printf("nsts::sundials used: first impact at %.9f\n", stepper.impact_times()[0]);
#else
  std::printf("nsts::nsts used without SUNDIALS: %ld contact(s), q0 = %g\n",
              static_cast<long>(model.contacts()), x.q(0));
#endif
  return 0;
}
