// Continuation: the paper's branches end at the events it names, each located to 1e-10 and
// confirmed by the independent simulator: it shows the two structures on either side, and a
// bisection with the simulator alone agrees to 1e-7. Every event kind is exercised.
#define BOOST_TEST_MODULE continuation
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <optional>

#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/event_curve.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {

// The simulator's steady structure at parameter value v, started on the orbit u (at a stick's
// start, an open set, when there is one).
std::optional<Structure> simulated(Parameters p, Param q, double v, const Structure& s, const Eigen::VectorXd& u,
                                   double periods = 600) {
  p.set(q, v);
  std::size_t k = 0;
  for (std::size_t j = 0; j < s.size(); ++j)
    if (s.map(j) == 0) {
      k = j;
      break;
    }
  SimulateOptions o;
  o.periods = periods;
  const SimulationResult r = simulate(p, State{u[2 * k], p.V, u[2 * k + 1]}, o);
  if (r.steady.kind != SteadyKind::periodic) return std::nullopt;
  return Structure::from_maps(r.steady.maps, r.steady.periods);
}

// The simulator's structure at v from the default initial state (x, y, φ) = (0, V, 0): the
// simulator alone, nothing from the equations.
std::optional<Structure> simulated_from_rest(Parameters p, Param q, double v) {
  p.set(q, v);
  SimulateOptions o;
  o.periods = 600;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, o);
  if (r.steady.kind != SteadyKind::periodic) {
    BOOST_TEST_MESSAGE("at " << v << ": " << r.steady.reason << "; " << r.message << "; " << r.points.size() << " points");
    return std::nullopt;
  }
  return Structure::from_maps(r.steady.maps, r.steady.periods);
}

// Checks a terminal event of branch b: the simulator sees b's structure just inside, the next
// structure just beyond, and a bisection on the simulator alone lands within 1e-7 of the event.
// (Within about 1e-8 of a sliding bifurcation a stick of length ~1e-10 may come and go from one
// period to the next so that the simulation does not settle; the bisection stops if it meets that.)
void confirm_by_simulation(const Branch& b, const BranchEnd& end) {
  const Event& e = end.event;
  BOOST_REQUIRE(e.next);
  const double inside = end.direction == Direction::up ? -1.0 : 1.0;  // towards the branch
  const double delta = 2e-5 * std::max(1.0, std::abs(e.value));
  auto side = [&](double v) {  // +1 the branch's structure, -1 the next one, 0 neither (or unsettled)
    const auto seen = simulated_from_rest(b.params, b.param, v);
    if (!seen) return 0;
    return *seen == b.structure ? 1 : *seen == *e.next ? -1 : 0;
  };
  // An asymmetric bracket, so that no midpoint falls on the event itself by construction.
  double a = e.value + inside * delta, c = e.value - inside * 0.618 * delta;  // a on the branch, c beyond
  BOOST_TEST(side(a) == 1, b.structure.str() << " just inside " << e.value);
  BOOST_TEST(side(c) == -1, e.next->str() << " just beyond " << e.value);
  int steps = 0;
  while (std::abs(a - c) > 5e-8) {
    const double m = 0.5 * (a + c);
    const int s = side(m);
    ++steps;
    if (s == 0) {
      BOOST_TEST(std::abs(m - e.value) <= 1e-7, "a border orbit at " << m << ", " << m - e.value << " from the event");
      a = c = m;
      break;
    }
    (s > 0 ? a : c) = m;
  }
  BOOST_TEST(steps >= 8);
  BOOST_TEST(std::abs(0.5 * (a + c) - e.value) <= 1e-7, "simulator bisection " << 0.5 * (a + c) << " vs " << e.value);
  BOOST_TEST_MESSAGE(b.structure.str() << " -> " << e.next->str() << ": event at " << e.value << ", simulator bisection "
                                       << 0.5 * (a + c) << " after " << steps << " steps");
}

Branch run(const char* s, double from, ContinuationOptions o = {}, Parameters p = Parameters::paper()) {
  p.set(o.param, from);
  const Branch b = continue_branch(Structure::parse(s), p, o);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  return b;
}

const BranchEnd& end_of(const Branch& b, Direction d) {
  for (const BranchEnd& e : b.ends)
    if (e.direction == d) return e;
  BOOST_FAIL("no such end");
  return b.ends.front();
}

}  // namespace

