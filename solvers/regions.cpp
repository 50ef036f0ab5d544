#include "stickslip/regions.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

namespace stickslip {

namespace {

double coord(double v, bool log) { return log ? std::log(v) : v; }

constexpr std::size_t kMaxCurves = 400;  // a guard against curves spawning curves without end

std::string label_of(const Structure& s) { return s.describe(); }

// The stable branches of an atlas at x.
std::vector<const Branch*> stable_at(const Atlas& a, double x) {
  std::vector<const Branch*> out;
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    if (x < br.low() - 1e-12 || x > br.high() + 1e-12) continue;
    bool stable = true;
    for (const auto& [lo, hi] : br.unstable) stable = stable && (x < lo || x > hi);
    if (stable) out.push_back(&br);
  }
  return out;
}

// Whether a simulated steady state of a doubled word is an orbit of its own, not the shorter
// orbit traversed twice: its equations seeded by the simulated points converge to one whose two
// halves differ.
bool distinct_doubled(const Structure& found, const SteadyState& st, const Parameters& q) {
  const std::size_t n = found.size();
  Eigen::VectorXd u = unknowns_of(st);
  EquationSystem sys(found, q);
  SolveOptions so;
  if (!converge(sys, u, so).converged()) return false;
  double gap = 0.0;
  for (std::size_t k = 0; k < n / 2; ++k) gap = std::max(gap, std::abs(u[2 * k] - u[2 * (k + n / 2)]) / (1.0 + std::abs(u[2 * k])));
  return gap > 1e-7;
}

}  // namespace

bool RegionsOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "regions: " + m;
    return false;
  };
  const Window& w = window;
  auto range = [](double a, double b) {
    std::ostringstream os;
    os << a << ',' << b;
    return os.str();
  };
  if (w.x == w.y) return fail("--x and --y are both " + std::string(param_name(w.x)) + "; they must be different parameters");
  if (!(std::isfinite(w.x0) && std::isfinite(w.x1) && w.x0 < w.x1)) return fail("--xrange " + range(w.x0, w.x1) + " must be two finite values A,B with A < B");
  if (!(std::isfinite(w.y0) && std::isfinite(w.y1) && w.y0 < w.y1)) return fail("--yrange " + range(w.y0, w.y1) + " must be two finite values C,D with C < D");
  if (lines < 0 || lines > 200) return fail("--lines " + std::to_string(lines) + " must be in [0, 200]");
  if (columns < 0 || columns > 200) return fail("--columns " + std::to_string(columns) + " must be in [0, 200]");
  if (check_points < 0 || check_points > 1000000) return fail("--check " + std::to_string(check_points) + " must be in [0, 1e6]");
  return atlas.is_valid(why);
}

namespace {

// Where the curves cross the vertical line at cx (scaled coordinates), as (height, curve).
std::vector<std::pair<double, const EventCurve*>> column_crossings(const std::vector<EventCurve>& curves, double cx,
                                                                  bool lx, bool ly) {
  std::vector<std::pair<double, const EventCurve*>> out;
  for (const EventCurve& c : curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double ax = coord(c.points[i][0], lx), bx = coord(c.points[i + 1][0], lx);
      if ((cx < std::min(ax, bx)) || (cx >= std::max(ax, bx)) || ax == bx) continue;
      const double ay = coord(c.points[i][1], ly), by = coord(c.points[i + 1][1], ly);
      out.emplace_back(ay + (by - ay) * (cx - ax) / (bx - ax), &c);
    }
  return out;
}

std::vector<std::string> stable_set(const Atlas& a, double x) {
  std::vector<std::string> set;
  for (const Branch* b : stable_at(a, x)) set.push_back(label_of(b->structure));
  if (set.empty()) set.push_back("NM");
  std::sort(set.begin(), set.end());
  return set;
}

}  // namespace

