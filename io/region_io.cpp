#include "stickslip/region_io.hpp"

#include <string>

namespace stickslip {

nlohmann::json region_map_json(const RegionMap& m) {
  nlohmann::json j;
  j["x"] = std::string(param_name(m.window.x));
  j["y"] = std::string(param_name(m.window.y));
  j["window"] = {{"x", {m.window.x0, m.window.x1}}, {"y", {m.window.y0, m.window.y1}}};
  j["curves"] = nlohmann::json::array();
  for (const EventCurve& c : m.curves) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : c.points) pts.push_back({p[0], p[1]});
    j["curves"].push_back({{"event", std::string(event_kind_name(c.kind))},
                           {"detail", c.detail},
                           {"between", {c.structure.str(), c.beyond_text()}},
                           {"points", pts},
                           {"ends", {c.ends[0], c.ends[1]}}});
  }
  // The curves of local bifurcations, only where the map has some (the documents of maps without
  // them stay as they were).
  if (!m.bifurcations.empty()) {
    nlohmann::json& b = j["bifurcation_curves"] = nlohmann::json::array();
    for (const EventCurve& c : m.bifurcations) {
      nlohmann::json pts = nlohmann::json::array(), c2 = nlohmann::json::array();
      for (const auto& p : c.points) pts.push_back({p[0], p[1]});
      for (const Codim2Point& p : c.codim2)
        c2.push_back({{"at", {p.x, p.y}}, {"events", {std::string(event_kind_name(p.first)), std::string(event_kind_name(p.second))}},
                      {"detail", p.detail}});
      b.push_back({{"event", std::string(event_kind_name(c.kind))},
                   {"detail", c.detail},
                   {"structure", c.structure.str()},
                   {"points", pts},
                   {"ends", {c.ends[0], c.ends[1]}},
                   {"codim2", c2}});
    }
  }
  j["regions"] = nlohmann::json::array();
  for (const RegionLabel& l : m.labels) j["regions"].push_back({{"structure", l.structure}, {"label_at", {l.x, l.y}}});
  j["codim2"] = nlohmann::json::array();
  for (const EventCurve& c : m.curves)
    for (const Codim2Point& p : c.codim2)
      j["codim2"].push_back({{"at", {p.x, p.y}},
                             {"events", {std::string(event_kind_name(p.first)), std::string(event_kind_name(p.second))}},
                             {"detail", p.detail}});
  j["island_lines"] = m.island_lines;
  j["codim2_lines"] = m.codim2_lines;
  j["unresolved"] = nlohmann::json::array();
  for (const UnresolvedCell& u : m.unresolved)
    j["unresolved"].push_back({{"x", {u.x0, u.x1}}, {"y", {u.y0, u.y1}}, {"reason", u.reason}});
  if (m.check) {
    nlohmann::json d = nlohmann::json::array();
    for (const auto& x : m.check->disagreements)
      d.push_back({{"at", {x.x, x.y}}, {"predicted", x.predicted}, {"simulated", x.simulated}, {"explanation", x.explanation}});
    j["check"] = {{"points", m.check->points}, {"agree", m.check->agree}, {"rate", m.check->rate()},
                  {"islands_seeded", m.check->islands}, {"disagreements", d}};
  }
  j["time_ms"] = m.time_ms;
  return j;
}

}  // namespace stickslip
