// The maps P1, P2 (first return to y = V) and P0 (stick to its end), and the force criteria.
// The independent route is brute force: dense sampling of the exact flow, or closed-form
// construction of near-grazing flights whose true first return is known.
#define BOOST_TEST_MODULE maps
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "flow50.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/stick_map.hpp"

using namespace stickslip;

namespace {

// First sign change of y(τ) - V on a uniform grid of n steps, refined by bisection.
std::optional<double> brute_first_return(const Parameters& p, int alpha, double x0, double y0, double phase0,
                                         double horizon, int n) {
  const LinearOscillator<double> o = p.oscillator(alpha);
  const double sigma = alpha == 1 ? 1.0 : -1.0;
  auto g = [&](double t) { return sigma * (flow(o, x0, y0, phase0, t).y - p.V); };
  double tl = 0.0;
  for (int k = 1; k <= n; ++k) {
    double tr = horizon * k / n;
    if (g(tr) <= 0.0) {
      if (k == 1 && y0 == p.V) tl = horizon * 1e-9;  // skip the trivial root at τ = 0
      for (int it = 0; it < 200 && tr - tl > 1e-15 * tr; ++it) {
        const double m = 0.5 * (tl + tr);
        (g(m) > 0.0 ? tl : tr) = m;
      }
      return 0.5 * (tl + tr);
    }
    tl = tr;
  }
  return std::nullopt;
}

Parameters random_scene(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Parameters p = Parameters::paper();
  p.omega = std::pow(10.0, -0.5 + 2.5 * U(gen));
  p.A0 = 20.0 + 150.0 * U(gen);
  p.domain[0].d = 2.0 * U(gen);
  p.domain[1].d = 0.5 * U(gen);
  p.domain[0].c = 5.0 + 60.0 * U(gen);
  p.domain[1].c = p.domain[0].c;
  p.set(Param::b, 5.0 + 40.0 * U(gen));
  return p;
}

}  // namespace

BOOST_AUTO_TEST_CASE(flight_first_return_matches_dense_sampling) {
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int compared = 0, finer = 0;
  for (int i = 0; i < 400; ++i) {
    const Parameters p = random_scene(gen);
    const int alpha = 1 + (i % 2);
    const double phase0 = 2.0 * M_PI * U(gen);
    // A crossing start: the force points into Ω_α.
    const BoundaryForces f = boundary_forces(p, 0.0, phase0);
    const double F = alpha == 1 ? f.F1 : f.F2;
    const double x0 = (alpha == 1 ? (F - 5.0 - 10.0 * U(gen)) : (F + 5.0 + 10.0 * U(gen))) / p.coefficients(alpha).c;
    const double horizon = 3.0 * 2.0 * M_PI / p.omega;
    const FlightMap map(p, alpha);
    const Arrival a = map(x0, p.V, phase0, horizon);
    BOOST_REQUIRE(a.end != FlightEnd::leaves_domain);
    const auto brute = brute_first_return(p, alpha, x0, p.V, phase0, horizon, 20000);
    if (!brute) {
      BOOST_TEST(!a.returned(), "case " << i << ": the map returns at " << a.duration << ", dense sampling never");
      continue;
    }
    BOOST_REQUIRE(a.returned());
    if (a.duration < *brute - 1e-9) {
      // The map found an earlier return that the grid stepped over: it must be a real root.
      const double y = flow(p.oscillator(alpha), x0, p.V, phase0, a.duration).y;
      BOOST_TEST(std::abs(y - p.V) <= 1e-9);
      ++finer;
      continue;
    }
    BOOST_TEST(std::abs(a.duration - *brute) <= 1e-10 * (1.0 + *brute), "case " << i);
    ++compared;
  }
  BOOST_TEST_MESSAGE(compared << " flights agree with dense sampling, " << finer << " earlier returns found between grid points");
  BOOST_TEST(compared > 350);
}