BOOST_AUTO_TEST_CASE(p21_from_4_ends_at_its_two_stick_onsets) {
  const Branch b = run("21", 4.0);
  const BranchEnd& lo = end_of(b, Direction::down);
  const BranchEnd& hi = end_of(b, Direction::up);
  BOOST_TEST((lo.event.kind == EventKind::stick_onset));
  BOOST_TEST((hi.event.kind == EventKind::stick_onset));
  BOOST_TEST(lo.event.next->str() == "201");
  BOOST_TEST(hi.event.next->str() == "201");
  BOOST_TEST(lo.event.bracket <= 1e-10);
  BOOST_TEST(hi.event.bracket <= 1e-10);
  // The paper's bracket 3.539-3.540 holds the lower one. The upper one is 52.59775, below the
  // paper's 52.599-52.600: at Ω = 52.599 the simulator already shows the stick (of phase length
  // 2.3e-5, which a coarse scan cannot resolve); confirmed below by bisection with the simulator.
  BOOST_TEST(lo.event.value > 3.539);
  BOOST_TEST(lo.event.value < 3.540);
  BOOST_TEST(std::abs(hi.event.value - 52.5977493595) < 1e-8);
  confirm_by_simulation(b, lo);
  confirm_by_simulation(b, hi);
  BOOST_TEST(b.unstable.empty());
}

// The start is taken from one place (the parameters), each end knows its direction and parameter,
// and a branch that could not start says why by its status.
BOOST_AUTO_TEST_CASE(the_start_comes_from_the_parameters_and_the_ends_know_their_parameter) {
  Parameters p = Parameters::paper();
  p.omega = 4.0;
  ContinuationOptions o;
  o.direction = Direction::up;
  const Branch b = continue_branch(Structure::parse("21"), p, o);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_TEST((b.status == BranchStatus::continued));
  BOOST_TEST(b.points.at(b.start).value == 4.0);
  BOOST_TEST(b.points.at(b.start).value == b.low());  // continued up only: the start is the low end
  BOOST_REQUIRE(b.end(Direction::up) != nullptr);
  BOOST_TEST(b.end(Direction::down) == nullptr);
  const BranchEnd& up = *b.end(Direction::up);
  BOOST_TEST((up.param == Param::omega));
  BOOST_TEST(up.brief().find("up: stick-onset at omega = 52.59774935") == 0u, up.brief());
  for (const Event& e : b.events) BOOST_TEST((e.direction == Direction::up));
  // The same branch in A0: the end names A0.
  ContinuationOptions oa;
  oa.param = Param::A0;
  oa.direction = Direction::up;
  oa.upper_bound = 95.0;
  const Branch a = continue_branch(Structure::parse("21"), p, oa);
  BOOST_REQUIRE_MESSAGE(a.ok(), a.reason);
  BOOST_TEST(a.points.at(a.start).value == 90.0);
  BOOST_TEST(a.end(Direction::up)->brief().find(" at A0 = ") != std::string::npos, a.end(Direction::up)->brief());
}

BOOST_AUTO_TEST_CASE(bounds_on_the_wrong_side_of_the_start_are_refused_and_no_orbit_is_a_status) {
  Parameters p = Parameters::paper();
  p.omega = 4.0;
  ContinuationOptions o;
  o.lower_bound = 5.0;
  auto refused = [&](const ContinuationOptions& opt, const char* fragment) {
    try {
      continue_branch(Structure::parse("21"), p, opt);
      BOOST_FAIL("not refused");
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find(fragment) != std::string::npos, e.what());
    }
  };
  refused(o, "the lower bound 5 must lie below the start omega = 4");
  o.lower_bound.reset();
  o.upper_bound = 3.0;
  refused(o, "the upper bound 3 must lie above the start omega = 4");
  Parameters bad = p;
  bad.omega = -1.0;
  BOOST_CHECK_THROW(continue_branch(Structure::parse("21"), bad, ContinuationOptions{}), InputError);
  SolveOptions seed;
  seed.search_evaluations = 500;
  const Branch none = continue_branch(Structure::parse("(02)^2 01"), p, ContinuationOptions{}, seed);  // only 21 at Ω = 4
  BOOST_TEST(!none.ok());
  BOOST_TEST((none.status == BranchStatus::no_orbit));
  BOOST_TEST(none.reason.find("no admissible orbit of (02)^2 01 at omega = 4") == 0u, none.reason);
  BOOST_TEST(none.points.empty());
}

