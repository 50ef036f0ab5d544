// Local stability of a periodic orbit (Eqs. 62-65). Each map's governing equations
// r_k(p_k, p_{k+1}) = 0 define p_{k+1} implicitly; the implicit-function theorem gives
// DP_k = -[∂r_k/∂p_{k+1}]^{-1} ∂r_k/∂p_k, and DP = DP_{n-1} ... DP_0 (Eq. 62) in the variables
// p = (x, Ω t). A stick depends on x - V t only, so it contributes a zero eigenvalue.
//
// An autonomous orbit (A0 = 0) has the trivial multiplier 1 of the time shift: its maps do not
// depend on when they start, so DP = [[μ, 0], [∗, 1]]. Its one multiplier that decides stability
// is μ = DP(0, 0), the derivative of the return map of x on y = V; a stick, which ends where the
// static force vanishes at a fixed x, makes it exactly 0. The trivial one is reported apart.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <optional>

#include "stickslip/equation_system.hpp"

namespace stickslip {

struct Stability {
  Eigen::Matrix2d DP = Eigen::Matrix2d::Identity();
  std::array<std::complex<double>, 2> eigenvalues{};  // larger modulus first; see `count`
  int count = 2;                                      // how many of them decide: 1 for an autonomous orbit
  std::optional<double> trivial{};                    // an autonomous orbit's multiplier 1, as computed
  bool stable = false;                                // every deciding |λ| < 1
  double spectral_radius = 0.0;                       // of the deciding ones
  // Distances to the local bifurcations (zero at the bifurcation, Eqs. 64-65):
  double saddle_node = 0.0;      // det DP - tr DP + 1 (an eigenvalue +1)
  double period_doubling = 0.0;  // det DP + tr DP + 1 (an eigenvalue -1)
  double neimark_sacker = 0.0;   // det DP - 1 (a complex pair on the unit circle; meaningful when |tr| < 2)
};

Stability stability(const EquationSystem& sys, const Eigen::VectorXd& u);
// The same from the system's Jacobian at u (EquationSystem::jacobian) of a structure of `maps` ≥ 2
// maps: its 2x2 blocks are the maps' own (for one map they overlap, and this does not apply).
Stability stability_from_jacobian(const Eigen::MatrixXd& J, std::size_t maps, bool autonomous);

// The stability of a monodromy-like 2x2 matrix (shared by continuation's test functions); with
// `autonomous`, DP's second eigenvalue is the trivial one.
Stability stability_of(const Eigen::Matrix2d& DP, bool autonomous = false);

// An autonomous orbit's stability from its one deciding multiplier μ and its computed trivial
// one (its test functions 1 - μ and 1 + μ; no complex pair). M is the matrix they came from.
Stability one_multiplier_stability(const Eigen::Matrix2d& M, double mu, double trivial);

}  // namespace stickslip
