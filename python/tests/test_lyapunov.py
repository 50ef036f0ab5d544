"""lyapunov: the spectrum from Python equals the program's, matches a stable orbit's multipliers,
and says where a stick collapsed the second exponent."""

import math

import pytest

import stickslip as ss
from conftest import run_cli


def test_exponents_match_the_multipliers_and_the_program():
    p = ss.Parameters(omega=2)
    r = ss.lyapunov(p, periods=50, transient=100)
    orbit = ss.solve("0201", p)  # N = 1: the period is 2π/Ω
    mu = max(abs(complex(e)) for e in orbit.stability.eigenvalues)
    assert abs(r.exponents[0].per_time - math.log(mu) / (2 * math.pi / 2)) < 1e-6
    assert r.collapsed and r.exponents[1].per_time == -math.inf
    assert "collapsed by a stick" in repr(r) and "λ1 = " in repr(r)
    cli = run_cli("lyapunov", "--omega", "2", "--periods", "50", "--transient", "100", "--json")
    assert cli.status == 0, cli.err
    assert cli.json()["exponents"][0] == r.exponents[0].per_time  # the same doubles


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="periods = 0"):
        ss.lyapunov(ss.Parameters(), periods=0)
    with pytest.raises(ValueError, match="transient = -1"):
        ss.lyapunov(ss.Parameters(), transient=-1)
    with pytest.raises(ValueError, match="A0 = 0"):
        ss.lyapunov(ss.Parameters(A0=0))
