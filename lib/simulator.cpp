#include "stickslip/simulator.hpp"
#include "stickslip/repeat_closure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <limits>
#include <numbers>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// One run period as a phase length: exactly 2π when forced.
double run_phase(const Parameters& p) { return p.A0 != 0.0 ? kTwoPi : p.omega * run_period(p); }

// Dense output of one segment on the global grid φ = k Δφ.
class Sampler {
 public:
  Sampler(const Parameters& p, const SimulateOptions& o, std::vector<TrajectorySample>& out)
      : p_(p),
        model_{p.domain_model(1), p.domain_model(2)},
        out_(out),
        dphi_(o.samples_per_period > 0 ? run_phase(p) / o.samples_per_period : 0.0) {}

  // `first`: the flight starts here (a later piece of a long flight does not repeat its start).
  void flight(const FlightMap& map, double x0, double y0, double phase0, double phase1, bool first = true) {
    if (dphi_ == 0.0) return;
    const std::vector<double> phases = grid(phase0, phase1, first);
    std::vector<double> times;
    times.reserve(phases.size());
    for (double phase : phases) times.push_back((phase - phase0) / p_.omega);
    const std::vector<PhaseState<double>> states = map.states_at(x0, y0, phase0, times);
    for (std::size_t i = 0; i < phases.size(); ++i) push(phases[i], map.alpha(), states[i].x, states[i].y);
  }
  void stick(double x0, double phase0, double phase1) {
    if (dphi_ == 0.0) return;
    for (double phase : grid(phase0, phase1, true)) push(phase, 0, x0 + p_.V * (phase - phase0) / p_.omega, p_.V);
  }

 private:
  // The segment's ends (its start unless `first` is false) and the global grid points between them.
  std::vector<double> grid(double phase0, double phase1, bool first) const {
    std::vector<double> phases;
    if (first) phases.push_back(phase0);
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

// Flags a periodic steady state one of whose maps has zero length (relative to the orbit's phase
// length: 2πN, or without forcing its maps' sum, which scales with Ω).
void mark_degenerate(SteadyState& s, bool autonomous) {
  s.degenerate = false;
  s.degeneracy.clear();
  if (s.kind != SteadyKind::periodic) return;
  double period = kTwoPi * s.periods;
  if (autonomous) {
    period = 0.0;
    for (const SwitchingPoint& q : s.points) period += q.duration;
  }
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    if (s.points[k].duration > kDegenerateLength * period) continue;
    s.degenerate = true;
    s.degeneracy = "map " + std::to_string(k + 1) + " (P" + std::to_string(s.points[k].map) + ") has zero length (" +
                   number_text(s.points[k].duration) + " in phase): the orbit lies on a bifurcation boundary, where " +
                   (s.points[k].map == 0 ? "a stick vanishes or a flight grazes y = V" : "a flight vanishes");
    return;
  }
}

}  // namespace

std::string simulation_stop_name(SimulationStop s) {
  switch (s) {
    case SimulationStop::end_of_time: return "end of time";
    case SimulationStop::settled: return "settled";
    case SimulationStop::stuck: return "stuck";
    case SimulationStop::map_limit: return "map limit";
    case SimulationStop::chattering: return "chattering";
    case SimulationStop::flight_cannot_start: return "flight cannot start";
    case SimulationStop::undecided_tangency: return "undecided tangency";
    case SimulationStop::overflow: return "overflow";
    case SimulationStop::escaped: return "escaped";
    case SimulationStop::flow_failed: return "flow-failed";
    case SimulationStop::observer: return "stopped by the observer";
  }
  return "?";
}

bool SimulateOptions::is_valid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!(std::isfinite(periods) && periods > 0.0 && periods <= 1e7))
    return fail("periods = " + number_text(periods) + " must be in (0, 1e7]");
  if (samples_per_period < 0 || samples_per_period > 100000)
    return fail("samples per period = " + std::to_string(samples_per_period) + " must be in [0, 100000]");
  if (samples_per_period > 0 && periods * samples_per_period > 5e7)
    return fail("periods x samples per period = " + number_text(periods * samples_per_period) + " must be at most 5e7");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance = " + number_text(tolerance) + " must be in (0, 1)");
  if (max_word < 1 || max_word > 4096) return fail("max word = " + std::to_string(max_word) + " must be in [1, 4096]");
  if (max_switches < 1) return fail("max switches must be positive");
  if (!(min_quiet_periods >= 1.0 && min_quiet_periods <= 1e6))
    return fail("the minimum quiet horizon = " + number_text(min_quiet_periods) + " periods must be in [1, 1e6]");
  return true;
}

