#include "stickslip/atlas.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/switching.hpp"

namespace stickslip {

bool AtlasOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "atlas: " + m;
    return false;
  };
  if (max_word < 1 || max_word > 512) return fail("the maximum word length must be in [1, 512]");
  if (!(simulate_periods > 0 && simulate_periods <= 1e5)) return fail("simulate periods must be in (0, 1e5]");
  if (max_branches < 1 || max_branches > 100000) return fail("max branches must be in [1, 100000]");
  if (gap_rounds < 0 || gap_rounds > 100) return fail("gap rounds must be in [0, 100]");
  if (!(resolution >= 1e-6 && resolution <= 1.0)) return fail("the resolution must be in [1e-6, 1]");
  if (longer_tries < 0 || longer_tries > 4) return fail("longer tries must be in [0, 4]");
  if (!(max_simulation_steps >= 1e3 && max_simulation_steps <= 1e13))
    return fail("the budget of simulation steps must be in [1e3, 1e13]");
  return continuation.is_valid(why);
}

std::string unresolved_kind_name(UnresolvedKind k) {
  switch (k) {
    case UnresolvedKind::long_words: return "long words";
    case UnresolvedKind::unsettled: return "unsettled";
    case UnresolvedKind::stuck: return "stuck";
    case UnresolvedKind::unfollowed: return "unfollowed";
    case UnresolvedKind::unsampled: return "unsampled";
  }
  return "?";
}

namespace {

// A stretch next to a sample without contact, wider than this share of the range, is still explored.
constexpr double kWideNoContact = 1.0 / 16.0;

// Something to continue: a structure's orbit at a parameter value, and, for an orbit born at an
// event, the direction (scaled tangent hint) to step off in.
struct Task {
  Structure s;
  Eigen::VectorXd u;
  double value;
  std::optional<Eigen::VectorXd> hint;
  std::string origin;
};

// What a simulation at v settled on: the structure, or why it did not.
struct Sample {
  double v;
  SteadyKind kind;
  std::string what;
};

class Mapper {
 public:
  Mapper(const Parameters& p, double from, double to, const AtlasOptions& o) : p_(p), from_(from), to_(to), o_(o) {
    co_ = o.continuation;
    co_.param = o.param;
    co_.lower_bound = from;
    co_.upper_bound = to;
    if (o.progress) co_.progress = relay();
  }

  Atlas run(const std::optional<Structure>& start) {
    const auto t0 = std::chrono::steady_clock::now();
    atlas_.param = o_.param;
    atlas_.from = from_;
    atlas_.to = to_;
    atlas_.params = p_;
    atlas_.resolution = o_.resolution;
    if (start) seed_by_solving(*start, from_ + 1e-3 * (to_ - from_));
    const double eps = 1e-6 * (to_ - from_);
    simulate_at(from_ + eps, "the lower end");
    simulate_at(to_ - eps, "the upper end");
    drain();
    for (int round = 0; round < o_.gap_rounds && !stopped_; ++round) {
      const auto gaps = uncovered();
      if (gaps.empty()) break;
      // Several seeds across each gap (log-spaced for positive values): a gap may hold more than
      // one structure, or simulations that do not settle.
      for (const auto& [a, b] : gaps)
        for (double f : {0.5, 0.2, 0.8}) {
          const double v = (a > 0.0) ? a * std::pow(b / a, f) : a + f * (b - a);
          if (!covered_any(v) && !stopped_) simulate_at(v, "a gap");
        }
      if (queue_.empty()) break;
      drain();
    }
    refine();
    finish();
    if (stopped_) atlas_.end = AtlasEnd::stopped;
    atlas_.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return atlas_;
  }

 private:
  Parameters at(double v) const {
    Parameters q = p_;
    q.set(o_.param, v);
    return q;
  }

  // The share of the run done: of the range covered by branches or sampled to the resolution, or
  // of the simulation budget spent, whichever is more.
  double done() const {
    double d = atlas_.simulation_steps / o_.max_simulation_steps;
    double range = 0.0;
    for (const auto& [a, b] : merged()) range += share(std::max(a, from_), std::min(b, to_));
    for (const auto& [a, b] : open_pieces())
      if (share(a.v, b.v) <= needed_resolution(a, b)) range += share(a.v, b.v);
    return std::clamp(std::max(d, range), 0.0, 1.0);
  }

  void news(const std::string& line) {
    if (!stopped_ && stop_requested(o_.progress, done(), line)) stopped_ = true;
  }

