// A simulation as the JSON document of `stickslip simulate --json` (and of Python's
// Simulation.to_dict(), which python/tests/test_simulate.py compares with it to the last bit).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "stickslip/simulator.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip::cli {

// One period's points, rotated so the canonical rotation's first map comes first.
std::vector<SwitchingPoint> canonical_points(const SteadyState& s);
// Several masses: one period's points from the canonical rotation's first letter (as joint_word writes it).
std::vector<SystemSwitchingPoint> canonical_points(const SystemSteadyState& s);

// A switching point of the report: forced by its phase Ωt mod 2π and its duration in phase (the
// paper's); unforced by its time and its duration in time.
nlohmann::json point_json(const Parameters& p, const SwitchingPoint& q);

// The document without provenance; time_ms is the run's wall-clock time.
nlohmann::json simulation_json(const Parameters& p, const SimulationResult& r, const State& initial,
                               double requested_periods, double time_ms);

}  // namespace stickslip::cli
