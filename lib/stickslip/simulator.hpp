// The event-driven, exact simulator. It follows the exact flows in Ω1 and Ω2 (flight_map.hpp)
// and the stick on y = V (stick_map.hpp), decides at each boundary arrival between crossing and
// sticking by the force criteria (Eq. 38), ends sticks by Eq. 39, records every switching point
// and detects the steady state. It never uses the equation system of a structure, so it serves
// as the independent check of everything compiled from one.
#pragma once

#include <functional>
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

struct SwitchingPoint;
struct SteadyState;

// A run's length is counted in periods of its time scale (run_period): the excitation period, or
// without forcing the slowest free oscillation's.
struct SimulateOptions {
  double periods = 400.0;      // simulated length, in run periods (default lets the paper's orbits settle)
  int samples_per_period = 0;  // dense output for plots/CSV, per run period; 0 records none
  double tolerance = 1e-9;     // steady state: relative closure of the switching points over a period
  int max_word = 64;           // the longest repeating word looked for
  long max_switches = 5'000'000;  // the most maps applied (bounds memory: every switching point is kept)
  bool stop_when_settled = false;  // end as soon as the steady state is found (checked every few periods)
  // NM ("no motion reaches y = V") is claimed only after the motion has stayed off y = V for at
  // least a quarter of the simulated time, this many run periods and kQuietNaturalPeriods
  // periods of the slowest free oscillation (2π/√c).
  double min_quiet_periods = 20.0;
  ProgressObserver progress{};       // share of the simulated time done; may stop the run
  // Asked after each map with the switching points so far: true when the caller recognises a
  // steady state it knows in them (e.g. a known attractor's orbit, basins.hpp), which it writes
  // to `out`; the run then ends as settled onto it. Does not change the motion simulated.
  std::function<bool(const std::vector<SwitchingPoint>& points, SteadyState& out)> recognise{};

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
  stuck,       // the mass sticks to the belt over the rest of the run, a whole run period at least
  unsettled,   // no repetition within the simulated time
};

struct SteadyState {
  SteadyKind kind = SteadyKind::unsettled;
  std::vector<int> maps{};               // one period's maps, in application order
  int periods = 0;                     // N: the phases close after 2πN (0 unless periodic)
  std::vector<SwitchingPoint> points{};  // one period's switching points, in application order
  double closure = 0.0;                // largest relative mismatch over the last repeats
  std::string reason{};                  // why it is not periodic, when it is not
  // A periodic steady state one of whose maps has zero length (phase length at most
  // kDegenerateLength × 2πN): the orbit sits on a bifurcation boundary (a grazing contact, a
  // vanishing stick or flight), where the structure's equations are singular.
  bool degenerate = false;
  std::string degeneracy{};  // which map, and its length
};

// A segment this short, relative to the period 2πN, makes a periodic orbit degenerate.
inline constexpr double kDegenerateLength = 1e-9;
// NM needs at least this many periods of the slowest free oscillation off y = V.
inline constexpr double kQuietNaturalPeriods = 10.0;

// Why a simulation ended.
enum class SimulationStop {
  end_of_time,          // the requested length was simulated
  settled,              // stop_when_settled (or recognise): the steady state was found before the end
  stuck,                // the mass sticks to the belt until the end
  map_limit,            // max_switches maps were applied before the end
  chattering,           // zero-length segments repeat without time advancing
  flight_cannot_start,  // the force at a departure points out of the flight's domain
  undecided_tangency,   // a degenerate tangency with y = V could not be decided
  overflow,             // the state left the range of double precision
  escaped,              // the motion escapes to infinity (a softening spring past its barrier)
  flow_failed,          // a numeric flow could not go on (its step size collapsed)
  observer,             // the progress observer asked to stop
};
std::string simulation_stop_name(SimulationStop s);

struct SimulationResult {
  std::vector<SwitchingPoint> points{};  // every switching point in order
  std::vector<TrajectorySample> samples{};
  SteadyState steady{};
  State final_state{};
  int final_map = 0;
  SimulationStop stop = SimulationStop::end_of_time;
  std::string message{};             // why it stopped, in a sentence
  double simulated_periods = 0.0;  // the length actually simulated, in run periods
};

// The time scale of a run, in time: the excitation period 2π/Ω; without forcing (A0 = 0), where Ω
// only sets the unit of the phases, the slowest free oscillation's period max over α of 2π/√c_α,
// so that a run's length, its checks and its verdict do not depend on Ω.
double run_period(const Parameters& p);
// Its name in reports: "excitation periods" or "free-oscillation periods".
const char* run_period_unit(const Parameters& p);

// The largest magnitude of the oscillator's scales (forces, displacements, velocities) that the
// flows handle: their squares and products stay within double precision.
inline constexpr double kMaxMagnitude = 1e150;
// Whether the parameters (and the initial state, if given) keep the motion's scales within
// kMaxMagnitude; `why` names the offending value.
bool magnitudes_in_range(const Parameters& p, const State* initial, std::string* why);

// The work of one run period: the steps of the fastest time scale (1/max(Ω, √c, |d|), unforced
// 1/max(√c, |d|)) in it, which a flight walks. At Ω = 1e-3 on the paper's scene, 7e4, about 30 ms.
double steps_per_period(const Parameters& p);
// A run longer than this many steps is refused: at about 0.5 µs a step, some 8 minutes (400
// periods at Ω = 2.8e-5 on the paper's scene). The maps are bounded by max_switches.
inline constexpr double kMaxSimulationSteps = 1e9;

// Throws InputError on invalid parameters, options or initial state (including magnitudes
// beyond kMaxMagnitude, and runs longer than kMaxSimulationSteps).
SimulationResult simulate(const Parameters& p, const State& initial, const SimulateOptions& options = {});

// The steady state seen in a sequence of switching points (the tail repeats with period n maps).
// Without forcing (`autonomous`, A0 = 0) the period is free: a repeat needs equal phase advances.
SteadyState detect_steady_state(const std::vector<SwitchingPoint>& points, const SimulateOptions& options,
                                bool autonomous = false);

}  // namespace stickslip
