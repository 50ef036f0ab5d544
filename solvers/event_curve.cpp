#include "stickslip/event_curve.hpp"

#include <ceres/jet.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "stickslip/arclength.hpp"
#include "stickslip/continuation.hpp"
#include "stickslip/error.hpp"
#include "stickslip/flight_map.hpp"
#include "stickslip/no_contact.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A contact within this fraction of its segment from an end sits at that end.
constexpr double kContactAtEnd = 1e-5;
// A local bifurcation located on a branch: its test function of DP at the located orbit is below
// this (a fold located to 1e-10 in the parameter is ~1e-5 from it in arclength, where the test
// function is linear); a doubled orbit's birth, at its test function's O(1), is not one.
constexpr double kSmoothStart = 1e-3;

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
  // A local bifurcation's curve: its defining equation is a test function of DP, not an event
  // function of the switching points.
  bool smooth() const { return is_local_bifurcation(kind); }
};

// The test function of DP whose zero a smooth bifurcation is (stability.hpp): det - tr + 1 for a
// fold (and a saddle-node without one), det + tr + 1 for a period doubling, det - 1 for a
// Neimark-Sacker pair.
double smooth_test(EventKind k, const Stability& st) {
  switch (test_function_kind(k)) {
    case EventKind::period_doubling: return st.period_doubling;
    case EventKind::neimark_sacker: return st.neimark_sacker;
    default: return st.saddle_node;
  }
}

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
        out[1] = dm.stick_force_phase_rate(x, e) / fs;
      } else {  // the stick's start fails: F_β = 0 at the junction
        out[0] = model(d.beta).static_force(p1[0], p1[1]) / fs;
      }
      return;
    default: out[0] = T(0.0); return;
  }
}

