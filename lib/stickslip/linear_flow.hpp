// The exact flow of one joint domain of a LinearSystem (linear_system.hpp). The DOFs of the
// stuck contacts are held (x_k' = V_k, x_k'' = 0); the free DOFs obey the reduced system
//   M_FF x_F'' = A_F cos Ωt − C_F x' − K_F x − f_F,   f = ±b of the slipping contacts on them,
// whose coupling to the held DOFs (x_k = x_k0 + V_k t) makes a ramp in the forcing. All of it is
// one autonomous linear system in the augmented state u = (x, v, 1, cos Ωt, sin Ωt) of size
// 2n + 3, u' = S u, so that u(t) = e^{S t} u(0) is the closed form, forcing included.
//
// Why the augmented matrix exponential (Eigen's MatrixFunctions, Padé with scaling and squaring)
// and not modes plus a particular solution: it needs no invertibility (a free rigid-body mode makes
// S_free singular, so S zc = −f0 has no solution; the ramp needs another), no resonance exception
// (S − iΩ singular), and no diagonalisability (two equal decoupled masses, critical damping). The
// cost is one (2n+3)² exponential per evaluation at an arbitrary time; the walk over a segment
// reuses one precomputed e^{S h}, a matrix-vector product a step (and the simulator evaluates
// within a step by the Taylor series, system_simulator.cpp).
//
// Every event quantity is a linear functional g = c·u: the relative velocity w_i = v_k − V_i,
// and the force F_i needed to hold a stuck contact, from row k of M x'' = …:
//   F_i = A_k cos Ωt − C_k x' − K_k x − Σ_{j free} M_kj x_j''
// (the held DOFs' accelerations are zero; for n = 1 it is A0 cos Ωt − 2 d_α V − c_α x, the paper's
// Eq. 38 force plus the static limit). Its derivatives are c S u and c S² u.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "stickslip/linear_system.hpp"

namespace stickslip {

// g = c·u with its first two time derivatives (c S, c S²).
struct LinearFunctional {
  Eigen::RowVectorXd c, c1, c2;
  double value(const Eigen::VectorXd& u) const { return c.dot(u); }
  double rate(const Eigen::VectorXd& u) const { return c1.dot(u); }
  double curvature(const Eigen::VectorXd& u) const { return c2.dot(u); }
  // The rounding of c·u: a few ulps of the sum of its terms' magnitudes.
  double noise(const Eigen::VectorXd& u) const { return kUlps * c.cwiseAbs().dot(u.cwiseAbs()); }
  double rate_noise(const Eigen::VectorXd& u) const { return kUlps * c1.cwiseAbs().dot(u.cwiseAbs()); }
  static constexpr double kUlps = 64.0 * std::numeric_limits<double>::epsilon();
};

// The exponential's workspace (linear_flow.cpp), kept by a flow so that no exponential allocates.
struct ExpWorkspace {
  Eigen::MatrixXd Bt, A, A2, A4, A6, A8, U, V, T;
};

class LinearDomainFlow {
 public:
  LinearDomainFlow(const LinearSystem& system, JointDomain domain);

  const JointDomain& domain() const { return domain_; }
  int dofs() const { return n_; }
  int size() const { return 2 * n_ + 3; }
  const Eigen::MatrixXd& generator() const { return S_; }
  // The walk's step: an eighth of the fastest time scale 1/max(Ω, |λ(S_free)|). Made with e^{S h}
  // when first asked (an eigen-decomposition and an exponential that the orbit equations, which
  // build flows at every parameter value, never need).
  double step_length() const {
    if (h_ == 0.0) make_step();
    return h_;
  }

  // u = (x, v, 1, cos φ, sin φ); the held DOFs' velocities are set to their belts' speeds.
  void augment(const Eigen::VectorXd& x, const Eigen::VectorXd& v, double phase, Eigen::VectorXd& u) const;
  // u = e^{S t} u0 (u must not alias u0).
  void advance(const Eigen::VectorXd& u0, double t, Eigen::VectorXd& u) const;
  // e^{S t} = D e^{B t} D⁻¹, B = D⁻¹ S D balanced (balancing below).
  Eigen::MatrixXd exponential(double t) const;
  void exponential(double t, Eigen::MatrixXd& E) const;  // into E, no allocation once E has its size
  // A flight with its Jacobian: u = e^{S t} u0, E = e^{S t} = ∂u/∂u0, du = S u = ∂u/∂t.
  void flight(const Eigen::VectorXd& u0, double t, Eigen::VectorXd& u, Eigen::MatrixXd& E, Eigen::VectorXd& du) const;
  // u = e^{S h} u0, h = step_length().
  void step(const Eigen::VectorXd& u0, Eigen::VectorXd& u) const {
    if (h_ == 0.0) make_step();
    u.noalias() = step_map_ * u0;
  }
  auto x(const Eigen::VectorXd& u) const { return u.head(n_); }
  auto v(const Eigen::VectorXd& u) const { return u.segment(n_, n_); }

  // w_i = v_{k_i} − V_i, for every contact.
  const LinearFunctional& relative_velocity(int contact) const { return w_[contact]; }
  // The force that holds stuck contact i, with the first contact's row taken in domain
  // `toward` ∈ {1, 2} (its matrices may differ by domain): the stick ends towards 1 where it
  // reaches +s_i, towards 2 where it reaches −s_i. Only for contacts stuck in this domain.
  const LinearFunctional& stick_force(int contact, int toward) const { return force_[contact][toward - 1]; }

 private:
  LinearFunctional functional(Eigen::RowVectorXd c) const;

  JointDomain domain_;
  int n_ = 0;
  void make_step() const;

  Eigen::MatrixXd S_;
  Eigen::MatrixXd S2_;
  double omega_ = 0.0;
  mutable Eigen::MatrixXd step_map_;  // with h_, made by make_step (h_ = 0: not yet)
  mutable double h_ = 0.0;
  std::vector<LinearFunctional> w_;
  std::vector<std::array<LinearFunctional, 2>> force_;
  std::vector<std::pair<int, double>> held_;  // (index of v_k in u, V) of the stuck contacts
  Eigen::VectorXd balance_;  // D: S = D B D⁻¹ with B_ balanced
  Eigen::VectorXd balance_inverse_;
  Eigen::MatrixXd B_;
  mutable Eigen::MatrixXd work_;
  mutable ExpWorkspace exp_;  // a flow is used by one thread at a time (as work_)
};

// Parlett–Reinsch balancing by powers of 2 (so exact): d with D⁻¹ A D (D = diag d) of rows and
// columns of comparable norms. Why: the Padé error of scaling and squaring is relative to the
// matrix's norm, so where a stiff coupling makes entries span orders of magnitude (v rows ω²
// larger than x rows) the small entries of e^A lose digits (2e-9 relative for a coupling 1e4 times
// the other springs); balanced, every entry keeps its own precision (1e-13).
Eigen::VectorXd balancing(const Eigen::MatrixXd& A);

}  // namespace stickslip
