// The event-driven simulator on the paper's Table 2: from each printed initial condition it
// settles on a structure, compared with the paper's label up to rotation, and its switching
// points close on the printed initial condition to the precision the paper prints. Where the
// exact simulation and the paper disagree, the test asserts the simulation and the evidence.
#define BOOST_TEST_MODULE simulator
#include <Eigen/Dense>
#include <boost/test/unit_test.hpp>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "flow50.hpp"
#include "reference_tables.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/equation_system.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/error.hpp"
#include "stickslip/section.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/structure.hpp"

using namespace stickslip;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

namespace {

SimulationResult run(const Parameters& p, double x, double phase, double periods = 400) {
  SimulateOptions o;
  o.periods = periods;
  return simulate(p, State{x, p.V, phase}, o);
}

double phase_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTwoPi);
  return std::min(d, kTwoPi - d);
}

// The steady-state switching point nearest the paper's initial condition.
const SwitchingPoint& nearest(const SteadyState& s, double x, double phase) {
  const SwitchingPoint* best = &s.points.front();
  for (const SwitchingPoint& q : s.points)
    if (std::abs(q.x - x) + phase_distance(q.phase, phase) < std::abs(best->x - x) + phase_distance(best->phase, phase))
      best = &q;
  return *best;
}

}  // namespace

BOOST_AUTO_TEST_CASE(table2_structures) {
  // Our exact simulation agrees with the paper's label (up to rotation) on every row but two:
  //  18d  the paper prints the grazing structure 22010 at Ω = 1.16; the orbit there already has
  //       the new stick, of phase length 0.0155 (the arrival at x = -0.934 has F1 = -60.5 < 0 <
  //       F2 = 1.48: Eq. 38 says stick), so it is (02)^2 01 just past the grazing. At Ω = 1.15,
  //       the caption's value, it is 0201 just before the grazing (checked below).
  //  21   the paper prints 2101; the P1 flight arrives at x = 0.87425 with F1 = -7.98 < 0 < F2 =
  //       +0.0224, so by Eq. 38 the mass sticks, for a phase length 0.0019, before leaving into
  //       Ω2: the orbit is 2(01)^2. The paper's crossing is a stick it did not resolve.
  const std::map<std::string, std::string> ours_differs = {{"18d", "(02)^2 01"}, {"21", "2(01)^2"}};
  for (const auto& row : reference::table2()) {
    const SimulationResult r = run(row.params, row.x, row.phase);
    BOOST_REQUIRE_MESSAGE(r.steady.kind == SteadyKind::periodic, row.figure << ": " << r.steady.reason);
    const Structure seen = Structure::from_maps(r.steady.maps, r.steady.periods);
    BOOST_TEST_MESSAGE(row.figure << ": simulated " << seen.describe() << ", paper " << row.structure);
    if (auto d = ours_differs.find(row.figure); d != ours_differs.end()) {
      BOOST_TEST(seen.str() == d->second, row.figure);
      BOOST_TEST(!(seen == Structure::parse(row.structure)), row.figure);
    } else {
      BOOST_TEST((seen == Structure::parse(row.structure)), row.figure << ": simulated " << seen.str());
      if (!row.alt_structure.empty() && !Structure::parse(row.alt_structure).is_grazing())
        BOOST_TEST((seen == Structure::parse(row.alt_structure)), row.figure);
    }
    BOOST_TEST(seen.periods() == 1, row.figure);
    BOOST_TEST(r.steady.closure <= 1e-9, row.figure);
  }
}

BOOST_AUTO_TEST_CASE(table2_row21_is_a_stick_the_paper_missed) {
  const auto rows = reference::table2();
  const auto row = *std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.figure == "21"; });
  const SimulationResult r = run(row.params, row.x, row.phase);
  // The short stick: a P0 whose start has F1 < 0 < F2 with F2 small, lasting < 0.01 in phase.
  bool found = false;
  for (const SwitchingPoint& q : r.steady.points) {
    if (q.map != 0 || q.duration > 0.01) continue;
    found = true;
    BOOST_TEST(q.F1 < -7.0);
    BOOST_TEST(q.F2 > 0.02);
    BOOST_TEST(q.F2 < 0.03);
    BOOST_TEST((classify_boundary_point(row.params, q.x, q.phase, Approach::from_domain_1).kind == BoundaryKind::stick));
  }
  BOOST_TEST(found);
}

BOOST_AUTO_TEST_CASE(table2_row18d_belongs_to_the_caption_frequency) {
  // At the caption's Ω = 1.15 the orbit is 0201 and its stick starts at the printed x.
  const auto rows = reference::table2();
  auto row = *std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.figure == "18d"; });
  row.params.omega = 1.15;
  const SimulationResult r = run(row.params, row.x, row.phase);
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  BOOST_TEST(Structure::from_maps(r.steady.maps).str() == "0201");
  const SwitchingPoint& q = nearest(r.steady, row.x, row.phase);
  BOOST_TEST(q.map == 0);
  BOOST_TEST(std::abs(q.x - row.x) <= reference::printed_precision(row.x_text));
  // The printed phase 3.812031430 is not on this orbit: the stick at that x starts at 3.24729.
  BOOST_TEST(phase_distance(q.phase, 3.2472860329) < 1e-8);
  BOOST_TEST(phase_distance(q.phase, row.phase) > 0.5);
}