  // The observer handed to the simulations and continuations: the atlas's own, with its share
  // done and what it is doing, at most every 50 ms (the share takes a look at every sample).
  ProgressObserver relay() {
    return [this](const Progress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (stopped_ || now - last_relay_ < std::chrono::milliseconds(50)) return stopped_ ? Control::stop : Control::go;
      last_relay_ = now;
      if (stop_requested(o_.progress, done(), p.news.empty() ? std::string_view(activity_) : p.news)) stopped_ = true;
      return stopped_ ? Control::stop : Control::go;
    };
  }

  // Whether a simulation of `periods` at v fits the budget (the first two, at the range's ends,
  // always do: map_range refuses a range where they would not).
  bool budget_left(double periods, double v) const {
    return atlas_.simulations < 2 || atlas_.simulation_steps + periods * steps_per_period(at(v)) <= o_.max_simulation_steps;
  }

  // A simulation from `start` at q, repeated longer while it keeps touching y = V unsettled.
  SimulationResult run_simulation(const Parameters& q, const State& start, double periods) {
    SimulateOptions so;
    so.stop_when_settled = true;
    if (o_.progress) so.progress = relay();
    SimulationResult r;
    for (int attempt = 0; attempt <= o_.longer_tries; ++attempt, periods *= 4.0) {
      if (attempt > 0 && !budget_left(periods, q.get(o_.param))) break;
      so.periods = periods;
      ++atlas_.simulations;
      r = simulate(q, start, so);
      atlas_.simulated_periods += r.simulated_periods;
      atlas_.simulation_steps += r.simulated_periods * steps_per_period(q);
      const bool longer_may_settle = r.steady.kind == SteadyKind::unsettled && r.stop == SimulationStop::end_of_time;
      if (!longer_may_settle || stopped_) break;
    }
    return r;
  }

  // A simulation from rest at v seeds the structure it settles on.
  void simulate_at(double v, const std::string& why) {
    const Parameters q = at(v);
    if (!q.is_valid(nullptr) || stopped_) return;
    if (!budget_left(o_.simulate_periods, v)) {
      budget_spent_ = true;
      return;
    }
    activity_ = "simulating at " + std::string(param_name(o_.param)) + " = " + number_text(v, 6) + " (" + why + ")";
    const SimulationResult r = run_simulation(q, State{0.0, q.V, 0.0}, o_.simulate_periods);
    handle_simulation(r, v, "simulation at " + std::string(param_name(o_.param)) + " = " + number_text(v) + " (" + why + ")");
  }

  void handle_simulation(const SimulationResult& r, double v, const std::string& origin) {
    if (r.stop == SimulationStop::observer && r.steady.kind != SteadyKind::periodic) return;  // not seen to the end
    samples_.push_back(Sample{v, r.steady.kind, r.steady.kind == SteadyKind::periodic
                                                   ? Structure::from_maps(r.steady.maps, r.steady.periods).str()
                                                   : r.steady.reason});
    if (r.steady.kind == SteadyKind::no_contact) {
      mark_no_contact(v);
      return;
    }
    if (r.steady.kind != SteadyKind::periodic) {
      atlas_.notes.push_back(origin + ": " + r.steady.reason);
      return;
    }
    const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
    queue_.push_back(Task{s, unknowns_of(r.steady, 0, p_.A0 == 0.0), v, std::nullopt, origin});
  }

  void seed_by_solving(const Structure& s, double v) {
    SolveOptions so;
    if (o_.progress) so.progress = relay();
    const Orbit o = solve(s, at(v), so);
    if (o.ok()) queue_.push_back(Task{s, o.unknowns, v, std::nullopt, "the given structure solved at " + number_text(v)});
    else atlas_.notes.push_back("the given structure " + s.str() + " at " + number_text(v) + ": " + o.reason);
  }

  void mark_no_contact(double v) {
    // The no-contact interval grows from v to the nearest branches on either side (filled in finish()).
    no_contact_points_.push_back(v);
  }

  bool covered_any(double v) const {
    for (const AtlasBranch& b : atlas_.branches)
      if (v > b.branch.low() - 1e-9 && v < b.branch.high() + 1e-9) return true;
    return false;
  }

  bool covered(const Structure& s, double v) const {
    for (const AtlasBranch& b : atlas_.branches)
      if (b.branch.structure == s && v > b.branch.low() - 1e-9 && v < b.branch.high() + 1e-9) return true;
    return false;
  }

  void drain() {
    while (!queue_.empty() && !stopped_) {
      if (static_cast<int>(atlas_.branches.size()) >= o_.max_branches) {
        atlas_.end = AtlasEnd::branch_limit;
        atlas_.notes.push_back("stopped at the limit of " + std::to_string(o_.max_branches) + " branches; " +
                               std::to_string(queue_.size()) + " structures were left to follow");
        queue_.clear();
        return;
      }
      Task t = std::move(queue_.front());
      queue_.pop_front();
      process(std::move(t));
    }
  }

