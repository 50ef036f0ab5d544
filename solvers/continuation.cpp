#include "stickslip/continuation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stickslip/arclength.hpp"
#include "stickslip/error.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

bool ContinuationOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "continue: " + m;
    return false;
  };
  auto text = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("the event tolerance " + text(tolerance) + " must be in (0, 1)");
  if (tolerance < kEventToleranceFloor)
    return fail("the event tolerance " + text(tolerance) + " is below " + text(kEventToleranceFloor) +
                ", the floor double precision can deliver (a parameter near 100 is resolved to 1.4e-14, and corrected points to rounding)");
  if (!(corrector_tolerance > 0.0 && corrector_tolerance < 1e-3)) return fail("the corrector tolerance " + text(corrector_tolerance) + " must be in (0, 1e-3)");
  if (corrector_tolerance < kResidualToleranceFloor)
    return fail("the corrector tolerance " + text(corrector_tolerance) + " is below " + text(kResidualToleranceFloor) +
                ", the floor of a scaled residual in double precision");
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step && std::isfinite(max_step)))
    return fail("steps must satisfy 0 < min step <= initial step <= max step");
  if (!(max_angle > 0.0 && max_angle < 1.5)) return fail("the maximum angle " + text(max_angle) + " must be in (0, 1.5) radians");
  if (max_corrector_iterations < 2 || max_corrector_iterations > 100) return fail("corrector iterations " + std::to_string(max_corrector_iterations) + " must be in [2, 100]");
  if (target_iterations < 1 || target_iterations >= max_corrector_iterations) return fail("target iterations must be in [1, max corrector iterations)");
  if (max_steps < 1) return fail("max steps " + std::to_string(max_steps) + " must be positive");
  for (const auto& bound : {lower_bound, upper_bound})
    if (bound && !std::isfinite(*bound)) return fail("the bound " + text(*bound) + " must be a finite number");
  if (lower_bound && upper_bound && !(*lower_bound < *upper_bound)) return fail("the lower bound must be below the upper bound");
  return true;
}

double Branch::low() const {
  double v = INFINITY;
  for (const auto& p : points) v = std::min(v, p.value);
  return v;
}
double Branch::high() const {
  double v = -INFINITY;
  for (const auto& p : points) v = std::max(v, p.value);
  return v;
}

const BranchEnd* Branch::end(Direction d) const {
  for (const BranchEnd& e : ends)
    if (e.direction == d) return &e;
  return nullptr;
}

std::string_view end_name(const BranchEnd& e) {
  switch (e.cause) {
    case BranchEndCause::event: return event_kind_name(e.event.kind);
    case BranchEndCause::observer: return "stopped";
    case BranchEndCause::min_step: return "min-step";
    case BranchEndCause::corrector: return "corrector-failure";
    case BranchEndCause::step_limit: return "step-limit";
    case BranchEndCause::no_start: return "no-start";
  }
  return "?";
}

std::string BranchEnd::brief() const {
  std::ostringstream os;
  os.precision(15);
  os << (direction == Direction::up ? "up" : "down") << ": " << end_name(*this) << " at " << param_name(param)
     << " = " << event.value;
  if (!event.detail.empty()) os << " (" << event.detail << ")";
  if (event.next) os << " -> " << event.next->str();
  return os.str();
}

std::string ContinuationSummary::brief_report() const {
  std::ostringstream os;
  os << steps << " steps (" << rejected << " rejected), " << corrector_iterations << " corrector iterations, "
     << event_solves << " corrections locating events, ";
  os.precision(3);
  os << time_ms << " ms";
  return os.str();
}

namespace {

constexpr const char* kBeltStops = "the end of the valid set: at V = 0 an unforced scene's belt stops, and nothing moves";

// An unforced branch in V stays on its side of V = 0 (the valid set's end): the bound there.
ContinuationOptions within_valid_set(const EquationSystem& sys, ContinuationOptions o) {
  const double v = sys.parameters().V;
  if (!sys.autonomous() || o.param != Param::V || v == 0.0) return o;
  if (v > 0.0 && !(o.lower_bound && *o.lower_bound >= 0.0)) o.lower_bound = 0.0;
  if (v < 0.0 && !(o.upper_bound && *o.upper_bound <= 0.0)) o.upper_bound = 0.0;
  return o;
}

// The branch as a weighted curve: ζ = z / w, z = (u, λ), w the displacement scale for x, 1 for
// phases, the start value's size for λ. It also evaluates the watched event functions: the
// monitor's, then the two bounds of the parameter.
class BranchCurve final : public WeightedCurve {
 public:
  BranchCurve(const EquationSystem& sys, const ContinuationOptions& o)
      : sys_(sys), param_(o.param), lower_(o.lower_bound), upper_(o.upper_bound), monitor_(sys.structure()) {
    const std::size_t n = sys.maps();
    const auto m = static_cast<Eigen::Index>(sys.size());
    w_.setOnes(m + 1);  // phases, and an autonomous orbit's phase length Θ, in their own units
    for (std::size_t k = 0; k < n; ++k) w_[2 * k] = sys.displacement_scale();
    w_[m] = std::max(std::abs(sys.parameters().get(o.param)), 1.0);
    functions_ = monitor_.functions();
    const bool belt = sys.autonomous() && o.param == Param::V;
    belt_stops_[0] = belt && lower_ == 0.0;
    belt_stops_[1] = belt && upper_ == 0.0;
    functions_.push_back(event_function(sys.structure(), EventKind::range_end, 0, belt_stops_[0] ? kBeltStops : "the lower bound"));
    functions_.push_back(event_function(sys.structure(), EventKind::range_end, 0, belt_stops_[1] ? kBeltStops : "the upper bound"));
  }
  // Whether watched function i is the valid set's end, which no point of the branch may pass.
  bool valid_set_end(std::size_t i) const { return i >= structural() && belt_stops_[i - structural()]; }