BOOST_AUTO_TEST_CASE(p201_from_52_6_ends_at_stick_and_flight_vanishing) {
  const Branch b = run("201", 52.6);
  const BranchEnd& lo = end_of(b, Direction::down);
  const BranchEnd& hi = end_of(b, Direction::up);
  BOOST_TEST((lo.event.kind == EventKind::stick_vanishing));
  BOOST_TEST(lo.event.next->str() == "21");
  BOOST_TEST((hi.event.kind == EventKind::flight_vanishing));
  BOOST_TEST(hi.event.next->str() == "20");
  // The same event as P21's upper stick onset, from the other side, to the tolerance.
  const Branch b21 = run("21", 40.0, [] {
    ContinuationOptions o;
    o.direction = Direction::up;
    return o;
  }());
  BOOST_TEST(std::abs(b21.ends[0].event.value - lo.event.value) <= 2e-10);
  // The paper brackets the flight's vanishing in 80.214-80.215; it is at 80.21023 (at 80.2105
  // the simulator already shows 20). Confirmed by the simulator's bisection:
  BOOST_TEST(std::abs(hi.event.value - 80.2102325796) < 1e-8);
  confirm_by_simulation(b, lo);
  confirm_by_simulation(b, hi);
}

BOOST_AUTO_TEST_CASE(p0201_from_2_ends_on_both_sides) {
  const Branch b = run("0201", 2.0);
  const BranchEnd& lo = end_of(b, Direction::down);
  const BranchEnd& hi = end_of(b, Direction::up);
  // Below: a stick is interrupted by a flight into Ω2 (0 -> 020): (02)^2 01, at 1.668449 (the
  // paper's 1.669-1.670 misses it by 5.5e-4). Above: at the stick's start after P2 the force F1
  // reaches 0, so a flight into Ω1 is born there: 2(01)^2, at 2.371817 (paper 2.371-2.372).
  BOOST_TEST((lo.event.kind == EventKind::inadmissible));
  BOOST_TEST(lo.event.next->str() == "(02)^2 01");
  BOOST_TEST((hi.event.kind == EventKind::inadmissible));
  BOOST_TEST(hi.event.next->str() == "2(01)^2");
  BOOST_TEST(hi.event.value > 2.371);
  BOOST_TEST(hi.event.value < 2.372);
  BOOST_TEST(std::abs(lo.event.value - 1.6684487854) < 1e-8);
  confirm_by_simulation(b, lo);
  confirm_by_simulation(b, hi);
}

BOOST_AUTO_TEST_CASE(p201_grazes_into_2_01_squared) {
  ContinuationOptions o;
  o.direction = Direction::down;
  const Branch b = run("201", 3.0, o);
  const BranchEnd& lo = end_of(b, Direction::down);
  BOOST_TEST((lo.event.kind == EventKind::grazing));
  BOOST_TEST(lo.event.next->str() == "2(01)^2");  // the P1 flight split into P1 P0 P1
  BOOST_TEST(lo.event.value > 2.396);             // the paper's 2.396-2.397
  BOOST_TEST(lo.event.value < 2.397);
  confirm_by_simulation(b, lo);
}

BOOST_AUTO_TEST_CASE(a_range_end_at_the_users_bound) {
  ContinuationOptions o;
  o.upper_bound = 10.0;
  o.direction = Direction::up;
  const Branch b = run("21", 4.0, o);
  BOOST_TEST((b.ends[0].event.kind == EventKind::range_end));
  BOOST_TEST(std::abs(b.ends[0].event.value - 10.0) <= 1e-10);
  BOOST_TEST(std::abs(b.high() - 10.0) <= 1e-10);
}

BOOST_AUTO_TEST_CASE(neimark_sacker_in_the_damping_above_the_belt) {
  // Continuing 21 at Ω = 4 in d1 downwards: a complex pair leaves the unit circle near
  // d1 = -0.730. The simulator, started on the orbit, stays on it above and leaves it below.
  ContinuationOptions o;
  o.param = Param::d1;
  o.direction = Direction::down;
  o.lower_bound = -1.5;
  const Branch b = run("21", 0.0, o);
  const Event* ns = nullptr;
  for (const Event& e : b.events)
    if (e.kind == EventKind::neimark_sacker) ns = &e;
  BOOST_REQUIRE(ns);
  BOOST_TEST(ns->value < -0.7);
  BOOST_TEST(ns->value > -0.76);
  BOOST_REQUIRE(!b.unstable.empty());
  BOOST_TEST(std::abs(b.unstable.front().second - ns->value) < 0.05);
  const auto above = simulated(b.params, Param::d1, ns->value + 0.05, b.structure, ns->unknowns, 800);
  BOOST_TEST((above && *above == b.structure));
  const auto below = simulated(b.params, Param::d1, ns->value - 0.05, b.structure, ns->unknowns, 800);
  BOOST_TEST(!(below && *below == b.structure));
}

