// Scalar helpers shared by code templated on double and ceres::Jet.
#pragma once

#include <type_traits>

namespace stickslip {

// The value part of a scalar: the number itself, or a Jet's real part (used only to choose a
// formula, never in arithmetic, so derivatives still flow through the chosen formula).
template <class T>
double scalar(const T& v) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(v);
  } else {
    return scalar(v.a);
  }
}

}  // namespace stickslip