// A flight in Ω1 whose interior minimum y_m sits at V + δ: for δ < 0 the flight dips below the
// boundary for a time ~ 2√(2|δ|/y'') and must return there; for δ > 0 it must fly past.
BOOST_AUTO_TEST_CASE(near_grazing_flights_are_decided_exactly) {
  Parameters p = Parameters::paper();
  p.omega = 2.4;
  const LinearOscillator<double> o = p.oscillator(1);
  const double x0 = -1.0, y0 = 6.0, phase0 = 0.3;
  // The first interior minimum of y: the first root of F1 along the flow with F1 rising, by
  // bisection on a fine grid (independent of the map's certification).
  auto acc = [&](double t) {
    const PhaseState<double> z = flow(o, x0, y0, phase0, t);
    return force(o, z.x, z.y, phase0 + o.omega * t);
  };
  double tl = 0.0, tr = 0.0;
  bool found = false;
  for (int k = 1; k <= 100000 && !found; ++k) {
    tr = 3.0 * k / 100000;
    if (acc(tl) < 0.0 && acc(tr) >= 0.0) found = true;
    else tl = tr;
  }
  BOOST_REQUIRE(found);
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (tl + tr);
    (acc(m) < 0.0 ? tl : tr) = m;
  }
  const double tm = 0.5 * (tl + tr);
  const PhaseState<double> zm = flow(o, x0, y0, phase0, tm);
  const double ypp = -o.A0 * o.omega * std::sin(phase0 + o.omega * tm) - o.c * zm.y;  // y'' at the minimum (F1 = 0)
  BOOST_REQUIRE(ypp > 0.0);
  for (double delta : {-1e-4, -1e-8, -1e-11, 1e-11, 1e-8}) {
    Parameters q = p;
    q.V = zm.y + (-delta);  // minimum at V + δ
    const Arrival a = FlightMap(q, 1)(x0, y0, phase0, 3.0);
    if (delta < 0.0) {
      BOOST_REQUIRE(a.returned());
      const double expected = tm - std::sqrt(2.0 * -delta / ypp);
      BOOST_TEST(std::abs(a.duration - expected) <= 1e-3 * std::sqrt(-delta / ypp) + 1e-9, "delta " << delta);
    } else {
      BOOST_TEST((!a.returned() || a.duration > tm + 1e-3), "delta " << delta << " returned at " << a.duration);
    }
  }
}

BOOST_AUTO_TEST_CASE(flight_start_must_enter_the_domain) {
  const Parameters p = Parameters::paper();
  const BoundaryForces f = boundary_forces(p, 0.0, 1.0);
  // At x = 0, φ = 1: F1 = 90 cos 1 - 32 = 16.6 > 0, F2 > 0: the flow enters Ω1, not Ω2.
  BOOST_REQUIRE(f.F1 > 0.0);
  BOOST_TEST(FlightMap(p, 1)(0.0, p.V, 1.0, 10.0).returned());
  BOOST_TEST((FlightMap(p, 2)(0.0, p.V, 1.0, 10.0).end == FlightEnd::leaves_domain));
  // A state inside the other domain is refused too.
  BOOST_TEST((FlightMap(p, 1)(0.0, p.V - 0.5, 1.0, 10.0).end == FlightEnd::leaves_domain));
}

BOOST_AUTO_TEST_CASE(flight_without_return_reports_the_horizon) {
  Parameters p = Parameters::paper();
  p.A0 = 1.0;  // weak excitation: a flight from high above never comes back to y = V = 1 ...
  p.V = -50.0;  // ... when the belt runs far below the oscillation
  const Arrival a = FlightMap(p, 1)(0.0, 0.0, 0.0, 100.0);
  BOOST_TEST((a.end == FlightEnd::horizon));
  BOOST_TEST(a.duration == 100.0);
}

