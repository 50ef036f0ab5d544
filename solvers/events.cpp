#include "stickslip/events.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stickslip/flight_map.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/rewrite.hpp"
#include "stickslip/seeding.hpp"
#include "stickslip/solve.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

std::string_view event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::stick_onset: return "stick-onset";
    case EventKind::stick_vanishing: return "stick-vanishing";
    case EventKind::flight_vanishing: return "flight-vanishing";
    case EventKind::grazing: return "grazing";
    case EventKind::inadmissible: return "inadmissible";
    case EventKind::fold: return "fold";
    case EventKind::period_doubling: return "period-doubling";
    case EventKind::saddle_node: return "saddle-node";
    case EventKind::neimark_sacker: return "neimark-sacker";
    case EventKind::range_end: return "range-end";
  }
  return "?";
}

bool is_terminal(EventKind k) {
  switch (k) {
    case EventKind::fold:
    case EventKind::period_doubling:
    case EventKind::saddle_node:
    case EventKind::neimark_sacker: return false;
    default: return true;
  }
}

int event_priority(EventKind k) {
  switch (k) {
    case EventKind::flight_vanishing: return 0;
    case EventKind::stick_vanishing: return 1;
    case EventKind::stick_onset: return 2;
    case EventKind::grazing: return 3;
    case EventKind::range_end: return 4;
    default: return 5;
  }
}

namespace {
std::string map_label(const Structure& s, std::size_t k) {
  return "P" + std::to_string(s.map(k)) + " (map " + std::to_string(k + 1) + ")";
}
}  // namespace

bool EventFunction::triggered(double before, double after) const {
  const bool changed = trigger == Trigger::falling ? (before > 0.0 && after <= 0.0) : ((before > 0.0) != (after > 0.0));
  if (!changed) return false;
  const bool stability_test =
      kind == EventKind::saddle_node || kind == EventKind::period_doubling || kind == EventKind::neimark_sacker;
  return !stability_test || std::max(std::abs(before), std::abs(after)) < kPole;
}

namespace {

std::optional<Structure> structure_beyond(const Structure& s, EventKind kind, std::size_t where, bool at_end, int beta,
                                         bool at_start) {
  switch (kind) {
    case EventKind::stick_onset: return insert_stick(s, where);
    case EventKind::stick_vanishing:
    case EventKind::flight_vanishing: return remove_map(s, where);
    case EventKind::grazing:
      if (at_end || at_start) return std::nullopt;
      return split_flight(s, where);
    case EventKind::period_doubling: return doubled(s);
    case EventKind::inadmissible: return s.map(where) == 0 ? interrupt_stick(s, where, beta) : insert_flight(s, where, beta);
    default: return std::nullopt;
  }
}

}  // namespace

EventFunction event_function(const Structure& s, EventKind kind, std::size_t where, std::string detail, bool at_end, int beta,
                             bool at_start) {
  EventFunction f;
  f.kind = kind;
  f.where = where;
  f.detail = std::move(detail);
  f.at_end = at_end;
  f.at_start = at_start;
  f.beta = beta;
  f.trigger = is_terminal(kind) ? Trigger::falling : Trigger::crossing;
  if (kind != EventKind::range_end && kind != EventKind::fold && kind != EventKind::saddle_node &&
      kind != EventKind::neimark_sacker)
    f.next = structure_beyond(s, kind, where, at_end, beta, at_start);
  if ((kind == EventKind::stick_vanishing || kind == EventKind::flight_vanishing) && !f.next && s.size() == 2 && s.map(where) == 0 &&
      s.map(where + 1) != 0)
    f.beyond_no_contact = true;
  return f;
}

EventMonitor::EventMonitor(const Structure& s) : s_(s) {
  const std::size_t n = s.size();
  auto add = [&](EventKind kind, std::size_t k, std::string detail, bool at_end = false, int beta = 0, bool at_start = false) {
    functions_.push_back(event_function(s, kind, k, std::move(detail), at_end, beta, at_start));
  };
  for (std::size_t k = 0; k < n; ++k) {
    const int m = s.map(k), next = s.map(k + 1);
    if (m == 0) {
      add(EventKind::stick_vanishing, k, "the stick " + map_label(s, k));
      for (int beta = 1; beta <= 2; ++beta)
        add(EventKind::inadmissible, k,
            "the stick " + map_label(s, k) + " is interrupted: F" + std::to_string(beta) + " reaches 0 inside it", false, beta);
    } else {
      add(EventKind::flight_vanishing, k, "the flight " + map_label(s, k));
      add(EventKind::grazing, k, "the flight " + map_label(s, k) + " touches y = V inside");
      add(EventKind::grazing, k, "the flight " + map_label(s, k) + " arrives tangentially", true);
      if (s.map(k + n - 1) == 0)
        add(EventKind::grazing, k, "the flight " + map_label(s, k) + " leaves its stick tangentially: the exit force's rate reaches 0",
            false, 0, true);
      if (next != 0 && next != m) add(EventKind::stick_onset, k, "the crossing after " + map_label(s, k));
      if (next == 0) {
        const int beta = 3 - m;  // the other domain: its force decides whether the mass sticks
        add(EventKind::inadmissible, k,
            "the stick start after " + map_label(s, k) + " fails: F" + std::to_string(beta) + " reaches 0", false, beta);
      }
    }
  }
  add(EventKind::fold, 0, "the branch");
  add(EventKind::saddle_node, 0, "an eigenvalue +1");
  add(EventKind::period_doubling, 0, "an eigenvalue -1");
  if (!s.has_stick()) add(EventKind::neimark_sacker, 0, "a complex pair on the unit circle");
}