BOOST_AUTO_TEST_CASE(table2_initial_conditions_close) {
  // Each printed initial condition is a switching point of the simulated orbit, to one unit of
  // the last printed digit (the paper rounds its own, less converged, values), except where listed with the gap and its reason:
  //  17a  the paper's point (0.7151659580, 0.5549996200) is not a fixed point: one period from it
  //       moves x by 1.5e-6 (checked below, and by an independent long-double integration);
  //       the simulated orbit passes (0.7151834109, 0.5550324345), 1.7e-5 / 3.3e-5 away.
  //  18d  the point is on the orbit at Ω = 1.15, not 1.16 (see above).
  //  19   phase 3.776978988 vs ours 3.7769789895 (1.5e-9, three units of the last digit).
  //  20   the table's x = -0.8285986540 vs ours -0.8285985641: the caption's -0.8285985640 is
  //       right (ERRATA.md).
  //  21   phase 3.055083416 vs ours 3.0550834142 (1.8e-9).
  const std::map<std::string, std::pair<double, double>> gaps = {{"17a", {2e-5, 4e-5}},
                                                                 {"19", {1e-9, 2e-9}},
                                                                 {"20", {1e-7, 1e-7}},
                                                                 {"21", {1e-9, 2e-9}}};
  for (const auto& row : reference::table2()) {
    if (row.figure == "18d") continue;
    const SimulationResult r = run(row.params, row.x, row.phase);
    BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
    const SwitchingPoint& q = nearest(r.steady, row.x, row.phase);
    double tx = 2 * reference::printed_precision(row.x_text), tp = 2 * reference::printed_precision(row.phase_text);
    if (auto g = gaps.find(row.figure); g != gaps.end()) {
      BOOST_TEST((std::abs(q.x - row.x) > tx || phase_distance(q.phase, row.phase) > tp), row.figure << ": gap no longer needed");
      tx = g->second.first;
      tp = g->second.second;
    }
    BOOST_TEST(std::abs(q.x - row.x) <= tx, row.figure << ": x " << q.x << " vs " << row.x_text);
    BOOST_TEST(phase_distance(q.phase, row.phase) <= tp, row.figure << ": phase " << std::fmod(q.phase, kTwoPi) << " vs " << row.phase_text);
  }
}

namespace {
// One period of P201 at Ω = 70 by an independent route: long-double matrix exponentials for the
// flights, first returns and the stick's end by bisection on a fine grid.
struct Independent {
  long double A0 = 90, W = 70, V = 1;
  void flow(long double d, long double b, long double x0, long double y0, long double ph0, long double tau,
            long double& x, long double& y) const {
    using M5 = Eigen::Matrix<long double, 5, 5>;
    using V5 = Eigen::Matrix<long double, 5, 1>;
    M5 M = M5::Zero();
    M(0, 1) = 1;
    M(1, 0) = -30;
    M(1, 1) = -2 * d;
    M(1, 2) = A0;
    M(1, 4) = -b;
    M(2, 3) = -W;
    M(3, 2) = W;
    V5 z;
    z << x0, y0, std::cos(ph0), std::sin(ph0), 1;
    z = (M * tau).exp() * z;
    x = z(0);
    y = z(1);
  }
  template <class G>
  long double first_zero(G&& g, long double T, int n) const {
    long double tl = T * 1e-6L / n;
    for (int k = 1; k <= n; ++k) {
      long double tr = T * k / n;
      if (g(tr) <= 0) {
        for (int it = 0; it < 90; ++it) {
          const long double m = (tl + tr) / 2;
          (g(m) > 0 ? tl : tr) = m;
        }
        return tr;
      }
      tl = tr;
    }
    return -1;
  }
  // P1, P0 (ending towards Ω2), P2 from (x, φ); returns the end point.
  std::pair<long double, long double> period(long double x, long double ph) const {
    const long double T = 4 * std::numbers::pi_v<long double> / W;
    long double xx, yy;
    const long double t1 = first_zero([&](long double t) { flow(1, 30, x, V, ph, t, xx, yy); return yy - V; }, T, 4000);
    flow(1, 30, x, V, ph, t1, xx, yy);
    const long double x1 = xx, p1 = ph + W * t1;
    const long double t2 = first_zero([&](long double t) { return A0 * std::cos(p1 + W * t) + 30 - 30 * (x1 + V * t); }, T, 40000);
    const long double x2 = x1 + V * t2, p2 = p1 + W * t2;
    const long double t3 = first_zero([&](long double t) { flow(0, -30, x2, V, p2, t, xx, yy); return V - yy; }, T, 4000);
    flow(0, -30, x2, V, p2, t3, xx, yy);
    return {xx, p2 + W * t3 - 2 * std::numbers::pi_v<long double>};
  }
};
}  // namespace

