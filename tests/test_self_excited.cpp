// Self-excited stick-slip (issue 11): unforced scenes (A0 = 0) whose period is an unknown, and
// steady sliding with its Hopf point, each by an independent route: closed forms derived by hand,
// and the simulator, which never uses the equation system.
#define BOOST_TEST_MODULE self_excited
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/self_excited_atlas.hpp"
#include "stickslip/sliding_branch.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// examples/self-excited/exponential-belt.toml: unit mass and spring, d = 0.05, b = 1, s = 1.5.
Parameters belt(SlipLaw law = SlipLaw::exponential) {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  p.V = 1.0;
  p.domain[0].d = p.domain[1].d = 0.05;
  p.domain[0].c = p.domain[1].c = 1.0;
  p.set(Param::b, 1.0);
  p.set(Param::s, 1.5);
  p.friction = law;
  p.vs = 1.0;
  return p;
}

// The undamped block of test_models (x'' + c x = -b_α, static S above kinetic B), unforced.
Parameters undamped(double omega) {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  p.V = 1.0;
  p.omega = omega;
  p.domain[0].d = p.domain[1].d = 0.0;
  p.domain[0].c = p.domain[1].c = 30.0;
  p.set(Param::b, 10.0);
  p.set(Param::s, 20.0);
  return p;
}
}  // namespace

// The cycle derived in test_models.cpp: stick from x = (2B - S)/c to S/c for 2(S - B)/(cV), then a
// slip about B/c for (2π - 2ψ)/ω, ψ = atan2((S - B)/ω, V). Here Ω is not tuned to the period:
// the period is an unknown, and the same orbit comes out for any Ω (which only sets the unit of
// the phases).
BOOST_AUTO_TEST_CASE(undamped_static_above_kinetic_cycle_is_an_unforced_orbit_with_its_closed_form_period) {
  const double c = 30.0, V = 1.0, B = 10.0, S = 20.0, w = std::sqrt(c);
  const double psi = std::atan2((S - B) / w, V);
  const double t_stick = 2.0 * (S - B) / (c * V), t_slip = (kTwoPi - 2.0 * psi) / w;
  for (double omega : {4.0, 1.0, 37.0}) {
    const Orbit o = solve(Structure::parse("02"), undamped(omega));
    BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
    BOOST_TEST(std::abs(o.period - (t_stick + t_slip)) < 1e-10, "period " << o.period << " at Omega " << omega);
    BOOST_REQUIRE(o.points.size() == 2u);
    const OrbitPoint& stick = o.points[o.points[0].map == 0 ? 0 : 1];
    const OrbitPoint& slip = o.points[o.points[0].map == 0 ? 1 : 0];
    BOOST_TEST(stick.map == 0);
    BOOST_TEST(slip.map == 2);
    BOOST_TEST(std::abs(stick.x - (2.0 * B - S) / c) < 1e-10);
    BOOST_TEST(std::abs(slip.x - S / c) < 1e-10);
    BOOST_TEST(std::abs(stick.duration / omega - t_stick) < 1e-10);
    BOOST_TEST(std::abs(slip.duration / omega - t_slip) < 1e-10);
    // One deciding multiplier, which the stick makes 0; the time shift's 1 reported apart.
    BOOST_TEST(o.stability.count == 1);
    BOOST_TEST(std::abs(o.stability.eigenvalues[0]) < 1e-12);
    BOOST_REQUIRE(o.stability.trivial.has_value());
    BOOST_TEST(std::abs(*o.stability.trivial - 1.0) < 1e-9);
    BOOST_TEST(o.stability.stable);
  }
}

