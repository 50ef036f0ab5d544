// The equations of an orbit that never reaches y = V (docs/models.md: the structure `NM`). It stays in
// one domain α, so it is a periodic orbit of that domain's flow Φ (exact or numeric, domain_flow.hpp):
//   forced (A0 ≠ 0): on the stroboscopic section φ = 0, unknowns z = (x0, y0), period 2πN/Ω,
//                    r = Φ(x0, y0; 2πN/Ω) - (x0, y0);
//   unforced:        on the section y = 0 at the orbit's largest displacement (x0 above steady
//                    sliding's x*, where the velocity turns negative), unknowns z = (x0, T),
//                    r = Φ(x0, 0; T) - (x0, 0).
// Its monodromy matrix ∂Φ/∂(x0, y0) over one period gives the stability (an unforced orbit's
// trivial multiplier 1 apart), and the closest approach to y = V along it is the grazing event's
// function.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "stickslip/domain_flow.hpp"
#include "stickslip/parameters.hpp"

namespace stickslip {

// The closest approach of an NM orbit to y = V: G = σ_α (y - V) at its minimum over one period.
struct ClosestApproach {
  double g = 0.0;
  double t = 0.0;  // when, from the section
  double x = 0.0, y = 0.0;
};

class NoContactSystem {
 public:
  // The orbit lives in domain α (1: y > V, 2: y < V) and closes after N excitation periods.
  NoContactSystem(const Parameters& p, int domain, int periods = 1);
  void set_parameters(const Parameters& p);
  const Parameters& parameters() const { return p_; }
  bool autonomous() const { return p_.A0 == 0.0; }
  int domain() const { return alpha_; }
  int periods() const { return periods_; }

  double period(const Eigen::Vector2d& z) const;  // in time
  // The start state (x0, y0) on the section.
  Eigen::Vector2d start(const Eigen::Vector2d& z) const;
  void residual(const Eigen::Vector2d& z, Eigen::Vector2d& r) const;
  // Residual, its Jacobian in z and, with `which`, the column ∂r/∂(which).
  void jacobian(const Eigen::Vector2d& z, Eigen::Vector2d& r, Eigen::Matrix2d& J) const;
  void jacobian(const Eigen::Vector2d& z, Eigen::Vector2d& r, Eigen::Matrix2d& J, Param which, Eigen::Vector2d& column) const;
  // ∂Φ/∂(x0, y0) over one period.
  Eigen::Matrix2d monodromy(const Eigen::Vector2d& z) const;
  // The state at time t from the section (t in [0, period]).
  Eigen::Vector2d state_at(const Eigen::Vector2d& z, double t) const;
  // The states at `count` evenly spaced times over one period, from t = 0 (one integration of a
  // numeric flow, on its dense output).
  std::vector<Eigen::Vector2d> samples(const Eigen::Vector2d& z, int count) const;
  // Over one period, sampled at `samples` points and refined by Brent's method near the smallest.
  ClosestApproach closest_approach(const Eigen::Vector2d& z, int count = 64) const;

 private:
  template <class T>
  void evaluate(const T z[2], const ParamArray<T>& P, T r[2]) const;

  Parameters p_;
  int alpha_ = 2, periods_ = 1;
  DomainFlows flows_;
};

}  // namespace stickslip
