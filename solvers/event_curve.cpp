#include "stickslip/event_curve.hpp"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stickslip/arclength.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kPole = 1e4;  // |det DP ± tr DP + 1| beyond this is near a pole, not a zero

// The event's defining equations and whether they need an extra unknown (a contact time or phase).
enum class Extra { none, contact_time, touch_phase };

struct Defining {
  EventKind kind;
  std::size_t where;
  int beta;
  bool at_end;
  int rows() const { return extra() == Extra::none ? 1 : 2; }
  Extra extra() const {
    if (kind == EventKind::grazing && !at_end) return Extra::contact_time;
    if (kind == EventKind::inadmissible && beta != 0 && where_is_stick) return Extra::touch_phase;
    return Extra::none;
  }
  bool where_is_stick = false;
};

// E = 0, scaled; p0, p1 the points of map `where` (p1 of the next point, wrapped), P the
// parameter vector, e the extra unknown.
template <class T>
void defining_equations(const Defining& d, const Structure& s, const T* p0, const T* p1, const ParamArray<T>& P,
                        SlipLaw law, const DomainFlows& flows, const T& e, double fs, double vs, T* out) {
  const T& V = P[slot(Param::V)];
  const T& W = P[slot(Param::omega)];
  auto model = [&](int a) { return domain_model(P, law, a); };
  const int m = s.map(d.where);
  switch (d.kind) {
    case EventKind::stick_vanishing:
    case EventKind::flight_vanishing: out[0] = (p1[1] - p0[1]) / kTwoPi; return;
    case EventKind::stick_onset: out[0] = model(m == 1 ? 2 : 1).static_force(p1[0], p1[1]) / fs; return;
    case EventKind::grazing:
      if (d.at_end) {
        out[0] = model(m).boundary_force(p1[0], p1[1]) / fs;
        return;
      } else {  // the flight's closest approach touches y = V: y = V and y' = F = 0 at time e
        const DomainModel<T> dm = model(m);
        const PhaseState<T> z = flows.flow(m, P, p0[0], V, p0[1], e);
        out[0] = dm.force(z.x, z.y, T(p0[1] + W * e)) / fs;
        out[1] = (z.y - V) / vs;
        return;
      }
    case EventKind::inadmissible:
      if (d.where_is_stick) {  // F_β and dF_β/dφ vanish together at the touch phase e
        const DomainModel<T> dm = model(d.beta);
        const T x = p0[0] + V * (e - p0[1]) / W;
        out[0] = dm.static_force(x, e) / fs;
        out[1] = dm.stick_force_rate(x, e) / (W * fs);
      } else {  // the stick's start fails: F_β = 0 at the junction
        out[0] = model(d.beta).static_force(p1[0], p1[1]) / fs;
      }
      return;
    default: out[0] = T(0.0); return;
  }
}

class CurveTracker {
 public:
  CurveTracker(const EquationSystem& sys, const Defining& d, const Window& w, const EventCurveOptions& o)
      : sys_(sys), d_(d), w_(w), o_(o) {
    n_ = sys.maps();
    rows_ = static_cast<Eigen::Index>(2 * n_) + d.rows();
    size_ = rows_ + 1;
    const Parameters& p = sys.parameters();
    fs_ = sys.force_scale();
    vs_ = fs_ / p.fastest_rate();
    weights_.resize(size_);
    for (std::size_t k = 0; k < n_; ++k) {
      weights_[2 * k] = sys.displacement_scale();
      weights_[2 * k + 1] = 1.0;
    }
    if (d.rows() == 2) weights_[2 * n_] = d.extra() == Extra::contact_time ? 1.0 / p.omega : 1.0;
    weights_[size_ - 2] = w.log_x() ? 1.0 : std::max(1.0, std::abs(p.get(w.x)));
    weights_[size_ - 1] = w.log_y() ? 1.0 : std::max(1.0, std::abs(p.get(w.y)));
  }

