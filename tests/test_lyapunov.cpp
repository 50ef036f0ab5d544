// Lyapunov exponents (solvers/stickslip/lyapunov.hpp) against the multipliers of stable periodic
// orbits that solve computes from the structure's equations (never from the simulator), against
// the trace of the linear flow where the motion never reaches y = V, and against the second
// route (two nearby trajectories of the plain simulator) on a chaotic scene; numeric flows too.
#define BOOST_TEST_MODULE lyapunov
#include <boost/test/unit_test.hpp>
#include <cmath>

#include "stickslip/error.hpp"
#include "stickslip/lyapunov.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/structure.hpp"

using namespace stickslip;

namespace {

Parameters paper_at(double omega) {
  Parameters p = Parameters::paper();
  p.omega = omega;
  return p;
}

// ln|μ| / T of a solved orbit's multipliers, larger first.
std::array<double, 2> multiplier_exponents(const std::string& structure, const Parameters& p) {
  const Orbit o = solve(Structure::parse(structure), p);
  BOOST_REQUIRE(o.ok());
  BOOST_REQUIRE(o.stability.stable);
  return {std::log(std::abs(o.stability.eigenvalues[0])) / o.period, std::log(std::abs(o.stability.eigenvalues[1])) / o.period};
}

LyapunovOptions window(long periods, long transient) {
  LyapunovOptions o;
  o.periods = periods;
  o.transient = transient;
  return o;
}

}  // namespace

// 21 at Ω = 10: two real multipliers, no stick; both exponents.
BOOST_AUTO_TEST_CASE(spectrum_matches_multipliers_of_a_stable_crossing_orbit) {
  const Parameters p = paper_at(10.0);
  const auto mu = multiplier_exponents("21", p);
  LyapunovOptions o = window(200, 200);
  o.two_routes = true;
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, o);
  BOOST_TEST((r.steady.kind == SteadyKind::periodic));
  BOOST_TEST(!r.collapsed);
  BOOST_TEST(r.crossings == 400);
  BOOST_TEST(std::abs(r.exponents[0].per_time - mu[0]) < 1e-6, r.exponents[0].per_time << " vs " << mu[0]);
  BOOST_TEST(std::abs(r.exponents[1].per_time - mu[1]) < 1e-6, r.exponents[1].per_time << " vs " << mu[1]);
  BOOST_TEST(std::abs(r.exponents[0].per_period() - mu[0] * 2.0 * M_PI / 10.0) < 1e-6);
  BOOST_TEST(r.exponents[0].spread < 1e-6);
  // The neighbours of the plain simulator, aligned through the transient: no O(1/n) bias left.
  BOOST_REQUIRE(r.benettin.has_value());
  BOOST_TEST(std::abs(r.benettin->per_time - mu[0]) < 1e-5, r.benettin->per_time << " vs " << mu[0]);
}

// 0201 at Ω = 2: a stick collapses one direction (multiplier 0, λ2 = -inf); λ1 from the other.
BOOST_AUTO_TEST_CASE(a_stick_collapses_the_second_exponent) {
  const Parameters p = paper_at(2.0);
  const auto mu = multiplier_exponents("0201", p);
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, window(100, 200));
  BOOST_TEST(r.collapsed);
  BOOST_TEST(r.sticks == 200);
  BOOST_TEST(std::isinf(r.exponents[1].per_time));
  BOOST_TEST(r.exponents[1].per_time < 0.0);
  BOOST_TEST(std::abs(r.exponents[0].per_time - mu[0]) < 1e-6, r.exponents[0].per_time << " vs " << mu[0]);
}

// 21 at Ω = 4: a complex pair; the sum of the exponents is 2 ln|μ|/T (the determinant's share).
BOOST_AUTO_TEST_CASE(sum_matches_a_complex_pair) {
  const Parameters p = paper_at(4.0);
  const auto mu = multiplier_exponents("21", p);
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, window(200, 200));
  BOOST_TEST(std::abs(r.exponents[0].per_time + r.exponents[1].per_time - mu[0] - mu[1]) < 1e-6);
}

