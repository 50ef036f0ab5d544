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
#include <iomanip>
#include <complex>
#include <numbers>

#include "reference_tables.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/scene.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/orbit_measures.hpp"
#include "stickslip/system_orbit.hpp"
#include "stickslip/system_orbit_measures.hpp"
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

namespace {

// The steady orbit of an example scene, solved from the simulator's points.
SystemOrbit example_orbit(const LinearSystem& s, const SystemScene& sc) {
  const SystemSeed seed = seed_by_simulation(s, sc.initial(), {}, 0);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  const SystemOrbit o = solve_system_orbit(s, seed.word, seed.periods, seed.points);
  BOOST_REQUIRE_MESSAGE(o.converged, o.reason);
  return o;
}

// The 21 orbit of the paper's oscillator at omega, as one contact, seeded by the simulator at 50
// (21 holds in (3.540, 52.599)), every force and the belt's speed scaled by `scale` (so that x
// and v scale by it exactly).
SystemOrbit scaled_21(double omega, double scale) {
  Parameters p = Parameters::paper();
  p.omega = 50.0;
  LinearSystem s = LinearSystem::one_mass(p);
  SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0}, joint_parse("21", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  s.omega = omega;
  s.forcing *= scale;
  for (Contact& c : s.contacts) c.V *= scale, c.b *= scale, c.s *= scale;
  for (SystemSwitchingPoint& q : seed.points) q.x *= scale, q.v *= scale;
  return solve_system_orbit(s, seed.word, 1, seed.points);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_orbit_jacobian_is_the_central_difference_of_the_residual) {
  // On each example: the closed-form Jacobian against central differences of the residual, at
  // the orbit and off it (every unknown moved by 1e-3), column by column relative to the
  // column's size: measured ~1e-9, asserted 1e-6.
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/" + name + ".toml");
    const LinearSystem& s = scene.several->system;
    const SystemOrbit o = example_orbit(s, *scene.several);
    const SystemOrbitEquations eq(s, o.word, o.periods);
    for (double shift : {0.0, 1e-3}) {
      const Eigen::VectorXd z = eq.unknowns(o.points).array() + shift;
      Eigen::VectorXd F, Fp, Fm;
      Eigen::MatrixXd J;
      eq.evaluate(z, F, &J);
      double worst = 0.0;
      for (int i = 0; i < eq.size(); ++i) {
        const double h = 1e-6 * std::max(1.0, std::abs(z[i]));
        Eigen::VectorXd zp = z, zm = z;
        zp[i] += h;
        zm[i] -= h;
        eq.evaluate(zp, Fp, nullptr);
        eq.evaluate(zm, Fm, nullptr);
        const Eigen::VectorXd fd = (Fp - Fm) / (2 * h);
        worst = std::max(worst, (fd - J.col(i)).cwiseAbs().maxCoeff() / (1.0 + J.col(i).cwiseAbs().maxCoeff()));
      }
      BOOST_TEST_MESSAGE(name << (shift ? " off the orbit" : " at the orbit") << ": Jacobian against central differences " << worst);
      BOOST_TEST(worst <= 1e-6, name);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_full_mass_matrix_has_the_multipliers_of_the_simulators_stroboscopic_map) {
  // Two masses with a full mass matrix (M12 = 0.4) on one belt: the monodromy's eigenvalues
  // against those of the central-difference Jacobian of the simulator's N-period stroboscopic map
  // (the simulator never uses the orbit's equations or its saltations), taken from a state
  // halfway through a segment in which every contact slips (no stick: the map is smooth there).
  // The two maps are similar (conjugate by the flow between the sections): equal spectra.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  LinearSystem s = scene.several->system;
  s.mass << 1.0, 0.4, 0.4, 2.0;
  s.validate();
  const SystemOrbit o = example_orbit(s, *scene.several);
  BOOST_TEST_REQUIRE(o.transversal, o.reason);
  std::size_t j = 0;
  while (j < o.points.size() && std::find(o.points[j].domain.begin(), o.points[j].domain.end(), 0) != o.points[j].domain.end()) ++j;
  BOOST_REQUIRE(j < o.points.size());
  const SystemOrbitEquations eq(s, o.word, o.periods);
  const LinearDomainFlow& f = eq.flow(o.points[j].domain);
  Eigen::VectorXd u0, u;
  f.augment(o.points[j].x, o.points[j].v, o.points[j].phase, u0);
  f.advance(u0, 0.5 * o.points[j].duration / s.omega, u);
  const SystemState mid{f.x(u), f.v(u), o.points[j].phase + 0.5 * o.points[j].duration};
  SimulateOptions so;
  so.periods = o.periods;
  const int n = s.dofs();
  auto strobe = [&](const SystemState& st) {
    const SystemSimulation sim = simulate(s, st, so);
    Eigen::VectorXd y(2 * n);
    y << sim.final_state.x, sim.final_state.v;
    return y;
  };
  Eigen::VectorXd y0(2 * n);
  y0 << mid.x, mid.v;
  BOOST_TEST((strobe(mid) - y0).cwiseAbs().maxCoeff() <= 1e-9);  // the orbit closes in the simulator
  Eigen::MatrixXd P(2 * n, 2 * n);
  for (int i = 0; i < 2 * n; ++i) {
    const double h = 1e-6 * (1.0 + std::abs(y0[i]));
    SystemState a = mid, b = mid;
    (i < n ? a.x[i] : a.v[i - n]) += h;
    (i < n ? b.x[i] : b.v[i - n]) -= h;
    P.col(i) = (strobe(a) - strobe(b)) / (2 * h);
  }
  const Eigen::VectorXcd ev = P.eigenvalues();
  const double gap = multiplier_gap(o.eigenvalues, std::vector<std::complex<double>>(ev.data(), ev.data() + ev.size()));
  BOOST_TEST_MESSAGE("full mass matrix: " << joint_describe(o.word, o.periods) << ", |mu|max " << o.spectral_radius
                                          << ", multipliers against the simulator's stroboscopic map: " << gap);
  BOOST_TEST(gap <= 1e-5);
}

BOOST_AUTO_TEST_CASE(a_tangential_arrival_is_refused_as_non_transversal) {
  // 201 of the paper's oscillator ends at its flight vanishing, Ω = 80.2102325796 (the one-mass
  // continuation, located to 1e-13): the flight P1 leaves the stick with zero rate and arrives
  // back at y = V tangentially. There the saltation would divide by ~0: the orbit's stability is
  // refused as non-transversal, by name, and neither "stable" nor "unstable" is claimed.
  Parameters p = Parameters::paper();
  p.omega = 60.0;
  ContinuationOptions co;
  co.direction = Direction::up;
  co.tolerance = 1e-13;
  const Branch b = continue_branch(Structure::parse("201"), p, co);
  BOOST_REQUIRE(b.ok() && !b.ends.empty());
  BOOST_REQUIRE((b.ends[0].event.kind == EventKind::flight_vanishing));
  const double at = b.ends[0].event.value;
  LinearSystem s = LinearSystem::one_mass(p);
  SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, p.V), 0.0}, joint_parse("201", 1), 1);
  BOOST_REQUIRE_MESSAGE(!seed.points.empty(), seed.why);
  std::vector<SystemSwitchingPoint> pts = seed.points;
  SystemOrbit o;
  for (double omega : {70.0, 78.0, 80.0, 80.2, 80.21, at}) {  // each root seeding the next
    s.omega = omega;
    o = solve_system_orbit(s, seed.word, 1, pts);
    BOOST_REQUIRE_MESSAGE(o.converged, "omega " << omega << ": " << o.reason);
    pts = o.points;
  }
  BOOST_TEST_MESSAGE("201 at its flight vanishing, omega " << at << ": " << o.reason);
  for (double r : o.arrival_rates) BOOST_TEST_MESSAGE("  arrival rate " << r);
  BOOST_TEST(!o.transversal);
  BOOST_TEST(o.reason.find("non-transversal") != std::string::npos, o.reason);
  BOOST_TEST(o.eigenvalues.empty());
  BOOST_TEST(!o.stable);
  // Just below, at 80.2, the same orbit is transversal, with its multipliers.
  s.omega = 80.2;
  const SystemOrbit below = solve_system_orbit(s, seed.word, 1, pts);
  BOOST_TEST(below.transversal, below.reason);
  BOOST_TEST(below.eigenvalues.size() == 2u);
}

