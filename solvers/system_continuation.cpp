#include "stickslip/system_continuation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stickslip/arclength.hpp"
#include "stickslip/error.hpp"
#include "stickslip/joint_word.hpp"
#include "stickslip/number_text.hpp"

namespace stickslip {

std::string SystemParameter::name() const {
  if (kind == omega) return "omega";
  if (kind == forcing) return "forcing[" + std::to_string(i + 1) + "]";
  if (kind == matrix)
    return which + "[" + std::to_string(i + 1) + (which == "mass" && i == j ? "" : "," + std::to_string(j + 1)) + "]";
  const char* field = kind == V ? "V" : kind == b ? "b" : "s";
  return contact == 0 ? std::string(field) : "contact" + std::to_string(contact + 1) + "." + field;
}

namespace {

// The matrices a name sets: both domains' for "damping" and "stiffness".
std::vector<Eigen::MatrixXd*> matrices(LinearSystem& sys, const std::string& which) {
  if (which == "mass") return {&sys.mass};
  if (which == "damping") return {&sys.damping[0], &sys.damping[1]};
  if (which == "stiffness") return {&sys.stiffness[0], &sys.stiffness[1]};
  if (which == "damping1" || which == "damping2") return {&sys.damping[which.back() - '1']};
  return {&sys.stiffness[which.back() - '1']};
}

}  // namespace

double SystemParameter::get(const LinearSystem& sys) const {
  if (kind == omega) return sys.omega;
  if (kind == forcing) return sys.forcing[i];
  if (kind == matrix) return (*matrices(const_cast<LinearSystem&>(sys), which).front())(i, j);
  const Contact& c = sys.contacts[contact];
  return kind == V ? c.V : kind == b ? c.b : c.s;
}

void SystemParameter::set(LinearSystem& sys, double value) const {
  if (kind == omega) sys.omega = value;
  else if (kind == forcing) sys.forcing[i] = value;
  else if (kind == matrix)
    for (Eigen::MatrixXd* m : matrices(sys, which)) (*m)(i, j) = (*m)(j, i) = value;  // symmetric entries together
  else (kind == V ? sys.contacts[contact].V : kind == b ? sys.contacts[contact].b : sys.contacts[contact].s) = value;
}

SystemParameter system_parameter(const std::string& name, const LinearSystem& sys, const std::string& command) {
  const int nc = static_cast<int>(sys.contacts.size()), n = sys.dofs();
  auto field = [](const std::string& f) -> std::optional<SystemParameter::Kind> {
    if (f == "V") return SystemParameter::V;
    if (f == "b") return SystemParameter::b;
    if (f == "s") return SystemParameter::s;
    return std::nullopt;
  };
  // A 1-based index in [1, hi] from digits, or -1.
  auto index = [](const std::string& t, int hi) {
    if (t.empty() || t.size() > 5 || t.find_first_not_of("0123456789") != std::string::npos) return -1;
    const int k = std::stoi(t);
    return k >= 1 && k <= hi ? k - 1 : -1;
  };
  SystemParameter p;
  if (name == "omega") return p;
  if (const auto k = field(name)) return SystemParameter{*k, 0};
  const std::string lead = "contact";
  if (name.rfind(lead, 0) == 0 && name.find('.') != std::string::npos) {
    const auto dot = name.find('.');
    const auto k = field(name.substr(dot + 1));
    const int c = index(name.substr(lead.size(), dot - lead.size()), nc);
    if (k && c >= 0) return SystemParameter{*k, c};
  }
  const auto open = name.find('['), close = name.size() - 1;
  if (open != std::string::npos && open > 0 && name[close] == ']') {
    const std::string which = name.substr(0, open), inside = name.substr(open + 1, close - open - 1);
    const auto comma = inside.find(',');
    const int i = index(inside.substr(0, comma), n), j = comma == std::string::npos ? i : index(inside.substr(comma + 1), n);
    for (const char* m : {"mass", "damping", "damping1", "damping2", "stiffness", "stiffness1", "stiffness2"})
      if (which == m && i >= 0 && j >= 0) return SystemParameter{SystemParameter::matrix, 0, which, i, j};
    if (which == "forcing" && i >= 0 && comma == std::string::npos) return SystemParameter{SystemParameter::forcing, 0, "", i, i};
  }
  throw InputError(command + ": --param " + name + " is not a parameter of this scene; allowed: omega, V, b, s (contact 1), contactK.V, contactK.b, contactK.s (K in 1.." +
                   std::to_string(nc) + "), mass[i], mass[i,j], damping[i,j], damping1[i,j], damping2[i,j], stiffness[i,j], stiffness1[i,j], stiffness2[i,j], forcing[i] (i, j in 1.." +
                   std::to_string(n) + ")");
}

SystemEquationsCache::SystemEquationsCache(const LinearSystem& s, const SystemParameter& p, const std::vector<JointDomain>& word,
                                           int periods, std::size_t keep)
    : s_(s), p_(p), word_(word), N_(periods), keep_(std::max<std::size_t>(keep, 1)) {}

std::optional<LinearSystem> SystemEquationsCache::system(double value) const {
  LinearSystem s = s_;
  p_.set(s, value);
  if (!std::isfinite(value) || !(s.omega > 0.0)) return std::nullopt;
  if (p_.kind == SystemParameter::matrix || p_.kind == SystemParameter::forcing) {
    try {
      s.validate();
    } catch (const InputError&) {
      return std::nullopt;
    }
  }
  return s;
}

std::shared_ptr<const SystemOrbitEquations> SystemEquationsCache::at(double value) {
  for (std::size_t k = 0; k < kept_.size(); ++k)
    if (kept_[k].first == value) {
      std::rotate(kept_.begin(), kept_.begin() + static_cast<long>(k), kept_.begin() + static_cast<long>(k) + 1);
      return kept_.front().second;
    }
  const auto s = system(value);
  if (!s) return nullptr;
  ++builds_;
  auto eq = std::make_shared<const SystemOrbitEquations>(*s, word_, N_);
  if (kept_.size() == keep_) kept_.pop_back();
  kept_.insert(kept_.begin(), {value, eq});
  return eq;
}

namespace {

// The branch in scaled coordinates ζ = (z / w, λ / wλ): the orbit equations at the parameter λ.
class OrbitCurve : public WeightedCurve {
 public:
  OrbitCurve(const LinearSystem& s, const SystemOrbit& o, const SystemParameter& p, const Eigen::VectorXd& z0)
      : word_(o.word), N_(o.periods), cache_(s, p, o.word, o.periods) {
    w_ = (1.0 + z0.array().abs()).matrix();
    wl_ = std::max(1.0, std::abs(p.get(s)));
  }
  Eigen::Index size() const override { return w_.size() + 1; }
  double lambda(const Eigen::VectorXd& zeta) const { return zeta[w_.size()] * wl_; }
  Eigen::VectorXd z(const Eigen::VectorXd& zeta) const { return zeta.head(w_.size()).cwiseProduct(w_); }
  Eigen::VectorXd zeta(const Eigen::VectorXd& z, double lambda) const {
    Eigen::VectorXd q(size());
    q << z.cwiseQuotient(w_), lambda / wl_;
    return q;
  }
  // The system at λ, or nullopt where the equations mean nothing (Ω ≤ 0, M not positive
  // definite). The physical edges b ≥ 0, s ≥ b are bounds of the walk instead: a step may cross
  // them, to be located there (the equations hold on either side).
  std::optional<LinearSystem> system(double lambda) const { return cache_.system(lambda); }
  std::shared_ptr<const SystemOrbitEquations> equations(double lambda) const { return cache_.at(lambda); }
  // The orbit at ζ; the last one kept (a bisection's judge and its next seed ask for the same).
  std::optional<SystemOrbit> orbit(const Eigen::VectorXd& zeta) const {
    if (last_zeta_.size() == zeta.size() && last_zeta_ == zeta) return last_orbit_;
    const auto eq = equations(lambda(zeta));
    last_zeta_ = zeta;
    last_orbit_ = eq ? std::optional<SystemOrbit>(system_orbit_at(*eq, z(zeta))) : std::nullopt;
    return last_orbit_;
  }
  // The parameter's column is a central difference (the flows' dependence on Ω enters every
  // exponential; V, b and s enter linearly, but one route for all keeps this short); the
  // unknowns' columns are the closed form's.
  bool evaluate(const Eigen::VectorXd& zeta, Eigen::VectorXd& F, Eigen::MatrixXd* J) override {
    const double l = lambda(zeta);
    const auto eq = equations(l);
    if (!eq) return false;
    const Eigen::VectorXd zz = z(zeta);
    Eigen::MatrixXd Jz;
    eq->evaluate(zz, F, J ? &Jz : nullptr);
    if (!F.allFinite()) return false;
    if (!J) return true;
    const double h = 1e-6 * wl_;
    const auto ep = equations(l + h), em = equations(l - h);
    if (!ep || !em) return false;
    Eigen::VectorXd Fp, Fm;
    ep->evaluate(zz, Fp, nullptr);
    em->evaluate(zz, Fm, nullptr);
    J->resize(F.size(), size());
    J->leftCols(w_.size()) = Jz * w_.asDiagonal();
    J->col(w_.size()) = (Fp - Fm) / (2 * h) * wl_;
    return J->allFinite();
  }

