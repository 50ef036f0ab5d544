// map_range (atlas): every branch over a parameter range, found unattended.
#include <pybind11/stl.h>

#include "atlas_output.hpp"
#include "bindings.hpp"
#include "observer.hpp"
#include "output.hpp"
#include "stickslip/atlas.hpp"

namespace stickslip::python {

namespace {

void bind_atlas_options(py::module_& m) {
  py::class_<AtlasOptions> c(m, "AtlasOptions", "Options of atlas() (atlas.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_property("param", [](const AtlasOptions& o) { return std::string(param_name(o.param)); },
                 [](AtlasOptions& o, const py::handle& v) { o.param = to_param(v, "param"); }, "the mapped parameter (omega)")
      .def_readwrite("continuation", &AtlasOptions::continuation, "ContinuationOptions (param and bounds are set by the atlas)")
      .def_readwrite("max_word", &AtlasOptions::max_word, "the longest structure followed, in maps (24)")
      .def_readwrite("simulate_periods", &AtlasOptions::simulate_periods, "(400)")
      .def_readwrite("max_branches", &AtlasOptions::max_branches, "(200)")
      .def_readwrite("gap_rounds", &AtlasOptions::gap_rounds, "rounds of simulating in the gaps left (4)")
      .def_readwrite("min_gap", &AtlasOptions::min_gap, "relative gap width ignored (1e-7)")
      .def_readwrite("follow_period_doubling", &AtlasOptions::follow_period_doubling, "(True)")
      .def_readwrite("resolution", &AtlasOptions::resolution, "sampling of stretches without a branch, a share of the range (1/64)")
      .def_readwrite("longer_tries", &AtlasOptions::longer_tries, "(1)")
      .def_readwrite("max_simulation_steps", &AtlasOptions::max_simulation_steps, "all simulations together (2e8)");
}

py::array_t<double> intervals(const std::vector<std::pair<double, double>>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    w(i, 0) = v[i].first;
    w(i, 1) = v[i].second;
  }
  return a;
}

void bind_atlas_result(py::module_& m) {
  py::class_<AtlasBranch>(m, "AtlasBranch", "A branch of an atlas and how it was found (a simulation, an event's rewrite, ...).")
      .def_readonly("branch", &AtlasBranch::branch, "the continued Branch")
      .def_readonly("origin", &AtlasBranch::origin, "how it was found")
      .def("__repr__", [](const AtlasBranch& b) { return "AtlasBranch(" + b.branch.structure.str() + ", " + b.origin + ")"; });
  py::enum_<UnresolvedKind>(m, "UnresolvedKind", "Why an atlas left a stretch undecided.")
      .value("long_words", UnresolvedKind::long_words)
      .value("unsettled", UnresolvedKind::unsettled)
      .value("stuck", UnresolvedKind::stuck)
      .value("unfollowed", UnresolvedKind::unfollowed)
      .value("unsampled", UnresolvedKind::unsampled);
  py::class_<Unresolved>(m, "Unresolved", "A stretch the atlas could not decide, with why.")
      .def_readonly("low", &Unresolved::low, "the stretch's lower end")
      .def_readonly("high", &Unresolved::high, "the stretch's upper end")
      .def_readonly("kind", &Unresolved::kind, "UnresolvedKind: why it stayed undecided")
      .def_readonly("what", &Unresolved::what, "one line: what was seen there")
      .def_readonly("evidence", &Unresolved::evidence, "the simulations' findings behind it")
      .def("__repr__", [](const Unresolved& u) {
        return "Unresolved([" + cli::num(u.low, 12) + ", " + cli::num(u.high, 12) + "], " + unresolved_kind_name(u.kind) + ")";
      });
  py::enum_<AtlasEnd>(m, "AtlasEnd", "Whether an atlas ran to its end, was stopped by its observer, or reached max_branches.")
      .value("complete", AtlasEnd::complete)
      .value("stopped", AtlasEnd::stopped)
      .value("branch_limit", AtlasEnd::branch_limit);
  py::class_<Doubling>(m, "Doubling", "A located period doubling of a cascade.")
      .def_readonly("structure", &Doubling::structure, "the orbit that doubles")
      .def_readonly("value", &Doubling::value, "the located period-doubling point")
      .def_readonly("bracket", &Doubling::bracket, "its final bracket in the parameter")
      .def_readonly("on_own_branch", &Doubling::on_own_branch, "located on its own branch (False: as the doubled branch's birth)")
      .def("__repr__", [](const Doubling& d) { return "Doubling(" + d.structure.describe() + " at " + cli::num(d.value, 12) + ")"; });
  py::class_<Cascade>(m, "Cascade", "A period-doubling cascade of an atlas: its doublings, Feigenbaum ratios and where it was left.")
      .def_readonly("first", &Cascade::first, "the first member w (the members are w^(2^k))")
      .def_readonly("doublings", &Cascade::doublings, "list of Doubling, in the chain's order")
      .def_readonly("ratios", &Cascade::ratios, "the Feigenbaum ratios (v_k - v_(k-1)) / (v_(k+1) - v_k), k = 1, 2, ...")
      .def_readonly("ratio_errors", &Cascade::ratio_errors, "a bound on each ratio's error, from the doublings' brackets")
      .def_property_readonly("end", [](const Cascade& c) { return cascade_end_name(c.end); },
                             "why it was left: 'depth limit', 'window', 'step limit', 'branch limit', 'not found' or 'ended'")
      .def_readonly("left", &Cascade::left, "where it was left: '(21201)^(2^k), k >= 3, unresolved', or 'ends at ...'")
      .def_readonly("why", &Cascade::why, "the reason, in one sentence")
      .def("__repr__", [](const Cascade& c) { return "Cascade(" + c.first.describe() + ", " + std::to_string(c.doublings.size()) + " doublings, " + c.left + ")"; });
  py::class_<Atlas>(m, "Atlas",
      "Every branch over a range (ordered by lower end), the terminal events, the NM stretches and what stayed unresolved.")
      .def_property_readonly("param", [](const Atlas& a) { return std::string(param_name(a.param)); }, "the mapped parameter's name")
      .def_readonly("low", &Atlas::from, "the range's lower end")
      .def_readonly("high", &Atlas::to, "the range's upper end")
      .def_readonly("params", &Atlas::params, "the Parameters it was run at (the mapped one varies)")
      .def_readonly("branches", &Atlas::branches, "list of AtlasBranch, ordered by lower end")
      .def_readonly("events", &Atlas::events, "the terminal events located, in parameter order (list of Event)")
      .def_readonly("unresolved", &Atlas::unresolved, "list of Unresolved stretches")
      .def_property_readonly("no_contact", [](const Atlas& a) { return intervals(a.no_contact); },
                             "where the motion was seen to stay off y = V (NM), shape (k, 2)")
      .def_property_readonly("ranges", [](const Atlas& a) {
        std::vector<std::pair<double, double>> r;
        for (const AtlasBranch& b : a.branches) r.emplace_back(b.branch.low(), b.branch.high());
        return intervals(r);
      }, "each branch's [low, high], shape (len(branches), 2)")
      .def_property_readonly("structures", [](const Atlas& a) {
        std::vector<std::string> s;
        for (const AtlasBranch& b : a.branches) s.push_back(b.branch.structure.str());
        return s;
      }, "each branch's structure, canonical text")
      .def_readonly("cascades", &Atlas::cascades, "the period-doubling cascades (list of Cascade), by their first doubling")
      .def_readonly("notes", &Atlas::notes, "remarks on the run (list of str)")
      .def_readonly("time_ms", &Atlas::time_ms, "wall-clock time of the run")
      .def_readonly("simulations", &Atlas::simulations, "how many simulations it ran")
      .def_readonly("simulated_periods", &Atlas::simulated_periods, "excitation periods simulated in all")
      .def_readonly("simulation_steps", &Atlas::simulation_steps, "integration steps of all simulations")
      .def_readonly("resolution", &Atlas::resolution, "the sampling of stretches without a branch it reached, a share of the range")
      .def_readonly("end", &Atlas::end, "AtlasEnd: complete, stopped or branch_limit")
      .def_property_readonly("empty", &Atlas::empty, "No branch and no no-contact stretch was found.")
      .def("to_dict", [](const Atlas& a) { return json_to_python(cli::atlas_json(a).dump()); },
           "The JSON of `stickslip atlas --json`.")
      .def("markdown", &cli::atlas_markdown, "The table in the paper's form (Table 1), as the CLI's --markdown writes it.")
      .def("__repr__", [](const Atlas& a) {
        return "Atlas(" + std::string(param_name(a.param)) + " in [" + cli::num(a.from, 12) + ", " + cli::num(a.to, 12) +
               "], " + std::to_string(a.branches.size()) + " branches, " + cli::atlas_end_name(a.end) + ")";
      });
}

}  // namespace

