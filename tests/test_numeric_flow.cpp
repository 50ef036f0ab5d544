// The numeric flow (numeric_flow.hpp) by independent routes: the exact flow on linear domains,
// a 50-digit Bulirsch-Stoer reference on nonlinear ones, central differences for every
// sensitivity, and the invariant that moving the start along the flow is a pure time shift.
#define BOOST_TEST_MODULE numeric_flow
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

#include "flow50_numeric.hpp"
#include "stickslip/flow.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/parameters.hpp"

using namespace stickslip;

namespace {

Parameters stribeck(SlipLaw law, double delta = 1.0) {
  Parameters p = Parameters::paper();
  p.friction = law;
  p.set(Param::s1, 45.0);
  p.set(Param::s2, -45.0);
  p.vs = 0.7;
  p.delta = delta;
  return p;
}

Parameters duffing(double k) {
  Parameters p = Parameters::paper();
  p.set(Param::cubic, k);
  return p;
}

double rel(double a, double b, double scale) { return std::abs(a - b) / scale; }

}  // namespace

BOOST_AUTO_TEST_CASE(linear_domains_agree_with_the_exact_flow) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Parameters p = Parameters::paper();
    p.omega = 0.5 + 20.0 * U(gen);
    p.domain[0].d = 3.0 * U(gen);
    p.domain[1].d = -0.2 + 0.4 * U(gen);
    const int alpha = 1 + trial % 2;
    const DomainModel<double> m = p.domain_model(alpha);
    const NumericFlow nf(m, 1e-12);
    const double x0 = -2.0 + 4.0 * U(gen), w0 = (alpha == 1 ? 1.0 : -1.0) * 3.0 * U(gen), phase0 = 6.0 * U(gen);
    const double tau = (trial % 3 == 0 ? 1e-4 : 1.0) * (0.01 + 2.0 * U(gen));
    const SlipState z = nf.advance(x0, w0, phase0, tau);
    const PhaseState<double> e = flow(p.oscillator(alpha), x0, p.V + w0, phase0, tau);
    const double X = 1.0 + std::abs(e.x), Y = 10.0 + std::abs(e.y);
    worst = std::max({worst, rel(z.x, e.x, X), rel(p.V + z.w, e.y, Y)});
  }
  BOOST_TEST_MESSAGE("numeric vs exact, rtol 1e-12: worst scaled error " << worst);
  BOOST_TEST(worst < 1e-9);
}

BOOST_AUTO_TEST_CASE(short_flights_keep_the_relative_precision_of_w) {
  // From the boundary w(τ) ≈ K0 τ: its relative error must not grow as τ shrinks.
  const Parameters p = stribeck(SlipLaw::exponential);
  const DomainModel<double> m = p.domain_model(1);
  const NumericFlow nf(m, 1e-10);
  const double phase0 = 0.3, x0 = -1.0;
  const double K0 = m.boundary_force(x0, phase0);
  BOOST_REQUIRE(K0 > 0.0);
  for (double tau : {1e-3, 1e-6, 1e-9, 1e-12}) {
    const SlipState z = nf.advance(x0, 0.0, phase0, tau);
    const auto r = ref50::flow50(m, x0, p.V, phase0, tau);
    const double w50 = r[1] - p.V;  // rounding of y50 - V: only good to 1e-16/|w|
    BOOST_TEST(std::abs(z.w / tau - K0) < 1e-3 * K0 + 1e3 * tau * std::abs(K0) * m.rate());
    if (tau >= 1e-6) BOOST_TEST(std::abs(z.w - w50) <= 1e-9 * std::abs(w50) + 4e-16 * p.V);
  }
}

