#include "stickslip/section.hpp"

#include <numbers>

#include "stickslip/error.hpp"
#include "stickslip/flight_map.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The states at φ0 + 2πk in each segment (map `map` from (x0, y0) over phases [a, b)).
class Stroboscope {
 public:
  Stroboscope(const Parameters& p, double phase0, double end)
      : p_(p), flights_{FlightMap(p, 1), FlightMap(p, 2)}, phase0_(phase0), end_(end) {}

  void segment(int map, double x0, double y0, double a, double b, std::vector<SectionPoint>& out) {
    for (; boundary() < b && boundary() <= end_; ++k_) {
      const double t = (boundary() - a) / p_.omega;
      if (map == 0) {
        out.push_back(SectionPoint{x0 + p_.V * t, p_.V, boundary(), 0});
      } else {
        const PhaseState<double> z = flights_[map - 1].state_at(x0, y0, a, t);
        out.push_back(SectionPoint{z.x, z.y, boundary(), map});
      }
    }
  }

 private:
  double boundary() const { return phase0_ + kTwoPi * double(k_); }

  const Parameters& p_;
  const FlightMap flights_[2];
  const double phase0_, end_;
  long k_ = 1;
};

std::vector<SectionPoint> stroboscopic(const Parameters& p, const State& initial, const SimulationResult& r) {
  if (p.A0 == 0.0) throw InputError("section stroboscopic: A0 = 0 leaves no forcing period to sample at; use the stick or V section");
  std::vector<SectionPoint> out;
  const double end = r.final_state.phase;
  Stroboscope s(p, initial.phase, end);
  const int first = initial.y > p.V ? 1 : initial.y < p.V ? 2 : 0;
  // The last segment includes its end: the run's last period end is its final state.
  const double past = end + kTwoPi;
  if (r.points.empty() || r.points.front().phase > initial.phase)
    s.segment(first, initial.x, initial.y, initial.phase, r.points.empty() ? past : r.points.front().phase, out);
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const SwitchingPoint& q = r.points[k];
    s.segment(q.map, q.x, p.V, q.phase, k + 1 < r.points.size() ? r.points[k + 1].phase : past, out);
  }
  return out;
}

}  // namespace

std::string section_name(SectionKind k) {
  switch (k) {
    case SectionKind::stroboscopic: return "stroboscopic";
    case SectionKind::stick: return "stick";
    case SectionKind::boundary: return "V";
  }
  return "?";
}

std::optional<SectionKind> section_from_name(const std::string& name) {
  for (SectionKind k : {SectionKind::stroboscopic, SectionKind::stick, SectionKind::boundary})
    if (name == section_name(k)) return k;
  return std::nullopt;
}

std::vector<SectionPoint> section_points(const Parameters& p, const State& initial, const SimulationResult& r, SectionKind kind) {
  if (kind == SectionKind::stroboscopic) return stroboscopic(p, initial, r);
  std::vector<SectionPoint> out;
  for (const SwitchingPoint& q : r.points)
    if (kind == SectionKind::boundary || q.map == 0) out.push_back(SectionPoint{q.x, p.V, q.phase, q.map});
  return out;
}

}  // namespace stickslip
