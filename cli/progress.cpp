#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <iostream>

namespace stickslip::cli {

ProgressReport::ProgressReport(std::string name) : name_(std::move(name)), tty_(::isatty(2) != 0) {}

ProgressReport::~ProgressReport() {
  if (tty_ && last_ > 0.0) std::cerr << '\n';
}

ProgressObserver ProgressReport::callback() {
  return [this](const Progress& p) {
    const double fraction = std::isfinite(p.fraction) ? p.fraction : 0.0;
    const std::string line(p.news);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (s < 1.0 || s - last_ < (tty_ ? 0.1 : 1.0)) return Control::go;
    last_ = s;
    const int pct = static_cast<int>(100 * fraction);
    if (tty_) {
      const int w = 30, f = static_cast<int>(fraction * w);
      std::cerr << '\r' << name_ << " [" << std::string(f, '#') << std::string(w - f, ' ') << "] " << pct << "% "
                << line.substr(0, 40) << "        " << std::flush;
    } else {
      std::cerr << name_ << ": " << pct << "%; " << line << '\n';
    }
    return Control::go;
  };
}

}  // namespace stickslip::cli
