#include "stickslip/atlas.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/simulator.hpp"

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
  return continuation.is_valid(why);
}

namespace {

// A stretch next to a sample without contact, wider than this share of the range, is still explored.
constexpr double kWideNoContact = 1.0 / 16.0;

std::string num(double v, int digits = 10) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

// Something to continue: a structure's orbit at a parameter value, and, for an orbit born at an
// event, the direction (scaled tangent hint) to step off in.
struct Task {
  Structure s;
  Eigen::VectorXd u;
  double value;
  std::optional<Eigen::VectorXd> hint;
  std::string origin;
};

class Mapper {
 public:
  Mapper(const Parameters& p, double from, double to, const AtlasOptions& o) : p_(p), from_(from), to_(to), o_(o) {
    co_ = o.continuation;
    co_.param = o.param;
    co_.lower_bound = from;
    co_.upper_bound = to;
  }

  Atlas run(const std::optional<Structure>& start) {
    const auto t0 = std::chrono::steady_clock::now();
    atlas_.param = o_.param;
    atlas_.from = from_;
    atlas_.to = to_;
    atlas_.params = p_;
    if (start) seed_by_solving(*start, from_ + 1e-3 * (to_ - from_));
    const double eps = 1e-6 * (to_ - from_);
    simulate_at(from_ + eps, "the lower end");
    simulate_at(to_ - eps, "the upper end");
    drain();
    for (int round = 0; round < o_.gap_rounds; ++round) {
      const auto gaps = uncovered();
      if (gaps.empty()) break;
      // Several seeds across each gap (log-spaced for positive values): a gap may hold more than
      // one structure, or simulations that do not settle.
      for (const auto& [a, b] : gaps)
        for (double f : {0.5, 0.2, 0.8}) {
          const double v = (a > 0.0) ? a * std::pow(b / a, f) : a + f * (b - a);
          if (!covered_any(v)) simulate_at(v, "a gap");
        }
      if (queue_.empty()) break;
      drain();
    }
    finish();
    atlas_.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return atlas_;
  }

 private:
  Parameters at(double v) const {
    Parameters q = p_;
    q.set(o_.param, v);
    return q;
  }

  void news(const std::string& line) {
    if (!o_.progress) return;
    double covered = 0.0;
    for (const auto& [a, b] : merged()) covered += b - a;
    o_.progress(Progress{covered / (to_ - from_), line});
  }

  // A simulation from rest at v seeds the structure it settles on.
  void simulate_at(double v, const std::string& why) {
    const Parameters q = at(v);
    if (!q.is_valid(nullptr)) return;
    SimulateOptions so;
    so.periods = o_.simulate_periods;
    so.stop_when_settled = true;
    ++atlas_.simulations;
    const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
    handle_simulation(r, v, "simulation at " + std::string(param_name(o_.param)) + " = " + num(v) + " (" + why + ")");
  }

  void handle_simulation(const SimulationResult& r, double v, const std::string& origin) {
    if (r.steady.kind == SteadyKind::no_contact) {
      mark_no_contact(v);
      return;
    }
    if (r.steady.kind != SteadyKind::periodic) {
      atlas_.notes.push_back(origin + ": " + r.steady.reason);
      return;
    }
    const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
    queue_.push_back(Task{s, unknowns_of(r.steady), v, std::nullopt, origin});
  }

  void seed_by_solving(const Structure& s, double v) {
    const Orbit o = solve(s, at(v));
    if (o.ok()) queue_.push_back(Task{s, o.unknowns, v, std::nullopt, "the given structure solved at " + num(v)});
    else atlas_.notes.push_back("the given structure " + s.str() + " at " + num(v) + ": " + o.reason);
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
    while (!queue_.empty() && static_cast<int>(atlas_.branches.size()) < o_.max_branches) {
      Task t = std::move(queue_.front());
      queue_.pop_front();
      process(t);
    }
  }

