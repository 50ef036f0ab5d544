// An NM orbit continued in one parameter on the arclength engine (arclength.hpp): the curve is
// r(z; λ) = 0 with ζ = (z, λ / w_λ); each accepted step is described (closest approach to y = V,
// stability), and the first touch of y = V is located by bisection in arclength.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "stickslip/arclength.hpp"
#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/sliding_branch.hpp"

namespace stickslip {

namespace {

// A parameter that must stay positive (Ω, c, vs, δ) is followed in log λ, so that a step covers
// a factor of λ, not an amount: a forced NM orbit exists for all large Ω (its amplitude A0/Ω
// shrinks), and from Ω = 95 to 1e8 in steps of a fixed amount took millions of steps. Near the
// start log λ moves as λ / λ0 does, the other parameters' scaling.
bool positive_param(Param p) {
  return p == Param::omega || p == Param::c1 || p == Param::c2 || p == Param::vs || p == Param::delta;
}

class NoContactCurve final : public WeightedCurve {
 public:
  NoContactCurve(const NoContactSystem& sys, Param param) : sys_(sys), param_(param) {
    const double lambda0 = sys.parameters().get(param);
    log_ = positive_param(param) && lambda0 > 0.0;
    w_lambda_ = std::max(std::abs(lambda0), 1.0);
  }
  Eigen::Index size() const override { return 3; }
  bool at(double lambda) {
    Parameters p = sys_.parameters();
    p.set(param_, lambda);
    if (!p.is_valid(nullptr)) return false;
    sys_.set_parameters(p);
    return true;
  }
  bool evaluate(const Eigen::VectorXd& zeta, Eigen::VectorXd& F, Eigen::MatrixXd* J) override {
    const double lam = lambda(zeta);
    if (!std::isfinite(lam) || !at(lam)) return false;
    Eigen::Vector2d r, col;
    Eigen::Matrix2d Jz;
    sys_.jacobian(z(zeta), r, Jz, param_, col);
    // Over a short forced period T the map is the identity to O(T): r/T is the residual that
    // fixes z (at Ω = 1e8 an r of 1e-11 leaves x0 off by 1e-6).
    const double period = 2.0 * std::numbers::pi * sys_.periods() / sys_.parameters().omega;
    const double s = sys_.autonomous() ? 1.0 : 1.0 / std::min(1.0, period);
    F = s * r;
    if (J) {
      J->resize(2, 3);
      J->leftCols<2>() = s * Jz;
      J->col(2) = s * col * (log_ ? lam : w_lambda_);  // dλ/dζ
    }
    if (sys_.autonomous() && !(zeta[1] > 0.0)) return false;  // the period stays positive
    return F.allFinite() && (!J || J->allFinite());
  }
  Eigen::Vector2d z(const Eigen::VectorXd& zeta) const { return {zeta[0], zeta[1]}; }
  double lambda(const Eigen::VectorXd& zeta) const { return log_ ? std::exp(zeta[2]) : zeta[2] * w_lambda_; }
  Eigen::VectorXd scaled(const Eigen::Vector2d& z, double lambda) const {
    return Eigen::Vector3d(z[0], z[1], log_ ? std::log(lambda) : lambda / w_lambda_);
  }
  NoContactOrbit describe(const Eigen::VectorXd& zeta) {
    at(lambda(zeta));
    return describe_no_contact(sys_, z(zeta));
  }
  const NoContactSystem& system() const { return sys_; }

 private:
  NoContactSystem sys_;
  Param param_;
  bool log_ = false;  // ζ's last coordinate is log λ, else λ / w_λ
  double w_lambda_ = 1.0;
};

// One direction: steps until an event, a bound or a failure.
class NoContactTrace {
 public:
  NoContactTrace(NoContactCurve& c, ArclengthTracker& tr, const NoContactBranchOptions& o, std::vector<NoContactPoint>& pts)
      : c_(c), tr_(tr), o_(o), pts_(pts) {
    // A numeric flow's residual is only as good as its tolerance.
    const Parameters& p = c.system().parameters();
    tol_ = p.numeric(c.system().domain()) ? std::max(1e-11, 10.0 * p.flow.rtol) : 1e-11;
  }

