// The model a scene declares (docs/models.md), written once: in domain α
// (1: y > V, 2: y < V; relative velocity w = y - V)
//
//     x'' + 2 d_α x' + c_α x + k_α x³ = A0 cos Ωt - b_α(w)                        (Eq. 5 extended)
//
// with the slip law b_α(w) = b_α + (s_α - b_α) φ(|w| / vs), φ = 0 (coulomb), exp(-u^δ)
// (exponential) or 1/(1 + u) (rational), and on y = V a stick that holds while the static forces
// S_α = A0 cos Ωt - s_α - 2 d_α V - c_α x - k_α x³ satisfy S1 < 0 < S2 (Eq. 38 with the static
// limits s_α in place of b_α). With s_α = b_α and k_α = 0 this is the paper's oscillator.
//
// Everything here is templated on the scalar so that the same formulas serve double and
// ceres::Jet (derivatives with respect to every parameter), and the parameter vector's slots are
// the order of Param: the one place that ties a slot to a name.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>

#include "stickslip/flow.hpp"
#include "stickslip/scalar.hpp"

namespace stickslip {

// The slip law φ(u) of docs/models.md (a scene-wide text key, not continuable).
enum class SlipLaw { coulomb, exponential, rational };
std::string_view slip_law_name(SlipLaw law);
std::optional<SlipLaw> slip_law_from_name(std::string_view name);

// A parameter by name. The first kPrimaryParams are the slots of the parameter vector; b, s and
// cubic are derived (b1 = b, b2 = -b; s1 = s, s2 = -s; cubic1 = cubic2 = cubic).
enum class Param { V, A0, omega, d1, d2, b1, b2, c1, c2, s1, s2, vs, delta, cubic1, cubic2, b, s, cubic };
inline constexpr std::size_t kPrimaryParams = 15;

template <class T>
using ParamArray = std::array<T, kPrimaryParams>;

inline constexpr std::size_t slot(Param p) { return static_cast<std::size_t>(p); }

// Domain α's slot of a per-domain parameter (d, b, c, s, cubic of domain 1 -> of domain α).
inline constexpr std::size_t domain_slot(Param first_domain, int alpha) {
  return slot(first_domain) + static_cast<std::size_t>(alpha - 1);
}

// The numeric flow's slip law: b_α(y), db_α/dy and, with Partials, ∂b_α/∂(b_α, s_α, vs, δ) from
// one evaluation (one exp), double only (the hot path), with u = σ_α w / vs: at w = 0 the slope
// is the one of this domain's side (sign(w) gave domain 2 the wrong one there). The flow
// evaluates it on its own side only (stage_friction in numeric_flow.cpp extends it across
// w = 0); at u < 0 it is the analytic continuation (docs/numerics.md, "The slip law on the far
// side of w = 0"), and a law with δ other than 1 or 2 keeps its value at u = 0 (u^δ has no
// continuation there). Its constants are taken once (DomainModel::slip_profile): the flow's
// stages evaluate it several hundred times a flight, and two divisions by vs and the branches on
// g in every evaluation were on the stages' critical path (docs/numerics.md, issue 10's bars).
struct SlipProfile {
  SlipLaw law;
  double b, ds, V, k, inv_vs, delta;  // ds = s - b, k = σ / vs

  SlipProfile(SlipLaw law_, double b_, double s_, double V_, double sigma, double vs, double delta_)
      : law(law_), b(b_), ds(s_ - b_), V(V_), k(sigma / vs), inv_vs(1.0 / vs), delta(delta_) {}

  // Whether velocity y lies on the domain's side of y = V (or the law is constant).
  bool own_side(double y) const { return law == SlipLaw::coulomb || k * (y - V) >= 0.0; }

  template <bool Partials>
  double at(double y, double& slope, double* g) const {
    if constexpr (Partials) g[0] = 1.0, g[1] = g[2] = g[3] = 0.0;
    slope = 0.0;
    if (law == SlipLaw::coulomb) return b;
    const double u = k * (y - V);
    if (law == SlipLaw::rational) {
      const double q = 1.0 / (1.0 + u);
      slope = -ds * k * q * q;
      if constexpr (Partials) g[0] = 1.0 - q, g[1] = q, g[2] = ds * q * q * u * inv_vs;
      return b + ds * q;
    }
    double ud, dud;  // u^δ and d(u^δ)/du
    if (delta == 1.0) {
      ud = u, dud = 1.0;
    } else if (delta == 2.0) {
      ud = u * u, dud = 2.0 * u;
    } else {
      const double ue = std::max(u, 1e-300), pe = std::pow(ue, delta);  // for δ < 1 the slope diverges at w = 0
      ud = u > 0.0 ? pe : 0.0, dud = delta * pe / ue;
    }
    const double e = std::exp(-ud);
    // Far from the belt speed a steep law (δ ≥ 1000) is its kinetic value: u^δ overflows, and
    // its infinite derivative times e = 0 would be NaN.
    if (e == 0.0) return b;
    slope = -ds * k * dud * e;
    if constexpr (Partials) {
      g[0] = 1.0 - e, g[1] = e, g[2] = ds * e * dud * u * inv_vs;
      g[3] = u > 0.0 ? -ds * e * ud * std::log(u) : 0.0;
    }
    return b + ds * e;
  }
};

// One domain's oscillator, for a scalar T (double or ceres::Jet).
template <class T>
struct DomainModel {
  int alpha = 1;
  SlipLaw law = SlipLaw::coulomb;
  T d{0.0}, b{0.0}, c{1.0}, s{0.0}, cubic{0.0};  // damping, kinetic and static friction, stiffnesses
  T A0{0.0}, omega{1.0}, V{1.0}, vs{1.0}, delta{1.0};

