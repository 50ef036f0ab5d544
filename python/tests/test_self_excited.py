"""Unforced scenes from Python: steady sliding, its Hopf point, NM orbits and the self-excited
diagram, each against an independent route (a closed form, the simulator, or the program)."""

import math
import os

import pytest

import stickslip as ss
from conftest import EXAMPLES, run_cli

BELT = os.path.join(EXAMPLES, "self-excited", "exponential-belt.toml")


def belt():
    return ss.load_scene(BELT).params


def test_steady_sliding_is_the_spring_balance_of_the_kinetic_friction():
    p = belt()
    s = ss.steady_sliding(p)
    # c x = -b2(-V): the friction of the exponential law at slip speed V pulls the spring along.
    f = -1.0 - 0.5 * math.exp(-p.V / p.vs)  # b2 + (s2 - b2) e^(-V/vs), with b2 = -1, s2 = -1.5
    assert s.x == pytest.approx(-f / p.c2, rel=1e-12)
    assert len(s.eigenvalues) == 2
    assert s.stable == all(e.real < 0 for e in s.eigenvalues)


def test_the_hopf_point_has_its_closed_form_and_the_program_agrees():
    a = ss.sliding(belt(), ss.SlidingOptions(param="V", low=0.2, high=3.0))
    hopf = [e for e in a.events if e.kind == ss.SlidingEventKind.hopf]
    assert len(hopf) == 1
    assert hopf[0].value == pytest.approx(math.log(5.0), abs=1e-10)  # V_H = vs ln((s - b)/(2 d vs)) = ln 5
    assert hopf[0].subcritical  # l1 = d / (8 vs^2) > 0
    assert hopf[0].beyond == "NM"
    doc = run_cli("sliding", "--scene", BELT, "--param", "V", "--from", "0.2", "--to", "3", "--json").json()
    assert doc["events"][0]["value"] == pytest.approx(hopf[0].value, abs=1e-12)


def test_an_undamped_forced_nm_orbit_is_the_closed_form_response():
    p = ss.Parameters(A0=27.3813, omega=1.05)  # the paper's scene otherwise: d2 = 0, c2 = 30
    nm = ss.solve_no_contact(p, ss.NoContactOptions(domain=2))
    assert nm.ok, nm.reason
    assert nm.neutral  # an undamped domain: never called stable
    assert nm.amplitude == pytest.approx(27.3813 * 1.05 / (30 - 1.05**2), rel=1e-9)
    # At the resonance sqrt(30)/5 the forced response exceeds V = 1: that orbit touches y = V.
    q = ss.Parameters(A0=27.3813, omega=math.sqrt(1.2) * (1 + 1e-6))
    assert ss.solve_no_contact(q, ss.NoContactOptions(domain=2)).status == ss.NoContactStatus.touches


def test_the_self_excited_atlas_links_hopf_nm_grazing_and_stick_slip():
    a = ss.self_excited_atlas(belt(), ss.SelfExcitedOptions(param="V", low=0.2, high=3.0))
    assert len(a.cycles) == 1
    ends = {e.kind: e for e in a.cycles[0].ends}
    assert ends[ss.NoContactEndKind.hopf].value == pytest.approx(math.log(5.0), abs=1e-10)
    grazing = ends[ss.NoContactEndKind.grazing]
    assert grazing.beyond == "20"
    assert [b.structure.str() for b in a.stick_slip] == ["20"]
    assert a.stick_slip[0].high == pytest.approx(grazing.value, abs=1e-8)
    # The simulator, which never uses the equations, settles on 20 just below the grazing.
    p = belt()
    p.V = grazing.value - 1e-2
    r = ss.simulate(p, options=ss.SimulateOptions(periods=400))
    assert r.steady.structure.str() == "20"
    assert not a.stopped


def test_bad_options_say_why():
    with pytest.raises(ValueError, match="forced|A0"):
        ss.self_excited_atlas(ss.Parameters(), ss.SelfExcitedOptions(param="V", low=0.2, high=3.0))
    with pytest.raises(TypeError, match="allowed"):
        ss.SlidingOptions(lo=1)
