// load(): a branch, atlas or region map the program wrote (--json) read back into the result
// classes; restarts from a labelled point; a scene's run tables ([continue], [atlas], [regions])
// as the program reads them (run.hpp).
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>

#include "bindings.hpp"
#include "observer.hpp"
#include "stickslip/atlas.hpp"
#include "stickslip/branch_io.hpp"
#include "stickslip/equation_system.hpp"
#include "stickslip/error.hpp"
#include "stickslip/number_text.hpp"
#include "stickslip/regions.hpp"
#include "stickslip/switching.hpp"
#include "stickslip/run.hpp"
#include "stickslip/scene.hpp"

namespace stickslip::python {

namespace {

using nlohmann::json;

template <class E, class F>
E by_name(const std::string& name, std::initializer_list<E> all, F name_of, const std::string& what) {
  for (E e : all)
    if (std::string(name_of(e)) == name) return e;
  throw InputError(what + " '" + name + "' is not one this program writes");
}

std::optional<Structure> next_of(const json& e) {
  const json n = e.value("next_structure", json());
  return n.is_string() && n != "NM" ? std::optional<Structure>(Structure::parse(n.get<std::string>())) : std::nullopt;
}

Cascade cascade_from_json(const json& j) {
  Cascade c;
  c.first = Structure::parse(j.at("first").get<std::string>(), j.at("first_periods").get<int>());
  for (const json& d : j.at("doublings"))
    c.doublings.push_back({Structure::parse(d.at("structure").get<std::string>(), d.at("periods").get<int>()), d.at("value").get<double>(),
                           d.at("bracket").get<double>(), d.at("on_own_branch").get<bool>()});
  for (const json& r : j.at("feigenbaum_ratios")) c.ratios.push_back(r.at("delta").get<double>()), c.ratio_errors.push_back(r.at("error").get<double>());
  c.end = by_name(j.at("end").get<std::string>(),
                  {CascadeEnd::depth_limit, CascadeEnd::window, CascadeEnd::step_limit, CascadeEnd::branch_limit, CascadeEnd::not_found, CascadeEnd::ended},
                  cascade_end_name, "cascade end");
  c.left = j.at("left").get<std::string>();
  c.why = j.at("why").get<std::string>();
  return c;
}

Atlas atlas_from_json(const json& doc) {
  Atlas a;
  a.param = param_from_name(doc.at("param").get<std::string>()).value();
  a.from = doc.at("range").at(0).get<double>();
  a.to = doc.at("range").at(1).get<double>();
  a.params = parameters_from_json(doc.at("parameters"), doc.at("flows"));
  for (const json& b : doc.at("branches")) a.branches.push_back({branch_from_json(b, doc), b.value("origin", std::string())});
  for (const json& e : doc.at("events")) {
    Event ev;
    ev.kind = event_kind_from_name(e.at("event").get<std::string>()).value_or(EventKind::range_end);
    ev.value = e.at("value").get<double>();
    ev.next = next_of(e);
    ev.detail = e.value("detail", std::string());
    a.events.push_back(ev);
  }
  for (const json& u : doc.value("unresolved", json::array()))
    a.unresolved.push_back({u.at("low").get<double>(), u.at("high").get<double>(),
                            by_name(u.at("kind").get<std::string>(),
                                    {UnresolvedKind::long_words, UnresolvedKind::unsettled, UnresolvedKind::stuck,
                                     UnresolvedKind::unfollowed, UnresolvedKind::unsampled},
                                    unresolved_kind_name, "unresolved kind"),
                            u.value("what", std::string()), u.value("evidence", std::string())});
  for (const json& n : doc.value("no_contact", json::array())) a.no_contact.emplace_back(n.at(0).get<double>(), n.at(1).get<double>());
  for (const json& c : doc.value("cascades", json::array())) a.cascades.push_back(cascade_from_json(c));
  a.notes = doc.value("notes", std::vector<std::string>{});
  const std::string end = doc.value("end", std::string("complete"));
  a.end = end == "stopped" ? AtlasEnd::stopped : end == "branch_limit" || end == "branch-limit" ? AtlasEnd::branch_limit : AtlasEnd::complete;
  a.time_ms = doc.value("time_ms", 0.0);
  a.simulations = doc.value("simulations", 0);
  a.simulated_periods = doc.value("simulated_periods", 0.0);
  return a;
}

// The curves and labels of a region map (its atlas lines are not written: structures_at() and
// grid() of a loaded map are undecided everywhere); each curve's structure with N = 1.
RegionMap region_map_from_json(const json& doc) {
  RegionMap m;
  m.window = Window{param_from_name(doc.at("x").get<std::string>()).value(), param_from_name(doc.at("y").get<std::string>()).value(),
                    doc.at("window").at("x").at(0).get<double>(), doc.at("window").at("x").at(1).get<double>(),
                    doc.at("window").at("y").at(0).get<double>(), doc.at("window").at("y").at(1).get<double>()};
  if (doc.contains("provenance") && doc["provenance"].contains("parameters"))
    m.params = parameters_from_json(doc["provenance"]["parameters"], doc["provenance"].at("flows"));
  for (const json& c : doc.at("curves")) {
    EventCurve curve;
    curve.kind = event_kind_from_name(c.at("event").get<std::string>()).value_or(EventKind::range_end);
    curve.detail = c.value("detail", std::string());
    curve.structure = Structure::parse(c.at("between").at(0).get<std::string>());
    const std::string beyond = c.at("between").at(1).get<std::string>();
    if (beyond == "NM") curve.beyond_no_contact = true;
    else if (beyond != "not named") curve.beyond = Structure::parse(beyond);
    for (const json& p : c.at("points")) curve.points.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    for (int i = 0; i < 2 && i < static_cast<int>(c.value("ends", json::array()).size()); ++i) curve.ends[i] = c["ends"][i].get<std::string>();
    m.curves.push_back(std::move(curve));
  }
  for (const json& l : doc.at("regions"))
    m.labels.push_back({l.at("structure").get<std::string>(), l.at("label_at").at(0).get<double>(), l.at("label_at").at(1).get<double>(), {}});
  if (doc.contains("check")) {
    CheckResult c;
    c.points = doc["check"].value("points", 0);
    c.agree = doc["check"].value("agree", 0);
    for (const json& d : doc["check"].value("disagreements", json::array()))
      c.disagreements.push_back({d.at("at").at(0).get<double>(), d.at("at").at(1).get<double>(), d.value("predicted", std::string()),
                                 d.value("simulated", std::string()), d.value("explanation", std::string())});
    m.check = c;
  }
  m.time_ms = doc.value("time_ms", 0.0);
  return m;
}

json read_document(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError("load " + path + ": " + (std::filesystem::exists(path) ? "is not a regular file" : "no such file"));
  std::ifstream in(path);
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    throw InputError("load " + path + ": not a JSON document (load reads what continue, atlas and regions write with --json)");
  }
}

py::object load(const std::string& path) {
  const json doc = read_document(path);
  try {
    if (doc.is_object() && doc.contains("curves") && doc.contains("window")) return py::cast(region_map_from_json(doc));
    if (doc.is_object() && doc.contains("branches")) return py::cast(atlas_from_json(doc));
    if (doc.is_object() && doc.contains("labels") && doc.contains("points")) return py::cast(branch_from_json(doc, doc));
  } catch (const json::exception& e) {
    throw InputError("load " + path + ": not an output of this program (" + std::string(e.what()) + ")");
  } catch (const std::bad_optional_access&) {
    throw InputError("load " + path + ": names a parameter or slip law this program does not know");
  } catch (const InputError& e) {
    throw InputError("load " + path + ": " + e.what());
  }
  throw InputError("load " + path + ": neither a branch (continue --json), an atlas (atlas --json) nor a region map (regions --json)");
}

void bind_runs(py::module_& m) {
  py::class_<ContinueRun>(m, "ContinueRun", "What `continue` runs on a scene: its structure, parameters, options and seed (run.hpp).")
      .def_readonly("structure", &ContinueRun::structure, "[orbit] structure and periods")
      .def_readonly("params", &ContinueRun::params, "the Parameters at the start")
      .def_readonly("options", &ContinueRun::options, "ContinuationOptions: [continue], the defaults elsewhere")
      .def_readonly("seed", &ContinueRun::seed, "SolveOptions of the seed ([orbit] guess, the solver)")
      .def_property_readonly("start", [](const ContinueRun& r) { return r.params.get(r.options.param); }, "the continued parameter's start value")
      .def("__repr__", [](const ContinueRun& r) {
        return "ContinueRun(" + r.structure.str() + ", " + std::string(param_name(r.options.param)) + " from " +
               number_text(r.params.get(r.options.param), 12) + ")";
      });
  py::class_<AtlasRun>(m, "AtlasRun", "What `atlas` runs on a scene: parameters, range and options of [atlas] (run.hpp).")
      .def_readonly("params", &AtlasRun::params, "the scene's Parameters")
      .def_readonly("range", &AtlasRun::range, "(low, high) of [atlas] from and to")
      .def_readonly("options", &AtlasRun::options, "AtlasOptions: [atlas], the defaults elsewhere")
      .def_readonly("start", &AtlasRun::start, "the start Structure, or None")
      .def("__repr__", [](const AtlasRun& r) {
        return "AtlasRun(" + std::string(param_name(r.options.param)) + " in [" + number_text(r.range.first, 12) + ", " +
               number_text(r.range.second, 12) + "])";
      });
  py::class_<RegionsRun>(m, "RegionsRun", "What `regions` runs on a scene: parameters, window and options of [regions] (run.hpp).")
      .def_readonly("params", &RegionsRun::params, "the scene's Parameters")
      .def_readonly("options", &RegionsRun::options, "RegionsOptions: [regions], the defaults elsewhere")
      .def_property_readonly("x", [](const RegionsRun& r) { return std::string(param_name(r.options.window.x)); }, "the horizontal parameter")
      .def_property_readonly("y", [](const RegionsRun& r) { return std::string(param_name(r.options.window.y)); }, "the vertical parameter")
      .def_property_readonly("xrange", [](const RegionsRun& r) { return std::pair{r.options.window.x0, r.options.window.x1}; }, "(x0, x1)")
      .def_property_readonly("yrange", [](const RegionsRun& r) { return std::pair{r.options.window.y0, r.options.window.y1}; }, "(y0, y1)")
      .def("__repr__", [](const RegionsRun& r) {
        const Window& w = r.options.window;
        return "RegionsRun(" + std::string(param_name(w.x)) + " in [" + number_text(w.x0, 12) + ", " + number_text(w.x1, 12) + "], " +
               std::string(param_name(w.y)) + " in [" + number_text(w.y0, 12) + ", " + number_text(w.y1, 12) + "])";
      });
  auto scene = py::reinterpret_borrow<py::class_<Scene>>(m.attr("Scene"));
  scene.def("continue_run", &continue_run, "The scene's continue run ([orbit], [continue]) as `stickslip continue --scene` reads it; ValueError as the program says.")
      .def("atlas_run", &atlas_run, "The scene's atlas run ([atlas]) as `stickslip atlas --scene` reads it; ValueError as the program says.")
      .def("regions_run", &regions_run, "The scene's regions run ([regions]) as `stickslip regions --scene` reads it; ValueError as the program says.");
}

}  // namespace