// Issue 23: the Neimark-Sacker scene (examples/models/neimark-sacker.toml: d2 = -1.5, the falling
// friction characteristic linearised below the belt). 21 continued in Ω down from 7.5 loses its
// stable complex pair at Ω ≈ 6.584: the orbits solved on their own 1e-6 either side have complex
// multipliers inside and outside the unit circle, and |μ| read off them at the located value is 1.
BOOST_AUTO_TEST_CASE(neimark_sacker_in_the_forcing_frequency_below_negative_damping) {
  Parameters p = Parameters::paper();
  p.set(Param::d2, -1.5);
  ContinuationOptions o;
  o.direction = Direction::down;
  o.lower_bound = 6.0;
  const Branch b = run("21", 7.5, o, p);
  const Event* ns = nullptr;
  for (const Event& e : b.events)
    if (e.kind == EventKind::neimark_sacker) ns = &e;
  BOOST_REQUIRE(ns);
  const double h = 1e-6;
  std::array<double, 2> modulus{};
  for (int side = 0; side < 2; ++side) {
    Parameters q = p;
    q.set(Param::omega, ns->value + (side == 0 ? -h : h));
    SolveOptions so;
    so.guess = Eigen::Vector2d(ns->unknowns[0], ns->unknowns[1]);
    const Orbit orbit = solve(b.structure, q, so);
    BOOST_REQUIRE_MESSAGE(orbit.ok(), orbit.reason);
    const auto& mu = orbit.stability.eigenvalues;
    BOOST_TEST(std::abs(mu[0].imag()) > 0.5, "a complex pair: " << mu[0]);  // arg μ ≈ 69°
    BOOST_TEST(std::abs(mu[0] - std::conj(mu[1])) < 1e-12);
    modulus[side] = std::abs(mu[0]);
  }
  BOOST_TEST(modulus[0] > 1.0);  // unstable below, stable above
  BOOST_TEST(modulus[1] < 1.0);
  BOOST_TEST(std::abs(0.5 * (modulus[0] + modulus[1]) - 1.0) < 1e-8, "|mu| at the located value: " << 0.5 * (modulus[0] + modulus[1]));
  BOOST_REQUIRE(!b.unstable.empty());
  BOOST_TEST(b.unstable.back().second == ns->value);
}

// The same branch ended by a bound 2e-4 below its Neimark-Sacker point: the bound's orbit, regular
// there, is unstable, and the located point reads stable or unstable as rounding puts |μ| at 1.
// Read stable, the bound was an unstable end point alone and no unstable stretch was reported
// (a region map then labelled the torus's side P21). From several starts, each way is met.
BOOST_AUTO_TEST_CASE(an_unstable_bound_beside_a_located_bifurcation_is_an_unstable_stretch) {
  Parameters p = Parameters::paper();
  p.set(Param::d2, -1.5);
  ContinuationOptions o;
  o.direction = Direction::down;
  o.lower_bound = 6.5835;
  int read_stable = 0;
  for (int k = 0; k < 24; ++k) {
    const Branch b = run("21", 6.6 + 0.04 * k, o, p);
    BOOST_REQUIRE(b.points.size() >= 3u);
    const BranchPoint &bound = b.points.front(), &ns = b.points[1];
    BOOST_REQUIRE(ns.bifurcation);
    BOOST_TEST(!bound.stability.stable);
    if (ns.stability.stable) ++read_stable;
    BOOST_REQUIRE_MESSAGE(b.unstable.size() == 1u, "from " << 6.6 + 0.04 * k << ": " << b.unstable.size() << " unstable stretches");
    BOOST_TEST(b.unstable[0].first == bound.value);
    BOOST_TEST(b.unstable[0].second == ns.value);
  }
  BOOST_TEST_MESSAGE(read_stable << " of 24 starts read the located point stable");
  BOOST_TEST(read_stable > 0, "no start read the located point stable: the case is not exercised");
}

