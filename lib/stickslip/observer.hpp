// Watching and stopping a long run, in the manner of Boost.Odeint's observers and BifurcationKit's
// continuation iterator. A run calls its observers now and then (at least every ~100 ms of work, so
// that a stop request is honoured within a second): `progress` with the share done and a line of
// news, and, where a run has natural steps (a branch point, a switching point), a typed observer
// with that step. An observer that returns Control::stop ends the run early; the run then ends
// normally, keeps what it found so far, and says in its result (by an enum, not by text) that it
// was stopped.
#pragma once

#include <cmath>
#include <functional>
#include <string_view>

namespace stickslip {

enum class Control { go, stop };

struct Progress {
  double fraction = NAN;   // share of the run done, in [0, 1]; NaN when unknown
  std::string_view news{};   // one line of what just happened; may be empty
};

using ProgressObserver = std::function<Control(const Progress&)>;

// Calls the observer if there is one; true when it asks to stop.
inline bool stop_requested(const ProgressObserver& observer, double fraction, std::string_view news = {}) {
  return observer && observer(Progress{fraction, news}) == Control::stop;
}

}  // namespace stickslip