  // An orbit that is a shorter structure's traversed k times is that structure's: one orbit, one
  // branch. The structure, the unknowns (the first block) and a direction hint are reduced alike.
  static void reduce(Structure& s, Eigen::VectorXd& u, std::optional<Eigen::VectorXd>& hint, std::string& origin,
                     const Parameters& q) {
    if (structure_powers(s).empty()) return;
    const auto r = reduced_orbit(EquationSystem(s, q), u);
    if (!r) return;
    if (hint) {
      const Eigen::Index m = r->unknowns.size(), n = u.size();
      Eigen::VectorXd h(m + 1);
      h.head(2 * (m / 2)) = hint->head(2 * (m / 2));
      if (m % 2) h[m - 1] = (*hint)[n - 1] / static_cast<double>(r->repeats);
      h[m] = (*hint)[n];
      hint = h.normalized();
    }
    origin += " (" + s.describe() + " is the orbit of " + r->structure.describe() + " traversed " + std::to_string(r->repeats) + " times)";
    s = r->structure;
    u = r->unknowns;
  }

  // A branch continued from the probe's end (an event, on a boundary of the criteria) runs back
  // from it, one direction ending there at once. It started past an event of a junction, whose
  // function cannot change sign from there, and runs through orbits that are not admissible
  // (issue 26, item 5), where the end fails a junction's force criterion (a crossing, or a
  // stick's start) clearly (margin below -1e-9), or fails one at rounding and another condition
  // clearly while the branch runs on both ways from it.
  bool starts_outside(const Branch& br) const {
    const BranchPoint& q = br.points[br.start];
    const Admissibility adm = check_admissibility(EquationSystem(br.structure, at(q.value)), q.unknowns, AdmissibilityText::none);
    bool junction = false, clear_junction = false;
    for (const AdmissibilityCheck& c : adm.checks)
      if (!c.ok && (c.kind == Condition::crossing || c.kind == Condition::stick_start)) {
        junction = true;
        clear_junction = clear_junction || c.margin < -1e-9;
      }
    if (clear_junction) return true;
    if (!junction || adm.tightest()->margin >= -1e-9) return false;
    for (const BranchEnd& e : br.ends)
      if (std::abs(e.event.value - q.value) <= 1e3 * co_.tolerance * (1.0 + std::abs(q.value))) return false;
    return true;
  }

  void process(Task t) {
    reduce(t.s, t.u, t.hint, t.origin, at(t.value));
    if (t.s.size() > o_.max_word) {
      too_long_.push_back({t.s, t.value, t.origin});
      return;
    }
    if (!t.hint && covered(t.s, t.value)) return;
    activity_ = "following " + t.s.str() + " from " + number_text(t.value, 6);
    EquationSystem sys(t.s, at(t.value));
    Eigen::VectorXd u = t.u;
    SolveOptions so;
    const SolverSummary sum = converge(sys, u, so);
    if (!sum.converged()) {
      atlas_.notes.push_back(t.origin + ": " + t.s.str() + " does not converge there (" + sum.brief_report() + ")");
      return;
    }
    Branch br;
    if (t.hint) {
      // Step off the event along the new segment, then continue from a point inside.
      ContinuationOptions first = co_;
      first.direction = Direction::up;
      first.max_steps = 3;
      const Branch probe = continue_from(sys, u, first, &*t.hint);
      if (!probe.ok() || probe.points.size() < 2 || std::abs(probe.high() - probe.low()) <= 10.0 * co_.tolerance) {
        fallback_beyond(t);
        return;
      }
      // From the probe's last point (its end, where it met the next event).
      const BranchPoint* in = &probe.points.back();
      // The orbit born at the event may join a shorter structure's traversed k times.
      Eigen::VectorXd ui = in->unknowns;
      std::optional<Eigen::VectorXd> no_hint;
      reduce(t.s, ui, no_hint, t.origin, at(in->value));
      if (covered(t.s, in->value)) return;
      br = continue_from(EquationSystem(t.s, at(in->value)), ui, co_);
    } else {
      if (!check_admissibility(sys, u, AdmissibilityText::none).ok) {
        atlas_.notes.push_back(t.origin + ": the orbit of " + t.s.str() + " is not admissible");
        return;
      }
      br = continue_from(sys, u, co_);
    }
    if (!br.ok() || br.points.size() < 2) {
      atlas_.notes.push_back(t.origin + ": " + t.s.str() + " gives no branch (" + br.reason + ")");
      return;
    }
    if (t.hint && starts_outside(br)) {
      fallback_beyond(t);
      return;
    }
    // A branch found again from another seed is dropped.
    for (const AtlasBranch& b : atlas_.branches)
      if (b.branch.structure == br.structure && std::abs(b.branch.low() - br.low()) <= 1e-7 * (1 + std::abs(br.low())) &&
          std::abs(b.branch.high() - br.high()) <= 1e-7 * (1 + std::abs(br.high())))
        return;
    atlas_.branches.push_back(AtlasBranch{br, t.origin});
    news(br.structure.str() + " on [" + number_text(br.low(), 7) + ", " + number_text(br.high(), 7) + "]");
    follow(br);
  }

