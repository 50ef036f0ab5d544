// The one pseudo-arclength engine behind both kinds of continuation: branches in one parameter
// (continuation.hpp) and event curves in two (event_curve.hpp). A WeightedCurve is an
// underdetermined system F(ζ) = 0 of m equations in m + 1 scaled unknowns ζ = z / w (each caller
// chooses its weights w); the ArclengthTracker predicts along the unit tangent, corrects on the
// hyperplane t·(ζ - ζ_pred) = 0 (the bordered system, by Newton or Ceres), and the StepControl
// adapts the step to the corrector's effort and the angle between consecutive tangents.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>

#include "stickslip/ceres_solver.hpp"
#include "stickslip/newton.hpp"
#include "stickslip/observer.hpp"
#include "stickslip/solve.hpp"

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

// A curve in scaled coordinates: m equations, m + 1 unknowns. evaluate() is a function of ζ
// alone (the tracker reuses the Jacobian of a point it has just evaluated).
class WeightedCurve {
 public:
  virtual ~WeightedCurve() = default;
  virtual Eigen::Index size() const = 0;  // m + 1
  // F(ζ) and, when J is not null, dF/dζ; false when F cannot be evaluated at ζ.
  virtual bool evaluate(const Eigen::VectorXd& zeta, Eigen::VectorXd& F, Eigen::MatrixXd* J) = 0;
};

// The step size rule, one for every continuation: grow by 1.6 when the corrector took fewer than
// `target_iterations` and the tangent turned by less than a quarter of `max_angle`; shrink by 0.6
// (not below `min`) when it took more than target + slack or turned by more than half of it;
// halve after a rejected step (ending the run below `min`).
struct StepControl {
  double initial = 0.02;
  double min = 1e-9;
  double max = 0.5;
  double max_angle = 0.2;  // radians between consecutive tangents; more rejects the step
  std::optional<double> first_max_angle{};  // the limit for the first step, when it differs
  int target_iterations = 3;
  int slack = 1;

  double next(double h, int iterations, double angle) const;
};

// How the corrector solves the bordered system.
struct CorrectorOptions {
  SolverKind kind = SolverKind::newton;  // Ceres solves the same bordered system
  CeresOptions ceres;
  int max_iterations = 8;
};

// One predictor-corrector step from (ζ, t) of length h.
struct ArcStep {
  Eigen::VectorXd zeta, tangent;
  double h = 0.0;
  int iterations = 0;
  double angle = INFINITY;  // between the old and the new tangent
  bool converged = false;   // corrected, with a tangent there
};

class ArclengthTracker {
 public:
  ArclengthTracker(WeightedCurve& curve, const CorrectorOptions& corrector) : curve_(curve), corrector_(corrector) {}

  Eigen::Index size() const { return curve_.size(); }
  WeightedCurve& curve() { return curve_; }

  // The unit tangent at ζ, oriented along `previous`.
  bool tangent(const Eigen::VectorXd& zeta, const Eigen::VectorXd& previous, Eigen::VectorXd& t);
  // Corrects ζ onto the curve on the hyperplane t·(ζ - pred) = 0, to the scaled residual `tol`.
  bool correct(Eigen::VectorXd& zeta, const Eigen::VectorXd& pred, const Eigen::VectorXd& t, double tol,
               int* iterations = nullptr);
  // The curve point at arclength s along the predictor from (ζa, ta), corrected to `tol`.
  bool point_at(const Eigen::VectorXd& za, const Eigen::VectorXd& ta, double s, double tol, Eigen::VectorXd& z);
  // Predictor, corrector (to `tol`) and the new tangent.
  ArcStep step(const Eigen::VectorXd& zeta, const Eigen::VectorXd& t, double h, double tol);

  int corrector_iterations = 0;
  int point_solves = 0;  // points computed by point_at (locating events)

 private:
  bool evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J);
  CurveFunction function();
  WeightedCurve& curve_;
  CorrectorOptions corrector_;
  // The last point evaluated with its Jacobian (the corrector's last iterate), for tangent().
  bool has_last_ = false;
  Eigen::VectorXd last_z_;
  Eigen::MatrixXd last_J_;
};

// Why a walk along a curve ended.
enum class WalkEnd {
  stopped,         // the caller's on_step ended it (an event, the window, an observer)
  min_step,        // steps kept being rejected (the curve turns too sharply) below the minimum
  corrector,       // ... because the corrector failed
  step_limit,      // the number of steps allowed was reached
};

struct WalkCounts {
  int accepted = 0;
  int rejected = 0;
};

// The continuation loop: steps from (ζ, t) until on_step says stop or the steps run out.
// `admit` may reject a converged step (its angle is checked before); on_step receives each
// accepted one and returns Control::stop to end the walk there.
WalkEnd walk(ArclengthTracker& tracker, const StepControl& control, Eigen::VectorXd zeta, Eigen::VectorXd t,
             int max_steps, double tol, const std::function<bool(ArcStep&)>& admit,
             const std::function<Control(const ArcStep&)>& on_step, WalkCounts* counts = nullptr);

// Bisection in arclength along the predictor from (ζa, ta): `left` at s = 0 side, `right` at
// s = h. Each trial point is corrected to `tol`; `on_left_side` tells its side (nullopt: no
// answer, which ends the bisection). It ends when spread(zl, zr) <= target or the bracket in
// arclength is at most min_ds.
struct ArcBracket {
  double sl = 0.0, sr = 0.0;
  Eigen::VectorXd zl, zr;
};
ArcBracket bisect(ArclengthTracker& tracker, const Eigen::VectorXd& za, const Eigen::VectorXd& ta, ArcBracket b, double tol,
                  const std::function<std::optional<bool>(const Eigen::VectorXd&)>& on_left_side,
                  const std::function<double(const Eigen::VectorXd&, const Eigen::VectorXd&)>& spread, double target,
                  double min_ds);

}  // namespace stickslip
