// The orbit equations as a Ceres problem: one residual block per map (two residuals, the exact
// 2x4 Jacobian from the same automatic differentiation as Newton's), on the parameter blocks of
// its two switching points; the trust-region options exposed.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "stickslip/equation_system.hpp"
#include "stickslip/newton.hpp"
#include "stickslip/solver_summary.hpp"

namespace stickslip {

struct CeresOptions {
  enum class TrustRegion { levenberg_marquardt, dogleg };
  TrustRegion trust_region = TrustRegion::levenberg_marquardt;
  int max_iterations = 100;
  double function_tolerance = 1e-20;   // Ceres's relative cost decrease to stop at
  double gradient_tolerance = 1e-30;
  double parameter_tolerance = 1e-17;
  double initial_trust_region_radius = 1e4;

  bool is_valid(std::string* why) const;
};

// Any square system F(z) = 0 with its dense Jacobian (continuation's bordered system) as one
// Ceres cost function; converged when max |r_i| ≤ tolerance.
SolverSummary ceres_least_squares(const ResidualFunction& F, Eigen::VectorXd& z, const CeresOptions& options,
                                  double tolerance, int max_iterations);

// Solves sys(u) = 0 from u; converged when max |r_i| ≤ tolerance.
SolverSummary ceres_solve(const EquationSystem& sys, Eigen::VectorXd& u, const CeresOptions& options, double tolerance);

}  // namespace stickslip
