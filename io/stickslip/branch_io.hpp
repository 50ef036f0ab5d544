// A branch as data: JSON (the program's `continue --json`) and CSV (`continue --csv`), with every
// point's switching points, durations, eigenvalues and stability, and the events that end it.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "stickslip/continuation.hpp"

namespace stickslip {

// Ωt reduced to [0, 2π).
double reduced_phase(double phase);

// One event: direction, kind, value, bracket, the structure beyond, detail.
nlohmann::json event_json(const Event& e);
// {"structure", "periods", "param", "parameters", "flows", "range", "start", "ends", "events",
//  "unstable", "points": [{"value", "points": [{map, x, phase, duration}], "eigenvalues", "stable"}],
//  "summary"}; phases reduced to [0, 2π).
nlohmann::json branch_json(const Branch& b);
// Header "<param>,stable,abs_l1,abs_l2,re_l1,re_l2,map0,x0,phase0,...", one row per point, in
// branch order, numbers to 15 digits. The stream is checked by the caller.
void write_branch_csv(std::ostream& out, const Branch& b);

}  // namespace stickslip
