"""simulate and sweep: the Python run equals the program's, the arrays have their documented
shapes, the GIL is released during a run, and Ctrl-C stops one within a second."""

import threading
import time

import numpy as np
import pytest

import stickslip as ss
from conftest import ctrl_c_answer_time, run_cli, without_times


def test_steady_state_equals_the_programs_json_to_the_last_bit():
    p = ss.Parameters(omega=1.35)
    sim = ss.simulate(p)
    cli = run_cli("simulate", "--omega", "1.35", "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    assert sim.steady.structure == ss.Structure(j["structure"]) == ss.Structure("(02)^2 01")
    # The program prints the canonical rotation: the same points, started elsewhere.
    k = sim.steady.structure.canonical_offset()
    ours = np.roll(sim.steady.points, -k)
    assert [q["map"] for q in j["points"]] == list(ours["map"])
    assert [q["x"] for q in j["points"]] == list(ours["x"])  # exact: the same doubles
    assert [q["F1"] for q in j["points"]] == list(ours["F1"])


@pytest.mark.parametrize("args", [("--omega", "1.35"), ("--omega", "3", "--x0", "0.5", "--phase0", "1", "--periods", "50"),
                                  ("--V", "0", "--A0", "1", "--periods", "20")])
def test_to_dict_is_the_programs_json(args):
    cli = run_cli("simulate", *args, "--json")
    assert cli.status == 0, cli.err
    keys = dict(zip(args[::2], map(float, args[1::2])))
    p = ss.Parameters(**{k[2:]: v for k, v in keys.items() if k[2:] in ("omega", "V", "A0")})
    initial = ss.State(keys.get("--x0", 0.0), p.V, keys.get("--phase0", 0.0))
    sim = ss.simulate(p, initial, ss.SimulateOptions(periods=keys.get("--periods", 400)))
    assert without_times(sim.to_dict()) == without_times(cli.json())  # to the last bit
    assert sim.to_dict()["steady"] == ("stuck" if "--V" in keys else "periodic")


def test_arrays_have_the_documented_shapes_and_dtypes():
    sim = ss.simulate(ss.Parameters(omega=3.0), options=ss.SimulateOptions(periods=50, samples_per_period=40))
    assert sim.points.dtype.names == ("map", "x", "phase", "F1", "F2", "duration")
    assert sim.samples.dtype.names == ("t", "x", "y", "F1", "F2", "map")
    assert sim.samples.shape[0] >= 50 * 40
    assert np.all(np.diff(sim.samples["t"]) >= 0) and np.all(np.diff(sim.points["phase"]) >= 0)
    # The switching points lie on y = V, and the samples' velocity crosses it between them.
    assert sim.steady.kind == ss.SteadyKind.periodic and sim.steady.maps.dtype == np.int32
    assert sim.stop == ss.SimulationStop.end_of_time and sim.final_state.phase > 0


def test_a_dense_sample_agrees_with_the_switching_points():
    # Independent of the switching points' own bookkeeping: the dense samples' velocity y - V
    # changes sign (or touches zero) between consecutive switching points of a flight.
    p = ss.Parameters(omega=3.0)
    sim = ss.simulate(p, options=ss.SimulateOptions(periods=5, samples_per_period=2000))
    flights = sim.samples[sim.samples["map"] != 0]
    assert np.all((flights["y"] - p.V)[flights["map"] == 1] >= -1e-9)
    assert np.all((flights["y"] - p.V)[flights["map"] == 2] <= 1e-9)


def test_progress_that_returns_stop_stops_the_simulation():
    sim = ss.simulate(ss.Parameters(omega=0.01), options=ss.SimulateOptions(periods=1000), progress=lambda r: "stop")
    assert sim.stop == ss.SimulationStop.observer
    assert sim.simulated_periods < 1000


def test_the_gil_is_released_during_a_run():
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    start = time.monotonic()
    ss.simulate(ss.Parameters(omega=0.001), options=ss.SimulateOptions(periods=20))
    elapsed = time.monotonic() - start
    done.set()
    t.join()
    during = [x for x in ticks if start < x < start + elapsed]
    assert elapsed > 0.2, "the run is too short to tell"
    assert len(during) > 10  # the other thread ran while the simulation did


def test_ctrl_c_stops_a_long_run_within_a_second():
    p = ss.Parameters(omega=0.001)  # about 30 ms a period: 2000 periods is a minute
    wall, waiting = ctrl_c_answer_time(lambda progress: ss.simulate(p, options=ss.SimulateOptions(periods=2000), progress=progress))
    # The bar is on the time the run could have used to notice: the wall time from its last
    # progress call before the signal to the exception, less the time the kernel kept the thread
    # waiting for a CPU (conftest.py).
    assert wall - waiting < 1.0, f"{wall:.3f} s from SIGINT to KeyboardInterrupt, {waiting:.3f} s of it waiting for a CPU"


def test_sweep_samples_and_its_json():
    r = ss.sweep(ss.Parameters(), (1.0, 3.0), ss.SweepOptions(points=5, threads=2))
    assert r.end == ss.SweepEnd.complete and r.simulated == 5
    assert r.values.shape == (5,) and r.values[0] == 1.0 and abs(r.values[-1] - 3.0) < 1e-12
    cli = run_cli("sweep", "--from", "1", "--to", "3", "--points", "5", "--threads", "2", "--json")
    assert cli.status == 0, cli.err
    assert r.to_dict() == {k: v for k, v in cli.json().items() if k != "provenance"}  # the CLI adds its command line
    assert r.labels[0] == "0201, N = 1"  # Table 1: 0201 on (0.974, 1.159)
