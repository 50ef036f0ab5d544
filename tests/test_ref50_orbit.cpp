// The 50-digit references of the numeric-flow measurements (ref50_orbit.hpp) by independent
// routes: the end state against flow50_numeric.hpp's 50-digit flow (other code, the slip law with
// |w|), the sensitivities against central differences of that flow, and the shooting Newton and
// its eigenvalues and event location against the exact (closed-form) path on the paper's scene.
#define BOOST_TEST_MODULE ref50_orbit
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "ref50_orbit.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/solve.hpp"

using namespace stickslip;
using ref50::R;

namespace {

Parameters stribeck() {
  Parameters p = Parameters::paper();
  p.friction = SlipLaw::exponential;
  p.set(Param::s, 40.0);
  p.vs = 1.0;
  return p;
}

Parameters cubic() {
  Parameters p = Parameters::paper();
  p.set(Param::cubic, 50.0);
  return p;
}

struct Case {
  Parameters p;
  int alpha;
  double x0, w0, phase0;
};

// Flights that stay inside their domain: 0.9 of the way to their first return.
double inside(const Case& c) {
  return 0.9 * NumericFlow(c.p.domain_model(c.alpha), 1e-12).first_return(c.x0, c.w0, c.phase0, 10.0).t;
}

const Case cases[] = {
    {stribeck(), 2, 4.5, -0.3, 0.53},
    {cubic(), 1, -1.5, 0.5, 3.3},
};

}  // namespace

BOOST_AUTO_TEST_CASE(flights_agree_with_the_other_50_digit_flow_and_its_differences, *boost::unit_test::label("slow")) {
  for (const Case& c : cases) {
    const DomainModel<double> m = c.p.domain_model(c.alpha);
    const double tau = inside(c);
    BOOST_REQUIRE(tau > 0.05);
    const ref50::Flight50 f = ref50::flight50(ref50::Domain50(m), R(c.x0), R(c.w0), R(c.phase0), R(m.omega), R(tau));
    const auto e = ref50::flow50(m, c.x0, m.V + c.w0, c.phase0, tau);
    BOOST_TEST(std::abs(static_cast<double>(f.x) - e[0]) <= 2e-16 * (1 + std::abs(e[0])));
    BOOST_TEST(std::abs(static_cast<double>(m.V + f.w) - e[1]) <= 2e-16 * (1 + std::abs(e[1])));
    // Central differences of flow50 in x0, φ0 and Ω (step 1e-6: error ~1e-10 from rounding to double).
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      DomainModel<double> ma = m, mb = m;
      if (j == 2) ma.omega += h, mb.omega -= h;
      const double dx = j == 0 ? h : 0.0, dp = j == 1 ? h : 0.0;
      const auto a = ref50::flow50(ma, c.x0 + dx, m.V + c.w0, c.phase0 + dp, tau);
      const auto b = ref50::flow50(mb, c.x0 - dx, m.V + c.w0, c.phase0 - dp, tau);
      for (int r = 0; r < 2; ++r) {
        const double J = static_cast<double>(f.J[r][j]), cd = (a[r] - b[r]) / (2 * h);
        BOOST_TEST(std::abs(J - cd) < 1e-8 * (1 + std::abs(J)), "alpha " << c.alpha << " row " << r << " column " << j);
      }
    }
  }
}

