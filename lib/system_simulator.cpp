#include "stickslip/system_simulator.hpp"
#include "stickslip/repeat_closure.hpp"

#include <algorithm>
#include <chrono>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

#include "stickslip/error.hpp"
#include "stickslip/linear_flow.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// An event of a joint domain: g = c·u > 0 inside it, the segment ends where g reaches 0.
// kind 0: a slipping contact's σ w (σ = +1 in domain 1, −1 in 2); kind 1: s − F (the stick ends
// towards 1); kind 2: F + s (towards 2).
struct Event {
  LinearFunctional g;
  int contact = 0;
  int kind = 0;
};

struct DomainEntry {
  LinearDomainFlow flow;
  std::vector<Event> events;
};

LinearFunctional shifted(LinearFunctional f, double sign, double offset, int one) {
  f.c *= sign;
  f.c1 *= sign;
  f.c2 *= sign;
  f.c(one) += offset;  // the constant rides on the state 1, whose derivatives vanish
  return f;
}

// The sign of g where it leaves zero: its value beyond rounding, else its rate, else its curvature.
// `zeros`: how many of them are zero by construction (1: g is the event just located, whose
// recomputed value is rounding; 2: also its rate, a slip leaving a stick at s = b tangentially).
double effective(const LinearFunctional& g, const Eigen::VectorXd& u, int zeros = 0) {
  const double v = g.value(u);
  if (zeros < 1 && std::abs(v) > g.noise(u)) return v;
  const double r = g.rate(u);
  if (zeros < 2 && std::abs(r) > g.rate_noise(u)) return r;
  return g.curvature(u);
}

class Run {
 public:
  Run(const LinearSystem& s, const SystemState& initial, const SimulateOptions& o)
      : s_(s), o_(o), initial_(initial), nc_(static_cast<int>(s.contacts.size())),
        period_(s.forcing.isZero() ? s.omega * run_period(s) : kTwoPi),
        phase_end_(initial.phase + period_ * o.periods),
        dphi_(o.samples_per_period > 0 ? period_ / o.samples_per_period : 0.0) {}

  SystemSimulation go() {
    x_ = initial_.x;
    v_ = initial_.v;
    phase_ = initial_.phase;
    domain_.assign(nc_, 0);
    bool on_boundary = false;
    for (int i = 0; i < nc_; ++i) {
      const double w = v_[s_.contacts[i].dof] - s_.contacts[i].V;
      domain_[i] = w > 0.0 ? 1 : w < 0.0 ? 2 : 0;
      on_boundary = on_boundary || w == 0.0;
    }
    if (!settle()) return finish();
    if (on_boundary) push_point(-1);
    long zero_steps = 0;
    double next_check = initial_.phase + period_ * 20.0;  // for stop_when_settled
    for (long n = 0; phase_ < phase_end_; ++n) {
      if (o_.stop_when_settled && phase_ >= next_check && !r_.points.empty()) {
        next_check = phase_ + period_ * 10.0;
        if (detect_steady_state(r_.points, o_, s_.forcing.isZero()).kind == SteadyKind::periodic) {
          stop(SimulationStop::settled, "the steady state was found");
          break;
        }
      }
      if (watched_stop()) break;
      if (n >= o_.max_switches) {
        stop(SimulationStop::map_limit, "stopped at the limit of " + std::to_string(n) + " segments");
        break;
      }
      const double before = phase_;
      if (!segment()) break;
      zero_steps = phase_ == before ? zero_steps + 1 : 0;
      if (zero_steps > 16) {
        stop(SimulationStop::chattering, "zero-length segments repeat at phase " + number_text(phase_) + " (chattering)");
        break;
      }
    }
    return finish();
  }

 private:
  static int code(const JointDomain& d) {
    int c = 0;
    for (int l : d) c = 3 * c + l;
    return c;
  }

  const DomainEntry& entry(const JointDomain& d) {
    auto& slot = cache_[code(d)];
    if (!slot) {
      slot = std::make_unique<DomainEntry>(DomainEntry{LinearDomainFlow(s_, d), {}});
      const int one = 2 * s_.dofs();
      for (int i = 0; i < nc_; ++i) {
        const LinearDomainFlow& f = slot->flow;
        if (d[i] != 0) {
          slot->events.push_back(Event{shifted(f.relative_velocity(i), d[i] == 1 ? 1.0 : -1.0, 0.0, one), i, 0});
        } else {
          const double si = s_.contacts[i].s;
          slot->events.push_back(Event{shifted(f.stick_force(i, 1), -1.0, si, one), i, 1});
          slot->events.push_back(Event{shifted(f.stick_force(i, 2), 1.0, si, one), i, 2});
        }
      }
    }
    return *slot;
  }

