// Periodic orbits of the paper's Table 2, solved from the paper's initial conditions and from
// nothing; checked against the independent simulator (which never uses the equations), against
// each other, and against the paper at its printed precision.
#define BOOST_TEST_MODULE solve
#include <boost/test/unit_test.hpp>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

#include "reference_tables.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/orbit_measures.hpp"
#include "stickslip/section.hpp"
#include "stickslip/stability.hpp"
#include "stickslip/equation_system.hpp"

using namespace stickslip;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

namespace {

double phase_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kTwoPi);
  return std::min(d, kTwoPi - d);
}

// The structure each Table 2 row really has (see test_simulator.cpp for the two the paper
// labels otherwise: 18d is (02)^2 01 just past a grazing, 21 is 2(01)^2 with a 0.0019 stick).
std::string true_structure(const reference::Table2Row& row) {
  if (row.figure == "18d") return "(02)^2 01";
  if (row.figure == "18c") return "2010";  // the printed point starts a stick, not the P1 that "0201" starts with
  if (row.figure == "21") return "20101";  // 2(01)^2, starting at the printed point
  return row.structure;
}

// A switching point where the simulator's own choice of map is robust: a stick's start (an open
// set), else a crossing.
std::size_t robust_start(const Structure& s) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.map(k) == 0) return k;
  return 0;
}

// The simulator from point k of an orbit, after one period (n maps): the point it arrives at.
std::pair<double, double> simulate_one_period(const Orbit& o, std::size_t k, double dx = 0.0, double dphi = 0.0) {
  const OrbitPoint& q = o.points[k];
  SimulateOptions so;
  so.periods = o.structure.periods() + 0.9;
  const SimulationResult r = simulate(o.params, State{q.x + dx, o.params.V, q.phase + dphi}, so);
  BOOST_REQUIRE(r.points.size() > o.points.size());
  for (std::size_t j = 0; j < o.points.size(); ++j)
    BOOST_REQUIRE_MESSAGE(r.points[j].map == o.points[(k + j) % o.points.size()].map, "the simulator takes another map");
  const SwitchingPoint& e = r.points[o.points.size()];
  return {e.x, e.phase};
}

}  // namespace

BOOST_AUTO_TEST_CASE(table2_orbits_from_the_paper_guess_and_from_nothing) {
  for (const auto& row : reference::table2()) {
    const Structure s = Structure::parse(true_structure(row));
    const Orbit b = solve(s, row.params);  // no guess: simulation, then search
    BOOST_REQUIRE_MESSAGE(b.ok(), row.figure << " from nothing: " << b.reason);
    // Row 18d's printed point lies on the orbit at Ω = 1.15 with a misprinted phase (see
    // test_simulator.cpp): at the table's Ω = 1.16 it is no guess for any orbit.
    SolveOptions with_guess;
    with_guess.guess = Eigen::Vector2d(row.x, row.phase);
    with_guess.use_simulation = with_guess.use_search = false;
    if (row.figure == "18d") with_guess = SolveOptions{};
    const Orbit a = solve(s, row.params, with_guess);
    BOOST_REQUIRE_MESSAGE(a.ok(), row.figure << " from the paper's guess: " << a.reason);
    if (row.figure != "18d") BOOST_TEST((a.seed == SeedKind::guess));
    // Accuracy: scaled residual ≤ 1e-12.
    BOOST_TEST(a.residual <= 1e-12, row.figure);
    BOOST_TEST(b.residual <= 1e-12, row.figure);
    // Both are the same orbit, in the same rotation.
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      BOOST_TEST(std::abs(a.points[k].x - b.points[k].x) <= 1e-10, row.figure << " point " << k);
      BOOST_TEST(phase_distance(a.points[k].phase, b.points[k].phase) <= 1e-10, row.figure << " point " << k);
    }
    // The independent simulator, started on the solution, reproduces it after one period.
    const std::size_t k = robust_start(s);
    const auto [x1, ph1] = simulate_one_period(a, k);
    BOOST_TEST(std::abs(x1 - a.points[k].x) <= 1e-9, row.figure);
    BOOST_TEST(std::abs(ph1 - a.points[k].phase - kTwoPi * s.periods()) <= 1e-9, row.figure);
    // Against the paper at its printed precision (one unit of the last digit), with the gaps of
    // test_simulator.cpp: 17a (the paper's point is not periodic), 19 and 21 (1.5e-9, 1.8e-9 in
    // phase), 20 (the table's x misprint; the caption is right), 18d (Ω = 1.15, not 1.16).
    const std::map<std::string, std::pair<double, double>> gaps = {
        {"17a", {2e-5, 4e-5}}, {"19", {1e-9, 2e-9}}, {"20", {1e-7, 1e-7}}, {"21", {1e-9, 2e-9}}};
    if (row.figure == "18d") continue;
    double tx = 2 * reference::printed_precision(row.x_text), tp = 2 * reference::printed_precision(row.phase_text);
    if (auto g = gaps.find(row.figure); g != gaps.end()) std::tie(tx, tp) = g->second;
    BOOST_TEST(std::abs(a.points[0].x - row.x) <= tx, row.figure << ": x " << a.points[0].x);
    BOOST_TEST(phase_distance(a.points[0].phase, row.phase) <= tp, row.figure << ": phase " << a.points[0].phase);
  }
}

