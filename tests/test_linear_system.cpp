// The n-DOF linear systems with frictional contacts (lib/linear_system, linear_flow,
// system_simulator), checked by routes that do not share their code: the one-mass simulator (its
// own closed-form flows and certified roots) for n = 1 and for a decoupled second mass; a
// Runge-Kutta-Fehlberg 7(8) integration of the second-order equations for the matrix-exponential
// flow; and the rigid-coupling limit of two equal masses for a stiff coupling.
#define BOOST_TEST_MODULE linear_system
#include <Eigen/Dense>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <map>
#include <numbers>

#include "reference_tables.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/linear_system.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/structure.hpp"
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

namespace {

// Three DOFs, a full mass matrix, a non-symmetric stiffness (a circulatory coupling) and two
// contacts, on DOFs 1 and 3.
LinearSystem three_dofs() {
  LinearSystem s;
  s.mass.resize(3, 3);
  s.mass << 2.0, 0.3, 0.0, 0.3, 1.5, 0.2, 0.0, 0.2, 1.0;
  Eigen::MatrixXd K(3, 3), C(3, 3);
  K << 40, -10, 0, -12, 30, -8, 0, -8, 20;
  C << 0.5, -0.1, 0, -0.1, 0.4, -0.05, 0, -0.05, 0.3;
  s.damping = {C, C};
  s.stiffness = {K, K};
  s.forcing = vec({20.0, 0.0, 5.0});
  s.omega = 3.0;
  s.contacts = {Contact{0, 1.0, 5.0, 6.0}, Contact{2, -0.5, 3.0, 4.0}};
  return s;
}

// The reference: the second-order equations of the free DOFs integrated by Boost.Odeint's
// Runge-Kutta-Fehlberg 7(8) at 1e-13, the held DOFs moved with their belts, the stick force
// from row k of M x'' = ... with the reference's accelerations.
struct Reference {
  const LinearSystem& s;
  JointDomain d;
  double phase0;
  Eigen::VectorXd xh0;  // the held DOFs' displacements at t = 0 (others unused)
  std::vector<int> held, free;
  Eigen::VectorXd f;    // friction on the free DOFs

  Reference(const LinearSystem& sys, JointDomain dom, double ph, Eigen::VectorXd x0) : s(sys), d(std::move(dom)), phase0(ph), xh0(std::move(x0)) {
    const int n = s.dofs();
    std::vector<int> is_held(n, 0);
    f = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < s.contacts.size(); ++i) {
      if (d[i] == 0) is_held[s.contacts[i].dof] = 1;
      else f[s.contacts[i].dof] = d[i] == 1 ? s.contacts[i].b : -s.contacts[i].b;
    }
    for (int j = 0; j < n; ++j) (is_held[j] ? held : free).push_back(j);
  }
  double V_of(int dof) const {
    for (const Contact& c : s.contacts)
      if (c.dof == dof) return c.V;
    return 0.0;
  }
  // The full x, v at time t from the free DOFs' state z = (x_F, v_F).
  void full(const std::vector<double>& z, double t, Eigen::VectorXd& x, Eigen::VectorXd& v) const {
    const int n = s.dofs(), nf = static_cast<int>(free.size());
    x.resize(n);
    v.resize(n);
    for (int k : held) x[k] = xh0[k] + V_of(k) * t, v[k] = V_of(k);
    for (int a = 0; a < nf; ++a) x[free[a]] = z[a], v[free[a]] = z[nf + a];
  }
  Eigen::VectorXd accelerations(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double t) const {
    const int nf = static_cast<int>(free.size()), m = LinearSystem::matrix_index(d);
    Eigen::MatrixXd MFF(nf, nf);
    Eigen::VectorXd rhs(nf);
    for (int a = 0; a < nf; ++a) {
      const int r = free[a];
      rhs[a] = s.forcing[r] * std::cos(phase0 + s.omega * t) - s.damping[m].row(r).dot(v) - s.stiffness[m].row(r).dot(x) - f[r];
      for (int b = 0; b < nf; ++b) MFF(a, b) = s.mass(r, free[b]);
    }
    return MFF.llt().solve(rhs);
  }
  void operator()(const std::vector<double>& z, std::vector<double>& dz, double t) const {
    Eigen::VectorXd x, v;
    full(z, t, x, v);
    const Eigen::VectorXd a = accelerations(x, v, t);
    const int nf = static_cast<int>(free.size());
    dz.resize(2 * nf);
    for (int i = 0; i < nf; ++i) dz[i] = z[nf + i], dz[nf + i] = a[i];
  }
  double stick_force(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& v, double t) const {
    const int m = LinearSystem::matrix_index(d);
    const Eigen::VectorXd a = accelerations(x, v, t);
    double F = s.forcing[k] * std::cos(phase0 + s.omega * t) - s.damping[m].row(k).dot(v) - s.stiffness[m].row(k).dot(x);
    for (std::size_t j = 0; j < free.size(); ++j) F -= s.mass(k, free[j]) * a[j];
    return F;
  }
};

}  // namespace

