// The claims the library makes, re-followed by the simulator on random scenes of every model
// (Coulomb, static above kinetic friction, the exponential and rational Stribeck laws, cubic
// springs): the simulator never uses the equation system, so an orbit that `solve` calls
// admissible must be the motion the simulator follows from its first switching point (the same
// maps, switching points and return after N periods, each map chosen by the simulator's own force
// criteria), an orbit called stable must attract a perturbed start, and every point of a branch
// that continuation lists must be such an orbit too. The scenes are drawn from a fixed seed.
#define BOOST_TEST_MODULE claims
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>
#include <sstream>

#include "stickslip/continuation.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// A forced scene of model `model` (0 Coulomb, 1 static friction, 2 exponential, 3 rational,
// 4 cubic spring) with parameters drawn around the paper's.
Parameters random_scene(std::mt19937& g, int model) {
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); };
  Parameters p = Parameters::paper();
  p.V = U(0.5, 2.0);
  p.A0 = U(30.0, 120.0);
  p.omega = U(1.5, 8.0);
  p.set(Param::d1, U(0.0, 1.5));
  p.set(Param::d2, U(0.0, 1.5));
  p.set(Param::b, U(5.0, 35.0));
  p.set(Param::c1, U(15.0, 45.0));
  p.set(Param::c2, U(15.0, 45.0));
  const double b = p.get(Param::b1);
  if (model == 1) p.set(Param::s, b * U(1.1, 1.6));
  if (model == 2 || model == 3) {
    p.friction = model == 2 ? SlipLaw::exponential : SlipLaw::rational;
    p.set(Param::s, b * U(1.1, 1.5));
    p.vs = U(0.5, 3.0);
    if (model == 2) p.delta = U(1.0, 2.0);
  }
  if (model == 4) p.set(Param::cubic, U(0.0, 2.0));
  p.validate();
  return p;
}

std::string scene_text(const Parameters& p, int model) {
  std::ostringstream s;
  s.precision(17);
  s << "model " << model << ": " << p.str();
  return s.str();
}

// A flow's accuracy in the switching points: exact flows to rounding, numeric ones to their rtol.
double tolerance_of(const Parameters& p) { return p.extended() ? 1e-5 : 1e-7; }

// Whether the simulator, started at a switching point (x, V, φ) of an orbit of `maps` with
// phases `phase`, follows the same maps through the same switching points and is back at that
// point after N periods. It starts at an arrival from a flight, where the simulator decides
// between crossing and sticking by the force criteria with a margin (at the end of a stick the
// force sits exactly on its limit). `why` says where it departs.
bool simulator_follows(const Parameters& p, const std::vector<int>& maps, const std::vector<double>& x,
                       const std::vector<double>& phase, int periods, std::string* why) {
  const std::size_t n = maps.size();
  std::size_t j0 = 0;
  while (j0 < n && maps[(j0 + n - 1) % n] == 0) ++j0;
  SimulateOptions o;
  o.periods = periods + 0.5;  // past the return, so that the return's switching point is recorded
  const SimulationResult r = simulate(p, State{x[j0], p.V, phase[j0]}, o);
  if (r.points.size() < n + 1) {
    *why = "the simulator recorded " + std::to_string(r.points.size()) + " switching points for " + std::to_string(n) +
           " maps (" + r.message + ")";
    return false;
  }
  const double tol = tolerance_of(p);
  const double scale = 1.0 + std::abs(x[j0]);
  for (std::size_t k = 0; k <= n; ++k) {
    const SwitchingPoint& s = r.points[k];
    const std::size_t j = (j0 + k) % n;
    const double want_phase = phase[j] + kTwoPi * periods * static_cast<double>((j0 + k) / n);
    const bool same = s.map == maps[j] && std::abs(s.x - x[j]) <= tol * scale &&
                      std::abs(s.phase - want_phase) <= tol * (1.0 + std::abs(want_phase));
    if (!same) {
      std::ostringstream m;
      m.precision(12);
      m << "switching point " << k << " from " << j0 << ": simulator map " << s.map << " x " << s.x << " phase " << s.phase
        << ", claimed map " << maps[j] << " x " << x[j] << " phase " << want_phase;
      *why = m.str();
      return false;
    }
  }
  return true;
}

bool orbit_is_followed(const Orbit& o, std::string* why) {
  std::vector<int> maps;
  std::vector<double> x, phase;
  for (const OrbitPoint& q : o.points) maps.push_back(q.map), x.push_back(q.x), phase.push_back(q.phase);
  return simulator_follows(o.params, maps, x, phase, o.structure.periods(), why);
}

