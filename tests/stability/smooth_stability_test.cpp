// Stability atlas, smooth phases (docs/stability.md): where the θ-method, the γ-prediction, the
// half-explicit RK–Moreau hybrids and the hybrids' window constant C stop being stable or right,
// each boundary predicted by a formula computed here independently of the library (growth
// factors of the linear maps, the tableaux's stability functions from their own coefficients,
// the forecast condition of the prediction, the closing rule's tolerances) and checked against
// the steppers.
//
// One model type serves every 1-DOF run: the scenes' linear oscillator (m v̇ + c v + k q = f + λ,
// g = q + w ≥ 0), with k = 0 the bouncing ball, with a load f = k·q_eq the oscillator far from its
// wall, with the wall offset w = 1e300 an oscillator that never meets it; so each stepper type is
// instantiated once (compile time). The last test adds one hybrid on the 5-ball column (about
// 9 s of the file's compile time). Helpers live in `namespace smooth_stability` (this file is
// compiled in one unity batch with nonsmooth_stability_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <iostream>
#include <limits>
#include <nsts/nsts.hpp>
#include <nsts/scenes/ball_column.hpp>
#include <utility>
#include <vector>

namespace smooth_stability {

namespace sc = nsts::scenes;
using model = sc::linear_oscillator_model;
using state = nsts::state<1>;
using cplx = std::complex<double>;

/// The oscillator m = 1, stiffness k, damping c, load f, restitution ρ, wall at q = −wall.
inline model oscillator(double k, double c, double f, double rho, double wall = 0.0) {
  return model(nsts::constant_inertia<1>(1.0),
               nsts::make_linear_force<1>(nsts::vector<1>(f), nsts::matrix<1, 1>(c),
                                          nsts::matrix<1, 1>(k)),
               nsts::linear_constraints<1, 1>(nsts::matrix<1, 1>(1.0), nsts::vector<1>(wall)),
               nsts::newton_impact_law<1>(nsts::vector<1>(rho)));
}

inline state at(double q, double v) { return state{0.0, nsts::vector<1>(q), nsts::vector<1>(v)}; }

/// Energy about the equilibrium q_eq = f/k: ½v² + ½k(q − q_eq)².
inline double energy(const state& x, double k, double q_eq) {
  const double d = x.q(0) - q_eq;
  return 0.5 * x.v(0) * x.v(0) + 0.5 * k * d * d;
}

// ---- θ-method -----------------------------------------------------------------------------

/// The θ-method's amplification factor R(z) = (1 + (1−θ)z)/(1 − θz).
inline cplx theta_R(double theta, cplx z) { return (1.0 + (1.0 - theta) * z) / (1.0 - theta * z); }

/// |R(iy)|² = (1 + (1−θ)²y²)/(1 + θ²y²): the energy factor per step on an undamped oscillator.
inline double theta_growth(double theta, double y) {
  return (1.0 + (1.0 - theta) * (1.0 - theta) * y * y) / (1.0 + theta * theta * y * y);
}

/// Eigenvalue λ = −c/2 + i√(k − c²/4) of the underdamped oscillator (m = 1).
inline cplx damped_eigenvalue(double k, double c) {
  return {-0.5 * c, std::sqrt(k - 0.25 * c * c)};
}

/// θ < ½: |R(hλ)| ≤ 1 for the underdamped eigenvalues exactly when c ≥ (1 − 2θ)hk (the
/// stability region of the θ-method is the disc |z + 1/(1−2θ)| ≤ 1/(1−2θ), and |hλ|² = h²k,
/// Re hλ = −hc/2).
inline double theta_critical_damping(double theta, double h, double k) {
  return (1.0 - 2.0 * theta) * h * k;
}

// ---- Runge–Kutta stability functions ----------------------------------------------------------

/// R(z) = 1 + z bᵀ(I − zA)⁻¹𝟙 from the tableau's own coefficients (Gaussian elimination with
/// partial pivoting, complex arithmetic).
template <class T>
cplx rk_R(cplx z) {
  constexpr std::size_t s = static_cast<std::size_t>(T::stages);
  cplx M[s][s];
  cplx k[s];
  for (std::size_t i = 0; i < s; ++i) {
    for (std::size_t j = 0; j < s; ++j) M[i][j] = (i == j ? 1.0 : 0.0) - z * T::A[i][j];
    k[i] = 1.0;
  }
  for (std::size_t c = 0; c < s; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < s; ++r)
      if (std::abs(M[r][c]) > std::abs(M[p][c])) p = r;
    for (std::size_t j = 0; j < s; ++j) std::swap(M[c][j], M[p][j]);
    std::swap(k[c], k[p]);
    for (std::size_t r = c + 1; r < s; ++r) {
      const cplx l = M[r][c] / M[c][c];
      for (std::size_t j = c; j < s; ++j) M[r][j] -= l * M[c][j];
      k[r] -= l * k[c];
    }
  }
  for (std::size_t i = s; i-- > 0;) {
    for (std::size_t j = i + 1; j < s; ++j) k[i] -= M[i][j] * k[j];
    k[i] /= M[i][i];
  }
  cplx sum = 0.0;
  for (std::size_t i = 0; i < s; ++i) sum += T::b[i] * k[i];
  return 1.0 + z * sum;
}

