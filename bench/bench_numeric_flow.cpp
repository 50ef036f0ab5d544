// Issue 10's bar: a numeric flight with its Jacobian in at most 20 µs at rtol 1e-10. The flight is
// a P2 flight of an exponential-Stribeck version of the paper's scene (s = ±40, vs = 1), from the
// boundary, over its whole duration; the exact flight of the same length on the linear scene is
// the yardstick.
#include <benchmark/benchmark.h>

#include "stickslip/flight_map.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/parameters.hpp"

using namespace stickslip;

namespace {
Parameters stribeck() {
  Parameters p = Parameters::paper();
  p.friction = SlipLaw::exponential;
  p.set(Param::s, 40.0);
  p.vs = 1.0;
  return p;
}
constexpr double kX0 = 4.5, kPhase0 = 0.53;

double flight_time(const NumericFlow& f) { return f.first_return(kX0, 0.0, kPhase0, 100.0).t; }
}  // namespace

static void BM_NumericAdvance(benchmark::State& st) {
  const double rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
  const NumericFlow f(stribeck().domain_model(2), rtol);
  const double tau = flight_time(f);
  for (auto _ : st) benchmark::DoNotOptimize(f.advance(kX0, 0.0, kPhase0, tau));
  st.counters["steps"] = double(f.stats().steps) / double(f.stats().flights);
}
BENCHMARK(BM_NumericAdvance)->Arg(6)->Arg(8)->Arg(10)->Arg(12);

static void BM_NumericAdvanceWithJacobian(benchmark::State& st) {
  const double rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
  const NumericFlow f(stribeck().domain_model(2), rtol);
  const double tau = flight_time(f);
  FlowSensitivities S;
  for (auto _ : st) benchmark::DoNotOptimize(f.advance(kX0, 0.0, kPhase0, tau, nullptr, 0, S, false));  // x0, φ0 (and τ)
}
BENCHMARK(BM_NumericAdvanceWithJacobian)->Arg(6)->Arg(8)->Arg(10)->Arg(12);

static void BM_NumericFirstReturn(benchmark::State& st) {
  const double rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
  const NumericFlow f(stribeck().domain_model(2), rtol);
  for (auto _ : st) benchmark::DoNotOptimize(f.first_return(kX0, 0.0, kPhase0, 100.0));
}
BENCHMARK(BM_NumericFirstReturn)->Arg(6)->Arg(8)->Arg(10)->Arg(12);

static void BM_ExactFlightSameScene(benchmark::State& st) {
  const Parameters p = Parameters::paper();
  const FlightMap P2(p, 2);
  for (auto _ : st) benchmark::DoNotOptimize(P2(kX0, p.V, kPhase0, 100.0));
}
BENCHMARK(BM_ExactFlightSameScene);

BENCHMARK_MAIN();
