// Orbits that never reach y = V (`NM`, no_contact_system.hpp): solved by Newton, their stability
// from the monodromy matrix, and continued in one parameter by the arclength engine until an
// event: the first touch of y = V (a grazing; beyond it the flight touches the belt speed and the
// stick-slip orbit `α0`, i.e. 20 for domain 2, takes over), the cycle shrinking onto steady
// sliding (a Hopf point), a fold, or a bound.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/no_contact_system.hpp"
#include "stickslip/observer.hpp"
#include "stickslip/solver_summary.hpp"
#include "stickslip/stability.hpp"

namespace stickslip {

struct NoContactOptions {
  int domain = 0;   // 0: the domain steady sliding is in (2 for V > 0), else 1 or 2
  int periods = 1;  // forced: excitation periods per orbit
  // Forced: (x0, y0) at φ = 0; unforced: (x0, T) on the section. Without it: forced orbits start
  // from 200 strobe maps of the domain's flow from rest, unforced ones from the Hopf normal form
  // of steady sliding (amplitude √(-μ/ℓ1)).
  std::optional<Eigen::Vector2d> guess;
  double tolerance = 1e-12;

  bool is_valid(std::string* why) const;
};

enum class NoContactStatus {
  found,          // a periodic orbit that stays off y = V
  touches,        // a periodic orbit of the domain's flow that crosses y = V: not an NM orbit
  not_converged,  // no root from the seed
  // Unforced only: a root (x0, T) that is no cycle.
  equilibrium,  // the orbit has no amplitude: steady sliding, a root for every T
  unclosed,     // its trivial multiplier (of the time shift) is not 1: the flow does not close there
};
const char* no_contact_status_name(NoContactStatus s);

struct NoContactOrbit {
  NoContactStatus status = NoContactStatus::not_converged;
  std::string reason;
  int domain = 2;
  Eigen::Vector2d z = Eigen::Vector2d::Zero();      // the unknowns
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // (x0, y0) on the section
  double period = 0.0;
  double amplitude = 0.0;               // half the velocity range over one period
  double displacement_amplitude = 0.0;  // half the range of x
  Stability stability;
  // Every deciding multiplier on the unit circle to 1e-9 (an undamped linear domain): neither
  // stable nor unstable, and never claimed to be either.
  bool neutral = false;
  ClosestApproach closest;
  double residual = 0.0;
  SolverSummary solver;
  bool ok() const { return status == NoContactStatus::found; }
};

// An unforced root below this displacement amplitude, relative to 1 + |x*|, is the equilibrium:
// the residual cannot tell a cycle that small from it (√ of the solver's tolerance).
inline constexpr double kEquilibriumAmplitude = 1e-6;
// An unforced cycle's trivial multiplier is 1 to this (the monodromy matrix's accuracy).
inline constexpr double kTrivialMultiplierTolerance = 1e-6;

// The orbit's description at a converged z.
NoContactOrbit describe_no_contact(const NoContactSystem& sys, const Eigen::Vector2d& z);
// Throws InputError for invalid options or parameters.
NoContactOrbit solve_no_contact(const Parameters& p, const NoContactOptions& options = {});
// The NM orbit at p of the lone flight's domain that remains of structure s when its map `where`
// (a stick) vanishes: what decides whether NM lies beyond such a vanishing.
NoContactOrbit lone_flight_orbit(const Parameters& p, const Structure& s, std::size_t where);
// Domain the options ask for.
int no_contact_domain(const Parameters& p, const NoContactOptions& options);

enum class NoContactEndKind { grazing, hopf, fold, bound, min_step, corrector, step_limit, observer };
const char* no_contact_end_name(NoContactEndKind k);

struct NoContactEnd {
  NoContactEndKind kind = NoContactEndKind::bound;
  double value = 0.0;     // of the parameter
  double bracket = 0.0;   // of the located event
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  std::string beyond;     // the structure that takes over: "20" (or "10") at a grazing, "sliding" at a Hopf point
  std::string detail;
  bool without_flow = false;  // located on steady sliding (a Hopf point), which no flow integrates
};

struct NoContactPoint {
  double value = 0.0;
  NoContactOrbit orbit;
};

struct NoContactBranchOptions {
  Param param = Param::V;
  std::optional<double> lower_bound, upper_bound;
  double tolerance = 1e-10;  // events located to |Δparameter| ≤ this
  double initial_step = 0.02, min_step = 1e-9, max_step = 0.05;  // arclength in (z, λ / max(|λ0|, 1))
  int max_steps = 2000;
  ProgressObserver progress;

  bool is_valid(std::string* why) const;
};

struct NoContactBranch {
  Param param = Param::V;
  int domain = 2;
  std::vector<NoContactPoint> points;  // from the lower end to the upper end
  std::vector<NoContactEnd> ends;      // one per direction
  bool ok = false;
  std::string reason;
};

// Continues an NM orbit of sys at z0 (sys at the start value) in both directions.
NoContactBranch continue_no_contact(const NoContactSystem& sys, const Eigen::Vector2d& z0, const NoContactBranchOptions& o);

// The numeric flow's part of the accuracy of end `end` (0 down, 1 up) of branch b of sys's
// structure: the end re-located at rtol `rtol`, continued from the branch's point next to it,
// and the distance between the two values (as end_flow_error for stick-slip branches). Nullopt
// where it means nothing or was not measured: an exact flow, a bound, a Hopf point (located on
// steady sliding, which no flow integrates), a branch of one point, or a re-location that does
// not end at the same kind of end.
std::optional<double> no_contact_end_flow_error(const NoContactSystem& sys, const NoContactBranch& b, std::size_t end,
                                                 double rtol);

}  // namespace stickslip
