// map_regions (regions): the event curves in two parameters and the labelled region map (the
// paper's Figs. 15 and 16); the curves' points, the codimension-two points and a grid of labels
// as numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>

#include "bindings.hpp"
#include "observer.hpp"
#include "output.hpp"
#include "stickslip/provenance.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/region_io.hpp"
#include "stickslip/scene.hpp"

namespace stickslip::python {

namespace {

// (k, 2) float array of (x, y) pairs.
template <class Range, class XY>
py::array_t<double> xy_array(const Range& r, XY xy) {
  py::array_t<double> a({static_cast<py::ssize_t>(std::size(r)), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  py::ssize_t i = 0;
  for (const auto& e : r) {
    const std::array<double, 2> p = xy(e);
    w(i, 0) = p[0];
    w(i++, 1) = p[1];
  }
  return a;
}

py::array_t<double> doubles(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// The map's labels at the centres of an nx x ny grid over the window (even in log coordinates
// where the axis is; the cells of `stickslip regions --plot`).
struct LabelGrid {
  std::vector<double> x, y;
  std::vector<std::int32_t> index;  // ny x nx, row-major: names[index], -1 where undecided
  std::vector<std::string> names;   // "S", "S1 or S2" where stable orbits coexist, "NM"
};

LabelGrid label_grid(const RegionMap& m, int nx, int ny) {
  if (nx < 1 || ny < 1 || nx > 10000 || ny > 10000)
    throw py::value_error("RegionMap.grid: nx = " + std::to_string(nx) + ", ny = " + std::to_string(ny) +
                          " must be in [1, 10000]");
  const Window& w = m.window;
  auto at = [](double a, double b, double f, bool log) { return log ? a * std::pow(b / a, f) : a + f * (b - a); };
  LabelGrid g;
  for (int i = 0; i < nx; ++i) g.x.push_back(at(w.x0, w.x1, (i + 0.5) / nx, w.log_x()));
  for (int j = 0; j < ny; ++j) g.y.push_back(at(w.y0, w.y1, (j + 0.5) / ny, w.log_y()));
  std::map<std::string, std::int32_t> code;
  py::gil_scoped_release release;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::vector<std::string> set = m.structures_at(g.x[i], g.y[j]);
      if (set.empty()) {
        g.index.push_back(-1);
        continue;
      }
      std::string key;
      for (const std::string& l : set) key += (key.empty() ? "" : " or ") + l;
      const auto [it, added] = code.emplace(key, static_cast<std::int32_t>(g.names.size()));
      if (added) g.names.push_back(key);
      g.index.push_back(it->second);
    }
  return g;
}

void bind_curve_options(py::module_& m) {
  py::class_<EventCurveOptions> c(m, "EventCurveOptions",
      "Options of the event curves' continuation (event_curve.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_readwrite("initial_step", &EventCurveOptions::initial_step, "in (log-)scaled units (0.02)")
      .def_readwrite("min_step", &EventCurveOptions::min_step, "(1e-7)")
      .def_readwrite("max_step", &EventCurveOptions::max_step, "(0.05)")
      .def_readwrite("max_angle", &EventCurveOptions::max_angle, "radians between consecutive tangents (0.2)")
      .def_readwrite("tolerance", &EventCurveOptions::tolerance, "residual of the curve points; codimension-two points to this (1e-10)")
      .def_readwrite("max_points", &EventCurveOptions::max_points, "per direction (4000)")
      .def_readwrite("max_corrector_iterations", &EventCurveOptions::max_corrector_iterations, "(10)")
      .def_readwrite("target_iterations", &EventCurveOptions::target_iterations, "fewer grow the step, more shrink it (3)");
  py::class_<RegionsOptions> r(m, "RegionsOptions",
      "Options of regions() (regions.hpp) besides the window, which regions() sets; keyword arguments set fields.");
  keyword_init(r);
  r.def_readwrite("lines", &RegionsOptions::lines, "atlases along y = const, besides the scene's own y and the two edges (12)")
      .def_readwrite("columns", &RegionsOptions::columns, "atlases along x = const, which seed curves crossing no line (12)")
      .def_readwrite("scene_line", &RegionsOptions::scene_line, "include the line through the scene's own y (True)")
      .def_readwrite("atlas", &RegionsOptions::atlas, "AtlasOptions of every line and column (param and range set by the map)")
      .def_readwrite("curves", &RegionsOptions::curves, "EventCurveOptions")
      .def_readwrite("check_points", &RegionsOptions::check_points, "random points simulated and compared with the map (0: none)")
      .def_readwrite("seed", &RegionsOptions::seed, "of the random check points (1)");
}

void bind_curves(py::module_& m) {
  py::enum_<CurveEndCause>(m, "CurveEndCause", "Why a direction of an event curve ended.")
      .value("window", CurveEndCause::window)
      .value("codim2", CurveEndCause::codim2)
      .value("inadmissible_side", CurveEndCause::inadmissible_side)
      .value("min_step", CurveEndCause::min_step)
      .value("point_limit", CurveEndCause::point_limit)
      .value("observer", CurveEndCause::observer);
  py::class_<Codim2Point>(m, "Codim2Point", "A codimension-two point: where a second event meets a curve's own.")
      .def_readonly("x", &Codim2Point::x, "where (x)")
      .def_readonly("y", &Codim2Point::y, "where (y)")
      .def_readonly("first", &Codim2Point::first, "the curve's event (EventKind)")
      .def_readonly("second", &Codim2Point::second, "the event that meets it (EventKind)")
      .def_readonly("detail", &Codim2Point::detail, "what meets what (one line)")
      .def_readonly("bracket", &Codim2Point::bracket, "distance in the parameters between the final bracket's sides")
      .def_readonly("fired", &Codim2Point::fired, "how many watched functions vanished here together")
      .def("clean", &Codim2Point::clean, py::arg("tolerance"), "located to the tolerance with one event met")
      .def("__repr__", [](const Codim2Point& p) {
        return "Codim2Point(" + std::string(event_kind_name(p.first)) + " meets " + std::string(event_kind_name(p.second)) +
               " at (" + cli::num(p.x, 12) + ", " + cli::num(p.y, 12) + "))";
      });
  py::class_<EventCurve>(m, "EventCurve",
      "The curve in the window's two parameters along which one event of `structure` happens: the boundary "
      "between `structure` and `beyond` (None: NM where `beyond_no_contact`, else not named).")
      .def_readonly("kind", &EventCurve::kind, "the event (EventKind)")
      .def_readonly("detail", &EventCurve::detail, "the event function's description")
      .def_readonly("structure", &EventCurve::structure, "the structure whose equations are continued")
      .def_readonly("beyond", &EventCurve::beyond, "the Structure on the other side, or None (then NM or not named)")
      .def_readonly("beyond_no_contact", &EventCurve::beyond_no_contact,
                    "with no structure beyond: whether it is NM (checked: the lone flight's domain has an orbit off y = V there)")
      .def_property_readonly("beyond_text", &EventCurve::beyond_text, "the structure beyond, 'NM' or 'not named'")
      .def_property_readonly("points", [](const EventCurve& c) { return xy_array(c.points, [](const auto& p) { return p; }); },
                             "(x, y) in order along the curve, shape (k, 2) float64")
      .def_readonly("orbits", &EventCurve::orbits, "the orbit (unknowns of structure) at each point, a list of k float arrays")
      .def_readonly("codim2", &EventCurve::codim2, "its codimension-two points (list of Codim2Point)")
      .def_property_readonly("ends", [](const EventCurve& c) { return std::vector<std::string>{c.ends[0], c.ends[1]}; },
                             "why each direction stopped (two lines)")
      .def_property_readonly("end_causes", [](const EventCurve& c) {
        return std::vector<CurveEndCause>{c.end_causes[0], c.end_causes[1]};
      }, "why each direction stopped (two CurveEndCause)")
      .def_readonly("parent", &EventCurve::parent, "the curve whose codimension-two point it started from, or -1 (an atlas's event)")
      .def_readonly("meeting", &EventCurve::meeting, "that point's index in curves[parent].codim2")
      .def("__len__", [](const EventCurve& c) { return c.points.size(); })
      .def("__repr__", [](const EventCurve& c) {
        return "EventCurve(" + std::string(event_kind_name(c.kind)) + " between " + c.structure.str() + " and " +
               c.beyond_text() + ", " + std::to_string(c.points.size()) + " points)";
      });
}

void bind_map_parts(py::module_& m) {
  py::class_<Window>(m, "Window", "The map's window: parameters x and y over [x0, x1] x [y0, y1] (log axes where positive).")
      .def_property_readonly("x", [](const Window& w) { return std::string(param_name(w.x)); }, "the horizontal parameter's name")
      .def_property_readonly("y", [](const Window& w) { return std::string(param_name(w.y)); }, "the vertical parameter's name")
      .def_readonly("x0", &Window::x0, "x's lower end")
      .def_readonly("x1", &Window::x1, "x's upper end")
      .def_readonly("y0", &Window::y0, "y's lower end")
      .def_readonly("y1", &Window::y1, "y's upper end")
      .def_property_readonly("log_x", &Window::log_x, "Whether x is mapped on a log axis (x0 > 0).")
      .def_property_readonly("log_y", &Window::log_y, "Whether y is mapped on a log axis (y0 > 0).")
      .def("__repr__", [](const Window& w) {
        return "Window(" + std::string(param_name(w.x)) + " in [" + cli::num(w.x0) + ", " + cli::num(w.x1) + "], " +
               std::string(param_name(w.y)) + " in [" + cli::num(w.y0) + ", " + cli::num(w.y1) + "])";
      });
  py::class_<RegionLabel>(m, "RegionLabel", "A region's structure (canonical text, or 'NM') at a point of an atlas line.")
      .def_readonly("structure", &RegionLabel::structure, "canonical text with N ('201, N = 1'), or 'NM'")
      .def_readonly("x", &RegionLabel::x, "where on the line")
      .def_readonly("y", &RegionLabel::y, "the line's y")
      .def("__repr__", [](const RegionLabel& l) {
        return "RegionLabel(" + l.structure + " at (" + cli::num(l.x, 8) + ", " + cli::num(l.y, 8) + "))";
      });
  py::class_<CheckResult::Disagreement>(m, "CheckDisagreement", "A check point where the simulator saw another motion.")
      .def_readonly("x", &CheckResult::Disagreement::x, "where (x)")
      .def_readonly("y", &CheckResult::Disagreement::y, "where (y)")
      .def_readonly("predicted", &CheckResult::Disagreement::predicted, "the map's label")
      .def_readonly("simulated", &CheckResult::Disagreement::simulated, "the simulated steady state")
      .def_readonly("explanation", &CheckResult::Disagreement::explanation, "coexistence, unsettled transient, period doubling, not settled, or unexplained, with detail")
      .def("__repr__", [](const CheckResult::Disagreement& d) {
        return "CheckDisagreement(at (" + cli::num(d.x, 8) + ", " + cli::num(d.y, 8) + "): map " + d.predicted + ", simulated " + d.simulated + ")";
      });
  py::class_<CheckResult>(m, "CheckResult", "The check against the simulator at random points (options.check_points).")
      .def_readonly("points", &CheckResult::points, "random points simulated")
      .def_readonly("agree", &CheckResult::agree, "of them, where the simulator saw the map's label")
      .def_readonly("disagreements", &CheckResult::disagreements, "list of CheckDisagreement")
      .def_property_readonly("rate", &CheckResult::rate, "agree / points")
      .def("__repr__", [](const CheckResult& c) {
        return "CheckResult(" + std::to_string(c.agree) + " of " + std::to_string(c.points) + " points agree, " +
               std::to_string(c.disagreements.size()) + " disagreements)";
      });
  py::class_<LabelGrid>(m, "LabelGrid",
      "The map's labels on a grid: x (nx,) and y (ny,) the cell centres, index (ny, nx) int32 into names "
      "(-1 where the curves do not decide), names the labels ('S', 'S1 or S2' where stable orbits coexist, 'NM').")
      .def_property_readonly("x", [](const LabelGrid& g) { return doubles(g.x); }, "cell centres in x, shape (nx,) float64")
      .def_property_readonly("y", [](const LabelGrid& g) { return doubles(g.y); }, "cell centres in y, shape (ny,) float64")
      .def_property_readonly("index", [](const LabelGrid& g) {
        return py::array_t<std::int32_t>({static_cast<py::ssize_t>(g.y.size()), static_cast<py::ssize_t>(g.x.size())},
                                         g.index.data());
      }, "index[j, i]: the label of cell (x[i], y[j]) in names, -1 where undecided; shape (ny, nx) int32")
      .def_readonly("names", &LabelGrid::names, "the labels index refers to")
      .def("__repr__", [](const LabelGrid& g) {
        return "LabelGrid(" + std::to_string(g.x.size()) + " x " + std::to_string(g.y.size()) + " cells, " + std::to_string(g.names.size()) + " labels)";
      });
}

void bind_region_map(py::module_& m) {
  py::enum_<RegionMapEnd>(m, "RegionMapEnd", "Whether a region map ran to its end or was stopped by its observer.")
      .value("complete", RegionMapEnd::complete)
      .value("stopped", RegionMapEnd::stopped);
  py::class_<RegionMap>(m, "RegionMap",
      "The region map: the event curves (each with its points as a (k, 2) array), the labels found on the atlas "
      "lines, the lines' atlases, the check. structures_at(x, y) and grid(nx, ny) label any point.")
      .def_readonly("window", &RegionMap::window, "the Window mapped")
      .def_readonly("end", &RegionMap::end, "RegionMapEnd.stopped when progress returned 'stop' (what was found is kept)")
      .def_readonly("params", &RegionMap::params, "the scene's parameters (x and y vary)")
      .def_readonly("curves", &RegionMap::curves, "list of EventCurve")
      .def_readonly("bifurcations", &RegionMap::bifurcations,
                    "the curves of local bifurcations (fold, period-doubling, neimark-sacker: EventCurve.kind), a list of "
                    "EventCurve; drawn as boundaries, the labels do not swap across them")
      .def_readonly("labels", &RegionMap::labels, "list of RegionLabel")
      .def_property_readonly("line_values", [](const RegionMap& r) { return doubles(r.line_values); }, "the y of each atlas line, shape (lines,)")
      .def_readonly("lines", &RegionMap::lines, "each line's Atlas (in x)")
      .def_property_readonly("column_values", [](const RegionMap& r) { return doubles(r.column_values); }, "the x of each atlas column")
      .def_property_readonly("codim2", [](const RegionMap& r) {
        std::vector<std::array<double, 2>> p;
        for (const EventCurve& c : r.curves)
          for (const Codim2Point& q : c.codim2) p.push_back({q.x, q.y});
        return xy_array(p, [](const auto& q) { return q; });
      }, "every curve's codimension-two points in curve order, shape (k, 2) float64")
      .def_readonly("check", &RegionMap::check, "CheckResult, or None without check_points")
      .def_readonly("time_ms", &RegionMap::time_ms, "wall-clock time of the run")
      .def("structures_at", &RegionMap::structures_at, py::arg("x"), py::arg("y"),
           "The stable structures at (x, y) (several where orbits coexist), ['NM'] when none, [] when undecided.")
      .def("grid", &label_grid, py::arg("nx") = 200, py::arg("ny") = 140,
           "The labels at the centres of an nx x ny grid of cells over the window (a LabelGrid; the cells of the CLI's --plot).")
      .def("to_dict", [](const RegionMap& r) { return json_to_python(region_map_json(r).dump()); },
           "The JSON of `stickslip regions --json` (without its provenance).")
      .def("__repr__", [](const RegionMap& r) {
        return "RegionMap(" + std::string(param_name(r.window.x)) + " x " + std::string(param_name(r.window.y)) + ", " +
               std::to_string(r.curves.size()) + " curves, " + std::to_string(r.labels.size()) + " labels, " +
               (r.end == RegionMapEnd::complete ? "complete" : "stopped") + ")";
      });
}

// The window's checks the program makes before map_regions (its own is_valid has the rest).
void check_window(Param x, Param y, const RegionsOptions& o) {
  if (x != y && overlaps(x, y))
    throw py::value_error("regions: --x " + std::string(param_name(x)) + " and --y " + std::string(param_name(y)) +
                          " set the same parameter (b sets b1 = b and b2 = -b); choose two independent ones");
  if (o.lines == 0 && o.columns == 0)
    throw py::value_error("regions: --lines 0 and --columns 0 leave nothing to map: the curves are seeded from atlases "
                          "along lines and columns; give at least one");
}

}  // namespace

void bind_regions(py::module_& m) {
  bind_curve_options(m);
  bind_curves(m);
  bind_map_parts(m);
  bind_region_map(m);
  auto run = [](const Parameters& p, std::pair<double, double> xrange, std::pair<double, double> yrange,
                const py::object& x, const py::object& y, const RegionsOptions& o, const py::object& progress) {
    RegionsOptions options = o;
    options.window = Window{to_param(x, "x"), to_param(y, "y"), xrange.first, xrange.second, yrange.first, yrange.second};
    check_window(options.window.x, options.window.y, options);
    return run_watched(options, progress, [&](const RegionsOptions& watched) { return map_regions(p, watched); });
  };
  const char* doc =
      "The regions of (x, y) over xrange = (x0, x1) and yrange = (y0, y1) (log axes where a range is positive) in which each structure is "
      "the stable periodic motion, and the event curves between them, continued in the two parameters (regions.hpp; "
      "`stickslip regions`). x and y are parameter names ('omega', 'A0', 'b', ...). The GIL is released; "
      "progress(ProgressReport) may return 'stop' (the map keeps what it found, end == RegionMapEnd.stopped); Ctrl-C "
      "raises KeyboardInterrupt. ValueError for bad parameters, window or options.";
  m.def("regions", run, py::arg("params"), py::arg("xrange"), py::arg("yrange"), py::arg("x") = "omega", py::arg("y") = "A0",
        py::arg_v("options", RegionsOptions{}, "RegionsOptions()"), py::arg("progress") = py::none(), doc);
  m.def("map_regions", run, py::arg("params"), py::arg("xrange"), py::arg("yrange"), py::arg("x") = "omega", py::arg("y") = "A0",
        py::arg_v("options", RegionsOptions{}, "RegionsOptions()"), py::arg("progress") = py::none(),
        "The C++ name of regions().");
}

}  // namespace stickslip::python
