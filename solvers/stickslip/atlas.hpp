// The atlas: every branch over a parameter range, found unattended. It starts from the
// simulator's steady states at the range's ends, continues each branch, and at every terminating
// event takes the structure beyond (the event's rewrite), builds its orbit at the event (a
// zero-length segment inserted, or a vanished one removed: orbit_beyond), steps off along the
// direction in which the new segment grows, and continues it. Where the branches found leave a
// gap, or an event names no structure, it simulates there and starts again from what it finds.
// Coexisting branches are kept; period doublings are followed onto the doubled orbit; families
// whose words grow without bound stop at a maximum word length and are reported as unresolved.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/continuation.hpp"
#include "stickslip/observer.hpp"

namespace stickslip {

struct AtlasOptions {
  Param param = Param::omega;
  ContinuationOptions continuation;  // param and bounds are set by the atlas
  std::size_t max_word = 24;         // the longest structure followed (maps)
  double simulate_periods = 400.0;   // simulations that seed branches
  int max_branches = 200;
  int gap_rounds = 4;                // rounds of simulating in the gaps left
  double min_gap = 1e-7;             // relative gap width ignored
  bool follow_period_doubling = true;
  // Called now and then with the share of the range covered and a line of news; may stop the run.
  ProgressObserver progress;

  bool is_valid(std::string* why) const;
};

struct AtlasBranch {
  Branch branch;
  std::string origin;  // how it was found: "simulation at omega = 4", "beyond grazing at ..."
};

struct Unresolved {
  double low = 0.0, high = 0.0;
  std::string what;      // e.g. "(20)^k, k >= 12"
  std::string evidence;  // the members found and where
};

struct Atlas {
  Param param = Param::omega;
  double from = 0.0, to = 0.0;
  Parameters params;
  std::vector<AtlasBranch> branches;  // ordered by their lower end
  std::vector<Event> events;          // terminal events of all branches, ordered, one per location
  std::vector<Unresolved> unresolved;
  std::vector<std::pair<double, double>> no_contact;  // where the motion stays off y = V
  std::vector<std::string> notes;     // what was tried and did not lead anywhere
  double time_ms = 0.0;
  int simulations = 0;
};

// The paper's two kinds of event: "GB" (a grazing bifurcation: a flight touches y = V, which
// includes a stick vanishing between two equal flights, or leaving a lone flight, since the flight
// that remains touches y = V) or "SB" (a sliding bifurcation: stick onset or vanishing, a flight
// vanishing, a stick interrupted or failing to start), for event e on a branch of s.
std::string sliding_or_grazing(const Structure& s, const Event& e);

// Throws InputError for invalid parameters, range or options.
Atlas map_range(const Parameters& p, std::pair<double, double> range, const AtlasOptions& options = {},
                const std::optional<Structure>& start = std::nullopt);

}  // namespace stickslip