  Eigen::Index size() const override { return w_.size(); }
  std::size_t structural() const { return monitor_.functions().size(); }  // the bounds come after these
  const std::vector<EventFunction>& functions() const { return functions_; }

  Eigen::VectorXd scaled(const Eigen::VectorXd& u, double lambda) const {
    Eigen::VectorXd z(w_.size());
    z.head(w_.size() - 1) = u;
    z[w_.size() - 1] = lambda;
    return z.cwiseQuotient(w_);
  }
  Eigen::VectorXd unknowns(const Eigen::VectorXd& zeta) const { return zeta.head(w_.size() - 1).cwiseProduct(w_.head(w_.size() - 1)); }
  double lambda(const Eigen::VectorXd& zeta) const { return zeta[w_.size() - 1] * w_[w_.size() - 1]; }

  // The system at λ; false when λ leaves the valid parameters (set_parameters validates them).
  // The corrector's last evaluation, the tangent and the events share one point: set once.
  bool at(double lambda) {
    if (lambda == at_) return valid_;
    at_ = lambda;
    Parameters p = sys_.parameters();
    p.set(param_, lambda);
    return valid_ = sys_.try_set_parameters(p, false);
  }
  const EquationSystem& system() const { return sys_; }
  // The period in time of unknowns u at parameter value λ.
  double period(double lambda, const Eigen::VectorXd& u) const {
    const double omega = param_ == Param::omega ? lambda : sys_.parameters().omega;
    const double theta = sys_.autonomous() ? u[u.size() - 1] : 2.0 * M_PI * sys_.structure().periods();
    return theta / omega;
  }
  Stability stability_at(const Eigen::VectorXd& zeta) {
    at(lambda(zeta));
    if (const Eigen::MatrixXd* J = jacobian_at(zeta)) return stability_from_jacobian(*J, sys_.maps(), sys_.autonomous());
    return stability(sys_, unknowns(zeta));
  }

  // H and [H_u diag(w_u), H_λ w_λ] at ζ.
  bool evaluate(const Eigen::VectorXd& zeta, Eigen::VectorXd& H, Eigen::MatrixXd* J) override {
    if (!at(lambda(zeta))) return false;
    const Eigen::VectorXd u = unknowns(zeta);
    const Eigen::Index m = static_cast<Eigen::Index>(sys_.size());
    if (!J) {
      sys_.residual(u, H);
      return H.allFinite();
    }
    Eigen::MatrixXd Ju;
    Eigen::VectorXd col;
    sys_.jacobian(u, H, Ju, param_, col);
    // Kept for the stability at this point, where its blocks are the maps' own: exact flows (the
    // numeric ones' one-pass Jacobian differs from map_jacobian's in its last bits) and two or
    // more maps (one map's two blocks overlap).
    last_zeta_ = zeta;
    has_last_ = sys_.maps() >= 2 && !sys_.flows().numeric(1) && !sys_.flows().numeric(2);
    if (has_last_) last_Ju_ = Ju;
    J->resize(m, m + 1);
    J->leftCols(m) = Ju * w_.head(m).asDiagonal();
    J->col(m) = col * w_[m];
    return H.allFinite() && J->allFinite();
  }

  // The watched functions' values at ζ with tangent t; `st` receives the stability on the way.
  bool events(const Eigen::VectorXd& zeta, const Eigen::VectorXd& t, Eigen::VectorXd& g, Stability* st) {
    if (!at(lambda(zeta))) return false;
    Eigen::VectorXd e;
    const Stability known = stability_at(zeta);
    monitor_.evaluate(sys_, unknowns(zeta), t[t.size() - 1], e, st, &known);
    const double l = lambda(zeta);
    g.resize(e.size() + 2);
    g.head(e.size()) = e;
    g[e.size()] = lower_ ? (l - *lower_) / w_[w_.size() - 1] : 1.0;
    g[e.size() + 1] = upper_ ? (*upper_ - l) / w_[w_.size() - 1] : 1.0;
    return g.allFinite();
  }
  // Watched function i alone at ζ (g[i] of events()), with the tangent's parameter component.
  bool event(const Eigen::VectorXd& zeta, double tangent_lambda, std::size_t i, double& g) {
    if (!at(lambda(zeta))) return false;
    const std::size_t n = structural();
    const double l = lambda(zeta);
    if (i < n)
      g = monitor_.evaluate_one(sys_, unknowns(zeta), tangent_lambda, i);
    else if (i == n)
      g = lower_ ? (l - *lower_) / w_[w_.size() - 1] : 1.0;
    else
      g = upper_ ? (*upper_ - l) / w_[w_.size() - 1] : 1.0;
    return std::isfinite(g);
  }

 private:
  // The system's Jacobian at ζ, when the last one evaluated was there and can give the stability.
  const Eigen::MatrixXd* jacobian_at(const Eigen::VectorXd& zeta) const {
    return has_last_ && last_zeta_.size() == zeta.size() && (last_zeta_.array() == zeta.array()).all() ? &last_Ju_ : nullptr;
  }

