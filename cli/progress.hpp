// Watching a run from the command line: progress on stderr for runs longer than a second (a bar
// when stderr is a terminal, a line a second otherwise, so that logs stay readable), and Ctrl-C.
// One SIGINT handler sets a flag; every command's observer returns Control::stop once it is set,
// the library run ends early and normally, and the command says so and exits with
// kInterruptedStatus, writing no output that could look complete. A second Ctrl-C kills at once.
#pragma once

#include <chrono>
#include <string>

#include "stickslip/observer.hpp"

namespace stickslip::cli {

// The exit status of an interrupted command (128 + SIGINT, the shells' convention).
inline constexpr int kInterruptedStatus = 130;

// Installs the SIGINT handler (once, in main).
void install_interrupt_handler();
// Whether Ctrl-C was pressed (or a child, such as gnuplot, was interrupted).
bool interrupted();
void mark_interrupted();
// The observer of a run that shows no progress: stops once interrupted.
ProgressObserver interrupt_observer();
// The status after an interrupt: prints "stickslip COMMAND: interrupted ...; nothing written".
int report_interrupted(const std::string& command, const std::string& what_was_done);

// "name [####      ] 42% news" within `columns` (a longer line would wrap, and '\r' then rewrites
// only its last row): the bar shrinks first; news that still does not fit is cut at a space and
// marked "...", never mid-word.
std::string status_line(const std::string& name, double fraction, const std::string& pct, const std::string& news,
                        std::size_t columns);

class ProgressReport {
 public:
  explicit ProgressReport(std::string name);
  ~ProgressReport();  // ends the bar's line
  ProgressReport(const ProgressReport&) = delete;
  ProgressReport& operator=(const ProgressReport&) = delete;
  // The observer the library's options take: shows the fraction done and the news; returns
  // Control::stop once interrupted. Valid while this report lives.
  ProgressObserver callback();
  // Ends the bar's line now (before the results are printed).
  void finish();

 private:
  Control show(const Progress& p);

  std::string name_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  bool tty_;
  double last_ = 0.0;
  bool shown_ = false;
  std::size_t width_ = 0;  // of the status line last shown, cleared by the next
};

}  // namespace stickslip::cli
