// Event curves in two parameters (the boundaries of the paper's Figs. 15 and 16). An event
// located on a branch is a point of a codimension-one curve: the orbit's equations H(u; λx, λy) = 0
// augmented with the event's defining equation E = 0 (a junction force = 0, a duration = 0, or an
// interior tangency with the time of contact as an extra unknown: y = V and y' = 0 there; for an
// interrupted stick, F_β = dF_β/dφ = 0 at the touch phase) are continued by pseudo-arclength in
// (λx, λy), in logarithmic coordinates for positive windows. Along the curve the orbit's other
// event functions are watched: where one vanishes too the curve has a codimension-two point (two
// events at once), which is located and ends it; so does leaving the window.
// A local bifurcation (fold, period doubling, Neimark-Sacker) is continued the same way, with the
// test function of the monodromy DP as its defining equation: det DP - tr DP + 1 = 0 (an
// eigenvalue +1), det DP + tr DP + 1 = 0 (-1), det DP - 1 = 0 while |tr DP| < 2 (a complex pair on
// the unit circle); its derivatives by central differences. The structural events end it as they
// end every curve, and so do the other two test functions: a second eigenvalue at +1 or -1 (a
// fold-flip point, a 1:1 or 1:2 resonance), or |tr DP| reaching 2 on a Neimark-Sacker curve (a 1:1
// or 1:2 resonance).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stickslip/events.hpp"
#include "stickslip/observer.hpp"

namespace stickslip {

struct Window {
  Param x = Param::omega, y = Param::A0;
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  bool log_x() const { return x0 > 0.0; }
  bool log_y() const { return y0 > 0.0; }
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct EventCurveOptions {
  double initial_step = 0.02;  // in (log-)scaled units
  double min_step = 1e-7;
  double max_step = 0.05;
  double max_angle = 0.2;
  double tolerance = 1e-10;    // residual of the curve points; codim-2 points to this in the parameters
  // The largest distance between the curve and the chord of two consecutive points, in the
  // scaled parameters (log coordinates on log axes; relative to max(1, |value|) on linear ones):
  // points are added where the chord would be further, so that a linear interpolation of the
  // points reads the curve off to 1e-4 in either coordinate where the chord's slope is between
  // 1/4 and 4, and in the one that changes less otherwise.
  double chord_tolerance = 2.5e-5;
  int max_points = 4000;       // per direction
  int max_corrector_iterations = 10;
  int target_iterations = 3;   // fewer grow the step, more shrink it (arclength.hpp's StepControl)
  ProgressObserver progress{};   // now and then while a curve is followed; may stop it

  bool is_valid(std::string* why) const;
};

// Why a direction of an event curve ended.
enum class CurveEndCause {
  window,             // the curve leaves the window
  codim2,             // a codimension-two point
  inadmissible_side,  // the structure is not admissible on this side of a codimension-two start
  min_step,           // the curve cannot be followed further
  point_limit,        // max_points were reached
  observer,           // the progress observer asked to stop
};

struct Codim2Point {
  double x = 0.0, y = 0.0;
  EventKind first{}, second{};  // the curve's event and the one that meets it
  std::string detail{};
  // The second event as an event of the structure it belongs to (the curve's own or the one
  // beyond), with that structure's orbit here: the start of the second event's curve.
  std::optional<std::pair<Structure, Event>> meeting{};
  // The distance in the parameters between the two sides of the final bracket: how well the point
  // is located (the tolerance, unless the curve's equations are singular there and its corrected
  // points scatter, as where a stick vanishes on the curve of its start's margin).
  double bracket = 0.0;
  int fired = 1;  // how many watched functions vanished here together (which one is met is then rounding's choice)
  // Whether the point is located to the tolerance with one event met: what is continued from it
  // does not depend on rounding.
  bool clean(double tolerance) const { return fired == 1 && bracket <= 10.0 * tolerance; }
};

struct EventCurve {
  EventKind kind = EventKind::stick_onset;
  std::string detail{};              // the event function's description
  Structure structure{};  // the structure whose equations are continued
  std::optional<Structure> beyond{};               // the structure on the other side
  // With no structure beyond: whether it is NM, the lone flight's domain having an orbit off
  // y = V next to the start; else what lies beyond is not named (at an undamped domain's
  // resonance the vanished stick grows back on another branch of the same word).
  bool beyond_no_contact = false;
  // Whether what lies beyond is known: a structure, or NM.
  bool beyond_known() const { return beyond || beyond_no_contact; }
  // "(02)^2 01", "NM" or "not named".
  std::string beyond_text() const { return beyond ? beyond->str() : beyond_no_contact ? "NM" : "not named"; }
  std::vector<std::array<double, 2>> points{};     // (x, y), in order along the curve
  std::vector<Eigen::VectorXd> orbits{};           // the orbit (unknowns of `structure`) at each point
  std::vector<double> extras{};                    // the contact time or touch phase there (0 when none)
  std::vector<Codim2Point> codim2{};
  std::string ends[2]{};             // why each direction stopped
  CurveEndCause end_causes[2] = {CurveEndCause::point_limit, CurveEndCause::point_limit};
  // What it was continued from, so that it can be refined later (curve_crossings).
  Event start{};
  // In a region map: the curve whose codimension-two point it started from (curves[parent].codim2[meeting]), or -1 when it
  // started from an atlas's event.
  int parent = -1;
  std::size_t meeting = 0;
  Parameters params{};
  Window window{};
  EventCurveOptions options{};
};

// A local bifurcation (fold, saddle-node, period doubling, Neimark-Sacker): its curve's defining
// equation is a test function of DP, not an event function of the switching points.
bool is_local_bifurcation(EventKind k);
// The test function a local bifurcation's curve follows: a fold's is the saddle-node's
// det DP - tr DP + 1; the others their own.
EventKind test_function_kind(EventKind k);

// Continues event e of an orbit of sys (at its parameters) in the window's two parameters.
// Nullopt when the event has no defining equation here (a grazing at a flight's start, a local
// bifurcation whose test function does not vanish at e's orbit, a Neimark-Sacker point of an
// autonomous orbit or with |tr DP| >= 2) or the start does not converge.
std::optional<EventCurve> continue_event(const EquationSystem& sys, const Event& e, const Window& w,
                                         const EventCurveOptions& options = {});

// Where the curve crosses y = const, each crossing refined onto the curve from its nearest point
// (the augmented equations solved with y fixed); empty when it does not cross there.
std::vector<double> curve_crossings(const EventCurve& c, double y);
// One crossing, refined from curve point i; nullopt when the refinement does not converge.
std::optional<double> refine_crossing(const EventCurve& c, std::size_t i, double y);
// The point of the converged curve where coordinate `axis` (0: x, 1: y) equals `value`, refined
// from curve point i, and the orbit there (unknowns of c.structure) into `orbit` when given;
// nullopt when the refinement does not converge.
std::optional<std::array<double, 2>> refine_at(const EventCurve& c, std::size_t i, int axis, double value,
                                               Eigen::VectorXd* orbit = nullptr);

}  // namespace stickslip