  EquationSystem sys_;
  Param param_;
  bool has_last_ = false;
  Eigen::VectorXd last_zeta_;
  Eigen::MatrixXd last_Ju_;
  double at_ = NAN;  // the parameter sys_ was last set to, and whether that was valid
  bool valid_ = false;
  std::optional<double> lower_, upper_;
  bool belt_stops_[2] = {false, false};
  EventMonitor monitor_;
  Eigen::VectorXd w_;
  std::vector<EventFunction> functions_;
};

// A zero of watched function `function` at arclength s from the step's start.
struct Located {
  double s = 0.0;
  Eigen::VectorXd zeta;
  std::size_t function = 0;
  double bracket = 0.0;
};

// One direction of a branch: walks from the start, locates the events of each step, records the
// local bifurcations passed, and ends at the first structural event.
class Trace {
 public:
  Trace(BranchCurve& curve, ArclengthTracker& tracker, const ContinuationOptions& o, Direction dir,
        std::vector<BranchPoint>& points, std::vector<Event>& events)
      : c_(curve), tr_(tracker), o_(o), points_(points), events_(events) {
    end_.direction = dir;
    end_.param = o.param;
    // Events are located on points more accurate than the branch's, so that the parameter is
    // good to its tolerance.
    locate_tol_ = std::min(o.corrector_tolerance, 1e-14);
  }

  // From a start on an event (on_event) the first step may turn by more than the angle limit:
  // the solution curve can have a corner there (a segment of zero length), its tangent one-sided.
  BranchEnd run(const Eigen::VectorXd& zeta0, const Eigen::VectorXd& t0, ContinuationSummary& summary, bool on_event = false);
  // The direction ends where it starts: the event of watched function i (zero there) ends the
  // structure this way; located to `bracket`.
  BranchEnd end_at_start(const Eigen::VectorXd& zeta0, std::size_t i, double bracket);

 private:
  bool admit(ArcStep& st) { return c_.events(st.zeta, st.tangent, g_new_, &st_new_); }
  bool point_at(const Eigen::VectorXd& ta, double s, Eigen::VectorXd& z);
  Control on_step(const ArcStep& st);
  std::optional<Located> locate(const Eigen::VectorXd& ta, double h, std::size_t i, double ga, double gb);
  std::vector<Located> sign_changes(const ArcStep& st);
  void bounds_hidden_by_fold(std::vector<Located>& found);
  const Located* terminal_event(const std::vector<Located>& found) const;
  void record_passed_bifurcations(const std::vector<Located>& found, const Located* stop);
  bool at_fold(const std::vector<Located>& found, double lambda) const;
  void end_at(const Located& stop);
  bool end_if_inadmissible(const ArcStep& st);
  void finish(EventKind k, const Eigen::VectorXd& z, std::string detail);
  void record_end(double s);
  void confirm_no_contact_beyond(double side);

