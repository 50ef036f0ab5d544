#include "stickslip/system_orbit_measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace stickslip {

namespace {

// The largest value of a sampled smooth function: the largest sample, refined by the vertex of
// the parabola through it and its neighbours where it is interior (never below the sample).
double sampled_max(const std::vector<double>& f) {
  const auto k = static_cast<std::size_t>(std::max_element(f.begin(), f.end()) - f.begin());
  if (k == 0 || k + 1 == f.size()) return f[k];
  const double curvature = f[k - 1] - 2.0 * f[k] + f[k + 1];
  if (curvature >= 0.0) return f[k];
  const double d = f[k + 1] - f[k - 1];
  return std::max(f[k], f[k] - d * d / (8.0 * curvature));
}

// The force that holds stuck contact i at u: towards the limit it pushes (+s with domain 1's row,
// −s with domain 2's), the smaller of the two where it pushes towards neither.
double holding_force(const LinearDomainFlow& flow, int i, const Eigen::VectorXd& u) {
  const double up = flow.stick_force(i, 1).value(u), down = flow.stick_force(i, 2).value(u);
  if (up > 0.0) return up;
  if (down < 0.0) return -down;
  return std::min(std::abs(up), std::abs(down));
}

}  // namespace

SystemOrbitMeasures system_orbit_measures(const SystemOrbitEquations& eq, const SystemOrbit& orbit) {
  const LinearSystem& s = eq.system();
  const int n = s.dofs(), contacts = static_cast<int>(s.contacts.size()), M = static_cast<int>(orbit.points.size());
  SystemOrbitMeasures m;
  m.period = 2.0 * std::numbers::pi * orbit.periods / s.omega;
  m.max_x = m.max_v = m.amplitude = Eigen::VectorXd::Zero(n);
  m.max_force = m.dissipated = m.stick_fraction = Eigen::VectorXd::Zero(contacts);
  Eigen::VectorXd xmax = Eigen::VectorXd::Constant(n, -INFINITY), xmin = Eigen::VectorXd::Constant(n, INFINITY);
  std::vector<std::vector<double>> f(2 * n + contacts, std::vector<double>(kSystemMeasureSamples + 1));
  Eigen::VectorXd u0, u;
  for (int j = 0; j < M; ++j) {
    const SystemSwitchingPoint& p = orbit.points[static_cast<std::size_t>(j)];
    const double end = j + 1 < M ? orbit.points[static_cast<std::size_t>(j + 1)].phase
                                 : orbit.points[0].phase + 2.0 * std::numbers::pi * orbit.periods;
    const double tau = (end - p.phase) / s.omega;
    const LinearDomainFlow& flow = eq.flow(j);
    flow.augment(p.x, p.v, p.phase, u0);
    for (int k = 0; k <= kSystemMeasureSamples; ++k) {
      flow.advance(u0, tau * k / kSystemMeasureSamples, u);
      for (int d = 0; d < n; ++d) {
        f[d][k] = u[d];                      // x_d, for its max and, negated, its min
        f[n + d][k] = std::abs(u[n + d]);    // |v_d|
      }
      for (int i = 0; i < contacts; ++i) f[2 * n + i][k] = p.domain[i] == 0 ? holding_force(flow, i, u) : s.contacts[i].b;
    }
    for (int d = 0; d < n; ++d) {
      xmax[d] = std::max(xmax[d], sampled_max(f[d]));
      for (double& v : f[d]) v = -v;
      xmin[d] = std::min(xmin[d], -sampled_max(f[d]));
      m.max_v[d] = std::max(m.max_v[d], sampled_max(f[n + d]));
    }
    for (int i = 0; i < contacts; ++i) {
      m.max_force[i] = std::max(m.max_force[i], sampled_max(f[2 * n + i]));
      const Contact& c = s.contacts[i];
      if (p.domain[i] == 0) {
        m.stick_fraction[i] += tau / m.period;
        continue;
      }
      flow.advance(u0, tau, u);
      m.dissipated[i] += c.b * std::abs(u[c.dof] - p.x[c.dof] - c.V * tau);  // ∫ b |w| dt, w of one sign
    }
  }
  m.amplitude = xmax - xmin;
  m.max_x = xmax.cwiseAbs().cwiseMax(xmin.cwiseAbs());
  return m;
}

}  // namespace stickslip
