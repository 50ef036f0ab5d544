// Branches as text, JSON, CSV and the paper's Fig. 13/14 panels (shared by continue and atlas).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "stickslip/branch_io.hpp"  // branch_json, event_json, write_branch_csv(ostream)
#include "plot.hpp"
#include "stickslip/continuation.hpp"

namespace stickslip::cli {

void print_branch(std::ostream& os, const Branch& b);
// branch_json with each end's "accuracy" (add_accuracy: on a numeric flow the end re-located).
nlohmann::json branch_json_with_accuracy(const Branch& b);
// The library's CSV into a file written atomically (OutputFile).
void write_branch_csv(const std::string& path, const Branch& b, const nlohmann::json& provenance);
// Panels against the parameter, terminal events as vertical lines: switching phases and
// displacements (the paper's Fig. 13), eigenvalue magnitudes and real parts (Fig. 14), or all
// four. Branches are coloured by structure, stable solid and unstable dashed; events are the
// paper's SB (dashed) and GB (dash-dot) lines, branch ends at them hollow circles. --xrange sets
// the parameter axis, --yrange the switching displacement's (|λ|'s when only eigenvalues are
// drawn). "" on success, else the reason.
// The events that end the branches, one mark per value: GB where any branch grazes there.
std::vector<EventMark> event_marks(const std::vector<Branch>& branches);
enum class Panels { all, switching, eigenvalues };
std::string plot_branches(const std::string& path, const std::vector<Branch>& branches, const std::string& param,
                          const std::string& title, Panels panels = Panels::all, const PlotOptions& plot = {});

}  // namespace stickslip::cli