  NoContactEnd run(const Eigen::VectorXd& zeta0, const Eigen::VectorXd& t0, double amplitude0) {
    StepControl sc;
    sc.initial = o_.initial_step;
    sc.min = o_.min_step;
    sc.max = o_.max_step;
    prev_ = zeta0;
    prev_t_ = t0;
    max_amplitude_ = amplitude0;
    const WalkEnd w = walk(tr_, sc, zeta0, t0, o_.max_steps, tol_, {}, [&](const ArcStep& st) { return on_step(st); });
    if (ended_) return end_;
    NoContactEnd e;
    e.value = pts_.empty() ? c_.lambda(zeta0) : pts_.back().value;
    e.z = pts_.empty() ? c_.z(zeta0) : pts_.back().orbit.z;
    e.kind = w == WalkEnd::step_limit ? NoContactEndKind::step_limit
             : w == WalkEnd::corrector ? NoContactEndKind::corrector
                                       : NoContactEndKind::min_step;
    if (e.kind == NoContactEndKind::step_limit) e.detail = "after " + std::to_string(o_.max_steps) + " steps";
    // Only an unforced cycle can shrink onto steady sliding; a forced orbit's amplitude A0/Ω
    // shrinks with Ω but never vanishes, and forced scenes have no steady sliding.
    if (c_.system().autonomous() && !pts_.empty() && pts_.back().orbit.amplitude < 0.01 * max_amplitude_) {
      // Newton's system turns singular as the cycle shrinks onto the equilibrium.
      e.kind = NoContactEndKind::hopf;
      e.beyond = "sliding";
      e.detail = "the cycle shrinks onto steady sliding (amplitude " + number_text(pts_.back().orbit.amplitude) +
                 "); the Hopf point itself is located on the sliding branch";
    }
    return e;
  }

 private:
    Control on_step(const ArcStep& st) {
    const double lam = c_.lambda(st.zeta);
    const bool below = o_.lower_bound && lam < *o_.lower_bound, above = o_.upper_bound && lam > *o_.upper_bound;
    if (c_.system().autonomous() && hopf_side(st.zeta) != hopf_side(prev_)) {
      locate_hopf(st);
      return Control::stop;
    }
    const NoContactOrbit orbit = c_.describe(st.zeta);
    if (!orbit.ok()) {
      locate_grazing(st);
      const bool inside = !(o_.lower_bound && end_.value < *o_.lower_bound) && !(o_.upper_bound && end_.value > *o_.upper_bound);
      if (inside) return Control::stop;
      pts_.pop_back();  // the grazing lies beyond the bound: the branch ends at the bound
    }
    if (below || above) {
      finish_at_bound(st, below ? *o_.lower_bound : *o_.upper_bound);
      return Control::stop;
    }
    pts_.push_back(NoContactPoint{lam, orbit});
    max_amplitude_ = std::max(max_amplitude_, orbit.amplitude);
    prev_ = st.zeta;
    prev_t_ = st.tangent;
    if (stop_requested(o_.progress, NAN)) {
      ended_ = true;
      end_ = NoContactEnd{NoContactEndKind::observer, lam, 0.0, orbit.z, "", "stopped by the observer"};
      return Control::stop;
    }
    return Control::go;
  }

  // The point on the curve at the bound, by bisection in arclength.
  void finish_at_bound(const ArcStep& st, double bound) {
    ArcBracket b{0.0, st.h, prev_, st.zeta};
    const double sign = c_.lambda(prev_) < bound ? 1.0 : -1.0;
    b = bisect(tr_, prev_, prev_t_, b, tol_, [&](const Eigen::VectorXd& z) -> std::optional<bool> { return sign * (bound - c_.lambda(z)) > 0.0; },
               [&](const Eigen::VectorXd& l, const Eigen::VectorXd& r) { return std::abs(c_.lambda(l) - c_.lambda(r)); }, o_.tolerance, 1e-15);
    ended_ = true;
    const NoContactOrbit orbit = c_.describe(b.zl);
    pts_.push_back(NoContactPoint{c_.lambda(b.zl), orbit});
    const bool belt_stops = bound == 0.0 && o_.param == Param::V && c_.system().autonomous();
    end_ = NoContactEnd{NoContactEndKind::bound, c_.lambda(b.zl), std::abs(c_.lambda(b.zl) - c_.lambda(b.zr)), orbit.z, "",
                        belt_stops ? "the end of the valid set: at V = 0 an unforced scene's belt stops, and nothing moves" : "the bound"};
  }

  // An unforced orbit's section point lies above steady sliding's x*; through the Hopf point
  // (amplitude 0) the family goes on as the same cycles seen from their other turning point.
  bool hopf_side(const Eigen::VectorXd& zeta) {
    Parameters p = c_.system().parameters();
    p.set(o_.param, c_.lambda(zeta));
    if (no_steady_sliding(p)) return true;
    return c_.z(zeta)[0] > steady_sliding(p).x;
  }

