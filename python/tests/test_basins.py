"""basins: the label grid as a numpy array equals the program's, with the attractors confirmed by solve."""

import numpy as np
import pytest

import stickslip as ss
from conftest import run_cli


def coexistence():
    return ss.Parameters(A0=60, omega=1.3, s=40)  # (02)^2 01 and (20)^2 both stable


def test_label_grid_equals_the_program_and_attractors_are_confirmed():
    cli = run_cli("basins", "--s", "40", "--A0", "60", "--omega", "1.3", "--x", "x0", "--y", "y0",
                  "--xrange", "-8,8", "--yrange", "-8,8", "--grid", "6x5", "--json")
    assert cli.status == 0, cli.err
    j = cli.json()
    m = ss.basins(coexistence(), x="x0", y="y0", xrange=(-8, 8), yrange=(-8, 8), grid=(6, 5))
    assert isinstance(m.labels, np.ndarray) and m.labels.shape == (5, 6) and m.labels.dtype == np.int32
    assert (m.labels == np.array(j["labels"])).all()
    assert m.x.shape == (6,) and m.y.shape == (5,)
    assert [a.name for a in m.attractors] == [a["name"] for a in j["attractors"]]
    assert len(m.attractors) == 2
    assert all(a.confirmed and a.orbit.stability.stable for a in m.attractors)
    assert sum(a.count for a in m.attractors) + m.unsettled == 30
    assert "BasinMap(6x5 over x0, y0" in repr(m) and "Attractor(" in repr(m.attractors[0])


def test_bad_input_raises_value_error():
    p = ss.Parameters()
    with pytest.raises(ValueError, match="0 cells"):
        ss.basins(p, xrange=(0, 1), yrange=(0, 1), grid=(0, 4))
    with pytest.raises(ValueError, match="x0, y0, phase0"):
        ss.basins(p, x="v0", xrange=(0, 1), yrange=(0, 1), grid=(2, 2))
    with pytest.raises(ValueError, match="two different coordinates"):
        ss.basins(p, x="y0", y="y0", xrange=(0, 1), yrange=(0, 1), grid=(2, 2))
    with pytest.raises(ValueError, match="first end below the second"):
        ss.basins(p, xrange=(1, 0), yrange=(0, 1), grid=(2, 2))