BOOST_AUTO_TEST_CASE(the_exponential_flow_against_runge_kutta_fehlberg) {
  // Every joint domain of the three-DOF system, from one state, over 2.5 time units (more than
  // three excitation periods): x, v, each contact's w and each stuck contact's force against
  // the reference. Measured: at most 4e-12 relative to the state's scale (the reference's own
  // tolerance, accumulated), so 1e-10 is asserted.
  const LinearSystem s = three_dofs();
  s.validate();
  const Eigen::VectorXd x0 = vec({0.3, -0.2, 0.5});
  const double phase0 = 0.7, T = 2.5;
  double worst = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const JointDomain d = {a, b};
      Eigen::VectorXd v0 = vec({1.3, 0.4, -0.9});
      const LinearDomainFlow flow(s, d);
      Eigen::VectorXd u0, u;
      flow.augment(x0, v0, phase0, u0);
      v0 = flow.v(u0);  // the held DOFs at their belts' speeds
      const Reference ref(s, d, phase0, x0);
      std::vector<double> z;
      for (int k : ref.free) z.push_back(x0[k]);
      for (int k : ref.free) z.push_back(v0[k]);
      namespace odeint = boost::numeric::odeint;
      double t = 0.0;
      for (int step = 1; step <= 10; ++step) {
        const double t1 = T * step / 10;
        if (!z.empty())
          odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_fehlberg78<std::vector<double>>()),
                                     std::cref(ref), z, t, t1, 1e-3);
        t = t1;
        Eigen::VectorXd x, v;
        ref.full(z, t, x, v);
        flow.advance(u0, t, u);
        const double scale = 1.0 + x.cwiseAbs().maxCoeff() + v.cwiseAbs().maxCoeff();
        double err = std::max((flow.x(u) - x).cwiseAbs().maxCoeff(), (flow.v(u) - v).cwiseAbs().maxCoeff()) / scale;
        for (std::size_t i = 0; i < s.contacts.size(); ++i) {
          const int k = s.contacts[i].dof;
          err = std::max(err, std::abs(flow.relative_velocity(static_cast<int>(i)).value(u) - (v[k] - s.contacts[i].V)) / scale);
          if (d[i] == 0) {
            const double F = ref.stick_force(k, x, v, t);
            for (int toward = 1; toward <= 2; ++toward)
              err = std::max(err, std::abs(flow.stick_force(static_cast<int>(i), toward).value(u) - F) / (1.0 + std::abs(F)));
          }
        }
        worst = std::max(worst, err);
        BOOST_TEST(err <= 1e-10, joint_domain_text(d) << " at t = " << t);
      }
    }
  BOOST_TEST_MESSAGE("the exponential flow against RKF78: largest relative difference " << worst);
}

