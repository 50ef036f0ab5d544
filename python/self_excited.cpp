// Unforced scenes (A0 = 0): steady sliding and its Hopf points, the NM orbits that never reach
// y = V, and the whole self-excited diagram (sliding.hpp, no_contact.hpp, self_excited_atlas.hpp).
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "output.hpp"
#include "observer.hpp"
#include "stickslip/self_excited_atlas.hpp"
#include "stickslip/sliding.hpp"

namespace stickslip::python {

namespace {

// One field of every point of a branch, as a list.
template <class Point, class F>
auto each(const std::vector<Point>& points, F field) {
  std::vector<std::decay_t<decltype(field(points.front()))>> out;
  for (const Point& p : points) out.push_back(field(p));
  return out;
}

// The fields that SlidingOptions and SelfExcitedOptions share: the parameter, its range, the events' tolerance.
template <class T>
void range_fields(py::class_<T>& c) {
  keyword_init(c);
  c.def_property("param", [](const T& s) { return std::string(param_name(s.param)); },
                 [](T& s, const py::handle& v) { s.param = to_param(v, "param"); }, "the parameter (V)")
      .def_readwrite("low", &T::from, "the range's lower end (0)")
      .def_readwrite("high", &T::to, "the range's upper end (1)")
      .def_readwrite("tolerance", &T::tolerance, "events located to this in the parameter (1e-10)");
}

void bind_sliding(py::module_& m) {
  py::class_<SteadySliding>(m, "SteadySliding", "The equilibrium of an unforced scene: the mass slides at y = 0 against the belt.")
      .def_readonly("domain", &SteadySliding::domain, "the domain it slides in (2 for V > 0)")
      .def_readonly("x", &SteadySliding::x, "the equilibrium displacement")
      .def_readonly("friction", &SteadySliding::friction, "the slip law's force there, b(-V)")
      .def_readonly("slope", &SteadySliding::slope, "the slip law's slope there, db/dy at y = 0")
      .def_readonly("damping", &SteadySliding::damping, "the linearisation's effective damping, 2 d + slope")
      .def_readonly("stiffness", &SteadySliding::stiffness, "c + 3 cubic x^2")
      .def_property_readonly("eigenvalues", [](const SteadySliding& s) { return std::vector<std::complex<double>>(s.eigenvalues.begin(), s.eigenvalues.end()); },
                             "the linearisation's two eigenvalues (complex), larger real part first")
      .def_readonly("stable", &SteadySliding::stable, "both real parts below 0")
      .def_readonly("lyapunov", &SteadySliding::lyapunov, "the first Lyapunov coefficient l1 = -b'''(-V)/16")
      .def_readonly("frequency", &SteadySliding::frequency, "sqrt(stiffness): the Hopf cycle's angular frequency")
      .def("__repr__", [](const SteadySliding& s) {
        return "SteadySliding(x=" + cli::num(s.x, 12) + ", " + (s.stable ? "stable" : "unstable") + ")";
      });
  m.def("steady_sliding", &steady_sliding, py::arg("params"),
        "Steady sliding of an unforced scene (A0 = 0), its eigenvalues and stability. ValueError where there is none "
        "(forcing, V = 0, or a spring that cannot balance the friction).");

  py::class_<SlidingOptions> o(m, "SlidingOptions", "Options of sliding(): the closed-form branch over a parameter; keyword arguments set fields.");
  range_fields(o);
  o.def_readwrite("points", &SlidingOptions::points, "evaluated values, evenly spaced, ends included (401)");
  py::enum_<SlidingEventKind>(m, "SlidingEventKind", "An event of steady sliding.")
      .value("hopf", SlidingEventKind::hopf, "a complex pair crosses the imaginary axis: an NM cycle is born")
      .value("saddle_node", SlidingEventKind::saddle_node, "a real eigenvalue crosses 0")
      .value("ceases", SlidingEventKind::ceases, "steady sliding stops existing");
  py::class_<SlidingEvent>(m, "SlidingEvent", "A located event of steady sliding.")
      .def_readonly("kind", &SlidingEvent::kind, "SlidingEventKind")
      .def_readonly("value", &SlidingEvent::value, "the parameter there")
      .def_readonly("bracket", &SlidingEvent::bracket, "the final bracket's width")
      .def_readonly("at", &SlidingEvent::at, "the SteadySliding there")
      .def_readonly("subcritical", &SlidingEvent::subcritical, "hopf: l1 > 0 (the cycle lives on the stable side)")
      .def_readonly("beyond", &SlidingEvent::beyond, "the structure born there ('NM' at a Hopf point)")
      .def_readonly("detail", &SlidingEvent::detail, "one line")
      .def("__repr__", [](const SlidingEvent& e) {
        return "SlidingEvent(" + std::string(sliding_event_name(e.kind)) + " at " + cli::num(e.value, 12) + (e.beyond.empty() ? "" : " -> " + e.beyond) + ")";
      });
  py::enum_<SlidingEnd>(m, "SlidingEnd", "Whether a sliding branch ran to its end or was stopped by its observer.")
      .value("finished", SlidingEnd::finished)
      .value("observer", SlidingEnd::observer);
  py::class_<SlidingBranch>(m, "SlidingBranch", "Steady sliding over a parameter, evaluated in closed form, with its events.")
      .def_property_readonly("param", [](const SlidingBranch& b) { return std::string(param_name(b.param)); }, "the parameter's name")
      .def_property_readonly("values", [](const SlidingBranch& b) { return each(b.points, [](const SlidingPoint& p) { return p.value; }); },
                             "the evaluated values (list of float)")
      .def_property_readonly("sliding", [](const SlidingBranch& b) { return each(b.points, [](const SlidingPoint& p) { return p.sliding; }); },
                             "the SteadySliding at each value, None where there is none")
      .def_readonly("events", &SlidingBranch::events, "list of SlidingEvent, in parameter order")
      .def_readonly("end", &SlidingBranch::end, "SlidingEnd")
      .def_readonly("spacing", &SlidingBranch::spacing, "between evaluated values")
      .def("__repr__", [](const SlidingBranch& b) {
        std::string r = "SlidingBranch(" + std::string(param_name(b.param)) + ", " + std::to_string(b.points.size()) + " values";
        if (!b.points.empty()) r += " in [" + cli::num(b.points.front().value, 12) + ", " + cli::num(b.points.back().value, 12) + "]";
        return r + ", " + std::to_string(b.events.size()) + " events)";
      });
  m.def("sliding", [](const Parameters& p, const SlidingOptions& o, const py::object& progress) {
    return run_watched(o, progress, [&](const SlidingOptions& options) { return continue_sliding(p, options); });
  }, py::arg("params"), py::arg_v("options", SlidingOptions{}, "SlidingOptions()"), py::arg("progress") = py::none(),
        "Steady sliding over options.param (closed form) with its Hopf points (TOMS 748), saddle-nodes and where it "
        "ceases. The GIL is released; progress may return 'stop'. ValueError for bad parameters or options.");
}

void bind_no_contact(py::module_& m) {
  py::class_<NoContactOptions> o(m, "NoContactOptions", "Options of solve_no_contact(); keyword arguments set fields.");
  keyword_init(o);
  o.def_readwrite("domain", &NoContactOptions::domain, "0: the domain steady sliding is in (2 for V > 0), else 1 or 2")
      .def_readwrite("periods", &NoContactOptions::periods, "forced: excitation periods per orbit (1)")
      .def_readwrite("guess", &NoContactOptions::guess, "forced: (x0, y0) at phase 0; unforced: (x0, T); None: from the flow or the Hopf normal form")
      .def_readwrite("tolerance", &NoContactOptions::tolerance, "(1e-12)");
  py::enum_<NoContactStatus>(m, "NoContactStatus", "What solving an NM orbit found.")
      .value("found", NoContactStatus::found, "a periodic orbit that stays off y = V")
      .value("touches", NoContactStatus::touches, "a periodic orbit of the domain's flow that crosses y = V: not NM")
      .value("not_converged", NoContactStatus::not_converged, "no root from the seed")
      .value("equilibrium", NoContactStatus::equilibrium, "unforced: the root is steady sliding (no amplitude), no cycle")
      .value("unclosed", NoContactStatus::unclosed, "unforced: the root's trivial multiplier is not 1, no cycle");
  py::class_<NoContactOrbit>(m, "NoContactOrbit", "An orbit that never reaches y = V (NM), or why none was found.")
      .def_readonly("status", &NoContactOrbit::status, "NoContactStatus")
      .def_readonly("reason", &NoContactOrbit::reason, "one line")
      .def_readonly("domain", &NoContactOrbit::domain, "the domain it stays in")
      .def_readonly("start", &NoContactOrbit::start, "(x0, y0) on the section")
      .def_readonly("period", &NoContactOrbit::period, "in time")
      .def_readonly("amplitude", &NoContactOrbit::amplitude, "half the velocity range over one period")
      .def_readonly("displacement_amplitude", &NoContactOrbit::displacement_amplitude, "half the range of x")
      .def_readonly("stability", &NoContactOrbit::stability, "Stability from the monodromy matrix")
      .def_readonly("neutral", &NoContactOrbit::neutral, "every deciding multiplier on the unit circle (an undamped domain): neither stable nor unstable")
      .def_readonly("residual", &NoContactOrbit::residual, "of the converged equations")
      .def_property_readonly("ok", &NoContactOrbit::ok, "An orbit that stays off y = V was found.")
      .def("__repr__", [](const NoContactOrbit& n) {
        return "NoContactOrbit(" + std::string(no_contact_status_name(n.status)) + ", domain " + std::to_string(n.domain) + ")";
      });
  m.def("solve_no_contact", [](const Parameters& p, const NoContactOptions& o) { return solve_no_contact(p, o); }, py::arg("params"),
        py::arg_v("options", NoContactOptions{}, "NoContactOptions()"),
        "The NM orbit of one domain's flow (forced: on the stroboscopic section; unforced: on y = 0 at its largest x), "
        "with its stability. ValueError for bad parameters or options.");
  py::enum_<NoContactEndKind>(m, "NoContactEndKind", "Why an NM branch ended.")
      .value("grazing", NoContactEndKind::grazing, "its first touch of y = V")
      .value("hopf", NoContactEndKind::hopf, "the cycle shrinks onto steady sliding")
      .value("fold", NoContactEndKind::fold)
      .value("bound", NoContactEndKind::bound)
      .value("min_step", NoContactEndKind::min_step)
      .value("corrector", NoContactEndKind::corrector)
      .value("step_limit", NoContactEndKind::step_limit)
      .value("observer", NoContactEndKind::observer);
  py::class_<NoContactEnd>(m, "NoContactEnd", "An end of an NM branch.")
      .def_readonly("kind", &NoContactEnd::kind, "NoContactEndKind")
      .def_readonly("value", &NoContactEnd::value, "the parameter there")
      .def_readonly("bracket", &NoContactEnd::bracket, "of the located event")
      .def_readonly("beyond", &NoContactEnd::beyond, "the structure that takes over: '20' at a grazing, 'sliding' at a Hopf point")
      .def_readonly("detail", &NoContactEnd::detail, "one line")
      .def("__repr__", [](const NoContactEnd& e) {
        return "NoContactEnd(" + std::string(no_contact_end_name(e.kind)) + " at " + cli::num(e.value, 12) + (e.beyond.empty() ? "" : " -> " + e.beyond) + ")";
      });
  py::class_<NoContactBranch>(m, "NoContactBranch", "An NM orbit continued in one parameter, to its events.")
      .def_property_readonly("param", [](const NoContactBranch& b) { return std::string(param_name(b.param)); }, "the parameter's name")
      .def_readonly("domain", &NoContactBranch::domain, "the domain it stays in")
      .def_property_readonly("values", [](const NoContactBranch& b) { return each(b.points, [](const NoContactPoint& p) { return p.value; }); },
                             "the parameter at each point (list of float)")
      .def_property_readonly("orbits", [](const NoContactBranch& b) { return each(b.points, [](const NoContactPoint& p) { return p.orbit; }); },
                             "the NoContactOrbit at each point")
      .def_readonly("ends", &NoContactBranch::ends, "list of NoContactEnd, one per direction")
      .def_readonly("ok", &NoContactBranch::ok, "whether it was continued")
      .def_readonly("reason", &NoContactBranch::reason, "why not, when it was not")
      .def("__repr__", [](const NoContactBranch& b) {
        if (!b.ok) return "NoContactBranch(NM: " + b.reason + ")";
        std::string r = "NoContactBranch(NM in domain " + std::to_string(b.domain) + ", " + std::string(param_name(b.param));
        if (!b.points.empty()) r += " in [" + cli::num(b.points.front().value, 12) + ", " + cli::num(b.points.back().value, 12) + "]";
        return r + ", " + std::to_string(b.points.size()) + " points)";
      });
}

void bind_self_excited_atlas(py::module_& m) {
  py::class_<SelfExcitedOptions> o(m, "SelfExcitedOptions", "Options of self_excited_atlas(); keyword arguments set fields.");
  range_fields(o);
  o.def_readwrite("sliding_points", &SelfExcitedOptions::sliding_points, "values at which steady sliding is evaluated (401)");
  py::class_<SelfExcitedAtlas>(m, "SelfExcitedAtlas",
      "The diagram of an unforced scene: steady sliding, the NM cycles from its Hopf points, the stick-slip branches.")
      .def_readonly("sliding", &SelfExcitedAtlas::sliding, "SlidingBranch")
      .def_readonly("cycles", &SelfExcitedAtlas::cycles, "list of NoContactBranch, each from a Hopf point")
      .def_readonly("stick_slip", &SelfExcitedAtlas::stick_slip, "list of Branch")
      .def_readonly("origins", &SelfExcitedAtlas::origins, "how each stick-slip branch was found")
      .def_readonly("notes", &SelfExcitedAtlas::notes, "what was tried and not found, and why")
      .def_readonly("stopped", &SelfExcitedAtlas::stopped, "the observer stopped it")
      .def("__repr__", [](const SelfExcitedAtlas& a) {
        return "SelfExcitedAtlas(" + std::to_string(a.sliding.events.size()) + " sliding events, " + std::to_string(a.cycles.size()) +
               " NM branches, " + std::to_string(a.stick_slip.size()) + " stick-slip branches" + (a.stopped ? ", stopped" : "") + ")";
      });
  auto run = [](const Parameters& p, const SelfExcitedOptions& o, const py::object& progress) {
    return run_watched(o, progress, [&](const SelfExcitedOptions& options) { return map_self_excited(p, options); });
  };
  const char* doc =
      "The whole diagram of an unforced scene (A0 = 0) in options.param: sliding, Hopf, NM, grazing, stick-slip. The GIL "
      "is released; progress may return 'stop'. ValueError unless the scene is unforced and the options valid.";
  m.def("self_excited_atlas", run, py::arg("params"), py::arg_v("options", SelfExcitedOptions{}, "SelfExcitedOptions()"),
        py::arg("progress") = py::none(), doc);
  m.def("map_self_excited", run, py::arg("params"), py::arg_v("options", SelfExcitedOptions{}, "SelfExcitedOptions()"),
        py::arg("progress") = py::none(), "The C++ name of self_excited_atlas().");
}

}  // namespace

void bind_self_excited(py::module_& m) {
  bind_sliding(m);
  bind_no_contact(m);
  bind_self_excited_atlas(m);
}

}  // namespace stickslip::python