// The orbit's equations augmented with the event's defining ones, in scaled (log-)coordinates
// ζ = (u, extra, μx, μy) / w: the curve the engine follows.
class AugmentedSystem final : public WeightedCurve {
 public:
  AugmentedSystem(const EquationSystem& sys, const Defining& d, const Window& w) : sys_(sys), d_(d), w_(w) {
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

  Eigen::Index size() const override { return size_; }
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
  // (set_parameters validates them; a point's evaluations and its watched functions share it.)
  bool at(const Eigen::VectorXd& z) { return set_at(lambda_x(z), lambda_y(z)); }
  const EquationSystem& system() const { return sys_; }

  bool evaluate(const Eigen::VectorXd& zs, Eigen::VectorXd& F, Eigen::MatrixXd* J) override {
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
    if (d_.smooth()) return smooth_row(zs, F, J, Ju);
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

 private:
  // The parameters of the system set to (lx, ly); false outside the valid parameters.
  bool set_at(double lx, double ly) {
    if (lx == at_[0] && ly == at_[1]) return valid_;
    at_ = {lx, ly};
    Parameters p = sys_.parameters();
    p.set(w_.x, lx);
    p.set(w_.y, ly);
    return valid_ = sys_.try_set_parameters(p, false);
  }
  // The smooth bifurcation's test function at z (unscaled: u, mu_x, mu_y); NaN outside the valid parameters.
  double test_at(const Eigen::VectorXd& z) {
    if (!set_at(to_param(z[size_ - 2], w_.log_x()), to_param(z[size_ - 1], w_.log_y()))) return NAN;
    return smooth_test(d_.kind, stability(sys_, z.head(static_cast<Eigen::Index>(2 * n_))));
  }
  // The defining row of a smooth bifurcation: the test function of DP, and its derivatives by
  // central differences (DP is a product of the maps' first derivatives, whose own derivatives
  // no map provides), each step eps^(1/3) of the unknown's scale.
  bool smooth_row(const Eigen::VectorXd& zs, Eigen::VectorXd& F, Eigen::MatrixXd* J, const Eigen::MatrixXd& Ju) {
    const Eigen::Index m2 = static_cast<Eigen::Index>(2 * n_);
    const Eigen::VectorXd z = zs.cwiseProduct(weights_);
    const double lx = lambda_x(zs), ly = lambda_y(zs);
    F[m2] = smooth_test(d_.kind, stability(sys_, z.head(m2)));
    if (!J) return F.allFinite();
    J->setZero(rows_, size_);
    J->topLeftCorner(m2, m2) = Ju;
    Eigen::VectorXd col;
    const Eigen::VectorXd u = z.head(m2);
    sys_.parameter_column(u, w_.x, col);
    J->block(0, size_ - 2, m2, 1) = col * (w_.log_x() ? lx : 1.0);
    sys_.parameter_column(u, w_.y, col);
    J->block(0, size_ - 1, m2, 1) = col * (w_.log_y() ? ly : 1.0);
    for (Eigen::Index j = 0; j < size_; ++j) {
      if (j >= m2 && j < size_ - 2) continue;  // no extra unknown
      const double h = 6e-6 * weights_[j];
      Eigen::VectorXd zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      (*J)(m2, j) = (test_at(zp) - test_at(zm)) / (2.0 * h);
    }
    set_at(lx, ly);
    *J = *J * weights_.asDiagonal();
    return F.allFinite() && J->allFinite();
  }
  static double to_param(double v, bool log) { return log ? std::exp(v) : v; }
  static double from_param(double v, bool log) { return log ? std::log(v) : v; }
  template <class J>
  static void seed(const Parameters& p, ParamArray<J>& P, Param q, int index, double scale) {
    const ParamDirection dir = p.direction(q);
    for (int i = 0; i < dir.count; ++i) P[dir.slots[i]].v[index] = scale * dir.weights[i];
  }

  EquationSystem sys_;
  std::array<double, 2> at_{NAN, NAN};  // the parameters sys_ was last set to, and whether valid
  bool valid_ = false;
  Defining d_;
  Window w_;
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

// The event functions watched along a curve: the other terminal functions of the orbit and of the
// orbit beyond (where one vanishes too the curve has a codimension-two point), the stability tests
// where they mean something, and the contact's distance to the ends of its segment.
class CurveWatch {
 public:
  CurveWatch(const Event& e, const Structure& s, AugmentedSystem& sys) : e_(e), sys_(sys), monitor_(s) {
    // The structure beyond, whose orbit at each curve point is this orbit rewritten
    // (orbit_beyond): the curve separates the two only while both keep their other events away.
    // (A smooth bifurcation's curve has none: the orbit continues through it, or a new one branches off.)
    if (e.next && !is_local_bifurcation(e.kind)) beyond_.emplace(*e.next);
    nf_ = monitor_.functions().size();
    nb_ = beyond_ ? beyond_->functions().size() : 0;
    functions_ = monitor_.functions();
    if (beyond_) functions_.insert(functions_.end(), beyond_->functions().begin(), beyond_->functions().end());
    // The contact (time or phase) of a grazing or touch stays inside its segment; where it reaches
    // an end the event turns into another (a grazing at the flight's end, say).
    for (const char* end : {"start", "end"}) {
      EventFunction f;
      f.kind = e.kind;
      f.where = e.where;
      f.detail = std::string("the contact's distance to its segment's ") + end;
      f.trigger = Trigger::falling;
      functions_.push_back(f);
    }
    // Which side's stability is watched: the curve's own orbit, except on a vanishing curve,
    // where the orbit holds a segment of zero length and its DP is a 0/0 limit that rounding sends
    // anywhere; the orbit beyond, the same motion without that segment, is regular there (and
    // with no structure beyond, as where a stick vanishes into a lone flight, neither is watched).
    own_degenerate_ = e.kind == EventKind::flight_vanishing || e.kind == EventKind::stick_vanishing;
  }

  std::size_t size() const { return functions_.size(); }
  const EventFunction& function(std::size_t i) const { return functions_[i]; }
  bool of_beyond(std::size_t i) const { return i >= nf_ && i < nf_ + nb_; }
  bool contact(std::size_t i) const { return i >= nf_ + nb_; }

  // Every function's value at curve point z (ignored ones included).
  void values(const Eigen::VectorXd& z, Eigen::VectorXd& g) {
    sys_.at(z);
    Eigen::VectorXd ga, gb;
    monitor_.evaluate(sys_.system(), sys_.unknowns(z), 1.0, ga, nullptr);
    g = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(size()));
    g.head(static_cast<Eigen::Index>(nf_)) = ga;
    const std::array<double, 2> in = sys_.inside(z);
    g[static_cast<Eigen::Index>(nf_ + nb_)] = in[0];
    g[static_cast<Eigen::Index>(nf_ + nb_ + 1)] = in[1];
    if (beyond_) {
      Event here = e_;
      here.unknowns = sys_.unknowns(z);
      if (const auto b = orbit_beyond(sys_.system(), here)) {
        const EquationSystem sb(b->first, sys_.system().parameters());
        beyond_->evaluate(sb, b->second, 1.0, gb, nullptr);
        g.segment(static_cast<Eigen::Index>(nf_), static_cast<Eigen::Index>(nb_)) = gb;
      }
    }
    // Besides the structural events, the orbit's own loss of stability (an eigenvalue through +1
    // or -1: a fold or a period doubling) ends the curve as a boundary of stable structures.
    for (std::size_t i = 0; i < nf_ + nb_; ++i)
      if (!is_terminal(functions_[i].kind) && !stability_watched(i)) g[static_cast<Eigen::Index>(i)] = 1.0;
  }
  // The values with the ignored functions set to 1.
  void watched(const Eigen::VectorXd& z, Eigen::VectorXd& g) {
    values(z, g);
    mask(g);
  }
  void mask(Eigen::VectorXd& g) const {
    for (std::size_t i = 0; i < size(); ++i)
      if (ignored_[i]) g[static_cast<Eigen::Index>(i)] = 1.0;
  }

  // Those that vanish at the start with the curve's own are either the same event seen twice (a
  // stick that vanishes also fails to start; the new zero-length segment on the far side), which
  // stay zero and are left out, or, for a curve started at a codimension-two point, the event met
  // there, which decides each direction after its first step (first_step).
  void start(const Eigen::VectorXd& z) {
    Eigen::VectorXd g0;
    values(z, g0);
    zero_at_start_.assign(size(), false);
    ignored_at_start_.assign(size(), false);
    for (std::size_t i = 0; i < size(); ++i) {
      zero_at_start_[i] = std::abs(g0[static_cast<Eigen::Index>(i)]) < 1e-6;
      ignored_at_start_[i] = zero_at_start_[i] || g0[static_cast<Eigen::Index>(i)] < 0.0;
    }
  }
  void restart() { ignored_ = ignored_at_start_; }
  // After a direction's first step, a function that vanished at the start: negative, the
  // structure is not admissible on this side (true: that half ends at once); positive, it is
  // watched again.
  bool inadmissible_side(const Eigen::VectorXd& g) {
    bool virtual_side = false;
    for (std::size_t i = 0; i < size(); ++i) {
      const double v = g[static_cast<Eigen::Index>(i)];
      if (!zero_at_start_[i] || std::abs(v) < 1e-8) continue;
      if (v < 0.0) virtual_side = true;
      else ignored_[i] = false;
    }
    return virtual_side;
  }
  // The functions whose triggers fire between the masked values g and gn.
  std::vector<std::size_t> hits(const Eigen::VectorXd& g, const Eigen::VectorXd& gn) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < size(); ++i)
      if (functions_[i].triggered(g[static_cast<Eigen::Index>(i)], gn[static_cast<Eigen::Index>(i)])) out.push_back(i);
    return out;
  }
  // Of several functions that fire at one point, the one the curve meets: the last (the orbit
  // beyond's before the orbit's own), as when one step crossed them all.
  std::size_t met(const std::vector<std::size_t>& at) const { return at.back(); }

