// One 2-DOF orbit solve (docs/several-masses.md, "Periodic orbits"): examples/ndof/two-masses-one-belt
// ([22][21][22][12], N = 1) from its simulated switching points moved by 1e-3, Newton with the
// closed-form Jacobian, the monodromy and the admissibility checks. The seeding simulation is
// outside the timing. Run: build/bench/bench_system_orbit --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "stickslip/system_orbit.hpp"

using namespace stickslip;

namespace {
struct TwoMasses {
  LinearSystem s = [] {
    LinearSystem q;
    q.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
    Eigen::Matrix2d K, C;
    K << 25, -5, -5, 5;
    C << 0.4, -0.1, -0.1, 0.1;
    q.stiffness = {K, K};
    q.damping = {C, C};
    q.forcing = Eigen::Vector2d(60, 0);
    q.omega = 4;
    q.contacts = {Contact{0, 1.0, 20.0, 25.0}, Contact{1, 1.0, 4.0, 5.0}};
    return q;
  }();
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