  const std::vector<JointDomain>& word() const { return word_; }

 private:
  std::vector<JointDomain> word_;
  int N_;
  mutable SystemEquationsCache cache_;
  mutable Eigen::VectorXd last_zeta_;
  mutable std::optional<SystemOrbit> last_orbit_;
  Eigen::VectorXd w_;
  double wl_ = 1.0;
};

// What is watched at a branch point: each check's verdict and each switching's transversality
// (falling: true to false), and the stability tests (crossing: a sign change).
struct Watch {
  std::vector<char> ok;
  std::vector<std::string> names;
  std::vector<EventKind> kinds;
  double pd = NAN, ns = NAN, fold = NAN;
};

EventKind check_kind(const SystemOrbit& o, const SystemOrbitCheck& c) {
  if (c.condition == "duration") {
    const SystemSwitchingPoint& p = o.points[c.segment];
    return p.domain[p.contact] == 0 ? EventKind::stick_vanishing : EventKind::flight_vanishing;
  }
  if (c.condition == "crossing force") return EventKind::stick_onset;
  if (c.condition == "stays in its domain" && c.detail.find("'s w ") != std::string::npos) return EventKind::grazing;
  return EventKind::inadmissible;  // a stick interrupted inside, or a stick start that cannot hold
}

Watch watch(const SystemOrbit& o, double tangent_lambda) {
  Watch w;
  for (const SystemOrbitCheck& c : o.checks) {
    w.ok.push_back(c.margin > 0.0);  // the margin's zero, not the verdict's tolerance: no bias in the parameter
    w.names.push_back(c.condition + " at segment " + std::to_string(c.segment + 1) + ": " + c.detail);
    w.kinds.push_back(check_kind(o, c));
  }
  for (std::size_t j = 0; j < o.arrival_rates.size(); ++j) {
    w.ok.push_back(o.arrival_rates[j] > kTransversal);
    w.names.push_back("segment " + std::to_string(j + 1) + " " + joint_domain_text(o.word[j]) + " ends tangentially (its switching's rate reaches 0)");
    w.kinds.push_back(EventKind::grazing);
  }
  if (o.transversal) {
    const int m = static_cast<int>(o.monodromy.rows());
    w.pd = (o.monodromy + Eigen::MatrixXd::Identity(m, m)).determinant();
    // The complex multipliers outside the unit circle, counted: a pair crossing it changes the
    // count by 2 (a real pair whose product passes 1, a neutral saddle, does not).
    int outside = 0;
    for (const auto& mu : o.eigenvalues) outside += std::abs(mu.imag()) > 1e-9 * std::abs(mu) && std::abs(mu) > 1.0;
    w.ns = outside % 4 == 0 ? 1.0 : -1.0;
  }
  w.fold = tangent_lambda;
  return w;
}

// Which watched quantity changed between a and b (index into ok; then -1 pd, -2 ns, -3 fold).
std::vector<int> changes(const Watch& a, const Watch& b) {
  std::vector<int> out;
  for (std::size_t i = 0; i < a.ok.size() && i < b.ok.size(); ++i)
    if (a.ok[i] && !b.ok[i]) out.push_back(static_cast<int>(i));
  auto flips = [](double x, double y) { return std::isfinite(x) && std::isfinite(y) && (x < 0) != (y < 0) && std::abs(x) < 1e4 && std::abs(y) < 1e4; };
  if (flips(a.pd, b.pd)) out.push_back(-1);
  if (flips(a.ns, b.ns)) out.push_back(-2);
  if (flips(a.fold, b.fold)) out.push_back(-3);
  return out;
}

bool same_side(const Watch& a, const Watch& b, int i) {
  if (i >= 0) return static_cast<std::size_t>(i) < b.ok.size() && b.ok[i] == a.ok[i];
  const double x = i == -1 ? a.pd : i == -2 ? a.ns : a.fold, y = i == -1 ? b.pd : i == -2 ? b.ns : b.fold;
  return std::isfinite(y) && (x < 0) == (y < 0);
}

std::string event_name(const Watch& w, int i, std::string* detail) {
  if (i >= 0) {
    *detail = w.names[i];
    return std::string(event_kind_name(w.kinds[i]));
  }
  *detail = i == -1 ? "a multiplier through -1 (det(M + I) = 0)" : i == -2 ? "a complex pair of multipliers crosses the unit circle"
                                                                          : "the branch turns back in the parameter";
  return std::string(event_kind_name(i == -1 ? EventKind::period_doubling : i == -2 ? EventKind::neimark_sacker : EventKind::fold));
}

// The word beyond a structural end where a rewrite names it: a vanished segment removed (its
// neighbours merged when they are equal), or a stick inserted at a crossing that turns into a
// stick (s = b only: with s > b the stick that begins may last a finite time, a jump that the
// simulation decides). "not named (why)" otherwise.
std::string beyond(const LinearSystem& s, const SystemOrbit& o, const SystemOrbitCheck* c, EventKind kind) {
  if (kind == EventKind::period_doubling) return "not named (the doubled orbit branches off here; it is not followed)";
  if (kind == EventKind::neimark_sacker) return "not named (a torus, not a periodic orbit, branches off)";
  if (kind == EventKind::fold) return "not named (the branch of the same word turns back)";
  std::vector<JointDomain> w = o.word;
  const std::size_t M = w.size();
  std::string swapped;
  if (c && (kind == EventKind::stick_vanishing || kind == EventKind::flight_vanishing)) {
    if (M <= 2) return "not named (removing a segment leaves fewer than two)";
    // The segment between two switches vanishes: they meet. Of one contact, the letters either
    // side merge (or differ in it alone); of two, their order swaps: the letter between becomes
    // the one with the other contact switched first.
    const std::size_t j = static_cast<std::size_t>(c->segment);
    const JointDomain &a = w[(j + M - 1) % M], &b = w[(j + 1) % M];
    std::vector<int> differ;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i] != b[i]) differ.push_back(static_cast<int>(i));
    if (differ.size() == 2) {
      JointDomain L = a;
      const int first = w[j][differ[0]] == a[differ[0]] ? differ[0] : differ[1];  // the one that had not switched in w[j]
      L[first] = b[first];
      w[j] = L;
      swapped = " (the switches of contacts " + std::to_string(differ[0] + 1) + " and " + std::to_string(differ[1] + 1) + " meet; beyond, their order swaps)";
    } else {
      w.erase(w.begin() + static_cast<long>(j));
      for (bool merged = true; merged && w.size() > 1;) {  // equal neighbours merge, cyclically
        merged = false;
        for (std::size_t k = 0; k < w.size() && !merged; ++k)
          if (w[k] == w[(k + 1) % w.size()]) w.erase(w.begin() + static_cast<long>((k + 1) % w.size())), merged = true;
      }
    }
  } else if (c && kind == EventKind::stick_onset) {
    const int k = o.points[c->segment].contact;
    if (s.contacts[k].s != s.contacts[k].b) return "not named (s > b: the stick that begins may last a finite time; simulate beyond)";
    JointDomain L = w[c->segment];
    L[k] = 0;
    w.insert(w.begin() + c->segment, L);
  } else if (kind == EventKind::grazing) {
    return "not named (whether the contact sticks or crosses where it touches is not decided here; simulate beyond)";
  } else {
    return "not named (a stick's force reaches its limit where it starts or inside it; that rewrite is not derived for several masses; simulate beyond)";
  }
  try {
    switching_contacts(s, w);
  } catch (const InputError&) {
    return "not named (the rewritten word has letters that differ in two contacts: a simultaneous switch)";
  }
  return joint_describe(w, o.periods) + swapped;
}

