// The region maps of Figs. 15 and 16 against independent routes: the atlas along the scene's own
// line (A0 = 90, b = 30) locates events that the event curves, continued from other lines, must
// pass through; the simulator confirms the two structures on either side of each curve, and at
// random points of each window it agrees with the map's label.
//
// The paper does not print its windows; we take Ω over [0.5, 100] (log axis) with A0 over
// [40, 200] for Fig. 15(a) and b over [2, 60] for Fig. 16(a), and the detail views Ω over
// [0.5, 3] with A0 over [40, 150] (Fig. 15(b)) and b over [10, 50] (Fig. 16(b)).
#define BOOST_TEST_MODULE regions
#include <algorithm>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <map>

#include "stickslip/regions.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {

Window window(Param y, double x0, double x1, double y0, double y1) { return Window{Param::omega, y, x0, x1, y0, y1}; }

const Window kFig15 = window(Param::A0, 0.5, 100.0, 40.0, 200.0);
const Window kFig16 = window(Param::b, 0.5, 100.0, 2.0, 60.0);
const Window kFig15b = window(Param::A0, 0.5, 3.0, 40.0, 150.0);
const Window kFig16b = window(Param::b, 0.5, 3.0, 10.0, 50.0);

RegionMap map_of(const Window& w, bool scene_line, int check = 0) {
  RegionsOptions o;
  o.window = w;
  o.scene_line = scene_line;
  o.check_points = check;
  return map_regions(Parameters::paper(), o);
}

// What the simulator settles on from rest: the structure, or "NM" for motions that do not repeat
// or never reach y = V (with d2 = 0 the undamped domain keeps its free oscillation: the paper's NM).
std::string simulated(const Parameters& q) {
  SimulateOptions so;
  so.periods = 4000;
  so.stop_when_settled = true;
  const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
  if (r.steady.kind != SteadyKind::periodic) return "NM";
  return Structure::from_maps(r.steady.maps, r.steady.periods).describe();
}

void check_rate(const Window& w, const char* name) {
  const RegionMap m = map_of(w, true, 500);
  BOOST_REQUIRE(m.check);
  BOOST_TEST_MESSAGE(name << ": " << m.curves.size() << " curves, " << m.check->agree << "/500 agree, " << m.time_ms << " ms");
  BOOST_TEST(m.check->points == 500);
  BOOST_TEST(m.check->rate() >= 0.99, name << ": agreement " << m.check->rate());
  for (const auto& d : m.check->disagreements) {
    BOOST_TEST_MESSAGE("  (" << d.x << ", " << d.y << "): " << d.predicted << " vs " << d.simulated << ": " << d.explanation);
    // Every disagreement is explained: coexisting attractors, or a transient not yet settled.
    const bool explained = d.explanation.rfind("coexistence", 0) == 0 || d.explanation.rfind("unsettled transient", 0) == 0 ||
                           d.explanation.rfind("period doubling", 0) == 0 || d.explanation.rfind("the simulation does not settle", 0) == 0;
    BOOST_TEST(explained, name << " at (" << d.x << ", " << d.y << "): " << d.explanation);
  }
}

// The events of the atlas along y = y_scene, and the curves (continued from other lines) that
// pass through each: refined onto y = y_scene, a curve between the event's two structures lands
// on the event to 1e-8.
void check_pass_through(const Window& w, double y_scene) {
  const RegionMap m = map_of(w, false);
  for (double v : m.line_values) BOOST_TEST(v != y_scene);  // the scene's line is not among them
  Parameters p = Parameters::paper();
  p.set(w.y, y_scene);
  AtlasOptions ao;
  ao.param = w.x;
  const Atlas a = map_range(p, {w.x0, w.x1}, ao);
  int matched = 0;
  for (const Event& e : a.events) {
    double best = INFINITY;
    for (const EventCurve& c : m.curves) {
      for (double x : curve_crossings(c, y_scene)) best = std::min(best, std::abs(x - e.value));
    }
    BOOST_TEST_MESSAGE("  " << event_kind_name(e.kind) << " at " << e.value << ": nearest curve crossing off by " << best);
    BOOST_TEST(best < 1e-8, event_kind_name(e.kind) << " at " << param_name(w.x) << " = " << e.value << ": nearest curve off by " << best);
    matched += best < 1e-8;
  }
  BOOST_TEST(matched >= 10);  // the scene's line has 16 events in Fig. 15's window
}

// The distance in log coordinates from (x, y) on curve `self` to the nearest other curve, except
// those within 1e-4 (the same boundary continued from another start, as the map's own dedup has it).
double distance_to_other_curves(const RegionMap& m, const EventCurve* self, double x, double y) {
  double best = INFINITY;
  const double cx = std::log(x), cy = std::log(y);
  for (const EventCurve& c : m.curves) {
    if (&c == self) continue;
    double d = INFINITY;
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double ax = std::log(c.points[i][0]), ay = std::log(c.points[i][1]);
      const double dx = std::log(c.points[i + 1][0]) - ax, dy = std::log(c.points[i + 1][1]) - ay;
      const double len2 = dx * dx + dy * dy;
      const double f = len2 > 0.0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0, 1.0) : 0.0;
      d = std::min(d, std::hypot(ax + f * dx - cx, ay + f * dy - cy));
    }
    if (d > 1e-4) best = std::min(best, d);
  }
  return best;
}

// The distance in log coordinates to the nearest codimension-two point of the map.
double distance_to_codim2(const RegionMap& m, double lx, double ly) {
  double best = INFINITY;
  for (const EventCurve& c : m.curves)
    for (const Codim2Point& k : c.codim2) best = std::min(best, std::hypot(std::log(k.x) - lx, std::log(k.y) - ly));
  return best;
}

}  // namespace

BOOST_AUTO_TEST_CASE(curves_pass_through_the_atlas_events_at_A0_90, *boost::unit_test::label("slow")) { check_pass_through(kFig15, 90.0); }

BOOST_AUTO_TEST_CASE(curves_pass_through_the_atlas_events_at_b_30, *boost::unit_test::label("slow")) { check_pass_through(kFig16, 30.0); }

