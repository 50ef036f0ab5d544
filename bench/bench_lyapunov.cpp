// Issue 23's bar: the Lyapunov spectrum over 10 000 forcing periods of a chaotic exact-flow scene
// (the paper's scene with static friction s = 60 above the kinetic b = 30, d1 = 0.1, Ω = 1.523227;
// λ1 ≈ 0.083 per unit time) in 50 ms. The simulation is most of it (93 % of the instructions, docs/numerics.md). Run once, briefly:
// build/bench/bench_lyapunov --benchmark_min_time=0.1
#include <benchmark/benchmark.h>

#include "stickslip/lyapunov.hpp"

using namespace stickslip;

static void BM_LyapunovChaotic(benchmark::State& st) {
  Parameters p = Parameters::paper();
  p.omega = 1.523227;
  p.domain[0].d = 0.1;
  p.domain[0].s = 60.0;
  p.domain[1].s = -60.0;
  LyapunovOptions o;
  o.periods = 10000;
  o.transient = 0;
  for (auto _ : st) {
    const LyapunovResult r = lyapunov_spectrum(p, State{0.0, p.V, 0.0}, o);
    benchmark::DoNotOptimize(r.exponents[0].per_time);
  }
}
BENCHMARK(BM_LyapunovChaotic)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
