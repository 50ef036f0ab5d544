// stickslip atlas on a scene of several masses (docs/several-masses.md, "Atlas").
#pragma once

#include <string>

#include "plot.hpp"
#include "stickslip/scene.hpp"

namespace stickslip::cli {

struct SystemAtlasRequest {
  std::string param = "omega";
  double from = 0.0, to = 0.0;
  double tolerance = 1e-10;
  std::string csv{};   // one row per switching point of every branch point
  std::string plot{};  // a PNG (or svg/pdf) file: the branches as the sweep figure draws them
  PlotOptions plot_options{};
};

// The branches chained over [from, to] (solvers/system_atlas.hpp) as text or --json; returns 1
// when the range is not covered (why on stderr).
int atlas_several(const SystemScene& scene, const std::string& path, const SystemAtlasRequest& request, bool json);

}  // namespace stickslip::cli
