// Issue bar: each of the paper's two region maps (Figs. 15(a) and 16(a), windows as in
// tests/test_regions.cpp) under 10 s on one core, beside what a brute-force grid of simulations
// would need for the same boundary accuracy. The curves are located to 1e-10 in the parameters; a
// grid places a boundary to half its spacing, so the counters give the grid time for spacings of
// 1e-2, 1e-3 and 1e-6 (relative, on the log axes), from the measured mean simulation time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "stickslip/regions.hpp"
#include "stickslip/simulator.hpp"

using namespace stickslip;

namespace {

Window window_of(int which) {
  return which == 0 ? Window{Param::omega, Param::A0, 0.5, 100.0, 40.0, 200.0} : Window{Param::omega, Param::b, 0.5, 100.0, 2.0, 60.0};
}

// The mean time of one simulation from rest (as the check mode and a brute-force grid run them)
// over 200 random points of the window, in seconds.
double mean_simulation_seconds(const Window& w) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    Parameters q = Parameters::paper();
    q.set(w.x, w.x0 * std::pow(w.x1 / w.x0, U(gen)));
    q.set(w.y, w.y0 * std::pow(w.y1 / w.y0, U(gen)));
    SimulateOptions so;
    so.periods = 1000;
    so.stop_when_settled = true;
    benchmark::DoNotOptimize(simulate(q, State{0.0, q.V, 0.0}, so));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
}

}  // namespace

static void BM_RegionMap(benchmark::State& st) {
  const Window w = window_of(static_cast<int>(st.range(0)));
  RegionsOptions o;
  o.window = w;
  o.threads = static_cast<int>(st.range(1));  // the map is the same on any number; wall time is what changes
  std::size_t curves = 0;
  for (auto _ : st) {
    const RegionMap m = map_regions(Parameters::paper(), o);
    curves = m.curves.size();
    benchmark::DoNotOptimize(m);
  }
  st.counters["curves"] = static_cast<double>(curves);
  const double t_sim = mean_simulation_seconds(w);
  st.counters["sim_ms"] = 1e3 * t_sim;
  const double lx = std::log(w.x1 / w.x0), ly = std::log(w.y1 / w.y0);
  for (double h : {1e-2, 1e-3, 1e-6}) {
    const double points = std::ceil(lx / h) * std::ceil(ly / h);
    st.counters["grid_s_h" + std::to_string(static_cast<int>(-std::log10(h)))] = points * t_sim;
  }
  st.SetLabel(std::string(w.y == Param::A0 ? "Fig. 15(a): (omega, A0)" : "Fig. 16(a): (omega, b)") + ", " +
              std::to_string(o.threads) + (o.threads == 1 ? " thread" : " threads"));
}
BENCHMARK(BM_RegionMap)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

BENCHMARK_MAIN();