BOOST_AUTO_TEST_CASE(table2_row17a_the_paper_point_is_not_periodic) {
  const auto rows = reference::table2();
  const auto row = *std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.figure == "17a"; });
  const SimulationResult r = run(row.params, row.x, row.phase);
  const SwitchingPoint& q = nearest(r.steady, row.x, row.phase);
  const Independent ind;
  const auto [xo, po] = ind.period(q.x, std::fmod(q.phase, kTwoPi));
  BOOST_TEST(std::abs(xo - q.x) < 1e-9);  // the simulated orbit closes by the independent route
  BOOST_TEST(std::abs(po - std::fmod(q.phase, kTwoPi)) < 1e-9);
  const auto [xp, pp] = ind.period(row.x, row.phase);
  BOOST_TEST(std::abs(xp - row.x) > 1e-6);  // the paper's point does not
  BOOST_TEST(std::abs(pp - row.phase) > 1e-6);
}

BOOST_AUTO_TEST_CASE(steady_states_that_are_not_periodic) {
  Parameters p = Parameters::paper();
  // Above Ω = 90.33 the forced response stays below the belt speed (the paper's NM): started on
  // Ω2's forced response x = 1 + A0 cos φ/(c2 - Ω²), y = 0, the undamped domain keeps it there.
  p.omega = 150.0;
  SimulationResult r = simulate(p, State{1.0 + p.A0 / (30.0 - 150.0 * 150.0), 0.0, 0.0}, SimulateOptions{});
  BOOST_TEST((r.steady.kind == SteadyKind::no_contact), r.steady.reason);
  BOOST_TEST(r.points.empty());
  // Resting on the belt for good: V = 0 (belt at rest), weak forcing, stick from the start.
  p = Parameters::paper();
  p.V = 0.0;
  p.A0 = 1.0;
  r = simulate(p, State{0.0, 0.0, 0.0}, SimulateOptions{});
  BOOST_TEST((r.steady.kind == SteadyKind::stuck), r.steady.reason);
  // Too short to settle.
  p = Parameters::paper();
  SimulateOptions shortrun;
  shortrun.periods = 2.0;
  r = simulate(p, State{0.0, 5.0, 0.0}, shortrun);
  BOOST_TEST((r.steady.kind == SteadyKind::unsettled));
  BOOST_TEST(!r.steady.reason.empty());
}

BOOST_AUTO_TEST_CASE(flip_transients_are_not_period_doubled_orbits) {
  // (20)^2 at A0 = 42.9541, Ω = 0.778418 has a multiplier near -1: the transient alternates, so
  // every second return closes to 1e-9 before every return does. Stopping at the first closure
  // reported (20)^4, N = 2; the orbit is (20)^2, N = 1 (a 3000-period run without stopping agrees).
  Parameters p = Parameters::paper();
  p.A0 = 42.9541;
  p.omega = 0.778418;
  SimulateOptions early;
  early.periods = 1000;
  early.stop_when_settled = true;
  SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, early);
  BOOST_TEST((r.steady.kind == SteadyKind::periodic), r.steady.reason);
  BOOST_TEST(r.steady.maps.size() == 4u);
  BOOST_TEST(r.steady.periods == 1);
  SimulateOptions full;
  full.periods = 3000;
  const SimulationResult rf = simulate(p, State{0.0, p.V, 0.0}, full);
  BOOST_TEST((Structure::from_maps(rf.steady.maps, rf.steady.periods) == Structure::from_maps(r.steady.maps, r.steady.periods)));
  auto lowest_x = [](const SteadyState& s) {
    double m = INFINITY;
    for (const SwitchingPoint& q : s.points) m = std::min(m, q.x);
    return m;
  };
  BOOST_TEST(std::abs(lowest_x(rf.steady) - lowest_x(r.steady)) < 1e-7);
  // A genuine doubled orbit, past the period doubling of 201 at d2 = -1.3878, is still found
  // when stopping early: its shorter repeat does not shrink.
  p = Parameters::paper();
  p.domain[1].d = -1.41;
  p.omega = 3.0;
  r = simulate(p, State{0.0, p.V, 0.0}, early);
  BOOST_TEST((r.steady.kind == SteadyKind::periodic), r.steady.reason);
  BOOST_TEST(r.steady.maps.size() == 6u);
  BOOST_TEST(r.steady.periods == 2);
}

BOOST_AUTO_TEST_CASE(bad_input_is_refused) {
  Parameters p = Parameters::paper();
  p.omega = 0.0;
  BOOST_CHECK_THROW(simulate(p, State{}, {}), InputError);
  p = Parameters::paper();
  p.set(Param::b, -2.0);  // F2 - F1 = -4 + 2 < 0: the boundary repels
  BOOST_CHECK_THROW(simulate(p, State{}, {}), InputError);
  p = Parameters::paper();
  BOOST_CHECK_THROW(simulate(p, State{NAN, 1.0, 0.0}, {}), InputError);
  SimulateOptions o;
  o.periods = -1;
  BOOST_CHECK_THROW(simulate(p, State{}, o), InputError);
}

// ---- Regression cases from the physics review ----