  // The observer, at most every 50 ms (as lib/simulator.cpp).
  bool watched_stop() {
    if (!o_.progress) return false;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_call_).count() < 0.05) return false;
    last_call_ = now;
    const double done = (phase_ - initial_.phase) / (phase_end_ - initial_.phase);
    if (!stop_requested(o_.progress, std::clamp(done, 0.0, 1.0))) return false;
    stop(SimulationStop::observer, "stopped on request after " + number_text((phase_ - initial_.phase) / period_) + " periods");
    return true;
  }

  void stop(SimulationStop s, std::string m) {
    r_.stop = s;
    r_.message = std::move(m);
  }

  // Decides the joint domain at a switching point, contact by contact, until every event function
  // leaves zero into its domain (the one-mass force criteria, Eq. 38). False when that does not
  // settle (a degenerate state no rule decides).
  bool settle() {
    for (int it = 0; it < 4 * nc_ + 4; ++it) {
      const DomainEntry& e = entry(domain_);
      e.flow.augment(x_, v_, phase_, u_);
      v_ = e.flow.v(u_);
      const Event* wrong = nullptr;
      for (const Event& ev : e.events)
        if (effective(ev.g, u_, known_zeros(ev)) < 0.0) {
          wrong = &ev;
          break;
        }
      if (!wrong) return true;
      const int i = wrong->contact;
      if (wrong->kind != 0) {
        domain_[i] = wrong->kind;  // the stick ends towards the side whose limit the force reached
        continue;
      }
      // A slipping contact arrives at w = 0: stick, unless the force to hold it is beyond the
      // other side's limit (then it crosses).
      const int from = domain_[i];
      domain_[i] = 0;
      v_[s_.contacts[i].dof] = s_.contacts[i].V;
      const DomainEntry& held = entry(domain_);
      held.flow.augment(x_, v_, phase_, u_);
      const double F1 = held.flow.stick_force(i, 1).value(u_), F2 = held.flow.stick_force(i, 2).value(u_);
      const double si = s_.contacts[i].s;
      if (from == 1 && F2 < -si) domain_[i] = 2;
      if (from == 2 && F1 > si) domain_[i] = 1;
    }
    stop(SimulationStop::undecided_tangency, "the joint domain at phase " + number_text(phase_) + " could not be decided");
    return false;
  }

  // The event that ended the last segment (while its contact keeps the domain it had) is zero
  // there; a slip that a stick's end starts has w = 0 and, where s = b, w' = 0 too (the force
  // that reached ±s is then the slip's acceleration): effective() above.
  int known_zeros(const Event& ev) const {
    if (ev.contact != trigger_contact_) return 0;
    if (ev.kind == trigger_kind_ && domain_[ev.contact] == trigger_letter_) return 1;
    const Contact& c = s_.contacts[ev.contact];
    if (ev.kind == 0 && trigger_kind_ != 0 && domain_[ev.contact] == trigger_kind_ && c.s == c.b) return 2;
    return 0;
  }
  bool is_trigger(const Event& ev) const { return known_zeros(ev) > 0; }

  void push_point(int contact) {
    r_.points.push_back(SystemSwitchingPoint{domain_, contact, x_, v_, phase_, 0.0});
  }

  // The first root of g in (ta, tb], g(ta) > 0 (or `departing`: g(ta) = 0, leaving into g > 0), on
  // the closed form from ua; the time returned is the bracket's end with g ≤ 0.
  std::optional<double> root(const LinearDomainFlow& f, const Event& e, double ta, double tb, const Eigen::VectorXd& ua,
                             const Eigen::VectorXd& ub, bool departing) {
    // g on the step by its Taylor series at ta (exact to rounding within the step: its terms
    // fall like (‖S‖ h)^k / k!, h an eighth of the fastest time scale), else the exponential.
    const bool series = taylor(f, ua, tb - ta, e.g);
    auto G = [&](double t) {
      if (series) {
        const double tau = t - ta;
        double g = 0.0;
        for (std::size_t k = coef_.size(); k-- > 0;) g = g * tau + coef_[k];
        return g;
      }
      f.advance(ua, t - ta, tmp_);
      return e.g.value(tmp_);
    };
    double lo = ta, hi = tb, glo = e.g.value(ua), ghi = e.g.value(ub);
    const int bits = std::numeric_limits<double>::digits / 2;
    if (departing) {
      if (ghi >= -e.g.noise(ub)) return std::nullopt;  // not back beyond rounding (a tangent start)
      // Left zero upwards and came back: the root follows the maximum.
      const auto m = boost::math::tools::brent_find_minima([&](double t) { return -G(t); }, ta, tb, bits);
      // Never rose above zero: the domain cannot hold, unless g is still within rounding (a step
      // too short for a tangent departure to show).
      if (-m.second <= 0.0) return ghi < -e.g.noise(ub) ? std::optional<double>(ta) : std::nullopt;
      lo = m.first;
      glo = -m.second;
    } else if (ghi > 0.0) {
      // No sign change: a root only around an interior minimum (a near-grazing return).
      if (!(e.g.rate(ua) < 0.0 && e.g.rate(ub) > 0.0)) return std::nullopt;
      const auto m = boost::math::tools::brent_find_minima(G, ta, tb, bits);
      if (m.second > 0.0) return std::nullopt;
      hi = m.first;
      ghi = m.second;
    }
    if (ghi == 0.0) return hi;
    if (glo <= 0.0) return lo;  // already at zero where the step starts (within rounding of the last)
    std::uintmax_t iters = 200;
    const auto br = boost::math::tools::toms748_solve(G, lo, hi, glo, ghi, boost::math::tools::eps_tolerance<double>(), iters);
    return br.second;
  }

  // The coefficients coef_ of g(ta + τ) = Σ coef_k τ^k from the Krylov terms S^k u(ta) / k! of
  // the current step (built once a step); false when they do not fall below rounding by k = 40.
  bool taylor(const LinearDomainFlow& f, const Eigen::VectorXd& ua, double h, const LinearFunctional& g) {
    if (series_step_ != step_) {
      series_step_ = step_;
      series_terms_ = 0;
      if (krylov_.empty()) krylov_.resize(41);
      krylov_[0] = ua;
      double scale = ua.cwiseAbs().maxCoeff(), hk = 1.0;
      for (int k = 1; k <= 40; ++k) {
        krylov_[k].noalias() = f.generator() * krylov_[k - 1];
        krylov_[k] /= k;
        hk *= h;
        const double size = krylov_[k].cwiseAbs().maxCoeff() * hk;
        scale = std::max(scale, size);
        if (size <= 1e-18 * scale && k >= 4) {
          series_terms_ = k + 1;
          break;
        }
      }
    }
    if (series_terms_ == 0) return false;
    coef_.resize(series_terms_);
    for (int k = 0; k < series_terms_; ++k) coef_[k] = g.c.dot(krylov_[k]);
    return true;
  }

  // One segment in domain_ from (x_, v_, phase_); false when the run ends in it.
  bool segment() {
    const DomainEntry& e = entry(domain_);
    const LinearDomainFlow& f = e.flow;
    f.augment(x_, v_, phase_, u0_);
    std::vector<char>& departing = departing_;  // kept: no allocation per segment
    departing.resize(e.events.size());
    for (std::size_t j = 0; j < e.events.size(); ++j)
      departing[j] = is_trigger(e.events[j]) || e.events[j].g.value(u0_) <= e.events[j].g.noise(u0_);
    trigger_contact_ = -1;
    const double horizon = (phase_end_ - phase_) / s_.omega, h = f.step_length();
    ua_ = u0_;
    double ta = 0.0;
    std::optional<double> te;
    int who = -1;
    for (long k = 1; ta < horizon; ++k) {
      // Step ends at k h (not a sum of h's); a whole step by the precomputed e^{S h}, whose time
      // differs from tb - ta by rounding only.
      const double tb = std::min(static_cast<double>(k) * h, horizon);
      if (tb < horizon) f.step(ua_, ub_);
      else f.advance(ua_, tb - ta, ub_);
      if (!ub_.allFinite()) {
        stop(SimulationStop::overflow, "the state overflowed double precision near phase " + number_text(phase_ + s_.omega * tb));
        return false;
      }
      ++step_;
      for (std::size_t j = 0; j < e.events.size(); ++j) {
        const auto t = root(f, e.events[j], ta, tb, ua_, ub_, ta == 0.0 && departing[j]);
        if (t && (!te || *t < *te)) te = t, who = static_cast<int>(j);
      }
      if (te) break;
      ua_ = ub_;
      ta = tb;
    }
    const double t_end = te ? *te : horizon;
    sample(f, t_end, !te);
    if (te) f.advance(ua_, *te - ta, ub_);  // the event's state from its step's start
    const double phase1 = phase_ + s_.omega * t_end;
    if (!r_.points.empty()) r_.points.back().duration = phase1 - r_.points.back().phase;
    x_ = f.x(ub_);
    v_ = f.v(ub_);
    phase_ = te ? phase1 : phase_end_;
    if (!te) {
      stuck_at_end_ = std::all_of(domain_.begin(), domain_.end(), [](int l) { return l == 0; }) &&
                      t_end * s_.omega >= period_ && t_end * s_.omega > 0.25 * period_ * o_.periods;
      return false;
    }
    const Event& ev = e.events[who];
    if (ev.kind == 0) v_[s_.contacts[ev.contact].dof] = s_.contacts[ev.contact].V;  // w = 0 exactly
    trigger_contact_ = ev.contact;
    trigger_kind_ = ev.kind;
    trigger_letter_ = domain_[ev.contact];
    if (!settle()) return false;
    push_point(ev.contact);
    return true;
  }

  // Dense output on the global grid φ = k Δφ, from the segment's start to t1 (its end included).
  void sample(const LinearDomainFlow& f, double t1, bool last) {
    if (dphi_ == 0.0) return;
    auto push = [&](double t) {
      f.advance(u0_, t, tmp_);
      r_.samples.push_back(SystemSample{(phase_ + s_.omega * t) / s_.omega, f.x(tmp_), f.v(tmp_), domain_});
    };
    push(0.0);
    const double phase1 = phase_ + s_.omega * t1;
    for (double k = std::floor(phase_ / dphi_) + 1.0; k * dphi_ < phase1; k += 1.0) push((k * dphi_ - phase_) / s_.omega);
    if (last) push(t1);
  }

  SystemSimulation finish() {
    r_.final_state = SystemState{x_, v_, phase_};
    r_.final_domain = domain_;
    r_.simulated_periods = (std::min(phase_end_, std::max(phase_, initial_.phase)) - initial_.phase) / period_;
    if (r_.message.empty()) r_.message = "reached the end of the simulated time";
    classify();
    return std::move(r_);
  }

  void classify() {
    SystemSteadyState& st = r_.steady;
    if (stuck_at_end_) {
      r_.stop = SimulationStop::stuck;
      r_.message = "every contact sticks until the end";
      st.kind = SteadyKind::stuck;
      st.reason = "every contact sticks to its belt from phase " + number_text(r_.points.empty() ? initial_.phase : r_.points.back().phase) + " on";
      return;
    }
    if (r_.stop == SimulationStop::settled) {
      st = detect_steady_state(r_.points, o_, s_.forcing.isZero());
      return;
    }
    if (r_.stop != SimulationStop::end_of_time && r_.stop != SimulationStop::map_limit && r_.stop != SimulationStop::observer) {
      st.kind = SteadyKind::unsettled;
      st.reason = "the simulation stopped early: " + r_.message;
      return;
    }
    const double end = initial_.phase + period_ * r_.simulated_periods;
    const double last = r_.points.empty() ? initial_.phase : r_.points.back().phase;
    const double quiet = end - last, needed = std::max(0.25 * (end - initial_.phase), period_ * o_.min_quiet_periods);
    const bool slipping = std::none_of(domain_.begin(), domain_.end(), [](int l) { return l == 0; });
    if (slipping && quiet >= needed) {
      st.kind = SteadyKind::no_contact;
      st.reason = "no contact has reached w = 0 for the last " + number_text(quiet / period_) + " periods";
      return;
    }
    st = detect_steady_state(r_.points, o_, s_.forcing.isZero());
  }

  const LinearSystem& s_;
  const SimulateOptions& o_;
  const SystemState initial_;
  const int nc_;
  const double period_;  // one run period, as a phase length
  const double phase_end_;
  const double dphi_;
  std::map<int, std::unique_ptr<DomainEntry>> cache_;
  SystemSimulation r_;
  Eigen::VectorXd x_, v_, u_, u0_, ua_, ub_, tmp_;
  std::vector<char> departing_;  // per event of the segment: it starts at zero
  std::vector<Eigen::VectorXd> krylov_;  // S^k u(ta) / k! of the current step
  std::vector<double> coef_;
  long step_ = 0, series_step_ = -1;
  int series_terms_ = 0;
  double phase_ = 0.0;
  JointDomain domain_;
  bool stuck_at_end_ = false;
  int trigger_contact_ = -1, trigger_kind_ = 0, trigger_letter_ = 0;
  std::chrono::steady_clock::time_point last_call_{};  // the first check calls the observer
};

