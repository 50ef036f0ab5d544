// The engine's outputs on the paper's scene, written as text at full precision: the atlas of the
// default range, and the four region maps of the guide (curves, codimension-two points, and the
// labels on a grid). tests/make_engine_reference writes them to tests/reference/engine/ (see the
// README there); tests/test_identical_outputs computes them afresh and compares, numbers within
// 1e-12 relative, text exactly.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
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
       << (c.beyond_text()) << "\"," << c.parent << ',' << c.meeting << '\n';
    for (const auto& p : c.points) os << "p," << full(p[0]) << ',' << full(p[1]) << '\n';
    for (const Codim2Point& q : c.codim2)
      os << "codim2," << full(q.x) << ',' << full(q.y) << ',' << event_kind_name(q.first) << ',' << event_kind_name(q.second) << ','
         << full(q.bracket) << ',' << q.fired << '\n';
  }
  return os.str();
}

inline RegionMap guide_map(const Window& w) {
  RegionsOptions o;
  o.window = w;
  return map_regions(Parameters::paper(), o);
}

// A curve of a curves file (curves_text): its header, points and codimension-two points.
struct ReferenceCurve {
  std::string header;  // kind and "structure | beyond"
  int parent = -1;     // the curve whose codimension-two point `meeting` it started from
  std::size_t meeting = 0;
  std::vector<std::array<double, 2>> points;
  struct Meeting {
    double x = 0.0, y = 0.0;
    std::string kinds;  // "first,second"
    double bracket = 0.0;  // how well it was located
    int fired = 1;         // how many events met there at once
    bool clean() const { return fired == 1 && bracket <= 1e-9; }
  };
  std::vector<Meeting> codim2;
};

std::vector<std::string> fields(const std::string& line);

inline std::vector<ReferenceCurve> parse_curves(const std::string& text) {
  std::vector<ReferenceCurve> out;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const std::vector<std::string> f = fields(line);
    if (f[0] == "curve") out.push_back(ReferenceCurve{f[2] + "," + f[3], std::stoi(f[4]), std::stoul(f[5]), {}, {}});
    else if (f[0] == "p") out.back().points.push_back({std::stod(f[1]), std::stod(f[2])});
    else if (f[0] == "codim2") out.back().codim2.push_back({std::stod(f[1]), std::stod(f[2]), f[3] + "," + f[4], std::stod(f[5]), std::stoi(f[6])});
  }
  return out;
}

inline std::string header_of(const EventCurve& c) {
  return std::string(event_kind_name(c.kind)) + ",\"" + c.structure.str() + " | " + (c.beyond_text()) + "\"";
}

// How far point p is from the converged curve c, relative: p is refined onto c (refine_at) from
// the nearest point of c, holding the coordinate along which c runs faster there, and the other
// coordinate compared. Infinity when the refinement does not converge.
inline double off_curve(const EventCurve& c, const Window& w, const std::array<double, 2>& p) {
  auto scaled = [&](const std::array<double, 2>& q) {
    return std::array<double, 2>{w.log_x() ? std::log(q[0]) : q[0] / (w.x1 - w.x0), w.log_y() ? std::log(q[1]) : q[1] / (w.y1 - w.y0)};
  };
  const std::array<double, 2> sp = scaled(p);
  std::size_t best = 0;
  double bd = INFINITY;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const std::array<double, 2> q = scaled(c.points[i]);
    const double d = std::hypot(q[0] - sp[0], q[1] - sp[1]);
    if (d < bd) bd = d, best = i;
  }
  // A point the map reproduces (its own point, to 1e-12) is on its curve: refining there at a fixed
  // coordinate can be worse than that next to a meeting of several functions (fig15a's grazing
  // curve of 20 | (20)^2 put its own point 1e-6 from a meeting of four 2.7e-8 off).
  const auto& nb = c.points[best];
  if (std::abs(nb[0] - p[0]) <= 1e-12 * std::max(1.0, std::abs(p[0])) && std::abs(nb[1] - p[1]) <= 1e-12 * std::max(1.0, std::abs(p[1])))
    return 0.0;
  const std::size_t a = best > 0 ? best - 1 : best, b = best + 1 < c.points.size() ? best + 1 : best;
  const std::array<double, 2> qa = scaled(c.points[a]), qb = scaled(c.points[b]);
  const int axis = std::abs(qb[0] - qa[0]) >= std::abs(qb[1] - qa[1]) ? 0 : 1;
  const auto q = refine_at(c, best, axis, p[static_cast<std::size_t>(axis)]);
  if (!q) return INFINITY;
  const std::size_t other = axis == 0 ? 1 : 0;
  return std::abs((*q)[other] - p[other]) / std::max(1.0, std::abs(p[other]));
}