// With b1 = -b2 = b, shifting x by b/c leaves the flight P2 and the stick's exit force F2 as they
// were: an orbit of P0 and P2 alone does not depend on b until F1 reaches 0 in a stick. So in
// (Ω, b) every curve between two such words is a vertical line, and it can end only where the
// symmetry breaks (a structural event of another kind), never at a loss of stability, which the
// symmetry would carry along the whole line. (Before the vanishing curves watched the orbit
// beyond, the zero-length segment's DP ended such curves at spurious eigenvalues ±1.)
BOOST_AUTO_TEST_CASE(curves_between_words_of_p0_and_p2_are_vertical_in_omega_b, *boost::unit_test::label("slow")) {
  const RegionMap m = map_of(kFig16b, true);
  auto p0_p2_only = [](const Structure& s) {
    return std::all_of(s.maps().begin(), s.maps().end(), [](int k) { return k != 1; });
  };
  int vertical = 0;
  for (const EventCurve& c : m.curves) {
    if (!p0_p2_only(c.structure) || !c.beyond || !p0_p2_only(*c.beyond)) continue;
    ++vertical;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& q : c.points) lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
    BOOST_TEST(hi - lo <= 1e-9 * hi, c.structure.str() << " | " << c.beyond->str() << ": omega spans [" << lo << ", " << hi << "]");
    for (const Codim2Point& q : c.codim2)
      BOOST_TEST((q.second != EventKind::saddle_node && q.second != EventKind::period_doubling),
                 c.structure.str() << " ends at a stability loss at (" << q.x << ", " << q.y << ")");
  }
  BOOST_TEST(vertical >= 4);
}

BOOST_AUTO_TEST_CASE(the_simulator_confirms_both_sides_of_the_curves, *boost::unit_test::label("slow")) {
  // At the middle of each curve through an event of the scene's line (the boundaries of Table 1),
  // a step across the curve either way: the simulator finds the curve's two structures.
  for (const Window& w : {kFig15, kFig16}) {
    const RegionMap m = map_of(w, true);
    const double y_scene = Parameters::paper().get(w.y);
    int confirmed = 0, sampled = 0;
    for (const EventCurve& c : m.curves) {
      if (c.params.get(w.y) != y_scene || c.points.size() < 5) continue;
      const std::string a = c.structure.describe(), b = c.beyond ? c.beyond->describe() : "NM";
      for (double f : {0.25, 0.5, 0.75}) {
        // At a curve point, along the normal in log coordinates (from its neighbours), 1e-3 either
        // way, or less where another curve is nearer; not within 0.02 of a codimension-two point,
        // where the regions narrow to nothing.
        const std::size_t i = 1 + static_cast<std::size_t>(f * static_cast<double>(c.points.size() - 3));
        const double px = std::log(c.points[i][0]), py = std::log(c.points[i][1]);
        const double tx = std::log(c.points[i + 1][0]) - std::log(c.points[i - 1][0]);
        const double ty = std::log(c.points[i + 1][1]) - std::log(c.points[i - 1][1]);
        const double len = std::hypot(tx, ty);
        const double room = distance_to_other_curves(m, &c, c.points[i][0], c.points[i][1]);
        if (len == 0.0 || room < 1e-5 || distance_to_codim2(m, px, py) < 0.02) continue;
        const double step = std::min(1e-3, 0.3 * room);
        std::string side[2];
        for (int k = 0; k < 2; ++k) {
          const double s = k == 0 ? step : -step;
          Parameters q = Parameters::paper();
          q.set(w.x, std::exp(px - s * ty / len));
          q.set(w.y, std::exp(py + s * tx / len));
          side[k] = simulated(q);
        }
        ++sampled;
        const bool ok = (side[0] == a && side[1] == b) || (side[0] == b && side[1] == a);
        confirmed += ok;
        BOOST_TEST(ok, event_kind_name(c.kind) << " curve " << a << " | " << b << " near (" << c.points[i][0] << ", "
                                                << c.points[i][1] << "): the simulator finds " << side[0] << " and " << side[1]);
      }
    }
    BOOST_TEST_MESSAGE(param_name(w.y) << ": " << confirmed << " of " << sampled << " curve samples confirmed");
    BOOST_TEST(sampled >= 20);
  }
}

BOOST_AUTO_TEST_CASE(check_mode_agrees_in_fig15a, *boost::unit_test::label("slow")) { check_rate(kFig15, "Fig. 15(a)"); }
BOOST_AUTO_TEST_CASE(check_mode_agrees_in_fig16a, *boost::unit_test::label("slow")) { check_rate(kFig16, "Fig. 16(a)"); }
BOOST_AUTO_TEST_CASE(check_mode_agrees_in_fig15b, *boost::unit_test::label("slow")) { check_rate(kFig15b, "Fig. 15(b)"); }
BOOST_AUTO_TEST_CASE(check_mode_agrees_in_fig16b, *boost::unit_test::label("slow")) { check_rate(kFig16b, "Fig. 16(b)"); }

// Neither parameter need be Ω: in (A0, b) at Ω = 4 the curves, continued from other lines, pass
// through the events of an atlas in A0 along b = 30, and the simulator agrees with the map.
BOOST_AUTO_TEST_CASE(any_pair_of_parameters_a0_against_b) {
  Parameters p = Parameters::paper();
  p.omega = 4.0;
  RegionsOptions o;
  o.window = Window{Param::A0, Param::b, 40.0, 200.0, 10.0, 50.0};
  o.scene_line = false;
  o.check_points = 100;
  const RegionMap m = map_regions(p, o);
  Parameters q = p;
  q.set(Param::b, 30.0);
  AtlasOptions ao;
  ao.param = Param::A0;
  const Atlas a = map_range(q, {40.0, 200.0}, ao);
  int matched = 0;
  for (const Event& e : a.events) {
    double best = INFINITY;
    for (const EventCurve& c : m.curves)
      for (double x : curve_crossings(c, 30.0)) best = std::min(best, std::abs(x - e.value));
    BOOST_TEST(best < 1e-8, event_kind_name(e.kind) << " at A0 = " << e.value << ": nearest curve off by " << best);
    matched += best < 1e-8;
  }
  BOOST_TEST(matched >= 2);
  BOOST_REQUIRE(m.check);
  BOOST_TEST(m.check->rate() >= 0.95);
  for (const auto& d : m.check->disagreements)
    BOOST_TEST(d.explanation != "unexplained", "(" << d.x << ", " << d.y << "): " << d.predicted << " vs " << d.simulated);
}

BOOST_AUTO_TEST_CASE(bad_windows_are_refused) {
  RegionsOptions o;
  o.window = window(Param::A0, 3.0, 1.0, 40.0, 200.0);
  BOOST_CHECK_THROW(map_regions(Parameters::paper(), o), InputError);
  o.window = window(Param::omega, 0.5, 3.0, 1.0, 2.0);  // x and y the same parameter
  BOOST_CHECK_THROW(map_regions(Parameters::paper(), o), InputError);
  o.window = window(Param::A0, -1.0, 3.0, 40.0, 200.0);  // Ω must be positive
  BOOST_CHECK_THROW(map_regions(Parameters::paper(), o), InputError);
  o.window = window(Param::A0, 0.5, 3.0, 40.0, NAN);
  BOOST_CHECK_THROW(map_regions(Parameters::paper(), o), InputError);
  o.window = kFig15;
  o.lines = -1;
  BOOST_CHECK_THROW(map_regions(Parameters::paper(), o), InputError);
}