// The Stribeck block's stick-slip cycle (numeric flows in both domains) against the simulator.
BOOST_AUTO_TEST_CASE(stribeck_stick_slip_cycle_is_the_simulated_one) {
  const Parameters p = belt();
  SolveOptions so;
  so.use_simulation = false;  // the solver must not start from the simulator's answer
  so.guess = Eigen::Vector2d(0.5, 0.0);
  const Orbit o = solve(Structure::parse("20"), p, so);
  BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
  SimulateOptions sim;
  sim.periods = 200.0;
  const SimulationResult r = simulate(p, State{0.0, p.V, 0.0}, sim);
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  BOOST_REQUIRE(r.steady.points.size() == 2u);
  double simulated_period = 0.0;
  for (const SwitchingPoint& q : r.steady.points) {
    simulated_period += q.duration / p.omega;
    const auto& mine = o.points[q.map == 0 ? 0 : 1];
    BOOST_TEST(mine.map == q.map);
    BOOST_TEST(std::abs(mine.x - q.x) < 1e-8);
  }
  BOOST_TEST(std::abs(o.period - simulated_period) < 1e-8, o.period << " vs " << simulated_period);
  BOOST_TEST(std::abs(o.points[1].x - 1.4) < 1e-12);  // the stick ends where -0.1 - x = s2 = -1.5
}

// Continued in the belt speed, the period stays the simulator's along the branch.
BOOST_AUTO_TEST_CASE(unforced_branch_in_the_belt_speed_matches_the_simulator) {
  const Parameters p = belt();
  ContinuationOptions co;
  co.param = Param::V;
  co.lower_bound = 0.3;
  co.upper_bound = 1.5;
  const Branch b = continue_branch(Structure::parse("20"), p, co);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_TEST(b.points.size() > 5u);
  for (std::size_t i = 0; i < b.points.size(); i += std::max<std::size_t>(1, b.points.size() / 4)) {
    const BranchPoint& q = b.points[i];
    Parameters pv = p;
    pv.V = q.value;
    SimulateOptions sim;
    sim.periods = 300.0;
    const SimulationResult r = simulate(pv, State{0.0, pv.V, 0.0}, sim);
    BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
    double T = 0.0;
    for (const SwitchingPoint& s : r.steady.points) T += s.duration / pv.omega;
    BOOST_TEST(std::abs(q.period - T) < 1e-7 * T, "V = " << q.value << ": " << q.period << " vs " << T);
  }
}

// A scene that cannot self-excite says so instead of searching; omega is no parameter of it.
BOOST_AUTO_TEST_CASE(unforced_scene_that_cannot_self_excite_is_refused_in_one_line) {
  Parameters p = belt(SlipLaw::coulomb);
  p.set(Param::s, 1.0);  // static = kinetic, d > 0
  try {
    solve(Structure::parse("20"), p);
    BOOST_FAIL("no InputError");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("cannot self-excite") != std::string::npos, e.what());
  }
  ContinuationOptions co;
  co.param = Param::omega;
  BOOST_CHECK_THROW(continue_branch(Structure::parse("20"), belt(), co), InputError);
}

// Hopf point of linear damping with the exponential law, by hand: in Ω2 (w = -V < 0)
// b2(w) = b2 + (s2 - b2) e^{w/vs}, so b2'(-V) = (s2 - b2) e^{-V/vs}/vs and 2d + b2' = 0 at
// V_H = vs ln((b2 - s2)/(2 d vs)). There b2''' = b2'/vs² = -2d/vs², so ℓ1 = -b2'''/16 = d/(8 vs²) > 0:
// subcritical.
BOOST_AUTO_TEST_CASE(hopf_point_of_the_exponential_law_has_its_closed_form) {
  for (auto [d, vs] : {std::pair{0.05, 1.0}, std::pair{0.02, 0.5}, std::pair{0.2, 0.1}}) {
    Parameters p = belt();
    p.domain[0].d = p.domain[1].d = d;
    p.vs = vs;
    const double VH = vs * std::log(0.5 / (2.0 * d * vs));
    SlidingOptions o;
    o.param = Param::V;
    o.from = 0.05 * VH;
    o.to = 3.0 * VH;
    o.tolerance = 1e-12;
    const SlidingBranch br = continue_sliding(p, o);
    BOOST_REQUIRE(br.events.size() == 1u);
    const SlidingEvent& e = br.events[0];
    BOOST_TEST((e.kind == SlidingEventKind::hopf));
    BOOST_TEST(std::abs(e.value - VH) < 1e-10, e.value << " vs " << VH);
    BOOST_TEST(std::abs(e.at.lyapunov - d / (8.0 * vs * vs)) < 1e-9 * d / (vs * vs));
    BOOST_TEST(e.subcritical);
    BOOST_TEST(e.beyond == "NM");
    BOOST_TEST(std::abs(e.at.frequency - 1.0) < 1e-12);  // ω² = c = 1
    // Unstable below V_H (the law falls fast there), stable above.
    BOOST_TEST(!br.points.front().sliding->stable);
    BOOST_TEST(br.points.back().sliding->stable);
    BOOST_TEST(std::abs(br.points.back().sliding->x - (-br.points.back().sliding->friction)) < 1e-14);  // c = 1
  }
}