BOOST_AUTO_TEST_CASE(a_stiff_coupling_moves_two_masses_as_one_of_twice_the_weight) {
  // Two masses m = 1/2, each with half the paper's spring and damper and forcing, coupled by a
  // spring kc and a damper cc; the belt holds DOF 1 only. Their centre of mass X obeys exactly the
  // paper's oscillator (mass 1) driven by the contact force F; the difference r = x1 − x2 obeys
  //   m r'' + (d + 2 cc) r' + (c/2 + 2 kc) r = −F,     |F| ≤ s always (slip ±b = ±s, stick within ±s),
  // so from r(0) = r'(0) = 0, |r| ≤ s ∫|h| ≤ s / (k_r ζ √(1 − ζ²)) (h the impulse response,
  // k_r = c/2 + 2kc, ζ = c_r / (2 √(m k_r))); r' likewise shrinks like 1/√kc, so the centre's
  // motion tends to the one-mass motion (d1 = d2 = 1 here: a split damping would have to differ
  // on both rows).
  Parameters p = Parameters::paper();
  p.domain[1].d = 1.0;
  const double m = 0.5, c = 30.0, dd = 2.0, s_lim = 30.0;
  SimulateOptions o;
  o.periods = 200;
  o.samples_per_period = 200;
  const SimulationResult one = simulate(p, State{0.0, p.V, 0.0}, o);
  BOOST_REQUIRE((one.steady.kind == SteadyKind::periodic));
  std::vector<double> gaps;
  for (double kc : {1e2, 1e4, 1e6}) {
    const double kr = c / 2 + 2 * kc, zeta = 0.5, cr = zeta * 2.0 * std::sqrt(m * kr), cc = (cr - dd / 2) / 2;
    LinearSystem two;
    two.mass = Eigen::Vector2d(m, m).asDiagonal();
    Eigen::MatrixXd K(2, 2), C(2, 2);
    K << c / 2 + kc, -kc, -kc, c / 2 + kc;
    C << dd / 2 + cc, -cc, -cc, dd / 2 + cc;
    two.damping = {C, C};
    two.stiffness = {K, K};
    two.forcing = vec({p.A0 / 2, p.A0 / 2});
    two.omega = p.omega;
    two.contacts = {Contact{0, p.V, s_lim, s_lim}};
    const SystemSimulation r = simulate(two, start(vec({0.0, 0.0}), vec({p.V, p.V}), 0.0), o);
    double rmax = 0.0;
    for (const SystemSample& q : r.samples) rmax = std::max(rmax, std::abs(q.x[0] - q.x[1]));
    const double bound = s_lim / (kr * zeta * std::sqrt(1 - zeta * zeta));
    BOOST_TEST_MESSAGE("kc = " << kc << ": max |x1 - x2| = " << rmax << " (bound " << bound << ")");
    BOOST_TEST(rmax <= bound);
    BOOST_TEST(rmax > 0.0);
    BOOST_REQUIRE((r.steady.kind == SteadyKind::periodic));
    BOOST_TEST(r.steady.periods == one.steady.periods);
    std::vector<int> maps;
    for (const JointDomain& dm : r.steady.maps) maps.push_back(dm[0]);
    // Holding mass 1 alone leaves mass 2 ringing on the stiff spring at ω2 = √((c/2 + kc)/m):
    // the held force swings beyond ±s within half of that period, so the 2-DOF orbit has sticks
    // of phase length at most Ω π/ω2 where the one mass crosses. Without them, the words agree.
    std::vector<int> slips;
    for (int l : maps)
      if (l != 0) slips.push_back(l);
    BOOST_TEST((Structure::from_maps(slips, r.steady.periods) == Structure::from_maps(one.steady.maps, one.steady.periods)));
    // The centre of mass against the one-mass motion on the common sample times.
    std::map<long long, double> one_x;
    for (const TrajectorySample& q : one.samples) one_x[std::llround(q.t * 1e9)] = q.x;
    double gap = 0.0, stick = 0.0;
    for (const SystemSample& q : r.samples)
      if (auto it = one_x.find(std::llround(q.t * 1e9)); it != one_x.end()) gap = std::max(gap, std::abs(0.5 * (q.x[0] + q.x[1]) - it->second));
    for (const SystemSwitchingPoint& q : r.steady.points)
      if (q.domain[0] == 0) stick = std::max(stick, q.duration);
    BOOST_TEST_MESSAGE("kc = " << kc << ": " << Structure::from_maps(maps, r.steady.periods).describe() << ", longest stick " << stick << ", centre within " << gap);
    BOOST_TEST(stick <= p.omega * std::numbers::pi / std::sqrt((c / 2 + kc) / m));
    gaps.push_back(gap);
  }
  // The centre's distance from the one-mass motion shrinks like 1/√kc (measured: 0.098, 0.015,
  // 0.0015 for kc = 1e2, 1e4, 1e6); at least a factor 5 per factor 100 is asserted.
  BOOST_TEST(gaps[1] <= gaps[0] / 5);
  BOOST_TEST(gaps[2] <= gaps[1] / 5);
  BOOST_TEST(gaps[2] <= 1e-2);
}

