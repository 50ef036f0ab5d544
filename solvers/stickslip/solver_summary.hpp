// What a nonlinear solve reports, in the manner of Ceres's Solver::Summary: whether it
// converged, why it stopped, how far it got.
#pragma once

#include <string>

namespace stickslip {

enum class SolverStop {
  converged,             // scaled residual within the tolerance
  singular_jacobian,     // the linear system could not be solved reliably
  no_descent,            // the line search (or trust region) found no decrease
  iteration_limit,
  not_finite,            // the residual became NaN or infinite
  left_admissible_set,   // a step would make a duration non-positive and could not be damped
};

std::string solver_stop_name(SolverStop s);

struct SolverSummary {
  SolverStop stop = SolverStop::iteration_limit;
  int iterations = 0;
  double initial_residual = 0.0;
  double residual = 0.0;  // final scaled residual, max |r_i|
  std::string message{};    // details (Ceres's own message for the Ceres solver)
  bool converged() const { return stop == SolverStop::converged; }
  // One line: "converged in 4 iterations, residual 3.1e-15 (from 2.0e-03)".
  std::string brief_report() const;
};

}  // namespace stickslip
