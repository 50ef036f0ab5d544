// A solved orbit as the JSON of `stickslip solve --json` (shared by the program and the Python
// module's Orbit.to_dict()).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stickslip/solve.hpp"

namespace stickslip::cli {

std::string orbit_status_name(OrbitStatus s);
// The eigenvalues that decide stability, [{"re": r, "im": i}, ...].
nlohmann::json stability_json(const Stability& st);
// `solver` names the solver ("newton", "ceres"); `reason` is written when the orbit is not ok.
// "the orbit of 201, N = 1 traversed 8 times" when the orbit u of s repeats after a shorter block
// of maps (reduced_orbit): one orbit, whichever word it was asked as; "" otherwise.
std::string repeated_orbit(const Structure& s, const Parameters& p, const Eigen::VectorXd& u);
nlohmann::json orbit_json(const Structure& s, const Parameters& p, const Orbit& o, const std::string& solver,
                          const std::string& reason);

}  // namespace stickslip::cli
