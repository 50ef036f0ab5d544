"""Structure: parsing, printing, equality up to rotation, and ParseError."""

import numpy as np
import pytest

import stickslip as ss
from conftest import run_cli


def test_maps_are_in_application_order():
    s = ss.Structure("(02)^2 01")
    assert s.maps.dtype == np.int32 and s.maps.shape == (6,)
    assert list(s.maps) == [1, 0, 2, 0, 2, 0]  # the rightmost map first (docs/models.md, the library's conventions)
    assert s.periods == 1 and len(s) == 6
    assert s.str() == "(02)^2 01" and str(s) == "(02)^2 01" and s.word() == "020201"


def test_equality_is_up_to_rotation_with_the_same_periods():
    assert ss.Structure("201") == ss.Structure("120") == ss.Structure("012")
    assert ss.Structure("201") != ss.Structure("210")
    assert ss.Structure("201") != ss.Structure("201", periods=2)
    assert not ss.Structure("201").same_rotation(ss.Structure("120"))
    assert len({ss.Structure("201"), ss.Structure("012"), ss.Structure("21")}) == 2
    assert ss.Structure.from_maps([1, 0, 2]) == ss.Structure("201")
    assert ss.Structure("22010").is_grazing() and not ss.Structure("201").is_grazing()


def test_bad_text_raises_parse_error_with_the_programs_message():
    with pytest.raises(ss.ParseError) as e:
        ss.Structure("2x1")
    assert isinstance(e.value, ValueError)
    assert e.value.column == 2 and e.value.text == "2x1"
    cli = run_cli("solve", "--structure", "2x1")
    assert cli.status == 2
    assert cli.err.strip() == "stickslip: " + str(e.value)  # the same one line


def test_impossible_maps_are_a_value_error():
    with pytest.raises(ValueError, match="map 3 is not 0, 1 or 2"):
        ss.Structure.from_maps([1, 3])
    with pytest.raises(ValueError, match="empty"):
        ss.Structure.from_maps([])
