// The event-driven, exact simulator. It follows the exact flows in Ω1 and Ω2 (flight_map.hpp)
// and the stick on y = V (stick_map.hpp), decides at each boundary arrival between crossing and
// sticking by the force criteria (Eq. 38), ends sticks by Eq. 39, records every switching point
// and detects the steady state. It never uses the equation system of a structure, so it serves
// as the independent check of everything compiled from one.
#pragma once

#include <string>
#include <vector>

#include "stickslip/observer.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

// A state of the oscillator: displacement, velocity, excitation phase Ω t.
struct State {
  double x = 0.0;
  double y = 1.0;
  double phase = 0.0;
};

struct SimulateOptions {
  double periods = 400.0;      // simulated length, in excitation periods (default lets the paper's orbits settle)
  int samples_per_period = 0;  // dense output for plots/CSV; 0 records none
  double tolerance = 1e-9;     // steady state: relative closure of the switching points over a period
  int max_word = 64;           // the longest repeating word looked for
  long max_switches = 5'000'000;  // guard against chattering (zero-length segments in a loop)
  bool stop_when_settled = false;  // end as soon as the steady state is found (checked every few periods)
  ProgressObserver progress;       // share of the simulated time done; may stop the run

  bool is_valid(std::string* why) const;
};

// The start of map `map` (0 stick, 1 flight in Ω1, 2 flight in Ω2) on the boundary y = V.
struct SwitchingPoint {
  int map = 0;
  double x = 0.0;
  double phase = 0.0;     // Ω t, not reduced
  double F1 = 0.0;
  double F2 = 0.0;
  double duration = 0.0;  // of the map, as a phase length (0 until the map ends)
};

struct TrajectorySample {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double F1 = 0.0;
  double F2 = 0.0;
  int map = 0;
};

enum class SteadyKind {
  periodic,    // a repeating word of switching points was found
  no_contact,  // the motion stays off y = V (the paper's "NM")
  stuck,       // the mass sticks to the belt for good
  unsettled,   // no repetition within the simulated time
};

struct SteadyState {
  SteadyKind kind = SteadyKind::unsettled;
  std::vector<int> maps;               // one period's maps, in application order
  int periods = 0;                     // N: the phases close after 2πN
  std::vector<SwitchingPoint> points;  // one period's switching points, in application order
  double closure = 0.0;                // largest relative mismatch over the last repeats
  std::string reason;                  // why it is not periodic, when it is not
};

struct SimulationResult {
  std::vector<SwitchingPoint> points;  // every switching point in order
  std::vector<TrajectorySample> samples;
  SteadyState steady;
  State final_state;
  int final_map = 0;
  std::string stopped;  // why the simulation stopped
};

// Throws InputError on invalid parameters, options or initial state.
SimulationResult simulate(const Parameters& p, const State& initial, const SimulateOptions& options = {});

// The steady state seen in a sequence of switching points (the tail repeats with period n maps).
SteadyState detect_steady_state(const std::vector<SwitchingPoint>& points, const SimulateOptions& options);

}  // namespace stickslip