  // +1 in Ω1 (y > V), -1 in Ω2.
  double sigma() const { return alpha == 1 ? 1.0 : -1.0; }

  // Whether the exact (closed-form) flow applies: a constant slip law and no cubic spring.
  bool linear() const {
    return scalar(cubic) == 0.0 && (law == SlipLaw::coulomb || scalar(s) == scalar(b));
  }
  // The slip law's friction at w → 0 in this domain: the static limit for a Stribeck law, the
  // kinetic value for coulomb (static friction then acts only while sticking).
  T friction_at_rest() const { return law == SlipLaw::coulomb ? b : s; }
  // Whether a flight that starts where a stick ends starts tangentially (K_α = S_α = 0 there).
  bool tangent_after_stick() const { return scalar(friction_at_rest()) == scalar(s); }

  // b_α(w) at velocity y (w = y - V): the slip law of docs/models.md.
  T friction(const T& y) const {
    using std::exp;
    using std::pow;
    if (law == SlipLaw::coulomb) return b;
    const T w = y - V;
    const T u = (scalar(w) >= 0.0 ? w : T(-w)) / vs;
    if (law == SlipLaw::rational) return b + (s - b) / (1.0 + u);
    if (scalar(u) == 0.0) return s;  // pow(0, δ) has no derivative to propagate at u = 0
    if constexpr (std::is_arithmetic_v<T>) {
      if (delta == 1.0) return b + (s - b) * exp(-u);  // the common laws without a pow
      if (delta == 2.0) return b + (s - b) * exp(-u * u);
    }
    const T h = pow(u, delta);
    if (!(scalar(h) < 746.0)) return b;  // exp(-h) = 0 in double precision; h's derivatives overflow
    return b + (s - b) * exp(-h);
  }
  // The numeric flow's slip law (SlipProfile above) with this domain's constants.
  SlipProfile slip_profile() const {
    return SlipProfile(law, scalar(b), scalar(s), scalar(V), sigma(), scalar(vs), scalar(delta));
  }
  double friction_with_slope(double y, double& slope) const { return slip_profile().template at<false>(y, slope, nullptr); }
  double friction_terms(double y, double& slope, double g[4]) const { return slip_profile().template at<true>(y, slope, g); }
  double friction_slope(double y) const {
    double slope;
    friction_with_slope(y, slope);
    return slope;
  }
  // b_α and its first three derivatives in y at velocity y (w ≠ 0): what steady sliding's
  // linearisation (the slope) and its first Lyapunov coefficient (the third derivative) need.
  // With g(u) the law's shape, u = |w|/vs and σ = sign w: dⁿb/dyⁿ = (s − b) σⁿ g⁽ⁿ⁾(u) / vsⁿ.
  void friction_derivatives(double y, double out[4]) const {
    out[0] = scalar(b);
    out[1] = out[2] = out[3] = 0.0;
    if (law == SlipLaw::coulomb) return;
    const double w = y - V, sigma = w >= 0.0 ? 1.0 : -1.0, ds = s - b, u = std::abs(w) / vs;
    double g[4];
    if (law == SlipLaw::rational) {
      const double q = 1.0 / (1.0 + u);
      g[0] = q, g[1] = -q * q, g[2] = 2.0 * q * q * q, g[3] = -6.0 * q * q * q * q;
    } else {  // g = exp(-h), h = u^δ: g' = -h' g, g'' = (h'² - h'') g, g''' = (-h'³ + 3h'h'' - h''') g
      const double h = std::pow(u, delta), h1 = delta * std::pow(u, delta - 1.0),
                   h2 = delta * (delta - 1.0) * std::pow(u, delta - 2.0),
                   h3 = delta * (delta - 1.0) * (delta - 2.0) * std::pow(u, delta - 3.0);
      const double e = std::exp(-h);
      if (e == 0.0) g[0] = g[1] = g[2] = g[3] = 0.0;  // a steep law far from V: h's powers overflow
      else g[0] = e, g[1] = -h1 * e, g[2] = (h1 * h1 - h2) * e, g[3] = (-h1 * h1 * h1 + 3.0 * h1 * h2 - h3) * e;
    }
    double scale = 1.0;
    for (int n = 0; n < 4; ++n) {
      out[n] = (n == 0 ? scalar(b) : 0.0) + ds * scale * g[n];
      scale *= sigma / vs;
    }
  }