  // From each end of a branch to what lies beyond it.
  void follow(const Branch& br) {
    for (const BranchEnd& end : br.ends) {
      const Event& e = end.event;
      if (e.kind == EventKind::range_end) continue;
      EquationSystem sys(br.structure, at(e.value));
      const auto beyond = orbit_beyond(sys, e);
      const std::string origin = "beyond " + std::string(event_kind_name(e.kind)) + " of " + br.structure.str() + " at " +
                                 number_text(e.value, 12);
      if (!beyond) {
        simulate_beyond(br, e, origin);
        continue;
      }
      // Step along the new segment's growth, and away from the branch in the parameter.
      const auto& [s2, u2] = *beyond;
      const Eigen::VectorXd hint = growth_hint(s2, u2, side_of(br, e));
      queue_.push_back(Task{s2, u2, e.value, hint, origin});
    }
    if (o_.follow_period_doubling)
      for (const Event& e : br.events)
        if (e.kind == EventKind::period_doubling && e.next) simulate_beyond(br, e, "beyond the period doubling of " + br.structure.str() + " at " + number_text(e.value, 12));
  }

  // +1 when the branch lies below the event (so beyond is above), -1 otherwise.
  static double side_of(const Branch& br, const Event& e) {
    const double mid = 0.5 * (br.low() + br.high());
    return e.value >= mid ? 1.0 : -1.0;
  }

  void fallback_beyond(const Task& t) {
    atlas_.notes.push_back(t.origin + ": " + t.s.str() + " does not continue from the event; simulating beyond");
    const double away = (*t.hint)[t.hint->size() - 1] >= 0.0 ? 1.0 : -1.0;
    simulate_from(t.s, t.u, t.value + away * 1e-6 * std::max(1.0, std::abs(t.value)), t.origin + ", simulated");
  }

  void simulate_beyond(const Branch& br, const Event& e, const std::string& origin) {
    const double away = e.kind == EventKind::period_doubling ? 0.0 : side_of(br, e);
    double v = e.value;
    if (away != 0.0) v += away * 1e-6 * std::max(1.0, std::abs(e.value));
    else if (e.next && e.next->size() > o_.max_word) {
      return too_deep(br, e, origin);
    } else {
      // Beyond a period doubling: on the side where the branch is unstable, halfway to the next
      // branch point there, far enough that the slow approach to the doubled orbit settles.
      const BranchPoint* below = nullptr;
      const BranchPoint* above = nullptr;
      for (const BranchPoint& q : br.points) {
        if (q.value < e.value - 1e-9 && (!below || q.value > below->value)) below = &q;
        if (q.value > e.value + 1e-9 && (!above || q.value < above->value)) above = &q;
      }
      const BranchPoint* side = below && !below->stability.stable ? below : above && !above->stability.stable ? above : nullptr;
      const std::string p(param_name(o_.param));
      if (!side) return searched(br, e, CascadeEnd::not_found, "no unstable point of the branch next to the doubling to simulate at");
      // Near the doubling the doubled orbit attracts slowly: further out until it settles.
      std::string tried;
      for (double f : {0.5, 1.0, 2.0}) {
        const double w = e.value + f * (side->value - e.value);
        if (w < from_ || w > to_)
          return searched(br, e, CascadeEnd::window, "the simulation for the doubled orbit at " + p + " = " + number_text(w, 8) + " would lie beyond the range" +
                                                         (tried.empty() ? "" : " (at " + tried + " it did not settle)"));
        const int before = atlas_.simulations;
        if (simulate_from(br.structure, e.unknowns, w, origin, 8.0))
          return searched(br, e, CascadeEnd::not_found, "the simulation at " + p + " = " + number_text(w, 8) + " settled on " + samples_.back().what);
        if (atlas_.simulations == before && budget_spent_)
          return searched(br, e, CascadeEnd::step_limit, "the atlas's budget of " + number_text(o_.max_simulation_steps, 3) + " simulation steps was spent");
        tried += (tried.empty() ? "" : ", ") + number_text(w, 8);
      }
      return searched(br, e, CascadeEnd::not_found, "the simulations at " + p + " = " + tried + " did not settle");
    }
    if (v < from_ || v > to_) return;
    simulate_from(br.structure, e.unknowns, v, origin);
  }

