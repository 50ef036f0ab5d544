#include "stickslip/sliding_branch.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <utility>

#include "stickslip/error.hpp"

namespace stickslip {

const char* sliding_event_name(SlidingEventKind k) {
  switch (k) {
    case SlidingEventKind::hopf: return "Hopf";
    case SlidingEventKind::saddle_node: return "saddle-node";
    case SlidingEventKind::ceases: return "sliding ceases";
  }
  return "?";
}

bool SlidingOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(from) || !std::isfinite(to) || from == to)
    return fail("sliding: from and to must be finite and differ (got " + std::to_string(from) + ", " + std::to_string(to) + ")");
  if (points < 2 || points > 1000000) return fail("sliding: points = " + std::to_string(points) + " must be in [2, 1000000]");
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return fail("sliding: the tolerance must be > 0");
  if (param == Param::A0) return fail("sliding: the parameter A0 leaves the unforced scenes, where steady sliding lives");
  return true;
}

namespace {

Parameters at(const Parameters& p, Param which, double v) {
  Parameters q = p;
  q.set(which, v);
  return q;
}

std::optional<SteadySliding> try_sliding(const Parameters& p) {
  if (!p.is_valid(nullptr) || no_steady_sliding(p)) return std::nullopt;
  return steady_sliding(p);
}

// The root of f between a and b (f(a), f(b) of opposite signs, in either order: a range may
// run downwards), to tol in the parameter.
template <class F>
std::pair<double, double> locate(F f, double a, double b, double fa, double fb, double tol) {
  if (a > b) std::swap(a, b), std::swap(fa, fb);
  boost::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, a, b, fa, fb, [tol](double l, double h) { return std::abs(h - l) <= tol; }, iterations);
  return {0.5 * (r.first + r.second), std::abs(r.second - r.first)};
}

SlidingEvent event_at(const Parameters& p, Param which, SlidingEventKind kind, std::pair<double, double> root) {
  SlidingEvent e;
  e.kind = kind;
  e.value = root.first;
  e.bracket = root.second;
  e.at = steady_sliding(at(p, which, e.value));
  if (kind == SlidingEventKind::hopf) {
    e.subcritical = e.at.lyapunov > 0.0;
    e.beyond = "NM";
    e.detail = "eigenvalues ±" + std::to_string(e.at.frequency) + "i, first Lyapunov coefficient " +
               std::to_string(e.at.lyapunov) + (e.subcritical ? " (subcritical)" : " (supercritical)");
  } else {
    e.detail = "a real eigenvalue through 0";
  }
  return e;
}

// The events between neighbours a < b (in scan order) where both have steady sliding.
void events_between(const Parameters& p, const SlidingOptions& o, const SlidingPoint& a, const SlidingPoint& b,
                    std::vector<SlidingEvent>& out) {
  const SteadySliding &sa = *a.sliding, &sb = *b.sliding;
  auto damping = [&](double v) { return steady_sliding(at(p, o.param, v)).damping; };
  auto stiffness = [&](double v) { return steady_sliding(at(p, o.param, v)).stiffness; };
  if ((sa.damping < 0.0) != (sb.damping < 0.0) && sa.stiffness > 0.0 && sb.stiffness > 0.0)
    out.push_back(event_at(p, o.param, SlidingEventKind::hopf, locate(damping, a.value, b.value, sa.damping, sb.damping, o.tolerance)));
  if ((sa.stiffness < 0.0) != (sb.stiffness < 0.0))
    out.push_back(event_at(p, o.param, SlidingEventKind::saddle_node,
                           locate(stiffness, a.value, b.value, sa.stiffness, sb.stiffness, o.tolerance)));
}

// Where sliding stops existing between a (with) and b (without): bisection to the tolerance.
SlidingEvent ceases_between(const Parameters& p, Param which, double with, double without, double tol) {
  while (std::abs(without - with) > tol) {
    const double mid = 0.5 * (with + without);
    (try_sliding(at(p, which, mid)) ? with : without) = mid;
  }
  SlidingEvent e;
  e.kind = SlidingEventKind::ceases;
  e.value = with;
  e.bracket = std::abs(without - with);
  e.at = steady_sliding(at(p, which, with));
  e.detail = no_steady_sliding(at(p, which, without)).value_or("the parameters become invalid");
  return e;
}

}  // namespace

SlidingBranch continue_sliding(const Parameters& p, const SlidingOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  SlidingBranch br;
  br.param = o.param;
  br.spacing = std::abs(o.to - o.from) / (o.points - 1);
  for (int i = 0; i < o.points; ++i) {
    const double v = o.from + (o.to - o.from) * i / (o.points - 1);
    br.points.push_back(SlidingPoint{v, try_sliding(at(p, o.param, v))});
    if (i > 0) {
      const SlidingPoint &a = br.points[static_cast<std::size_t>(i - 1)], &b = br.points.back();
      if (a.sliding && b.sliding) events_between(p, o, a, b, br.events);
      else if (a.sliding.has_value() != b.sliding.has_value())
        br.events.push_back(a.sliding ? ceases_between(p, o.param, a.value, b.value, o.tolerance)
                                      : ceases_between(p, o.param, b.value, a.value, o.tolerance));
    }
    if (stop_requested(o.progress, static_cast<double>(i + 1) / o.points)) {
      br.end = SlidingEnd::observer;
      break;
    }
  }
  return br;
}

}  // namespace stickslip
