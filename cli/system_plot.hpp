// Figures of scenes of several masses (docs/several-masses.md, "Figures"): the motion (simulate,
// solve) and the branch (continue). Drawn by gnuplot through plot.hpp's shared helpers.
#pragma once

#include <string>
#include <vector>

#include "plot.hpp"
#include "stickslip/system_continuation.hpp"
#include "stickslip/system_orbit.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip::cli {

// A stretch of motion: dense samples and the switching points in it (phase not reduced).
struct SystemMotion {
  std::vector<SystemSample> samples{};
  std::vector<SystemSwitchingPoint> points{};
};

// `repeats` copies of a solved orbit's N periods, sampled by each segment's exact flow
// (linear_flow.hpp) from its switching point, `per_period` samples per excitation period.
SystemMotion orbit_motion(const LinearSystem& sys, const SystemOrbit& o, int per_period, int repeats);

// Each DOF's displacement and velocity against time over [t_from, t_to] (one colour per DOF, the
// belts' speeds dashed), the contact forces (the static limits ±s dotted) and the phase plane
// of each contact's DOF, switching points marked. Returns "" or why it was not drawn.
std::string draw_system_motion(const LinearSystem& sys, const SystemMotion& m, double t_from, double t_to,
                               const std::string& title, const std::string& target, const PlotOptions& po);

// A branch: each switching point's phase and the switching states' displacements and velocities
// against the parameter (stable solid, unstable or not transversal dashed, the ends circled),
// and the multipliers' moduli with |μ| = 1 dotted.
std::string draw_system_branch(const LinearSystem& sys, const SystemBranch& b, const std::string& target,
                               const PlotOptions& po);

}  // namespace stickslip::cli
