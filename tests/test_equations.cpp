// The compiled equations: the exact (automatically differentiated) Jacobian and parameter
// columns against central finite differences on every kind of map, and the exclusion of the
// trivial zero-length return.
#define BOOST_TEST_MODULE equations
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>

#include "stickslip/equation_system.hpp"
#include "stickslip/flow.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {

// A converged orbit, then perturbed, so the blocks are tested off the solution too.
Eigen::VectorXd orbit_point(const Structure& s, const Parameters& p) {
  const Orbit o = solve(s, p);
  BOOST_REQUIRE_MESSAGE(o.ok(), s.str() << ": " << o.reason);
  return o.unknowns;
}

struct Scene {
  const char* structure;
  double omega, A0, b;
};

}  // namespace

BOOST_AUTO_TEST_CASE(jacobian_blocks_match_central_differences_on_every_map_kind) {
  // 21: flights after crossings (m = 1); 201: a flight after a crossing, a stick to Ω2, a flight
  // after a stick (m = 2); 0201: sticks to both sides; (02)^2 01 and 2(01)^2: repeated kinds.
  const Scene scenes[] = {{"21", 4.0, 90, 30}, {"201", 70.0, 90, 30}, {"0201", 1.75, 90, 30},
                          {"(02)^2 01", 1.35, 90, 30}, {"2(01)^2", 2.74, 15, 3}};
  std::mt19937_64 gen(11);
  std::normal_distribution<double> N01(0.0, 1.0);
  for (const Scene& sc : scenes) {
    Parameters p = Parameters::paper();
    p.omega = sc.omega;
    p.A0 = sc.A0;
    p.set(Param::b, sc.b);
    const Structure s = Structure::parse(sc.structure);
    const EquationSystem sys(s, p);
    Eigen::VectorXd u = orbit_point(s, p);
    for (int trial = 0; trial < 2; ++trial) {
      if (trial == 1)
        for (Eigen::Index i = 0; i < u.size(); ++i) u[i] += 1e-3 * N01(gen);
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      sys.jacobian(u, r, J);
      for (Eigen::Index j = 0; j < u.size(); ++j) {
        const double h = 1e-6 * (1.0 + std::abs(u[j]));
        Eigen::VectorXd up = u, um = u, rp, rm;
        up[j] += h;
        um[j] -= h;
        sys.residual(up, rp);
        sys.residual(um, rm);
        const Eigen::VectorXd fd = (rp - rm) / (2 * h);
        for (Eigen::Index i = 0; i < u.size(); ++i)
          BOOST_TEST(std::abs(J(i, j) - fd[i]) <= 1e-6 * (1.0 + std::abs(fd[i])),
                     sc.structure << " row " << i << " col " << j << ": " << J(i, j) << " vs " << fd[i]);
      }
      // The parameter columns, for every parameter including the symmetric friction b.
      for (Param q : {Param::V, Param::A0, Param::omega, Param::d1, Param::d2, Param::b1, Param::b2, Param::c1,
                      Param::c2, Param::b}) {
        Eigen::VectorXd col;
        sys.parameter_column(u, q, col);
        const double v = p.get(q), h = 1e-6 * (1.0 + std::abs(v));
        Parameters pp = p, pm = p;
        pp.set(q, v + h);
        pm.set(q, v - h);
        EquationSystem sp = sys, sm = sys;  // the residual scales held fixed
        sp.set_parameters(pp, false);
        sm.set_parameters(pm, false);
        Eigen::VectorXd rp, rm;
        sp.residual(u, rp);
        sm.residual(u, rm);
        const Eigen::VectorXd fd = (rp - rm) / (2 * h);
        for (Eigen::Index i = 0; i < u.size(); ++i)
          BOOST_TEST(std::abs(col[i] - fd[i]) <= 1e-6 * (1.0 + std::abs(fd[i])),
                     sc.structure << " d/d" << param_name(q) << " row " << i << ": " << col[i] << " vs " << fd[i]);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(the_zero_length_return_is_not_a_root) {
  // A flight of zero duration "returns" trivially; divided by τ^m its equation tends to the
  // start's force (m = 1) or its rate (m = 2), not to zero.
  const Parameters p = Parameters::paper();
  const Structure s = Structure::parse("201");
  const EquationSystem sys(s, p);
  Eigen::VectorXd u = orbit_point(s, p.omega == 4.0 ? [] { Parameters q = Parameters::paper(); q.omega = 70; return q; }() : p);
  // Collapse the P1 flight (map 0) onto its start: x1 = x0, φ1 = φ0 (+ tiny).
  for (double eps : {0.0, 1e-12, 1e-8}) {
    Eigen::VectorXd v = u;
    v[2] = v[0];
    v[3] = v[1] + eps;
    Eigen::Vector2d r;
    sys.map_residual(v, 0, r);
    BOOST_TEST(std::isfinite(r[1]));
    BOOST_TEST(std::abs(r[1]) > 1e-3, "eps " << eps << ": " << r[1]);
  }
  // The undivided equation (y(τ) - V) is zero there: the division is what excludes the root.
  const LinearOscillator<double> o = p.oscillator(1);
  BOOST_TEST(flow(o, u[0], p.V, u[1], 0.0).y - p.V == 0.0);
  BOOST_TEST(std::abs(divided_velocity_increment(o, u[0], p.V, u[1], 1e-14, 1) - force(o, u[0], p.V, u[1])) < 1e-9);
}

BOOST_AUTO_TEST_CASE(newton_never_reports_a_zero_length_orbit) {
  // From guesses whose flights are nearly collapsed, the solver either finds the orbit (all
  // durations positive) or fails; it never returns a root with a vanishing flight.
  Parameters p = Parameters::paper();
  const Structure s = Structure::parse("21");
  const EquationSystem sys(s, p);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int converged = 0;
  for (int i = 0; i < 30; ++i) {
    Eigen::VectorXd u(4);
    u << -6.0 + U(gen), 2.0 * M_PI * U(gen), 0.0, 0.0;
    u[2] = u[0] + 1e-9;
    u[3] = u[1] + 1e-6;  // the first flight nearly of zero length
    SolveOptions o;
    o.unknowns = u;
    const Orbit orb = solve(s, p, o);
    if (orb.status == OrbitStatus::not_converged) continue;
    ++converged;
    for (const OrbitPoint& q : orb.points) BOOST_TEST(q.duration > 1e-6);
  }
  BOOST_TEST_MESSAGE(converged << " of 30 collapsed guesses converged");
  BOOST_TEST(converged >= 1);  // otherwise nothing above was checked
}

BOOST_AUTO_TEST_CASE(periodicity_closes_the_chain) {
  const Parameters p = Parameters::paper();
  const EquationSystem sys(Structure::parse("201", 2), p);
  Eigen::VectorXd u(6);
  u << 0.1, 0.2, 0.3, 1.0, 0.5, 3.0;
  BOOST_TEST(sys.point(u, 3)[0] == u[0]);
  BOOST_TEST(std::abs(sys.point(u, 3)[1] - (u[1] + 4.0 * M_PI)) < 1e-15);
  BOOST_TEST(std::abs(sys.phase_length(u, 2) - (u[1] + 4.0 * M_PI - u[5])) < 1e-15);
  BOOST_TEST(sys.contact_order(0) == 1);  // P1 after P2: a crossing
  BOOST_TEST(sys.contact_order(2) == 2);  // P2 after P0: a stick's end
  BOOST_TEST(sys.stick_exit(1) == 2);
}
