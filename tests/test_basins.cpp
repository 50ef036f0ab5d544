// Basins of attraction (solvers/stickslip/basins.hpp) on a coexistence scene: the paper's scene
// with static friction 40 above kinetic 30, A0 = 60, Ω = 1.3, where (02)^2 01 and (20)^2 are both
// stable. Each attractor is checked by an independent route (a long plain simulation from one of
// its starts lands on the solved orbit), the fractions under refinement, and bad input.
#define BOOST_TEST_MODULE basins
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>

#include "stickslip/basins.hpp"
#include "stickslip/error.hpp"
#include "stickslip/structure.hpp"

using namespace stickslip;

namespace {

Parameters coexistence() {
  Parameters p = Parameters::paper();
  p.A0 = 60.0;
  p.omega = 1.3;
  p.domain[0].s = 40.0;
  p.domain[1].s = -40.0;
  return p;
}

BasinsOptions grid(int n) {
  BasinsOptions o;
  o.x = {InitialCoordinate::x0, -8.0, 8.0, n};
  o.y = {InitialCoordinate::y0, -8.0, 8.0, n};
  o.base = State{0.0, 1.0, 0.0};
  o.threads = 2;
  return o;
}

// Share of the cells with a 4-neighbour of another label: the cells a basin boundary crosses.
double boundary_share(const BasinMap& m) {
  int b = 0;
  for (int j = 0; j < m.y.cells; ++j)
    for (int i = 0; i < m.x.cells; ++i) {
      const int l = m.label(i, j);
      const bool edge = (i > 0 && m.label(i - 1, j) != l) || (i + 1 < m.x.cells && m.label(i + 1, j) != l) ||
                        (j > 0 && m.label(i, j - 1) != l) || (j + 1 < m.y.cells && m.label(i, j + 1) != l);
      b += edge;
    }
  return double(b) / m.labels.size();
}

double fraction_of(const BasinMap& m, const std::string& structure) {
  for (const Attractor& a : m.attractors)
    if (a.structure == structure) return a.fraction;
  return 0.0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(two_coexisting_attractors_each_confirmed_and_reached_by_a_long_simulation) {
  const Parameters p = coexistence();
  const BasinMap m = basins(p, grid(12));
  BOOST_REQUIRE_EQUAL(m.attractors.size(), 2u);
  BOOST_TEST(m.unsettled == 0);
  for (std::size_t k = 0; k < m.attractors.size(); ++k) {
    const Attractor& a = m.attractors[k];
    BOOST_TEST_MESSAGE(a.name << ": " << a.count << " starts, " << a.confirmation);
    BOOST_TEST(a.confirmed);
    BOOST_TEST(a.orbit.ok());
    BOOST_TEST(a.orbit.stability.stable);
    BOOST_TEST(a.count > 0);
    // One of its starts, simulated 2000 periods without stopping, ends on the solved orbit.
    int start = -1;
    for (std::size_t c = 0; c < m.labels.size() && start < 0; ++c)
      if (m.labels[c] == int(k)) start = int(c);
    BOOST_REQUIRE(start >= 0);
    SimulateOptions so;
    so.periods = 2000;
    const SimulationResult r = simulate(p, State{m.x.value(start % m.x.cells), m.y.value(start / m.x.cells), 0.0}, so);
    BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
    BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == a.structure);
    const SwitchingPoint& q = r.points.back();
    double nearest = INFINITY;
    for (const OrbitPoint& o : a.orbit.points)
      if (o.map == q.map)
        nearest = std::min(nearest, std::hypot(o.x - q.x, std::remainder(o.phase - q.phase, 2 * std::numbers::pi)));
    BOOST_TEST(nearest < 1e-6);
  }
  BOOST_TEST(m.attractors[0].structure != m.attractors[1].structure);
}

// With a grid three times finer the coarse cells' centres are fine cells' centres, so their labels
// must agree; and a fraction can only move by the cells a basin boundary crosses (an interior
// cell's nine fine cells keep its label), so the fractions agree within the coarse grid's
// boundary share (35 % here: the boundary is ragged; at 48x48 against 96x96 they agree to 1 %).
BOOST_AUTO_TEST_CASE(fractions_stable_under_refinement) {
  const Parameters p = coexistence();
  const BasinMap coarse = basins(p, grid(12)), fine = basins(p, grid(36));
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) BOOST_TEST(coarse.label(i, j) == fine.label(3 * i + 1, 3 * j + 1));
  const double tol = boundary_share(coarse);
  BOOST_TEST_MESSAGE("boundary share " << tol);
  BOOST_TEST(tol < 0.5);
  for (const Attractor& a : coarse.attractors) BOOST_TEST(std::abs(a.fraction - fraction_of(fine, a.structure)) <= tol);
  double sum = fine.unsettled_fraction;
  for (const Attractor& a : fine.attractors) sum += a.fraction;
  BOOST_TEST(std::abs(sum - 1.0) < 1e-12);
}