  void locate_hopf(const ArcStep& st) {
    ArcBracket b{0.0, st.h, prev_, st.zeta};
    const bool side = hopf_side(prev_);
    b = bisect(tr_, prev_, prev_t_, b, tol_, [&](const Eigen::VectorXd& z) -> std::optional<bool> { return hopf_side(z) == side; },
               [&](const Eigen::VectorXd& l, const Eigen::VectorXd& r) { return std::abs(c_.lambda(l) - c_.lambda(r)); }, o_.tolerance, 1e-15);
    ended_ = true;
    end_.kind = NoContactEndKind::hopf;
    end_.value = 0.5 * (c_.lambda(b.zl) + c_.lambda(b.zr));
    end_.bracket = std::abs(c_.lambda(b.zl) - c_.lambda(b.zr));
    end_.z = c_.z(b.zl);
    end_.beyond = "sliding";
    end_.detail = "the cycle shrinks onto steady sliding";
    // Newton's system is singular at amplitude 0, so the bisection stops short; the Hopf point
    // itself is where steady sliding's damping vanishes, located on the equilibrium nearby.
    const double lo = std::min(c_.lambda(b.zl), c_.lambda(b.zr)), hi = std::max(c_.lambda(b.zl), c_.lambda(b.zr));
    SlidingOptions so;
    so.param = o_.param;
    // The corrector is ill-conditioned as the amplitude vanishes: the sign change of x0 - x* can
    // be off by about the square of the last amplitude, so the window is generous.
    const double window = 1e-3 * std::max(1.0, std::abs(hi)) + 10.0 * (hi - lo);
    so.from = lo - window;
    so.to = hi + window;
    so.points = 41;
    so.tolerance = o_.tolerance;
    for (const SlidingEvent& e : continue_sliding(c_.system().parameters(), so).events)
      if (e.kind == SlidingEventKind::hopf) {
        end_.value = e.value;
        end_.bracket = e.bracket;
        end_.detail = "the cycle shrinks onto steady sliding at its Hopf point (" + e.detail + ")";
        end_.without_flow = true;
        break;
      }
  }

  // The first touch of y = V between the previous point (off it) and this one.
  void locate_grazing(const ArcStep& st) {
    ArcBracket b{0.0, st.h, prev_, st.zeta};
    b = bisect(tr_, prev_, prev_t_, b, tol_,
               [&](const Eigen::VectorXd& z) -> std::optional<bool> { return c_.describe(z).closest.g > 0.0; },
               [&](const Eigen::VectorXd& l, const Eigen::VectorXd& r) { return std::abs(c_.lambda(l) - c_.lambda(r)); }, o_.tolerance, 1e-15);
    double lam_l = c_.lambda(b.zl), lam_r = c_.lambda(b.zr);
    Eigen::Vector2d zl = c_.z(b.zl);
    // Where the arclength corrector gave up (its bordered system is tighter than the orbit's),
    // bisect in the parameter itself, solving the orbit at each value from its neighbour.
    while (std::abs(lam_r - lam_l) > o_.tolerance) {
      const double mid = 0.5 * (lam_l + lam_r);
      const std::optional<NoContactOrbit> m = solve_at(mid, zl);
      if (!m) break;
      if (m->ok()) lam_l = mid, zl = m->z;
      else lam_r = mid;
    }
    c_.at(lam_l);
    const NoContactOrbit orbit = describe_no_contact(c_.system(), zl);
    pts_.push_back(NoContactPoint{lam_l, orbit});
    ended_ = true;
    end_.kind = NoContactEndKind::grazing;
    end_.value = lam_l;
    end_.bracket = std::abs(lam_r - lam_l);
    end_.z = orbit.z;
    end_.beyond = orbit.domain == 2 ? "20" : "10";
    end_.detail = "the orbit touches y = V at x = " + number_text(orbit.closest.x) + " (closest approach " + number_text(orbit.closest.g) + ")";
  }

  // The orbit at parameter value λ by Newton from z (nullopt when it does not converge).
  std::optional<NoContactOrbit> solve_at(double lambda, const Eigen::Vector2d& z) {
    Parameters p = c_.system().parameters();
    p.set(o_.param, lambda);
    if (!p.is_valid(nullptr)) return std::nullopt;
    NoContactOptions no;
    no.domain = c_.system().domain();
    no.periods = c_.system().periods();
    no.guess = z;
    no.tolerance = tol_;
    NoContactOrbit o = solve_no_contact(p, no);
    if (o.status == NoContactStatus::not_converged) return std::nullopt;
    return o;
  }