BOOST_AUTO_TEST_CASE(stick_ends_where_dense_sampling_says) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int n = 0;
  for (int i = 0; i < 300; ++i) {
    const Parameters p = random_scene(gen);
    const double phase0 = 2.0 * M_PI * U(gen);
    const BoundaryForces f0 = boundary_forces(p, 0.0, phase0);
    // Place x0 so that F1 < 0 < F2 (a stick point).
    const double gap = f0.F2 - f0.F1;
    const double target_F1 = -gap * (0.05 + 0.9 * U(gen));
    const double x0 = (f0.F1 - target_F1) / p.coefficients(1).c;
    const StickMap stick(p);
    const double horizon = 3.0 * 2.0 * M_PI / p.omega;
    const StickEnd e = stick(x0, phase0, horizon);
    // Brute force on a grid of 50000 steps.
    double t_end = -1.0;
    int side = 0;
    for (int k = 1; k <= 50000; ++k) {
      const double t = horizon * k / 50000;
      const double F1 = stick.boundary_force(1, x0 + p.V * t, phase0 + p.omega * t);
      const double F2 = stick.boundary_force(2, x0 + p.V * t, phase0 + p.omega * t);
      if (F1 >= 0.0 || F2 <= 0.0) {
        t_end = t;
        side = (F1 >= 0.0) ? 1 : 2;
        break;
      }
    }
    if (t_end < 0.0) {
      BOOST_TEST(!e.ended);
      continue;
    }
    BOOST_REQUIRE(e.ended);
    if (e.duration < t_end - horizon / 50000 - 1e-12) {
      // An exit the grid stepped over; it must be a real zero of the exit force.
      BOOST_TEST(std::abs(e.leaves_to == 1 ? e.F1 : e.F2) <= 1e-9);
      continue;
    }
    BOOST_TEST(e.leaves_to == side, "case " << i);
    BOOST_TEST(std::abs(e.duration - t_end) <= horizon / 50000 + 1e-12, "case " << i);
    BOOST_TEST(std::abs(e.leaves_to == 1 ? e.F1 : e.F2) <= 1e-10);
    ++n;
  }
  BOOST_TEST(n > 250);
}

BOOST_AUTO_TEST_CASE(force_criteria_classify_every_kind) {
  const Parameters p = Parameters::paper();  // F2 - F1 = 62 on the boundary
  const double phase = 0.7;
  const BoundaryForces at0 = boundary_forces(p, 0.0, phase);
  // x that puts F1 at a chosen value (F1 decreases with x at rate c1 = 30).
  auto x_for_F1 = [&](double F1) { return (at0.F1 - F1) / p.coefficients(1).c; };
  auto kind = [&](double F1, Approach from) { return classify_boundary_point(p, x_for_F1(F1), phase, from, 1e-9).kind; };
  BOOST_TEST((kind(-70.0, Approach::from_domain_1) == BoundaryKind::crossing_1_to_2));  // F1 = -70, F2 = -8
  BOOST_TEST((kind(10.0, Approach::from_domain_2) == BoundaryKind::crossing_2_to_1));
  BOOST_TEST((kind(-20.0, Approach::from_domain_1) == BoundaryKind::stick));            // F1 = -20 < 0 < F2 = 42
  const BoundaryPoint s = classify_boundary_point(p, x_for_F1(-20.0), phase, Approach::from_stick, 1e-9);
  BOOST_TEST(std::abs(s.margin - 20.0) < 1e-9);  // the nearer force decides the margin
  // F1 = 0: its rate decides. dF1/dt = -c1 V - A0 Ω sin φ at y = V.
  const double DF1 = -p.coefficients(1).c * p.V - p.A0 * p.omega * std::sin(phase);
  BOOST_REQUIRE(DF1 < 0.0);  // at φ = 0.7, Ω = 4, the force F1 is falling
  BOOST_TEST((kind(0.0, Approach::from_stick) == BoundaryKind::stick));
  // A phase where F1 rises: the stick ends towards Ω1; arriving from Ω1 it is a grazing.
  const double rising = 4.0;
  const BoundaryForces r0 = boundary_forces(p, 0.0, rising);
  BOOST_REQUIRE(r0.DF1 > 0.0);
  const double xr = r0.F1 / p.coefficients(1).c;
  BOOST_TEST((classify_boundary_point(p, xr, rising, Approach::from_stick, 1e-9).kind == BoundaryKind::stick_end_to_1));
  BOOST_TEST((classify_boundary_point(p, xr, rising, Approach::from_domain_1, 1e-9).kind == BoundaryKind::grazing_1));
  // F2 = 0 while falling: stick end towards Ω2, or a grazing in Ω2.
  double falling = 0.7;
  const BoundaryForces f0 = boundary_forces(p, 0.0, falling);
  BOOST_REQUIRE(f0.DF2 < 0.0);
  const double xf = f0.F2 / p.coefficients(2).c;
  BOOST_TEST((classify_boundary_point(p, xf, falling, Approach::from_stick, 1e-9).kind == BoundaryKind::stick_end_to_2));
  BOOST_TEST((classify_boundary_point(p, xf, falling, Approach::from_domain_2, 1e-9).kind == BoundaryKind::grazing_2));
  // A source (F1 > 0 > F2) needs F2 - F1 < 0, which only unequal stiffnesses allow, far out:
  // c2 = 20, A0 = 200 at φ = π, x = -8 gives F1 = 8, F2 = -10.
  Parameters q = p;
  q.domain[1].c = 20.0;
  q.A0 = 200.0;
  const BoundaryPoint src = classify_boundary_point(q, -8.0, M_PI, Approach::from_domain_1);
  BOOST_TEST(std::abs(src.forces.F1 - 8.0) < 1e-9);
  BOOST_TEST(std::abs(src.forces.F2 + 10.0) < 1e-9);
  BOOST_TEST((src.kind == BoundaryKind::repelling));
}