BOOST_AUTO_TEST_CASE(newton_reports_a_stall_above_the_tolerance_as_not_converged) {
  // A tolerance below the rounding floor of the equations cannot be met: Newton stalls, and says
  // so with the residual instead of calling it converged.
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-masses-one-belt.toml");
  const LinearSystem& s = scene.several->system;
  const SystemSeed seed = seed_by_simulation(s, scene.several->initial(), {}, 0);
  BOOST_REQUIRE(!seed.points.empty());
  SystemOrbitOptions oo;
  oo.tolerance = 1e-16;
  const SystemOrbit o = solve_system_orbit(s, seed.word, seed.periods, seed.points, oo);
  BOOST_TEST_MESSAGE("tolerance 1e-16: " << (o.converged ? "converged" : o.reason) << ", residual " << o.residual);
  BOOST_TEST(!o.converged);
  BOOST_TEST(o.reason.find("stalled") != std::string::npos, o.reason);
  BOOST_TEST(o.reason.find("above the tolerance") != std::string::npos, o.reason);
  // The default tolerance is met.
  BOOST_TEST(solve_system_orbit(s, seed.word, seed.periods, seed.points).converged);
}

BOOST_AUTO_TEST_CASE(seed_phases_are_reduced_to_one_period) {
  // A seed whose phases are a long run's (1000 periods on) gives the same orbit, its first phase
  // in [0, 2π).
  const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/two-belts.toml");
  const LinearSystem& s = scene.several->system;
  const SystemSeed seed = seed_by_simulation(s, scene.several->initial(), {}, 0);
  BOOST_REQUIRE(!seed.points.empty());
  std::vector<SystemSwitchingPoint> late = seed.points;
  for (SystemSwitchingPoint& q : late) q.phase += 1000 * kTwoPi + 0.25;  // not a whole number of turns from [0, 2π)
  const SystemOrbit a = solve_system_orbit(s, seed.word, seed.periods, seed.points), b = solve_system_orbit(s, seed.word, seed.periods, late);
  BOOST_TEST_REQUIRE((a.converged && b.converged));
  BOOST_TEST((b.points[0].phase >= 0.0 && b.points[0].phase < kTwoPi), b.points[0].phase);
  double gap = 0.0;
  for (std::size_t k = 0; k < a.points.size(); ++k) gap = std::max({gap, state_gap(a.points[k], b.points[k], 0.0) * 0 + phase_gap(a.points[k].phase, b.points[k].phase),
                                                                    (a.points[k].x - b.points[k].x).cwiseAbs().maxCoeff()});
  BOOST_TEST(gap <= 1e-10);
}

