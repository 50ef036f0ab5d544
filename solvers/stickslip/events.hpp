// Events along a branch, in the manner of Drake's witness functions: each is a smooth scalar
// function of the branch point, positive while the orbit keeps its structure (or on one side of a
// local bifurcation), located where it changes sign; the payload says what happened where and
// which structure lies beyond (rewrite.hpp).
//   stick-onset       at a crossing, the force that decides it reaches zero (Eq. 40)
//   stick-vanishing   a stick's duration reaches zero
//   flight-vanishing  a flight's duration reaches zero
//   grazing           a flight's interior minimum of ±(y - V) reaches zero (Eqs. 44-45), or its
//                     arrival becomes tangential
//   inadmissible      a stick is interrupted (a force reaches zero inside it: 0 -> 0β0), or a
//                     stick's start fails (the force towards Ω_β reaches zero where a flight
//                     arrives: α0 -> αβ0); other admissibility failures are caught by bisecting
//                     the admissibility check itself
//   fold              the branch turns back in the parameter
//   period-doubling   det DP + tr DP + 1 = 0 (Eq. 64)
//   saddle-node       det DP - tr DP + 1 = 0 (Eq. 65) without a fold
//   neimark-sacker    det DP = 1 with |tr DP| < 2 (a complex pair on the unit circle; a zero of
//                     det DP - 1 with real eigenvalues is a neutral saddle and is not reported)
//   range-end         the parameter reached a bound
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/equation_system.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/stability.hpp"
#include "stickslip/structure_powers.hpp"

namespace stickslip {

// Which way along a branch: the parameter increasing (up) or decreasing (down), or both ways.
enum class Direction { up, down, both };

enum class EventKind {
  stick_onset,
  stick_vanishing,
  flight_vanishing,
  grazing,
  inadmissible,
  fold,
  period_doubling,
  saddle_node,
  neimark_sacker,
  range_end,
};

std::string_view event_kind_name(EventKind k);
// Whether the event ends the orbit's structure (and so the branch in that direction).
bool is_terminal(EventKind k);
// Among structural events found at one place, the specific ones first (lower first): a vanishing
// stick and its start's lost margin are the same event seen twice, and a segment that vanishes
// makes its neighbours' junctions tangential.
int event_priority(EventKind k);

// How a function's zero shows between two consecutive values: a structural function leaves its
// positive values (falling); a test function of a local bifurcation changes sign either way.
enum class Trigger { falling, crossing };

// An event function, as data (Drake's witness functions): the scalar's kind and where it looks,
// a description, its trigger, and the payload, the structure beyond its zero.
struct EventFunction {
  EventKind kind = EventKind::range_end;
  std::size_t where = 0;  // the map (or the junction after it) the function watches
  std::string detail{};   // "the stick P0 (map 2)" and so on
  bool at_end = false;    // a grazing at the flight's end point (its arrival), not inside
  bool at_start = false;  // a grazing at the start of a flight after a stick: its exit's rate reaches 0
  int beta = 0;           // for the inadmissible kinds: the domain whose force reaches zero
  std::optional<Structure> next{};  // the structure beyond the zero, when a rewrite names one
  // A vanishing map that leaves one lone flight: beyond, the flight no longer reaches y = V and
  // the orbit is NM (no_contact.hpp), which is no word of the grammar.
  bool beyond_no_contact = false;
  Trigger trigger = Trigger::falling;

  // The one trigger rule: whether the function has a zero between consecutive values `before`
  // and `after`. The stability test functions (det DP ± tr DP + 1, det DP - 1) also change sign
  // through a pole, where DP is unbounded (a segment's end turning tangential): only a change
  // between moderate values, below kPole, is a zero.
  bool triggered(double before, double after) const;
  static constexpr double kPole = 1e4;
};

// The event function of `kind` at `where`, its trigger and payload filled in for structure s.
EventFunction event_function(const Structure& s, EventKind kind, std::size_t where, std::string detail, bool at_end = false,
                             int beta = 0, bool at_start = false);

class EventMonitor {
 public:
  explicit EventMonitor(const Structure& s);
  const std::vector<EventFunction>& functions() const { return functions_; }

  // Every function's value at a branch point: the system at its parameters, the unknowns, and the
  // tangent's parameter component (for folds); `st` receives the stability computed on the way,
  // or the caller's `known` one at this point (from a Jacobian it already has).
  void evaluate(const EquationSystem& sys, const Eigen::VectorXd& u, double tangent_lambda, Eigen::VectorXd& g,
                Stability* st = nullptr, const Stability* known = nullptr) const;
  // Function i's value alone, equal to evaluate()'s g[i].
  double evaluate_one(const EquationSystem& sys, const Eigen::VectorXd& u, double tangent_lambda, std::size_t i) const;

