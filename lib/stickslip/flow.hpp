// The exact flow of one domain's linear oscillator (Eq. 5 in Ω_α; Appendix Eq. A.1):
//
//     x'' + 2 d x' + c x = A0 cos(φ) - b,      φ = Ω t.
//
// Derived afresh rather than transcribed from the Appendix (see ERRATA.md). The flow over a
// duration τ is
//
//     x(τ) = (E_C + d E_S) x0 + E_S y0 - b I0 + A0 Re[e^{iφ1} I]
//     y(τ) = -c E_S x0 + (E_C - d E_S) y0 - b E_S + A0 Re[e^{iφ1} L]
//
// with h(w) = e^{-dw} S_q(w) the impulse response (q = c - d²), E_C = e^{-dτ} C_q(τ),
// E_S = h(τ), I0 = ∫h, I = ∫ e^{-iΩw} h(w) dw, L = ∫ e^{-iΩw} h'(w) dw over [0, τ], and
// φ1 = φ0 + Ωτ the phase at the end. C_q, S_q are cos(√q τ), sin(√q τ)/√q continued to
// q ≤ 0, so one formula covers over-, under-, critically and un-damped domains.
//
// The three integrals are evaluated by whichever of three exact forms is well conditioned:
//   A. |q|τ² ≥ 1/4 (the two modes are well separated): partial fractions over the
//      eigenvalues λ±, I = τ[ψ(z+) - ψ(z-)]/(λ+ - λ-), z± = (iΩ - λ±)τ, ψ(z) = (1-e^{-z})/z.
//      ψ is entire, so undamped resonance (z+ = 0, the secular term) needs no special case.
//   B. the modes are close and |p² + q|τ² < 1/4 (p = d + iΩ): the Taylor series in τ, which
//      then converges fast (|pτ| < 0.71).
//   C. otherwise: the direct formula [1 - e^{-pτ}(C + pS)]/(p² + q), whose denominator is
//      then bounded away from zero relative to 1/τ².
// Case selection uses only the value part of the scalar, so the same code differentiates
// exactly under ceres::Jet (derivatives with respect to every parameter).
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "stickslip/complex.hpp"
#include "stickslip/scalar.hpp"

