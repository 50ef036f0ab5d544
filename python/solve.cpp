// solve: a structure's periodic orbit at given parameters, with its admissibility and stability.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "observer.hpp"
#include "orbit_output.hpp"
#include "stickslip/equation_system.hpp"
#include "stickslip/solve.hpp"

namespace stickslip::python {

namespace {

void bind_solve_options(py::module_& m) {
  py::enum_<SolverKind>(m, "SolverKind", "The nonlinear solver: the library's Newton or Ceres.").value("newton", SolverKind::newton).value("ceres", SolverKind::ceres);
  py::class_<SolveOptions> c(m, "SolveOptions", "Options of solve() (solve.hpp); keyword arguments set fields.");
  keyword_init(c);
  c.def_property("solver", [](const SolveOptions& o) { return o.solver; },
                 [](SolveOptions& o, const py::handle& v) { o.solver = enum_arg<SolverKind>(v, "solver"); },
                 "SolverKind or 'newton' (default) / 'ceres'")
      .def_readwrite("tolerance", &SolveOptions::tolerance, "on the scaled residual (1e-12)")
      .def_readwrite("guess", &SolveOptions::guess, "(x, phase) of the first switching point, shot along the structure; or None")
      .def_readwrite("unknowns", &SolveOptions::unknowns, "a full guess of all switching points (x0, phase0, x1, ...); or None")
      .def_readwrite("use_simulation", &SolveOptions::use_simulation, "seed from the simulated steady state (True)")
      .def_readwrite("use_search", &SolveOptions::use_search, "then from a global search (True)")
      .def_readwrite("simulate_periods", &SolveOptions::simulate_periods, "(400)")
      .def_readwrite("search_evaluations", &SolveOptions::search_evaluations, "(3000)")
      .def_readwrite("search_candidates", &SolveOptions::search_candidates, "(12)");
}

void bind_reports(py::module_& m) {
  py::enum_<SolverStop>(m, "SolverStop", "Why a nonlinear solve ended.")
      .value("converged", SolverStop::converged)
      .value("singular_jacobian", SolverStop::singular_jacobian)
      .value("no_descent", SolverStop::no_descent)
      .value("iteration_limit", SolverStop::iteration_limit)
      .value("not_finite", SolverStop::not_finite)
      .value("left_admissible_set", SolverStop::left_admissible_set);
  py::class_<SolverSummary>(m, "SolverSummary", "What a nonlinear solve reports (as Ceres's Solver::Summary).")
      .def_readonly("stop", &SolverSummary::stop, "SolverStop: why the solver ended")
      .def_readonly("iterations", &SolverSummary::iterations, "iterations taken")
      .def_readonly("initial_residual", &SolverSummary::initial_residual, "max-norm of the scaled residual at the start")
      .def_readonly("residual", &SolverSummary::residual, "max-norm of the scaled residual at the end")
      .def_readonly("message", &SolverSummary::message, "the solver's own line")
      .def_property_readonly("converged", &SolverSummary::converged, "Whether the residual met the tolerance.")
      .def("brief_report", &SolverSummary::brief_report, "Stop, iterations and residuals in one line.")
      .def("__repr__", [](const SolverSummary& s) { return "SolverSummary(" + s.brief_report() + ")"; });
  py::class_<AdmissibilityCheck>(m, "AdmissibilityCheck", "One condition of admissibility with its margin (> 0 when met).")
      .def_readonly("condition", &AdmissibilityCheck::condition, "what is required (one line)")
      .def_readonly("map", &AdmissibilityCheck::map, "the map (0-based) it is about")
      .def_readonly("margin", &AdmissibilityCheck::margin, "> 0 when met")
      .def_readonly("ok", &AdmissibilityCheck::ok, "margin > 0")
      .def_readonly("detail", &AdmissibilityCheck::detail, "the values behind the margin")
      .def("__repr__", [](const AdmissibilityCheck& c) {
        return "AdmissibilityCheck('" + c.condition + "', map=" + std::to_string(c.map) + ", ok=" + (c.ok ? "True" : "False") + ")";
      });
  py::class_<Admissibility>(m, "Admissibility", "Whether a root is an orbit: every condition with its margin.")
      .def_readonly("ok", &Admissibility::ok, "every condition met")
      .def_readonly("checks", &Admissibility::checks, "list of AdmissibilityCheck")
      .def_property_readonly("margins", [](const Admissibility& a) {
        py::array_t<double> v(static_cast<py::ssize_t>(a.checks.size()));
        for (std::size_t i = 0; i < a.checks.size(); ++i) v.mutable_at(i) = a.checks[i].margin;
        return v;
      }, "every check's margin (float array)")
      .def_property_readonly("first_failure", [](const Admissibility& a) -> std::optional<AdmissibilityCheck> {
        if (const auto* c = a.first_failure()) return *c;
        return std::nullopt;
      }, "The first check that fails, or None.")
      .def_property_readonly("tightest", [](const Admissibility& a) -> std::optional<AdmissibilityCheck> {
        if (const auto* c = a.tightest()) return *c;
        return std::nullopt;
      }, "The check with the smallest margin, or None.")
      .def_property_readonly("reason", &Admissibility::reason, "why not admissible (one line); '' when admissible")
      .def("__repr__", [](const Admissibility& a) {
        return "Admissibility(" + std::string(a.ok ? "ok" : "not ok: " + a.reason()) + ", " + std::to_string(a.checks.size()) + " checks)";
      });
}

void bind_stability(py::module_& m) {
  py::class_<Stability>(m, "Stability",
      "Local stability of a periodic orbit (Eqs. 62-65): the monodromy DP, its eigenvalues (those that decide: count of "
      "them, larger modulus first), stable, the spectral radius and the distances to the local bifurcations.")
      .def_readonly("DP", &Stability::DP, "2x2 float array")
      .def_property_readonly("eigenvalues", [](const Stability& s) {
        py::array_t<std::complex<double>> v(s.count);
        for (int i = 0; i < s.count; ++i) v.mutable_at(i) = s.eigenvalues[i];
        return v;
      }, "the deciding eigenvalues (complex array of length count)")
      .def_readonly("count", &Stability::count, "2, or 1 for an autonomous orbit (its trivial multiplier apart)")
      .def_readonly("trivial", &Stability::trivial, "an autonomous orbit's multiplier 1 as computed, else None")
      .def_readonly("stable", &Stability::stable, "every deciding eigenvalue inside the unit circle")
      .def_readonly("spectral_radius", &Stability::spectral_radius, "the largest deciding |eigenvalue|")
      .def_readonly("saddle_node", &Stability::saddle_node, "det DP - tr DP + 1")
      .def_readonly("period_doubling", &Stability::period_doubling, "det DP + tr DP + 1")
      .def_readonly("neimark_sacker", &Stability::neimark_sacker, "det DP - 1")
      .def("__repr__", [](const Stability& s) {
        return std::string("Stability(") + (s.stable ? "stable" : "unstable") + ", spectral radius " +
               std::string(py::repr(py::float_(s.spectral_radius))) + ")";
      });
  m.def("stability", [](const py::object& structure, const Parameters& p, const Eigen::VectorXd& u) {
    const Structure s = to_structure(structure);
    const EquationSystem sys(s, p);
    if (u.size() != 2 * static_cast<Eigen::Index>(s.size()))
      throw py::value_error("stability: unknowns has " + std::to_string(u.size()) + " values; " + s.str() + " needs " +
                            std::to_string(2 * s.size()) + " (x, phase of each switching point)");
    return stability(sys, u);
  }, py::arg("structure"), py::arg("params"), py::arg("unknowns"),
        "The stability of the orbit with switching points `unknowns` (x0, phase0, x1, ...) of a structure.");
  m.def("stability_of", &stability_of, py::arg("DP"), py::arg("autonomous") = false,
        "The stability of a 2x2 monodromy-like matrix.");
}

void bind_orbit(py::module_& m) {
  py::enum_<OrbitStatus>(m, "OrbitStatus", "A solve's outcome: an admissible orbit, a root that is no orbit, or no root.")
      .value("admissible", OrbitStatus::admissible)
      .value("inadmissible", OrbitStatus::inadmissible)
      .value("not_converged", OrbitStatus::not_converged);
  py::enum_<SolveEnd>(m, "SolveEnd", "Whether a solve finished or was stopped by its observer.").value("finished", SolveEnd::finished).value("stopped", SolveEnd::stopped);
  py::enum_<SeedKind>(m, "SeedKind", "Where a solve's converged start came from: the guess, a simulation or the global search.").value("guess", SeedKind::guess).value("simulation", SeedKind::simulation).value("search", SeedKind::search);
  py::class_<Orbit>(m, "Orbit",
      "A solve's result: status and reason (a root that is no orbit, or no root, is a result, not an exception), "
      "the switching points, residual, admissibility, stability, how it was seeded.")
      .def_readonly("structure", &Orbit::structure, "the solved Structure")
      .def_readonly("params", &Orbit::params, "the Parameters solved at")
      .def_readonly("status", &Orbit::status, "OrbitStatus: admissible, inadmissible or not_converged")
      .def_property_readonly("ok", &Orbit::ok, "status == OrbitStatus.admissible")
      .def_readonly("reason", &Orbit::reason, "why it is not admissible / not found (one line)")
      .def_readonly("attempts", &Orbit::attempts, "the seeds tried, one line each")
      .def_readonly("unknowns", &Orbit::unknowns, "x0, phase0, x1, phase1, ... (float array of 2n)")
      .def_property_readonly("points", [](const Orbit& o) { return records(o.points); },
                             "switching points (structured array: map, x, phase, duration, F1, F2; phase is omega t, "
                             "not reduced; duration in phase)")
      .def_readonly("residual", &Orbit::residual, "max-norm of the scaled residual")
      .def_readonly("solver", &Orbit::solver, "SolverSummary of the final solve")
      .def_readonly("admissibility", &Orbit::admissibility, "Admissibility: every condition with its margin")
      .def_readonly("stability", &Orbit::stability, "Stability: DP and its eigenvalues")
      .def_readonly("seed", &Orbit::seed, "SeedKind: where the converged start came from")
      .def_readonly("seed_detail", &Orbit::seed_detail, "which guess, simulation or search point (one line)")
      .def_readonly("time_ms", &Orbit::time_ms, "wall-clock time of the solve")
      .def_readonly("end", &Orbit::end, "SolveEnd: finished, or stopped by the progress callback")
      .def_readonly("degenerate", &Orbit::degenerate, "a map of zero length: the orbit sits on a bifurcation boundary")
      .def_readonly("degeneracy", &Orbit::degeneracy, "what is degenerate (one line)")
      .def("to_dict", [](const Orbit& o, const py::handle& solver) {
        const SolverKind kind = enum_arg<SolverKind>(solver, "solver");
        return json_to_python(cli::orbit_json(o.structure, o.params, o, kind == SolverKind::ceres ? "ceres" : "newton", o.reason).dump());
      }, py::arg("solver") = "newton",
           "The JSON of `stickslip solve --json` (solver: the one used; the program's reason for a failed solve also "
           "says what the simulator sees, this one is the library's).")
      .def("__repr__", [](const Orbit& o) {
        return "Orbit(" + o.structure.str() + ", " + cli::orbit_status_name(o.status) + (o.ok() ? "" : ": " + o.reason) + ")";
      });
  m.def("solve", [](const py::object& structure, const Parameters& p, const SolveOptions& o, const py::object& progress) {
    const Structure s = to_structure(structure);
    return run_watched(o, progress, [&](const SolveOptions& options) { return solve(s, p, options); });
  }, py::arg("structure"), py::arg("params"), py::arg_v("options", SolveOptions{}, "SolveOptions()"), py::arg("progress") = py::none(),
        "The periodic orbit of `structure` at `params`: seeded (options.guess, the simulated steady state, a global "
        "search), converged (Newton or Ceres), checked for admissibility, its stability assessed. ValueError for bad "
        "parameters or options; no orbit is a result with status and reason. The GIL is released; "
        "progress(ProgressReport) may return 'stop' (end == SolveEnd.stopped); Ctrl-C raises KeyboardInterrupt.");
}

}  // namespace

void bind_solve(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(OrbitPoint, map, x, phase, duration, F1, F2);
  bind_solve_options(m);
  bind_reports(m);
  bind_stability(m);
  bind_orbit(m);
}

}  // namespace stickslip::python