BOOST_AUTO_TEST_CASE(table2_labels_the_paper_misread_are_inadmissible) {
  const auto rows = reference::table2();
  auto row = [&](const char* f) { return *std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.figure == f; }); };
  // Row 21 as printed, 2101: its root has a "crossing" where F2 = +0.0224 > 0, so the mass sticks.
  {
    const auto r = row("21");
    SolveOptions o;
    o.guess = Eigen::Vector2d(r.x, r.phase);
    const Orbit orb = solve(Structure::parse("2101"), r.params, o);
    BOOST_TEST((orb.status == OrbitStatus::inadmissible));
    const AdmissibilityCheck* f = orb.admissibility.first_failure();
    BOOST_REQUIRE(f);
    BOOST_TEST(f->condition == "crossing");
    BOOST_TEST(orb.points[f->map + 1].F2 > 0.02);
    BOOST_TEST(orb.points[f->map + 1].F1 < -7.0);
  }
  // Row 18d as printed, 22010 (a grazing structure): at Ω = 1.16 its touch point has F2 ≠ 0.
  {
    const auto r = row("18d");
    SolveOptions o;
    o.guess = Eigen::Vector2d(r.x, r.phase);
    const Orbit orb = solve(Structure::parse("22010"), r.params, o);
    BOOST_TEST(!orb.ok());
  }
}

BOOST_AUTO_TEST_CASE(stability_matches_the_simulators_return_map) {
  struct Case {
    const char* s;
    double omega, A0, b;
  };
  for (const Case& c : {Case{"21", 4.0, 90, 30}, Case{"201", 70.0, 90, 30}, Case{"2010", 1.75, 90, 30},
                        Case{"201020", 1.35, 90, 30}, Case{"20101", 2.74, 15, 3}}) {
    Parameters p = Parameters::paper();
    p.omega = c.omega;
    p.A0 = c.A0;
    p.set(Param::b, c.b);
    const Structure s = Structure::parse(c.s);
    const Orbit o = solve(s, p);
    BOOST_REQUIRE_MESSAGE(o.ok(), c.s << ": " << o.reason);
    // Finite differences of the simulator's return map at a robust start, in (x, φ).
    const std::size_t k = robust_start(s);
    const double h = 1e-6;
    Eigen::Matrix2d FD;
    for (int j = 0; j < 2; ++j) {
      const auto [xp, pp] = simulate_one_period(o, k, j == 0 ? h : 0.0, j == 1 ? h : 0.0);
      const auto [xm, pm] = simulate_one_period(o, k, j == 0 ? -h : 0.0, j == 1 ? -h : 0.0);
      FD(0, j) = (xp - xm) / (2 * h);
      FD(1, j) = (pp - pm) / (2 * h);
    }
    // The eigenvalues do not depend on the starting point; trace and determinant decide them.
    BOOST_TEST(std::abs(FD.trace() - o.stability.DP.trace()) <= 1e-5 * (1 + std::abs(FD.trace())), c.s);
    BOOST_TEST(std::abs(FD.determinant() - o.stability.DP.determinant()) <= 1e-5 * (1 + std::abs(FD.determinant())), c.s);
    if (s.has_stick()) BOOST_TEST(std::abs(o.stability.DP.determinant()) < 1e-12, c.s << ": a stick gives a zero eigenvalue");
  }
}