namespace stickslip {

// One domain's oscillator: x'' + 2 d x' + c x = A0 cos(φ) - b (Eq. 5, Eq. 33).
template <class T>
struct LinearOscillator {
  T d{0.0};
  T b{0.0};
  T c{1.0};
  T A0{0.0};
  T omega{1.0};
};

// The force F_α(x, y, φ) = A0 cos φ - b - 2 d y - c x (Eq. 33): the acceleration in the domain.
template <class T>
T force(const LinearOscillator<T>& o, const T& x, const T& y, const T& phase) {
  using std::cos;
  return o.A0 * cos(phase) - o.b - 2.0 * o.d * y - o.c * x;
}

// Everything about a flow of duration τ that does not depend on where it starts, so a fixed
// step can be reused along a flight.
template <class T>
struct Propagator {
  T tau{0.0};
  T EC{1.0};  // e^{-dτ} C_q(τ)
  T ES{0.0};  // e^{-dτ} S_q(τ) = h(τ)
  T I0{0.0};  // ∫_0^τ h(w) dw
  Complex<T> I;  // ∫_0^τ e^{-iΩw} h(w) dw
  Complex<T> L;  // ∫_0^τ e^{-iΩw} h'(w) dw
};

template <class T>
struct PhaseState {
  T x{0.0};
  T y{0.0};
};

namespace flow_detail {

// ψ(z) = (1 - e^{-z}) / z, entire; for |z| ≥ 1/2 from the pieces of e^{-z} the caller has
// already computed: em1 = expm1(-Re z), and s, c = sin, cos of (-Im z)/2.
template <class T>
Complex<T> psi(const Complex<T>& z, const T& em1, const T& s, const T& c) {
  const double zr = scalar(z.re), zi = scalar(z.im);
  if (zr * zr + zi * zi < 0.25) {
    // Σ_{k≥0} (-z)^k / (k+1)!, Horner; 0.5^18/19! < 1e-21.
    Complex<T> sum(T(1.0 / 19.0), T(0.0));
    for (int k = 17; k >= 0; --k) sum = Complex<T>(T(1.0)) - z * sum / T(double(k + 2));
    return sum;
  }
  // e^{-z} - 1 = (em1 cos θ - 2 sin²(θ/2)) + i e^{-Re z} sin θ, θ = -Im z: no cancellation.
  const T cos_theta = 1.0 - 2.0 * s * s;
  const T sin_theta = 2.0 * s * c;
  const Complex<T> m1(em1 * cos_theta - 2.0 * s * s, (em1 + 1.0) * sin_theta);
  return -m1 / z;
}

// C_q(τ), S_q(τ) for |q τ²| < 1/4 by their power series in Q = q τ².
template <class T>
void close_mode_series(const T& Q, const T& tau, T& C, T& S) {
  // C = Σ (-Q)^k/(2k)!, S = τ Σ (-Q)^k/(2k+1)!; 0.25^10/20! < 1e-24.
  C = T(1.0);
  S = T(1.0);
  for (int k = 10; k >= 1; --k) {
    C = T(1.0) - Q * C / T(double((2 * k - 1) * (2 * k)));
    S = T(1.0) - Q * S / T(double((2 * k) * (2 * k + 1)));
  }
  S = S * tau;
}

// Taylor series of f with f''' + 2p f'' + (p²+q) f' = 0, f(0) = 0, from its first two terms
// b1 = f'(0)τ, b2 = f''(0)τ²/2, with P = pτ, R = (p²+q)τ²; b_{n+3} follows from the ODE.
// Several such functions (I and L share P and R) are summed in one pass. S is T or Complex<T>.
template <class S>
double size1(const S& v) {  // |.|_1: cheap, and within a factor √2 of the modulus
  if constexpr (requires { v.re; }) {
    return std::abs(scalar(v.re)) + std::abs(scalar(v.im));
  } else {
    return std::abs(scalar(v));
  }
}

template <class S, int K>
void integral_series(const S& P, const S& R, S (&sums)[K], S (&b)[K][2]) {
  for (int k = 0; k < K; ++k) sums[k] = b[k][0] + b[k][1];
  int quiet = 0;
  for (int n = 0; n < 80 && quiet < 2; ++n) {
    const double c2 = 2.0 / (n + 3), c1 = 1.0 / ((n + 3.0) * (n + 2.0));
    bool small = true;
    for (int k = 0; k < K; ++k) {
      const S b3 = -(P * b[k][1] * c2 + R * b[k][0] * c1);
      sums[k] = sums[k] + b3;
      b[k][0] = b[k][1];
      b[k][1] = b3;
      small = small && size1(b[k][0]) + size1(b[k][1]) <= 1e-18 * size1(sums[k]);
    }
    quiet = small ? quiet + 1 : 0;  // one extra term so the derivative parts converge too
  }
}

// sin and cos of an angle (the compiler fuses the pair into one sincos call).
template <class T>
void sin_cos(const T& a, T& s, T& c) {
  using std::cos;
  using std::sin;
  s = sin(a);
  c = cos(a);
}

// Case A: the modes are separated (|q|τ² ≥ 1/4); partial fractions over λ±.
template <class T>
void separated_modes(const LinearOscillator<T>& o, const T& q, const T& tau, Propagator<T>& P) {
  using std::expm1;
  using std::sqrt;
  const T& d = o.d;
  const T& W = o.omega;
  T sA, cA;  // Ωτ/2
  sin_cos(T(0.5 * W * tau), sA, cA);
  Complex<T> lp, lm;
  Complex<T> psi0p, psi0m, psip, psim;  // ψ(z±) for the constant (Ω = 0) and harmonic force
  if (scalar(q) > 0.0) {
    const T w = sqrt(q);
    lp = Complex<T>(-d, w);
    lm = Complex<T>(-d, -w);
    T sB, cB;  // ωτ/2
    sin_cos(T(0.5 * w * tau), sB, cB);
    const T em1 = expm1(-d * tau);
    const T E = em1 + 1.0;
    P.EC = E * (1.0 - 2.0 * sB * sB);
    P.ES = E * (2.0 * sB * cB) / w;
    // z± = (dτ, (Ω ∓ ω)τ); half of -Im z± is -(A ∓ B) with A = Ωτ/2, B = ωτ/2.
    psi0p = psi(Complex<T>(d * tau, -w * tau), em1, sB, cB);
    psi0m = psi(Complex<T>(d * tau, w * tau), em1, T(-sB), cB);
    const T s_m = -(sA * cB - cA * sB), c_m = cA * cB + sA * sB;  // -(A - B)
    const T s_p = -(sA * cB + cA * sB), c_p = cA * cB - sA * sB;  // -(A + B)
    psip = psi(Complex<T>(d * tau, (W - w) * tau), em1, s_m, c_m);
    psim = psi(Complex<T>(d * tau, (W + w) * tau), em1, s_p, c_p);
  } else {
    const T k = sqrt(-q);
    // λ+ λ- = c: take the root without cancellation, the other from the product.
    T rp, rm;
    if (scalar(d) >= 0.0) {
      rm = -(d + k);
      rp = o.c / rm;
    } else {
      rp = k - d;
      rm = o.c / rp;
    }
    lp = Complex<T>(rp);
    lm = Complex<T>(rm);
    const T em1p = expm1(rp * tau);
    const T em1m = expm1(rm * tau);
    P.EC = 1.0 + 0.5 * (em1p + em1m);
    P.ES = (em1p - em1m) / (2.0 * k);
    // z± = (-λ± τ, Ωτ)
    psi0p = psi(Complex<T>(-rp * tau), em1p, T(0.0), T(1.0));
    psi0m = psi(Complex<T>(-rm * tau), em1m, T(0.0), T(1.0));
    psip = psi(Complex<T>(-rp * tau, W * tau), em1p, T(-sA), cA);
    psim = psi(Complex<T>(-rm * tau, W * tau), em1m, T(-sA), cA);
  }
  const Complex<T> dl = lp - lm;
  P.I0 = ((psi0p - psi0m) * tau / dl).re;
  P.I = (psip - psim) * tau / dl;
  P.L = (lp * psip - lm * psim) * tau / dl;
}

// Cases B and C: the modes are close (|q|τ² < 1/4).
template <class T>
void close_modes(const LinearOscillator<T>& o, const T& q, const T& tau, Propagator<T>& P) {
  using std::exp;
  const T& d = o.d;
  const T& W = o.omega;
  T C, S;
  close_mode_series(T(q * tau * tau), tau, C, S);
  const T E = exp(-d * tau);
  P.EC = E * C;
  P.ES = E * S;
  const T tau2 = tau * tau;
  // Constant force, p = d: direct when c τ² ≥ 1/4, else the series (then |dτ| < 0.71).
  if (scalar(o.c) * scalar(tau2) < 0.25) {
    T sum[1], b[1][2] = {{T(0.0), T(0.5) * tau2}};
    integral_series(T(d * tau), T(o.c * tau2), sum, b);
    P.I0 = sum[0];
  } else {
    P.I0 = (1.0 - (P.EC + d * P.ES)) / o.c;
  }
  // Harmonic force, p = d + iΩ: direct when |p² + q| τ² ≥ 1/4 (its denominator), else the
  // series, which then converges fast (|pτ| < 0.71).
  const Complex<T> p(d, W);
  const Complex<T> D(o.c - W * W, 2.0 * d * W);  // p² + q
  const double Dr = scalar(D.re), Di = scalar(D.im);
  if ((Dr * Dr + Di * Di) * scalar(tau2) * scalar(tau2) < 0.0625) {
    Complex<T> sums[2];
    Complex<T> b[2][2] = {{Complex<T>(), Complex<T>(T(0.5) * tau2)},
                          {Complex<T>(tau), (p + Complex<T>(d)) * (T(-0.5) * tau2)}};
    integral_series(p * tau, D * tau2, sums, b);
    P.I = sums[0];
    P.L = sums[1];
    return;
  }
  T sA, cA;
  sin_cos(T(0.5 * W * tau), sA, cA);
  const Complex<T> eph(1.0 - 2.0 * sA * sA, -2.0 * sA * cA);  // e^{-iΩτ}
  const Complex<T> iw(T(0.0), W);
  P.I = (Complex<T>(T(1.0)) - eph * (Complex<T>(P.EC) + p * P.ES)) / D;
  P.L = (iw - eph * (iw * P.EC - (Complex<T>(q) + p * d) * P.ES)) / D;
}

}  // namespace flow_detail

template <class T>
Propagator<T> make_propagator(const LinearOscillator<T>& o, const T& tau) {
  Propagator<T> P;
  P.tau = tau;
  const T q = o.c - o.d * o.d;
  if (std::abs(scalar(q)) * scalar(tau) * scalar(tau) >= 0.25) {
    flow_detail::separated_modes(o, q, tau, P);
  } else {
    flow_detail::close_modes(o, q, tau, P);
  }
  return P;
}

// The state at the end of the flow started from (x0, y0), given cos and sin of the end
// phase φ1 = φ0 + Ωτ (callers that also need them compute them once).
template <class T>
PhaseState<T> advance_to(const LinearOscillator<T>& o, const Propagator<T>& P, const T& x0, const T& y0,
                         const T& cos1, const T& sin1) {
  PhaseState<T> z;
  z.x = (P.EC + o.d * P.ES) * x0 + P.ES * y0 - o.b * P.I0 + o.A0 * (cos1 * P.I.re - sin1 * P.I.im);
  z.y = -o.c * P.ES * x0 + (P.EC - o.d * P.ES) * y0 - o.b * P.ES + o.A0 * (cos1 * P.L.re - sin1 * P.L.im);
  return z;
}

// The state at φ0 + Ωτ of the flow started from (x0, y0) at phase φ0.
template <class T>
PhaseState<T> advance(const LinearOscillator<T>& o, const Propagator<T>& P, const T& x0, const T& y0,
                      const T& phase0) {
  using std::cos;
  using std::sin;
  const T phase1 = phase0 + o.omega * P.tau;
  return advance_to(o, P, x0, y0, T(cos(phase1)), T(sin(phase1)));
}

// Convenience: the flow from (x0, y0) at phase φ0 over duration τ.
template <class T>
PhaseState<T> flow(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& phase0, const T& tau) {
  return advance(o, make_propagator(o, tau), x0, y0, phase0);
}

// The 2x2 state-transition matrix ∂(x, y)(τ)/∂(x0, y0).
template <class T>
void transition_matrix(const LinearOscillator<T>& o, const Propagator<T>& P, T& a00, T& a01, T& a10,
                       T& a11) {
  a00 = P.EC + o.d * P.ES;
  a01 = P.ES;
  a10 = -o.c * P.ES;
  a11 = P.EC - o.d * P.ES;
}

extern template Propagator<double> make_propagator(const LinearOscillator<double>&, const double&);

}  // namespace stickslip