BOOST_AUTO_TEST_CASE(a_micro_flight_after_a_stick_does_not_stop_the_simulation) {
  // The stick from (1.7149, V) at φ = -0.7133 ends where F1 rises through 0 at a rate of only
  // 7e-7: the flight into Ω1 returns after 2.7e-9 s, arriving with F1 ~ -1e-15, below rounding,
  // and the stick resumes, F1 now falling at twice that rate. The flight used to come back with
  // duration 0 (chattering), then the resumed stick ended at once on the noise of F1 and the next
  // flight could not start. The micro-flight's duration is checked against the 50-digit flow from
  // the exact stick end, and the settled orbit against the solver's orbit of its structure.
  Parameters p = Parameters::paper();
  p.omega = 3.012011176153742;
  const SimulationResult r = simulate(p, State{1.714905617975463, p.V, -0.7132974167169736}, SimulateOptions{});
  BOOST_REQUIRE_MESSAGE(r.steady.kind == SteadyKind::periodic, r.message << "; " << r.steady.reason);
  BOOST_REQUIRE(r.points.size() > 3);
  BOOST_TEST(r.points[0].map == 0);
  BOOST_TEST(r.points[1].map == 1);
  BOOST_TEST(r.points[2].map == 0);
  const SwitchingPoint& fly = r.points[1];
  const LinearOscillator<double> o = p.oscillator(1);
  const double G2 = -o.A0 * o.omega * std::sin(fly.phase) - o.c * p.V;  // dF1/dt at the stick's end
  const double G3 = -o.A0 * o.omega * o.omega * std::cos(fly.phase) - 2.0 * o.d * G2;
  BOOST_REQUIRE(G2 > 0.0);
  const auto ref = ref50::tangent_return50(p, 1, fly.phase, -3.0 * G2 / G3);
  BOOST_REQUIRE(ref.has_value());
  const double tau = fly.duration / p.omega;
  BOOST_TEST(ref50::rel50(tau, *ref) <= 1e-12 + 1e-15 * o.c * p.V / G2,
             "micro-flight " << tau << " s vs " << static_cast<double>(*ref));
  // The resumed stick lasts: F1 falls away from 0 (Eq. 38 with the rate deciding, Eq. 39).
  BOOST_TEST(r.points[2].duration > 0.1);
  // The steady state is the solver's orbit of the same structure (an independent route).
  const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
  const Orbit orb = solve(s, p);
  BOOST_REQUIRE_MESSAGE(orb.ok(), s.str() << ": " << orb.reason);
  for (const SwitchingPoint& q : r.steady.points) {
    double best = INFINITY;
    for (const OrbitPoint& b : orb.points)
      if (b.map == q.map) best = std::min(best, std::abs(b.x - q.x) + phase_distance(b.phase, q.phase));
    BOOST_TEST(best < 1e-9, "map " << q.map << " at x = " << q.x);
  }
}

namespace {
// max(y - V) over a flight in Ω2 (the undamped domain) from (x0, V) at φ0, sampled `per_period`
// times a period for `periods` periods by a long-double step matrix exponential: an independent
// check that the flight stays below the belt.
long double highest_velocity_above_belt(const Parameters& p, double x0, double phase0, double periods, int per_period) {
  using M5 = Eigen::Matrix<long double, 5, 5>;
  using V5 = Eigen::Matrix<long double, 5, 1>;
  const DomainCoefficients& k = p.coefficients(2);
  const long double W = p.omega, h = 2.0L * std::numbers::pi_v<long double> / (W * per_period);
  M5 M = M5::Zero();
  M(0, 1) = 1;
  M(1, 0) = -k.c;
  M(1, 1) = -2.0L * k.d;
  M(1, 2) = p.A0;
  M(1, 4) = -k.b;
  M(2, 3) = -W;
  M(3, 2) = W;
  const M5 E = (M * h).exp();
  V5 z;
  z << x0, p.V, std::cos(static_cast<long double>(phase0)), std::sin(static_cast<long double>(phase0)), 1;
  long double highest = -INFINITY;
  const long n = std::lround(periods * per_period);
  for (long i = 1; i <= n; ++i) {
    z = E * z;
    highest = std::max(highest, z(1) - static_cast<long double>(p.V));
  }
  return highest;
}
}  // namespace

BOOST_AUTO_TEST_CASE(a_last_flight_that_never_returns_is_no_contact) {
  // Past Ω = 90.3321 (where P20's stick vanishes, test_atlas) the paper's NM: the last flight in
  // Ω2 never comes back to y = V. Its time used to count as contact ("not settled"). The flight's
  // staying below the belt is confirmed independently by a sampled long-double flow.
  for (double omega : {90.333, 95.0}) {
    Parameters p = Parameters::paper();
    p.omega = omega;
    const SimulationResult r = run(p, 0.0, 0.0);
    BOOST_TEST((r.steady.kind == SteadyKind::no_contact), "omega " << omega << ": " << r.steady.reason);
    BOOST_REQUIRE(!r.points.empty());
    const SwitchingPoint& last = r.points.back();
    BOOST_TEST(last.map == 2);
    const double left = (r.final_state.phase - last.phase) / kTwoPi;
    BOOST_TEST(left > 100.0, "omega " << omega << ": the last flight lasts " << left << " periods");
    BOOST_TEST(highest_velocity_above_belt(p, last.x, last.phase, left, 400) < 0.0L);
  }
  // Just below, the orbit is still 20 with its short stick.
  Parameters p = Parameters::paper();
  p.omega = 90.3;
  const SimulationResult r = run(p, 0.0, 0.0);
  BOOST_TEST((r.steady.kind == SteadyKind::periodic), r.steady.reason);
  BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == "20");
}

