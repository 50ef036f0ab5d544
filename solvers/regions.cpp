#include "stickslip/regions.hpp"

#include <algorithm>
#include <atomic>
#include <numbers>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "stickslip/admissibility.hpp"
#include "stickslip/error.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/workers.hpp"

namespace stickslip {

namespace {

double coord(double v, bool log) { return log ? std::log(v) : v; }
double from_coord(double c, bool log) { return log ? std::exp(c) : c; }
// The window's extent along x (axis 0) or y (1), on the scale its axes use.
double span(const Window& w, int axis) {
  return axis == 0 ? coord(w.x1, w.log_x()) - coord(w.x0, w.log_x()) : coord(w.y1, w.log_y()) - coord(w.y0, w.log_y());
}

constexpr std::size_t kMaxCurves = 400;  // a guard against curves spawning curves without end

// Ordered by text (the order the labels are drawn and reported in), then made unique.
void sort_unique(std::vector<RegionStructure>& set) {
  std::stable_sort(set.begin(), set.end(), [](const RegionStructure& a, const RegionStructure& b) { return region_text(a) < region_text(b); });
  set.erase(std::unique(set.begin(), set.end()), set.end());
}

// Whether a stretch of branch br that is not unstable passes strictly over x. Branch::unstable
// holds parameter intervals: past a fold the branch covers an interval twice, and an unstable
// interval there hides the stable orbit beside it. A chord between two stable points (or ending
// at a located bifurcation, where the stable side meets the unstable one) is such a stretch.
bool stable_stretch_over(const Branch& br, double x) {
  const std::vector<BranchPoint>& pts = br.points;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const BranchPoint &p = pts[i], &q = pts[i + 1];
    if (!(x > std::min(p.value, q.value) && x < std::max(p.value, q.value))) continue;
    const bool ps = p.stability.stable || (p.bifurcation && i > 0 && pts[i - 1].stability.stable);
    const bool qs = q.stability.stable || (q.bifurcation && i + 2 < pts.size() && pts[i + 2].stability.stable);
    if (ps && qs) return true;
  }
  return false;
}

// The branches of an atlas with a stable orbit at x.
std::vector<const Branch*> stable_at(const Atlas& a, double x) {
  std::vector<const Branch*> out;
  for (const AtlasBranch& b : a.branches) {
    const Branch& br = b.branch;
    if (x < br.low() - 1e-12 || x > br.high() + 1e-12) continue;
    bool stable = true;
    for (const auto& [lo, hi] : br.unstable) stable = stable && (x < lo || x > hi);
    if (stable || stable_stretch_over(br, x)) out.push_back(&br);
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
  if (w.x == w.y) return fail("the window's x and y are both " + std::string(param_name(w.x)) + "; they must be different parameters");
  if (!(std::isfinite(w.x0) && std::isfinite(w.x1) && w.x0 < w.x1)) return fail("the x range " + range(w.x0, w.x1) + " must be two finite values low, high with low < high");
  if (!(std::isfinite(w.y0) && std::isfinite(w.y1) && w.y0 < w.y1)) return fail("the y range " + range(w.y0, w.y1) + " must be two finite values low, high with low < high");
  if (lines < 0 || lines > 200) return fail("lines = " + std::to_string(lines) + " must be in [0, 200]");
  if (columns < 0 || columns > 200) return fail("columns = " + std::to_string(columns) + " must be in [0, 200]");
  if (check_points < 0 || check_points > 1000000) return fail("check points = " + std::to_string(check_points) + " must be in [0, 1e6]");
  if (threads < 0 || threads > 1024) return fail("threads = " + std::to_string(threads) + " must be in [0, 1024]");
  if (!curves.is_valid(why)) return false;
  return atlas.is_valid(why);
}

namespace {

// Within this distance of a chord (scaled coordinates) a point is placed against the converged
// curve rather than its chord: chords are within the curves' chord tolerance (2.5e-5) of them.
constexpr double kRefineNear = 1e-3;

// The height at which curve c crosses the column x (scaled cx) on its chord i, seen from (x, y):
// the chord's own, unless the point is near the chord; then the converged curve's, refined from
// the chord's nearer end at fixed x (or, for a steep chord, at fixed y, moved to cx along the
// chord's slope, which keeps the side). Nullopt when that refinement does not converge.
std::optional<double> crossing_height(const EventCurve& c, std::size_t i, double x, double y, bool lx, bool ly) {
  const double cx = coord(x, lx), cy = coord(y, ly);
  const double ax = coord(c.points[i][0], lx), bx = coord(c.points[i + 1][0], lx);
  const double ay = coord(c.points[i][1], ly), by = coord(c.points[i + 1][1], ly);
  const double dx = bx - ax, dy = by - ay;
  const double chord = ay + dy * (cx - ax) / dx;
  if (std::abs(cy - chord) * std::abs(dx) / std::hypot(dx, dy) >= kRefineNear) return chord;
  const std::size_t j = std::hypot(cx - ax, cy - ay) <= std::hypot(cx - bx, cy - by) ? i : i + 1;
  // Converged at fixed x (or fixed y for a steep chord, then the other); a point far from the
  // chord is another solution set of the same equations (20's vanishing stick solves them on a
  // whole line Omega = sqrt(0.3)), not this curve.
  const bool steep = std::abs(dx) < std::abs(dy);
  for (int axis : {steep ? 1 : 0, steep ? 0 : 1}) {
    const auto q = refine_at(c, j, axis, axis == 0 ? x : y);
    if (!q) continue;
    const double qx = coord((*q)[0], lx), qy = coord((*q)[1], ly);
    if (std::abs((qy - ay) * dx - (qx - ax) * dy) / std::hypot(dx, dy) > 10.0 * kRefineNear) continue;
    return axis == 0 ? qy : cy + (cx - qx) * dy / dx;
  }
  return std::nullopt;
}

// Where the curves cross the vertical line through (x, y), as (height in scaled y, curve); nullopt
// when a crossing next to the point could not be placed on its curve.
struct Crossing {
  double height = 0.0;  // in scaled y
  const EventCurve* curve = nullptr;
  std::size_t chord = 0;
};

std::optional<std::vector<Crossing>> column_crossings(const std::vector<EventCurve>& curves, double x, double y, bool lx, bool ly) {
  const double cx = coord(x, lx);
  std::vector<Crossing> out;
  for (const EventCurve& c : curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double ax = coord(c.points[i][0], lx), bx = coord(c.points[i + 1][0], lx);
      if ((cx < std::min(ax, bx)) || (cx >= std::max(ax, bx)) || ax == bx) continue;
      const std::optional<double> h = crossing_height(c, i, x, y, lx, ly);
      if (!h) return std::nullopt;
      out.push_back(Crossing{*h, &c, i});
    }
  return out;
}

// Whether the orbit of curve c's structure next to the end of chord i nearer x is unstable: solved
// a step 1e-4 off the curve in y, from the curve's orbit, on the side where it is admissible (on
// the curve itself a map has length 0 or a margin is 0, and DP there is no orbit's: |λ| 2e7 where
// 20's stick vanishes into NM). Such an orbit is not the stable one a region holds: the curve is
// where an unstable orbit ends. Nullopt where neither side gives an admissible orbit.
std::optional<bool> ends_unstable(const EventCurve& c, std::size_t i, double x, const Parameters& p0, const Window& w) {
  if (c.orbits.size() != c.points.size()) return false;
  const std::size_t j = std::abs(c.points[i][0] - x) <= std::abs(c.points[i + 1][0] - x) ? i : i + 1;
  for (double side : {-1.0, 1.0}) {
    Parameters q = p0;
    q.set(w.x, c.points[j][0]);
    const double y = c.points[j][1];
    q.set(w.y, w.log_y() ? y * std::exp(side * 1e-4) : y + side * 1e-4 * std::max(1.0, std::abs(y)));
    const EquationSystem sys(c.structure, q);
    Eigen::VectorXd u = c.orbits[j];
    if (!converge(sys, u, SolveOptions{}).converged()) continue;
    const Orbit o = describe_orbit(sys, u);
    if (o.ok() && !o.degenerate) return !o.stability.stable;
  }
  return std::nullopt;
}

// Whether branch b is stable at the point next to its end d (the end itself holds a zero-length
// segment, whose DP is a limit).
bool stable_next_to(const Branch& b, Direction d) {
  if (b.points.size() < 2) return false;
  const BranchPoint& p = d == Direction::up ? b.points[b.points.size() - 2] : b.points[1];
  return p.stability.stable;
}

std::vector<RegionStructure> stable_set(const Atlas& a, double x) {
  std::vector<RegionStructure> set;
  for (const Branch* b : stable_at(a, x)) set.push_back(b->structure);
  if (set.empty()) set.push_back(std::nullopt);
  sort_unique(set);
  return set;
}

}  // namespace

std::string region_text(const RegionStructure& s) { return s ? s->describe() : "NM"; }

std::vector<std::string> RegionMap::structures_at(double x, double y) const {
  std::vector<std::string> out;
  for (const RegionStructure& s : orbits_at(x, y)) out.push_back(region_text(s));
  return out;
}

std::vector<RegionStructure> RegionMap::orbits_at(double x, double y) const {
  if (lines.empty()) return {};
  for (const UnresolvedCell& u : unresolved)
    if (x >= u.x0 && x <= u.x1 && y >= u.y0 && y <= u.y1) return {};
  const bool lx = window.log_x(), ly = window.log_y();
  const double cy = coord(y, ly);
  const auto crossed = column_crossings(curves, x, y, lx, ly);
  if (!crossed) return {};  // the curve next to the point could not be converged there: undecided
  const auto& cuts = *crossed;
  // A line that reaches (x, y) without crossing a curve labels it directly: of those, the nearest.
  {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const double yl = coord(line_values[i], ly);
      const bool clear = std::none_of(cuts.begin(), cuts.end(), [&](const Crossing& k) {
        return k.height > std::min(yl, cy) && k.height < std::max(yl, cy);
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
  std::vector<RegionStructure> set = stable_set(lines[j], x);
  const double yj = coord(line_values[j], ly);
  std::vector<Crossing> crossings;  // height: the distance from the line
  for (const Crossing& k : cuts)
    if (k.height > std::min(yj, cy) && k.height < std::max(yj, cy)) crossings.push_back(Crossing{std::abs(k.height - yj), k.curve, k.chord});
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) { return a.height < b.height; });
  // One boundary continued twice (from either side, or from two starts) is crossed once: drop a
  // crossing of the same two structures right after another (within 1e-3 in scaled y).
  auto pair_of = [](const EventCurve* c) {
    std::vector<RegionStructure> p{c->structure, c->beyond};
    sort_unique(p);
    return p;
  };
  for (std::size_t i = 1; i < crossings.size();)
    if (crossings[i].height - crossings[i - 1].height < 1e-3 && pair_of(crossings[i].curve) == pair_of(crossings[i - 1].curve))
      crossings.erase(crossings.begin() + static_cast<std::ptrdiff_t>(i));
    else
      ++i;
  for (const Crossing& k : crossings) {
    const EventCurve* c = k.curve;
    if (!c->beyond_known()) return {};  // what lies beyond it is not named
    // The swap exchanges the stable orbit ending at the curve for the one beyond it. Where the
    // orbit ending there is unstable, a stable orbit of the same structure in the set is another
    // one (a folded branch's), which the curve does not end: undecided. An orbit not solved beside
    // the curve (the 1e-4 step can miss its side) keeps the swap.
    if (ends_unstable(*c, k.chord, x, params, window).value_or(false)) return {};
    const RegionStructure a = c->structure, b = c->beyond;
    bool swapped = false;
    for (RegionStructure& s : set) {
      if (s == a) s = b, swapped = true;
      else if (s == b) s = a, swapped = true;
    }
    if (!swapped) return {};  // the curves do not decide it
  }
  sort_unique(set);
  if (set.size() > 1) set.erase(std::remove(set.begin(), set.end(), RegionStructure{}), set.end());
  return set;
}

namespace {

// The window's corners must be valid parameters (the whole window then is, for the ranges allowed).
void validate_corners(const Parameters& p0, const Window& w) {
  for (double x : {w.x0, w.x1})
    for (double y : {w.y0, w.y1}) {
      Parameters q = p0;
      q.set(w.x, x);
      q.set(w.y, y);
      q.validate();
    }
}

// The lines: the scene's own y (when inside the window), `lines` more spread over it, and the
// window's own edges, so that points near them are labelled from a line next to them.
std::vector<double> line_values(const Parameters& p0, const RegionsOptions& o) {
  const Window& w = o.window;
  std::vector<double> ys;
  const double y_scene = p0.get(w.y);
  if (o.scene_line && y_scene > w.y0 && y_scene < w.y1) ys.push_back(y_scene);
  for (int i = 0; i < o.lines; ++i) {
    const double f = (i + 0.5) / o.lines;
    ys.push_back(w.log_y() ? w.y0 * std::pow(w.y1 / w.y0, f) : w.y0 + f * (w.y1 - w.y0));
  }
  if (o.lines > 0) {
    ys.push_back(w.y0);
    ys.push_back(w.y1);
  }
  return ys;
}

// Whether curve c passes within `within` (scaled coordinates) of (x, y).
bool passes_near(const EventCurve& c, const Window& w, double x, double y, double within = 1e-4) {
  const double cx = coord(x, w.log_x()), cy = coord(y, w.log_y());
  for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
    const double ax = coord(c.points[i][0], w.log_x()), ay = coord(c.points[i][1], w.log_y());
    const double bx = coord(c.points[i + 1][0], w.log_x()), by = coord(c.points[i + 1][1], w.log_y());
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double f = len2 > 0.0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    if (std::hypot(ax + f * dx - cx, ay + f * dy - cy) < within) return true;
  }
  return false;
}

// The simulator from rest; when it does not settle, four times longer: a motion that still
// repeats nothing is not periodic (quasi-periodic, where the undamped domain keeps its free
// oscillation), which is what "NM" (no periodic motion reaching y = V) predicts.
SimulationResult simulate_from_rest(const Parameters& q) {
  SimulateOptions so;
  so.periods = 1000;
  so.stop_when_settled = true;
  SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
  if (r.steady.kind == SteadyKind::unsettled) {
    so.periods = 4000;
    r = simulate(q, State{0.0, q.V, 0.0}, so);
  }
  return r;
}

// Why the simulator's `seen` differs from the map's `options` at q: by solving, at this point,
// the structures the map predicts. One that is an admissible stable orbit here coexists with
// what the simulator found from rest (or is approached so slowly that the simulation passed the
// closure test first); one that is unstable through an eigenvalue below -1 has period-doubled
// into it. "unexplained" otherwise.
std::string explain(const std::vector<RegionStructure>& options, const SimulationResult& r, const std::string& seen,
                    const Parameters& q) {
  if (r.steady.kind != SteadyKind::periodic && r.steady.kind != SteadyKind::no_contact)
    return "the simulation does not settle (" + r.steady.reason + ")";
  if (options.empty()) return "the curves found do not decide this point (a curve ends at a codimension-two point nearby)";
  const Structure found = Structure::from_maps(r.steady.maps, r.steady.periods);
  for (const RegionStructure& o : options) {
    if (!o) continue;
    const Structure& sa = *o;
    const std::string a = region_text(o);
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
      // Coexistence, or a slow transient that passed the closure test early: a long run from
      // rest tells them apart.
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
      os << "period doubling: " << a << " exists here but is unstable (eigenvalue " << std::min(l[0].real(), l[1].real())
         << "); the simulator settles on the doubled orbit " << seen;
    } else {
      continue;
    }
    return os.str();
  }
  return "unexplained";
}

// What the simulator settles on from rest at q: a structure's label, "NM", or "not periodic".
std::string simulated_label(const SimulationResult& r) {
  if (r.steady.kind == SteadyKind::periodic) return region_text(Structure::from_maps(r.steady.maps, r.steady.periods));
  return r.steady.kind == SteadyKind::no_contact ? "NM" : "not periodic";
}

// One atlas of a region map: at `value` of the other parameter, over `range`.
struct AtlasTask {
  double value = 0.0;
  std::pair<double, double> range{};
};

// The steps of a region map, in order; each returns false when the observer asked to stop.
class RegionMapper {
 public:
  RegionMapper(const Parameters& p0, const RegionsOptions& o, RegionMap& map) : p0_(p0), o_(o), w_(o.window), map_(map) {
    curve_options_ = o.curves;
    curve_options_.progress = [this](const Progress& pr) { return forward(pr); };
  }
  bool atlas_lines();
  std::vector<std::optional<Atlas>> atlases(const AtlasOptions& ao, Param other, const std::vector<AtlasTask>& tasks, double from, double to);
  bool curves_from_lines();
  bool atlas_columns();
  bool curves_from_codim2(std::size_t first = 0);
  bool codim2_neighbourhoods();
  bool complete_lines();
  bool islands();
  bool bifurcation_curves();
  bool check();

 private:
  // The observer is asked until it says stop, and not after.
  bool news(double fraction, std::string_view line) {
    fraction_ = fraction;
    stopped_ = stopped_ || stop_requested(o_.progress, fraction, line);
    return !stopped_;
  }
  Control forward(const Progress& pr) { return news(fraction_, pr.news) ? Control::go : Control::stop; }
  // Whether a curve of the same boundary (between the same two structures, seen from either side:
  // a stick onset of one is a stick vanishing of the other) passes through (x, y).
  bool near_curve(double x, double y) const {
    return std::any_of(map_.curves.begin(), map_.curves.end(), [&](const EventCurve& c) { return passes_near(c, w_, x, y); });
  }
  bool known_boundary(double x, double y, const Structure& on, const std::optional<Structure>& next) const {
    return std::any_of(map_.curves.begin(), map_.curves.end(), [&](const EventCurve& c) {
      const bool same = (c.structure == on && c.beyond == next) || (next && c.structure == *next && c.beyond && *c.beyond == on);
      return same && passes_near(c, w_, x, y);
    });
  }
  // Whether curve c lies on a curve of its structure already in the map, every point: the same
  // boundary again, from another start or as another function that vanishes with it (a symmetric
  // word's twin events). One that goes on beyond the known curve is kept.
  bool retraces_known(const EventCurve& c) const {
    if (c.points.size() < 4) return false;
    return std::any_of(map_.curves.begin(), map_.curves.end(), [&](const EventCurve& k) {
      return k.structure == c.structure && std::all_of(c.points.begin(), c.points.end(), [&](const std::array<double, 2>& q) {
               return passes_near(k, w_, q[0], q[1]);
             });
    });
  }
  void curves_from(const Atlas& a, const Parameters& q, bool along_x, bool near_meeting = false);
  bool known_bifurcation(double x, double y, const Structure& s, EventKind k) const {
    return std::any_of(map_.bifurcations.begin(), map_.bifurcations.end(), [&](const EventCurve& c) {
      return c.structure == s && test_function_kind(c.kind) == test_function_kind(k) && passes_near(c, w_, x, y);
    });
  }
  std::optional<EventCurve> curve_from_meeting(const EquationSystem& sys, const Codim2Point& c2) const;
  void label_line(std::size_t j);
  void complete_line(std::size_t j);
  std::optional<Branch> branch_from_crossing(const EventCurve& c, std::size_t i, std::size_t line) const;
  void check_point(double x, double y, CheckResult& ck);
  bool seed_island(double x, double y, const SimulationResult& r, double cx0, double cx1, double cy0, double cy1);
  bool closed_at(const Codim2Point& c2) const;
  void short_lines(const Codim2Point& c2, std::vector<AtlasTask>& tasks) const;

  const Parameters& p0_;
  const RegionsOptions& o_;
  const Window& w_;
  RegionMap& map_;
  EventCurveOptions curve_options_;
  double fraction_ = 0.0;
  bool stopped_ = false;
  std::vector<std::size_t> line_checked_;  // per line: the curves before this one were checked against it
};

// Atlases along ao.param (each over its range, at its value of `other`), on the workers; the
// calling thread passes news on and stops them when the observer says so. Those not run to the
// end (the run was stopped) are nullopt.
std::vector<std::optional<Atlas>> RegionMapper::atlases(const AtlasOptions& ao, Param other, const std::vector<AtlasTask>& tasks, double from,
                                                        double to) {
  std::vector<std::optional<Atlas>> out(tasks.size());
  std::vector<std::atomic<double>> share(tasks.size());  // of each atlas's range, so that long ones show progress
  auto one = [&](int i, const std::atomic<bool>& stop) {
    AtlasOptions o = ao;
    o.progress = [&, i](const Progress& pr) {
      if (pr.fraction >= 0.0 && pr.fraction <= 1.0) share[static_cast<std::size_t>(i)] = pr.fraction;
      return stop ? Control::stop : Control::go;
    };
    const AtlasTask& t = tasks[static_cast<std::size_t>(i)];
    Parameters q = p0_;
    q.set(other, t.value);
    Atlas a = map_range(q, t.range, o);
    if (a.end == AtlasEnd::stopped) return false;
    out[static_cast<std::size_t>(i)] = std::move(a);
    return true;
  };
  const int n = static_cast<int>(tasks.size());
  run_workers(n, o_.threads, one, [&](int k) {
    double done = 0.0;
    for (const std::atomic<double>& f : share) done += f;
    done = std::max(done, double(k));
    return news(from + (to - from) * done / std::max(1, n), "atlases along " + std::string(param_name(ao.param)) + ": " +
                                                               std::to_string(k) + " of " + std::to_string(n) + " done, " +
                                                               std::to_string(int(100.0 * done / std::max(1, n))) + "% of their ranges");
  });
  return out;
}

bool RegionMapper::atlas_lines() {
  const std::vector<double> ys = line_values(p0_, o_);
  std::vector<AtlasTask> tasks;
  for (double y : ys) tasks.push_back({y, {w_.x0, w_.x1}});
  AtlasOptions ao = o_.atlas;
  ao.param = w_.x;
  std::vector<std::optional<Atlas>> lines = atlases(ao, w_.y, tasks, 0.0, 0.4);
  for (std::size_t j = 0; j < ys.size(); ++j) {
    if (!lines[j]) continue;  // stopped before it was mapped
    map_.line_values.push_back(ys[j]);
    map_.lines.push_back(std::move(*lines[j]));
  }
  return !stopped_;
}

// Every event of atlas a (along x, or along y for a column) starts a curve, unless a curve found
// already passes through it (the same boundary seen from its other side, or from another line).
// Next to a codimension-two point (`near_meeting`) several boundaries pass close together: there
// only a curve of the same boundary counts, and only the events of stable branches that name what
// lies beyond start curves (a short line sees too little of the rest to place it in the map).
void RegionMapper::curves_from(const Atlas& a, const Parameters& q0, bool along_x, bool near_meeting) {
  for (const AtlasBranch& b : a.branches)
    for (const BranchEnd& e : b.branch.ends) {
      const double x = along_x ? e.event.value : q0.get(w_.x), y = along_x ? q0.get(w_.y) : e.event.value;
      if (e.event.kind == EventKind::range_end || !is_terminal(e.event.kind)) continue;  // local bifurcations: bifurcation_curves()
      if (near_meeting ? known_boundary(x, y, b.branch.structure, e.event.next) : near_curve(x, y)) continue;
      if (near_meeting && (!stable_next_to(b.branch, e.direction) || (!e.event.next && !e.event.beyond_no_contact))) continue;
      Parameters q = q0;
      q.set(w_.x, x);
      q.set(w_.y, y);
      const EquationSystem sys(b.branch.structure, q);
      if (auto c = continue_event(sys, e.event, w_, curve_options_); c && !retraces_known(*c)) map_.curves.push_back(std::move(*c));
    }
}

// Every local bifurcation on the lines' branches starts a curve of it, unless one of the same
// structure and test function passes through it already.
bool RegionMapper::bifurcation_curves() {
  for (std::size_t j = 0; j < map_.lines.size() && map_.bifurcations.size() < kMaxCurves; ++j) {
    Parameters q = p0_;
    q.set(w_.y, map_.line_values[j]);
    for (const AtlasBranch& b : map_.lines[j].branches)
      for (const Event& e : b.branch.events) {
        const double x = e.value, y = map_.line_values[j];
        if (!is_local_bifurcation(e.kind) || !w_.contains(x, y) || b.branch.structure.size() > o_.atlas.max_word) continue;
        if (known_bifurcation(x, y, b.branch.structure, e.kind)) continue;
        q.set(w_.x, x);
        const EquationSystem sys(b.branch.structure, q);
        if (auto c = continue_event(sys, e, w_, curve_options_); c && c->points.size() >= 2) map_.bifurcations.push_back(std::move(*c));
      }
  }
  return news(fraction_, std::to_string(map_.bifurcations.size()) + " curves of local bifurcations");
}

// Labels: each stable branch of line j at its middle, each stretch without contact.
void RegionMapper::label_line(std::size_t j) {
  for (const AtlasBranch& b : map_.lines[j].branches) {
    if (!b.branch.unstable.empty()) continue;
    const double mid = w_.log_x() ? std::sqrt(b.branch.low() * b.branch.high()) : 0.5 * (b.branch.low() + b.branch.high());
    map_.labels.push_back(RegionLabel{b.branch.structure.str(), mid, map_.line_values[j], b.branch.structure});
  }
  for (const auto& [lo, hi] : map_.lines[j].no_contact)
    map_.labels.push_back(RegionLabel{"NM", w_.log_x() ? std::sqrt(lo * hi) : 0.5 * (lo + hi), map_.line_values[j]});
}

bool RegionMapper::curves_from_lines() {
  for (std::size_t j = 0; j < map_.lines.size(); ++j) {
    Parameters q = p0_;
    q.set(w_.y, map_.line_values[j]);
    curves_from(map_.lines[j], q, true);
    label_line(j);
    if (!news(0.4, std::to_string(map_.curves.size()) + " curves")) return false;
  }
  return true;
}

// Atlases along x = const (columns) catch the curves that cross no line: they start curves from
// their events too, but do not label.
bool RegionMapper::atlas_columns() {
  std::vector<double> xs;
  for (int i = 0; i < o_.columns; ++i) {
    const double f = (i + 0.5) / o_.columns;
    xs.push_back(w_.log_x() ? w_.x0 * std::pow(w_.x1 / w_.x0, f) : w_.x0 + f * (w_.x1 - w_.x0));
  }
  std::vector<AtlasTask> tasks;
  for (double x : xs) tasks.push_back({x, {w_.y0, w_.y1}});
  AtlasOptions ao = o_.atlas;
  ao.param = w_.y;
  const std::vector<std::optional<Atlas>> columns = atlases(ao, w_.x, tasks, 0.4, 0.7);
  if (stopped_) return false;
  for (std::size_t i = 0; i < xs.size(); ++i) {  // in order: which curve a shared event seeds is the first's
    Parameters q = p0_;
    q.set(w_.x, xs[i]);
    map_.column_values.push_back(xs[i]);
    curves_from(*columns[i], q, false);
  }
  return news(0.7, std::to_string(map_.curves.size()) + " curves");
}

// Whether the stick that curve c's stick start begins keeps no length at the curve's middle: the
// curve is then that stick's vanishing (stick_vanishing_twin), not a boundary of its own.
bool stick_start_of_no_stick(const EventCurve& c, const Window& w) {
  const auto twin = stick_vanishing_twin(c.structure, c.start);
  if (!twin || c.points.size() < 3) return false;
  const std::size_t i = c.points.size() / 2;
  Parameters p = c.params;
  p.set(w.x, c.points[i][0]);
  p.set(w.y, c.points[i][1]);
  const EquationSystem sys(c.structure, p);
  return sys.phase_length(c.orbits[i], twin->where) <= 1e-8;
}

// The curve of meeting c2's second event from c2, where it is a boundary of its own: a stick start
// that retraces its stick's vanishing is that vanishing (issue 26, item 2), continued unless known.
std::optional<EventCurve> RegionMapper::curve_from_meeting(const EquationSystem& sys, const Codim2Point& c2) const {
  std::optional<EventCurve> c = continue_event(sys, c2.meeting->second, w_, curve_options_);
  if (!c || !stick_start_of_no_stick(*c, w_)) return c;
  const Event e = *stick_vanishing_twin(sys.structure(), c2.meeting->second);
  if (known_boundary(c2.x, c2.y, sys.structure(), e.next)) return std::nullopt;
  return continue_event(sys, e, w_, curve_options_);
}

// At a codimension-two point a second boundary meets the curve: continue it from there, unless
// it is known.
bool RegionMapper::curves_from_codim2(std::size_t first) {
  for (std::size_t i = first; i < map_.curves.size() && map_.curves.size() < kMaxCurves; ++i) {
    for (std::size_t j = 0; j < map_.curves[i].codim2.size(); ++j) {
      const Codim2Point c2 = map_.curves[i].codim2[j];
      if (!c2.meeting) continue;
      const auto& [on, e] = *c2.meeting;
      // Families of ever longer words (the atlas stops them at its maximum word) stop here too.
      if (on.size() > o_.atlas.max_word || (e.next && e.next->size() > o_.atlas.max_word)) continue;
      if (known_boundary(c2.x, c2.y, on, e.next)) continue;
      Parameters q = p0_;
      q.set(w_.x, c2.x);
      q.set(w_.y, c2.y);
      if (!q.is_valid(nullptr)) continue;
      const EquationSystem sys(on, q);
      // A boundary that cannot be followed a step from the meeting point adds nothing to the map.
      if (auto c = curve_from_meeting(sys, c2); c && c->points.size() >= 2 && !retraces_known(*c)) {
        c->parent = static_cast<int>(i);
        c->meeting = j;
        map_.curves.push_back(std::move(*c));
      }
    }
    if (!news(0.7 + 0.1 * static_cast<double>(i + 1) / static_cast<double>(map_.curves.size()),
              std::to_string(map_.curves.size()) + " curves"))
      return false;
  }
  return true;
}

// Whether the curves at a codimension-two point close up around it: sorted by their direction
// from the point, each two neighbours bound one sector, whose region must be on both (they share
// a structure). A curve that ends there alone, or two neighbours of four different structures,
// leave a boundary unfound: the inadmissibility of (20)^3 where (20)^2 meets (02)^2 01, or a
// grazing of 20 on its other branch across an undamped domain's resonance.
bool RegionMapper::closed_at(const Codim2Point& c2) const {
  const double cx = coord(c2.x, w_.log_x()), cy = coord(c2.y, w_.log_y());
  const double sx = span(w_, 0), sy = span(w_, 1);
  auto at = [&](const std::array<double, 2>& p) {
    return Eigen::Vector2d((coord(p[0], w_.log_x()) - cx) / sx, (coord(p[1], w_.log_y()) - cy) / sy);
  };
  struct Half {
    double angle;
    const EventCurve* curve;
  };
  std::vector<Half> halves;
  constexpr double kAt = 1e-6;  // scaled: the point is located to the tolerance, 1e-10
  for (const EventCurve& c : map_.curves) {
    const std::size_t n = c.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (at(c.points[i]).norm() > kAt) continue;
      for (int step : {-1, 1}) {  // the first point away from it, each way along the curve
        for (std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) + step; j >= 0 && j < static_cast<std::ptrdiff_t>(n); j += step) {
          const Eigen::Vector2d d = at(c.points[static_cast<std::size_t>(j)]);
          if (d.norm() <= kAt) continue;
          halves.push_back(Half{std::atan2(d[1], d[0]), &c});
          break;
        }
      }
      break;
    }
  }
  if (halves.size() < 2) return false;
  std::sort(halves.begin(), halves.end(), [](const Half& a, const Half& b) { return a.angle < b.angle; });
  auto shares = [](const EventCurve* a, const EventCurve* b) {
    return a->structure == b->structure || a->structure == b->beyond || a->beyond == b->structure || a->beyond == b->beyond;
  };
  for (std::size_t k = 0; k < halves.size(); ++k)
    if (!shares(halves[k].curve, halves[(k + 1) % halves.size()].curve)) return false;
  return true;
}

