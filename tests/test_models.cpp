// The models beyond the paper (docs/models.md) by independent routes: a closed form for static above
// kinetic friction, the paper's answers where the new keys leave the model unchanged, the limits of
// the Stribeck laws, and the extremes (a tiny Stribeck velocity, strong hardening, an escaping
// softening spring).
#define BOOST_TEST_MODULE models
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "stickslip/continuation.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

Parameters stribeck(double vs) {
  Parameters p = Parameters::paper();
  p.friction = SlipLaw::exponential;
  p.set(Param::s, 40.0);
  p.vs = vs;
  return p;
}
}  // namespace

// An undamped, unforced oscillator on a belt (x'' + c x = -b_α, V > 0) with static limit S above
// the kinetic B (s1 = -s2 = S, b1 = -b2 = B). Derived by hand:
//   the stick (x' = V) ends where S2 = -s2 - c x falls to 0: x = S/c; the mass slips back (Ω2)
//   about x_e = B/c, starting with y = V, so (x - x_e)² c + y² is conserved and it returns to
//   y = V at the mirror point x = (2B - S)/c after ω t = 2π - 2ψ, ψ = atan2((S - B)/ω, V), ω = √c;
//   there S1 = -2B < 0 < S2 = 2(S - B): it sticks again, for 2(S - B)/(c V).
// With Ω = 2π/T the cycle closes after one "excitation period", so the simulator reports it.
BOOST_AUTO_TEST_CASE(static_above_kinetic_stick_slip_cycle_has_its_closed_form) {
  const double c = 30.0, V = 1.0, B = 10.0, S = 20.0, w = std::sqrt(c);
  const double psi = std::atan2((S - B) / w, V);
  const double t_stick = 2.0 * (S - B) / (c * V), t_slip = (kTwoPi - 2.0 * psi) / w;
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  p.V = V;
  p.domain[0].d = p.domain[1].d = 0.0;
  p.domain[0].c = p.domain[1].c = c;
  p.set(Param::b, B);
  p.set(Param::s, S);
  p.omega = kTwoPi / (t_stick + t_slip);
  const SimulationResult r = simulate(p, State{(2.0 * B - S) / c, V, 0.0}, SimulateOptions{});
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  BOOST_TEST(r.steady.periods == 1);
  BOOST_REQUIRE(r.steady.maps.size() == 2u);
  for (const SwitchingPoint& q : r.steady.points) {
    if (q.map == 0) {  // the stick starts at the mirror point and lasts 2(S - B)/(c V)
      BOOST_TEST(std::abs(q.x - (2.0 * B - S) / c) < 1e-10);
      BOOST_TEST(std::abs(q.duration / p.omega - t_stick) < 1e-10);
    } else {  // the slip starts at S/c and lasts (2π - 2ψ)/ω
      BOOST_TEST(q.map == 2);
      BOOST_TEST(std::abs(q.x - S / c) < 1e-10);
      BOOST_TEST(std::abs(q.duration / p.omega - t_slip) < 1e-10);
      BOOST_TEST(std::abs(q.F2) < 1e-9);  // the static force of Ω2 is what ended the stick
    }
  }
}

BOOST_AUTO_TEST_CASE(static_equal_to_kinetic_is_the_paper_to_the_last_bit) {
  // s = b set explicitly, and a Stribeck law whose s equals b (a constant law), are the paper's
  // model: the same flows, the same numbers.
  Parameters paper = Parameters::paper();
  Parameters explicit_s = paper;
  explicit_s.set(Param::s1, 30.0);
  explicit_s.set(Param::s2, -30.0);
  Parameters constant_law = explicit_s;
  constant_law.friction = SlipLaw::exponential;
  BOOST_TEST(!constant_law.numeric(1));
  BOOST_TEST(!constant_law.numeric(2));
  const Structure s = Structure::parse("201");
  ContinuationOptions o;
  auto at70 = [](Parameters q) {
    q.omega = 70.0;
    return q;
  };
  const Branch a = continue_branch(s, at70(paper), o);
  for (const Parameters& q : {explicit_s, constant_law}) {
    const Branch b = continue_branch(s, at70(q), o);
    BOOST_REQUIRE(a.ok() && b.ok());
    BOOST_REQUIRE(a.points.size() == b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      BOOST_TEST(a.points[i].value == b.points[i].value);
      BOOST_TEST((a.points[i].unknowns == b.points[i].unknowns));
    }
    BOOST_REQUIRE(a.ends.size() == b.ends.size());
    for (std::size_t i = 0; i < a.ends.size(); ++i) BOOST_TEST(a.ends[i].event.value == b.ends[i].event.value);
  }
}

BOOST_AUTO_TEST_CASE(a_tiny_stribeck_velocity_drops_to_kinetic_friction_at_once) {
  // As vs -> 0 the slip friction is b everywhere off the boundary: a flight-only orbit tends to
  // the paper's (P21 has no stick, so nothing else changes), and the numeric flow stays cheap.
  const Orbit paper = solve(Structure::parse("21"), Parameters::paper());
  BOOST_REQUIRE(paper.ok());
  double previous = INFINITY;
  for (double vs : {1e-2, 1e-4, 1e-6}) {
    const Orbit o = solve(Structure::parse("21"), stribeck(vs));
    BOOST_REQUIRE(o.ok());
    double gap = 0.0;
    for (std::size_t k = 0; k < o.points.size(); ++k) gap = std::max(gap, std::abs(o.points[k].x - paper.points[k].x));
    BOOST_TEST_MESSAGE("vs " << vs << ": |x - x_paper| = " << gap << ", " << o.time_ms << " ms");
    BOOST_TEST(gap < previous);  // converging to the paper's orbit
    BOOST_TEST(gap < 30.0 * vs);
    BOOST_TEST(o.solver.iterations < 30);  // work, not time (speed lives in bench/): Newton does not wander
    previous = gap;
  }
}

BOOST_AUTO_TEST_CASE(static_much_larger_than_kinetic_still_sticks_and_slips) {
  // s = 10 b: the belt holds the mass through most of the excitation; the simulator settles and
  // its orbit solves and is admissible.
  Parameters p = Parameters::paper();
  p.set(Param::s, 300.0);
  p.A0 = 400.0;
  p.omega = 2.0;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, SimulateOptions{});
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
  BOOST_TEST(s.has_stick());
  const Orbit o = solve(s, p);
  BOOST_TEST(o.ok(), o.reason);
}

BOOST_AUTO_TEST_CASE(strong_hardening_is_computed_and_softening_that_escapes_is_reported) {
  Parameters hard = Parameters::paper();
  hard.set(Param::cubic, 1e4);
  hard.omega = 8.0;
  const SimulationResult h = simulate(hard, State{0.0, hard.V, 0.0}, SimulateOptions{});
  BOOST_TEST((h.steady.kind == SteadyKind::periodic), h.steady.reason);
  if (h.steady.kind == SteadyKind::periodic) {
    const Orbit o = solve(Structure::from_maps(h.steady.maps, h.steady.periods), hard);
    BOOST_TEST(o.ok(), o.reason);
  }
  Parameters soft = Parameters::paper();
  soft.set(Param::cubic, -2.0);
  const SimulationResult e = simulate(soft, State{0.0, soft.V, 0.0}, SimulateOptions{});
  BOOST_TEST((e.steady.kind == SteadyKind::unsettled));
  BOOST_TEST(e.steady.reason.find("escapes to infinity") != std::string::npos, e.steady.reason);
  const Orbit none = solve(Structure::parse("21"), soft);
  BOOST_TEST(!none.ok());
  BOOST_TEST(!none.reason.empty());
}