// A longer repeat that settles after a shorter one that closed more tightly but was still
// converging: the steady state is the settled word, described by its own switching points. (The
// detector once kept the shorter word's points and wrote the longer word's durations past their
// end: a heap overflow, found on a scene with falling friction, d2 = -0.3. And it accepted the
// longer word because its look back for a converging shorter one fell on the run's first maps,
// which do not repeat yet.)
BOOST_AUTO_TEST_CASE(a_settled_repeat_is_reported_with_its_own_points) {
  Parameters p = Parameters::paper();
  p.A0 = 20.0;
  p.omega = 3.7828555035154814;
  p.set(Param::b, 20.0);
  p.set(Param::d2, -0.3);
  SimulateOptions o;
  o.periods = 400;
  o.stop_when_settled = true;
  const SimulationResult r = simulate(p, State{-0.47993482686568673, p.V, 4.5188602642427496}, o);
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  const std::size_t n = r.steady.maps.size();
  BOOST_REQUIRE(r.steady.points.size() == n);
  BOOST_TEST_MESSAGE("settled on " << Structure::from_maps(r.steady.maps, r.steady.periods).describe() << ", closure " << r.steady.closure);
  BOOST_TEST(r.steady.closure <= o.tolerance);
  // Every fourth return of the slow focus closes first: (20)^4 passed the closure test while 20
  // was still converging. The whole 400 periods settle on 20 (closure 1.9e-13).
  BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).describe() == "20, N = 1");
  // The points are the last n switching points of the run, in order, with their maps.
  const std::size_t J = r.points.size();
  for (std::size_t k = 0; k < n; ++k) {
    BOOST_TEST(r.steady.points[k].map == r.steady.maps[k]);
    BOOST_TEST(r.steady.points[k].x == r.points[J - n + k].x);
    BOOST_TEST(r.steady.points[k].duration > 0.0);
  }
}

// ---- How a run ends, and what it may claim (issue 12, items 3, 6, 8, 15, 16; issue 13) ----

BOOST_AUTO_TEST_CASE(a_map_limit_is_not_chattering) {
  // 21 at Ω = 4 applies two maps a period: a limit of 1001 maps stops a 1000-period run at about
  // 500 periods. It used to end "not settled ... (chattering)" and say nothing of where it stopped.
  const Parameters p = Parameters::paper();
  SimulateOptions o;
  o.periods = 1000;
  o.max_switches = 1001;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  BOOST_TEST((r.stop == SimulationStop::map_limit));
  BOOST_TEST(r.message.find("limit of 1001 maps") != std::string::npos, r.message);
  BOOST_TEST(r.points.size() == 1001u);
  BOOST_TEST(r.simulated_periods > 450.0);
  BOOST_TEST(r.simulated_periods < 550.0);
  // What it found is what a full run of the length it reached finds.
  BOOST_REQUIRE_MESSAGE(r.steady.kind == SteadyKind::periodic, r.steady.reason);
  SimulateOptions full;
  full.periods = r.simulated_periods;
  const SimulationResult f = simulate(p, State{0.0, p.V, 0.0}, full);
  BOOST_TEST((f.stop == SimulationStop::end_of_time));
  BOOST_TEST(f.simulated_periods == r.simulated_periods);
  BOOST_REQUIRE(f.steady.kind == SteadyKind::periodic);
  BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == "21");
  for (std::size_t k = 0; k < r.steady.points.size(); ++k)
    BOOST_TEST(std::abs(r.steady.points[k].x - f.steady.points[k].x) < 1e-9);
}

BOOST_AUTO_TEST_CASE(no_motion_is_claimed_only_after_a_quiet_horizon) {
  // On the default scene (21 at Ω = 4, a contact every period) runs shorter than the horizon NM
  // needs end unsettled; they used to report NM, the motion being off y = V for the last quarter.
  const Parameters p = Parameters::paper();
  for (double periods : {1e-9, 0.3}) {
    SimulateOptions o;
    o.periods = periods;
    const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
    BOOST_TEST((r.steady.kind == SteadyKind::unsettled), periods << " periods: " << r.steady.reason);
    BOOST_TEST(r.steady.reason.find("that NM needs") != std::string::npos, r.steady.reason);
    BOOST_TEST(std::abs(r.simulated_periods - periods) <= 1e-12 * periods);
  }
  // 400 periods at Ω = 4 are periodic; at Ω = 91, past the paper's grazing, NM as before.
  BOOST_TEST((simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{}).steady.kind == SteadyKind::periodic));
  Parameters q = p;
  q.omega = 91.0;
  const SimulationResult nm = simulate(q, State{0.0, q.V, 0.0}, SimulateOptions{});
  BOOST_TEST((nm.steady.kind == SteadyKind::no_contact), nm.steady.reason);
}

