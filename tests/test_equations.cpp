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

// The closed-form Jacobian of sticks and exact flights (flow_partials.hpp) against dual
// numbers through the templated residual, an independent route (the flow differentiated formula
// by formula): on random flights and sticks in every damping regime, over tiny to long durations
// (either side of the Taylor series' range) and low to high forcing frequencies. Each Jacobian
// entry agrees to 1e-12 of its row's largest, and the residual is the dual numbers' bit for bit.
BOOST_AUTO_TEST_CASE(closed_form_jacobians_are_the_dual_numbers_ones) {
  std::mt19937_64 gen(24);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, U(gen)); };
  const char* regimes[] = {"undamped", "underdamped", "critical", "overdamped", "negative"};
  double worst = 0.0;
  int cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::string regime = regimes[trial % 5];
    Parameters p = Parameters::paper();
    p.omega = log_uniform(0.05, 200.0);
    p.A0 = log_uniform(1.0, 300.0);
    for (int a = 1; a <= 2; ++a) {
      DomainCoefficients& dc = p.domain[a - 1];
      dc.c = log_uniform(0.1, 1000.0);
      const double w = std::sqrt(dc.c);
      dc.d = regime == "undamped"      ? 0.0
             : regime == "underdamped" ? w * U(gen)
             : regime == "critical"    ? w
             : regime == "overdamped"  ? w * log_uniform(1.0001, 30.0)
                                       : -0.3 * w * U(gen);
    }
    p.domain[1].d = std::min(p.domain[1].d, p.domain[0].d + 25.0);  // K2 - K1 > 0 on y = V
    if (!p.is_valid(nullptr)) continue;
    const double rate = p.fastest_rate();
    for (const char* word : {"21", "0201"}) {  // flights after crossings; sticks both ways, flights after sticks
      const EquationSystem sys(Structure::parse(word), p);
      for (std::size_t k = 0; k < sys.maps(); ++k) {
        // Durations from 1e-9 of the fastest time scale to 20 of its periods, and around the
        // series' border |τ| rate = 0.5.
        const double tau = trial % 7 == 0 ? 0.5 / rate * (1.0 + 0.02 * (U(gen) - 0.5)) : log_uniform(1e-9, 120.0) / rate;
        const double p0[2] = {-3.0 + 6.0 * U(gen), 50.0 * U(gen)};
        const double p1[2] = {-3.0 + 6.0 * U(gen), p0[1] + p.omega * tau};
        double r[2], J0[4], J1[4], rd[2], J0d[4], J1d[4];
        sys.closed_form_map_jacobian(k, p0, p1, r, J0, J1);
        sys.map_residual_at(k, p0, p1, rd, J0d, J1d);
        for (int i = 0; i < 2; ++i) {
          BOOST_TEST(r[i] == rd[i], word << " map " << k << " residual " << i);
          const double row[4] = {J0d[2 * i], J0d[2 * i + 1], J1d[2 * i], J1d[2 * i + 1]};
          const double mine[4] = {J0[2 * i], J0[2 * i + 1], J1[2 * i], J1[2 * i + 1]};
          double big = 0.0;
          for (double v : row) big = std::max(big, std::abs(v));
          for (int j = 0; j < 4; ++j) {
            const double err = std::abs(mine[j] - row[j]) / big;
            worst = std::max(worst, err);
            BOOST_TEST(err <= 1e-12, regime << ' ' << word << " map " << k << " tau*rate " << tau * rate << " row " << i
                                             << " col " << j << ": " << mine[j] << " vs " << row[j]);
          }
        }
        ++cases;
      }
    }
  }
  BOOST_TEST_MESSAGE(cases << " maps, worst entry error " << worst << " of its row");
  BOOST_TEST(cases > 1500);
}