 private:
  bool stability_watched(std::size_t i) const {
    const EventKind k = functions_[i].kind;
    // On a smooth bifurcation's curve, the other test functions of DP (a second eigenvalue at +1
    // or -1, |tr DP| reaching 2 on a Neimark-Sacker curve); its own vanishes all along it.
    if (is_local_bifurcation(e_.kind))
      return k != EventKind::fold && k != test_function_kind(e_.kind);
    return (k == EventKind::saddle_node || k == EventKind::period_doubling) && ((i < nf_) != own_degenerate_);
  }

  const Event& e_;
  AugmentedSystem& sys_;
  EventMonitor monitor_;
  std::optional<EventMonitor> beyond_;
  std::size_t nf_ = 0, nb_ = 0;
  std::vector<EventFunction> functions_;
  bool own_degenerate_ = false;
  std::vector<bool> ignored_, ignored_at_start_, zero_at_start_;
};

// What two local bifurcations at once are: the curve's own (own) and the test function of `other`
// vanishing there too (DP's eigenvalues: a second one at +1 or -1, or |tr DP| = 2 on det DP = 1).
std::string smooth_meeting(EventKind own, EventKind other) {
  const EventKind a = test_function_kind(own), b = test_function_kind(other);
  if (a == EventKind::neimark_sacker)
    return b == EventKind::saddle_node ? "a 1:1 resonance (tr DP reaches 2 on det DP = 1)" : "a 1:2 resonance (tr DP reaches -2 on det DP = 1)";
  if (b == EventKind::neimark_sacker)
    return a == EventKind::saddle_node ? "a 1:1 resonance (a double eigenvalue +1)" : "a 1:2 resonance (a double eigenvalue -1)";
  return "a fold-flip point (eigenvalues +1 and -1)";
}