  // The spring's force c x + k x³ (the cubic term only where it is there: 0·x³ overflows first).
  T spring(const T& x) const {
    if constexpr (std::is_arithmetic_v<T>) {
      if (cubic == 0.0) return c * x;
    }
    return c * x + cubic * x * x * x;
  }
  // F_α(x, y, φ): the acceleration in the domain (Eq. 33 extended).
  T force(const T& x, const T& y, const T& phase) const {
    using std::cos;
    return A0 * cos(phase) - friction(y) - 2.0 * d * y - spring(x);
  }
  // S_α on y = V with the static limit: the force of the stick criteria (Eqs. 38-39, 47, 52).
  T static_force(const T& x, const T& phase) const {
    using std::cos;
    return A0 * cos(phase) - s - 2.0 * d * V - spring(x);
  }
  // K_α on y = V: a flight's acceleration as it leaves or reaches the boundary (w → 0±). It
  // equals S_α unless the law is coulomb with s_α ≠ b_α (static friction acts only in a stick).
  T boundary_force(const T& x, const T& phase) const {
    using std::cos;
    return A0 * cos(phase) - friction_at_rest() - 2.0 * d * V - spring(x);
  }
  // dS_α/dφ along a stick (x' = V): -A0 sin φ - (c + 3 k x²) V / Ω.
  T stick_force_phase_rate(const T& x, const T& phase) const {
    using std::sin;
    return -A0 * sin(phase) - (c + 3.0 * cubic * x * x) * V / omega;
  }
  // dS_α/dt along a stick (x' = V): -A0 Ω sin φ - (c + 3 k x²) V.
  T stick_force_rate(const T& x, const T& phase) const {
    using std::sin;
    return -A0 * omega * sin(phase) - (c + 3.0 * cubic * x * x) * V;
  }

  // The displacement x where the spring balances a force r: c x + k x³ = r (the root nearest r/c;
  // exact for a linear spring). Used for the points of y = V where S_α or K_α vanishes.
  double spring_inverse(double r) const {
    const double cv = scalar(c), k = scalar(cubic);
    double x = r / cv;
    if (k == 0.0) return x;
    if (k > 0.0) x = std::abs(x) < std::cbrt(std::abs(r / k)) ? x : std::cbrt(r / k);  // the dominant term
    for (int it = 0; it < 60; ++it) {
      const double f = cv * x + k * x * x * x - r, df = cv + 3.0 * k * x * x;
      if (df == 0.0) break;
      const double step = f / df;
      x -= step;
      if (std::abs(step) <= 1e-16 * (1.0 + std::abs(x))) break;
    }
    return x;
  }
  // The x on y = V where S_α = 0 at phase φ (where a stick ends towards Ω_α).
  double static_zero(double phase) const {
    return spring_inverse(scalar(A0) * std::cos(phase) - scalar(s) - 2.0 * scalar(d) * scalar(V));
  }

  // The linear part, for the exact flow (valid when linear()).
  LinearOscillator<T> linear_oscillator() const { return LinearOscillator<T>{d, b, c, A0, omega}; }

  // The fastest rate of the linear part, max(Ω, √c, 2|d|): it sets step lengths and scales.
  double rate() const { return fastest_rate(linear_oscillator()); }
};

// Domain α's model from a parameter vector.
template <class T>
DomainModel<T> domain_model(const ParamArray<T>& P, SlipLaw law, int alpha) {
  DomainModel<T> m;
  m.alpha = alpha;
  m.law = law;
  m.d = P[domain_slot(Param::d1, alpha)];
  m.b = P[domain_slot(Param::b1, alpha)];
  m.c = P[domain_slot(Param::c1, alpha)];
  m.s = P[domain_slot(Param::s1, alpha)];
  m.cubic = P[domain_slot(Param::cubic1, alpha)];
  m.A0 = P[slot(Param::A0)];
  m.omega = P[slot(Param::omega)];
  m.V = P[slot(Param::V)];
  m.vs = P[slot(Param::vs)];
  m.delta = P[slot(Param::delta)];
  return m;
}

}  // namespace stickslip
