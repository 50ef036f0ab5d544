// A linear system of n degrees of freedom with frictional contacts (docs/several-masses.md):
//
//     M x'' + C_α x' + K_α x = A cos Ωt − Σ_i e_{k_i} F_i,     x ∈ Rⁿ
//
// Contact i holds DOF k_i against a belt at speed V_i; its relative velocity is w_i = x_{k_i}' − V_i.
// Each contact is in one of three domains: 1 (w_i > 0, F_i = +b_i), 2 (w_i < 0, F_i = −b_i) or
// 0 (stick, w_i = 0 held by the force needed, while that force stays within [−s_i, s_i]). The tuple
// of the contacts' domains is the joint domain. C_α and K_α may depend on the domain α of the first
// contact (the paper's d1 ≠ d2 is the case n = 1); only that contact's DOF row may differ, so that
// the other DOFs move by the same equations whichever way it slips or sticks.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "stickslip/model.hpp"

namespace stickslip {

struct Parameters;

struct Contact {
  int dof = 0;      // 0-based here (1-based in scenes)
  double V = 1.0;   // belt speed
  double b = 0.0;   // kinetic level: F = +b in domain 1, −b in domain 2
  double s = 0.0;   // static limit: a stick holds while the needed force is within [−s, s]
  SlipLaw friction = SlipLaw::coulomb;
};

// The contacts' domains, one letter (0, 1, 2) per contact in contact order.
using JointDomain = std::vector<int>;

struct LinearSystem {
  Eigen::MatrixXd mass;                          // M, symmetric positive definite
  std::array<Eigen::MatrixXd, 2> damping;        // C_1, C_2 (by the first contact's domain; equal unless split)
  std::array<Eigen::MatrixXd, 2> stiffness;      // K_1, K_2
  Eigen::VectorXd forcing;                       // A
  double omega = 1.0;                            // Ω
  std::vector<Contact> contacts;

  int dofs() const { return static_cast<int>(mass.rows()); }
  // The matrices' index for a joint domain: by the first contact's letter (2 -> C_2, K_2; else C_1, K_1).
  static int matrix_index(const JointDomain& d) { return !d.empty() && d[0] == 2 ? 1 : 0; }

  // Throws InputError naming the first offence: sizes, M not SPD, non-finite entries, Ω ≤ 0, a
  // contact on a DOF that does not exist or on a DOF already held, b < 0, s < b, a slip law other
  // than coulomb, split matrices that differ outside the first contact's row.
  void validate() const;

  // The paper's one-mass oscillator as n = 1: M = 1, C_α = 2 d_α, K_α = c_α, A = A0, one contact
  // with b = b1, s = s1. Throws InputError where the one-mass model has more than this slice
  // takes (b2 ≠ −b1, s2 ≠ −s1, a slip law, a cubic spring).
  static LinearSystem one_mass(const Parameters& p);
};

// "[01]" style text of a joint domain for messages; one digit for one contact.
std::string joint_domain_text(const JointDomain& d);

}  // namespace stickslip
