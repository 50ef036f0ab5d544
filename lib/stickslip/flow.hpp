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
//   A. the modes are separated (|q|τ² ≥ 1/4) and the forcing sits near one of them, i.e.
//      min|z±| ≤ |z+ - z-| with z± = (iΩ - λ±)τ (for I0, the same with Ω = 0): partial
//      fractions over the eigenvalues λ±, I = τ[ψ(z+) - ψ(z-)]/(λ+ - λ-), ψ(z) = (1-e^{-z})/z.
//      ψ is entire, so undamped resonance (z+ = 0, the secular term) needs no special case.
//      Away from both modes the two ψ would cancel (the modes are close relative to their
//      size): there the direct formula of C below is used instead, its denominator then
//      bounded away from zero.
//   B. the modes are close and |p² + q|τ² < 1/4 (p = d + iΩ): the Taylor series in τ, which
//      then converges fast (|pτ| < 0.71).
//   C. otherwise: the direct formula [1 - e^{-pτ}(C + pS)]/(p² + q), whose denominator is
//      then bounded away from zero relative to 1/τ².
// The homogeneous parts E_C ± d E_S (the diagonal of the transition matrix) are kept apart from
// E_C, E_S: an overdamped domain's E_C - d E_S is the small difference of two large terms, so
// it is formed from the eigen-decomposition instead.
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

// The force F_α(x, y, φ) = A0 cos φ - b - 2 d y - c x (Eq. 33) of the linear oscillator whose
// flow this file solves (model.hpp's DomainModel::force is the general one).
template <class T>
T force(const LinearOscillator<T>& o, const T& x, const T& y, const T& phase) {
  using std::cos;
  return o.A0 * cos(phase) - o.b - 2.0 * o.d * y - o.c * x;
}

// The fastest rate of the oscillator, max(Ω, √c, 2|d|): it sets step lengths, series ranges
// and the scales of residuals and margins. Without forcing (A0 = 0) Ω plays no part.
template <class T>
double fastest_rate(const LinearOscillator<T>& o) {
  const double W = scalar(o.A0) == 0.0 ? 0.0 : std::abs(scalar(o.omega));
  return std::max({W, std::sqrt(std::abs(scalar(o.c))), 2.0 * std::abs(scalar(o.d))});
}