  Eigen::Index size() const { return size_; }
  double lambda_x(const Eigen::VectorXd& z) const { return to_param(z[size_ - 2] * weights_[size_ - 2], w_.log_x()); }
  double lambda_y(const Eigen::VectorXd& z) const { return to_param(z[size_ - 1] * weights_[size_ - 1], w_.log_y()); }
  double extra(const Eigen::VectorXd& z) const { return d_.rows() == 2 ? z[static_cast<Eigen::Index>(2 * n_)] * weights_[static_cast<Eigen::Index>(2 * n_)] : 0.0; }
  // For a grazing inside a flight or a touch inside a stick: the extra unknown's distance to
  // either end of its segment, as fractions of it (both positive while the contact is inside).
  std::array<double, 2> inside(const Eigen::VectorXd& z) const {
    if (d_.rows() == 1) return {1.0, 1.0};
    const Eigen::VectorXd u = unknowns(z);
    const std::size_t k = d_.where % n_;
    const double tau = sys_.duration(u, k);
    if (d_.extra() == Extra::contact_time) return {extra(z) / tau, 1.0 - extra(z) / tau};
    const double start = sys_.point(u, k)[1], span = tau * sys_.parameters().omega;
    return {(extra(z) - start) / span, 1.0 - (extra(z) - start) / span};
  }
  Eigen::VectorXd unknowns(const Eigen::VectorXd& z) const {
    return z.head(static_cast<Eigen::Index>(2 * n_)).cwiseProduct(weights_.head(static_cast<Eigen::Index>(2 * n_)));
  }

  Eigen::VectorXd scaled(const Eigen::VectorXd& u, double extra, double lx, double ly) const {
    Eigen::VectorXd z(size_);
    z.head(static_cast<Eigen::Index>(2 * n_)) = u;
    if (d_.rows() == 2) z[2 * n_] = extra;
    z[size_ - 2] = from_param(lx, w_.log_x());
    z[size_ - 1] = from_param(ly, w_.log_y());
    return z.cwiseQuotient(weights_);
  }

  // The system at the point's parameters; false outside the valid parameters.
  bool at(const Eigen::VectorXd& z) {
    Parameters p = sys_.parameters();
    p.set(w_.x, lambda_x(z));
    p.set(w_.y, lambda_y(z));
    if (!p.is_valid(nullptr)) return false;
    sys_.set_parameters(p, false);
    return true;
  }
  const EquationSystem& system() const { return sys_; }

  bool evaluate(const Eigen::VectorXd& zs, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
    if (!at(zs)) return false;
    const Eigen::VectorXd z = zs.cwiseProduct(weights_);
    const Eigen::VectorXd u = z.head(static_cast<Eigen::Index>(2 * n_));
    const Eigen::Index m2 = static_cast<Eigen::Index>(2 * n_);
    F.resize(rows_);
    Eigen::VectorXd H;
    Eigen::MatrixXd Ju;
    if (J) sys_.jacobian(u, H, Ju);
    else sys_.residual(u, H);
    F.head(m2) = H;
    // The defining rows, with their derivatives by forward-mode differentiation.
    using J7 = ceres::Jet<double, 7>;  // x_k, φ_k, x_k+1, φ_k+1, extra, μx, μy
    const std::size_t k = d_.where % n_;
    const Eigen::Vector2d a = sys_.point(u, k), b = sys_.point(u, k + 1);
    const Parameters& prm = sys_.parameters();
    ParamArray<J7> PJ = parameter_values<J7>(prm);
    seed(prm, PJ, w_.x, 5, w_.log_x() ? lambda_x(zs) : 1.0);
    seed(prm, PJ, w_.y, 6, w_.log_y() ? lambda_y(zs) : 1.0);
    const J7 p0[2] = {J7(a[0], 0), J7(a[1], 1)}, p1[2] = {J7(b[0], 2), J7(b[1], 3)};
    const J7 e = J7(d_.rows() == 2 ? z[2 * n_] : 0.0, 4);
    J7 out[2];
    defining_equations(d_, sys_.structure(), p0, p1, PJ, prm.friction, sys_.flows(), e, fs_, vs_, out);
    for (int r = 0; r < d_.rows(); ++r) F[m2 + r] = out[r].a;
    if (!J) return F.allFinite();
    J->setZero(rows_, size_);
    J->topLeftCorner(m2, m2) = Ju;
    Eigen::VectorXd col;
    sys_.parameter_column(u, w_.x, col);
    J->block(0, size_ - 2, m2, 1) = col * (w_.log_x() ? lambda_x(zs) : 1.0);
    sys_.parameter_column(u, w_.y, col);
    J->block(0, size_ - 1, m2, 1) = col * (w_.log_y() ? lambda_y(zs) : 1.0);
    const std::size_t k1 = (k + 1) % n_;
    for (int r = 0; r < d_.rows(); ++r) {
      const Eigen::Index row = m2 + r;
      (*J)(row, 2 * k) += out[r].v[0];
      (*J)(row, 2 * k + 1) += out[r].v[1];
      (*J)(row, 2 * k1) += out[r].v[2];
      (*J)(row, 2 * k1 + 1) += out[r].v[3];
      if (d_.rows() == 2) (*J)(row, m2) = out[r].v[4];
      (*J)(row, size_ - 2) = out[r].v[5];
      (*J)(row, size_ - 1) = out[r].v[6];
    }
    *J = *J * weights_.asDiagonal();
    return F.allFinite() && J->allFinite();
  }

