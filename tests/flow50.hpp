// A 50-digit reference for the exact flows: the exponential of the forcing-augmented matrix
// z' = M z, z = (√c x, y, cos φ, sin φ, 1), by its Taylor series after scaling and squaring, in
// Boost.Multiprecision's cpp_bin_float_50. An independent route with no cancellation left that
// double precision could see; used by the regression tests of the flows, maps and simulator.
#pragma once

#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include "stickslip/flow.hpp"

namespace stickslip::ref50 {

namespace mp = boost::multiprecision;
using R50 = mp::cpp_bin_float_50;
using M50 = std::array<std::array<R50, 5>, 5>;

inline M50 multiply(const M50& a, const M50& b) {
  M50 c;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      R50 s = 0;
      for (int k = 0; k < 5; ++k) s += a[i][k] * b[k][j];
      c[i][j] = s;
    }
  return c;
}

inline M50 exponential(M50 A) {
  R50 norm = 0;
  for (int j = 0; j < 5; ++j) {
    R50 s = 0;
    for (int i = 0; i < 5; ++i) s += abs(A[i][j]);
    norm = std::max(norm, s);
  }
  int squarings = 0;
  while (norm > 0.25) {
    norm /= 2;
    ++squarings;
  }
  for (auto& row : A)
    for (R50& v : row) v = ldexp(v, -squarings);
  M50 E{}, term{};
  for (int i = 0; i < 5; ++i) E[i][i] = term[i][i] = 1;
  // Terms shrink by norm/k: stop once below 1e-60 of the identity (norm ≤ 1/4 here).
  R50 size = 1;
  for (int k = 1; k < 80 && size > R50("1e-60"); ++k) {
    term = multiply(term, A);
    size = 0;
    for (auto& row : term)
      for (R50& v : row) {
        v /= k;
        size = std::max(size, R50(abs(v)));
      }
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) E[i][j] += term[i][j];
  }
  for (int s = 0; s < squarings; ++s) E = multiply(E, E);
  return E;
}

struct State50 {
  R50 x, y;
};

// The flow of x'' + 2d x' + c x = A0 cos φ - b from (x0, y0) at φ0 over τ.
inline State50 flow50(const LinearOscillator<double>& o, const R50& x0, const R50& y0, const R50& phase0, const R50& tau) {
  const R50 w0 = sqrt(R50(o.c));
  M50 M{};
  M[0][1] = w0 * tau;
  M[1][0] = -w0 * tau;
  M[1][1] = -2 * R50(o.d) * tau;
  M[1][2] = R50(o.A0) * tau;
  M[1][4] = -R50(o.b) * tau;
  M[2][3] = -R50(o.omega) * tau;
  M[3][2] = R50(o.omega) * tau;
  const M50 E = exponential(M);
  const R50 z[5] = {x0 * w0, y0, cos(phase0), sin(phase0), R50(1)};
  R50 out[2] = {0, 0};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 5; ++j) out[i] += E[i][j] * z[j];
  return {out[0] / w0, out[1]};
}

// The same with every input taken exactly as the double it is.
inline State50 flow50(const LinearOscillator<double>& o, double x0, double y0, double phase0, double tau) {
  return flow50(o, R50(x0), R50(y0), R50(phase0), R50(tau));
}

// |v - ref| / |ref|
inline double rel50(double v, const R50& ref) { return static_cast<double>(abs(R50(v) - ref) / abs(ref)); }

}  // namespace stickslip::ref50

#include <optional>

#include "stickslip/parameters.hpp"

namespace stickslip::ref50 {

// The first return of the flight in Ω_α that leaves y = V tangentially at φ0 (where a stick
// ends: F_α = 0 there exactly, x0 from its equation in 50 digits): the first sign change of
// G = σ(y - V) on a grid over (t_est/1000, 10 t_est], refined by bisection. t_est is the cubic
// estimate 3G''/|G'''|; nullopt if there is no sign change there.
inline std::optional<R50> tangent_return50(const Parameters& p, int alpha, double phase0, double t_est) {
  const LinearOscillator<double> o = p.oscillator(alpha);
  const R50 sigma = alpha == 1 ? 1 : -1, V = p.V;
  const R50 x0 = (R50(o.A0) * cos(R50(phase0)) - R50(o.b) - 2 * R50(o.d) * V) / R50(o.c);
  auto G = [&](const R50& t) { return sigma * (flow50(o, x0, V, R50(phase0), t).y - V); };
  const int n = 60;
  R50 tl = R50(t_est) / 1000;
  for (int k = 1; k <= n; ++k) {
    R50 tr = R50(t_est) * 10 * k / n;
    if (G(tr) <= 0) {
      for (int it = 0; it < 64; ++it) {
        const R50 m = (tl + tr) / 2;
        (G(m) > 0 ? tl : tr) = m;
      }
      return tr;
    }
    tl = tr;
  }
  return std::nullopt;
}

}  // namespace stickslip::ref50
