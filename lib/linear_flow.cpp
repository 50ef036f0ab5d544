#include "stickslip/linear_flow.hpp"

#include <algorithm>
#include <cmath>

namespace stickslip {

namespace {

// out = e^A by Eigen's algorithm (MatrixFunctions' matrix_exp for double: the Padé degree 3, 5,
// 7, 9 or 13 by ‖A‖₁, scaling by 2^-s and s squarings, the same coefficients), with
// coefficient-wise products, a small LU with partial pivoting and the workspace w kept: for the
// (2n + 3)² matrices here Eigen's blocked products and LU spend more on packing and allocation
// than on arithmetic (half of a 2-DOF branch's instructions).
void pade_exponential(const Eigen::MatrixXd& arg, ExpWorkspace& w, Eigen::MatrixXd& out) {
  static const double b3[] = {120.0, 60.0, 12.0, 1.0}, b5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0},
                      b7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0},
                      b9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0, 2162160.0, 110880.0, 3960.0, 90.0, 1.0},
                      b13[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0, 129060195264000.0,
                               10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0};
  const Eigen::Index N = arg.rows();
  const double l1 = arg.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0, m = 13;
  if (l1 < 1.495585217958292e-002) m = 3;
  else if (l1 < 2.539398330063230e-001) m = 5;
  else if (l1 < 9.504178996162932e-001) m = 7;
  else if (l1 < 2.097847961257068e+000) m = 9;
  else {
    std::frexp(l1 / 5.371920351148152, &squarings);
    squarings = std::max(squarings, 0);
  }
  w.A = arg;
  if (m == 13) w.A *= std::ldexp(1.0, -squarings);  // a power of 2: exact, as Eigen's ldexp of each entry
  w.A2.noalias() = w.A.lazyProduct(w.A);
  if (m >= 5) w.A4.noalias() = w.A2.lazyProduct(w.A2);
  if (m >= 7) w.A6.noalias() = w.A4.lazyProduct(w.A2);
  if (m == 13) {
    const double* b = b13;
    w.V = b[13] * w.A6 + b[11] * w.A4 + b[9] * w.A2;
    w.T.noalias() = w.A6.lazyProduct(w.V);
    w.T += b[7] * w.A6 + b[5] * w.A4 + b[3] * w.A2;
    w.T.diagonal().array() += b[1];
    w.U.noalias() = w.A.lazyProduct(w.T);
    w.T = b[12] * w.A6 + b[10] * w.A4 + b[8] * w.A2;
    w.V.noalias() = w.A6.lazyProduct(w.T);
    w.V += b[6] * w.A6 + b[4] * w.A4 + b[2] * w.A2;
    w.V.diagonal().array() += b[0];
  } else {
    if (m == 9) w.A8.noalias() = w.A6.lazyProduct(w.A2);
    const double* b = m == 3 ? b3 : m == 5 ? b5 : m == 7 ? b7 : b9;
    const Eigen::MatrixXd* P[] = {nullptr, &w.A2, &w.A4, &w.A6, &w.A8};  // A^{2k}
    const int K = (m - 1) / 2;
    w.T = b[2 * K + 1] * *P[K];
    w.V = b[2 * K] * *P[K];
    for (int k = K - 1; k >= 1; --k) w.T += b[2 * k + 1] * *P[k], w.V += b[2 * k] * *P[k];
    w.T.diagonal().array() += b[1];
    w.V.diagonal().array() += b[0];
    w.U.noalias() = w.A.lazyProduct(w.T);
  }
  // (V − U) out = V + U by Gaussian elimination with partial pivoting, in w.T.
  out = w.U + w.V;
  w.T = w.V - w.U;
  for (Eigen::Index k = 0; k < N; ++k) {
    Eigen::Index p = k;
    w.T.col(k).tail(N - k).cwiseAbs().maxCoeff(&p);
    p += k;
    if (p != k) w.T.row(k).swap(w.T.row(p)), out.row(k).swap(out.row(p));
    for (Eigen::Index i = k + 1; i < N; ++i) {
      const double f = w.T(i, k) / w.T(k, k);
      if (f == 0.0) continue;
      w.T.row(i).tail(N - k - 1) -= f * w.T.row(k).tail(N - k - 1);
      out.row(i) -= f * out.row(k);
    }
  }
  for (Eigen::Index k = N; k-- > 0;) {
    for (Eigen::Index j = k + 1; j < N; ++j) out.row(k) -= w.T(k, j) * out.row(j);
    out.row(k) /= w.T(k, k);
  }
  for (int i = 0; i < squarings; ++i) {
    w.T.noalias() = out.lazyProduct(out);
    out.swap(w.T);
  }
}

}  // namespace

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
  omega_ = sys.omega;
  balance_ = balancing(S_);
  balance_inverse_ = balance_.cwiseInverse();
  B_ = balance_inverse_.asDiagonal() * S_ * balance_.asDiagonal();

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

void LinearDomainFlow::make_step() const {
  // The fastest time scale: the free part's eigenvalues and the forcing's frequency.
  double rate = omega_;
  if (n_ > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(S_.topLeftCorner(2 * n_, 2 * n_), false);
    for (int j = 0; j < 2 * n_; ++j) rate = std::max(rate, std::abs(es.eigenvalues()[j]));
  }
  step_map_ = exponential(0.125 / rate);
  h_ = 0.125 / rate;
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
  exp_.Bt = B_ * t;
  pade_exponential(exp_.Bt, exp_, work_);
  u.noalias() = balance_.asDiagonal() * (work_ * (balance_inverse_.asDiagonal() * u0));
}

void LinearDomainFlow::exponential(double t, Eigen::MatrixXd& E) const {
  exp_.Bt = B_ * t;
  pade_exponential(exp_.Bt, exp_, E);
  E = balance_.asDiagonal() * E * balance_inverse_.asDiagonal();  // coefficient-wise: no alias
}

Eigen::MatrixXd LinearDomainFlow::exponential(double t) const {
  Eigen::MatrixXd E;
  exponential(t, E);
  return E;
}

void LinearDomainFlow::flight(const Eigen::VectorXd& u0, double t, Eigen::VectorXd& u, Eigen::MatrixXd& E, Eigen::VectorXd& du) const {
  exponential(t, E);
  u.noalias() = E * u0;
  du.noalias() = S_ * u;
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