// A Gaussian law (δ = 2) with its Hopf point at u = V/vs = 1/2 < √(3/2) has b''' > 0 there:
// supercritical, a stable pure-slip cycle just above V_H whose velocity amplitude is
// √(-μ/ℓ1), μ = -(2d + b')/2. The simulator, started off it, settles on that amplitude.
BOOST_AUTO_TEST_CASE(supercritical_hopf_cycle_amplitude_is_the_simulated_one) {
  Parameters p = belt();
  p.delta = 2.0;
  const double VH = 0.5;
  p.domain[0].d = p.domain[1].d = 0.25 * std::exp(-0.25);  // 2d = 0.5·2u e^{-u²} at u = 1/2
  SlidingOptions o;
  o.param = Param::V;
  o.from = 0.2;
  o.to = 0.6;
  const SlidingBranch br = continue_sliding(p, o);
  BOOST_REQUIRE(!br.events.empty());
  BOOST_TEST(std::abs(br.events[0].value - VH) < 1e-10);
  BOOST_TEST(!br.events[0].subcritical);
  double previous_error = INFINITY;
  for (double eps : {0.02, 0.005}) {
    Parameters q = p;
    q.V = VH + eps;
    const SteadySliding e = steady_sliding(q);
    BOOST_REQUIRE(!e.stable);
    const double mu = -0.5 * e.damping, r = std::sqrt(-mu / e.lyapunov);
    SimulateOptions sim;
    const double T = 12.0 / mu;  // the cycle attracts at the rate 2μ
    sim.periods = T / run_period(q);
    sim.samples_per_period = 40;
    sim.min_quiet_periods = 1.0;
    const SimulationResult run = simulate(q, State{e.x, 0.5 * r, 0.0}, sim);
    double ymax = -INFINITY;
    for (const TrajectorySample& s : run.samples)
      if (s.t > 0.9 * T) ymax = std::max(ymax, s.y);
    BOOST_TEST(ymax < q.V);  // the cycle never reaches the belt speed: NM
    const double error = std::abs(ymax - r) / r;
    BOOST_TEST_MESSAGE("Gaussian Hopf + " << eps << ": simulated amplitude " << ymax << ", normal form " << r << ", relative error " << error);
    BOOST_TEST(error < 0.5 * eps, "eps " << eps << ": simulated " << ymax << ", predicted " << r);
    BOOST_TEST(error < previous_error);  // first order: the prediction improves towards V_H
    previous_error = error;
  }
}

BOOST_AUTO_TEST_CASE(no_steady_sliding_says_why) {
  Parameters forced = belt();
  forced.A0 = 1.0;
  BOOST_TEST(no_steady_sliding(forced).value_or("").find("forced") != std::string::npos);
  Parameters rest = belt();
  rest.V = 0.0;
  BOOST_TEST(no_steady_sliding(rest).value_or("").find("at rest") != std::string::npos);
  // A softening spring too weak to hold the friction force near x = 0 balances it only beyond
  // its barrier, where the stiffness c + 3 cubic x² is negative: a saddle, never stable.
  Parameters soft = belt();
  soft.set(Param::cubic, -1.0);
  soft.domain[0].c = soft.domain[1].c = 0.1;  // c x - x^3 holds at most 2(c/3)^{3/2} ≈ 0.0122 near 0
  const SteadySliding e = steady_sliding(soft);
  BOOST_TEST(e.stiffness < 0.0);
  BOOST_TEST(!e.stable);
  BOOST_TEST(std::abs(0.1 * e.x - e.x * e.x * e.x + e.friction) < 1e-12);
  BOOST_TEST(e.eigenvalues[0].real() > 0.0);
  BOOST_TEST(e.eigenvalues[0].imag() == 0.0);
}

