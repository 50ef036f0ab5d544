#include "stickslip/sweep.hpp"

#include <atomic>
#include <cmath>
#include <sstream>
#include <string>

#include "stickslip/error.hpp"
#include "stickslip/lyapunov.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/workers.hpp"

namespace stickslip {

bool SweepOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "sweep: " + m;
    return false;
  };
  if (points < 1 || points > 10000000) return fail("points = " + std::to_string(points) + " must be in [1, 1e7]");
  if (threads < 0 || threads > 1024) return fail("threads = " + std::to_string(threads) + " must be in [0, 1024]");
  if (!(periods > 0.0 && periods <= 1e6)) return fail("the simulated periods must be in (0, 1e6]");
  if (cloud < 0 || cloud > 100000) return fail("cloud = " + std::to_string(cloud) + " must be in [0, 100000]");
  return true;
}

std::vector<double> sweep_values(double a, double b, const SweepOptions& o) {
  const bool log = o.log_spaced && a > 0.0;
  std::vector<double> out(static_cast<std::size_t>(o.points));
  for (int i = 0; i < o.points; ++i) {
    const double f = o.points == 1 ? 0.5 : double(i) / (o.points - 1);
    out[i] = log ? a * std::pow(b / a, f) : a + (b - a) * f;
  }
  return out;
}

namespace {

// The forcing periods a Lyapunov estimate simulates (its transient and window).
const long kLyapunovWindow = LyapunovOptions{}.transient + LyapunovOptions{}.periods;

// Both ends of the range valid parameters with magnitudes the simulator handles.
void check_range(const Parameters& p, double a, double b, const SweepOptions& o) {
  if (!(std::isfinite(a) && std::isfinite(b) && a < b))
    throw InputError("sweep: --from " + number_text(a) + " --to " + number_text(b) + ": the range must be finite with from < to");
  std::string why;
  for (double v : {a, b}) {
    Parameters q = p;
    q.set(o.param, v);
    q.validate();
    if ((o.cloud > 0 || o.lyapunov) && q.A0 == 0.0)
      throw InputError("sweep: a cloud of stroboscopic points and the Lyapunov exponent need forcing; at " +
                       std::string(param_name(o.param)) + " = " + std::to_string(v) + " A0 = 0 (no forcing period)");
    if (!magnitudes_in_range(q, nullptr, &why)) {
      std::ostringstream os;
      os.precision(10);
      os << "sweep: at " << param_name(o.param) << " = " << v << ": " << why;
      throw InputError(os.str());
    }
  }
}

// The samples at sweep_values.
std::vector<SweepSample> samples_over(double a, double b, const SweepOptions& o) {
  std::vector<SweepSample> out;
  for (double v : sweep_values(a, b, o)) out.push_back(SweepSample{.value = v});
  return out;
}

// The work is bounded: every simulation running its full length would take at most this many steps.
void check_work(const Parameters& p, const std::vector<SweepSample>& out, const SweepOptions& o) {
  double steps = 0.0;
  for (const SweepSample& x : out) {
    Parameters q = p;
    q.set(o.param, x.value);
    steps += (o.periods + (o.lyapunov ? double(kLyapunovWindow) : 0.0)) * steps_per_period(q);
  }
  if (steps > kMaxSweepSteps) {
    std::ostringstream os;
    os.precision(3);
    os << "sweep: " << o.points << " simulations of up to " << o.periods << " periods would take up to " << steps
       << " steps of the fastest time scale; at most " << kMaxSweepSteps << " are allowed (fewer values, fewer periods, or larger "
       << param_name(o.param) << ")";
    throw InputError(os.str());
  }
}

// The run's last `k` stroboscopic section points (fewer when it is shorter).
std::vector<SectionPoint> last_section_points(const Parameters& q, const SimulationResult& r, int k) {
  std::vector<SectionPoint> all = section_points(q, State{0.0, q.V, 0.0}, r, SectionKind::stroboscopic);
  if (all.size() > std::size_t(k)) all.erase(all.begin(), all.end() - k);
  return all;
}

// λ1 from rest over LyapunovOptions' default window; a run that stops early leaves it unclaimed.
void largest_exponent(const Parameters& q, const std::atomic<bool>& stop, SweepSample& s) {
  LyapunovOptions lo;
  lo.progress = [&](const Progress&) { return stop ? Control::stop : Control::go; };
  try {
    s.lyapunov = lyapunov_spectrum(q, State{0.0, q.V, 0.0}, lo).exponents[0].per_time;
  } catch (const LyapunovUnresolved& e) {
    s.lyapunov_unresolved = e.what();
  }
}

// Simulates every sample on o.threads workers (all cores for 0); the calling thread watches and
// calls the observer every 50 ms. Returns how many were simulated to the end.
int simulate_all(const Parameters& p, const SweepOptions& o, std::vector<SweepSample>& out) {
  auto simulate_one = [&](int i, const std::atomic<bool>& stop) {
    SimulateOptions so = o.simulation;
    so.periods = o.periods;
    so.stop_when_settled = true;
    so.progress = [&](const Progress&) { return stop ? Control::stop : Control::go; };
    Parameters q = p;
    q.set(o.param, out[i].value);
    const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
    if (r.stop == SimulationStop::observer) return false;  // not simulated to the end: left out
    out[i].steady = r.steady;
    out[i].simulated_periods = r.simulated_periods;
    if (o.cloud > 0) out[i].cloud = last_section_points(q, r, o.cloud);
    if (o.lyapunov) largest_exponent(q, stop, out[i]);
    out[i].simulated = true;
    return true;
  };
  return run_workers(o.points, o.threads, simulate_one, [&](int done) {
    return !stop_requested(o.progress, double(done) / o.points, std::to_string(done) + " of " + std::to_string(o.points) + " values");
  });
}

}  // namespace

SweepResult sweep(const Parameters& p, std::pair<double, double> range, const SweepOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const auto [a, b] = range;
  check_range(p, a, b, o);
  SweepResult result;
  result.samples = samples_over(a, b, o);
  check_work(p, result.samples, o);
  result.simulated = simulate_all(p, o, result.samples);
  if (result.simulated < o.points) result.end = SweepEnd::stopped;
  return result;
}

}  // namespace stickslip