// Two points start the same joint domain; the largest relative change of x and v between them.
bool same_domain(const SystemSwitchingPoint& a, const SystemSwitchingPoint& b) { return a.domain == b.domain; }
double state_change(const SystemSwitchingPoint& a, const SystemSwitchingPoint& b) {
  const double dx = ((b.x - a.x).array().abs() / (1.0 + b.x.array().abs())).maxCoeff();
  const double dv = ((b.v - a.v).array().abs() / (1.0 + b.v.array().abs())).maxCoeff();
  return std::max(dx, dv);
}

std::optional<std::pair<double, long>> repeat_closure(const std::vector<SystemSwitchingPoint>& pts, long end, long n,
                                                      bool autonomous) {
  return repeats::closure(pts, end, n, autonomous, same_domain, state_change);
}

bool shorter_orbit_converging(const std::vector<SystemSwitchingPoint>& pts, long n, bool autonomous) {
  return repeats::shorter_orbit_converging(pts, n, autonomous, same_domain, state_change);
}

}  // namespace

double run_period(const LinearSystem& s) {
  if (!s.forcing.isZero()) return kTwoPi / s.omega;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (s.stiffness[0] + s.stiffness[0].transpose()), s.mass,
                                                                Eigen::EigenvaluesOnly);
  const double lmin = es.eigenvalues().minCoeff();
  return lmin > 0.0 ? kTwoPi / std::sqrt(lmin) : kTwoPi / s.omega;
}

