#include "stickslip/simulator.hpp"

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Dense output of one segment on the global grid φ = k Δφ.
class Sampler {
 public:
  Sampler(const Parameters& p, const SimulateOptions& o, std::vector<TrajectorySample>& out)
      : p_(p),
        model_{p.domain_model(1), p.domain_model(2)},
        out_(out),
        dphi_(o.samples_per_period > 0 ? kTwoPi / o.samples_per_period : 0.0) {}

  void flight(const FlightMap& map, double x0, double y0, double phase0, double phase1) {
    if (dphi_ == 0.0) return;
    const std::vector<double> phases = grid(phase0, phase1);
    std::vector<double> times;
    times.reserve(phases.size());
    for (double phase : phases) times.push_back((phase - phase0) / p_.omega);
    const std::vector<PhaseState<double>> states = map.states_at(x0, y0, phase0, times);
    for (std::size_t i = 0; i < phases.size(); ++i) push(phases[i], map.alpha(), states[i].x, states[i].y);
  }
  void stick(double x0, double phase0, double phase1) {
    if (dphi_ == 0.0) return;
    for (double phase : grid(phase0, phase1)) push(phase, 0, x0 + p_.V * (phase - phase0) / p_.omega, p_.V);
  }

 private:
  // The segment's ends and the global grid points between them.
  std::vector<double> grid(double phase0, double phase1) const {
    std::vector<double> phases{phase0};
    for (double k = std::floor(phase0 / dphi_) + 1.0; k * dphi_ < phase1; k += 1.0) phases.push_back(k * dphi_);
    phases.push_back(phase1);
    return phases;
  }
  void push(double phase, int map, double x, double y) {
    TrajectorySample s;
    s.t = phase / p_.omega;
    s.x = x;
    s.y = y;
    s.F1 = model_[0].force(s.x, s.y, phase);
    s.F2 = model_[1].force(s.x, s.y, phase);
    s.map = map;
    out_.push_back(s);
  }

  const Parameters& p_;
  DomainModel<double> model_[2];
  std::vector<TrajectorySample>& out_;
  double dphi_;
};

// How far from zero a computed boundary force F_α(x, φ) can be while the exact one is zero: the
// rounding of its terms, and the unreduced phase's error of an ulp, magnified by ∂F_α/∂φ.
double force_noise(const Parameters& p, int alpha, double x, double phase) {
  const DomainModel<double> m = p.domain_model(alpha);
  const double eps = std::numeric_limits<double>::epsilon();
  const double terms = std::abs(p.A0) + std::abs(m.s) + 2.0 * std::abs(m.d * p.V) + std::abs(m.spring(std::abs(x)));
  return 8.0 * eps * terms + 2.0 * eps * std::abs(phase) * std::abs(p.A0 * std::sin(phase));
}

// A stick may start with an exit force within noise of zero: after a micro-flight from a tangent
// start with a tiny dF_α/dt = ε, whose exact return comes after 3ε/|d²F_α/dt²| with the arrival
// force -3ε²/(2|d²F_α/dt²|) below rounding, of either computed sign. The StickMap would end the
// stick on that noise at once, and the flight after it could not start. The force criteria decide
// by the force's rate along the stick instead (Eqs. 39, 43; there -2ε): pointing back into the
// stick region, the stick goes on. Its search then starts just past the noise, which loses nothing,
// the stick motion being exact, as long as the exit force cannot turn back within the skipped
// stretch (bounded by its second derivative and |d³F/dt³| ≤ |A0| Ω³); otherwise the StickMap decides.
StickEnd stick_past_noise(const StickMap& stick, const Parameters& p, double x, double phase, double horizon) {
  for (int alpha = 1; alpha <= 2; ++alpha) {
    const double sigma = alpha == 1 ? -1.0 : 1.0;  // G = -F1, F2: positive while sticking
    const double noise = force_noise(p, alpha, x, phase);
    if (sigma * stick.boundary_force(alpha, x, phase) > noise) continue;
    const double W = p.omega;
    const DomainModel<double> m = p.domain_model(alpha);
    const double rate = sigma * m.stick_force_rate(x, phase);                                      // G'
    const double curvature = sigma * (-p.A0 * W * W * std::cos(phase) - 6.0 * m.cubic * x * p.V * p.V);  // G''
    const double M3 = std::abs(p.A0) * W * W * W + 6.0 * std::abs(m.cubic * p.V * p.V * p.V);
    const double skip = 4.0 * noise / rate;  // G' skip = 4 noise: G clears the noise
    // G ≥ G(0) + G' s/2 on [0, skip]: the rest of the Taylor expansion takes at most half of G' s.
    const bool safe = rate > 0.0 && skip < horizon &&
                      0.5 * std::max(-curvature, 0.0) * skip + M3 * skip * skip / 6.0 <= 0.5 * rate;
    if (!safe) break;
    StickEnd e = stick(x + p.V * skip, phase + W * skip, horizon - skip);
    e.duration += skip;
    return e;
  }
  return stick(x, phase, horizon);
}