  BranchCurve& c_;
  ArclengthTracker& tr_;
  const ContinuationOptions& o_;
  std::vector<BranchPoint>& points_;
  std::vector<Event>& events_;
  double locate_tol_;
  BranchEnd end_;
  Eigen::VectorXd zeta_, t_, g_, g_new_;  // the last accepted point, its tangent and event values
  Stability st_new_;
  std::chrono::steady_clock::time_point last_news_ = std::chrono::steady_clock::now();
  bool first_from_event_ = false;  // the first step from a start on an event
};

void Trace::finish(EventKind k, const Eigen::VectorXd& z, std::string detail) {
  end_.event.kind = k;
  end_.event.value = c_.lambda(z);
  end_.event.unknowns = c_.unknowns(z);
  end_.event.detail = std::move(detail);
  end_.event.direction = end_.direction;
}

// The end point joins the branch, and its event the branch's events. At a structural event the
// orbit holds a segment of zero length (or a tangency) where DP is a degenerate 0/0 limit that
// rounding sends anywhere: the end takes the limit from inside the branch instead, DP
// extrapolated linearly from two points just before it (at s - δ and s - 2δ, δ = 1e-4 s).
void Trace::record_end(double s) {
  Stability st = c_.stability_at(c_.scaled(end_.event.unknowns, end_.event.value));
  if (end_.event.kind != EventKind::range_end && s > 0.0) {
    Eigen::VectorXd z1, z2;
    const double delta = 1e-4 * s;
    if (point_at(t_, s - delta, z1) && point_at(t_, s - 2.0 * delta, z2)) {
      const Eigen::Matrix2d DP = 2.0 * c_.stability_at(z1).DP - c_.stability_at(z2).DP;
      if (DP.allFinite()) st = stability_of(DP, c_.system().autonomous());
    }
  }
  points_.push_back(BranchPoint{end_.event.value, end_.event.unknowns, st});
  points_.back().period = c_.period(points_.back().value, points_.back().unknowns);
  events_.push_back(end_.event);
}

BranchEnd Trace::run(const Eigen::VectorXd& zeta0, const Eigen::VectorXd& t0, ContinuationSummary& summary, bool on_event) {
  zeta_ = zeta0;
  t_ = t0;
  Stability st;
  if (!c_.events(zeta_, t_, g_, &st)) {
    end_.event.kind = EventKind::range_end;
    end_.event.detail = "the event functions cannot be evaluated at the start";
    end_.cause = BranchEndCause::no_start;
    return end_;
  }
  StepControl control;
  control.initial = o_.initial_step;
  control.min = o_.min_step;
  control.max = o_.max_step;
  control.max_angle = o_.max_angle;
  if (on_event) control.first_max_angle = 1.5;
  first_from_event_ = on_event;
  // Ceres's Levenberg-Marquardt takes several iterations where Newton takes one.
  const bool ceres = o_.corrector == SolverKind::ceres;
  control.target_iterations = o_.target_iterations * (ceres ? 4 : 1);
  control.slack = ceres ? 4 : 1;
  WalkCounts counts;
  const WalkEnd why = walk(
      tr_, control, zeta_, t_, o_.max_steps, o_.corrector_tolerance, [this](ArcStep& s) { return admit(s); },
      [this](const ArcStep& s) { return on_step(s); }, &counts);
  summary.steps += counts.accepted;
  summary.rejected += counts.rejected;
  switch (why) {
    case WalkEnd::stopped: break;
    case WalkEnd::min_step:
      end_.cause = BranchEndCause::min_step;
      finish(EventKind::range_end, zeta_, "the step fell below the minimum (the branch turns too sharply)");
      break;
    case WalkEnd::corrector:
      end_.cause = BranchEndCause::corrector;
      finish(EventKind::range_end, zeta_, "the corrector fails: the parameter leaves the valid set or the equations are singular");
      break;
    case WalkEnd::step_limit:
      end_.cause = BranchEndCause::step_limit;
      finish(EventKind::range_end, zeta_, "the step limit was reached");
      break;
  }
  return end_;
}

// An accepted step: its events, then the point itself.
Control Trace::on_step(const ArcStep& st) {
  std::vector<Located> found = sign_changes(st);
  first_from_event_ = false;
  bounds_hidden_by_fold(found);
  std::sort(found.begin(), found.end(), [](const Located& a, const Located& b) { return a.s < b.s; });
  const Located* stop = terminal_event(found);
  if (stop) static_cast<EventFunction&>(end_.event) = c_.functions()[stop->function];
  record_passed_bifurcations(found, stop);
  if (stop) {
    end_at(*stop);
    return Control::stop;
  }
  if (end_if_inadmissible(st)) return Control::stop;
  points_.push_back(BranchPoint{c_.lambda(st.zeta), c_.unknowns(st.zeta), st_new_});
  points_.back().period = c_.period(points_.back().value, points_.back().unknowns);
  zeta_ = st.zeta;
  t_ = st.tangent;
  g_ = g_new_;
  const bool watched = o_.on_point && o_.on_point(points_.back()) == Control::stop;
  const auto now = std::chrono::steady_clock::now();
  bool stopped = watched;
  if (o_.progress && now - last_news_ > std::chrono::milliseconds(50)) {
    last_news_ = now;
    std::ostringstream news;
    news.precision(10);
    news << param_name(o_.param) << " = " << points_.back().value << ", " << points_.size() << " points";
    stopped = stop_requested(o_.progress, NAN, news.str()) || stopped;
  }
  if (!stopped) return Control::go;
  end_.cause = BranchEndCause::observer;
  finish(EventKind::range_end, zeta_, "stopped by the caller's observer");
  return Control::stop;
}

// The branch point at arclength s from the last accepted point along ta, corrected to rounding
// (locate_tol_); where the equations are nearly singular (a fold that is also an end, a segment
// of zero length) rounding stops Newton short of it, and the branch's own tolerance is taken.
bool Trace::point_at(const Eigen::VectorXd& ta, double s, Eigen::VectorXd& z) {
  return tr_.point_at(zeta_, ta, s, locate_tol_, z) || tr_.point_at(zeta_, ta, s, o_.corrector_tolerance, z);
}

// The zero of watched function i between s = 0 (value ga) and s = h (value gb), by the Illinois
// variant of regula falsi on corrected branch points.
std::optional<Located> Trace::locate(const Eigen::VectorXd& ta, double h, std::size_t i, double ga, double gb) {
  double sl = 0.0, sr = h, gl = ga, gr = gb;
  Eigen::VectorXd zl = zeta_, zr, z;
  if (!point_at(ta, h, zr)) return std::nullopt;
  int side = 0;
  Located out;
  out.function = i;
  for (int it = 0; it < 200; ++it) {
    const double bracket = std::abs(c_.lambda(zr) - c_.lambda(zl));
    if (bracket <= o_.tolerance || sr - sl <= 1e-15 * h) {
      // The closer side, but never beyond the valid set's end (its function is positive inside).
      const bool left = c_.valid_set_end(i) ? gl > 0.0 : std::abs(gl) < std::abs(gr);
      out.s = left ? sl : sr;
      out.zeta = left ? zl : zr;
      out.bracket = bracket;
      return out;
    }
    double s = sr - gr * (sr - sl) / (gr - gl);
    if (!(s > sl && s < sr)) s = 0.5 * (sl + sr);
    // Only corrected points count: where the corrector fails, try the bracket's middle instead.
    if (!point_at(ta, s, z)) {
      s = 0.5 * (sl + sr);
      if (!point_at(ta, s, z)) return std::nullopt;
    }
    // Only function i is evaluated; the tangent only where it is the function (a fold).
    Eigen::VectorXd t;
    const bool fold = c_.functions()[i].kind == EventKind::fold;
    if (fold && !tr_.tangent(z, ta, t)) return std::nullopt;
    double gs = 0.0;
    if (!c_.event(z, fold ? t[t.size() - 1] : 0.0, i, gs)) return std::nullopt;
    if ((gs > 0.0) == (gl > 0.0)) {
      sl = s, gl = gs, zl = z;
      if (side == -1) gr *= 0.5;
      side = -1;
    } else {
      sr = s, gr = gs, zr = z;
      if (side == 1) gl *= 0.5;
      side = 1;
    }
  }
  out.s = sr;
  out.zeta = zr;
  out.bracket = std::abs(c_.lambda(zr) - c_.lambda(zl));
  return out;
}

// Every watched function whose trigger fires over the step, located.
std::vector<Located> Trace::sign_changes(const ArcStep& st) {
  std::vector<Located> found;
  for (Eigen::Index i = 0; i < g_new_.size(); ++i) {
    const EventFunction& f = c_.functions()[static_cast<std::size_t>(i)];
    // At a start on an event the tangent and DP are the corner's, not the branch's (record_end):
    // the bifurcation tests' first values are not the branch's.
    if (!f.triggered(g_[i], g_new_[i]) || (first_from_event_ && !is_terminal(f.kind))) continue;
    if (auto l = locate(t_, st.h, static_cast<std::size_t>(i), g_[i], g_new_[i])) found.push_back(*l);
  }
  return found;
}

// A step over a fold can cross a bound twice and so hide it; an event located beyond a bound
// reveals it: the bound lies between the step's start and that event.
void Trace::bounds_hidden_by_fold(std::vector<Located>& found) {
  const std::size_t nf = c_.structural();
  for (std::size_t j = 0, m = found.size(); j < m; ++j) {
    const double lam = c_.lambda(found[j].zeta);
    const bool below = o_.lower_bound && lam < *o_.lower_bound, above = o_.upper_bound && lam > *o_.upper_bound;
    if (!below && !above) continue;
    const std::size_t fi = below ? nf : nf + 1;
    Eigen::VectorXd tj, gj;
    if (tr_.tangent(found[j].zeta, t_, tj) && c_.events(found[j].zeta, tj, gj, nullptr))
      if (auto l = locate(t_, found[j].s, fi, g_[static_cast<Eigen::Index>(fi)], gj[static_cast<Eigen::Index>(fi)]))
        found.push_back(*l);
  }
}

// The structural event first along the arclength ends the branch; others within the tolerance
// of it in the parameter compete by priority (a vanishing stick and the stick start losing its
// margin are the same event, say), and the valid set's end wins over all.
const Located* Trace::terminal_event(const std::vector<Located>& found) const {
  const Located* stop = nullptr;
  for (const Located& l : found) {
    const EventKind k = c_.functions()[l.function].kind;
    if (!is_terminal(k)) continue;
    // Beyond a bound the branch has already ended (at the bound, found too): no event there ends it.
    const double lam = c_.lambda(l.zeta);
    if (k != EventKind::range_end && ((o_.lower_bound && lam < *o_.lower_bound) || (o_.upper_bound && lam > *o_.upper_bound))) continue;
    if (!stop) {
      stop = &l;
      continue;
    }
    const bool same = std::abs(c_.lambda(l.zeta) - c_.lambda(stop->zeta)) <= 10.0 * o_.tolerance;
    // Where the belt stops nothing moves: an event there (a flight grazing at V = 1e-15) is that end.
    if (!same || c_.valid_set_end(stop->function)) continue;
    if (c_.valid_set_end(l.function) || event_priority(k) < event_priority(c_.functions()[stop->function].kind)) stop = &l;
  }
  return stop;
}

bool Trace::at_fold(const std::vector<Located>& found, double lambda) const {
  return std::any_of(found.begin(), found.end(), [&](const Located& q) {
    return c_.functions()[q.function].kind == EventKind::fold &&
           std::abs(c_.lambda(q.zeta) - lambda) <= 1e3 * o_.tolerance + 1e-9 * std::abs(lambda);
  });
}

// The local bifurcations passed before the terminal event are recorded and continued through.
// One at the terminal event itself belongs to it (a grazing's new branch folds where its stick
// is born).
void Trace::record_passed_bifurcations(const std::vector<Located>& found, const Located* stop) {
  for (const Located& l : found) {
    const EventFunction& f = c_.functions()[l.function];
    if (is_terminal(f.kind) || (stop && l.s > stop->s)) continue;
    const double lam = c_.lambda(l.zeta);
    if (stop && std::abs(lam - c_.lambda(stop->zeta)) <= 1e-7 * (1.0 + std::abs(lam))) continue;
    const Stability sl = c_.stability_at(l.zeta);
    if (f.kind == EventKind::neimark_sacker && std::abs(sl.DP.trace()) >= 2.0) continue;  // a neutral saddle
    if (f.kind == EventKind::saddle_node && at_fold(found, lam)) continue;  // the fold's own eigenvalue +1
    Event e;
    static_cast<EventFunction&>(e) = f;
    e.value = lam;
    e.bracket = l.bracket;
    e.unknowns = c_.unknowns(l.zeta);
    e.direction = end_.direction;
    if (f.kind == EventKind::fold)
      if (const auto root = doubling_of_root(c_.system(), e.unknowns)) {
        e.kind = EventKind::period_doubling;
        e.detail = "the period doubling of " + root->describe() + ", where this doubled orbit is born (its branch turns back)";
        e.next.reset();
      }
    events_.push_back(e);
    points_.push_back(BranchPoint{lam, e.unknowns, sl, true});  // the branch passes through it
    points_.back().period = c_.period(lam, e.unknowns);
  }
}

// A vanished segment that leaves one lone flight names NM beyond only if the lone flight's domain
// has an orbit off y = V just beyond. It need not: where that domain is undamped and resonant with
// the excitation (√c = kΩ) a continuum of free flights meets the branch, and the stick grows back
// on another branch of the same word instead.
void Trace::confirm_no_contact_beyond(double side) {
  const Structure& s = c_.system().structure();
  const double v = end_.event.value;
  const double step = std::max(1e-7 * std::abs(v), 100.0 * end_.event.bracket);
  const int domain = s.map(end_.event.where + 1);
  auto at = [&](double value) {
    Parameters p = c_.system().parameters();
    p.set(o_.param, value);
    return lone_flight_orbit(p, s, end_.event.where);
  };
  const NoContactOrbit beyond = at(v + side * step);
  if (beyond.ok()) return;
  const std::string where = std::string(param_name(o_.param)) + " = " + number_text(v + side * step, 12);
  // Where NM exists on the branch's own side, the two meet at the grazing of NM and the solution
  // curve turns back as NM (a self-excited cycle's stick vanishing as it detaches from the belt).
  if (at(v - side * step).ok()) {
    end_.event.detail += " (NM continues the solution curve back: its orbit exists on the branch's side, not at " + where + ")";
    return;
  }
  end_.event.beyond_no_contact = false;
  end_.event.detail += " (not NM beyond: at " + where + " " +
                       (beyond.status == NoContactStatus::touches ? "the periodic orbit of Omega" + std::to_string(domain) + "'s flow crosses y = V"
                                                                  : "no periodic orbit of Omega" + std::to_string(domain) + "'s flow was found") +
                       "; the structure beyond is not named)";
}

void Trace::end_at(const Located& stop) {
  end_.event.bracket = stop.bracket;
  const std::string detail = end_.event.detail;
  finish(end_.event.kind, stop.zeta, detail);
  c_.at(end_.event.value);
  if (!continuous_stick_onset(c_.system(), end_.event)) {
    end_.event.next.reset();
    end_.event.detail += " (the stick that begins lasts a finite time: a discontinuous transition, the structure beyond is not named)";
  }
  if (end_.event.beyond_no_contact) confirm_no_contact_beyond(end_.event.value >= c_.lambda(zeta_) ? 1.0 : -1.0);
  record_end(stop.s);
}

BranchEnd Trace::end_at_start(const Eigen::VectorXd& zeta0, std::size_t i, double bracket) {
  zeta_ = zeta0;
  static_cast<EventFunction&>(end_.event) = c_.functions()[i];
  finish(end_.event.kind, zeta0, end_.event.detail + "; at the start: the structure does not extend this way");
  end_.event.bracket = bracket;
  c_.at(end_.event.value);
  if (!continuous_stick_onset(c_.system(), end_.event)) {
    end_.event.next.reset();
    end_.event.detail += " (the stick that begins lasts a finite time: a discontinuous transition, the structure beyond is not named)";
  }
  if (end_.event.beyond_no_contact) confirm_no_contact_beyond(end_.direction == Direction::up ? 1.0 : -1.0);
  events_.push_back(end_.event);  // the start is its point
  return end_;
}

// A structural change that no event function watches: bisect the admissibility itself.
bool Trace::end_if_inadmissible(const ArcStep& st) {
  // The check in margins alone at each point; its words only for the end it finds.
  auto admissible = [&](const Eigen::VectorXd& z) -> std::optional<bool> {
    c_.at(c_.lambda(z));
    return check_admissibility(c_.system(), c_.unknowns(z), AdmissibilityText::none).ok;
  };
  if (*admissible(st.zeta)) return false;
  auto spread = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return std::abs(c_.lambda(b) - c_.lambda(a)); };
  const ArcBracket b = bisect(tr_, zeta_, t_, ArcBracket{0.0, st.h, zeta_, st.zeta}, locate_tol_, admissible, spread,
                              o_.tolerance, 1e-15 * st.h);
  c_.at(c_.lambda(b.zr));
  const Admissibility adm = check_admissibility(c_.system(), c_.unknowns(b.zr));
  const std::string why = adm.reason();
  finish(EventKind::inadmissible, b.zr, why);
  // A flight of a continuous family can begin to return early only through a tangency of y = V
  // inside it: a grazing, though its clearance function missed the sign change (the closest
  // approach, ~1e-10 deep at the bracket, is at the resolution of the step that crossed it).
  // Reported as the grazing it is, with the structure beyond.
  const AdmissibilityCheck* failed = adm.first_failure();
  if (failed && failed->kind == Condition::flight_inside_domain && failed->flight == FlightFailure::early_return)
    for (const EventFunction& f : c_.functions()) {
      if (f.kind != EventKind::grazing || f.at_end || f.at_start || f.where != failed->map) continue;
      const std::string found = f.detail + " (found as its early return: " + why + ")";
      static_cast<EventFunction&>(end_.event) = f;
      end_.event.detail = found;
      break;
    }
  end_.event.bracket = spread(b.zl, b.zr);
  record_end(b.sr);
  return true;
}

