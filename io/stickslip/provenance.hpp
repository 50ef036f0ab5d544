// Provenance: what produced an output, so that a number in a file can be traced to the program,
// its commit, the command and every parameter and option that went into it. Every JSON document
// the program writes carries it under "provenance"; a C++ user adds it to theirs the same way.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>

#include "stickslip/atlas.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/sweep.hpp"

namespace stickslip {

// The library's version, "0.1.0" (the CMake project's).
std::string_view version();
// The commit it was built from (`git describe --always --dirty --abbrev=12` at build time, so a
// build from changed sources says "-dirty"), or "unknown" when built outside a git checkout.
std::string_view git_commit();

// Every parameter by name, with the slip law and the flow each domain uses.
nlohmann::json parameters_json(const Parameters& p);
// Which flow each domain uses, {"1": "exact", "2": "numeric"}, and "rtol" where one is numeric.
nlohmann::json flows_json(const Parameters& p);

// The options of a run, every field by its name in the struct (observers left out).
nlohmann::json options_json(const SolveOptions& o);
nlohmann::json options_json(const ContinuationOptions& o);
nlohmann::json options_json(const SimulateOptions& o);
nlohmann::json options_json(const AtlasOptions& o);
nlohmann::json options_json(const SweepOptions& o);
nlohmann::json options_json(const RegionsOptions& o);

// {"program": "stickslip", "version", "commit", "command", "parameters", "flows", "options"}.
// `command` is the command line (or what a C++ caller wants to record), `options` options_json
// of the run's options (or null).
nlohmann::json provenance_json(const Parameters& p, const nlohmann::json& options, const std::string& command);

}  // namespace stickslip
