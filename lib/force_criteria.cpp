#include "stickslip/force_criteria.hpp"

#include <algorithm>
#include <cmath>

namespace stickslip {

std::string_view boundary_kind_name(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::crossing_1_to_2: return "crossing 1->2";
    case BoundaryKind::crossing_2_to_1: return "crossing 2->1";
    case BoundaryKind::stick: return "stick";
    case BoundaryKind::stick_end_to_1: return "stick ending towards 1";
    case BoundaryKind::stick_end_to_2: return "stick ending towards 2";
    case BoundaryKind::grazing_1: return "grazing in 1";
    case BoundaryKind::grazing_2: return "grazing in 2";
    case BoundaryKind::repelling: return "repelling";
    case BoundaryKind::degenerate: return "degenerate";
  }
  return "?";
}

BoundaryForces boundary_forces(const Parameters& p, double x, double phase) {
  BoundaryForces f;
  for (int a = 1; a <= 2; ++a) {
    const DomainModel<double> m = p.domain_model(a);
    const double K = m.boundary_force(x, phase);
    // Eq. 43 with y = V: the rate of F_α along a stick, which is its rate along the domain's flow
    // where the flight's acceleration K_α vanishes (the cases where the rate decides).
    const double DF = m.stick_force_rate(x, phase);
    (a == 1 ? f.F1 : f.F2) = m.static_force(x, phase);
    (a == 1 ? f.K1 : f.K2) = K;
    (a == 1 ? f.DF1 : f.DF2) = DF;
  }
  return f;
}

BoundaryPoint classify_boundary_point(const Parameters& p, double x, double phase, Approach from,
                                      double zero_tolerance) {
  BoundaryPoint r;
  r.forces = boundary_forces(p, x, phase);
  const double F1 = r.forces.F1, F2 = r.forces.F2;
  const int s1 = (F1 > zero_tolerance) - (F1 < -zero_tolerance);
  const int s2 = (F2 > zero_tolerance) - (F2 < -zero_tolerance);
  auto set = [&](BoundaryKind k, double margin) {
    r.kind = k;
    r.margin = margin;
    return r;
  };
  if (s1 < 0 && s2 < 0) return set(BoundaryKind::crossing_1_to_2, std::min(-F1, -F2));
  if (s1 > 0 && s2 > 0) return set(BoundaryKind::crossing_2_to_1, std::min(F1, F2));
  if (s1 < 0 && s2 > 0) return set(BoundaryKind::stick, std::min(-F1, F2));
  if (s1 > 0 && s2 < 0) return set(BoundaryKind::repelling, std::min(F1, -F2));
  // A vanishing force: its rate decides (Eqs. 39, 40, 45).
  if (s1 == 0 && s2 > 0) {
    if (r.forces.DF1 > 0.0)
      return set(from == Approach::from_domain_1 ? BoundaryKind::grazing_1 : BoundaryKind::stick_end_to_1,
                 r.forces.DF1);
    if (r.forces.DF1 < 0.0) return set(BoundaryKind::stick, -r.forces.DF1);  // F1 returns below 0
  }
  if (s2 == 0 && s1 < 0) {
    if (r.forces.DF2 < 0.0)
      return set(from == Approach::from_domain_2 ? BoundaryKind::grazing_2 : BoundaryKind::stick_end_to_2,
                 -r.forces.DF2);
    if (r.forces.DF2 > 0.0) return set(BoundaryKind::stick, r.forces.DF2);
  }
  return set(BoundaryKind::degenerate, 0.0);
}

}  // namespace stickslip
