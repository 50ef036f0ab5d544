// The `stickslip` Python module (the compiled part, stickslip._stickslip; stickslip/__init__.py
// re-exports it). See docs/python.md.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "observer.hpp"
#include "stickslip/grammar.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/provenance.hpp"
#include "stickslip/regions.hpp"

namespace stickslip::python {

Param to_param(const py::handle& value, const std::string& what) {
  if (py::isinstance<Param>(value)) return value.cast<Param>();
  if (py::isinstance<py::str>(value)) {
    const std::string name = value.cast<std::string>();
    if (const auto p = param_from_name(name)) return *p;
    throw py::value_error(what + " '" + name + "' is not a parameter; allowed: " + param_names());
  }
  throw py::type_error(what + " must be a parameter name (str) or stickslip.Param, not " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

py::object json_to_python(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::vector<std::string> field_names(const py::handle& cls) {
  std::vector<std::string> names;
  const py::object property = py::module_::import("builtins").attr("property");
  for (const auto& [key, value] : py::dict(cls.attr("__dict__")))
    if (py::isinstance(value, property) && !value.attr("fset").is_none()) names.push_back(py::str(key));
  return names;
}

std::string fields_repr(const py::handle& self) {
  const py::handle cls = py::type::of(self);
  std::string out = std::string(py::str(cls.attr("__name__"))) + "(";
  bool first = true;
  for (const std::string& n : field_names(cls)) {
    out += (first ? "" : ", ") + n + "=" + std::string(py::repr(self.attr(n.c_str())));
    first = false;
  }
  return out + ")";
}

void check_field(const py::handle& cls, const std::string& name) {
  const std::vector<std::string> names = field_names(cls);
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string allowed;
  for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  throw py::type_error(std::string(py::str(cls.attr("__name__"))) + ": no option '" + name + "'; allowed: " + allowed);
}

}  // namespace stickslip::python

PYBIND11_MODULE(_stickslip, m) {
  namespace sp = stickslip::python;
  namespace py = pybind11;
  m.doc() = "stickslip: stick and non-stick periodic motions of a forced oscillator with dry friction "
            "(Luo & Gegg 2006). Input errors raise ValueError with the library's one-line message "
            "(stickslip.ParseError, a ValueError, for a structure's text); a computation that finds "
            "nothing returns a result that says why.";
  // A structure's bad text: a ValueError that also carries the text and the 1-based column.
  static py::exception<stickslip::ParseError> parse_error(m, "ParseError", PyExc_ValueError);
  parse_error.attr("__doc__") = "A structure's bad text (a ValueError): the message names the column; .text and .column (1-based) carry them.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const stickslip::ParseError& e) {
      py::object error = py::reinterpret_borrow<py::object>(parse_error.ptr())(e.what());
      error.attr("text") = e.text();
      error.attr("column") = e.column();
      PyErr_SetObject(parse_error.ptr(), error.ptr());
    }
  });
  sp::bind_observer(m);
  sp::bind_parameters(m);
  sp::bind_structure(m);
  sp::bind_simulate(m);
  sp::bind_solve(m);
  sp::bind_continuation(m);
  sp::bind_atlas(m);
  sp::bind_regions(m);
  sp::bind_self_excited(m);
  sp::bind_lyapunov(m);
  sp::bind_load(m);
  sp::bind_style(m);
  sp::bind_basins(m);
  // The provenance the program writes beside its CSVs, for what Python writes (stickslip.study's table).
  m.def("provenance", [](const stickslip::Parameters& p, const py::object& options, const std::string& command) {
    const std::string text = py::str(py::module_::import("json").attr("dumps")(options));
    return sp::json_to_python(stickslip::provenance_json(p, nlohmann::json::parse(text), command).dump());
  }, py::arg("params"), py::arg("options"), py::arg("command"),
        "The provenance document of the program's outputs (FILE.provenance.json): program, version, commit, command, "
        "parameters, flows and options (any JSON-able object).");
  // The options as the program's provenance records them (options_json).
  const char* options_doc = "The options as the program's provenance records them (a dict).";
  m.def("options_dict", [](const stickslip::RegionsOptions& o) { return sp::json_to_python(stickslip::options_json(o).dump()); }, py::arg("options"), options_doc);
  m.def("options_dict", [](const stickslip::AtlasOptions& o) { return sp::json_to_python(stickslip::options_json(o).dump()); }, py::arg("options"), options_doc);
}
