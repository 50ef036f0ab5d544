// 50-digit references for measuring the numeric flow (bench/integrators.cpp, bench/numeric_trade.cpp):
// a flight with its sensitivities to the start (x0, φ0) and to Ω by the variational equations
// integrated with it, and a shooting Newton on a structure's switching points (with, optionally,
// an event condition and Ω as one more unknown) whose residuals are computed in 50 digits.
// Boost.Odeint's Bulirsch-Stoer on Boost.Multiprecision's cpp_bin_float_50 at 1e-32, as
// flow50_numeric.hpp; no double-precision flow of the project is used.
//
// Within a flight the slip law is continued analytically from the domain's own side (u = σ w / vs
// rather than |w| / vs): a flight ends on w = 0, where |w| has a kink that an extrapolation
// method's substeps would otherwise straddle.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <boost/math/constants/constants.hpp>
#include <complex>
#include <optional>
#include <vector>

#include "flow50_numeric.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip::ref50 {

// Domain α's model in 50 digits.
struct Domain50 {
  R d, b, c, s, cubic, A0, V, vs, delta, rest;
  SlipLaw law;
  int sigma;
  explicit Domain50(const DomainModel<double>& m)
      : d(m.d), b(m.b), c(m.c), s(m.s), cubic(m.cubic), A0(m.A0), V(m.V), vs(m.vs), delta(m.delta),
        rest(m.friction_at_rest()), law(m.law), sigma(m.alpha == 1 ? 1 : -1) {}

  // b_α(w) and db_α/dw on the domain's side.
  R friction(const R& w, R& slope) const {
    slope = 0;
    if (law == SlipLaw::coulomb) return b;
    const R ds = s - b, u = sigma * w / vs;
    if (law == SlipLaw::rational) {
      const R q = 1 / (1 + u);
      slope = -ds * q * q * sigma / vs;
      return b + ds * q;
    }
    if (delta == 1) {
      const R e = exp(-u);
      slope = -ds * e * sigma / vs;
      return b + ds * e;
    }
    if (delta == 2) {
      const R e = exp(-u * u);
      slope = -ds * 2 * u * e * sigma / vs;
      return b + ds * e;
    }
    if (u <= 0) return s;  // a general δ has no continuation past w = 0 (its slope there: 0 for δ > 1)
    const R ud = pow(u, delta), e = exp(-ud);
    slope = -ds * delta * (ud / u) * e * sigma / vs;
    return b + ds * e;
  }
  // F_α(x, V + w, φ) with cos φ given, and its partials.
  R force(const R& x, const R& w, const R& cs, R* Fx = nullptr, R* Fw = nullptr) const {
    R slope;
    const R f = friction(w, slope);
    if (Fx) *Fx = -(c + 3 * cubic * x * x);
    if (Fw) *Fw = -(slope + 2 * d);
    return A0 * cs - f - 2 * d * (V + w) - c * x - cubic * x * x * x;
  }
  // On y = V: the static force S_α (stick criteria) and the boundary force K_α (a flight's
  // acceleration at w → 0), with their partials in x and φ.
  R boundary(const R& x, const R& phase, bool is_static, R& Fx, R& Fphi) const {
    Fx = -(c + 3 * cubic * x * x);
    Fphi = -A0 * sin(phase);
    return A0 * cos(phase) - (is_static ? s : rest) - 2 * d * V - c * x - cubic * x * x * x;
  }
};

// A flight's end from (x0, w0) at φ0 over τ, and ∂(x, w)/∂(x0, φ0, Ω) at fixed τ.
struct Flight50 {
  R x, w, F;  // the end state and the force there
  R J[2][3];
};

inline Flight50 flight50(const Domain50& D, const R& x0, const R& w0, const R& phase0, const R& omega, const R& tau) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<R, 8>;  // x, w, then (∂x, ∂w) along x0, φ0, Ω
  auto rhs = [&](const State& z, State& dz, const R& t) {
    const R phase = phase0 + omega * t, sn = sin(phase);
    R Fx, Fw;
    dz[0] = D.V + z[1];
    dz[1] = D.force(z[0], z[1], cos(phase), &Fx, &Fw);
    const R Fth[3] = {R(0), -D.A0 * sn, -D.A0 * sn * t};
    for (int j = 0; j < 3; ++j) {
      dz[2 + 2 * j] = z[3 + 2 * j];
      dz[3 + 2 * j] = Fx * z[2 + 2 * j] + Fw * z[3 + 2 * j] + Fth[j];
    }
  };
  State z{};
  z[0] = x0;
  z[1] = w0;
  z[2] = 1;  // ∂x/∂x0
  if (tau != 0) {
    odeint::bulirsch_stoer<State, R, State, R, odeint::range_algebra> stepper(R("1e-32"), R("1e-32"));
    odeint::integrate_adaptive(stepper, rhs, z, R(0), tau, tau / 64);
  }
  Flight50 f;
  f.x = z[0];
  f.w = z[1];
  f.F = D.force(z[0], z[1], cos(phase0 + omega * tau));
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 3; ++j) f.J[r][j] = z[2 + 2 * j + r];
  return f;
}

