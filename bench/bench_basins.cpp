// Issue 23's bar: a 200x200 basin map of an exact-flow scene in 10 s on two threads. The scene is
// the coexistence scene of tests/test_basins.cpp (the paper's with static friction s = 40, A0 = 60,
// Ω = 1.3: (02)^2 01 and (20)^2), over x0, y0 in [-8, 8]. One iteration (each is 40 000
// simulations, most of them captured early by the seeds' attractors): build/bench/bench_basins.
// Its CPU column is the calling thread's only (the workers' is not counted): read the wall time.
#include <benchmark/benchmark.h>

#include "stickslip/basins.hpp"

using namespace stickslip;

static void BM_Basins200(benchmark::State& st) {
  Parameters p = Parameters::paper();
  p.A0 = 60.0;
  p.omega = 1.3;
  p.domain[0].s = 40.0;
  p.domain[1].s = -40.0;
  BasinsOptions o;
  o.x = {InitialCoordinate::x0, -8.0, 8.0, 200};
  o.y = {InitialCoordinate::y0, -8.0, 8.0, 200};
  o.base = State{0.0, p.V, 0.0};
  o.threads = 2;
  for (auto _ : st) {
    const BasinMap m = basins(p, o);
    benchmark::DoNotOptimize(m.labels.data());
    st.counters["attractors"] = double(m.attractors.size());
  }
}
BENCHMARK(BM_Basins200)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
