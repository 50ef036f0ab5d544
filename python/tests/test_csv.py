"""Every CSV kind the program writes (simulate, sweep, continue, atlas, regions --csv) is read as
it is by numpy.genfromtxt(names=True), pandas.read_csv and gnuplot, with the columns of its header
and one row per record; its provenance is beside it (FILE.provenance.json), the JSON document's."""

import csv
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import run_cli

RUNS = {
    "simulate": ["simulate", "--omega", "1.35", "--periods", "20"],
    "sweep": ["sweep", "--from", "1", "--to", "2", "--points", "3"],
    "continue": ["continue", "--structure", "21", "--from", "4", "--to", "5", "--direction", "up"],
    "atlas": ["atlas", "--from", "3", "--to", "5"],
    "regions": ["regions", "--y", "A0", "--xrange", "3,5", "--yrange", "80,90", "--lines", "1", "--columns", "0"],
}


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("csv")
    out = {}
    for kind, args in RUNS.items():
        path = str(d / f"{kind}.csv")
        r = run_cli(*args, "--csv", path, "--json")
        assert r.status == 0, r.err
        out[kind] = (path, r.json()["provenance"])
    return out


def reference_rows(path):
    """The header and rows by Python's csv module (the independent reader)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("kind", list(RUNS))
def test_numpy_reads_it(outputs, kind):
    path, _ = outputs[kind]
    header, rows = reference_rows(path)
    a = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    a = np.atleast_1d(a)
    assert list(a.dtype.names) == header
    assert len(a) == len(rows) > 0
    first = header[0]
    if a.dtype[first].kind == "f":  # a numeric first column: the same numbers
        assert np.array_equal(a[first], np.array([float(r[0]) for r in rows]))


@pytest.mark.parametrize("kind", list(RUNS))
def test_pandas_reads_it(outputs, kind):
    pd = pytest.importorskip("pandas")
    path, _ = outputs[kind]
    header, rows = reference_rows(path)
    df = pd.read_csv(path)
    assert list(df.columns) == header
    assert len(df) == len(rows)


@pytest.mark.parametrize("kind", ["simulate", "sweep", "continue", "regions"])
def test_gnuplot_reads_it(outputs, kind, tmp_path):
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        pytest.skip("gnuplot is not installed")
    path, _ = outputs[kind]
    header, rows = reference_rows(path)
    col = 5 if kind == "regions" else 1  # a numeric column
    script = (f"set datafile separator ','\nset table '{tmp_path / 't.txt'}'\n"
              f"plot '{path}' using 0:{col} with points\nunset table\n")
    p = subprocess.run([gnuplot], input=script, capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    points = [line for line in open(tmp_path / "t.txt") if line.strip() and not line.startswith("#")]
    # The header line is skipped as a line without numbers (gnuplot's columnheader rule aside).
    assert len(points) == len(rows), p.stderr


@pytest.mark.parametrize("kind", list(RUNS))
def test_provenance_is_beside_it(outputs, kind):
    path, provenance = outputs[kind]
    with open(path) as f:
        assert "#" not in f.read()
    with open(path + ".provenance.json") as f:
        assert json.load(f) == provenance
    assert provenance["command"].startswith("stickslip " + kind)
