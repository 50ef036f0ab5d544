// Branches as text, JSON, CSV and the paper's Fig. 13/14 panels (shared by continue and atlas).
#pragma once

#include <functional>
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
// An orbit measure as the y quantity of Fig. 13's lower panel (--measure NAME): its JSON key
// (branch_io.hpp's "measures"), its axis label and its field.
struct MeasureChoice {
  const char* key;
  const char* label;
  double OrbitMeasures::* field;
};
// The choices, in the JSON's order (the names of MODELS.md's "measures"; docs/guide.md).
const std::vector<MeasureChoice>& measure_choices();
// "period, max_x, max_v, amplitude, max_force, dissipated, stick_fraction".
std::string measure_names();
// The choice named `name`; throws InputError "COMMAND: --measure NAME: ... one of ..." otherwise.
const MeasureChoice& measure_choice(const std::string& command, const std::string& name);
// With `measure`, the lower switching panel draws that measure of each branch point (one curve a
// branch) instead of the switching displacements.
std::string plot_branches(const std::string& path, const std::vector<Branch>& branches, const std::string& param,
                          const std::string& title, Panels panels = Panels::all, const PlotOptions& plot = {},
                          const MeasureChoice* measure = nullptr);

// Curves y_j(point) of every branch for a panel drawn elsewhere (fig12's clouds), split by
// stability (stable solid, unstable dashed) in the structures' `colours`: their plot clauses
// (", "-separated, untitled: the caller's legend names the structures) and data files named
// from `stem`. A NaN y_j breaks its curve.
struct BranchCurves {
  std::string clauses;
  std::vector<PlotData> data;
  bool unstable = false;  // a dashed stretch is drawn
};
BranchCurves branch_curves(const std::vector<Branch>& branches, const std::string& stem,
                           const std::function<std::vector<double>(const Branch&, const BranchPoint&)>& ys, StructureColours& colours);

}  // namespace stickslip::cli