// Continuation takes a branch point's stability from the Jacobian its corrector has just formed
// (stability_from_jacobian) instead of forming every map's Jacobian again: the same DP, bit for
// bit, for structures of two maps and more, with and without a stick (that this DP is the
// simulator's return map is the test above).
BOOST_AUTO_TEST_CASE(stability_from_the_systems_jacobian_is_the_maps_own) {
  struct Case {
    const char* s;
    double omega;
  };
  for (const Case& c : {Case{"21", 4.0}, Case{"201", 70.0}, Case{"2010", 1.75}, Case{"201020", 1.35}}) {
    Parameters p = Parameters::paper();
    p.omega = c.omega;
    const Structure s = Structure::parse(c.s);
    const Orbit o = solve(s, p);
    BOOST_REQUIRE_MESSAGE(o.ok(), c.s << ": " << o.reason);
    const EquationSystem sys(s, p);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    sys.jacobian(o.unknowns, r, J);
    const Stability a = stability(sys, o.unknowns), b = stability_from_jacobian(J, sys.maps(), sys.autonomous());
    BOOST_TEST((a.DP.array() == b.DP.array()).all(), c.s << ": " << a.DP << " against " << b.DP);
    BOOST_TEST(a.spectral_radius == b.spectral_radius, c.s);
    // A stick collapses the return map to one dimension: det DP = 0.
    if (s.has_stick()) BOOST_TEST(std::abs(b.DP.determinant()) < 1e-12, c.s);
  }
}

BOOST_AUTO_TEST_CASE(newton_and_ceres_agree) {
  Parameters p = Parameters::paper();
  p.omega = 1.35;
  const Structure s = Structure::parse("(02)^2 01");
  SolveOptions n, c;
  c.solver = SolverKind::ceres;
  const Orbit a = solve(s, p, n), b = solve(s, p, c);
  BOOST_REQUIRE(a.ok());
  BOOST_REQUIRE(b.ok());
  BOOST_TEST((a.unknowns - b.unknowns).lpNorm<Eigen::Infinity>() <= 1e-10);
  BOOST_TEST(b.residual <= 1e-12);
}

BOOST_AUTO_TEST_CASE(an_unstable_orbit_is_found_by_the_search) {
  // With negative damping above the belt speed (a falling friction characteristic), d1 = -1, the
  // non-stick orbit 21 at Ω = 4 is unstable: simulation cannot reach it, the search finds it.
  Parameters p = Parameters::paper();
  p.domain[0].d = -1.0;
  const Structure s = Structure::parse("21");
  const Orbit o = solve(s, p);
  BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
  BOOST_TEST((o.seed == SeedKind::search));
  BOOST_TEST(!o.stability.stable);
  BOOST_TEST(o.stability.spectral_radius > 1.1);
  // The simulator confirms: one period from the orbit closes, but a perturbation of 1e-8 grows.
  const auto [x1, ph1] = simulate_one_period(o, 0);
  BOOST_TEST(std::abs(x1 - o.points[0].x) <= 1e-8);
  SimulateOptions so;
  so.periods = 60;
  const SimulationResult r = simulate(p, State{o.points[0].x + 1e-8, p.V, o.points[0].phase}, so);
  const bool left = r.steady.kind != SteadyKind::periodic || !(Structure::from_maps(r.steady.maps, r.steady.periods) == s) ||
                    std::abs(r.steady.points[0].x - o.points[0].x) > 1e-3;
  BOOST_TEST(left);
}

BOOST_AUTO_TEST_CASE(no_orbit_is_reported_with_the_reason) {
  Parameters p = Parameters::paper();
  p.omega = 4.0;
  SolveOptions o;
  o.search_evaluations = 500;
  const Orbit orb = solve(Structure::parse("(02)^2 01"), p, o);  // at Ω = 4 only 21 exists
  BOOST_TEST(!orb.ok());
  BOOST_TEST(!orb.reason.empty());
  // With no root anywhere, the reason says what the simulation from rest found instead; the
  // simulator, run here on its own, settles on that structure.
  Parameters q = Parameters::paper();
  q.omega = 0.6;
  const Orbit none = solve(Structure::parse("21"), q);  // default seeding, as the CLI runs it
  BOOST_TEST(!none.ok());
  SimulateOptions so;
  so.stop_when_settled = true;
  const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
  BOOST_REQUIRE(r.steady.kind == SteadyKind::periodic);
  const std::string seen = Structure::from_maps(r.steady.maps, r.steady.periods).describe();
  BOOST_TEST(none.reason.find("the simulation from rest settles on " + seen) != std::string::npos, none.reason);
  BOOST_CHECK_THROW(solve(Structure::parse("21"), [] { Parameters q = Parameters::paper(); q.omega = -1; return q; }()), InputError);
}

