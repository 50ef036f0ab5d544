#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <iostream>

namespace stickslip::cli {

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler sets a lock-free flag");

extern "C" void on_sigint(int) { g_interrupted.store(true); }

}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;  // the second Ctrl-C takes the default action
  sigaction(SIGINT, &sa, nullptr);
}

bool interrupted() { return g_interrupted.load(); }
void mark_interrupted() { g_interrupted.store(true); }

ProgressObserver interrupt_observer() {
  return [](const Progress&) { return interrupted() ? Control::stop : Control::go; };
}

int report_interrupted(const std::string& command, const std::string& what_was_done) {
  std::cerr << "stickslip " << command << ": interrupted" << (what_was_done.empty() ? "" : " " + what_was_done)
            << "; no output written\n";
  return kInterruptedStatus;
}

ProgressReport::ProgressReport(std::string name) : name_(std::move(name)), tty_(::isatty(2) != 0) {}

ProgressReport::~ProgressReport() { finish(); }

void ProgressReport::finish() {
  if (tty_ && shown_) std::cerr << '\n';
  shown_ = false;
}

ProgressObserver ProgressReport::callback() {
  return [this](const Progress& p) { return show(p); };
}

Control ProgressReport::show(const Progress& p) {
  if (interrupted()) return Control::stop;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  if (s < 1.0 || s - last_ < (tty_ ? 0.1 : 1.0)) return Control::go;
  last_ = s;
  const std::string line(p.news);
  const bool known = std::isfinite(p.fraction);
  const double fraction = known ? std::clamp(p.fraction, 0.0, 1.0) : 0.0;
  const std::string pct = known ? std::to_string(static_cast<int>(100 * fraction)) + "%" : std::to_string(static_cast<int>(s)) + " s";
  if (tty_) {
    const int w = 30, f = static_cast<int>(fraction * w);
    std::cerr << '\r' << name_ << " [" << std::string(f, '#') << std::string(w - f, ' ') << "] " << pct << ' '
              << line.substr(0, 40) << "        " << std::flush;
    shown_ = true;
  } else {
    std::cerr << name_ << ": " << pct << (line.empty() ? "" : "; " + line) << '\n';
  }
  return Control::go;
}

}  // namespace stickslip::cli