// Which map starts from a state on the boundary: by the forces there (Eq. 38).
int map_from_boundary(const Parameters& p, double x, double phase) {
  const BoundaryForces f = boundary_forces(p, x, phase);
  if (f.F1 > 0.0) return 1;
  if (f.F2 < 0.0) return 2;
  return 0;
}

}  // namespace

bool SimulateOptions::is_valid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!(std::isfinite(periods) && periods > 0.0 && periods <= 1e7))
    return fail("periods = " + fmt(periods) + " must be in (0, 1e7]");
  if (samples_per_period < 0 || samples_per_period > 100000)
    return fail("samples per period = " + std::to_string(samples_per_period) + " must be in [0, 100000]");
  if (samples_per_period > 0 && periods * samples_per_period > 5e7)
    return fail("periods x samples per period = " + fmt(periods * samples_per_period) + " must be at most 5e7");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance = " + fmt(tolerance) + " must be in (0, 1)");
  if (max_word < 1 || max_word > 4096) return fail("max word = " + std::to_string(max_word) + " must be in [1, 4096]");
  if (max_switches < 1) return fail("max switches must be positive");
  return true;
}

SimulationResult simulate(const Parameters& p, const State& initial, const SimulateOptions& options) {
  p.validate();
  std::string why;
  if (!options.is_valid(&why)) throw InputError("simulate: " + why);
  if (!std::isfinite(initial.x) || !std::isfinite(initial.y) || !std::isfinite(initial.phase))
    throw InputError("simulate: the initial state (x0, y0, phase0) = (" + fmt(initial.x) + ", " + fmt(initial.y) +
                     ", " + fmt(initial.phase) + ") must be finite");

  const FlightMap flight[2] = {FlightMap(p, 1), FlightMap(p, 2)};
  const StickMap stick(p);
  SimulationResult r;
  Sampler sampler(p, options, r.samples);
  const double phase_end = initial.phase + kTwoPi * options.periods;

  double x = initial.x, y = initial.y, phase = initial.phase;
  int mode = (y > p.V) ? 1 : (y < p.V) ? 2 : map_from_boundary(p, x, phase);
  bool tangent = false;
  bool in_flight_at_end = false;  // the last flight had not returned when the time ran out
  long zero_steps = 0;
  r.stopped = "reached the end of the simulated time";

  auto push_point = [&](int map) {
    const BoundaryForces f = boundary_forces(p, x, phase);
    r.points.push_back(SwitchingPoint{map, x, phase, f.F1, f.F2, 0.0});
  };
  auto close_point = [&](double phase1) {
    if (!r.points.empty()) r.points.back().duration = phase1 - r.points.back().phase;
  };

  double next_check = initial.phase + kTwoPi * 20.0;  // for stop_when_settled
  std::optional<SteadyState> settled;                  // found by stop_when_settled, kept for the end
  for (long n = 0; phase < phase_end; ++n) {
    if (options.stop_when_settled && phase >= next_check && !r.points.empty()) {
      next_check = phase + kTwoPi * 10.0;
      SteadyState st = detect_steady_state(r.points, options);
      if (st.kind == SteadyKind::periodic) {
        settled = std::move(st);
        r.stopped = "reached the end of the simulated time";
        break;
      }
    }
    if (n >= options.max_switches) {
      r.stopped = "stopped after " + std::to_string(n) + " maps (chattering)";
      break;
    }
    const double remaining = (phase_end - phase) / p.omega;
    const double phase_before = phase;
    if (mode == 0) {
      push_point(0);
      const StickEnd e = stick_past_noise(stick, p, x, phase, remaining);
      sampler.stick(x, phase, e.phase);
      close_point(e.phase);
      x = e.x;
      phase = e.phase;
      if (!e.ended) {
        if (e.duration * p.omega > 0.25 * kTwoPi * options.periods) {
          r.stopped = "the mass sticks to the belt until the end";
          r.steady.kind = SteadyKind::stuck;
        }
        break;
      }
      mode = e.leaves_to;
      tangent = p.domain_model(mode).tangent_after_stick();
    } else {
      const bool on_boundary = (y == p.V);
      if (on_boundary) push_point(mode);
      const Arrival a = flight[mode - 1](x, y, phase, remaining, tangent && on_boundary);
      if (a.end == FlightEnd::leaves_domain) {
        r.stopped = "a flight in domain " + std::to_string(mode) + " could not start at x = " + fmt(x) +
                    ", phase = " + fmt(phase) + " (the force points out of the domain)";
        break;
      }
      if (a.end == FlightEnd::degenerate) {
        r.stopped = "a degenerate tangency with y = V near phase " + fmt(phase) + " could not be decided";
        break;
      }
      if (a.end == FlightEnd::escaped) {
        r.stopped = "the motion escapes to infinity in domain " + std::to_string(mode) + " after phase " + fmt(phase) +
                    ": the softening spring (cubic" + std::to_string(mode) + " < 0) is past its barrier";
        break;
      }
      if (a.end == FlightEnd::failed) {
        r.stopped = "the numeric flow of domain " + std::to_string(mode) + " could not go on after phase " + fmt(phase);
        break;
      }
      sampler.flight(flight[mode - 1], x, y, phase, a.phase);
      if (on_boundary) close_point(a.phase);
      x = a.x;
      y = a.y;
      phase = a.phase;
      if (!a.returned()) {  // no return within the simulated time
        in_flight_at_end = true;
        break;
      }
      const BoundaryForces f = boundary_forces(p, x, phase);
      // Arriving from Ω1 (F1 ≤ 0): cross if F2 < 0, else stick. From Ω2 (F2 ≥ 0): cross if F1 > 0.
      if (mode == 1) mode = (f.F2 < 0.0) ? 2 : 0;
      else mode = (f.F1 > 0.0) ? 1 : 0;
      tangent = false;
    }
    zero_steps = (phase == phase_before) ? zero_steps + 1 : 0;
    if (zero_steps > 16) {
      r.stopped = "zero-length segments repeat at phase " + fmt(phase) + " (chattering)";
      break;
    }
  }
  r.final_state = State{x, y, phase};
  r.final_map = mode;
  const bool normal_end = r.stopped == "reached the end of the simulated time" || r.steady.kind == SteadyKind::stuck;
  if (!normal_end) {
    r.steady.kind = SteadyKind::unsettled;
    r.steady.reason = "the simulation stopped early: " + r.stopped;
    return r;
  }

  if (r.steady.kind == SteadyKind::stuck) {
    r.steady.reason = "the mass sticks to the belt from phase " + fmt(r.points.back().phase) + " on";
    return r;
  }
  const double end = std::min(phase_end, std::max(phase, initial.phase));
  const double span = end - initial.phase;
  // The last contact with y = V: the end of the last map, or, when the time ran out in a flight,
  // its start: a flight that has not come back is time off the boundary, not contact.
  double last_contact = initial.phase;
  if (!r.points.empty()) {
    const SwitchingPoint& q = r.points.back();
    last_contact = in_flight_at_end && q.map != 0 ? q.phase : q.phase + q.duration;
  }
  if (r.points.empty() || end - last_contact > 0.25 * span) {
    r.steady.kind = SteadyKind::no_contact;
    r.steady.reason = r.points.empty()
                          ? "the motion never reaches y = V"
                          : "the motion has not reached y = V for the last " +
                                fmt((end - last_contact) / kTwoPi) + " excitation periods";
    return r;
  }
  r.steady = settled ? std::move(*settled) : detect_steady_state(r.points, options);
  return r;
}