// Follows one event curve both ways from its start.
class CurveFollower {
 public:
  CurveFollower(AugmentedSystem& sys, ArclengthTracker& tr, CurveWatch& watch, const Event& e, const Defining& d,
                const Window& w, const EventCurveOptions& o, EventCurve& curve)
      : sys_(sys), tr_(tr), watch_(watch), e_(e), d_(d), w_(w), o_(o), curve_(curve) {}

  // One direction (0: along t0, 1: against it) from the start z: its points, in order.
  void half(int dir, const Eigen::VectorXd& z, const Eigen::VectorXd& t0);
  std::vector<std::array<double, 2>> points[2];
  std::vector<Eigen::VectorXd> orbits[2];
  std::vector<double> extras[2];

 private:
  Control on_step(const ArcStep& st);
  void end_at_codim2(const ArcStep& st, const std::vector<std::size_t>& hits);
  void fill_chord(const Eigen::VectorXd& zb, double h, const Eigen::VectorXd* tb);
  void add(const Eigen::VectorXd& z) {
    points[dir_].push_back({sys_.lambda_x(z), sys_.lambda_y(z)});
    orbits[dir_].push_back(sys_.unknowns(z));
    extras[dir_].push_back(sys_.extra(z));
  }
  void end(CurveEndCause cause, std::string why) {
    curve_.end_causes[dir_] = cause;
    curve_.ends[dir_] = std::move(why);
  }

  AugmentedSystem& sys_;
  ArclengthTracker& tr_;
  CurveWatch& watch_;
  const Event& e_;
  const Defining& d_;
  const Window& w_;
  const EventCurveOptions& o_;
  EventCurve& curve_;
  int dir_ = 0;
  bool first_step_ = true;
  Eigen::VectorXd zc_, t_, g_;
  std::chrono::steady_clock::time_point last_news_ = std::chrono::steady_clock::now();
};