// The unstable stretches, from the stability of consecutive points. regular_ends: whether the
// first and the last point are range ends (a bound, a step limit), where DP is regular.
std::vector<std::pair<double, double>> unstable_intervals(const std::vector<BranchPoint>& points, std::array<bool, 2> regular_ends) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].stability.stable) continue;
    const double a = points[i].value;
    std::size_t j = i;
    while (j + 1 < points.size() && !points[j + 1].stability.stable) ++j;
    // An end point alone is the orbit at its terminal event, where a segment of zero length makes
    // DP degenerate: not a stretch of instability. A range end is regular: next to a located
    // bifurcation (read stable, its multipliers on the unit circle to rounding) it is one.
    if (i == j && (i == 0 || i + 1 == points.size())) {
      const bool first = i == 0;
      const bool beside = points.size() > 1 && points[first ? 1 : i - 1].bifurcation;
      if (!(regular_ends[first ? 0 : 1] && beside)) continue;
    }
    // A bifurcation point alone is where an eigenvalue touches the unit circle, not a stretch.
    if (i == j && points[i].bifurcation) continue;
    // A stretch starts and ends at the located bifurcations next to it.
    const double b = j + 1 < points.size() && points[j + 1].bifurcation ? points[j + 1].value : points[j].value;
    const double c = i > 0 && points[i - 1].bifurcation ? points[i - 1].value : a;
    out.emplace_back(std::min(c, b), std::max(c, b));
    i = j;
  }
  return out;
}

