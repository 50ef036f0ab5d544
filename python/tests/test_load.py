"""stickslip.load reads back what the program wrote (continue, atlas and regions --json) into the
result classes, equal to what the module computes itself; a restart from a label continues as
`continue --restart` does; a scene's run tables are read as the program reads them."""

import os

import numpy as np
import pytest

import stickslip as ss
from conftest import EXAMPLES, run_cli

DUFFING = os.path.join(EXAMPLES, "models/duffing.toml")


def saved(tmp_path, name, *args):
    r = run_cli(*args, "--json")
    assert r.status == 0, r.err
    path = tmp_path / name
    path.write_text(r.out)
    return str(path)


def test_a_branch_file_is_the_branch(tmp_path):
    path = saved(tmp_path, "b.json", "continue", "--structure", "201", "--from", "52.6")
    b, own = ss.load(path), ss.continue_branch("201", ss.Parameters.paper(), 52.6)
    assert isinstance(b, ss.Branch) and b.ok and b.structure == own.structure and b.param == "omega"
    assert np.array_equal(b.values, own.values) and np.array_equal(b.x, own.x)
    assert np.array_equal(b.eigenvalues, own.eigenvalues) and np.array_equal(b.stable, own.stable)
    assert np.allclose(np.mod(b.phase, 2 * np.pi), np.mod(own.phase, 2 * np.pi), rtol=0, atol=1e-12)
    assert [(e.direction, e.event.kind, e.event.value, str(e.event.next)) for e in b.ends] == \
           [(e.direction, e.event.kind, e.event.value, str(e.event.next)) for e in own.ends]
    assert b.to_dict()["points"] == own.to_dict()["points"]


def test_labels_folds_and_unstable_stretches_come_back(tmp_path):
    path = saved(tmp_path, "duffing.json", "continue", "--scene", DUFFING, "--structure", "21", "--from", "8")
    b = ss.load(path)
    doc = run_cli("continue", "--scene", DUFFING, "--structure", "21", "--from", "8", "--json").json()
    assert b.bifurcation.sum() == 2 and [e.kind for e in b.events] == [ss.EventKind.fold] * 2
    assert b.unstable.tolist() == doc["unstable"]
    assert (~b.stable).any()
    # The labelled points carry their unknowns as solved (what a restart starts from).
    for l in doc["labels"]:
        assert b.points[l["point"]].unknowns.tolist() == l["unknowns"]


def test_an_atlas_file_is_the_atlas(tmp_path):
    path = saved(tmp_path, "a.json", "atlas", "--from", "3", "--to", "5")
    a, own = ss.load(path), ss.atlas(ss.Parameters.paper(), (3, 5))
    assert isinstance(a, ss.Atlas) and (a.param, a.low, a.high) == ("omega", 3.0, 5.0)
    assert a.structures == own.structures and np.array_equal(a.ranges, own.ranges)
    assert [b.origin for b in a.branches] == [b.origin for b in own.branches]
    for x, y in zip(a.branches, own.branches):
        assert np.array_equal(x.branch.values, y.branch.values) and np.array_equal(x.branch.x, y.branch.x)
    assert [(e.kind, e.value) for e in a.events] == [(e.kind, e.value) for e in own.events]


def test_a_region_map_file_has_its_curves_and_labels(tmp_path):
    args = ("regions", "--y", "A0", "--xrange", "3,5", "--yrange", "80,90", "--lines", "1", "--columns", "0")
    m = ss.load(saved(tmp_path, "r.json", *args))
    own = ss.regions(ss.Parameters.paper(), (3, 5), (80, 90), options=ss.RegionsOptions(lines=1, columns=0))
    assert isinstance(m, ss.RegionMap) and (m.window.x, m.window.y) == ("omega", "A0")
    assert [(c.kind, str(c.structure), c.beyond_text) for c in m.curves] == [(c.kind, str(c.structure), c.beyond_text) for c in own.curves]
    assert all(np.array_equal(c.points, d.points) for c, d in zip(m.curves, own.curves))
    assert [(l.structure, l.x, l.y) for l in m.labels] == [(l.structure, l.x, l.y) for l in own.labels]
    assert m.params == ss.Parameters.paper()


def test_load_refuses_what_it_cannot_read(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        ss.load(str(tmp_path / "none.json"))
    bad = tmp_path / "b.csv"
    bad.write_text("omega,stable\n1,1\n")
    with pytest.raises(ValueError, match="not a JSON document"):
        ss.load(str(bad))
    other = tmp_path / "o.json"
    other.write_text('{"structure": "21"}')
    with pytest.raises(ValueError, match="neither a branch"):
        ss.load(str(other))


def test_restart_from_a_label_is_the_programs(tmp_path):
    path = saved(tmp_path, "b.json", "continue", "--structure", "201", "--from", "52.6")
    b = ss.continue_branch(restart=path + ":EP2")
    program = run_cli("continue", "--restart", path + ":EP2", "--json").json()
    assert b.to_dict()["range"] == program["range"]
    assert [e["event"] for e in b.to_dict()["ends"]] == [e["event"] for e in program["ends"]]
    with pytest.raises(ValueError, match="no label 'XX1'"):
        ss.continue_branch(restart=path + ":XX1")
    with pytest.raises(ValueError, match="leave them out"):
        ss.continue_branch("201", restart=path + ":EP2")


def test_run_tables_are_read_as_the_program_reads_them(tmp_path):
    scene = ss.Scene.load(os.path.join(EXAMPLES, "run/p201.toml"))
    c = scene.continue_run()
    assert str(c.structure) == "201" and c.start == 52.6 and c.options.direction == ss.Direction.both
    a = scene.atlas_run()
    assert a.range == (50.0, 85.0) and a.options.max_word == 24
    r = scene.regions_run()
    assert (r.x, r.y, r.xrange, r.yrange, r.options.lines, r.options.columns) == ("omega", "A0", (40.0, 90.0), (60.0, 120.0), 4, 4)
    # The continue run, computed, is the program's `continue --scene`.
    b = ss.continue_branch(c.structure, c.params, c.start, c.options, c.seed)
    program = run_cli("continue", "--scene", os.path.join(EXAMPLES, "run/p201.toml"), "--json").json()
    assert b.to_dict()["range"] == program["range"]
    with pytest.raises(ValueError):
        ss.Scene.paper().atlas_run()  # no [atlas] from and to


def test_a_switch_from_a_label_is_the_programs(tmp_path):
    scene = os.path.join(EXAMPLES, "models/static-friction.toml")
    path = saved(tmp_path, "pd.json", "continue", "--scene", scene, "--structure", "(02)^2 01", "--from", "0.85", "--to", "0.95")
    b = ss.continue_branch(restart=path + ":PD1", switch=True)
    program = run_cli("continue", "--restart", path + ":PD1", "--switch", "--json").json()
    assert b.ok and b.to_dict()["periods"] == 2
    assert b.to_dict()["range"] == program["range"]
    assert b.to_dict()["points"][0]["measures"] == program["points"][0]["measures"]
    # The branch arrays carry the measures the JSON writes.
    for name, values in b.measures.items():
        assert values.shape == (len(b),)
        assert list(values) == [p["measures"][name] for p in program["points"]]
    one_way = saved(tmp_path, "up.json", "continue", "--scene", scene, "--structure", "201", "--from", "3.5", "--direction", "up")
    with pytest.raises(ValueError, match="has no switch"):
        ss.continue_branch(restart=one_way + ":EP1", switch=True)
    with pytest.raises(ValueError, match="needs restart"):
        ss.continue_branch("201", ss.Parameters.paper(), 52.6, switch=True)