// A Stribeck flight from the boundary (w0 = 0) to its return, where a Runge-Kutta stage lands
// across w = 0 at both ends: the numeric flow's Jacobian ∂(x, w)/∂(x0, φ0) at rtol 1e-10 against
// the 50-digit variational integration. With the slip law taken at |w| (its kink and its slope's
// sign flip seen by those stages) the error was 1e-3 to 5e-3; continued from the domain's side it
// is about 1e-9 (docs/numerics.md, bench/integrators).
BOOST_AUTO_TEST_CASE(a_stribeck_flight_from_the_boundary_has_the_50_digit_jacobian, *boost::unit_test::label("slow")) {
  const Parameters p = stribeck();
  const struct { int alpha; double x0, phase0; } starts[] = {{1, 0.0, 0.5}, {1, -3.0, 5.0}, {2, 4.5, 0.53}, {2, 2.0, 2.5}};
  for (const auto& c : starts) {
    const DomainModel<double> m = p.domain_model(c.alpha);
    BOOST_REQUIRE(m.sigma() * m.boundary_force(c.x0, c.phase0) > 1.0);  // the flight enters its domain
    const NumericFlow::Return ret = NumericFlow(m, 1e-13).first_return(c.x0, 0.0, c.phase0, 4.0 * M_PI / m.omega);
    BOOST_REQUIRE(ret.end == NumericFlow::End::returned);
    const ref50::Flight50 e = ref50::flight50(ref50::Domain50(m), R(c.x0), R(0), R(c.phase0), R(m.omega), R(ret.t));
    FlowSensitivities S;
    NumericFlow(m, 1e-10).advance(c.x0, 0.0, c.phase0, ret.t, nullptr, 0, S, false);
    double jmax = 0.0, err = 0.0;
    for (int r = 0; r < 2; ++r)
      for (int j = 0; j < 2; ++j) {
        const double J = static_cast<double>(e.J[r][j]);
        jmax = std::max(jmax, std::abs(J));
        err = std::max(err, std::abs((j == 0 ? S.start[r][0] : S.start[r][2]) - J));
      }
    BOOST_TEST(err / (1.0 + jmax) < 1e-7, "alpha " << c.alpha << " x0 " << c.x0 << " phase0 " << c.phase0 << ": error " << err);
  }
}

namespace {
std::vector<R> to50(const Eigen::VectorXd& u) {
  std::vector<R> v;
  for (Eigen::Index i = 0; i < u.size(); ++i) v.emplace_back(u[i]);
  return v;
}
}  // namespace

BOOST_AUTO_TEST_CASE(shooting_reproduces_the_exact_orbits_and_eigenvalues_of_the_paper_scene) {
  struct O {
    const char* s;
    double omega;
  };
  for (const O o : {O{"201", 70.0}}) {  // flights and a stick (21 is the event test's)
    Parameters p = Parameters::paper();
    p.omega = o.omega;
    const Orbit exact = solve(Structure::parse(o.s), p);
    BOOST_REQUIRE(exact.ok());
    const ref50::Shooting50 sh(p, exact.structure.maps(), exact.structure.periods());
    // From the exact orbit moved by 1e-6: Newton must come back to it.
    Eigen::VectorXd guess = exact.unknowns;
    guess.array() += 1e-6;
    const ref50::Orbit50 r = sh.solve(to50(guess));
    BOOST_REQUIRE(r.converged);
    for (Eigen::Index i = 0; i < exact.unknowns.size(); ++i)
      BOOST_TEST(std::abs(static_cast<double>(r.u[std::size_t(i)]) - exact.unknowns[i]) < 1e-12, o.s << " unknown " << i);
    for (int k = 0; k < 2; ++k) BOOST_TEST(std::abs(r.eigenvalues[k] - exact.stability.eigenvalues[k]) < 1e-10);
    // The exact orbit is a root to the double precision of its switching points.
    BOOST_TEST(sh.residual(to50(exact.unknowns)) < 1e-13);
  }
}

BOOST_AUTO_TEST_CASE(an_event_condition_locates_the_stick_onset_of_the_exact_branch, *boost::unit_test::label("slow")) {
  ContinuationOptions opt;
  opt.tolerance = 1e-13;
  opt.direction = Direction::down;
  const Branch b = continue_branch(Structure::parse("21"), Parameters::paper(), opt);
  BOOST_REQUIRE(b.ok() && b.ends.size() == 1 && b.ends[0].event.kind == EventKind::stick_onset);
  const Event& e = b.ends[0].event;
  const std::size_t n = b.structure.size(), k = (e.where + 1) % n;
  Parameters p = Parameters::paper();
  p.omega = e.value;
  const ref50::Shooting50 sh(p, b.structure.maps(), 1, ref50::EventCondition{int(k), b.structure.map(k), true});
  std::vector<R> u = to50(e.unknowns);
  u.emplace_back(e.value + 1e-5);  // Newton must find Ω itself
  const ref50::Orbit50 r = sh.solve(u);
  BOOST_REQUIRE(r.converged);
  BOOST_TEST(std::abs(static_cast<double>(r.u.back()) - e.value) < 1e-11);
  BOOST_TEST(std::abs(static_cast<double>(r.u.back()) - 3.5399926379) < 1e-10);  // the atlas of docs/atlas-default.md
}
