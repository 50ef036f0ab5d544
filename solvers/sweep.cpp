#include "stickslip/sweep.hpp"

#include <atomic>
#include <cmath>
#include <thread>

#include "stickslip/error.hpp"

namespace stickslip {

bool SweepOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "sweep: " + m;
    return false;
  };
  if (points < 1 || points > 10000000) return fail("--points " + std::to_string(points) + " must be in [1, 1e7]");
  if (threads < 0 || threads > 1024) return fail("--threads " + std::to_string(threads) + " must be in [0, 1024]");
  if (!(periods > 0.0 && periods <= 1e6)) return fail("the simulated periods must be in (0, 1e6]");
  return true;
}

std::vector<SweepSample> sweep(const Parameters& p, std::pair<double, double> range, const SweepOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const auto [a, b] = range;
  if (!(std::isfinite(a) && std::isfinite(b) && a < b)) throw InputError("sweep: the range must be finite with from < to");
  for (double v : {a, b}) {
    Parameters q = p;
    q.set(o.param, v);
    q.validate();
  }
  const bool log = o.log_spaced && a > 0.0;
  std::vector<SweepSample> out(static_cast<std::size_t>(o.points));
  for (int i = 0; i < o.points; ++i) {
    const double f = o.points == 1 ? 0.5 : double(i) / (o.points - 1);
    out[i].value = log ? a * std::pow(b / a, f) : a + (b - a) * f;
  }
  std::atomic<int> next{0};
  auto work = [&] {
    SimulateOptions so;
    so.periods = o.periods;
    so.stop_when_settled = true;
    for (int i; (i = next++) < o.points;) {
      Parameters q = p;
      q.set(o.param, out[i].value);
      out[i].steady = simulate(q, State{0.0, q.V, 0.0}, so).steady;
    }
  };
  const int n = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace stickslip
