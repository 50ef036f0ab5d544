#include "stickslip/linear_flow.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace stickslip {

LinearDomainFlow::LinearDomainFlow(const LinearSystem& sys, JointDomain domain) : domain_(std::move(domain)), n_(sys.dofs()) {
  const int n = n_, N = size(), one = 2 * n, cs = 2 * n + 1, sn = 2 * n + 2;
  const int m = LinearSystem::matrix_index(domain_);
  const Eigen::MatrixXd& C = sys.damping[m];
  const Eigen::MatrixXd& K = sys.stiffness[m];
  std::vector<int> held(n, 0);
  Eigen::VectorXd friction = Eigen::VectorXd::Zero(n);
  for (std::size_t i = 0; i < sys.contacts.size(); ++i) {
    const Contact& c = sys.contacts[i];
    if (domain_[i] == 0) {
      held[c.dof] = 1;
      held_.emplace_back(n + c.dof, c.V);
    }
    else friction[c.dof] = domain_[i] == 1 ? c.b : -c.b;
  }
  std::vector<int> free;
  for (int j = 0; j < n; ++j)
    if (!held[j]) free.push_back(j);
  const int f = static_cast<int>(free.size());

  // Rows of the free accelerations: M_FF a_F = R u, R = [−K_F, −C_F, −f_F, A_F, 0].
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(f, N);
  Eigen::MatrixXd MFF(f, f);
  for (int a = 0; a < f; ++a) {
    const int r = free[a];
    R.block(a, 0, 1, n) = -K.row(r);
    R.block(a, n, 1, n) = -C.row(r);
    R(a, one) = -friction[r];
    R(a, cs) = sys.forcing[r];
    for (int b = 0; b < f; ++b) MFF(a, b) = sys.mass(r, free[b]);
  }
  const Eigen::MatrixXd accel = f > 0 ? Eigen::MatrixXd(MFF.llt().solve(R)) : Eigen::MatrixXd(0, N);

  S_ = Eigen::MatrixXd::Zero(N, N);
  S_.block(0, n, n, n).setIdentity();
  for (int a = 0; a < f; ++a) S_.row(n + free[a]) = accel.row(a);
  S_(cs, sn) = -sys.omega;
  S_(sn, cs) = sys.omega;
  S2_ = S_ * S_;

  // The fastest time scale: the free part's eigenvalues and the forcing's frequency.
  double rate = sys.omega;
  if (n > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(S_.topLeftCorner(2 * n, 2 * n), false);
    for (int j = 0; j < 2 * n; ++j) rate = std::max(rate, std::abs(es.eigenvalues()[j]));
  }
  h_ = 0.125 / rate;
  balance_ = balancing(S_);
  B_ = balance_.cwiseInverse().asDiagonal() * S_ * balance_.asDiagonal();
  step_map_ = exponential(h_);

  for (std::size_t i = 0; i < sys.contacts.size(); ++i) {
    const Contact& c = sys.contacts[i];
    Eigen::RowVectorXd wc = Eigen::RowVectorXd::Zero(N);
    wc(n + c.dof) = 1.0;
    wc(one) = -c.V;
    w_.push_back(functional(wc));
    std::array<LinearFunctional, 2> F;
    for (int t = 0; t < 2; ++t) {
      const int mt = i == 0 ? t : m;  // only the first contact's row may differ by domain
      const int k = c.dof;
      Eigen::RowVectorXd fc = Eigen::RowVectorXd::Zero(N);
      fc.head(n) = -sys.stiffness[mt].row(k);
      fc.segment(n, n) = -sys.damping[mt].row(k);
      fc(cs) = sys.forcing[k];
      for (int a = 0; a < f; ++a) fc -= sys.mass(k, free[a]) * accel.row(a);
      F[t] = functional(fc);
    }
    force_.push_back(F);
  }
  work_.resize(N, N);
}

LinearFunctional LinearDomainFlow::functional(Eigen::RowVectorXd c) const {
  LinearFunctional g;
  g.c1 = c * S_;
  g.c2 = c * S2_;
  g.c = std::move(c);
  return g;
}

void LinearDomainFlow::augment(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double phase, Eigen::VectorXd& u) const {
  u.resize(size());
  u.head(n_) = x;
  u.segment(n_, n_) = v;
  u(2 * n_) = 1.0;
  u(2 * n_ + 1) = std::cos(phase);
  u(2 * n_ + 2) = std::sin(phase);
  // A held DOF moves with its belt exactly: v_k = V_k (read off the velocity functional's constant).
  for (const auto& [k, V] : held_) u(k) = V;
}

void LinearDomainFlow::advance(const Eigen::VectorXd& u0, double t, Eigen::VectorXd& u) const {
  work_ = (B_ * t).exp();
  u.noalias() = balance_.asDiagonal() * (work_ * (balance_.cwiseInverse().asDiagonal() * u0));
}

Eigen::MatrixXd LinearDomainFlow::exponential(double t) const {
  return balance_.asDiagonal() * Eigen::MatrixXd((B_ * t).exp()) * balance_.cwiseInverse().asDiagonal();
}

Eigen::VectorXd balancing(const Eigen::MatrixXd& A) {
  const Eigen::Index N = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(N);
  Eigen::MatrixXd B = A;
  for (int sweep = 0; sweep < 64; ++sweep) {
    bool done = true;
    for (Eigen::Index i = 0; i < N; ++i) {
      const double diag = std::abs(B(i, i));
      double c = B.col(i).cwiseAbs().sum() - diag, r = B.row(i).cwiseAbs().sum() - diag;
      if (c == 0.0 || r == 0.0) continue;  // a row or column of its own: nothing to trade
      const double sum = c + r;
      double f = 1.0;
      while (c < 0.5 * r) c *= 4.0, f *= 2.0;  // c becomes c·f²: (c + r)/f is the new column plus row norm
      while (c >= 2.0 * r) c *= 0.25, f *= 0.5;
      if ((c + r) / f < 0.95 * sum) {
        done = false;
        d[i] *= f;
        B.col(i) *= f;
        B.row(i) /= f;
      }
    }
    if (done) break;
  }
  return d;
}


}  // namespace stickslip