std::vector<std::string> RegionMap::structures_at(double x, double y) const {
  if (lines.empty()) return {};
  const bool lx = window.log_x(), ly = window.log_y();
  const double cx = coord(x, lx), cy = coord(y, ly);
  const auto cuts = column_crossings(curves, cx, lx, ly);
  // A line that reaches (x, y) without crossing a curve labels it directly: of those, the nearest.
  {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const double yl = coord(line_values[i], ly);
      const bool clear = std::none_of(cuts.begin(), cuts.end(), [&](const auto& k) {
        return k.first > std::min(yl, cy) && k.first < std::max(yl, cy);
      });
      if (clear && (!best || std::abs(yl - cy) < std::abs(coord(line_values[*best], ly) - cy))) best = i;
    }
    if (best) return stable_set(lines[*best], x);
  }
  // Otherwise the nearest atlas line, the structures there, then the curves crossed on the way
  // (each swaps its two structures).
  std::size_t j = 0;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (std::abs(coord(line_values[i], ly) - cy) < std::abs(coord(line_values[j], ly) - cy)) j = i;
  std::vector<std::string> set = stable_set(lines[j], x);
  const double yj = coord(line_values[j], ly);
  std::vector<std::pair<double, const EventCurve*>> crossings;
  for (const auto& [h, c] : cuts)
    if (h > std::min(yj, cy) && h < std::max(yj, cy)) crossings.emplace_back(std::abs(h - yj), c);
  std::sort(crossings.begin(), crossings.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // One boundary continued twice (from either side, or from two starts) is crossed once: drop a
  // crossing of the same two structures right after another (within 1e-3 in scaled y).
  auto pair_of = [](const EventCurve* c) {
    std::array<std::string, 2> p{label_of(c->structure), c->beyond ? label_of(*c->beyond) : "NM"};
    std::sort(p.begin(), p.end());
    return p;
  };
  for (std::size_t i = 1; i < crossings.size();)
    if (crossings[i].first - crossings[i - 1].first < 1e-3 && pair_of(crossings[i].second) == pair_of(crossings[i - 1].second))
      crossings.erase(crossings.begin() + static_cast<std::ptrdiff_t>(i));
    else
      ++i;
  for (const auto& [d, c] : crossings) {
    const std::string a = label_of(c->structure), b = c->beyond ? label_of(*c->beyond) : "NM";
    bool swapped = false;
    for (std::string& s : set) {
      if (s == a) s = b, swapped = true;
      else if (s == b) s = a, swapped = true;
    }
    if (!swapped) return {};  // the curves do not decide it
  }
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  if (set.size() > 1) set.erase(std::remove(set.begin(), set.end(), "NM"), set.end());
  return set;
}

