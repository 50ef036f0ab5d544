#include "stickslip/switching.hpp"

#include <cmath>
#include <numbers>

#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/rewrite.hpp"

namespace stickslip {

Eigen::VectorXd growth_hint(const Structure& s2, const Eigen::VectorXd& u2, double away) {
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
  return hint.normalized();
}

namespace {

Branch nothing(const Structure& s, const Parameters& p, Param param, std::string why) {
  Branch b;
  b.structure = s;
  b.params = p;
  b.param = param;
  b.status = BranchStatus::no_orbit;
  b.reason = std::move(why);
  return b;
}

// DP's eigenvector of the real multiplier nearest -1, in (x, φ) of the first switching point.
std::optional<Eigen::Vector2d> flip_vector(const Eigen::Matrix2d& DP) {
  Eigen::EigenSolver<Eigen::Matrix2d> es(DP);
  int best = -1;
  for (int i = 0; i < 2; ++i)
    if (std::abs(es.eigenvalues()[i].imag()) < 1e-9 && (best < 0 || std::abs(es.eigenvalues()[i].real() + 1.0) <
                                                                        std::abs(es.eigenvalues()[best].real() + 1.0)))
      best = i;
  if (best < 0) return std::nullopt;
  return Eigen::Vector2d(es.eigenvectors().col(best).real());
}

// How far the doubled orbit's second half lies from its first (scaled): 0 for the single orbit
// traversed twice.
double halves_apart(const EquationSystem& sys2, const Eigen::VectorXd& u2) {
  const std::size_t n = sys2.maps() / 2;
  const double shift = 2.0 * std::numbers::pi * sys2.structure().periods() / 2;
  double d = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = sys2.point(u2, k), b = sys2.point(u2, k + n);
    d = std::max({d, std::abs(b[0] - a[0]) / sys2.displacement_scale(), std::abs(b[1] - shift - a[1])});
  }
  return d;
}

// The doubled orbit at the parameter value v, from the single orbit u near there: the first point
// stepped along the flip direction (both signs, growing steps), shot along the doubled word.
std::optional<Eigen::VectorXd> doubled_orbit(const EquationSystem& sys, const Eigen::VectorXd& u, Param param, double v) {
  Parameters p = sys.parameters();
  p.set(param, v);
  EquationSystem single(sys.structure(), p);
  Eigen::VectorXd u1 = u;
  if (!converge(single, u1, SolveOptions{}).converged()) return std::nullopt;
  const auto e = flip_vector(stability(single, u1).DP);
  if (!e) return std::nullopt;
  const double xs = single.displacement_scale();
  Eigen::Vector2d es((*e)[0] / xs, (*e)[1]);
  es.normalize();
  const Structure s2 = doubled(sys.structure());
  const EquationSystem sys2(s2, p);
  for (double eps : {1e-3, 3e-3, 1e-2, 3e-2, 0.1})
    for (double sign : {1.0, -1.0}) {
      SolveOptions so;
      so.use_simulation = so.use_search = false;
      so.guess = Eigen::Vector2d(u1[0] + sign * eps * es[0] * xs, u1[1] + sign * eps * es[1]);
      const Orbit o = solve(s2, p, so);
      if (o.ok() && !o.degenerate && halves_apart(sys2, o.unknowns) > 1e-6) return o.unknowns;
    }
  return std::nullopt;
}

Branch switch_period_doubling(const EquationSystem& sys, const Eigen::VectorXd& u, ContinuationOptions o) {
  const double v0 = sys.parameters().get(o.param);
  const Structure s2 = doubled(sys.structure());
  // Beyond a doubling on either side (sub- or supercritical), nearest first.
  for (double rel : {1e-4, 1e-3, 1e-2})
    for (double side : {1.0, -1.0}) {
      const double v = v0 + side * rel * std::max(1.0, std::abs(v0));
      if ((o.lower_bound && v <= *o.lower_bound) || (o.upper_bound && v >= *o.upper_bound)) continue;
      const auto u2 = doubled_orbit(sys, u, o.param, v);
      if (!u2) continue;
      Parameters p = sys.parameters();
      p.set(o.param, v);
      o.direction = side > 0.0 ? Direction::up : Direction::down;  // away from the doubling
      return continue_from(EquationSystem(s2, p), *u2, o);
    }
  return nothing(s2, sys.parameters(), o.param,
                 "no doubled orbit of " + s2.str() + " next to the period doubling at " + std::string(param_name(o.param)) + " = " +
                     number_text(v0, 12) + " (tried steps of 1e-4 to 1e-2 on both sides)");
}

Branch switch_beyond_event(const EquationSystem& sys, const Eigen::VectorXd& u, const SwitchStart& at, ContinuationOptions o) {
  const double v0 = sys.parameters().get(o.param);
  const std::string where = std::string(event_kind_name(at.kind)) + " at " + std::string(param_name(o.param)) + " = " + number_text(v0, 12);
  // The event function of the label's kind that vanishes there.
  const EventMonitor monitor(sys.structure());
  Eigen::VectorXd g;
  monitor.evaluate(sys, u, 0.0, g);
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < monitor.functions().size(); ++i)
    if (monitor.functions()[i].kind == at.kind && (!best || std::abs(g[i]) < std::abs(g[*best]))) best = i;
  if (!best) throw InputError("continue --switch: " + sys.structure().str() + " watches no " + where);
  Event e;
  static_cast<EventFunction&>(e) = monitor.functions()[*best];
  if (!e.next)
    throw InputError("continue --switch: no structure lies beyond the " + where + " of " + sys.structure().str() +
                     (e.beyond_no_contact ? " (the motion there is NM: continue --structure NM)" : ""));
  e.value = v0;
  e.unknowns = u;
  e.direction = *at.end;
  const auto beyond = orbit_beyond(sys, e);
  if (!beyond)
    return nothing(*e.next, sys.parameters(), o.param,
                   "the orbit of " + e.next->str() + " does not continue the " + where + " (the transition is not continuous)");
  const auto& [s2, u2] = *beyond;
  const Eigen::VectorXd hint = growth_hint(s2, u2, *at.end == Direction::up ? 1.0 : -1.0);
  // Step off the event along the new segment, then continue from a point inside (as the atlas).
  ContinuationOptions first = o;
  first.direction = Direction::up;
  first.max_steps = 3;
  const Branch probe = continue_from(EquationSystem(s2, sys.parameters()), u2, first, &hint);
  if (!probe.ok() || probe.points.size() < 2 || std::abs(probe.high() - probe.low()) <= 10.0 * o.tolerance)
    return nothing(s2, sys.parameters(), o.param, s2.str() + " takes no step beyond the " + where);
  const BranchPoint& in = probe.points.back();
  Parameters p = sys.parameters();
  p.set(o.param, in.value);
  o.direction = Direction::both;
  return continue_from(EquationSystem(s2, p), in.unknowns, o);
}