// A complex pair of multipliers on the unit circle (to the bisection's precision).
bool on_circle(const SystemOrbit& o) {
  for (const auto& mu : o.eigenvalues)
    if (std::abs(mu.imag()) > 1e-9 * std::abs(mu) && std::abs(std::abs(mu) - 1.0) < 1e-4) return true;
  return false;
}

struct Walker {
  OrbitCurve& curve;
  ArclengthTracker& tracker;
  const SystemContinuationOptions& o;
  SystemBranch& b;
  std::string lower_detail, upper_detail;
  // The trial orbits' tolerance: near a vanishing segment the equations turn singular and
  // their rounding floor rises (~1e-10); a trial is a side's witness, not a branch point.
  double trial_tolerance = 1e-9;

  // Bisection in arclength along the predictor from (za, ta) over (0, h], zb the corrected point
  // at h: `side` says true on the old side. A trial point the corrector cannot reach (near a
  // vanishing segment the equations turn singular) or cannot judge counts as beyond, its
  // predictor standing in for it, so that the bracket closes on the last point of the branch.
  ArcBracket locate(const Eigen::VectorXd& za, const Eigen::VectorXd& ta, double h, const Eigen::VectorXd& zb,
                    const std::function<std::optional<bool>(const Eigen::VectorXd&)>& side) {
    ArcBracket br{0.0, h, za, zb};
    Eigen::VectorXd z;
    while (std::abs(curve.lambda(br.zl) - curve.lambda(br.zr)) > o.tolerance && br.sr - br.sl > 1e-15 * h) {
      const double s = 0.5 * (br.sl + br.sr);
      const bool ok = tracker.point_at(za, ta, s, o.corrector_tolerance, z);
      const std::optional<bool> left = ok ? side(z) : std::nullopt;
      if (left && *left) br.sl = s, br.zl = z;
      else br.sr = s, br.zr = ok ? z : Eigen::VectorXd(za + s * ta);
    }
    return br;
  }

