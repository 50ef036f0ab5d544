// Steady sliding (docs/models.md: the structure `sliding`): in an unforced scene (A0 = 0) the mass can
// rest while the belt slides under it, y = 0, w = -V. That is an equilibrium of the domain that
// holds y = 0 (Ω2 for V > 0, Ω1 for V < 0):
//     c_α x + cubic_α x³ = -b_α(-V),
// linearised as ξ'' + (2 d_α + b_α'(-V)) ξ' + (c_α + 3 cubic_α x²) ξ = 0. A slip law that falls
// with the slip speed (b' < 0 in Ω2) feeds energy in; where the effective damping 2d + b' crosses
// zero with positive stiffness, a Hopf point.
//
// First Lyapunov coefficient: with ω² the stiffness, X = ξ', Y = ω ξ the system is
// X' = -ω Y + f(X, Y), Y' = ω X, f = -(b''/2) X² - (b'''/6) X³ - 3 cubic x (Y/ω)² - cubic (Y/ω)³.
// Guckenheimer & Holmes (3.4.11): ℓ1 = (f_XXX + f_XYY)/16 + f_XY (f_XX + f_YY)/(16 ω) = -b'''/16,
// since f has no mixed terms and the second equation is linear. ℓ1 < 0: supercritical (a stable
// pure-slip cycle on the unstable side), ℓ1 > 0: subcritical. Near the Hopf point the cycle's
// velocity amplitude is r = √(-μ/ℓ1), μ = -(2d + b')/2 the real part of the eigenvalues.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>

#include "stickslip/parameters.hpp"

namespace stickslip {

struct SteadySliding {
  int domain = 2;
  double x = 0.0;           // the equilibrium displacement
  double friction = 0.0;    // b_α(-V)
  double slope = 0.0;       // db_α/dy at y = 0 (w = -V)
  double damping = 0.0;     // 2 d_α + slope: the linearisation's effective damping
  double stiffness = 0.0;   // c_α + 3 cubic_α x²
  std::array<std::complex<double>, 2> eigenvalues{};  // of λ² + damping λ + stiffness, larger real part first
  bool stable = false;      // both real parts < 0
  // Both real parts 0 with positive stiffness (no effective damping: a centre, e.g. an undamped
  // domain with constant friction): neither stable nor unstable, never claimed to be either.
  bool neutral = false;
  double lyapunov = 0.0;    // ℓ1 = -b'''(-V)/16 (decides the Hopf point's side where damping = 0)
  double frequency = 0.0;   // √stiffness: the Hopf cycle's angular frequency
};

// Why there is no steady sliding (A0 ≠ 0, V = 0, no spring balance), or nullopt when there is.
std::optional<std::string> no_steady_sliding(const Parameters& p);
// Throws InputError with no_steady_sliding's reason.
SteadySliding steady_sliding(const Parameters& p);
// "stable", "unstable" or "neutral".
const char* sliding_stability_name(const SteadySliding& e);

// For an unforced scene that provably has no periodic orbit, the reason: constant friction with
// s = b and d1, d2 > 0 damp every motion into steady sliding (a flight's velocity is itself a
// damped oscillation, so it never climbs back to y = V). nullopt when orbits may exist.
std::optional<std::string> nothing_self_excites(const Parameters& p);

}  // namespace stickslip