template <class T>
double rk_growth(double y) {
  return std::norm(rk_R<T>(cplx(0.0, y)));
}

/// The end of the stability interval on the imaginary axis: the first y > 0 with |R(iy)| > 1,
/// scanned in steps of 1e-3 from y = 0.1, then bisected to 1e-14 relative; 0 when |R(iy)| > 1
/// already at y = 0.1 (no interval), +∞ when none below y_max. (The scan starts at 0.1 because
/// |R(iy)|² − 1 = O(y^{2(p+1)}) is below round-off for small y: −5.5e-10 at y = 0.1 for
/// Dormand–Prince 5, whose sign is then decided, −4.4e-16 at y = 0.01, which is noise.)
template <class R>
double imaginary_limit(const R& growth, double y_max = 50.0) {
  double lo = 0.1;
  if (growth(lo) > 1.0) return 0.0;
  double hi = lo;
  while (growth(hi) <= 1.0) {
    lo = hi;
    hi += 1e-3;
    if (hi > y_max) return std::numeric_limits<double>::infinity();
  }
  while (hi - lo > 1e-14 * hi) {
    const double mid = 0.5 * (lo + hi);
    (growth(mid) <= 1.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Dormand–Prince 5's stability polynomial, written out: the Taylor polynomial of e^z to
/// degree 5 plus z⁶/600 (an independent check of rk_R on its seven stages).
inline double dopri5_polynomial_growth(double y) {
  const cplx z(0.0, y);
  cplx term = 1.0, sum = 1.0;
  for (int j = 1; j <= 5; ++j) {
    term *= z / static_cast<double>(j);
    sum += term;
  }
  sum += std::pow(z, 6) / 600.0;
  return std::norm(sum);
}

/// Per-step energy ratios of a stepper on the oscillator of stiffness k about q_eq, from x, for
/// at most `steps` steps, stopping once the energy leaves [lo, hi]·E₀ (below lo the ratios are
/// round-off: the state's rounding error is ε·q_eq); only steps without an event (no trial step
/// rejected, no critical window, no LCP, no closed contact) are kept.
struct growth_record {
  std::vector<double> ratios;  // E_{n+1}/E_n on the event-free steps
  int steps = 0;               // steps taken
  int event_steps = 0;         // steps with an event (not in ratios)
  double max_energy_ratio = 0; // max_n E_n/E_0
  nsts::step_status status = nsts::step_status::success;
};

template <class Stepper>
growth_record record_growth(Stepper& st, state x, double h, double k, double q_eq, int steps,
                            double lo, double hi) {
  growth_record g;
  const double e0 = energy(x, k, q_eq);
  double e = e0;
  for (int n = 0; n < steps; ++n) {
    const auto r = st.step(x, h);
    if (!r.ok()) {
      g.status = r.status;
      break;
    }
    ++g.steps;
    const double e1 = energy(x, k, q_eq);
    g.max_energy_ratio = std::max(g.max_energy_ratio, e1 / e0);
    const bool event = r.work.rejected_steps > 0 || r.work.critical_windows > 0 ||
                       r.active_contacts > 0 || r.work.lcp_solves > 0;
    if (event) {
      ++g.event_steps;
    } else {
      g.ratios.push_back(e1 / e);
    }
    e = e1;
    if (e < lo * e0 || e > hi * e0) break;
  }
  return g;
}

}  // namespace smooth_stability

// =============================================================================================
// 1. The θ-method in free flight.
// =============================================================================================

// The one-step map of moreau_jean on m v̇ + c v + k q = f is the θ-method on y' = Ay (q_{k+1} =
// q_k + h v_{k+θ}, the force at x_{k+θ}: moreau_jean.hpp), so its eigenvalues are R(hλ) for the
// eigenvalues λ of A, with R(z) = (1 + (1−θ)z)/(1 − θz). For c = 0 the map is a scaled
// rotation in the energy coordinates (√k(q − q_eq), v), so the energy is multiplied by exactly
// |R(ihω)|² at every step. Measured to round-off for θ = 0, ¼, ½, ¾, 1 and hω = 0.1 … 4, with the
// equilibrium q_eq = 1e3 above the wall, released one unit above it, and the run stopped when
// the energy leaves [1e-4, 1e4]·E₀ (an amplitude of 100 at most: no contact is ever predicted).
TEST(SmoothStabilityTheta, FreeFlightEnergyFactorPerStepIsTheAmplificationFactor) {
  using namespace smooth_stability;
  const double k = 1e4, omega = 100.0, q_eq = 1e3;
  for (double theta : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (double y : {0.1, 0.5, 1.0, 2.0, 4.0}) {
      const double h = y / omega;
      nsts::moreau_jean<model> mj(oscillator(k, 0.0, k * q_eq, 0.5), {theta, 0.5});
      const auto g = record_growth(mj, at(q_eq + 1.0, 0.0), h, k, q_eq, 40, 1e-4, 1e4);
      // (EXPECT, not ASSERT: a failure at one point must not hide the others)
      EXPECT_EQ(g.status, nsts::step_status::success);
      EXPECT_EQ(g.event_steps, 0) << "the wall is never predicted";
      EXPECT_GE(g.ratios.size(), 4u) << "theta = " << theta << ", h omega = " << y;
      const double expected = theta_growth(theta, y);
      for (double r : g.ratios) {
        EXPECT_NEAR(r / expected, 1.0, 1e-9) << "theta = " << theta << ", h omega = " << y;
      }
      if (theta < 0.5) {
        EXPECT_GT(expected, 1.0);
      } else if (theta == 0.5) {
        EXPECT_EQ(expected, 1.0);
      } else {
        EXPECT_LT(expected, 1.0);
      }
    }
  }
}

// With damping c and θ < ½ the θ-method is stable exactly when c ≥ c* = (1 − 2θ)hk (m = 1,
// underdamped). Two checks on each side (c = 0.8c* and 1.25c*) for θ = 0, ¼ and hω = ½, 1:
// the eigenvalues of the step's linear map (recovered from two steps from the basis states)
// have modulus |R(hλ)| to round-off, and over n steps, n chosen so that the predicted factor is
// 1e±8, the energy grows above 1e4 E₀ (c < c*) or falls below 1e-4 E₀ (c > c*), its logarithm
// within 15% of n·log|R(hλ)|² (the energy norm is not the map's eigen-norm when c > 0: the
// difference is bounded, and is below 10% of 18.4 here).
TEST(SmoothStabilityTheta, DampingBoundaryForThetaBelowHalf) {
  using namespace smooth_stability;
  const double k = 1e4, omega = 100.0;
  for (double theta : {0.0, 0.25}) {
    for (double y : {0.5, 1.0}) {
      const double h = y / omega;
      const double c_star = theta_critical_damping(theta, h, k);
      for (double factor : {0.8, 1.25}) {
        SCOPED_TRACE(::testing::Message() << "theta = " << theta << ", h omega = " << y
                                          << ", c = " << factor << " c*");
        const double c = factor * c_star;
        const double R = std::abs(theta_R(theta, h * damped_eigenvalue(k, c)));
        EXPECT_EQ(R > 1.0, factor < 1.0) << "|R(h lambda)| = " << R;
        const auto osc = oscillator(k, c, 0.0, 0.5, 1e300);  // (the wall 1e300 below q = 0)
        // The map Φ on (q, v): its columns are the steps from (1, 0) and (0, 1).
        double phi[2][2];
        for (int j = 0; j < 2; ++j) {
          nsts::moreau_jean<model> mj(osc, {theta, 0.5});
          auto x = at(j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0);
          ASSERT_TRUE(mj.step(x, h).ok());
          phi[0][j] = x.q(0);
          phi[1][j] = x.v(0);
        }
        const double tr = phi[0][0] + phi[1][1];
        const double det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
        EXPECT_LT(tr * tr, 4.0 * det) << "a complex pair, as for the exact flow";
        EXPECT_NEAR(std::sqrt(std::abs(det)) / R, 1.0, 1e-9)
            << "eigenvalue modulus of the step's map";
        // The long run.
        const double log_factor = 2.0 * std::log(R);
        const int n = static_cast<int>(std::ceil(std::log(1e8) / std::abs(log_factor)));
        nsts::moreau_jean<model> mj(osc, {theta, 0.5});
        auto x = at(1.0, 0.0);
        const double e0 = energy(x, k, 0.0);
        const auto res = mj.step_n(x, h, n);
        ASSERT_TRUE(res.ok());
        ASSERT_EQ(res.steps, n);
        EXPECT_EQ(res.work.lcp_solves, 0);
        const double log_ratio = std::log(energy(x, k, 0.0) / e0);
        EXPECT_NEAR(log_ratio / (n * log_factor), 1.0, 0.15) << "n = " << n;
        std::cout << "  theta = " << theta << ", h omega = " << y << ", c = " << factor
                  << " c*: |R|^2 = " << R * R << ", ln(E_n/E_0)/(n ln|R|^2) = "
                  << log_ratio / (n * log_factor) << " (n = " << n << ")\n";
        if (factor < 1.0) {
          EXPECT_GT(log_ratio, std::log(1e4));
        } else {
          EXPECT_LT(log_ratio, std::log(1e-4));
        }
      }
    }
  }
}

// θ = 0 at hω = 10: the energy grows by 1 + (hω)² = 101 per step until the state overflows. The
// stepper reports non_finite (not lcp_failed), the state left at the last finite step — on the
// scenes' oscillator, whose growing swing meets the wall at every other step (the overflow
// shows in the LCP's data), on one whose wall is 1e300 away (no LCP until the very end), and
// through step_n. Predicted step count: the velocity amplitude A_n = A₀·101^{n/2} (A₀ = ω·q₀ =
// 100) reaches DBL_MAX/hω (the largest term of the free velocity is D q, |D q| ≈ hω·A_n) at
// n* = 2·ln(DBL_MAX/(hω·A₀))/ln 101 ≈ 303; measured within 3% of it.
TEST(SmoothStabilityTheta, OverflowAtThetaZeroIsReportedAsNonFinite) {
  using namespace smooth_stability;
  const double k = 1e4, h = 0.1, y = 10.0;
  const double n_star =
      2.0 * std::log(std::numeric_limits<double>::max() / (y * 100.0)) / std::log(1.0 + y * y);
  for (double wall : {0.0, 1e300}) {
    SCOPED_TRACE(::testing::Message() << "wall offset " << wall);
    nsts::moreau_jean<model> mj(oscillator(k, 0.0, 0.0, 0.5, wall), {0.0, 0.5});
    auto x = at(1.0, 0.0);
    nsts::step_result r;
    int n = 0;
    state last = x;
    for (; n < 2000; ++n) {
      last = x;
      r = mj.step(x, h);
      if (!r.ok()) break;
    }
    EXPECT_EQ(r.status, nsts::step_status::non_finite) << nsts::to_string(r.status);
    EXPECT_TRUE(std::isfinite(x.q(0)) && std::isfinite(x.v(0)));
    EXPECT_EQ(x.q(0), last.q(0));
    EXPECT_EQ(x.v(0), last.v(0));
    EXPECT_EQ(x.t, last.t);
    EXPECT_NEAR(n / n_star, 1.0, 0.03) << "steps before the overflow: " << n;
    std::cout << "  theta = 0, h omega = 10, wall offset " << wall << ": "
              << nsts::to_string(r.status)
              << " after " << n << " steps (predicted " << n_star << ")\n";
    // step_n stops at the same step with the same status.
    nsts::moreau_jean<model> mj2(oscillator(k, 0.0, 0.0, 0.5, wall), {0.0, 0.5});
    auto x2 = at(1.0, 0.0);
    const auto res = mj2.step_n(x2, h, 2000);
    EXPECT_EQ(res.status, nsts::step_status::non_finite) << nsts::to_string(res.status);
    EXPECT_EQ(res.steps, n);
    EXPECT_EQ(x2.q(0), x.q(0));
  }
}

// =============================================================================================
// 2. The γ-prediction.
// =============================================================================================

// Section 3 of the paper: one step from the exact state of the ball at t_k = t* − σh (impact at
// t* inside the step, σ ∈ (0, 1) the fraction of the step before it). The prediction
// ḡ = q_k + hγv_k with q_k = σh|v_k| − ½|f|(σh)² (the paper's q_k = −σv_kh − ½f(σh)²) is ≤ 0,
// and the impact forecast, exactly when
//
//     γ ≥ γ*(σ) = σ + |f|σ²h/(2|v_k|)   (≈ σ: γ looks ahead a fraction γ of the step),
//
// so γ = 0 never forecasts it, γ = ½ for σ below about ½, γ = 1 for all σ but the last O(h).
// Below γ* the step is free and e_v = −(1+ρ)(v_k + hfσ) = O(1); above it P > 0 and
// e_v = hf(1 − σ − ρσ) = O(h), whatever γ. Checked on a grid γ = j/64 for σ = 0.2, 0.45, 0.7,
// 0.95 (the single-γ values are in tests/integrators/impact_forecast_test.cpp).
TEST(SmoothStabilityGamma, ForecastSwitchesAtGammaStar) {
  using namespace smooth_stability;
  const double f = -2.0, rho = 0.5, h = 1.0 / 64;
  const sc::bouncing_ball_exact exact(sc::bouncing_ball_parameters{}, 2.0);  // impact at t* = 1
  const auto ball = oscillator(0.0, 0.0, f, rho);  // k = 0: the ball
  for (double sigma : {0.2, 0.45, 0.7, 0.95}) {
    const double tk = 1.0 - sigma * h;
    const double vk = exact.v_plus(tk);
    const double gamma_star = sigma + std::abs(f) * sigma * sigma * h / (2.0 * std::abs(vk));
    int forecast = 0;
    for (int j = 0; j <= 64; ++j) {
      const double gamma = j / 64.0;
      if (std::abs(gamma - gamma_star) < 1e-9) continue;
      SCOPED_TRACE(::testing::Message() << "sigma = " << sigma << ", gamma = " << gamma);
      nsts::moreau_jean<model> mj(ball, {0.5, gamma});
      state x{tk, nsts::vector<1>(exact.q(tk)), nsts::vector<1>(vk)};
      ASSERT_TRUE(mj.step(x, h).ok());
      const double ev = exact.v_plus(tk + h) - x.v(0);
      if (gamma > gamma_star) {
        ++forecast;
        EXPECT_GT(mj.impulse()(0), 0.0);
        EXPECT_NEAR(ev, h * f * (1 - sigma - rho * sigma), 1e-12);
      } else {
        EXPECT_EQ(mj.impulse()(0), 0.0);
        EXPECT_NEAR(ev, -(1 + rho) * (vk + h * f * sigma), 1e-12);
        EXPECT_GT(std::abs(ev), 2.8);
      }
    }
    // The forecast set is the grid points above γ*, which lies within O(h) of σ.
    EXPECT_EQ(forecast, 64 - static_cast<int>(std::floor(gamma_star * 64)));
    EXPECT_NEAR(gamma_star, sigma, sigma * sigma * h);
  }
}

// =============================================================================================
// 3. Half-explicit hybrids on stiff springs (and the implicit tableaux beside them).
// =============================================================================================

// The stability function of each tableau from its coefficients, on the imaginary axis, against
// closed forms: explicit Euler |R(iy)|² = 1 + y² and Heun 1 + y⁴/4 (> 1 for every y > 0: no
// interval), Kutta 3 stable up to √3, RK4 up to 2√2, Dormand–Prince 5 only up to y_DP = 0.9972
// (the bisection of |R(iy)| = 1, the same from the polynomial Σ_{j≤5} z^j/j! + z⁶/600: its
// |R(iy)|² = 1 − y⁶/1800 + O(y⁸) dips below 1 near 0 and exceeds it from 0.9972 on; 3.3066 is
// its limit on the negative real axis, not the imaginary one); Radau IIA
// |R(iy)| < 1 and Lobatto IIIA |R(iy)| = 1 for every y > 0 (A-stable, Lobatto IIIA's R the
// diagonal Padé approximant of e^z). Radau IIA 3: R(z) = (1 + z/3)/(1 − 2z/3 + z²/6).
TEST(SmoothStabilityExplicit, StabilityFunctionsOnTheImaginaryAxis) {
  using namespace smooth_stability;
  for (double y : {0.01, 0.3, 1.0, 2.0, 5.0}) {
    EXPECT_NEAR(rk_growth<nsts::explicit_euler>(y), 1 + y * y, 1e-13 * (1 + y * y));
    EXPECT_NEAR(rk_growth<nsts::heun>(y), 1 + std::pow(y, 4) / 4, 1e-13 * (1 + std::pow(y, 4)));
    const cplx z(0.0, y);
    const cplx radau3 = (1.0 + z / 3.0) / (1.0 - 2.0 * z / 3.0 + z * z / 6.0);
    EXPECT_LT(std::abs(rk_R<nsts::radau_iia_3>(z) - radau3), 1e-14);
    EXPECT_LT(rk_growth<nsts::radau_iia_3>(y), 1.0);
    EXPECT_LT(rk_growth<nsts::radau_iia_5>(y), 1.0);
    EXPECT_NEAR(rk_growth<nsts::lobatto_iiia_2>(y), 1.0, 1e-14);
    EXPECT_NEAR(rk_growth<nsts::lobatto_iiia_4>(y), 1.0, 1e-14);
    EXPECT_NEAR(rk_growth<nsts::lobatto_iiia_6>(y), 1.0, 1e-13);
  }
  EXPECT_EQ(imaginary_limit(rk_growth<nsts::explicit_euler>), 0.0);
  EXPECT_EQ(imaginary_limit(rk_growth<nsts::heun>), 0.0);
  EXPECT_NEAR(imaginary_limit(rk_growth<nsts::kutta3>), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(imaginary_limit(rk_growth<nsts::classical_rk4>), 2.0 * std::sqrt(2.0), 1e-12);
  const double y_dp = imaginary_limit(rk_growth<nsts::dormand_prince_5>);
  EXPECT_NEAR(y_dp, imaginary_limit(dopri5_polynomial_growth), 1e-9);
  EXPECT_NEAR(y_dp, 0.9972, 1e-4);
  std::cout << "  imaginary-axis limits: kutta3 " << imaginary_limit(rk_growth<nsts::kutta3>)
            << ", rk4 " << imaginary_limit(rk_growth<nsts::classical_rk4>) << ", dopri5 " << y_dp
            << "\n";
  EXPECT_GT(rk_growth<nsts::dormand_prince_5>(3.0), 2.0);  // and never below 1 again up to 50
  EXPECT_EQ(imaginary_limit([](double y) { return rk_growth<nsts::dormand_prince_5>(y + 1.0); }),
            0.0);
  EXPECT_EQ(imaginary_limit(rk_growth<nsts::radau_iia_5>), std::numeric_limits<double>::infinity());
}

namespace smooth_stability {

/// The explicit tableaux's imaginary-axis limits and, on each side, the hω of the tests: ½ and
/// 1 for Euler and Heun (no interval), 0.9 and 1.1 times the limit for the others.
template <class T>
std::vector<double> sides() {
  const double L = imaginary_limit(rk_growth<T>);
  if (L == 0.0) return {0.5, 1.0};
  return {0.9 * L, 1.1 * L};
}

/// Free flight of the stiff oscillator (k = 1e4, ω = 100, equilibrium q_eq = 1e3, released one
/// unit above it; the run stops when the energy leaves [1e-4, 1e4]·E₀): every step event-free
/// and its energy factor |R(ihω)|² to round-off.
template <class T>
void check_free_flight_growth() {
  const double k = 1e4, omega = 100.0, q_eq = 1e3;
  for (double y : sides<T>()) {
    SCOPED_TRACE(::testing::Message() << T::name << ", h omega = " << y);
    nsts::half_explicit_rk_moreau<model, T> st(oscillator(k, 0.0, k * q_eq, 1.0));
    const auto g = record_growth(st, at(q_eq + 1.0, 0.0), y / omega, k, q_eq, 40, 1e-4, 1e4);
    EXPECT_EQ(g.status, nsts::step_status::success);
    EXPECT_EQ(g.event_steps, 0);
    EXPECT_GE(g.ratios.size(), 5u);
    const double expected = rk_growth<T>(y);
    for (double r : g.ratios) EXPECT_NEAR(r / expected, 1.0, 1e-9);
  }
}

/// The impacting stiff oscillator (k = 1e4, equilibrium q_eq = 0.01 above the wall, released
/// at q₀ = 1: it meets the wall at every swing while E > E_wall = ½k q_eq² = 1e-4·E₀; ρ = 1, so
/// the exact energy is E₀ for ever): the event-free steps multiply the energy by |R(ihω)|² as in
/// flight. Below the limit the energy never rises above E₀ (the steps with an event are RK
/// steps shorter than h, inside the interval, and θ = ½ windows that conserve it); above the
/// limit it rises above E₀ (measured over 400 steps: Kutta 3 to 1127·E₀, RK4 to 3.6·E₀,
/// Dormand–Prince 5 to 1.045·E₀), and the run still succeeds: no status tells a wrong solution.
template <class T>
void check_impacting_growth() {
  const double k = 1e4, omega = 100.0, q_eq = 0.01;
  for (double y : sides<T>()) {
    SCOPED_TRACE(::testing::Message() << T::name << ", h omega = " << y);
    nsts::half_explicit_rk_moreau<model, T> st(oscillator(k, 0.0, k * q_eq, 1.0));
    const auto g = record_growth(st, at(1.0, 0.0), y / omega, k, q_eq, 400, 1e-8, 1e300);
    EXPECT_EQ(g.status, nsts::step_status::success);
    EXPECT_GE(g.event_steps, 5);
    EXPECT_GE(g.ratios.size(), 1u);
    const double expected = rk_growth<T>(y);
    for (double r : g.ratios) EXPECT_NEAR(r / expected, 1.0, 1e-9);
    std::cout << "  impacting, " << T::name << " at h omega = " << y << ": |R|^2 = " << expected
              << ", " << g.event_steps << " steps with an event, " << g.ratios.size()
              << " without, max E/E0 = " << g.max_energy_ratio << "\n";
    if (expected < 1.0) {
      EXPECT_LE(g.max_energy_ratio, 1.0 + 1e-9);
    } else {
      EXPECT_GT(g.max_energy_ratio, 1.01);
    }
  }
}

}  // namespace smooth_stability

TEST(SmoothStabilityExplicit, FreeFlightGrowthPerStepOnBothSidesOfTheLimit) {
  using namespace smooth_stability;
  check_free_flight_growth<nsts::explicit_euler>();
  check_free_flight_growth<nsts::heun>();
  check_free_flight_growth<nsts::kutta3>();
  check_free_flight_growth<nsts::classical_rk4>();
  check_free_flight_growth<nsts::dormand_prince_5>();
}

TEST(SmoothStabilityExplicit, ImpactingStiffOscillatorGrowsAsInFlightBetweenImpacts) {
  using namespace smooth_stability;
  check_impacting_growth<nsts::kutta3>();
  check_impacting_growth<nsts::classical_rk4>();
  check_impacting_growth<nsts::dormand_prince_5>();
}

namespace smooth_stability {

/// hω = 5, beyond every explicit limit (RK4's 2√2 the largest), on the stiff oscillator whose
/// wall is 1e300 away: the explicit tableau's energy grows by |R(5i)|² per step until the state
/// overflows; the step reports non_finite, the state left at the last finite step.
template <class T>
void check_explicit_overflow() {
  SCOPED_TRACE(T::name);
  const double k = 1e4, h = 0.05;
  nsts::half_explicit_rk_moreau<model, T> st(oscillator(k, 0.0, 0.0, 1.0, 1e300));
  auto x = at(1.0, 0.0);
  state last = x;
  nsts::step_result r;
  int n = 0;
  for (; n < 5000; ++n) {
    last = x;
    r = st.step(x, h);
    if (!r.ok()) break;
  }
  EXPECT_EQ(r.status, nsts::step_status::non_finite) << nsts::to_string(r.status) << " after "
                                                     << n << " steps";
  EXPECT_EQ(x.q(0), last.q(0));
  EXPECT_EQ(x.v(0), last.v(0));
  // The energy reaches ~1e616 (q or v at DBL_MAX) after about 616·ln 10/ln|R(5i)|² steps.
  const double n_star = 616.0 * std::log(10.0) / std::log(rk_growth<T>(5.0));
  EXPECT_NEAR(n / n_star, 1.0, 0.1) << n << " steps, predicted " << n_star;
  std::cout << "  " << T::name << " at h omega = 5: " << nsts::to_string(r.status) << " after " << n
            << " steps (predicted " << n_star << ")\n";
}

/// The same oscillator for an implicit tableau: 2000 steps succeed, the energy factor per step
/// is |R(5i)|² (1 for Lobatto IIIA, below 1 for Radau IIA).
template <class T>
void check_implicit_at_5() {
  SCOPED_TRACE(T::name);
  const double k = 1e4, h = 0.05;
  nsts::rk_moreau<model, T> st(oscillator(k, 0.0, 0.0, 1.0, 1e300));
  const auto g = record_growth(st, at(1.0, 0.0), h, k, 0.0, 2000, 0.0, 1e300);
  EXPECT_EQ(g.status, nsts::step_status::success) << nsts::to_string(g.status);
  EXPECT_EQ(g.steps, 2000);
  EXPECT_EQ(g.event_steps, 0);
  EXPECT_LE(g.max_energy_ratio, 1.0 + 1e-9);
  const double expected = rk_growth<T>(5.0);
  std::cout << "  " << T::name << " at h omega = 5: " << nsts::to_string(g.status) << " over "
            << g.steps << " steps, |R(5i)|^2 = " << expected << "\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(g.ratios.size(), 20); ++i) {
    EXPECT_NEAR(g.ratios[i] / expected, 1.0, 1e-9) << "step " << i;
  }
}

}  // namespace smooth_stability

TEST(SmoothStabilityExplicit, AtHOmegaFiveExplicitTableauxOverflowImplicitOnesKeepWorking) {
  using namespace smooth_stability;
  check_explicit_overflow<nsts::explicit_euler>();
  check_explicit_overflow<nsts::heun>();
  check_explicit_overflow<nsts::kutta3>();
  check_explicit_overflow<nsts::classical_rk4>();
  check_explicit_overflow<nsts::dormand_prince_5>();
  check_implicit_at_5<nsts::radau_iia_3>();
  check_implicit_at_5<nsts::radau_iia_5>();
  check_implicit_at_5<nsts::lobatto_iiia_2>();
  check_implicit_at_5<nsts::lobatto_iiia_4>();
  check_implicit_at_5<nsts::lobatto_iiia_6>();
}

// =============================================================================================
// 4. The hybrid's window constant C.
// =============================================================================================

namespace smooth_stability {

/// The ball (f = −2, ρ = ½, q₀ = 1; the oscillator with k = 0) by Radau IIA 5's hybrid at h with
/// window constant C over [0, 5]: L1 error of q and the critical windows.
struct ball_run {
  double err_q_L1;
  long windows;
  nsts::step_status status;
};

inline ball_run run_ball(double C, double h) {
  nsts::rk_moreau_parameters p;
  p.C = C;
  nsts::rk_moreau<model, nsts::radau_iia_5> st(oscillator(0.0, 0.0, -2.0, 0.5), p);
  auto x = at(1.0, 0.0);
  nsts::trajectory<1> traj;
  const auto res = nsts::integrate_const(st, x, 5.0, h, traj);
  const sc::bouncing_ball_exact exact(sc::bouncing_ball_parameters{}, 5.0);
  const auto e = nsts::measure_errors(traj.times(), traj.q(), traj.v(), exact, h / 8);
  return {e.q_L1, res.work.critical_windows, res.status};
}

/// Windows predicted for the ball's accumulation: the n-th window sends the ball off at
/// U_n = 2^{1−n} (landing at 2^{2−n}, ρ = ½), and the contact closes at the first window with
/// U_n ≤ ε_U = max(κ_U·w·|f|, √(2|f|δ_q)), w = max(C h⁶, 100ε·t), δ_q = 64ε: n = ⌈1 + log₂(1/ε_U)⌉.
inline double predicted_windows(double C, double h) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double w = std::max(C * std::pow(h, 6), 100.0 * eps * 3.0);
  const double eps_u = std::max(10.0 * w * 2.0, std::sqrt(2.0 * 2.0 * 64.0 * eps));
  return std::ceil(1.0 + std::log2(1.0 / eps_u));
}

}  // namespace smooth_stability

// Too small a C: the window falls to its floor 100ε·max(1, |t|), and the accumulation still
// ends, after ⌈1 + log₂(1/ε_U)⌉ windows, ε_U bounded below by √(2|f|δ_q) (the rebound that
// cannot rise above the gap's round-off): C = 1e-30 takes 23 windows where C = 1 takes 21 and
// C = 1e3 11 (each within 1 of the prediction), succeeds (no stall, no work_limit_exceeded) and
// is exact to round-off. Below the boundary the error is the windows': ∝ C (C = 1 → 1e3: ×1000
// predicted, within a factor 3).
TEST(SmoothStabilityWindow, SmallWindowConstantEndsTheAccumulationWithoutStalling) {
  using namespace smooth_stability;
  const double h = 1.0 / 16;
  std::vector<ball_run> runs;
  for (double C : {1e-30, 1.0, 1e3}) {
    SCOPED_TRACE(::testing::Message() << "C = " << C);
    const auto r = run_ball(C, h);
    EXPECT_EQ(r.status, nsts::step_status::success) << nsts::to_string(r.status);
    EXPECT_NEAR(static_cast<double>(r.windows), predicted_windows(C, h), 1.0);
    std::cout << "  C = " << C << ": " << r.windows << " windows (predicted "
              << predicted_windows(C, h) << "), L1 error of q " << r.err_q_L1 << "\n";
    runs.push_back(r);
  }
  EXPECT_LT(runs[0].err_q_L1, 1e-13);
  EXPECT_NEAR(std::log10(runs[2].err_q_L1 / runs[1].err_q_L1), 3.0, std::log10(3.0));
}

// Too large a C: once C hᵖ⁺¹ ≥ h (C ≥ h⁻ᵖ; p = 5) a window is the whole step, the step with an
// event is one Moreau step, and the error is Moreau–Jean's, O(h). The fitted order over
// h = 2⁻³ … 2⁻⁶ is ≥ 5 at C = 1 (the flights are exact parabolas, so the windows' O(hᵖ⁺¹)
// error shows: p + 1); over h = 2⁻⁵ … 2⁻⁸ it is 1 ± 0.15 at C = 1e20. The closing rule's
// tolerances grow with the window too: a rebound slower than about κ_U·h·s is taken for rest
// (at h ≥ 1/16 the ball's first rebound, speed 1: error 0.19, one window).
TEST(SmoothStabilityWindow, WindowAsLongAsTheStepDropsTheOrderToMoreaus) {
  using namespace smooth_stability;
  std::vector<double> hs_small, e_small, hs_huge, e_huge;
  for (int j = 3; j <= 8; ++j) {
    const double h = std::ldexp(1.0, -j);
    const auto a = run_ball(1.0, h), b = run_ball(1e20, h);
    ASSERT_EQ(a.status, nsts::step_status::success);
    ASSERT_EQ(b.status, nsts::step_status::success);
    EXPECT_GT(b.err_q_L1, 1e5 * a.err_q_L1) << "h = " << h;
    if (j <= 6) {  // (below, C = 1 is at round-off)
      hs_small.push_back(h);
      e_small.push_back(a.err_q_L1);
    }
    if (j >= 5) {  // (above, C = 1e20 closes the contact at the first impact: error 0.19)
      hs_huge.push_back(h);
      e_huge.push_back(b.err_q_L1);
    }
  }
  EXPECT_GE(nsts::fit_order(hs_small, e_small).order, 5.0);
  std::cout << "  order C = 1 (h = 2^-3..2^-6): " << nsts::fit_order(hs_small, e_small).order
            << ", C = 1e20 (h = 2^-5..2^-8): " << nsts::fit_order(hs_huge, e_huge).order << "\n";
  EXPECT_NEAR(nsts::fit_order(hs_huge, e_huge).order, 1.0, 0.15);
}

// The same boundary on the 5-ball column (ρ = ½, released 0.05 apart, h = 0.01, T = 3; the
// half-explicit RK4 hybrid, run-time sizes, as the multibody example runs it): at C = 1e-30 the
// run succeeds with the windows of C = 1 (121: the column's windows are set by its impacts, not
// by C) and rests with the penetration at round-off (≤ 1e-13); the cost is in the location,
// which must shrink each bracket to the window's floor w = 100ε·max(1, t): at most
// 2·log₂(h/w) + 6 re-integrations per event (the secant's bisection safeguard; measured 36 per
// window against 2.2 at C = 1). At C = 1e20 the steps with an event are Moreau steps and the
// penetration at rest is Moreau–Jean's O(h) (between 1e-3 and h·V + h²g = 1.3e-2, V ≈ 1 the
// first landing speed), with at most 10 windows.
TEST(SmoothStabilityWindow, ColumnAtATinyAndAHugeWindowConstant) {
  namespace sc = nsts::scenes;
  using column = sc::ball_column_model<nsts::dynamic>;
  const sc::ball_column_parameters bp;
  const double h = 0.01, T = 3.0;
  struct column_run {
    nsts::step_status status;
    double penetration = 0.0;
    nsts::work_counters work;
  };
  const auto run = [&](double C) {
    nsts::rk_moreau_parameters p;
    p.C = C;
    nsts::half_explicit_rk_moreau<column, nsts::classical_rk4> st(
        sc::make_ball_column<nsts::dynamic>(bp), p);
    auto x = sc::ball_column_initial_state<nsts::dynamic>(bp);
    column_run out;
    const auto observe = [&](const nsts::state<nsts::dynamic>& s) {
      for (Eigen::Index i = 0; i < 5; ++i) {
        const double g = i == 0 ? s.q(0) - bp.r : s.q(i) - s.q(i - 1) - 2 * bp.r;
        out.penetration = std::max(out.penetration, -g);
      }
    };
    const auto res = nsts::integrate_const(st, x, T, h, observe);
    out.status = res.status;
    out.work = res.work;
    return out;
  };
  const auto tiny = run(1e-30), one = run(1.0), huge = run(1e20);
  EXPECT_EQ(tiny.status, nsts::step_status::success) << nsts::to_string(tiny.status);
  EXPECT_EQ(one.status, nsts::step_status::success) << nsts::to_string(one.status);
  EXPECT_EQ(huge.status, nsts::step_status::success) << nsts::to_string(huge.status);
  EXPECT_EQ(tiny.work.critical_windows, one.work.critical_windows);
  EXPECT_LE(tiny.penetration, 1e-13);
  EXPECT_LE(one.penetration, 1e-13);
  const double w_floor = 100.0 * std::numeric_limits<double>::epsilon();
  const double per_window = static_cast<double>(tiny.work.event_location_steps) /
                            static_cast<double>(tiny.work.critical_windows);
  EXPECT_LE(per_window, 2.0 * std::log2(h / w_floor) + 6.0);
  EXPECT_GT(per_window, 5.0 * static_cast<double>(one.work.event_location_steps) /
                            static_cast<double>(one.work.critical_windows));
  EXPECT_GT(huge.penetration, 1e-3);
  EXPECT_LT(huge.penetration, 1.3e-2);
  EXPECT_LE(huge.work.critical_windows, 10);
  std::cout << "  column, rk4: C = 1e-30 " << tiny.work.critical_windows << " windows, "
            << per_window << " location steps per window, " << tiny.work.force_evaluations
            << " evaluations, penetration " << tiny.penetration << "; C = 1 "
            << one.work.critical_windows << ", " << one.work.force_evaluations << ", "
            << one.penetration << "; C = 1e20 " << huge.work.critical_windows << ", "
            << huge.work.force_evaluations << ", " << huge.penetration << "\n";
}