// A region map stopped by its observer ends normally with what it found, and says so.
BOOST_AUTO_TEST_CASE(an_observer_stops_a_region_map, *boost::unit_test::label("slow")) {
  RegionsOptions o;
  o.window = kFig16b;
  int calls = 0;
  o.progress = [&](const Progress&) { return ++calls >= 3 ? Control::stop : Control::go; };
  const RegionMap m = map_regions(Parameters::paper(), o);
  BOOST_TEST((m.end == RegionMapEnd::stopped));
  BOOST_TEST(calls == 3);
  BOOST_TEST(m.lines.size() < 15u);  // stopped among the atlas lines
  const RegionMap full = map_of(kFig16b, true);
  BOOST_TEST((full.end == RegionMapEnd::complete));
}

namespace {

// The event of `kind` ending a branch of structure s in the atlas along y = y_line over the
// window's x, nearest x_near; with the system at its parameters.
std::pair<EquationSystem, Event> atlas_event(const Window& w, double y_line, const char* s, EventKind kind, double x_near) {
  Parameters p = Parameters::paper();
  p.set(w.y, y_line);
  AtlasOptions ao;
  ao.param = w.x;
  const Atlas a = map_range(p, {w.x0, w.x1}, ao);
  const Event* best = nullptr;
  const Structure* on = nullptr;
  for (const AtlasBranch& b : a.branches) {
    if (b.branch.structure.str() != s) continue;
    for (const BranchEnd& e : b.branch.ends)
      if (e.event.kind == kind && (!best || std::abs(e.event.value - x_near) < std::abs(best->value - x_near)))
        best = &e.event, on = &b.branch.structure;
  }
  BOOST_REQUIRE_MESSAGE(best, "no " << event_kind_name(kind) << " of " << s << " near " << x_near);
  p.set(w.x, best->value);
  return {EquationSystem(*on, p), *best};  // the branch's own rotation, which the event's unknowns follow
}

}  // namespace

// Issue 15: on the curve where the stick of 20 vanishes, P2 arrives at the boundary tangentially
// all along (the stick's exit force is 0 where P2 lands); the minimum of ±(y - V) that rounding
// moves in and out through that end is the arrival's own tangency, not a grazing inside. It used
// to end this curve of Fig. 15(b) at (0.68914, 42.843), a "grazing" 1.3e-9 of the flight from
// its end; the curve goes on to the window's edge, and the simulator confirms the two sides.
BOOST_AUTO_TEST_CASE(a_tangential_arrival_does_not_end_a_curve, *boost::unit_test::label("slow")) {
  const auto [sys, e] = atlas_event(kFig15b, 40.0 * std::pow(150.0 / 40.0, 0.5 / 12.0), "20", EventKind::stick_vanishing, 0.698);
  const auto c = continue_event(sys, e, kFig15b);
  BOOST_REQUIRE(c);
  BOOST_TEST(((c->end_causes[0] == CurveEndCause::window) && (c->end_causes[1] == CurveEndCause::window)), c->ends[0] << "; " << c->ends[1]);
  BOOST_TEST(c->codim2.empty());
  int beyond = 0;
  for (const auto& q : c->points) {
    if (q[0] >= 0.68 || !kFig15b.contains(q[0], q[1])) continue;
    ++beyond;
    Parameters lo = Parameters::paper(), hi = lo;
    lo.omega = hi.omega = q[0];
    lo.A0 = q[1] * (1.0 - 1e-3);
    hi.A0 = q[1] * (1.0 + 1e-3);
    BOOST_TEST(simulated(lo) == "NM", "below (" << q[0] << ", " << q[1] << ")");
    BOOST_TEST(simulated(hi) == Structure::parse("20").describe(), "above (" << q[0] << ", " << q[1] << ")");
  }
  BOOST_TEST(beyond >= 5);
}

// Issue 15: after a stick the flight's start is tangential to second order where the stick's exit
// rate dF/dt reaches 0; a minimum comes in through the start there, and the grazing clearance used
// to jump at the resolution of that minimum (its first detection ~1e-6 of the flight from the
// start). Its own function now watches the rate. On the curve where the stick of 0201 after P2
// vanishes (Fig. 15(b)) the meeting is where F1 has a double zero there: 021 with F1 = 0 and
// dF1/dt = 0 at its crossing after P2, eight equations in (u, Ω, A0) solved here by Newton, apart
// from the event functions and the curve's bisection. The located point agrees to 1e-10 (it was
// off by 1.9e-8 before).
BOOST_AUTO_TEST_CASE(a_tangential_exit_is_located_where_the_exit_rate_vanishes) {
  const auto [sys, e] = atlas_event(kFig15b, 40.0 * std::pow(150.0 / 40.0, 3.5 / 12.0), "0201", EventKind::stick_vanishing, 2.84);
  const auto c = continue_event(sys, e, kFig15b);
  BOOST_REQUIRE(c);
  BOOST_REQUIRE(c->codim2.size() == 1u);
  const Codim2Point& q = c->codim2.front();
  BOOST_TEST((q.second == EventKind::grazing));
  // Newton on 021 + (F1, dF1/dt) = 0 at point 2, from the curve's point nearest the meeting.
  std::size_t best = 0;
  for (std::size_t i = 0; i < c->points.size(); ++i)
    if (std::hypot(std::log(c->points[i][0] / q.x), std::log(c->points[i][1] / q.y)) <
        std::hypot(std::log(c->points[best][0] / q.x), std::log(c->points[best][1] / q.y)))
      best = i;
  // 0201 is stick, P2, stick (vanishing), P1: 021 keeps points 0, 1 and 3.
  BOOST_REQUIRE((c->structure.maps() == std::vector<int>{0, 2, 0, 1}));
  const Eigen::VectorXd& u4 = c->orbits[best];
  Eigen::VectorXd u(6);
  u << u4[0], u4[1], u4[2], u4[3], u4[6], u4[7];
  double W = c->points[best][0], A = c->points[best][1];
  const Structure s021 = Structure::from_maps({0, 2, 1}, 1);
  double size = INFINITY;
  for (int it = 0; it < 30 && size > 1e-15; ++it) {
    Parameters p = Parameters::paper();
    p.omega = W;
    p.A0 = A;
    const EquationSystem s(s021, p);
    Eigen::VectorXd r, cw, ca;
    Eigen::MatrixXd J;
    s.jacobian(u, r, J);
    s.parameter_column(u, Param::omega, cw);
    s.parameter_column(u, Param::A0, ca);
    const double x = u[4], ph = u[5], c1 = p.get(Param::c1), d1 = p.get(Param::d1), b1 = p.get(Param::b1);
    const double F1 = A * std::cos(ph) - b1 - 2.0 * d1 * p.V - c1 * x;
    const double dF1 = -c1 * p.V - 2.0 * d1 * F1 - A * W * std::sin(ph);  // along the flow at y = V
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(8, 8);
    Eigen::VectorXd R(8);
    M.topLeftCorner(6, 6) = J;
    M.col(6).head(6) = cw;
    M.col(7).head(6) = ca;
    R << r, F1, dF1;
    M(6, 4) = -c1, M(6, 5) = -A * std::sin(ph), M(6, 7) = std::cos(ph);
    M(7, 4) = -2.0 * d1 * M(6, 4), M(7, 5) = -2.0 * d1 * M(6, 5) - A * W * std::cos(ph);
    M(7, 6) = -A * std::sin(ph), M(7, 7) = -2.0 * d1 * M(6, 7) - W * std::sin(ph);
    const Eigen::VectorXd dz = M.fullPivLu().solve(-R);
    u += dz.head(6);
    W += dz[6];
    A += dz[7];
    size = dz.lpNorm<Eigen::Infinity>();
  }
  BOOST_REQUIRE(size <= 1e-12);
  BOOST_TEST_MESSAGE("double zero of F1 at (" << W << ", " << A << "); the curve's meeting at (" << q.x << ", " << q.y << ")");
  BOOST_TEST(std::abs(q.x - W) <= 1e-10 * W);
  BOOST_TEST(std::abs(q.y - A) <= 1e-10 * A);
}

