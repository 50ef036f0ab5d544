// Basins of attraction of a one-mass scene: a grid of initial states over two of the
// coordinates (x0, y0, phase0), each simulated until it settles (simulator.hpp) and labelled by
// the attractor it reaches. An attractor is a steady state (its structure and its switching
// points, mod 2π in phase); a periodic one is confirmed by solving its structure's equations from
// the simulation's switching points (solve.hpp): the root must be admissible, stable, and the
// simulated orbit. The starts are shared out over threads (workers.hpp): first a sub-grid of
// seeds, each simulated until it settles; then the rest, each stopped as soon as it follows a
// confirmed seed attractor's orbit closely (`capture`), which the seeds fix before, so that the
// map does not depend on the threads.
#pragma once

#include <string>
#include <vector>

#include "stickslip/observer.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

namespace stickslip {

enum class InitialCoordinate { x0, y0, phase0 };
// "x0", "y0", "phase0"; parse_initial_coordinate throws InputError for any other name.
std::string initial_coordinate_name(InitialCoordinate c);
InitialCoordinate parse_initial_coordinate(const std::string& name);

// One axis of the grid: `cells` starts at the cells' centres over [from, to].
struct BasinAxis {
  InitialCoordinate coordinate = InitialCoordinate::x0;
  double from = 0.0, to = 1.0;
  int cells = 200;
  double value(int i) const { return from + (to - from) * (i + 0.5) / cells; }
};

struct BasinsOptions {
  BasinAxis x{InitialCoordinate::x0, -4.0, 4.0, 200};
  BasinAxis y{InitialCoordinate::phase0, 0.0, 6.283185307179586, 200};
  State base{};             // the third coordinate (and the defaults of the two mapped)
  int threads = 0;          // 0: all hardware threads
  double periods = 400.0;   // simulated at most per start; each stops once settled
  double match = 1e-6;      // two steady states are one attractor when their points agree to this (relative)
  // A start is labelled as soon as its last two words of switching points follow, point by point
  // within this (relative; at most a tenth of the orbit's shortest map), the orbit of an attractor
  // that a sub-grid of seed starts reached and solve confirmed; 0: every start runs until it settles.
  double capture = 1e-3;
  ProgressObserver progress{};  // share of the starts done, from the calling thread; may stop the map
  SimulateOptions simulation{};   // the simulations' other options (periods, stop_when_settled set here)

  bool is_valid(std::string* why) const;
};

struct Attractor {
  std::string name;         // "(20)^3, N = 1", "NM", "stuck"
  std::string structure;    // canonical text of a periodic one ("" otherwise)
  SteadyState steady{};     // the first start's steady state that reached it
  bool confirmed = false;   // solve converged from its switching points to it: admissible and stable
  std::string confirmation; // what solve found (one line)
  Orbit orbit{};            // the solved orbit (periodic attractors)
  int count = 0;            // starts that reach it
  double fraction = 0.0;    // of all starts
};

inline constexpr int kUnsettledLabel = -1;   // the start's simulation did not settle
inline constexpr int kNotReachedLabel = -2;  // a stopped map did not simulate it

struct BasinMap {
  BasinAxis x{}, y{};
  std::vector<int> labels{};          // row-major: labels[j * x.cells + i] at (x.value(i), y.value(j)); an attractor's index or a k*Label
  std::vector<Attractor> attractors{};  // confirmed first by count, then the unconfirmed
  int unsettled = 0;
  double unsettled_fraction = 0.0;
  bool stopped = false;               // the observer stopped it: labels of the starts not reached are kNotReachedLabel
  double time_ms = 0.0;
  double simulated_periods = 0.0;     // summed over the starts
  int captured = 0;                   // starts labelled by `capture`
  int label(int i, int j) const { return labels[std::size_t(j) * x.cells + i]; }
};

// The grid's at most this many starts (a 2000 x 2000 map).
inline constexpr long kMaxBasinStarts = 4'000'000;

// Throws InputError for bad parameters or options (an empty grid, a reversed range, one
// coordinate twice, an unforced scene).
BasinMap basins(const Parameters& p, const BasinsOptions& options = {});

}  // namespace stickslip