namespace {

// The closure of the last 2n switching points ending before index `end` (a repeat of n maps):
// the largest relative change in x and in phase over one repeat, with the repeat's periods N.
// Nullopt when the maps do not repeat or the phases do not advance by whole periods.
std::optional<std::pair<double, long>> repeat_closure(const std::vector<SwitchingPoint>& pts, long end, long n) {
  if (end < 2 * n) return std::nullopt;
  long N = -1;
  double closure = 0.0;
  for (long j = end - n; j < end; ++j) {
    const SwitchingPoint& a = pts[j - n];
    const SwitchingPoint& b = pts[j];
    if (a.map != b.map) return std::nullopt;
    const double dphi = b.phase - a.phase;
    const long Nj = std::lround(dphi / kTwoPi);
    if (Nj < 1 || (N >= 0 && Nj != N)) return std::nullopt;
    N = Nj;
    closure = std::max({closure, std::abs(b.x - a.x) / (1.0 + std::abs(b.x)), std::abs(dphi - kTwoPi * Nj) / (kTwoPi * Nj)});
  }
  return std::make_pair(closure, N);
}

// A repeat of n maps whose word is a shorter word repeated may be a transient still converging to
// that shorter orbit (a multiplier near -1 alternates, so every second return closes first). The
// shorter repeat's closure tells: a genuine orbit of n maps keeps it (it measures the orbit), a
// transient shrinks it. Shrinking by a tenth over the last 20 repeats of n is not settled yet; a
// genuine orbit still converging itself is only delayed by this.
// Fewer repeats than this behind the last cannot tell a slow approach (a multiplier of modulus
// 0.997 shrinks the shorter closure by 10 % only over some 40 of its own returns) from an orbit.
constexpr long kConvergenceRepeats = 5;

bool shorter_orbit_converging(const std::vector<SwitchingPoint>& pts, long n) {
  const long J = static_cast<long>(pts.size());
  for (long m = 1; m < n; ++m) {
    if (n % m) continue;
    const auto now = repeat_closure(pts, J, m);
    if (!now) continue;  // the word is not a repetition of m maps
    // The furthest repeat back (up to 20) whose maps still repeat: the start of a run may not.
    long back = std::min<long>(20, (J - 2 * m) / n);
    std::optional<std::pair<double, long>> past;
    for (; back >= kConvergenceRepeats; --back)
      if ((past = repeat_closure(pts, J - back * n, m))) break;
    if (!past) return true;  // too short a history to tell
    if (now->first < 0.9 * past->first) return true;
  }
  return false;
}

}  // namespace