// A stable orbit attracts a start displaced from its first switching point (along y = V, in x and
// in phase): the simulator settles on the same structure.
bool attracts(const Orbit& o, std::string* why) {
  const double dx = 1e-4 * (1.0 + std::abs(o.points[0].x));
  SimulateOptions so;
  so.periods = 600.0;
  so.stop_when_settled = true;
  const SimulationResult r = simulate(o.params, State{o.points[0].x + dx, o.params.V, o.points[0].phase + 1e-4}, so);
  if (r.steady.kind == SteadyKind::periodic && Structure::from_maps(r.steady.maps, r.steady.periods) == o.structure)
    return true;
  *why = "a start displaced by " + std::to_string(dx) + " settles on " +
         (r.steady.kind == SteadyKind::periodic ? Structure::from_maps(r.steady.maps, r.steady.periods).str() : r.steady.reason);
  return false;
}

// The steady state the simulator reaches from rest on the belt, as a structure, if periodic and
// not degenerate.
std::optional<Structure> simulated_structure(const Parameters& p) {
  SimulateOptions so;
  so.periods = 400.0;
  so.stop_when_settled = true;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, so);
  if (r.steady.kind != SteadyKind::periodic || r.steady.degenerate || r.steady.maps.size() > 12) return std::nullopt;
  return Structure::from_maps(r.steady.maps, r.steady.periods);
}

// Whether point i of b is an end of the branch located at a structural event.
bool located_end(const Branch& b, std::size_t i) {
  const bool first = i == 0, last = i + 1 == b.points.size();
  for (Direction d : {Direction::down, Direction::up}) {
    const BranchEnd* e = b.end(d);
    if (!e || e->cause != BranchEndCause::event || e->event.kind == EventKind::range_end) continue;
    if ((first && e->event.value == b.points.front().value) || (last && e->event.value == b.points.back().value)) return true;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(solved_orbits_are_what_the_simulator_follows) {
  std::mt19937 g(20261224);
  int checked = 0, stable_checked = 0;
  for (int i = 0; i < 25; ++i) {
    const int model = i % 5;
    const Parameters p = random_scene(g, model);
    const std::optional<Structure> s = simulated_structure(p);
    if (!s) continue;
    const Orbit o = solve(*s, p);
    BOOST_TEST_CONTEXT(scene_text(p, model) << ", structure " << s->str() << " N = " << s->periods()) {
      // The simulator settled on this structure: solve must find it (seeded by that very motion).
      BOOST_TEST(o.ok(), o.reason);
      if (!o.ok()) continue;
      std::string why;
      BOOST_TEST(orbit_is_followed(o, &why), why);
      ++checked;
      if (o.stability.stable) {
        BOOST_TEST(attracts(o, &why), why);
        ++stable_checked;
      }
    }
  }
  BOOST_TEST_MESSAGE(checked << " solved orbits re-followed, " << stable_checked << " stable ones perturbed");
  BOOST_TEST(checked >= 12);  // the draw must exercise the claims, not skip them
}

BOOST_AUTO_TEST_CASE(branch_points_are_what_the_simulator_follows) {
  std::mt19937 g(424242);
  int points = 0, branches = 0;
  for (int i = 0; i < 10 && branches < 5; ++i) {
    const int model = i % 5;
    const Parameters p = random_scene(g, model);
    const std::optional<Structure> s = simulated_structure(p);
    if (!s) continue;
    ContinuationOptions co;
    co.max_steps = 12;
    const Branch b = continue_branch(*s, p, co);
    if (!b.ok()) continue;
    ++branches;
    BOOST_TEST_CONTEXT(scene_text(p, model) << ", branch of " << s->str()) {
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        // An end located at a structural event is on the boundary between two structures, where
        // either choice of the force criteria is right: the points inside are checked.
        if (located_end(b, i)) continue;
        const BranchPoint& bp = b.points[i];
        Parameters q = p;
        q.set(b.param, bp.value);
        std::vector<int> maps;
        std::vector<double> x, phase;
        for (std::size_t k = 0; k < b.structure.size(); ++k)
          maps.push_back(b.structure.map(k)), x.push_back(bp.unknowns[2 * k]), phase.push_back(bp.unknowns[2 * k + 1]);
        std::string why;
        BOOST_TEST(simulator_follows(q, maps, x, phase, b.structure.periods(), &why), "at omega = " << bp.value << ": " << why);
        ++points;
      }
    }
  }
  BOOST_TEST_MESSAGE(points << " branch points of " << branches << " branches re-followed");
  BOOST_TEST(branches >= 3);
}