BOOST_AUTO_TEST_CASE(period_doubling_in_the_damping_below_the_belt) {
  // 201 at Ω = 3 continued in d2 downwards: an eigenvalue passes -1 at d2 = -1.3878; beyond it
  // the simulator settles on the doubled orbit (201)^2 with N = 2, the structure the event names.
  ContinuationOptions o;
  o.param = Param::d2;
  o.direction = Direction::down;
  o.lower_bound = -1.6;
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  p.domain[1].d = 0.0;
  const Branch b = continue_branch(Structure::parse("201"), p, o);
  BOOST_REQUIRE(b.ok());
  const Event* pd = nullptr;
  for (const Event& e : b.events)
    if (e.kind == EventKind::period_doubling) pd = &e;
  BOOST_REQUIRE(pd);
  BOOST_TEST(std::abs(pd->value - (-1.38777689647)) < 1e-6);
  BOOST_REQUIRE(pd->next);
  BOOST_TEST(pd->next->describe() == "(201)^2, N = 2");
  const auto above = simulated(b.params, Param::d2, pd->value + 0.03, b.structure, pd->unknowns, 1500);
  BOOST_TEST((above && *above == b.structure));
  const auto below = simulated(b.params, Param::d2, pd->value - 0.03, b.structure, pd->unknowns, 1500);
  BOOST_TEST((below && *below == *pd->next));
}

BOOST_AUTO_TEST_CASE(a_fold_is_passed_and_the_unstable_side_marked) {
  // With d2 = -0.3, A0 = 20, b = 3, the 201 branch from Ω = 2 turns back at Ω = 1.6535 (a fold,
  // an eigenvalue through +1), continuing on an unstable stretch. Beyond the fold no 201 orbit
  // exists nearby: the simulator started there leaves 201; before it, it stays.
  Parameters p = Parameters::paper();
  p.domain[1].d = -0.3;
  p.A0 = 20.0;
  p.set(Param::b, 3.0);
  ContinuationOptions o;
  o.direction = Direction::down;
  o.lower_bound = 0.3;
  p.omega = 2.0;
  const Branch b = continue_branch(Structure::parse("201"), p, o);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  const Event* fold = nullptr;
  for (const Event& e : b.events)
    if (e.kind == EventKind::fold) fold = &e;
  BOOST_REQUIRE(fold);
  BOOST_TEST(std::abs(fold->value - 1.653537401) < 1e-6);
  BOOST_TEST(!b.unstable.empty());
  // The branch reaches below the fold only on the stable side: its lowest point is the fold.
  BOOST_TEST(b.low() >= fold->value - 1e-9);
  const auto inside = simulated(b.params, Param::omega, fold->value + 0.01, b.structure, fold->unknowns, 800);
  BOOST_TEST((inside && *inside == b.structure));
  const auto beyond = simulated(b.params, Param::omega, fold->value - 0.01, b.structure, fold->unknowns, 800);
  BOOST_TEST(!(beyond && *beyond == b.structure));
}

BOOST_AUTO_TEST_CASE(the_rewrites_name_the_structures_beyond) {
  const Structure s = Structure::parse("201");  // applied 1, 0, 2
  BOOST_TEST(insert_stick(Structure::parse("21"), 0)->str() == "201");
  BOOST_TEST(remove_map(s, 1)->str() == "21");                          // the stick vanishes
  BOOST_TEST(remove_map(s, 0)->str() == "20");                          // the flight P1 vanishes
  BOOST_TEST(split_flight(s, 0)->str() == "2(01)^2");                   // P1 grazes
  BOOST_TEST(remove_map(Structure::parse("0201"), 0)->str() == "20");   // (0,[1],0): the sticks merge
  BOOST_TEST(interrupt_stick(Structure::parse("0201"), 3, 2)->str() == "(02)^2 01");
  BOOST_TEST(insert_flight(Structure::parse("0201"), 2, 1)->str() == "2(01)^2");
  BOOST_TEST(doubled(s).describe() == "(201)^2, N = 2");
  BOOST_TEST(!remove_map(Structure::parse("20"), 1).has_value());       // only a stick is left
  BOOST_TEST(!remove_map(Structure::parse("20"), 0).has_value());       // a lone flight: no contact
}

// The caller watches each accepted point and stops the run: it ends normally, keeps the points
// found, and says by its cause that the observer stopped it (the up direction is not started).
BOOST_AUTO_TEST_CASE(an_observer_watches_and_stops_a_branch) {
  ContinuationOptions o;
  int seen = 0;
  o.on_point = [&](const BranchPoint& p) {
    BOOST_TEST(p.unknowns.size() == 4);
    return ++seen == 5 ? Control::stop : Control::go;
  };
  const Branch b = run("21", 4.0, o);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_TEST(seen == 5);
  BOOST_REQUIRE(b.ends.size() == 1u);
  BOOST_TEST((b.ends[0].cause == BranchEndCause::observer));
  BOOST_TEST(b.points.size() == 6u);  // the five watched and the start
  const Branch full = run("21", 4.0);
  BOOST_TEST((full.ends[0].cause == BranchEndCause::event && full.ends[1].cause == BranchEndCause::event));
}

