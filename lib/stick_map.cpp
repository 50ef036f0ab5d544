#include "stickslip/stick_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stickslip {

StickMap::StickMap(const Parameters& p) : p_(p), model_{p.domain_model(1), p.domain_model(2)} {
  const double k3 = std::max(std::abs(model_[0].cubic), std::abs(model_[1].cubic));
  M3_ = (std::abs(p.A0) * p.omega * p.omega * p.omega + 6.0 * k3 * std::abs(p.V * p.V * p.V)) * (1.0 + 1e-12);
}

double StickMap::boundary_force(int alpha, double x, double phase) const { return model_[alpha - 1].static_force(x, phase); }

// Both exits are watched in the same steps, so the search ends at the earliest one:
// G1 = -F1 and G2 = F2 are positive while sticking; G_α = 0 ends the stick towards Ω_α.
StickEnd StickMap::operator()(double x0, double phase0, double horizon) const { return search(0, x0, phase0, horizon); }

namespace {
// The rate the searches along a stick step by (their certificates hold for any step): the
// forcing's Ω; without forcing, where Ω means nothing, the scene's fastest rate.
double stick_rate(const Parameters& p) { return p.A0 != 0.0 ? p.omega : p.fastest_rate(); }

// The roots of dF_α/dt on (φ0, φ1) along a stick with a cubic spring, certified one level of
// derivatives up (G = ±dF/dt, |G'''| = |d⁴F/dt⁴| = |A0| Ω⁴ |cos φ|, since x is linear in t).
template <class Visit>
void stationary_phases_numeric(const Parameters& p, const DomainModel<double>& m, double x0, double phase0,
                               double phase1, Visit&& visit) {
  const double W = p.omega, V = p.V, k = m.cubic, tau = (phase1 - phase0) / W;
  double sign = 1.0;  // flips at each root, so that G > 0 left of the next one
  auto at = [&](double t) {
    const double phase = phase0 + W * t, x = x0 + V * t, sn = std::sin(phase), cs = std::cos(phase);
    RootSample r;
    r.t = t;
    r.x = x;
    r.g = sign * (-p.A0 * W * sn - (m.c + 3.0 * k * x * x) * V);
    r.g1 = sign * (-p.A0 * W * W * cs - 6.0 * k * x * V * V);
    r.g2 = sign * (p.A0 * W * W * W * sn - 6.0 * k * V * V * V);
    return r;
  };
  const double M = std::abs(p.A0) * W * W * W * W * (1.0 + 1e-12);
  auto bound = [&](const RootSample&, const RootSample&) { return M; };
  RootSearchStats stats;
  RootSample a = at(0.0);
  if (a.g < 0.0 || (a.g == 0.0 && a.g1 < 0.0)) {
    sign = -1.0;
    a = at(0.0);
  }
  const double h = 0.5 / stick_rate(p);
  for (double t = 0.0; t < tau && !stats.degenerate;) {
    const double t_next = std::min(tau, t + h);
    const RootSample b = at(t_next);
    if (auto br = first_root_in(a, b, at, bound, stats)) {
      const RootSample r = locate_root(*br, at, stats);
      if (r.t >= tau) break;
      visit(phase0 + W * r.t);
      sign = -sign;
      a = at(r.t);
      a.g = 0.0;
      t = r.t;
      continue;
    }
    a = b;
    t = t_next;
  }
}

// The interior stationary phases of F_α along a stick from (x0, φ0) to φ1, each with F_α's value
// there and whether it is a minimum; f(phase, value, is_min) is called for each. With a linear
// spring they are explicit (dF/dφ = -A0 sin φ - c V/Ω = 0); a cubic spring makes dF/dφ depend on
// x = x0 + V t, and they are the certified roots of dF/dt (first_root.hpp) instead.
template <class Visit>
void stationary_phases(const Parameters& p, const DomainModel<double>& m, double x0, double phase0, double phase1, Visit&& f) {
  const double guard = 1e-9 * (1.0 + std::abs(phase1 - phase0));
  auto visit = [&](double phi) {
    if (phi <= phase0 + guard || phi >= phase1 - guard) return;
    const double x = x0 + p.V * (phi - phase0) / p.omega;
    const double curvature = -p.A0 * p.omega * p.omega * std::cos(phi) - 6.0 * m.cubic * x * p.V * p.V;
    f(phi, m.static_force(x, phi), curvature > 0.0);
  };
  if (m.cubic != 0.0) return stationary_phases_numeric(p, m, x0, phase0, phase1, visit);
  if (p.A0 == 0.0) return;
  const double s = -m.c * p.V / (p.A0 * p.omega);
  if (std::abs(s) > 1.0) return;
  const double base[2] = {std::asin(s), std::numbers::pi - std::asin(s)};
  for (double b : base)
    for (double phi = b + 2.0 * std::numbers::pi * std::ceil((phase0 - b) / (2.0 * std::numbers::pi)); phi < phase1;
         phi += 2.0 * std::numbers::pi)
      visit(phi);
}
}  // namespace

