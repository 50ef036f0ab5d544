// The n-DOF linear systems with frictional contacts (lib/linear_system, linear_flow,
// system_simulator), checked by routes that do not share their code: the one-mass simulator (its
// own closed-form flows and certified roots) for n = 1 and for a decoupled second mass; a
// Runge-Kutta-Fehlberg 7(8) integration of the second-order equations for the matrix-exponential
// flow; and the rigid-coupling limit of two equal masses for a stiff coupling.
#define BOOST_TEST_MODULE linear_system
#include <Eigen/Dense>
#include <boost/numeric/odeint.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <numbers>

#include "reference_tables.hpp"
#include "stickslip/error.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/system_simulator.hpp"

using namespace stickslip;

namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r[i++] = x;
  return r;
}

SystemState start(Eigen::VectorXd x, Eigen::VectorXd v, double phase) { return SystemState{std::move(x), std::move(v), phase}; }

// The switching points of `many` that contact 0 started (or the run's start), in order.
std::vector<SystemSwitchingPoint> of_first_contact(const std::vector<SystemSwitchingPoint>& pts) {
  std::vector<SystemSwitchingPoint> out;
  for (const SystemSwitchingPoint& q : pts)
    if (q.contact <= 0) out.push_back(q);
  return out;
}

// The largest difference in x (of DOF `dof`) and phase between the one-mass switching points and
// the n-DOF ones; the maps must agree one by one, and the counts too.
double largest_gap(const std::vector<SwitchingPoint>& one, const std::vector<SystemSwitchingPoint>& many, int dof = 0) {
  BOOST_TEST(one.size() == many.size());
  double gap = 0.0;
  for (std::size_t k = 0; k < std::min(one.size(), many.size()); ++k) {
    if (many[k].domain[0] != one[k].map) {
      BOOST_TEST(many[k].domain[0] == one[k].map, "point " << k);
      return INFINITY;
    }
    gap = std::max({gap, std::abs(many[k].x[dof] - one[k].x), std::abs(many[k].phase - one[k].phase)});
  }
  return gap;
}

struct Scene {
  std::string name;
  Parameters p;
  double x0 = 0.0, phase0 = 0.0;
};

std::vector<Scene> paper_scenes() {
  std::vector<Scene> s = {{"default", Parameters::paper(), 0.0, 0.0}};
  for (const auto& row : reference::table2()) s.push_back({"Table 2 " + row.figure, row.params, row.x, row.phase});
  return s;
}

// Two DOFs: the one-mass oscillator of p on DOF 1, and on DOF 2 a mass of 2 with its own spring,
// damper and forcing, coupled to nothing.
LinearSystem with_decoupled_mass(const Parameters& p) {
  const LinearSystem one = LinearSystem::one_mass(p);
  LinearSystem s;
  s.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
  for (int a = 0; a < 2; ++a) {
    s.damping[a] = Eigen::Vector2d(one.damping[a](0, 0), 0.3).asDiagonal();
    s.stiffness[a] = Eigen::Vector2d(one.stiffness[a](0, 0), 7.0).asDiagonal();
  }
  s.forcing = vec({one.forcing[0], 5.0});
  s.omega = p.omega;
  s.contacts = one.contacts;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(one_mass_through_the_n_dof_path) {
  // The n = 1 system equals the one-mass simulator switching point by switching point (maps,
  // x, phase) over 40 periods, on the default scene and every Table 2 row. Measured: at most
  // 2.6e-13 (Table 2, row 20); the steady states (400 periods) have the same word and N.
  for (const Scene& sc : paper_scenes()) {
    SimulateOptions o;
    o.periods = 40;
    const SimulationResult one = simulate(sc.p, State{sc.x0, sc.p.V, sc.phase0}, o);
    const SystemSimulation many = simulate(LinearSystem::one_mass(sc.p), start(vec({sc.x0}), vec({sc.p.V}), sc.phase0), o);
    BOOST_TEST(one.points.size() > 40u);
    const double gap = largest_gap(one.points, many.points);
    BOOST_TEST_MESSAGE(sc.name << ": " << many.points.size() << " switching points, largest gap " << gap);
    BOOST_TEST(gap <= 1e-12, sc.name);
    o.periods = 400;
    const SimulationResult one_s = simulate(sc.p, State{sc.x0, sc.p.V, sc.phase0}, o);
    const SystemSimulation many_s = simulate(LinearSystem::one_mass(sc.p), start(vec({sc.x0}), vec({sc.p.V}), sc.phase0), o);
    BOOST_REQUIRE((one_s.steady.kind == SteadyKind::periodic));  // the reference settles
    BOOST_TEST((many_s.steady.kind == SteadyKind::periodic), sc.name << ": " << many_s.steady.reason);
    BOOST_TEST(many_s.steady.periods == one_s.steady.periods, sc.name);
    std::vector<int> maps;
    for (const JointDomain& d : many_s.steady.maps) maps.push_back(d[0]);
    BOOST_TEST(maps == one_s.steady.maps, sc.name);
  }
}

BOOST_AUTO_TEST_CASE(a_decoupled_second_mass_leaves_the_first_the_paper_oscillator) {
  // With the second mass coupled to nothing, the first one's switching points are the one-mass
  // simulator's, also when the second mass has its own contact (on a belt of its own speed),
  // whose switching points interleave. Measured: at most 2.6e-13, as for n = 1.
  for (const Scene& sc : paper_scenes()) {
    SimulateOptions o;
    o.periods = 40;
    const SimulationResult one = simulate(sc.p, State{sc.x0, sc.p.V, sc.phase0}, o);
    LinearSystem two = with_decoupled_mass(sc.p);
    const SystemState s0 = start(vec({sc.x0, 0.0}), vec({sc.p.V, 0.0}), sc.phase0);
    const double gap = largest_gap(one.points, simulate(two, s0, o).points);
    BOOST_TEST(gap <= 1e-12, sc.name);
    two.contacts.push_back(Contact{1, 0.5, 2.0, 2.5});
    const SystemSimulation both = simulate(two, s0, o);
    std::size_t second = 0;
    for (const SystemSwitchingPoint& q : both.points) second += q.contact == 1;
    BOOST_TEST(second > 2u, sc.name << ": the second contact switches");
    const double gap2 = largest_gap(one.points, of_first_contact(both.points));
    BOOST_TEST_MESSAGE(sc.name << ": gaps " << gap << ", " << gap2 << " with " << second << " switches of contact 2");
    BOOST_TEST(gap2 <= 1e-12, sc.name);
  }
}
