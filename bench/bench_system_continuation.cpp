// One 2-DOF branch (docs/several-masses.md, "Continuation"): examples/ndof/two-masses-one-belt
// ([22][21][22][12], N = 1) continued both ways in Ω from 4, with steps capped so that the branch
// has about 100 points, both ends located to 1e-10 (a stick onset at 3.088, a vanishing segment
// at 4.562). The seeding simulation and solve are outside the timing.
// Run: build/bench/bench_system_continuation --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "stickslip/system_continuation.hpp"
#include "two_masses.hpp"

using namespace stickslip;

namespace {
struct TwoMasses {
  LinearSystem s = bench::two_masses();
  SystemOrbit start = [this] {
    const SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 1), 0.0}, {}, 0);
    return solve_system_orbit(s, seed.word, seed.periods, seed.points);
  }();
};
}  // namespace

static void BM_TwoDofBranch(benchmark::State& st) {
  static const TwoMasses m;
  SystemContinuationOptions o;
  o.max_step = 0.027;
  std::size_t points = 0;
  for (auto _ : st) {
    const SystemBranch b = continue_system_orbit(m.s, m.start, system_parameter("omega", m.s), o);
    if (!b.ok() || b.ends.size() != 2 || b.ends[0].bracket > 1e-10 || b.ends[1].bracket > 1e-10) st.SkipWithError("the branch's ends were not located");
    points = b.points.size();
    benchmark::DoNotOptimize(b.points.data());
  }
  st.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_TwoDofBranch)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