  // Bisection in the parameter between the old side's ζa and ζb: each trial orbit solved by
  // Newton at its value from the last one on the old side; one that does not converge counts as
  // beyond. Unlike a bisection in arclength, it closes also where the corrector cannot reach
  // beyond a vanishing segment (the equations turn singular there). Not for folds.
  // Nullopt where a trial leaves the valid set (b > s): the change is the bound's, not an event.
  std::optional<ArcBracket> locate_in_lambda(const Eigen::VectorXd& za, const Eigen::VectorXd& zb,
                                             const std::function<std::optional<bool>(const Eigen::VectorXd&)>& side) {
    ArcBracket br{curve.lambda(za), curve.lambda(zb), za, zb};
    auto last = curve.orbit(za);
    while (last && std::abs(br.sr - br.sl) > o.tolerance) {
      const double l = 0.5 * (br.sl + br.sr);
      const auto eq = curve.equations(l);
      std::optional<bool> left;
      Eigen::VectorXd z;
      if (eq) {
        SystemOrbitOptions so;
        so.tolerance = trial_tolerance;
        SystemOrbit t;
        try {
          t = solve_system_orbit(*eq, last->points, so);
        } catch (const InputError&) {
          return std::nullopt;
        }
        if (t.converged) {
          z = curve.zeta(eq->unknowns(t.points), l);
          left = side(z);
        }
      }
      if (left && *left) br.sl = l, br.zl = z, last = curve.orbit(z);
      else br.sr = l, br.zr = z.size() ? z : br.zr;
    }
    return br;
  }