bool magnitudes_in_range(const Parameters& p, const State* s, std::string* why) {
  auto fail = [&](const std::string& what, double v) {
    if (why)
      *why = what + " = " + number_text(v) + " is beyond " + number_text(kMaxMagnitude) +
             " in magnitude, where the flows' squares and products overflow double precision";
    return false;
  };
  for (Param q : all_params())
    if (std::abs(p.get(q)) > kMaxMagnitude) return fail("parameter " + std::string(param_name(q)), p.get(q));
  const double x0 = s ? std::abs(s->x) : 0.0, y0 = s ? std::abs(s->y) : 0.0;
  if (s) {
    if (x0 > kMaxMagnitude) return fail("the initial displacement x0", s->x);
    if (y0 > kMaxMagnitude) return fail("the initial velocity y0", s->y);
    if (std::abs(s->phase) > 1e9) {
      if (why) *why = "the initial phase phase0 = " + number_text(s->phase) + " must be within ±1e9 (beyond, Ωt loses its precision)";
      return false;
    }
  }
  // The scales the motion can reach: forces, displacements (force over stiffness) and velocities
  // (displacement times the fastest rate).
  double force = 0.0, c_min = INFINITY, rate = p.omega;
  for (int a = 1; a <= 2; ++a) {
    const DomainModel<double> m = p.domain_model(a);
    force = std::max(force, std::abs(p.A0) + std::max(std::abs(m.b), std::abs(m.s)) + 2.0 * std::abs(m.d) * (std::abs(p.V) + y0) +
                                m.c * x0 + std::abs(m.cubic) * x0 * x0 * x0);
    c_min = std::min(c_min, m.c);
    rate = std::max(rate, m.rate());
  }
  const double x = force / c_min + x0, y = std::abs(p.V) + y0 + rate * x;
  if (!(force <= kMaxMagnitude)) return fail("the force scale |A0| + |b| + 2|d|(|V| + |y0|) + c|x0|", force);
  if (!(x <= kMaxMagnitude)) return fail("the displacement scale (force over the least stiffness)", x);
  if (!(y <= kMaxMagnitude)) return fail("the velocity scale (displacement times the fastest rate)", y);
  return true;
}

namespace {

// A flight that does not return is followed in pieces of this many steps of its walk, so that the
// observer is called between pieces (a flight at Ω = 1e-5 can span 1e9 steps).
constexpr double kFlightPieceSteps = 16384.0;
// The observer is called at most this often.
constexpr double kObserverSeconds = 0.05;

// One simulation from an initial state: the event loop, then the steady state.
class Run {
 public:
  Run(const Parameters& p, const State& initial, const SimulateOptions& o)
      : p_(p), o_(o), initial_(initial), flight_{FlightMap(p, 1), FlightMap(p, 2)}, stick_(p),
        sampler_(p, o, r_.samples), period_(run_phase(p)), phase_end_(initial.phase + period_ * o.periods) {}

  SimulationResult go() {
    x_ = initial_.x;
    y_ = initial_.y;
    phase_ = initial_.phase;
    mode_ = (y_ > p_.V) ? 1 : (y_ < p_.V) ? 2 : map_from_boundary(p_, x_, phase_);
    double next_check = initial_.phase + period_ * 20.0;  // for stop_when_settled
    std::optional<SteadyState> settled;                  // found by stop_when_settled, kept for the end
    std::size_t asked = 0;                               // points seen by o_.recognise
    for (long n = 0; phase_ < phase_end_; ++n) {
      if (o_.stop_when_settled && phase_ >= next_check && !r_.points.empty()) {
        next_check = phase_ + period_ * 10.0;
        SteadyState st = detect_steady_state(r_.points, o_, p_.A0 == 0.0);
        if (st.kind == SteadyKind::periodic) {
          settled = std::move(st);
          stop(SimulationStop::settled, "the steady state was found");
          break;
        }
      }
      if (o_.recognise && r_.points.size() > asked) {
        asked = r_.points.size();
        SteadyState st;
        if (o_.recognise(r_.points, st)) {
          settled = std::move(st);
          stop(SimulationStop::settled, "the caller recognised the steady state");
          break;
        }
      }
      if (n >= o_.max_switches) {
        stop(SimulationStop::map_limit, "stopped at the limit of " + std::to_string(n) + " maps");
        break;
      }
      if (watched_stop()) break;
      const double phase_before = phase_;
      if (!(mode_ == 0 ? stick() : flight())) break;
      zero_steps_ = (phase_ == phase_before) ? zero_steps_ + 1 : 0;
      if (zero_steps_ > 16) {
        stop(SimulationStop::chattering, "zero-length segments repeat at phase " + number_text(phase_) + " (chattering)");
        break;
      }
    }
    r_.final_state = State{x_, y_, phase_};
    r_.final_map = mode_;
    r_.simulated_periods = (std::min(phase_end_, std::max(phase_, initial_.phase)) - initial_.phase) / period_;
    if (r_.message.empty()) r_.message = "reached the end of the simulated time";
    classify(std::move(settled));
    return std::move(r_);
  }