// Forced NM on a linear domain is the exact forced response, derived by hand: in Ω2
// x_p = -b2/c + X cos(Ωt - θ), X = A0/√((c - Ω²)² + (2dΩ)²), θ = atan2(2dΩ, c - Ω²); its
// multipliers are exp((-d ± i√(c - d²)) 2π/Ω). Above Ω = 90.33 the paper's scene (d2 = 0) has
// only this motion: undamped, so neutral, never called stable.
BOOST_AUTO_TEST_CASE(forced_nm_on_a_linear_domain_is_the_exact_forced_response) {
  for (double d : {0.0, 0.5}) {
    Parameters p = Parameters::paper();
    p.omega = 100.0;
    p.domain[1].d = d;
    const double c = p.domain[1].c, W = p.omega, A0 = p.A0, b2 = p.domain[1].b;
    const double X = A0 / std::hypot(c - W * W, 2.0 * d * W), theta = std::atan2(2.0 * d * W, c - W * W);
    const NoContactOrbit o = solve_no_contact(p);
    BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
    BOOST_TEST(o.domain == 2);
    BOOST_TEST(std::abs(o.start[0] - (-b2 / c + X * std::cos(theta))) < 1e-12);
    BOOST_TEST(std::abs(o.start[1] - X * W * std::sin(theta)) < 1e-12);
    BOOST_TEST(std::abs(o.period - kTwoPi / W) < 1e-15);
    const double modulus = std::exp(-d * kTwoPi / W);
    BOOST_TEST(std::abs(std::abs(o.stability.eigenvalues[0]) - modulus) < 1e-12);
    BOOST_TEST(std::abs(std::abs(o.stability.eigenvalues[1]) - modulus) < 1e-12);
    BOOST_TEST(o.neutral == (d == 0.0));
    BOOST_TEST(o.stability.stable == (d > 0.0));
    BOOST_TEST(o.closest.g > 0.0);  // y stays below V = 1: X Ω ≈ 0.9
  }
  // At Ω = 4 the domain's forced response crosses y = V: no NM orbit, and it says so.
  const NoContactOrbit o = solve_no_contact(Parameters::paper());
  BOOST_TEST(!o.ok());
  BOOST_TEST((o.status == NoContactStatus::touches));
  BOOST_TEST(o.reason.find("reaches y = V") != std::string::npos, o.reason);
}

// Unforced NM cycles, stable (supercritical Gaussian law) and unstable (subcritical exponential),
// each simulated for one period from its section point: the simulator returns to it.
BOOST_AUTO_TEST_CASE(unforced_nm_cycles_close_under_the_simulator) {
  Parameters gauss = belt();
  gauss.delta = 2.0;
  gauss.domain[0].d = gauss.domain[1].d = 0.25 * std::exp(-0.25);
  gauss.V = 0.52;
  Parameters expo = belt();
  expo.V = 1.65;
  for (const auto& [p, stable] : {std::pair{gauss, true}, std::pair{expo, false}}) {
    const NoContactOrbit o = solve_no_contact(p);
    BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
    BOOST_TEST(o.stability.stable == stable);
    BOOST_TEST(o.stability.count == 1);
    BOOST_TEST(std::abs(*o.stability.trivial - 1.0) < 1e-7);
    SimulateOptions sim;
    sim.periods = o.period / run_period(p);
    sim.min_quiet_periods = 1.0;
    const SimulationResult r = simulate(p, State{o.start[0], o.start[1], 0.0}, sim);
    BOOST_TEST(r.points.empty());  // it never reaches y = V
    BOOST_TEST(std::abs(r.final_state.x - o.start[0]) < 1e-7, r.final_state.x << " vs " << o.start[0]);
    BOOST_TEST(std::abs(r.final_state.y - o.start[1]) < 1e-7, r.final_state.y << " vs " << o.start[1]);
  }
}

