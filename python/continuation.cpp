// continue_branch: pseudo-arclength continuation of a structure's orbit in one parameter until
// events end the branch; the branch's points as numpy arrays.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "branch_output.hpp"
#include "observer.hpp"
#include "output.hpp"
#include "stickslip/branch_io.hpp"
#include "stickslip/continuation.hpp"

namespace stickslip::python {

Branch restart_branch(const std::string& restart, ContinuationOptions options, Watch& watch, bool switch_);  // load.cpp

namespace {

void bind_continuation_options(py::module_& m) {
  py::enum_<Direction>(m, "Direction", "Which way a branch is continued in its parameter.").value("up", Direction::up).value("down", Direction::down).value("both", Direction::both);
  py::class_<ContinuationOptions> c(m, "ContinuationOptions",
      "Options of continue_branch() (continuation.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_property("param", [](const ContinuationOptions& o) { return std::string(param_name(o.param)); },
                 [](ContinuationOptions& o, const py::handle& v) { o.param = to_param(v, "param"); },
                 "the continued parameter, by name or Param (omega)")
      .def_property("direction", [](const ContinuationOptions& o) { return o.direction; },
                    [](ContinuationOptions& o, const py::handle& v) { o.direction = enum_arg<Direction>(v, "direction"); },
                    "Direction or 'up', 'down', 'both' (default)")
      .def_readwrite("tolerance", &ContinuationOptions::tolerance, "events located to |dparameter| <= this (1e-10)")
      .def_readwrite("corrector_tolerance", &ContinuationOptions::corrector_tolerance, "scaled residual of the branch points (1e-11)")
      .def_readwrite("initial_step", &ContinuationOptions::initial_step, "arclength in scaled units (0.02)")
      .def_readwrite("min_step", &ContinuationOptions::min_step, "(1e-9)")
      .def_readwrite("max_step", &ContinuationOptions::max_step, "(0.5)")
      .def_readwrite("max_angle", &ContinuationOptions::max_angle, "radians between consecutive tangents (0.2)")
      .def_readwrite("max_corrector_iterations", &ContinuationOptions::max_corrector_iterations, "(8)")
      .def_readwrite("target_iterations", &ContinuationOptions::target_iterations, "fewer grow the step, more shrink it (3)")
      .def_readwrite("max_steps", &ContinuationOptions::max_steps, "per direction (2000)")
      .def_readwrite("lower_bound", &ContinuationOptions::lower_bound, "stop here with a range-end event; or None")
      .def_readwrite("upper_bound", &ContinuationOptions::upper_bound, "or None")
      .def_property("corrector", [](const ContinuationOptions& o) { return o.corrector; },
                    [](ContinuationOptions& o, const py::handle& v) { o.corrector = enum_arg<SolverKind>(v, "corrector"); },
                    "SolverKind or 'newton' (default) / 'ceres'");
}

void bind_events(py::module_& m) {
  py::enum_<EventKind> kind(m, "EventKind", "What ended (or happened on) a branch; str(kind) is the CLI's name.");
  for (EventKind k : {EventKind::stick_onset, EventKind::stick_vanishing, EventKind::flight_vanishing, EventKind::grazing,
                      EventKind::inadmissible, EventKind::fold, EventKind::period_doubling, EventKind::saddle_node,
                      EventKind::neimark_sacker, EventKind::range_end}) {
    std::string name(event_kind_name(k));
    std::replace(name.begin(), name.end(), '-', '_');
    kind.value(name.c_str(), k);
  }
  kind.attr("__str__") = py::cpp_function([](EventKind k) { return std::string(event_kind_name(k)); }, py::is_method(kind));
  m.def("is_terminal", &is_terminal, py::arg("kind"), "Whether an event of this kind ends the branch.");
  py::class_<Event>(m, "Event", "An event located on a branch: what vanished, where, and the structure beyond.")
      .def_readonly("kind", &Event::kind, "EventKind")
      .def_readonly("where", &Event::where, "the map (or the junction after it) watched, 0-based")
      .def_readonly("detail", &Event::detail, "the event function's description (one line)")
      .def_readonly("at_end", &Event::at_end, "a grazing at the flight's end point (its arrival), not inside")
      .def_readonly("beta", &Event::beta, "for the inadmissible kinds: the domain whose force reaches zero (1 or 2), else 0")
      .def_readonly("next", &Event::next, "the Structure beyond, when a rewrite names one; else None")
      .def_readonly("beyond_no_contact", &Event::beyond_no_contact,
                    "with no structure beyond: whether it is NM (a lone flight whose domain has an orbit off y = V just beyond)")
      .def_readonly("value", &Event::value, "the parameter there")
      .def_readonly("bracket", &Event::bracket, "|dparameter| of the final bracket")
      .def_readonly("unknowns", &Event::unknowns, "the orbit there")
      .def_readonly("direction", &Event::direction, "Direction.up or Direction.down: the way it was found")
      .def("__repr__", [](const Event& e) {
        return "Event(" + std::string(event_kind_name(e.kind)) + " at " + cli::num(e.value, 15) +
               (e.next ? " -> " + e.next->str() : "") + ")";
      });
  py::enum_<BranchEndCause>(m, "BranchEndCause", "Why a direction of a branch ended.")
      .value("event", BranchEndCause::event)
      .value("observer", BranchEndCause::observer)
      .value("min_step", BranchEndCause::min_step)
      .value("corrector", BranchEndCause::corrector)
      .value("step_limit", BranchEndCause::step_limit)
      .value("no_start", BranchEndCause::no_start);
  py::class_<BranchEnd>(m, "BranchEnd", "How one direction of a branch ended: the cause and the event there.")
      .def_readonly("direction", &BranchEnd::direction, "Direction.up or Direction.down")
      .def_readonly("cause", &BranchEnd::cause, "BranchEndCause: why this direction ended")
      .def_readonly("event", &BranchEnd::event, "a range-end event for every cause but BranchEndCause.event")
      .def("brief", [](const BranchEnd& e) { return e.brief(); }, "The end in one line (cause, event, value, structure beyond).")
      .def("__repr__", [](const BranchEnd& e) {
        return std::string("BranchEnd(") + (e.direction == Direction::up ? "up" : "down") + ", " +
               std::string(event_kind_name(e.event.kind)) + " at " + cli::num(e.event.value, 15) +
               (e.event.next ? " -> " + e.event.next->str() : "") + ")";
      });
  py::class_<BranchPoint>(m, "BranchPoint", "A point of a branch: the parameter, the switching points, their stability.")
      .def_readonly("value", &BranchPoint::value, "the continued parameter here")
      .def_readonly("unknowns", &BranchPoint::unknowns, "x0, phase0, x1, ... (float array)")
      .def_readonly("stability", &BranchPoint::stability, "Stability of the orbit here")
      .def_readonly("bifurcation", &BranchPoint::bifurcation, "a local bifurcation located here")
      .def("__repr__", [](const BranchPoint& p) { return "BranchPoint(value=" + cli::num(p.value, 17) + ")"; });
  py::class_<ContinuationSummary>(m, "ContinuationSummary", "What a continuation did: steps, rejections, iterations, time.")
      .def_readonly("steps", &ContinuationSummary::steps, "accepted steps")
      .def_readonly("rejected", &ContinuationSummary::rejected, "rejected steps")
      .def_readonly("corrector_iterations", &ContinuationSummary::corrector_iterations, "Newton/Ceres iterations of the corrector in all")
      .def_readonly("event_solves", &ContinuationSummary::event_solves, "solves spent locating events")
      .def_readonly("time_ms", &ContinuationSummary::time_ms, "wall-clock time inside the library")
      .def("brief_report", &ContinuationSummary::brief_report, "Steps, iterations and time in one line.")
      .def("__repr__", [](const ContinuationSummary& s) { return "ContinuationSummary(" + s.brief_report() + ")"; });
}

// One column per switching point k of every branch point: its x, phase or duration.
py::array_t<double> per_point(const Branch& b, int what) {
  const auto m = static_cast<py::ssize_t>(b.points.size()), n = static_cast<py::ssize_t>(b.structure.size());
  py::array_t<double> a({m, n});
  auto v = a.mutable_unchecked<2>();
  const double closing = 2.0 * M_PI * b.structure.periods();
  for (py::ssize_t i = 0; i < m; ++i) {
    const Eigen::VectorXd& u = b.points[i].unknowns;
    for (py::ssize_t k = 0; k < n; ++k) {
      const double next = k + 1 < n ? u[2 * k + 3] : u[1] + closing;
      v(i, k) = what == 0 ? u[2 * k] : what == 1 ? u[2 * k + 1] : next - u[2 * k + 1];
    }
  }
  return a;
}

void bind_branch_arrays(py::class_<Branch>& c) {
  c.def_property_readonly("values", [](const Branch& b) {
     py::array_t<double> v(static_cast<py::ssize_t>(b.points.size()));
     for (std::size_t i = 0; i < b.points.size(); ++i) v.mutable_at(i) = b.points[i].value;
     return v;
   }, "the parameter at each point, shape (m,)")
      .def_property_readonly("x", [](const Branch& b) { return per_point(b, 0); }, "switching displacements, shape (m, n)")
      .def_property_readonly("phase", [](const Branch& b) { return per_point(b, 1); },
                             "switching phases omega t (not reduced), shape (m, n)")
      .def_property_readonly("duration", [](const Branch& b) { return per_point(b, 2); }, "map lengths in phase, shape (m, n)")
      .def_property_readonly("unknowns", [](const Branch& b) {
        const auto m = static_cast<py::ssize_t>(b.points.size()), n2 = static_cast<py::ssize_t>(2 * b.structure.size());
        py::array_t<double> a({m, n2});
        auto v = a.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < m; ++i)
          for (py::ssize_t k = 0; k < n2; ++k) v(i, k) = b.points[i].unknowns[k];
        return a;
      }, "x0, phase0, x1, ... at each point, shape (m, 2n)")
      .def_property_readonly("eigenvalues", [](const Branch& b) {
        const auto m = static_cast<py::ssize_t>(b.points.size());
        py::array_t<std::complex<double>> a({m, py::ssize_t{2}});
        auto v = a.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < m; ++i)
          for (int k = 0; k < 2; ++k)
            v(i, k) = k < b.points[i].stability.count ? b.points[i].stability.eigenvalues[k] : std::complex<double>(NAN, NAN);
        return a;
      }, "eigenvalues of DP at each point, larger modulus first, shape (m, 2) complex (NaN where only one decides)")
      .def_property_readonly("stable", [](const Branch& b) {
        py::array_t<bool> v(static_cast<py::ssize_t>(b.points.size()));
        for (std::size_t i = 0; i < b.points.size(); ++i) v.mutable_at(i) = b.points[i].stability.stable;
        return v;
      }, "shape (m,) bool")
      .def_property_readonly("bifurcation", [](const Branch& b) {
        py::array_t<bool> v(static_cast<py::ssize_t>(b.points.size()));
        for (std::size_t i = 0; i < b.points.size(); ++i) v.mutable_at(i) = b.points[i].bifurcation;
        return v;
      }, "shape (m,) bool: a local bifurcation located at the point")
      .def_property_readonly("unstable", [](const Branch& b) {
        py::array_t<double> a({static_cast<py::ssize_t>(b.unstable.size()), py::ssize_t{2}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < b.unstable.size(); ++i) {
          v(i, 0) = b.unstable[i].first;
          v(i, 1) = b.unstable[i].second;
        }
        return a;
      }, "parameter intervals where the orbit is unstable, shape (k, 2)")
      .def_property_readonly("measures", [](const Branch& b) {
        const auto m = static_cast<py::ssize_t>(b.points.size());
        const char* names[] = {"period", "max_x", "max_v", "amplitude", "max_force", "dissipated", "stick_fraction"};
        std::vector<py::array_t<double>> a(7, py::array_t<double>(m));
        for (auto& v : a) v = py::array_t<double>(m);
        for (py::ssize_t i = 0; i < m; ++i) {
          const OrbitMeasures q = point_measures(b, b.points[static_cast<std::size_t>(i)]);
          const double vals[] = {q.period, q.max_x, q.max_v, q.amplitude, q.max_force, q.dissipated, q.stick_fraction};
          for (int k = 0; k < 7; ++k) a[k].mutable_at(i) = vals[k];
        }
        py::dict d;
        for (int k = 0; k < 7; ++k) d[names[k]] = a[k];
        return d;
      }, "the orbit measures at each point (as continue --json's \"measures\"): a dict of shape (m,) arrays period, "
         "max_x, max_v, amplitude, max_force, dissipated (by the friction per period), stick_fraction");
}

void bind_branch(py::module_& m) {
  py::class_<Branch> c(m, "Branch",
      "A continued branch: its points (list, and as arrays: values, x, phase, duration, unknowns, eigenvalues, stable), "
      "the events located, one end per direction continued, the unstable intervals. ok is False (with reason) when "
      "the start orbit was not found.");
  c.def_readonly("structure", &Branch::structure, "the continued Structure")
      .def_property_readonly("param", [](const Branch& b) { return std::string(param_name(b.param)); }, "the continued parameter's name")
      .def_readonly("params", &Branch::params, "the parameters at the start")
      .def_readonly("points", &Branch::points, "from the lower end to the upper end (in arclength)")
      .def_readonly("events", &Branch::events, "all located, in branch order")
      .def_readonly("ends", &Branch::ends, "one per direction continued")
      .def_readonly("summary", &Branch::summary, "ContinuationSummary: steps, iterations, time")
      .def_property_readonly("ok", &Branch::ok, "Whether the start orbit was found (else reason says why).")
      .def_readonly("reason", &Branch::reason, "why the start orbit was not found ('' when ok)")
      .def_property_readonly("low", &Branch::low, "The parameter at the branch's lower end.")
      .def_property_readonly("high", &Branch::high, "The parameter at the branch's upper end.")
      .def("to_dict", [](const Branch& b) { return json_to_python(cli::branch_json_with_accuracy(b).dump()); },
           "The JSON of `stickslip continue --json`.")
      .def("__len__", [](const Branch& b) { return b.points.size(); })
      .def("__repr__", [](const Branch& b) {
        if (!b.ok()) return "Branch(" + b.structure.str() + ": " + b.reason + ")";
        return "Branch(" + b.structure.str() + ", " + std::string(param_name(b.param)) + " in [" + cli::num(b.low(), 12) +
               ", " + cli::num(b.high(), 12) + "], " + std::to_string(b.points.size()) + " points)";
      });
  bind_branch_arrays(c);
  m.def("continue_branch", [](const py::object& structure, const py::object& params, const py::object& start, const ContinuationOptions& o,
                              const SolveOptions& seed, const py::object& progress, const py::object& on_point,
                              const std::optional<std::string>& restart, bool switch_) {
    Watch watch(progress);
    ContinuationOptions options = o;
    options.progress = watch.progress();
    options.on_point = watch.typed<BranchPoint>(on_point);
    if (restart) {
      if (!structure.is_none() || !params.is_none() || !start.is_none())
        throw py::value_error("continue_branch: restart takes the structure, parameters and start from its file; leave them out");
      return restart_branch(*restart, options, watch, switch_);
    }
    if (switch_) throw py::value_error("continue_branch: switch=True needs restart='FILE:LABEL' (the label to switch at)");
    if (structure.is_none() || params.is_none() || start.is_none())
      throw py::value_error("continue_branch: give structure, params and start, or restart='FILE:LABEL'");
    const Structure s = to_structure(structure);
    const Parameters p = params.cast<Parameters>();
    const double from = start.cast<double>();
    SolveOptions seeding = seed;
    seeding.progress = options.progress;
    Parameters q = p;
    q.set(options.param, from);
    return run_released(watch, [&] { return continue_branch(s, q, options, seeding); });
  }, py::arg("structure") = py::none(), py::arg("params") = py::none(), py::arg("start") = py::none(),
        py::arg_v("options", ContinuationOptions{}, "ContinuationOptions()"), py::arg_v("seed", SolveOptions{}, "SolveOptions()"),
        py::arg("progress") = py::none(), py::arg("on_point") = py::none(), py::arg("restart") = py::none(), py::arg("switch") = false,
        "Seeds the orbit of `structure` at options.param = start (solve() with `seed` options) and continues it until "
        "events end it. on_point(BranchPoint) sees each accepted point and progress(ProgressReport) hears now and "
        "then; either may return 'stop' (the branch keeps its points; its end says BranchEndCause.observer). The GIL "
        "is released; Ctrl-C raises KeyboardInterrupt. ValueError for bad parameters or options. restart='FILE:LABEL' (without "
        "structure, params and start) continues from a labelled point (EP1, LP1, ...) of a file continue --json or atlas "
        "--json wrote, as `stickslip continue --restart` does (options.param is the file's); with switch=True it switches "
        "branches there as `--switch` does: at PD onto the doubled orbit, at an EP of a structural event onto the structure "
        "beyond, at LP back from the fold (options.direction is the switch's). ValueError where the label has no switch; "
        "a branch that is not ok (its reason says why) where the switch found nothing.");
}

}  // namespace

void bind_continuation(py::module_& m) {
  bind_continuation_options(m);
  bind_events(m);
  bind_branch(m);
}

}  // namespace stickslip::python