  NoContactCurve& c_;
  ArclengthTracker& tr_;
  const NoContactBranchOptions& o_;
  std::vector<NoContactPoint>& pts_;
  Eigen::VectorXd prev_, prev_t_;
  double tol_ = 1e-11;
  double max_amplitude_ = 0.0;
  bool ended_ = false;
  NoContactEnd end_;
};

}  // namespace

NoContactBranch continue_no_contact(const NoContactSystem& sys, const Eigen::Vector2d& z0, const NoContactBranchOptions& given) {
  std::string why;
  if (!given.is_valid(&why)) throw InputError(why);
  // An unforced branch in V stays on its side of V = 0, where the belt stops.
  NoContactBranchOptions o = given;
  const double v = sys.parameters().V;
  if (sys.autonomous() && o.param == Param::V && v > 0.0 && !(o.lower_bound && *o.lower_bound >= 0.0)) o.lower_bound = 0.0;
  if (sys.autonomous() && o.param == Param::V && v < 0.0 && !(o.upper_bound && *o.upper_bound <= 0.0)) o.upper_bound = 0.0;
  if (sys.autonomous() && (o.param == Param::omega || o.param == Param::A0))
    throw InputError("NM: the continued parameter " + std::string(param_name(o.param)) + " on an unforced scene (A0 = 0): continue in V, s, vs, d, c, ...");
  NoContactBranch br;
  br.param = o.param;
  br.domain = sys.domain();
  NoContactCurve curve(sys, o.param);
  const double lambda0 = sys.parameters().get(o.param);
  const NoContactOrbit start = describe_no_contact(sys, z0);
  if (!start.ok()) {
    br.reason = start.reason;
    return br;
  }
  CorrectorOptions co;
  ArclengthTracker tr(curve, co);
  const Eigen::VectorXd zeta0 = curve.scaled(z0, lambda0);
  Eigen::VectorXd t;
  if (!tr.tangent(zeta0, Eigen::Vector3d(0.0, 0.0, 1.0), t)) {
    br.reason = "no tangent at the start: the NM equations are singular there";
    return br;
  }
  if (t[2] < 0.0) t = -t;
  br.ok = true;
  std::vector<NoContactPoint> down, up;
  br.ends.push_back(NoContactTrace(curve, tr, o, down).run(zeta0, -t, start.amplitude));
  curve.at(lambda0);
  if (br.ends.back().kind != NoContactEndKind::observer)
    br.ends.push_back(NoContactTrace(curve, tr, o, up).run(zeta0, t, start.amplitude));
  for (auto it = down.rbegin(); it != down.rend(); ++it) br.points.push_back(*it);
  br.points.push_back(NoContactPoint{lambda0, start});
  br.points.insert(br.points.end(), up.begin(), up.end());
  return br;
}

std::optional<double> no_contact_end_flow_error(const NoContactSystem& sys, const NoContactBranch& b, std::size_t end,
                                                 double rtol) {
  const Parameters& p = sys.parameters();
  if (!p.numeric(b.domain) || end >= b.ends.size() || b.points.size() < 2) return std::nullopt;
  const NoContactEnd& e = b.ends[end];
  if (e.kind != NoContactEndKind::grazing) return std::nullopt;
  const bool up = end == 1;
  const NoContactPoint& next = up ? b.points[b.points.size() - 2] : b.points[1];
  Parameters q = p;
  q.set(b.param, next.value);
  q.flow.rtol = rtol;
  NoContactOptions no;
  no.domain = b.domain;
  no.periods = sys.periods();
  no.guess = next.orbit.z;
  const NoContactOrbit start = solve_no_contact(q, no);
  if (!start.ok()) return std::nullopt;
  NoContactBranchOptions bo;
  bo.param = b.param;
  (up ? bo.lower_bound : bo.upper_bound) = next.value;  // the other way ends at once
  bo.max_steps = 200;
  const NoContactBranch r = continue_no_contact(NoContactSystem(q, b.domain, sys.periods()), start.z, bo);
  if (!r.ok || r.ends.size() <= end || r.ends[end].kind != e.kind) return std::nullopt;
  return std::abs(r.ends[end].value - e.value);
}

}  // namespace stickslip
