"""Parameters and scenes: keywords, derived parameters, the scene files the program reads."""

import numpy as np
import pytest

import stickslip as ss
from conftest import example, run_cli


def test_keywords_set_parameters_and_b_sets_both_domains():
    p = ss.Parameters(omega=2.0, b=20)
    assert p.omega == 2.0 and p.b1 == 20.0 and p.b2 == -20.0
    assert p.V == 1.0 and p.A0 == 90.0 and p.c1 == 30.0  # the rest is the paper's scene
    q = p.replace(A0=100)
    assert q.A0 == 100.0 and p.A0 == 90.0 and q.omega == 2.0
    assert ss.Parameters() == ss.Parameters.paper().replace(omega=4)
    p.set("A0", 80.0)
    assert p.get(ss.Param.A0) == 80.0


def test_parameters_as_the_program_writes_them():
    cli = run_cli("solve", "--structure", "21", "--omega", "10", "--b", "20", "--json")
    assert cli.status in (0, 1), cli.err
    assert ss.Parameters(omega=10, b=20).to_dict() == cli.json()["parameters"]


def test_scene_file_as_the_program_reads_it():
    s = ss.Scene.load(example("table2", "fig17a.toml"))
    assert s.params.omega == 70.0 and s.structure == "201" and s.periods == 1
    assert s.guess == [0.7151659580, 0.5549996200]
    assert s.initial is None
    assert s.name.startswith("Luo & Gegg")


def test_scene_initial_state(tmp_path):
    path = tmp_path / "start.toml"
    path.write_text("[parameters]\nomega = 1.35\n\n[initial]\nx0 = 0.5\nphase0 = 1.0\n")
    s = ss.Scene.load(str(path))
    assert (s.initial.x, s.initial.y, s.initial.phase) == (0.5, s.params.V, 1.0)
    sim = ss.simulate(s.params, s.initial, ss.SimulateOptions(periods=10))
    assert sim.points["phase"][0] >= 1.0


def test_options_say_why_they_are_invalid_and_runs_refuse_them():
    why = ss.SolveOptions(tolerance=-1).is_valid()
    assert why == "solve: the tolerance -1 must be in [1e-14, 1)"
    assert ss.SolveOptions().is_valid() == ""
    with pytest.raises(ValueError) as e:
        ss.solve("21", ss.Parameters(omega=10), ss.SolveOptions(tolerance=-1))
    assert str(e.value) == why