// ---- Long words, powers, degenerate orbits, stopping (issue 12, items 8 and 16) ----

BOOST_AUTO_TEST_CASE(a_power_of_the_simulated_orbit_seeds_its_structure) {
  // (21)^400 with N = 400 is the simulated 21 (N = 1) taken 400 times: seeded from it, it
  // converges at once. It used to search for 49-68 s and find no root.
  // (bench_solve's BM_SolvePowerOfTheSimulatedOrbit times it.)
  const Parameters p = Parameters::paper();
  const Orbit o = solve(Structure::parse("(21)^400", 400), p);
  BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
  BOOST_TEST((o.seed == SeedKind::simulation));
  BOOST_TEST(o.seed_detail.find("taken 400 times") != std::string::npos, o.seed_detail);
  BOOST_TEST(o.solver.iterations <= 2);  // the seed is the orbit already
  BOOST_TEST(o.attempts.empty());        // no search was needed
  // Its points are 21's, repeated, one excitation period apart (21 solved on its own).
  const Orbit one = solve(Structure::parse("21"), p);
  BOOST_REQUIRE(one.ok());
  BOOST_REQUIRE(o.points.size() == 800u);
  for (std::size_t k = 0; k < o.points.size(); ++k) {
    const OrbitPoint& q = o.points[k];
    const OrbitPoint& r = one.points[q.map == one.points[0].map ? 0 : 1];  // 21 has one P1 and one P2
    BOOST_TEST(q.map == r.map);
    BOOST_TEST(q.map == o.points[k % 2].map);
    BOOST_TEST(std::abs(q.x - r.x) < 1e-9);
    BOOST_TEST(phase_distance(q.phase, r.phase) < 1e-9);
  }
  // The 400th power of a stable orbit is stable.
  BOOST_TEST(o.stability.stable);
  // A power whose N does not match is not seeded by the simulation.
  const Orbit other = solve(Structure::parse("(21)^2", 1), p, [] {
    SolveOptions so;
    so.use_search = false;
    return so;
  }());
  BOOST_TEST(!other.ok());
}

BOOST_AUTO_TEST_CASE(long_words_are_solved_with_a_sparse_jacobian) {
  // (21)^100 (200 maps, N = 100), from the simulated 21 taken 100 times, perturbed: the sparse
  // Newton (used above 64 maps) converges to the same orbit as from the exact seed, and its
  // condition estimate flags a singular system as the dense one does.
  const Parameters p = Parameters::paper();
  const Structure s = Structure::parse("(21)^100", 100);
  const Orbit exact = solve(s, p);
  BOOST_REQUIRE_MESSAGE(exact.ok(), exact.reason);
  EquationSystem sys(s, p);
  Eigen::VectorXd u = exact.unknowns;
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] += 1e-4 * std::sin(1.0 + i);
  const SolverSummary sum = converge(sys, u, SolveOptions{});
  BOOST_TEST(sum.converged(), sum.brief_report());
  BOOST_TEST((u - exact.unknowns).lpNorm<Eigen::Infinity>() < 1e-9);
  // Sparse and dense Newton on the same small system agree step for step.
  const ResidualFunction dense = [](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(2);
    r << z[0] * z[0] + z[1] - 3.0, z[0] - z[1] * z[1] + 1.0;
    if (J) {
      J->resize(2, 2);
      *J << 2.0 * z[0], 1.0, 1.0, -2.0 * z[1];
    }
  };
  const SparseResidualFunction sparse = [&](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::SparseMatrix<double>* J) {
    Eigen::MatrixXd D;
    dense(z, r, J ? &D : nullptr);
    if (J) *J = D.sparseView();
  };
  Eigen::VectorXd a(2), b(2);
  a << 2.0, 2.0;
  b = a;
  NewtonOptions no;
  const SolverSummary sd = newton_solve(dense, a, no), ss = newton_solve_sparse(sparse, b, no);
  BOOST_TEST(sd.converged());
  BOOST_TEST(ss.converged());
  BOOST_TEST(sd.iterations == ss.iterations);
  BOOST_TEST((a - b).norm() < 1e-14);
  // A singular Jacobian: x + y = 1, 2x + 2y = 3 (no root, J of rank 1).
  const SparseResidualFunction singular = [](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::SparseMatrix<double>* J) {
    r.resize(2);
    r << z[0] + z[1] - 1.0, 2.0 * z[0] + 2.0 * z[1] - 3.0;
    if (J) {
      Eigen::MatrixXd D(2, 2);
      D << 1.0, 1.0, 2.0, 2.0;
      *J = D.sparseView();
    }
  };
  Eigen::VectorXd c = Eigen::VectorXd::Zero(2);
  BOOST_TEST((newton_solve_sparse(singular, c, no).stop == SolverStop::singular_jacobian));
}

