// Python callbacks in the observer contract (lib/stickslip/observer.hpp) of a run that releases
// the GIL: the run's observers take the GIL, check for Ctrl-C (a pending KeyboardInterrupt stops
// the run), and call the Python callback, whose return value may stop it ("stop" or
// Control.stop; None or "go" go on). A callback that raises stops the run too; after the run,
// with the GIL held again, rethrow() raises what it raised (so Ctrl-C is a KeyboardInterrupt).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>

#include "stickslip/observer.hpp"

namespace stickslip::python {

namespace py = pybind11;

// What a progress callback receives: a copy of Progress (whose news is a view into the run).
struct ProgressReport {
  double fraction = 0.0;
  std::string news;
};

class Watch {
 public:
  // `progress`: a callable taking a ProgressReport, or None.
  explicit Watch(py::object progress = py::none());
  Watch(const Watch&) = delete;
  Watch& operator=(const Watch&) = delete;

  // The run's progress observer: always there, so that Ctrl-C stops every long run.
  ProgressObserver progress();
  // A typed observer (continuation's on_point) calling `callback` with a copy of each step;
  // empty when callback is None (the run then pays nothing for it).
  template <class T>
  std::function<Control(const T&)> typed(const py::object& callback) {
    if (callback.is_none()) return {};
    typed_ = callback;
    return [this](const T& step) {
      py::gil_scoped_acquire gil;
      if (failed()) return Control::stop;
      return call(typed_, py::cast(step));
    };
  }
  // With the GIL held, after the run: raises what a callback (or Ctrl-C) raised, if anything.
  void rethrow();

 private:
  bool failed() const { return error_.has_value(); }
  Control call(const py::object& callback, const py::object& argument);

  py::object progress_, typed_;
  std::optional<py::error_already_set> error_;
  double fraction_ = 0.0;  // the last share the run told (ProgressReport never carries NaN)
};

// Runs f() without the GIL, then raises what the watch's callbacks raised.
template <class F>
auto run_released(Watch& watch, F&& f) {
  auto result = [&] {
    py::gil_scoped_release release;
    return f();
  }();
  watch.rethrow();
  return result;
}

// Runs f(options) without the GIL on a copy of `o` whose progress observer is a Watch of
// `progress`, then raises what the callback raised.
template <class Options, class F>
auto run_watched(const Options& o, const py::object& progress, F&& f) {
  Watch watch(progress);
  Options options = o;
  options.progress = watch.progress();
  return run_released(watch, [&] { return f(options); });
}

}  // namespace stickslip::python
