// A number in a message or report: the shortest form with `digits` significant digits.
#pragma once

#include <sstream>
#include <string>

namespace stickslip {

inline std::string number_text(double v, int digits = 10) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace stickslip
