// Periodic orbits of n-DOF systems (solvers/system_orbit): the equations on the switching points,
// their Newton solve, the monodromy with the saltation matrices and the admissibility, checked by
// routes that share none of it: the one-mass solve (its own closed forms, Eqs. 62-65) for n = 1,
// the harmonic response and free decay of a decoupled second mass, and the simulator (which never
// uses these equations) from the solved start, unperturbed and perturbed.
#define BOOST_TEST_MODULE system_orbit
#include <Eigen/Dense>
#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "reference_tables.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/scene.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/system_orbit.hpp"
#include "stickslip/system_simulator.hpp"

using namespace stickslip;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double reduced(double phase) {
  const double r = std::fmod(phase, kTwoPi);
  return r < 0.0 ? r + kTwoPi : r;
}
double phase_gap(double a, double b) {
  const double d = std::abs(reduced(a) - reduced(b));
  return std::min(d, kTwoPi - d);
}

// The one-mass word as letters of one contact, in application order.
std::vector<JointDomain> letters(const std::vector<int>& maps) {
  std::vector<JointDomain> w;
  for (int m : maps) w.push_back(JointDomain{m});
  return w;
}

// The largest distance between two multiplier sets (each matched to its nearest).
double multiplier_gap(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  BOOST_REQUIRE_EQUAL(a.size(), b.size());
  double worst = 0.0;
  for (const auto& z : a) {
    auto it = std::min_element(b.begin(), b.end(), [&](auto p, auto q) { return std::abs(p - z) < std::abs(q - z); });
    worst = std::max(worst, std::abs(*it - z));
    b.erase(it);
  }
  return worst;
}

// The seed moved off the orbit (every x, v and phase by `by`), so that Newton has work to do.
std::vector<SystemSwitchingPoint> off(std::vector<SystemSwitchingPoint> pts, double by) {
  for (SystemSwitchingPoint& q : pts) {
    q.x.array() += by;
    q.v.array() += by;
    q.phase += by;
  }
  return pts;
}

SystemState state_of(const SystemSwitchingPoint& p) { return SystemState{p.x, p.v, p.phase}; }

SystemState default_start(const LinearSystem&, const SystemScene& sc) { return sc.initial(); }

// The largest relative gap of x and v between two states, and of their phases by 2πN.
double state_gap(const SystemSwitchingPoint& a, const SystemSwitchingPoint& b, double dphase) {
  const double dx = ((a.x - b.x).array().abs() / (1.0 + a.x.array().abs())).maxCoeff();
  const double dv = ((a.v - b.v).array().abs() / (1.0 + a.v.array().abs())).maxCoeff();
  return std::max({dx, dv, std::abs(b.phase - a.phase - dphase)});
}

// The one-mass orbit's point matching the n-DOF point (same map, nearest phase).
const OrbitPoint& matching(const Orbit& o, int map, double phase) {
  const OrbitPoint* best = nullptr;
  for (const OrbitPoint& q : o.points)
    if (q.map == map && (!best || phase_gap(q.phase, phase) < phase_gap(best->phase, phase))) best = &q;
  BOOST_REQUIRE(best);
  return *best;
}

struct PaperCase {
  std::string name;
  Parameters p;
  State start;
};