// Issue 15: a meeting whose event has its contact at an end of its segment (an interrupted stick
// touching at the stick's start or end, a grazing at a flight's end) is that end's own event; its
// interior conditions would follow a degenerate family on which the contact's place is rounding
// noise (and where codimension-two points came and went with it). Such curves are not started:
// in the four maps of the guide none begins with its contact within 1e-5 of an end (16 did).
BOOST_AUTO_TEST_CASE(no_curve_starts_with_its_contact_at_an_end, *boost::unit_test::label("slow")) {
  int interior = 0;
  for (const Window& w : {kFig15, kFig16, kFig15b, kFig16b}) {
    const RegionMap m = map_of(w, true);
    for (const EventCurve& c : m.curves) {
      const std::size_t k = c.start.where % c.structure.size();
      const bool touch = c.kind == EventKind::inadmissible && c.structure.map(k) == 0 && c.start.beta != 0;
      const bool grazing = c.kind == EventKind::grazing && !c.start.at_end;
      if (!touch && !grazing) continue;
      // The start: the curve point at the start's parameters.
      std::size_t i0 = 0;
      for (std::size_t i = 0; i < c.points.size(); ++i)
        if (std::abs(c.points[i][0] - c.params.get(w.x)) + std::abs(c.points[i][1] - c.params.get(w.y)) <
            std::abs(c.points[i0][0] - c.params.get(w.x)) + std::abs(c.points[i0][1] - c.params.get(w.y)))
          i0 = i;
      Parameters p = c.params;
      const EquationSystem sys(c.structure, p);
      const double tau = sys.duration(c.orbits[i0], k);
      const double f = touch ? (c.extras[i0] - sys.point(c.orbits[i0], k)[1]) / (tau * p.omega) : c.extras[i0] / tau;
      BOOST_TEST(std::min(f, 1.0 - f) >= 1e-5, event_kind_name(c.kind) << " " << c.structure.str() << " from (" << c.points[i0][0] << ", " << c.points[i0][1] << "): contact at " << f);
      ++interior;
    }
  }
  BOOST_TEST(interior >= 20);
}

