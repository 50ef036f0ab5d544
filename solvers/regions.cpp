#include "stickslip/regions.hpp"

#include <algorithm>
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

}  // namespace

bool RegionsOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "regions: " + m;
    return false;
  };
  const Window& w = window;
  if (w.x == w.y) return fail("--x and --y must be different parameters");
  if (!(std::isfinite(w.x0) && std::isfinite(w.x1) && w.x0 < w.x1)) return fail("--xrange must be two finite values A,B with A < B");
  if (!(std::isfinite(w.y0) && std::isfinite(w.y1) && w.y0 < w.y1)) return fail("--yrange must be two finite values C,D with C < D");
  if (lines < 0 || lines > 200) return fail("lines must be in [0, 200]");
  if (check_points < 0 || check_points > 1000000) return fail("--check " + std::to_string(check_points) + " must be in [0, 1e6]");
  return atlas.is_valid(why);
}

std::vector<std::string> RegionMap::structures_at(double x, double y) const {
  // The nearest atlas line, the structures there, then the curves crossed on the way to y.
  if (lines.empty()) return {};
  const bool lx = window.log_x(), ly = window.log_y();
  std::size_t j = 0;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (std::abs(coord(line_values[i], ly) - coord(y, ly)) < std::abs(coord(line_values[j], ly) - coord(y, ly))) j = i;
  std::vector<std::string> set;
  for (const Branch* b : stable_at(lines[j], x)) set.push_back(label_of(b->structure));
  if (set.empty()) set.push_back("NM");
  const double yj = coord(line_values[j], ly), yp = coord(y, ly), cx = coord(x, lx);
  struct Crossing {
    double d;
    const EventCurve* c;
  };
  std::vector<Crossing> crossings;
  for (const EventCurve& c : curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double ax = coord(c.points[i][0], lx), bx = coord(c.points[i + 1][0], lx);
      if ((cx < std::min(ax, bx)) || (cx >= std::max(ax, bx)) || ax == bx) continue;
      const double ay = coord(c.points[i][1], ly), by = coord(c.points[i + 1][1], ly);
      const double yc = ay + (by - ay) * (cx - ax) / (bx - ax);
      if (yc > std::min(yj, yp) && yc < std::max(yj, yp)) crossings.push_back({std::abs(yc - yj), &c});
    }
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) { return a.d < b.d; });
  for (const Crossing& k : crossings) {
    const std::string a = label_of(k.c->structure), b = k.c->beyond ? label_of(*k.c->beyond) : "NM";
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
  if (y_scene > w.y0 && y_scene < w.y1) ys.push_back(y_scene);
  for (int i = 0; i < o.lines; ++i) {
    const double f = (i + 0.5) / o.lines;
    ys.push_back(w.log_y() ? w.y0 * std::pow(w.y1 / w.y0, f) : w.y0 + f * (w.y1 - w.y0));
  }
  AtlasOptions ao = o.atlas;
  ao.param = w.x;
  for (double y : ys) {
    Parameters q = p0;
    q.set(w.y, y);
    map.line_values.push_back(y);
    map.lines.push_back(map_range(q, {w.x0, w.x1}, ao));
  }
  // Every event on every line starts a curve, unless a curve found already passes through it
  // (the same boundary seen from its other side, or from another line).
  auto near_curve = [&](double x, double y) {
    const double cx = coord(x, w.log_x()), cy = coord(y, w.log_y());
    for (const EventCurve& c : map.curves)
      for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
        const double ax = coord(c.points[i][0], w.log_x()), ay = coord(c.points[i][1], w.log_y());
        const double bx = coord(c.points[i + 1][0], w.log_x()), by = coord(c.points[i + 1][1], w.log_y());
        const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
        const double f = len2 > 0.0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0, 1.0) : 0.0;
        if (std::hypot(ax + f * dx - cx, ay + f * dy - cy) < 1e-4) return true;
      }
    return false;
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
  if (o.check_points > 0) {
    CheckResult ck;
    std::mt19937 gen(o.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int i = 0; i < o.check_points; ++i) {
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
          if (orb.stability.stable) {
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
