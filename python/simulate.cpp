// simulate and sweep: the event-driven simulator (which never uses the equation system) and the
// brute-force sweep of steady states over a parameter range.
#include <pybind11/stl.h>

#include <chrono>

#include "bindings.hpp"
#include "observer.hpp"
#include "output.hpp"
#include "simulation_output.hpp"
#include "stickslip/simulator.hpp"
#include "stickslip/structure.hpp"
#include "stickslip/sweep.hpp"
#include "sweep_output.hpp"

namespace stickslip::python {

namespace {

void bind_simulate_options(py::module_& m) {
  py::class_<SimulateOptions> c(m, "SimulateOptions", "Options of simulate() (simulator.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_readwrite("periods", &SimulateOptions::periods, "simulated length, in excitation periods; unforced (A0 = 0) in free-oscillation periods 2π/√c (400)")
      .def_readwrite("samples_per_period", &SimulateOptions::samples_per_period, "dense output per period; 0 records none")
      .def_readwrite("tolerance", &SimulateOptions::tolerance, "steady state: relative closure over a period (1e-9)")
      .def_readwrite("max_word", &SimulateOptions::max_word, "the longest repeating word looked for (64)")
      .def_readwrite("max_switches", &SimulateOptions::max_switches, "the most maps applied (5e6)")
      .def_readwrite("stop_when_settled", &SimulateOptions::stop_when_settled, "end once the steady state is found")
      .def_readwrite("min_quiet_periods", &SimulateOptions::min_quiet_periods, "periods off y = V before NM is claimed (20)");
}

void bind_steady(py::module_& m) {
  py::enum_<SteadyKind>(m, "SteadyKind", "What a simulation settled on: a periodic motion, no contact with y = V (NM), stuck, or nothing yet.")
      .value("periodic", SteadyKind::periodic)
      .value("no_contact", SteadyKind::no_contact)
      .value("stuck", SteadyKind::stuck)
      .value("unsettled", SteadyKind::unsettled);
  py::class_<SteadyState>(m, "SteadyState", "The steady state a simulation settled on, or why none was seen.")
      .def_readonly("kind", &SteadyState::kind, "SteadyKind: periodic, no_contact (NM), stuck or unsettled")
      .def_property_readonly("maps", [](const SteadyState& s) {
        return py::array_t<int>(static_cast<py::ssize_t>(s.maps.size()), s.maps.data());
      }, "one period's maps, in application order")
      .def_readonly("periods", &SteadyState::periods, "N (0 unless periodic)")
      .def_property_readonly("points", [](const SteadyState& s) { return records(s.points); },
                             "one period's switching points (structured array: map, x, phase, F1, F2, duration)")
      .def_readonly("closure", &SteadyState::closure, "relative closure of the repeating word")
      .def_readonly("reason", &SteadyState::reason, "why no periodic steady state was seen ('' when periodic)")
      .def_readonly("degenerate", &SteadyState::degenerate, "a map of zero length: the orbit sits on a bifurcation boundary")
      .def_readonly("degeneracy", &SteadyState::degeneracy, "what is degenerate (one line)")
      .def_property_readonly("structure", [](const SteadyState& s) -> std::optional<Structure> {
        if (s.kind != SteadyKind::periodic) return std::nullopt;
        return Structure::from_maps(s.maps, s.periods);
      }, "the periodic steady state's Structure, or None")
      .def_property_readonly("label", [](const SteadyState& s) { return cli::steady_label(s); }, "'2(01)^2, N = 1', 'NM', 'stuck' or 'unsettled'")
      .def("__repr__", [](const SteadyState& s) { return "SteadyState(" + cli::steady_label(s) + ")"; });
}

// A simulation with what it was run from, so that to_dict() can write the program's document.
struct Simulation : SimulationResult {
  Parameters params;
  State initial;
  double requested_periods = 0.0;
  double time_ms = 0.0;
};

// The document of `stickslip simulate --json` without its provenance (cli/simulation_output.cpp).
nlohmann::json simulation_json(const Simulation& r) {
  return cli::simulation_json(r.params, r, r.initial, r.requested_periods, r.time_ms);
}

void bind_simulation_result(py::module_& m) {
  py::enum_<SimulationStop> stop(m, "SimulationStop", "Why a simulation ended.");
  stop.value("end_of_time", SimulationStop::end_of_time)
      .value("settled", SimulationStop::settled)
      .value("stuck", SimulationStop::stuck)
      .value("map_limit", SimulationStop::map_limit)
      .value("chattering", SimulationStop::chattering)
      .value("flight_cannot_start", SimulationStop::flight_cannot_start)
      .value("undecided_tangency", SimulationStop::undecided_tangency)
      .value("overflow", SimulationStop::overflow)
      .value("escaped", SimulationStop::escaped)
      .value("flow_failed", SimulationStop::flow_failed)
      .value("observer", SimulationStop::observer);
  py::class_<Simulation>(m, "SimulationResult", "What simulate() saw, and what it was run from (params, initial).")
      .def_property_readonly("points", [](const Simulation& r) { return records(r.points); },
                             "every switching point in order (structured array: map, x, phase, F1, F2, duration; "
                             "phase is omega t, not reduced)")
      .def_property_readonly("samples", [](const Simulation& r) { return records(r.samples); },
                             "dense output (structured array: t, x, y, F1, F2, map); empty unless samples_per_period > 0")
      .def_readonly("steady", &SimulationResult::steady, "the SteadyState it settled on, or why none")
      .def_readonly("final_state", &SimulationResult::final_state, "the State at the end")
      .def_readonly("final_map", &SimulationResult::final_map, "the map (0, 1, 2) in progress at the end")
      .def_readonly("stop", &SimulationResult::stop, "SimulationStop: why it ended")
      .def_readonly("message", &SimulationResult::message, "the stop's detail (one line)")
      .def_readonly("simulated_periods", &SimulationResult::simulated_periods, "run periods simulated (excitation periods; unforced free-oscillation periods)")
      .def_readonly("params", &Simulation::params, "the Parameters simulated")
      .def_readonly("initial", &Simulation::initial, "the State it started from")
      .def_readonly("time_ms", &Simulation::time_ms, "wall-clock time of the run")
      .def("to_dict", [](const Simulation& r) { return json_to_python(simulation_json(r).dump()); },
           "The JSON of `stickslip simulate --json` (without its provenance).")
      .def("__repr__", [](const Simulation& r) {
        return "SimulationResult(" + cli::steady_label(r.steady) + ", " + std::to_string(r.points.size()) +
               " switching points, stop=" + simulation_stop_name(r.stop) + ")";
      });
}

void bind_sweep(py::module_& m) {
  py::class_<SweepOptions> c(m, "SweepOptions", "Options of sweep() (sweep.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_property("param", [](const SweepOptions& o) { return std::string(param_name(o.param)); },
                 [](SweepOptions& o, const py::handle& v) { o.param = to_param(v, "param"); }, "the swept parameter (omega)")
      .def_readwrite("points", &SweepOptions::points, "how many values (200)")
      .def_readwrite("threads", &SweepOptions::threads, "0: the machine's hardware threads")
      .def_readwrite("periods", &SweepOptions::periods, "at most, per simulation (600)")
      .def_readwrite("log_spaced", &SweepOptions::log_spaced, "when the range is positive")
      .def_readwrite("simulation", &SweepOptions::simulation, "the simulations' other options");
  py::enum_<SweepEnd>(m, "SweepEnd", "Whether a sweep ran to its end or was stopped by its observer.").value("complete", SweepEnd::complete).value("stopped", SweepEnd::stopped);
  py::class_<SweepSample>(m, "SweepSample", "One value of a sweep and the steady state simulated there.")
      .def_readonly("value", &SweepSample::value, "the parameter value")
      .def_readonly("simulated", &SweepSample::simulated, "False where a stopped sweep did not get to it")
      .def_readonly("simulated_periods", &SweepSample::simulated_periods, "run periods simulated (excitation periods; unforced free-oscillation periods)")
      .def_readonly("steady", &SweepSample::steady, "the SteadyState seen")
      .def("__repr__", [](const SweepSample& s) {
        return "SweepSample(" + cli::num(s.value, 12) + ": " + (s.simulated ? cli::steady_label(s.steady) : "not simulated") + ")";
      });
  py::class_<SweepResult>(m, "SweepResult", "The steady state at each value of a sweep.")
      .def_readonly("samples", &SweepResult::samples, "list of SweepSample, in value order")
      .def_readonly("end", &SweepResult::end, "SweepEnd: complete or stopped")
      .def_readonly("simulated", &SweepResult::simulated, "values simulated")
      .def_property_readonly("values", [](const SweepResult& r) {
        py::array_t<double> v(static_cast<py::ssize_t>(r.samples.size()));
        for (std::size_t i = 0; i < r.samples.size(); ++i) v.mutable_at(i) = r.samples[i].value;
        return v;
      }, "the parameter values (float array)")
      .def_property_readonly("labels", [](const SweepResult& r) {
        std::vector<std::string> l;
        for (const SweepSample& s : r.samples) l.push_back(s.simulated ? cli::steady_label(s.steady) : "");
        return l;
      }, "each value's steady state as text ('' where a stopped sweep did not reach)")
      .def("to_dict", [](const SweepResult& r, const py::handle& param) {
        return json_to_python(cli::sweep_json(r.samples, std::string(param_name(to_param(param, "param")))).dump());
      }, py::arg("param") = "omega", "The CLI's JSON (stickslip sweep --json).")
      .def("__repr__", [](const SweepResult& r) {
        const std::string range = r.samples.empty() ? "" : " in [" + cli::num(r.samples.front().value, 12) + ", " + cli::num(r.samples.back().value, 12) + "]";
        return "SweepResult(" + std::to_string(r.samples.size()) + " values" + range + ", " + std::to_string(r.simulated) + " simulated, " +
               (r.end == SweepEnd::complete ? "complete" : "stopped") + ")";
      });
  m.def("sweep", [](const Parameters& p, std::pair<double, double> range, const SweepOptions& o, const py::object& progress) {
    return run_watched(o, progress, [&](const SweepOptions& options) { return sweep(p, range, options); });
  }, py::arg("params"), py::arg("range"), py::arg_v("options", SweepOptions{}, "SweepOptions()"), py::arg("progress") = py::none(),
        "Simulates from rest at options.points values over range = (low, high) (log-spaced when positive) and records "
        "each steady state. The GIL is released; progress(ProgressReport) may return 'stop'; Ctrl-C stops it "
        "(KeyboardInterrupt). ValueError for bad parameters, range or options.");
}

}  // namespace

void bind_simulate(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(SwitchingPoint, map, x, phase, F1, F2, duration);
  PYBIND11_NUMPY_DTYPE(TrajectorySample, t, x, y, F1, F2, map);
  bind_simulate_options(m);
  bind_steady(m);
  bind_simulation_result(m);
  m.def("simulate", [](const Parameters& p, const std::optional<State>& initial, const SimulateOptions& o,
                       const py::object& progress) {
    Simulation r;
    r.params = p;
    r.initial = initial.value_or(State{0.0, p.V, 0.0});
    r.requested_periods = o.periods;
    const auto t0 = std::chrono::steady_clock::now();
    static_cast<SimulationResult&>(r) =
        run_watched(o, progress, [&](const SimulateOptions& options) { return simulate(p, r.initial, options); });
    r.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }, py::arg("params"), py::arg("initial") = py::none(), py::arg_v("options", SimulateOptions{}, "SimulateOptions()"),
        py::arg("progress") = py::none(),
        "The event-driven exact simulation from `initial` (default x = 0, y = V, phase = 0): every switching point "
        "and the steady state. ValueError for bad parameters, options or state. The GIL is released; "
        "progress(ProgressReport) may return 'stop' (the result then says stop == SimulationStop.observer); Ctrl-C "
        "raises KeyboardInterrupt.");
  bind_sweep(m);
}

}  // namespace stickslip::python