// Issue 12, item 4: on the 20 branch at A0 = 16.2433 the stick vanishes where the branch folds;
// the points located on, corrected to rounding, could not be reached there and the end was
// reported as "inadmissible", located to 1.1e-7 only. It is the stick's vanishing, to --tol.
BOOST_AUTO_TEST_CASE(an_end_at_a_fold_is_located_to_the_tolerance) {
  Parameters p = Parameters::paper();
  p.A0 = 16.2433;
  const Branch b = run("20", 1.69753, {}, p);
  const BranchEnd& up = end_of(b, Direction::up);
  BOOST_TEST(event_kind_name(up.event.kind) == "stick-vanishing");
  BOOST_TEST(up.event.bracket <= 1e-10);
  BOOST_TEST(std::abs(up.event.value - 1.8257416748) < 1e-6);
  // The stick's duration is zero there: at a fold the parameter is quadratic in the arclength,
  // so |Δomega| <= 1e-10 places the orbit to about its square root.
  Parameters q = p;
  q.omega = up.event.value;
  const EquationSystem sys(b.structure, q);
  BOOST_TEST(std::abs(sys.phase_length(up.event.unknowns, 0)) < 1e-4);
  // And the branch's points approach the end from below: a fold there, not a crossing.
  BOOST_TEST(b.high() == up.event.value);
}

// Issue 12, item 5: the same answer at every accepted tolerance, and tolerances below what double
// precision delivers refused with the floor named.
BOOST_AUTO_TEST_CASE(the_same_ends_at_every_accepted_tolerance) {
  for (double tol : {1e-10, 1e-11, 1e-12, 1e-13}) {
    ContinuationOptions o;
    o.tolerance = tol;
    const Branch b = run("201", 52.6, o);
    const BranchEnd& down = end_of(b, Direction::down);
    BOOST_TEST(event_kind_name(down.event.kind) == "stick-vanishing", "tol " << tol);
    BOOST_TEST((down.event.next && down.event.next->str() == "21"), "tol " << tol);
    BOOST_TEST(std::abs(down.event.value - 52.5977493595) < 1e-9);
    BOOST_TEST(down.event.bracket <= tol);
    BOOST_TEST(event_kind_name(end_of(b, Direction::up).event.kind) == "flight-vanishing");
  }
  ContinuationOptions o;
  o.tolerance = 1e-15;
  std::string why;
  BOOST_TEST(!o.is_valid(&why));
  BOOST_TEST(why.find("1e-13") != std::string::npos, why);
  o.tolerance = 1e-10;
  o.corrector_tolerance = 1e-16;
  BOOST_TEST(!o.is_valid(&why));
  BOOST_TEST(why.find("1e-14") != std::string::npos, why);
  EventCurveOptions eo;
  eo.tolerance = 1e-14;
  BOOST_TEST(!eo.is_valid(&why));
  BOOST_TEST(why.find("1e-13") != std::string::npos, why);
  SolveOptions so;
  so.tolerance = 1e-16;
  BOOST_TEST(!so.is_valid(&why));
  BOOST_TEST(why.find("1e-14") != std::string::npos, why);
}

// Issue 12, item 7: the unstable interval of 21 in d2 starts at the located Neimark-Sacker point,
// not at the next branch point.
BOOST_AUTO_TEST_CASE(unstable_intervals_start_at_the_located_bifurcation) {
  ContinuationOptions o;
  o.param = Param::d2;
  o.direction = Direction::down;
  o.lower_bound = -50.0;
  const Branch b = run("21", 0.0, o);
  const Event* ns = nullptr;
  for (const Event& e : b.events)
    if (e.kind == EventKind::neimark_sacker) ns = &e;
  BOOST_REQUIRE(ns);
  BOOST_TEST(std::abs(ns->value - (-1.6158919644141)) < 1e-9);
  BOOST_REQUIRE(b.unstable.size() == 1u);
  BOOST_TEST(b.unstable[0].second == ns->value);
  // Either side of it, the orbit's stability says so.
  for (const BranchPoint& q : b.points)
    if (std::abs(q.value - ns->value) > 1e-6) BOOST_TEST(q.stability.stable == (q.value > ns->value), "d2 = " << q.value);
}