double inside_clearance(const EquationSystem& sys, const FlightMap& flight, const Eigen::VectorXd& u, std::size_t k) {
  const double tau = sys.duration(u, k);
  if (!(tau > 0.0)) return 1.0;
  const Parameters& p = sys.parameters();
  const double fs = sys.force_scale(), rate = p.fastest_rate();
  const Eigen::Vector2d a = sys.point(u, k);
  const bool tangent = sys.contact_order(k) == 2;
  double clearance = INFINITY;
  for (const FlightMap::Minimum& mn : flight.interior_minima(a[0], p.V, a[1], tau, tangent))
    if (!mn.through_start && !mn.through_end && mn.t > 1e-9 * tau && mn.t < tau * (1.0 - 1e-9))
      clearance = std::min(clearance, mn.g);
  return std::min(1.0, clearance / (fs / rate));
}

double tangential_exit(const EquationSystem& sys, const FlightMap& flight, const Eigen::VectorXd& u, std::size_t k) {
  if (sys.contact_order(k) != 2 || !(sys.duration(u, k) > 0.0)) return 1.0;
  const Parameters& p = sys.parameters();
  const Eigen::Vector2d a = sys.point(u, k);
  // Concave at the start, the flight is a short arch whose rate vanishes only as it does.
  if (!flight.convex_start(a[0], a[1], true)) return 1.0;
  const int m = sys.structure().map(k);
  const double rate = (m == 1 ? 1.0 : -1.0) * boundary_forces(p, a[0], a[1]).DF(m);  // σ dF_α/dt: G''(0)
  return std::min(1.0, rate / (sys.force_scale() * p.fastest_rate()));
}

namespace {

bool needs_stability(EventKind k) {
  return k == EventKind::saddle_node || k == EventKind::period_doubling || k == EventKind::neimark_sacker;
}

}  // namespace

// The maps of one point's parameters, each built on first use.
struct EventMonitor::Maps {
  const Parameters& p;
  std::optional<FlightMap> flights[2];
  std::optional<StickMap> stick_map;
  const FlightMap& flight(int alpha) {
    auto& m = flights[alpha - 1];
    if (!m) m.emplace(p, alpha);
    return *m;
  }
  const StickMap& stick() {
    if (!stick_map) stick_map.emplace(p);
    return *stick_map;
  }
};

// Function f's value; `st` is the point's stability (read only by the bifurcation functions).
double EventMonitor::value(const EventFunction& f, const EquationSystem& sys, const Eigen::VectorXd& u,
                           double tangent_lambda, Maps& maps, const Stability& st) const {
  const Parameters& p = sys.parameters();
  const double fs = sys.force_scale();
  const std::size_t k = f.where;
  const Eigen::Vector2d a = sys.point(u, k), b = sys.point(u, k + 1);
  const double period_fraction = sys.phase_length(u, k) / (2.0 * std::numbers::pi);
  switch (f.kind) {
    case EventKind::stick_vanishing:
    case EventKind::flight_vanishing: return period_fraction;
    case EventKind::inadmissible: {
      if (s_.map(k) == 0) {  // interrupted: the force of Ω_β touches zero inside the stick
        const double margin =
            period_fraction > 0.0 ? maps.stick().interior_margin(a[0], a[1], sys.duration(u, k), f.beta) : INFINITY;
        return std::min(1.0, margin / fs);
      }
      const BoundaryForces bf = boundary_forces(p, b[0], b[1]);  // the stick start at point k+1: F1 < 0 < F2 needed
      return (f.beta == 1 ? -bf.F1 : bf.F2) / fs;
    }
    case EventKind::grazing: {
      const int m = s_.map(k);
      if (f.at_end) {
        const BoundaryForces bf = boundary_forces(p, b[0], b[1]);
        return std::min(1.0, (m == 1 ? -bf.K1 : bf.K2) / fs);  // the flight's own acceleration at y = V
      }
      if (f.at_start) return tangential_exit(sys, maps.flight(m), u, k);
      return inside_clearance(sys, maps.flight(m), u, k);
    }
    case EventKind::stick_onset: {
      const BoundaryForces bf = boundary_forces(p, b[0], b[1]);
      return (s_.map(k) == 1 ? -bf.F2 : bf.F1) / fs;  // the force whose sign lets the mass cross
    }
    case EventKind::fold: return tangent_lambda;
    case EventKind::saddle_node: return st.saddle_node;
    case EventKind::period_doubling: return st.period_doubling;
    case EventKind::neimark_sacker: return st.neimark_sacker;
    case EventKind::range_end: return 1.0;
  }
  return 1.0;
}

