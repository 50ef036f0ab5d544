// The two pieces of pseudo-arclength continuation shared by branches (continuation.hpp) and
// event curves (event_curve.hpp), for an underdetermined system F(z) = 0 of m equations in m + 1
// unknowns with Jacobian J (m x (m+1)).
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "stickslip/newton.hpp"

namespace stickslip {

// F(z) and, when J is not null, its Jacobian; false when F cannot be evaluated at z.
using CurveFunction = std::function<bool(const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J)>;

// The unit null vector of J, oriented along `previous`: the solution of [J; previous^T] t = e.
bool unit_tangent(const Eigen::MatrixXd& J, const Eigen::VectorXd& previous, Eigen::VectorXd& t);

// Newton on the bordered system [F(z); t·(z - pred)] = 0 from z, the corrector of a step.
SolverSummary correct_on_hyperplane(const CurveFunction& F, Eigen::VectorXd& z, const Eigen::VectorXd& pred,
                                    const Eigen::VectorXd& t, const NewtonOptions& options);

// The bordered residual itself, for correctors other than Newton (Ceres).
ResidualFunction bordered(const CurveFunction& F, const Eigen::VectorXd& pred, const Eigen::VectorXd& t);

}  // namespace stickslip