SystemSimulation simulate(const LinearSystem& s, const SystemState& initial, const SimulateOptions& options) {
  s.validate();
  std::string why;
  if (!options.is_valid(&why)) throw InputError("simulate: " + why);
  const int n = s.dofs();
  if (initial.x.size() != n || initial.v.size() != n)
    throw InputError("simulate: the initial state has " + std::to_string(initial.x.size()) + " displacements and " +
                     std::to_string(initial.v.size()) + " velocities, must have " + std::to_string(n) + " of each");
  if (!initial.x.allFinite() || !initial.v.allFinite() || !std::isfinite(initial.phase))
    throw InputError("simulate: the initial state must be finite");
  // The walk's steps: eight per unit of the fastest time scale of the all-slipping domain (holding
  // a DOF does not raise a symmetric system's fastest frequency), bounded as for one mass.
  const LinearDomainFlow slipping(s, JointDomain(s.contacts.size(), 1));
  const double steps = options.periods * run_period(s) / slipping.step_length();
  if (!(steps <= kMaxSimulationSteps))
    throw InputError("simulate: " + number_text(options.periods) + " periods span " + number_text(steps, 3) +
                     " steps of an eighth of the fastest time scale; at most " + number_text(kMaxSimulationSteps, 3) +
                     " are allowed (fewer periods, or a larger omega)");
  return Run(s, initial, options).go();
}