BOOST_AUTO_TEST_CASE(the_work_of_a_long_word_is_bounded, *boost::unit_test::label("slow")) {
  // (21)^2048 with N = 1 has no orbit; it used to run over 600 s and take 1.6 GB (a dense
  // Jacobian of 8192 unknowns, searched with all 3000 evaluations). The search now takes
  // 3000 × 512/4096 = 375 evaluations, and Newton the sparse Jacobian (5.5 s and 18 MB with
  // /usr/bin/time; bench_solve's BM_SolveLongWordWithoutOrbit).
  const Orbit o = solve(Structure::parse("(21)^2048"), Parameters::paper());
  BOOST_TEST(!o.ok());
  BOOST_TEST(o.seed_detail.find("(375 evaluations of 3000, fewer for a word of 4096 maps)") != std::string::npos, o.seed_detail);
  BOOST_TEST(o.attempts.size() >= 2u);  // the candidates were converged (and failed), not skipped
}

BOOST_AUTO_TEST_CASE(a_degenerate_orbit_is_flagged_not_missed) {
  // c1 = c2 = 1e6: the simulated steady state 20 has a stick of zero length (a grazing contact;
  // test_simulator), where the equations of 20 are singular. The solve used to say only "no root
  // (singular Jacobian)"; it now says the orbit is degenerate.
  Parameters p = Parameters::paper();
  p.domain[0].c = p.domain[1].c = 1e6;
  SolveOptions so;
  so.use_search = false;
  const Orbit o = solve(Structure::parse("20"), p, so);
  BOOST_TEST(!o.ok());
  BOOST_TEST(o.degenerate);
  BOOST_TEST(o.degeneracy.find("map 1 (P0) has zero length") != std::string::npos, o.degeneracy);
  BOOST_TEST(o.reason.find("zero length") != std::string::npos, o.reason);
  // A regular orbit is not.
  BOOST_TEST(!solve(Structure::parse("21"), Parameters::paper()).degenerate);
}

BOOST_AUTO_TEST_CASE(a_solve_stops_when_its_observer_asks) {
  // The search of a long word is long; an observer that stops at its first call ends the solve
  // at once, saying so.
  SolveOptions so;
  int calls = 0;
  so.progress = [&](const Progress&) {
    ++calls;
    return Control::stop;
  };
  const Orbit o = solve(Structure::parse("(21)^512"), Parameters::paper(), so);
  BOOST_TEST((o.end == SolveEnd::stopped));
  BOOST_TEST(!o.ok());
  BOOST_TEST(calls == 1);             // asked once, before the simulation: nothing else ran
  BOOST_TEST(o.attempts.empty());
  BOOST_TEST(o.reason.find("stopped") != std::string::npos, o.reason);
}