 private:
  void stop(SimulationStop s, std::string message) {
    r_.stop = s;
    r_.message = std::move(message);
  }

  // The observer, at most every kObserverSeconds.
  bool watched_stop() {
    if (!o_.progress) return false;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_call_).count() < kObserverSeconds) return false;
    last_call_ = now;
    const double done = (phase_ - initial_.phase) / (phase_end_ - initial_.phase);
    if (!stop_requested(o_.progress, std::clamp(done, 0.0, 1.0))) return false;
    stop(SimulationStop::observer, "stopped on request after " + number_text((phase_ - initial_.phase) / period_) + " " + unit_);
    return true;
  }

  void push_point(int map) {
    const BoundaryForces f = boundary_forces(p_, x_, phase_);
    r_.points.push_back(SwitchingPoint{map, x_, phase_, f.F1, f.F2, 0.0});
  }
  void close_point(double phase1) {
    if (!r_.points.empty()) r_.points.back().duration = phase1 - r_.points.back().phase;
  }

  // One stick; false when the run ends with it.
  bool stick() {
    const double remaining = (phase_end_ - phase_) / p_.omega;
    push_point(0);
    const StickEnd e = stick_past_noise(stick_, p_, x_, phase_, remaining);
    sampler_.stick(x_, phase_, e.phase);
    close_point(e.phase);
    x_ = e.x;
    phase_ = e.phase;
    if (!e.ended) {
      // Stuck needs the evidence: a stick over a whole run period (with the forcing's whole cycle
      // over it) and a quarter of the run; a shorter one is a stick still in progress.
      const double held = e.duration * p_.omega;
      if (held >= period_ && held > 0.25 * period_ * o_.periods) stop(SimulationStop::stuck, "the mass sticks to the belt until the end");
      return false;
    }
    mode_ = e.leaves_to;
    tangent_ = p_.domain_model(mode_).tangent_after_stick();  // not with static friction above kinetic
    return true;
  }

  // One flight, to its return (in pieces); false when the run ends in it.
  bool flight() {
    const bool on_boundary = (y_ == p_.V);
    if (on_boundary) push_point(mode_);
    const FlightMap& f = flight_[mode_ - 1];
    const double piece = kFlightPieceSteps * f.step();
    bool first = true;
    for (;;) {
      const double remaining = (phase_end_ - phase_) / p_.omega;
      const Arrival a = f(x_, y_, phase_, std::min(remaining, piece), first && tangent_ && on_boundary);
      if (a.end == FlightEnd::leaves_domain) {
        stop(SimulationStop::flight_cannot_start, "a flight in domain " + std::to_string(mode_) + " could not start at x = " +
                                                      number_text(x_) + ", phase = " + number_text(phase_) + " (the force points out of the domain)");
        return false;
      }
      if (a.end == FlightEnd::degenerate) {
        stop(SimulationStop::undecided_tangency, "a degenerate tangency with y = V near phase " + number_text(phase_) + " could not be decided");
        return false;
      }
      if (a.end == FlightEnd::escaped) {
        stop(SimulationStop::escaped, "the motion escapes to infinity in domain " + std::to_string(mode_) + " after phase " +
                                          number_text(phase_) + ": the softening spring (cubic" + std::to_string(mode_) +
                                          " < 0) is past its barrier");
        return false;
      }
      if (a.end == FlightEnd::failed) {
        stop(SimulationStop::flow_failed, "the numeric flow of domain " + std::to_string(mode_) + " could not go on after phase " + number_text(phase_));
        return false;
      }
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.phase)) {
        stop(SimulationStop::overflow, "the state overflowed double precision near phase " + number_text(phase_));
        return false;
      }
      sampler_.flight(f, x_, y_, phase_, a.phase, first);
      first = false;
      x_ = a.x;
      y_ = a.y;
      phase_ = a.phase;
      if (a.returned()) break;
      if (remaining <= piece) {  // no return within the simulated time
        in_flight_at_end_ = true;
        return false;
      }
      if (watched_stop()) {
        in_flight_at_end_ = true;
        return false;
      }
    }
    if (on_boundary) close_point(phase_);
    const BoundaryForces fr = boundary_forces(p_, x_, phase_);
    // Arriving from Ω1 (F1 ≤ 0): cross if F2 < 0, else stick. From Ω2 (F2 ≥ 0): cross if F1 > 0.
    if (mode_ == 1) mode_ = (fr.F2 < 0.0) ? 2 : 0;
    else mode_ = (fr.F1 > 0.0) ? 1 : 0;
    tangent_ = false;
    return true;
  }

  // The steady state, from how the run ended and what it recorded.
  void classify(std::optional<SteadyState> settled) {
    switch (r_.stop) {
      case SimulationStop::stuck:
        r_.steady.kind = SteadyKind::stuck;
        r_.steady.reason = "the mass sticks to the belt from " + (p_.A0 != 0.0 ? "phase " + number_text(r_.points.back().phase)
                                                                                : "t = " + number_text(r_.points.back().phase / p_.omega)) +
                           " on, over " + number_text(r_.points.back().duration / period_) + " " + unit_;
        return;
      case SimulationStop::chattering:
      case SimulationStop::flight_cannot_start:
      case SimulationStop::undecided_tangency:
      case SimulationStop::overflow:
      case SimulationStop::escaped:
      case SimulationStop::flow_failed:
        r_.steady.kind = SteadyKind::unsettled;
        r_.steady.reason = "the simulation stopped early: " + r_.message;
        return;
      default: break;  // what was simulated is judged: the requested length, or less (map limit, observer)
    }
    if (settled) {
      r_.steady = std::move(*settled);
    } else if (!quiet_at_end()) {
      r_.steady = detect_steady_state(r_.points, o_, p_.A0 == 0.0);
      if (r_.stop != SimulationStop::end_of_time && r_.steady.kind != SteadyKind::periodic)
        r_.steady.reason += " (" + r_.message + ")";
    }
  }

  // Whether the motion was off y = V at the end: NM when for long enough, else unsettled. False
  // when it was still touching y = V (the steady state is then looked for in the points).
  bool quiet_at_end() {
    const double end = initial_.phase + period_ * r_.simulated_periods;
    const double span = end - initial_.phase;
    // The last contact with y = V: the end of the last map, or, when the time ran out in a flight,
    // its start: a flight that has not come back is time off the boundary, not contact.
    double last_contact = initial_.phase;
    if (!r_.points.empty()) {
      const SwitchingPoint& q = r_.points.back();
      last_contact = in_flight_at_end_ && q.map != 0 ? q.phase : q.phase + q.duration;
    }
    const double quiet = end - last_contact;
    if (!r_.points.empty() && quiet <= 0.25 * span) return false;
    double natural = 0.0;  // the slowest free oscillation's period, as a phase length
    for (int a = 1; a <= 2; ++a) natural = std::max(natural, kTwoPi * p_.omega / std::sqrt(p_.coefficients(a).c));
    const double needed = std::max({0.25 * span, period_ * o_.min_quiet_periods, kQuietNaturalPeriods * natural});
    const std::string off = r_.points.empty() ? "the motion has not reached y = V in " + number_text(quiet / period_) + " " + unit_
                                              : "the motion has not reached y = V for the last " + number_text(quiet / period_) + " " + unit_;
    if (quiet >= needed) {
      r_.steady.kind = SteadyKind::no_contact;
      r_.steady.reason = off;
      return true;
    }
    r_.steady.kind = SteadyKind::unsettled;
    r_.steady.reason = off + ", short of the " + number_text(needed / period_) + " periods off y = V that NM needs (the most of " +
                       number_text(o_.min_quiet_periods) + " " + unit_ + ", " + number_text(kQuietNaturalPeriods) +
                       " free oscillations and a quarter of the run): simulate at least " + number_text(4.0 * needed / period_) + " periods";
    if (r_.stop != SimulationStop::end_of_time) r_.steady.reason += " (" + r_.message + ")";
    return true;
  }

  const Parameters& p_;
  const SimulateOptions& o_;
  const State initial_;
  const FlightMap flight_[2];
  const StickMap stick_;
  SimulationResult r_;
  Sampler sampler_;
  const double period_;  // one run period, as a phase length
  const std::string unit_ = run_period_unit(p_);
  const double phase_end_;
  double x_ = 0.0, y_ = 0.0, phase_ = 0.0;
  int mode_ = 0;
  bool tangent_ = false;
  bool in_flight_at_end_ = false;  // the last flight had not returned when the run ended
  long zero_steps_ = 0;
  std::chrono::steady_clock::time_point last_call_ = std::chrono::steady_clock::now();
};

}  // namespace

