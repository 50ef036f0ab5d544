// Issue bar: the P21 branch from 3.54 to 52.6 (continued from Ω = 4 both ways) with both ends
// located to 1e-10, under 20 ms on one core. And the speed/accuracy trade: the same branch with
// a range of event tolerances and step limits, for both correctors; each run reports its time,
// its number of branch points and the error of its two located events against the tightest run
// (counters low_error, high_error, points). scripts/trade-study turns the JSON into docs/.
// Issue 10's bar: the P21 branch of the exponential-Stribeck scene (s = ±40, vs = 1 on the
// paper's parameters; numeric flows at the default rtol 1e-10) from Ω = 4 both ways to its stick
// onsets (3.711, 35.47), located to 1e-8, in at most 100 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "stickslip/continuation.hpp"

using namespace stickslip;

namespace {
struct Ends {
  double low = 0.0, high = 0.0;
};

Ends ends_of(const Branch& b) {
  Ends e;
  for (const BranchEnd& x : b.ends) (x.direction == Direction::up ? e.high : e.low) = x.event.value;
  return e;
}

// The P21 orbit at Ω = 4, solved once.
const Eigen::VectorXd& start() {
  static const Eigen::VectorXd u = solve(Structure::parse("21"), Parameters::paper()).unknowns;
  return u;
}

Branch p21(double tol, double max_step, SolverKind corrector) {
  static const EquationSystem sys(Structure::parse("21"), Parameters::paper());
  ContinuationOptions o;
  o.tolerance = tol;
  o.max_step = max_step;
  o.initial_step = std::min(o.initial_step, max_step);
  o.corrector = corrector;
  return continue_from(sys, start(), o);
}

const Ends& reference() {
  static const Ends r = ends_of(p21(1e-13, 0.05, SolverKind::newton));
  return r;
}
}  // namespace

static void BM_P21Branch(benchmark::State& st) {
  const SolverKind k = st.range(0) == 0 ? SolverKind::newton : SolverKind::ceres;
  Branch b;
  for (auto _ : st) {
    b = p21(1e-10, 0.5, k);
    benchmark::DoNotOptimize(b);
  }
  const Ends e = ends_of(b);
  st.counters["low"] = e.low;
  st.counters["high"] = e.high;
  st.counters["points"] = static_cast<double>(b.points.size());
  st.SetLabel(k == SolverKind::newton ? "newton" : "ceres");
}
BENCHMARK(BM_P21Branch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

static void BM_StribeckP21Branch(benchmark::State& st) {
  static const Parameters p = [] {
    Parameters q = Parameters::paper();
    q.friction = SlipLaw::exponential;
    q.set(Param::s, 40.0);
    q.vs = 1.0;
    return q;
  }();
  static const EquationSystem sys(Structure::parse("21"), p);
  static const Eigen::VectorXd u = solve(Structure::parse("21"), p).unknowns;
  ContinuationOptions o;
  o.tolerance = 1e-8;
  Branch b;
  for (auto _ : st) {
    b = continue_from(sys, u, o);
    benchmark::DoNotOptimize(b);
  }
  const Ends e = ends_of(b);
  st.counters["low"] = e.low;
  st.counters["high"] = e.high;
  st.counters["points"] = static_cast<double>(b.points.size());  // the counters of BM_P21Branch (one CSV header)
  st.SetLabel(std::to_string(b.summary.corrector_iterations) + " corrector iterations");
}
BENCHMARK(BM_StribeckP21Branch)->Unit(benchmark::kMillisecond);

static void BM_Trade(benchmark::State& st) {
  const double tol = std::pow(10.0, -static_cast<double>(st.range(0)));
  const double max_step = static_cast<double>(st.range(1)) / 100.0;
  const SolverKind k = st.range(2) == 0 ? SolverKind::newton : SolverKind::ceres;
  const Ends& ref = reference();
  Branch b;
  for (auto _ : st) {
    b = p21(tol, max_step, k);
    benchmark::DoNotOptimize(b);
  }
  const Ends e = ends_of(b);
  st.counters["tol"] = tol;
  st.counters["max_step"] = max_step;
  st.counters["ceres"] = st.range(2);
  st.counters["points"] = static_cast<double>(b.points.size());
  st.counters["low_error"] = std::abs(e.low - ref.low);
  st.counters["high_error"] = std::abs(e.high - ref.high);
}
BENCHMARK(BM_Trade)
    ->ArgsProduct({{4, 6, 8, 10, 12}, {10, 25, 50, 100}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
