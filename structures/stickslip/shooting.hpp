// Shooting along a structure: its maps applied in order by the physics' own maps (first returns
// for flights, the prescribed exit for sticks), from one switching point. It turns one point into
// a full guess for the equations, and gives the global search its objective (the mismatch after
// one period). It never consults the force criteria for the choice of the next map: the word does.
#pragma once

#include <string>
#include <vector>

#include "stickslip/flight_map.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/stick_map.hpp"
#include "stickslip/structure.hpp"

namespace stickslip {

struct Shot {
  bool complete = false;        // all maps applied
  std::size_t failed_map = 0;   // the first map that could not be applied, when not complete
  std::string failure{};        // why
  std::vector<double> x{}, phase{};  // the n+1 switching points reached (point n ≈ point 0 + 2πN)
};

class Shooter {
 public:
  Shooter(const Structure& s, const Parameters& p);
  // From point 0 = (x0, φ0) through every map; each map may last at most `horizon_periods` run
  // periods (excitation periods; unforced, of the slowest free oscillation), and never less
  // than the orbit's N + 1.
  Shot operator()(double x0, double phase0, double horizon_periods = 4.0) const;

 private:
  Structure s_;
  Parameters p_;
  FlightMap flights_[2];  // built once: a search shoots thousands of times
  StickMap stick_;
};

}  // namespace stickslip