// ---- Regression cases from the physics review ----

BOOST_AUTO_TEST_CASE(tangent_starts_with_small_curvature_return_after_their_true_duration) {
  // A flight that leaves y = V where a stick ends (F_α = 0) with a small G'' = ε c V returns after
  // ~3G''/|G'''|. Below ε ~ 1e-8 such flights came back with duration 0 (then the simulator saw
  // chattering), and the noise of F_α computed directly (~1e-14) cost up to 7e-7 of the others.
  // The phases are chosen for G'' = ε c V and G''' < 0; the tolerance is the conditioning of the
  // return time on the rounding of G'' (~1e-15 c V / G''), as measured, with a margin.
  struct Case {
    int alpha;
    double omega, phase0, eps;
  };
  std::vector<Case> cases;
  for (int alpha = 1; alpha <= 2; ++alpha)
    for (double omega : {0.8, 2.4, 3.012011176153742, 5.5})
      for (double eps : {1e-2, 1e-5, 1e-7, 1e-8, 1e-9}) {
        const Parameters p = [&] { Parameters q = Parameters::paper(); q.omega = omega; return q; }();
        const LinearOscillator<double> o = p.oscillator(alpha);
        const double sigma = alpha == 1 ? 1.0 : -1.0;
        const double s = -o.c * p.V * (1.0 + sigma * eps) / (o.A0 * omega);  // G'' = σ(-A0 Ω sin φ - c V) = ε c V
        const double phase0 = alpha == 1 ? std::asin(s) : M_PI - std::asin(s);  // σ cos φ > 0: G''' < 0
        cases.push_back({alpha, omega, phase0, eps});
      }
  // The reviewer's reproducer: the paper's scene at Ω = 3.012011176153742 (G'' = 3.1e-7).
  cases.push_back({1, 3.012011176153742, -0.11089518148622515, 0.0});
  int checked = 0;
  for (const Case& k : cases) {
    Parameters p = Parameters::paper();
    p.omega = k.omega;
    const LinearOscillator<double> o = p.oscillator(k.alpha);
    const double sigma = k.alpha == 1 ? 1.0 : -1.0;
    const double x0 = (o.A0 * std::cos(k.phase0) - o.b - 2.0 * o.d * p.V) / o.c;
    const double G2 = sigma * (-o.A0 * o.omega * std::sin(k.phase0) - o.c * p.V);
    const double G3 = sigma * (-o.A0 * o.omega * o.omega * std::cos(k.phase0)) - 2.0 * o.d * G2;
    BOOST_REQUIRE(G2 > 0.0);
    BOOST_REQUIRE(G3 < 0.0);
    const double t_est = -3.0 * G2 / G3;
    const auto ref = ref50::tangent_return50(p, k.alpha, k.phase0, t_est);
    BOOST_REQUIRE_MESSAGE(ref, "no reference return for alpha " << k.alpha << " omega " << k.omega << " eps " << k.eps);
    const Arrival a = FlightMap(p, k.alpha)(x0, p.V, k.phase0, 20.0 * t_est + 1.0, true);
    BOOST_REQUIRE_MESSAGE(a.returned(), "alpha " << k.alpha << " omega " << k.omega << " eps " << k.eps);
    BOOST_TEST(a.duration > 0.0);
    const double err = ref50::rel50(a.duration, *ref);
    BOOST_TEST(err <= 1e-12 + 1e-15 * o.c * p.V / G2, "alpha " << k.alpha << " omega " << k.omega << " G''/(cV) "
                                                              << G2 / (o.c * p.V) << ": " << a.duration << " vs "
                                                              << static_cast<double>(*ref) << " (" << err << ")");
    ++checked;
  }
  BOOST_TEST(checked == 41);
}

