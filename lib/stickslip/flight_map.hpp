// The flight maps P1 and P2 (Eq. 50): from a state in (or on the edge of) Ω_α to the first
// return to the boundary y = V under domain α's flow: the exact one below, or, for a domain whose
// model is not linear (or --flow numeric), the numeric flow of numeric_flow.hpp, whose returns and
// closest approaches are located on its dense output instead.
//
// Why no earlier return is missed: the flight is walked in steps with G = ±(y - V) > 0 inside
// the domain, and each step is certified by first_root_in (first_root.hpp), using the rigorous
// bound on |G'''| = |x''''| below. Near-grazing flights are decided by locating and evaluating
// the interior extremum of y, never by sampling.
//
// The bound: with w = (√c (x - x_eq), y), x_eq = -b/c, the flow is w' = K w + (0, A0 cos φ) with
// K = [[0, √c], [-√c, -2d]], whose symmetric part has largest eigenvalue μ = max(0, -2d). So
// |w(τ)| ≤ e^{μ s}(|w(a)| + |A0| s) over a step of length s; from it |y|, |c(x - x_eq)|, then
// |x''| = |F|, |x'''| and |x''''| are bounded (x'''' = -A0Ω² cos φ - 2d x''' - c x'').
#pragma once

#include <optional>
#include <vector>

#include "stickslip/first_root.hpp"
#include "stickslip/flow.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

enum class FlightEnd {
  returned,       // reached y = V: the arrival point is valid
  horizon,        // no return within the given horizon
  degenerate,     // a degenerate tangency (G = G' = G'' = 0) could not be decided
  leaves_domain,  // the start does not enter Ω_α (the force points out of the domain)
  escaped,        // the motion escapes to infinity (a softening spring past its barrier)
  failed,         // the numeric flow could not go on (its step size collapsed)
};

struct Arrival {
  FlightEnd end = FlightEnd::horizon;
  double duration = 0.0;  // τ, in time
  double x = 0.0;         // end state; y = V exactly when returned
  double y = 0.0;
  double phase = 0.0;     // Ω t at the end, not reduced
  double force = 0.0;     // F_α at the end (the arrival velocity's rate, x'')
  RootSearchStats stats;
  bool returned() const { return end == FlightEnd::returned; }
};

class FlightMap {
 public:
  // α ∈ {1, 2}. The parameters must be valid.
  FlightMap(const Parameters& p, int alpha);

  // The first return from (x0, y0) at phase φ0, within `horizon` time. On the boundary
  // (y0 = V) the flight must leave into Ω_α: F_α > 0 for α = 1 (< 0 for α = 2), or, when
  // `tangent_start` (a stick ending, F_α = 0 by construction), dF_α/dt of that sign.
  Arrival operator()(double x0, double y0, double phase0, double horizon, bool tangent_start = false) const;

  // The interior local minima of G = ±(y - V) (the flight's closest approaches to the boundary
  // between its ends) on (0, τ), certified like the first return: the roots of G' are found by
  // first_root_in one level of derivatives up. A minimum with G → 0 is a grazing (Eqs. 44-45).
  // A minimum also enters through an end of the flight where the flight's slope there passes
  // through 0 with G convex: G'(0) < 0 < G''(0) at the start (G''(0) < 0 < G'''(0) from a
  // tangent start), G'(τ) > 0 and G''(τ) > 0 at the end. It is that end's own tangency (G ≈ 0
  // next to it), which the end's own condition decides, not a grazing inside: it is flagged.
  struct Minimum {
    double t = 0.0;
    double g = 0.0;  // distance to the boundary, ±(y - V) > 0 inside the domain
    bool through_start = false;  // entered through the start
    bool through_end = false;    // entered through the end
  };
  std::vector<Minimum> interior_minima(double x0, double y0, double phase0, double tau, bool tangent_start = false) const;
  // Whether G is convex at a start on the boundary in the first derivative that can vanish there
  // (G'' after a crossing, G''' after a stick): then a minimum comes in through the start when the
  // start's slope (G', or G'' after a stick) passes through 0.
  bool convex_start(double x0, double phase0, bool tangent_start) const;

  // The state at time t of the flight from (x0, y0) at φ0 (t ≥ 0), and at ascending times.
  PhaseState<double> state_at(double x0, double y0, double phase0, double t) const;
  std::vector<PhaseState<double>> states_at(double x0, double y0, double phase0, const std::vector<double>& times) const;

  int alpha() const { return alpha_; }
  bool numeric() const { return numeric_.has_value(); }
  // The exact flow's oscillator (meaningful when !numeric()).
  const LinearOscillator<double>& oscillator() const { return osc_; }
  double step() const { return step_.tau; }

 private:
  Arrival numeric_arrival(double x0, double y0, double phase0, double horizon, bool tangent_start) const;
  std::vector<Minimum> walk_minima(double x0, double y0, double phase0, double tau, bool tangent_start) const;
  std::vector<Minimum> numeric_minima(double x0, double y0, double phase0, double tau, bool tangent) const;

  RootSample sample(double t, double x, double y, double cos_phase, double sin_phase) const;
  // Bounds on |x''|, |x'''|, |x''''|, |x'''''| over a step from state a of length s.
  void bounds(const RootSample& a, double s, double M[4]) const;
  double bound3(const RootSample& a, const RootSample& b) const;

  LinearOscillator<double> osc_;
  int alpha_;
  double sigma_;  // +1 in Ω1 (y > V), -1 in Ω2
  double V_;
  double xeq_, sqrt_c_, mu_;
  double short_time_;  // flights from the boundary are refined by divided series up to here
  Propagator<double> step_;
  double step_cos_, step_sin_;  // the rotation of the phase over one step
  std::optional<NumericFlow> numeric_;
};

}  // namespace stickslip
