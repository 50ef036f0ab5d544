// The whole diagram of an unforced scene in one parameter (issue 11): steady sliding and its Hopf
// points; from each Hopf point the NM (pure-slip) cycle born there, continued to its first touch of
// y = V (a grazing); beyond that, and from simulations at the ends of the range, the stick-slip
// branches, each continued to its events. Every event is located; every branch says its
// structure, period and stability.
#pragma once

#include <string>
#include <vector>

#include "stickslip/continuation.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/sliding_branch.hpp"

namespace stickslip {

struct SelfExcitedOptions {
  Param param = Param::V;
  double from = 0.0, to = 1.0;
  double tolerance = 1e-10;  // events located to |Δparameter| ≤ this
  int sliding_points = 401;
  ProgressObserver progress;

  bool is_valid(std::string* why) const;
};

struct SelfExcitedAtlas {
  SlidingBranch sliding;
  std::vector<NoContactBranch> cycles;  // NM branches, each from a Hopf point
  std::vector<Branch> stick_slip;       // stick-slip branches
  std::vector<std::string> origins;     // how each stick-slip branch was found
  std::vector<std::string> notes;       // what was tried and not found, and why
  bool stopped = false;                 // the observer stopped it
};

// Half the range of x along an orbit of structure s (flights sampled at 64 points): the
// diagram's amplitude.
double displacement_amplitude(const Structure& s, const Parameters& p, const Eigen::VectorXd& u);

// Throws InputError unless the scene is unforced and the options valid.
SelfExcitedAtlas map_self_excited(const Parameters& p, const SelfExcitedOptions& o);

}  // namespace stickslip
