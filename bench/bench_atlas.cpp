// Issue bars: the whole atlas of the default scene (Ω in (0.536, 90.33)) under 1 s on one core;
// the 2000-value brute-force sweep under 10 s on the machine's 2 cores. Issue 24's: the atlas of
// examples/models/stribeck-exponential.toml (the paper's scene with an exponential Stribeck law,
// s = ±40, vs = 1, δ = 1; numeric flows at rtol 1e-10) over Ω in (0.4, 8) in at most 2 s on one core.
#include <benchmark/benchmark.h>

#include "stickslip/atlas.hpp"
#include "stickslip/sweep.hpp"

using namespace stickslip;

static void BM_AtlasDefaultScene(benchmark::State& st) {
  std::size_t branches = 0;
  for (auto _ : st) {
    const Atlas a = map_range(Parameters::paper(), {0.536, 90.33});
    branches = a.branches.size();
    benchmark::DoNotOptimize(a);
  }
  st.counters["branches"] = static_cast<double>(branches);
}
BENCHMARK(BM_AtlasDefaultScene)->Unit(benchmark::kMillisecond);

static void BM_StribeckAtlas(benchmark::State& st) {
  Parameters p = Parameters::paper();
  p.friction = SlipLaw::exponential;
  p.set(Param::s, 40.0);
  p.vs = 1.0;
  p.delta = 1.0;
  std::size_t branches = 0;
  double periods = 0.0;
  for (auto _ : st) {
    const Atlas a = map_range(p, {0.4, 8.0});
    branches = a.branches.size();
    periods = a.simulated_periods;
    benchmark::DoNotOptimize(a);
  }
  st.counters["branches"] = static_cast<double>(branches);
  st.counters["simulated_periods"] = periods;
}
BENCHMARK(BM_StribeckAtlas)->Iterations(1)->Unit(benchmark::kMillisecond);

static void BM_Sweep2000(benchmark::State& st) {
  SweepOptions o;
  o.points = 2000;
  o.threads = static_cast<int>(st.range(0));
  for (auto _ : st) {
    auto s = sweep(Parameters::paper(), {0.536, 90.33}, o);
    benchmark::DoNotOptimize(s);
  }
  st.SetLabel(std::to_string(o.threads) + " threads");
}
BENCHMARK(BM_Sweep2000)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 23's bar: the same sweep keeping each value's last 40 stroboscopic points (the cloud of
// the guide's fig12 example, `atlas --cloud 40`) within 10 % of BM_Sweep2000.
static void BM_Sweep2000Cloud(benchmark::State& st) {
  SweepOptions o;
  o.points = 2000;
  o.cloud = 40;
  o.threads = static_cast<int>(st.range(0));
  for (auto _ : st) {
    auto s = sweep(Parameters::paper(), {0.536, 90.33}, o);
    benchmark::DoNotOptimize(s);
  }
  st.SetLabel(std::to_string(o.threads) + " threads");
}
BENCHMARK(BM_Sweep2000Cloud)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