// The short atlas lines across an open codimension-two point: through (x, y ± 2e-4 of the window)
// over ±4e-3 of the window in x (scaled). Their events start curves; they do not label (they are
// too short to see their branches' context).
void RegionMapper::short_lines(const Codim2Point& c2, std::vector<AtlasTask>& tasks) const {
  const double r = 4e-3 * span(w_, 0), dy = 2e-4 * span(w_, 1);
  const double cx = coord(c2.x, w_.log_x()), cy = coord(c2.y, w_.log_y());
  const std::pair<double, double> range{std::max(w_.x0, from_coord(cx - r, w_.log_x())), std::min(w_.x1, from_coord(cx + r, w_.log_x()))};
  for (double side : {-1.0, 1.0}) tasks.push_back({from_coord(cy + side * dy, w_.log_y()), range});
}

// Every open codimension-two point is crossed, round by round, until no new curve appears (new
// curves bring new points, whose second boundaries are continued as before).
bool RegionMapper::codim2_neighbourhoods() {
  AtlasOptions ao = o_.atlas;
  ao.param = w_.x;
  ao.resolution = 0.25;  // what lies between its branches is not claimed: no need to sample it finely
  ao.longer_tries = 0;   // nor what keeps touching y = V unsettled: only the branches' events are used
  ao.gap_rounds = 1;
  std::size_t done = 0;
  while (done < map_.curves.size() && map_.curves.size() < kMaxCurves) {
    const std::size_t first = map_.curves.size();
    std::vector<AtlasTask> tasks;
    for (std::size_t i = done; i < first; ++i)
      for (const Codim2Point& c2 : map_.curves[i].codim2)
        if (!closed_at(c2)) short_lines(c2, tasks), ++map_.codim2_lines;
    done = first;
    const std::vector<std::optional<Atlas>> lines = atlases(ao, w_.y, tasks, 0.7, 0.78);
    if (stopped_) return false;
    for (std::size_t k = 0; k < tasks.size(); ++k) {  // in order, as the lines' curves
      Parameters q = p0_;
      q.set(w_.y, tasks[k].value);
      curves_from(*lines[k], q, true, true);
    }
    if (!curves_from_codim2(first)) return false;
  }
  return news(0.78, std::to_string(map_.codim2_lines) + " codimension-two points crossed by short atlas lines");
}

