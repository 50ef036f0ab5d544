// The oscillator's parameters (Eqs. 5, 33; docs/models.md): belt speed V, excitation A0 cos Ωt, and per
// domain Ω_α (α = 1: y > V, α = 2: y < V) the damping d_α, kinetic friction-plus-offset b_α, static
// limit s_α, stiffness c_α and cubic stiffness k_α; the scene's slip law with its Stribeck
// velocity vs and exponent δ. The formulas that use them are in model.hpp.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "stickslip/flow.hpp"
#include "stickslip/model.hpp"
#include "stickslip/numeric_flow.hpp"

namespace stickslip {

std::string_view param_name(Param p);
// Accepts the names above (and "Omega", "A", case as written in the paper); nullopt otherwise.
std::optional<Param> param_from_name(std::string_view name);
// "V, A0, omega, d1, ..., b, s, cubic" for messages.
std::string param_names();

struct DomainCoefficients {
  double d = 0.0;  // damping: x'' + 2 d x' ...
  double b = 0.0;  // kinetic friction (plus offset): ... = A0 cos Ωt - b
  double c = 1.0;  // stiffness
  std::optional<double> s{};  // static limit; unset: equal to b (the paper's Coulomb friction)
  double cubic = 0.0;       // cubic stiffness: ... + cubic x³ on the left
  double static_limit() const { return s.value_or(b); }
};

// The primary parameters a unit change of a (possibly derived) parameter moves, with weights:
// b moves b1 by +1 and b2 by -1 (and s1, s2 with them while they follow b1, b2).
struct ParamDirection {
  std::array<std::size_t, 4> slots{};
  std::array<double, 4> weights{};
  int count = 0;
};

struct Parameters {
  double V = 1.0;
  double A0 = 90.0;
  double omega = 4.0;
  std::array<DomainCoefficients, 2> domain{DomainCoefficients{1.0, 30.0, 30.0, std::nullopt, 0.0},
                                           DomainCoefficients{0.0, -30.0, 30.0, std::nullopt, 0.0}};
  SlipLaw friction = SlipLaw::coulomb;
  double vs = 1.0;     // Stribeck velocity of the slip law
  double delta = 1.0;  // exponent of the exponential law
  FlowOptions flow{};    // which flow each domain uses, and the numeric flow's tolerance

  // The paper's scene: V = 1, A0 = 90, d = (1, 0), b = (30, -30), c = (30, 30); Ω = 4.
  static Parameters paper();

  double get(Param p) const;
  void set(Param p, double value);  // no validation here; validate() before use
  ParamDirection direction(Param p) const;

  // The validated parameters: finite; Ω > 0; c_α > 0; d_α of either sign; s1 ≥ b1, s2 ≤ b2;
  // vs > 0, δ > 0; and K2 - K1 > 0 on the boundary (else it can repel). Throws InputError.
  void validate() const;
  bool is_valid(std::string* why) const;

  // K2 - K1 on the boundary y = V at displacement x (constant when c1 = c2, k1 = k2).
  double boundary_gap(double x) const;

  // The parameter vector, in the order of Param's primary slots.
  ParamArray<double> values() const;
  // Domain α's model, α ∈ {1, 2}.
  DomainModel<double> domain_model(int alpha) const;
  // Domain α's linear oscillator (the exact flow's; meaningful when domain_model(α).linear()).
  LinearOscillator<double> oscillator(int alpha) const;
  const DomainCoefficients& coefficients(int alpha) const { return domain[alpha - 1]; }
  // The fastest rate of either domain, max(Ω, √c_α, 2|d_α|): the scale of margins and steps.
  double fastest_rate() const;
  // Whether domain α uses the numeric flow: asked for, or its model is not linear (auto).
  bool numeric(int alpha) const;
  // Whether any domain needs more than the paper's model (static friction, slip law, cubic).
  bool extended() const;

  // One line "V=1 A0=90 omega=4 d1=1 d2=0 b1=30 b2=-30 c1=30 c2=30", followed by the model's
  // further keys where they differ from the paper's model ("s1=40 friction=exponential vs=0.5").
  std::string str() const;
};

// The primary parameters, in slot order.
std::vector<Param> all_params();
// The primary parameters with the derived ones (b, s, cubic): every name --param accepts.
std::vector<Param> all_param_names();

// The parameter vector for a scalar T, with the derivative of `seed` in Jet component `index`
// (scaled by `scale`) when T is a ceres::Jet; `seed` nullopt seeds nothing.
template <class T>
ParamArray<T> parameter_values(const Parameters& p, std::optional<Param> seed = std::nullopt, int index = 0,
                               double scale = 1.0) {
  const ParamArray<double> v = p.values();
  ParamArray<T> P;
  for (std::size_t i = 0; i < kPrimaryParams; ++i) P[i] = T(v[i]);
  if constexpr (!std::is_arithmetic_v<T>) {
    if (seed) {
      const ParamDirection dir = p.direction(*seed);
      for (int k = 0; k < dir.count; ++k) P[dir.slots[k]].v[index] = scale * dir.weights[k];
    }
  }
  return P;
}

}  // namespace stickslip
