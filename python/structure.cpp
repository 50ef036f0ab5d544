// Structure: a mapping structure's text, maps and rotations (the paper's notation).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <functional>

#include "bindings.hpp"
#include "stickslip/structure.hpp"

namespace stickslip::python {

Structure to_structure(const py::handle& value) {
  if (py::isinstance<Structure>(value)) return value.cast<Structure>();
  if (py::isinstance<py::str>(value)) return Structure::parse(value.cast<std::string>());
  throw py::type_error("a structure must be a stickslip.Structure or its text (e.g. '(02)^2 01'), not " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

void bind_structure(py::module_& m) {
  py::class_<Structure>(m, "Structure",
      "A mapping structure (Eq. 54): the maps of one period in application order (0 stick, 1 flight above the belt "
      "speed, 2 flight below) and the number N of excitation periods after which the orbit closes. In the paper's "
      "notation the rightmost map is applied first: '201' applies P1, then P0, then P2.\n\n"
      "Structure('(02)^2 01', periods=1) parses (stickslip.ParseError, a ValueError, with .text and .column). "
      "== is equality up to rotation with the same N.")
      .def(py::init(&Structure::parse), py::arg("text"), py::arg("periods") = 1)
      .def_static("parse", &Structure::parse, py::arg("text"), py::arg("periods") = 1, "Structure(text, periods).")
      .def_static("from_maps", &Structure::from_maps, py::arg("maps"), py::arg("periods") = 1,
                  "From maps in application order (each 0, 1 or 2); ValueError for an impossible word.")
      .def_property_readonly("maps", [](const Structure& s) {
        return py::array_t<int>(static_cast<py::ssize_t>(s.size()), s.maps().data());
      }, "The maps in application order (int array).")
      .def_property_readonly("periods", &Structure::periods, "N")
      .def("__len__", &Structure::size)
      .def("with_periods", &Structure::with_periods, py::arg("periods"), "The same word with N = periods.")
      .def("word", &Structure::word, "This rotation in the paper's order, uncompressed ('020201').")
      .def("str", &Structure::str, "The canonical rotation in compressed notation ('(02)^2 01').")
      .def("describe", &Structure::describe, "'2(01)^2, N = 1'")
      .def("canonical", &Structure::canonical, "The canonical rotation as a Structure.")
      .def("canonical_offset", &Structure::canonical_offset, "Where the canonical rotation starts in this one (maps).")
      .def("rotated", &Structure::rotated, py::arg("offset"), "The rotation starting at map `offset` of this one.")
      .def("rotations", &Structure::rotations, "The distinct rotations.")
      .def("same_rotation", &Structure::same_rotation, "Equal maps in the same order, and the same N.")
      .def("is_grazing", &Structure::is_grazing, "Has a junction P1 P1 or P2 P2 (exists only at a grazing).")
      .def("count", &Structure::count, py::arg("map"), "How many of the maps are `map`.")
      .def("has_stick", &Structure::has_stick, "Whether a map is P0.")
      .def("__eq__", [](const Structure& a, const Structure& b) { return a == b; })
      .def("__hash__", [](const Structure& s) { return std::hash<std::string>{}(s.str()) ^ std::hash<int>{}(s.periods()); })
      .def("__str__", &Structure::str)
      .def("__repr__", [](const Structure& s) {
        return "Structure('" + s.str() + "'" + (s.periods() != 1 ? ", periods=" + std::to_string(s.periods()) : "") + ")";
      });
}

}  // namespace stickslip::python