// A line's atlas claims what lies between its branches from simulations from rest, which do not
// see a stable orbit that coexists with (or is not reached from) rest; a curve that crosses the
// line where no branch of its structure ends shows one such orbit. Labels are read off the lines
// (orbits_at), so each line is completed from the curves crossing it: the curve's structure is
// continued along the line from the crossing, and the new branch's events start curves.
bool RegionMapper::complete_lines() {
  line_checked_.resize(map_.lines.size(), 0);
  for (std::size_t j = 0; j < map_.lines.size(); ++j) complete_line(j);
  return news(fraction_, "lines completed from the curves crossing them");
}

// Whether a branch of s in atlas a ends at x (to the curves' accuracy).
bool ends_at(const Atlas& a, const Structure& s, double x) {
  return std::any_of(a.branches.begin(), a.branches.end(), [&](const AtlasBranch& b) {
    const Branch& br = b.branch;
    const double tol = 1e-7 * (1.0 + std::abs(x));
    return br.structure == s && (std::abs(br.low() - x) <= tol || std::abs(br.high() - x) <= tol);
  });
}

void RegionMapper::complete_line(std::size_t j) {
  const double y = map_.line_values[j];
  Atlas& line = map_.lines[j];
  for (std::size_t k = line_checked_[j]; k < map_.curves.size() && map_.curves.size() < kMaxCurves; ++k) {
    Atlas added;  // the new branches alone, whose events start curves as a line's do
    for (std::size_t i = 0; i + 1 < map_.curves[k].points.size(); ++i) {
      const EventCurve& c = map_.curves[k];
      const double a = c.points[i][1], b = c.points[i + 1][1];
      if ((a - y) * (b - y) > 0.0 || a == b) continue;
      const std::optional<Branch> br = branch_from_crossing(c, i, j);
      if (!br || std::any_of(line.branches.begin(), line.branches.end(), [&](const AtlasBranch& o) {
            return o.branch.structure == br->structure && std::abs(o.branch.low() - br->low()) <= 1e-7 * (1 + std::abs(br->low())) &&
                   std::abs(o.branch.high() - br->high()) <= 1e-7 * (1 + std::abs(br->high()));
          }))
        continue;
      line.branches.push_back(AtlasBranch{*br, "continued from the curve " + c.structure.str() + " | " + c.beyond_text()});
      added.branches.push_back(line.branches.back());
    }
    Parameters q = p0_;
    q.set(w_.y, y);
    curves_from(added, q, true);
  }
  std::stable_sort(line.branches.begin(), line.branches.end(),
                   [](const AtlasBranch& a, const AtlasBranch& b) { return a.branch.low() < b.branch.low(); });
  line_checked_[j] = map_.curves.size();
}