BOOST_AUTO_TEST_CASE(every_run_says_why_it_ended_and_how_far_it_got) {
  const Parameters p = Parameters::paper();
  const SimulationResult whole = simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{});
  BOOST_TEST((whole.stop == SimulationStop::end_of_time));
  BOOST_TEST(whole.simulated_periods == 400.0);
  SimulateOptions early;
  early.stop_when_settled = true;
  const SimulationResult settled = simulate(p, State{0.0, p.V, 0.0}, early);
  BOOST_TEST((settled.stop == SimulationStop::settled));
  BOOST_TEST(settled.simulated_periods < 400.0);
  BOOST_TEST((settled.steady.kind == SteadyKind::periodic));
  // Stopped by the observer on its third call (calls come at most every 50 ms): a million periods
  // would take seconds; what was simulated is kept and judged.
  SimulateOptions watched;
  watched.periods = 1e6;
  int calls = 0;
  watched.progress = [&](const Progress& pr) {
    BOOST_TEST((pr.fraction >= 0.0 && pr.fraction <= 1.0));
    return ++calls >= 3 ? Control::stop : Control::go;
  };
  const SimulationResult stopped = simulate(p, State{0.0, p.V, 0.0}, watched);
  BOOST_TEST((stopped.stop == SimulationStop::observer));
  BOOST_TEST(calls == 3);
  BOOST_TEST(stopped.simulated_periods > 0.0);
  BOOST_TEST(stopped.simulated_periods < 1e6);
  BOOST_TEST(std::abs(stopped.final_state.phase - kTwoPi * stopped.simulated_periods) < 1e-6 * stopped.final_state.phase);
  BOOST_TEST((stopped.steady.kind == SteadyKind::periodic), stopped.steady.reason);
  // Sticking for good: V = 0, weak forcing.
  Parameters q = p;
  q.V = 0.0;
  q.A0 = 1.0;
  BOOST_TEST((simulate(q, State{0.0, 0.0, 0.0}, SimulateOptions{}).stop == SimulationStop::stuck));
}

// A steady state the caller recognises ends the run at once as settled onto it (basins.hpp's
// capture), and the motion up to there is the plain run's, bit for bit.
BOOST_AUTO_TEST_CASE(a_recognised_steady_state_ends_the_run_without_changing_the_motion) {
  const Parameters p = Parameters::paper();
  const SimulationResult plain = simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{});
  SimulateOptions o;
  o.recognise = [](const std::vector<SwitchingPoint>& points, SteadyState& out) {
    if (points.size() < 10) return false;
    out.kind = SteadyKind::periodic;
    out.reason = "recognised";
    return true;
  };
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  BOOST_TEST((r.stop == SimulationStop::settled));
  BOOST_TEST((r.steady.kind == SteadyKind::periodic));
  BOOST_TEST(r.steady.reason == "recognised");
  BOOST_TEST(r.simulated_periods < 10.0);
  BOOST_REQUIRE_EQUAL(r.points.size(), 10u);
  BOOST_REQUIRE(plain.points.size() > 10u);
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    BOOST_TEST(r.points[k].map == plain.points[k].map);
    BOOST_TEST(r.points[k].x == plain.points[k].x);
    BOOST_TEST(r.points[k].phase == plain.points[k].phase);
    BOOST_TEST(r.points[k].duration == plain.points[k].duration);
  }
}

BOOST_AUTO_TEST_CASE(a_flight_that_does_not_return_is_followed_in_pieces) {
  // A0 = 30, Ω = 0.5: Ω2's forced response x = 1 + A0 cos φ/(c2 - Ω²) has velocity amplitude
  // Ω A0/(c2 - Ω²) = 0.504 < V, so started on it the undamped mass never reaches y = V. The flight
  // of 400 periods is walked in pieces of 16384 steps (about 120 periods here), between which the
  // observer is called; it ends on the forced response, as the closed form says, and its dense
  // output has no repeated rows at the pieces' joints.
  Parameters p = Parameters::paper();
  p.A0 = 30.0;
  p.omega = 0.5;
  const double X = p.A0 / (30.0 - 0.25);
  SimulateOptions o;
  o.samples_per_period = 8;
  const SimulationResult r = simulate(p, State{1.0 + X, 0.0, 0.0}, o);
  BOOST_TEST((r.steady.kind == SteadyKind::no_contact), r.steady.reason);
  BOOST_TEST(r.points.empty());
  const double phase = r.final_state.phase;
  BOOST_TEST(std::abs(phase - kTwoPi * 400.0) < 1e-9);
  BOOST_TEST(std::abs(r.final_state.x - (1.0 + X * std::cos(phase))) < 1e-8);
  BOOST_TEST(std::abs(r.final_state.y + p.omega * X * std::sin(phase)) < 1e-8);
  BOOST_REQUIRE(r.samples.size() > 3000u);
  for (std::size_t k = 1; k < r.samples.size(); ++k) BOOST_TEST(r.samples[k].t > r.samples[k - 1].t);
}

BOOST_AUTO_TEST_CASE(a_degenerate_orbit_is_flagged) {
  // c1 = c2 = 1e6 at Ω = 4: √c2/Ω = 250 free oscillations in a forcing period, so a flight in the
  // undamped Ω2 that grazes y = V comes back to the same state after exactly one period. The
  // steady state is 20 with a stick of zero length (the grazing contact) and P2 of length 2π: an
  // orbit on a bifurcation boundary, which the simulator now says it is.
  Parameters p = Parameters::paper();
  p.domain[0].c = p.domain[1].c = 1e6;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{});
  BOOST_REQUIRE((r.steady.kind == SteadyKind::periodic));
  BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == "20");
  BOOST_TEST(r.steady.degenerate);
  BOOST_TEST(r.steady.degeneracy.find("zero length") != std::string::npos, r.steady.degeneracy);
  for (const SwitchingPoint& q : r.steady.points) {
    if (q.map == 0) BOOST_TEST(q.duration <= 1e-12);
    else BOOST_TEST(std::abs(q.duration - kTwoPi) < 1e-8);
  }
  // The paper's 21 at Ω = 4 is not degenerate.
  BOOST_TEST(!simulate(Parameters::paper(), State{0.0, 1.0, 0.0}, SimulateOptions{}).steady.degenerate);
}

