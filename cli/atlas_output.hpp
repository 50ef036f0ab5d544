// The atlas as the paper's Table 1 (Markdown, CSV, JSON, text), and side by side with the
// paper's own Table 1 (tests/reference/table1.csv, table1-events.csv).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "stickslip/atlas.hpp"

namespace stickslip::cli {

// SB (sliding: stick onset or vanishing, flight vanishing, an interrupted or failed stick) or GB
// (grazing, including a stick that vanishes between two equal flights, which then touch y = V).
std::string paper_kind(const Structure& s, const Event& e);

std::string atlas_end_name(AtlasEnd e);
nlohmann::json atlas_json(const Atlas& a);
void write_atlas_csv(const std::string& path, const Atlas& a, const nlohmann::json& provenance);
// The table in the paper's form: structure, intervals, grazing and sliding bifurcations.
std::string atlas_markdown(const Atlas& a);
void print_atlas(std::ostream& os, const Atlas& a);
// A Feigenbaum ratio with the decimals its error bound leaves certain: "1.3309 (±3e-05)".
std::string ratio_text(double ratio, double error);

// The paper's Table 1 as read from its two reference CSV files (table1.csv, table1-events.csv).
struct PaperInterval {
  std::string structure;  // as printed; a family such as "(20)^k" contains 'k'
  std::string low_text, high_text;
  double low = 0.0, high = 0.0;
};
struct PaperEvent {
  std::string kind;  // SB or GB
  std::string low_text, high_text, between;
  double low = 0.0, high = 0.0;
};
struct PaperTable {
  std::vector<PaperInterval> intervals;
  std::vector<PaperEvent> events;
};
// Reads and checks both files before anything is computed: every row has its columns, numbers
// are numbers, structures parse. Throws InputError "--compare FILE:LINE: ...".
PaperTable read_paper_table(const std::string& table1, const std::string& events);

// The paper's Table 1 against the atlas: for each printed interval, ours and whether they agree
// within one unit of the paper's third decimal (with, for each disagreement, what the simulator
// shows between the two values); for each printed event, ours and its kind.
std::string compare_with_paper(const Atlas& a, const PaperTable& paper);

}  // namespace stickslip::cli