// Whether the points lie on curve c (the two ends excluded, unless there are only two: those are
// compared with c's own ends); a sample of them when `sample`. The first point off, or "".
inline std::string on_curve(const EventCurve& c, const Window& w, const std::vector<std::array<double, 2>>& points, double tol,
                            bool sample) {
  const std::size_t n = points.size();
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); };
  std::ostringstream os;
  os << std::setprecision(17);
  if (n <= 2) {
    if (c.points.size() != n) return "another number of points";
    for (std::size_t i = 0; i < n; ++i)
      if (rel(c.points[i][0], points[i][0]) > tol || rel(c.points[i][1], points[i][1]) > tol) {
        os << "point (" << points[i][0] << ", " << points[i][1] << ") is not an end";
        return os.str();
      }
    return "";
  }
  const std::size_t step = sample ? std::max<std::size_t>(1, (n - 2) / 3) : 1;
  for (std::size_t i = 1; i + 1 < n; i += step) {
    if (points[i] == points.front() || points[i] == points.back()) continue;  // an end, stored twice
    if (const double d = off_curve(c, w, points[i]); !(d <= tol)) {
      os << "point (" << points[i][0] << ", " << points[i][1] << ") is " << d << " off";
      return os.str();
    }
  }
  return "";
}

// A region map's curves against reference curves, as sets: every reference curve has a curve of
// the same event and structures through all its points (within `tol`, off_curve; its two ends,
// where it leaves the window or meets another event, are compared as its codimension-two points,
// or directly for a curve of two points) with the same codimension-two points (kinds and the
// number of functions that fired exactly; places within `tol`, or within the two brackets where
// the curve's singular equations locate the point only so well), and every curve of the map has
// a reference curve. Also the labels. Every difference, one a line, or "".
inline std::string region_map_differs(const RegionMap& m, const std::vector<ReferenceCurve>& ref, const std::string& ref_labels,
                                      double tol) {
  std::vector<bool> used(m.curves.size(), false);
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); };
  std::ostringstream all;
  all << std::setprecision(17);
  for (std::size_t r = 0; r < ref.size(); ++r) {
    const ReferenceCurve& rc = ref[r];
    // Of the curves through a sample of its points (one boundary may be continued twice, from
    // either side), the one that starts nearest.
    std::optional<std::size_t> match;
    double nearest = INFINITY;
    for (std::size_t j = 0; j < m.curves.size(); ++j) {
      if (used[j] || header_of(m.curves[j]) != rc.header) continue;
      const double d = std::hypot(rel(m.curves[j].points[0][0], rc.points[0][0]), rel(m.curves[j].points[0][1], rc.points[0][1]));
      if (d < nearest && on_curve(m.curves[j], m.window, rc.points, tol, true).empty()) match = j, nearest = d;
    }
    std::ostringstream os;
    os << std::setprecision(17) << "\n  reference curve " << r << " (" << rc.header << ", from " << rc.points[0][0] << ", "
       << rc.points[0][1] << "): ";
    if (!match) {
      all << os.str() << "no curve of the map passes through it";
      continue;
    }
    used[*match] = true;
    const EventCurve& c = m.curves[*match];
    if (const std::string off = on_curve(c, m.window, rc.points, tol, false); !off.empty()) {
      all << os.str() << off << " of the map's curve " << *match;
      continue;
    }
    if (c.codim2.size() != rc.codim2.size()) {
      all << os.str() << "the map's curve " << *match << " has " << c.codim2.size() << " codimension-two points, not " << rc.codim2.size();
      continue;
    }
    for (std::size_t i = 0; i < rc.codim2.size(); ++i) {
      const auto& a = rc.codim2[i];
      const Codim2Point& b = c.codim2[i];
      const std::string kinds = std::string(event_kind_name(b.first)) + "," + std::string(event_kind_name(b.second));
      const double t = std::max(tol, 2.0 * (a.bracket + b.bracket));
      if (kinds != a.kinds || b.fired != a.fired || rel(b.x, a.x) > t || rel(b.y, a.y) > t)
        all << os.str() << "its codimension-two point " << a.kinds << " at (" << a.x << ", " << a.y << ") is " << kinds << " at ("
            << b.x << ", " << b.y << ")";
    }
  }
  for (std::size_t j = 0; j < m.curves.size(); ++j) {
    if (used[j]) continue;
    all << "\n  the map's curve " << j << " (" << header_of(m.curves[j]) << ", from " << m.curves[j].points[0][0] << ", "
             << m.curves[j].points[0][1] << ") is not in the reference";
  }
  std::istringstream sr(ref_labels), sa(labels_text(m));
  std::string lr, la;
  while (std::getline(sr, lr) && std::getline(sa, la))
    if (la != lr) all << "\n  labels: '" << lr << "' is '" << la << "'";
  return all.str();
}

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