void bind_atlas(py::module_& m) {
  bind_atlas_options(m);
  bind_atlas_result(m);
  auto run = [](const Parameters& p, std::pair<double, double> range, const AtlasOptions& o,
                const py::object& start_structure, const py::object& progress) {
    const std::optional<Structure> start =
        start_structure.is_none() ? std::nullopt : std::optional<Structure>(to_structure(start_structure));
    return run_watched(o, progress, [&](const AtlasOptions& options) { return map_range(p, range, options, start); });
  };
  const char* doc =
      "Every branch over range = (low, high) of options.param, found unattended from the simulator's steady states "
      "and the events' rewrites (atlas.hpp). The GIL is released; progress(ProgressReport) may return 'stop' (the "
      "atlas keeps what it found, end == AtlasEnd.stopped); Ctrl-C raises KeyboardInterrupt. ValueError for bad "
      "parameters, range or options.";
  m.def("atlas", run, py::arg("params"), py::arg("range"), py::arg_v("options", AtlasOptions{}, "AtlasOptions()"),
        py::arg("start") = py::none(), py::arg("progress") = py::none(), doc);
  m.def("map_range", run, py::arg("params"), py::arg("range"), py::arg_v("options", AtlasOptions{}, "AtlasOptions()"),
        py::arg("start") = py::none(), py::arg("progress") = py::none(), "The C++ name of atlas().");
}

}  // namespace stickslip::python