double run_period(const Parameters& p) {
  if (p.A0 != 0.0) return kTwoPi / p.omega;
  double slowest = 0.0;
  for (int a = 1; a <= 2; ++a) slowest = std::max(slowest, kTwoPi / std::sqrt(p.coefficients(a).c));
  return slowest;
}

const char* run_period_unit(const Parameters& p) { return p.A0 != 0.0 ? "excitation periods" : "free-oscillation periods"; }

// The flights' step is half the fastest time scale.
double steps_per_period(const Parameters& p) {
  if (p.A0 == 0.0) return run_period(p) * 2.0 * p.fastest_rate();
  return kTwoPi / p.omega * 2.0 * std::max(p.omega, p.fastest_rate());
}

SimulationResult simulate(const Parameters& p, const State& initial, const SimulateOptions& options) {
  p.validate();
  std::string why;
  if (!options.is_valid(&why)) throw InputError("simulate: " + why);
  if (!std::isfinite(initial.x) || !std::isfinite(initial.y) || !std::isfinite(initial.phase))
    throw InputError("simulate: the initial state (x0, y0, phase0) = (" + number_text(initial.x) + ", " + number_text(initial.y) +
                     ", " + number_text(initial.phase) + ") must be finite");
  if (!magnitudes_in_range(p, &initial, &why)) throw InputError("simulate: " + why);
  const double steps = options.periods * steps_per_period(p);
  if (steps > kMaxSimulationSteps) {
    const std::string length = p.A0 != 0.0 ? number_text(options.periods) + " periods at omega = " + number_text(p.omega)
                                           : number_text(options.periods) + " free-oscillation periods of " + number_text(run_period(p), 6);
    throw InputError("simulate: " + length + " span " + number_text(options.periods * run_period(p), 6) + " time units, " +
                     number_text(steps, 3) + " steps of the fastest time scale (some " + number_text(steps * 5e-7 / 3600.0, 2) +
                     " hours at 0.5 µs a step); at most " + number_text(kMaxSimulationSteps, 3) + " are allowed (fewer periods" +
                     (p.A0 != 0.0 ? std::string(" or a larger omega)") : std::string(")")));
  }
  return Run(p, initial, options).go();
}