BOOST_AUTO_TEST_CASE(admissibility_tolerances_scale_with_the_quantities) {
  // The 21 orbit at Ω = 50 (admissible) and its root at 60 (not: outside Table 1's interval),
  // with every force and the belt's speed scaled by 1e-12 and 1e6, so that x and v scale exactly: each
  // keeps its verdict (an absolute tolerance near 1e-9 would pass the scaled-down root at 60).
  const SystemOrbit in1 = scaled_21(50.0, 1.0);
  for (double scale : {1.0, 1e-12, 1e6}) {
    const SystemOrbit in = scaled_21(50.0, scale), out = scaled_21(60.0, scale);
    // Newton's residual is relative to each equation's own size: the scaled root is the root scaled.
    double gap = 0.0;
    for (std::size_t k = 0; k < in.points.size(); ++k)
      gap = std::max({gap, std::abs(in.points[k].x[0] / scale - in1.points[k].x[0]) / (1.0 + std::abs(in1.points[k].x[0])),
                      phase_gap(in.points[k].phase, in1.points[k].phase)});
    BOOST_TEST(gap <= 1e-9, "scale " << scale);
    BOOST_TEST_REQUIRE(in.converged, "scale " << scale << ": " << in.reason);
    BOOST_TEST_REQUIRE(out.converged, "scale " << scale << ": " << out.reason);
    BOOST_TEST(in.admissible, "scale " << scale << ": " << in.reason);
    BOOST_TEST(!out.admissible, "scale " << scale);
    BOOST_TEST_MESSAGE("21 at omega 60 scaled by " << scale << ": " << out.reason);
  }
}

