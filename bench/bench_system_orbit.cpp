// One 2-DOF orbit solve (docs/several-masses.md, "Periodic orbits"): examples/ndof/two-masses-one-belt
// ([22][21][22][12], N = 1) from its simulated switching points moved by 1e-3, Newton with the
// closed-form Jacobian, the monodromy and the admissibility checks. The seeding simulation is
// outside the timing. Run: build/bench/bench_system_orbit --benchmark_min_time=0.2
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

BENCHMARK_MAIN();
