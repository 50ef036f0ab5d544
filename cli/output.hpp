// Formatting shared by the subcommands: numbers, phases, parameters and switching points as text
// and JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stickslip/parameters.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip::cli {

// Ωt reduced to [0, 2π).
double reduced_phase(double phase);
// A number with `digits` significant digits, no trailing noise ("1.35", "-6.1126841353").
std::string num(double v, int digits = 11);
// Fixed decimals for aligned tables.
std::string fixed(double v, int decimals = 10, int width = 0);

nlohmann::json to_json(const Parameters& p);
// Which flow each domain uses, {"1": "exact", "2": "numeric"}, and "rtol" where one is numeric.
nlohmann::json flows_json(const Parameters& p);
// A switching point as the CLI contract writes it: map, x, phase (reduced), F1, F2.
nlohmann::json to_json(const SwitchingPoint& q, bool with_duration = false);

// "P1" etc.
std::string map_name(int map);

// The parameter an option names; InputError "<command>: <flag> <name> is not a parameter; allowed: …".
Param parameter_option(const std::string& command, const std::string& flag, const std::string& name);

}  // namespace stickslip::cli