// The whole diagram in V: sliding → Hopf (at ln 5) → NM → grazing → stick-slip 20, whose stick
// vanishes at the same grazing; the simulator from rest settles on 20 just below it and on
// steady sliding just above.
BOOST_AUTO_TEST_CASE(self_excited_atlas_links_sliding_hopf_nm_grazing_and_stick_slip) {
  const Parameters p = belt();
  SelfExcitedOptions o;
  o.from = 0.2;
  o.to = 3.0;
  const SelfExcitedAtlas a = map_self_excited(p, o);
  BOOST_REQUIRE(a.sliding.events.size() == 1u);
  BOOST_TEST(std::abs(a.sliding.events[0].value - std::log(5.0)) < 1e-10);
  BOOST_REQUIRE(a.cycles.size() == 1u);
  const NoContactBranch& nm = a.cycles[0];
  BOOST_REQUIRE(nm.ends.size() == 2u);
  BOOST_TEST((nm.ends[0].kind == NoContactEndKind::hopf));
  BOOST_TEST(std::abs(nm.ends[0].value - std::log(5.0)) < 1e-10);
  BOOST_TEST((nm.ends[1].kind == NoContactEndKind::grazing));
  BOOST_TEST(nm.ends[1].beyond == "20");
  const double Vg = nm.ends[1].value;
  BOOST_TEST(nm.ends[1].bracket < 1e-9);
  BOOST_REQUIRE(a.stick_slip.size() == 1u);
  const Branch& ss = a.stick_slip[0];
  BOOST_TEST(ss.structure.str() == "20");
  BOOST_TEST(std::abs(ss.high() - Vg) < 1e-8, ss.high() << " vs " << Vg);
  BOOST_TEST(std::abs(ss.low() - 0.2) < 1e-12);
  BOOST_TEST(ss.unstable.empty());  // a stick makes the multiplier 0
  // Its stick vanishes where NM grazes, and the NM cycle lies on the branch's own side (V < Vg):
  // the solution curve turns back as NM, which is said so, not that NM lies beyond.
  const BranchEnd* up = ss.end(Direction::up);
  BOOST_REQUIRE(up);
  BOOST_TEST((up->event.kind == EventKind::stick_vanishing));
  BOOST_TEST(up->event.beyond_no_contact);
  BOOST_TEST(up->event.detail.find("NM continues the solution curve back") != std::string::npos, up->event.detail);
  // The period falls as the belt speeds up (the stick shortens).
  BOOST_TEST(ss.points.front().period > ss.points.back().period);
  for (double side : {-1.0, 1.0}) {
    Parameters q = p;
    q.V = Vg + side * 1e-2;
    const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, SimulateOptions{});
    if (side < 0) {
      BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
      BOOST_TEST(Structure::from_maps(r.steady.maps, r.steady.periods).str() == "20");
    } else {
      BOOST_TEST((r.steady.kind == SteadyKind::no_contact));  // settles on steady sliding
      BOOST_TEST(std::abs(r.final_state.y) < 1e-3);
    }
  }
}

