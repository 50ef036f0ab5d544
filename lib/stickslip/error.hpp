// Bad input is an exception at the library's boundary, with a message that names the value and
// what is allowed; a computation that finds no answer is a normal result with a reason.
#pragma once

#include <stdexcept>
#include <string>

namespace stickslip {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace stickslip