  CurveFunction curve() {
    return [this](const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J) { return evaluate(z, F, J); };
  }

  bool tangent(const Eigen::VectorXd& z, const Eigen::VectorXd& previous, Eigen::VectorXd& t) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    return evaluate(z, F, &J) && unit_tangent(J, previous, t);
  }

  bool correct(Eigen::VectorXd& z, const Eigen::VectorXd& pred, const Eigen::VectorXd& t, double tol, int* iters = nullptr) {
    NewtonOptions no;
    no.tolerance = tol;
    no.max_iterations = 10;
    no.min_iterations = 0;
    const SolverSummary s = correct_on_hyperplane(curve(), z, pred, t, no);
    if (iters) *iters = s.iterations;
    return s.converged();
  }

 private:
  static double to_param(double v, bool log) { return log ? std::exp(v) : v; }
  static double from_param(double v, bool log) { return log ? std::log(v) : v; }
  template <class J>
  static void seed(const Parameters& p, ParamArray<J>& P, Param q, int index, double scale) {
    const ParamDirection dir = p.direction(q);
    for (int i = 0; i < dir.count; ++i) P[dir.slots[i]].v[index] = scale * dir.weights[i];
  }

  EquationSystem sys_;
  Defining d_;
  Window w_;
  EventCurveOptions o_;
  std::size_t n_;
  Eigen::Index rows_, size_;
  double fs_, vs_;
  Eigen::VectorXd weights_;
};

// The extra unknown at an orbit u of sys: the contact time of the grazing flight (its lowest
// interior minimum), the touch phase of the interrupted stick; 0 when the event has none.
std::optional<double> initial_extra(const Defining& d, const EquationSystem& sys, const Eigen::VectorXd& u) {
  const Parameters& p = sys.parameters();
  const std::size_t k = d.where;
  if (d.extra() == Extra::contact_time) {
    const FlightMap flight(p, sys.structure().map(k));
    const auto minima = flight.interior_minima(u[2 * k], p.V, u[2 * k + 1], sys.duration(u, k), sys.contact_order(k) == 2);
    if (minima.empty()) return std::nullopt;
    return std::min_element(minima.begin(), minima.end(), [](const auto& a, const auto& b) { return a.g < b.g; })->t;
  }
  if (d.extra() == Extra::touch_phase) {
    const double t = StickMap(p).interior_touch(u[2 * k], u[2 * k + 1], sys.duration(u, k), d.beta);
    return std::isfinite(t) ? std::optional<double>(t) : std::nullopt;
  }
  return 0.0;
}

}  // namespace

