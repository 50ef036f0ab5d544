#include "stickslip/no_contact_system.hpp"

#include <ceres/jet.h>

#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <numbers>

#include "stickslip/error.hpp"

namespace stickslip {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

NoContactSystem::NoContactSystem(const Parameters& p, int domain, int periods) : alpha_(domain), periods_(periods) {
  if (domain != 1 && domain != 2) throw InputError("NM: the domain must be 1 or 2, not " + std::to_string(domain));
  if (periods < 1) throw InputError("NM: the number of periods must be >= 1, not " + std::to_string(periods));
  set_parameters(p);
}

void NoContactSystem::set_parameters(const Parameters& p) {
  p.validate();
  p_ = p;
  flows_ = DomainFlows(p);
}

double NoContactSystem::period(const Eigen::Vector2d& z) const {
  return autonomous() ? z[1] : kTwoPi * periods_ / p_.omega;
}

Eigen::Vector2d NoContactSystem::start(const Eigen::Vector2d& z) const {
  return autonomous() ? Eigen::Vector2d(z[0], 0.0) : z;
}

template <class T>
void NoContactSystem::evaluate(const T z[2], const ParamArray<T>& P, T r[2]) const {
  const T& omega = P[slot(Param::omega)];
  const T y0 = autonomous() ? T(0.0) : z[1];
  const T tau = autonomous() ? z[1] : T(kTwoPi * periods_ / omega);
  const PhaseState<T> end = flows_.flow(alpha_, P, z[0], y0, T(0.0), tau);
  r[0] = end.x - z[0];
  r[1] = end.y - y0;
}

void NoContactSystem::residual(const Eigen::Vector2d& z, Eigen::Vector2d& r) const {
  const double zz[2] = {z[0], z[1]};
  double rr[2];
  evaluate(zz, parameter_values<double>(p_), rr);
  r = {rr[0], rr[1]};
}

void NoContactSystem::jacobian(const Eigen::Vector2d& z, Eigen::Vector2d& r, Eigen::Matrix2d& J) const {
  using J2 = ceres::Jet<double, 2>;
  const J2 zz[2] = {J2(z[0], 0), J2(z[1], 1)};
  J2 rr[2];
  evaluate(zz, parameter_values<J2>(p_), rr);
  for (int i = 0; i < 2; ++i) {
    r[i] = rr[i].a;
    J.row(i) = rr[i].v.transpose();
  }
}

void NoContactSystem::jacobian(const Eigen::Vector2d& z, Eigen::Vector2d& r, Eigen::Matrix2d& J, Param which,
                               Eigen::Vector2d& column) const {
  using J3 = ceres::Jet<double, 3>;
  const J3 zz[2] = {J3(z[0], 0), J3(z[1], 1)};
  J3 rr[2];
  evaluate(zz, parameter_values<J3>(p_, which, 2), rr);
  for (int i = 0; i < 2; ++i) {
    r[i] = rr[i].a;
    J(i, 0) = rr[i].v[0];
    J(i, 1) = rr[i].v[1];
    column[i] = rr[i].v[2];
  }
}

Eigen::Matrix2d NoContactSystem::monodromy(const Eigen::Vector2d& z) const {
  using J2 = ceres::Jet<double, 2>;
  const Eigen::Vector2d s = start(z);
  const PhaseState<J2> end =
      flows_.flow(alpha_, parameter_values<J2>(p_), J2(s[0], 0), J2(s[1], 1), J2(0.0), J2(period(z)));
  Eigen::Matrix2d M;
  M.row(0) = end.x.v.transpose();
  M.row(1) = end.y.v.transpose();
  return M;
}

Eigen::Vector2d NoContactSystem::state_at(const Eigen::Vector2d& z, double t) const {
  const Eigen::Vector2d s = start(z);
  const PhaseState<double> e = flows_.flow(alpha_, parameter_values<double>(p_), s[0], s[1], 0.0, t);
  return {e.x, e.y};
}

std::vector<Eigen::Vector2d> NoContactSystem::samples(const Eigen::Vector2d& z, int count) const {
  const double T = period(z);
  const Eigen::Vector2d s = start(z);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(count));
  if (flows_.numeric(alpha_)) {
    std::vector<double> times;
    for (int i = 0; i < count; ++i) times.push_back(T * i / count);
    for (const SlipState& q : flows_.numeric_flow(alpha_).states_at(s[0], s[1] - p_.V, 0.0, times)) out.emplace_back(q.x, p_.V + q.w);
    return out;
  }
  for (int i = 0; i < count; ++i) out.push_back(state_at(z, T * i / count));
  return out;
}

ClosestApproach NoContactSystem::closest_approach(const Eigen::Vector2d& z, int count) const {
  const double T = period(z), sigma = alpha_ == 1 ? 1.0 : -1.0;
  auto G = [&](double t) { return sigma * (state_at(z, t)[1] - p_.V); };
  int best = 0;
  double gbest = INFINITY;
  const std::vector<Eigen::Vector2d> q = samples(z, count);
  for (int i = 0; i < count; ++i) {
    const double g = sigma * (q[static_cast<std::size_t>(i)][1] - p_.V);
    if (g < gbest) gbest = g, best = i;
  }
  // The sampled minimum's neighbours bracket the true one (the orbit is periodic: wrap around).
  const double lo = T * (best - 1) / count, hi = T * (best + 1) / count;
  auto wrapped = [&](double t) { return G(t < 0.0 ? t + T : t); };
  const auto m = boost::math::tools::brent_find_minima(wrapped, lo, hi, 52);
  ClosestApproach c;
  c.t = m.first < 0.0 ? m.first + T : m.first;
  c.g = std::min(m.second, gbest);
  const Eigen::Vector2d s = state_at(z, c.t);
  c.x = s[0];
  c.y = s[1];
  return c;
}

}  // namespace stickslip
