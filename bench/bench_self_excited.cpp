// Issue 11's speed bar: the whole diagram in V of the exponential-Stribeck belt
// (examples/self-excited/exponential-belt.toml: sliding, Hopf, NM, grazing, stick-slip; events to
// 1e-8) in at most 1 s on one core. Also its parts: the sliding branch, one NM solve, the NM
// branch.
#include <benchmark/benchmark.h>

#include "stickslip/self_excited_atlas.hpp"

using namespace stickslip;

namespace {

Parameters belt() {
  Parameters p = Parameters::paper();
  p.A0 = 0.0;
  p.V = 1.0;
  p.domain[0].d = p.domain[1].d = 0.05;
  p.domain[0].c = p.domain[1].c = 1.0;
  p.set(Param::b, 1.0);
  p.set(Param::s, 1.5);
  p.friction = SlipLaw::exponential;
  return p;
}

void BM_BeltDiagram(benchmark::State& state) {
  const Parameters p = belt();
  SelfExcitedOptions o;
  o.from = 0.2;
  o.to = 3.0;
  o.tolerance = 1e-8;
  for (auto _ : state) {
    const SelfExcitedAtlas a = map_self_excited(p, o);
    benchmark::DoNotOptimize(a.stick_slip.size());
  }
}
BENCHMARK(BM_BeltDiagram)->Unit(benchmark::kMillisecond);

void BM_SlidingBranch(benchmark::State& state) {
  const Parameters p = belt();
  SlidingOptions o;
  o.from = 0.2;
  o.to = 3.0;
  for (auto _ : state) benchmark::DoNotOptimize(continue_sliding(p, o).events.size());
}
BENCHMARK(BM_SlidingBranch)->Unit(benchmark::kMillisecond);

void BM_NoContactSolve(benchmark::State& state) {
  Parameters p = belt();
  p.V = 1.65;
  for (auto _ : state) benchmark::DoNotOptimize(solve_no_contact(p).period);
}
BENCHMARK(BM_NoContactSolve)->Unit(benchmark::kMillisecond);

void BM_NoContactBranch(benchmark::State& state) {
  Parameters p = belt();
  p.V = 1.65;
  const NoContactOrbit o = solve_no_contact(p);
  NoContactBranchOptions bo;
  bo.lower_bound = 0.2;
  bo.upper_bound = 3.0;
  bo.tolerance = 1e-8;
  const NoContactSystem sys(p, o.domain);
  for (auto _ : state) benchmark::DoNotOptimize(continue_no_contact(sys, o.z, bo).points.size());
}
BENCHMARK(BM_NoContactBranch)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
