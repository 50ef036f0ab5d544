// The Python module's pieces, one per concept of the library (parameters and scenes, structures,
// simulation, solving, continuation, the atlas), each adding its classes and functions to the
// module. Numeric content leaves as numpy arrays; input errors leave as ValueError with the
// library's one-line message.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "stickslip/parameters.hpp"
#include "stickslip/structure.hpp"

namespace stickslip::python {

namespace py = pybind11;

void bind_observer(py::module_& m);
void bind_parameters(py::module_& m);
void bind_structure(py::module_& m);
void bind_simulate(py::module_& m);
void bind_solve(py::module_& m);
void bind_continuation(py::module_& m);
void bind_atlas(py::module_& m);
void bind_regions(py::module_& m);
void bind_self_excited(py::module_& m);
void bind_lyapunov(py::module_& m);
void bind_load(py::module_& m);
void bind_style(py::module_& m);  // the figures' colours and line code (cli/plot.hpp)  // after the classes it returns and Scene
void bind_basins(py::module_& m);

// A structure given as a Structure or as text (parsed: stickslip.ParseError for bad text).
Structure to_structure(const py::handle& value);

// "Name(field=value, ...)" over a bound options class's fields.
std::string fields_repr(const py::handle& self);

// A parameter given by name ("omega", "A0", ...) or as stickslip.Param; ValueError naming the
// name and the allowed ones otherwise.
Param to_param(const py::handle& value, const std::string& what);

// A vector of records (a type registered with PYBIND11_NUMPY_DTYPE) as a structured array (copied).
template <class T>
py::array_t<T> records(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// An enum value given as itself or by its name ("ceres" for SolverKind.ceres); ValueError naming
// `what`, the value and the allowed names otherwise.
template <class E>
E enum_arg(const py::handle& value, const std::string& what) {
  if (py::isinstance<E>(value)) return value.cast<E>();
  const py::dict members = py::type::of<E>().attr("__members__");
  if (py::isinstance<py::str>(value) && members.contains(value)) return members[value].template cast<E>();
  std::string allowed;
  for (const auto& [key, v] : members) allowed += (allowed.empty() ? "" : ", ") + std::string(py::str(key));
  throw py::value_error(what + " " + std::string(py::repr(value)) + " is not allowed; allowed: " + allowed);
}

// A JSON text as Python objects (json.loads): to_dict() is the CLI's --json document.
py::object json_to_python(const std::string& text);

// The writable fields of a bound class (its properties with a setter), in definition order.
std::vector<std::string> field_names(const py::handle& cls);
// "field 'x' of T: ..." checks for keyword_init: TypeError naming the key and the allowed fields.
void check_field(const py::handle& cls, const std::string& name);

// Adds a keyword constructor, a repr and is_valid() to an options class: Options(tolerance=1e-10, ...) sets the fields
// named (TypeError, with the allowed names, for a field it does not have). Values are checked
// when the options are used (their is_valid), as in C++.
template <class T>
void keyword_init(py::class_<T>& c) {
  c.def(py::init([](const py::kwargs& kw) {
          py::object self = py::cast(T{});
          for (const auto& [key, value] : kw) {
            check_field(py::type::of(self), py::str(key));
            py::setattr(self, key, value);
          }
          return self.cast<T>();
        }),
        "Options with their documented defaults; keyword arguments set the fields they name.");
  c.def("__repr__", [](const py::object& self) { return fields_repr(self); });
  c.def("is_valid", [](const T& o) {
    std::string why;
    return o.is_valid(&why) ? std::string() : why;
  }, "'' when the options are valid, else why not (one line).");
}

}  // namespace stickslip::python
