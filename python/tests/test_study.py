"""study: a 50-value study of small region maps gives the same runs on threads and on a two-worker
Dask LocalCluster, and the program's own maps at the same values; a stopped study (on_run, or
Ctrl-C to `stickslip study`) keeps whole files only and, run again, computes only the missing runs;
the table reads back with numpy and pandas, its provenance beside it; the samplers stay in their
bounds and repeat with their seed; bad input exits 2 with one line naming the value."""

import glob
import json
import os
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

import stickslip as ss
from conftest import example, run_cli, without_times

SCENE = example("study", "b-maps.toml")
STUDY = example("study", "b-maps.study.toml")


def write_study(tmp_path, body, name="s.toml"):
    path = tmp_path / name
    path.write_text(f'[study]\nscene = "{SCENE}"\ncommand = "regions"\ncells = [8, 4]\n' + body)
    return str(path)


def comparable(record):
    """A run's record without its wall-clock times (the only thing that may differ between two computations)."""
    return without_times({k: v for k, v in record.items() if k != "row"}), {k: v for k, v in record["row"].items() if k != "time_ms"}


def run_files(out):
    return sorted(os.path.basename(p) for p in glob.glob(os.path.join(out, "runs", "*")))


@pytest.fixture(scope="module")
def client():
    """A Dask cluster of two worker processes on this machine (their nannies restart a killed one)."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as c:
        yield c


def test_fifty_maps_on_threads_and_on_a_local_cluster_are_the_same(tmp_path, client):
    on_threads = ss.study(STUDY, out=str(tmp_path / "threads"), threads=2, progress=False)
    assert len(on_threads.records) == 50 and not on_threads.missing and len(on_threads.computed) == 50
    on_cluster = ss.study(STUDY, out=str(tmp_path / "cluster"), client=client, progress=False)
    assert [r["key"] for r in on_cluster.records] == [r["key"] for r in on_threads.records]
    assert [comparable(r) for r in on_cluster.records] == [comparable(r) for r in on_threads.records]
    # The boundary moves with b: not 50 copies of one map.
    assert len({json.dumps(r["grid"]["index"]) for r in on_threads.records}) > 5
    # The program's own map at two of the values (the study adds nothing to what a run computes).
    for r in on_threads.records[::49]:
        cli = run_cli("regions", "--scene", SCENE, "--b", repr(r["values"]["b"]), "--json")
        assert cli.status == 0, cli.err
        assert without_times(cli.json()) == without_times(r["result"])


def test_a_stopped_study_resumes_computing_only_the_missing_runs(tmp_path):
    path = write_study(tmp_path, "[grid]\nb = [21.0, 24.0, 27.0, 30.0, 33.0, 36.0]\n")
    out = str(tmp_path / "out")
    seen = []

    def stop_after_two(record):
        seen.append(record["key"])
        if len(seen) == 2:
            raise KeyboardInterrupt

    first = ss.study(path, out=out, threads=2, progress=False, on_run=stop_after_two)
    assert first.interrupted and 2 <= len(first.records) < 6
    kept = run_files(out)
    assert kept == sorted(r["key"] + ".json" for r in first.records)  # whole files only, no temporary ones
    again = ss.study(path, out=out, threads=2, progress=False)
    assert not again.interrupted and len(again.records) == 6 and not again.missing
    assert sorted(again.computed) == sorted({r["key"] for r in again.records} - {k[:-5] for k in kept})
    last = ss.study(path, out=out, progress=False)
    assert last.computed == []  # nothing left to compute
    assert repr(last) == f"StudyResult(regions, 6 of 6 runs, 0 computed, in {out!r})"


def test_a_killed_worker_loses_only_its_run(tmp_path, client):
    path = write_study(tmp_path, "[grid]\nb = [21.0, 23.0, 25.0, 27.0, 29.0, 31.0, 33.0, 35.0]\n")
    killed = []

    def kill_a_worker(record):
        if not killed:
            busy = [w for w, keys in client.processing().items() if keys]  # a worker with runs on it
            pid = client.run(os.getpid, workers=busy[:1])[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    on_cluster = ss.study(path, out=str(tmp_path / "cluster"), client=client, progress=False, on_run=kill_a_worker)
    assert killed and not on_cluster.interrupted and not on_cluster.missing and len(on_cluster.computed) == 8
    on_threads = ss.study(path, out=str(tmp_path / "threads"), progress=False)
    assert [comparable(r) for r in on_cluster.records] == [comparable(r) for r in on_threads.records]


def test_the_program_runs_on_the_scheduler_it_is_named(tmp_path, client):
    path = write_study(tmp_path, "[grid]\nb = [25.0, 35.0]\n")
    r = run_cli("study", path, "--scheduler", client.scheduler.address, "--out", str(tmp_path / "cluster"), "--quiet")
    assert r.status == 0 and "2 runs (2 computed, 0 found)" in r.out, r.err
    on_threads = ss.study(path, out=str(tmp_path / "threads"), progress=False)
    on_cluster = ss.study(path, out=str(tmp_path / "cluster"), progress=False)  # found, not computed
    assert on_cluster.computed == [] and [comparable(r) for r in on_cluster.records] == [comparable(r) for r in on_threads.records]


def test_a_run_the_library_refuses_stops_the_study_naming_it(tmp_path, monkeypatch):
    import stickslip.studies as st
    path = write_study(tmp_path, "[grid]\nb = [21.0, 24.0, 27.0]\n")
    real = st.run_one

    def refuse_24(command, scene_text, values, cells, stop=None):
        if values["b"] == 24.0:
            raise ValueError("regions: refused for the test")
        return real(command, scene_text, values, cells, stop)

    monkeypatch.setattr(st, "run_one", refuse_24)
    with pytest.raises(ss.StudyError, match=r"^study: the run at b = 24.0: regions: refused for the test$"):
        ss.study(path, out=str(tmp_path / "out"), threads=1, progress=False)
    assert "b" in pd.read_csv(tmp_path / "out" / "study.csv").columns  # what was done before is in the table


def test_ctrl_c_to_the_program_keeps_what_is_done(tmp_path):
    binary = os.environ.get("STICKSLIP_BINARY") or pytest.skip("STICKSLIP_BINARY is not set (run through ctest)")
    path = write_study(tmp_path, "[grid]\nb = { from = 20.0, to = 40.0, count = 12 }\n")
    out = str(tmp_path / "out")
    p = subprocess.Popen([binary, "study", path, "--out", out, "--threads", "1"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while len(glob.glob(os.path.join(out, "runs", "*.json"))) < 2 and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    kept = run_files(out)
    if p.returncode == 0:
        pytest.skip("the study ended before Ctrl-C reached it")
    assert p.returncode == 130, err
    assert f"interrupted; {len(kept)} of 12 runs kept in {out}" in err.strip().splitlines()[-1]
    assert all(k.endswith(".json") and not k.startswith(".") for k in kept)
    assert len(pd.read_csv(os.path.join(out, "study.csv"))) == len(kept)
    r = run_cli("study", path, "--out", out, "--quiet")
    assert r.status == 0, r.err
    assert f"12 runs ({12 - len(kept)} computed, {len(kept)} found)" in r.out


def test_the_table_reads_back_with_its_provenance(tmp_path):
    path = write_study(tmp_path, "[grid]\nb = [25.0, 35.0]\nd1 = [1.0]\n")
    r = run_cli("study", path, "--out", str(tmp_path / "out"), "--quiet")
    assert r.status == 0, r.err
    csv = str(tmp_path / "out" / "study.csv")
    table = np.genfromtxt(csv, delimiter=",", names=True, dtype=None, encoding=None)
    frame = pd.read_csv(csv)
    assert list(table.dtype.names) == list(frame.columns)
    assert list(frame.columns[:2]) == ["b", "d1"] and "curves" in frame.columns and "structures" in frame.columns
    assert frame["b"].tolist() == [25.0, 35.0] and table["b"].tolist() == [25.0, 35.0]
    records = [json.load(open(f)) for f in glob.glob(str(tmp_path / "out" / "runs" / "*.json"))]
    by_b = {rec["values"]["b"]: rec for rec in records}
    assert frame["curves"].tolist() == [len(by_b[b]["result"]["curves"]) for b in (25.0, 35.0)]
    prov = json.load(open(csv + ".provenance.json"))
    assert {"program", "version", "commit", "command", "parameters", "flows", "options"} <= set(prov)
    assert prov["command"].startswith("stickslip study ") and prov["options"]["study"]["grid"]["b"] == [25.0, 35.0]
    assert prov["parameters"] == ss.Scene.load(SCENE).params.to_dict()
    program = run_cli("regions", "--scene", SCENE, "--json").json()["provenance"]
    assert prov["options"]["run_options"] == program["options"] and prov["flows"] == program["flows"]


def test_a_grids_dataset_has_its_axes_and_label_maps(tmp_path):
    xr = pytest.importorskip("xarray")
    s = ss.study(write_study(tmp_path, "[grid]\nb = [25.0, 35.0]\n"), out=str(tmp_path / "out"), progress=False)
    ds = s.dataset()
    assert isinstance(ds, xr.Dataset) and ds["label"].dims == ("b", "A0", "omega")
    assert ds["label"].shape == (2, 4, 8) and ds["curves"].values.tolist() == s.table["curves"].tolist()
    labels = ds["label"].attrs["labels"]
    m = ss.regions(ss.Parameters.paper().replace(b=35.0), (3.0, 5.0), (80.0, 90.0),
                   options=ss.Scene.load(SCENE).regions_run().options)
    g = m.grid(8, 4)
    assert [[labels[c] if c >= 0 else None for c in row] for row in ds["label"].values[1].tolist()] == \
        [[g.names[c] if c >= 0 else None for c in row] for row in g.index.tolist()]


def test_an_atlas_study_is_the_programs_atlas_at_each_point(tmp_path):
    path = tmp_path / "atlas.toml"
    path.write_text(f'[study]\nscene = "{example("run", "p201.toml")}"\ncommand = "atlas"\n'
                    '[sample]\nmethod = "latin-hypercube"\ncount = 2\nseed = 2\n[sample.bounds]\nd1 = [0.5, 1.5]\n')
    s = ss.study(str(path), out=str(tmp_path / "out"), progress=False)
    assert len(s.records) == 2 and list(s.table.columns[:2]) == ["d1", "branches"]
    for r in s.records:
        cli = run_cli("atlas", "--scene", example("run", "p201.toml"), "--d1", repr(r["values"]["d1"]), "--json")
        assert cli.status == 0, cli.err
        assert without_times(cli.json()) == without_times(r["result"])
        assert r["row"]["branches"] == len(cli.json()["branches"])


@pytest.mark.parametrize("method", ["sobol", "latin-hypercube"])
def test_a_sample_stays_in_its_bounds_and_repeats_with_its_seed(tmp_path, method):
    body = f'[sample]\nmethod = "{method}"\ncount = 4\nseed = 7\n[sample.bounds]\nb = [20.0, 40.0]\nd1 = [0.5, 1.5]\n'
    a, b = ss.read_study(write_study(tmp_path, body, "a.toml")), ss.read_study(write_study(tmp_path, body, "b.toml"))
    assert a.points == b.points and len(a.points) == 4 and len({p["b"] for p in a.points}) == 4
    assert all(20 <= p["b"] <= 40 and 0.5 <= p["d1"] <= 1.5 for p in a.points)
    if method == "latin-hypercube":  # one point in each quarter of each bound
        assert sorted(int((p["b"] - 20) // 5) for p in a.points) == [0, 1, 2, 3]


BAD = {
    "a missing file": (None, "nothing.toml: no such file"),
    "an unknown parameter": ("[grid]\nbb = [1.0]\n", "[grid] 'bb' is not a parameter; allowed: "),
    "a map axis": ("[grid]\nA0 = [1.0]\n", "[grid] 'A0' is the region map's y axis"),
    "an empty grid": ("[grid]\nb = []\n", "[grid] b = [] is empty"),
    "an empty range": ("[grid]\nb = { from = 1.0, to = 2.0, count = 0 }\n", "count = 0 must be a whole number >= 1"),
    "a bad sampler": ('[sample]\nmethod = "halton"\ncount = 4\n[sample.bounds]\nb = [1.0, 2.0]\n',
                      "[sample] method 'halton' is not a sampler; allowed: latin-hypercube, sobol"),
    "bad bounds": ('[sample]\nmethod = "sobol"\ncount = 4\n[sample.bounds]\nb = [2.0, 1.0]\n', "b = [2.0, 1.0]: [low, high] with low < high"),
    "a bad value": ("[grid]\nc1 = [-1.0]\n", "at c1 = -1.0: "),
    "both": ("[grid]\nb = [1.0]\n[sample]\nmethod = 'sobol'\n", "give either [grid]"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exits_2_with_one_line(tmp_path, case):
    body, message = BAD[case]
    path = write_study(tmp_path, body) if body is not None else str(tmp_path / "nothing.toml")
    r = run_cli("study", path, "--out", str(tmp_path / "out"))
    assert r.status == 2 and r.err.count("\n") == 1 and r.err.startswith("stickslip: study: "), r.err
    assert message in r.err, r.err
    with pytest.raises(ss.StudyError, match=".*"):
        ss.study(path, out=str(tmp_path / "out"))


def test_bad_options_and_an_unreachable_scheduler_exit_2(tmp_path):
    path = write_study(tmp_path, "[grid]\nb = [25.0]\n")
    for args, message in ((["--threads", "0"], "--threads 0: a whole number >= 1"),
                          (["--scheduler", "tcp://127.0.0.1:9", "--timeout", "1"], "--scheduler tcp://127.0.0.1:9: no Dask scheduler answered"),
                          (["--frobnicate"], "unrecognized arguments: --frobnicate"),
                          (["--threads", "2", "--scheduler", "tcp://127.0.0.1:9"], "--threads 2 is for local runs")):
        r = run_cli("study", path, "--out", str(tmp_path / "out"), *args)
        assert r.status == 2 and r.err.count("\n") == 1 and message in r.err, r.err
