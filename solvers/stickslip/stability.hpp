// Local stability of a periodic orbit (Eqs. 62-65). Each map's governing equations
// r_k(p_k, p_{k+1}) = 0 define p_{k+1} implicitly; the implicit-function theorem gives
// DP_k = -[∂r_k/∂p_{k+1}]^{-1} ∂r_k/∂p_k, and DP = DP_{n-1} ... DP_0 (Eq. 62) in the variables
// p = (x, Ω t). A stick depends on x - V t only, so it contributes a zero eigenvalue.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>

#include "stickslip/equation_system.hpp"

namespace stickslip {

struct Stability {
  Eigen::Matrix2d DP = Eigen::Matrix2d::Identity();
  std::array<std::complex<double>, 2> eigenvalues{};  // larger modulus first
  bool stable = false;                                // both |λ| < 1
  double spectral_radius = 0.0;
  // Distances to the local bifurcations (zero at the bifurcation, Eqs. 64-65):
  double saddle_node = 0.0;      // det DP - tr DP + 1 (an eigenvalue +1)
  double period_doubling = 0.0;  // det DP + tr DP + 1 (an eigenvalue -1)
  double neimark_sacker = 0.0;   // det DP - 1 (a complex pair on the unit circle; meaningful when |tr| < 2)
};

Stability stability(const EquationSystem& sys, const Eigen::VectorXd& u);

// The stability of a monodromy-like 2x2 matrix (shared by continuation's test functions).
Stability stability_of(const Eigen::Matrix2d& DP);

}  // namespace stickslip