void CurveFollower::half(int dir, const Eigen::VectorXd& z, const Eigen::VectorXd& t0) {
  dir_ = dir;
  watch_.restart();
  first_step_ = true;
  zc_ = z;
  t_ = dir == 0 ? t0 : Eigen::VectorXd(-t0);
  watch_.watched(zc_, g_);
  end(CurveEndCause::point_limit, "the point limit was reached");
  StepControl control;
  control.initial = o_.initial_step;
  control.min = o_.min_step;
  control.max = o_.max_step;
  control.max_angle = o_.max_angle;
  control.target_iterations = o_.target_iterations;
  const WalkEnd why = walk(tr_, control, zc_, t_, o_.max_points, o_.tolerance, {}, [this](const ArcStep& s) { return on_step(s); });
  if (why == WalkEnd::min_step || why == WalkEnd::corrector)
    end(CurveEndCause::min_step, "the curve cannot be followed further (the step fell below the minimum)");
}

Control CurveFollower::on_step(const ArcStep& st) {
  Eigen::VectorXd gn;
  watch_.values(st.zeta, gn);
  if (first_step_) {
    first_step_ = false;
    if (watch_.inadmissible_side(gn)) {
      end(CurveEndCause::inadmissible_side, "the structure is not admissible on this side of the start (a codimension-two point)");
      return Control::stop;
    }
  }
  watch_.mask(gn);
  if (const std::vector<std::size_t> hits = watch_.hits(g_, gn); !hits.empty()) {
    end_at_codim2(st, hits);
    return Control::stop;
  }
  fill_chord(st.zeta, st.h, &st.tangent);
  add(st.zeta);
  if (!w_.contains(sys_.lambda_x(st.zeta), sys_.lambda_y(st.zeta))) {
    end(CurveEndCause::window, "the curve leaves the window");
    return Control::stop;
  }
  zc_ = st.zeta;
  t_ = st.tangent;
  g_ = gn;
  const auto now = std::chrono::steady_clock::now();
  if (o_.progress && now - last_news_ > std::chrono::milliseconds(50)) {
    last_news_ = now;
    if (stop_requested(o_.progress, NAN, "event curve: " + std::to_string(points[0].size() + points[1].size()) + " points")) {
      end(CurveEndCause::observer, "stopped by the caller's observer");
      return Control::stop;
    }
  }
  return Control::go;
}

// Points between the last one (zc_, t_) and zb (at arclength h along the predictor) where the
// chord between them would stray from the curve by more than the chord tolerance in the scaled
// parameters. The chord's sagitta is estimated from the turn of the tangents' projections on the
// parameter plane (a circle's L·θ/8; the step control bounds the turn of the whole tangent, not
// of its projection), or measured at the midpoint where zb's tangent is not known. k pieces
// divide it by k², each point corrected from the chord on the hyperplane normal to it.
void CurveFollower::fill_chord(const Eigen::VectorXd& zb, double h, const Eigen::VectorXd* tb) {
  const Eigen::Index n = zb.size();
  auto plane = [n](const Eigen::VectorXd& v) { return Eigen::Vector2d(v[n - 2], v[n - 1]); };
  const Eigen::Vector2d a = plane(zc_), b = plane(zb);
  const double len = (b - a).norm();
  if (!(len > 0.0) || h <= 0.0) return;
  double sagitta = 0.0;
  if (tb) {
    const Eigen::Vector2d ta = plane(t_), tn = plane(*tb);
    if (ta.norm() == 0.0 || tn.norm() == 0.0) return;
    sagitta = len * std::acos(std::clamp(ta.dot(tn) / (ta.norm() * tn.norm()), -1.0, 1.0)) / 8.0;
  } else {
    Eigen::VectorXd zm;
    if (!tr_.point_at(zc_, t_, 0.5 * h, o_.tolerance, zm)) return;
    const Eigen::Vector2d m = plane(zm), u = (b - a) / len;
    sagitta = std::abs(u[0] * (m - a)[1] - u[1] * (m - a)[0]);
  }
  if (sagitta <= o_.chord_tolerance) return;
  const int k = static_cast<int>(std::min(64.0, std::ceil(std::sqrt(sagitta / o_.chord_tolerance))));
  const Eigen::VectorXd chord = zb - zc_, normal = chord.normalized();
  for (int j = 1; j < k; ++j) {
    const Eigen::VectorXd pred = zc_ + (static_cast<double>(j) / k) * chord;
    Eigen::VectorXd z = pred;
    if (tr_.correct(z, pred, normal, o_.tolerance)) add(z);
  }
}