  // One direction from (ζ0, t0); appends its points (in walk order) and its end.
  void run(Eigen::VectorXd zeta, Eigen::VectorXd t, Direction d, std::vector<SystemBranchPoint>& pts) {
    const double tol = o.corrector_tolerance;
    StepControl sc;
    sc.initial = o.initial_step;
    sc.max = o.max_step;
    SystemBranchEnd end{d, "step-limit", curve.lambda(zeta), 0.0, "", ""};
    const auto orbit = curve.orbit(zeta);
    if (!orbit) {
      b.ends.push_back({d, "no-start", curve.lambda(zeta), 0.0, "the orbit cannot be evaluated at the start", ""});
      return;
    }
    Watch prev = watch(*orbit, t[t.size() - 1]);
    Eigen::VectorXd zprev = zeta, tprev = t;
    const std::optional<double> bound = d == Direction::up ? o.upper_bound : o.lower_bound;
    const std::string& bound_detail = d == Direction::up ? upper_detail : lower_detail;
    WalkCounts counts;
    const WalkEnd we = walk(tracker, sc, zeta, t, o.max_steps, tol, nullptr, [&](const ArcStep& st) {
      const auto ob = curve.orbit(st.zeta);
      if (!ob) return Control::go;
      const Watch now = watch(*ob, st.tangent[st.tangent.size() - 1]);
      const double l = curve.lambda(st.zeta);
      std::vector<int> ch = changes(prev, now);
      const bool past = bound && (d == Direction::up ? l >= *bound : l <= *bound);
      if (ch.empty() && !past) {
        pts.push_back({l, *ob});
        prev = now, zprev = st.zeta, tprev = st.tangent;
        return Control::go;
      }
      // Locate each change in arclength. The first along the branch ends the direction; of those
      // at the same place (a vanishing segment takes its neighbours' margins with it), the
      // specific one (event_priority: a vanishing before the margins it makes vanish).
      struct Found {
        int i;
        ArcBracket br;
        EventKind kind;
      };
      std::vector<Found> found;
      // A step over a fold: λ is not monotone along it, so a bisection in λ would close on the
      // old sheet at the far point's value; every change is then located in arclength (one unit
      // to compare them by: the fold first, a change on the sheet beyond it later).
      const bool over_fold = std::find(ch.begin(), ch.end(), -3) != ch.end();
      for (int i : ch) {
        const auto judge = [&](const Eigen::VectorXd& z) -> std::optional<bool> {
          ++b.event_solves;
          const auto oz = curve.orbit(z);
          if (!oz) return std::nullopt;
          Eigen::VectorXd tz = tprev;  // the tangent only for a fold (it costs a Jacobian)
          if (i == -3 && !tracker.tangent(z, tprev, tz)) return std::nullopt;
          return same_side(prev, watch(*oz, tz[tz.size() - 1]), i);
        };
        const bool in_arclength = i == -3 || over_fold;
        const std::optional<ArcBracket> located_at = in_arclength ? locate(zprev, tprev, st.h, st.zeta, judge) : locate_in_lambda(zprev, st.zeta, judge);
        if (!located_at) continue;
        ArcBracket br = *located_at;
        if (!in_arclength) br.sl = std::abs(br.sl - curve.lambda(zprev));  // the distance from the step's start
        if (i == -2)
          if (const auto oz = curve.orbit(br.zl); !(oz && on_circle(*oz))) continue;  // a pair met on the real axis outside the circle: no NS
        found.push_back({i, br, i >= 0 ? prev.kinds[i] : i == -1 ? EventKind::period_doubling : i == -2 ? EventKind::neimark_sacker : EventKind::fold});
      }
      const Found* pick = nullptr;
      for (const Found& f : found)
        if (!pick || f.br.sl < pick->br.sl) pick = &f;
      double best = INFINITY;
      bool located = false;
      if (pick) {
        const double at = curve.lambda(pick->br.zl);
        for (const Found& f : found)
          if (std::abs(curve.lambda(f.br.zl) - at) <= 1e3 * o.tolerance && event_priority(f.kind) < event_priority(pick->kind)) pick = &f;
        const int i = pick->i;
        const ArcBracket& br = pick->br;
        const auto oz = curve.orbit(br.zl);  // the last point on the old side: its margin is the event's ~0
        std::string detail;
        end.event = event_name(oz && i >= 0 ? watch(*oz, 0.0) : prev, i, &detail);
        end.detail = detail;
        // A tangential switching there (a flight that starts and ends at zero rate, say) makes the
        // roots double: resolved to ~1e-8 in phase only, so the value is not good to its bracket.
        if (oz && !oz->transversal)
          end.detail += "; a switching is tangential here (double roots, resolved to ~1e-8 in phase): the value is good to ~1e-6 only, not to its bracket";
        end.value = curve.lambda(br.zl);
        end.bracket = std::abs(curve.lambda(br.zr) - curve.lambda(br.zl));
        const SystemOrbitCheck* ck = oz && i >= 0 && static_cast<std::size_t>(i) < oz->checks.size() ? &oz->checks[i] : nullptr;
        end.beyond = oz ? beyond(curve.system(end.value).value_or(LinearSystem{}), *oz, ck, pick->kind) : "not named (no orbit at the end)";
        if (oz) pts.push_back({end.value, *oz}), located = true;
        best = br.sl;
      }
      if (best == INFINITY && !past) {  // nothing confirmed: an ordinary step
        pts.push_back({l, *ob});
        prev = now, zprev = st.zeta, tprev = st.tangent;
        return Control::go;
      }
      if (past && !(best < INFINITY && (d == Direction::up ? end.value < *bound : end.value > *bound))) {
        const ArcBracket br = locate(zprev, tprev, st.h, st.zeta, [&](const Eigen::VectorXd& z) -> std::optional<bool> {
          const double lz = curve.lambda(z);
          return d == Direction::up ? lz < *bound : lz > *bound;
        });
        if (located) pts.pop_back();
        end = SystemBranchEnd{d, "range-end", curve.lambda(br.zl), std::abs(curve.lambda(br.zr) - curve.lambda(br.zl)), bound_detail, ""};
        if (auto oz = curve.orbit(br.zl)) pts.push_back({end.value, *oz});
      }
      return Control::stop;
    }, &counts);
    if (we == WalkEnd::min_step) end.event = "min-step", end.detail = "the step fell below its minimum";
    if (we == WalkEnd::corrector) end.event = "corrector-failure", end.detail = "the corrector failed (the parameter leaves the valid set, or the equations are singular)";
    if (we != WalkEnd::stopped && !pts.empty()) end.value = pts.back().value;
    b.steps += counts.accepted;
    b.rejected += counts.rejected;
    b.ends.push_back(end);
  }
};

}  // namespace

