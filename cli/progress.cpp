#include "progress.hpp"

#include <sys/ioctl.h>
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

// The terminal's columns (80 when it does not say).
std::size_t terminal_columns() {
  struct winsize ws {};
  return ::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ? ws.ws_col : 80;
}

}  // namespace

std::string status_line(const std::string& name, double fraction, const std::string& pct, const std::string& news,
                        std::size_t columns) {
  const std::size_t room = std::max<std::size_t>(columns, 40) - 1;  // narrower terminals wrap anyway
  const std::size_t fixed_part = name.size() + 4 + pct.size() + 1;  // " [", "] ", ' '
  std::size_t bar = 30;
  while (bar > 10 && fixed_part + bar + news.size() > room) --bar;
  std::string text = news;
  const std::size_t left = room > fixed_part + bar ? room - fixed_part - bar : 0;
  if (text.size() > left) {
    const std::size_t cut = left >= 4 ? text.rfind(' ', left - 4) : std::string::npos;
    text = (cut == std::string::npos ? "" : text.substr(0, cut)) + " ...";
  }
  const auto filled = static_cast<std::size_t>(fraction * static_cast<double>(bar));
  return name + " [" + std::string(filled, '#') + std::string(bar - filled, ' ') + "] " + pct + ' ' + text;
}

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
    const std::string text = status_line(name_, fraction, pct, line, terminal_columns());
    std::cerr << '\r' << text << std::string(text.size() < width_ ? width_ - text.size() : 0, ' ') << std::flush;
    width_ = text.size();
    shown_ = true;
  } else {
    std::cerr << name_ << ": " << pct << (line.empty() ? "" : "; " + line) << '\n';
  }
  return Control::go;
}

}  // namespace stickslip::cli