// Where chord i of curve c crosses the line and no branch of c's structure on the line ends there:
// that structure's branch along the line, continued from the crossing into its admissible side.
std::optional<Branch> RegionMapper::branch_from_crossing(const EventCurve& c, std::size_t i, std::size_t line) const {
  const double y = map_.line_values[line];
  const std::size_t near = std::abs(c.points[i][1] - y) <= std::abs(c.points[i + 1][1] - y) ? i : i + 1;
  Eigen::VectorXd u0;
  const auto at = refine_at(c, near, 1, y, &u0);
  if (!at || !w_.contains((*at)[0], y)) return std::nullopt;
  const double xc = (*at)[0];
  if (ends_at(map_.lines[line], c.structure, xc)) return std::nullopt;
  // Step off the crossing both ways along the line (as the atlas steps off an event); the way
  // that leads to an admissible orbit is the structure's side.
  Parameters q = p0_;
  q.set(w_.x, xc);
  q.set(w_.y, y);
  const EquationSystem sys(c.structure, q);
  ContinuationOptions co = o_.atlas.continuation;
  co.param = w_.x;
  co.lower_bound = w_.x0;
  co.upper_bound = w_.x1;
  for (double way : {-1.0, 1.0}) {
    ContinuationOptions first = co;
    first.direction = Direction::up;
    first.max_steps = 3;
    Eigen::VectorXd hint = Eigen::VectorXd::Zero(u0.size() + 1);
    hint[u0.size()] = way;
    const Branch probe = continue_from(sys, u0, first, &hint);
    if (!probe.ok() || probe.points.size() < 2) continue;
    const BranchPoint& inside = probe.points.back();
    Parameters qi = q;
    qi.set(w_.x, inside.value);
    const EquationSystem sys2(c.structure, qi);
    if (!check_admissibility(sys2, inside.unknowns, AdmissibilityText::none).ok) continue;
    Branch br = continue_from(sys2, inside.unknowns, co);
    if (br.ok() && br.points.size() >= 2) return br;
  }
  return std::nullopt;
}

