// Parameters, the initial State and Scene files (the oscillator a run is about).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <map>

#include "bindings.hpp"
#include "output.hpp"
#include "scene.hpp"
#include "stickslip/error.hpp"
#include "stickslip/simulator.hpp"

namespace stickslip::python {

namespace {

// A scene of several masses ([system]) is not for the Python module yet: refused, not read as the
// paper's scene.
stickslip::Scene load_one_mass_scene(const std::string& path) {
  stickslip::Scene s = stickslip::read_scene(path);
  if (s.several)
    throw stickslip::InputError("Scene.load: the scene " + path +
                                " has several masses ([system]); the Python module does not take several masses yet");
  return s;
}

}  // namespace

namespace {

std::string allowed_keys() { return param_names() + ", friction, flow, rtol"; }

// One keyword of Parameters(...) or replace(...): a parameter, the slip law, the flow or its rtol.
void set_key(Parameters& p, const std::string& key, const py::handle& value) {
  if (key == "friction" || key == "flow") {
    if (!py::isinstance<py::str>(value)) throw py::value_error("Parameters: " + key + " must be a string");
    const std::string v = value.cast<std::string>();
    if (key == "friction") {
      const auto law = slip_law_from_name(v);
      if (!law) throw py::value_error("Parameters: friction '" + v + "' is not a slip law; allowed: coulomb, exponential, rational");
      p.friction = *law;
    } else {
      const auto kind = flow_kind_from_name(v);
      if (!kind) throw py::value_error("Parameters: flow '" + v + "' is not a flow; allowed: auto, exact, numeric");
      p.flow.kind = *kind;
    }
    return;
  }
  const bool number = (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) && !py::isinstance<py::bool_>(value);
  if (!number) throw py::value_error("Parameters: " + key + " = " + std::string(py::repr(value)) + " is not a number");
  if (key == "rtol") {
    p.flow.rtol = value.cast<double>();
    return;
  }
  const auto param = param_from_name(key);
  if (!param) throw py::value_error("Parameters: '" + key + "' is not a parameter; allowed: " + allowed_keys());
  p.set(*param, value.cast<double>());
}

Parameters with_keys(Parameters p, const py::kwargs& kw) {
  for (const auto& [key, value] : kw) set_key(p, py::str(key), value);
  return p;
}

void bind_params_class(py::module_& m) {
  py::class_<Parameters> c(m, "Parameters",
      "The oscillator's parameters (docs/models.md): belt speed V, forcing A0 cos(omega t), per domain damping d, "
      "kinetic friction b, stiffness c, static limit s and cubic stiffness; the slip law (friction) with vs, delta; "
      "the flow (auto, exact, numeric) and its rtol.\n\nParameters(**keys) starts from the paper's scene and sets "
      "the keys named, e.g. Parameters(omega=1.35, b=20) (b sets b1 = b, b2 = -b; s and cubic likewise). "
      "Values are validated when used (ValueError naming the value), as in C++.");
  c.def(py::init([](const py::kwargs& kw) { return with_keys(Parameters::paper(), kw); }))
      .def_static("paper", &Parameters::paper, "The paper's scene: V = 1, A0 = 90, d = (1, 0), b = (30, -30), c = (30, 30); omega = 4.")
      .def("replace", &with_keys, "A copy with the keys named changed: p.replace(omega=2).")
      .def("get", [](const Parameters& p, const py::handle& name) { return p.get(to_param(name, "get:")); },
           "The value of a parameter by name or Param.")
      .def("set", [](Parameters& p, const py::handle& name, double v) { p.set(to_param(name, "set:"), v); },
           "Sets a parameter by name or Param (validated when used).")
      .def("validate", &Parameters::validate, "Raises ValueError naming the first invalid value.")
      .def("is_valid", [](const Parameters& p) { return p.is_valid(nullptr); }, "Whether validate() would pass.")
      .def("boundary_gap", &Parameters::boundary_gap, py::arg("x"), "K2 - K1 on the boundary y = V at displacement x.")
      .def("extended", &Parameters::extended, "Whether the scene needs more than the paper's model.")
      .def("numeric", &Parameters::numeric, py::arg("alpha"), "Whether domain alpha (1 or 2) uses the numeric flow.")
      .def("to_dict", [](const Parameters& p) { return json_to_python(cli::to_json(p).dump()); },
           "The parameters as the CLI's JSON writes them.")
      .def("__str__", &Parameters::str)
      .def("__repr__", [](const Parameters& p) { return "Parameters(" + p.str() + ")"; })
      .def("__eq__", [](const Parameters& a, const Parameters& b) {
        return a.values() == b.values() && a.friction == b.friction && a.flow.kind == b.flow.kind && a.flow.rtol == b.flow.rtol;
      })
      .def("__copy__", [](const Parameters& p) { return p; })
      .def("__deepcopy__", [](const Parameters& p, const py::dict&) { return p; });
  const std::map<std::string, std::string> meaning = {
      {"V", "belt speed"}, {"A0", "forcing amplitude"}, {"omega", "forcing frequency"},
      {"d", "damping"}, {"b", "kinetic friction"}, {"c", "stiffness"}, {"s", "static friction limit"},
      {"cubic", "cubic stiffness"}, {"vs", "the slip law's velocity scale"}, {"delta", "the slip law's exponent"}};
  for (Param p : all_param_names()) {
    const std::string name(param_name(p));
    const std::string stem = name.back() == '1' || name.back() == '2' ? name.substr(0, name.size() - 1) : name;
    const auto it = meaning.find(stem);
    std::string doc = it == meaning.end() ? name : it->second;
    if (stem != name) doc += std::string(" in domain ") + name.back() + (name.back() == '1' ? " (y > V)" : " (y < V)");
    else if (stem == "b" || stem == "s") doc += ": sets both domains (" + stem + "1 = " + stem + ", " + stem + "2 = -" + stem + ")";
    else if (stem == "cubic") doc += ": sets both domains (cubic1 = cubic2 = cubic)";
    c.def_property(name.c_str(), [p](const Parameters& q) { return q.get(p); },
                   [p](Parameters& q, double v) { q.set(p, v); }, doc.c_str());
  }
  c.def_property("friction", [](const Parameters& p) { return std::string(slip_law_name(p.friction)); },
                 [](Parameters& p, const py::handle& v) { set_key(p, "friction", v); }, "The slip law: coulomb, exponential or rational.");
  c.def_property("flow", [](const Parameters& p) { return std::string(flow_kind_name(p.flow.kind)); },
                 [](Parameters& p, const py::handle& v) { set_key(p, "flow", v); }, "Which flow the domains use: auto, exact or numeric.");
  c.def_property("rtol", [](const Parameters& p) { return p.flow.rtol; }, [](Parameters& p, double v) { p.flow.rtol = v; },
                 "The numeric flow's relative tolerance.");
}

}  // namespace

void bind_parameters(py::module_& m) {
  py::enum_<Param> param(m, "Param", "A parameter by name (b, s and cubic set both domains').");
  for (Param p : all_param_names()) param.value(std::string(param_name(p)).c_str(), p);
  m.def("param_names", &param_names, "The parameter names, for messages.");
  bind_params_class(m);

  py::class_<State>(m, "State", "A state of the oscillator: displacement x, velocity y, excitation phase omega t.")
      .def(py::init([](double x, double y, double phase) { return State{x, y, phase}; }), py::arg("x") = 0.0,
           py::arg("y") = 1.0, py::arg("phase") = 0.0)
      .def_readwrite("x", &State::x, "displacement")
      .def_readwrite("y", &State::y, "velocity")
      .def_readwrite("phase", &State::phase, "excitation phase omega t")
      .def("__repr__", [](const State& s) {
        return "State(x=" + cli::num(s.x, 17) + ", y=" + cli::num(s.y, 17) + ", phase=" + cli::num(s.phase, 17) + ")";
      });

  py::class_<stickslip::Scene>(m, "Scene",
      "A scene: the oscillator's parameters and, optionally, an orbit to solve ([orbit] structure, periods, guess) "
      "and an initial state ([initial] x0, y0, phase0), as the CLI reads it from a TOML file (docs/guide.md).")
      .def(py::init([](const Parameters& p, std::optional<std::string> structure, int periods,
                       std::optional<std::vector<double>> guess) {
             stickslip::Scene s;
             s.params = p;
             s.structure = std::move(structure);
             s.periods = periods;
             if (guess && guess->size() != 2) throw py::value_error("Scene: guess must be [x, phase], two numbers");
             s.guess = std::move(guess);
             return s;
           }),
           py::arg("params") = Parameters::paper(), py::arg("structure") = py::none(), py::arg("periods") = 1,
           py::arg("guess") = py::none())
      .def_static("load", &load_one_mass_scene, py::arg("path"),
                  "Reads a scene file (TOML); ValueError naming the file, line, key and what is allowed.")
      .def_static("paper", [] { return stickslip::Scene{}; }, "The built-in default scene: the paper's parameters.")
      .def_readonly("name", &stickslip::Scene::name, "the scene's name")
      .def_readwrite("params", &stickslip::Scene::params, "the scene's Parameters")
      .def_readwrite("structure", &stickslip::Scene::structure, "[orbit] structure, or None")
      .def_readwrite("periods", &stickslip::Scene::periods, "[orbit] periods N")
      .def_readwrite("guess", &stickslip::Scene::guess, "[orbit] guess [x, phase], or None")
      .def_property_readonly("initial", [](const stickslip::Scene& s) -> std::optional<State> {
        if (!s.x0 && !s.y0 && !s.phase0) return std::nullopt;
        return State{s.x0.value_or(0.0), s.y0.value_or(s.params.V), s.phase0.value_or(0.0)};
      }, "[initial] as a State (unset keys at x0 = 0, y0 = V, phase0 = 0), or None when the scene has none")
      .def("__repr__", [](const stickslip::Scene& s) {
        return "Scene(" + (s.name.empty() ? std::string() : "'" + s.name + "', ") + s.params.str() +
               (s.structure ? ", structure='" + *s.structure + "'" : "") + ")";
      });
  m.def("load_scene", &load_one_mass_scene, py::arg("path"), "Scene.load(path).");
}

}  // namespace stickslip::python
