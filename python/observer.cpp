#include "observer.hpp"

#include <cmath>

#include "bindings.hpp"

namespace stickslip::python {

Watch::Watch(py::object progress) : progress_(std::move(progress)) {
  if (!progress_.is_none() && !PyCallable_Check(progress_.ptr()))
    throw py::type_error("progress must be callable (it receives a stickslip.ProgressReport) or None");
}

ProgressObserver Watch::progress() {
  return [this](const Progress& p) {
    py::gil_scoped_acquire gil;
    if (failed()) return Control::stop;
    if (PyErr_CheckSignals() != 0) {  // Ctrl-C: KeyboardInterrupt is pending
      error_.emplace();
      return Control::stop;
    }
    if (progress_.is_none()) return Control::go;
    // The library says NaN where it cannot tell the share (a solve, a continuation): Python
    // hears the last share known, so that a bar or a comparison never meets NaN.
    if (p.fraction >= 0.0 && p.fraction <= 1.0) fraction_ = p.fraction;
    return call(progress_, py::cast(ProgressReport{fraction_, std::string(p.news)}));
  };
}

Control Watch::call(const py::object& callback, const py::object& argument) {
  try {
    const py::object r = callback(argument);
    if (r.is_none()) return Control::go;
    if (py::isinstance<Control>(r)) return r.cast<Control>();
    if (py::isinstance<py::str>(r)) {
      const std::string s = r.cast<std::string>();
      if (s == "stop") return Control::stop;
      if (s == "go") return Control::go;
    }
    throw py::value_error("a callback returned " + std::string(py::repr(r)) +
                          "; allowed: None or 'go' (go on), 'stop' or stickslip.Control.stop (stop the run)");
  } catch (py::error_already_set& e) {
    error_.emplace(std::move(e));
  } catch (const py::builtin_exception& e) {
    e.set_error();
    error_.emplace();
  }
  return Control::stop;
}

void Watch::rethrow() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

void bind_observer(py::module_& m) {
  py::enum_<Control>(m, "Control", "What an observer returns: go on, or stop the run (it then keeps what it found).")
      .value("go", Control::go)
      .value("stop", Control::stop);
  py::class_<ProgressReport>(m, "ProgressReport", "What a progress callback receives: the share of the run done "
                                                  "(never NaN: the last share known, 0 until the run tells one) and a line of news (may be empty).")
      .def_readonly("fraction", &ProgressReport::fraction, "share of the run done in [0, 1]; where the run cannot tell (a solve, a continuation) the last share known, 0 at first")
      .def_readonly("news", &ProgressReport::news, "one line of what just happened (may be empty)")
      .def("__repr__", [](const ProgressReport& p) {
        return "ProgressReport(fraction=" + std::string(py::repr(py::float_(p.fraction))) + ", news=" +
               std::string(py::repr(py::str(p.news))) + ")";
      });
}

}  // namespace stickslip::python