// Issue 12, item 9: at an end where a segment vanishes DP is a degenerate 0/0 limit; the end
// point takes the limit from inside. On the scene the lower end of (02)^2 (01)^2 read
// |lambda| = 1.802 (unstable) where the orbit 1e-7 inside, solved on its own, has 0.138.
BOOST_AUTO_TEST_CASE(branch_ends_take_the_limit_of_dp) {
  Parameters p = Parameters::paper();
  p.V = 0.5;
  p.A0 = 40.0;
  p.set(Param::c1, 10.0);
  p.set(Param::c2, 10.0);
  p.set(Param::d1, 0.1);
  p.set(Param::d2, 0.1);
  p.set(Param::b, 5.0);
  const Branch b = run("(02)^2 (01)^2", 0.356, {}, p);
  const BranchEnd& down = end_of(b, Direction::down);
  BOOST_TEST(event_kind_name(down.event.kind) == "stick-vanishing");
  const BranchPoint& end = b.points.front();
  BOOST_TEST(end.value == down.event.value);
  Parameters q = p;
  q.omega = down.event.value + 1e-7;
  SolveOptions so;
  so.unknowns = down.event.unknowns;
  const Orbit inside = solve(b.structure, q, so);
  BOOST_REQUIRE_MESSAGE(inside.ok(), inside.reason);
  BOOST_TEST(std::abs(end.stability.spectral_radius - inside.stability.spectral_radius) < 1e-3,
             end.stability.spectral_radius << " vs " << inside.stability.spectral_radius);
  BOOST_TEST(end.stability.stable == inside.stability.stable);
}

// Issue 15: the grazing clearance of a flight is continuous along a branch. Where a crossing's
// force passes through 0 (a stick onset) a minimum of ±(y - V) comes in through the next
// flight's start with the value ~0; it is that start's own tangency, which the stick onset's
// function watches, not a grazing inside. The clearance used to jump from 1 to ~0 there, and
// locating that jump by regula falsi took 132 of the P21 branch's 146 corrections.
BOOST_AUTO_TEST_CASE(the_grazing_clearance_is_continuous_through_a_stick_onset) {
  const Branch b = run("21", 4.0);
  const BranchEnd& hi = end_of(b, Direction::up);  // the crossing after P1: the flight P2 starts tangentially there
  BOOST_REQUIRE((hi.event.kind == EventKind::stick_onset));
  const EventMonitor monitor(b.structure);
  std::optional<std::size_t> inside;
  for (std::size_t i = 0; i < monitor.functions().size(); ++i) {
    const EventFunction& f = monitor.functions()[i];
    if (f.kind == EventKind::grazing && !f.at_end && !f.at_start && b.structure.map(f.where) == 2) inside = i;
  }
  BOOST_REQUIRE(inside);
  double g[2];
  for (int side = 0; side < 2; ++side) {  // the orbit 1e-6 before and beyond the event, solved on its own
    Parameters q = b.params;
    q.omega = hi.event.value * (side == 0 ? 1.0 - 1e-6 : 1.0 + 1e-6);
    const EquationSystem sys(b.structure, q);
    Eigen::VectorXd u = hi.event.unknowns, values;
    BOOST_REQUIRE(converge(sys, u, SolveOptions{}).converged());
    monitor.evaluate(sys, u, 1.0, values);
    g[side] = values[static_cast<Eigen::Index>(*inside)];
  }
  BOOST_TEST_MESSAGE("P2's clearance 1e-6 before the stick onset " << g[0] << ", beyond it " << g[1]);
  BOOST_TEST(g[0] > 0.1);
  BOOST_TEST(std::abs(g[1] - g[0]) < 1e-3);
  // With no jump to locate, the branch's events cost a few corrections each.
  BOOST_TEST(b.summary.event_solves <= 40, b.summary.brief_report());
}