  void process(const Task& t) {
    if (t.s.size() > o_.max_word) {
      too_long_.push_back({t.s, t.value, t.origin});
      return;
    }
    if (!t.hint && covered(t.s, t.value)) return;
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
      if (!probe.ok || probe.points.size() < 2 || std::abs(probe.high() - probe.low()) <= 10.0 * co_.tolerance) {
        fallback_beyond(t);
        return;
      }
      const BranchPoint& inside = probe.points.back();
      if (covered(t.s, inside.value)) return;
      EquationSystem sys2(t.s, at(inside.value));
      br = continue_from(sys2, inside.unknowns, co_);
    } else {
      if (!check_admissibility(sys, u, AdmissibilityText::none).ok) {
        atlas_.notes.push_back(t.origin + ": the orbit of " + t.s.str() + " is not admissible");
        return;
      }
      br = continue_from(sys, u, co_);
    }
    if (!br.ok || br.points.size() < 2) {
      atlas_.notes.push_back(t.origin + ": " + t.s.str() + " gives no branch (" + br.reason + ")");
      return;
    }
    // A branch found again from another seed is dropped.
    for (const AtlasBranch& b : atlas_.branches)
      if (b.branch.structure == br.structure && std::abs(b.branch.low() - br.low()) <= 1e-7 * (1 + std::abs(br.low())) &&
          std::abs(b.branch.high() - br.high()) <= 1e-7 * (1 + std::abs(br.high())))
        return;
    atlas_.branches.push_back(AtlasBranch{br, t.origin});
    news(br.structure.str() + " on [" + num(br.low(), 7) + ", " + num(br.high(), 7) + "]");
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
                                 num(e.value, 12);
      if (!beyond) {
        simulate_beyond(br, e, origin);
        continue;
      }
      // Step along the new segment's growth, and away from the branch in the parameter.
      const auto& [s2, u2] = *beyond;
      const double away = side_of(br, e);
      Eigen::VectorXd hint = Eigen::VectorXd::Zero(u2.size() + 1);
      hint[u2.size()] = away;
      const std::size_t n2 = s2.size();
      for (std::size_t k = 0; k < n2; ++k) {
        const double len = (k + 1 < n2 ? u2[2 * k + 3] : u2[1] + 2 * M_PI * s2.periods()) - u2[2 * k + 1];
        if (std::abs(len) < 1e-6) {  // a zero-length segment: it must grow
          hint[2 * k + 1] -= 1.0;
          if (k + 1 < n2) hint[2 * k + 3] += 1.0;
          else hint[1] += 1.0;
        }
      }
      queue_.push_back(Task{s2, u2, e.value, hint.normalized(), origin});
    }
    if (o_.follow_period_doubling)
      for (const Event& e : br.events)
        if (e.kind == EventKind::period_doubling) simulate_beyond(br, e, "beyond the period doubling of " + br.structure.str() + " at " + num(e.value, 12));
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
    else {
      // Beyond a period doubling: on the side where the branch is unstable, halfway to the next
      // branch point there, far enough that the slow approach to the doubled orbit settles.
      const BranchPoint* below = nullptr;
      const BranchPoint* above = nullptr;
      for (const BranchPoint& q : br.points) {
        if (q.value < e.value - 1e-9 && (!below || q.value > below->value)) below = &q;
        if (q.value > e.value + 1e-9 && (!above || q.value < above->value)) above = &q;
      }
      const BranchPoint* side = below && !below->stability.stable ? below : above && !above->stability.stable ? above : nullptr;
      if (!side) return;
      // Near the doubling the doubled orbit attracts slowly: further out until it settles.
      for (double f : {0.5, 1.0, 2.0}) {
        const double w = e.value + f * (side->value - e.value);
        if (w < from_ || w > to_) return;
        if (simulate_from(br.structure, e.unknowns, w, origin, 8.0)) return;
      }
      return;
    }
    if (v < from_ || v > to_) return;
    simulate_from(br.structure, e.unknowns, v, origin);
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
    SimulateOptions so;
    so.periods = longer * o_.simulate_periods;
    so.stop_when_settled = true;
    ++atlas_.simulations;
    const SimulationResult r = simulate(q, State{u[2 * k], q.V, u[2 * k + 1]}, so);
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
    // No-contact intervals: from each such sample to the nearest branch ends.
    const auto cov = merged();
    for (double v : no_contact_points_) {
      double lo = from_, hi = to_;
      for (const auto& [a, b] : cov) {
        if (b <= v) lo = std::max(lo, b);
        if (a >= v) hi = std::min(hi, a);
      }
      if (std::none_of(atlas_.no_contact.begin(), atlas_.no_contact.end(), [&](const auto& x) { return x.first == lo; }))
        atlas_.no_contact.emplace_back(lo, hi);
    }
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
      u.evidence = ev.str();
      atlas_.unresolved.push_back(u);
    }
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

Atlas map_range(const Parameters& p, std::pair<double, double> range, const AtlasOptions& o,
                const std::optional<Structure>& start) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  const auto [from, to] = range;
  if (!(std::isfinite(from) && std::isfinite(to) && from < to))
    throw InputError("atlas: the range --from " + num(from) + " --to " + num(to) + " must be finite with from < to");
  for (double v : {from, to}) {
    Parameters q = p;
    q.set(o.param, v);
    q.validate();
  }
  return Mapper(p, from, to, o).run(start);
}

}  // namespace stickslip
