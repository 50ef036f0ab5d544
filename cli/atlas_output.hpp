// The atlas as the paper's Table 1 (Markdown, CSV, JSON, text), and side by side with the
// paper's own Table 1 (tests/reference/table1.csv, table1-events.csv).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "stickslip/atlas.hpp"

namespace stickslip::cli {

// SB (sliding: stick onset or vanishing, flight vanishing, an interrupted or failed stick) or GB
// (grazing, including a stick that vanishes between two equal flights, which then touch y = V).
std::string paper_kind(const Structure& s, const Event& e);

nlohmann::json atlas_json(const Atlas& a);
void write_atlas_csv(const std::string& path, const Atlas& a);
// The table in the paper's form: structure, intervals, grazing and sliding bifurcations.
std::string atlas_markdown(const Atlas& a);
void print_atlas(std::ostream& os, const Atlas& a);

// The paper's Table 1 against the atlas: for each printed interval, ours and whether they agree
// within one unit of the paper's third decimal; for each printed event, ours and its kind.
// `table1` and `events` are the paths of the two reference CSV files. `why` receives, for each
// disagreement, what the simulator shows between the two values.
std::string compare_with_paper(const Atlas& a, const std::string& table1, const std::string& events);

}  // namespace stickslip::cli