// Orbit measures (system_orbit_measures.hpp) by two routes that share none of its code: for
// n = 1, the one-mass orbit_measures of the one-mass solve (its own closed forms and stick map);
// for the examples, the simulator's dense samples over one period from the solved start.
BOOST_AUTO_TEST_CASE(orbit_measures_are_the_one_mass_ones_and_the_simulators) {
  int compared = 0;
  for (const PaperCase& c : paper_cases()) {
    const SimulationResult sim = simulate(c.p, c.start, SimulateOptions{});
    if (sim.steady.kind != SteadyKind::periodic) continue;
    const Orbit one = solve(Structure::from_maps(sim.steady.maps, sim.steady.periods), c.p);
    if (!one.ok()) continue;
    const OrbitMeasures m1 = orbit_measures(EquationSystem(one.structure, c.p), one.unknowns);
    const LinearSystem sys = LinearSystem::one_mass(c.p);
    const SystemSeed seed = seed_by_simulation(sys, SystemState{Eigen::VectorXd::Constant(1, c.start.x), Eigen::VectorXd::Constant(1, c.start.y), c.start.phase}, {}, 0);
    BOOST_REQUIRE(!seed.points.empty());
    const SystemOrbitEquations eq(sys, seed.word, seed.periods);
    const SystemOrbit o = solve_system_orbit(eq, seed.points);
    BOOST_REQUIRE(o.converged);
    const SystemOrbitMeasures m = system_orbit_measures(eq, o);
    const auto close = [&](double a, double b, const char* what) {
      BOOST_TEST(std::abs(a - b) <= 1e-8 * (1.0 + std::abs(b)), c.name << ": " << what << " " << std::setprecision(17) << a << " against " << b);
    };
    close(m.period, m1.period, "period");
    close(m.max_x[0], m1.max_x, "max |x|");
    close(m.max_v[0], m1.max_v, "max |x'|");
    close(m.amplitude[0], m1.amplitude, "amplitude");
    close(m.max_force[0], m1.max_force, "max force");
    // The one-mass dissipation is Simpson's rule on 256 samples a flight (1.8e-8 relative on Table
    // 2's 17d, whose flights are long); this one is exact, |Δx − V τ| b per slip.
    BOOST_TEST(std::abs(m.dissipated[0] - m1.dissipated) <= 1e-7 * m1.dissipated, c.name);
    close(m.stick_fraction[0], m1.stick_fraction, "stick fraction");
    ++compared;
  }
  BOOST_TEST(compared >= 8);
  for (const char* name : {"two-masses-one-belt", "three-block-chain", "two-belts"}) {
    const Scene scene = read_scene(std::string(STICKSLIP_EXAMPLES_DIR) + "/ndof/" + name + ".toml");
    const LinearSystem& s = scene.several->system;
    const SystemSeed seed = seed_by_simulation(s, default_start(s, *scene.several), {}, 0);
    BOOST_REQUIRE(!seed.points.empty());
    const SystemOrbitEquations eq(s, seed.word, seed.periods);
    const SystemOrbit o = solve_system_orbit(eq, seed.points);
    BOOST_REQUIRE(o.converged);
    const SystemOrbitMeasures m = system_orbit_measures(eq, o);
    SimulateOptions so;
    so.periods = o.periods;
    so.samples_per_period = 20000;
    const SystemSimulation sim = simulate(s, state_of(o.points[0]), so);
    const int n = s.dofs(), nc = static_cast<int>(s.contacts.size());
    Eigen::VectorXd xmax = Eigen::VectorXd::Constant(n, -1e300), xmin = -xmax, vmax = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd dissipated = Eigen::VectorXd::Zero(nc), stuck = Eigen::VectorXd::Zero(nc);
    for (std::size_t k = 0; k < sim.samples.size(); ++k) {
      const SystemSample& q = sim.samples[k];
      xmax = xmax.cwiseMax(q.x), xmin = xmin.cwiseMin(q.x), vmax = vmax.cwiseMax(q.v.cwiseAbs());
      if (k == 0) continue;
      const SystemSample& r = sim.samples[k - 1];
      const double dt = q.t - r.t;
      for (int i = 0; i < nc; ++i) {  // trapezoids of b |w|; a stick's samples count to its time
        const Contact& c = s.contacts[i];
        dissipated[i] += 0.5 * dt * c.b * (std::abs(q.v[c.dof] - c.V) + std::abs(r.v[c.dof] - c.V));
        stuck[i] += r.domain[i] == 0 ? dt : 0.0;
      }
    }
    const double T = sim.samples.back().t - sim.samples.front().t;
    BOOST_TEST(std::abs(T - m.period) < 1e-3 * m.period, name);
    for (int d = 0; d < n; ++d) {
      BOOST_TEST(std::abs(m.max_x[d] - std::max(xmax[d], -xmin[d])) <= 1e-6 * (1 + m.max_x[d]), name << " max |x" << d + 1 << "|");
      BOOST_TEST(std::abs(m.amplitude[d] - (xmax[d] - xmin[d])) <= 1e-6 * (1 + m.amplitude[d]), name << " amplitude " << d + 1);
      BOOST_TEST(std::abs(m.max_v[d] - vmax[d]) <= 1e-6 * (1 + m.max_v[d]), name << " max |v" << d + 1 << "|");
    }
    for (int i = 0; i < nc; ++i) {
      BOOST_TEST(std::abs(m.dissipated[i] - dissipated[i]) <= 1e-5 * (1 + m.dissipated[i]), name << " dissipated " << i + 1);
      BOOST_TEST(std::abs(m.stick_fraction[i] - stuck[i] / T) <= 2e-4, name << " stick fraction " << i + 1);
      if (m.stick_fraction[i] < 1.0) BOOST_TEST(m.max_force[i] >= s.contacts[i].b - 1e-12);
      BOOST_TEST(m.max_force[i] <= s.contacts[i].s * (1.0 + 1e-9), name << " max force " << i + 1);
    }
  }
}