BOOST_AUTO_TEST_CASE(nonlinear_flows_agree_with_the_50_digit_reference, *boost::unit_test::label("slow")) {
  struct Case {
    Parameters p;
    int alpha;
    double x0, w0, phase0, tau;
  };
  const Case cases[] = {
      {stribeck(SlipLaw::exponential), 1, -0.5, 0.0, 0.2, 0.4},
      {stribeck(SlipLaw::exponential), 2, 0.8, -0.5, 2.0, 1.0},
      {stribeck(SlipLaw::exponential, 2.0), 2, 0.8, -0.3, 2.0, 1.0},
      {stribeck(SlipLaw::rational), 2, 0.5, -2.0, 1.0, 1.5},
      {duffing(50.0), 1, -2.0, 3.0, 0.5, 1.0},
      {duffing(-2.0), 2, 1.0, -1.0, 4.0, 0.8},
  };
  for (double rtol : {1e-8, 1e-10, 1e-12}) {
    double worst = 0.0;
    for (const Case& c : cases) {
      const DomainModel<double> m = c.p.domain_model(c.alpha);
      const NumericFlow nf(m, rtol);
      // Within the domain: past the return the slip law's |w| has a kink no smooth method sees.
      const double tau = std::min(c.tau, 0.9 * NumericFlow(m, 1e-12).first_return(c.x0, c.w0, c.phase0, 10.0).t);
      const SlipState z = nf.advance(c.x0, c.w0, c.phase0, tau);
      const auto r = ref50::flow50(m, c.x0, c.p.V + c.w0, c.phase0, tau);
      const double X = 1.0 + std::abs(r[0]), Y = 1.0 + std::abs(r[1]);
      worst = std::max({worst, rel(z.x, r[0], X), rel(c.p.V + z.w, r[1], Y)});
    }
    BOOST_TEST_MESSAGE("rtol " << rtol << ": worst error against 50 digits " << worst);
    BOOST_TEST(worst < 100.0 * rtol);
  }
}

BOOST_AUTO_TEST_CASE(sensitivities_match_central_differences) {
  const Parameters p = stribeck(SlipLaw::exponential, 1.5);
  const int alpha = 2;
  const DomainModel<double> m = p.domain_model(alpha);
  const NumericFlow nf(m, 1e-12);
  const double x0 = 4.0, w0 = -0.4, phase0 = 1.1;
  const double tau = 0.9 * nf.first_return(x0, w0, phase0, 10.0).t;  // inside the domain
  BOOST_REQUIRE(tau > 0.05);
  // Two parameter directions: vs alone, and a mix of s2, delta, A0 and omega.
  ParamArray<double> dirs[2] = {};
  dirs[0][slot(Param::vs)] = 1.0;
  dirs[1][slot(Param::s2)] = 1.0;
  dirs[1][slot(Param::delta)] = 0.5;
  dirs[1][slot(Param::A0)] = 0.1;
  dirs[1][slot(Param::omega)] = -0.2;
  dirs[1][slot(Param::V)] = 0.3;
  FlowSensitivities S;
  nf.advance(x0, w0, phase0, tau, dirs, 2, S);
  auto flow_at = [&](const ParamArray<double>& P, double x, double w, double ph) {
    return NumericFlow(domain_model(P, p.friction, alpha), 1e-13).advance(x, w, ph, tau);
  };
  const ParamArray<double> P = p.values();
  const double h = 1e-6;
  // The start.
  for (int j = 0; j < 3; ++j) {
    const double dx = j == 0 ? h : 0.0, dw = j == 1 ? h : 0.0, dp = j == 2 ? h : 0.0;
    const SlipState a = flow_at(P, x0 + dx, w0 + dw, phase0 + dp), b = flow_at(P, x0 - dx, w0 - dw, phase0 - dp);
    BOOST_TEST(std::abs(S.start[0][j] - (a.x - b.x) / (2 * h)) < 1e-6 * (1 + std::abs(S.start[0][j])));
    BOOST_TEST(std::abs(S.start[1][j] - (a.w - b.w) / (2 * h)) < 1e-6 * (1 + std::abs(S.start[1][j])));
  }
  // The parameter directions (the start w0 = y0 - V is held: V moves y0 with it).
  for (int j = 0; j < 2; ++j) {
    ParamArray<double> Pa = P, Pb = P;
    for (std::size_t i = 0; i < kPrimaryParams; ++i) Pa[i] += h * dirs[j][i], Pb[i] -= h * dirs[j][i];
    const SlipState a = flow_at(Pa, x0, w0, phase0), b = flow_at(Pb, x0, w0, phase0);
    BOOST_TEST(std::abs(S.param[0][j] - (a.x - b.x) / (2 * h)) < 1e-6 * (1 + std::abs(S.param[0][j])));
    BOOST_TEST(std::abs(S.param[1][j] - (a.w - b.w) / (2 * h)) < 1e-6 * (1 + std::abs(S.param[1][j])));
  }
}

