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
#include "stickslip/no_contact.hpp"
#include "stickslip/observer.hpp"

namespace stickslip {

struct AtlasOptions {
  Param param = Param::omega;
  ContinuationOptions continuation{};  // param and bounds are set by the atlas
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
  ProgressObserver progress{};

  bool is_valid(std::string* why) const;
};

struct AtlasBranch {
  Branch branch{};
  std::string origin{};  // how it was found: "simulation at omega = 4", "beyond grazing at ..."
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
  std::string what{};     // e.g. "(20)^k, k >= 12", "not settled"
  std::string evidence{};  // the members found and where, or the simulations seen there
};

// A doubling of a period-doubling cascade: where the orbit of `structure` doubles.
struct Doubling {
  Structure structure{};  // the orbit that doubles (its doubled orbit is the word twice, N doubled)
  double value = 0.0;     // the located period-doubling point
  double bracket = 0.0;   // its final bracket in the parameter
  // Located on the branch of `structure` (its period-doubling point), or, where that branch is not
  // in the atlas, as the birth of the doubled orbit's branch (which ends there).
  bool on_own_branch = true;
};

// Why a cascade was left where it was.
enum class CascadeEnd {
  depth_limit,  // the next doubled word is longer than max_word
  window,       // the next doubling lies beyond the range (or its orbit was not sought beyond it)
  step_limit,   // the continuation's step limit, or the atlas's budget of simulation steps
  branch_limit, // the atlas stopped at its branch limit
  not_found,    // the simulation beyond the last doubling did not settle on the doubled orbit
  ended,        // the last member's branch ends at an event without doubling: the cascade is finite
};
std::string cascade_end_name(CascadeEnd e);  // "depth limit", "window", ...

// A period-doubling cascade the atlas followed: a chain of branches, each the doubled orbit of the
// one before, and the doublings located along it.
struct Cascade {
  Structure first{};                // the chain's first member, w (its members are w^(2^k))
  std::vector<Doubling> doublings{};  // in the chain's order
  // The Feigenbaum ratios of consecutive doublings, δ_k = (v_k - v_(k-1)) / (v_(k+1) - v_k) for
  // k = 1 .. n-2 (v_0 the first doubling), each with a bound on its error from the doublings'
  // (each its bracket, at least the continuation's location tolerance).
  std::vector<double> ratios{}, ratio_errors{};
  CascadeEnd end = CascadeEnd::ended;
  // Where it was left, in the atlas's family notation: "(21201)^(2^k), k >= 3, unresolved", or
  // "ends at (21201)^4, N = 8"; and why, in one sentence.
  std::string left{}, why{};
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
  Parameters params{};
  std::vector<AtlasBranch> branches{};  // ordered by their lower end
  std::vector<Event> events{};          // terminal events of all branches, ordered, one per location
  std::vector<Unresolved> unresolved{};  // ordered
  // Where the motion was seen to stay off y = V: NM samples at most `resolution` apart (see above).
  std::vector<std::pair<double, double>> no_contact{};
  // The NM orbits there (no_contact.hpp): each stretch's orbit solved at its middle and
  // continued to its first touch of y = V (a grazing) or the range's ends.
  std::vector<NoContactBranch> no_contact_branches{};
  std::vector<Cascade> cascades{};      // the period-doubling cascades, by their first doubling
  std::vector<std::string> notes{};     // what was tried and did not lead anywhere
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

// What the atlas did beyond a period doubling of `structure` at `value` (the search for its
// doubled orbit by simulation): the cascade's reason where no doubled branch was found.
struct DoublingSearch {
  Structure structure{};
  double value = 0.0;
  CascadeEnd end = CascadeEnd::not_found;  // window, step_limit or not_found
  std::string what{};                      // "the simulation at d2 = -1.7 did not settle", ...
};
// The cascades of an atlas's branches (map_range fills Atlas::cascades with them). `tolerance` is
// the continuation's, within which two located values are one point.
std::vector<Cascade> find_cascades(const Atlas& a, std::size_t max_word, double tolerance,
                                   const std::vector<DoublingSearch>& searches);

// Throws InputError for invalid parameters, range or options, or a start longer than max_word.
Atlas map_range(const Parameters& p, std::pair<double, double> range, const AtlasOptions& options = {},
                const std::optional<Structure>& start = std::nullopt);

}  // namespace stickslip
