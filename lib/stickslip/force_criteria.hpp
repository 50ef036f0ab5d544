// The force criteria (Eqs. 38-45): what the motion does at a point (x, V) of the boundary at
// phase φ, decided by the forces F1, F2 there (Eq. 33 with y = V and the static limits s_α of
// model.hpp: whether the belt can hold the mass) and, where a force vanishes, by its rate along
// the domain's flow (Eq. 43). A flight's own acceleration at the boundary is K_α (the slip law at
// zero slip); it equals F_α except for coulomb friction with s_α ≠ b_α.
#pragma once

#include <string_view>

#include "stickslip/parameters.hpp"

namespace stickslip {

enum class BoundaryKind {
  crossing_1_to_2,  // F1 < 0, F2 < 0 (Eq. 38, second line)
  crossing_2_to_1,  // F1 > 0, F2 > 0 (Eq. 38, third line)
  stick,            // F1 < 0 < F2 (Eq. 38, first line)
  stick_end_to_1,   // in a stick, F1 rises to 0 while F2 > 0 (Eq. 39)
  stick_end_to_2,   // in a stick, F2 falls to 0 while F1 < 0 (Eq. 39)
  grazing_1,        // arriving in Ω1, F1 = 0 and DF1 > 0 (Eqs. 44-45)
  grazing_2,        // arriving in Ω2, F2 = 0 and DF2 < 0 (Eqs. 44-45)
  repelling,        // F1 > 0 > F2: a source, outside the paper's criteria
  degenerate,       // zero forces whose rates do not decide (higher-order contact)
};

// Where the motion comes from, which the vanishing-force cases need.
enum class Approach { from_domain_1, from_domain_2, from_stick };

std::string_view boundary_kind_name(BoundaryKind k);

struct BoundaryForces {
  double F1 = 0.0;   // S_1: the static force of Ω1 (stick while F1 < 0 < F2)
  double F2 = 0.0;   // S_2
  double K1 = 0.0;   // a flight's acceleration in Ω1 at y = V (the kinetic force at zero slip)
  double K2 = 0.0;
  double DF1 = 0.0;  // dF1/dt along a stick, and along Ω1's flow at y = V where K1 = 0 (Eq. 43)
  double DF2 = 0.0;  // dF2/dt along Ω2's flow at y = V
  double F(int alpha) const { return alpha == 1 ? F1 : F2; }
  double K(int alpha) const { return alpha == 1 ? K1 : K2; }
  double DF(int alpha) const { return alpha == 1 ? DF1 : DF2; }
};

BoundaryForces boundary_forces(const Parameters& p, double x, double phase);

struct BoundaryPoint {
  BoundaryKind kind = BoundaryKind::degenerate;
  BoundaryForces forces;
  double margin = 0.0;  // how far the deciding quantity is from changing the verdict
};

// Forces within `zero_tolerance` of 0 count as vanishing.
BoundaryPoint classify_boundary_point(const Parameters& p, double x, double phase, Approach from,
                                      double zero_tolerance = 0.0);

}  // namespace stickslip
