#include "stickslip/self_excited_atlas.hpp"

#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/solve.hpp"

namespace stickslip {

namespace {

Parameters at(const Parameters& p, Param which, double v) {
  Parameters q = p;
  q.set(which, v);
  return q;
}

class SelfExcitedMapper {
 public:
  SelfExcitedMapper(const Parameters& p, const SelfExcitedOptions& o) : p_(p), o_(o) {
    lo_ = std::min(o.from, o.to);
    hi_ = std::max(o.from, o.to);
  }

  SelfExcitedAtlas run() {
    SlidingOptions so;
    so.param = o_.param;
    so.from = lo_;
    so.to = hi_;
    so.points = o_.sliding_points;
    so.tolerance = o_.tolerance;
    so.progress = o_.progress;
    a_.sliding = continue_sliding(p_, so);
    if (a_.sliding.end == SlidingEnd::observer) return stopped();
    for (const SlidingEvent& e : a_.sliding.events)
      if (e.kind == SlidingEventKind::hopf) cycle_from_hopf(e);
    // Just inside the range, as the forced atlas does: a branch started on a bound would not see
    // that bound (its event function starts at 0) and run past it.
    const double eps = 1e-6 * (hi_ - lo_);
    for (double v : {lo_ + eps, hi_ - eps}) stick_slip_by_simulation(v);
    return a_;
  }

 private:
  SelfExcitedAtlas stopped() {
    a_.stopped = true;
    return a_;
  }

  // The NM cycle is born on one side of the Hopf point: where μ ℓ1 < 0 (the normal form seeds it).
  void cycle_from_hopf(const SlidingEvent& e) {
    const double step = 1e-3 * std::max(1.0, std::abs(e.value));
    for (double side : {1.0, -1.0}) {
      const double v = e.value + side * step;
      if (v < lo_ || v > hi_) continue;
      const Parameters q = at(p_, o_.param, v);
      const NoContactOrbit orbit = solve_no_contact(q);
      if (!orbit.ok()) continue;
      NoContactBranchOptions bo;
      bo.param = o_.param;
      bo.lower_bound = lo_;
      bo.upper_bound = hi_;
      bo.tolerance = o_.tolerance;
      bo.progress = o_.progress;
      const NoContactBranch br = continue_no_contact(NoContactSystem(q, orbit.domain), orbit.z, bo);
      if (!br.ok) continue;
      a_.cycles.push_back(br);
      for (const NoContactEnd& end : br.ends)
        if (end.kind == NoContactEndKind::grazing) stick_slip_beyond_grazing(br, end);
      return;
    }
    a_.notes.push_back("no NM cycle found next to the Hopf point at " + std::string(param_name(o_.param)) + " = " + number_text(e.value, 12) +
                       " (the normal form's seed did not converge on either side)");
  }

  // At the grazing the NM orbit touches y = V: the stick-slip orbit with a zero-length stick
  // there. It is solved just inside the NM side, from the touch point, and continued.
  void stick_slip_beyond_grazing(const NoContactBranch& br, const NoContactEnd& end) {
    const NoContactOrbit& last = br.points.front().value == end.value ? br.points.front().orbit : br.points.back().orbit;
    const double inside = (br.points.front().value + br.points.back().value) * 0.5 < end.value ? -1.0 : 1.0;
    const Structure s = Structure::parse(last.domain == 2 ? "20" : "10");
    for (double d : {1e-6, 1e-4, 1e-2}) {
      const double v = end.value + inside * d * std::max(1.0, std::abs(end.value));
      SolveOptions so;
      so.guess = Eigen::Vector2d(last.closest.x, 0.0);
      so.use_search = false;
      const Orbit o = solve(s, at(p_, o_.param, v), so);
      if (o.ok() && add_branch(s, o, v, "beyond the grazing of NM at " + std::string(param_name(o_.param)) + " = " + number_text(end.value, 12)))
        return;
    }
    a_.notes.push_back("no stick-slip orbit " + s.str() + " found next to the grazing of NM at " + number_text(end.value, 12));
  }

  // A stable stick-slip orbit the simulation settles on at v.
  void stick_slip_by_simulation(double v) {
    for (const Branch& b : a_.stick_slip)
      if (v >= b.low() - o_.tolerance && v <= b.high() + o_.tolerance) return;  // already mapped there
    const Parameters q = at(p_, o_.param, v);
    if (!q.is_valid(nullptr)) return;
    SimulateOptions so;
    const SimulationResult r = simulate(q, State{0.0, q.V, 0.0}, so);
    if (r.steady.kind != SteadyKind::periodic) {
      a_.notes.push_back("at " + std::string(param_name(o_.param)) + " = " + number_text(v, 12) + " the simulation from rest settles on no stick-slip orbit (" +
                         (r.steady.kind == SteadyKind::no_contact ? "it stays off y = V" : r.steady.reason) + ")");
      return;
    }
    const Structure s = Structure::from_maps(r.steady.maps, r.steady.periods);
    const Orbit o = solve(s, q);
    if (o.ok()) add_branch(s, o, v, "simulation at " + std::string(param_name(o_.param)) + " = " + number_text(v, 12));
  }

  bool add_branch(const Structure& s, const Orbit& o, double v, const std::string& origin) {
    ContinuationOptions co;
    co.param = o_.param;
    co.lower_bound = lo_;
    co.upper_bound = hi_;
    co.tolerance = o_.tolerance;
    co.progress = o_.progress;
    Branch b = continue_from(EquationSystem(s, at(p_, o_.param, v)), o.unknowns, co);
    if (!b.ok()) return false;
    a_.stick_slip.push_back(std::move(b));
    a_.origins.push_back(origin);
    return true;
  }

  const Parameters& p_;
  const SelfExcitedOptions& o_;
  double lo_ = 0.0, hi_ = 1.0;
  SelfExcitedAtlas a_;
};

}  // namespace

double displacement_amplitude(const Structure& s, const Parameters& p, const Eigen::VectorXd& u) {
  const EquationSystem sys(s, p);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Eigen::Vector2d a = sys.point(u, k), b = sys.point(u, k + 1);
    lo = std::min({lo, a[0], b[0]});
    hi = std::max({hi, a[0], b[0]});
    if (s.map(k) == 0) continue;  // a stick moves x monotonically between its ends
    const FlightMap flight(p, s.map(k));
    const double t = (b[1] - a[1]) / p.omega;
    for (int i = 1; i < 64; ++i) {
      const double x = flight.state_at(a[0], p.V, a[1], t * i / 64.0).x;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return 0.5 * (hi - lo);
}

bool SelfExcitedOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(from) || !std::isfinite(to) || from == to) return fail("atlas: the range's from and to must be finite and differ");
  if (param == Param::A0 || param == Param::omega)
    return fail("atlas: the parameter " + std::string(param_name(param)) + " on an unforced scene (A0 = 0): map it in V, s, vs, d, c, ...");
  if (!(tolerance > 0.0)) return fail("atlas: the tolerance must be > 0");
  if (sliding_points < 2) return fail("atlas: the sliding branch needs at least 2 points");
  return true;
}

SelfExcitedAtlas map_self_excited(const Parameters& p, const SelfExcitedOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  if (p.A0 != 0.0) throw InputError("atlas: the self-excited diagram needs an unforced scene (A0 = 0), not A0 = " + number_text(p.A0, 12));
  if (auto nothing = nothing_self_excites(p)) throw InputError(*nothing);
  return SelfExcitedMapper(p, o).run();
}

}  // namespace stickslip