// An extra condition on the switching points that makes an event (with Ω as the extra unknown):
// the static force S_β at point k vanishes (a stick onset at a crossing into β, or a stick's end),
// or the boundary force K_β does (a grazing junction β β: the touching flight's force).
struct EventCondition {
  int point = 0;
  int beta = 1;
  bool is_static = true;
};

struct Orbit50 {
  std::vector<R> u;  // x_0, φ_0, ..., x_{n-1}, φ_{n-1}[, Ω]
  double residual = 0.0;  // scaled, as the equation systems scale theirs
  int iterations = 0;
  bool converged = false;
  std::array<std::complex<double>, 2> eigenvalues{};  // of DP, larger modulus first
};

// Shooting along a word of maps (application order: 0 stick, 1 and 2 flights) with N periods.
// Equations per map k (to point k + 1; point n is point 0 shifted by 2πN in phase): a flight
// X(τ) - x_{k+1} = 0 and w(τ)/τ = 0; a stick x_{k+1} - x_k - Vτ = 0 and S_β(x_{k+1}, φ_{k+1}) = 0,
// β the next map's domain. Scaled as the equation systems are: displacements by F / min c,
// forces and w/τ by F = max_α |A0| + |b_α| + 2 |d_α V|.
class Shooting50 {
 public:
  Shooting50(const Parameters& p, std::vector<int> maps, int periods, std::optional<EventCondition> event = std::nullopt)
      : p_(p), maps_(std::move(maps)), N_(periods), event_(event), D_{Domain50(p.domain_model(1)), Domain50(p.domain_model(2))} {
    double F = 0.0;
    for (int a = 1; a <= 2; ++a) {
      const DomainCoefficients& k = p.coefficients(a);
      F = std::max(F, std::abs(p.A0) + std::abs(k.b) + 2.0 * std::abs(k.d * p.V));
    }
    fs_ = F;
    xs_ = F / std::min(p.domain[0].c, p.domain[1].c);
  }

  std::size_t unknowns() const { return 2 * maps_.size() + (event_ ? 1 : 0); }

