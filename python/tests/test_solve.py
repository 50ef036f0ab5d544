"""solve: the Python orbit equals the program's to the last bit (a Table 2 orbit), the simulator
confirms it, arrays have their documented shapes, and no orbit is a result, not an exception."""

import math
import os

import numpy as np
import pytest

import stickslip as ss
from conftest import example, run_cli, without_times


def reduced(phase):
    """Omega t in [0, 2 pi), as the program writes it (cli/output.cpp)."""
    r = math.fmod(phase, 2 * math.pi)
    return r + 2 * math.pi if r < 0 else r


def solve_scene(path, **options):
    scene = ss.Scene.load(path)
    opts = ss.SolveOptions(**options)
    if scene.guess is not None:
        opts.guess = scene.guess
    return ss.solve(ss.Structure(scene.structure, scene.periods), scene.params, opts)


def test_table2_orbit_equals_the_programs_json_to_the_last_bit():
    path = example("table2", "fig17a.toml")
    orbit = solve_scene(path)
    cli = run_cli("solve", "--scene", path, "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    assert orbit.ok and j["admissible"]
    pts = orbit.points
    assert [p["map"] for p in j["points"]] == list(pts["map"])
    assert [p["x"] for p in j["points"]] == list(pts["x"])  # exact: the same doubles
    assert [p["phase"] for p in j["points"]] == [reduced(v) for v in pts["phase"]]
    assert [p["duration"] for p in j["points"]] == list(pts["duration"])
    ev = orbit.stability.eigenvalues
    assert [complex(e["re"], e["im"]) for e in j["eigenvalues"]] == list(ev)
    assert without_times(orbit.to_dict()) == without_times(j)


def test_table2_orbit_at_the_papers_printed_precision():
    # Table 2, Fig. 17(a) as printed (examples/table2/fig17a.expected.json, 10 digits).
    orbit = solve_scene(example("table2", "fig17a.toml"))
    first = orbit.points[0]
    assert first["map"] == 1
    assert abs(first["x"] - 0.7151834109) < 1e-9 and abs(first["phase"] % (2 * math.pi) - 0.5550324345) < 1e-9


def test_the_simulator_confirms_a_solved_orbit():
    p = ss.Parameters(omega=1.35)
    orbit = ss.solve("(02)^2 01", p)
    assert orbit.ok, orbit.reason
    q = orbit.points[0]
    # From the orbit's first switching point, the simulator (which never uses the equations)
    # settles at once on the same structure and the same switching points.
    sim = ss.simulate(p, ss.State(q["x"], p.V, q["phase"]), ss.SimulateOptions(periods=20))
    assert sim.steady.structure == ss.Structure("(02)^2 01")
    seen = sim.points[: len(orbit.points)]
    assert list(seen["map"]) == list(orbit.points["map"])
    assert np.max(np.abs(seen["x"] - orbit.points["x"])) < 1e-8
    assert np.max(np.abs(seen["phase"] - orbit.points["phase"])) < 1e-8


def test_orbit_arrays_have_the_documented_shapes_and_dtypes():
    orbit = ss.solve("201", ss.Parameters(omega=3.0))
    n = 3
    assert orbit.points.shape == (n,)
    assert orbit.points.dtype.names == ("map", "x", "phase", "duration", "F1", "F2")
    assert orbit.points["x"].dtype == np.float64 and orbit.points["map"].dtype == np.int32
    assert orbit.unknowns.shape == (2 * n,) and orbit.unknowns.dtype == np.float64
    assert np.array_equal(orbit.unknowns[0::2], orbit.points["x"])
    assert orbit.stability.eigenvalues.dtype == np.complex128 and orbit.stability.eigenvalues.shape == (2,)
    assert orbit.stability.DP.shape == (2, 2)
    assert abs(np.sum(orbit.points["duration"]) - 2 * math.pi) < 1e-12
    assert orbit.admissibility.ok and orbit.admissibility.margins.shape == (len(orbit.admissibility.checks),)
    assert np.all(orbit.admissibility.margins > 0)
    # The eigenvalues are those of DP (numpy's own eigensolver, not the library's).
    assert np.allclose(sorted(np.abs(np.linalg.eigvals(orbit.stability.DP))), sorted(np.abs(orbit.stability.eigenvalues)), atol=1e-12)


def test_stability_of_given_unknowns_is_the_solves():
    p = ss.Parameters(omega=3.0)
    orbit = ss.solve("201", p)
    st = ss.stability("201", p, orbit.unknowns)
    assert np.array_equal(st.DP, orbit.stability.DP)
    with pytest.raises(ValueError, match="needs 6"):
        ss.stability("201", p, orbit.unknowns[:4])


def test_no_orbit_is_a_result_with_a_reason():
    # 21 exists for omega in (3.54, 52.6) (Table 1); at omega = 1.35 no seed finds an admissible root.
    orbit = ss.solve("21", ss.Parameters(omega=1.35), ss.SolveOptions(use_search=False))
    assert not orbit.ok
    assert orbit.status in (ss.OrbitStatus.inadmissible, ss.OrbitStatus.not_converged)
    assert orbit.reason and "\n" not in orbit.reason
    cli = run_cli("solve", "--structure", "21", "--omega", "1.35", "--json")
    assert cli.status == 1 and cli.json()["admissible"] is False


def test_progress_that_returns_stop_stops_the_solve():
    calls = []

    def progress(report):
        calls.append(report)
        return "stop"

    # A structure the simulation does not show, so the solve seeds by simulation and search.
    orbit = ss.solve("21", ss.Parameters(omega=1.35), progress=progress)
    assert calls and isinstance(calls[0], ss.ProgressReport)
    assert orbit.end == ss.SolveEnd.stopped


SCENES = sorted(
    os.path.join(d, f)
    for d in (example("table2"), example("models"))
    if os.path.isdir(d)
    for f in os.listdir(d)
    if f.endswith(".toml")
)


@pytest.mark.parametrize("path", SCENES, ids=os.path.basename)
def test_every_example_scene_solves_as_the_program_does(path):
    # Table 2's orbits and the models' (static friction, Stribeck, Duffing): the scene read by
    # Python and solved equals `stickslip solve --scene` (every field but the times).
    orbit = solve_scene(path)
    cli = run_cli("solve", "--scene", path, "--json")
    assert cli.status in (0, 1), cli.err
    j = cli.json()
    assert orbit.ok == j["admissible"]
    d = orbit.to_dict()
    if not orbit.ok:  # the program's reason also says what the simulator sees
        assert j["reason"].startswith(d.pop("reason")) and j.pop("reason")
    assert without_times(d) == without_times(j)
