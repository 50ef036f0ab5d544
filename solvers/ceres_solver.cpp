#include "stickslip/ceres_solver.hpp"

#include <ceres/ceres.h>

#include <numbers>

namespace stickslip {

namespace {

// Why Ceres stopped, in our terms: the residual decides convergence, Ceres's termination the rest.
void finish(const ceres::Solver::Summary& summary, double tolerance, SolverSummary& out) {
  out.message = summary.message;
  if (!std::isfinite(out.residual)) out.stop = SolverStop::not_finite;
  else if (out.residual <= tolerance) out.stop = SolverStop::converged;
  else if (summary.termination_type == ceres::NO_CONVERGENCE) out.stop = SolverStop::iteration_limit;
  else out.stop = SolverStop::no_descent;
}

// Map k's two residuals on point k and point k+1 (point n is point 0 advanced by 2πN).
class MapCost : public ceres::CostFunction {
 public:
  MapCost(const EquationSystem& sys, std::size_t k) : sys_(sys), k_(k) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(2);
    if (sys.maps() > 1) mutable_parameter_block_sizes()->push_back(2);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const bool single = sys_.maps() == 1;
    const bool wraps = k_ + 1 == sys_.maps();
    const double shift = wraps ? 2.0 * std::numbers::pi * sys_.structure().periods() : 0.0;
    const double* p0 = params[0];
    const double* q = single ? params[0] : params[1];
    const double p1[2] = {q[0], q[1] + shift};
    double J0[4], J1[4];
    const bool want = jacobians && (jacobians[0] || (!single && jacobians[1]));
    sys_.map_residual_at(k_, p0, p1, residuals, want ? J0 : nullptr, want ? J1 : nullptr);
    if (!want) return true;
    if (single) {
      for (int i = 0; i < 4; ++i) jacobians[0][i] = J0[i] + J1[i];
      return true;
    }
    if (jacobians[0]) std::copy(J0, J0 + 4, jacobians[0]);
    if (jacobians[1]) std::copy(J1, J1 + 4, jacobians[1]);
    return true;
  }

 private:
  const EquationSystem& sys_;
  std::size_t k_;
};

// A whole square system with a dense Jacobian, one parameter block.
class DenseCost : public ceres::CostFunction {
 public:
  DenseCost(const ResidualFunction& F, int n) : F_(F), n_(n) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::VectorXd> z(params[0], n_);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    const bool want = jacobians && jacobians[0];
    F_(z, r, want ? &J : nullptr);
    if (!r.allFinite() || (want && !J.allFinite())) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, n_) = r;
    if (want) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[0], n_, n_) = J;
    return true;
  }

 private:
  const ResidualFunction& F_;
  int n_;
};

ceres::Solver::Options solver_options(const CeresOptions& o, int max_iterations, bool sparse) {
  ceres::Solver::Options so;
  so.trust_region_strategy_type =
      o.trust_region == CeresOptions::TrustRegion::dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.initial_trust_region_radius = o.initial_trust_region_radius;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  return so;
}

}  // namespace

SolverSummary ceres_least_squares(const ResidualFunction& F, Eigen::VectorXd& z, const CeresOptions& o,
                                  double tolerance, int max_iterations) {
  SolverSummary out;
  Eigen::VectorXd r;
  F(z, r, nullptr);
  out.initial_residual = r.lpNorm<Eigen::Infinity>();
  ceres::Problem problem;
  problem.AddResidualBlock(new DenseCost(F, static_cast<int>(z.size())), nullptr, z.data());
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(o, max_iterations, false), &problem, &summary);
  F(z, r, nullptr);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.residual = r.lpNorm<Eigen::Infinity>();
  finish(summary, tolerance, out);
  return out;
}

bool CeresOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1 || max_iterations > 100000) return fail("Ceres max iterations must be in [1, 100000]");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0))
    return fail("Ceres tolerances must be non-negative");
  if (!(initial_trust_region_radius > 0.0)) return fail("the initial trust region radius must be positive");
  return true;
}

SolverSummary ceres_solve(const EquationSystem& sys, Eigen::VectorXd& u, const CeresOptions& o, double tolerance) {
  if (sys.autonomous()) {
    // The period Θ couples the last map to every other: one dense residual block.
    const ResidualFunction F = [&](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
      if (J) sys.jacobian(z, r, *J);
      else sys.residual(z, r);
    };
    return ceres_least_squares(F, u, o, tolerance, o.max_iterations);
  }
  SolverSummary out;
  out.initial_residual = sys.residual_norm(u);
  const std::size_t n = sys.maps();
  ceres::Problem problem;
  for (std::size_t k = 0; k < n; ++k) {
    auto* cost = new MapCost(sys, k);
    if (n == 1) problem.AddResidualBlock(cost, nullptr, u.data());
    else problem.AddResidualBlock(cost, nullptr, u.data() + 2 * k, u.data() + 2 * ((k + 1) % n));
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(o, o.max_iterations, n > 64), &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.residual = sys.residual_norm(u);
  finish(summary, tolerance, out);
  return out;
}

}  // namespace stickslip