std::vector<PaperCase> paper_cases() {
  std::vector<PaperCase> out;
  for (double omega : {2.0, 30.0, 60.0, 85.0}) {  // Table 1: 0201, 21, 201, 20
    Parameters p = Parameters::paper();
    p.omega = omega;
    out.push_back({"default at omega " + std::to_string(omega), p, State{0.0, p.V, 0.0}});
  }
  for (const auto& row : reference::table2()) out.push_back({"Table 2 " + row.figure, row.params, State{row.x, row.params.V, row.phase}});
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(one_mass_as_a_system_has_the_one_mass_orbit_and_multipliers) {
  // n = 1: the n-DOF solve (seeded by the n-DOF simulator) and the one-mass solve (seeded by the
  // one-mass simulator) give the same switching points and multipliers to 1e-10.
  int compared = 0;
  for (const PaperCase& c : paper_cases()) {
    SimulateOptions so;
    const SimulationResult sim = simulate(c.p, c.start, so);
    if (sim.steady.kind != SteadyKind::periodic) continue;
    const Structure st = Structure::from_maps(sim.steady.maps, sim.steady.periods);
    const Orbit one = solve(st, c.p);
    if (!one.ok()) continue;
    const LinearSystem sys = LinearSystem::one_mass(c.p);
    const SystemSeed seed = seed_by_simulation(sys, SystemState{Eigen::VectorXd::Constant(1, c.start.x), Eigen::VectorXd::Constant(1, c.start.y), c.start.phase}, {}, 0);
    BOOST_REQUIRE_MESSAGE(!seed.points.empty(), c.name << ": " << seed.why);
    BOOST_TEST(seed.periods == sim.steady.periods, c.name);
    const SystemOrbit o = solve_system_orbit(sys, seed.word, seed.periods, off(seed.points, 1e-3));
    BOOST_TEST(o.iterations >= 2);
    BOOST_TEST_REQUIRE(o.converged, c.name << ": " << o.reason);
    BOOST_TEST(o.admissible, c.name << ": " << o.reason);
    double gap = 0.0;
    for (const SystemSwitchingPoint& q : o.points) {
      const OrbitPoint& r = matching(one, q.domain[0], q.phase);
      gap = std::max({gap, std::abs(q.x[0] - r.x), phase_gap(q.phase, r.phase)});
      BOOST_TEST(q.v[0] == c.p.V);
    }
    std::vector<std::complex<double>> mu1(one.stability.eigenvalues.begin(), one.stability.eigenvalues.end());
    const double mgap = multiplier_gap(o.eigenvalues, mu1);
    BOOST_TEST_MESSAGE(c.name << ": " << st.str() << ", point gap " << gap << ", multiplier gap " << mgap << ", |mu|max "
                              << o.spectral_radius << ", " << o.iterations << " Newton steps");
    BOOST_TEST(gap <= 1e-10, c.name);
    BOOST_TEST(mgap <= 1e-10, c.name);
    BOOST_TEST(o.stable == one.stability.stable, c.name);
    ++compared;
  }
  BOOST_TEST(compared >= 8);
}

BOOST_AUTO_TEST_CASE(a_decoupled_second_mass_adds_its_harmonic_response_and_free_decay) {
  // Mass 2 (2 x'' + 0.3 x' + 7 x = 5 cos Ωt, no contact) rides on its harmonic response, and adds
  // the multipliers e^{λ T} of its free decay (2 λ² + 0.3 λ + 7 = 0, T = 2πN/Ω) to mass 1's.
  for (double omega : {2.0, 30.0}) {
    Parameters p = Parameters::paper();
    p.omega = omega;
    const SimulationResult sim = simulate(p, State{0.0, p.V, 0.0});
    BOOST_REQUIRE((sim.steady.kind == SteadyKind::periodic));
    const Orbit one = solve(Structure::from_maps(sim.steady.maps, sim.steady.periods), p);
    BOOST_REQUIRE(one.ok());
    const LinearSystem base = LinearSystem::one_mass(p);
    LinearSystem s;
    s.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
    for (int a = 0; a < 2; ++a) {
      s.damping[a] = Eigen::Vector2d(base.damping[a](0, 0), 0.3).asDiagonal();
      s.stiffness[a] = Eigen::Vector2d(base.stiffness[a](0, 0), 7.0).asDiagonal();
    }
    s.forcing = Eigen::Vector2d(base.forcing[0], 5.0);
    s.omega = omega;
    s.contacts = base.contacts;
    // The harmonic response X e^{iΩt}: X = 5 / (7 − 2Ω² + 0.3 iΩ); the run starts mass 2 on it.
    const std::complex<double> X = 5.0 / std::complex<double>(7.0 - 2.0 * omega * omega, 0.3 * omega);
    const SystemState start{Eigen::Vector2d(0.0, X.real()), Eigen::Vector2d(p.V, (std::complex<double>(0.0, omega) * X).real()), 0.0};
    const SystemSeed seed = seed_by_simulation(s, start, {}, 0);
    BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
    const SystemOrbit o = solve_system_orbit(s, seed.word, seed.periods, off(seed.points, 1e-3));
    BOOST_TEST(o.iterations >= 2);
    BOOST_TEST_REQUIRE(o.converged, o.reason);
    BOOST_TEST(o.admissible, o.reason);
    double gap = 0.0;
    for (const SystemSwitchingPoint& q : o.points) {
      const OrbitPoint& r = matching(one, q.domain[0], q.phase);
      const std::complex<double> e = std::exp(std::complex<double>(0.0, q.phase));
      gap = std::max({gap, std::abs(q.x[0] - r.x), phase_gap(q.phase, r.phase), std::abs(q.x[1] - (X * e).real()),
                      std::abs(q.v[1] - (std::complex<double>(0.0, omega) * X * e).real())});
    }
    std::vector<std::complex<double>> mu(one.stability.eigenvalues.begin(), one.stability.eigenvalues.end());
    const double T = kTwoPi * seed.periods / omega;
    const std::complex<double> root = std::sqrt(std::complex<double>(0.09 - 56.0, 0.0));
    for (double sign : {1.0, -1.0}) mu.push_back(std::exp((-0.3 + sign * root) / 4.0 * T));
    const double mgap = multiplier_gap(o.eigenvalues, mu);
    BOOST_TEST_MESSAGE("omega " << omega << ": point gap " << gap << ", multiplier gap " << mgap);
    BOOST_TEST(gap <= 1e-10);
    BOOST_TEST(mgap <= 1e-10);
  }
}

BOOST_AUTO_TEST_CASE(the_examples_orbits_are_what_the_simulator_follows) {
  // Each example's orbit, solved from the simulator's steady state, is confirmed by the simulator
  // from the solved start: it comes back to it after N periods to 1e-9, and a perturbed start
  // approaches (or leaves) it at the rate of the largest multiplier.
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/" + name + ".toml");
    BOOST_REQUIRE(scene.several);
    const LinearSystem& s = scene.several->system;
    const SystemSeed seed = seed_by_simulation(s, default_start(s, *scene.several), {}, 0);
    BOOST_REQUIRE_MESSAGE(!seed.points.empty(), name << ": " << seed.why);
    const SystemOrbit o = solve_system_orbit(s, seed.word, seed.periods, off(seed.points, 1e-3));
    BOOST_TEST(o.iterations >= 2);
    BOOST_TEST_REQUIRE(o.converged, name << ": " << o.reason);
    BOOST_TEST(o.admissible, name << ": " << o.reason);
    BOOST_TEST(o.eigenvalues.size() == static_cast<std::size_t>(2 * s.dofs()));
    const std::size_t M = o.points.size();
    // From a point where a slipping contact arrives at w = 0 (the simulator, started exactly on a
    // stick's end, F = s to rounding, may hold the stick a moment longer).
    std::size_t j = 0;
    while (j + 1 < M && o.points[(j + M - 1) % M].domain[o.points[j].contact] == 0) ++j;
    const SystemSwitchingPoint& p0 = o.points[j];
    // Unperturbed: the simulator's point M after the start is the start again, N periods on.
    SimulateOptions so;
    so.periods = 3.0 * o.periods + 0.5;
    const SystemSimulation sim = simulate(s, state_of(p0), so);
    BOOST_REQUIRE(sim.points.size() > 3 * M);
    double gap = 0.0;
    for (std::size_t k = 0; k <= 3 * M; ++k) {
      const SystemSwitchingPoint& q = sim.points[k];
      const SystemSwitchingPoint& e = o.points[(j + k) % M];
      BOOST_TEST((q.domain == e.domain), name << ": segment " << k);
      gap = std::max(gap, state_gap(e, q, kTwoPi * o.periods * static_cast<double>((j + k) / M)));
    }
    BOOST_TEST_MESSAGE(name << ": " << joint_describe(o.word, o.periods) << ", " << o.iterations << " Newton steps, residual " << o.residual
                            << ", simulator gap " << gap << ", |mu|max " << o.spectral_radius);
    BOOST_TEST(gap <= 1e-9, name);
    // Perturbed: the deviation at the returns shrinks (grows) by the spectral radius per period,
    // measured over returns k1 < k2 where it is still well above rounding.
    SystemState pert = state_of(p0);
    const int dof = s.contacts[p0.contact].dof;
    pert.x[dof] += 1e-5;
    const int k2 = std::clamp(static_cast<int>(std::log(1e-5) / std::log(o.spectral_radius)), 6, 30), k1 = k2 / 3;
    so.periods = (k2 + 1.0) * o.periods + 0.5;
    const SystemSimulation ps = simulate(s, pert, so);
    std::vector<double> dev;
    for (std::size_t k = 0; k < ps.points.size(); k += M) {
      const SystemSwitchingPoint& q = ps.points[k];
      BOOST_REQUIRE_MESSAGE((q.domain == p0.domain), name << ": return " << k / M << " in " << joint_domain_text(q.domain));
      dev.push_back(std::max((q.x - p0.x).cwiseAbs().maxCoeff(), (q.v - p0.v).cwiseAbs().maxCoeff()));
    }
    BOOST_REQUIRE(dev.size() > static_cast<std::size_t>(k2));
    const double rate = std::pow(dev[k2] / dev[k1], 1.0 / (k2 - k1));
    std::string mus;
    for (const auto& m : o.eigenvalues) mus += " " + std::to_string(std::abs(m));
    BOOST_TEST_MESSAGE(name << ": deviation " << dev[k1] << " at return " << k1 << ", " << dev[k2] << " at " << k2 << ": rate " << rate
                            << " per period; |multipliers|" << mus);
    BOOST_TEST(std::abs(std::log(rate / o.spectral_radius)) < 0.1, name);
    BOOST_TEST(o.stable == (rate < 1.0), name);
  }
}