  // The doubled orbit is longer than the atlas follows: whatever a simulation found of it, process()
  // would set it aside, so none is run (in a cascade these were nearly all the atlas's simulated
  // periods: docs/numerics.md). The word joins the long words; the cascade ends at the depth limit.
  void too_deep(const Branch& br, const Event& e, const std::string& origin) {
    too_long_.push_back({*e.next, e.value, origin + ", not sought"});
    searched(br, e, CascadeEnd::depth_limit, "the doubled orbit " + e.next->describe() + " has " + std::to_string(e.next->size()) +
                                                 " maps, more than the longest followed (max word = " + std::to_string(o_.max_word) +
                                                 "): not simulated");
  }

  // What the search beyond a doubling found (the cascade's reason where its doubled branch is missing).
  void searched(const Branch& br, const Event& e, CascadeEnd end, const std::string& what) {
    searches_.push_back(DoublingSearch{br.structure, e.value, end, what});
  }

  // A simulation started on an orbit (its first switching point), so that it settles on what
  // lies next to it rather than on some other attractor.
  // Returns whether the simulation settled.
  bool simulate_from(const Structure& s, const Eigen::VectorXd& u, double v, const std::string& origin,
                     double longer = 1.0) {
    const Parameters q = at(v);
    if (!q.is_valid(nullptr)) return false;
    std::size_t k = 0;
    for (std::size_t j = 0; j < s.size(); ++j)
      if (s.map(j) == 0) {
        k = j;
        break;
      }
    if (stopped_) return false;
    if (!budget_left(longer * o_.simulate_periods, v)) {
      budget_spent_ = true;
      return false;
    }
    activity_ = "simulating at " + std::string(param_name(o_.param)) + " = " + number_text(v, 6) + " (" + origin.substr(0, 40) + ")";
    const SimulationResult r = run_simulation(q, State{u[2 * k], q.V, u[2 * k + 1]}, longer * o_.simulate_periods);
    handle_simulation(r, v, origin);
    return r.steady.kind == SteadyKind::periodic;
  }

  std::vector<std::pair<double, double>> merged() const {
    std::vector<std::pair<double, double>> iv;
    for (const AtlasBranch& b : atlas_.branches) iv.emplace_back(b.branch.low(), b.branch.high());
    std::sort(iv.begin(), iv.end());
    std::vector<std::pair<double, double>> out;
    for (const auto& x : iv) {
      if (!out.empty() && x.first <= out.back().second + 1e-9 * (1 + std::abs(x.first))) out.back().second = std::max(out.back().second, x.second);
      else out.push_back(x);
    }
    return out;
  }

  // The share of the range that [a, b] spans, on the scale the gap seeds use (log for positive values).
  double share(double a, double b) const {
    if (from_ > 0.0) return std::log(b / a) / std::log(to_ / from_);
    return (b - a) / (to_ - from_);
  }

  // The stretches between branches still to be explored. A sample without contact explains the
  // stretch from it to its neighbours (branch ends or other such samples) only while that stretch is
  // short: two samples at the ends of a wide gap say nothing about what lies between them.
  std::vector<std::pair<double, double>> uncovered() const {
    std::vector<std::pair<double, double>> gaps;
    const double tiny = o_.min_gap * (to_ - from_);
    auto add = [&](double a, double b) {
      if (b - a <= tiny) return;
      std::vector<double> cuts{a};
      for (double v : no_contact_points_)
        if (v > a && v < b) cuts.push_back(v);
      std::sort(cuts.begin() + 1, cuts.end());
      cuts.push_back(b);
      const bool split = cuts.size() > 2;
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double lo = cuts[k], hi = cuts[k + 1];
        if (hi - lo > tiny && (!split || share(lo, hi) > kWideNoContact)) gaps.emplace_back(lo, hi);
      }
    };
    double at_ = from_;
    for (const auto& [a, b] : merged()) {
      if (a > at_) add(at_, a);
      at_ = std::max(at_, b);
    }
    if (to_ > at_) add(at_, to_);
    return gaps;
  }

