// Must NOT compile: half_explicit_rk_moreau with an implicit tableau is rejected with one
// static_assert saying why (checked by CTest on the compiler's output).

#include <nsts/nsts.hpp>
#include <nsts/scenes/bouncing_ball.hpp>

int main() {
  const auto ball = nsts::scenes::make_bouncing_ball();
  nsts::half_explicit_rk_moreau<std::decay_t<decltype(ball)>, nsts::radau_iia_5> s(ball);
  auto x = nsts::scenes::bouncing_ball_initial_state();
  return s.step(x, 0.01).ok() ? 0 : 1;
}