// A codimension-two point: another event function vanishes here too. Of the functions that fired
// over the step, the first along the curve is bisected in arclength (left of it, none has fired:
// bisecting one of them alone could end the curve beyond another); the last of those that fire
// there together is the one met.
void CurveFollower::end_at_codim2(const ArcStep& st, const std::vector<std::size_t>& hits) {
  std::vector<std::size_t> fired = hits;
  auto left = [&](const Eigen::VectorXd& zm) -> std::optional<bool> {
    Eigen::VectorXd gm;
    watch_.watched(zm, gm);
    std::vector<std::size_t> now;
    for (std::size_t i : hits)
      if (watch_.function(i).triggered(g_[static_cast<Eigen::Index>(i)], gm[static_cast<Eigen::Index>(i)])) now.push_back(i);
    if (now.empty()) return true;
    fired = now;
    return false;
  };
  auto spread = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::hypot(sys_.lambda_x(b) - sys_.lambda_x(a), sys_.lambda_y(b) - sys_.lambda_y(a));
  };
  const ArcBracket b = bisect(tr_, zc_, t_, ArcBracket{0.0, st.h, zc_, st.zeta}, o_.tolerance, left, spread, o_.tolerance, 1e-14);
  const std::size_t hit = watch_.met(fired);
  const Eigen::VectorXd& zr = b.zr;
  const double x = sys_.lambda_x(zr), y = sys_.lambda_y(zr);
  fill_chord(zr, b.sr, nullptr);
  add(zr);
  if (watch_.contact(hit)) {  // the contact reached an end of its segment
    add(zr);
    const std::string what = d_.extra() == Extra::contact_time ? "the grazing contact reaches an end of its flight"
                                                               : "the touch reaches an end of its stick";
    curve_.codim2.push_back(Codim2Point{x, y, e_.kind, e_.kind, what, std::nullopt, spread(b.zl, b.zr), static_cast<int>(fired.size())});
    end(CurveEndCause::codim2, "a codimension-two point: " + what);
    return;
  }
  const EventFunction& f = watch_.function(hit);
  const std::string side = watch_.of_beyond(hit) ? e_.next->str() : curve_.structure.str();
  Codim2Point c2{x, y, e_.kind, f.kind, f.detail + " of " + side, std::nullopt, spread(b.zl, b.zr), static_cast<int>(fired.size())};
  if (is_local_bifurcation(e_.kind) && !is_terminal(f.kind)) {
    c2.detail = smooth_meeting(e_.kind, f.kind) + " of " + side;
    curve_.codim2.push_back(c2);
    end(CurveEndCause::codim2, "a codimension-two point: " + c2.detail);
    return;
  }
  if (is_terminal(f.kind)) {
    // The second event as an event of the structure it belongs to, with that structure's orbit.
    Event m;
    static_cast<EventFunction&>(m) = f;
    m.value = x;
    sys_.at(zr);
    if (!watch_.of_beyond(hit)) {
      m.unknowns = sys_.unknowns(zr);
      c2.meeting.emplace(curve_.structure, m);
    } else {
      Event here = e_;
      here.unknowns = sys_.unknowns(zr);
      if (const auto ob = orbit_beyond(sys_.system(), here)) {
        m.unknowns = ob->second;
        c2.meeting.emplace(ob->first, m);
      }
    }
  }
  curve_.codim2.push_back(c2);
  end(CurveEndCause::codim2,
      "a codimension-two point: " + std::string(event_kind_name(f.kind)) + " (" + f.detail + " of " + side + ") here too");
}