// Issue 26, item 2: with s = b a stick's vanishing and its start's failing force (α0 -> αβ0,
// "inadmissible") vanish on one curve; a meeting that named the second traced the same boundary
// again (the Fig. 16 map had "201 | 2021" beside "201 | 21"). In the four maps of the guide every
// stick-start curve keeps a stick of positive length along it, and no curve lies wholly on one
// found before it of its structure (every point on the other's polyline, within the chords'
// sagitta in the map's log coordinates). A curve that retraces a stretch of another and goes on
// beyond it is kept (a symmetric word's twin events: (20)^2 in fig15a and fig15b, 21 in fig16a).
BOOST_AUTO_TEST_CASE(no_boundary_is_traced_twice, *boost::unit_test::label("slow")) {
  int starts = 0;
  for (const Window& w : {kFig15, kFig16, kFig15b, kFig16b}) {
    const RegionMap m = map_of(w, true);
    for (const EventCurve& c : m.curves) {
      const std::size_t n = c.structure.size(), k = c.start.where % n;
      if (c.kind != EventKind::inadmissible || c.structure.map(k) == 0 || c.points.size() < 3) continue;
      const std::size_t i = c.points.size() / 2;
      Parameters p = c.params;
      p.set(w.x, c.points[i][0]);
      p.set(w.y, c.points[i][1]);
      const EquationSystem sys(c.structure, p);
      BOOST_TEST(sys.phase_length(c.orbits[i], (k + 1) % n) > 1e-6,
                 c.structure.str() << " | " << c.detail << " at (" << c.points[i][0] << ", " << c.points[i][1] << ")");
      ++starts;
    }
    auto log_point = [](const std::array<double, 2>& q) { return Eigen::Vector2d(std::log(q[0]), std::log(q[1])); };
    auto on = [&](const EventCurve& b, const std::array<double, 2>& q) {
      for (std::size_t j = 0; j + 1 < b.points.size(); ++j) {
        const Eigen::Vector2d a = log_point(b.points[j]), d = log_point(b.points[j + 1]) - a, r = log_point(q) - a;
        const double t = std::clamp(r.dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
        if ((r - t * d).norm() <= 5e-5) return true;
      }
      return false;
    };
    for (std::size_t ia = 0; ia < m.curves.size(); ++ia)
      for (std::size_t ib = 0; ib < ia; ++ib) {
        const EventCurve &a = m.curves[ia], &b = m.curves[ib];
        if (!(a.structure == b.structure) || a.points.size() < 4) continue;
        BOOST_TEST(!std::all_of(a.points.begin(), a.points.end(), [&](const std::array<double, 2>& q) { return on(b, q); }),
                   a.structure.str() << " | " << a.detail << " (curve " << ia << ") runs along " << b.detail << " (curve " << ib << ")");
      }
  }
  BOOST_TEST(starts > 0);
}

// Issue 12, item 2: labels from the converged curve, not its chords. At (10.5805, 58.4652), 0.002
// (in log Ω) from the stick-vanishing curve 201 | 21 whose points were 0.4 apart in Ω, the map said
// 21 (the chord passes on the other side); the simulator settles on 201, as the map now says.
BOOST_AUTO_TEST_CASE(labels_next_to_a_curve_follow_the_converged_curve, *boost::unit_test::label("slow")) {
  const RegionMap m = map_of(kFig15, true);
  Parameters q = Parameters::paper();
  q.omega = 10.5805;
  q.A0 = 58.4652;
  const std::string sim = simulated(q);
  BOOST_TEST(sim == Structure::parse("201").describe());
  const std::vector<std::string> labels = m.structures_at(q.omega, q.A0);
  BOOST_TEST((labels == std::vector<std::string>{sim}));
}

// Issue 12, item 2: the curve's points read it off by linear interpolation. Every chord's
// midpoint in its dominant (log) coordinate, converged onto the curve at that coordinate, lies
// within 1e-4 (relative) of the chord in the other one. And at A0 = 60 near Ω = 11.69 on 201 | 21,
// where interpolating Ω was 2.7e-3 off, Ω is read off to 1e-4.
double log_gap(double a, double b) { return std::abs(std::log(a) - std::log(b)); }

BOOST_AUTO_TEST_CASE(curve_points_are_dense_enough_to_interpolate, *boost::unit_test::label("slow")) {
  const RegionMap m = map_of(kFig15, true);
  int chords = 0, checked_a60 = 0;
  double worst = 0.0;
  for (const EventCurve& c : m.curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const auto& a = c.points[i];
      const auto& b = c.points[i + 1];
      const double lx = log_gap(a[0], b[0]), ly = log_gap(a[1], b[1]);
      if (std::max(lx, ly) < 1e-6) continue;  // a repeated end point
      // The chord's midpoint converged onto the curve at fixed x and at fixed y: the smaller gap
      // is the distance from the curve to within a factor sqrt(2) (the other is that divided by
      // the chord's slope, or a different solution set of the same equations, such as the vertical
      // line Omega = sqrt(0.3) on which 20's vanishing stick solves them for any A0).
      double gap = INFINITY;
      for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        if (log_gap(a[axis], b[axis]) < 1e-9) continue;
        const double mid = std::sqrt(a[axis] * b[axis]);
        const auto on = refine_at(c, i, axis, mid);
        if (!on) continue;
        const double f = std::log(mid / a[axis]) / std::log(b[axis] / a[axis]);
        const double chord = std::exp(std::log(a[other]) + f * std::log(b[other] / a[other]));
        gap = std::min(gap, log_gap((*on)[other], chord));
      }
      // A vertical line Omega = sqrt(c2)/k itself (sqrt(0.3) for k = 10) is a curve of 20's vanishing
      // stick or grazing: the undamped Omega2 resonates, and its free oscillation lets those orbits
      // exist along the line for a range of A0 (their equations are singular there, so nothing
      // converges at fixed A0). Both ends on that line to 1e-9: so is the chord between them.
      auto on_resonance = [](double w) { return std::abs(w - std::sqrt(30.0) / std::round(std::sqrt(30.0) / w)) < 1e-9 * w; };
      if (!std::isfinite(gap) && on_resonance(a[0]) && on_resonance(b[0])) gap = 0.0;
      worst = std::max(worst, gap);
      BOOST_TEST(gap <= 1e-4, c.structure.str() << " chord " << i << " at (" << a[0] << ", " << a[1] << "): " << gap);
      ++chords;
      if (c.structure == Structure::parse("201") && c.beyond && *c.beyond == Structure::parse("21") &&
          (a[1] - 60.0) * (b[1] - 60.0) <= 0.0 && a[0] > 11.0 && a[0] < 12.5) {
        const double w = a[0] + (b[0] - a[0]) * (60.0 - a[1]) / (b[1] - a[1]);
        const auto at60 = refine_at(c, i, 1, 60.0);
        BOOST_REQUIRE(at60);
        BOOST_TEST(std::abs(w - (*at60)[0]) <= 1e-4 * (*at60)[0], "Omega at A0 = 60: " << w << " vs " << (*at60)[0]);
        ++checked_a60;
      }
    }
  BOOST_TEST_MESSAGE(chords << " chords, worst " << worst);
  BOOST_TEST(chords >= 1000);
  BOOST_TEST(checked_a60 == 1);
}

// Issue 12, item 2: islands that no atlas line crosses. With falling friction (d2 = -0.3) the
// simulator from rest settles on (20)^6 with N = 31 at (83.5357, 55.4615), inside what the lines
// and columns call NM. A window of +-1% around it, with the point at the middle of its middle cell:
// without the islands step the map says NM there; with it, the simulation at the cell's middle
// seeds an atlas line and the map has the simulator's structure; and a cell whose island the
// seeded line does not bring into the map is left undecided, where the simulator is periodic.
BOOST_AUTO_TEST_CASE(islands_inside_nm_cells_are_found_or_left_undecided, *boost::unit_test::label("slow")) {
  Parameters p = Parameters::paper();
  p.set(Param::d2, -0.3);
  const double x = 83.5357, y = 55.4615, k = 1.01;
  RegionsOptions o;
  o.window = Window{Param::omega, Param::A0, x / k, x * k, y / k, y * k};
  o.lines = 2;  // lines at 1/4 and 3/4 of the log range and the edges: cells whose middle one is centred on (x, y)
  o.columns = 0;
  Parameters q = p;
  q.omega = x;
  q.A0 = y;
  const std::string sim = simulated(q);
  BOOST_TEST(sim == "(20)^6, N = 31");
  o.islands = false;
  const RegionMap before = map_regions(p, o);
  // What the map used to claim; since the lines are completed from the curves that cross them
  // (issue 26, item 11), the structure of a curve that crosses the nearest line is there already.
  const std::vector<std::string> said = before.structures_at(x, y);
  BOOST_TEST_MESSAGE("without the islands step: " << (said.empty() ? std::string("undecided") : said.front()));
  BOOST_TEST((said == std::vector<std::string>{"NM"} || said == std::vector<std::string>{sim}));
  o.islands = true;
  const RegionMap m = map_regions(p, o);
  if (said == std::vector<std::string>{"NM"}) BOOST_TEST(m.island_lines >= 1);
  BOOST_TEST((m.structures_at(x, y) == std::vector<std::string>{sim}));
  for (const UnresolvedCell& u : m.unresolved) {
    const double cx = std::sqrt(u.x0 * u.x1), cy = std::sqrt(u.y0 * u.y1);
    BOOST_TEST(m.structures_at(cx, cy).empty());
    Parameters qc = p;
    qc.omega = cx;
    qc.A0 = cy;
    BOOST_TEST(simulated(qc) != "NM", "unresolved cell at (" << cx << ", " << cy << "): " << u.reason);
  }
}

