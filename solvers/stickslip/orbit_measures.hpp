// Measures of a periodic orbit of one mass, from its switching points: each flight sampled
// densely from its flow (exact or numeric, FlightMap::states_at), each stick from the stick map
// (x = x_k + V t, the friction it needs from its static force). What a response curve plots
// without re-simulating.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "stickslip/equation_system.hpp"

namespace stickslip {

struct OrbitMeasures {
  double period = 0.0;          // in time
  double max_x = 0.0;       // max |x|
  double max_v = 0.0;       // max |x'|
  double amplitude = 0.0;    // max x - min x
  double max_force = 0.0;    // max |friction force|: |b_α(w)| in flight, in a stick the force that
                                // holds the mass (S_α + s_α, at most the static limit)
  double dissipated = 0.0;      // ∫ b_α(w) w dt over a period (w = x' - V; a stick dissipates nothing)
  double stick_fraction = 0.0;  // the sticks' share of the period
};

// Samples per flight and per stick: Simpson's rule on them integrates the dissipation to ~1e-10
// relative on the paper's orbits.
inline constexpr int kMeasureSamples = 256;

// The measures of sys's orbit at its solved unknowns u.
OrbitMeasures orbit_measures(const EquationSystem& sys, const Eigen::VectorXd& u);

// The orbit's stroboscopic section (section.hpp's for a run): its state (x, x') at the N phases
// ≡ phase0 (mod 2π) of one period, from the flows (no simulation). Entry j is the state at phase
// phase0 + 2πm with m ≡ j (mod N), so that along a branch each entry moves continuously even where
// a switching point's phase passes phase0. Empty for an autonomous (unforced) orbit.
std::vector<Eigen::Vector2d> orbit_stroboscopic(const EquationSystem& sys, const Eigen::VectorXd& u, double phase0 = 0.0);

}  // namespace stickslip