BOOST_AUTO_TEST_CASE(bad_systems_are_refused_naming_the_offence) {
  auto refused = [](const LinearSystem& s, const std::string& needle) {
    try {
      s.validate();
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find(needle) != std::string::npos, e.what() << " (expected: " << needle << ")");
      return;
    }
    BOOST_TEST(false, "accepted; expected: " << needle);
  };
  const LinearSystem good = three_dofs();
  BOOST_CHECK_NO_THROW(good.validate());
  LinearSystem s = good;
  s.mass(0, 0) = -1.0;
  refused(s, "positive definite");
  s = good;
  s.mass(0, 1) = 0.5;
  refused(s, "symmetric");
  s = good;
  s.stiffness[1] = Eigen::MatrixXd::Identity(2, 2);
  refused(s, "stiffness2 is 2x2, must be 3x3");
  s = good;
  s.forcing = vec({1.0, 2.0});
  refused(s, "forcing has 2 entries, must have 3");
  s = good;
  s.contacts[1].dof = 3;
  refused(s, "contact 2: dof = 4 must be in [1, 3]");
  s = good;
  s.contacts[1].dof = 0;
  refused(s, "contact 2: dof 1 already has contact 1");
  s = good;
  s.contacts[0].b = -1.0;
  refused(s, "contact 1: b = -1 must be at least 0");
  s = good;
  s.contacts[1].s = 1.0;
  refused(s, "contact 2: s = 1 must be at least b = 3");
  s = good;
  s.contacts[0].friction = SlipLaw::exponential;
  refused(s, "friction = \"exponential\" is not yet for several masses");
  s = good;
  s.damping[1](1, 1) = 9.0;
  refused(s, "damping1 and damping2 differ in row 2");
  s = good;
  s.stiffness[1](0, 0) = 9.0;  // the first contact's own row may differ
  BOOST_CHECK_NO_THROW(s.validate());
  s = good;
  s.omega = 0.0;
  refused(s, "omega = 0 must be positive");
  Parameters p = Parameters::paper();
  p.domain[1].b = -20.0;
  BOOST_CHECK_THROW(LinearSystem::one_mass(p), InputError);
  BOOST_CHECK_THROW(simulate(good, start(vec({0.0}), vec({0.0}), 0.0)), InputError);
}

BOOST_AUTO_TEST_CASE(joint_words_print_parse_and_round_trip) {
  // One contact: today's structures, letter for letter (the paper's 201 applies P1, P0, P2).
  BOOST_TEST(joint_word({{1}, {0}, {2}}) == Structure::from_maps({1, 0, 2}).str());
  BOOST_TEST(joint_word({{0}, {2}, {0}, {1}, {0}, {2}, {0}, {1}}) == "(0201)^2");
  // Two contacts, applied [01], [21], [01], [21]: the least rotation starts with [01] (1 < 0 < 2
  // contact by contact), the paper's order is reversed, the repeat is a power.
  const std::vector<JointDomain> m = {{2, 1}, {0, 1}, {2, 1}, {0, 1}};
  BOOST_TEST(joint_word(m) == "([21][01])^2");
  BOOST_TEST(joint_describe(m, 3) == "([21][01])^2, N = 3");
  BOOST_TEST(joint_word({{1, 0}, {2, 2}, {0, 0}}) == "[00][22][10]");
  for (const std::vector<JointDomain>& w : {m, std::vector<JointDomain>{{1, 0, 2}, {0, 0, 2}, {0, 1, 1}, {1, 0, 2}, {0, 0, 2}}}) {
    const int k = static_cast<int>(w.front().size());
    const std::vector<JointDomain> back = joint_parse(joint_word(w), k);
    BOOST_TEST(same_joint_word(back, w), joint_word(w));
    BOOST_TEST(joint_word(back) == joint_word(w));
  }
  BOOST_TEST(same_joint_word(joint_parse("[10] ([01][22])^2", 2), {{2, 2}, {0, 1}, {2, 2}, {0, 1}, {1, 0}}));
  BOOST_TEST(!same_joint_word(joint_parse("[10][01]", 2), joint_parse("[10][10]", 2)));
  auto refused = [](const std::string& text, int k, const std::string& needle) {
    try {
      joint_parse(text, k);
    } catch (const InputError& e) {
      BOOST_TEST(std::string(e.what()).find(needle) != std::string::npos, e.what());
      return;
    }
    BOOST_TEST(false, text << " accepted");
  };
  refused("[0]", 2, "expected a digit 0, 1 or 2 at column 3");
  refused("[012]", 2, "expected ']' after 2 digits at column 4");
  refused("01", 2, "expected '[' (a letter of 2 contacts) at column 1");
  refused("([01]", 2, "expected ')'");
  refused("([01])^0", 2, "exponent");
  refused("", 1, "empty");
  refused("[01])", 2, "')' has no '('");
}