// Islands: regions of a structure that no atlas line or column crosses, inside what the map calls
// NM. The simulator from rest at the middle of every NM cell of the grid of lines and columns
// (as the check: 1000 periods, 4000 where that does not settle); where it settles on a
// periodic motion, an atlas line through that point seeds the island's curves and labels.
bool RegionMapper::islands() {
  if (!o_.islands) return true;
  std::vector<double> ys = map_.line_values, xs = map_.column_values;
  xs.push_back(w_.x0);
  xs.push_back(w_.x1);
  std::sort(ys.begin(), ys.end());
  std::sort(xs.begin(), xs.end());
  auto middle = [](double a, double b, bool log) { return log ? std::sqrt(a * b) : 0.5 * (a + b); };
  for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double x = middle(xs[i], xs[i + 1], w_.log_x()), y = middle(ys[j], ys[j + 1], w_.log_y());
      if (map_.orbits_at(x, y) != std::vector<RegionStructure>{std::nullopt}) continue;
      Parameters q = p0_;
      q.set(w_.x, x);
      q.set(w_.y, y);
      const SimulationResult r = simulate_from_rest(q);  // as the check (long subharmonics need its 4000 periods)
      if (r.steady.kind != SteadyKind::periodic) continue;
      seed_island(x, y, r, xs[i], xs[i + 1], ys[j], ys[j + 1]);
    }
    if (!news(0.8, "islands: " + std::to_string(map_.island_lines) + " atlas lines through NM cells")) return false;
  }
  return true;
}

