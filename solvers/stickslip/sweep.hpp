// The brute-force cross-check (the paper's "numerical prediction", Fig. 12): simulate from rest
// at M parameter values (log-spaced when the range is positive) and record the steady state at
// each; the values are shared out over threads.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/section.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip {

struct SweepOptions {
  Param param = Param::omega;
  int points = 200;
  int threads = 0;              // 0: the machine's hardware threads
  double periods = 600.0;       // at most; each simulation stops once settled
  bool log_spaced = true;       // when the range is positive
  ProgressObserver progress{};    // share of the values done, from the calling thread; may stop the run
  SimulateOptions simulation{};   // the simulations' other options (periods and stop_when_settled are set by the sweep)
  int cloud = 0;                  // keep each value's last `cloud` stroboscopic section points (0: none)
  bool lyapunov = false;          // also the largest Lyapunov exponent at each value (lyapunov.hpp, its default window)

  bool is_valid(std::string* why) const;
};

struct SweepSample {
  double value = 0.0;
  bool simulated = false;  // false for the values a stopped sweep did not reach
  double simulated_periods = 0.0;  // how long its simulation ran (it stops once settled)
  SteadyState steady{};
  std::vector<SectionPoint> cloud{};  // the last SweepOptions::cloud stroboscopic section points, in time order
  std::optional<double> lyapunov{};   // λ1 per unit time (-inf never: λ1 of a collapsed pair is finite), when asked
  std::string lyapunov_unresolved{};  // why λ1 is missing when it was asked for
};

// How a sweep ended: every value simulated, or stopped by its observer (the values done are kept).
enum class SweepEnd { complete, stopped };

struct SweepResult {
  std::vector<SweepSample> samples{};  // in the order of the values
  SweepEnd end = SweepEnd::complete;
  int simulated = 0;                 // how many values were simulated
};

// A sweep whose simulations, each run to its full length, would take more steps than this is
// refused (at about 0.5 µs a step, some 14 hours).
inline constexpr double kMaxSweepSteps = 1e11;

// The o.points values over [a, b], evenly spaced or, when o.log_spaced and a > 0, log-spaced.
std::vector<double> sweep_values(double a, double b, const SweepOptions& o);

// Throws InputError for bad parameters, range or options, or a sweep beyond kMaxSweepSteps.
SweepResult sweep(const Parameters& p, std::pair<double, double> range, const SweepOptions& options = {});

}  // namespace stickslip
