// stickslip solve on a scene of several masses (docs/several-masses.md, "Periodic orbits").
#pragma once

#include "stickslip/system_sweep.hpp"

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plot.hpp"
#include "stickslip/events.hpp"
#include "stickslip/scene.hpp"
#include "stickslip/system_continuation.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip::cli {

// Switching points as solve --json writes them (map, contact, x, v, phase mod 2π, duration).
nlohmann::json system_points_json(const LinearSystem& sys, const std::vector<SystemSwitchingPoint>& points);
// The system as a branch's JSON carries it (matrices per domain, forcing, omega, contacts).
nlohmann::json system_json(const LinearSystem& sys);
// A branch as continue --json writes it (`start` the index of its start point), and its ends as
// continue's text lists them ("  up end:   EVENT at P = V (located to B); DETAIL; beyond: ...").
nlohmann::json branch_json(const LinearSystem& sys, const SystemBranch& b, std::size_t start);
void print_branch_ends(std::ostream& out, const SystemBranch& b);

// The scene's [initial] state at each system a sweep or an atlas visits (its belt speeds at that value).
SystemStart scene_start(const SystemScene& scene);

// The orbit of `structure` (a joint word; empty: the simulated steady state's) with N periods
// (nullopt: 1, or the steady state's), seeded by the n-DOF simulator from the scene's [initial].
// Prints text or JSON; returns 0 for an admissible orbit, 1 otherwise (the reason on stderr).
// With `plot`, the orbit's motion over two of its periods is drawn there (system_plot.hpp).
int solve_several(const SystemScene& scene, const std::string& path, const std::string& structure, std::optional<int> periods,
                  double tolerance, bool json, const std::string& plot = "", const PlotOptions& po = {});

// stickslip continue on a scene of several masses (docs/several-masses.md, "Continuation"): the
// orbit of `structure` (empty: the simulated steady state's), seeded as solve seeds it, continued
// in `param` (omega, V, contactK.V, ...) from its value in the scene (or `from`).
struct SystemContinueRequest {
  std::string structure{}, param{};
  std::optional<int> periods{};
  std::optional<double> from{}, to{};
  Direction direction = Direction::both;
  double tolerance = 1e-10;
  std::string csv{}, plot{};  // the branch as CSV (one row per point) and its figure
  PlotOptions plot_options{};
};
int continue_several(const SystemScene& scene, const std::string& path, const SystemContinueRequest& request, bool json);

// Whether `path` holds a branch of several masses (continue --json on such a scene: "system").
bool is_system_branch(const std::string& path);
// continue --restart FILE:LABEL from such a branch: the label's unknowns and parameter value on
// the system it carries, checked in the equations, continued in the branch's parameter
// (request: direction, --to, --tol, --csv, --plot; its structure, param, from, periods unused).
int restart_several(const std::string& path, const std::string& label, const SystemContinueRequest& request, bool json);

}  // namespace stickslip::cli