// Issue 12: where curves meet at a codimension-two point and do not close around it, a boundary
// of a structure neither curve knows was missing. Two short atlas lines across every such point
// now find it. (1) Fig. 15(a) at (0.501563, 99.3266) the map said (02)^3 01; the missing
// (20)^3 | (02)^3 01 boundary leaves (0.502363, 107.794). (2) In (1, 3) x (10, 30) at
// (1.09622, 27.3813) the map said (20)^2: the undamped Omega2 resonates at Omega = sqrt(30)/5,
// where 20's stick vanishes and grows back on another branch of 20, whose grazing into (20)^2
// was not continued. The simulator from rest decides both, and solve confirms each structure.
BOOST_AUTO_TEST_CASE(boundaries_leaving_an_unclosed_codimension_two_point_are_found, *boost::unit_test::label("slow")) {
  struct Case {
    Window w;
    double x, y;
    const char* seen;
  };
  for (const Case& k : {Case{kFig15, 0.501563, 99.3266, "(20)^3"}, Case{window(Param::A0, 1.0, 3.0, 10.0, 30.0), 1.09622, 27.3813, "20"}}) {
    const RegionMap m = map_of(k.w, true);
    BOOST_TEST(m.codim2_lines >= 1);
    Parameters q = Parameters::paper();
    q.omega = k.x;
    q.A0 = k.y;
    const std::string sim = simulated(q);
    BOOST_TEST(sim == Structure::parse(k.seen).describe());
    SolveOptions so;
    so.simulate_periods = 4000;  // seeded as the simulation above settles
    const Orbit o = solve(Structure::parse(k.seen), q, so);
    BOOST_TEST((o.ok() && o.stability.stable), o.reason);
    BOOST_TEST((m.structures_at(k.x, k.y) == std::vector<std::string>{sim}), "at (" << k.x << ", " << k.y << ")");
  }
}

// The curves at a resonance line of the undamped Omega2 whose structure beyond is no motion
// reaching y = V only by the word are not called NM: beyond them lies "not named", and a label is
// not carried across them.
BOOST_AUTO_TEST_CASE(a_vanishing_stick_at_a_resonance_is_not_called_nm, *boost::unit_test::label("slow")) {
  const RegionMap m = map_of(window(Param::A0, 1.0, 3.0, 10.0, 30.0), true);
  int resonant = 0, nm = 0;
  for (const EventCurve& c : m.curves) {
    if (c.beyond) continue;
    const bool vertical = std::abs(c.points.front()[0] - c.points.back()[0]) < 1e-9 * c.points.front()[0];
    const double k = std::round(std::sqrt(30.0) / c.points.front()[0]);
    if (vertical && std::abs(c.points.front()[0] * k - std::sqrt(30.0)) < 1e-8) {
      ++resonant;
      BOOST_TEST(!c.beyond_no_contact, c.beyond_text() << " at Omega = " << c.points.front()[0]);
      BOOST_TEST(c.beyond_text() == "not named");
      // Independently: beside the line the forced response of the undamped Omega2, velocity
      // amplitude A0 Omega / (c2 - Omega^2), exceeds V, so no orbit of Omega2 stays off y = V there.
      const auto& p = c.points[c.points.size() / 2];
      for (double side : {-1.0, 1.0}) {
        const double w = p[0] * (1.0 + side * 1e-6);
        BOOST_TEST(p[1] * w / (30.0 - w * w) > 1.0, "at (" << w << ", " << p[1] << ")");
      }
    } else if (c.beyond_no_contact) {
      ++nm;  // the lower boundary 20 | NM: below it the motion stays off y = V
      const auto& p = c.points[c.points.size() / 2];
      Parameters q = Parameters::paper();
      q.omega = p[0];
      q.A0 = p[1] * 0.99;
      BOOST_TEST(simulated(q) == "NM", "below (" << p[0] << ", " << p[1] << ")");
    }
  }
  BOOST_TEST(resonant >= 1);
  BOOST_TEST(nm >= 1);
}

// The atlases of lines, columns and short lines run on worker threads, one atlas each, and their
// curves are taken in order: the map is the same on one thread as on two.
BOOST_AUTO_TEST_CASE(the_map_is_the_same_on_any_number_of_threads, *boost::unit_test::label("slow")) {
  RegionsOptions o;
  o.window = kFig16b;
  o.threads = 1;
  const RegionMap one = map_regions(Parameters::paper(), o);
  o.threads = 2;
  const RegionMap two = map_regions(Parameters::paper(), o);
  BOOST_REQUIRE_EQUAL(one.curves.size(), two.curves.size());
  for (std::size_t i = 0; i < one.curves.size(); ++i) {
    BOOST_TEST(one.curves[i].points == two.curves[i].points, "curve " << i);
    BOOST_TEST(one.curves[i].codim2.size() == two.curves[i].codim2.size());
  }
  BOOST_TEST(one.codim2_lines == two.codim2_lines);
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) {
      const double x = 0.5 + 2.5 * i / 10.0, y = 10.0 + 40.0 * j / 10.0;
      BOOST_TEST(one.structures_at(x, y) == two.structures_at(x, y));
    }
}

