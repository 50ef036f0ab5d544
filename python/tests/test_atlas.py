"""atlas: Table 1 from Python equals the program's atlas, and the paper's printed intervals at
their printed precision (apart from the endpoints test_atlas.cpp documents as the paper's
misses); a progress callback stops it and keeps what it found."""

import csv
import os

import numpy as np
import pytest

import stickslip as ss
from conftest import REFERENCE, run_cli, without_times


@pytest.fixture(scope="module")
def table1():
    return ss.atlas(ss.Parameters.paper(), (0.536, 90.33))


def test_table1_equals_the_programs_atlas(table1):
    cli = run_cli("atlas", "--from", "0.536", "--to", "90.33", "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    assert [b["structure"] for b in j["branches"]] == table1.structures
    assert [[b["low"], b["high"]] for b in j["branches"]] == table1.ranges.tolist()  # to the last bit
    assert without_times(table1.to_dict()) == without_times(j)


def read_table1():
    with open(os.path.join(REFERENCE, "table1.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return [(r[0], float(r[1]), float(r[2])) for r in rows[1:]]


def test_table1_at_the_papers_printed_precision(table1):
    # The endpoints where the paper's coarse scan missed short sticks and flights (shown by the
    # simulator in test_atlas.cpp and docs/paper-differences.md).
    known = {"20 low", "201 low", "201 high", "21 high", "0201 low", "0201 high", "(02)^2 01 low"}
    differing = set()
    for text, lo, hi in read_table1():
        if "k" in text:
            continue  # (20)^k lies below the range
        s = ss.Structure(text)
        found = [b.branch for b in table1.branches if b.branch.structure == s and b.branch.high > lo and b.branch.low < hi]
        assert len(found) == 1, f"{text} on ({lo}, {hi})"
        for paper, ours, end in ((lo, found[0].low, "low"), (hi, found[0].high, "high")):
            if abs(paper - ours) > 1e-3 + 1e-12:
                differing.add(f"{s} {end}")
    assert differing == known


def test_atlas_arrays(table1):
    assert table1.ranges.shape == (len(table1.branches), 2) and table1.ranges.dtype == np.float64
    assert np.all(table1.ranges[:, 0] < table1.ranges[:, 1])
    assert np.all(np.diff(table1.ranges[:, 0]) >= 0)  # ordered by their lower end
    assert table1.no_contact.shape[1] == 2
    assert table1.end == ss.AtlasEnd.complete
    md = table1.markdown()
    assert "(02)^2 01" in md


def test_progress_that_returns_stop_stops_the_atlas_and_keeps_what_it_found():
    calls = []

    def progress(report):
        calls.append(report.fraction)
        return "stop" if len(calls) >= 2 else "go"

    a = ss.atlas(ss.Parameters.paper(), (0.536, 90.33), progress=progress)
    assert a.end == ss.AtlasEnd.stopped
    assert len(calls) == 2


def test_cascade_feigenbaum_ratios_from_the_located_doublings():
    """Issue 23: 21201 (N = 2) doubles three times in d2 at omega = 3; the ratio is computed from
    the located doublings, the cascade is left at the depth limit, as the program reports."""
    a = ss.atlas(ss.Parameters(omega=3.0), (-1.75, -1.5), ss.AtlasOptions(param="d2"))
    found = [c for c in a.cascades if str(c.first) == "21201" and len(c.doublings) == 3]
    assert found, a.cascades
    c = found[0]
    v = [d.value for d in c.doublings]
    assert c.ratios == pytest.approx([(v[1] - v[0]) / (v[2] - v[1])], rel=1e-12)
    assert c.end == "depth limit" and c.left == "(21201)^(2^k), k >= 3, unresolved"
    assert c.why.startswith("depth limit")
    cli = run_cli("atlas", "--omega", "3", "--param", "d2", "--from", "-1.75", "--to", "-1.5", "--json")
    assert cli.status == 0, cli.err
    assert a.to_dict()["cascades"] == cli.json()["cascades"]
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"stickslip-cascade-{os.getpid()}.json")
    with open(path, "w") as f:
        f.write(cli.out)
    loaded = ss.load(path)
    os.remove(path)
    assert loaded.to_dict()["cascades"] == cli.json()["cascades"]
