// The exact flows against an independent route: the matrix exponential of the forcing-augmented
// linear system (Eigen's unsupported MatrixFunctions, in long double), on randomized parameters
// including the borders of the damping regimes, Ω from 0.01 to 1000, flights up to 10 periods.
#define BOOST_TEST_MODULE flow
#include <ceres/jet.h>

#include <Eigen/Dense>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "flow50.hpp"
#include "stickslip/flow.hpp"

using namespace stickslip;
using Osc = LinearOscillator<double>;

namespace {

// x'' + 2d x' + c x = A0 cos φ - b as z' = M z with z = (√c x, y, F cos φ, F sin φ, F): scaled
// so that M is well conditioned and the long double exponential is accurate to ~1e-17.
PhaseState<long double> reference(const Osc& o, double x0, double y0, double phase0, double tau) {
  using M5 = Eigen::Matrix<long double, 5, 5>;
  using V5 = Eigen::Matrix<long double, 5, 1>;
  const long double w0 = std::sqrt(static_cast<long double>(o.c));
  long double F = std::max(std::fabs(static_cast<long double>(o.A0)), std::fabs(static_cast<long double>(o.b))) / w0;
  if (F == 0) F = 1;
  M5 M = M5::Zero();
  M(0, 1) = w0;
  M(1, 0) = -w0;
  M(1, 1) = -2.0L * o.d;
  M(1, 2) = o.A0 / F;
  M(1, 4) = -static_cast<long double>(o.b) / F;
  M(2, 3) = -static_cast<long double>(o.omega);
  M(3, 2) = o.omega;
  const M5 E = (M * static_cast<long double>(tau)).exp();
  V5 z;
  z << x0 * w0, y0, F * std::cos(static_cast<long double>(phase0)), F * std::sin(static_cast<long double>(phase0)), F;
  z = E * z;
  return {z(0) / w0, z(1)};
}

// Relative error in the energy norm max(√c|x|, |y|).
double relative_error(const Osc& o, const PhaseState<double>& z, const PhaseState<long double>& r) {
  const long double w0 = std::sqrt(static_cast<long double>(o.c));
  const long double scale = std::max(std::fabs(r.x) * w0, std::fabs(r.y));
  return static_cast<double>(std::max(std::fabs(z.x - r.x) * w0, std::fabs(z.y - r.y)) / scale);
}

struct Case {
  Osc o;
  double x0, y0, phase0, tau;
};

// Regimes: 0 general damping, 1 undamped, 2 undamped resonance (exact or within 1e-7),
// 3 d² = c(1 ± 1e-9), 4 critical d² = c, 5 negative damping.
Case random_case(std::mt19937_64& g, int regime) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Case k;
  Osc& o = k.o;
  o.omega = std::pow(10.0, -2.0 + 5.0 * U(g));  // 0.01 .. 1000
  o.c = o.omega * o.omega * std::pow(10.0, -2.0 + 4.0 * U(g));
  double w0 = std::sqrt(o.c);
  switch (regime) {
    case 0: o.d = w0 * std::pow(10.0, -3.0 + 4.0 * U(g)); break;
    case 1: o.d = 0.0; break;
    case 2:
      o.d = 0.0;
      o.c = o.omega * o.omega * (U(g) < 0.5 ? 1.0 : 1.0 + (U(g) - 0.5) * 2e-7);
      w0 = std::sqrt(o.c);
      break;
    case 3: o.c = o.omega * o.omega * std::pow(10.0, -2.0 + 4.0 * U(g)); o.d = std::sqrt(o.c * (1.0 + (U(g) < 0.5 ? -1e-9 : 1e-9))); w0 = std::sqrt(o.c); break;
    case 4: o.d = w0; break;
    default: o.d = -w0 * 0.05 * U(g); break;
  }
  o.A0 = 100.0 * (U(g) - 0.5) * o.c;
  o.b = 100.0 * (U(g) - 0.5) * o.c;
  k.x0 = 10.0 * (U(g) - 0.5);
  k.y0 = 10.0 * (U(g) - 0.5) * w0;
  k.phase0 = 6.283 * U(g);
  const double period = 2.0 * M_PI / o.omega;
  k.tau = period * 10.0 * std::pow(10.0, -9.0 * U(g));  // 1e-8 .. 10 periods, every formula
  if (o.d < 0.0 && -o.d * k.tau > 30.0) k.tau = 30.0 / -o.d;  // keep the growth finite
  return k;
}

}  // namespace

