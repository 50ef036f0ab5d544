#include "stickslip/flow.hpp"
#include "stickslip/flow_partials.hpp"

namespace stickslip {
template Propagator<double> make_propagator(const LinearOscillator<double>&, const double&);

namespace {

// ∂/∂(x0, φ0, τ) of R_{1,m} where divided_remainder sums its Taylor series: the same terms and
// the same stopping point, each term's coefficient u_n differentiated (u_n is linear in x0 and in
// the forcing A0 Ω^{n-2} cos(φ0 + (n-2)π/2)), and τ^{j-m} by its power.
void series_partials(const LinearOscillator<double>& o, double x0, double y0, double phase0, double tau, int m,
                     double (&out)[3]) {
  const double c0 = std::cos(phase0), s0 = std::sin(phase0);
  const double harmonic[4] = {c0, -s0, -c0, s0};
  const double dharmonic[4] = {-s0, -c0, s0, c0};  // d/dφ0 of harmonic
  const double ad = 2.0 * std::abs(o.d), ac = std::abs(o.c), aA = std::abs(o.A0);
  const double aW = std::abs(o.omega), at = std::abs(tau);
  double u_prev = x0, u = y0, ux_prev = 1.0, ux = 0.0, up_prev = 0.0, up = 0.0;
  double B_prev = std::abs(x0), B = std::abs(y0);
  double Wn = 1.0, Wb = 1.0, tpow = 1.0, dtpow = 0.0, tb = 1.0, fact = 1.0, scale = 0.0;
  double sx = 0.0, sp = 0.0, st = 0.0;
  int quiet = 0;
  for (int n = 2; n < 48 && quiet < 2; ++n) {
    const double next = -2.0 * o.d * u - o.c * u_prev + o.A0 * Wn * harmonic[(n - 2) % 4] - (n == 2 ? o.b : 0.0);
    const double nextx = -2.0 * o.d * ux - o.c * ux_prev;
    const double nextp = -2.0 * o.d * up - o.c * up_prev + o.A0 * Wn * dharmonic[(n - 2) % 4];
    const double Bn = ad * B + ac * B_prev + aA * Wb + (n == 2 ? std::abs(o.b) : 0.0);
    Wn = Wn * o.omega;
    Wb *= aW;
    u_prev = u, u = next;
    ux_prev = ux, ux = nextx;
    up_prev = up, up = nextp;
    B_prev = B;
    B = Bn;
    const int j = n - 1;  // k = 1
    if (j >= 1) fact *= j;
    if (j < m) continue;
    const double term = u * tpow / fact;
    sx += ux * tpow / fact;
    sp += up * tpow / fact;
    st += u * dtpow / fact;
    scale += std::abs(term);
    quiet = (B * tb / fact <= 1e-18 * scale) ? quiet + 1 : 0;
    dtpow = (j - m + 1) * tpow;  // d/dτ τ^{j-m+1}
    tpow = tpow * tau;
    tb *= at;
  }
  out[0] = sx;
  out[1] = sp;
  out[2] = st;
}

}  // namespace

FlightPartials flight_partials(const LinearOscillator<double>& o, double x0, double y0, double phase0, double tau,
                               int m) {
  FlightPartials f;
  const Propagator<double> P = make_propagator(o, tau);
  const double phase1 = phase0 + o.omega * P.tau;
  const double c1 = std::cos(phase1), s1 = std::sin(phase1);
  f.end = advance_to(o, P, x0, y0, c1, s1);
  f.divided = divided_velocity_increment(o, x0, y0, phase0, tau, m, &f.end);
  const double xphase = o.A0 * (-s1 * P.I.re - c1 * P.I.im);  // ∂/∂φ0 of A0 Re[e^{iφ1} I], τ held
  f.x[0] = P.Axx;
  f.x[1] = xphase;
  f.x[2] = f.end.y;
  if (std::abs(tau) * fastest_rate(o) <= 0.5) {
    series_partials(o, x0, y0, phase0, tau, m, f.increment);
    return f;
  }
  const double yx = -o.c * P.ES, yphase = o.A0 * (-s1 * P.L.re - c1 * P.L.im);
  const double F1 = o.A0 * c1 - o.b - 2.0 * o.d * f.end.y - o.c * f.end.x;  // y'(τ)
  if (m == 1) {  // (y(τ) - y0)/τ
    f.increment[0] = yx / tau;
    f.increment[1] = yphase / tau;
    f.increment[2] = (F1 - f.divided) / tau;
    return f;
  }
  // (y(τ) - y0 - F0 τ)/τ², F0 = F(x0, y0, φ0)
  const double F0 = o.A0 * std::cos(phase0) - o.b - 2.0 * o.d * y0 - o.c * x0;
  const double tau2 = tau * tau;
  f.increment[0] = (yx + o.c * tau) / tau2;
  f.increment[1] = (yphase + o.A0 * std::sin(phase0) * tau) / tau2;
  f.increment[2] = (F1 - F0) / tau2 - 2.0 * f.divided / tau;
  return f;
}

}  // namespace stickslip
