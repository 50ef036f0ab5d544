// The brute-force bifurcation diagram of a LinearSystem (docs/several-masses.md, "Sweep"): the
// event-driven n-DOF simulator (system_simulator.hpp, never the equations) at M values of one
// parameter, each recording its steady state and the stroboscopic section points of each DOF;
// the values are shared out over threads as in the one-mass sweep (sweep.hpp).
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "stickslip/sweep.hpp"
#include "stickslip/system_continuation.hpp"
#include "stickslip/system_simulator.hpp"

namespace stickslip {

struct SystemSweepSample {
  double value = 0.0;
  bool simulated = false;  // false for the values a stopped sweep did not reach
  double simulated_periods = 0.0;
  SystemSteadyState steady{};
  // The stroboscopic section (Ωt ≡ 0 mod 2π): the steady orbit's N points, in time order; for an
  // unsettled run its last SweepOptions::cloud ones (none without a cloud).
  std::vector<SystemState> section{};
};

struct SystemSweepResult {
  std::vector<SystemSweepSample> samples{};
  SweepEnd end = SweepEnd::complete;
  int simulated = 0;
};

// The state each value's simulation starts from (e.g. the scene's [initial] with its belt speeds).
using SystemStart = std::function<SystemState(const LinearSystem&)>;

// A sweep whose simulations, each run to its full length, would cover more forcing periods than
// this is refused (at some 0.2 ms a period of a 2-DOF system, about half an hour).
inline constexpr double kMaxSystemSweepPeriods = 1e7;

// The states at Ωt ≡ 0 mod 2π within the segments that start at `points` (each with its duration),
// by each segment's exact flow.
std::vector<SystemState> stroboscopic_states(const LinearSystem& s, const std::vector<SystemSwitchingPoint>& points);

// Options: points, threads, periods, log_spaced, progress, simulation, cloud (SweepOptions;
// param and lyapunov do not apply). Throws InputError for an unforced system, a bad range (either
// end an invalid system), bad options or a sweep beyond kMaxSystemSweepPeriods.
SystemSweepResult sweep_system(const LinearSystem& s, const SystemParameter& param, std::pair<double, double> range,
                               const SystemStart& start, const SweepOptions& options = {});

}  // namespace stickslip