BOOST_AUTO_TEST_CASE(moving_the_start_along_the_flow_is_a_pure_time_shift) {
  // z(τ; z(δ), φ0 + Ωδ) with duration τ - δ is z(τ) for every δ: the start sensitivities applied
  // to the vector field at the start give the vector field at the end.
  for (const Parameters& p : {stribeck(SlipLaw::rational), duffing(20.0)}) {
    const int alpha = 2;
    const DomainModel<double> m = p.domain_model(alpha);
    const NumericFlow nf(m, 1e-12);
    const double x0 = 4.0, w0 = -0.5, phase0 = 0.5;
    const double tau = 0.9 * nf.first_return(x0, w0, phase0, 10.0).t;  // inside the domain
    BOOST_REQUIRE(tau > 0.1);
    FlowSensitivities S;
    const SlipState e = nf.advance(x0, w0, phase0, tau, nullptr, 0, S);
    const double f0[3] = {p.V + w0, nf.force(x0, w0, phase0), p.omega};  // d/dδ of (x, w, φ) at the start
    const double f1[2] = {p.V + e.w, nf.force(e.x, e.w, phase0 + p.omega * tau)};
    for (int r = 0; r < 2; ++r) {
      const double moved = S.start[r][0] * f0[0] + S.start[r][1] * f0[1] + S.start[r][2] * f0[2];
      BOOST_TEST(std::abs(moved - f1[r]) < 1e-8 * (1 + std::abs(f1[r])));
    }
    // And directly: a flow started later along the same motion ends at the same point.
    const SlipState mid = nf.advance(x0, w0, phase0, 0.4 * tau);
    const SlipState end = nf.advance(mid.x, mid.w, phase0 + p.omega * 0.4 * tau, 0.6 * tau);
    BOOST_TEST(std::abs(end.x - e.x) < 1e-10 * (1 + std::abs(e.x)));
    BOOST_TEST(std::abs(end.w - e.w) < 1e-10 * (1 + std::abs(e.w)));
  }
}

#include "stickslip/equation_system.hpp"
#include "stickslip/structure.hpp"

