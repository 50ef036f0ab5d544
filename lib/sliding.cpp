#include "stickslip/sliding.hpp"

#include <cmath>

#include "stickslip/error.hpp"
#include "stickslip/model.hpp"

namespace stickslip {

namespace {
int sliding_domain(const Parameters& p) { return p.V > 0.0 ? 2 : 1; }

// The spring's balance of the friction force r, if the spring can hold it.
std::optional<double> balance(const DomainModel<double>& m, double r) {
  const double x = m.spring_inverse(r);
  if (!std::isfinite(x) || std::abs(m.spring(x) - r) > 1e-12 * (1.0 + std::abs(r))) return std::nullopt;
  return x;
}
}  // namespace

std::optional<std::string> no_steady_sliding(const Parameters& p) {
  if (p.A0 != 0.0)
    return "no steady sliding: the scene is forced (A0 = " + std::to_string(p.A0) +
           "); an equilibrium needs A0 = 0";
  if (p.V == 0.0) return "no steady sliding: the belt is at rest (V = 0), so nothing slides";
  const DomainModel<double> m = p.domain_model(sliding_domain(p));
  const double r = -m.friction(0.0);
  if (!balance(m, r))
    return "no steady sliding: the spring c x + cubic x^3 (c = " + std::to_string(m.c) + ", cubic = " +
           std::to_string(m.cubic) + ") cannot balance the friction force " + std::to_string(r);
  return std::nullopt;
}

SteadySliding steady_sliding(const Parameters& p) {
  p.validate();
  if (auto why = no_steady_sliding(p)) throw InputError(*why);
  SteadySliding e;
  e.domain = sliding_domain(p);
  const DomainModel<double> m = p.domain_model(e.domain);
  double b[4];
  m.friction_derivatives(0.0, b);
  e.friction = b[0];
  e.slope = b[1];
  e.x = *balance(m, -b[0]);
  e.damping = 2.0 * m.d + b[1];
  e.stiffness = m.c + 3.0 * m.cubic * e.x * e.x;
  const std::complex<double> disc = std::sqrt(std::complex<double>(0.25 * e.damping * e.damping - e.stiffness));
  e.eigenvalues = {-0.5 * e.damping + disc, -0.5 * e.damping - disc};
  e.stable = e.eigenvalues[0].real() < 0.0 && e.eigenvalues[1].real() < 0.0;
  // Zero up to the rounding of 2d + b' itself.
  e.neutral = e.stiffness > 0.0 && std::abs(e.damping) <= 4e-16 * (2.0 * std::abs(m.d) + std::abs(b[1]));
  if (e.neutral) e.stable = false;
  e.lyapunov = -b[3] / 16.0;
  e.frequency = e.stiffness > 0.0 ? std::sqrt(e.stiffness) : 0.0;
  return e;
}

const char* sliding_stability_name(const SteadySliding& e) { return e.neutral ? "neutral" : e.stable ? "stable" : "unstable"; }

std::optional<std::string> nothing_self_excites(const Parameters& p) {
  if (p.A0 != 0.0) return std::nullopt;
  for (int a = 1; a <= 2; ++a) {
    const DomainModel<double> m = p.domain_model(a);
    const bool constant = m.law == SlipLaw::coulomb || m.s == m.b;
    if (!constant || m.s != m.b || !(m.d > 0.0) || m.cubic != 0.0) return std::nullopt;
  }
  return "an unforced scene (A0 = 0) with constant friction, static = kinetic (s = b) and damping d1, d2 > 0 "
         "cannot self-excite: every motion settles to steady sliding, so there is no periodic orbit to find "
         "(give static friction above kinetic, a Stribeck law or forcing; `stickslip sliding` reports the equilibrium)";
}

}  // namespace stickslip