// An atlas line through (x, y), where the map says NM and the simulator settles on the periodic `r`: its
// events start curves, its branches label. Where the map still does not have `seen` at (x, y)
// the cell [x0, x1] x [y0, y1] is left undecided. Whether the island is now in the map.
bool RegionMapper::seed_island(double x, double y, const SimulationResult& r, double x0, double x1, double y0, double y1) {
  AtlasOptions ao = o_.atlas;
  ao.param = w_.x;
  ao.progress = [this](const Progress& pr) { return forward(pr); };
  Parameters q = p0_;
  q.set(w_.y, y);
  const std::size_t first = map_.curves.size();
  map_.line_values.push_back(y);
  map_.lines.push_back(map_range(q, {w_.x0, w_.x1}, ao));
  ++map_.island_lines;
  curves_from(map_.lines.back(), q, true);
  label_line(map_.lines.size() - 1);
  curves_from_codim2(first);
  complete_lines();
  const RegionStructure seen = Structure::from_maps(r.steady.maps, r.steady.periods);
  const std::vector<RegionStructure> now = map_.orbits_at(x, y);
  if (std::find(now.begin(), now.end(), seen) != now.end()) return true;
  map_.unresolved.push_back(UnresolvedCell{x0, x1, y0, y1, "the map says " + (now.empty() ? std::string("nothing") : region_text(now.front())) +
                                                               " but the simulator from rest settles on " + region_text(seen)});
  return false;
}

