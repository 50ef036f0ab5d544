// The figures' style as the program's gnuplot figures draw it (cli/plot.hpp): one colour per
// structure and the line code, for stickslip.plot (matplotlib), so that one table serves both.
#include <pybind11/stl.h>

#include <cstdio>

#include "bindings.hpp"
#include "branch_output.hpp"
#include "plot.hpp"
#include "stickslip/atlas.hpp"

namespace stickslip::python {

namespace {

std::string hex(unsigned rgb) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%06x", rgb);
  return buf;
}

// gnuplot's dash types as matplotlib's line styles.
py::object matplotlib_dash(int dt) {
  switch (dt) {
    case 2: return py::str("--");
    case 3: return py::str(":");
    case 4: return py::str("-.");
    case 5: return py::make_tuple(0, py::make_tuple(6, 2, 1.5, 2, 1.5, 2));  // dash-dot-dot
    case 6: return py::make_tuple(0, py::make_tuple(10, 4));                 // long dashes
    default: return py::str("-");
  }
}

}  // namespace

void bind_style(py::module_& m) {
  py::class_<cli::StructureColours>(m, "StructureColours",
      "One colour per structure, the program's (its figures' palette): the paper's structures have fixed colours, any "
      "other one picked by its text; one instance per figure tells apart two of that figure whose picks collide (the "
      "later takes the next free colour), so ask in the order the figure draws.")
      .def(py::init<>())
      .def("line", [](cli::StructureColours& c, const py::handle& s) {
        return c.line(py::isinstance<py::str>(s) ? s.cast<std::string>() : to_structure(s).str());
      }, py::arg("structure"), "'#rrggbb' of a structure's lines (a Structure, or its canonical text)")
      .def("fill", [](cli::StructureColours& c, const std::string& label) { return hex(cli::region_fill(c, label)); }, py::arg("label"),
           "'#rrggbb' of a region map's region labelled '0201, N = 1' (or 'NM')")
      .def("prepare", [](cli::StructureColours& c, const std::vector<std::string>& labels) {
        std::vector<std::string> names;
        for (const std::string& l : labels)
          if (l != "NM") names.push_back(cli::region_colour_name(l));
        c.prepare(names);
      }, py::arg("labels"),
           "Every region label (or structure text) the figure will draw, before its colours are asked: as the program's "
           "region maps do, so that many coexistence and N-fold regions keep distinct colours")
      .def("__repr__", [](const cli::StructureColours&) { return std::string("StructureColours()"); });
  m.def("event_marks", [](const py::handle& what) {
    std::vector<Branch> branches;
    if (py::isinstance<Atlas>(what))
      for (const AtlasBranch& b : what.cast<const Atlas&>().branches) branches.push_back(b.branch);
    else if (py::isinstance<Branch>(what)) branches.push_back(what.cast<Branch>());
    else branches = what.cast<std::vector<Branch>>();
    std::vector<std::pair<double, bool>> out;
    for (const cli::EventMark& e : cli::event_marks(branches)) out.emplace_back(e.value, e.grazing);
    return out;
  }, py::arg("branches"),
        "The event lines of the program's Figs. 12-14 for an Atlas, a Branch or a list of them: (value, grazing) per line, "
        "grazing True for a grazing bifurcation (GB), False for a sliding one (SB).");
  m.def("line_style", [](const std::string& kind) {
    static const std::pair<const char*, cli::LineCode> codes[] = {
        {"stable", cli::LineCode::stable},           {"unstable", cli::LineCode::unstable},
        {"sliding_event", cli::LineCode::sliding_event}, {"grazing_event", cli::LineCode::grazing_event}, {"hopf_event", cli::LineCode::hopf_event},
        {"unit_circle", cli::LineCode::unit_circle}, {"sliding_curve", cli::LineCode::sliding_curve},
        {"grazing_curve", cli::LineCode::grazing_curve}, {"fold_curve", cli::LineCode::fold_curve},
        {"period_doubling_curve", cli::LineCode::period_doubling_curve}, {"neimark_sacker_curve", cli::LineCode::neimark_sacker_curve}};
    std::string allowed;
    for (const auto& [name, code] : codes) {
      if (kind == name) {
        const cli::LineStyle s = cli::line_style(code);
        py::dict d;
        d["linestyle"] = matplotlib_dash(s.dash);
        d["linewidth"] = s.width;
        if (*s.colour) d["color"] = std::string(s.colour);
        return d;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    throw py::value_error("line_style: '" + kind + "' is not a line of the figures; allowed: " + allowed);
  }, py::arg("kind"),
        "The line code of the program's figures for one kind of line, as matplotlib keywords (linestyle, linewidth, and "
        "color where the kind has its own): 'stable', 'unstable', 'sliding_event', 'grazing_event', 'unit_circle', "
        "'sliding_curve', 'grazing_curve', 'fold_curve', 'period_doubling_curve', 'neimark_sacker_curve'.");
  m.def("measure_choice", [](const std::string& name) {
    for (const cli::MeasureChoice& c : cli::measure_choices())
      if (name == c.key) {
        return std::make_pair(std::string(c.key), std::string(c.label));  // the key of Branch.measures, the axis label
      }
    throw py::value_error("measure: '" + name + "' is not an orbit measure; allowed: " + cli::measure_names());
  }, py::arg("name"),
        "An orbit measure as a figure's y quantity (the program's --measure NAME): (the key of Branch.measures, the axis "
        "label); ValueError naming the allowed ones otherwise.");
}

}  // namespace stickslip::python