// Issue 26, item 4: on random unforced exponential belts near their closed-form Hopf point
// V_H = vs ln((s - b)/(2 d vs)) (both sides, so cycles and their absence both occur), solve NM
// never returns the steady-sliding equilibrium as a cycle; every cycle it returns has its trivial
// multiplier 1 and the simulator, from its section point, comes back to it after one period.
BOOST_AUTO_TEST_CASE(unforced_nm_solve_returns_only_closed_cycles_never_the_equilibrium) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cycles = 0, refused = 0;
  for (int i = 0; i < 24; ++i) {
    Parameters p = belt();
    const double b = 0.3 + 0.7 * u(rng), s = b + 0.2 + 0.8 * u(rng), vs = 0.3 + 1.5 * u(rng), d = 0.01 + 0.05 * u(rng);
    p.set(Param::b, b);
    p.set(Param::s, s);
    p.vs = vs;
    p.domain[0].d = p.domain[1].d = d;
    p.domain[0].c = 0.5 + 1.5 * u(rng);
    p.domain[1].c = 0.5 + 1.5 * u(rng);
    const double VH = vs * std::log((s - b) / (2.0 * d * vs));
    if (!(VH > 0.1)) continue;
    p.V = VH * (0.5 + u(rng));
    const NoContactOrbit o = solve_no_contact(p);
    if (o.status == NoContactStatus::equilibrium || o.status == NoContactStatus::unclosed) {
      ++refused;
      BOOST_TEST(o.reason.find("no cycle") != std::string::npos, o.reason);
      continue;
    }
    BOOST_TEST_MESSAGE("V = " << p.V << " (V_H = " << VH << "): " << no_contact_status_name(o.status) << ": " << o.reason);
    if (!o.ok()) continue;
    ++cycles;
    const double x_star = steady_sliding(p).x;
    BOOST_TEST(o.displacement_amplitude > 1e-6, "V = " << p.V << ": amplitude " << o.displacement_amplitude);
    BOOST_TEST(std::abs(o.start[0] - x_star) > 1e-6, "V = " << p.V << ": x0 " << o.start[0] << " at x* " << x_star);
    BOOST_REQUIRE(o.stability.trivial.has_value());
    BOOST_TEST(std::abs(*o.stability.trivial - 1.0) < 1e-6, "V = " << p.V << ": trivial multiplier " << *o.stability.trivial);
    SimulateOptions sim;
    sim.periods = o.period / run_period(p);
    sim.min_quiet_periods = 1.0;
    const SimulationResult r = simulate(p, State{o.start[0], o.start[1], 0.0}, sim);
    BOOST_TEST(r.points.empty());
    BOOST_TEST(std::abs(r.final_state.x - o.start[0]) < 1e-6, "V = " << p.V << ": " << r.final_state.x << " vs " << o.start[0]);
    BOOST_TEST(std::abs(r.final_state.y - o.start[1]) < 1e-6, "V = " << p.V << ": " << r.final_state.y << " vs " << o.start[1]);
  }
  BOOST_TEST_MESSAGE("NM on random belts: " << cycles << " cycles, " << refused << " refused");
  BOOST_TEST(cycles > 0);
  // Since unforced flows hold the phase, Newton from the normal-form seed reaches the cycle on
  // every draw that has one, so no draw is refused; the issue's scene below still is.
  // The issue's scene, far from its Hopf point: Newton's root is x0 = x*, the equilibrium.
  Parameters q = belt();
  q.set(Param::b, 0.5215215759885139);
  q.set(Param::s, 0.5917575904139112);
  q.vs = 2.074265177971989;
  q.domain[0].d = q.domain[1].d = 0.14205510390561615;
  q.domain[0].c = 1.9606558359715673;
  q.domain[1].c = 1.4660799996814051;
  q.V = 0.742191853789108;
  const NoContactOrbit o = solve_no_contact(q);
  BOOST_TEST(!o.ok());
  BOOST_TEST((o.status == NoContactStatus::equilibrium || o.status == NoContactStatus::unclosed), o.reason);
}

namespace {
// The paper's scene's NM orbit at Ω = 95 continued in Ω up to 1e8 (and down to `lower`, if given).
NoContactBranch forced_nm_branch(const Parameters& p, std::optional<double> lower) {
  Parameters q = p;
  q.omega = 95.0;
  const NoContactOrbit o = solve_no_contact(q);
  BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
  NoContactBranchOptions bo;
  bo.param = Param::omega;
  bo.lower_bound = lower;
  bo.upper_bound = 1e8;
  return continue_no_contact(NoContactSystem(q, o.domain), o.z, bo);
}
}  // namespace

// Issue 26, item 7: a forced NM branch in Ω up to 1e8 (the paper's scene, A0 = 90: the velocity
// amplitude A0/Ω never vanishes) ends by no Hopf point and names no sliding beyond; its points
// are the linear oscillator's steady state x = -b2/c + X cos(Ωt - θ), X = A0/|c - Ω²| (d2 = 0).
BOOST_AUTO_TEST_CASE(forced_nm_branch_to_large_omega_has_no_hopf_end_and_is_the_forced_response) {
  const Parameters p = Parameters::paper();
  const NoContactBranch br = forced_nm_branch(p, 95.0);
  BOOST_REQUIRE(br.ok);
  for (const NoContactEnd& e : br.ends) {
    BOOST_TEST((e.kind != NoContactEndKind::hopf), "end at " << e.value << ": " << e.detail);
    BOOST_TEST(e.beyond != "sliding");
  }
  BOOST_TEST(br.points.back().value > 5000.0);
  const double c = p.domain[1].c, b2 = p.domain[1].b;
  for (std::size_t i = 0; i < br.points.size(); i += std::max<std::size_t>(1, br.points.size() / 8)) {
    const NoContactPoint& q = br.points[i];
    const double W = q.value, X = p.A0 / (c - W * W);  // θ = 0 for d = 0; X < 0 above resonance
    BOOST_TEST(std::abs(q.orbit.start[0] - (-b2 / c + X)) < 1e-9, "Omega " << W);
    BOOST_TEST(std::abs(q.orbit.start[1]) < 1e-9 * (1.0 + std::abs(X) * W), "Omega " << W);
  }
}

