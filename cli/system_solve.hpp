// stickslip solve on a scene of several masses (docs/several-masses.md, "Periodic orbits").
#pragma once

#include <optional>
#include <string>

#include "stickslip/events.hpp"
#include "stickslip/scene.hpp"

namespace stickslip::cli {

// The orbit of `structure` (a joint word; empty: the simulated steady state's) with N periods
// (nullopt: 1, or the steady state's), seeded by the n-DOF simulator from the scene's [initial].
// Prints text or JSON; returns 0 for an admissible orbit, 1 otherwise (the reason on stderr).
int solve_several(const SystemScene& scene, const std::string& path, const std::string& structure, std::optional<int> periods,
                  double tolerance, bool json);

// stickslip continue on a scene of several masses (docs/several-masses.md, "Continuation"): the
// orbit of `structure` (empty: the simulated steady state's), seeded as solve seeds it, continued
// in `param` (omega, V, contactK.V, ...) from its value in the scene (or `from`).
struct SystemContinueRequest {
  std::string structure{}, param{};
  std::optional<int> periods{};
  std::optional<double> from{}, to{};
  Direction direction = Direction::both;
  double tolerance = 1e-10;
};
int continue_several(const SystemScene& scene, const std::string& path, const SystemContinueRequest& request, bool json);

}  // namespace stickslip::cli
