"""Bad input raises ValueError with the library's one-line message, the message the program
prints for the same input (after its "stickslip: " prefix)."""

import os

import pytest

import stickslip as ss
from conftest import same_as_program


def test_invalid_parameter():
    with pytest.raises(ValueError) as e:
        ss.solve("201", ss.Parameters(omega=-1))
    assert "\n" not in str(e.value) and "omega = -1" in str(e.value)
    same_as_program(e.value, "solve", "--structure", "201", "--omega", "-1")


def test_invalid_parameter_in_simulate_atlas_and_continue():
    bad = ss.Parameters(c1=-30)
    for run in (lambda: ss.simulate(bad), lambda: ss.atlas(bad, (1, 2)), lambda: ss.continue_branch("201", bad, 60.0)):
        with pytest.raises(ValueError, match="c1 = -30"):
            run()


def test_tolerance_below_the_floor():
    with pytest.raises(ValueError) as e:
        ss.solve("21", ss.Parameters(), ss.SolveOptions(tolerance=1e-16))
    assert "1e-16" in str(e.value) and "1e-14" in str(e.value)
    with pytest.raises(ValueError) as e:
        ss.continue_branch("201", ss.Parameters(), 52.6, ss.ContinuationOptions(tolerance=1e-15))
    assert "1e-15" in str(e.value) and "1e-13" in str(e.value)


def test_bad_scene_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[parameters]\nomega = \"fast\"\n")
    with pytest.raises(ValueError) as e:
        ss.Scene.load(str(path))
    assert str(path) in str(e.value) and "omega" in str(e.value) and "\n" not in str(e.value)
    same_as_program(e.value, "solve", "--scene", str(path), "--structure", "201")
    with pytest.raises(ValueError, match="no-such-file"):
        ss.Scene.load(os.path.join(str(tmp_path), "no-such-file.toml"))


def test_bad_keyword_values():
    with pytest.raises(ValueError, match="'speed' is not a parameter; allowed: V, A0, omega"):
        ss.Parameters(speed=2)
    with pytest.raises(ValueError, match="omega = 'fast' is not a number"):
        ss.Parameters(omega="fast")
    with pytest.raises(ValueError, match="friction 'sticky' is not a slip law; allowed: coulomb, exponential, rational"):
        ss.Parameters(friction="sticky")
    with pytest.raises(ValueError, match="param 'Omega2' is not a parameter"):
        ss.ContinuationOptions(param="Omega2")
    with pytest.raises(ValueError, match="direction 'sideways' is not allowed; allowed: up, down, both"):
        ss.ContinuationOptions(direction="sideways")
    with pytest.raises(TypeError, match="ContinuationOptions: no option 'tol'; allowed: param, direction, tolerance"):
        ss.ContinuationOptions(tol=1e-8)


def test_bad_range_of_an_atlas():
    with pytest.raises(ValueError) as e:
        ss.atlas(ss.Parameters(), (3.0, 1.0))
    same_as_program(e.value, "atlas", "--from", "3", "--to", "1")


def test_no_orbit_is_not_an_exception():
    orbit = ss.solve("21", ss.Parameters(omega=1.35), ss.SolveOptions(use_search=False))
    assert not orbit.ok and orbit.reason


def test_bad_structure_text_given_to_a_run():
    for run in (lambda: ss.solve("2x1", ss.Parameters()), lambda: ss.continue_branch("2x1", ss.Parameters(), 60.0),
                lambda: ss.atlas(ss.Parameters(), (1, 2), start="2x1")):
        with pytest.raises(ss.ParseError, match="unexpected 'x' at column 2"):
            run()
    with pytest.raises(TypeError, match="a structure must be a stickslip.Structure or its text"):
        ss.solve(201, ss.Parameters())


def test_a_scene_of_several_masses_is_refused(tmp_path):
    path = tmp_path / "two.toml"
    path.write_text("[system]\nmass = [1, 1]\nstiffness = [1, 1]\n\n[[contact]]\ndof = 1\nb = 1\n")
    with pytest.raises(ValueError, match="has several masses"):
        ss.Scene.load(str(path))
    with pytest.raises(ValueError, match="does not take several masses yet"):
        ss.load_scene(str(path))