BOOST_AUTO_TEST_CASE(magnitudes_that_overflow_are_refused) {
  // A0 = 1e200 used to end "a degenerate tangency ... could not be decided" after one map (the
  // flows' squares overflow); now it is refused, naming the value. 1e100 still works.
  Parameters p = Parameters::paper();
  p.A0 = 1e200;
  BOOST_CHECK_THROW(simulate(p, State{0.0, p.V, 0.0}, {}), InputError);
  try {
    simulate(p, State{0.0, p.V, 0.0}, {});
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("A0 = 1e+200") != std::string::npos, e.what());
  }
  BOOST_CHECK_THROW(simulate(Parameters::paper(), State{1e308, 1.0, 0.0}, {}), InputError);
  Parameters soft = Parameters::paper();
  soft.domain[0].c = soft.domain[1].c = 1e-150;  // displacements of order A0/c = 1e152
  BOOST_CHECK_THROW(simulate(soft, State{0.0, 1.0, 0.0}, {}), InputError);
  p.A0 = 1e100;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{});
  BOOST_TEST((r.steady.kind == SteadyKind::periodic), r.steady.reason);
  // Runs that would take days are refused too.
  Parameters slow = Parameters::paper();
  slow.omega = 1e-12;
  BOOST_CHECK_THROW(simulate(slow, State{0.0, 1.0, 0.0}, {}), InputError);
}

// Item 3 of issue 26: whole periods from a solved orbit's first switching point end on that
// point, where the last flight returns at the end time. The numeric flow dropped that flight (its
// last step reached past the end, the return was thrown away with the state: x = 0 after 0.483
// periods). Every point of the P21 branch, exact and numeric: the simulator (which never sees the
// equations) comes back to the start in state and phase, to the flow's accuracy.
BOOST_AUTO_TEST_CASE(whole_periods_from_every_branch_point_return_to_it) {
  for (FlowKind flow : {FlowKind::exact, FlowKind::numeric}) {
    Parameters p = Parameters::paper();
    p.omega = 4.0;
    p.flow.kind = flow;
    const double tol = flow == FlowKind::exact ? 1e-9 : 2e3 * p.flow.rtol;
    const Branch b = continue_branch(Structure::parse("21"), p, ContinuationOptions{});
    BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
    BOOST_TEST(b.points.size() > 20u);
    int failures = 0;
    for (const BranchPoint& bp : b.points) {
      Parameters q = b.params;
      q.set(b.param, bp.value);
      const EquationSystem sys(b.structure, q);
      const Eigen::Vector2d start = sys.points(bp.unknowns).front();
      SimulateOptions o;
      o.periods = b.structure.periods();
      const SimulationResult r = simulate(q, State{start[0], q.V, start[1]}, o);
      const double scale = 1.0 + std::abs(start[0]);
      const bool back = std::abs(r.simulated_periods - o.periods) <= 1e-12 * o.periods &&
                        std::abs(r.final_state.x - start[0]) <= tol * scale && std::abs(r.final_state.y - q.V) <= tol * scale &&
                        std::abs(r.final_state.phase - start[1] - kTwoPi * o.periods) <= tol * kTwoPi;
      if (!back && ++failures <= 3)
        BOOST_TEST(back, flow_kind_name(flow) << " at omega = " << bp.value << ": " << r.simulated_periods << " periods, final (x, y, phase) = ("
                                             << r.final_state.x << ", " << r.final_state.y << ", " << r.final_state.phase << ") from ("
                                             << start[0] << ", " << q.V << ", " << start[1] << "); " << r.message);
    }
    BOOST_TEST_MESSAGE(flow_kind_name(flow) << ": " << b.points.size() << " points over omega in [" << b.low() << ", " << b.high() << "]");
    BOOST_TEST(failures == 0, flow_kind_name(flow) << ": " << failures << " of " << b.points.size() << " points do not return");
  }
}

// Item 8 of issue 26: a verdict needs the evidence. A stick still in progress at the end of a run
// of 0.01 periods is no "stuck" (it used to be); one that holds over the whole run of 400 periods
// (A0 = 1 against a static limit of 30, the belt at V = 1e-3: the spring needs some 2000 time
// units to break it loose) is.
BOOST_AUTO_TEST_CASE(a_stick_in_progress_is_not_stuck) {
  const SimulationResult brief = run(Parameters::paper(), 0.0, 1.5, 0.01);
  BOOST_TEST((brief.steady.kind == SteadyKind::unsettled), brief.steady.reason);
  BOOST_TEST(brief.points.size() == 1u);
  BOOST_TEST(brief.points.front().map == 0);  // it was sticking all along
  Parameters weak = Parameters::paper();
  weak.A0 = 1.0;
  weak.V = 1e-3;
  const SimulationResult held = run(weak, 0.0, 0.0, 400);
  BOOST_TEST((held.steady.kind == SteadyKind::stuck), held.steady.reason);
}

