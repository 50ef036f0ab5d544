// One 2-DOF orbit solve (docs/several-masses.md, "Periodic orbits"): examples/ndof/two-masses-one-belt
// ([22][21][22][12], N = 1) from its simulated switching points moved by 1e-3, Newton with the
// closed-form Jacobian, the monodromy and the admissibility checks. The seeding simulation is
// outside the timing (BM_TwoDofFlightWithJacobian: one segment's flow and Jacobian). Run: build/bench/bench_system_orbit --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "stickslip/system_orbit.hpp"
#include "two_masses.hpp"

using namespace stickslip;

namespace {
struct TwoMasses {
  LinearSystem s = bench::two_masses();
  SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 1), 0.0}, {}, 0);
};
}  // namespace

static void BM_TwoDofSolve(benchmark::State& st) {
  static const TwoMasses m;
  std::vector<SystemSwitchingPoint> start = m.seed.points;
  for (SystemSwitchingPoint& q : start) q.x.array() += 1e-3, q.phase += 1e-3;
  for (auto _ : st) {
    const SystemOrbit o = solve_system_orbit(m.s, m.seed.word, m.seed.periods, start);
    if (!o.admissible) st.SkipWithError(o.reason.c_str());
    benchmark::DoNotOptimize(o.eigenvalues.data());
  }
}
BENCHMARK(BM_TwoDofSolve)->Unit(benchmark::kMillisecond);

// One 2-DOF exact flight with its Jacobian (issue 22's bar, <= 2 µs): the orbit's first segment
// [12] (both masses slip, 3.04 in phase) from its switching point, the flow built once (as the
// equations keep it per parameter value): u(T) = e^{S T} u0, ∂u(T)/∂u0 = e^{S T}, ∂u(T)/∂T = S u(T).
static void BM_TwoDofFlightWithJacobian(benchmark::State& st) {
  static const TwoMasses m;
  const SystemOrbit o = solve_system_orbit(m.s, m.seed.word, m.seed.periods, m.seed.points);
  const LinearDomainFlow f(m.s, o.word[0]);
  const SystemSwitchingPoint& p = o.points[0];
  const double T = p.duration / m.s.omega;
  Eigen::VectorXd u0, ue, dT;
  f.augment(p.x, p.v, p.phase, u0);
  Eigen::MatrixXd E;
  for (auto _ : st) {
    f.flight(u0, T, ue, E, dT);
    benchmark::DoNotOptimize(ue.data());
    benchmark::DoNotOptimize(E.data());
    benchmark::DoNotOptimize(dT.data());
  }
}
BENCHMARK(BM_TwoDofFlightWithJacobian);

BENCHMARK_MAIN();