  void finish() {
    std::sort(atlas_.branches.begin(), atlas_.branches.end(),
              [](const AtlasBranch& a, const AtlasBranch& b) { return a.branch.low() < b.branch.low(); });
    // The terminal events, one per location (both branches meeting at one find it).
    for (const AtlasBranch& b : atlas_.branches)
      for (const BranchEnd& e : b.branch.ends) {
        if (e.event.kind == EventKind::range_end) continue;
        const bool seen = std::any_of(atlas_.events.begin(), atlas_.events.end(), [&](const Event& x) {
          return std::abs(x.value - e.event.value) <= 1e3 * co_.tolerance * (1 + std::abs(x.value));
        });
        if (!seen) atlas_.events.push_back(e.event);
      }
    std::sort(atlas_.events.begin(), atlas_.events.end(), [](const Event& a, const Event& b) { return a.value < b.value; });
    const auto cov = merged();
    classify_gaps();
    if (budget_spent_)
      atlas_.notes.push_back("the budget of " + number_text(o_.max_simulation_steps, 3) + " simulation steps was spent after " +
                             std::to_string(atlas_.simulations) + " simulations: stretches left unsampled are unresolved");
    // Families cut at the maximum word length.
    if (!too_long_.empty()) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& t : too_long_) lo = std::min(lo, t.value), hi = std::max(hi, t.value);
      // The family's members found, for the evidence.
      std::ostringstream ev;
      ev << "words longer than " << o_.max_word << " maps met at";
      for (const auto& t : too_long_) ev << " " << t.s.str() << " (" << t.origin << ")";
      Unresolved u;
      u.low = from_;
      u.high = hi;
      for (const auto& [a, b] : cov)
        if (a <= lo + 1e-9 && b >= lo) u.low = std::max(u.low, a);
      u.what = family_name(too_long_.front().s);
      u.kind = UnresolvedKind::long_words;
      u.evidence = ev.str();
      atlas_.unresolved.push_back(u);
    }
    std::sort(atlas_.unresolved.begin(), atlas_.unresolved.end(), [](const Unresolved& a, const Unresolved& b) { return a.low < b.low; });
    atlas_.cascades = find_cascades(atlas_, o_.max_word, co_.tolerance, searches_);
  }

  // ---- What lies between the branches ----

  // A point bounding a stretch no branch covers: a sample, a branch end or an end of the range.
  struct Mark {
    double v;
    const Sample* sample;  // null for a branch end or an end of the range
  };

  // The stretches no branch covers, cut at every sample: pieces between consecutive marks.
  std::vector<std::pair<Mark, Mark>> open_pieces() const {
    std::vector<Mark> marks{{from_, nullptr}, {to_, nullptr}};
    for (const Sample& s : samples_) marks.push_back({s.v, &s});
    for (const auto& [a, b] : merged()) marks.push_back({a, nullptr}), marks.push_back({b, nullptr});
    std::sort(marks.begin(), marks.end(), [](const Mark& a, const Mark& b) { return a.v < b.v; });
    std::vector<std::pair<Mark, Mark>> out;
    for (std::size_t k = 0; k + 1 < marks.size(); ++k) {
      const Mark &a = marks[k], &b = marks[k + 1];
      if (b.v <= a.v || a.v < from_ || b.v > to_ || covered_any(0.5 * (a.v + b.v))) continue;
      if (!a.sample && !b.sample && b.v - a.v <= o_.min_gap * (to_ - from_)) continue;  // branches meeting
      out.emplace_back(a, b);
    }
    return out;
  }

  // Samples every uncovered piece wider than its resolution at its middle (log-middle for a
  // positive range), following what the samples find, until the pieces are narrow enough, the
  // budget is spent or the run is stopped.
  void refine() {
    while (!stopped_) {
      std::vector<double> at_;
      for (const auto& [a, b] : open_pieces())
        if (share(a.v, b.v) > needed_resolution(a, b) || (!a.sample && !b.sample))  // a gap between branches: at least one look
          at_.push_back(from_ > 0.0 ? std::sqrt(a.v * b.v) : 0.5 * (a.v + b.v));
      const int before = atlas_.simulations;
      for (double v : at_) {
        if (!budget_left(o_.simulate_periods, v)) {
          budget_spent_ = true;
          return;
        }
        if (stopped_) return;
        if (!covered_any(v)) simulate_at(v, "sampling between the branches");
      }
      if (atlas_.simulations == before) return;  // nothing left to look at
      drain();
    }
  }

  // A piece between two samples is sampled to the resolution; one that reaches a branch end (or
  // an end of the range) to a sixteenth of it: next to an event the motion changes fastest (near
  // a grazing, from contact to none).
  double needed_resolution(const Mark& a, const Mark& b) const {
    return a.sample && b.sample ? o_.resolution : o_.resolution / 16.0;
  }

  // Each uncovered piece is NM where it was seen to be (both ends NM samples, or one an NM sample
  // and the other a branch end or an end of the range, no further apart than the resolution), and
  // unresolved otherwise, with what was seen at its ends; neighbouring pieces of one kind merge.
  void classify_gaps() {
    std::vector<std::pair<Mark, Mark>> doubtful;  // the pieces of the unresolved stretch being built
    auto flush = [&] {
      if (!doubtful.empty()) atlas_.unresolved.push_back(unresolved_of(doubtful));
      doubtful.clear();
    };
    for (const auto& [a, b] : open_pieces()) {
      const bool nm_a = a.sample && a.sample->kind == SteadyKind::no_contact;
      const bool nm_b = b.sample && b.sample->kind == SteadyKind::no_contact;
      const bool narrow = share(a.v, b.v) <= needed_resolution(a, b);
      if (narrow && (nm_a || nm_b) && (nm_a || !a.sample) && (nm_b || !b.sample)) {
        flush();
        add_no_contact(a.v, b.v);
        continue;
      }
      if (!doubtful.empty() && doubtful.back().second.v != a.v) flush();
      doubtful.emplace_back(a, b);
    }
    flush();
  }

  void add_no_contact(double a, double b) {
    if (!atlas_.no_contact.empty() && atlas_.no_contact.back().second == a) atlas_.no_contact.back().second = b;
    else atlas_.no_contact.emplace_back(a, b);
  }

  // A stretch of neighbouring pieces that are not NM, with what its samples saw: how many of each
  // kind (the commonest names the stretch), an example of each, and the pieces left unsampled.
  Unresolved unresolved_of(const std::vector<std::pair<Mark, Mark>>& pieces) const {
    Unresolved u;
    u.low = pieces.front().first.v;
    u.high = pieces.back().second.v;
    std::map<UnresolvedKind, std::vector<const Sample*>> seen;
    std::set<const Sample*> counted;
    int wide = 0;
    for (const auto& [a, b] : pieces) {
      for (const Mark* m : {&a, &b})
        if (m->sample && m->sample->kind != SteadyKind::no_contact && counted.insert(m->sample).second)
          seen[kind_of(m->sample->kind)].push_back(m->sample);
      wide += share(a.v, b.v) > needed_resolution(a, b);
    }
    std::size_t most = 0;
    for (const auto& [k, list] : seen)
      if (list.size() > most) most = list.size(), u.kind = k;
    const std::string p(param_name(o_.param));
    std::vector<std::string> parts;
    for (const auto& [k, list] : seen) {
      const Sample& e = *list.front();
      const bool one = list.size() == 1;
      std::string part = std::to_string(list.size()) + (one ? " simulation " : " simulations ");
      switch (k) {
        case UnresolvedKind::unsettled: part += one ? "keeps touching y = V without settling" : "keep touching y = V without settling"; break;
        case UnresolvedKind::stuck: part += one ? "ends with the mass stuck to the belt for good" : "end with the mass stuck to the belt for good"; break;
        case UnresolvedKind::unfollowed:
          part += one ? "settles on a structure whose branch could not be followed" : "settle on structures whose branches could not be followed";
          break;
        default: break;
      }
      parts.push_back(part + " (at " + p + " = " + number_text(e.v) + ": " + e.what + ")");
    }
    if (wide > 0 || seen.empty())
      parts.push_back(std::string(seen.empty() ? "no motion was seen between " + number_text(u.low) + " and " + number_text(u.high)
                                               : std::to_string(wide) + " stretches were not sampled to the resolution") +
                      (budget_spent_ ? " (the budget of " + number_text(o_.max_simulation_steps, 3) + " simulation steps was spent)"
                                     : stopped_ ? " (the atlas was stopped)" : ""));
    for (const std::string& part : parts) u.evidence += (u.evidence.empty() ? "" : "; ") + part;
    u.what = u.kind == UnresolvedKind::unsettled ? "not settled" : u.kind == UnresolvedKind::stuck ? "stuck"
             : u.kind == UnresolvedKind::unfollowed ? "not followed" : "not sampled";
    return u;
  }

  static UnresolvedKind kind_of(SteadyKind k) {
    switch (k) {
      case SteadyKind::unsettled: return UnresolvedKind::unsettled;
      case SteadyKind::stuck: return UnresolvedKind::stuck;
      case SteadyKind::periodic: return UnresolvedKind::unfollowed;
      case SteadyKind::no_contact: break;
    }
    return UnresolvedKind::unsampled;
  }

  // "(20)^k, k >= K" for a power of a block; the word itself otherwise.
  std::string family_name(const Structure& s) const {
    const std::string w = s.canonical().word();
    for (std::size_t p = 1; p <= w.size() / 2; ++p) {
      if (w.size() % p) continue;
      bool power = true;
      for (std::size_t i = p; i < w.size() && power; ++i) power = w[i] == w[i - p];
      if (power) return "(" + w.substr(0, p) + ")^k, k >= " + std::to_string(w.size() / p);
    }
    return s.str() + " and longer";
  }

  struct TooLong {
    Structure s;
    double value;
    std::string origin;
  };


  Parameters p_;
  double from_, to_;
  AtlasOptions o_;
  ContinuationOptions co_;
  Atlas atlas_;
  std::deque<Task> queue_;
  std::vector<double> no_contact_points_;
  std::vector<TooLong> too_long_;
  std::vector<DoublingSearch> searches_;  // beyond each period doubling followed
  std::deque<Sample> samples_;  // a deque: the marks of open_pieces() point into it
  bool stopped_ = false;        // the observer asked to stop
  std::string activity_;        // what the atlas is doing, for the observer's news
  std::chrono::steady_clock::time_point last_relay_{};  // the last call passed on to the observer
  bool budget_spent_ = false;   // the simulated periods ran out while sampling
};

}  // namespace