// Issue 26, item 7: the same branch reaches its bound 1e8 (it ended at its step limit near
// 9e3, 2000 steps of a fixed amount of Ω): Ω is followed in log Ω, a factor a step; the orbit at
// the bound is the forced response there.
BOOST_AUTO_TEST_CASE(forced_nm_branch_reaches_omega_1e8) {
  const Parameters p = Parameters::paper();
  const NoContactBranch br = forced_nm_branch(p, std::nullopt);
  BOOST_REQUIRE(br.ok);
  BOOST_REQUIRE_EQUAL(br.ends.size(), 2u);
  BOOST_TEST((br.ends[1].kind == NoContactEndKind::bound), "the up end: " << no_contact_end_name(br.ends[1].kind) << " at " << br.ends[1].value);
  BOOST_TEST(std::abs(br.ends[1].value - 1e8) <= 1e-6);
  BOOST_TEST((br.ends[0].kind == NoContactEndKind::grazing));  // at 90.33, as without the log
  const NoContactPoint& last = br.points.back();
  const double c = p.domain[1].c, X = p.A0 / (c - last.value * last.value);
  BOOST_TEST(std::abs(last.orbit.start[0] - (-p.domain[1].b / c + X)) < 1e-9);
}

// Issue 26, item 16: a range that runs downwards gives the same Hopf point (ln 5, by hand) as
// the upward one.
BOOST_AUTO_TEST_CASE(sliding_branch_over_a_reversed_range_locates_the_same_hopf_point) {
  for (auto [from, to] : {std::pair{0.2, 3.0}, std::pair{3.0, 0.2}}) {
    SlidingOptions so;
    so.from = from;
    so.to = to;
    const SlidingBranch b = continue_sliding(belt(), so);
    BOOST_REQUIRE(b.events.size() == 1u);
    BOOST_TEST(std::abs(b.events[0].value - std::log(5.0)) < 1e-10, from << " to " << to);
    BOOST_TEST(b.points.front().value == from);
  }
}

// Issue 26, item 9: the paper's scene unforced (d2 = 0, constant friction) slides on a centre:
// eigenvalues ±i√c2, neither stable nor unstable.
BOOST_AUTO_TEST_CASE(steady_sliding_on_a_centre_is_neutral) {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  const SteadySliding e = steady_sliding(p);
  BOOST_TEST(e.eigenvalues[0].real() == 0.0);
  BOOST_TEST(std::abs(e.eigenvalues[0].imag() - std::sqrt(p.domain[1].c)) < 1e-12);
  BOOST_TEST(e.neutral);
  BOOST_TEST(!e.stable);
  BOOST_TEST(!steady_sliding(belt()).neutral);  // damped by 2d + b' != 0
}

// Issue 26, item 9: unforced with d2 = 0 and s2 = b2 (the paper's scene), a 20 orbit's flight
// leaves the stick tangentially on a centre's closed orbit and returns after one full turn,
// 2π/√c2 (by hand): the stick has no length, the orbit is degenerate and neutral, not stable.
BOOST_AUTO_TEST_CASE(stick_slip_orbit_whose_flight_is_a_centres_closed_orbit_is_degenerate_and_neutral) {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  const Orbit o = solve(Structure::parse("20"), p);
  BOOST_REQUIRE(o.status != OrbitStatus::not_converged);
  BOOST_TEST(std::abs(o.period - kTwoPi / std::sqrt(p.domain[1].c)) < 1e-4 * o.period, o.period);
  BOOST_TEST(o.degenerate);
  BOOST_TEST(o.degeneracy.find("centre") != std::string::npos, o.degeneracy);
  BOOST_TEST(o.neutral);
  BOOST_TEST(!o.stability.stable);
  // Static above kinetic: the flight leaves with a push, the orbit is isolated and stable.
  const Orbit q = solve(Structure::parse("02"), undamped(4.0));
  BOOST_TEST(!q.degenerate);
  BOOST_TEST(!q.neutral);
  BOOST_TEST(q.stability.stable);
}

