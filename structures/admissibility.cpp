#include "stickslip/admissibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "stickslip/flight_map.hpp"
#include "stickslip/force_criteria.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {
std::string g(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}
}  // namespace

std::string_view condition_name(Condition c) {
  switch (c) {
    case Condition::duration: return "duration";
    case Condition::phases_close: return "phases close";
    case Condition::flight_inside_domain: return "flight inside domain";
    case Condition::stick_end: return "stick end";
    case Condition::crossing: return "crossing";
    case Condition::stick_start: return "stick start";
    case Condition::grazing_junction: return "grazing";
  }
  return "?";
}

const AdmissibilityCheck* Admissibility::first_failure() const {
  for (const auto& c : checks)
    if (!c.ok) return &c;
  return nullptr;
}

const AdmissibilityCheck* Admissibility::tightest() const {
  const AdmissibilityCheck* t = nullptr;
  for (const auto& c : checks)
    if (!t || c.margin < t->margin) t = &c;
  return t;
}

std::string Admissibility::reason() const {
  const AdmissibilityCheck* f = first_failure();
  if (!f) return "";
  return std::string(condition_name(f->kind)) + " fails at map " + std::to_string(f->map + 1) +
         (f->detail.empty() ? "" : ": " + f->detail) + " (margin " + g(f->margin) + ")";
}

namespace {

// The checks of one root, each added with its margin; its words and numbers are formed only when
// the texts were asked for.
class Checker {
 public:
  Checker(const EquationSystem& sys, const Eigen::VectorXd& u, AdmissibilityText text)
      : sys_(sys), u_(u), p_(sys.parameters()), text_(text == AdmissibilityText::full),
        flights_{FlightMap(p_, 1), FlightMap(p_, 2)}, stick_(p_) {
    // Margins are made dimensionless: durations in excitation periods, forces by the force scale,
    // velocities by the force scale over the fastest rate, force rates by the force scale times it.
    fs_ = sys.force_scale();
    rate_ = p_.fastest_rate();
    vs_ = fs_ / rate_;
  }

  Admissibility run();

 private:
  template <class Detail>
  AdmissibilityCheck& add(Condition c, std::size_t k, double margin, Detail&& detail) {
    AdmissibilityCheck a;
    a.kind = c;
    a.map = k;
    a.margin = margin;
    a.ok = margin > 0.0;
    if (text_) {
      a.condition = condition_name(c);
      a.detail = detail();
    }
    out_.ok = out_.ok && a.ok;
    out_.checks.push_back(std::move(a));
    return out_.checks.back();
  }
  void durations();
  void flight(std::size_t k);
  void stick(std::size_t k);
  void junction(std::size_t k);

  const EquationSystem& sys_;
  const Eigen::VectorXd& u_;
  const Parameters& p_;
  bool text_;
  const FlightMap flights_[2];
  const StickMap stick_;
  double fs_ = 1.0, rate_ = 1.0, vs_ = 1.0;
  Admissibility out_;
};

// 1. Durations, and the phases' total.
void Checker::durations() {
  const Structure& s = sys_.structure();
  double total = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double tau = sys_.duration(u_, k);
    total += sys_.phase_length(u_, k);
    add(Condition::duration, k, sys_.phase_length(u_, k) / (2.0 * std::numbers::pi),
        [&] { return "P" + std::to_string(s.map(k)) + " lasts " + g(tau); });
  }
  if (!sys_.autonomous()) {  // an autonomous orbit's phases close by construction (the period is an unknown)
    const double closure = std::abs(total - 2.0 * std::numbers::pi * s.periods());
    add(Condition::phases_close, s.size() - 1, 1.0 - closure * 1e9, [&] { return "the phases advance by 2πN to within " + g(closure); });
  }
}