SystemBranch continue_system_orbit(const LinearSystem& s, const SystemOrbit& start, const SystemParameter& param,
                                   const SystemContinuationOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SystemBranch b;
  b.word = start.word;
  b.periods = start.periods;
  b.param = param;
  if (!start.converged || !start.admissible) {
    b.reason = "no admissible orbit at the start: " + start.reason;
    return b;
  }
  const SystemOrbitEquations eq(s, start.word, start.periods);
  const Eigen::VectorXd z0 = eq.unknowns(start.points);
  OrbitCurve curve(s, start, param, z0);
  CorrectorOptions co;
  ArclengthTracker tracker(curve, co);
  const Eigen::VectorXd zeta0 = curve.zeta(z0, param.get(s));
  // The valid set's edges (b ≤ s, b ≥ 0) end a branch as bounds do, by name, not by a failing corrector.
  SystemContinuationOptions ov = o;
  std::string lower = "the bound", upper = "the bound";
  auto tighten = [](std::optional<double>& bound, double edge, bool up, std::string& detail, std::string why) {
    if (!bound || (up ? edge < *bound : edge > *bound)) bound = edge, detail = std::move(why);
  };
  if (param.kind == SystemParameter::b) {
    const Contact& c = s.contacts[param.contact];
    tighten(ov.upper_bound, c.s, true, upper, "b reaches s = " + number_text(c.s, 6) + " (b ≤ s)");
    tighten(ov.lower_bound, 0.0, false, lower, "b reaches 0 (b ≥ 0)");
  }
  if (param.kind == SystemParameter::s) {
    const Contact& c = s.contacts[param.contact];
    tighten(ov.lower_bound, c.b, false, lower, "s reaches b = " + number_text(c.b, 6) + " (s ≥ b)");
  }
  Walker w{curve, tracker, ov, b, lower, upper};
  std::vector<SystemBranchPoint> down, up;
  for (Direction d : {Direction::down, Direction::up}) {
    if (o.direction != Direction::both && o.direction != d) continue;
    if (const auto& edge = d == Direction::up ? ov.upper_bound : ov.lower_bound; edge && *edge == param.get(s)) {
      b.ends.push_back({d, "range-end", *edge, 0.0, d == Direction::up ? upper : lower, ""});  // the start is on the edge
      continue;
    }
    Eigen::VectorXd e = Eigen::VectorXd::Zero(curve.size()), t;
    e[curve.size() - 1] = d == Direction::up ? 1.0 : -1.0;
    if (!tracker.tangent(zeta0, e, t)) {
      b.reason = "the equations are singular at the start: no tangent";
      return b;
    }
    w.run(zeta0, t, d, d == Direction::up ? up : down);
  }
  for (auto it = down.rbegin(); it != down.rend(); ++it) b.points.push_back(*it);
  b.points.push_back({param.get(s), start});
  for (const auto& p : up) b.points.push_back(p);
  // Unstable stretches, from consecutive points.
  for (std::size_t i = 0; i + 1 < b.points.size(); ++i) {
    const SystemOrbit &p = b.points[i].orbit, &q = b.points[i + 1].orbit;
    if (p.stable && q.stable) continue;
    const double lo = std::min(b.points[i].value, b.points[i + 1].value), hi = std::max(b.points[i].value, b.points[i + 1].value);
    if (!b.unstable.empty() && b.unstable.back().second >= lo) b.unstable.back().second = std::max(hi, b.unstable.back().second);
    else b.unstable.push_back({lo, hi});
  }
  b.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

std::string parameter_value_text(const SystemParameter& p, double v, int digits) {
  std::ostringstream os;
  os.precision(digits);
  os << p.name() << " = " << v;
  return os.str();
}

void check_forced_range(const std::string& command, const LinearSystem& s, const SystemParameter& p, double from, double to) {
  if (!(std::isfinite(from) && std::isfinite(to) && from < to))
    throw InputError(command + ": --from " + number_text(from) + " --to " + number_text(to) + ": the range must be finite with from < to");
  for (double v : {from, to}) {
    LinearSystem q = s;
    p.set(q, v);
    try {
      q.validate();
    } catch (const InputError& e) {
      throw InputError(command + ": at " + parameter_value_text(p, v) + ": " + e.what());
    }
    if (q.forcing.isZero() || !(q.omega > 0.0))
      throw InputError(command + ": at " + parameter_value_text(p, v) + " the system is unforced (forcing = 0 or omega <= 0); " + command +
                       " takes forced systems");
  }
}

}  // namespace stickslip