namespace stickslip {

// The remainder of the velocity's Taylor expansion, divided: for m = 1, (y(τ) - y0)/τ; for m = 2,
// (y(τ) - y0 - y'(0) τ)/τ². Exact, and accurate for small |τ| as well: by the Taylor series of the
// solution when |τ| is short against the fastest time scale
// (x^(k+2) = -2d x^(k+1) - c x^(k) + A0 Ω^k cos(φ0 + kπ/2) - b[k = 0]), by the flow otherwise.
// A flight's arrival equation y(τ) = V, divided this way with m the order of its start's
// contact with y = V (1 after a crossing; 2 after a stick, whose own equation makes
// y'(0) = F_α = 0), keeps the trivial root τ = 0 out and stays regular as the flight shrinks.
// `end`, when given, is the flow's end state (x(τ), y(τ)), which the caller has computed anyway.
template <class T>
T divided_velocity_increment(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& phase0, const T& tau,
                             int m, const PhaseState<T>* end = nullptr) {
  using std::cos;
  using std::sin;
  const double rate = std::max({std::abs(scalar(o.omega)), std::sqrt(std::abs(scalar(o.c))), 2.0 * std::abs(scalar(o.d))});
  if (std::abs(scalar(tau)) * rate > 0.5) {
    const PhaseState<T> z = end ? *end : flow(o, x0, y0, phase0, tau);
    if (m == 1) return (z.y - y0) / tau;
    return (z.y - y0 - force(o, x0, y0, phase0) * tau) / (tau * tau);
  }
  // u_k = x^(k)(0); the sum is Σ_{j≥m} u_{j+1} τ^{j-m} / j!.
  const T c0 = cos(phase0), s0 = sin(phase0);
  const T harmonic[4] = {c0, -s0, -c0, s0};  // cos(φ0 + kπ/2)
  T u_prev = x0, u = y0;                    // u_0, u_1
  T Wk = T(1.0);                            // Ω^k
  T tpow = T(1.0);                          // τ^{j-m}
  T sum = T(0.0);
  double fact = 1.0;  // j!
  for (int j = 1; j < 40; ++j) {
    // u_{j+1} from u_j, u_{j-1}: k = j - 1.
    const int k = j - 1;
    const T next = -2.0 * o.d * u - o.c * u_prev + o.A0 * Wk * harmonic[k % 4] - (k == 0 ? o.b : T(0.0));
    Wk = Wk * o.omega;
    u_prev = u;
    u = next;
    fact *= j;
    if (j < m) continue;
    const T term = u * tpow / fact;
    sum = sum + term;
    tpow = tpow * tau;
    if (j > 6 && std::abs(scalar(term)) <= 1e-18 * std::abs(scalar(sum)) + 1e-300) break;
  }
  return sum;
}

}  // namespace stickslip
