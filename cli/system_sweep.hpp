// stickslip sweep on a scene of several masses (docs/several-masses.md, "Sweep").
#pragma once

#include <string>

#include "plot.hpp"
#include "stickslip/scene.hpp"
#include "stickslip/sweep.hpp"

namespace stickslip::cli {

struct SystemSweepRequest {
  std::string param = "omega";
  double from = 0.0, to = 0.0;
  SweepOptions options{};    // points, threads, periods, cloud
  std::string measure = "x";  // the section coordinate the plot draws per DOF: x or v
  std::string csv{}, plot{};
  PlotOptions plot_options{};
};

// Simulates the scene at each value from its [initial] state (belt speeds at each value's V) and
// prints the runs of one steady state (or --json); returns 1 when no simulation settled.
int sweep_several(const SystemScene& scene, const std::string& path, const SystemSweepRequest& request, bool json);

}  // namespace stickslip::cli
