// Must NOT compile: a tableau without `order` is rejected by the RK–Moreau hybrid with one
// static_assert that names the missing member (checked by CTest on the compiler's output).

#include <nsts/nsts.hpp>
#include <nsts/scenes/bouncing_ball.hpp>

struct midpoint_without_order {  // explicit midpoint rule, `order` forgotten
  static constexpr int stages = 2;
  static constexpr bool is_explicit = true;
  static constexpr bool stiffly_accurate = false;
  static constexpr const char* name = "midpoint";
  static constexpr double A[2][2] = {{0.0, 0.0}, {0.5, 0.0}};
  static constexpr double b[2] = {0.0, 1.0};
  static constexpr double c[2] = {0.0, 0.5};
};

int main() {
  const auto ball = nsts::scenes::make_bouncing_ball();
  nsts::half_explicit_rk_moreau<std::decay_t<decltype(ball)>, midpoint_without_order> s(ball);
  auto x = nsts::scenes::bouncing_ball_initial_state();
  return s.step(x, 0.01).ok() ? 0 : 1;
}