std::string sliding_or_grazing(const Structure& s, const Event& e) {
  if (e.kind == EventKind::grazing) return "GB";
  if (e.kind == EventKind::stick_vanishing) {
    const std::size_t n = s.size(), k = e.where % n;
    if (n <= 2 || s.map(k + n - 1) == s.map(k + 1)) return "GB";
  }
  return "SB";
}

namespace {

// Where the simulations saw no contact, the NM orbit itself: solved at the stretch's middle (the
// strobe map of its domain's flow seeds it) and continued until it touches y = V.
void add_no_contact_branches(const Parameters& p, const AtlasOptions& o, Atlas& a) {
  for (const auto& [lo, hi] : a.no_contact) {
    bool covered = false;
    for (const NoContactBranch& b : a.no_contact_branches)
      covered = covered || (b.points.front().value <= lo + 1e-8 * std::max(1.0, std::abs(lo)) &&
                            hi <= b.points.back().value + 1e-8 * std::max(1.0, std::abs(hi)));
    if (covered) continue;
    Parameters q = p;
    q.set(o.param, 0.5 * (lo + hi));
    const NoContactOrbit orbit = solve_no_contact(q);
    if (!orbit.ok()) {
      a.notes.push_back("no NM orbit solved at " + std::string(param_name(o.param)) + " = " + number_text(0.5 * (lo + hi)) + ": " + orbit.reason);
      continue;
    }
    NoContactBranchOptions bo;
    bo.param = o.param;
    bo.lower_bound = a.from;
    bo.upper_bound = a.to;
    bo.tolerance = o.continuation.tolerance;
    bo.progress = o.progress;
    NoContactBranch b = continue_no_contact(NoContactSystem(q, orbit.domain), orbit.z, bo);
    if (b.ok) a.no_contact_branches.push_back(std::move(b));
  }
}

}  // namespace