// 2. The flight's first return is its end, and it does not graze on the way.
void Checker::flight(std::size_t k) {
  const int m = sys_.structure().map(k);
  const Eigen::Vector2d a = sys_.point(u_, k);
  const double tau = sys_.duration(u_, k);
  const bool tangent = sys_.contact_order(k) == 2;
  // The same root as the orbit's end up to its conditioning (the residual moves a nearly
  // tangential arrival by residual/F): a return counts as earlier beyond 1e-5 of the flight.
  const Arrival r = flights_[m - 1](a[0], p_.V, a[1], tau * (1.0 + 1e-5) + 1e-12, tangent);
  const double early = r.returned() ? (tau - r.duration) / tau : 0.0;
  if (!r.returned() || early > 1e-5) {
    add(Condition::flight_inside_domain, k, -std::abs(early), [&] {
      return r.returned() ? "P" + std::to_string(m) + " first returns to y = V at " + g(r.duration) + ", before its end " + g(tau)
                          : "P" + std::to_string(m) + " cannot start or does not return";
    }).flight = r.returned() ? FlightFailure::early_return : FlightFailure::no_return;
    return;
  }
  double clearance = INFINITY;
  for (const auto& mn : flights_[m - 1].interior_minima(a[0], p_.V, a[1], tau, tangent))
    if (mn.t > 1e-9 * tau && mn.t < tau * (1 - 1e-9)) clearance = std::min(clearance, mn.g);
  AdmissibilityCheck& c = add(Condition::flight_inside_domain, k, std::isfinite(clearance) ? clearance / vs_ : 1.0, [&] {
    return std::isfinite(clearance) ? "closest interior approach to y = V: " + g(clearance) : std::string("no interior approach to y = V");
  });
  if (!c.ok) c.flight = FlightFailure::grazing;
}

// 3. The stick's first exit is the prescribed one, at its end.
void Checker::stick(std::size_t k) {
  const int next = sys_.structure().map(k + 1);
  const Eigen::Vector2d a = sys_.point(u_, k), b = sys_.point(u_, k + 1);
  const double tau = sys_.duration(u_, k);
  const StickEnd e = stick_(a[0], a[1], tau * (1.0 + 1e-5) + 1e-12);
  const bool right = e.ended && e.leaves_to == next && std::abs(e.duration - tau) <= 1e-5 * tau + 1e-12;
  if (!right) {
    add(Condition::stick_end, k, -1.0, [&] {
      return e.ended ? "the stick first ends towards Omega" + std::to_string(e.leaves_to) + " after " + g(e.duration) +
                           ", not towards Omega" + std::to_string(next) + " after " + g(tau)
                     : std::string("the stick does not end");
    });
    return;
  }
  const BoundaryForces f = boundary_forces(p_, b[0], b[1]);
  const double exit_rate = next == 1 ? f.DF1 : -f.DF2;  // F1 rising / F2 falling at the exit
  add(Condition::stick_end, k, exit_rate / (fs_ * rate_),
      [&] { return std::string(next == 1 ? "F1 rises" : "F2 falls") + " to 0 at rate " + g(next == 1 ? f.DF1 : f.DF2); });
}

// 3, 4. The junction after map k (point k+1): the forces there.
void Checker::junction(std::size_t k) {
  const int m = sys_.structure().map(k), next = sys_.structure().map(k + 1);
  const Eigen::Vector2d b = sys_.point(u_, k + 1);
  const BoundaryForces f = boundary_forces(p_, b[0], b[1]);
  if (m != 0 && next != 0 && next != m) {
    // Arriving from Ω_m (its acceleration K_m pointing to the boundary), the belt cannot hold the
    // mass (the static force of the other domain points away from the stick region).
    const double margin = m == 1 ? std::min(-f.K1, -f.F2) : std::min(f.K2, f.F1);
    add(Condition::crossing, k, margin / fs_, [&] {
      return std::string(m == 1 ? "1->2" : "2->1") + " needs both forces " + (m == 1 ? "< 0" : "> 0") + ": F1 = " +
             g(m == 1 ? f.K1 : f.F1) + ", F2 = " + g(m == 1 ? f.F2 : f.K2);
    });
  } else if (m != 0 && next == 0) {
    add(Condition::stick_start, k, std::min(-f.F1, f.F2) / fs_, [&] { return "needs F1 < 0 < F2: F1 = " + g(f.F1) + ", F2 = " + g(f.F2); });
  } else if (m != 0 && next == m) {
    const double F = f.K(m);
    add(Condition::grazing_junction, k, 1e-9 - std::abs(F) / fs_,
        [&] { return "a grazing junction needs F" + std::to_string(m) + " = 0: it is " + g(F); });
  }
}

Admissibility Checker::run() {
  durations();
  for (std::size_t k = 0; k < sys_.structure().size(); ++k) {
    const int m = sys_.structure().map(k);
    if (sys_.duration(u_, k) > 0.0) (m != 0 ? flight(k) : stick(k));
    junction(k);
  }
  return std::move(out_);
}

}  // namespace

Admissibility check_admissibility(const EquationSystem& sys, const Eigen::VectorXd& u, AdmissibilityText text) {
  return Checker(sys, u, text).run();
}

}  // namespace stickslip