// V = 100: the mass never reaches the belt's speed (NM); in Ω2 the flow's trace is -2 d2.
BOOST_AUTO_TEST_CASE(sum_is_the_trace_off_the_boundary) {
  Parameters p = Parameters::paper();
  p.V = 100.0;
  p.domain[1].d = 0.5;
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, 0.0, 0.0}, window(50, 0));
  BOOST_TEST(r.sticks + r.crossings == 0);
  BOOST_TEST(std::abs(r.exponents[0].per_time + r.exponents[1].per_time + 2.0 * 0.5) < 1e-9);
}

// Static friction above kinetic (s = 60, b = 30), light damping: a positive exponent, converged
// (its halves within 10 %), that the two nearby trajectories confirm to three digits (0.1 %). The stick
// ends there start flights with a nonzero force, where the saltation's shear term counts.
BOOST_AUTO_TEST_CASE(two_routes_agree_on_a_chaotic_scene) {
  Parameters p = Parameters::paper();
  p.omega = 1.523227;
  p.domain[0].d = 0.1;
  p.domain[0].s = 60.0;
  p.domain[1].s = -60.0;
  LyapunovOptions o = window(2000, 200);
  o.two_routes = true;
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, o);
  BOOST_TEST((r.steady.kind == SteadyKind::unsettled));
  BOOST_TEST(r.exponents[0].per_time > 0.0);
  BOOST_TEST(r.exponents[0].spread < 0.1 * r.exponents[0].per_time);
  BOOST_REQUIRE(r.benettin.has_value());
  BOOST_TEST(std::abs(r.benettin->per_time - r.exponents[0].per_time) < 1e-3 * r.exponents[0].per_time,
             r.benettin->per_time << " vs " << r.exponents[0].per_time);
}

BOOST_AUTO_TEST_CASE(bad_input_is_refused) {
  const Parameters p = Parameters::paper();
  const State s{0.0, 1.0, 0.0};
  BOOST_CHECK_THROW(lyapunov_spectrum(p, s, window(0, 10)), InputError);
  BOOST_CHECK_THROW(lyapunov_spectrum(p, s, window(1, 10)), InputError);
  BOOST_CHECK_THROW(lyapunov_spectrum(p, s, window(10, -1)), InputError);
  BOOST_CHECK_THROW(lyapunov_spectrum(p, s, window(9'999'999, 2)), InputError);
  Parameters unforced = p;
  unforced.A0 = 0.0;
  BOOST_CHECK_THROW(lyapunov_spectrum(unforced, s, window(10, 10)), InputError);
}

// Numeric flows: their variational equations carry the variations. On a Stribeck scene's stable
// orbit the exponents are solve's ln|μ|/T; on the paper's scene --flow numeric gives the exact
// flow's.
BOOST_AUTO_TEST_CASE(numeric_flows_carry_the_variations) {
  Parameters p = paper_at(10.0);
  p.friction = SlipLaw::exponential;
  p.domain[0].s = 40.0;
  p.domain[1].s = -40.0;
  BOOST_REQUIRE(p.numeric(1) && p.numeric(2));
  const auto mu = multiplier_exponents("21", p);
  const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, window(50, 150));
  BOOST_TEST(std::abs(r.exponents[0].per_time - mu[0]) < 1e-6, r.exponents[0].per_time << " vs " << mu[0]);
  BOOST_TEST(std::abs(r.exponents[1].per_time - mu[1]) < 1e-6, r.exponents[1].per_time << " vs " << mu[1]);
  Parameters q = paper_at(2.0);
  const LyapunovResult exact = lyapunov_spectrum(q, State{0.0, q.V, 0.0}, window(50, 150));
  q.flow.kind = FlowKind::numeric;
  const LyapunovResult numeric = lyapunov_spectrum(q, State{0.0, q.V, 0.0}, window(50, 150));
  BOOST_TEST(std::abs(numeric.exponents[0].per_time - exact.exponents[0].per_time) < 1e-8);
  BOOST_TEST(numeric.collapsed);
}