  // The scaled residual at u, its Jacobian (double) and each map's blocks ∂r_k/∂p_k, ∂r_k/∂p_{k+1}.
  void evaluate(const std::vector<R>& u, std::vector<R>& r, Eigen::MatrixXd* J = nullptr,
                std::vector<std::array<R, 8>>* blocks = nullptr) const {
    const std::size_t n = maps_.size(), m = unknowns();
    const R omega = event_ ? u[2 * n] : R(p_.omega), V(p_.V), X(xs_), F(fs_);
    r.assign(m, R(0));
    if (J) J->setZero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    if (blocks) blocks->assign(n, {});
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t k1 = (k + 1) % n;
      const R x0 = u[2 * k], ph0 = u[2 * k + 1];
      const R x1 = u[2 * k1], ph1 = u[2 * k1 + 1] + (k1 == 0 ? 2 * boost::math::constants::pi<R>() * N_ : R(0));
      const R tau = (ph1 - ph0) / omega;
      // d r / d (x_k, φ_k, x_{k+1}, φ_{k+1}, Ω), rows 0 and 1.
      R d[2][5] = {};
      if (maps_[k] == 0) {
        const Domain50& B = D_[maps_[k1] - 1];
        R Sx, Sphi;
        r[2 * k] = (x1 - x0 - V * tau) / X;
        r[2 * k + 1] = B.boundary(x1, ph1, true, Sx, Sphi) / F;
        const R a[5] = {R(-1), V / omega, R(1), -V / omega, V * tau / omega};
        for (int j = 0; j < 5; ++j) d[0][j] = a[j] / X;
        d[1][2] = Sx / F;
        d[1][3] = Sphi / F;
      } else {
        const Flight50 f = flight50(D_[maps_[k] - 1], x0, R(0), ph0, omega, tau);
        const R y = V + f.w;
        r[2 * k] = (f.x - x1) / X;
        r[2 * k + 1] = f.w / (tau * F);
        const R a0[5] = {f.J[0][0], f.J[0][1] - y / omega, R(-1), y / omega, f.J[0][2] - y * tau / omega};
        const R a1[5] = {f.J[1][0], f.J[1][1] - f.F / omega, R(0), f.F / omega, f.J[1][2] - f.F * tau / omega};
        for (int j = 0; j < 5; ++j) d[0][j] = a0[j] / X, d[1][j] = a1[j] / (tau * F);  // w/τ: τ's own variation left out (w ≈ 0)
      }
      if (blocks)
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 4; ++j) (*blocks)[k][4 * i + j] = d[i][j];
      if (J) {
        const Eigen::Index c[4] = {Eigen::Index(2 * k), Eigen::Index(2 * k + 1), Eigen::Index(2 * k1), Eigen::Index(2 * k1 + 1)};
        for (int i = 0; i < 2; ++i) {
          for (int j = 0; j < 4; ++j) (*J)(Eigen::Index(2 * k + i), c[j]) += static_cast<double>(d[i][j]);
          if (event_) (*J)(Eigen::Index(2 * k + i), Eigen::Index(2 * n)) = static_cast<double>(d[i][4]);
        }
      }
    }
    if (event_) {
      const std::size_t k = static_cast<std::size_t>(event_->point);
      R Sx, Sphi;
      r[2 * n] = D_[event_->beta - 1].boundary(u[2 * k], u[2 * k + 1], event_->is_static, Sx, Sphi) / F;
      if (J) {
        (*J)(Eigen::Index(2 * n), Eigen::Index(2 * k)) = static_cast<double>(Sx / F);
        (*J)(Eigen::Index(2 * n), Eigen::Index(2 * k + 1)) = static_cast<double>(Sphi / F);
      }
    }
  }

  double residual(const std::vector<R>& u) const {
    std::vector<R> r;
    evaluate(u, r);
    R worst = 0;
    for (const R& v : r) worst = std::max(worst, R(abs(v)));
    return static_cast<double>(worst);
  }

  // Newton from u to a scaled residual of 1e-28 (the 50-digit flight's own accuracy is ~1e-30).
  Orbit50 solve(std::vector<R> u, int max_iterations = 12) const {
    Orbit50 o;
    std::vector<R> r;
    Eigen::MatrixXd J;
    for (o.iterations = 0; o.iterations < max_iterations; ++o.iterations) {
      evaluate(u, r, &J);
      Eigen::VectorXd rd(static_cast<Eigen::Index>(r.size()));
      for (std::size_t i = 0; i < r.size(); ++i) rd[Eigen::Index(i)] = static_cast<double>(r[i]);
      o.residual = rd.lpNorm<Eigen::Infinity>();
      if (o.residual < 1e-28) {
        o.converged = true;
        break;
      }
      const Eigen::VectorXd step = J.fullPivLu().solve(-rd);
      for (std::size_t i = 0; i < u.size(); ++i) u[i] += R(step[Eigen::Index(i)]);
    }
    o.u = u;
    o.eigenvalues = eigenvalues(u);
    return o;
  }

  // The eigenvalues of DP = DP_{n-1} ... DP_0, DP_k = -[∂r_k/∂p_{k+1}]^{-1} ∂r_k/∂p_k (Eq. 62).
  std::array<std::complex<double>, 2> eigenvalues(const std::vector<R>& u) const {
    std::vector<R> r;
    std::vector<std::array<R, 8>> b;
    evaluate(u, r, nullptr, &b);
    R P[2][2] = {{R(1), R(0)}, {R(0), R(1)}};
    for (const auto& k : b) {
      const R A[2][2] = {{k[0], k[1]}, {k[4], k[5]}}, B[2][2] = {{k[2], k[3]}, {k[6], k[7]}};
      const R det = B[0][0] * B[1][1] - B[0][1] * B[1][0];
      const R Bi[2][2] = {{B[1][1] / det, -B[0][1] / det}, {-B[1][0] / det, B[0][0] / det}};
      R D[2][2], Q[2][2];
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) D[i][j] = -(Bi[i][0] * A[0][j] + Bi[i][1] * A[1][j]);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) Q[i][j] = D[i][0] * P[0][j] + D[i][1] * P[1][j];
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) P[i][j] = Q[i][j];
    }
    const R tr = P[0][0] + P[1][1], det = P[0][0] * P[1][1] - P[0][1] * P[1][0], disc = tr * tr / 4 - det;
    std::array<std::complex<double>, 2> e;
    if (disc >= 0) {
      const R s = sqrt(disc), l1 = tr / 2 + (tr >= 0 ? s : R(-s));
      e = {std::complex<double>(static_cast<double>(l1)), std::complex<double>(static_cast<double>(l1 == 0 ? R(0) : R(det / l1)))};
    } else {
      const double re = static_cast<double>(tr / 2), im = static_cast<double>(sqrt(R(-disc)));
      e = {std::complex<double>(re, im), std::complex<double>(re, -im)};
    }
    if (std::abs(e[1]) > std::abs(e[0])) std::swap(e[0], e[1]);
    return e;
  }

 private:
  Parameters p_;
  std::vector<int> maps_;
  int N_;
  std::optional<EventCondition> event_;
  Domain50 D_[2];
  double fs_ = 1.0, xs_ = 1.0;
};

}  // namespace stickslip::ref50
