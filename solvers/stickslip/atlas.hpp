// The atlas: every branch over a parameter range, found unattended. It starts from the
// simulator's steady states at the range's ends, continues each branch, and at every terminating
// event takes the structure beyond (the event's rewrite), builds its orbit at the event (a
// zero-length segment inserted, or a vanished one removed: orbit_beyond), steps off along the
// direction in which the new segment grows, and continues it. Where the branches found leave a
// gap, or an event names no structure, it simulates there and starts again from what it finds.
// Coexisting branches are kept; period doublings are followed onto the doubled orbit; families
// whose words grow without bound stop at a maximum word length and are reported as unresolved.
//
// What lies between the branches is claimed only where it was seen. The stretches no branch
// covers are sampled by simulation until neighbouring samples are `resolution` apart; a stretch is
// NM ("no motion reaches y = V") only between samples whose motion was seen to stay off y = V
// (or such a sample and a branch end) at most that far apart. Everything else is unresolved, with
// the reason: a simulation that keeps touching y = V without settling (even when repeated
// longer), a mass that sticks for good, a structure whose branch could not be followed, or a
// stretch left unsampled when the budget of simulated periods ran out.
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
  // Stretches without a branch are sampled until neighbouring samples are this close: a share of
  // the range (of its logarithm when the range is positive).
  double resolution = 1.0 / 64.0;
  int longer_tries = 1;                  // an unsettled simulation is repeated this often, 4 times longer each time
  // All of the atlas's simulations together, in steps of the fastest time scale (bounds its work:
  // about a minute and a half at the worst; steps_per_period, simulator.hpp).
  double max_simulation_steps = 2e8;
  // Called now and then with the share of the range covered and a line of news; may stop the run.
  // It is passed on to the simulations and continuations the atlas runs.
  ProgressObserver progress;

  bool is_valid(std::string* why) const;
};

struct AtlasBranch {
  Branch branch;
  std::string origin;  // how it was found: "simulation at omega = 4", "beyond grazing at ..."
};

// Why a stretch is unresolved.
enum class UnresolvedKind {
  long_words,  // a family of ever longer words, cut at the maximum word length
  unsettled,   // a simulation there keeps touching y = V without settling
  stuck,       // the mass sticks to the belt for good (steady sliding is not followed)
  unfollowed,  // a simulation settles on a structure whose branch could not be followed
  unsampled,   // not sampled to the resolution (the budget ran out, or the run was stopped)
};
std::string unresolved_kind_name(UnresolvedKind k);

struct Unresolved {
  double low = 0.0, high = 0.0;
  UnresolvedKind kind = UnresolvedKind::unsampled;
  std::string what;      // e.g. "(20)^k, k >= 12", "not settled"
  std::string evidence;  // the members found and where, or the simulations seen there
};

// How an atlas ended.
enum class AtlasEnd {
  complete,      // everything was followed and sampled
  stopped,       // the observer stopped it; what was found is kept
  branch_limit,  // max_branches branches were found before the end
};

struct Atlas {
  Param param = Param::omega;
  double from = 0.0, to = 0.0;
  Parameters params;
  std::vector<AtlasBranch> branches;  // ordered by their lower end
  std::vector<Event> events;          // terminal events of all branches, ordered, one per location
  std::vector<Unresolved> unresolved;  // ordered
  // Where the motion was seen to stay off y = V: NM samples at most `resolution` apart (see above).
  std::vector<std::pair<double, double>> no_contact;
  std::vector<std::string> notes;     // what was tried and did not lead anywhere
  double time_ms = 0.0;
  int simulations = 0;
  double simulated_periods = 0.0;     // of all its simulations together
  double simulation_steps = 0.0;      // their work, in steps (see max_simulation_steps)
  double resolution = 0.0;            // the options' resolution, which NM stretches are sampled to
  AtlasEnd end = AtlasEnd::complete;
  // Whether anything was mapped: a branch or an NM stretch.
  bool empty() const { return branches.empty() && no_contact.empty(); }
};

// The paper's two kinds of event: "GB" (a grazing bifurcation: a flight touches y = V, which
// includes a stick vanishing between two equal flights, or leaving a lone flight, since the flight
// that remains touches y = V) or "SB" (a sliding bifurcation: stick onset or vanishing, a flight
// vanishing, a stick interrupted or failing to start), for event e on a branch of s.
std::string sliding_or_grazing(const Structure& s, const Event& e);

// Throws InputError for invalid parameters, range or options, or a start longer than max_word.
Atlas map_range(const Parameters& p, std::pair<double, double> range, const AtlasOptions& options = {},
                const std::optional<Structure>& start = std::nullopt);

}  // namespace stickslip
