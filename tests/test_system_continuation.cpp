// Continuation of n-DOF orbits (solvers/system_continuation): the two masses' branch in Ω, its
// points and both sides of its ends confirmed by the simulator (which never uses the orbit's
// equations), and a decoupled second mass reproducing the one-mass branch of the paper's scene.
#define BOOST_TEST_MODULE system_continuation
#include <Eigen/Dense>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>

#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/scene.hpp"
#include "stickslip/system_continuation.hpp"
#include "stickslip/system_orbit.hpp"
#include "stickslip/system_simulator.hpp"

using namespace stickslip;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

SystemOrbit steady_orbit(const LinearSystem& s, const SystemState& start) {
  const SystemSeed seed = seed_by_simulation(s, start, {}, 0);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  const SystemOrbit o = solve_system_orbit(s, seed.word, seed.periods, seed.points);
  BOOST_REQUIRE_MESSAGE(o.converged && o.admissible, o.reason);
  return o;
}

SystemState state_of(const SystemSwitchingPoint& p) { return SystemState{p.x, p.v, p.phase}; }

// A point of the orbit where a slipping contact arrives at w = 0 (the simulator, started exactly
// on a stick's end, F = s to rounding, may hold the stick a moment longer).
std::size_t arrival(const SystemOrbit& o) {
  const std::size_t M = o.points.size();
  std::size_t j = 0;
  while (j + 1 < M && o.points[(j + M - 1) % M].domain[o.points[j].contact] == 0) ++j;
  return j;
}

// The simulator from the orbit's arrival point over 3 N periods: whether it follows the word
// there and comes back to the point after each N periods (to 1e-9).
bool simulator_follows(const LinearSystem& s, const SystemOrbit& o, double* gap = nullptr) {
  const std::size_t M = o.points.size(), j = arrival(o);
  SimulateOptions so;
  so.periods = 3.0 * o.periods + 0.5;
  const SystemSimulation sim = simulate(s, state_of(o.points[j]), so);
  if (sim.points.size() <= 3 * M) return false;
  double worst = 0.0;
  for (std::size_t k = 0; k <= 3 * M; ++k) {
    const SystemSwitchingPoint &q = sim.points[k], &e = o.points[(j + k) % M];
    if (q.domain != e.domain) return false;
    const double turns = kTwoPi * o.periods * static_cast<double>((j + k) / M);
    worst = std::max({worst, (q.x - e.x).cwiseAbs().maxCoeff() / (1.0 + e.x.cwiseAbs().maxCoeff()),
                      (q.v - e.v).cwiseAbs().maxCoeff() / (1.0 + e.v.cwiseAbs().maxCoeff()), std::abs(q.phase - e.phase - turns)});
  }
  if (gap) *gap = worst;
  return worst <= 1e-9;
}

// The simulated steady word at the parameter value, started from the orbit's arrival point.
std::string steady_word(LinearSystem s, const SystemParameter& p, double value, const SystemOrbit& o, double periods = 300) {
  p.set(s, value);
  SimulateOptions so;
  so.periods = periods;
  const SystemSimulation sim = simulate(s, state_of(o.points[arrival(o)]), so);
  return sim.steady.kind == SteadyKind::periodic ? joint_describe(sim.steady.maps, sim.steady.periods) : "not periodic";
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_two_masses_branch_in_omega_is_what_the_simulator_follows) {
  // The two masses' orbit continued both ways in Ω from 4: a few of its points confirmed by the
  // simulator (the orbit closes after N periods to 1e-9 on the same word), each end located to
  // 1e-10 and checked on both sides by the simulator: 1e-3 inside, its steady state is the
  // branch's word; 1e-2 beyond, it is not (and where the end names the word beyond, it is that).
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  const LinearSystem& s = scene.several->system;
  const SystemOrbit o = steady_orbit(s, scene.several->initial());
  const SystemParameter omega = system_parameter("omega", s);
  const SystemBranch b = continue_system_orbit(s, o, omega);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_TEST_MESSAGE(b.points.size() << " points, " << b.steps << " steps, " << b.event_solves << " event solves, " << b.time_ms << " ms");
  BOOST_REQUIRE(b.points.size() >= 10u);
  BOOST_REQUIRE(b.ends.size() == 2u);
  for (std::size_t k = 1; k + 1 < b.points.size(); k += b.points.size() / 4) {  // inside: the ends are on their events
    LinearSystem at = s;
    omega.set(at, b.points[k].value);
    double gap = 0.0;
    BOOST_TEST(simulator_follows(at, b.points[k].orbit, &gap), "omega " << b.points[k].value << ": gap " << gap);
  }
  const std::string word = joint_describe(o.word, o.periods);
  for (const SystemBranchEnd& e : b.ends) {
    BOOST_TEST_MESSAGE((e.direction == Direction::up ? "up" : "down") << ": " << e.event << " at " << e.value << " (" << e.bracket
                                                                       << "): " << e.detail << "; beyond: " << e.beyond);
    BOOST_TEST((e.event == "stick-onset" || e.event == "flight-vanishing" || e.event == "stick-vanishing" || e.event == "grazing"), e.event);
    BOOST_TEST(e.bracket <= 1e-10);
    const double sign = e.direction == Direction::up ? 1.0 : -1.0;
    const SystemOrbit& last = e.direction == Direction::up ? b.points.back().orbit : b.points.front().orbit;
    BOOST_TEST(steady_word(s, omega, e.value - 1e-3 * sign, last) == word, "inside the " << e.event);
    const std::string out = steady_word(s, omega, e.value + 1e-2 * sign, last);
    BOOST_TEST(out != word, "beyond the " << e.event);
    if (e.beyond.rfind("not named", 0) != 0) BOOST_TEST(e.beyond.rfind(out, 0) == 0u, "beyond: simulated " << out << ", named " << e.beyond);
  }
}

