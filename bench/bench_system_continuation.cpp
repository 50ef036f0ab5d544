// 2-DOF branches (docs/several-masses.md, "Continuation"), both continued both ways in Ω from 4
// with both ends located to 1e-10; the seeding simulation and solve are outside the timing.
// BM_TwoDofBranch: examples/ndof/two-masses-one-belt ([22][21][22][12], N = 1, two contacts), steps
// capped so that the branch has about 100 points (a stick onset at 3.088, a vanishing segment at
// 4.562). BM_TwoDofOneContactBranch: the bar, one contact (bench::two_masses_one_contact,
// 21 from a stick onset at 3.095 to one at 34.2), steps capped for about 100 points.
// Run: build/bench/bench_system_continuation --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "stickslip/system_continuation.hpp"
#include "two_masses.hpp"

using namespace stickslip;

namespace {
struct Start {
  LinearSystem s;
  SystemOrbit start;
  explicit Start(LinearSystem q) : s(std::move(q)) {
    const int n = s.dofs();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    for (const Contact& c : s.contacts) v[c.dof] = c.V;
    const SystemSeed seed = seed_by_simulation(s, SystemState{Eigen::VectorXd::Zero(n), v, 0.0}, {}, 0);
    start = solve_system_orbit(s, seed.word, seed.periods, seed.points);
  }
};

void branch(benchmark::State& st, const Start& m, double max_step) {
  SystemContinuationOptions o;
  o.max_step = max_step;
  std::size_t points = 0;
  for (auto _ : st) {
    const SystemBranch b = continue_system_orbit(m.s, m.start, system_parameter("omega", m.s), o);
    if (!b.ok() || b.ends.size() != 2 || b.ends[0].bracket > 1e-10 || b.ends[1].bracket > 1e-10) st.SkipWithError("the branch's ends were not located");
    points = b.points.size();
    benchmark::DoNotOptimize(b.points.data());
  }
  st.counters["points"] = static_cast<double>(points);
}
}  // namespace

static void BM_TwoDofBranch(benchmark::State& st) {
  static const Start m(bench::two_masses());
  branch(st, m, 0.027);
}
BENCHMARK(BM_TwoDofBranch)->Unit(benchmark::kMillisecond);

static void BM_TwoDofOneContactBranch(benchmark::State& st) {
  static const Start m(bench::two_masses_one_contact());
  branch(st, m, 0.4);
}
BENCHMARK(BM_TwoDofOneContactBranch)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