BOOST_AUTO_TEST_CASE(solve_names_the_limit_or_finishes_what_the_simulation_began) {
  // (20)^2 with N = 1 where the simulation settles on 20: the reason used not to say that the
  // word exists with N = 2.
  Parameters p = Parameters::paper();
  p.omega = 85.0;
  SolveOptions few;
  few.search_evaluations = 300;
  const Orbit twice = solve(Structure::parse("(20)^2"), p, few);
  BOOST_TEST(!twice.ok());
  BOOST_TEST(twice.reason.find("(20)^2 with N = 2, not N = 1 (solve it with --periods 2)") != std::string::npos, twice.reason);
  // Near a fold the simulation converges too slowly to settle, and no seed used to converge.
  Parameters q = Parameters::paper();
  q.omega = 1.8257;
  q.A0 = 16.2433;
  const Orbit near_fold = solve(Structure::parse("20"), q);
  BOOST_REQUIRE_MESSAGE(near_fold.ok(), near_fold.reason);
  BOOST_TEST((near_fold.seed == SeedKind::simulation));
  // The simulator, from the orbit's stick start, returns to it after one period.
  const std::size_t k = robust_start(near_fold.structure);
  const auto [x1, ph1] = simulate_one_period(near_fold, k);
  BOOST_TEST(std::abs(x1 - near_fold.points[k].x) <= 1e-7 * (1.0 + std::abs(x1)));
  BOOST_TEST(phase_distance(ph1, near_fold.points[k].phase) <= 1e-7);
}

namespace {
// The paper's scene at Ω = 4 with a Stribeck law (s = ±40), as examples/models/stribeck-exponential.toml.
Parameters stribeck_at(SlipLaw law, double vs, double delta) {
  Parameters p = Parameters::paper();
  p.omega = 4.0;
  p.domain[0].s = 40.0;
  p.domain[1].s = -40.0;
  p.friction = law;
  p.vs = vs;
  p.delta = delta;
  return p;
}
}  // namespace

BOOST_AUTO_TEST_CASE(steep_slip_laws_solve_or_name_the_residual_floor, *boost::unit_test::label("slow")) {
  // δ = 1000: u^δ overflowed and the law's derivative was inf · 0 ("Jacobian not finite").
  const Orbit steep = solve(Structure::parse("21"), stribeck_at(SlipLaw::exponential, 1.0, 1000.0));
  BOOST_REQUIRE_MESSAGE(steep.ok(), steep.reason);
  const auto [x1, ph1] = simulate_one_period(steep, 0);
  BOOST_TEST(std::abs(x1 - steep.points[0].x) <= 1e-6 * (1.0 + std::abs(x1)));
  BOOST_TEST(phase_distance(ph1, steep.points[0].phase) <= 1e-6);
  // vs = 1e-7: the numeric flow's error is the residual's floor, above the default tolerance.
  const Parameters jump = stribeck_at(SlipLaw::rational, 1e-7, 1.0);
  const Orbit strict = solve(Structure::parse("21"), jump);
  BOOST_TEST(!strict.ok());
  BOOST_TEST(strict.reason.find("the residual stalled at") != std::string::npos, strict.reason);
  BOOST_TEST(strict.reason.find("a looser --tol") != std::string::npos, strict.reason);
  SolveOptions loose;
  loose.tolerance = 1e-9;
  const Orbit found = solve(Structure::parse("21"), jump, loose);
  BOOST_REQUIRE_MESSAGE(found.ok(), found.reason);
  const auto [x2, ph2] = simulate_one_period(found, 0);
  BOOST_TEST(std::abs(x2 - found.points[0].x) <= 1e-6 * (1.0 + std::abs(x2)));
}