// Capture labels every start as its own run to settling (capture = 0, the independent route) does,
// in far fewer periods: most starts are stopped as soon as they follow a seed attractor's orbit.
BOOST_AUTO_TEST_CASE(captured_starts_get_the_labels_of_runs_to_their_own_settling) {
  BasinsOptions o = grid(24);
  const BasinMap fast = basins(coexistence(), o);
  o.capture = 0.0;
  const BasinMap full = basins(coexistence(), o);
  BOOST_TEST_MESSAGE("periods: " << fast.simulated_periods << " captured, " << full.simulated_periods << " each run to settling");
  BOOST_TEST(fast.labels == full.labels);
  BOOST_TEST(full.captured == 0);
  BOOST_TEST(fast.captured > 24 * 24 / 2);
  BOOST_TEST(full.simulated_periods > 0.0);
  BOOST_TEST(fast.simulated_periods < 0.5 * full.simulated_periods);
  BOOST_REQUIRE_EQUAL(fast.attractors.size(), full.attractors.size());
  for (std::size_t k = 0; k < fast.attractors.size(); ++k) {
    BOOST_TEST(fast.attractors[k].confirmed);
    BOOST_TEST(fast.attractors[k].structure == full.attractors[k].structure);
    BOOST_TEST(fast.attractors[k].count == full.attractors[k].count);
  }
}

// Issue 23's check, a basin map's fractions stable under refinement to ±1 % (of all starts):
// 50x50 against 150x150, whose centres 3i + 1 are the coarse grid's, so their labels agree too.
// Not every pair of grids that coarse meets it: 50x50 and 100x100 differ by 1.2 %, 100x100 and
// 200x200 by 0.3 % (docs/guide.md's basins section).
BOOST_AUTO_TEST_CASE(fractions_agree_to_one_percent_from_50x50_to_150x150, *boost::unit_test::label("slow")) {
  const Parameters p = coexistence();
  const BasinMap coarse = basins(p, grid(50)), fine = basins(p, grid(150));
  int agree = 0;
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 50; ++i) agree += coarse.label(i, j) == fine.label(3 * i + 1, 3 * j + 1);
  BOOST_TEST(agree == 50 * 50);
  BOOST_TEST(coarse.unsettled == 0);
  BOOST_TEST(fine.unsettled == 0);
  BOOST_REQUIRE_EQUAL(coarse.attractors.size(), fine.attractors.size());
  for (const Attractor& a : coarse.attractors) {
    BOOST_TEST_MESSAGE(a.name << ": " << 100 * a.fraction << " % against " << 100 * fraction_of(fine, a.structure) << " %");
    BOOST_TEST(std::abs(a.fraction - fraction_of(fine, a.structure)) <= 0.01);
  }
}

BOOST_AUTO_TEST_CASE(the_map_is_the_same_on_any_number_of_threads) {
  BasinsOptions o = grid(8);
  const BasinMap two = basins(coexistence(), o);
  o.threads = 1;
  const BasinMap one = basins(coexistence(), o);
  BOOST_TEST(one.labels == two.labels);
}

BOOST_AUTO_TEST_CASE(bad_grids_and_coordinates_are_input_errors) {
  const Parameters p = coexistence();
  BasinsOptions o = grid(4);
  o.x.cells = 0;
  BOOST_CHECK_THROW(basins(p, o), InputError);
  o = grid(4);
  o.y.from = 3.0;
  o.y.to = -3.0;
  BOOST_CHECK_THROW(basins(p, o), InputError);
  o = grid(4);
  o.y.coordinate = InitialCoordinate::x0;
  BOOST_CHECK_THROW(basins(p, o), InputError);
  BOOST_CHECK_THROW(parse_initial_coordinate("v0"), InputError);
  Parameters unforced = p;
  unforced.A0 = 0.0;
  BOOST_CHECK_THROW(basins(unforced, grid(4)), InputError);
}

// A belt too fast for the motion to reach: every start ends on NM, which solve's NM orbit (the
// domain's flow, never the simulator) confirms as stable.
BOOST_AUTO_TEST_CASE(no_contact_attractor_confirmed_by_the_nm_orbit) {
  Parameters p = Parameters::paper();
  p.V = 100.0;
  p.domain[1].d = 1.0;  // damped below the belt's speed: the NM orbit attracts
  BasinsOptions o = grid(3);
  o.x = {InitialCoordinate::x0, -1.0, 1.0, 3};
  o.y = {InitialCoordinate::phase0, 0.0, 1.0, 3};
  o.base = State{0.0, 0.0, 0.0};
  o.periods = 100;
  const BasinMap m = basins(p, o);
  BOOST_REQUIRE_EQUAL(m.attractors.size(), 1u);
  BOOST_TEST(m.attractors[0].name == "NM");
  BOOST_TEST(m.attractors[0].confirmed, m.attractors[0].confirmation);
  BOOST_TEST(m.attractors[0].count == 9);
  p.domain[1].d = 0.0;  // undamped: a family of NM orbits, none attracting, so not confirmed
  const BasinMap u = basins(p, o);
  BOOST_REQUIRE_EQUAL(u.attractors.size(), 1u);
  BOOST_TEST(!u.attractors[0].confirmed);
  BOOST_TEST(u.attractors[0].confirmation.find("neutral") != std::string::npos, u.attractors[0].confirmation);
}
