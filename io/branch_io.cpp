#include "stickslip/branch_io.hpp"

#include <cmath>
#include <numbers>

#include "stickslip/provenance.hpp"

namespace stickslip {

double reduced_phase(double phase) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double r = std::fmod(phase, two_pi);
  if (r < 0.0) r += two_pi;
  if (r >= two_pi) r -= two_pi;
  return r;
}

nlohmann::json event_json(const Event& e) {
  return {{"direction", e.direction == Direction::up ? "up" : "down"},
          {"event", std::string(event_kind_name(e.kind))},
          {"value", e.value},
          {"bracket", e.bracket},
          {"next_structure", e.next ? nlohmann::json(e.next->str()) : e.beyond_no_contact ? nlohmann::json("NM") : nlohmann::json(nullptr)},
          {"detail", e.detail}};
}

namespace {

nlohmann::json point_json(const Branch& b, const BranchPoint& p) {
  const std::size_t n = b.structure.size();
  nlohmann::json pts = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const double ph = p.unknowns[2 * k + 1];
    // The last map ends one period after the first point: 2πN, or an unforced orbit's Θ = Ω T.
    const double omega = b.param == Param::omega ? p.value : b.params.omega;
    const double ph1 = k + 1 < n ? p.unknowns[2 * k + 3] : p.unknowns[1] + p.period * omega;
    pts.push_back({{"map", b.structure.map(k)}, {"x", p.unknowns[2 * k]}, {"phase", reduced_phase(ph)}, {"duration", ph1 - ph}});
  }
  nlohmann::json eig = nlohmann::json::array();
  for (int i = 0; i < p.stability.count; ++i)
    eig.push_back({{"re", p.stability.eigenvalues[i].real()}, {"im", p.stability.eigenvalues[i].imag()}});
  return {{"value", p.value}, {"period", p.period}, {"points", pts}, {"eigenvalues", eig}, {"stable", p.stability.stable}};
}

}  // namespace

nlohmann::json branch_json(const Branch& b) {
  nlohmann::json j;
  j["structure"] = b.structure.str();
  j["periods"] = b.structure.periods();
  j["param"] = std::string(param_name(b.param));
  j["parameters"] = parameters_json(b.params);
  j["flows"] = flows_json(b.params);
  j["range"] = {b.low(), b.high()};
  j["start"] = b.start;
  j["ends"] = nlohmann::json::array();
  for (const BranchEnd& e : b.ends) j["ends"].push_back(event_json(e.event));
  j["events"] = nlohmann::json::array();
  for (const Event& e : b.events)
    if (!is_terminal(e.kind)) j["events"].push_back(event_json(e));
  j["unstable"] = nlohmann::json::array();
  for (const auto& [lo, hi] : b.unstable) j["unstable"].push_back({lo, hi});
  j["points"] = nlohmann::json::array();
  for (const BranchPoint& p : b.points) j["points"].push_back(point_json(b, p));
  j["summary"] = {{"steps", b.summary.steps}, {"rejected", b.summary.rejected}, {"time_ms", b.summary.time_ms},
                  {"report", b.summary.brief_report()}};
  return j;
}

void write_branch_csv(std::ostream& out, const Branch& b) {
  out.precision(15);
  out << param_name(b.param) << ",stable,abs_l1,abs_l2,re_l1,re_l2";
  for (std::size_t k = 0; k < b.structure.size(); ++k) out << ",map" << k << ",x" << k << ",phase" << k;
  out << '\n';
  for (const BranchPoint& p : b.points) {
    const auto& l = p.stability.eigenvalues;
    out << p.value << ',' << p.stability.stable << ',' << std::abs(l[0]) << ',' << std::abs(l[1]) << ',' << l[0].real()
        << ',' << l[1].real();
    for (std::size_t k = 0; k < b.structure.size(); ++k)
      out << ',' << b.structure.map(k) << ',' << p.unknowns[2 * k] << ',' << reduced_phase(p.unknowns[2 * k + 1]);
    out << '\n';
  }
}

}  // namespace stickslip