// Item 8 of issue 26: an unforced run is measured in the scene's own time (free-oscillation
// periods 2π/√c), not in the excitation periods of an Ω that means nothing there. The exponential
// belt at Ω = 1e6 "stuck" (400 periods of 6e-6 each) and at Ω = 1e-3 took 782 674 maps; now every Ω
// sees the same time, the same orbit and the same work, and its points the same times.
BOOST_AUTO_TEST_CASE(unforced_runs_do_not_depend_on_omega) {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  p.V = 1.0;
  p.friction = SlipLaw::exponential;
  p.vs = 1.0;
  p.delta = 1.0;
  for (int a = 0; a < 2; ++a) {
    p.domain[a].d = 0.05;
    p.domain[a].c = 1.0;
  }
  p.domain[0].b = 1.0;
  p.domain[1].b = -1.0;
  p.set(Param::s1, 1.5);
  p.set(Param::s2, -1.5);
  BOOST_TEST(run_period(p) == kTwoPi);
  std::vector<SimulationResult> runs;
  for (double omega : {1e6, 1.0, 1e-3}) {
    p.omega = omega;
    runs.push_back(simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{}));
    const SimulationResult& r = runs.back();
    BOOST_TEST_MESSAGE("omega = " << omega << ": " << r.points.size() << " maps, " << r.steady.reason);
    BOOST_TEST((r.steady.kind == SteadyKind::periodic), "omega = " << omega << ": " << r.steady.reason);
    BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == "20");
    BOOST_TEST(!r.steady.degenerate, r.steady.degeneracy);
    BOOST_TEST(std::abs(r.simulated_periods - 400.0) <= 1e-9 * 400.0);
    BOOST_TEST(std::abs(r.final_state.phase / omega - 400.0 * kTwoPi) <= 1e-9 * 400.0 * kTwoPi);
  }
  const double omegas[3] = {1e6, 1.0, 1e-3};
  auto period_in_time = [&](int i) {  // the orbit's, from its durations
    double T = 0.0;
    for (const SwitchingPoint& q : runs[i].steady.points) T += q.duration / omegas[i];
    return T;
  };
  for (int i = 0; i < 3; ++i) {
    BOOST_TEST(std::abs(double(runs[i].points.size()) - double(runs[1].points.size())) <= 2.0);
    BOOST_TEST(std::abs(period_in_time(i) - period_in_time(1)) <= 1e-7 * period_in_time(1));
  }
}

// Poincaré sections (section.hpp). The stroboscopic points, rebuilt from the switching points and
// the flights' flows, are the final states of runs of that many periods (the simulator's own end
// state, an independent route); the stick and V sections are the run's stick starts and its
// switching points; a motion off y = V meets neither.
BOOST_AUTO_TEST_CASE(poincare_sections_of_each_kind) {
  Parameters p = Parameters::paper();
  p.omega = 2.0;  // 0201: two sticks a period
  const State init{0.3, 2.0, 0.5};  // off y = V: the first flight has no switching point
  SimulateOptions o;
  o.periods = 40;
  const SimulationResult r = simulate(p, init, o);
  const std::vector<SectionPoint> strobe = section_points(p, init, r, SectionKind::stroboscopic);
  BOOST_TEST(strobe.size() == 40u);
  for (int k : {1, 7, 40}) {
    o.periods = k;
    const State end = simulate(p, init, o).final_state;
    const SectionPoint& q = strobe[k - 1];
    BOOST_TEST(std::abs(q.x - end.x) < 1e-9 * (1.0 + std::abs(end.x)), k << ": " << q.x << " vs " << end.x);
    BOOST_TEST(std::abs(q.y - end.y) < 1e-9 * (1.0 + std::abs(end.y)), k << ": " << q.y << " vs " << end.y);
    BOOST_TEST(std::abs(q.phase - end.phase) < 1e-12 * end.phase);
  }
  // Settled on a period-1 orbit: the last stroboscopic points coincide.
  BOOST_TEST(std::abs(strobe[39].x - strobe[38].x) < 1e-9);
  const std::vector<SectionPoint> stick = section_points(p, init, r, SectionKind::stick);
  const std::vector<SectionPoint> boundary = section_points(p, init, r, SectionKind::boundary);
  BOOST_TEST(boundary.size() == r.points.size());
  BOOST_TEST(stick.size() >= 78u);  // two a period once settled
  for (const SectionPoint& q : stick) BOOST_TEST((q.map == 0 && q.y == p.V));
  Parameters off = Parameters::paper();
  off.V = 100.0;  // the mass never reaches the belt's speed
  o.periods = 20;
  const SimulationResult nm = simulate(off, State{0.0, 0.0, 0.0}, o);
  BOOST_TEST(section_points(off, State{0.0, 0.0, 0.0}, nm, SectionKind::stick).empty());
  BOOST_TEST(section_points(off, State{0.0, 0.0, 0.0}, nm, SectionKind::boundary).empty());
  BOOST_TEST(section_points(off, State{0.0, 0.0, 0.0}, nm, SectionKind::stroboscopic).size() == 20u);
  Parameters unforced = Parameters::paper();
  unforced.A0 = 0.0;
  BOOST_CHECK_THROW(section_points(unforced, init, r, SectionKind::stroboscopic), InputError);
}