BOOST_AUTO_TEST_CASE(numeric_equations_match_the_exact_ones_on_the_paper_scene) {
  // The same structure compiled with --flow numeric on the linear scene: residual, Jacobian and the
  // column of every parameter must agree with the exact (closed-form, Jet-differentiated) ones.
  struct Orbit {
    const char* structure;
    double omega;
    std::vector<double> u;
  };
  // Near the paper's P21 at Ω = 4 and its 201 at Ω = 70 (not solved: any point will do).
  const Orbit orbits[] = {{"21", 4.0, {-6.11, 3.777, 4.545, 0.53}}, {"201", 70.0, {0.715, 0.555, 0.9, 2.0, 1.1, 4.5}}};
  for (const Orbit& o : orbits) {
    Parameters p = Parameters::paper();
    p.omega = o.omega;
    Parameters q = p;
    q.flow.kind = FlowKind::numeric;
    q.flow.rtol = 1e-12;
    const Structure s = Structure::parse(o.structure);
    const EquationSystem exact(s, p), numeric(s, q);
    BOOST_REQUIRE(!exact.flows().numeric(1) && numeric.flows().numeric(1) && numeric.flows().numeric(2));
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(o.u.data(), static_cast<Eigen::Index>(o.u.size()));
    Eigen::VectorXd re, rn;
    Eigen::MatrixXd Je, Jn;
    exact.jacobian(u, re, Je);
    numeric.jacobian(u, rn, Jn);
    BOOST_TEST((re - rn).lpNorm<Eigen::Infinity>() < 1e-9);
    BOOST_TEST((Je - Jn).lpNorm<Eigen::Infinity>() < 1e-7 * (1.0 + Je.lpNorm<Eigen::Infinity>()));
    for (Param w : all_param_names()) {
      if (w == Param::vs || w == Param::delta) continue;  // no effect on a coulomb scene: both zero
      Eigen::VectorXd ce, cn;
      exact.parameter_column(u, w, ce);
      numeric.parameter_column(u, w, cn);
      BOOST_TEST((ce - cn).lpNorm<Eigen::Infinity>() < 1e-7 * (1.0 + ce.lpNorm<Eigen::Infinity>()),
                 o.structure << " column of " << param_name(w) << ": exact " << ce.transpose() << ", numeric " << cn.transpose());
    }
  }
}

#include <thread>

BOOST_AUTO_TEST_CASE(threads_sharing_a_flow_count_every_flight) {
  // The counters were plain longs incremented in const methods: threads sharing a system lost
  // counts (a data race).
  const Parameters p = stribeck(SlipLaw::exponential);
  const NumericFlow nf(p.domain_model(1), 1e-8);
  constexpr int kThreads = 4, kFlights = 20000;
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&nf] {
      for (int i = 0; i < kFlights; ++i) nf.advance(-1.0, 0.5, 0.3, 1e-3);
    });
  for (std::thread& t : pool) t.join();
  BOOST_TEST(nf.stats().flights.load() == long(kThreads) * kFlights);
  BOOST_TEST(nf.stats().steps.load() >= nf.stats().flights.load());
}

// Each walk's first step comes from a per-thread cache of rtol^(1/5): flows of two tolerances used
// in turn return what each returns used alone (a flight and a located return, to the last bit).
BOOST_AUTO_TEST_CASE(flows_of_two_tolerances_in_turn_return_what_each_returns_alone) {
  const Parameters p = stribeck(SlipLaw::exponential);
  const DomainModel<double> m = p.domain_model(1);
  const double x0 = -1.0, phase0 = 0.3;
  const auto alone = [&](double rtol) {
    const NumericFlow f(m, rtol);
    return std::pair(f.advance(x0, 0.0, phase0, 0.7), f.first_return(x0, 0.0, phase0, 50.0));
  };
  const auto fine = alone(1e-10), coarse = alone(1e-6);
  const NumericFlow a(m, 1e-10), b(m, 1e-6);
  for (int k = 0; k < 2; ++k) {
    const SlipState za = a.advance(x0, 0.0, phase0, 0.7), zb = b.advance(x0, 0.0, phase0, 0.7);
    const NumericFlow::Return ra = a.first_return(x0, 0.0, phase0, 50.0), rb = b.first_return(x0, 0.0, phase0, 50.0);
    BOOST_TEST(za.x == fine.first.x);
    BOOST_TEST(za.w == fine.first.w);
    BOOST_TEST(zb.x == coarse.first.x);
    BOOST_TEST(ra.t == fine.second.t);
    BOOST_TEST(rb.t == coarse.second.t);
    BOOST_TEST(ra.z.x == fine.second.z.x);
  }
  BOOST_TEST(fine.first.x != coarse.first.x);  // the two tolerances do differ
  BOOST_TEST((fine.second.end == NumericFlow::End::returned));
}
