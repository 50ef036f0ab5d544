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
  return f->condition + " fails at map " + std::to_string(f->map + 1) + ": " + f->detail + " (margin " + g(f->margin) + ")";
}

Admissibility check_admissibility(const EquationSystem& sys, const Eigen::VectorXd& u) {
  Admissibility out;
  const Structure& s = sys.structure();
  const Parameters& p = sys.parameters();
  const std::size_t n = s.size();
  const FlightMap flights[2] = {FlightMap(p, 1), FlightMap(p, 2)};
  const StickMap stick(p);
  // Margins are made dimensionless: durations in excitation periods, forces by the force scale,
  // velocities by the force scale over the fastest rate, force rates by the force scale times it.
  const double fs = sys.force_scale();
  const double rate = p.fastest_rate();
  const double vs = fs / rate;
  auto add = [&](std::string cond, std::size_t k, double margin, std::string detail) {
    const bool ok = margin > 0.0;
    out.checks.push_back({std::move(cond), k, margin, ok, std::move(detail)});
    out.ok = out.ok && ok;
  };

  // 1. Durations, and the phases' total.
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tau = sys.duration(u, k);
    total += sys.phase_length(u, k);
    add("duration", k, sys.phase_length(u, k) / (2.0 * std::numbers::pi), "P" + std::to_string(s.map(k)) + " lasts " + g(tau));
  }
  if (!sys.autonomous()) {  // an autonomous orbit's phases close by construction (the period is an unknown)
    const double closure = std::abs(total - 2.0 * std::numbers::pi * s.periods());
    add("phases close", n - 1, 1.0 - closure * 1e9, "the phases advance by 2πN to within " + g(closure));
  }

  for (std::size_t k = 0; k < n; ++k) {
    const int m = s.map(k), next = s.map(k + 1);
    const Eigen::Vector2d a = sys.point(u, k), b = sys.point(u, k + 1);
    const double tau = sys.duration(u, k);
    if (m != 0 && tau > 0.0) {
      // 2. The flight's first return is its end, and it does not graze on the way.
      const bool tangent = sys.contact_order(k) == 2;
      // The same root as the orbit's end up to its conditioning (the residual moves a nearly
      // tangential arrival by residual/F): a return counts as earlier beyond 1e-5 of the flight.
      const Arrival r = flights[m - 1](a[0], p.V, a[1], tau * (1.0 + 1e-5) + 1e-12, tangent);
      const double early = r.returned() ? (tau - r.duration) / tau : 0.0;
      if (!r.returned() || early > 1e-5) {
        add("flight inside domain", k, -std::abs(early),
            r.returned() ? "P" + std::to_string(m) + " first returns to y = V at " + g(r.duration) + ", before its end " + g(tau)
                         : "P" + std::to_string(m) + " cannot start or does not return");
      } else {
        const auto minima = flights[m - 1].interior_minima(a[0], p.V, a[1], tau, tangent);
        double clearance = INFINITY;
        for (const auto& mn : minima)
          if (mn.t > 1e-9 * tau && mn.t < tau * (1 - 1e-9)) clearance = std::min(clearance, mn.g);
        add("flight inside domain", k, std::isfinite(clearance) ? clearance / vs : 1.0,
            std::isfinite(clearance) ? "closest interior approach to y = V: " + g(clearance)
                                     : "no interior approach to y = V");
      }
    }
    if (m == 0 && tau > 0.0) {
      // 3. The stick's first exit is the prescribed one, at its end.
      const StickEnd e = stick(a[0], a[1], tau * (1.0 + 1e-5) + 1e-12);
      const bool right = e.ended && e.leaves_to == next && std::abs(e.duration - tau) <= 1e-5 * tau + 1e-12;
      const BoundaryForces f = boundary_forces(p, b[0], b[1]);
      if (!right) {
        add("stick end", k, -1.0,
            e.ended ? "the stick first ends towards Omega" + std::to_string(e.leaves_to) + " after " + g(e.duration) +
                          ", not towards Omega" + std::to_string(next) + " after " + g(tau)
                    : "the stick does not end");
      } else {
        const double exit_rate = next == 1 ? f.DF1 : -f.DF2;  // F1 rising / F2 falling at the exit
        add("stick end", k, exit_rate / (fs * rate),
            std::string(next == 1 ? "F1 rises" : "F2 falls") + " to 0 at rate " + g(next == 1 ? f.DF1 : f.DF2));
      }
    }
    // 3, 4. The junction after map k (point k+1): the forces there.
    const BoundaryForces f = boundary_forces(p, b[0], b[1]);
    if (m != 0 && next != 0 && next != m) {
      // Arriving from Ω_m (its acceleration K_m pointing to the boundary), the belt cannot hold the
      // mass (the static force of the other domain points away from the stick region).
      const double margin = m == 1 ? std::min(-f.K1, -f.F2) : std::min(f.K2, f.F1);
      add("crossing", k, margin / fs,
          std::string(m == 1 ? "1->2" : "2->1") + " needs both forces " + (m == 1 ? "< 0" : "> 0") + ": F1 = " +
              g(m == 1 ? f.K1 : f.F1) + ", F2 = " + g(m == 1 ? f.F2 : f.K2));
    } else if (m != 0 && next == 0) {
      add("stick start", k, std::min(-f.F1, f.F2) / fs, "needs F1 < 0 < F2: F1 = " + g(f.F1) + ", F2 = " + g(f.F2));
    } else if (m != 0 && next == m) {
      const double F = f.K(m);
      add("grazing", k, 1e-9 - std::abs(F) / fs, "a grazing junction needs F" + std::to_string(m) + " = 0: it is " + g(F));
    }
  }
  return out;
}

}  // namespace stickslip