BOOST_AUTO_TEST_CASE(inadmissible_and_bad_words_are_refused_with_why) {
  // 21 exists for Ω in (3.540, 52.599) (Table 1); its root at Ω = 60, seeded from Ω = 50, is not
  // admissible, as the one-mass solve says too.
  Parameters p = Parameters::paper();
  p.omega = 50.0;
  const LinearSystem at50 = LinearSystem::one_mass(p);
  const SystemSeed seed = seed_by_simulation(at50, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0},
                                             joint_parse("21", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  BOOST_TEST(solve_system_orbit(at50, seed.word, 1, seed.points).admissible);
  p.omega = 60.0;
  const SystemOrbit o = solve_system_orbit(LinearSystem::one_mass(p), seed.word, 1, seed.points);
  BOOST_TEST_REQUIRE(o.converged, o.reason);
  BOOST_TEST(!o.admissible);
  BOOST_TEST(!o.reason.empty());
  BOOST_TEST_MESSAGE("21 at omega 60: " << o.reason);
  BOOST_TEST(!solve(Structure::parse("21"), p).ok());
  // Letters that differ in two contacts at once, and a word the simulation never follows.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  const LinearSystem& s = scene.several->system;
  const std::vector<JointDomain> two = joint_parse("[11][22]", 2);
  BOOST_CHECK_THROW(solve_system_orbit(s, two, 1, std::vector<SystemSwitchingPoint>(2)), InputError);
  const SystemSeed none = seed_by_simulation(s, default_start(s, *scene.several), joint_parse("[01][02]", 2), 1);
  BOOST_TEST(none.points.empty());
  BOOST_TEST(none.why.find("never follows") != std::string::npos, none.why);
}

BOOST_AUTO_TEST_CASE(an_orbit_of_two_contacts_followed_out_of_its_existence_is_refused) {
  // The two masses' orbit followed in Ω (each root seeding the next) until it is not admissible:
  // its reason names the condition, and the simulator, started on that root's first crossing
  // point, leaves the word within one period: it does not follow it.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  LinearSystem s = scene.several->system;
  const SystemSeed seed = seed_by_simulation(s, default_start(s, *scene.several), {}, 0);
  BOOST_REQUIRE(!seed.points.empty());
  for (double step : {0.02, -0.02}) {
    s.omega = scene.several->system.omega;
    std::vector<SystemSwitchingPoint> pts = seed.points;
    SystemOrbit o;
    for (int k = 0; k < 150; ++k) {
      o = solve_system_orbit(s, seed.word, seed.periods, pts);
      if (!o.converged || !o.admissible) break;
      pts = o.points;
      s.omega += step;
    }
    BOOST_TEST_MESSAGE("omega " << s.omega << ": " << (o.converged ? o.reason : "not converged: " + o.reason));
    BOOST_TEST_REQUIRE(o.converged, o.reason);
    BOOST_TEST_REQUIRE(!o.admissible);
    BOOST_TEST(o.reason.find("not admissible") == 0u);
    const std::size_t M = o.points.size();
    std::size_t j = 0;
    while (j + 1 < M && o.points[(j + M - 1) % M].domain[o.points[j].contact] == 0) ++j;
    SimulateOptions so;
    so.periods = 1.5 * o.periods;
    const SystemSimulation sim = simulate(s, state_of(o.points[j]), so);
    bool follows = sim.points.size() > M;
    for (std::size_t k = 0; follows && k <= M; ++k) follows = sim.points[k].domain == o.points[(j + k) % M].domain;
    BOOST_TEST(!follows, "the simulator follows the refused orbit at omega " << s.omega);
  }
}