// Everything about a flow of duration τ that does not depend on where it starts, so a fixed
// step can be reused along a flight.
template <class T>
struct Propagator {
  T tau{0.0};
  T EC{1.0};  // e^{-dτ} C_q(τ)
  T ES{0.0};  // e^{-dτ} S_q(τ) = h(τ)
  T Axx{1.0};  // E_C + d E_S = ∂x(τ)/∂x0
  T Ayy{1.0};  // E_C - d E_S = ∂y(τ)/∂y0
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
// already computed: e = e^{-Re z}, em1 = e - 1 (each to full relative precision, exp_expm1),
// and s, c = sin, cos of (-Im z)/2.
template <class T>
Complex<T> psi(const Complex<T>& z, const T& e, const T& em1, const T& s, const T& c) {
  const double zr = scalar(z.re), zi = scalar(z.im);
  if (zr * zr + zi * zi < 0.25) {
    // Σ_{k≥0} (-z)^k / (k+1)!, Horner; 0.5^18/19! < 1e-21.
    Complex<T> sum(T(1.0 / 19.0), T(0.0));
    for (int k = 17; k >= 0; --k) sum = Complex<T>(T(1.0)) - z * sum / T(double(k + 2));
    return sum;
  }
  // e^{-z} - 1 = (em1 cos θ - 2 sin²(θ/2)) + i e sin θ, θ = -Im z: no cancellation.
  const T cos_theta = 1.0 - 2.0 * s * s;
  const T sin_theta = 2.0 * s * c;
  const Complex<T> m1(em1 * cos_theta - 2.0 * s * s, e * sin_theta);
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

// e^a and e^a - 1, both to full relative precision, from one transcendental call.
template <class T>
void exp_expm1(const T& a, T& e, T& em1) {
  using std::exp;
  using std::expm1;
  if (std::abs(scalar(a)) < 0.69) {  // e ∈ (1/2, 2): 1 + em1 loses nothing
    em1 = expm1(a);
    e = em1 + 1.0;
  } else {  // |e - 1| > 1/2: e - 1 loses nothing, and a tiny e keeps its own precision
    e = exp(a);
    em1 = e - 1.0;
  }
}

// e^{-iΩτ} from sin, cos of Ωτ/2.
template <class T>
Complex<T> phasor_back(const T& sA, const T& cA) {
  return Complex<T>(1.0 - 2.0 * sA * sA, -2.0 * sA * cA);
}

// L has a second exact form, by parts: L = iΩ I + e^{-iΩτ} E_S. Each form of L is a sum whose
// terms may dwarf it: partial fractions when Ω is far below the modes (L ≈ iΩ/D from terms
// ~ 1/|λ+ - λ-|), by parts when Ω is far above them (iΩ I ≈ -e^{-iΩτ} E_S). Given the size of
// the terms of the form in P.L, this keeps whichever has the smaller terms.
template <class T>
void prefer_smaller_terms_L(const LinearOscillator<T>& o, const Complex<T>& eph, double terms, Propagator<T>& P) {
  const double W = std::abs(scalar(o.omega));
  if (16.0 * (W * size1(P.I) + std::abs(scalar(P.ES)) * size1(eph)) >= terms) return;
  P.L = Complex<T>(T(0.0), o.omega) * P.I + eph * P.ES;
}

// The direct forms of the harmonic integrals (cases A away from the modes, and C), from the
// homogeneous parts: I = [1 - e^{-iΩτ}(E_C + p E_S)]/D, L = [iΩ - e^{-iΩτ}(iΩ E_C - (c + iΩd) E_S)]/D,
// D = p² + q = c - Ω² + 2idΩ. Callers use them only where |D|τ² is bounded away from zero.
template <class T>
void direct_harmonic(const LinearOscillator<T>& o, const T& sA, const T& cA, Propagator<T>& P) {
  const T& W = o.omega;
  const Complex<T> eph = phasor_back(sA, cA);
  const Complex<T> D(o.c - W * W, 2.0 * o.d * W);
  const Complex<T> nL(-o.c * P.ES, W * P.Ayy);
  P.I = (Complex<T>(T(1.0)) - eph * Complex<T>(P.Axx, W * P.ES)) / D;
  P.L = (Complex<T>(T(0.0), W) - eph * nL) / D;
  const double aW = std::abs(scalar(W));
  prefer_smaller_terms_L(o, eph, (aW + size1(nL) * size1(eph)) / std::hypot(scalar(D.re), scalar(D.im)), P);
}

// Case A: the modes are separated (|q|τ² ≥ 1/4). Partial fractions over λ± where the forcing
// sits near a mode; where it is far from both relative to their separation the two ψ would
// cancel, and the direct form is exact and well conditioned instead (|D|τ² = |z+ z-| > 1).
template <class T>
void separated_modes(const LinearOscillator<T>& o, const T& q, const T& tau, Propagator<T>& P) {
  using std::sqrt;
  const T& d = o.d;
  const T& W = o.omega;
  const double Wv = scalar(W), dv = scalar(d);
  T sA, cA;  // Ωτ/2
  sin_cos(T(0.5 * W * tau), sA, cA);
  Complex<T> lp, lm;
  Complex<T> psi0p, psi0m, psip, psim;  // ψ(z±) for the constant (Ω = 0) and harmonic force
  bool fractions0, fractions;           // min |z±| ≤ |z+ - z-|, for I0 and for I, L
  if (scalar(q) > 0.0) {
    const T w = sqrt(q);
    const double wv = scalar(w);
    lp = Complex<T>(-d, w);
    lm = Complex<T>(-d, -w);
    T sB, cB;  // ωτ/2
    sin_cos(T(0.5 * w * tau), sB, cB);
    T E, em1;
    exp_expm1(T(-d * tau), E, em1);
    P.EC = E * (1.0 - 2.0 * sB * sB);
    P.ES = E * (2.0 * sB * cB) / w;
    P.Axx = P.EC + d * P.ES;
    P.Ayy = P.EC - d * P.ES;
    // |λ±| = √c, |λ+ - λ-| = 2ω, |iΩ - λ±| = |(d, Ω ∓ ω)|.
    fractions0 = scalar(o.c) <= 4.0 * wv * wv;
    fractions = std::min(std::hypot(dv, Wv - wv), std::hypot(dv, Wv + wv)) <= 2.0 * wv;
    if (fractions0) {
      psi0p = psi(Complex<T>(d * tau, -w * tau), E, em1, sB, cB);
      psi0m = psi(Complex<T>(d * tau, w * tau), E, em1, T(-sB), cB);
    }
    if (fractions) {
      // z± = (dτ, (Ω ∓ ω)τ); half of -Im z± is -(A ∓ B) with A = Ωτ/2, B = ωτ/2.
      const T s_m = -(sA * cB - cA * sB), c_m = cA * cB + sA * sB;  // -(A - B)
      const T s_p = -(sA * cB + cA * sB), c_p = cA * cB - sA * sB;  // -(A + B)
      psip = psi(Complex<T>(d * tau, (W - w) * tau), E, em1, s_m, c_m);
      psim = psi(Complex<T>(d * tau, (W + w) * tau), E, em1, s_p, c_p);
    }
  } else {
    const T k = sqrt(-q);
    // λ+ λ- = c: take the root without cancellation, the other from the product.
    T rp, rm;
    if (dv >= 0.0) {
      rm = -(d + k);
      rp = o.c / rm;
    } else {
      rp = k - d;
      rm = o.c / rp;
    }
    lp = Complex<T>(rp);
    lm = Complex<T>(rm);
    T ep, em1p, em, em1m;
    exp_expm1(T(rp * tau), ep, em1p);
    exp_expm1(T(rm * tau), em, em1m);
    // All four from the eigen-decomposition: with 2|kτ| ≥ 1 the exponentials differ by a factor
    // e or more, so none of these differences cancels, while E_C - d E_S as cosh - (d/k) sinh
    // would for d ≫ k (and 1 + expm1 would lose a decayed mode's relative precision).
    const T k2 = 2.0 * k;
    P.EC = 0.5 * (ep + em);
    P.ES = (ep - em) / k2;
    P.Axx = (rp * em - rm * ep) / k2;
    P.Ayy = (rp * ep - rm * em) / k2;
    const double kv = scalar(k), rpv = scalar(rp), rmv = scalar(rm);
    fractions0 = std::min(std::abs(rpv), std::abs(rmv)) <= 2.0 * kv;
    fractions = std::min(std::hypot(rpv, Wv), std::hypot(rmv, Wv)) <= 2.0 * kv;
    if (fractions0) {
      psi0p = psi(Complex<T>(-rp * tau), ep, em1p, T(0.0), T(1.0));
      psi0m = psi(Complex<T>(-rm * tau), em, em1m, T(0.0), T(1.0));
    }
    if (fractions) {  // z± = (-λ± τ, Ωτ)
      psip = psi(Complex<T>(-rp * tau, W * tau), ep, em1p, T(-sA), cA);
      psim = psi(Complex<T>(-rm * tau, W * tau), em, em1m, T(-sA), cA);
    }
  }
  const Complex<T> dl = lp - lm;
  if (fractions0) {
    P.I0 = ((psi0p - psi0m) * tau / dl).re;
  } else {
    P.I0 = (1.0 - P.Axx) / o.c;  // c τ² = |λ+ λ-| τ² > 1: no cancellation
  }
  if (fractions) {
    const Complex<T> lpp = lp * psip, lmp = lm * psim;
    P.I = (psip - psim) * tau / dl;
    P.L = (lpp - lmp) * tau / dl;
    const double scale = std::abs(scalar(tau)) / std::hypot(scalar(dl.re), scalar(dl.im));
    prefer_smaller_terms_L(o, phasor_back(sA, cA), (size1(lpp) + size1(lmp)) * scale, P);
  } else {
    direct_harmonic(o, sA, cA, P);
  }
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
  P.Axx = P.EC + d * P.ES;
  P.Ayy = P.EC - d * P.ES;
  const T tau2 = tau * tau;
  // Constant force, p = d: direct when c τ² ≥ 1/4, else the series (then |dτ| < 0.71).
  if (scalar(o.c) * scalar(tau2) < 0.25) {
    T sum[1], b[1][2] = {{T(0.0), T(0.5) * tau2}};
    integral_series(T(d * tau), T(o.c * tau2), sum, b);
    P.I0 = sum[0];
  } else {
    P.I0 = (1.0 - P.Axx) / o.c;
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
  direct_harmonic(o, sA, cA, P);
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
  z.x = P.Axx * x0 + P.ES * y0 - o.b * P.I0 + o.A0 * (cos1 * P.I.re - sin1 * P.I.im);
  z.y = -o.c * P.ES * x0 + P.Ayy * y0 - o.b * P.ES + o.A0 * (cos1 * P.L.re - sin1 * P.L.im);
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
  a00 = P.Axx;
  a01 = P.ES;
  a10 = -o.c * P.ES;
  a11 = P.Ayy;
}

extern template Propagator<double> make_propagator(const LinearOscillator<double>&, const double&);

}  // namespace stickslip

namespace stickslip {

// The remainder of a derivative's Taylor expansion after its first m terms, divided by τ^m:
//     R_{k,m}(τ) = (x^(k)(τ) - Σ_{j<m} x^(k+j)(0) τ^j/j!) / τ^m,    k = 1 (y) or 2 (F), m = 1 or 2.
// Exact, and accurate for small |τ| as well: by the Taylor series of the solution,
// Σ_{j≥m} u_{k+j} τ^{j-m}/j! with u_n = x^(n)(0), when |τ| is short against the fastest time
// scale (u_{n+2} = -2d u_{n+1} - c u_n + A0 Ω^n cos(φ0 + nπ/2) - b[n = 0]), by the flow otherwise.
// The series stops once a bound on its terms (not the terms themselves, any of which may vanish
// at a special phase) has stayed below 1e-18 of their sum for two terms.
// `end`, when given, is the flow's end state (x(τ), y(τ)), which the caller has computed anyway.
template <class T>
T divided_remainder(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& phase0, const T& tau, int k,
                    int m, const PhaseState<T>* end = nullptr) {
  using std::cos;
  using std::sin;
  const double rate = fastest_rate(o);
  const T c0 = cos(phase0), s0 = sin(phase0);
  if (std::abs(scalar(tau)) * rate > 0.5) {
    const PhaseState<T> z = end ? *end : flow(o, x0, y0, phase0, tau);
    const T F0 = o.A0 * c0 - o.b - 2.0 * o.d * y0 - o.c * x0;
    const T head[3] = {y0, F0, -o.A0 * o.omega * s0 - 2.0 * o.d * F0 - o.c * y0};  // u_1, u_2, u_3
    T r = (k == 1) ? z.y : force(o, z.x, z.y, T(phase0 + o.omega * tau));
    r = r - head[k - 1];
    if (m == 1) return r / tau;
    return (r - head[k] * tau) / (tau * tau);
  }
  const T harmonic[4] = {c0, -s0, -c0, s0};  // cos(φ0 + nπ/2)
  const double ad = 2.0 * std::abs(scalar(o.d)), ac = std::abs(scalar(o.c)), aA = std::abs(scalar(o.A0));
  const double aW = std::abs(scalar(o.omega)), at = std::abs(scalar(tau));
  T u_prev = x0, u = y0;                                                  // u_{n-2}, u_{n-1}
  double B_prev = std::abs(scalar(x0)), B = std::abs(scalar(y0));         // bounds on their sizes
  T Wn = T(1.0);                                                          // Ω^{n-2}
  double Wb = 1.0;                                                        // |Ω|^{n-2}
  T tpow = T(1.0);                                                        // τ^{j-m}
  double tb = 1.0;                                                        // |τ|^{j-m}
  double fact = 1.0;                                                      // j!, j = n - k
  T sum = T(0.0);
  double scale = 0.0;  // Σ |terms|
  int quiet = 0;
  for (int n = 2; n < 48 && quiet < 2; ++n) {
    const T next = -2.0 * o.d * u - o.c * u_prev + o.A0 * Wn * harmonic[(n - 2) % 4] - (n == 2 ? o.b : T(0.0));
    const double Bn = ad * B + ac * B_prev + aA * Wb + (n == 2 ? std::abs(scalar(o.b)) : 0.0);
    Wn = Wn * o.omega;
    Wb *= aW;
    u_prev = u;
    u = next;
    B_prev = B;
    B = Bn;
    const int j = n - k;
    if (j >= 1) fact *= j;
    if (j < m) continue;
    const T term = u * tpow / fact;
    sum = sum + term;
    scale += std::abs(scalar(term));
    // The bounds grow by at most 1.62 rate a step, so once small the tail stays small.
    quiet = (B * tb / fact <= 1e-18 * scale) ? quiet + 1 : 0;
    tpow = tpow * tau;
    tb *= at;
  }
  return sum;
}

// The velocity increment, divided: for m = 1, (y(τ) - y0)/τ; for m = 2, (y(τ) - y0 - y'(0) τ)/τ²
// (R_{1,m} above). A flight's arrival equation y(τ) = V, divided this way with m the order of its
// start's contact with y = V (1 after a crossing; 2 after a stick, whose own equation makes
// y'(0) = F_α = 0), keeps the trivial root τ = 0 out and stays regular as the flight shrinks.
template <class T>
T divided_velocity_increment(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& phase0, const T& tau,
                             int m, const PhaseState<T>* end = nullptr) {
  return divided_remainder(o, x0, y0, phase0, tau, 1, m, end);
}

// The force increment, divided: (F(τ) - F(0))/τ (R_{2,1}). After a stick F(0) = 0, and F(τ) itself
// would be rounding noise early in the flight; this is the flight's G'/τ to full precision.
template <class T>
T divided_force_increment(const LinearOscillator<T>& o, const T& x0, const T& y0, const T& phase0, const T& tau) {
  return divided_remainder(o, x0, y0, phase0, tau, 2, 1);
}

}  // namespace stickslip
