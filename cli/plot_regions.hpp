// The region map of two parameters (the paper's Figs. 15 and 16) drawn from its event curves:
// each region a filled polygon bounded by the curves (Boost.Geometry), coloured by its structure,
// labelled where its label fits inside it without touching another.
#pragma once

#include <string>

#include "plot.hpp"
#include "stickslip/regions.hpp"

namespace stickslip::cli {

// "" on success, else the reason. The window is the map's (regions' own --xrange/--yrange).
std::string plot_region_map(const std::string& path, const RegionMap& m, const std::string& xn, const std::string& yn,
                            const PlotOptions& plot = {});

}  // namespace stickslip::cli
