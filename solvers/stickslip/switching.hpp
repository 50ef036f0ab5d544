// Branch switching at a labelled point (AUTO's ISW = -1), the one mechanism behind
// `continue --restart FILE:LABEL --switch` and Python's continue_branch(restart=, switch=True):
//   PD  onto the doubled orbit: the word squared, N doubled, seeded a small step beyond the
//       doubling from the orbit plus a step along DP's eigenvector of the multiplier -1, solved,
//       and kept only if it is truly doubled (its two halves differ); continued away from the PD;
//   EP  at a structural event onto the structure beyond (the event's next structure, its orbit
//       rewritten from the event's: orbit_beyond), stepped off along the new segment's growth;
//   LP  back from the fold along the side it was reached from, one way.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "stickslip/continuation.hpp"

namespace stickslip {

struct SwitchStart {
  EventKind kind = EventKind::range_end;  // the label's event
  // An end label's end (down at the branch's first point, up at its last): beyond lies that way.
  std::optional<Direction> end{};
  // A fold's neighbour on the side the fold was reached from: (unknowns, parameter value).
  std::optional<std::pair<Eigen::VectorXd, double>> back{};
};

// The branch beyond the label at sys's parameters with its orbit u. Throws InputError where the
// label has no switch (a range end, the start of a one-way branch, SN, NS, an event with no
// structure beyond); a branch that is not ok() (its reason says why) where the switch was tried
// and found nothing. options.direction is decided by the switch.
Branch switch_branch(const EquationSystem& sys, const Eigen::VectorXd& u, const SwitchStart& at, const ContinuationOptions& options);

// The direction (scaled, unit) in which the orbit u2 of s2, at an event, steps off: the
// zero-length segments grow, and the parameter moves `away` (+1 up, -1 down).
Eigen::VectorXd growth_hint(const Structure& s2, const Eigen::VectorXd& u2, double away);

}  // namespace stickslip
