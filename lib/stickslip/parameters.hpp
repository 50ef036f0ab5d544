// The oscillator's parameters (Eqs. 5, 33): belt speed V, excitation A0 cos Ωt, and per domain
// Ω_α (α = 1: y > V, α = 2: y < V) the damping d_α, friction-plus-offset b_α, stiffness c_α.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stickslip/flow.hpp"

namespace stickslip {

// A parameter by name. `b` is the symmetric friction b1 = -b2 = b of the paper's Fig. 16.
enum class Param { V, A0, omega, d1, d2, b1, b2, c1, c2, b };

std::string_view param_name(Param p);
// Accepts the names above (and "Omega", "A", case as written in the paper); nullopt otherwise.
std::optional<Param> param_from_name(std::string_view name);
// "V, A0, omega, d1, d2, b1, b2, c1, c2, b" for messages.
std::string param_names();

struct DomainCoefficients {
  double d = 0.0;  // damping: x'' + 2 d x' ...
  double b = 0.0;  // constant force term (friction): ... = A0 cos Ωt - b
  double c = 1.0;  // stiffness
};

struct Parameters {
  double V = 1.0;
  double A0 = 90.0;
  double omega = 4.0;
  std::array<DomainCoefficients, 2> domain{DomainCoefficients{1.0, 30.0, 30.0},
                                           DomainCoefficients{0.0, -30.0, 30.0}};

  // The paper's scene: V = 1, A0 = 90, d = (1, 0), b = (30, -30), c = (30, 30); Ω = 4.
  static Parameters paper();

  double get(Param p) const;
  void set(Param p, double value);  // no validation here; validate() before use

  // The validated parameters: finite; Ω > 0; c_α > 0; d_α of either sign; and
  // F2 - F1 = b1 - b2 + 2(d1 - d2)V > 0 on the boundary (else it can repel). Throws InputError.
  void validate() const;
  bool is_valid(std::string* why) const;

  // F2 - F1 on the boundary y = V at displacement x (constant when c1 = c2).
  double boundary_gap(double x) const;

  // Domain α's oscillator, α ∈ {1, 2}.
  LinearOscillator<double> oscillator(int alpha) const;
  const DomainCoefficients& coefficients(int alpha) const { return domain[alpha - 1]; }

  // One line "V=1 A0=90 omega=4 d1=1 d2=0 b1=30 b2=-30 c1=30 c2=30".
  std::string str() const;
};

// All parameters, in the order of Param (without the derived `b`).
std::vector<Param> all_params();

}  // namespace stickslip
