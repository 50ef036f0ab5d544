#include "stickslip/newton.hpp"

#include <Eigen/SparseLU>
#include <cmath>
#include <sstream>

namespace stickslip {

std::string solver_stop_name(SolverStop s) {
  switch (s) {
    case SolverStop::converged: return "converged";
    case SolverStop::singular_jacobian: return "singular Jacobian";
    case SolverStop::no_descent: return "no descent";
    case SolverStop::iteration_limit: return "iteration limit";
    case SolverStop::not_finite: return "residual not finite";
    case SolverStop::left_admissible_set: return "left the admissible set";
  }
  return "?";
}

std::string SolverSummary::brief_report() const {
  std::ostringstream os;
  os.precision(2);
  os << std::scientific;
  os << solver_stop_name(stop) << " after " << iterations << " iteration" << (iterations == 1 ? "" : "s")
     << ", residual " << residual << " (from " << initial_residual << ")";
  if (!message.empty()) os << ": " << message;
  return os.str();
}

bool NewtonOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1 || max_iterations > 10000) return fail("max iterations must be in [1, 10000]");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance must be in (0, 1)");
  if (!(step_tolerance >= 0.0 && step_tolerance < 1.0)) return fail("step tolerance must be in [0, 1)");
  if (!(min_damping > 0.0 && min_damping <= 1.0)) return fail("min damping must be in (0, 1]");
  return true;
}

namespace {

// The linear algebra of a Newton step, dense: the Jacobian's LU and its condition estimate.
struct DenseAlgebra {
  using Matrix = Eigen::MatrixXd;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  static bool finite(const Matrix& J) { return J.allFinite(); }
  // The reciprocal condition number of J (NaN when it cannot be factorized).
  double factor(const Matrix& J) {
    lu.compute(J);
    return lu.rcond();
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return lu.solve(r); }
};

using SparseLU = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;

// The SparseLU as Eigen's condition estimator reads a decomposition (its adjoint() is not const).
struct SparseLUView {
  using MatrixType = Eigen::MatrixXd;
  using Scalar = double;
  using RealScalar = double;
  SparseLU* lu;
  struct Adjoint {
    SparseLU* lu;
    Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return lu->transpose().solve(b); }
  };
  Eigen::Index rows() const { return lu->rows(); }
  Eigen::Index cols() const { return lu->cols(); }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return lu->solve(b); }
  Adjoint adjoint() const { return Adjoint{lu}; }
};

// The same, sparse.
struct SparseAlgebra {
  using Matrix = Eigen::SparseMatrix<double>;
  SparseLU lu;
  static bool finite(const Matrix& J) {
    for (Eigen::Index k = 0; k < J.nonZeros(); ++k)
      if (!std::isfinite(J.valuePtr()[k])) return false;
    return true;
  }
  double factor(const Matrix& J) {
    lu.compute(J);
    if (lu.info() != Eigen::Success) return NAN;  // a zero pivot
    const Eigen::RowVectorXd columns = Eigen::RowVectorXd::Ones(J.rows()) * J.cwiseAbs();
    // Eigen's own estimator of ||J^-1||_1 (the one PartialPivLU::rcond uses), from the factors.
    return Eigen::internal::rcond_estimate_helper(columns.maxCoeff(), SparseLUView{&lu});
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) { return lu.solve(r); }
};

template <class Algebra, class Function>
SolverSummary newton(const Function& F, Eigen::VectorXd& z, const NewtonOptions& o, const StepLimit& limit) {
  SolverSummary s;
  Eigen::VectorXd r, r_trial, z_trial;
  typename Algebra::Matrix J, J_trial;
  Algebra algebra;
  F(z, r, &J);
  s.initial_residual = s.residual = r.template lpNorm<Eigen::Infinity>();
  if (!std::isfinite(s.residual)) {
    s.stop = SolverStop::not_finite;
    return s;
  }
  for (s.iterations = 0; s.iterations < o.max_iterations; ++s.iterations) {
    const bool polishing = s.residual <= o.tolerance;  // within tolerance: only the minimum steps
    if (polishing && s.iterations >= o.min_iterations) {
      s.stop = SolverStop::converged;
      return s;
    }
    if (!Algebra::finite(J)) {
      s.stop = SolverStop::not_finite;
      s.message = "the Jacobian is not finite";
      return s;
    }
    const double rcond = algebra.factor(J);
    if (!(rcond > o.singular_rcond)) {
      s.stop = polishing ? SolverStop::converged : SolverStop::singular_jacobian;
      if (polishing) return s;
      std::ostringstream os;
      if (std::isfinite(rcond)) os << "the Jacobian is singular (reciprocal condition number " << rcond << ")";
      else os << "the Jacobian is singular (a zero pivot)";
      s.message = os.str();
      return s;
    }
    const Eigen::VectorXd dz = -algebra.solve(r);
    double alpha = limit ? std::min(1.0, limit(z, dz)) : 1.0;
    if (!(alpha > 0.0)) {
      s.stop = SolverStop::left_admissible_set;
      s.message = "the Newton step would make a duration non-positive";
      return s;
    }
    const double merit = r.norm();
    bool accepted = false, with_jacobian = true;
    while (alpha >= o.min_damping) {
      z_trial = z + alpha * dz;
      // The first trial is nearly always taken: its Jacobian comes with it (one evaluation of the
      // new point instead of two); a damped trial's is formed once it is taken.
      F(z_trial, r_trial, with_jacobian ? &J_trial : nullptr);
      const double trial = r_trial.norm();
      if (std::isfinite(trial) && (trial < (1.0 - 1e-4 * alpha) * merit || r_trial.template lpNorm<Eigen::Infinity>() <= o.tolerance)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
      with_jacobian = false;
    }
    if (!accepted && polishing) {
      s.stop = SolverStop::converged;  // already within tolerance; the polish step did not help
      return s;
    }
    if (!accepted) {
      s.stop = SolverStop::no_descent;
      s.message = "the line search found no decrease along the Newton step";
      return s;
    }
    z = z_trial;
    if (with_jacobian) {
      r.swap(r_trial);
      J.swap(J_trial);  // O(1) for the dense and the sparse matrix alike
    } else {
      F(z, r, &J);
    }
    s.residual = r.template lpNorm<Eigen::Infinity>();
    const double step = (alpha * dz).template lpNorm<Eigen::Infinity>();
    if (step <= o.step_tolerance * (1.0 + z.template lpNorm<Eigen::Infinity>()) && s.residual <= 1e3 * o.tolerance) {
      s.stop = s.residual <= o.tolerance ? SolverStop::converged : SolverStop::no_descent;
      if (!s.converged()) s.message = "the step vanished above the tolerance (the residual's own rounding floor)";
      ++s.iterations;
      return s;
    }
  }
  s.stop = s.residual <= o.tolerance ? SolverStop::converged : SolverStop::iteration_limit;
  return s;
}

}  // namespace

SolverSummary newton_solve(const ResidualFunction& F, Eigen::VectorXd& z, const NewtonOptions& o, const StepLimit& limit) {
  return newton<DenseAlgebra>(F, z, o, limit);
}

SolverSummary newton_solve_sparse(const SparseResidualFunction& F, Eigen::VectorXd& z, const NewtonOptions& o,
                                  const StepLimit& limit) {
  return newton<SparseAlgebra>(F, z, o, limit);
}

}  // namespace stickslip
