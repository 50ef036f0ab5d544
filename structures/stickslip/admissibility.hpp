// When a root of the equations is an orbit. A root is admissible only if
//   1. every duration is positive, and the phases add up to 2πN;
//   2. every flight stays strictly inside its domain between its end points: its certified first
//      return is its end, and its interior minima of ±(y - V) are positive (no grazing);
//   3. every junction meets the force criterion of its kind (Eqs. 38-40): a crossing has both
//      forces of one sign; a stick starts with F1 < 0 < F2; a stick ends when the right force
//      reaches zero from the right side (F1 rising to 0 towards Ω1, F2 falling to 0 towards Ω2),
//      and no earlier (the other exit stays closed during the stick);
//   4. a grazing junction (P1 P1, P2 P2) touches: F_α = 0 there.
// Each condition is reported with its margin (positive when met, in the units named) and, when
// asked for (the texts cost more than the check along a branch), in words and numbers.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/equation_system.hpp"

namespace stickslip {

enum class Condition {
  duration,              // a map lasts a positive time
  phases_close,          // the phases advance by 2πN
  flight_inside_domain,  // a flight returns at its end and not before, and does not graze
  stick_end,             // a stick ends towards the prescribed domain, at its end
  crossing,              // both forces of one sign where a flight crosses
  stick_start,           // F1 < 0 < F2 where a stick starts
  grazing_junction,      // the touching force vanishes at P1 P1 or P2 P2
};
std::string_view condition_name(Condition c);  // "duration", "flight inside domain", ...

// How a flight fails to stay inside its domain.
enum class FlightFailure {
  none,
  early_return,   // it returns to y = V before its end
  no_return,      // it cannot start or does not return
  grazing,        // an interior minimum of ±(y - V) is not positive
};

struct AdmissibilityCheck {
  Condition kind = Condition::duration;
  std::size_t map = 0;    // the map (0-based, application order) or the junction after it
  double margin = 0.0;    // > 0 when met
  bool ok = true;
  FlightFailure flight = FlightFailure::none;  // for flight_inside_domain
  // The texts, with AdmissibilityText::full only:
  std::string condition{};  // condition_name(kind)
  std::string detail{};     // what was measured, in words and numbers
};

enum class AdmissibilityText { full, none };

struct Admissibility {
  bool ok = true;
  std::vector<AdmissibilityCheck> checks{};
  // The first check that fails, or nullptr.
  const AdmissibilityCheck* first_failure() const;
  // The smallest margin over all checks (the closest condition to failing) and which one.
  const AdmissibilityCheck* tightest() const;
  std::string reason() const;  // "" when admissible; the texts when they were asked for
};

Admissibility check_admissibility(const EquationSystem& sys, const Eigen::VectorXd& u,
                                  AdmissibilityText text = AdmissibilityText::full);

}  // namespace stickslip
