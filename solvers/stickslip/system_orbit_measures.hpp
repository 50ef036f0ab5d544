// Measures of a periodic orbit of an n-DOF system (system_orbit.hpp), per DOF and per contact,
// from its switching points and the segments' closed-form flows (no simulation): what a response
// curve plots without re-simulating, as the one-mass orbit_measures.hpp.
#pragma once

#include <Eigen/Dense>

#include "stickslip/system_orbit.hpp"

namespace stickslip {

struct SystemOrbitMeasures {
  double period = 0.0;           // 2πN/Ω
  Eigen::VectorXd max_x{};       // per DOF: max |x_k|
  Eigen::VectorXd max_v{};       // per DOF: max |x_k'|
  Eigen::VectorXd amplitude{};   // per DOF: max x_k − min x_k
  Eigen::VectorXd max_force{};   // per contact: b_i while it slips, the force that holds it while stuck
  Eigen::VectorXd dissipated{};  // per contact: ∫ b_i |w_i| dt over a period (a stick dissipates nothing)
  Eigen::VectorXd stick_fraction{};  // per contact: its sticks' share of the period
};

// Samples per segment; the extremes refined by the parabola through the largest sample and its
// neighbours. The dissipation needs none: ∫ |w_i| dt over a slip is |Δx_k − V_i τ|.
inline constexpr int kSystemMeasureSamples = 256;

// The measures of the orbit at a root of eq (orbit from system_orbit_at or solve_system_orbit).
SystemOrbitMeasures system_orbit_measures(const SystemOrbitEquations& eq, const SystemOrbit& orbit);

}  // namespace stickslip