void RegionMapper::check_point(double x, double y, CheckResult& ck) {
  Parameters q = p0_;
  q.set(w_.x, x);
  q.set(w_.y, y);
  const SimulationResult r = simulate_from_rest(q);
  const std::string seen = simulated_label(r);
  std::vector<RegionStructure> options = map_.orbits_at(x, y);
  // An island the cells' simulations missed: seeded from here, the point judged on the new map.
  if (o_.islands && options == std::vector<RegionStructure>{std::nullopt} && r.steady.kind == SteadyKind::periodic) {
    const double hx = 1e-3 * (w_.log_x() ? x : w_.x1 - w_.x0), hy = 1e-3 * (w_.log_y() ? y : w_.y1 - w_.y0);
    if (seed_island(x, y, r, x - hx, x + hx, y - hy, y + hy)) ++ck.islands;
    options = map_.orbits_at(x, y);
  }
  ++ck.points;
  auto predicts = [&](const RegionStructure& s) { return std::find(options.begin(), options.end(), s) != options.end(); };
  // Agreement: the orbit settled on is predicted; or NM is, and the simulation finds no contact
  // or settles on no periodic orbit.
  const bool periodic = r.steady.kind == SteadyKind::periodic;
  if (periodic ? predicts(Structure::from_maps(r.steady.maps, r.steady.periods)) : predicts(std::nullopt)) {
    ++ck.agree;
    return;
  }
  std::string predicted;
  for (const RegionStructure& s : options) predicted += (predicted.empty() ? "" : " or ") + region_text(s);
  std::string why = explain(options, r, seen, q);
  for (const UnresolvedCell& u : map_.unresolved)
    if (options.empty() && x >= u.x0 && x <= u.x1 && y >= u.y0 && y <= u.y1) why = "unresolved cell: " + u.reason;
  ck.disagreements.push_back(CheckResult::Disagreement{x, y, predicted.empty() ? "undecided" : predicted, seen, why});
}