// Issue 26, item 11: a label follows the curves that bound it. At points of every curve, 1e-3
// (in log coordinates, less where another curve is nearer) either way along the normal: the side
// on which solve() finds the curve's structure admissible and stable is labelled with it, and the
// other side with what the curve names beyond (a structure solve() finds admissible and stable
// there, or NM). Before, a line whose atlas had not seen a stable 20 (simulations from rest stay
// off y = V there) labelled a strip above the curve 20 | NM at Omega = 1.6975, A0 = 16 as NM.
void check_labels_beside_curves(const RegionMap& m, int& checked) {
  const Window& w = m.window;
  for (const EventCurve& c : m.curves) {
    if (c.points.size() < 5) continue;
    for (double f : {0.25, 0.5, 0.75}) {
      const std::size_t i = 1 + static_cast<std::size_t>(f * static_cast<double>(c.points.size() - 3));
      const double px = std::log(c.points[i][0]), py = std::log(c.points[i][1]);
      const double tx = std::log(c.points[i + 1][0]) - std::log(c.points[i - 1][0]);
      const double ty = std::log(c.points[i + 1][1]) - std::log(c.points[i - 1][1]);
      const double len = std::hypot(tx, ty), room = distance_to_other_curves(m, &c, c.points[i][0], c.points[i][1]);
      if (len == 0.0 || room < 1e-5 || distance_to_codim2(m, px, py) < 0.02) continue;
      const double step = std::min(1e-3, 0.3 * room);
      Parameters q[2] = {m.params, m.params};
      std::optional<Orbit> own[2];
      for (int k = 0; k < 2; ++k) {
        const double s = k == 0 ? step : -step;
        q[k].set(w.x, std::exp(px - s * ty / len));
        q[k].set(w.y, std::exp(py + s * tx / len));
        if (!w.contains(q[k].get(w.x), q[k].get(w.y))) goto next;
        own[k] = solve(c.structure, q[k]);
      }
      if (own[0]->ok() == own[1]->ok()) continue;  // solve does not tell the sides apart here
      {
        const int a = own[0]->ok() ? 0 : 1, b = 1 - a;
        auto labelled = [&](int k, const std::string& s) {
          const std::vector<std::string> l = m.structures_at(q[k].get(w.x), q[k].get(w.y));
          std::string all;
          for (const std::string& t : l) all += t + ";";
          BOOST_TEST((std::find(l.begin(), l.end(), s) != l.end()),
                     c.structure.str() << " | " << c.beyond_text() << " at (" << q[k].get(w.x) << ", " << q[k].get(w.y)
                                       << "): labelled " << all << " where " << s << " is");
          ++checked;
        };
        if (own[a]->stability.stable) labelled(a, c.structure.describe());
        if (c.beyond) {
          const Orbit other = solve(*c.beyond, q[b]);
          if (other.ok() && other.stability.stable) labelled(b, c.beyond->describe());
        } else if (c.beyond_no_contact) {
          labelled(b, "NM");
        }
      }
    next:;
    }
  }
}

BOOST_AUTO_TEST_CASE(labels_on_both_sides_of_every_curve, *boost::unit_test::label("slow")) {
  int checked = 0;
  check_labels_beside_curves(map_of(kFig15b, true), checked);
  // A thin strip of the map regions --y A0 --xrange 0.3,500 --yrange 10,2000 --lines 100
  // --columns 100, its line at A0 = 10 * 200^0.085 (the scene's) and the curve 20 | NM near
  // Omega = 1.6975 inside.
  Parameters p = Parameters::paper();
  p.A0 = 10.0 * std::pow(200.0, 0.085);
  RegionsOptions o;
  o.window = window(Param::A0, 0.3, 500.0, 15.5, 16.5);
  o.lines = 1;
  o.columns = 2;
  const RegionMap strip = map_regions(p, o);
  check_labels_beside_curves(strip, checked);
  BOOST_TEST_MESSAGE(checked << " labels beside curves checked");
  BOOST_TEST(checked >= 30);
  // The point of the issue: 20 is admissible and stable there (solve) and labelled so.
  Parameters q = p;
  q.omega = 1.6975;
  q.A0 = 16.0;
  const Orbit o20 = solve(Structure::parse("20"), q);
  BOOST_TEST((o20.ok() && o20.stability.stable));
  BOOST_TEST((strip.structures_at(q.omega, q.A0) == std::vector<std::string>{Structure::parse("20").describe()}));
}

// Issue 26 item 17: the progress of the atlas lines moves while they run. It used to advance only
// when a whole atlas was done ("0 of 4" for minutes on numeric scenes); now the atlases' own shares
// of their ranges count, and the news says so. Stopped at the first such news.
BOOST_AUTO_TEST_CASE(atlas_lines_report_progress_while_they_run) {
  Parameters p = Parameters::paper();
  p.flow.kind = FlowKind::numeric;  // slow atlases: seconds each
  RegionsOptions o;
  o.window = window(Param::A0, 1.0, 10.0, 10.0, 90.0);
  o.lines = 2;
  o.columns = 0;
  o.threads = 1;
  double first = NAN, moved = NAN;  // the fraction at the first news, and a larger one before any atlas is done
  bool one_done = false;
  o.progress = [&](const Progress& pr) {
    const std::string news(pr.news);
    if (news.find("atlases along") == std::string::npos) return Control::go;
    if (news.find(": 0 of ") == std::string::npos) one_done = true;
    else if (std::isnan(first)) first = pr.fraction;
    else if (pr.fraction > first) moved = pr.fraction;
    return one_done || !std::isnan(moved) ? Control::stop : Control::go;
  };
  const RegionMap m = map_regions(p, o);
  BOOST_TEST((m.end == RegionMapEnd::stopped));
  BOOST_TEST(!std::isnan(moved), "the progress stayed at " << first << " until an atlas was done");
  BOOST_TEST(moved < 0.8);  // the lines' share of the whole map
}

