// Steady sliding continued in one parameter. Its equilibrium has a closed form (sliding.hpp), so
// the branch is evaluated exactly at `points` values of the parameter; between neighbours where
// the effective damping changes sign (with positive stiffness) a Hopf point is located by
// bracketing root finding (TOMS 748) to `tolerance`, and where the stiffness changes sign a
// saddle-node (a real eigenvalue through 0). Crossings closer together than the spacing of the
// points can pair up unseen; the branch says how densely it looked.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stickslip/observer.hpp"
#include "stickslip/sliding.hpp"

namespace stickslip {

struct SlidingOptions {
  Param param = Param::V;
  double from = 0.0, to = 1.0;
  int points = 401;           // evaluated values, evenly spaced, ends included
  double tolerance = 1e-10;   // events located to |Δparameter| ≤ this
  ProgressObserver progress;  // may stop the run

  bool is_valid(std::string* why) const;
};

enum class SlidingEventKind {
  hopf,         // a complex pair crosses the imaginary axis: an NM (pure-slip) cycle is born
  saddle_node,  // a real eigenvalue crosses 0 (a softening spring's fold)
  ceases,       // steady sliding stops existing (the belt stops, or the spring cannot balance)
};
const char* sliding_event_name(SlidingEventKind k);

struct SlidingEvent {
  SlidingEventKind kind = SlidingEventKind::hopf;
  double value = 0.0;    // of the parameter
  double bracket = 0.0;  // width of the final bracket
  SteadySliding at;      // the equilibrium there
  bool subcritical = false;  // hopf: ℓ1 > 0 (the cycle lives on the stable side)
  std::string beyond;        // the structure born there ("NM" at a Hopf point)
  std::string detail;
};

struct SlidingPoint {
  double value = 0.0;
  std::optional<SteadySliding> sliding;  // nullopt where none exists
};

enum class SlidingEnd { finished, observer };

struct SlidingBranch {
  Param param = Param::V;
  std::vector<SlidingPoint> points;
  std::vector<SlidingEvent> events;
  SlidingEnd end = SlidingEnd::finished;
  double spacing = 0.0;  // between evaluated values
};

// Throws InputError for invalid options or parameters other than the continued one.
SlidingBranch continue_sliding(const Parameters& p, const SlidingOptions& options);

}  // namespace stickslip