namespace {

// Two points start the same map; the relative change of x between them.
bool same_map(const SwitchingPoint& a, const SwitchingPoint& b) { return a.map == b.map; }
double x_change(const SwitchingPoint& a, const SwitchingPoint& b) { return std::abs(b.x - a.x) / (1.0 + std::abs(b.x)); }

std::optional<std::pair<double, long>> repeat_closure(const std::vector<SwitchingPoint>& pts, long end, long n, bool autonomous) {
  return repeats::closure(pts, end, n, autonomous, same_map, x_change);
}

bool shorter_orbit_converging(const std::vector<SwitchingPoint>& pts, long n, bool autonomous) {
  return repeats::shorter_orbit_converging(pts, n, autonomous, same_map, x_change);
}

}  // namespace

SteadyState detect_steady_state(const std::vector<SwitchingPoint>& pts, const SimulateOptions& options, bool autonomous) {
  SteadyState best;
  best.kind = SteadyKind::unsettled;
  best.closure = INFINITY;
  const long J = static_cast<long>(pts.size());
  for (long n = 1; n <= options.max_word && 3 * n <= J; ++n) {
    const auto c = repeat_closure(pts, J, n, autonomous);
    if (!c) continue;
    const auto [closure, N] = *c;
    const bool settled = closure <= options.tolerance && !shorter_orbit_converging(pts, n, autonomous);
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
      mark_degenerate(best, autonomous);
      return best;
    }
  }
  if (best.maps.empty()) {
    best.reason = "no repeating sequence of switching points within the simulated time";
  } else {
    best.reason = "the switching points have not settled within the simulated time (closest repetition: " +
                  std::to_string(best.maps.size()) + " maps, closure " + number_text(best.closure) + ")";
    best.maps.clear();
    best.points.clear();
  }
  return best;
}

}  // namespace stickslip