// A start on an event (a labelled end of a branch, say) has watched functions at zero. One way
// along the tangent may leave the structure at once: such a function turns negative within the
// event tolerance of the start (a stick's or flight's length, a margin).
struct FirstStep {
  bool taken = false;    // the step was corrected
  double dlambda = 0.0;  // its change of the parameter
  std::optional<std::size_t> leaves{};  // the function whose zero ends the structure this way
  double bracket = 0.0;  // where that zero is, from the start (its linear estimate)
};

// The functions zero at the start: the structural ones (falling) within 1e-6 of 0.
std::vector<std::size_t> zero_at_start(BranchCurve& c, const Eigen::VectorXd& zeta0, const Eigen::VectorXd& t, Eigen::VectorXd& g0) {
  std::vector<std::size_t> out;
  if (!c.events(zeta0, t, g0, nullptr)) return out;
  for (std::size_t i = 0; i < c.structural(); ++i)
    if (c.functions()[i].trigger == Trigger::falling && std::abs(g0[static_cast<Eigen::Index>(i)]) < 1e-6) out.push_back(i);
  return out;
}

FirstStep first_step(BranchCurve& c, ArclengthTracker& tr, const Eigen::VectorXd& zeta0, const Eigen::VectorXd& t,
                     const Eigen::VectorXd& g0, const std::vector<std::size_t>& zero, const ContinuationOptions& o) {
  FirstStep f;
  Eigen::VectorXd z, tz, g1;
  if (!tr.point_at(zeta0, t, o.initial_step, o.corrector_tolerance, z) || !tr.tangent(z, t, tz) || !c.events(z, tz, g1, nullptr))
    return f;
  f.taken = true;
  const double l0 = c.lambda(zeta0);
  f.dlambda = c.lambda(z) - l0;
  for (std::size_t i : zero) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!(g1[k] < 0.0 && g1[k] < g0[k])) continue;
    // Its zero along the step, by linear interpolation: at the start (behind it, or within the
    // tolerance) this way leaves the structure; further on it is an event the trace locates.
    const double at = std::max(0.0, g0[k] / (g0[k] - g1[k])) * std::abs(f.dlambda);
    if (at > o.tolerance) continue;
    if (!f.leaves || event_priority(c.functions()[i].kind) < event_priority(c.functions()[*f.leaves].kind)) {
      f.leaves = i;
      f.bracket = std::max(at, 4e-16 * std::abs(l0));
    }
  }
  return f;
}

}  // namespace

