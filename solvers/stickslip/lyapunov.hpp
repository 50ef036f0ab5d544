// Lyapunov exponents of the one-mass oscillator on its state (x, x'), from the exact products of
// the flow's Jacobians along an event-driven simulation (simulator.hpp), QR-renormalised every
// forcing period (Gram-Schmidt), and, as an independent check of the linearisation, by
// Benettin's two nearby trajectories: from the motion's state at each period end a neighbour is
// simulated over the period by the plain simulator, its distance to the motion's next state taken
// and renormalised.
//
// Between switchings the linear flow's transition matrix Φ_α(τ) is closed form and depends on
// the duration only (flow.hpp); a numeric flow (Stribeck laws, cubic springs) integrates its
// variational equations with the state (numeric_flow.hpp). At a switching the variations jump by the saltation matrix
//     S = I + (f+ - f-) ∇g^T / (∇g·f- + ∂g/∂t)
// for a transversal crossing of the event surface g = 0, f∓ the vector fields before and after:
//   crossing y = V from Ω_α to Ω_β (g = y - V):  S = diag(1, K_β / K_α);
//   flight into a stick (f+ = (V, 0)):             S = diag(1, 0): a stick fixes the velocity, the
//                                                  product becomes singular, λ2 = -inf;
//   stick ending into Ω_β (g = S_β(x, φ), ġ = dS_β/dt along the stick):
//                                                  S = [[1, 0], [-(dS_β/dx) K_β / ġ, 1]], which is
//                                                  I where the flight starts tangentially (K_β = 0).
// The tangent frame is renormalised through the transient as well, so that it has aligned with
// the growing direction when the exponents start to be accumulated.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "stickslip/observer.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip {

struct LyapunovOptions {
  long periods = 1000;   // forcing periods over which the exponents are averaged
  long transient = 200;  // forcing periods simulated (and the frame aligned) before
  bool two_routes = false;   // also Benettin's estimate of the largest exponent
  ProgressObserver progress{};  // share of the work done (the run, then the second route's neighbours); may stop it
  double separation = 1e-7;  // Benettin: the neighbour's distance, relative to 1 + |x| + |x'| of the motion there

  bool is_valid(std::string* why) const;
};

// An estimate averaged over the window, and the difference of its two halves' estimates.
struct ExponentEstimate {
  double per_time = 0.0;  // per unit time; -inf when collapsed
  double spread = 0.0;    // |first half - second half|, per unit time (0 when collapsed)
  double period = 0.0;    // the forcing period 2π/Ω
  double per_period() const { return per_time * period; }
};

struct LyapunovResult {
  ExponentEstimate exponents[2];  // λ1 ≥ λ2
  bool collapsed = false;         // a stick in the window: λ2 = -inf
  long sticks = 0;                // sticks, crossings of y = V, stick ends in the window
  long crossings = 0;
  double period = 0.0;            // 2π/Ω
  std::optional<ExponentEstimate> benettin;  // the second route's λ1, when asked
  SteadyState steady{};           // what the simulation found (periodic, unsettled, ...)
};

// Raised when the simulation could not cover the requested length: the exponents are not claimed.
struct LyapunovUnresolved : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws InputError for bad options and an unforced scene (A0 = 0: no forcing period);
// LyapunovUnresolved with the
// simulation's message when the run stops early (overflow, chattering, a permanent stick...).
LyapunovResult lyapunov_spectrum(const Parameters& p, const State& initial, const LyapunovOptions& options = {});

}  // namespace stickslip