BOOST_AUTO_TEST_CASE(runs_that_stick_never_touch_or_are_too_long_say_so) {
  LinearSystem s = three_dofs();
  for (Contact& c : s.contacts) c.b = c.s = 1e4;  // no force of the run reaches them
  s.contacts.push_back(Contact{1, 1.0, 1e4, 1e4});
  SystemState x0 = start(vec({0.0, 0.0, 0.0}), vec({1.0, 1.0, -0.5}), 0.0);
  SimulateOptions o;
  o.periods = 50;
  const SystemSimulation stuck = simulate(s, x0, o);
  BOOST_TEST((stuck.steady.kind == SteadyKind::stuck), stuck.steady.reason);
  BOOST_TEST((stuck.final_domain == JointDomain{0, 0, 0}));
  // A belt far faster than the mass can move: w < 0 throughout, no contact reaches w = 0.
  LinearSystem fast = three_dofs();
  fast.contacts = {Contact{0, 100.0, 5.0, 6.0}};
  const SystemSimulation nm = simulate(fast, start(vec({0.0, 0.0, 0.0}), vec({0.0, 0.0, 0.0}), 0.0), o);
  BOOST_TEST((nm.steady.kind == SteadyKind::no_contact), nm.steady.reason);
  BOOST_TEST(nm.points.empty());
  // A settled run stops early; an observer's request stops it.
  o.periods = 400;
  o.stop_when_settled = true;
  const SystemSimulation settled = simulate(LinearSystem::one_mass(Parameters::paper()), start(vec({0.0}), vec({1.0}), 0.0), o);
  BOOST_TEST((settled.stop == SimulationStop::settled));
  BOOST_TEST((settled.steady.kind == SteadyKind::periodic));
  BOOST_TEST(settled.simulated_periods < 100.0);
  o.stop_when_settled = false;
  o.progress = [](const Progress&) { return Control::stop; };
  const SystemSimulation stopped = simulate(with_decoupled_mass(Parameters::paper()), start(vec({0.0, 0.0}), vec({1.0, 0.0}), 0.0), o);
  BOOST_TEST(stopped.simulated_periods < 400.0);
  // Too long a run is refused before it starts.
  LinearSystem slow = LinearSystem::one_mass(Parameters::paper());
  slow.omega = 1e-6;
  BOOST_CHECK_THROW(simulate(slow, start(vec({0.0}), vec({1.0}), 0.0)), InputError);
}

namespace {

// e^{A} in 50 digits: Taylor series of A/2^k (‖A/2^k‖ ≤ 1/8) to rounding, then k squarings.
using R50 = boost::multiprecision::cpp_bin_float_50;
using M50 = std::vector<std::vector<R50>>;
M50 product(const M50& a, const M50& b) {
  const std::size_t N = a.size();
  M50 c(N, std::vector<R50>(N, R50(0)));
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 0; k < N; ++k)
      if (a[i][k] != 0)
        for (std::size_t j = 0; j < N; ++j) c[i][j] += a[i][k] * b[k][j];
  return c;
}
M50 exponential50(const Eigen::MatrixXd& A) {
  const std::size_t N = static_cast<std::size_t>(A.rows());
  int k = 0;
  double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.125) norm /= 2, ++k;
  M50 B(N, std::vector<R50>(N)), E(N, std::vector<R50>(N, R50(0))), term(N, std::vector<R50>(N, R50(0)));
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) B[i][j] = R50(A(i, j)) / boost::multiprecision::pow(R50(2), k);
    E[i][i] = term[i][i] = 1;
  }
  for (int m = 1; m <= 60; ++m) {
    term = product(term, B);
    for (auto& row : term)
      for (auto& t : row) t /= m;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) E[i][j] += term[i][j];
  }
  for (int s = 0; s < k; ++s) E = product(E, E);
  return E;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_stiff_coupling_flows_as_the_50_digit_exponential) {
  // Two unit masses on springs 1 coupled by kc = 1e4 (so the generator's entries span 1 to 2e4
  // and the fast mode rings at ω ≈ 141): every column of e^{S t} (the flow of each unit start)
  // against the 50-digit Taylor series with scaling and squaring (independent code), each entry's
  // error relative to its row's and its column's largest entries of the reference (x rows are
  // ω² smaller than v rows), over t = 0.1, 1, 3 (up to 67 fast periods). Measured: 1.1e-12 with
  // the balancing, 2.1e-9 without (Eigen's exp() of S itself); 5e-12 is asserted.
  LinearSystem s;
  s.mass = Eigen::MatrixXd::Identity(2, 2);
  const double kc = 1e4;
  Eigen::MatrixXd K(2, 2), C(2, 2);
  K << 1 + kc, -kc, -kc, 1 + kc;
  C << 0.02, -0.01, -0.01, 0.02;
  s.damping = {C, C};
  s.stiffness = {K, K};
  s.forcing = vec({1.0, 0.0});
  s.omega = 1.3;
  s.contacts = {Contact{0, 1.0, 0.5, 0.6}};
  double worst = 0.0;
  for (const JointDomain& d : {JointDomain{1}, JointDomain{0}})
    for (double t : {0.1, 1.0, 3.0}) {
      const LinearDomainFlow f(s, d);
      const M50 ref = exponential50(f.generator() * t);
      const int N = f.size();
      Eigen::MatrixXd R(N, N), E(N, N);
      Eigen::VectorXd e, u;
      for (int j = 0; j < N; ++j) {
        e = Eigen::VectorXd::Unit(N, j);
        f.advance(e, t, u);
        E.col(j) = u;
        for (int i = 0; i < N; ++i) R(i, j) = static_cast<double>(ref[i][j]);
      }
      const Eigen::VectorXd row = R.cwiseAbs().rowwise().maxCoeff(), col = R.cwiseAbs().colwise().maxCoeff().transpose();
      double err = 0.0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          if (row[i] > 0 && col[j] > 0) err = std::max(err, std::abs(E(i, j) - R(i, j)) / std::min(row[i], col[j]));
      BOOST_TEST_MESSAGE("stiff coupling, " << joint_domain_text(d) << ", t = " << t << ": largest relative error " << err);
      worst = std::max(worst, err);
      BOOST_TEST(err <= 5e-12, joint_domain_text(d) << " at t = " << t);
    }
  BOOST_TEST_MESSAGE("stiff coupling: largest relative error of the exponential " << worst);
}