bool RegionMapper::check() {
  CheckResult ck;
  std::mt19937 gen(o_.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  bool complete = true;
  for (int i = 0; i < o_.check_points; ++i) {
    if (i % 25 == 0 && !news(0.8 + 0.2 * i / o_.check_points, "check: " + std::to_string(i) + " points simulated")) {
      complete = false;
      break;
    }
    const double fx = U(gen), fy = U(gen);
    const double x = w_.log_x() ? w_.x0 * std::pow(w_.x1 / w_.x0, fx) : w_.x0 + fx * (w_.x1 - w_.x0);
    const double y = w_.log_y() ? w_.y0 * std::pow(w_.y1 / w_.y0, fy) : w_.y0 + fy * (w_.y1 - w_.y0);
    check_point(x, y, ck);
  }
  map_.check = ck;
  return complete;
}

}  // namespace

RegionMap map_regions(const Parameters& p0, const RegionsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  validate_corners(p0, o.window);
  RegionMap map;
  map.window = o.window;
  map.params = p0;
  RegionMapper mapper(p0, o, map);
  const bool complete = mapper.atlas_lines() && mapper.curves_from_lines() && mapper.atlas_columns() && mapper.curves_from_codim2() &&
                        mapper.codim2_neighbourhoods() && mapper.complete_lines() && mapper.islands() && mapper.bifurcation_curves() && (o.check_points == 0 || mapper.check());
  map.end = complete ? RegionMapEnd::complete : RegionMapEnd::stopped;
  map.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

}  // namespace stickslip
