#include "stickslip/arclength.hpp"

#include <algorithm>
#include <cmath>

namespace stickslip {

bool unit_tangent(const Eigen::MatrixXd& J, const Eigen::VectorXd& previous, Eigen::VectorXd& t) {
  const Eigen::Index m = J.rows();
  Eigen::MatrixXd A(m + 1, m + 1);
  A.topRows(m) = J;
  A.row(m) = previous.transpose();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m + 1);
  e[m] = 1.0;
  t = A.partialPivLu().solve(e);
  if (!t.allFinite() || t.norm() == 0.0) return false;
  t.normalize();
  if (t.dot(previous) < 0.0) t = -t;
  return true;
}

ResidualFunction bordered(const CurveFunction& F, const Eigen::VectorXd& pred, const Eigen::VectorXd& t) {
  return [&F, pred, t](const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    Eigen::VectorXd H;
    Eigen::MatrixXd JH;
    const Eigen::Index m = z.size() - 1;
    r.resize(m + 1);
    if (!F(z, H, J ? &JH : nullptr)) {
      r.setConstant(NAN);
      if (J) J->setConstant(m + 1, m + 1, NAN);
      return;
    }
    r.head(m) = H;
    r[m] = t.dot(z - pred);
    if (J) {
      J->resize(m + 1, m + 1);
      J->topRows(m) = JH;
      J->row(m) = t.transpose();
    }
  };
}

SolverSummary correct_on_hyperplane(const CurveFunction& F, Eigen::VectorXd& z, const Eigen::VectorXd& pred,
                                    const Eigen::VectorXd& t, const NewtonOptions& options) {
  return newton_solve(bordered(F, pred, t), z, options);
}

double StepControl::next(double h, int iterations, double angle) const {
  if (iterations <= target_iterations - 1 && angle < 0.25 * max_angle) return std::min(max, 1.6 * h);
  if (iterations > target_iterations + slack || angle > 0.5 * max_angle) return std::max(min, 0.6 * h);
  return h;
}

bool ArclengthTracker::evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J) {
  const bool ok = curve_.evaluate(z, F, J);
  if (J) {
    has_last_ = ok;
    if (ok) {
      last_z_ = z;
      last_J_ = *J;
    }
  }
  return ok;
}

CurveFunction ArclengthTracker::function() {
  return [this](const Eigen::VectorXd& z, Eigen::VectorXd& F, Eigen::MatrixXd* J) { return evaluate(z, F, J); };
}

// The corrector's last evaluation was at the corrected point itself: its Jacobian is reused (the
// curve is a function of ζ alone, so the same ζ gives the same matrix).
bool ArclengthTracker::tangent(const Eigen::VectorXd& zeta, const Eigen::VectorXd& previous, Eigen::VectorXd& t) {
  if (has_last_ && last_z_.size() == zeta.size() && (last_z_.array() == zeta.array()).all())
    return unit_tangent(last_J_, previous, t);
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  return evaluate(zeta, F, &J) && unit_tangent(J, previous, t);
}

bool ArclengthTracker::correct(Eigen::VectorXd& zeta, const Eigen::VectorXd& pred, const Eigen::VectorXd& t, double tol,
                               int* iterations) {
  const CurveFunction F = function();
  SolverSummary s;
  if (corrector_.kind == SolverKind::ceres) {
    // Levenberg-Marquardt needs more iterations than Newton to reach the same tolerance; a wide
    // initial trust region makes its first steps Gauss-Newton steps.
    CeresOptions co = corrector_.ceres;
    co.initial_trust_region_radius = std::max(co.initial_trust_region_radius, 1e8);
    s = ceres_least_squares(bordered(F, pred, t), zeta, co, tol, 6 * corrector_.max_iterations);
  } else {
    NewtonOptions no;
    no.tolerance = tol;
    no.max_iterations = corrector_.max_iterations;
    no.min_iterations = 0;
    s = correct_on_hyperplane(F, zeta, pred, t, no);
  }
  corrector_iterations += s.iterations;
  if (iterations) *iterations = s.iterations;
  return s.converged();
}

bool ArclengthTracker::point_at(const Eigen::VectorXd& za, const Eigen::VectorXd& ta, double s, double tol,
                                Eigen::VectorXd& z) {
  const Eigen::VectorXd pred = za + s * ta;
  z = pred;
  ++point_solves;
  return correct(z, pred, ta, tol);
}

ArcStep ArclengthTracker::step(const Eigen::VectorXd& zeta, const Eigen::VectorXd& t, double h, double tol) {
  ArcStep st;
  st.h = h;
  const Eigen::VectorXd pred = zeta + h * t;
  st.zeta = pred;
  st.converged = correct(st.zeta, pred, t, tol, &st.iterations) && tangent(st.zeta, t, st.tangent);
  if (st.converged) st.angle = std::acos(std::clamp(t.dot(st.tangent), -1.0, 1.0));
  return st;
}

WalkEnd walk(ArclengthTracker& tr, const StepControl& c, Eigen::VectorXd zeta, Eigen::VectorXd t, int max_steps, double tol,
             const std::function<bool(ArcStep&)>& admit, const std::function<Control(const ArcStep&)>& on_step,
             WalkCounts* counts) {
  WalkCounts local;
  WalkCounts& n = counts ? *counts : local;
  double h = c.initial;
  bool first = true;
  for (int i = 0; i < max_steps; ++i) {
    ArcStep st = tr.step(zeta, t, h, tol);
    const double max_angle = first && c.first_max_angle ? *c.first_max_angle : c.max_angle;
    if (!st.converged || st.angle > max_angle || (admit && !admit(st))) {
      ++n.rejected;
      h *= 0.5;
      if (h < c.min) return st.converged ? WalkEnd::min_step : WalkEnd::corrector;
      continue;
    }
    ++n.accepted;
    first = false;
    if (on_step(st) == Control::stop) return WalkEnd::stopped;
    zeta = st.zeta;
    t = st.tangent;
    h = c.next(h, st.iterations, st.angle);
  }
  return WalkEnd::step_limit;
}

ArcBracket bisect(ArclengthTracker& tr, const Eigen::VectorXd& za, const Eigen::VectorXd& ta, ArcBracket b, double tol,
                  const std::function<std::optional<bool>(const Eigen::VectorXd&)>& on_left_side,
                  const std::function<double(const Eigen::VectorXd&, const Eigen::VectorXd&)>& spread, double target,
                  double min_ds) {
  Eigen::VectorXd z;
  while (spread(b.zl, b.zr) > target && b.sr - b.sl > min_ds) {
    const double s = 0.5 * (b.sl + b.sr);
    if (!tr.point_at(za, ta, s, tol, z)) break;
    const std::optional<bool> left = on_left_side(z);
    if (!left) break;
    if (*left) {
      b.sl = s;
      b.zl = z;
    } else {
      b.sr = s;
      b.zr = z;
    }
  }
  return b;
}

}  // namespace stickslip