BOOST_AUTO_TEST_CASE(a_decoupled_second_mass_has_the_one_mass_branch) {
  // The paper's oscillator with a second mass coupled to nothing (2 x'' + 0.3 x' + 7 x = 5 cos Ωt,
  // no contact): the branch of 21 from Ω = 30 ends where the one-mass continuation (its own
  // equations, Eqs. 62-65, and events) ends it, both ends to 1e-8, by the same kind of event.
  Parameters p = Parameters::paper();
  p.omega = 30.0;
  const Branch one = continue_branch(Structure::parse("21"), p, ContinuationOptions{});
  BOOST_REQUIRE(one.ok());
  const LinearSystem base = LinearSystem::one_mass(p);
  LinearSystem s;
  s.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
  for (int a = 0; a < 2; ++a) {
    s.damping[a] = Eigen::Vector2d(base.damping[a](0, 0), 0.3).asDiagonal();
    s.stiffness[a] = Eigen::Vector2d(base.stiffness[a](0, 0), 7.0).asDiagonal();
  }
  s.forcing = Eigen::Vector2d(base.forcing[0], 5.0);
  s.omega = p.omega;
  s.contacts = base.contacts;
  const std::complex<double> X = 5.0 / std::complex<double>(7.0 - 2.0 * p.omega * p.omega, 0.3 * p.omega);
  const SystemOrbit o = steady_orbit(s, SystemState{Eigen::Vector2d(0.0, X.real()), Eigen::Vector2d(p.V, (std::complex<double>(0.0, p.omega) * X).real()), 0.0});
  BOOST_REQUIRE(joint_word(o.word) == "21");
  const SystemBranch b = continue_system_orbit(s, o, system_parameter("omega", s));
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_REQUIRE(b.ends.size() == 2u);
  for (const SystemBranchEnd& e : b.ends) {
    const BranchEnd* ref = one.end(e.direction);
    BOOST_REQUIRE(ref);
    BOOST_TEST_MESSAGE((e.direction == Direction::up ? "up" : "down") << ": " << e.event << " at " << e.value << ", one mass: "
                                                                       << end_name(*ref) << " at " << ref->event.value << " (gap "
                                                                       << std::abs(e.value - ref->event.value) << ")");
    BOOST_TEST(e.event == std::string(end_name(*ref)));
    BOOST_TEST(std::abs(e.value - ref->event.value) <= 1e-8);
  }
}

BOOST_AUTO_TEST_CASE(parameter_names) {
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-belts.toml");
  const LinearSystem& s = scene.several->system;
  BOOST_TEST(system_parameter("contact2.V", s).get(s) == -0.5);
  BOOST_TEST(system_parameter("V", s).get(s) == 1.0);
  BOOST_TEST(system_parameter("contact1.b", s).name() == "b");
  BOOST_TEST(system_parameter("contact2.s", s).name() == "contact2.s");
  BOOST_TEST(system_parameter("stiffness[1,2]", s).get(s) == -10.0);
  BOOST_TEST(system_parameter("mass[2]", s).name() == "mass[2]");
  BOOST_TEST(system_parameter("damping2[2,1]", s).name() == "damping2[2,1]");
  BOOST_TEST(system_parameter("forcing[2]", s).get(s) == 10.0);
  LinearSystem t = s;
  system_parameter("stiffness[1,2]", t).set(t, -7.0);
  BOOST_TEST((t.stiffness[0](1, 0) == -7.0 && t.stiffness[1](0, 1) == -7.0));
  for (const char* bad : {"contact3.V", "contact0.V", "contact2.x", "A0", "contact.V", "mass[3]", "stiffness[1,0]", "forcing[1,1]", "damping3[1,1]", "mass[]"})
    BOOST_CHECK_THROW(system_parameter(bad, s), InputError);
}


