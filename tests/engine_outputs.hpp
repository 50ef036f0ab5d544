// The engine's outputs on the paper's scene, written as text at full precision: the atlas of the
// default range, and the four region maps of the guide (curves, codimension-two points, and the
// labels on a grid). tests/make_engine_reference writes them to tests/reference/engine/ (see the
// README there); tests/test_identical_outputs computes them afresh and compares, numbers within
// 1e-12 relative, text exactly.
#pragma once

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "stickslip/atlas.hpp"
#include "stickslip/regions.hpp"

namespace stickslip::testing {

inline std::string full(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

inline void write_event(std::ostream& os, const Event& e) {
  os << event_kind_name(e.kind) << ',' << full(e.value) << ',' << e.where << ',' << (e.next ? e.next->str() : "-") << ','
     << (e.direction == Direction::up ? 1 : -1) << ',' << e.beta << ',' << e.at_end << ",\"" << e.detail << "\"\n";
}

inline std::string atlas_text(const Atlas& a) {
  std::ostringstream os;
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    os << "branch," << br.structure.str() << ',' << full(br.low()) << ',' << full(br.high()) << ",\"" << b.origin << "\"\n";
    for (const BranchEnd& e : br.ends) {
      os << "end," << (e.direction == Direction::up ? "up" : "down") << ',';
      write_event(os, e.event);
    }
    for (const auto& [lo, hi] : br.unstable) os << "unstable," << full(lo) << ',' << full(hi) << '\n';
    for (const Event& e : br.events) {
      os << "event,";
      write_event(os, e);
    }
    for (const BranchPoint& p : br.points) {
      os << "point," << full(p.value) << ',' << p.stability.stable;
      for (Eigen::Index i = 0; i < p.unknowns.size(); ++i) os << ',' << full(p.unknowns[i]);
      os << '\n';
    }
  }
  for (const Event& e : a.events) {
    os << "atlas-event,";
    write_event(os, e);
  }
  for (const auto& [lo, hi] : a.no_contact) os << "no-contact," << full(lo) << ',' << full(hi) << '\n';
  for (const Unresolved& u : a.unresolved) os << "unresolved," << full(u.low) << ',' << full(u.high) << ",\"" << u.what << "\"\n";
  return os.str();
}

struct NamedWindow {
  const char* name;
  Window window;
};

// The guide's four windows (docs/guide.md, regions).
inline std::vector<NamedWindow> guide_windows() {
  return {{"fig15a", Window{Param::omega, Param::A0, 0.5, 100.0, 40.0, 200.0}},
          {"fig16a", Window{Param::omega, Param::b, 0.5, 100.0, 2.0, 60.0}},
          {"fig15b", Window{Param::omega, Param::A0, 0.5, 3.0, 40.0, 150.0}},
          {"fig16b", Window{Param::omega, Param::b, 0.5, 3.0, 10.0, 50.0}}};
}

// The labels on a 41 x 41 grid of the window (uniform on the plot's axes).
inline std::string labels_text(const RegionMap& m) {
  std::ostringstream os;
  const Window& w = m.window;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const double fx = (i + 0.25) / 41.0, fy = (j + 0.25) / 41.0;
      const double x = w.log_x() ? w.x0 * std::pow(w.x1 / w.x0, fx) : w.x0 + fx * (w.x1 - w.x0);
      const double y = w.log_y() ? w.y0 * std::pow(w.y1 / w.y0, fy) : w.y0 + fy * (w.y1 - w.y0);
      os << "label," << full(x) << ',' << full(y);
      for (const std::string& s : m.structures_at(x, y)) os << ",\"" << s << '"';
      os << '\n';
    }
  return os.str();
}

// The curves' points (as the CLI's --csv, at full precision) and their codimension-two points.
inline std::string curves_text(const RegionMap& m) {
  std::ostringstream os;
  for (std::size_t i = 0; i < m.curves.size(); ++i) {
    const EventCurve& c = m.curves[i];
    os << "curve," << i << ',' << event_kind_name(c.kind) << ",\"" << c.structure.str() << " | "
       << (c.beyond ? c.beyond->str() : "NM") << "\"\n";
    for (const auto& p : c.points) os << "p," << full(p[0]) << ',' << full(p[1]) << '\n';
    for (const Codim2Point& q : c.codim2)
      os << "codim2," << full(q.x) << ',' << full(q.y) << ',' << event_kind_name(q.first) << ',' << event_kind_name(q.second) << '\n';
  }
  return os.str();
}

inline RegionMap guide_map(const Window& w) {
  RegionsOptions o;
  o.window = w;
  return map_regions(Parameters::paper(), o);
}

// Splits a line into fields at commas outside quotes.
inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    if (ch == ',' && !quoted) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

// The first difference between two texts of these forms, or "" when they agree: numbers within
// `rel` relative (of max(1, |a|)), everything else exactly.
inline std::string first_difference(const std::string& a, const std::string& b, double rel = 1e-12) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (ga != gb) return "line " + std::to_string(line) + ": one text ends: '" + (ga ? la : lb) + "'";
    const auto fa = fields(la), fb = fields(lb);
    if (fa.size() != fb.size()) return "line " + std::to_string(line) + ": '" + la + "' vs '" + lb + "'";
    for (std::size_t i = 0; i < fa.size(); ++i) {
      if (fa[i] == fb[i]) continue;
      char* ea = nullptr;
      char* eb = nullptr;
      const double va = std::strtod(fa[i].c_str(), &ea), vb = std::strtod(fb[i].c_str(), &eb);
      const bool numbers = !fa[i].empty() && !fb[i].empty() && *ea == '\0' && *eb == '\0';
      if (numbers && std::abs(va - vb) <= rel * std::max(1.0, std::abs(va))) continue;
      return "line " + std::to_string(line) + " field " + std::to_string(i + 1) + ": '" + fa[i] + "' vs '" + fb[i] + "' in '" +
             la + "'";
    }
  }
}

}  // namespace stickslip::testing
