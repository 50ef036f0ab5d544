#include "stickslip/equation_system.hpp"

#include <ceres/jet.h>

#include <cmath>
#include <numbers>

#include "stickslip/domain_flow.hpp"
#include "stickslip/error.hpp"
#include "stickslip/flow_partials.hpp"

namespace stickslip {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

EquationSystem::EquationSystem(Structure s, const Parameters& p) : s_(std::move(s)), autonomous_(p.A0 == 0.0) {
  set_parameters(p);
}

bool EquationSystem::try_set_parameters(const Parameters& p, bool rescale) {
  try {
    set_parameters(p, rescale);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

void EquationSystem::set_parameters(const Parameters& p, bool rescale) {
  p.validate();
  if ((p.A0 == 0.0) != autonomous_)
    throw InputError(autonomous_ ? "an unforced orbit (A0 = 0) cannot be continued into a forced scene: A0 = " +
                                       std::to_string(p.A0) + " would need a time origin its unknowns do not have"
                                 : "a forced orbit cannot be continued to A0 = 0, where nothing fixes its phase");
  p_ = p;
  values_ = p.values();
  flows_ = DomainFlows(p);
  if (!rescale) return;
  double f = std::abs(p.A0);
  double cmin = INFINITY;
  for (int a = 1; a <= 2; ++a) {
    const DomainModel<double> m = p.domain_model(a);
    f = std::max(f, std::abs(p.A0) + std::max(std::abs(m.b), std::abs(m.s)) + 2.0 * std::abs(m.d * p.V));
    cmin = std::min(cmin, m.c);
  }
  fs_ = std::max(f, 1e-300);
  xs_ = std::max(fs_ / cmin, 1e-300);
  rate_ = p.fastest_rate();
}

int EquationSystem::contact_order(std::size_t k) const {
  const int m = s_.map(k);
  if (m == 0) return 0;
  // After a stick the flight leaves tangentially (F_α = 0, imposed by the stick's equation) unless
  // static friction exceeds the slip law's value at zero slip (coulomb with s_α ≠ b_α: the flight
  // then starts with the acceleration s_α - b_α); after a crossing, or a grazing junction (where
  // nothing imposes F_α = 0), it leaves with F_α ≠ 0.
  return s_.map(k + s_.size() - 1) == 0 && p_.domain_model(m).tangent_after_stick() ? 2 : 1;
}

int EquationSystem::stick_exit(std::size_t k) const { return s_.map(k) == 0 ? s_.map(k + 1) : 0; }

template <class T>
void EquationSystem::evaluate(std::size_t k, const T* p0, const T* p1, const ParamArray<T>& P, T* r) const {
  const T& x0 = p0[0];
  const T& ph0 = p0[1];
  const T& x1 = p1[0];
  const T& ph1 = p1[1];
  const T& V = P[slot(Param::V)];
  const T tau = (ph1 - ph0) / P[slot(Param::omega)];
  const int m = s_.map(k);
  if (m == 0) {
    const DomainModel<T> exit = domain_model(P, p_.friction, stick_exit(k));
    r[0] = (x1 - x0 - V * tau) / xs_;
    r[1] = exit.static_force(x1, ph1) / fs_;  // Eq. 52
    return;
  }
  const int order = contact_order(k);
  const BoundaryFlight<T> f = flows_.from_boundary(m, P, x0, ph0, tau, order);
  r[0] = (f.end.x - x1) / xs_;
  r[1] = f.divided / (order == 1 ? fs_ : fs_ * rate_);
}

Eigen::Vector2d EquationSystem::point(const Eigen::VectorXd& u, std::size_t k) const {
  const std::size_t n = s_.size();
  if (k == n) return {u[0], closing_phase(u)};
  return {u[2 * k], u[2 * k + 1]};
}

double EquationSystem::closing_phase(const Eigen::VectorXd& u) const {
  return u[1] + (autonomous_ ? u[static_cast<Eigen::Index>(2 * s_.size())] : kTwoPi * s_.periods());
}

double EquationSystem::period(const Eigen::VectorXd& u) const { return (closing_phase(u) - u[1]) / p_.omega; }

Eigen::VectorXd EquationSystem::unknowns_from(const std::vector<Eigen::Vector2d>& pts, double closing) const {
  const std::size_t n = pts.size();
  Eigen::VectorXd u(static_cast<Eigen::Index>(2 * n + (autonomous_ ? 1 : 0)));
  const double origin = autonomous_ ? pts[0][1] : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    u[2 * k] = pts[k][0];
    u[2 * k + 1] = pts[k][1] - origin;
  }
  if (autonomous_) u[static_cast<Eigen::Index>(2 * n)] = closing - pts[0][1];
  return u;
}

std::vector<Eigen::Vector2d> EquationSystem::points(const Eigen::VectorXd& u) const {
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k < s_.size(); ++k) pts.push_back(point(u, k));
  return pts;
}

double EquationSystem::phase_length(const Eigen::VectorXd& u, std::size_t k) const {
  return point(u, k + 1)[1] - point(u, k)[1];
}
double EquationSystem::duration(const Eigen::VectorXd& u, std::size_t k) const { return phase_length(u, k) / p_.omega; }

void EquationSystem::map_residual_at(std::size_t k, const double* p0, const double* p1, double* r, double* J0,
                                     double* J1) const {
  if (!J0 && !J1) {
    evaluate(k, p0, p1, values_, r);
    return;
  }
  using J4 = ceres::Jet<double, 4>;
  J4 a[2] = {J4(p0[0], 0), J4(p0[1], 1)}, b[2] = {J4(p1[0], 2), J4(p1[1], 3)}, rj[2];
  ParamArray<J4> PJ;
  for (std::size_t i = 0; i < kPrimaryParams; ++i) PJ[i] = J4(values_[i]);
  evaluate(k, a, b, PJ, rj);
  for (int i = 0; i < 2; ++i) {
    r[i] = rj[i].a;
    if (J0) {
      J0[2 * i] = rj[i].v[0];  // row-major 2x2, as Ceres expects
      J0[2 * i + 1] = rj[i].v[1];
    }
    if (J1) {
      J1[2 * i] = rj[i].v[2];
      J1[2 * i + 1] = rj[i].v[3];
    }
  }
}

// Rows (r0, r1) over (x_k, φ_k) into J0 and over (x_{k+1}, φ_{k+1}) into J1, each row-major 2x2
// as Ceres expects; the durations' phases enter through τ = (φ_{k+1} - φ_k)/Ω.
void EquationSystem::closed_form_map_jacobian(std::size_t k, const double* p0, const double* p1, double* r,
                                              double* J0, double* J1) const {
  if (s_.map(k) != 0 && flows_.numeric(s_.map(k))) {  // no closed form for a numeric flight
    map_residual_at(k, p0, p1, r, J0, J1);
    return;
  }
  const double W = values_[slot(Param::omega)], V = values_[slot(Param::V)];
  const double tau = (p1[1] - p0[1]) / W;
  double a[2][4];  // ∂r_i/∂(x_k, φ_k, x_{k+1}, φ_{k+1})
  const int m = s_.map(k);
  if (m == 0) {
    const DomainModel<double> exit = domain_model(values_, p_.friction, stick_exit(k));
    r[0] = (p1[0] - p0[0] - V * tau) / xs_;
    r[1] = exit.static_force(p1[0], p1[1]) / fs_;  // Eq. 52
    const double dt = V / (W * xs_);
    a[0][0] = -1.0 / xs_, a[0][1] = dt, a[0][2] = 1.0 / xs_, a[0][3] = -dt;
    a[1][0] = 0.0, a[1][1] = 0.0;
    a[1][2] = -(exit.c + 3.0 * exit.cubic * p1[0] * p1[0]) / fs_;
    a[1][3] = -exit.A0 * std::sin(p1[1]) / fs_;
  } else {
    const int order = contact_order(k);
    const LinearOscillator<double> osc = domain_model(values_, p_.friction, m).linear_oscillator();
    const FlightPartials f = flight_partials(osc, p0[0], V, p0[1], tau, order);
    const double rs[2] = {xs_, order == 1 ? fs_ : fs_ * rate_};
    const double* d[2] = {f.x, f.increment};
    r[0] = (f.end.x - p1[0]) / xs_;
    r[1] = f.divided / rs[1];
    for (int i = 0; i < 2; ++i) {
      a[i][0] = d[i][0] / rs[i];
      a[i][1] = (d[i][1] - d[i][2] / W) / rs[i];
      a[i][2] = 0.0;
      a[i][3] = d[i][2] / (W * rs[i]);
    }
    a[0][2] = -1.0 / xs_;
  }
  // The residual as map_residual_at's dual numbers compute its value (a/b as a times 1/b, not the
  // double route's a/b), so that Newton's iterates differ only through the Jacobian's last bits.
  using J0T = ceres::Jet<double, 0>;
  const J0T a0[2] = {J0T(p0[0]), J0T(p0[1])}, a1[2] = {J0T(p1[0]), J0T(p1[1])};
  ParamArray<J0T> PJ;
  for (std::size_t i = 0; i < kPrimaryParams; ++i) PJ[i] = J0T(values_[i]);
  J0T rj[2];
  evaluate(k, a0, a1, PJ, rj);
  r[0] = rj[0].a, r[1] = rj[1].a;
  for (int i = 0; i < 2; ++i) {
    if (J0) J0[2 * i] = a[i][0], J0[2 * i + 1] = a[i][1];
    if (J1) J1[2 * i] = a[i][2], J1[2 * i + 1] = a[i][3];
  }
}

void EquationSystem::map_residual(const Eigen::VectorXd& u, std::size_t k, Eigen::Vector2d& r) const {
  const Eigen::Vector2d a = point(u, k), b = point(u, k + 1);
  map_residual_at(k, a.data(), b.data(), r.data());
}

void EquationSystem::map_jacobian(const Eigen::VectorXd& u, std::size_t k, Eigen::Vector2d& r,
                                  Eigen::Matrix<double, 2, 4>& J) const {
  const Eigen::Vector2d a = point(u, k), b = point(u, k + 1);
  double J0[4], J1[4];
  map_residual_at(k, a.data(), b.data(), r.data(), J0, J1);
  J << J0[0], J0[1], J1[0], J1[1], J0[2], J0[3], J1[2], J1[3];
}

void EquationSystem::residual(const Eigen::VectorXd& u, Eigen::VectorXd& r) const {
  r.resize(static_cast<Eigen::Index>(size()));
  for (std::size_t k = 0; k < s_.size(); ++k) {
    Eigen::Vector2d rk;
    map_residual(u, k, rk);
    r.segment<2>(2 * k) = rk;
  }
  if (autonomous_) r[static_cast<Eigen::Index>(2 * s_.size())] = u[1];  // the pin φ_0 = 0
}

// Map k's 2x4 Jacobian block (points k and k+1) added into J; for the last map point k+1 is point
// 0 advanced by the closing phase, so its phase column also feeds Θ (autonomous).
void EquationSystem::add_block(std::size_t k, const Eigen::Matrix<double, 2, 4>& Jk, Eigen::MatrixXd& J) const {
  const std::size_t n = s_.size(), k1 = (k + 1) % n;
  J.block<2, 2>(2 * k, 2 * k) += Jk.leftCols<2>();
  J.block<2, 2>(2 * k, 2 * k1) += Jk.rightCols<2>();
  if (autonomous_ && k + 1 == n) J.block<2, 1>(2 * k, 2 * n) += Jk.col(3);
}

void EquationSystem::sparse_jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::SparseMatrix<double>& J) const {
  const std::size_t n = s_.size();
  const auto m = static_cast<Eigen::Index>(size());
  r.resize(m);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(18 * n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Vector2d rk;
    Eigen::Matrix<double, 2, 4> Jk;
    map_jacobian(u, k, rk, Jk);
    r.segment<2>(2 * k) = rk;
    const Eigen::Index row = 2 * k, here = 2 * k, next = 2 * ((k + 1) % n);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        entries.emplace_back(row + i, here + j, Jk(i, j));
        entries.emplace_back(row + i, next + j, Jk(i, 2 + j));  // summed with the first when n = 1
      }
      if (autonomous_ && k + 1 == n) entries.emplace_back(row + i, m - 1, Jk(i, 3));
    }
  }
  if (autonomous_) {
    r[m - 1] = u[1];
    entries.emplace_back(m - 1, 1, 1.0);
  }
  J.resize(m, m);
  J.setFromTriplets(entries.begin(), entries.end());
}