Branch turn_at_fold(const EquationSystem& sys, const Eigen::VectorXd& u, const SwitchStart& at, ContinuationOptions o) {
  const auto& [ub, vb] = *at.back;
  const double v0 = sys.parameters().get(o.param);
  Eigen::VectorXd hint(u.size() + 1);
  for (Eigen::Index i = 0; i < u.size(); ++i) hint[i] = (ub[i] - u[i]) / (i % 2 == 0 ? sys.displacement_scale() : 1.0);
  hint[u.size()] = (vb - v0) / std::max(1.0, std::abs(v0));
  o.direction = Direction::up;  // with a hint: along it
  return continue_from(sys, u, o, &hint);
}

}  // namespace

Branch switch_branch(const EquationSystem& sys, const Eigen::VectorXd& u, const SwitchStart& at, const ContinuationOptions& o) {
  switch (at.kind) {
    case EventKind::period_doubling: return switch_period_doubling(sys, u, o);
    case EventKind::fold:
      if (!at.back) throw InputError("continue --switch: the fold has no neighbouring point to turn back along");
      return turn_at_fold(sys, u, at, o);
    case EventKind::stick_onset:
    case EventKind::stick_vanishing:
    case EventKind::flight_vanishing:
    case EventKind::grazing:
    case EventKind::inadmissible:
      if (!at.end) throw InputError("continue --switch: the event label lies at no end of its branch");
      return switch_beyond_event(sys, u, at, o);
    default:
      throw InputError("continue --switch: " +
                       (at.kind == EventKind::range_end ? std::string("a label at a bound or at the start of a one-way branch")
                                                        : "a " + std::string(event_kind_name(at.kind)) + " label") +
                       " has no switch (one exists at PD, LP and structural events: stick onset or vanishing, flight vanishing, grazing, inadmissible)");
  }
}

}  // namespace stickslip
