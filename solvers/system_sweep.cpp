#include "stickslip/system_sweep.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/workers.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check_options(const SweepOptions& o, int values) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  if (o.lyapunov) throw InputError("sweep: the Lyapunov exponent is not available for several masses yet");
  if (o.periods * values > kMaxSystemSweepPeriods) {
    std::ostringstream os;
    os.precision(3);
    os << "sweep: " << values << " simulations of up to " << o.periods << " periods would cover " << o.periods * values
       << " periods; at most " << kMaxSystemSweepPeriods << " are allowed (fewer values or fewer periods)";
    throw InputError(os.str());
  }
}

// The last `k` section points of the run (fewer when it is shorter).
std::vector<SystemState> last_section(const LinearSystem& q, const SystemSimulation& r, int k) {
  if (r.points.empty()) return {};
  const double from = r.final_state.phase - kTwoPi * (k + 1);
  std::size_t i = r.points.size();
  while (i > 0 && r.points[i - 1].phase > from) --i;
  std::vector<SystemState> all = stroboscopic_states(q, {r.points.begin() + static_cast<long>(i), r.points.end()});
  if (all.size() > std::size_t(k)) all.erase(all.begin(), all.end() - k);
  return all;
}

}  // namespace

std::vector<SystemState> stroboscopic_states(const LinearSystem& s, const std::vector<SystemSwitchingPoint>& points) {
  std::map<JointDomain, LinearDomainFlow> flows;
  std::vector<SystemState> out;
  Eigen::VectorXd u0, u;
  for (const SystemSwitchingPoint& p : points) {
    auto it = flows.find(p.domain);
    if (it == flows.end()) it = flows.emplace(p.domain, LinearDomainFlow(s, p.domain)).first;
    const LinearDomainFlow& f = it->second;
    f.augment(p.x, p.v, p.phase, u0);
    // Section phases in [start, end): each passage counted once between consecutive segments.
    for (double k = std::ceil(p.phase / kTwoPi); kTwoPi * k < p.phase + p.duration; k += 1.0) {
      f.advance(u0, (kTwoPi * k - p.phase) / s.omega, u);
      out.push_back(SystemState{f.x(u), f.v(u), kTwoPi * k});
    }
  }
  return out;
}

SystemSweepResult sweep_system(const LinearSystem& s, const SystemParameter& param, std::pair<double, double> range,
                               const SystemStart& start, const SweepOptions& o) {
  check_options(o, o.points);
  check_forced_range("sweep", s, param, range.first, range.second);
  SystemSweepResult result;
  for (double v : sweep_values(range.first, range.second, o)) result.samples.push_back(SystemSweepSample{.value = v});
  auto simulate_one = [&](int i, const std::atomic<bool>& stop) {
    SimulateOptions so = o.simulation;
    so.periods = o.periods;
    so.stop_when_settled = true;
    so.progress = [&](const Progress&) { return stop ? Control::stop : Control::go; };
    SystemSweepSample& out = result.samples[i];
    LinearSystem q = s;
    param.set(q, out.value);
    const SystemSimulation r = simulate(q, start(q), so);
    if (r.stop == SimulationStop::observer) return false;  // not simulated to the end: left out
    out.steady = r.steady;
    out.simulated_periods = r.simulated_periods;
    if (r.steady.kind == SteadyKind::periodic) out.section = stroboscopic_states(q, r.steady.points);
    else if (o.cloud > 0) out.section = last_section(q, r, o.cloud);
    out.simulated = true;
    return true;
  };
  result.simulated = run_workers(o.points, o.threads, simulate_one, [&](int done) {
    return !stop_requested(o.progress, double(done) / o.points, std::to_string(done) + " of " + std::to_string(o.points) + " values");
  });
  if (result.simulated < o.points) result.end = SweepEnd::stopped;
  return result;
}

}  // namespace stickslip