SteadyState detect_steady_state(const std::vector<SwitchingPoint>& pts, const SimulateOptions& options) {
  SteadyState best;
  best.kind = SteadyKind::unsettled;
  best.closure = INFINITY;
  const long J = static_cast<long>(pts.size());
  for (long n = 1; n <= options.max_word && 3 * n <= J; ++n) {
    const auto c = repeat_closure(pts, J, n);
    if (!c) continue;
    const auto [closure, N] = *c;
    const bool settled = closure <= options.tolerance && !shorter_orbit_converging(pts, n);
    // The closest repetition so far, or the one that settles (a shorter word may have closed
    // more tightly while still converging, and must not stand for this one).
    if (closure < best.closure || settled) {
      best.closure = closure;
      best.periods = static_cast<int>(N);
      best.maps.clear();
      best.points.assign(pts.end() - n, pts.end());
      for (const SwitchingPoint& s : best.points) best.maps.push_back(s.map);
    }
    if (settled) {
      best.kind = SteadyKind::periodic;
      // The last point's map may not have ended: take durations from the previous repeat.
      for (long k = 0; k < n; ++k) best.points[k].duration = pts[J - 2 * n + k].duration;
      best.reason.clear();
      return best;
    }
  }
  if (best.maps.empty()) {
    best.reason = "no repeating sequence of switching points within the simulated time";
  } else {
    best.reason = "the switching points have not settled within the simulated time (closest repetition: " +
                  std::to_string(best.maps.size()) + " maps, closure " + fmt(best.closure) + ")";
    best.maps.clear();
    best.points.clear();
  }
  return best;
}

}  // namespace stickslip
