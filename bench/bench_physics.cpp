// Issue bars: one flight map P1/P2 under 1 µs; simulating 1000 excitation periods at Ω = 4 under
// 5 ms on one core. The flights are those of the paper's P21 orbit at Ω = 4.
#include <benchmark/benchmark.h>

#include "stickslip/flight_map.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/stick_map.hpp"

using namespace stickslip;

static void BM_FlightMapP1(benchmark::State& st) {
  Parameters p = Parameters::paper();
  const FlightMap P1(p, 1);
  double x = -6.1126841353;
  for (auto _ : st) {
    Arrival a = P1(x, p.V, 3.7769789895, 100.0);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_FlightMapP1);

static void BM_FlightMapP2(benchmark::State& st) {
  Parameters p = Parameters::paper();
  const FlightMap P2(p, 2);
  for (auto _ : st) {
    Arrival a = P2(4.5447446899, p.V, 0.5296857980, 100.0);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_FlightMapP2);

static void BM_FlightMapP1_Omega70(benchmark::State& st) {
  Parameters p = Parameters::paper();
  p.omega = 70.0;
  const FlightMap P1(p, 1);
  for (auto _ : st) {
    Arrival a = P1(0.7151834109, p.V, 0.5550324345, 100.0);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_FlightMapP1_Omega70);

static void BM_StickMap(benchmark::State& st) {
  Parameters p = Parameters::paper();
  p.omega = 1.35;
  const StickMap P0(p);
  for (auto _ : st) {
    StickEnd e = P0(-2.5244476068, 3.5796186782, 100.0);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_StickMap);

static void BM_Simulate1000PeriodsOmega4(benchmark::State& st) {
  Parameters p = Parameters::paper();
  SimulateOptions o;
  o.periods = 1000;
  for (auto _ : st) {
    SimulationResult r = simulate(p, State{0.0, 1.0, 0.0}, o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Simulate1000PeriodsOmega4)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