BOOST_AUTO_TEST_CASE(a_fold_ends_the_branch_where_the_one_mass_branch_turns) {
  // The one-mass fold case (d2 = -0.3, A0 = 20, b = 3: 201 from Ω = 2 turns back at Ω = 1.6535)
  // as a system of one mass: the branch ends there by a fold, at the one-mass continuation's
  // fold (its own equations and test) to 1e-8; the simulator 0.01 inside settles on 201, 0.01
  // beyond it does not.
  Parameters p = Parameters::paper();
  p.domain[1].d = -0.3;
  p.A0 = 20.0;
  p.set(Param::b, 3.0);
  p.omega = 2.0;
  ContinuationOptions co;
  co.direction = Direction::down;
  co.lower_bound = 0.3;
  const Branch one = continue_branch(Structure::parse("201"), p, co);
  BOOST_REQUIRE(one.ok());
  const Event* fold = nullptr;
  for (const Event& e : one.events)
    if (e.kind == EventKind::fold) fold = &e;
  BOOST_REQUIRE(fold);
  const LinearSystem s = LinearSystem::one_mass(p);
  const SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0}, joint_parse("201", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  const SystemOrbit o = solve_system_orbit(s, seed.word, 1, seed.points);
  BOOST_REQUIRE_MESSAGE(o.converged && o.admissible, o.reason);
  SystemContinuationOptions so;
  so.direction = Direction::down;
  const SystemParameter omega = system_parameter("omega", s);
  const SystemBranch b = continue_system_orbit(s, o, omega, so);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_REQUIRE(b.ends.size() == 1u);
  const SystemBranchEnd& e = b.ends[0];
  BOOST_TEST_MESSAGE("down: " << e.event << " at " << e.value << " (" << e.bracket << "); one mass: fold at " << fold->value);
  BOOST_TEST(e.event == "fold");
  BOOST_TEST(std::abs(e.value - fold->value) <= 1e-8);
  const SystemOrbit& last = b.points.front().orbit;
  BOOST_TEST(steady_word(s, omega, e.value + 0.01, last) == "201, N = 1");
  BOOST_TEST(steady_word(s, omega, e.value - 0.01, last) != "201, N = 1");
}

BOOST_AUTO_TEST_CASE(a_period_doubling_ends_the_branch_in_a_damping_entry) {
  // The one-mass period doubling (201 at Ω = 3, d1 = 1, d2 = 0, continued down in d2: a multiplier
  // through -1 at d2 = -1.38778) as a system of one mass in damping2[1,1] = 2 d2: the branch ends
  // there by a period doubling, at twice the one-mass continuation's d2 to 1e-8; the simulator
  // 0.06 beyond settles on an orbit of N = 2, 0.06 inside on 201 itself.
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  p.domain[1].d = 0.0;
  ContinuationOptions co;
  co.param = Param::d2;
  co.direction = Direction::down;
  co.lower_bound = -1.6;
  const Branch one = continue_branch(Structure::parse("201"), p, co);
  BOOST_REQUIRE(one.ok());
  const Event* pd = nullptr;
  for (const Event& e : one.events)
    if (e.kind == EventKind::period_doubling) pd = &e;
  BOOST_REQUIRE(pd);
  const LinearSystem s = LinearSystem::one_mass(p);
  const SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0}, joint_parse("201", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  const SystemOrbit o = solve_system_orbit(s, seed.word, 1, seed.points);
  BOOST_REQUIRE_MESSAGE(o.converged && o.admissible, o.reason);
  SystemContinuationOptions so;
  so.direction = Direction::down;
  const SystemParameter d2 = system_parameter("damping2[1,1]", s);
  const SystemBranch b = continue_system_orbit(s, o, d2, so);
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_REQUIRE(b.ends.size() == 1u);
  const SystemBranchEnd& e = b.ends[0];
  BOOST_TEST_MESSAGE("down: " << e.event << " at " << e.value << " (" << e.bracket << "); one mass: PD at 2 d2 = " << 2 * pd->value);
  BOOST_TEST(e.event == "period-doubling");
  BOOST_TEST(std::abs(e.value - 2 * pd->value) <= 1e-8);
  const SystemOrbit& last = b.points.front().orbit;
  BOOST_TEST(steady_word(s, d2, e.value + 0.06, last, 1500) == "201, N = 1");  // multipliers near -1 settle slowly
  const std::string beyond = steady_word(s, d2, e.value - 0.06, last, 1500);
  BOOST_TEST(beyond.find("N = 2") != std::string::npos, beyond);
}