BOOST_AUTO_TEST_CASE(an_undecided_tangency_is_not_passed_over_for_a_later_root) {
  // G = (t - 0.3)^4 (0.9 - t) on [0, 1]: a fourfold root at 0.3, where G = G' = G'' = 0 and no
  // bound decides, then a simple root at 0.9. With a tight local bound on G''' the undecided
  // intervals stay few, so the bisection reaches its depth limit at 0.3 with budget to spare: the
  // search must then report the degenerate tangency, not certify the later root as the first
  // (the right half used to be searched regardless, and returned 0.9).
  auto at = [](double t) {
    const double u = t - 0.3, w = 0.9 - t;
    RootSample r;
    r.t = t;
    r.g = u * u * u * u * w;
    r.g1 = 4.0 * u * u * u * w - u * u * u * u;
    r.g2 = 12.0 * u * u * w - 8.0 * u * u * u;
    return r;
  };
  // G''' = 24 u w - 36 u², so |G'''| ≤ 21.6 U + 36 U² with U = max |u| on the interval (at an end).
  auto bound = [](const RootSample& l, const RootSample& r) {
    const double U = std::max(std::abs(l.t - 0.3), std::abs(r.t - 0.3));
    return (21.6 * U + 36.0 * U * U) * (1.0 + 1e-12);
  };
  RootSearchStats stats;
  const auto br = first_root_in(at(0.0), at(1.0), at, bound, stats);
  BOOST_TEST(!br.has_value(), "returned a bracket ending at " << (br ? br->hi.t : 0.0));
  BOOST_TEST(stats.degenerate);
  BOOST_TEST(stats.bisections < 512);  // the depth limit, not the budget, ended it
}