Branch continue_from(const EquationSystem& sys0, const Eigen::VectorXd& u0, const ContinuationOptions& given,
                     const Eigen::VectorXd* hint) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!given.is_valid(&why)) throw InputError(why);
  const ContinuationOptions o = within_valid_set(sys0, given);
  Branch br;
  br.structure = sys0.structure();
  br.param = o.param;
  br.params = sys0.parameters();
  BranchCurve curve(sys0, o);
  CorrectorOptions co;
  co.kind = o.corrector;
  co.ceres = o.ceres;
  co.max_iterations = o.max_corrector_iterations;
  ArclengthTracker tr(curve, co);
  const double lambda0 = sys0.parameters().get(o.param);
  const Eigen::VectorXd zeta0 = curve.scaled(u0, lambda0);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(curve.size());
  e[e.size() - 1] = 1.0;
  Eigen::VectorXd t;
  if (!tr.tangent(zeta0, hint ? *hint : e, t)) {
    br.status = BranchStatus::singular_start;
    br.reason = "no tangent at the start: the equations are singular there";
    return br;
  }
  if (!hint && t[t.size() - 1] < 0.0) t = -t;  // "up" increases the parameter
  br.status = BranchStatus::continued;
  std::vector<BranchPoint> down, up;
  std::vector<Event> ev_down, ev_up;
  curve.at(lambda0);
  BranchPoint start{lambda0, u0, stability(curve.system(), u0)};
  start.period = curve.period(lambda0, u0);
  // Each direction's way along the tangent (down -t, up t); from a start on an event
  // (options.start_on_event) a way that leaves the structure there ends its direction at the
  // start, or, where the other way goes in its direction of the parameter too (a segment
  // vanishing at the turn of its branch, both ways going down, say), takes that way, and the
  // other direction ends there.
  Eigen::VectorXd way[2] = {-t, t};
  std::optional<std::pair<std::size_t, double>> ends_at_start[2];
  Eigen::VectorXd g0;
  const std::vector<std::size_t> zero = hint || !o.start_on_event ? std::vector<std::size_t>{} : zero_at_start(curve, zeta0, t, g0);
  if (!zero.empty()) {
    const FirstStep f[2] = {first_step(curve, tr, zeta0, -t, g0, zero, o), first_step(curve, tr, zeta0, t, g0, zero, o)};
    for (int d = 0; d < 2; ++d) {
      const int other = 1 - d;
      const bool other_serves = !f[other].leaves && f[other].taken && (d == 1 ? f[other].dlambda > 0.0 : f[other].dlambda < 0.0);
      if (f[d].leaves && other_serves) way[d] = way[other];
      else if (f[d].leaves) ends_at_start[d] = std::make_pair(*f[d].leaves, f[d].bracket);
      else if (f[other].leaves && f[d].taken && (d == 1 ? f[d].dlambda < 0.0 : f[d].dlambda > 0.0))
        ends_at_start[d] = std::make_pair(*f[other].leaves, f[other].bracket);
    }
  }
  auto trace = [&](Direction dir, std::vector<BranchPoint>& pts, std::vector<Event>& evs) {
    const int d = dir == Direction::up ? 1 : 0;
    Trace tc(curve, tr, o, dir, pts, evs);
    if (ends_at_start[d]) return tc.end_at_start(zeta0, ends_at_start[d]->first, ends_at_start[d]->second);
    return tc.run(zeta0, way[d], br.summary, !zero.empty());
  };
  if (o.direction != Direction::up) br.ends.push_back(trace(Direction::down, down, ev_down));
  const bool stopped = !br.ends.empty() && br.ends.back().cause == BranchEndCause::observer;
  if (o.direction != Direction::down && !stopped) br.ends.push_back(trace(Direction::up, up, ev_up));
  for (auto it = down.rbegin(); it != down.rend(); ++it) br.points.push_back(*it);
  br.start = br.points.size();
  br.points.push_back(start);
  br.points.insert(br.points.end(), up.begin(), up.end());
  for (auto it = ev_down.rbegin(); it != ev_down.rend(); ++it) br.events.push_back(*it);
  br.events.insert(br.events.end(), ev_up.begin(), ev_up.end());
  // The first point is the down end where the branch went down, the last the up end where it went up.
  auto regular = [&](Direction d) {
    const BranchEnd* e = br.end(d);
    return e && e->event.kind == EventKind::range_end;
  };
  br.unstable = unstable_intervals(br.points, {regular(Direction::down), regular(Direction::up)});
  br.summary.corrector_iterations = tr.corrector_iterations;
  br.summary.event_solves = tr.point_solves;
  br.summary.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return br;
}