// The rational belt of issue 26, items 9 and 10: d = 0.02, b = 0.8, s = 1.2, vs = 0.3.
namespace {
Parameters issue_rational_belt() {
  Parameters p = belt(SlipLaw::rational);
  p.domain[0].d = p.domain[1].d = 0.02;
  p.set(Param::b, 0.8);
  p.set(Param::s, 1.2);
  p.vs = 0.3;
  return p;
}
}  // namespace

// Issue 26, items 9 and 10: an unforced branch in V ends where the belt stops (V = 0, the valid
// set's end), named so, and never lists a point with V < 0 (the rational belt of the issue).
BOOST_AUTO_TEST_CASE(unforced_branch_in_v_ends_at_the_belt_stopping) {
  const Parameters p = issue_rational_belt();
  ContinuationOptions co;
  co.param = Param::V;
  co.direction = Direction::down;
  const Branch b = continue_branch(Structure::parse("20"), p, co);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  for (const BranchPoint& q : b.points) BOOST_TEST(q.value >= 0.0, "V = " << q.value);
  const BranchEnd* down = b.end(Direction::down);
  BOOST_REQUIRE(down);
  BOOST_TEST(down->event.value >= 0.0);
  BOOST_TEST(down->brief().find("valid set") != std::string::npos, down->brief());
}

// Issue 26, item 10: on the issue's rational belt (d = 0.02, b = 0.8, s = 1.2, vs = 0.3) the 20
// branch's stick vanishes where NM grazes; the two are linked (NM continues the solution curve
// back), as on the exponential belt, not left "not named".
BOOST_AUTO_TEST_CASE(rational_belt_links_the_stick_vanishing_to_the_nm_grazing) {
  const Parameters p = issue_rational_belt();
  SelfExcitedOptions o;
  o.from = 0.2;
  o.to = 3.0;
  const SelfExcitedAtlas a = map_self_excited(p, o);
  BOOST_REQUIRE(a.cycles.size() == 1u);
  BOOST_REQUIRE(a.cycles[0].ends.size() == 2u);
  BOOST_REQUIRE((a.cycles[0].ends[1].kind == NoContactEndKind::grazing));
  BOOST_REQUIRE(a.stick_slip.size() == 1u);
  const BranchEnd* up = a.stick_slip[0].end(Direction::up);
  BOOST_REQUIRE(up);
  BOOST_TEST((up->event.kind == EventKind::stick_vanishing));
  BOOST_TEST(std::abs(up->event.value - a.cycles[0].ends[1].value) < 1e-8);
  BOOST_TEST(up->event.beyond_no_contact);
  BOOST_TEST(up->event.detail.find("NM continues the solution curve back") != std::string::npos, up->event.detail);
}

// Issue 26, item 15: the shooting horizon of an unforced scene was 4 periods of the irrelevant
// Ω (at Ω = 1e6, 2.5e-5 time units: "the stick does not end within the horizon"), so a guess was
// refused there that Ω = 4 takes; now it is in free-oscillation periods, and the same guess
// gives the same orbit (the period does not depend on Ω) from the guess at both.
BOOST_AUTO_TEST_CASE(an_unforced_guess_is_shot_whatever_omega) {
  std::vector<double> periods;
  for (double omega : {4.0, 1e6}) {
    Parameters p = belt();
    p.omega = omega;
    SolveOptions so;
    so.guess = Eigen::Vector2d(0.463, 0.0);  // the stick's start P0 of 20
    const Orbit o = solve(Structure::parse("20"), p, so);
    BOOST_REQUIRE_MESSAGE(o.ok(), "omega " << omega << ": " << o.reason);
    BOOST_TEST((o.seed == SeedKind::guess), "omega " << omega);
    periods.push_back(o.period);
  }
  BOOST_TEST(std::abs(periods[0] - periods[1]) <= 1e-9 * periods[0]);
}
