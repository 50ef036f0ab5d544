// Pseudo-arclength (Keller) continuation of a structure's orbit in one parameter, until events
// end the branch. In scaled coordinates ζ = z / w (z = (u, λ); w: the displacement scale for x,
// 1 for phases, the start value's size for λ) the predictor steps along the unit tangent t,
// the corrector solves H(z) = 0 with t·(ζ - ζ_pred) = 0 (the bordered system) by Newton or
// Ceres, and the next tangent solves [H_z diag(w); t^T] t' = e. The step adapts to the
// corrector's effort and the angle between tangents (one engine with the event curves:
// arclength.hpp). Folds are passed, not stopped at. ContinuationOptions::on_point sees each
// accepted point and ::progress hears now and then; either may stop the run, which keeps its
// points and says so (BranchEnd::cause).
// Every event function (events.hpp) is watched; a sign change is located by a bracketing root
// solve in the arclength (Illinois), each trial point corrected onto the branch, until the
// bracket in the parameter is within the tolerance.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include <functional>

#include "stickslip/events.hpp"
#include "stickslip/observer.hpp"
#include "stickslip/solve.hpp"

namespace stickslip {

// What double precision can deliver: events located to |Δparameter| >= 1e-13 (a parameter near
// 100 is itself resolved to 1.4e-14, the points located on are corrected to rounding), and
// scaled residuals of 1e-14 (a few ulps of the terms they sum). Options below are refused.
inline constexpr double kEventToleranceFloor = 1e-13;
inline constexpr double kResidualToleranceFloor = 1e-14;

struct BranchPoint {
  double value = 0.0;  // the parameter
  Eigen::VectorXd unknowns{};
  Stability stability{};
  bool bifurcation = false;  // a local bifurcation located on the branch (fold, PD, SN, NS)
  double period = 0.0;       // in time: 2πN/Ω, or an unforced orbit's Θ/Ω
};

struct ContinuationOptions {
  Param param = Param::omega;
  Direction direction = Direction::both;
  double tolerance = 1e-10;            // events located to |Δparameter| ≤ this
  double corrector_tolerance = 1e-11;  // scaled residual of the branch points
  double initial_step = 0.02;          // arclength in scaled units
  double min_step = 1e-9;
  double max_step = 0.5;
  double max_angle = 0.2;              // radians between consecutive tangents
  int max_corrector_iterations = 8;
  int target_iterations = 3;           // fewer grow the step, more shrink it
  int max_steps = 2000;                // per direction
  std::optional<double> lower_bound{};   // stop here with a range-end event
  std::optional<double> upper_bound{};
  SolverKind corrector = SolverKind::newton;  // Ceres solves the same bordered system
  // The start may lie on an event (a restart at a labelled end): the structural functions zero
  // there are resolved before the first step. A way along the tangent that leaves the structure
  // at once ends its direction at the start, named by that event; where the other way goes in
  // that direction of the parameter too (a segment vanishing at the turn of its branch), it
  // takes that way instead. The first step may then turn by more than max_angle (the curve can
  // have a corner there) and the bifurcation tests ignore it (the start's DP is degenerate).
  bool start_on_event = false;
  CeresOptions ceres{};
  ProgressObserver progress{};                              // a line of news now and then; may stop the run
  std::function<Control(const BranchPoint&)> on_point{};  // each accepted branch point; may stop the run

  bool is_valid(std::string* why) const;
};

// Why a direction of a branch ended.
enum class BranchEndCause {
  event,       // a structural event, or a bound (range-end)
  observer,    // on_point or progress asked to stop
  min_step,    // the step fell below the minimum (the branch turns too sharply)
  corrector,   // the corrector failed: the parameter leaves the valid set, or the equations are singular
  step_limit,  // max_steps were taken
  no_start,    // the event functions cannot be evaluated at the start
};

struct BranchEnd {
  Direction direction = Direction::up;
  Param param = Param::omega;  // the continued parameter, which event.value is a value of
  BranchEndCause cause = BranchEndCause::event;
  Event event{};  // a range-end event for every cause but `event`
  // "up: stick-onset at omega = 52.5997... (the crossing after P1 (map 1)) -> 201"
  std::string brief() const;
};

// What ended a direction, by name (the one table every output uses): a structural event by its
// kind, a bound "range-end", and otherwise the cause: "stopped", "min-step",
// "corrector-failure", "step-limit", "no-start".
std::string_view end_name(const BranchEnd& e);

struct ContinuationSummary {
  int steps = 0;
  int rejected = 0;
  int corrector_iterations = 0;
  int event_solves = 0;  // corrections made while locating events
  double time_ms = 0.0;
  std::string brief_report() const;
};

// Whether a branch was continued, and if not, why (Branch::reason says more).
enum class BranchStatus {
  continued,       // the start orbit was found and followed; `ends` says how each direction ended
  no_orbit,        // no admissible orbit of the structure at the start
  singular_start,  // the equations are singular at the start: no tangent there
};

struct Branch {
  Structure structure{};
  Param param = Param::omega;
  Parameters params{};                // at the start
  std::vector<BranchPoint> points{};  // from the lower end to the upper end (in arclength)
  std::size_t start = 0;              // the index in `points` of the start
  std::vector<Event> events{};        // all located, in branch order
  std::vector<BranchEnd> ends{};      // one per direction continued
  std::vector<std::pair<double, double>> unstable{};  // parameter intervals where the orbit is unstable
  ContinuationSummary summary{};
  BranchStatus status = BranchStatus::no_orbit;
  std::string reason{};  // why it was not continued
  bool ok() const { return status == BranchStatus::continued; }
  // The end of the direction d (up or down), or nullptr when that direction was not continued.
  const BranchEnd* end(Direction d) const;
  double low() const;
  double high() const;
};

// Solves the structure at p (solve(), with `seed` options) and continues the orbit in
// options.param from its value in p: the start is p.get(options.param), in one place. Bounds
// must lie on their side of the start. Throws InputError for invalid parameters or options.
Branch continue_branch(const Structure& s, const Parameters& p, const ContinuationOptions& options,
                       const SolveOptions& seed = {});

// Continues from a known orbit u0 of sys (at sys's parameter value). With `direction_hint`, the
// first step goes along the tangent that has a positive dot product with it (scaled space).
Branch continue_from(const EquationSystem& sys, const Eigen::VectorXd& u0, const ContinuationOptions& options,
                     const Eigen::VectorXd* direction_hint = nullptr);

// The numeric flow's part of the accuracy of a branch end located on it: the end re-located at
// rtol `rtol` (tighter than the branch's), continued from the branch's point next to it, and the
// distance between the two values. Nullopt where it means nothing or was not measured: an exact
// flow, an end that is no structural event (a bound is exact), a branch of one point, or a
// re-location that does not end at the same event.
std::optional<double> end_flow_error(const Branch& b, const BranchEnd& e, double rtol);

}  // namespace stickslip
