#include "stickslip/arclength.hpp"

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

}  // namespace stickslip