// FlightMap keeps the last few interior-minima walks of each thread by their exact inputs (a
// continuation step asks twice at the same point). A kept result must be the right one and must
// not outlive its inputs: each case asked twice in a row (the second time from what was kept),
// and all of them again after the others (more than are kept), gives exactly what a fresh thread,
// which has none kept, gives. Consecutive cases differ in one input each, every input of the key
// in turn. Each minimum of a flight from inside its domain is one of the flow's: G' = F = 0
// there, G its distance to y = V.
BOOST_AUTO_TEST_CASE(interior_minima_are_the_flows_whatever_was_walked_before) {
  struct Case {
    Parameters p;
    int alpha;
    double x0, y0, phase0, tau;
    bool tangent;
    bool inside;  // starts inside Ω_alpha (not on y = V): its minima are checked against the flow
  };
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Case> cases;
  for (int alpha : {2, 1}) {
    const Parameters p = random_scene(gen);
    const double sigma = alpha == 1 ? 1.0 : -1.0;
    Case c{p, alpha, -2.0 + 4.0 * U(gen), p.V + sigma * 0.5 * U(gen), 2.0 * M_PI * U(gen), 3.0 * 2.0 * M_PI / p.omega, false, true};
    cases.push_back(c);
    for (int change = 0; change < 12; ++change) {
      Case d = cases.back();
      LinearOscillator<double> o = d.p.oscillator(d.alpha);
      DomainCoefficients& dc = d.p.domain[static_cast<std::size_t>(d.alpha - 1)];
      switch (change) {
        case 0: d.p.A0 *= 1.01; break;
        case 1: d.p.omega *= 1.01; break;
        case 2: dc.d += 0.01; break;
        case 3: dc.b += 0.3; break;
        case 4: dc.c *= 1.01; break;
        case 5: d.x0 += 0.01; break;
        case 6: d.y0 += sigma * 0.01; break;
        case 7: d.phase0 += 0.01; break;
        case 8: d.tau *= 0.9; break;
        case 9: d.p.V -= sigma * 0.05; break;  // the start stays inside
        case 10:  // a stick's end on y = V, where F_alpha = 0: a tangent start
          d.y0 = d.p.V;
          d.x0 = (o.A0 * std::cos(d.phase0) - o.b - 2.0 * o.d * d.p.V) / o.c;
          d.tangent = true;
          d.inside = false;
          break;
        case 11: d.tangent = false; break;  // the same start, not marked tangent
      }
      cases.push_back(d);
    }
  }
  {  // the other domain from the same start, with the same coefficients, nothing else changed
     // (after its twin, so that a key without the domain would find the twin's walk kept)
    Case d = cases.front();
    d.p.domain[0] = d.p.domain[1];
    cases.push_back(d);
    d.alpha = 3 - d.alpha;
    d.inside = false;
    cases.push_back(d);
  }
  auto walk = [](const Case& c) { return FlightMap(c.p, c.alpha).interior_minima(c.x0, c.y0, c.phase0, c.tau, c.tangent); };
  std::vector<std::vector<FlightMap::Minimum>> fresh(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) std::thread([&, i] { fresh[i] = walk(cases[i]); }).join();
  auto same = [](const std::vector<FlightMap::Minimum>& a, const std::vector<FlightMap::Minimum>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k].t != b[k].t || a[k].g != b[k].g || a[k].through_start != b[k].through_start || a[k].through_end != b[k].through_end)
        return false;
    return true;
  };
  for (int round = 0; round < 2; ++round)
    for (std::size_t i = 0; i < cases.size(); ++i)
      for (int ask = 0; ask < 2; ++ask) BOOST_TEST(same(walk(cases[i]), fresh[i]), "case " << i << ", round " << round << ", ask " << ask);
  int with_minima = 0, differ = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    differ += i > 0 && !same(fresh[i], fresh[i - 1]);
    if (!c.inside) continue;
    const LinearOscillator<double> o = c.p.oscillator(c.alpha);
    const double sigma = c.alpha == 1 ? 1.0 : -1.0;
    with_minima += !fresh[i].empty();
    for (const FlightMap::Minimum& m : fresh[i]) {
      const PhaseState<double> z = flow(o, c.x0, c.y0, c.phase0, m.t);
      const double F = force(o, z.x, z.y, c.phase0 + o.omega * m.t);
      BOOST_TEST(std::abs(m.g - sigma * (z.y - c.p.V)) <= 1e-9 * (1.0 + std::abs(z.y)), "case " << i);
      BOOST_TEST(std::abs(F) <= 1e-7 * (std::abs(o.A0) + std::abs(o.b) + o.c * std::abs(z.x) + 1.0), "case " << i);
    }
  }
  BOOST_TEST(with_minima >= 10);  // the cases do reach minima: the comparisons above are not empty
  // Nearly every change of one input changes the result, so a key that missed it would be seen.
  BOOST_TEST(differ >= static_cast<int>(cases.size()) - 4, differ << " of " << cases.size() - 1 << " consecutive cases differ");
}
