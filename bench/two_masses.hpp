// The benchmarks' 2-DOF scenes: two masses on one belt, coupled, the first one forced.
#pragma once

#include "stickslip/linear_system.hpp"

namespace stickslip::bench {

// examples/ndof/two-masses-one-belt.toml: both masses on the belt (two contacts).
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

// The one-contact case: the same masses with only mass 1 on the belt, mass 2 more
// damped (with the example's damping its free mode settles too slowly for a seed in 400 periods).
// Its orbit 21 at Ω = 4 continues in Ω down to a stick onset at 3.095 and up to one at 34.2.
inline LinearSystem two_masses_one_contact() {
  LinearSystem q = two_masses();
  Eigen::Matrix2d C;
  C << 0.4, -0.2, -0.2, 0.6;
  q.damping = {C, C};
  q.contacts.pop_back();
  return q;
}

}  // namespace stickslip::bench