Branch continue_branch(const Structure& s, const Parameters& p, const ContinuationOptions& o, const SolveOptions& seed) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  p.validate();
  const double from = p.get(o.param);
  auto text = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  const std::string start = "the start " + std::string(param_name(o.param)) + " = " + text(from);
  if (o.lower_bound && !(*o.lower_bound < from))
    throw InputError("continue: the lower bound " + text(*o.lower_bound) + " must lie below " + start);
  if (o.upper_bound && !(*o.upper_bound > from))
    throw InputError("continue: the upper bound " + text(*o.upper_bound) + " must lie above " + start);
  if (p.A0 == 0.0 && (o.param == Param::omega || o.param == Param::A0))
    throw InputError("continue: the continued parameter " + std::string(param_name(o.param)) +
                     " on an unforced scene (A0 = 0): " + (o.param == Param::omega ? "Omega plays no role there" : "a forced orbit needs a time origin the unforced one does not have") +
                     "; continue in V, s, vs, d, c, ...");
  const Orbit orbit = solve(s, p, seed);
  if (!orbit.ok()) {
    Branch br;
    br.structure = s;
    br.param = o.param;
    br.params = p;
    br.status = BranchStatus::no_orbit;
    std::ostringstream os;
    os.precision(10);
    os << "no admissible orbit of " << s.str() << " at " << param_name(o.param) << " = " << from << ": " << orbit.reason;
    br.reason = os.str();
    return br;
  }
  const EquationSystem sys(s, p);
  return continue_from(sys, orbit.unknowns, o);
}

std::optional<double> end_flow_error(const Branch& b, const BranchEnd& e, double rtol) {
  if (!(b.params.numeric(1) || b.params.numeric(2)) || e.cause != BranchEndCause::event || e.event.kind == EventKind::range_end ||
      b.points.size() < 2)
    return std::nullopt;
  const bool up = e.direction == Direction::up;
  const BranchPoint& next = up ? b.points[b.points.size() - 2] : b.points[1];
  Parameters q = b.params;
  q.set(b.param, next.value);
  q.flow.rtol = rtol;
  ContinuationOptions o;
  o.param = b.param;
  o.direction = e.direction;
  o.max_steps = 200;
  const Branch r = continue_from(EquationSystem(b.structure, q), next.unknowns, o);
  const BranchEnd* again = r.end(e.direction);
  if (!r.ok() || !again || again->cause != BranchEndCause::event || again->event.kind != e.event.kind) return std::nullopt;
  return std::abs(again->event.value - e.event.value);
}

}  // namespace stickslip
