"""continue_branch: the P21 branch's ends equal the program's to the last bit, the arrays have
their documented shapes, on_point and progress stop a run through the observer contract, and the
simulator confirms a branch point."""

import numpy as np
import pytest

import stickslip as ss
from conftest import run_cli, without_times


@pytest.fixture(scope="module")
def branch201():
    return ss.continue_branch("201", ss.Parameters.paper(), 52.6)


def test_p201_branch_equals_the_programs_json_to_the_last_bit(branch201):
    cli = run_cli("continue", "--structure", "201", "--from", "52.6", "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    assert [e["value"] for e in j["ends"]] == [e.event.value for e in branch201.ends]
    assert [e["event"] for e in j["ends"]] == [str(e.event.kind) for e in branch201.ends]
    assert without_times(branch201.to_dict()) == without_times(j)


def steady_at(omega):
    sim = ss.simulate(ss.Parameters(omega=omega), options=ss.SimulateOptions(periods=600))
    return sim.steady.structure


def test_p201_ends_where_the_simulator_changes_structure(branch201):
    # Table 1 prints 201 on (52.600, 80.214), 1e-3 coarse and off by more at both ends (the
    # paper's scan missed short sticks and flights, docs/paper-differences.md); the simulator
    # decides: 201 just inside each end, the structure the event names just outside.
    ends = {e.direction: e.event for e in branch201.ends}
    down, up = ends[ss.Direction.down], ends[ss.Direction.up]
    assert down.kind == ss.EventKind.stick_vanishing and down.next == ss.Structure("21")
    assert up.kind == ss.EventKind.flight_vanishing and up.next == ss.Structure("20")
    assert abs(down.value - 52.600) < 5e-3 and abs(up.value - 80.214) < 5e-3
    for end, outside in ((down, -1), (up, 1)):
        assert steady_at(end.value - outside * 0.05) == ss.Structure("201")
        assert steady_at(end.value + outside * 0.05) == end.next


def test_the_p21_branch_between_the_201_branches():
    # 21 on (3.540, 52.599): both its ends lead into 201.
    b = ss.continue_branch("21", ss.Parameters.paper(), 10.0)
    assert b.ok
    assert abs(b.low - 3.540) < 3e-3 and abs(b.high - 52.599) < 3e-3
    assert all(e.event.next == ss.Structure("201") for e in b.ends)
    cli = run_cli("continue", "--structure", "21", "--from", "10", "--json").json()
    assert [e["value"] for e in cli["ends"]] == [e.event.value for e in b.ends]


def test_branch_arrays_have_the_documented_shapes_and_dtypes(branch201):
    b = branch201
    m, n = len(b.points), len(b.structure)
    assert b.values.shape == (m,) and b.values.dtype == np.float64
    for name in ("x", "phase", "duration"):
        assert getattr(b, name).shape == (m, n) and getattr(b, name).dtype == np.float64
    assert b.unknowns.shape == (m, 2 * n)
    assert np.array_equal(b.x, b.unknowns[:, 0::2]) and np.array_equal(b.phase, b.unknowns[:, 1::2])
    assert np.allclose(b.duration.sum(axis=1), 2 * np.pi, rtol=0, atol=1e-12)
    assert b.eigenvalues.shape == (m, 2) and b.eigenvalues.dtype == np.complex128
    assert b.stable.shape == (m,) and b.stable.dtype == np.bool_
    assert b.unstable.shape == (len(b.unstable), 2)
    assert np.all(np.diff(b.values) > 0)  # 201 has no fold: the parameter rises along the arclength
    assert b.values[0] == b.low and b.values[-1] == b.high
    assert np.array_equal(b.stable, np.max(np.abs(b.eigenvalues), axis=1) < 1)


def test_the_simulator_confirms_a_branch_point(branch201):
    b = branch201
    i = len(b.points) // 2
    p = b.params.replace(omega=b.values[i])
    sim = ss.simulate(p, ss.State(b.x[i, 0], p.V, b.phase[i, 0]), ss.SimulateOptions(periods=20))
    assert sim.steady.structure == ss.Structure("201")
    assert np.max(np.abs(sim.points["x"][:3] - b.x[i])) < 1e-8


def test_on_point_that_returns_stop_stops_the_branch_and_keeps_its_points():
    seen = []

    def on_point(point):
        seen.append(point.value)
        return ss.Control.stop if len(seen) == 3 else None

    b = ss.continue_branch("201", ss.Parameters.paper(), 60.0, ss.ContinuationOptions(direction="up"), on_point=on_point)
    assert len(seen) == 3
    assert [e.cause for e in b.ends] == [ss.BranchEndCause.observer]
    assert len(b.points) >= 1 and b.values[-1] <= max(seen)


def test_progress_that_returns_stop_stops_the_branch():
    # Seeded from a solved orbit (no simulation, no search: the seeding would hear it first).
    p = ss.Parameters(omega=60.0)
    orbit = ss.solve("201", p)
    seed = ss.SolveOptions(unknowns=orbit.unknowns, use_simulation=False, use_search=False)
    # Small steps, so that the run lasts longer than the ~50 ms between its progress reports.
    o = ss.ContinuationOptions(initial_step=1e-4, max_step=1e-4, max_steps=100000)
    calls = []
    b = ss.continue_branch("201", p, 60.0, o, seed=seed, progress=lambda r: calls.append(r) or "stop")
    assert b.ok and len(calls) >= 1
    assert ss.BranchEndCause.observer in [e.cause for e in b.ends]
    whole = ss.continue_branch("201", p, 60.0, o, seed=seed)
    assert len(b.points) < len(whole.points)
    assert all(e.cause == ss.BranchEndCause.event for e in whole.ends)


def test_progress_that_stops_the_seeding_is_a_branch_without_a_start():
    b = ss.continue_branch("201", ss.Parameters.paper(), 60.0, progress=lambda r: "stop")
    assert not b.ok and "stopped" in b.reason


def test_an_exception_in_a_callback_propagates():
    class Mine(Exception):
        pass

    def on_point(point):
        raise Mine("from on_point")

    with pytest.raises(Mine, match="from on_point"):
        ss.continue_branch("201", ss.Parameters.paper(), 60.0, on_point=on_point)


def test_a_callback_returning_something_else_is_a_value_error():
    with pytest.raises(ValueError, match="a callback returned 'stpo'"):
        ss.continue_branch("201", ss.Parameters.paper(), 60.0, on_point=lambda p: "stpo")


def test_continue_in_another_parameter():
    o = ss.ContinuationOptions(param="A0", direction="up", upper_bound=95.0)
    b = ss.continue_branch("201", ss.Parameters(omega=60.0), 90.0, o)
    assert b.param == "A0"
    assert b.ends[0].event.kind == ss.EventKind.range_end and abs(b.values[-1] - 95.0) < 1e-12