// Whether the domain of the lone flight that vanishing event e leaves has an orbit off y = V next
// to p, with x moved by 1e-7 (relative) to either side: NM beyond, checked, not read off the word.
bool no_contact_beside(const Parameters& p, Param x, const Structure& s, const Event& e) {
  for (double side : {-1.0, 1.0}) {
    Parameters q = p;
    q.set(x, p.get(x) + side * 1e-7 * std::max(1.0, std::abs(p.get(x))));
    if (q.is_valid(nullptr) && lone_flight_orbit(q, s, e.where).ok()) return true;
  }
  return false;
}

// The start polished onto the curve at fixed y (the event was located to its own tolerance).
bool polish_start(ArclengthTracker& tr, Eigen::VectorXd& z, double tol) {
  Eigen::VectorXd ey = Eigen::VectorXd::Zero(tr.size());
  ey[tr.size() - 1] = 1.0;
  return tr.correct(z, z, ey, tol);
}

CorrectorOptions curve_corrector(const EventCurveOptions& o) {
  CorrectorOptions co;
  co.max_iterations = o.max_corrector_iterations;
  return co;
}

}  // namespace

bool is_local_bifurcation(EventKind k) {
  return k == EventKind::fold || k == EventKind::saddle_node || k == EventKind::period_doubling || k == EventKind::neimark_sacker;
}

EventKind test_function_kind(EventKind k) { return k == EventKind::fold ? EventKind::saddle_node : k; }

bool EventCurveOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "event curves: " + m;
    return false;
  };
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step && std::isfinite(max_step)))
    return fail("steps must satisfy 0 < min step <= initial step <= max step");
  if (!(max_angle > 0.0 && max_angle < 1.5)) return fail("the maximum angle must be in (0, 1.5) radians");
  if (!(tolerance > 0.0 && tolerance < 1e-3)) return fail("the tolerance must be in (0, 1e-3)");
  if (tolerance < kEventToleranceFloor) {
    std::ostringstream os;
    os << "the tolerance " << tolerance << " is below " << kEventToleranceFloor << ", the floor double precision can deliver";
    return fail(os.str());
  }
  if (!(chord_tolerance > 0.0 && chord_tolerance < 0.1)) return fail("the chord tolerance must be in (0, 0.1)");
  if (max_points < 1) return fail("the point limit must be positive");
  if (max_corrector_iterations < 2 || max_corrector_iterations > 100) return fail("corrector iterations must be in [2, 100]");
  if (target_iterations < 1 || target_iterations >= max_corrector_iterations) return fail("target iterations must be in [1, max corrector iterations)");
  return true;
}

