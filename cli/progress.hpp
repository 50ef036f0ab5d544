// ProgressReport on stderr for runs longer than a second: a bar when stderr is a terminal, a line a
// second otherwise (so logs stay readable).
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include "stickslip/observer.hpp"

namespace stickslip::cli {

class ProgressReport {
 public:
  explicit ProgressReport(std::string name);
  ~ProgressReport();  // ends the bar's line
  // The callback the library's options take: the fraction done and a line of news.
  ProgressObserver callback();

 private:
  std::string name_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  bool tty_;
  double last_ = 0.0;
};

}  // namespace stickslip::cli
