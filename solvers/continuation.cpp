#include "stickslip/continuation.hpp"

#include "stickslip/arclength.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stickslip/error.hpp"

namespace stickslip {

bool ContinuationOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "continue: " + m;
    return false;
  };
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("the event tolerance must be in (0, 1)");
  if (!(corrector_tolerance > 0.0 && corrector_tolerance < 1e-3)) return fail("the corrector tolerance must be in (0, 1e-3)");
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step && std::isfinite(max_step)))
    return fail("steps must satisfy 0 < min step <= initial step <= max step");
  if (!(max_angle > 0.0 && max_angle < 1.5)) return fail("the maximum angle must be in (0, 1.5) radians");
  if (max_corrector_iterations < 2 || max_corrector_iterations > 100) return fail("corrector iterations must be in [2, 100]");
  if (target_iterations < 1 || target_iterations >= max_corrector_iterations) return fail("target iterations must be in [1, max corrector iterations)");
  if (max_steps < 1) return fail("max steps must be positive");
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

std::string BranchEnd::brief(Param p) const {
  std::ostringstream os;
  os.precision(15);
  os << (direction == Direction::up ? "up" : "down") << ": " << event_kind_name(event.kind) << " at " << param_name(p)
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

// The branch in scaled coordinates ζ = z / w, z = (u, λ).
class Tracker {
 public:
  Tracker(const EquationSystem& sys, const ContinuationOptions& o)
      : sys_(sys), o_(o), monitor_(sys.structure()), tolerance_(o.corrector_tolerance) {
    const std::size_t n = sys.maps();
    w_.resize(2 * n + 1);
    for (std::size_t k = 0; k < n; ++k) {
      w_[2 * k] = sys.displacement_scale();
      w_[2 * k + 1] = 1.0;
    }
    const double v = sys.parameters().get(o.param);
    w_[2 * n] = std::max(std::abs(v), 1.0);
  }

  std::size_t size() const { return static_cast<std::size_t>(w_.size()); }
  const EventMonitor& monitor() const { return monitor_; }
  ContinuationSummary summary;

  Eigen::VectorXd scaled(const Eigen::VectorXd& u, double lambda) const {
    Eigen::VectorXd z(w_.size());
    z.head(w_.size() - 1) = u;
    z[w_.size() - 1] = lambda;
    return z.cwiseQuotient(w_);
  }
  Eigen::VectorXd unknowns(const Eigen::VectorXd& zeta) const { return zeta.head(w_.size() - 1).cwiseProduct(w_.head(w_.size() - 1)); }
  double lambda(const Eigen::VectorXd& zeta) const { return zeta[w_.size() - 1] * w_[w_.size() - 1]; }

  // The system at λ; false when λ leaves the valid parameters.
  bool at(double lambda) {
    Parameters p = sys_.parameters();
    p.set(o_.param, lambda);
    if (!p.is_valid(nullptr)) return false;
    sys_.set_parameters(p, false);
    return true;
  }
  const EquationSystem& system() const { return sys_; }

  // H and [H_u diag(w_u), H_λ w_λ] at ζ.
  bool evaluate(const Eigen::VectorXd& zeta, Eigen::VectorXd& H, Eigen::MatrixXd* J) {
    if (!at(lambda(zeta))) return false;
    const Eigen::VectorXd u = unknowns(zeta);
    const Eigen::Index m = static_cast<Eigen::Index>(sys_.size());
    if (!J) {
      sys_.residual(u, H);
      return H.allFinite();
    }
    Eigen::MatrixXd Ju;
    sys_.jacobian(u, H, Ju);
    Eigen::VectorXd col;
    sys_.parameter_column(u, o_.param, col);
    J->resize(m, m + 1);
    J->leftCols(m) = Ju * w_.head(m).asDiagonal();
    J->col(m) = col * w_[m];
    return H.allFinite() && J->allFinite();
  }

  CurveFunction curve() {
    return [this](const Eigen::VectorXd& z, Eigen::VectorXd& H, Eigen::MatrixXd* J) { return evaluate(z, H, J); };
  }

  // The unit tangent at ζ oriented along `previous`.
  bool tangent(const Eigen::VectorXd& zeta, const Eigen::VectorXd& previous, Eigen::VectorXd& t) {
    Eigen::VectorXd H;
    Eigen::MatrixXd J;
    return evaluate(zeta, H, &J) && unit_tangent(J, previous, t);
  }

  // Corrects ζ onto the branch on the hyperplane t·(ζ - ζ_pred) = 0.
  bool correct(Eigen::VectorXd& zeta, const Eigen::VectorXd& pred, const Eigen::VectorXd& t, int* iterations) {
    const CurveFunction F = curve();
    SolverSummary s;
    if (o_.corrector == SolverKind::ceres) {
      // Levenberg-Marquardt needs more iterations than Newton to reach the same tolerance; a wide
      // initial trust region makes its first steps Gauss-Newton steps.
      CeresOptions co = o_.ceres;
      co.initial_trust_region_radius = std::max(co.initial_trust_region_radius, 1e8);
      s = ceres_least_squares(bordered(F, pred, t), zeta, co, tolerance_, 6 * o_.max_corrector_iterations);
    } else {
      NewtonOptions no;
      no.tolerance = tolerance_;
      no.max_iterations = o_.max_corrector_iterations;
      no.min_iterations = 0;
      s = correct_on_hyperplane(F, zeta, pred, t, no);
    }
    summary.corrector_iterations += s.iterations;
    if (iterations) *iterations = s.iterations;
    return s.converged();
  }

  // The branch point at arclength s from (ζa, ta), corrected to rounding: events are located on
  // points more accurate than the branch's, so that the parameter is good to its tolerance.
  bool point_at(const Eigen::VectorXd& za, const Eigen::VectorXd& ta, double s, Eigen::VectorXd& z) {
    const Eigen::VectorXd pred = za + s * ta;
    z = pred;
    ++summary.event_solves;
    const double saved = tolerance_;
    tolerance_ = std::min(tolerance_, 1e-14);
    const bool ok = correct(z, pred, ta, nullptr);
    tolerance_ = saved;
    return ok;
  }

  // Event function values (and the λ bounds, appended) at ζ with tangent t.
  bool events(const Eigen::VectorXd& zeta, const Eigen::VectorXd& t, Eigen::VectorXd& g, Stability* st) {
    if (!at(lambda(zeta))) return false;
    Eigen::VectorXd e;
    monitor_.evaluate(sys_, unknowns(zeta), t[t.size() - 1], e, st);
    const double l = lambda(zeta);
    g.resize(e.size() + 2);
    g.head(e.size()) = e;
    g[e.size()] = o_.lower_bound ? (l - *o_.lower_bound) / w_[w_.size() - 1] : 1.0;
    g[e.size() + 1] = o_.upper_bound ? (*o_.upper_bound - l) / w_[w_.size() - 1] : 1.0;
    return g.allFinite();
  }

 private:
  EquationSystem sys_;
  ContinuationOptions o_;
  EventMonitor monitor_;
  Eigen::VectorXd w_;
  double tolerance_;
};

struct Located {
  double s = 0.0;
  Eigen::VectorXd zeta;
  std::size_t function = 0;
  double bracket = 0.0;
};

// The zero of event function i between s = 0 (value ga) and s = h (value gb), by the Illinois
// variant of regula falsi on corrected branch points.
std::optional<Located> locate(Tracker& tr, const Eigen::VectorXd& za, const Eigen::VectorXd& ta, double h, std::size_t i,
                              double ga, double gb, double tol) {
  double sl = 0.0, sr = h, gl = ga, gr = gb;
  Eigen::VectorXd zl = za, zr, z;
  if (!tr.point_at(za, ta, h, zr)) return std::nullopt;
  int side = 0;
  Located out;
  out.function = i;
  for (int it = 0; it < 200; ++it) {
    const double bracket = std::abs(tr.lambda(zr) - tr.lambda(zl));
    if (bracket <= tol || sr - sl <= 1e-15 * h) {
      out.s = std::abs(gl) < std::abs(gr) ? sl : sr;
      out.zeta = std::abs(gl) < std::abs(gr) ? zl : zr;
      out.bracket = bracket;
      return out;
    }
    double s = sr - gr * (sr - sl) / (gr - gl);
    if (!(s > sl && s < sr)) s = 0.5 * (sl + sr);
    // Only corrected points count: where the corrector fails, try the bracket's middle instead.
    if (!tr.point_at(za, ta, s, z)) {
      s = 0.5 * (sl + sr);
      if (!tr.point_at(za, ta, s, z)) return std::nullopt;
    }
    Eigen::VectorXd t, g;
    if (!tr.tangent(z, ta, t) || !tr.events(z, t, g, nullptr)) return std::nullopt;
    const double gs = g[static_cast<Eigen::Index>(i)];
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
  out.bracket = std::abs(tr.lambda(zr) - tr.lambda(zl));
  return out;
}

// An admissibility failure of a flight that returns to y = V before its end (not one that cannot
// start or does not return at all).
bool margin_is_early_return(const AdmissibilityCheck& c) { return c.detail.find("first returns") != std::string::npos; }

// Priority among terminal events found at the same place: the specific ones first.
int priority(EventKind k) {
  switch (k) {
    case EventKind::flight_vanishing: return 0;
    case EventKind::stick_vanishing: return 1;
    case EventKind::stick_onset: return 2;
    case EventKind::grazing: return 3;
    case EventKind::range_end: return 4;
    default: return 5;
  }
}

// One direction of a branch from (ζ0, t0). Appends points (beyond the start) and events.
BranchEnd trace(Tracker& tr, const Eigen::VectorXd& zeta0, Eigen::VectorXd t, Direction dir,
                const ContinuationOptions& o, std::vector<BranchPoint>& points, std::vector<Event>& events) {
  BranchEnd end;
  end.direction = dir;
  const int sign = dir == Direction::up ? 1 : -1;
  const std::size_t nf = tr.monitor().functions().size();
  Eigen::VectorXd zeta = zeta0, g;
  Stability st;
  if (!tr.events(zeta, t, g, &st)) {
    end.event.kind = EventKind::range_end;
    end.event.detail = "the event functions cannot be evaluated at the start";
    return end;
  }
  double h = o.initial_step;
  auto finish = [&](EventKind k, const Eigen::VectorXd& z, std::string detail) {
    end.event.kind = k;
    end.event.value = tr.lambda(z);
    end.event.unknowns = tr.unknowns(z);
    end.event.detail = std::move(detail);
    end.event.direction = sign;
    return end;
  };
  for (int step = 0; step < o.max_steps; ++step) {
    const Eigen::VectorXd pred = zeta + h * t;
    Eigen::VectorXd znew = pred, tnew, gnew;
    int iters = 0;
    const bool ok = tr.correct(znew, pred, t, &iters) && tr.tangent(znew, t, tnew);
    const double angle = ok ? std::acos(std::clamp(t.dot(tnew), -1.0, 1.0)) : INFINITY;
    Stability stnew;
    if (!ok || angle > o.max_angle || !tr.events(znew, tnew, gnew, &stnew)) {
      ++tr.summary.rejected;
      h *= 0.5;
      if (h < o.min_step)
        return finish(EventKind::range_end, zeta,
                      ok ? "the step fell below the minimum (the branch turns too sharply)"
                         : "the corrector fails: the parameter leaves the valid set or the equations are singular");
      continue;
    }
    ++tr.summary.steps;
    // Sign changes: terminal functions leave positive values; test functions change either way.
    std::vector<Located> found;
    for (Eigen::Index i = 0; i < gnew.size(); ++i) {
      const bool terminal = static_cast<std::size_t>(i) >= nf || is_terminal(tr.monitor().functions()[i].kind);
      const bool changed = terminal ? (g[i] > 0.0 && gnew[i] <= 0.0) : ((g[i] > 0.0) != (gnew[i] > 0.0));
      if (!changed) continue;
      if (auto l = locate(tr, zeta, t, h, static_cast<std::size_t>(i), g[i], gnew[i], o.tolerance)) found.push_back(*l);
    }
    // A step over a fold can cross a bound twice and so hide it; an event located beyond a bound
    // reveals it: the bound lies between the step's start and that event.
    for (std::size_t j = 0, m = found.size(); j < m; ++j) {
      const double lam = tr.lambda(found[j].zeta);
      const bool below = o.lower_bound && lam < *o.lower_bound, above = o.upper_bound && lam > *o.upper_bound;
      if (!below && !above) continue;
      const std::size_t fi = below ? nf : nf + 1;
      Eigen::VectorXd tj, gj;
      if (tr.tangent(found[j].zeta, t, tj) && tr.events(found[j].zeta, tj, gj, nullptr))
        if (auto l = locate(tr, zeta, t, found[j].s, fi, g[static_cast<Eigen::Index>(fi)], gj[static_cast<Eigen::Index>(fi)], o.tolerance))
          found.push_back(*l);
    }
    std::sort(found.begin(), found.end(), [&](const Located& a, const Located& b) { return a.s < b.s; });
    // The structural event first along the arclength ends the branch; others within the
    // tolerance of it in the parameter compete by priority (a vanishing stick and the stick start
    // losing its margin are the same event, say).
    struct Candidate {
      const Located* l;
      EventKind kind;
      std::string detail;
      std::optional<Structure> next;
      std::size_t where;
    };
    auto describe = [&](const Located& l) {
      if (l.function >= nf) return Candidate{&l, EventKind::range_end, l.function == nf ? "the lower bound" : "the upper bound", std::nullopt, 0};
      const EventFunction& f = tr.monitor().functions()[l.function];
      return Candidate{&l, f.kind, f.what, tr.monitor().next_structure(l.function), f.where};
    };
    std::optional<Candidate> stopc;
    for (const Located& l : found) {
      const Candidate c = describe(l);
      if (!is_terminal(c.kind)) continue;
      if (!stopc) {
        stopc = c;
        continue;
      }
      const bool same = std::abs(tr.lambda(l.zeta) - tr.lambda(stopc->l->zeta)) <= 10.0 * o.tolerance;
      if (same && priority(c.kind) < priority(stopc->kind)) stopc = c;
    }
    const Located* stop = stopc ? stopc->l : nullptr;
    EventKind stop_kind = stopc ? stopc->kind : EventKind::range_end;
    if (stopc) {
      if (stopc->l->function < nf) {
        end.event.beta = tr.monitor().functions()[stopc->l->function].beta;
        end.event.at_end = tr.monitor().functions()[stopc->l->function].at_end;
      }
      end.event.next = stopc->next;
      end.event.where = stopc->where;
      end.event.detail = stopc->detail;
      end.event.bracket = stop->bracket;
    }
    // The local bifurcations passed before it are recorded and continued through. One at the
    // terminal event itself belongs to it (a grazing's new branch folds where its stick is born).
    for (const Located& l : found) {
      const Candidate c = describe(l);
      if (is_terminal(c.kind) || (stop && l.s > stop->s)) continue;
      const double lam = tr.lambda(l.zeta);
      if (stop && std::abs(lam - tr.lambda(stop->zeta)) <= 1e-7 * (1.0 + std::abs(lam))) continue;
      tr.at(lam);
      const Stability sl = stability(tr.system(), tr.unknowns(l.zeta));
      if (c.kind == EventKind::neimark_sacker && std::abs(sl.DP.trace()) >= 2.0) continue;  // a neutral saddle
      const bool at_fold = std::any_of(found.begin(), found.end(), [&](const Located& q) {
        return q.function < nf && tr.monitor().functions()[q.function].kind == EventKind::fold &&
               std::abs(tr.lambda(q.zeta) - lam) <= 1e3 * o.tolerance + 1e-9 * std::abs(lam);
      });
      if (c.kind == EventKind::saddle_node && at_fold) continue;  // the fold's own eigenvalue +1
      Event e;
      e.kind = c.kind;
      e.value = lam;
      e.bracket = l.bracket;
      e.unknowns = tr.unknowns(l.zeta);
      e.where = c.where;
      e.detail = c.detail;
      e.next = c.next;
      e.direction = sign;
      events.push_back(e);
      points.push_back(BranchPoint{lam, e.unknowns, sl});  // the branch passes through it
    }
    if (stop) {
      const std::string detail = end.event.detail;
      finish(stop_kind, stop->zeta, detail);
      tr.at(end.event.value);
      points.push_back(BranchPoint{end.event.value, end.event.unknowns, stability(tr.system(), end.event.unknowns)});
      events.push_back(end.event);
      return end;
    }
    // A structural change that no event function watches: bisect the admissibility itself.
    tr.at(tr.lambda(znew));
    const Admissibility adm = check_admissibility(tr.system(), tr.unknowns(znew));
    if (!adm.ok) {
      double sl = 0.0, sr = h;
      Eigen::VectorXd zl = zeta, zr = znew, z;
      std::string why = adm.reason();
      std::optional<AdmissibilityCheck> failed;
      if (const AdmissibilityCheck* c = adm.first_failure()) failed = *c;
      while (std::abs(tr.lambda(zr) - tr.lambda(zl)) > o.tolerance && sr - sl > 1e-15 * h) {
        const double s = 0.5 * (sl + sr);
        if (!tr.point_at(zeta, t, s, z)) break;
        tr.at(tr.lambda(z));
        const Admissibility a = check_admissibility(tr.system(), tr.unknowns(z));
        if (a.ok) {
          sl = s, zl = z;
        } else {
          sr = s, zr = z, why = a.reason();
          if (const AdmissibilityCheck* c = a.first_failure()) failed = *c;
        }
      }
      finish(EventKind::inadmissible, zr, why);
      // A flight of a continuous family can begin to return early only through a tangency of
      // y = V inside it: a grazing, though its clearance function missed the sign change (the
      // closest approach, ~1e-10 deep at the bracket, is at the resolution of the step that
      // crossed it). Reported as the grazing it is, with the structure beyond.
      if (failed && failed->condition == "flight inside domain" && margin_is_early_return(*failed))
        for (std::size_t i = 0; i < nf; ++i) {
          const EventFunction& f = tr.monitor().functions()[i];
          if (f.kind != EventKind::grazing || f.at_end || f.where != failed->map) continue;
          end.event.kind = EventKind::grazing;
          end.event.where = f.where;
          end.event.next = tr.monitor().next_structure(i);
          end.event.detail = f.what + " (found as its early return: " + why + ")";
          break;
        }
      end.event.bracket = std::abs(tr.lambda(zr) - tr.lambda(zl));
      points.push_back(BranchPoint{end.event.value, end.event.unknowns, stability(tr.system(), end.event.unknowns)});
      events.push_back(end.event);
      return end;
    }
    points.push_back(BranchPoint{tr.lambda(znew), tr.unknowns(znew), stnew});
    zeta = znew;
    t = tnew;
    g = gnew;
    st = stnew;
    // Ceres's Levenberg-Marquardt takes several iterations where Newton takes one.
    const int target = o.target_iterations * (o.corrector == SolverKind::ceres ? 4 : 1);
    if (iters <= target - 1 && angle < 0.25 * o.max_angle) h = std::min(o.max_step, 1.6 * h);
    else if (iters > target + (o.corrector == SolverKind::ceres ? 4 : 1) || angle > 0.5 * o.max_angle)
      h = std::max(o.min_step, 0.6 * h);
  }
  return finish(EventKind::range_end, zeta, "the step limit was reached");
}

}  // namespace

Branch continue_from(const EquationSystem& sys0, const Eigen::VectorXd& u0, const ContinuationOptions& o,
                     const Eigen::VectorXd* hint) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  Branch br;
  br.structure = sys0.structure();
  br.param = o.param;
  br.params = sys0.parameters();
  Tracker tr(sys0, o);
  const double lambda0 = sys0.parameters().get(o.param);
  const Eigen::VectorXd zeta0 = tr.scaled(u0, lambda0);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(tr.size()));
  e[e.size() - 1] = 1.0;
  Eigen::VectorXd t;
  if (!tr.tangent(zeta0, hint ? *hint : e, t)) {
    br.reason = "no tangent at the start: the equations are singular there";
    return br;
  }
  if (!hint && t[t.size() - 1] < 0.0) t = -t;  // "up" increases the parameter
  br.ok = true;
  std::vector<BranchPoint> down, up;
  std::vector<Event> ev_down, ev_up;
  tr.at(lambda0);
  const BranchPoint start{lambda0, u0, stability(tr.system(), u0)};
  if (o.direction != Direction::up) br.ends.push_back(trace(tr, zeta0, -t, Direction::down, o, down, ev_down));
  if (o.direction != Direction::down) br.ends.push_back(trace(tr, zeta0, t, Direction::up, o, up, ev_up));
  for (auto it = down.rbegin(); it != down.rend(); ++it) br.points.push_back(*it);
  br.points.push_back(start);
  br.points.insert(br.points.end(), up.begin(), up.end());
  for (auto it = ev_down.rbegin(); it != ev_down.rend(); ++it) br.events.push_back(*it);
  br.events.insert(br.events.end(), ev_up.begin(), ev_up.end());
  // The unstable stretches, from the stability of consecutive points.
  for (std::size_t i = 0; i < br.points.size(); ++i) {
    if (br.points[i].stability.stable) continue;
    const double a = br.points[i].value;
    std::size_t j = i;
    while (j + 1 < br.points.size() && !br.points[j + 1].stability.stable) ++j;
    // An end point alone is the orbit at its terminal event, where a segment of zero length makes
    // DP degenerate: not a stretch of instability.
    if (i == j && (i == 0 || i + 1 == br.points.size())) continue;
    br.unstable.emplace_back(std::min(a, br.points[j].value), std::max(a, br.points[j].value));
    i = j;
  }
  br.summary = tr.summary;
  br.summary.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return br;
}

Branch continue_branch(const Structure& s, const Parameters& p, double from, const ContinuationOptions& o,
                       const SolveOptions& seed) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  if (!std::isfinite(from)) throw InputError("continue: the start value --from must be finite");
  Parameters q = p;
  q.set(o.param, from);
  q.validate();
  const Orbit orbit = solve(s, q, seed);
  if (!orbit.ok()) {
    Branch br;
    br.structure = s;
    br.param = o.param;
    br.params = q;
    br.reason = "no admissible orbit of " + s.str() + " at " + std::string(param_name(o.param)) + " = " +
                [&] {
                  std::ostringstream os;
                  os.precision(10);
                  os << from;
                  return os.str();
                }() + ": " + orbit.reason;
    return br;
  }
  const EquationSystem sys(s, q);
  return continue_from(sys, orbit.unknowns, o);
}

}  // namespace stickslip