std::optional<EventCurve> continue_event(const EquationSystem& sys0, const Event& e, const Window& w,
                                         const EventCurveOptions& o) {
  std::string why;
  if (!o.is_valid(&why)) throw InputError(why);
  if ((!is_terminal(e.kind) && !is_local_bifurcation(e.kind)) || e.kind == EventKind::range_end) return std::nullopt;
  // A local bifurcation is continued from an orbit where its test function of DP vanishes (a
  // doubled orbit's birth, named period-doubling on its own branch, is not its own doubling; an
  // autonomous orbit's one multiplier has no Neimark-Sacker pair).
  if (is_local_bifurcation(e.kind)) {
    const Stability st = stability(sys0, e.unknowns);
    if (!(std::abs(smooth_test(e.kind, st)) < kSmoothStart)) return std::nullopt;
    if (e.kind == EventKind::neimark_sacker && (sys0.autonomous() || std::abs(st.DP.trace()) >= 2.0)) return std::nullopt;
  }
  if (e.kind == EventKind::grazing && e.at_start) return std::nullopt;  // no defining equations here
  const Structure& s = sys0.structure();
  Defining d{e.kind, e.where % s.size(), e.beta, e.at_end};
  d.where_is_stick = s.map(d.where) == 0;
  const Parameters& p = sys0.parameters();
  const auto extra = initial_extra(d, sys0, e.unknowns);
  if (!extra) return std::nullopt;
  AugmentedSystem sys(sys0, d, w);
  ArclengthTracker tr(sys, curve_corrector(o));
  Eigen::VectorXd z = sys.scaled(e.unknowns, *extra, p.get(w.x), p.get(w.y));
  if (!polish_start(tr, z, o.tolerance)) return std::nullopt;
  // A contact at an end of its segment is that end's own event (a tangential start or arrival, a
  // stick's start or exit losing its margin), whose curve this is not: the interior conditions
  // would follow it along a degenerate family, where the contact's place is rounding noise.
  if (const std::array<double, 2> in = sys.inside(z); std::min(in[0], in[1]) < kContactAtEnd) return std::nullopt;
  EventCurve curve;
  curve.kind = e.kind;
  curve.detail = e.detail;
  curve.structure = s;
  curve.beyond = e.next;
  curve.beyond_no_contact = !e.next && e.beyond_no_contact && no_contact_beside(p, w.x, s, e);
  CurveWatch watch(e, s, sys);
  watch.start(z);
  Eigen::VectorXd t0;
  Eigen::VectorXd ex = Eigen::VectorXd::Zero(tr.size());
  ex[tr.size() - 2] = 1.0;
  if (!tr.tangent(z, ex, t0)) return std::nullopt;
  CurveFollower follow(sys, tr, watch, e, d, w, o, curve);
  for (int dir = 0; dir < 2; ++dir) {
    follow.half(dir, z, t0);
    if (curve.end_causes[dir] == CurveEndCause::observer) break;
  }
  for (auto it = follow.points[1].rbegin(); it != follow.points[1].rend(); ++it) curve.points.push_back(*it);
  curve.points.push_back({sys.lambda_x(z), sys.lambda_y(z)});
  curve.points.insert(curve.points.end(), follow.points[0].begin(), follow.points[0].end());
  for (auto it = follow.orbits[1].rbegin(); it != follow.orbits[1].rend(); ++it) curve.orbits.push_back(*it);
  curve.orbits.push_back(sys.unknowns(z));
  curve.orbits.insert(curve.orbits.end(), follow.orbits[0].begin(), follow.orbits[0].end());
  curve.extras.assign(follow.extras[1].rbegin(), follow.extras[1].rend());
  curve.extras.push_back(sys.extra(z));
  curve.extras.insert(curve.extras.end(), follow.extras[0].begin(), follow.extras[0].end());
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
  const auto q = refine_at(c, best, 1, y);
  return q ? std::optional<double>((*q)[0]) : std::nullopt;
}

std::optional<std::array<double, 2>> refine_at(const EventCurve& c, std::size_t best, int axis, double value, Eigen::VectorXd* orbit) {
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
  // The contact time or touch phase the curve followed there, not another extremum of the orbit.
  const std::optional<double> ex = best < c.extras.size() ? std::optional<double>(c.extras[best]) : initial_extra(d, sys, e.unknowns);
  if (!ex) return std::nullopt;
  AugmentedSystem as(sys, d, c.window);
  ArclengthTracker tr(as, curve_corrector(c.options));
  std::array<double, 2> at = c.points[best];
  at[static_cast<std::size_t>(axis)] = value;
  const Eigen::VectorXd target = as.scaled(e.unknowns, *ex, at[0], at[1]);
  const Eigen::Index k = tr.size() - 2 + axis;  // the coordinate held fixed
  Eigen::VectorXd ek = Eigen::VectorXd::Zero(tr.size());
  ek[k] = 1.0;
  Eigen::VectorXd z = as.scaled(e.unknowns, *ex, c.points[best][0], c.points[best][1]);
  z[k] = target[k];
  if (!tr.correct(z, target, ek, 1e-12)) return std::nullopt;
  if (orbit) *orbit = as.unknowns(z);
  return std::array<double, 2>{as.lambda_x(z), as.lambda_y(z)};
}

}  // namespace stickslip