std::optional<EventCurve> continue_event(const EquationSystem& sys0, const Event& e, const Window& w,
                                         const EventCurveOptions& o) {
  if (!is_terminal(e.kind) || e.kind == EventKind::range_end) return std::nullopt;
  const Structure& s = sys0.structure();
  const std::size_t n = s.size();
  Defining d{e.kind, e.where % n, e.beta, e.at_end};
  d.where_is_stick = s.map(d.where) == 0;
  const Eigen::VectorXd& u0 = e.unknowns;
  const Parameters& p = sys0.parameters();
  const auto ex = initial_extra(d, sys0, u0);
  if (!ex) return std::nullopt;
  const double extra = *ex;
  CurveTracker tr(sys0, d, w, o);
  Eigen::VectorXd z = tr.scaled(u0, extra, p.get(w.x), p.get(w.y));
  // Polish the start onto the curve at fixed y (the event was located to its own tolerance).
  {
    Eigen::VectorXd ey = Eigen::VectorXd::Zero(tr.size());
    ey[tr.size() - 1] = 1.0;
    if (!tr.correct(z, z, ey, o.tolerance)) return std::nullopt;
  }
  EventCurve curve;
  curve.kind = e.kind;
  curve.detail = e.detail;
  curve.structure = s;
  curve.beyond = e.next;
  const EventMonitor monitor(s);
  // The structure beyond, whose orbit at each curve point is this orbit rewritten (orbit_beyond):
  // the curve separates the two only while both keep their other events away.
  std::optional<EventMonitor> beyond_monitor;
  if (e.next && e.kind != EventKind::period_doubling) beyond_monitor.emplace(*e.next);
  const std::size_t nf = monitor.functions().size();
  const std::size_t nb = beyond_monitor ? beyond_monitor->functions().size() : 0;
  // The other terminal functions of both, watched for a codimension-two point. Those that vanish
  // at the start with the curve's own are either the same event seen twice (a stick that vanishes
  // also fails to start; the new zero-length segment on the far side), which stay zero and are
  // left out, or, for a curve started at a codimension-two point, the event met there, which
  // decides each direction after its first step: negative, the structure is not admissible there
  // and that half ends at once; positive, it is watched again.
  // Last, two more: the contact (time or phase) of a grazing or touch stays inside its segment;
  // where it reaches an end the event turns into another (a grazing at the flight's end, say).
  const std::size_t ng = nf + nb + 2;
  auto kind_of = [&](std::size_t i) { return i < nf ? monitor.functions()[i].kind : beyond_monitor->functions()[i - nf].kind; };
  // Which side's stability is watched: the curve's own orbit, except on a vanishing curve, where
  // the orbit holds a segment of zero length and its DP is a 0/0 limit that rounding sends
  // anywhere; the orbit beyond, the same motion without that segment, is regular there (and with
  // no structure beyond, as where a stick vanishes into a lone flight, neither is watched).
  const bool own_degenerate = e.kind == EventKind::flight_vanishing || e.kind == EventKind::stick_vanishing;
  auto stability_function = [&](std::size_t i) {
    if (i >= nf + nb) return false;  // the two contact functions
    const EventKind k = kind_of(i);
    return (k == EventKind::saddle_node || k == EventKind::period_doubling) && ((i < nf) != own_degenerate);
  };
  std::vector<bool> ignored(ng, false), zero_at_start(ng, false);
  auto values = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& g) {
    tr.at(zz);
    Eigen::VectorXd ga, gb;
    monitor.evaluate(tr.system(), tr.unknowns(zz), 1.0, ga, nullptr);
    g = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(ng));
    g.head(static_cast<Eigen::Index>(nf)) = ga;
    const std::array<double, 2> in = tr.inside(zz);
    g[static_cast<Eigen::Index>(nf + nb)] = in[0];
    g[static_cast<Eigen::Index>(nf + nb + 1)] = in[1];
    if (beyond_monitor) {
      Event here = e;
      here.unknowns = tr.unknowns(zz);
      if (const auto b = orbit_beyond(tr.system(), here)) {
        const EquationSystem sb(b->first, tr.system().parameters());
        beyond_monitor->evaluate(sb, b->second, 1.0, gb, nullptr);
        g.segment(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(nb)) = gb;
      }
    }
    // Besides the structural events, the orbit's own loss of stability (an eigenvalue through +1
    // or -1: a fold or a period doubling) ends the curve as a boundary of stable structures.
    for (std::size_t i = 0; i < nf + nb; ++i)
      if (!is_terminal(kind_of(i)) && !stability_function(i)) g[static_cast<Eigen::Index>(i)] = 1.0;
  };
  auto mask_ignored = [&](Eigen::VectorXd& g) {
    for (std::size_t i = 0; i < ng; ++i)
      if (ignored[i]) g[static_cast<Eigen::Index>(i)] = 1.0;
  };
  auto others = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& g) {
    values(zz, g);
    mask_ignored(g);
  };
  {
    Eigen::VectorXd g0;
    values(z, g0);
    for (std::size_t i = 0; i < ignored.size(); ++i) {
      zero_at_start[i] = std::abs(g0[static_cast<Eigen::Index>(i)]) < 1e-6;
      ignored[i] = zero_at_start[i] || g0[static_cast<Eigen::Index>(i)] < 0.0;
    }
  }
  const std::vector<bool> ignored_at_start = ignored;
  Eigen::VectorXd t0;
  {
    Eigen::VectorXd ex = Eigen::VectorXd::Zero(tr.size());
    ex[tr.size() - 2] = 1.0;
    if (!tr.tangent(z, ex, t0)) return std::nullopt;
  }
  std::vector<std::array<double, 2>> halves[2];
  std::vector<Eigen::VectorXd> orbit_halves[2];
  for (int dir = 0; dir < 2; ++dir) {
    ignored = ignored_at_start;
    bool first_step = true;
    Eigen::VectorXd zc = z, t = dir == 0 ? t0 : Eigen::VectorXd(-t0), g;
    others(zc, g);
    double h = o.initial_step;
    std::string& why = curve.ends[dir];
    why = "the point limit was reached";
    for (int step = 0; step < o.max_points; ++step) {
      const Eigen::VectorXd pred = zc + h * t;
      Eigen::VectorXd zn = pred, tn, gn;
      int iters = 0;
      const bool ok = tr.correct(zn, pred, t, o.tolerance, &iters) && tr.tangent(zn, t, tn);
      const double angle = ok ? std::acos(std::clamp(t.dot(tn), -1.0, 1.0)) : INFINITY;
      if (!ok || angle > o.max_angle) {
        h *= 0.5;
        if (h < o.min_step) {
          why = "the curve cannot be followed further (the step fell below the minimum)";
          break;
        }
        continue;
      }
      values(zn, gn);
      if (first_step) {
        first_step = false;
        bool virtual_side = false;
        for (std::size_t i = 0; i < ng; ++i) {
          const double v = gn[static_cast<Eigen::Index>(i)];
          if (!zero_at_start[i] || std::abs(v) < 1e-8) continue;
          if (v < 0.0) virtual_side = true;
          else ignored[i] = false;
        }
        if (virtual_side) {
          why = "the structure is not admissible on this side of the start (a codimension-two point)";
          break;
        }
      }
      mask_ignored(gn);
      // A codimension-two point: another event function vanishes here too. Bisect in arclength.
      Eigen::Index hit = -1;
      // The stability functions also change sign through a pole (DP unbounded where a segment's
      // end is tangential); only a change between moderate values is a zero.
      for (Eigen::Index i = 0; i < gn.size(); ++i)
        if (g[i] > 0.0 && gn[i] <= 0.0 && (!stability_function(static_cast<std::size_t>(i)) || std::max(g[i], -gn[i]) < kPole)) hit = i;
      if (hit >= 0) {
        double sl = 0.0, sr = h;
        Eigen::VectorXd zl = zc, zr = zn, zm;
        while (std::hypot(tr.lambda_x(zr) - tr.lambda_x(zl), tr.lambda_y(zr) - tr.lambda_y(zl)) > o.tolerance &&
               sr - sl > 1e-14) {
          const double sm = 0.5 * (sl + sr);
          zm = zc + sm * t;
          const Eigen::VectorXd pm = zm;
          if (!tr.correct(zm, pm, t, o.tolerance)) break;
          Eigen::VectorXd gm;
          others(zm, gm);
          if (gm[hit] > 0.0) sl = sm, zl = zm;
          else sr = sm, zr = zm;
        }
        halves[dir].push_back({tr.lambda_x(zr), tr.lambda_y(zr)});
        orbit_halves[dir].push_back(tr.unknowns(zr));
        const std::size_t hi = static_cast<std::size_t>(hit);
        if (hi >= nf + nb) {  // the contact reached an end of its segment
          halves[dir].push_back({tr.lambda_x(zr), tr.lambda_y(zr)});
          orbit_halves[dir].push_back(tr.unknowns(zr));
          const std::string what = d.extra() == Extra::contact_time ? "the grazing contact reaches an end of its flight"
                                                                    : "the touch reaches an end of its stick";
          curve.codim2.push_back(Codim2Point{tr.lambda_x(zr), tr.lambda_y(zr), e.kind, e.kind, what, std::nullopt});
          why = "a codimension-two point: " + what;
          break;
        }
        const EventFunction& f = hi < nf ? monitor.functions()[hi] : beyond_monitor->functions()[hi - nf];
        const std::string side = hi < nf ? s.str() : e.next->str();
        Codim2Point c2{tr.lambda_x(zr), tr.lambda_y(zr), e.kind, f.kind, f.what + " of " + side, std::nullopt};
        if (is_terminal(f.kind)) {
          Event m;
          m.kind = f.kind;
          m.value = c2.x;
          m.where = f.where;
          m.detail = f.what;
          m.beta = f.beta;
          m.at_end = f.at_end;
          m.next = hi < nf ? monitor.next_structure(hi) : beyond_monitor->next_structure(hi - nf);
          tr.at(zr);
          if (hi < nf) {
            m.unknowns = tr.unknowns(zr);
            c2.meeting.emplace(s, m);
          } else {
            Event here = e;
            here.unknowns = tr.unknowns(zr);
            if (const auto b = orbit_beyond(tr.system(), here)) {
              m.unknowns = b->second;
              c2.meeting.emplace(b->first, m);
            }
          }
        }
        curve.codim2.push_back(c2);
        why = "a codimension-two point: " + std::string(event_kind_name(f.kind)) + " (" + f.what + " of " + side + ") here too";
        break;
      }
      const double x = tr.lambda_x(zn), y = tr.lambda_y(zn);
      if (!w.contains(x, y)) {
        halves[dir].push_back({x, y});
        orbit_halves[dir].push_back(tr.unknowns(zn));
        why = "the curve leaves the window";
        break;
      }
      halves[dir].push_back({x, y});
      orbit_halves[dir].push_back(tr.unknowns(zn));
      zc = zn;
      t = tn;
      g = gn;
      if (iters <= 2 && angle < 0.25 * o.max_angle) h = std::min(o.max_step, 1.6 * h);
      else if (iters > 4 || angle > 0.5 * o.max_angle) h *= 0.6;
    }
  }
  for (auto it = halves[1].rbegin(); it != halves[1].rend(); ++it) curve.points.push_back(*it);
  curve.points.push_back({tr.lambda_x(z), tr.lambda_y(z)});
  curve.points.insert(curve.points.end(), halves[0].begin(), halves[0].end());
  for (auto it = orbit_halves[1].rbegin(); it != orbit_halves[1].rend(); ++it) curve.orbits.push_back(*it);
  curve.orbits.push_back(tr.unknowns(z));
  curve.orbits.insert(curve.orbits.end(), orbit_halves[0].begin(), orbit_halves[0].end());
  curve.start = e;
  curve.params = sys0.parameters();
  curve.window = w;
  curve.options = o;
  return curve;
}

