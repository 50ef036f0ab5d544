// lyapunov: the Lyapunov exponents of a one-mass scene (solvers/stickslip/lyapunov.hpp).
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "output.hpp"
#include "stickslip/lyapunov.hpp"
#include "sweep_output.hpp"

namespace stickslip::python {

namespace {

std::string estimate_repr(const ExponentEstimate& e) {
  if (std::isinf(e.per_time)) return "-inf";
  return cli::num(e.per_time, 6) + " ± " + cli::num(e.spread, 2);
}

}  // namespace

void bind_lyapunov(py::module_& m) {
  py::class_<ExponentEstimate>(m, "ExponentEstimate", "One Lyapunov exponent over the window, and how far its two halves differ.")
      .def_readonly("per_time", &ExponentEstimate::per_time, "per unit time (-inf where a stick collapsed the direction)")
      .def_property_readonly("per_period", &ExponentEstimate::per_period, "per forcing period 2π/Ω")
      .def_readonly("error", &ExponentEstimate::spread, "|first half's estimate - second half's|, per unit time (the convergence estimate)")
      .def("__repr__", [](const ExponentEstimate& e) { return "ExponentEstimate(" + estimate_repr(e) + " per unit time)"; });
  py::class_<LyapunovResult>(m, "LyapunovResult", "The Lyapunov spectrum of a one-mass scene on its state (x, x').")
      .def_property_readonly("exponents", [](const LyapunovResult& r) { return std::vector<ExponentEstimate>{r.exponents[0], r.exponents[1]}; },
                             "[λ1, λ2] (ExponentEstimate), λ1 ≥ λ2")
      .def_readonly("collapsed", &LyapunovResult::collapsed, "a stick in the window fixed the velocity: λ2 = -inf")
      .def_readonly("sticks", &LyapunovResult::sticks, "sticks in the window")
      .def_readonly("crossings", &LyapunovResult::crossings, "crossings of y = V in the window")
      .def_readonly("period", &LyapunovResult::period, "the forcing period 2π/Ω")
      .def_readonly("two_routes", &LyapunovResult::benettin, "λ1 by two nearby trajectories (ExponentEstimate), or None")
      .def_readonly("steady", &LyapunovResult::steady, "what the simulation settled on (SteadyState)")
      .def("__repr__", [](const LyapunovResult& r) {
        std::string s = "LyapunovResult(λ1 = " + estimate_repr(r.exponents[0]) + ", λ2 = " + estimate_repr(r.exponents[1]) +
                        (r.collapsed ? " (collapsed by a stick)" : "") + " per unit time";
        if (r.benettin) s += ", two routes: λ1 = " + estimate_repr(*r.benettin);
        return s + ", " + cli::steady_label(r.steady) + ")";
      });
  m.def("lyapunov", [](const Parameters& p, const std::optional<State>& initial, long periods, long transient, bool two_routes,
                       double separation) {
    LyapunovOptions o;
    o.periods = periods;
    o.transient = transient;
    o.two_routes = two_routes;
    o.separation = separation;
    const State s = initial.value_or(State{0.0, p.V, 0.0});
    py::gil_scoped_release release;
    return lyapunov_spectrum(p, s, o);
  }, py::arg("params"), py::arg("initial") = py::none(), py::arg("periods") = LyapunovOptions{}.periods,
        py::arg("transient") = LyapunovOptions{}.transient, py::arg("two_routes") = false,
        py::arg("separation") = LyapunovOptions{}.separation,
        "The Lyapunov spectrum of a forced one-mass scene from `initial` (default x = 0, y = V, phase = 0): the exact "
        "Jacobians (exact flows' closed form, numeric flows' variational equations) and saltations along the simulation, QR every forcing period, averaged over `periods` after `transient`. "
        "two_routes: also λ1 by two nearby trajectories. ValueError for bad input or an unforced scene; "
        "RuntimeError when the simulation stops early (the exponents are then not claimed).");
}

}  // namespace stickslip::python