// Issue 23: curves of smooth bifurcations. The chaotic Stribeck scene of the guide (s = 60,
// d1 = 0.1): 0201 doubles at Ω ≈ 1.528 and folds at Ω ≈ 2.838 on A0 = 90.
namespace {

Parameters stribeck_scene() {
  Parameters p = Parameters::paper();
  p.set(Param::s, 60.0);
  p.set(Param::d1, 0.1);
  return p;
}

bool smooth_kind_match(EventKind want, EventKind k) {
  if (want == EventKind::period_doubling || want == EventKind::neimark_sacker) return k == want;
  return k == EventKind::fold || k == EventKind::saddle_node;
}

// The event of `kind` on s's branch in w.x over [lo, hi] from x0, at y = w's scene value.
std::pair<EquationSystem, Event> branch_event(const Parameters& p0, const Window& w, const char* s, double x0, double lo, double hi,
                                              EventKind kind) {
  Parameters p = p0;
  p.set(w.x, x0);
  ContinuationOptions co;
  co.param = w.x;
  co.lower_bound = lo;
  co.upper_bound = hi;
  const Branch br = continue_branch(Structure::parse(s), p, co);
  BOOST_REQUIRE_MESSAGE(br.ok(), br.reason);
  for (const Event& e : br.events)
    if (smooth_kind_match(kind, e.kind)) {
      p.set(w.x, e.value);
      return {EquationSystem(br.structure, p), e};
    }
  BOOST_FAIL("no " << event_kind_name(kind) << " of " << s);
  return {EquationSystem(br.structure, p), Event{}};
}

// The located `kind` of s's branch continued in w.y at x fixed, from y ± 1e-3 y (whichever side
// has the orbit) towards y: the value nearest y, or NaN.
double located_in_y(const Parameters& p0, const Window& w, const Structure& s, double x, double y, EventKind kind) {
  const double dy = 1e-3 * std::abs(y);
  double best = NAN;
  for (double side : {-1.0, 1.0}) {
    Parameters q = p0;
    q.set(w.x, x);
    q.set(w.y, y + side * dy);
    ContinuationOptions co;
    co.param = w.y;
    co.lower_bound = y - 3.0 * dy;
    co.upper_bound = y + 3.0 * dy;
    const Branch br = continue_branch(s, q, co);
    if (!br.ok()) continue;
    for (const Event& e : br.events)
      if (smooth_kind_match(kind, e.kind) && (std::isnan(best) || std::abs(e.value - y) < std::abs(best - y))) best = e.value;
  }
  return best;
}

// Points of a smooth bifurcation's curve are that bifurcation of the branch continued in the
// other parameter: the extended system (orbit + test function of DP, by central differences) and
// the branch's own event location (a sign change of the test function bisected along it) agree.
void check_smooth_curve(const Window& w, const char* s, double x0, double lo, double hi, EventKind kind,
                        const Parameters& p = stribeck_scene()) {
  const auto [sys, e] = branch_event(p, w, s, x0, lo, hi, kind);
  const auto c = continue_event(sys, e, w);
  BOOST_REQUIRE(c);
  BOOST_TEST_MESSAGE(event_kind_name(c->kind) << " curve of " << s << ": " << c->points.size() << " points; ends: " << c->ends[0] << "; "
                                              << c->ends[1]);
  BOOST_REQUIRE(c->points.size() >= 5);
  double yspan = 0.0;
  for (const auto& q : c->points) yspan = std::max(yspan, std::abs(q[1] - p.get(w.y)));
  BOOST_TEST(yspan > 0.05 * (w.y1 - w.y0), "the curve stays near its start");
  int checked = 0;
  for (double f : {0.15, 0.5, 0.85}) {
    const auto i = static_cast<std::size_t>(f * static_cast<double>(c->points.size() - 1));
    const auto [x, y] = c->points[i];
    if (!w.contains(x, y)) continue;
    const double found = located_in_y(p, w, c->structure, x, y, kind);
    BOOST_TEST_MESSAGE("  at x = " << x << ": curve y = " << y << ", |branch's - curve's| = " << std::abs(found - y));
    BOOST_TEST(std::abs(found - y) < 1e-8, event_kind_name(kind) << " at x = " << x << ": curve y = " << y << ", branch in y " << found);
    ++checked;
  }
  BOOST_TEST(checked >= 2);
}

}  // namespace

BOOST_AUTO_TEST_CASE(period_doubling_curve_points_are_period_doublings_in_the_other_parameter) {
  check_smooth_curve(Window{Param::omega, Param::A0, 1.3, 1.8, 80.0, 100.0}, "0201", 1.45, 1.4, 1.6, EventKind::period_doubling);
}

BOOST_AUTO_TEST_CASE(fold_curve_points_are_folds_in_the_other_parameter) {
  check_smooth_curve(Window{Param::omega, Param::A0, 2.5, 3.2, 80.0, 100.0}, "0201", 2.6, 2.5, 2.95, EventKind::fold);
}

// The Neimark-Sacker scene (examples/models/neimark-sacker.toml, d2 = -1.5): 21 loses its
// complex pair at Ω ≈ 6.584 on A0 = 90; its curve in (Ω, d2) and the branch in d2 agree.
BOOST_AUTO_TEST_CASE(neimark_sacker_curve_points_are_neimark_sacker_points_in_the_other_parameter) {
  Parameters p = Parameters::paper();
  p.set(Param::d2, -1.5);
  check_smooth_curve(Window{Param::omega, Param::d2, 6.0, 7.5, -1.8, -1.2}, "21", 7.0, 6.0, 7.5, EventKind::neimark_sacker, p);
}

// Past its fold (LP at Ω ≈ 2.838 on A0 = 90) the 0201 branch of the Stribeck scene turns back,
// unstable, to the stick vanishing at Ω ≈ 2.740 where 201 begins: on (2.740, 2.838) the branch
// covers Ω twice, its stable orbit beside the unstable one, and 201 coexists with it. The map
// read the branch's unstable parameter interval as "no stable 0201 here" and said P201 alone.
namespace {

// What the simulator settles on from the first switching point of s's orbit, solved from `guess`,
// nudged off it (a stable orbit attracts its neighbourhood): s itself only if the orbit is stable.
std::string settles_from_orbit(const Parameters& q, const char* s, double gx, double gphase) {
  SolveOptions so;
  so.guess = Eigen::Vector2d(gx, gphase);
  const Orbit o = solve(Structure::parse(s), q, so);
  BOOST_REQUIRE_MESSAGE(o.ok(), s << ": " << o.reason);
  SimulateOptions sim;
  sim.periods = 1000;
  sim.stop_when_settled = true;
  const OrbitPoint& p0 = o.points.front();
  const SimulationResult r = simulate(q, State{p0.x + 1e-3, q.V, p0.phase}, sim);
  if (r.steady.kind != SteadyKind::periodic) return "NM";
  const std::string seen = Structure::from_maps(r.steady.maps, r.steady.periods).describe();
  BOOST_TEST((seen == Structure::parse(s).describe()) == o.stability.stable, s << ": solve says stable = " << o.stability.stable << ", the simulator settles on " << seen);
  return seen;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_stable_orbit_past_its_own_unstable_return_is_in_the_map) {
  RegionsOptions o;
  o.window = Window{Param::omega, Param::A0, 2.6, 3.0, 86.0, 94.0};
  const RegionMap m = map_regions(stribeck_scene(), o);
  for (double x : {2.75, 2.8}) {
    Parameters q = stribeck_scene();
    q.set(Param::omega, x);
    q.set(Param::A0, 90.0);
    // The independent truth: the stable 0201 (its first switching point near (-3.9, 4.0)) and 201.
    std::vector<std::string> truth{settles_from_orbit(q, "0201", -3.95, 4.0), settles_from_orbit(q, "201", -5.0, 3.3)};
    std::sort(truth.begin(), truth.end());
    BOOST_TEST(truth == (std::vector<std::string>{Structure::parse("0201").describe(), Structure::parse("201").describe()}));
    const std::vector<std::string> said = m.structures_at(x, 90.0);
    BOOST_TEST(said == truth, "at (" << x << ", 90): the map says " << said.size() << " structure(s)" << (said.empty() ? "" : ", first " + said.front()));
  }
}