double StickMap::interior_margin(double x0, double phase0, double tau, int only) const {
  double margin = INFINITY;
  const double phase1 = phase0 + p_.omega * tau;
  for (int alpha = 1; alpha <= 2; ++alpha) {
    if (only != 0 && alpha != only) continue;
    stationary_phases(p_, model_[alpha - 1], x0, phase0, phase1, [&](double, double F, bool is_min) {
      if (alpha == 2 && is_min) margin = std::min(margin, F);    // a minimum of F2
      if (alpha == 1 && !is_min) margin = std::min(margin, -F);  // a maximum of F1
    });
  }
  return margin;
}

double StickMap::interior_touch(double x0, double phase0, double tau, int beta) const {
  double margin = INFINITY, at = NAN;
  stationary_phases(p_, model_[beta - 1], x0, phase0, phase0 + p_.omega * tau, [&](double phi, double F, bool is_min) {
    const double m = beta == 2 ? (is_min ? F : INFINITY) : (!is_min ? -F : INFINITY);
    if (m < margin) margin = m, at = phi;
  });
  return at;
}

StickEnd StickMap::towards(int alpha, double x0, double phase0, double horizon) const {
  return search(alpha, x0, phase0, horizon);
}

// only = 0: both exits; 1 or 2: that exit alone.
StickEnd StickMap::search(int only, double x0, double phase0, double horizon) const {
  StickEnd out;
  const double W = p_.omega;
  // G_α and its derivatives at time t, from sin and cos of the phase there (shared by both exits).
  auto sample = [&](int alpha, double t, double s, double c) {
    const double sigma = (alpha == 1) ? -1.0 : 1.0;
    const DomainModel<double>& m = model_[alpha - 1];
    const double x = x0 + p_.V * t;
    RootSample r;
    r.t = t;
    r.x = x;
    if (m.cubic == 0.0) {
      r.g = sigma * (p_.A0 * c - m.s - 2.0 * m.d * p_.V - m.c * x);  // boundary_force
      r.g1 = sigma * (-p_.A0 * W * s - m.c * p_.V);
      r.g2 = sigma * (-p_.A0 * W * W * c);
    } else {
      const double V = p_.V, k = m.cubic;
      r.g = sigma * (p_.A0 * c - m.s - 2.0 * m.d * V - (m.c + k * x * x) * x);
      r.g1 = sigma * (-p_.A0 * W * s - (m.c + 3.0 * k * x * x) * V);
      r.g2 = sigma * (-p_.A0 * W * W * c - 6.0 * k * x * V * V);
    }
    return r;
  };
  auto at = [&](int alpha, double t) {
    const double phase = phase0 + W * t;
    return sample(alpha, t, std::sin(phase), std::cos(phase));
  };
  auto at1 = [&](double t) { return at(1, t); };
  auto at2 = [&](double t) { return at(2, t); };
  auto bound = [&](const RootSample&, const RootSample&) { return M3_; };
  auto finish = [&](const RootSample& r, int alpha) {
    out.ended = true;
    out.leaves_to = alpha;
    out.duration = r.t;
    out.x = r.x;
    out.phase = phase0 + W * r.t;
    out.F1 = boundary_force(1, out.x, out.phase);
    out.F2 = boundary_force(2, out.x, out.phase);
    return out;
  };
  RootSample a1 = at1(0.0), a2 = at2(0.0);
  const bool watch1 = only != 2, watch2 = only != 1;
  if (watch2 && a2.g <= 0.0) return finish(a2, 2);  // on the edge of the stick region: ends at once
  if (watch1 && a1.g <= 0.0) return finish(a1, 1);
  const double h = 0.5 / stick_rate(p_);
  for (long k = 0;; ++k) {
    const double t = std::min(horizon, (k + 1) * h);
    const double phase = phase0 + W * t, s = std::sin(phase), c = std::cos(phase);
    const RootSample b1 = sample(1, t, s, c), b2 = sample(2, t, s, c);
    const auto r1 = watch1 ? first_root_in(a1, b1, at1, bound, out.stats) : std::nullopt;
    const auto r2 = watch2 ? first_root_in(a2, b2, at2, bound, out.stats) : std::nullopt;
    if (r1 || r2) {
      const RootSample e1 = r1 ? locate_root(*r1, at1, out.stats) : RootSample{};
      const RootSample e2 = r2 ? locate_root(*r2, at2, out.stats) : RootSample{};
      if (r2 && (!r1 || e2.t <= e1.t)) return finish(e2, 2);
      return finish(e1, 1);
    }
    if (t >= horizon || out.stats.degenerate) break;
    a1 = b1;
    a2 = b2;
  }
  out.duration = horizon;
  out.x = x0 + p_.V * horizon;
  out.phase = phase0 + W * horizon;
  return out;
}

}  // namespace stickslip
