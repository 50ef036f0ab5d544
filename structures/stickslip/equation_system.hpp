// A Structure compiled on the oscillator into its governing equations (Eqs. 51-61).
//
// Unknowns: the n switching points in application order, u = (x_0, φ_0, ..., x_{n-1}, φ_{n-1}),
// φ_k = Ω t_k (not reduced). Map k takes point k to point k+1; periodicity closes the chain with
// point n = (x_0, φ_0 + 2πN) (Eq. 57). Durations are τ_k = (φ_{k+1} - φ_k)/Ω. Each map
// contributes two equations:
//   P0 (Eq. 52):  x_{k+1} - x_k - V τ_k = 0,   F_α(x_{k+1}, V, φ_{k+1}) = 0,
//                 α the domain the next map flies in (the stick ends towards it, Eq. 39);
//   P1, P2:       X(τ_k) - x_{k+1} = 0,       (Y(τ_k) - V)/τ_k = 0 after a crossing,
//                 (Y(τ_k) - V - F_α τ_k)/τ_k² = 0 after a stick (whose equation makes F_α = 0 at
//                 the start; flow.hpp), (X, Y) the exact flow from (x_k, V) at φ_k. The division
//                 removes the trivial zero-length return τ = 0 from the roots, and keeps the
//                 equation regular as a flight shrinks to nothing.
// Residuals are scaled to be dimensionless: displacements by X = F/min c, forces and the m = 1
// velocity equation by F = |A0| + max(|b_α| + 2|d_α V|), the m = 2 one by F times the fastest rate.
// The exact Jacobian, block bidiagonal with the periodic corner, and the column of derivatives
// with respect to any parameter come from forward-mode automatic differentiation (ceres::Jet)
// through the same templated code.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstddef>
#include <vector>

#include "stickslip/domain_flow.hpp"
#include "stickslip/parameters.hpp"
#include "stickslip/structure.hpp"

namespace stickslip {

class EquationSystem {
 public:
  // Throws InputError for invalid parameters.
  EquationSystem(Structure s, const Parameters& p);

  const Structure& structure() const { return s_; }
  const Parameters& parameters() const { return p_; }
  // Validated. With rescale = false the residual scales stay as they were, so that the residual
  // is a smooth function of the parameters (continuation, finite differences).
  void set_parameters(const Parameters& p, bool rescale = true);
  // set_parameters where p is valid for this system; false (the system unchanged) where it is not.
  bool try_set_parameters(const Parameters& p, bool rescale = true);
  std::size_t maps() const { return s_.size(); }
  std::size_t size() const { return 2 * s_.size() + (autonomous_ ? 1 : 0); }

  // An unforced scene (A0 = 0) is autonomous: nothing fixes the time origin and the period is an
  // unknown. Its unknowns are the n points followed by Θ = Ω T (the phase length of one period,
  // 2n + 1 entries), and one more equation pins φ_0 = 0. Point n is point 0 advanced by Θ
  // instead of 2πN. The scene's Ω then only sets the unit of the phases (t = φ / Ω).
  bool autonomous() const { return autonomous_; }
  // The phase at which the last map ends: φ_0 + 2πN, or φ_0 + Θ.
  double closing_phase(const Eigen::VectorXd& u) const;
  // The orbit's period in time: 2πN/Ω, or Θ/Ω.
  double period(const Eigen::VectorXd& u) const;
  // The unknowns of n points (x_k, φ_k) in application order whose last map ends at phase
  // `closing` (for an autonomous system rebased so that φ_0 = 0).
  Eigen::VectorXd unknowns_from(const std::vector<Eigen::Vector2d>& points, double closing) const;
  // The points (x_k, φ_k), k = 0..n-1, of unknowns u (their closing phase is closing_phase(u)).
  std::vector<Eigen::Vector2d> points(const Eigen::VectorXd& u) const;

  // The residual of map k alone, and its 2x4 Jacobian with respect to (x_k, φ_k, x_{k+1}, φ_{k+1}).
  void map_residual(const Eigen::VectorXd& u, std::size_t k, Eigen::Vector2d& r) const;
  void map_jacobian(const Eigen::VectorXd& u, std::size_t k, Eigen::Vector2d& r, Eigen::Matrix<double, 2, 4>& J) const;
  // The same from explicit end points (used by the Ceres cost functions), the Jacobian by dual
  // numbers (ceres::Jet) through the templated residual.
  void map_residual_at(std::size_t k, const double* p0, const double* p1, double* r,
                       double* jacobian0 = nullptr, double* jacobian1 = nullptr) const;
  // The same residual with the Jacobian in closed form (flow_partials.hpp), for a stick or a flight
  // in an exact domain. Not the solvers' route yet: its Jacobians differ from the dual numbers' in
  // their last bits (≤ 1.4e-13 of a row), which moves rounding-sensitive codimension-two points of
  // the region maps (docs/numerics.md, issue 24's corrector).
  void closed_form_map_jacobian(std::size_t k, const double* p0, const double* p1, double* r, double* jacobian0,
                                double* jacobian1) const;

  void residual(const Eigen::VectorXd& u, Eigen::VectorXd& r) const;
  // Residual and dense Jacobian.
  void jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::MatrixXd& J) const;
  // The same Jacobian, sparse (block bidiagonal with the periodic corner), for long words.
  void sparse_jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::SparseMatrix<double>& J) const;
  // Both at once (one integration of each numeric flight instead of two).
  void jacobian(const Eigen::VectorXd& u, Eigen::VectorXd& r, Eigen::MatrixXd& J, Param which,
                Eigen::VectorXd& column) const;
  // ∂r/∂λ for the parameter `which`, at fixed phases and displacements.
  void parameter_column(const Eigen::VectorXd& u, Param which, Eigen::VectorXd& column) const;
  // max |r_i|: the scaled residual.
  double residual_norm(const Eigen::VectorXd& u) const;

  // Point k (k = n is point 0 shifted by 2πN), the duration of map k in time and in phase.
  Eigen::Vector2d point(const Eigen::VectorXd& u, std::size_t k) const;
  double duration(const Eigen::VectorXd& u, std::size_t k) const;
  double phase_length(const Eigen::VectorXd& u, std::size_t k) const;
  // The contact order m of flight k's start with y = V (1 or 2); 0 for a stick.
  int contact_order(std::size_t k) const;
  // The domain a stick k leaves to (1 or 2); 0 for a flight.
  int stick_exit(std::size_t k) const;

  // The domains' flows (exact or numeric) at the current parameters.
  const DomainFlows& flows() const { return flows_; }

  // The residual scales (see above).
  double displacement_scale() const { return xs_; }
  double force_scale() const { return fs_; }

 private:
  template <class T>
  void evaluate(std::size_t k, const T* p0, const T* p1, const ParamArray<T>& params, T* r) const;
  void add_block(std::size_t k, const Eigen::Matrix<double, 2, 4>& Jk, Eigen::MatrixXd& J) const;

  Structure s_;
  Parameters p_;
  ParamArray<double> values_{};
  DomainFlows flows_;
  bool autonomous_ = false;
  double xs_ = 1.0, fs_ = 1.0, rate_ = 1.0;
};

}  // namespace stickslip
