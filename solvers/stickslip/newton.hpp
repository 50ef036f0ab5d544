// Newton's method with a backtracking line search on ||r||_2, convergence on the scaled residual
// max |r_i| and on the step, an iteration limit, and a reason when it fails. Generic over the
// system: the orbit equations, or the bordered system of continuation.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <functional>
#include <string>

#include "stickslip/solver_summary.hpp"

namespace stickslip {

struct NewtonOptions {
  int max_iterations = 50;            // iteration limit
  double tolerance = 1e-12;           // on the scaled residual max |r_i|
  double step_tolerance = 1e-15;      // converged also when the step is this small relative to |z|
  double min_damping = 1.0 / 4096.0;  // the line search halves the step at most down to this
  double singular_rcond = 1e-15;      // reciprocal condition number below which J is singular
  int min_iterations = 1;             // steps taken even from a point already within tolerance

  bool is_valid(std::string* why) const;
};

// r = F(z); J = dF/dz when J is not null.
using ResidualFunction = std::function<void(const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd* J)>;
// The largest α in (0, 1] such that z + α dz stays where the residual is meaningful (durations
// positive, say); return 1 when there is no constraint, 0 when even a small step leaves.
using StepLimit = std::function<double(const Eigen::VectorXd& z, const Eigen::VectorXd& dz)>;

SolverSummary newton_solve(const ResidualFunction& F, Eigen::VectorXd& z, const NewtonOptions& options,
                           const StepLimit& limit = {});

// The same with a sparse Jacobian, factorized by Eigen's SparseLU (COLAMD ordering): for long
// structures, whose Jacobian is block bidiagonal with a periodic corner, the work and memory grow
// linearly with the length instead of as its cube and square. The condition is estimated as for
// the dense LU (Hager and Higham's 1-norm estimate).
using SparseResidualFunction = std::function<void(const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::SparseMatrix<double>* J)>;
SolverSummary newton_solve_sparse(const SparseResidualFunction& F, Eigen::VectorXd& z, const NewtonOptions& options,
                                  const StepLimit& limit = {});

}  // namespace stickslip