RegionMap map_regions(const Parameters& p0, const RegionsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const Window& w = o.window;
  for (double x : {w.x0, w.x1})
    for (double y : {w.y0, w.y1}) {
      Parameters q = p0;
      q.set(w.x, x);
      q.set(w.y, y);
      q.validate();
    }
  RegionMap map;
  map.window = w;
  map.params = p0;
  // The lines: the scene's own y (when inside the window) and `lines` more spread over it.
  std::vector<double> ys;
  const double y_scene = p0.get(w.y);
  if (o.scene_line && y_scene > w.y0 && y_scene < w.y1) ys.push_back(y_scene);
  // The window's own edges too, so that points near them are labelled from a line next to them.
  for (int i = 0; i < o.lines; ++i) {
    const double f = (i + 0.5) / o.lines;
    ys.push_back(w.log_y() ? w.y0 * std::pow(w.y1 / w.y0, f) : w.y0 + f * (w.y1 - w.y0));
  }
  if (o.lines > 0) {
    ys.push_back(w.y0);
    ys.push_back(w.y1);
  }
  AtlasOptions ao = o.atlas;
  ao.param = w.x;
  auto news = [&](double fraction, const std::string& line) {
    if (o.progress) o.progress(Progress{fraction, line});
  };
  for (double y : ys) {
    Parameters q = p0;
    q.set(w.y, y);
    map.line_values.push_back(y);
    map.lines.push_back(map_range(q, {w.x0, w.x1}, ao));
    news(0.4 * static_cast<double>(map.lines.size()) / static_cast<double>(ys.size()),
         "atlas line " + std::string(param_name(w.y)) + " = " + std::to_string(y));
  }
  // Every event on every line starts a curve, unless a curve found already passes through it
  // (the same boundary seen from its other side, or from another line).
  auto passes_near = [&](const EventCurve& c, double x, double y) {
    const double cx = coord(x, w.log_x()), cy = coord(y, w.log_y());
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double ax = coord(c.points[i][0], w.log_x()), ay = coord(c.points[i][1], w.log_y());
      const double bx = coord(c.points[i + 1][0], w.log_x()), by = coord(c.points[i + 1][1], w.log_y());
      const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
      const double f = len2 > 0.0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0, 1.0) : 0.0;
      if (std::hypot(ax + f * dx - cx, ay + f * dy - cy) < 1e-4) return true;
    }
    return false;
  };
  auto near_curve = [&](double x, double y) {
    return std::any_of(map.curves.begin(), map.curves.end(), [&](const EventCurve& c) { return passes_near(c, x, y); });
  };
  for (std::size_t j = 0; j < map.lines.size(); ++j) {
    for (const AtlasBranch& b : map.lines[j].branches)
      for (const BranchEnd& e : b.branch.ends) {
        if (e.event.kind == EventKind::range_end || near_curve(e.event.value, map.line_values[j])) continue;
        Parameters q = p0;
        q.set(w.y, map.line_values[j]);
        q.set(w.x, e.event.value);
        const EquationSystem sys(b.branch.structure, q);
        if (auto c = continue_event(sys, e.event, w, o.curves)) map.curves.push_back(std::move(*c));
      }
    // Labels: each stable branch at its middle, each stretch without contact.
    for (const AtlasBranch& b : map.lines[j].branches) {
      if (!b.branch.unstable.empty()) continue;
      const double mid = w.log_x() ? std::sqrt(b.branch.low() * b.branch.high()) : 0.5 * (b.branch.low() + b.branch.high());
      map.labels.push_back(RegionLabel{b.branch.structure.str(), mid, map.line_values[j]});
    }
    for (const auto& [lo, hi] : map.lines[j].no_contact)
      map.labels.push_back(RegionLabel{"NM", w.log_x() ? std::sqrt(lo * hi) : 0.5 * (lo + hi), map.line_values[j]});
  }
  // Atlases along x = const (columns) catch the curves that cross no line: they start curves
  // from their events too, but do not label.
  AtlasOptions ac = o.atlas;
  ac.param = w.y;
  for (int i = 0; i < o.columns; ++i) {
    const double f = (i + 0.5) / o.columns;
    const double x = w.log_x() ? w.x0 * std::pow(w.x1 / w.x0, f) : w.x0 + f * (w.x1 - w.x0);
    Parameters q = p0;
    q.set(w.x, x);
    map.column_values.push_back(x);
    news(0.4 + 0.3 * (i + 1.0) / o.columns, "atlas column " + std::string(param_name(w.x)) + " = " + std::to_string(x) + ", " +
                                                std::to_string(map.curves.size()) + " curves");
    const Atlas a = map_range(q, {w.y0, w.y1}, ac);
    for (const AtlasBranch& b : a.branches)
      for (const BranchEnd& e : b.branch.ends) {
        if (e.event.kind == EventKind::range_end || near_curve(x, e.event.value)) continue;
        q.set(w.y, e.event.value);
        const EquationSystem sys(b.branch.structure, q);
        if (auto c = continue_event(sys, e.event, w, o.curves)) map.curves.push_back(std::move(*c));
      }
  }
  // At a codimension-two point a second boundary meets the curve: continue it from there, unless
  // a curve of the same boundary (between the same two structures, seen from either side: a stick
  // onset of one is a stick vanishing of the other) passes there.
  for (std::size_t i = 0; i < map.curves.size() && map.curves.size() < kMaxCurves; ++i)
    for (std::size_t j = 0; j < map.curves[i].codim2.size(); ++j) {
      const Codim2Point c2 = map.curves[i].codim2[j];
      if (!c2.meeting) continue;
      const auto& [on, e] = *c2.meeting;
      // Families of ever longer words (the atlas stops them at its maximum word) stop here too.
      if (on.size() > o.atlas.max_word || (e.next && e.next->size() > o.atlas.max_word)) continue;
      const bool known = std::any_of(map.curves.begin(), map.curves.end(), [&](const EventCurve& c) {
        const bool same = (c.structure == on && c.beyond == e.next) || (e.next && c.structure == *e.next && c.beyond && *c.beyond == on);
        return same && passes_near(c, c2.x, c2.y);
      });
      if (known) continue;
      Parameters q = p0;
      q.set(w.x, c2.x);
      q.set(w.y, c2.y);
      if (!q.is_valid(nullptr)) continue;
      const EquationSystem sys(on, q);
      // A boundary that cannot be followed a step from the meeting point adds nothing to the map.
      if (auto c = continue_event(sys, e, w, o.curves); c && c->points.size() >= 2) map.curves.push_back(std::move(*c));
    }
  if (o.check_points > 0) {
    CheckResult ck;
    std::mt19937 gen(o.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int i = 0; i < o.check_points; ++i) {
      if (i % 25 == 0) news(0.8 + 0.2 * i / o.check_points, "check: " + std::to_string(i) + " points simulated");
      const double fx = U(gen), fy = U(gen);
      const double x = w.log_x() ? w.x0 * std::pow(w.x1 / w.x0, fx) : w.x0 + fx * (w.x1 - w.x0);
      const double y = w.log_y() ? w.y0 * std::pow(w.y1 / w.y0, fy) : w.y0 + fy * (w.y1 - w.y0);
      Parameters q = p0;
      q.set(w.x, x);
      q.set(w.y, y);
      // The simulator from rest; when it does not settle, four times longer: a motion that still
      // repeats nothing is not periodic (quasi-periodic, where the undamped domain keeps its free
      // oscillation), which is what "NM" (no periodic motion reaching y = V) predicts.
      SimulateOptions so;
      so.periods = 1000;
      so.stop_when_settled = true;
      SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
      if (r.steady.kind == SteadyKind::unsettled) {
        so.periods = 4000;
        r = simulate(q, State{0.0, q.V, 0.0}, so);
      }
      const bool periodic = r.steady.kind == SteadyKind::periodic;
      const std::string seen = periodic ? label_of(Structure::from_maps(r.steady.maps, r.steady.periods))
                               : r.steady.kind == SteadyKind::no_contact ? "NM"
                                                                          : "not periodic";
      const std::vector<std::string> options = map.structures_at(x, y);
      ++ck.points;
      const bool nm = std::find(options.begin(), options.end(), "NM") != options.end();
      if (std::find(options.begin(), options.end(), seen) != options.end() || (nm && seen == "not periodic")) {
        ++ck.agree;
        continue;
      }
      std::string predicted;
      for (const std::string& o : options) predicted += (predicted.empty() ? "" : " or ") + o;
      CheckResult::Disagreement d{x, y, predicted.empty() ? "undecided" : predicted, seen, ""};
      // Explained by solving, at this point, the structures the map predicts: one that is an
      // admissible stable orbit here coexists with what the simulator found from rest; one that is
      // unstable through an eigenvalue below -1 has period-doubled into it.
      if (seen == "not periodic") {
        d.explanation = "the simulation does not settle (" + r.steady.reason + ")";
      } else if (options.empty()) {
        d.explanation = "the curves found do not decide this point (a curve ends at a codimension-two point nearby)";
      } else {
        d.explanation = "unexplained";
        const Structure found = Structure::from_maps(r.steady.maps, r.steady.periods);
        for (const std::string& a : options) {
          if (a == "NM") continue;
          const Structure sa = Structure::parse(a.substr(0, a.find(',')));
          SolveOptions so2;
          so2.use_simulation = false;
          const Orbit orb = solve(sa, q, so2);
          if (!orb.ok()) continue;
          const auto& l = orb.stability.eigenvalues;
          std::ostringstream os;
          if (orb.stability.stable && found == doubled(sa) && !distinct_doubled(found, r.steady, q)) {
            os << "unsettled transient: the simulated " << seen << " is " << a << " traversed twice (its equations, seeded by the "
               << "simulation, converge onto it); " << a << " is stable with |lambda| = " << orb.stability.spectral_radius
               << ", so slowly attracting that the simulation's noise keeps the closure of one period above the tolerance";
          } else if (orb.stability.stable) {
            // Coexistence, or a slow transient that passed the closure test early: a long run
            // from rest tells them apart.
            SimulateOptions lo;
            lo.periods = 16000;
            const SimulationResult rl = simulate(q, State{0.0, q.V, 0.0}, lo);
            const bool on_a = rl.steady.kind == SteadyKind::periodic && Structure::from_maps(rl.steady.maps, rl.steady.periods) == sa;
            if (on_a || (rl.steady.kind == SteadyKind::unsettled && found == doubled(sa)))
              os << "unsettled transient: " << a << " is an admissible stable orbit here (|lambda| = " << orb.stability.spectral_radius
                 << ") approached so slowly that " << seen << " passed the closure test first; a 16000-period run "
                 << (on_a ? "settles on " + a : "has not settled (" + rl.steady.reason + ")");
            else
              os << "coexistence: " << a << " is an admissible stable orbit here too (|lambda| = " << orb.stability.spectral_radius
                 << "); from rest the simulator settles on " << seen;
          } else if (found == doubled(sa) && l[0].imag() == 0.0 && std::min(l[0].real(), l[1].real()) < -1.0) {
            os << "period doubling: " << a << " exists here but is unstable (eigenvalue "
               << std::min(l[0].real(), l[1].real()) << "); the simulator settles on the doubled orbit " << seen;
          } else {
            continue;
          }
          d.explanation = os.str();
          break;
        }
      }
      ck.disagreements.push_back(d);
    }
    map.check = ck;
  }
  map.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

}  // namespace stickslip
