#include "stickslip/orbit_measures.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "stickslip/flight_map.hpp"
#include "stickslip/stick_map.hpp"

namespace stickslip {

namespace {

// The largest of g's samples, each interior maximum refined by the parabola through it and its
// neighbours (the error falls from h² to h⁴ at a smooth maximum).
double peak(const std::vector<double>& g) {
  double m = *std::max_element(g.begin(), g.end());
  for (std::size_t i = 1; i + 1 < g.size(); ++i) {
    const double c = g[i + 1] - 2.0 * g[i] + g[i - 1];
    if (g[i] >= g[i - 1] && g[i] >= g[i + 1] && c < 0.0) m = std::max(m, g[i] - (g[i + 1] - g[i - 1]) * (g[i + 1] - g[i - 1]) / (8.0 * c));
  }
  return m;
}

// Running extremes over the maps' samples.
struct Tally {
  double xmin = INFINITY, xmax = -INFINITY, vmax = 0.0, fmax = 0.0, work = 0.0;
  void add(const std::vector<double>& x, const std::vector<double>& v, const std::vector<double>& f) {
    std::vector<double> neg(x.size()), av(v.size()), af(f.size());
    for (std::size_t i = 0; i < x.size(); ++i) neg[i] = -x[i], av[i] = std::abs(v[i]), af[i] = std::abs(f[i]);
    xmax = std::max(xmax, peak(x)), xmin = std::min(xmin, -peak(neg));
    vmax = std::max(vmax, peak(av)), fmax = std::max(fmax, peak(af));
  }
};

// Simpson weights 1 4 2 ... 4 1 over an even number of intervals.
double simpson(const std::vector<double>& g, double h) {
  double s = g.front() + g.back();
  for (std::size_t i = 1; i + 1 < g.size(); ++i) s += (i % 2 ? 4.0 : 2.0) * g[i];
  return s * h / 3.0;
}

// The friction a stick needs to hold the mass on the belt: the static force S_α + s_α against the
// limit it pushes towards (Ω1's where positive, Ω2's where negative; with d1 ≠ d2 the two differ by
// the damper's 2(d1 - d2)V, and between them neither limit is approached: 0).
double holding_force(const StickMap& stick, const Parameters& p, double x, double phase) {
  const double f1 = stick.boundary_force(1, x, phase) + p.domain_model(1).s;
  const double f2 = stick.boundary_force(2, x, phase) + p.domain_model(2).s;
  return f1 > 0.0 ? f1 : f2 < 0.0 ? f2 : 0.0;
}

}  // namespace

OrbitMeasures orbit_measures(const EquationSystem& sys, const Eigen::VectorXd& u) {
  const Parameters& p = sys.parameters();
  const StickMap stick(p);
  OrbitMeasures m;
  m.period = sys.period(u);
  Tally t;
  double stuck = 0.0;
  for (std::size_t k = 0; k < sys.maps(); ++k) {
    const Eigen::Vector2d q = sys.point(u, k);
    const double tau = sys.duration(u, k), h = tau / kMeasureSamples;
    std::vector<double> times(kMeasureSamples + 1);
    for (int i = 0; i <= kMeasureSamples; ++i) times[i] = i * h;
    const int alpha = sys.structure().map(k);
    std::vector<double> x(times.size()), v(times.size(), p.V), f(times.size()), power(times.size(), 0.0);
    if (alpha == 0) {
      stuck += tau;
      for (std::size_t i = 0; i < times.size(); ++i) {
        x[i] = q[0] + p.V * times[i];
        f[i] = holding_force(stick, p, x[i], q[1] + p.omega * times[i]);
      }
    } else {
      const DomainModel<double> dm = p.domain_model(alpha);
      const std::vector<PhaseState<double>> z = FlightMap(p, alpha).states_at(q[0], p.V, q[1], times);
      for (std::size_t i = 0; i < z.size(); ++i) {
        x[i] = z[i].x, v[i] = z[i].y, f[i] = dm.friction(z[i].y);
        power[i] = f[i] * (z[i].y - p.V);
      }
    }
    t.add(x, v, f);
    t.work += simpson(power, h);
  }
  m.max_x = std::max(std::abs(t.xmin), std::abs(t.xmax));
  m.max_v = t.vmax;
  m.amplitude = t.xmax - t.xmin;
  m.max_force = t.fmax;
  m.dissipated = t.work;
  m.stick_fraction = m.period > 0.0 ? stuck / m.period : 0.0;
  return m;
}

std::vector<Eigen::Vector2d> orbit_stroboscopic(const EquationSystem& sys, const Eigen::VectorXd& u, double phase0) {
  if (sys.autonomous()) return {};
  const Parameters& p = sys.parameters();
  const long n = sys.structure().periods();
  std::vector<Eigen::Vector2d> out(static_cast<std::size_t>(n), Eigen::Vector2d::Constant(NAN));
  for (std::size_t k = 0; k < sys.maps(); ++k) {
    const Eigen::Vector2d q = sys.point(u, k);
    const double a = q[1], b = a + sys.phase_length(u, k);
    // The boundaries phase0 + 2πm in [a, b).
    for (long m = static_cast<long>(std::ceil((a - phase0) / (2.0 * M_PI))); phase0 + 2.0 * M_PI * m < b; ++m) {
      const double t = (phase0 + 2.0 * M_PI * m - a) / p.omega;
      const int alpha = sys.structure().map(k);
      Eigen::Vector2d z(q[0] + p.V * t, p.V);
      if (alpha != 0) {
        const PhaseState<double> s = FlightMap(p, alpha).state_at(q[0], p.V, a, t);
        z = {s.x, s.y};
      }
      out[static_cast<std::size_t>(((m % n) + n) % n)] = z;
    }
  }
  return out;
}

}  // namespace stickslip
