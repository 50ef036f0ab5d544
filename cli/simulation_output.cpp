#include "simulation_output.hpp"

#include "output.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/structure.hpp"
#include "sweep_output.hpp"

namespace stickslip::cli {

std::vector<SystemSwitchingPoint> canonical_points(const SystemSteadyState& s) {
  if (s.kind != SteadyKind::periodic || s.points.empty()) return {};
  const std::vector<JointDomain> canon = joint_parse(joint_word(s.maps), static_cast<int>(s.maps.front().size()));
  const std::size_t n = s.points.size();
  for (std::size_t off = 0; off < n; ++off) {
    bool same = true;
    for (std::size_t k = 0; k < n && same; ++k) same = s.points[(off + k) % n].domain == canon[k];
    if (!same) continue;
    std::vector<SystemSwitchingPoint> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back(s.points[(off + k) % n]);
    return out;
  }
  return s.points;
}

std::vector<SwitchingPoint> canonical_points(const SteadyState& s) {
  if (s.kind != SteadyKind::periodic) return {};
  const Structure st = Structure::from_maps(s.maps, s.periods);
  const std::size_t r = st.canonical_offset(), n = s.points.size();
  std::vector<SwitchingPoint> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(s.points[(k + r) % n]);
  return out;
}

nlohmann::json point_json(const Parameters& p, const SwitchingPoint& q) {
  nlohmann::json j = to_json(q, true);
  if (p.A0 != 0.0) return j;
  j.erase("phase");
  j["t"] = q.phase / p.omega;
  j["duration"] = q.duration / p.omega;
  return j;
}

nlohmann::json simulation_json(const Parameters& p, const SimulationResult& r, const State& initial,
                               double requested_periods, double time_ms) {
  const bool periodic = r.steady.kind == SteadyKind::periodic;
  nlohmann::json j;
  j["structure"] = periodic ? nlohmann::json(Structure::from_maps(r.steady.maps, r.steady.periods).str())
                            : nlohmann::json(nullptr);
  j["periods"] = periodic ? nlohmann::json(r.steady.periods) : nlohmann::json(nullptr);
  j["parameters"] = to_json(p);
  if (p.A0 == 0.0) j["parameters"].erase("omega");  // Ω means nothing without forcing
  j["flows"] = flows_json(p);
  j["points"] = nlohmann::json::array();
  for (const SwitchingPoint& q : canonical_points(r.steady)) j["points"].push_back(point_json(p, q));
  j["steady"] = steady_kind_name(r.steady.kind);
  if (!periodic) j["reason"] = r.steady.reason;
  j["closure"] = periodic ? nlohmann::json(r.steady.closure) : nlohmann::json(nullptr);
  j["degenerate"] = r.steady.degenerate;
  if (r.steady.degenerate) j["degeneracy"] = r.steady.degeneracy;
  j["initial"] = {{"x0", initial.x}, {"y0", initial.y}, {"phase0", initial.phase}};
  j["simulated_periods"] = r.simulated_periods;
  j["requested_periods"] = requested_periods;
  j["period_unit"] = run_period_unit(p);
  j["run_period"] = run_period(p);
  j["stop"] = simulation_stop_name(r.stop);
  j["stop_detail"] = r.message;
  j["maps_applied"] = r.points.size();
  j["time_ms"] = time_ms;
  return j;
}

}  // namespace stickslip::cli
