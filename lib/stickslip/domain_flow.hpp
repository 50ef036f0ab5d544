// The flows of a scene's two domains, each exact (the closed form of flow.hpp) or numeric
// (numeric_flow.hpp) as the scene's model and FlowOptions say: a linear domain keeps its exact flow
// unless the user asks for the numeric one. Templated on the scalar for the equation systems
// (double, ceres::Jet).
#pragma once

#include <optional>

#include "stickslip/flow.hpp"
#include "stickslip/numeric_flow.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

// A flight from the boundary y = V: its end and the divided velocity increment of its contact
// order m with the boundary (flow.hpp's divided_velocity_increment: (y(τ) - V)/τ for m = 1,
// (y(τ) - V - F(0) τ)/τ² for m = 2).
template <class T>
struct BoundaryFlight {
  PhaseState<T> end;
  T divided{0.0};
};

class DomainFlows {
 public:
  DomainFlows() = default;
  explicit DomainFlows(const Parameters& p) : law_(p.friction) {
    for (int a = 1; a <= 2; ++a) {
      numeric_[a - 1] = p.numeric(a);
      flows_[a - 1].emplace(p.domain_model(a), p.flow.rtol);
    }
  }

  bool numeric(int alpha) const { return numeric_[alpha - 1]; }
  const NumericFlow& numeric_flow(int alpha) const { return *flows_[alpha - 1]; }

  // Whether domain α computes numerically here: by the scene's choice, or because a linear domain
  // is asked for derivatives along a parameter its linear flow leaves out (a cubic stiffness or a
  // Stribeck law's s, vs, δ at the value that makes it linear: the flow still depends on them).
  template <class T>
  bool numeric_for(int alpha, const ParamArray<T>& P) const {
    if (numeric(alpha)) return true;
    if constexpr (std::is_arithmetic_v<T>) {
      (void)P;
      return false;
    } else {
      auto moves = [&](std::size_t i) { return !P[i].v.isZero(); };
      if (moves(domain_slot(Param::cubic1, alpha))) return true;
      return law_ != SlipLaw::coulomb &&
             (moves(domain_slot(Param::s1, alpha)) || moves(slot(Param::vs)) || moves(slot(Param::delta)));
    }
  }

  // (x, y) after τ from (x0, y0) at φ0 in domain α.
  template <class T>
  PhaseState<T> flow(int alpha, const ParamArray<T>& P, const T& x0, const T& y0, const T& phase0, const T& tau) const {
    if (!numeric_for(alpha, P)) return stickslip::flow(domain_model(P, law_, alpha).linear_oscillator(), x0, y0, phase0, tau);
    const T& V = P[slot(Param::V)];
    const SlipStateT<T> z = stickslip::numeric_flow(*flows_[alpha - 1], x0, T(y0 - V), phase0, tau, P);
    return PhaseState<T>{z.x, T(V + z.w)};
  }

  // A flight of domain α from (x0, V) at φ0 over τ, with contact order m at its start.
  template <class T>
  BoundaryFlight<T> from_boundary(int alpha, const ParamArray<T>& P, const T& x0, const T& phase0, const T& tau,
                                  int order) const {
    const T& V = P[slot(Param::V)];
    const DomainModel<T> m = domain_model(P, law_, alpha);
    BoundaryFlight<T> f;
    if (!numeric_for(alpha, P)) {
      const LinearOscillator<T> osc = m.linear_oscillator();
      f.end = stickslip::flow(osc, x0, V, phase0, tau);
      f.divided = divided_velocity_increment(osc, x0, V, phase0, tau, order, &f.end);
      return f;
    }
    const SlipStateT<T> z = stickslip::numeric_flow(*flows_[alpha - 1], x0, T(0.0), phase0, tau, P);
    f.end = PhaseState<T>{z.x, T(V + z.w)};
    // w(τ) keeps its relative precision from w(0) = 0; F(0) = K_α at the start.
    f.divided = order == 1 ? T(z.w / tau) : T((z.w - m.boundary_force(x0, phase0) * tau) / (tau * tau));
    return f;
  }

 private:
  SlipLaw law_ = SlipLaw::coulomb;
  bool numeric_[2] = {false, false};
  std::optional<NumericFlow> flows_[2];
};

}  // namespace stickslip