std::vector<double> curve_crossings(const EventCurve& c, double y) {
  // Each chord that brackets y, refined from its end nearer y.
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
    const double a = c.points[i][1], b = c.points[i + 1][1];
    if ((a - y) * (b - y) > 0.0 || (b == y && i + 2 < c.points.size())) continue;
    const std::size_t j = std::abs(a - y) <= std::abs(b - y) ? i : i + 1;
    if (const auto x = refine_crossing(c, j, y)) out.push_back(*x);
  }
  return out;
}

std::optional<double> refine_crossing(const EventCurve& c, std::size_t best, double y) {
  // Restart from the start event's definition with the stored orbit and parameters there.
  Parameters p = c.params;
  p.set(c.window.x, c.points[best][0]);
  p.set(c.window.y, c.points[best][1]);
  const EquationSystem sys(c.structure, p);
  Event e = c.start;
  e.unknowns = c.orbits[best];
  const std::size_t n = c.structure.size();
  Defining d{e.kind, e.where % n, e.beta, e.at_end};
  d.where_is_stick = c.structure.map(d.where) == 0;
  const auto ex = initial_extra(d, sys, e.unknowns);
  if (!ex) return std::nullopt;
  const double extra = *ex;
  CurveTracker tr(sys, d, c.window, c.options);
  const Eigen::VectorXd z0 = tr.scaled(e.unknowns, extra, c.points[best][0], c.points[best][1]);
  Eigen::VectorXd target = tr.scaled(e.unknowns, extra, c.points[best][0], y);
  Eigen::VectorXd ey = Eigen::VectorXd::Zero(tr.size());
  ey[tr.size() - 1] = 1.0;
  Eigen::VectorXd z = z0;
  z[tr.size() - 1] = target[tr.size() - 1];
  if (!tr.correct(z, target, ey, 1e-12)) return std::nullopt;
  return tr.lambda_x(z);
}

}  // namespace stickslip
