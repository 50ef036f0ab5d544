// The NM and sliding structures on the solve and continue commands (docs/models.md: both are
// structures like any other): their text and JSON reports.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/sliding_branch.hpp"

namespace stickslip {
struct ContinuationOptions;
}

namespace stickslip::cli {

nlohmann::json no_contact_json(const NoContactOrbit& o, const Parameters& p);
nlohmann::json sliding_json(const SteadySliding& e);

// solve --structure NM; exit 0 found, 1 not found (with the reason on stderr).
int solve_no_contact_command(const Scene& scene, bool json, const std::vector<double>& guess, int periods,
                             double tolerance = NoContactOptions{}.tolerance);
// solve --structure sliding (and `stickslip sliding` without --param).
int solve_sliding_command(const Scene& scene, bool json);
// stickslip sliding --param and continue --structure sliding: the branch from o.from to o.to.
int sliding_branch_command(const char* command, const Scene& scene, bool json, SlidingOptions o);
// continue --structure sliding: the sliding branch from the parameter's value to --to.
int continue_sliding_command(const Scene& scene, bool json, const ContinuationOptions& o);
// An NM branch's labels, as a stick-slip branch's (branch_labels): EP at its two ends, named by
// the end's kind; `numbers` continues a document's numbering.
struct NoContactLabel {
  std::string label;
  std::size_t point = 0;
  std::string event;  // no_contact_end_name of the end
};
std::vector<NoContactLabel> no_contact_labels(const NoContactBranch& b, std::map<std::string, int>* numbers);
// {"structure": "NM", "domain", "periods", "param", "ends", "points" (a "label" where one is),
//  "labels": [{"label", "event", "value", "point", "word": "NM", "unknowns": z}]}.
nlohmann::json no_contact_branch_json(const NoContactBranch& b, const Parameters& p, int periods, std::map<std::string, int>* numbers);
// The NM branch through z of (p, domain, N), printed or as JSON (continue --restart FILE:EPn of an NM label).
int continue_no_contact_from(const Parameters& p, bool json, Param param, int domain, int periods, const Eigen::Vector2d& z,
                             std::optional<double> lower, std::optional<double> upper, double tol);
// "located to ..." of end `end` (0 down, 1 up) of b, a branch of sys's structure: on a numeric
// flow a grazing end is re-located at a tighter rtol (no_contact_end_flow_error), so that it
// covers the flow's error.
std::string no_contact_end_accuracy(const NoContactSystem& sys, const NoContactBranch& b, std::size_t end);
// continue --structure NM.
int continue_no_contact_command(const Scene& scene, bool json, Param param, double from, std::optional<double> lower,
                                std::optional<double> upper, double tol, const std::vector<double>& guess, int periods);

}  // namespace stickslip::cli