BOOST_AUTO_TEST_CASE(flow_matches_matrix_exponential_in_every_regime) {
  std::mt19937_64 g(20261212);
  for (int regime = 0; regime < 6; ++regime) {
    double worst = 0.0;
    for (int i = 0; i < 3000; ++i) {
      const Case k = random_case(g, regime);
      const PhaseState<double> z = flow(k.o, k.x0, k.y0, k.phase0, k.tau);
      const double err = relative_error(k.o, z, reference(k.o, k.x0, k.y0, k.phase0, k.tau));
      worst = std::max(worst, err);
      if (!(err <= 1e-12))
        BOOST_ERROR("regime " << regime << " omega " << k.o.omega << " c " << k.o.c << " d " << k.o.d << " tau "
                              << k.tau << ": relative error " << err);
    }
    BOOST_TEST_MESSAGE("regime " << regime << ": worst relative error " << worst);
    BOOST_TEST(worst <= 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(undamped_resonance_has_the_secular_term) {
  // d = 0, Ω² = c, from rest at the equilibrium: x = A0 τ sin(Ωτ)/(2Ω) exactly (b = 0, φ0 = 0).
  for (double W : {0.01, 1.0, std::sqrt(30.0), 1000.0}) {
    const Osc o{0.0, 0.0, W * W, 3.0, W};
    for (double periods : {0.1, 1.0, 7.3, 10.0}) {
      const double tau = periods * 2.0 * M_PI / W;
      const PhaseState<double> z = flow(o, 0.0, 0.0, 0.0, tau);
      const double x = 3.0 * tau * std::sin(W * tau) / (2.0 * W);
      const double y = 3.0 * (std::sin(W * tau) + W * tau * std::cos(W * tau)) / (2.0 * W);
      const double scale = 3.0 * tau / (2.0 * W) * std::max(1.0, W);
      BOOST_TEST(std::abs(z.x - x) * std::max(1.0, W) <= 1e-13 * scale);
      BOOST_TEST(std::abs(z.y - y) <= 1e-13 * scale);
    }
  }
}

BOOST_AUTO_TEST_CASE(flow_is_continuous_across_formula_switches) {
  // The formula changes at |q|τ² = 1/4 and |p²+q|τ² = 1/2; the flow must not jump there.
  const Osc o{0.7, -2.0, 5.0, 11.0, 1.3};
  const double q = o.c - o.d * o.d;
  for (double tau_star : {0.5 / std::sqrt(q), 1.0 / std::sqrt(std::hypot(o.c - o.omega * o.omega, 2 * o.d * o.omega))}) {
    const double t0 = tau_star * (1 - 1e-9), t1 = tau_star * (1 + 1e-9);
    const PhaseState<double> a = flow(o, 0.3, -0.4, 1.1, t0);
    const PhaseState<double> b = flow(o, 0.3, -0.4, 1.1, t1);
    // Across the switch the change is the flow's own: (y, F) times the step, to rounding.
    const double F = force(o, a.x, a.y, 1.1 + o.omega * t0);
    BOOST_TEST(std::abs((b.x - a.x) - a.y * (t1 - t0)) <= 1e-14);
    BOOST_TEST(std::abs((b.y - a.y) - F * (t1 - t0)) <= 1e-14);
  }
}

namespace {
template <class T>
PhaseState<T> flow_t(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& ph0, const T& tau) {
  return flow(o, x0, y0, ph0, tau);
}
}  // namespace

BOOST_AUTO_TEST_CASE(jet_derivatives_match_central_differences) {
  // Every parameter, the initial state, the initial phase and the duration, by forward-mode
  // automatic differentiation through the templated flow, against central differences.
  using J = ceres::Jet<double, 8>;
  std::mt19937_64 g(7);
  for (int regime = 0; regime < 6; ++regime) {
    for (int i = 0; i < 40; ++i) {
      Case k = random_case(g, regime);
      k.tau = std::min(k.tau, 3.0 * 2.0 * M_PI / k.o.omega);
      const double v[8] = {k.o.d, k.o.b, k.o.c, k.o.A0, k.o.omega, k.x0, k.y0, k.tau};
      J jv[8];
      for (int j = 0; j < 8; ++j) jv[j] = J(v[j], j);
      const LinearOscillator<J> oj{jv[0], jv[1], jv[2], jv[3], jv[4]};
      const PhaseState<J> zj = flow_t(oj, jv[5], jv[6], J(k.phase0), jv[7]);
      for (int j = 0; j < 8; ++j) {
        if (regime == 2 && j == 2) continue;  // moving c off resonance is fine, but skip the exact tie
        if ((regime == 3 || regime == 4) && (j == 0 || j == 2)) continue;  // d, c tied by the regime
        double lo[8], hi[8];
        std::copy(v, v + 8, lo);
        std::copy(v, v + 8, hi);
        // A relative step; d is measured against √c (it may be zero).
        const double h = 1e-6 * std::max(std::abs(v[j]), j == 0 ? std::sqrt(k.o.c) : 1e-300);
        lo[j] -= h;
        hi[j] += h;
        const Osc ol{lo[0], lo[1], lo[2], lo[3], lo[4]}, oh{hi[0], hi[1], hi[2], hi[3], hi[4]};
        const PhaseState<double> zl = flow(ol, lo[5], lo[6], k.phase0, lo[7]);
        const PhaseState<double> zh = flow(oh, hi[5], hi[6], k.phase0, hi[7]);
        const double fdx = (zh.x - zl.x) / (2 * h), fdy = (zh.y - zl.y) / (2 * h);
        // Central differences carry ~1e-10 relative rounding error and O(h²) truncation.
        const double absx = 1e-7 * (std::abs(zj.x.a) + std::abs(zj.y.a) / std::sqrt(k.o.c)) / h * 1e-6;
        const double absy = 1e-7 * (std::abs(zj.y.a) + std::abs(zj.x.a) * std::sqrt(k.o.c)) / h * 1e-6;
        BOOST_TEST(std::abs(zj.x.v[j] - fdx) <= 1e-6 * (std::abs(fdx) + std::abs(zj.x.v[j])) + absx,
                   "regime " << regime << " param " << j << " dx: jet " << zj.x.v[j] << " fd " << fdx << " (d " << k.o.d << " c " << k.o.c << " omega " << k.o.omega << " tau " << k.tau << ")");
        BOOST_TEST(std::abs(zj.y.v[j] - fdy) <= 1e-6 * (std::abs(fdy) + std::abs(zj.y.v[j])) + absy,
                   "regime " << regime << " param " << j << " dy: jet " << zj.y.v[j] << " fd " << fdy << " (d " << k.o.d << " c " << k.o.c << " omega " << k.o.omega << " tau " << k.tau << ")");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(transition_and_time_derivatives) {
  // ∂z/∂z0 = Φ(τ); ∂z/∂t (end) = f(z, t); ∂z/∂t0 = -Φ f(z0, t0), against central differences.
  const Osc o{0.4, 3.0, 12.0, 25.0, 2.2};
  const double x0 = 0.5, y0 = -1.2, ph0 = 0.8, tau = 1.7;
  const Propagator<double> P = make_propagator(o, tau);
  double a00, a01, a10, a11;
  transition_matrix(o, P, a00, a01, a10, a11);
  const double h = 1e-6;
  auto z = [&](double xx, double yy, double p0, double t) { return flow(o, xx, yy, p0, t); };
  const PhaseState<double> zx = z(x0 + h, y0, ph0, tau), zx_ = z(x0 - h, y0, ph0, tau);
  const PhaseState<double> zy = z(x0, y0 + h, ph0, tau), zy_ = z(x0, y0 - h, ph0, tau);
  BOOST_TEST(std::abs(a00 - (zx.x - zx_.x) / (2 * h)) < 1e-7);
  BOOST_TEST(std::abs(a10 - (zx.y - zx_.y) / (2 * h)) < 1e-7);
  BOOST_TEST(std::abs(a01 - (zy.x - zy_.x) / (2 * h)) < 1e-7);
  BOOST_TEST(std::abs(a11 - (zy.y - zy_.y) / (2 * h)) < 1e-7);
  const PhaseState<double> z1 = z(x0, y0, ph0, tau);
  const PhaseState<double> zt = z(x0, y0, ph0, tau + h), zt_ = z(x0, y0, ph0, tau - h);
  BOOST_TEST(std::abs(z1.y - (zt.x - zt_.x) / (2 * h)) < 1e-7);
  BOOST_TEST(std::abs(force(o, z1.x, z1.y, ph0 + o.omega * tau) - (zt.y - zt_.y) / (2 * h)) < 1e-6);
  // Start time t0 moved with the end time held: phase0 and τ change together.
  const PhaseState<double> zs = z(x0, y0, ph0 + o.omega * h, tau - h), zs_ = z(x0, y0, ph0 - o.omega * h, tau + h);
  const double f0y = y0, f0a = force(o, x0, y0, ph0);
  BOOST_TEST(std::abs(-(a00 * f0y + a01 * f0a) - (zs.x - zs_.x) / (2 * h)) < 1e-6);
  BOOST_TEST(std::abs(-(a10 * f0y + a11 * f0a) - (zs.y - zs_.y) / (2 * h)) < 1e-6);
}

// ---- Regression cases from the physics review, against the 50-digit reference (flow50.hpp) ----

using ref50::flow50;
using ref50::R50;
using ref50::rel50;
using ref50::State50;

BOOST_AUTO_TEST_CASE(modes_close_relative_to_their_size_keep_full_precision) {
  // Overdamped and near-critical domains with the two modes close relative to their size but
  // |q|τ² ≥ 1/4: partial fractions over them cancelled to 1e-10 (first) and 1.2e-7 (second)
  // relative error in y; the direct formula is exact and well conditioned there.
  struct Case {
    Osc o;
    double x0, y0, phase0, tau;
  };
  const Case cases[] = {
      {{100.0, 0.0, 9999.9999, 1e4, 1.0}, 0.0, 0.0, 0.0, 100.0},
      {{111.94101323960207, -2441.6023700186802, 12530.790445198338, 589.63548749808638, 0.012423373433970186},
       -1.9229883482444676, -188.18521214678429, 7.6931564445839715, 4505.104881180403},
  };
  for (const Case& k : cases) {
    const PhaseState<double> z = flow(k.o, k.x0, k.y0, k.phase0, k.tau);
    const State50 r = flow50(k.o, k.x0, k.y0, k.phase0, k.tau);
    BOOST_TEST(rel50(z.x, r.x) <= 1e-14, "x " << z.x << " vs " << static_cast<double>(r.x));
    BOOST_TEST(rel50(z.y, r.y) <= 1e-14, "y " << z.y << " vs " << static_cast<double>(r.y));
  }
}

BOOST_AUTO_TEST_CASE(forcing_far_below_the_modes_keeps_full_precision) {
  // Ω far below stiff, damped modes: L by partial fractions is iΩ/D from terms ~1/|λ+ - λ-|
  // (here 1.4e-9 relative error in y); by parts, L = iΩ I + e^{-iΩτ} E_S, it is not. Also the
  // paper's damped domain at Ω = 0.001, where the loss was 7.7e-15 (4e-16 by parts).
  struct Case {
    Osc o;
    double x0, y0, phase0, tau, tolerance;
  };
  const Case cases[] = {
      {{286231.45742772031, 211286512781.38879, 305822113956.76636, 133589631477.49998, 0.012918792648772976},
       -1.1483500353268332, -772097.22542838624, 4.4754231752067044, 21.696893462665823, 1e-14},
      {{1.0, 30.0, 30.0, 90.0, 0.001}, 0.3, 1.0, 0.4, 5.0, 2e-15},
  };
  for (const Case& k : cases) {
    const PhaseState<double> z = flow(k.o, k.x0, k.y0, k.phase0, k.tau);
    const State50 r = flow50(k.o, k.x0, k.y0, k.phase0, k.tau);
    BOOST_TEST(rel50(z.x, r.x) <= k.tolerance, "x " << z.x << " vs " << static_cast<double>(r.x));
    BOOST_TEST(rel50(z.y, r.y) <= k.tolerance, "y " << z.y << " vs " << static_cast<double>(r.y));
  }
}

BOOST_AUTO_TEST_CASE(decayed_homogeneous_parts_keep_relative_precision) {
  // Free decay x0 = 1 of d = 1, c = 30: e^{-dτ} as 1 + expm1(-dτ) kept only 2e-8 of y at τ = 20
  // and gave exactly 0 at τ = 40 (the true y is -1.03e-19). An overdamped E_C - d E_S as
  // cosh - (d/k) sinh cancelled to 1.6e-10 (d = 2634, c = 19.3, from y0 = 1).
  const Osc free_decay{1.0, 0.0, 30.0, 0.0, 1.0};
  for (double tau : {20.0, 40.0}) {
    const PhaseState<double> z = flow(free_decay, 1.0, 0.0, 0.0, tau);
    const State50 r = flow50(free_decay, 1.0, 0.0, 0.0, tau);
    // The phase √29 τ ~ 215 carries ε√29 τ of the argument: the tolerance allows for it.
    BOOST_TEST(rel50(z.x, r.x) <= 1e-12, "tau " << tau << ": x " << z.x << " vs " << static_cast<double>(r.x));
    BOOST_TEST(rel50(z.y, r.y) <= 1e-12, "tau " << tau << ": y " << z.y << " vs " << static_cast<double>(r.y));
  }
  const Osc overdamped{2633.9530941969674, 0.0, 19.298411314734732, 0.0, 1.0};
  const double tau = 9.7277354044967499;
  const PhaseState<double> z = flow(overdamped, 0.0, 1.0, 0.0, tau);
  const State50 r = flow50(overdamped, 0.0, 1.0, 0.0, tau);
  BOOST_TEST(rel50(z.x, r.x) <= 1e-14);
  BOOST_TEST(rel50(z.y, r.y) <= 1e-14, "y " << z.y << " vs " << static_cast<double>(r.y));
}

BOOST_AUTO_TEST_CASE(divided_increments_survive_vanishing_taylor_terms) {
  // The divided series must not stop at a Taylor term that happens to vanish. d = 0, A0 = 0 at
  // the equilibrium x0 = -b/c has every even derivative zero (7.9e-7 relative error before);
  // the paper's domain 2 at φ0 = 1.53694... has x^(8)(0) = 0 (1.3e-6 before).
  struct Case {
    Osc o;
    double x0, y0, phase0;
  };
  const Case cases[] = {{{0.0, 30.0, 30.0, 0.0, 4.0}, -1.0, 1.0, 0.0},
                        {{0.0, -30.0, 30.0, 90.0, 4.0}, 1.2, 1.0, 1.5369400021144393}};
  for (const Case& k : cases) {
    const R50 F0 = R50(k.o.A0) * cos(R50(k.phase0)) - R50(k.o.b) - 2 * R50(k.o.d) * R50(k.y0) - R50(k.o.c) * R50(k.x0);
    for (double tau : {1e-3, 0.02, 0.05, 0.0912}) {
      const State50 r = flow50(k.o, k.x0, k.y0, k.phase0, tau);
      const R50 t = tau;
      const R50 ref1 = (r.y - R50(k.y0)) / t, ref2 = (r.y - R50(k.y0) - F0 * t) / (t * t);
      BOOST_TEST(rel50(divided_velocity_increment(k.o, k.x0, k.y0, k.phase0, tau, 1), ref1) <= 1e-14, "m = 1, tau " << tau);
      BOOST_TEST(rel50(divided_velocity_increment(k.o, k.x0, k.y0, k.phase0, tau, 2), ref2) <= 1e-14, "m = 2, tau " << tau);
    }
  }
}

BOOST_AUTO_TEST_CASE(divided_force_increment_is_exact_where_the_force_is_noise) {
  // (F(τ) - F(0))/τ, F the acceleration: for τ = 1e-10 the difference of forces of size ~30
  // computed directly is rounding noise; the divided series gives it to full precision.
  const Osc o{1.0, 30.0, 30.0, 90.0, 3.0};
  const double x0 = 0.4, y0 = 1.0, phase0 = 0.7;
  auto force50 = [&](const State50& z, double tau) {
    const R50 ph = R50(phase0) + R50(o.omega) * R50(tau);
    return R50(o.A0) * cos(ph) - R50(o.b) - 2 * R50(o.d) * z.y - R50(o.c) * z.x;
  };
  const R50 F0 = force50(State50{R50(x0), R50(y0)}, 0.0);
  for (double tau : {1e-10, 1e-6, 1e-3, 0.05, 0.3}) {
    const R50 ref = (force50(flow50(o, x0, y0, phase0, tau), tau) - F0) / R50(tau);
    BOOST_TEST(rel50(divided_force_increment(o, x0, y0, phase0, tau), ref) <= 1e-13, "tau " << tau);
  }
}