Atlas map_range(const Parameters& p, std::pair<double, double> range, const AtlasOptions& o,
                const std::optional<Structure>& start) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const auto [from, to] = range;
  if (!(std::isfinite(from) && std::isfinite(to) && from < to))
    throw InputError("atlas: the range from " + number_text(from) + " to " + number_text(to) + " must be finite with from < to");
  for (double v : {from, to}) {
    Parameters q = p;
    q.set(o.param, v);
    q.validate();
    if (!magnitudes_in_range(q, nullptr, &why))
      throw InputError("atlas: at " + std::string(param_name(o.param)) + " = " + number_text(v) + ": " + why);
  }
  // The simulations at the range's ends always run: each must fit the budget on its own.
  const double eps = 1e-6 * (to - from);
  for (double v : {from + eps, to - eps}) {
    Parameters q = p;
    q.set(o.param, v);
    if (!q.is_valid(nullptr)) continue;
    const double steps = o.simulate_periods * steps_per_period(q);
    if (steps > 0.5 * o.max_simulation_steps)
      throw InputError("atlas: a simulation of " + number_text(o.simulate_periods) + " periods at " + std::string(param_name(o.param)) +
                       " = " + number_text(v) + " takes " + number_text(steps, 3) + " steps, more than half the budget of " +
                       number_text(o.max_simulation_steps, 3) + " (choose a range whose ends are cheaper to simulate)");
  }
  if (start && start->size() > o.max_word)
    throw InputError("atlas: the given structure " + start->str() + " has " + std::to_string(start->size()) +
                     " maps, more than the longest followed (max word = " + std::to_string(o.max_word) + ")");
  Atlas a = Mapper(p, from, to, o).run(start);
  if (a.end != AtlasEnd::stopped) add_no_contact_branches(p, o, a);
  return a;
}

}  // namespace stickslip
