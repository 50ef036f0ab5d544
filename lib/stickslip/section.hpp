// Poincaré sections of a simulated motion (simulator.hpp): the points where the motion meets a
// section, read off the run's switching points and, between them, the flights' own flows.
//   stroboscopic: the state (x, x') at every forcing period's end, phase ≡ phase0 (mod 2π);
//   stick:        every stick's start on y = V (x and the phase);
//   boundary (V): every switching point on y = V (each start of a map: stick or flight).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stickslip/simulator.hpp"

namespace stickslip {

enum class SectionKind { stroboscopic, stick, boundary };
// "stroboscopic", "stick", "V".
std::string section_name(SectionKind k);
std::optional<SectionKind> section_from_name(const std::string& name);

struct SectionPoint {
  double x = 0.0;
  double y = 0.0;
  double phase = 0.0;  // Ω t, not reduced
  int map = 0;         // the map the motion is in (stroboscopic) or starts (stick, V)
};

// The section points of run `r` simulated from `initial`, in time order. Throws InputError for
// a stroboscopic section of an unforced scene (A0 = 0: no forcing period).
std::vector<SectionPoint> section_points(const Parameters& p, const State& initial, const SimulationResult& r, SectionKind kind);

}  // namespace stickslip