SystemSteadyState detect_steady_state(const std::vector<SystemSwitchingPoint>& pts, const SimulateOptions& options,
                                      bool autonomous) {
  SystemSteadyState best;
  best.closure = INFINITY;
  const long J = static_cast<long>(pts.size());
  for (long n = 1; n <= options.max_word && 3 * n <= J; ++n) {
    const auto c = repeat_closure(pts, J, n, autonomous);
    if (!c) continue;
    const bool settled = c->first <= options.tolerance && !shorter_orbit_converging(pts, n, autonomous);
    if (c->first < best.closure || settled) {
      best.closure = c->first;
      best.periods = static_cast<int>(c->second);
      best.points.assign(pts.end() - n, pts.end());
      best.maps.clear();
      for (const SystemSwitchingPoint& q : best.points) best.maps.push_back(q.domain);
    }
    if (settled) {
      best.kind = SteadyKind::periodic;
      for (long k = 0; k < n; ++k) best.points[k].duration = pts[J - 2 * n + k].duration;
      return best;
    }
  }
  best.reason = best.maps.empty() ? "no repeating sequence of switching points within the simulated time"
                                  : "the switching points have not settled within the simulated time (closest repetition: " +
                                        std::to_string(best.maps.size()) + " segments, closure " + number_text(best.closure) + ")";
  best.maps.clear();
  best.points.clear();
  return best;
}

}  // namespace stickslip
