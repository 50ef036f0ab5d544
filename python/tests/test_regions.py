"""regions: a small region map of the paper's scene from Python equals the program's to the last
bit; its arrays have the documented shapes and dtypes; the simulator (which never uses the
equations) sees the map's label in its cells; bad windows and options raise the program's
message; a progress callback stops the map and Ctrl-C interrupts it."""

import numpy as np
import pytest

import stickslip as ss
from conftest import ctrl_c_answer_time, run_cli, same_as_program, without_times

# Fig. 15's (omega, A0) plane around Table 1's (02)^2 01 and 0201 intervals, two lines and columns:
# about a second.
XRANGE, YRANGE = (0.6, 1.2), (60.0, 120.0)
CLI_WINDOW = ("--y", "A0", "--xrange", "0.6,1.2", "--yrange", "60,120", "--lines", "2", "--columns", "2")


@pytest.fixture(scope="module")
def small():
    return ss.regions(ss.Parameters.paper(), XRANGE, YRANGE, y="A0", options=ss.RegionsOptions(lines=2, columns=2))


def test_a_small_map_equals_the_programs_to_the_last_bit(small):
    cli = run_cli("regions", *CLI_WINDOW, "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    assert small.end == ss.RegionMapEnd.complete and len(small.curves) > 5
    assert [c["points"] for c in j["curves"]] == [c.points.tolist() for c in small.curves]  # the same doubles
    assert [r["structure"] for r in j["regions"]] == [l.structure for l in small.labels]
    assert without_times(small.to_dict()) == without_times(j)


def test_arrays_have_the_documented_shapes_and_dtypes(small):
    for c in small.curves:
        assert c.points.dtype == np.float64 and c.points.ndim == 2 and c.points.shape[1] == 2
        assert len(c) == c.points.shape[0] == len(c.orbits) >= 2
        assert all(u.shape == (2 * len(c.structure.maps),) for u in c.orbits)
        assert len(c.ends) == 2 and all(isinstance(e, ss.CurveEndCause) for e in c.end_causes)
    assert small.codim2.shape == (sum(len(c.codim2) for c in small.curves), 2) and small.codim2.dtype == np.float64
    assert small.line_values.dtype == np.float64 and small.line_values.shape == (len(small.lines),)
    assert np.all((small.line_values >= YRANGE[0]) & (small.line_values <= YRANGE[1]))
    g = small.grid(40, 30)
    assert g.x.shape == (40,) and g.y.shape == (30,) and g.index.shape == (30, 40) and g.index.dtype == np.int32
    assert np.all(np.diff(np.log(g.x)) > 0) and np.allclose(np.diff(np.log(g.x)), np.log(2.0) / 40)  # log axis
    assert g.index.min() >= -1 and g.index.max() == len(g.names) - 1
    # Each cell is the map's label at its centre.
    for j in (0, 13, 29):
        for i in (0, 21, 39):
            want = " or ".join(small.structures_at(g.x[i], g.y[j]))
            assert (g.names[g.index[j, i]] if g.index[j, i] >= 0 else "") == want


def test_the_simulator_sees_the_maps_label_in_its_cells(small):
    g = small.grid(12, 8)
    checked = 0
    for j in range(0, 8, 2):
        for i in range(0, 12, 2):
            k = g.index[j, i]
            if k < 0 or " or " in g.names[k] or g.names[k] == "NM":
                continue
            sim = ss.simulate(ss.Parameters(omega=g.x[i], A0=g.y[j]), options=ss.SimulateOptions(periods=1000))
            assert sim.steady.label == g.names[k], f"at omega = {g.x[i]}, A0 = {g.y[j]}"
            checked += 1
    assert checked >= 12


def test_bad_window_and_options_raise_the_programs_message():
    p = ss.Parameters.paper()
    cases = [
        (dict(xrange=(0.5, 3), yrange=(1, 2), y="omega"), ("--y", "omega", "--xrange", "0.5,3", "--yrange", "1,2")),
        (dict(xrange=(3, 0.5), yrange=(40, 150)), ("--y", "A0", "--xrange", "3,0.5", "--yrange", "40,150")),
        (dict(xrange=(0.5, 3), yrange=(10, 50), x="b1", y="b"), ("--x", "b1", "--y", "b", "--xrange", "0.5,3", "--yrange", "10,50")),
        (dict(xrange=(0.5, 3), yrange=(40, 150), options=ss.RegionsOptions(lines=-1)),
         ("--y", "A0", "--xrange", "0.5,3", "--yrange", "40,150", "--lines", "-1")),
        (dict(xrange=(0.5, 3), yrange=(40, 150), options=ss.RegionsOptions(lines=0, columns=0)),
         ("--y", "A0", "--xrange", "0.5,3", "--yrange", "40,150", "--lines", "0", "--columns", "0")),
    ]
    for kw, args in cases:
        with pytest.raises(ValueError) as e:
            ss.regions(p, **kw)
        assert "\n" not in str(e.value)
        same_as_program(e.value, "regions", *args)
    with pytest.raises(ValueError, match="c1 = -30"):
        ss.regions(ss.Parameters(c1=-30), XRANGE, YRANGE)
    with pytest.raises(ValueError, match="'speed' is not a parameter"):
        ss.regions(p, XRANGE, YRANGE, y="speed")
    with pytest.raises(ValueError, match=r"nx = 0, ny = 5 must be in \[1, 10000\]"):
        ss.regions(p, XRANGE, YRANGE, options=ss.RegionsOptions(lines=1, columns=0)).grid(0, 5)


def test_progress_that_returns_stop_stops_the_map_and_keeps_what_it_found(small):
    calls = []

    def progress(report):
        calls.append(report.fraction)
        return "stop" if report.fraction > 0.5 else None  # once the lines' atlases are done

    m = ss.regions(ss.Parameters.paper(), XRANGE, YRANGE, y="A0", options=ss.RegionsOptions(lines=2, columns=2),
                   progress=progress)
    assert m.end == ss.RegionMapEnd.stopped
    assert calls[-1] > 0.5 and all(f <= 0.5 for f in calls[:-1])  # not asked again after 'stop'
    assert len(m.lines) == len(small.lines) and len(m.curves) < len(small.curves)  # what it found is kept


def test_ctrl_c_interrupts_a_map_within_a_second():
    # Fig. 15(a)'s window with 40 lines: many seconds of work.
    def run(progress):
        ss.regions(ss.Parameters.paper(), (0.5, 100), (40, 200), options=ss.RegionsOptions(lines=40), progress=progress)

    wall, waiting = ctrl_c_answer_time(run)
    assert wall - waiting < 1.0, f"{wall:.3f} s from SIGINT to KeyboardInterrupt, {waiting:.3f} s of it waiting for a CPU"


def test_help_is_useful():
    doc = ss.regions.__doc__
    for word in ("xrange", "progress", "KeyboardInterrupt", "ValueError", "RegionMap"):
        assert word in doc
    for cls in (ss.RegionMap, ss.EventCurve, ss.RegionsOptions, ss.LabelGrid, ss.Codim2Point):
        assert cls.__doc__ and len(cls.__doc__) > 40


def test_the_curves_of_local_bifurcations_are_carried_as_the_programs():
    # Issue 23: the period-doubling curve of 0201 on the chaotic Stribeck scene (s = 60, d1 = 0.1),
    # in RegionMap.bifurcations with its kind, the same points as the program's JSON.
    p = ss.Parameters.paper()
    p.set("s", 60.0)
    p.set("d1", 0.1)
    m = ss.regions(p, (1.51, 1.55), (88.0, 91.0), y="A0", options=ss.RegionsOptions(lines=0, columns=1))
    assert [str(c.kind) for c in m.bifurcations] == ["period-doubling"]
    c = m.bifurcations[0]
    assert c.structure.str() == "0201" and c.points.shape[1] == 2 and len(c) >= 2
    cli = run_cli("regions", "--s", "60", "--d1", "0.1", "--y", "A0", "--xrange", "1.51,1.55", "--yrange", "88,91",
                  "--lines", "0", "--columns", "1", "--threads", "1", "--json")
    assert cli.status == 0, cli.err
    assert [b["points"] for b in cli.json()["bifurcation_curves"]] == [b.points.tolist() for b in m.bifurcations]
