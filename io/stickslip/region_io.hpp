// A region map as data: the document of `stickslip regions --json` (without its provenance),
// which the program writes and Python's RegionMap.to_dict() returns.
#pragma once

#include <nlohmann/json.hpp>

#include "stickslip/regions.hpp"

namespace stickslip {

// The window, every event curve with its points, the labels, the codimension-two points, the
// island lines and unresolved cells, the check (when run) and the time.
nlohmann::json region_map_json(const RegionMap& m);

}  // namespace stickslip