void EquationSystem::jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
  const std::size_t n = s_.size();
  const auto m = static_cast<Eigen::Index>(size());
  r.resize(m);
  J.setZero(m, m);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Vector2d rk;
    Eigen::Matrix<double, 2, 4> Jk;
    map_jacobian(u, k, rk, Jk);
    r.segment<2>(2 * k) = rk;
    add_block(k, Jk, J);
  }
  if (autonomous_) {
    r[m - 1] = u[1];
    J(m - 1, 1) = 1.0;
  }
}

void EquationSystem::parameter_column(const Eigen::VectorXd& u, Param which, Eigen::VectorXd& column) const {
  using J1 = ceres::Jet<double, 1>;
  const ParamArray<J1> PJ = parameter_values<J1>(p_, which);
  column.setZero(static_cast<Eigen::Index>(size()));
  for (std::size_t k = 0; k < s_.size(); ++k) {
    const Eigen::Vector2d a = point(u, k), b = point(u, k + 1);
    const J1 pa[2] = {J1(a[0]), J1(a[1])}, pb[2] = {J1(b[0]), J1(b[1])};
    J1 r[2];
    evaluate(k, pa, pb, PJ, r);
    column[2 * k] = r[0].v[0];
    column[2 * k + 1] = r[1].v[0];
  }
}

