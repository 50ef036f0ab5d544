// Solving a structure at given parameters for its periodic orbit: seed, converge (Newton or
// Ceres), check admissibility, assess stability. The result says how it was seeded, why the
// solver stopped, and, when no orbit was found, why.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/admissibility.hpp"
#include "stickslip/ceres_solver.hpp"
#include "stickslip/equation_system.hpp"
#include "stickslip/newton.hpp"
#include "stickslip/seeding.hpp"
#include "stickslip/stability.hpp"

namespace stickslip {

enum class SolverKind { newton, ceres };

struct SolveOptions {
  SolverKind solver = SolverKind::newton;
  double tolerance = 1e-12;  // on the scaled residual
  NewtonOptions newton{};      // its tolerance is replaced by `tolerance`
  CeresOptions ceres{};
  std::optional<Eigen::Vector2d> guess{};      // (x, φ) of the first switching point, shot along the structure
  std::optional<Eigen::VectorXd> unknowns{};   // a full guess of all switching points
  bool use_simulation = true;                // seed from the simulated steady state
  bool use_search = true;                    // then from a global search
  double simulate_periods = 400.0;
  int search_evaluations = 3000;             // proportionally fewer for words longer than 512 maps
  int search_candidates = 12;
  ProgressObserver progress{};  // called while seeding (simulation, search); may stop the run

  bool is_valid(std::string* why) const;
};

enum class OrbitStatus {
  admissible,     // a root that is an orbit
  inadmissible,   // a root that breaks an admissibility condition (see admissibility)
  not_converged,  // no root found from any seed
};

// How a solve ended: every seed it meant to try was tried, or its observer stopped it (what was
// found by then is kept).
enum class SolveEnd { finished, stopped };

struct OrbitPoint {
  int map = 0;          // the map starting here
  double x = 0.0;
  double phase = 0.0;   // Ω t, not reduced
  double duration = 0.0;  // the map's phase length
  double F1 = 0.0, F2 = 0.0;
};

struct Orbit {
  Structure structure{};
  Parameters params{};
  OrbitStatus status = OrbitStatus::not_converged;
  std::string reason{};  // why it is not admissible / not found (one line)
  std::vector<std::string> attempts{};  // what each seed led to, when more than one was tried
  Eigen::VectorXd unknowns{};
  std::vector<OrbitPoint> points{};
  double residual = 0.0;
  double period = 0.0;  // in time: 2πN/Ω, or (unforced) the unknown sum of the durations / Ω
  SolverSummary solver{};
  Admissibility admissibility{};
  Stability stability{};
  SeedKind seed = SeedKind::guess;
  std::string seed_detail{};
  // No root was found, and the simulation from rest, tried as a seed, settled on no orbit of this
  // structure (the reason says what it saw instead).
  bool simulated_elsewhere = false;
  double time_ms = 0.0;
  SolveEnd end = SolveEnd::finished;
  // The root (or, when none was found, the point a seed stopped at with a singular Jacobian) has a
  // map of zero length (at most kDegenerateLength × 2πN in phase): a degenerate orbit on a
  // bifurcation boundary, where the structure's equations are singular.
  bool degenerate = false;
  std::string degeneracy{};  // which map, and its length
  // Unforced, with a flight on a centre's closed orbit (describe_orbit): one of a family, neither
  // stable nor unstable (stability.stable is false), and degenerate.
  bool neutral = false;
  bool ok() const { return status == OrbitStatus::admissible; }
};

// Throws InputError for invalid parameters or options.
Orbit solve(const Structure& s, const Parameters& p, const SolveOptions& options = {});

// Converges sys from u with the chosen solver (durations kept positive for Newton).
SolverSummary converge(const EquationSystem& sys, Eigen::VectorXd& u, const SolveOptions& options);

// The orbit's description (points, admissibility, stability) at a converged u.
Orbit describe_orbit(const EquationSystem& sys, const Eigen::VectorXd& u);

}  // namespace stickslip
