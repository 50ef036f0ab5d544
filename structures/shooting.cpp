#include "stickslip/shooting.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>

#include "stickslip/flight_map.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/simulator.hpp"  // run_period
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {
const Parameters& validated(const Parameters& p) {
  p.validate();
  return p;
}
}  // namespace

Shooter::Shooter(const Structure& s, const Parameters& p)
    : s_(s), p_(validated(p)), flights_{FlightMap(p_, 1), FlightMap(p_, 2)}, stick_(p_) {}

Shot Shooter::operator()(double x0, double phase0, double horizon_periods) const {
  // A map lasts at most the whole orbit, N run periods; unforced, the run period is the slowest
  // free oscillation's, since Ω means nothing there (at Ω = 1e6 a stick never ended "in time").
  const double periods = std::max(horizon_periods, s_.periods() + 1.0);
  const double horizon = periods * run_period(p_);
  const std::string within = "within the horizon of " + number_text(periods) + " " + run_period_unit(p_) + " (" +
                             number_text(horizon, 6) + " time units)";
  Shot shot;
  // A flight that starts where a stick ends starts on the curve F_α = 0 (Eq. 39): a point given
  // near it (a rounded initial condition) is moved onto it at the same phase.
  const int first = s_.map(0), before = s_.map(s_.size() - 1);
  if (first != 0 && before == 0) {
    x0 = p_.domain_model(first).static_zero(phase0);
  }
  shot.x.push_back(x0);
  shot.phase.push_back(phase0);
  double x = x0, phase = phase0;
  const std::size_t n = s_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const int m = s_.map(k);
    auto fail = [&](const std::string& why) {
      shot.failed_map = k;
      shot.failure = "map " + std::to_string(k + 1) + " (P" + std::to_string(m) + "): " + why;
      return shot;
    };
    if (m == 0) {
      const StickEnd e = stick_.towards(s_.map(k + 1), x, phase, horizon);
      if (!e.ended) return fail("the stick does not end " + within);
      x = e.x;
      phase = e.phase;
    } else {
      const int prev = s_.map(k + n - 1);
      const bool tangent = (prev == 0 && p_.domain_model(m).tangent_after_stick()) || prev == m;
      const Arrival a = flights_[m - 1](x, p_.V, phase, horizon, tangent);
      if (a.end == FlightEnd::leaves_domain) return fail("the flight cannot start: the force points out of its domain");
      if (!a.returned()) return fail("no return to y = V " + within);
      x = a.x;
      phase = a.phase;
    }
    shot.x.push_back(x);
    shot.phase.push_back(phase);
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!(shot.phase[k + 1] > shot.phase[k])) {
      shot.failed_map = k;
      shot.failure = "map " + std::to_string(k + 1) + " has zero length";
      return shot;
    }
  shot.complete = true;
  return shot;
}

}  // namespace stickslip