BOOST_AUTO_TEST_CASE(the_valid_set_ends_a_branch_by_name) {
  // Mass 2's kinetic level b continued both ways: the orbit keeps its word from b = 0 to b = s = 5,
  // so both ends are the valid set's edges (b ≥ 0, b ≤ s), located to 1e-10 and named, not a
  // failing corrector.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  const LinearSystem& s = scene.several->system;
  const SystemBranch b = continue_system_orbit(s, steady_orbit(s, scene.several->initial()), system_parameter("contact2.b", s));
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_REQUIRE(b.ends.size() == 2u);
  for (const SystemBranchEnd& e : b.ends) {
    BOOST_TEST_MESSAGE(e.event << " at " << e.value << ": " << e.detail);
    BOOST_TEST(e.event == "range-end");
    const bool up = e.direction == Direction::up;
    BOOST_TEST(std::abs(e.value - (up ? 5.0 : 0.0)) <= 1e-10);
    BOOST_TEST(e.detail.find(up ? "b reaches s = 5" : "b reaches 0") == 0u, e.detail);
  }
}

BOOST_AUTO_TEST_CASE(the_paper_201_as_a_system_ends_where_the_one_mass_branch_ends) {
  // 201 of the paper's scene from Ω = 60: its stick vanishes at 52.598 (to 1e-8 of the one-mass
  // continuation) and its flight P1 at 80.210, where that flight leaves the stick and comes back
  // at zero rate: the roots are double there, so the end says it is good to ~1e-6 only (measured
  // 4e-7 from the one-mass value), not to its bracket.
  Parameters p = Parameters::paper();
  p.omega = 60.0;
  const Branch one = continue_branch(Structure::parse("201"), p, ContinuationOptions{});
  BOOST_REQUIRE(one.ok());
  const LinearSystem s = LinearSystem::one_mass(p);
  const SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0}, joint_parse("201", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  const SystemBranch b = continue_system_orbit(s, solve_system_orbit(s, seed.word, 1, seed.points), system_parameter("omega", s));
  BOOST_REQUIRE_MESSAGE(b.ok(), b.reason);
  BOOST_REQUIRE(b.ends.size() == 2u);
  for (const SystemBranchEnd& e : b.ends) {
    const BranchEnd* ref = one.end(e.direction);
    BOOST_REQUIRE(ref);
    BOOST_TEST_MESSAGE(e.event << " at " << e.value << ", one mass " << end_name(*ref) << " at " << ref->event.value << ": " << e.detail);
    BOOST_TEST(e.event == std::string(end_name(*ref)));
    const bool tangential = e.detail.find("tangential here") != std::string::npos;
    BOOST_TEST(tangential == (e.direction == Direction::up));
    BOOST_TEST(std::abs(e.value - ref->event.value) <= (tangential ? 1e-6 : 1e-8));
    BOOST_TEST(e.beyond.rfind(ref->event.next->describe(), 0) == 0u, e.beyond);
  }
}