void EventMonitor::evaluate(const EquationSystem& sys, const Eigen::VectorXd& u, double tangent_lambda,
                            Eigen::VectorXd& g, Stability* st_out, const Stability* known) const {
  Maps maps{sys.parameters(), {}, {}};
  const Stability st = known ? *known : stability(sys, u);
  if (st_out) *st_out = st;
  g.resize(static_cast<Eigen::Index>(functions_.size()));
  for (std::size_t i = 0; i < functions_.size(); ++i)
    g[static_cast<Eigen::Index>(i)] = value(functions_[i], sys, u, tangent_lambda, maps, st);
}

// The same arithmetic as evaluate() for one function, without the others (locating an event asks
// for one function at each trial point): the flight map and the stability only where it needs them.
double EventMonitor::evaluate_one(const EquationSystem& sys, const Eigen::VectorXd& u, double tangent_lambda,
                                  std::size_t i) const {
  const EventFunction& f = functions_[i];
  Maps maps{sys.parameters(), {}, {}};
  const Stability st = needs_stability(f.kind) ? stability(sys, u) : Stability{};
  return value(f, sys, u, tangent_lambda, maps, st);
}

namespace {

// Unknowns with point j duplicated (a zero-length segment after it) or removed.
Eigen::VectorXd with_point(const Eigen::VectorXd& u, std::size_t at, double x, double phase) {
  Eigen::VectorXd v(u.size() + 2);
  v.head(2 * at) = u.head(2 * at);
  v[2 * at] = x;
  v[2 * at + 1] = phase;
  v.tail(u.size() - 2 * at) = u.tail(u.size() - 2 * at);
  return v;
}
Eigen::VectorXd without_point(const Eigen::VectorXd& u, std::size_t at) {
  Eigen::VectorXd v(u.size() - 2);
  v.head(2 * at) = u.head(2 * at);
  v.tail(u.size() - 2 * at - 2) = u.tail(u.size() - 2 * at - 2);
  return v;
}

}  // namespace

bool continuous_stick_onset(const EquationSystem& sys, const Event& e) {
  if (e.kind != EventKind::stick_onset) return true;
  const Structure& s = sys.structure();
  const std::size_t k = e.where % s.size();
  const int beta = 3 - s.map(k);  // the domain the crossing goes into
  const Eigen::Vector2d q = sys.point(e.unknowns, k + 1);
  const BoundaryForces f = boundary_forces(sys.parameters(), q[0], q[1]);
  // With S_β = K_β (static equal to the slip law at rest) the crossing before the event needs the
  // flight into Ω_β to start tangentially, so S_β moves out of the stick region there: continuous.
  if (sys.parameters().domain_model(beta).tangent_after_stick()) return true;
  return beta == 1 ? f.DF1 > 0.0 : f.DF2 < 0.0;
}

std::optional<Event> stick_vanishing_twin(const Structure& s, const Event& e) {
  const std::size_t stick = (e.where + 1) % s.size();
  if (e.kind != EventKind::inadmissible || s.map(e.where) == 0 || s.map(stick) != 0) return std::nullopt;
  Event out = e;
  static_cast<EventFunction&>(out) = event_function(s, EventKind::stick_vanishing, stick, "the stick " + map_label(s, stick));
  return out;
}

