// Where a solve starts when no full guess is given (in this order): a user's single point,
// shot along the structure; the simulator's steady state, when it has this structure up to
// rotation; a global search with NLopt over the first switching point. The search can find
// unstable orbits, which simulation cannot reach.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/equation_system.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip {

enum class SeedKind { guess, simulation, search };
std::string seed_kind_name(SeedKind k);

struct Seed {
  SeedKind kind = SeedKind::guess;
  Eigen::VectorXd unknowns;
  std::string detail;     // e.g. "steady state after 400 periods" or "NLopt DIRECT-L, mismatch 3e-4"
  double mismatch = 0.0;  // the shot's periodicity mismatch (search), 0 otherwise
};

// The unknowns of sys's structure rotated by `offset` (its point k = our point k + offset), with
// φ_0 reduced to [0, 2π).
// An autonomous system's unknowns end with Θ (EquationSystem): they are rotated with it, and rebased
// so that the new point 0 is at phase 0.
Eigen::VectorXd rotate_unknowns(const Eigen::VectorXd& u, std::size_t offset, int periods, bool autonomous = false);

// The unknowns (x_k, φ_k) of a simulated steady state's points, in the simulation's order,
// rotated by `offset` as above.
Eigen::VectorXd unknowns_of(const SteadyState& st, std::size_t offset = 0, bool autonomous = false);

// One point (x0, φ0), the start of the structure's first map, shot along the structure.
std::optional<Seed> seed_from_point(const EquationSystem& sys, double x0, double phase0, std::string* why = nullptr);

// The simulator's steady state at sys's parameters, if it is sys's structure up to rotation, or
// if sys's structure is its k-th power with k times its N (the orbit taken k times).
// `seen` receives what the simulation from rest did ("settles on 2(01)^2, N = 1", "never reaches y = V", ...).
// The simulation reports to `progress`, which may stop it (no seed then).
std::optional<Seed> seed_from_simulation(const EquationSystem& sys, double periods, std::string* seen = nullptr,
                                         const ProgressObserver& progress = {});

// Candidates from a global search (NLopt GN_DIRECT_L) over the first switching point,
// minimizing the periodicity mismatch of the shot; best first, at most `candidates`. The search
// calls `progress` (share of the evaluations done) and ends early when it asks to stop.
std::vector<Seed> seeds_from_search(const EquationSystem& sys, int evaluations, int candidates,
                                    const ProgressObserver& progress = {});

}  // namespace stickslip
