// basins: the basins of attraction of a one-mass scene (solvers/stickslip/basins.hpp); the label
// grid as a numpy array.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "output.hpp"
#include "stickslip/basins.hpp"

namespace stickslip::python {

namespace {

std::string attractor_repr(const Attractor& a) {
  return "Attractor(" + a.name + (a.confirmed ? "" : ", unconfirmed") + ", " + std::to_string(a.count) + " starts, " +
         cli::fixed(100 * a.fraction, 2) + "%)";
}

BasinAxis axis_of(const std::string& name, const std::pair<double, double>& range, int cells) {
  return BasinAxis{parse_initial_coordinate(name), range.first, range.second, cells};
}

}  // namespace

void bind_basins(py::module_& m) {
  py::class_<Attractor>(m, "Attractor", "An attractor of a basin map: its steady state, what solve found from its switching points, its share of the starts.")
      .def_readonly("name", &Attractor::name, "e.g. '(20)^2, N = 1', 'NM', 'stuck'")
      .def_readonly("structure", &Attractor::structure, "canonical structure text ('' unless periodic)")
      .def_readonly("steady", &Attractor::steady, "the SteadyState of the first start that reached it")
      .def_readonly("confirmed", &Attractor::confirmed, "solve, from the simulated switching points, converged to it: admissible and stable")
      .def_readonly("confirmation", &Attractor::confirmation, "what solve found (one line)")
      .def_readonly("orbit", &Attractor::orbit, "the solved Orbit")
      .def_readonly("count", &Attractor::count, "starts that reach it")
      .def_readonly("fraction", &Attractor::fraction, "count / all starts")
      .def("__repr__", &attractor_repr);
  py::class_<BasinMap>(m, "BasinMap", "A basin map: labels (ny, nx) int32 (an index into attractors, -1 unsettled), the attractors, the cell centres x and y.")
      .def_property_readonly("labels", [](const BasinMap& b) {
        return py::array_t<std::int32_t>({static_cast<py::ssize_t>(b.y.cells), static_cast<py::ssize_t>(b.x.cells)}, b.labels.data());
      }, "labels[j, i]: the attractor of the start (x[i], y[j]), -1 where it did not settle; shape (ny, nx) int32")
      .def_property_readonly("x", [](const BasinMap& b) {
        std::vector<double> v;
        for (int i = 0; i < b.x.cells; ++i) v.push_back(b.x.value(i));
        return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
      }, "the cells' centres in x, shape (nx,)")
      .def_property_readonly("y", [](const BasinMap& b) {
        std::vector<double> v;
        for (int j = 0; j < b.y.cells; ++j) v.push_back(b.y.value(j));
        return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
      }, "the cells' centres in y, shape (ny,)")
      .def_readonly("attractors", &BasinMap::attractors, "list of Attractor, confirmed first, each by count")
      .def_readonly("unsettled", &BasinMap::unsettled, "starts that did not settle")
      .def_readonly("unsettled_fraction", &BasinMap::unsettled_fraction, "their share")
      .def_readonly("time_ms", &BasinMap::time_ms, "wall time")
      .def("__repr__", [](const BasinMap& b) {
        std::string s = "BasinMap(" + std::to_string(b.x.cells) + "x" + std::to_string(b.y.cells) + " over " +
                        initial_coordinate_name(b.x.coordinate) + ", " + initial_coordinate_name(b.y.coordinate) + ": ";
        for (const Attractor& a : b.attractors) s += attractor_repr(a) + ", ";
        return s + "unsettled " + cli::fixed(100 * b.unsettled_fraction, 2) + "%)";
      });
  m.def("basins", [](const Parameters& p, const std::string& x, const std::string& y, std::pair<double, double> xrange,
                     std::pair<double, double> yrange, std::pair<int, int> grid, const std::optional<State>& base, int threads,
                     double periods) {
    BasinsOptions o;
    o.x = axis_of(x, xrange, grid.first);
    o.y = axis_of(y, yrange, grid.second);
    o.base = base.value_or(State{0.0, p.V, 0.0});
    o.threads = threads;
    o.periods = periods;
    py::gil_scoped_release release;
    return basins(p, o);
  }, py::arg("params"), py::arg("x") = "x0", py::arg("y") = "phase0", py::arg("xrange"), py::arg("yrange"),
        py::arg("grid") = std::pair<int, int>{200, 200}, py::arg("base") = py::none(), py::arg("threads") = 0,
        py::arg("periods") = BasinsOptions{}.periods,
        "The basins of attraction over two initial coordinates (x0, y0, phase0) of a forced one-mass scene: a grid "
        "(nx, ny) of starts at the cells' centres, each simulated until settled and labelled by its attractor, each "
        "attractor confirmed by solving its structure from the simulated switching points. `base` gives the third "
        "coordinate (default x = 0, y = V, phase = 0). ValueError for bad input.");
}

}  // namespace stickslip::python