// A restart "FILE:LABEL": the label's orbit continued, or with switch_ the branch beyond it, as
// `continue --restart [--switch]` does.
Branch restart_branch(const std::string& restart, ContinuationOptions options, Watch& watch, bool switch_) {
  const auto colon = restart.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == restart.size())
    throw InputError("continue_branch: restart '" + restart + "' must be FILE:LABEL, e.g. branch.json:EP2");
  const RestartPoint rp = read_restart(restart.substr(0, colon), restart.substr(colon + 1));
  if (rp.no_contact) throw InputError("continue_branch: restart " + restart + " is a label of an NM branch; continue it with the program");
  options.param = rp.param;
  options.start_on_event = true;  // a label is often an end: an event
  return run_released(watch, [&] {
    const EquationSystem sys(rp.structure, rp.params);
    return switch_ ? switch_branch(sys, rp.unknowns, switch_start(rp), options) : continue_from(sys, rp.unknowns, options);
  });
}

void bind_load(py::module_& m) {
  bind_runs(m);
  m.def("load", &load, py::arg("path"),
        "A file the program wrote with --json, read back: a Branch (continue), an Atlas (atlas) or a RegionMap (regions). "
        "Phases are the written (reduced) ones; a branch point's stability has its eigenvalues and stable (DP is not "
        "written); a loaded region map has its curves and labels (not its atlas lines: structures_at() and grid() "
        "decide nothing). ValueError naming the file and what is wrong.");
}

}  // namespace stickslip::python