std::optional<std::pair<Structure, Eigen::VectorXd>> orbit_beyond(const EquationSystem& sys, const Event& e) {
  if (!e.next || e.kind == EventKind::period_doubling) return std::nullopt;
  if (!continuous_stick_onset(sys, e)) return std::nullopt;
  const Structure& s = sys.structure();
  const Parameters& p = sys.parameters();
  const std::size_t n = s.size(), k = e.where % n;
  const Eigen::VectorXd& u = e.unknowns;
  Eigen::VectorXd v;
  // A point in the cyclic sequence: point k+1 of map k; point n is point 0 (+2πN, which the
  // insertion at the end of the list handles by placing the new point last).
  auto insert_after = [&](std::size_t map, double x, double phase, int copies) {
    Eigen::VectorXd w = u;
    for (int c = 0; c < copies; ++c) w = with_point(w, map + 1, x, phase);
    return w;
  };
  switch (e.kind) {
    case EventKind::stick_onset: {  // a zero-length stick at the crossing after map k
      const Eigen::Vector2d q = sys.point(u, k + 1);
      v = insert_after(k, q[0], q[1], 1);
      break;
    }
    case EventKind::inadmissible:
      if (s.map(k) != 0) {  // a zero-length flight β born at the stick's start after map k
        const Eigen::Vector2d q = sys.point(u, k + 1);
        v = insert_after(k, q[0], q[1], 1);
        break;
      } else {  // the stick is interrupted where the force of Ω_β touches zero: a zero-length flight there
        const StickMap stick(p);
        const double phase = stick.interior_touch(u[2 * k], u[2 * k + 1], sys.duration(u, k), e.beta);
        if (!std::isfinite(phase)) return std::nullopt;
        const double x = u[2 * k] + p.V * (phase - u[2 * k + 1]) / p.omega;
        v = insert_after(k, x, phase, 2);
        break;
      }
    case EventKind::grazing: {  // the flight split at its closest approach: α 0 α
      if (e.at_end) return std::nullopt;
      const FlightMap flight(p, s.map(k));
      const auto minima = flight.interior_minima(u[2 * k], p.V, u[2 * k + 1], sys.duration(u, k), sys.contact_order(k) == 2);
      if (minima.empty()) return std::nullopt;
      const auto m = *std::min_element(minima.begin(), minima.end(), [](const auto& a, const auto& b) { return a.g < b.g; });
      const PhaseState<double> z = flight.state_at(u[2 * k], p.V, u[2 * k + 1], m.t);
      v = insert_after(k, z.x, u[2 * k + 1] + p.omega * m.t, 2);
      break;
    }
    case EventKind::stick_vanishing:
    case EventKind::flight_vanishing: {
      // Map k has shrunk to a point: drop its start (map k-1 then ends where map k+1 starts). When
      // the neighbours are the same map they merge (remove_map): drop the point between them.
      const int before = s.map(k + n - 1), after = s.map(k + 1);
      v = without_point(u, k);
      if (before == after && n > 2) v = without_point(v, k % (n - 1));
      break;
    }
    default: return std::nullopt;
  }
  if (sys.autonomous() && v[1] != 0.0) {
    // Point 0 was dropped: the next point becomes the time origin (φ_0 = 0 again) and the period's
    // phase length Θ keeps the last map's length.
    const double shift = v[1];
    for (Eigen::Index j = 1; j < v.size(); j += 2) v[j] -= shift;
    v[v.size() - 1] -= shift;
  }
  return std::make_pair(*e.next, v);
}

std::optional<ReducedOrbit> reduced_orbit(const EquationSystem& sys, const Eigen::VectorXd& u, double tolerance) {
  const Structure& s = sys.structure();
  const std::size_t n = s.size();
  const double closing = sys.closing_phase(u) - u[1];  // 2πN, or Θ
  for (std::size_t k : structure_powers(s)) {
    const std::size_t m = n / k;
    bool repeats = true;
    for (std::size_t i = m; i < n && repeats; ++i) {
      const std::size_t j = i % m, block = i / m;
      const double shift = closing * static_cast<double>(block) / static_cast<double>(k);
      repeats = std::abs(u[2 * i] - u[2 * j]) <= tolerance * sys.displacement_scale() &&
                std::abs(u[2 * i + 1] - u[2 * j + 1] - shift) <= tolerance;
    }
    if (!repeats) continue;
    ReducedOrbit r{structure_root(s, k), Eigen::VectorXd(2 * m + (sys.autonomous() ? 1 : 0)), k};
    r.unknowns.head(2 * m) = u.head(2 * m);
    if (sys.autonomous()) r.unknowns[2 * m] = closing / static_cast<double>(k);
    return r;
  }
  return std::nullopt;
}

std::optional<Structure> doubling_of_root(const EquationSystem& sys, const Eigen::VectorXd& u) {
  // Near a period doubling the doubled orbit's halves differ as the square root of the distance
  // in the parameter: at a fold located to 1e-10, by about 1e-5.
  constexpr double kNear = 1e-3, kTest = 1e-6;
  const auto r = reduced_orbit(sys, u, kNear);
  if (!r || r->repeats != 2) return std::nullopt;
  const EquationSystem root(r->structure, sys.parameters());
  Eigen::VectorXd v = r->unknowns;
  if (!converge(root, v, SolveOptions{}).converged() || (v - r->unknowns).lpNorm<Eigen::Infinity>() > kNear * std::max(1.0, root.displacement_scale()))
    return std::nullopt;
  if (std::abs(stability(root, v).period_doubling) > kTest) return std::nullopt;
  return r->structure;
}

}  // namespace stickslip
