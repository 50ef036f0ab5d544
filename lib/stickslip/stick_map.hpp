// The stick map P0 (Eqs. 46-47, 51-52): the mass moves with the belt, x = x0 + V τ, while
// F1 < 0 < F2 (Eq. 38, with the static limits: the forces are model.hpp's static_force); the
// stick ends at the first time F1 rises to 0 (the mass leaves into Ω1) or F2 falls to 0 (into
// Ω2), Eq. 39. The first such time is certified as for flights (first_root.hpp), with the exact
// bound |d³F_α/dτ³| ≤ |A0| Ω³ + 6 |k_α| V³ (k_α the cubic stiffness).
#pragma once

#include "stickslip/first_root.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

struct StickEnd {
  bool ended = false;     // false: the stick lasts past the horizon
  double duration = 0.0;  // τ, in time
  double x = 0.0;
  double phase = 0.0;     // Ω t at the end, not reduced
  int leaves_to = 0;      // 1 or 2: the domain the mass enters (Eq. 39)
  double F1 = 0.0;        // forces at the end (one of them is zero)
  double F2 = 0.0;
  RootSearchStats stats;
};

class StickMap {
 public:
  explicit StickMap(const Parameters& p);

  // From a stick point (x0, V) at phase φ0 (F1 < 0 < F2) to the stick's end, within `horizon`.
  // A start on the edge of the stick region (F1 ≥ 0 or F2 ≤ 0) ends at once.
  StickEnd operator()(double x0, double phase0, double horizon) const;
  // The end towards Ω_alpha only (the first zero of that exit force), ignoring the other exit:
  // what a structure prescribes, used when shooting along a given word.
  StickEnd towards(int alpha, double x0, double phase0, double horizon) const;

  // How close a stick from (x0, φ0) of duration τ comes to ending early: the least of F2 at its
  // interior minima and -F1 at its interior maxima (both > 0 while the mass sticks, Eq. 38).
  // The stationary phases are explicit: dF_α/dφ = -A0 sin φ - c_α V/Ω = 0. +inf when none.
  // only = 1 or 2 restricts it to -F1 (the exit to Ω1) or F2 (the exit to Ω2).
  double interior_margin(double x0, double phase0, double tau, int only = 0) const;
  // The phase of the interior extremum that gives that margin for F_beta (NaN when none).
  double interior_touch(double x0, double phase0, double tau, int beta) const;

  // F_α on the boundary at (x, φ) (Eq. 47): the static force S_α.
  double boundary_force(int alpha, double x, double phase) const;

 private:
  StickEnd search(int only, double x0, double phase0, double horizon) const;

  Parameters p_;
  DomainModel<double> model_[2];
  double M3_;  // the bound on |d³F_α/dt³|
};

}  // namespace stickslip