// The orbit measures (orbit_measures.hpp: flights from the flows, sticks from the stick map) against
// the simulator's samples over one period of the solved orbit, to the sampling's accuracy (the
// simulator never uses the equation system).
namespace {

OrbitMeasures simulated_measures(const Parameters& p, const Orbit& o, int samples) {
  SimulateOptions so;
  so.periods = o.structure.periods() * (1.0 + 1e-9);
  so.samples_per_period = samples;
  const SimulationResult r = simulate(p, State{o.points[0].x, p.V, o.points[0].phase}, so);
  const double t0 = o.points[0].phase / p.omega, t1 = t0 + o.period;
  const DomainModel<double> dm[2] = {p.domain_model(1), p.domain_model(2)};
  OrbitMeasures m;
  m.period = o.period;
  double xmin = INFINITY, xmax = -INFINITY, stuck = 0.0;
  const TrajectorySample* prev = nullptr;
  auto friction = [&](const TrajectorySample& s) {
    if (s.map != 0) return dm[s.map - 1].friction(s.y);
    const double f1 = s.F1 + dm[0].friction(p.V), f2 = s.F2 + dm[1].friction(p.V);  // the holding force
    return f1 > 0.0 ? f1 : f2 < 0.0 ? f2 : 0.0;
  };
  for (const TrajectorySample& s : r.samples) {
    if (s.t < t0 - 1e-12 || s.t > t1 + 1e-12) continue;
    xmin = std::min(xmin, s.x), xmax = std::max(xmax, s.x);
    m.max_v = std::max(m.max_v, std::abs(s.y));
    m.max_force = std::max(m.max_force, std::abs(friction(s)));
    if (prev && prev->map == s.map) {  // the trapezoid within one map
      const double h = s.t - prev->t;
      if (s.map == 0) stuck += h;
      else m.dissipated += 0.5 * h * (friction(*prev) * (prev->y - p.V) + friction(s) * (s.y - p.V));
    }
    prev = &s;
  }
  m.max_x = std::max(std::abs(xmin), std::abs(xmax));
  m.amplitude = xmax - xmin;
  m.stick_fraction = stuck / o.period;
  return m;
}

void check_measures(const Parameters& p, const char* word) {
  const Orbit o = solve(Structure::parse(word), p);
  BOOST_REQUIRE_MESSAGE(o.ok(), word << ": " << o.reason);
  const OrbitMeasures m = orbit_measures(EquationSystem(o.structure, p), o.unknowns);
  const OrbitMeasures s = simulated_measures(p, o, 20000);
  auto close = [&](double a, double b, double rel, const char* what) {
    BOOST_TEST(std::abs(a - b) <= rel * (1.0 + std::abs(b)), word << " " << what << ": orbit " << a << ", simulated " << b);
  };
  close(m.period, s.period, 1e-12, "period");
  close(m.max_x, s.max_x, 1e-6, "max |x|");
  close(m.max_v, s.max_v, 1e-6, "max |x'|");
  close(m.amplitude, s.amplitude, 1e-6, "peak to peak");
  close(m.max_force, s.max_force, 1e-6, "max friction");
  close(m.dissipated, s.dissipated, 1e-5, "dissipated");
  close(m.stick_fraction, s.stick_fraction, 1e-4, "stick fraction");
  BOOST_TEST(m.dissipated > 0.0);
}

}  // namespace

BOOST_AUTO_TEST_CASE(orbit_measures_match_the_simulated_period) {
  Parameters p = Parameters::paper();
  p.omega = 3.0;
  check_measures(p, "201");
  Parameters q = p;  // static above kinetic: the stick holds up to s = 40
  q.set(Param::s1, 40.0);
  q.set(Param::s2, -40.0);
  check_measures(q, "201");
}

// Issue 23: an orbit's stroboscopic section from its flows (what atlas --cloud draws the branches
// with) is where the simulator's run from rest, settled on that stable orbit, meets the section:
// the simulator never uses the equation system. For the paper scene's 201 at Ω = 3 and 2.5, at
// phase0 = 0 and 1 (a section inside a map, not at a switching point).
BOOST_AUTO_TEST_CASE(orbit_stroboscopic_points_are_the_simulated_section) {
  for (const double omega : {3.0, 2.5}) {
    Parameters p = Parameters::paper();
    p.omega = omega;
    const Orbit o = solve(Structure::parse("201"), p);
    BOOST_REQUIRE_MESSAGE(o.ok(), o.reason);
    for (const double phase0 : {0.0, 1.0}) {
      SimulateOptions so;
      so.periods = 300.0;
      const State start{0.0, p.V, phase0};
      const SimulationResult r = simulate(p, start, so);
      const std::vector<SectionPoint> sec = section_points(p, start, r, SectionKind::stroboscopic);
      BOOST_REQUIRE(!sec.empty());
      const std::vector<Eigen::Vector2d> z = orbit_stroboscopic(EquationSystem(o.structure, p), o.unknowns, phase0);
      BOOST_REQUIRE(z.size() == 1u);
      BOOST_TEST(std::abs(z[0][0] - sec.back().x) <= 1e-8, "omega " << omega << " phase0 " << phase0 << ": " << z[0][0] << " vs " << sec.back().x);
      BOOST_TEST(std::abs(z[0][1] - sec.back().y) <= 1e-8, "omega " << omega << " phase0 " << phase0 << ": " << z[0][1] << " vs " << sec.back().y);
    }
  }
}
