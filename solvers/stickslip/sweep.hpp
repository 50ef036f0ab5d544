// The brute-force cross-check (the paper's "numerical prediction", Fig. 12): simulate from rest
// at M parameter values (log-spaced when the range is positive) and record the steady state at
// each; the values are shared out over threads.
#pragma once

#include <utility>
#include <vector>

#include "stickslip/simulator.hpp"

namespace stickslip {

struct SweepOptions {
  Param param = Param::omega;
  int points = 200;
  int threads = 0;              // 0: the machine's hardware threads
  double periods = 600.0;       // at most; each simulation stops once settled
  bool log_spaced = true;       // when the range is positive
  ProgressObserver progress;    // share of the values done; may stop the run

  bool is_valid(std::string* why) const;
};

struct SweepSample {
  double value = 0.0;
  SteadyState steady;
};

// Throws InputError for bad parameters, range or options.
std::vector<SweepSample> sweep(const Parameters& p, std::pair<double, double> range, const SweepOptions& options = {});

}  // namespace stickslip