// Issue 12: a vanishing stick that leaves a lone flight names NM beyond only where an orbit of
// that flight's domain stays off y = V just beyond. With c2 = 30 and d2 = 0 the domain Ω2 is
// undamped and resonant with the excitation at Ω = √30/5 = √1.2: there the stick of 20 shrinks to
// zero and grows back on another branch of 20 (a continuum of free flights joins them), while the
// forced orbit of Ω2 has velocity amplitude A0 Ω/(c2 − Ω²) ≈ 1.04 > V. The lower end, at
// Ω ≈ 1.05499, is a genuine NM (amplitude < V). Each side is checked by the simulator.
BOOST_AUTO_TEST_CASE(a_lone_flight_names_nm_beyond_only_where_nm_exists) {
  Parameters p = Parameters::paper();
  p.A0 = 27.3813;  // the paper's scene otherwise: c2 = 30, d2 = 0
  const Branch b = run("20", 1.07, ContinuationOptions{}, p);
  const BranchEnd& lo = end_of(b, Direction::down);
  const BranchEnd& hi = end_of(b, Direction::up);
  BOOST_TEST((lo.event.kind == EventKind::stick_vanishing));
  BOOST_TEST((hi.event.kind == EventKind::stick_vanishing));
  BOOST_TEST(lo.event.beyond_no_contact);
  BOOST_TEST(std::abs(hi.event.value - std::sqrt(1.2)) < 1e-9, hi.event.value);
  BOOST_TEST(!hi.event.beyond_no_contact, hi.event.detail);  // used to say NM
  BOOST_TEST(!hi.event.next);
  // Beyond the upper end the simulator from the branch's orbit settles on 20 again, not NM.
  const auto above = simulated(p, Param::omega, hi.event.value * (1.0 + 2e-3), b.structure, hi.event.unknowns);
  BOOST_TEST((above && *above == b.structure));
  // The forced orbit of the undamped Ω2, in closed form: velocity amplitude A0 Ω/(c2 − Ω²) about
  // y = 0. Below the lower end it stays under V (NM exists); beyond the upper end it exceeds V.
  auto amplitude = [&](double w) { return p.A0 * w / (p.domain[1].c - w * w); };
  BOOST_TEST(amplitude(lo.event.value * (1.0 - 1e-6)) < p.V);
  BOOST_TEST(amplitude(hi.event.value * (1.0 + 1e-6)) > p.V);
}

// Issue 26, item 10: an end is named by what ended it, not "range-end" for every cause: the step
// limit, the observer, and the bounds (the only range-ends).
BOOST_AUTO_TEST_CASE(each_end_is_named_by_its_cause) {
  ContinuationOptions o;
  o.max_steps = 2;
  const Branch b = run("21", 4.0, o);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  for (const BranchEnd& e : b.ends) {
    BOOST_TEST((e.cause == BranchEndCause::step_limit));
    BOOST_TEST(end_name(e) == "step-limit");
    BOOST_TEST(e.brief().find(": step-limit at omega = ") != std::string::npos, e.brief());
  }
  o.max_steps = 2000;
  o.on_point = [](const BranchPoint&) { return Control::stop; };
  BOOST_TEST(end_name(run("21", 4.0, o).ends.at(0)) == "stopped");
  o.on_point = {};
  o.lower_bound = 3.9;
  o.upper_bound = 4.1;
  for (const BranchEnd& e : run("21", 4.0, o).ends) BOOST_TEST(end_name(e) == "range-end");
  BranchEnd c;
  c.cause = BranchEndCause::corrector;
  BOOST_TEST(end_name(c) == "corrector-failure");
  c.cause = BranchEndCause::min_step;
  BOOST_TEST(end_name(c) == "min-step");
}

// Issue 26, item 6: an orbit of (201)^3, N = 3 built from 201's orbit traversed three times is
// 201's; moved off the repetition it is not.
BOOST_AUTO_TEST_CASE(an_orbit_traversed_k_times_reduces_to_its_root) {
  Parameters p = Parameters::paper();
  p.omega = 60.0;
  const Orbit single = solve(Structure::parse("201"), p);
  BOOST_REQUIRE(single.ok());
  const Structure s1 = single.structure;
  const Structure s3 = Structure::from_maps({s1.maps()[0], s1.maps()[1], s1.maps()[2], s1.maps()[0], s1.maps()[1], s1.maps()[2],
                                             s1.maps()[0], s1.maps()[1], s1.maps()[2]}, 3);
  Eigen::VectorXd u(18);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) u[6 * j + 2 * i] = single.unknowns[2 * i], u[6 * j + 2 * i + 1] = single.unknowns[2 * i + 1] + 2 * M_PI * j;
  const EquationSystem sys(s3, p);
  BOOST_TEST(sys.residual_norm(u) < 1e-9);  // an orbit of (201)^3, N = 3
  const auto r = reduced_orbit(sys, u);
  BOOST_REQUIRE(r);
  BOOST_TEST(r->structure.describe() == "201, N = 1");
  BOOST_TEST(r->repeats == 3u);
  BOOST_TEST((r->unknowns - single.unknowns).norm() == 0.0);
  u[8] += 1e-3;
  BOOST_TEST(!reduced_orbit(sys, u));
}
