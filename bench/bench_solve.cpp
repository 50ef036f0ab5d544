// Issue bars: one map's residual and full Jacobian under 2 µs; solving a 6-map structure from a
// nearby guess under 50 µs; seeding from nothing under 50 ms; Newton and Ceres side by side.
#include <benchmark/benchmark.h>

#include "stickslip/solve.hpp"

using namespace stickslip;

namespace {
struct SixMap {
  Parameters p = [] {
    Parameters q = Parameters::paper();
    q.omega = 1.35;
    return q;
  }();
  Structure s = Structure::parse("(02)^2 01");
  EquationSystem sys{s, p};
  Eigen::VectorXd u = solve(s, p).unknowns;
};
const SixMap& six() {
  static const SixMap m;
  return m;
}
}  // namespace

static void BM_MapResidualAndJacobian(benchmark::State& st) {
  const SixMap& m = six();
  const std::size_t k = static_cast<std::size_t>(st.range(0));  // 0: P1 flight, 1: P0 stick, 2: P2 flight
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 4> J;
  for (auto _ : st) {
    m.sys.map_jacobian(m.u, k, r, J);
    benchmark::DoNotOptimize(J);
  }
  st.SetLabel(k == 1 ? "stick P0" : (k == 0 ? "flight P1" : "flight P2"));
}
BENCHMARK(BM_MapResidualAndJacobian)->Arg(0)->Arg(1)->Arg(2);

// The residual alone: the floor under any Jacobian of the same map (an analytic one still needs
// the flow's values), against the dual-number Jacobian above.
static void BM_MapResidual(benchmark::State& st) {
  const SixMap& m = six();
  const std::size_t k = static_cast<std::size_t>(st.range(0));
  Eigen::Vector2d r;
  for (auto _ : st) {
    m.sys.map_residual(m.u, k, r);
    benchmark::DoNotOptimize(r);
  }
  st.SetLabel(k == 1 ? "stick P0" : (k == 0 ? "flight P1" : "flight P2"));
}
BENCHMARK(BM_MapResidual)->Arg(0)->Arg(1)->Arg(2);

static void BM_Solve6MapsNearbyGuess(benchmark::State& st) {
  const SixMap& m = six();
  SolveOptions o;
  o.solver = st.range(0) == 0 ? SolverKind::newton : SolverKind::ceres;
  Eigen::VectorXd guess = m.u;
  for (Eigen::Index i = 0; i < guess.size(); ++i) guess[i] += 1e-4 * ((i % 3) - 1.0);
  int iterations = 0;
  for (auto _ : st) {
    Eigen::VectorXd u = guess;
    const SolverSummary s = converge(m.sys, u, o);
    iterations = s.iterations;
    benchmark::DoNotOptimize(u);
  }
  st.counters["iterations"] = iterations;
  st.SetLabel(st.range(0) == 0 ? "newton" : "ceres");
}
BENCHMARK(BM_Solve6MapsNearbyGuess)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

static void BM_SeedFromNothing(benchmark::State& st) {
  const SixMap& m = six();
  SolveOptions o;
  o.use_simulation = st.range(0) == 0;  // 0: simulation then search; 1: the search alone
  for (auto _ : st) {
    Orbit orb = solve(m.s, m.p, o);
    if (!orb.ok()) st.SkipWithError("no orbit");
    benchmark::DoNotOptimize(orb);
  }
  st.SetLabel(st.range(0) == 0 ? "simulation seed" : "NLopt search seed");
}
BENCHMARK(BM_SeedFromNothing)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Long words (issue 12, item 16): (21)^k with N = k, seeded from the simulated 21 taken k times
// and solved with the sparse Jacobian (above 64 maps); it used to search for a minute and fail.
static void BM_SolvePowerOfTheSimulatedOrbit(benchmark::State& st) {
  const int k = static_cast<int>(st.range(0));
  const Structure s = Structure::parse("(21)^" + std::to_string(k), k);
  for (auto _ : st) {
    Orbit orb = solve(s, Parameters::paper());
    if (!orb.ok()) st.SkipWithError("no orbit");
    benchmark::DoNotOptimize(orb);
  }
  st.SetLabel(std::to_string(2 * k) + " maps");
}
BENCHMARK(BM_SolvePowerOfTheSimulatedOrbit)->Arg(16)->Arg(400)->Unit(benchmark::kMillisecond);

// (21)^2048 with N = 1 has no orbit: the whole search and the candidates' Newton runs (over 600 s
// and 1.6 GB with the dense Jacobian and all 3000 evaluations).
static void BM_SolveLongWordWithoutOrbit(benchmark::State& st) {
  const Structure s = Structure::parse("(21)^2048");
  for (auto _ : st) {
    Orbit orb = solve(s, Parameters::paper());
    benchmark::DoNotOptimize(orb);
  }
}
BENCHMARK(BM_SolveLongWordWithoutOrbit)->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
