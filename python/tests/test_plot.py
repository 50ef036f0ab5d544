"""stickslip.plot draws with matplotlib in the program's style: each structure in the colour its
gnuplot figures give it (read from the script the program keeps), stable solid and unstable
dashed, the event lines and region curves in their line code."""

import os
import re

import numpy as np
import pytest

import stickslip as ss
from conftest import EXAMPLES, run_cli

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from stickslip import plot  # noqa: E402


def gnuplot_colours(script):
    """Each structure's colour in a kept gnuplot script: lc rgb '#rrggbb' t '<structure>'."""
    return dict((t, c) for c, t in re.findall(r"lc rgb '(#[0-9a-f]{6})' t \"([^\"]+)\"", script))


def test_the_colours_are_the_programs(tmp_path):
    keep = tmp_path / "keep"
    r = run_cli("atlas", "--from", "3", "--to", "5", "--plot", str(tmp_path), "--keep-plot-data", str(keep), "--json")
    assert r.status == 0, r.err
    scripts = [os.path.join(d, f) for d, _, fs in os.walk(keep) for f in fs if f.endswith(".gp") and "fig13" in d]
    assert scripts
    program = gnuplot_colours(open(scripts[0]).read())
    assert set(program) == {"201", "21"}
    fig, ax = plt.subplots()
    colours = plot.atlas(ax, ss.atlas(ss.Parameters.paper(), (3, 5)), "x")
    drawn = {l.get_label(): matplotlib.colors.to_hex(l.get_color()) for l in ax.get_lines() if l.get_label() in program}
    assert drawn == program
    assert {s: colours.line(s) for s in program} == program
    plt.close(fig)


def test_stable_solid_unstable_dashed():
    scene = ss.Scene.load(os.path.join(EXAMPLES, "models/duffing.toml"))
    branch = ss.continue_branch("21", scene.params, 8.0)
    assert (~branch.stable).any() and branch.stable.any()
    fig, ax = plt.subplots()
    plot.branch(ax, branch, "x")
    styles = {"-": [], "--": []}
    for line in ax.get_lines():
        styles[line.get_linestyle()].append(line.get_xdata())
    # Every drawn point lies where the branch has that stability (a run shares its first point
    # with the run before it, where stability changes).
    for ls, want in (("-", True), ("--", False)):
        assert styles[ls]
        for xs in styles[ls]:
            inner = [np.flatnonzero(branch.values == v)[0] for v in xs[1:] if not np.isnan(v)]
            assert all(branch.stable[i] == want for i in inner)
    plt.close(fig)


def test_line_code_is_the_programs():
    assert ss.line_style("stable")["linestyle"] == "-" and ss.line_style("unstable")["linestyle"] == "--"
    assert ss.line_style("grazing_curve")["linestyle"] == "-." and ss.line_style("unit_circle")["linestyle"] == ":"
    with pytest.raises(ValueError, match="allowed: stable"):
        ss.line_style("dotted")
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="allowed: phase, x, abs, re"):
        plot.atlas(ax, ss.atlas(ss.Parameters.paper(), (4, 5)), "y")
    plt.close(fig)


def test_region_map_curves_and_fill():
    m = ss.regions(ss.Parameters.paper(), (3, 5), (80, 90), options=ss.RegionsOptions(lines=1, columns=0))
    fig, ax = plt.subplots()
    colours = plot.regions(ax, m, nx=20, ny=10)
    curves = [l for l in ax.get_lines() if len(l.get_xdata()) > 0]
    assert len(curves) == len(m.curves)
    assert all(l.get_linestyle() == ss.line_style("sliding_curve")["linestyle"] for l in curves)  # stick-vanishing: SB
    assert colours.fill("201, N = 1") != colours.fill("21, N = 1")
    plt.close(fig)


def test_phases_break_where_they_wrap():
    fig, ax = plt.subplots()
    plot.atlas(ax, ss.atlas(ss.Parameters.paper(), (0.536, 90.33)), "phase")
    jumps = [np.nanmax(np.abs(np.diff(l.get_ydata()))) for l in ax.get_lines() if len(l.get_ydata()) > 1]
    assert jumps and max(jumps) < np.pi
    plt.close(fig)


def test_one_legend_entry_per_structure():
    fig, ax = plt.subplots()
    a = ss.atlas(ss.Parameters.paper(), (0.536, 90.33))
    plot.atlas(ax, a, "x")
    labels = [l.get_label() for l in ax.get_lines() if not l.get_label().startswith("_")]
    structures = [l for l in labels if l in set(a.structures)]
    assert sorted(structures) == sorted(set(a.structures))
    plt.close(fig)


def test_a_region_map_draws_its_period_doubling_curve_with_the_line_code():
    # Issue 23: the PD curve of 0201 on the Stribeck scene (s = 60, d1 = 0.1), in the program's
    # PD dash and colour, labelled PD on the curve and in the legend; no LP or NS entry.
    p = ss.Parameters.paper()
    p.set("s", 60.0)
    p.set("d1", 0.1)
    m = ss.regions(p, (1.51, 1.55), (88.0, 91.0), y="A0", options=ss.RegionsOptions(lines=0, columns=1))
    fig, ax = plt.subplots()
    plot.regions(ax, m)
    style = ss.line_style("period_doubling_curve")
    pd = [l for l in ax.lines if len(l.get_xdata()) == len(m.bifurcations[0]) and l.get_color() == style["color"]]
    assert len(pd) == 1 and np.allclose(pd[0].get_xdata(), m.bifurcations[0].points[:, 0])
    assert [t.get_text() for t in ax.texts if t.get_text() in ("LP", "PD", "NS")] == ["PD"]
    keys = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "PD (period doubling)" in keys and "LP (fold)" not in keys and "NS (Neimark-Sacker)" not in keys
    plt.close(fig)


def test_measure_draws_the_branch_measures():
    """Issue 23: measure= draws an orbit measure (the program's --measure) from Branch.measures;
    "amplitude" is the peak-to-peak amplitude; a name that is no measure is a ValueError."""
    branch = ss.continue_branch("201", ss.Parameters(omega=3.0), 3.0)
    fig, ax = plt.subplots()
    plot.branch(ax, branch, measure="amplitude")
    ys = np.concatenate([l.get_ydata() for l in ax.get_lines() if len(l.get_ydata())])
    assert set(ys.tolist()) <= set(np.asarray(branch.measures["amplitude"]).tolist())
    assert len(set(ys.tolist())) == len(branch.values)
    plt.close(fig)
    fig, ax = plt.subplots()
    plot.atlas(ax, ss.atlas(ss.Parameters.paper(), (3, 5)), measure="dissipated")
    assert "dissipated" in ax.get_ylabel()
    plt.close(fig)
    with pytest.raises(ValueError, match="width.*stick_fraction"):
        plot.branch(ax, branch, measure="width")
