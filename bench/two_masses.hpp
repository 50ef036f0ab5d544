// The benchmarks' 2-DOF scene: two masses on one belt, coupled, the first one forced.
#pragma once

#include "stickslip/linear_system.hpp"

namespace stickslip::bench {

inline LinearSystem two_masses() {
  LinearSystem q;
  q.mass = Eigen::Vector2d(1.0, 2.0).asDiagonal();
  Eigen::Matrix2d K, C;
  K << 25, -5, -5, 5;
  C << 0.4, -0.1, -0.1, 0.1;
  q.stiffness = {K, K};
  q.damping = {C, C};
  q.forcing = Eigen::Vector2d(60, 0);
  q.omega = 4;
  q.contacts = {Contact{0, 1.0, 20.0, 25.0}, Contact{1, 1.0, 4.0, 5.0}};
  return q;
}

}  // namespace stickslip::bench