BOOST_AUTO_TEST_CASE(the_exponential_of_every_pade_degree_against_50_digits) {
  // The flows' own exponential (linear_flow.cpp: Eigen's Padé degrees 3 to 13 by the norm, with
  // its products and LU written for small matrices) on the two masses' joint domains, at times
  // from 1e-6 (degree 3) to 3 (degree 13 with squarings), against the 50-digit Taylor series
  // (independent code); each entry relative to its row's and column's largest (as above). Also
  // the flight's Jacobian column ∂u/∂t = S u against the reference's S e^{S t} u0.
  LinearSystem s;
  s.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
  Eigen::MatrixXd K(2, 2), C(2, 2);
  K << 25, -5, -5, 5;
  C << 0.4, -0.1, -0.1, 0.1;
  s.damping = {C, C};
  s.stiffness = {K, K};
  s.forcing = vec({60.0, 0.0});
  s.omega = 4.0;
  s.contacts = {Contact{0, 1.0, 20.0, 25.0}, Contact{1, 1.0, 4.0, 5.0}};
  double worst = 0.0;
  for (const JointDomain& d : {JointDomain{1, 2}, JointDomain{0, 1}, JointDomain{2, 0}})
    for (double t : {1e-6, 2e-3, 0.01, 0.05, 0.3, 1.0, 3.0}) {
      const LinearDomainFlow f(s, d);
      const M50 ref = exponential50(f.generator() * t);
      const int N = f.size();
      Eigen::MatrixXd R(N, N), E;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) R(i, j) = static_cast<double>(ref[i][j]);
      Eigen::VectorXd u0 = Eigen::VectorXd::LinSpaced(N, -1.0, 2.0), u, du;
      f.augment(u0.head(2), u0.segment(2, 2), 0.7, u0);
      f.flight(u0, t, u, E, du);
      const Eigen::VectorXd row = R.cwiseAbs().rowwise().maxCoeff(), col = R.cwiseAbs().colwise().maxCoeff().transpose();
      double err = 0.0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          if (row[i] > 0 && col[j] > 0) err = std::max(err, std::abs(E(i, j) - R(i, j)) / std::min(row[i], col[j]));
      const Eigen::VectorXd ur = R * u0, dur = f.generator() * ur;
      err = std::max({err, (u - ur).cwiseAbs().maxCoeff() / ur.cwiseAbs().maxCoeff(), (du - dur).cwiseAbs().maxCoeff() / dur.cwiseAbs().maxCoeff()});
      worst = std::max(worst, err);
      BOOST_TEST(err <= 1e-13, joint_domain_text(d) << " at t = " << t << ": " << err);
    }
  BOOST_TEST_MESSAGE("every Padé degree: largest relative error of the exponential " << worst);
}
