#include "orbit_output.hpp"

#include "output.hpp"
#include "stickslip/events.hpp"

namespace stickslip::cli {

std::string orbit_status_name(OrbitStatus s) {
  switch (s) {
    case OrbitStatus::admissible: return "admissible";
    case OrbitStatus::inadmissible: return "inadmissible";
    case OrbitStatus::not_converged: return "not converged";
  }
  return "?";
}

nlohmann::json stability_json(const Stability& st) {
  nlohmann::json e = nlohmann::json::array();
  for (int i = 0; i < st.count; ++i) e.push_back({{"re", st.eigenvalues[i].real()}, {"im", st.eigenvalues[i].imag()}});
  return e;
}

std::string repeated_orbit(const Structure& s, const Parameters& p, const Eigen::VectorXd& u) {
  if (structure_powers(s).empty() || u.size() != static_cast<Eigen::Index>(EquationSystem(s, p).size())) return "";
  const auto r = reduced_orbit(EquationSystem(s, p), u);
  return r ? "the orbit of " + r->structure.describe() + " traversed " + std::to_string(r->repeats) + " times" : "";
}

nlohmann::json orbit_json(const Structure& s, const Parameters& p, const Orbit& o, const std::string& solver,
                          const std::string& reason) {
  nlohmann::json j;
  j["structure"] = s.str();
  j["structure_as_given"] = s.word();
  j["periods"] = s.periods();
  if (o.status != OrbitStatus::not_converged)
    if (const std::string r = repeated_orbit(s, p, o.unknowns); !r.empty()) j["repeats"] = r;
  j["autonomous"] = p.A0 == 0.0;
  if (o.status != OrbitStatus::not_converged) j["period"] = o.period;
  j["parameters"] = to_json(p);
  j["flows"] = flows_json(p);
  j["admissible"] = o.ok();
  j["status"] = orbit_status_name(o.status);
  j["points"] = nlohmann::json::array();
  for (const OrbitPoint& q : o.points)
    j["points"].push_back({{"map", q.map}, {"x", q.x}, {"phase", reduced_phase(q.phase)}, {"duration", q.duration},
                           {"t", q.phase / p.omega}, {"F1", q.F1}, {"F2", q.F2}});
  j["eigenvalues"] = o.status == OrbitStatus::not_converged ? nlohmann::json::array() : stability_json(o.stability);
  if (o.stability.trivial) j["trivial_multiplier"] = *o.stability.trivial;
  j["stable"] = o.status != OrbitStatus::not_converged && o.stability.stable;
  if (o.neutral) j["neutral"] = true;  // only then, so other reports stay as they were
  j["bifurcation_tests"] = {{"saddle_node", o.stability.saddle_node},
                            {"period_doubling", o.stability.period_doubling},
                            {"neimark_sacker", o.stability.neimark_sacker}};
  j["residual"] = o.residual;
  j["degenerate"] = o.degenerate;
  if (o.degenerate) j["degeneracy"] = o.degeneracy;
  j["admissibility"] = nlohmann::json::array();
  for (const auto& c : o.admissibility.checks)
    j["admissibility"].push_back({{"condition", c.condition}, {"map", c.map}, {"margin", c.margin}, {"ok", c.ok}, {"detail", c.detail}});
  j["seed"] = seed_kind_name(o.seed);
  j["seed_detail"] = o.seed_detail;
  j["solver"] = {{"name", solver}, {"stop", solver_stop_name(o.solver.stop)}, {"iterations", o.solver.iterations},
                 {"report", o.solver.brief_report()}};
  j["time_ms"] = o.time_ms;
  if (!o.ok()) j["reason"] = reason;
  j["attempts"] = o.attempts;
  return j;
}

}  // namespace stickslip::cli