BOOST_AUTO_TEST_CASE(kept_equations_equal_fresh_ones_bit_for_bit) {
  // The continuation's equations by parameter value (SystemEquationsCache): a value asked again
  // after others is not rebuilt while kept, and its flows, residual and Jacobian are those of
  // equations made fresh at that value, bit for bit; also after it was dropped and made again.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  const LinearSystem& s = scene.several->system;
  const SystemOrbit o = steady_orbit(s, scene.several->initial());
  const SystemParameter omega = system_parameter("omega", s);
  const SystemOrbitEquations at4(s, o.word, o.periods);
  const Eigen::VectorXd z = at4.unknowns(o.points);
  auto same = [&](const SystemOrbitEquations& a, double value) {
    LinearSystem q = s;
    omega.set(q, value);
    const SystemOrbitEquations fresh(q, o.word, o.periods);
    Eigen::VectorXd Fa, Ff;
    Eigen::MatrixXd Ja, Jf;
    a.evaluate(z, Fa, &Ja);
    fresh.evaluate(z, Ff, &Jf);
    bool eq = Fa == Ff && Ja == Jf;
    for (const JointDomain& d : o.word) {
      const LinearDomainFlow &fa = a.flow(d), &ff = fresh.flow(d);
      eq = eq && fa.generator() == ff.generator() && fa.exponential(0.37) == ff.exponential(0.37) &&
           fa.step_length() == ff.step_length() && fa.relative_velocity(0).c1 == ff.relative_velocity(0).c1;
    }
    return eq;
  };
  SystemEquationsCache kept(s, omega, o.word, o.periods, 3);
  const auto first = kept.at(4.0);
  BOOST_REQUIRE(first);
  Eigen::VectorXd F;
  first->evaluate(z, F, nullptr);  // its flows made at 4
  for (double v : {4.1, 3.9}) BOOST_REQUIRE(kept.at(v));
  BOOST_TEST(kept.at(4.0) == first);  // kept: the same equations, not rebuilt
  BOOST_TEST(kept.builds() == 3u);
  BOOST_TEST(same(*kept.at(4.0), 4.0));
  BOOST_TEST(same(*kept.at(4.1), 4.1));
  for (double v : {4.2, 4.3, 4.4}) BOOST_REQUIRE(kept.at(v));  // 4.0 dropped (3 kept)
  const auto again = kept.at(4.0);
  BOOST_TEST(kept.builds() == 7u);
  BOOST_TEST(same(*again, 4.0));
  BOOST_TEST(!kept.at(-1.0));  // Ω ≤ 0: no equations
}

BOOST_AUTO_TEST_CASE(a_step_over_a_fold_ends_at_the_fold_not_at_a_vanishing_beyond_it) {
  // The two masses' [02][22][21][01][02][12] (the steady state at Ω = 2.6) continued up: its
  // branch turns back in Ω (a saddle-node: a multiplier reaches 1) while its last stick still
  // lasts ~0.02 in phase; on the sheet beyond the fold that stick's duration passes 0. A step over
  // both once ended at the vanishing's value as bisected in Ω on the old sheet, named
  // stick-vanishing with a duration of 0.05. Checked by routes that are not the fold test: the
  // largest multiplier there, the simulator started on the orbit just inside (it stays) and just
  // beyond (it leaves the word), and Newton beyond (no admissible orbit of the word).
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  LinearSystem s = scene.several->system;
  const SystemParameter omega = system_parameter("omega", s);
  omega.set(s, 2.6);
  const SystemOrbit o = steady_orbit(s, scene.several->initial());
  const std::string word = joint_describe(o.word, o.periods);
  BOOST_REQUIRE_EQUAL(o.word.size(), 6u);
  SystemContinuationOptions co;
  co.direction = Direction::up;
  co.upper_bound = 3.0;
  const SystemBranch b = continue_system_orbit(s, o, omega, co);
  BOOST_REQUIRE_MESSAGE(b.ok() && b.ends.size() == 1u, b.reason);
  const SystemBranchEnd& e = b.ends.front();
  BOOST_TEST_MESSAGE(e.event << " at " << e.value << ": " << e.detail);
  BOOST_TEST(e.event == "fold", e.event << ": " << e.detail);
  const SystemOrbit& last = b.points.back().orbit;
  for (const SystemOrbitCheck& c : last.checks)  // whatever is named: no segment vanishes here
    if (c.condition == "duration") BOOST_TEST(c.margin * s.omega > 1e-3, c.detail);
  double mu = 0.0;
  for (const auto& m : last.eigenvalues) mu = std::max(mu, std::abs(m));
  BOOST_TEST(std::abs(mu - 1.0) < 1e-3, "largest multiplier " << mu);
  LinearSystem inside = s;
  omega.set(inside, e.value - 2e-5);
  const SystemOrbit near = solve_system_orbit(inside, o.word, o.periods, last.points);
  BOOST_REQUIRE(near.converged && near.admissible);
  BOOST_TEST(simulator_follows(inside, near));
  BOOST_TEST(steady_word(s, omega, e.value + 1e-3, last) != word);
  LinearSystem out = s;
  omega.set(out, e.value + 1e-4);
  const SystemOrbit beyond = solve_system_orbit(out, o.word, o.periods, last.points);
  BOOST_TEST(!(beyond.converged && beyond.admissible));
}
