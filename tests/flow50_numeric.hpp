// A 50-digit reference for the numeric flows of the nonlinear models (model.hpp: Stribeck slip
// laws, cubic springs): Boost.Odeint's Bulirsch-Stoer extrapolation on Boost.Multiprecision's
// cpp_bin_float_50 at a tolerance of 1e-32, with the same model written out in 50 digits. An
// independent route: no double-precision code of the project is used.
#pragma once

#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/numeric/odeint.hpp>

#include "stickslip/model.hpp"

// odeint walks value_type chains to find a state's scalar; a multiprecision number names itself as
// its value_type, so the chain is cut here.
namespace boost::numeric::odeint::detail {
template <>
struct extract_value_type<boost::multiprecision::cpp_bin_float_50, void> {
  typedef boost::multiprecision::cpp_bin_float_50 type;
};
}  // namespace boost::numeric::odeint::detail

namespace stickslip::ref50 {

namespace mp = boost::multiprecision;
using R = mp::cpp_bin_float_50;
using State50 = std::array<R, 2>;

struct Model50 {
  R d, b, c, s, cubic, A0, omega, V, vs, delta;
  SlipLaw law;
  explicit Model50(const DomainModel<double>& m)
      : d(m.d), b(m.b), c(m.c), s(m.s), cubic(m.cubic), A0(m.A0), omega(m.omega), V(m.V), vs(m.vs), delta(m.delta),
        law(m.law) {}
  R friction(const R& y) const {
    if (law == SlipLaw::coulomb) return b;
    const R u = abs(y - V) / vs;
    if (law == SlipLaw::rational) return b + (s - b) / (1 + u);
    if (u == 0) return s;
    return b + (s - b) * exp(-pow(u, delta));
  }
  R force(const R& x, const R& y, const R& phase) const {
    return A0 * cos(phase) - friction(y) - 2 * d * y - c * x - cubic * x * x * x;
  }
};

// (x, y) after τ from (x0, y0) at phase φ0, in 50 digits, returned rounded to double.
inline std::array<double, 2> flow50(const DomainModel<double>& m, double x0, double y0, double phase0, double tau) {
  namespace odeint = boost::numeric::odeint;
  const Model50 M(m);
  const R p0(phase0);
  auto rhs = [&](const State50& z, State50& dz, const R& t) {
    dz[0] = z[1];
    dz[1] = M.force(z[0], z[1], p0 + M.omega * t);
  };
  State50 z{R(x0), R(y0)};
  odeint::bulirsch_stoer<State50, R, State50, R, odeint::range_algebra> stepper(R("1e-32"), R("1e-32"));
  odeint::integrate_adaptive(stepper, rhs, z, R(0), R(tau), R(tau) / 64);
  return {static_cast<double>(z[0]), static_cast<double>(z[1])};
}

}  // namespace stickslip::ref50