  // The structure beyond function i's zero, when a rewrite names one.
  const std::optional<Structure>& next_structure(std::size_t i) const { return functions_[i].next; }

 private:
  struct Maps;
  double value(const EventFunction& f, const EquationSystem& sys, const Eigen::VectorXd& u, double tangent_lambda,
               Maps& maps, const Stability& st) const;
  Structure s_;
  std::vector<EventFunction> functions_;
};

// The grazing function of flight k inside (Eqs. 44-45), continuous along branches and curves:
// its smallest interior minimum of ±(y - V), by F/rate, capped at 1. A minimum that comes in
// through an end of the flight (FlightMap::Minimum) is that end's own tangency, decided by the
// end's own function (the stick onset of the junction before, the grazing at arrival, the
// tangential exit below): it is left out, so that the clearance does not jump to 0 where it appears.
double inside_clearance(const EquationSystem& sys, const FlightMap& flight, const Eigen::VectorXd& u, std::size_t k);
// The grazing function of flight k at its start after a stick: the exit force's rate there,
// σ dF_α/dt = G''(0), by F times the fastest rate, capped at 1. Where it passes through 0 with G
// convex at the start (G''' > 0) a minimum comes in through the start; where G is concave the
// flight is a short arch whose rate vanishes only with it (a flight vanishing): 1 there.
double tangential_exit(const EquationSystem& sys, const FlightMap& flight, const Eigen::VectorXd& u, std::size_t k);

// An event located on a branch: the function that vanished (its detail may say more), and where.
struct Event : EventFunction {
  double value = 0.0;          // the parameter there
  double bracket = 0.0;        // |Δparameter| of the final bracket
  Eigen::VectorXd unknowns{};    // the orbit there
  Direction direction = Direction::up;  // found continuing up or down
};

// The vanishing of the stick that the stick start of event e (inadmissible, α0 → αβ0) begins, at
// e's orbit: where that stick keeps no length along the event's whole curve (s = b), the two
// functions vanish together and the boundary is the stick's vanishing, as a branch end names it.
// Nullopt for any other event.
std::optional<Event> stick_vanishing_twin(const Structure& s, const Event& e);

// The orbit of the structure beyond event e, at the event: e's orbit rewritten as its word is
// (a zero-length segment inserted at the junction, the grazing point or the stick's touch; a
// vanished segment removed), with sys the system of the event's structure at the event's
// parameters. Nullopt when the event names no structure (or for period doubling, whose doubled
// orbit branches off instead of continuing this one).
std::optional<std::pair<Structure, Eigen::VectorXd>> orbit_beyond(const EquationSystem& sys, const Event& e);

// Whether the stick that a stick onset e begins starts with zero length, so that the structure
// beyond continues the branch. The crossing into Ω_β fails where the static force S_β reaches 0;
// the stick beyond ends at once only if S_β then moves out of the stick region (rises for β = 1,
// falls for β = 2). With static friction equal to kinetic the crossing itself needs that; above
// kinetic it need not hold, and the stick that begins lasts a finite time: the transition is
// discontinuous and what lies beyond is found by simulation, not named.
bool continuous_stick_onset(const EquationSystem& sys, const Event& e);

// An orbit of a structure repeated k times (structure_powers) that repeats after its first
// size()/k maps: each switching point equal to the one a block of size()/k maps before it, its
// phase advanced by the block's share of the period (2πN/k, or Θ/k unforced), to `tolerance`
// (relative to the displacement scale for x, in radians for phases). It is the orbit of the root structure
// traversed k times: that structure and the first block's unknowns, for the largest such k.
struct ReducedOrbit {
  Structure structure{};
  Eigen::VectorXd unknowns{};
  std::size_t repeats = 1;
};
std::optional<ReducedOrbit> reduced_orbit(const EquationSystem& sys, const Eigen::VectorXd& u, double tolerance = 1e-7);
// The root structure when u, an orbit of a structure repeated twice (w^2, N = 2 N0), lies at the
// period doubling of w's orbit: its two halves near one orbit of w, solved there, whose
// det DP + tr DP + 1 vanishes. A doubled orbit's branch is born there and turns back (a fold
// of its own branch that is the period doubling of the root's).
std::optional<Structure> doubling_of_root(const EquationSystem& sys, const Eigen::VectorXd& u);

}  // namespace stickslip