void EquationSystem::jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::MatrixXd& J, Param which,
                              Eigen::VectorXd& column) const {
  if (!flows_.numeric(1) && !flows_.numeric(2)) {  // exact flows: two cheap passes, as they always were
    jacobian(u, r, J);
    parameter_column(u, which, column);
    return;
  }
  // One pass, so that each numeric flight is integrated once with both kinds of derivative.
  using J5 = ceres::Jet<double, 5>;
  const ParamArray<J5> PJ = parameter_values<J5>(p_, which, 4);
  const std::size_t n = s_.size();
  const auto m = static_cast<Eigen::Index>(size());
  r.resize(m);
  column.setZero(m);
  J.setZero(m, m);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = point(u, k), b = point(u, k + 1);
    const J5 pa[2] = {J5(a[0], 0), J5(a[1], 1)}, pb[2] = {J5(b[0], 2), J5(b[1], 3)};
    J5 rk[2];
    evaluate(k, pa, pb, PJ, rk);
    Eigen::Matrix<double, 2, 4> Jk;
    for (int i = 0; i < 2; ++i) {
      r[static_cast<Eigen::Index>(2 * k) + i] = rk[i].a;
      column[static_cast<Eigen::Index>(2 * k) + i] = rk[i].v[4];
      for (int j = 0; j < 4; ++j) Jk(i, j) = rk[i].v[j];
    }
    add_block(k, Jk, J);
  }
  if (autonomous_) {
    r[m - 1] = u[1];
    J(m - 1, 1) = 1.0;
  }
}

double EquationSystem::residual_norm(const Eigen::VectorXd& u) const {
  Eigen::VectorXd r;
  residual(u, r);
  return r.lpNorm<Eigen::Infinity>();
}

}  // namespace stickslip
