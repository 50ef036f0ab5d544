// A branch as data: JSON (the program's `continue --json`) and CSV (`continue --csv`), with every
// point's switching points, durations, eigenvalues and stability, and the events that end it.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "stickslip/continuation.hpp"
#include "stickslip/orbit_measures.hpp"
#include "stickslip/switching.hpp"

namespace stickslip {

// Ωt reduced to [0, 2π).
double reduced_phase(double phase);

// A branch's special points, labelled as AUTO labels them: EP an end of the branch (its first and
// last points: a structural event, a bound, or the start of a branch continued one way), LP a
// fold, PD a period doubling, SN a saddle-node, NS a Neimark-Sacker point; numbered per type in
// branch order (EP1 the lower end, EP2 the upper). There is no BP: branch points are not detected.
struct BranchLabel {
  std::string label{};             // "EP1"
  std::size_t point = 0;           // its index in Branch::points
  std::optional<EventKind> kind{};  // the event there (none at an end that is the start)
};
// The type of an event's label: "LP", "PD", "SN", "NS", "EP" for the terminal ones.
std::string_view label_type(EventKind k);
// The labels in branch order. `numbers` continues the numbering of earlier branches (an atlas
// labels its branches as one run: EP1 ... EP2n); it is updated.
std::vector<BranchLabel> branch_labels(const Branch& b, std::map<std::string, int>* numbers = nullptr);
// {"label", "event", "value", "point", "word", "unknowns"}: unknowns as solved (phases not
// reduced), in the rotation of the branch's structure that `word` spells (Structure::word(); the
// branch's "structure" is the canonical rotation, Structure::str(), which may be another).
nlohmann::json label_json(const Branch& b, const BranchLabel& l);

// A labelled point read back from a branch output (continue's JSON, or atlas's, whose branches
// carry their labels): what `continue --restart FILE:LABEL` starts from.
struct RestartPoint {
  Structure structure{};
  Param param = Param::omega;
  Parameters params{};  // with param at the point's value
  Eigen::VectorXd unknowns{};
  std::string label{};
  std::optional<EventKind> kind{};
  // A label of an NM branch (its "word" is "NM"): `structure` is unset and `unknowns` are the NM
  // unknowns z (no_contact_system.hpp) of that domain and N; the caller checks and continues them.
  bool no_contact = false;
  int domain = 0, periods = 1;
  std::string event_name{};  // the end's name as written (NM ends are no EventKind)
  // Where on its branch: the label's point, the branch's points and its start (0 where not written).
  std::size_t point = 0, points = 0, start = 0;
  // The neighbouring point towards the start (unknowns with the label's phase origin, value), for
  // a fold's turn back; none for a branch of one point.
  std::optional<std::pair<Eigen::VectorXd, double>> towards_start{};
};
// The switch a restart's label offers (switching.hpp): its event, which end it is (the first
// point the down end, the last the up end), and a fold's neighbour towards the branch's start
// (an atlas branch, which writes no start, counts as reached from its lower end).
SwitchStart switch_start(const RestartPoint& r);
// Throws InputError naming the file and what is wrong in one line: no such file, not JSON, no
// labelled points, no such label (with the labels there are), or an orbit that does not solve
// its structure's equations to kRestartResidual. Files written before labels carried their
// "word" are read in the rotation whose equations the unknowns solve.
RestartPoint read_restart(const std::string& path, const std::string& label);
// The scaled residual of the point's unknowns in its structure's equations, and the most a
// restart accepts (points are corrected to 1e-11 at the branch's start scales; the scales at the
// point differ by the parameter's change).
double restart_residual(const RestartPoint& r);
inline constexpr double kRestartResidual = 1e-6;

// A branch read back from its JSON: a branch_json document (continue --json), or one branch of
// an atlas document (atlas --json; `doc` the whole document, which holds the parameter and the
// parameters). Switching phases are the written (reduced) first phase plus the durations; a
// labelled point carries its label's unknowns as solved. DP is not written: each point's
// stability has its eigenvalues and stable, DP the identity. An event's next structure has the
// branch's N (2N after a period doubling). Throws InputError naming what is missing.
Branch branch_from_json(const nlohmann::json& branch, const nlohmann::json& doc);
// The parameters as parameters_json and flows_json wrote them.
Parameters parameters_from_json(const nlohmann::json& parameters, const nlohmann::json& flows);
// An event kind by its name (event_kind_name), or none.
std::optional<EventKind> event_kind_from_name(const std::string& name);

// One event: direction, kind, value, bracket, the structure beyond, detail.
nlohmann::json event_json(const Event& e);
// {"structure", "periods", "param", "parameters", "flows", "range", "start", "ends", "events",
//  "unstable", "labels": [label_json], "points": [{"value", "label" (where one is), "points":
//  [{map, x, phase, duration}], "eigenvalues", "stable", "measures"}], "summary"}; phases reduced to [0, 2π).
// One point of a branch as `continue --json` writes it: the value, the period, the switching
// points with their durations, the eigenvalues and the stability.
nlohmann::json point_json(const Branch& b, const BranchPoint& p);
// A branch point's orbit measures (orbit_measures.hpp) at its value, and as JSON: {"period",
// "max_x", "max_v", "amplitude", "max_force", "dissipated", "stick_fraction"}.
OrbitMeasures point_measures(const Branch& b, const BranchPoint& p);
nlohmann::json measures_json(const OrbitMeasures& m);
// `numbers` as for branch_labels: a document of several branches numbers its labels as one run.
nlohmann::json branch_json(const Branch& b, std::map<std::string, int>* numbers = nullptr);
// Header "<param>,stable,abs_l1,abs_l2,re_l1,re_l2,map0,x0,phase0,...,period,max_x,max_v,
// amplitude,max_force,dissipated,stick_fraction,label" (the measures: point_measures), one row per point,
// in branch order, numbers to 15 digits, the label where the point has one (else empty). The
// stream is checked by the caller. Nothing but the header and rows, so that numpy, pandas and
// gnuplot read it as it is; the program writes the provenance beside it (FILE.provenance.json).
void write_branch_csv(std::ostream& out, const Branch& b);

}  // namespace stickslip
