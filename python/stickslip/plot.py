"""Figures with matplotlib in the program's style: the same colour per structure
(stickslip.StructureColours, the program's palette) and the same line code (stickslip.line_style:
stable solid, unstable dashed, SB and GB event lines, |lambda| = 1 dotted) as its gnuplot figures.

    import matplotlib.pyplot as plt
    import stickslip as ss
    from stickslip import plot
    fig, ax = plt.subplots()
    plot.atlas(ax, ss.load("atlas.json"), "x")      # Fig. 13's displacements; "phase", "abs", "re"

Each function draws on the Axes given and returns the StructureColours it used; pass one
`colours` to several calls to keep a figure's colours as one figure's.
"""

import math

import numpy as np

from . import _stickslip as _ss

# What a branch figure draws against the parameter, as the program's panels.
QUANTITIES = ("phase", "x", "abs", "re")
_YLABEL = {"phase": "switching phase $\\Omega t$ mod $2\\pi$", "x": "switching displacement $x$",
           "abs": "$|\\lambda|$ of DP (thick: $\\lambda_1$, thin: $\\lambda_2$)", "re": "Re $\\lambda$"}


def _check(y):
    if y not in QUANTITIES:
        raise ValueError(f"plot: y {y!r} is not allowed; allowed: {', '.join(QUANTITIES)}")


def _columns(branch, y):
    """(column, line width) per curve of the branch for quantity y."""
    if y == "phase":
        return [(np.mod(c, 2 * math.pi), 1.5) for c in branch.phase.T]
    if y == "x":
        return [(c, 1.5) for c in branch.x.T]
    if y in ("abs", "re"):
        lam = branch.eigenvalues
        f = np.abs if y == "abs" else np.real
        return [(f(lam[:, e]), 2.0 if e == 0 else 1.0) for e in range(lam.shape[1])]
    _check(y)


def _runs(stable):
    """[start, stop) index ranges of equal stability, each run sharing its first point with the
    run before (so that the line is unbroken where stability changes)."""
    runs, start = [], 0
    for i in range(1, len(stable) + 1):
        if i == len(stable) or stable[i] != stable[start]:
            runs.append((max(start - 1, 0), i, bool(stable[start])))
            start = i
    return runs


def _measure_columns(branch, measure):
    """The one curve of an orbit measure (the program's --measure NAME), from Branch.measures."""
    key, _ = _ss.measure_choice(measure)
    return [(np.asarray(branch.measures[key]), 1.5)]


def branch(ax, branch, y="x", colours=None, label=True, measure=None):
    """One branch against its parameter: every switching point's y ("phase", "x") or both
    eigenvalues' modulus or real part ("abs", "re"), solid where stable, dashed where not, in the
    structure's colour; a legend entry per structure. With measure (a key of Branch.measures, or
    "amplitude"), that orbit measure instead of y, one curve (the program's --measure)."""
    if measure is None:
        _check(y)
    colours = colours if colours is not None else _ss.StructureColours()
    name = str(branch.structure)
    colour = colours.line(name)
    values, stable = branch.values, branch.stable
    titled = not label
    columns = _measure_columns(branch, measure) if measure is not None else _columns(branch, y)
    for column, width in columns:
        for a, b, s in _runs(stable):
            style = _ss.line_style("stable" if s else "unstable")
            style["linewidth"] = width
            xs, ys = values[a:b], column[a:b]
            if y == "phase" and measure is None:
                xs, ys = _unwrapped(xs, ys)
            ax.plot(xs, ys, color=colour, label=None if titled else name, **style)
            titled = True
    return colours


def _unwrapped(xs, ys):
    """A phase mod 2 pi broken (NaN) where it wraps, so that no line crosses the panel."""
    wraps = np.flatnonzero(np.abs(np.diff(ys)) > math.pi) + 1
    return np.insert(xs.astype(float), wraps, np.nan), np.insert(ys.astype(float), wraps, np.nan)


def _event_lines(ax, marks):
    for value, grazing in marks:
        ax.axvline(value, zorder=0.5, **_ss.line_style("grazing_event" if grazing else "sliding_event"))  # behind the branches


def _line_code_keys(ax, marks, unstable):
    """The legend's line code: only what is drawn."""
    for kind in ("stable", "unstable") if unstable else ("stable",):
        ax.plot([], [], color="black", label=kind, **_ss.line_style(kind))
    if marks:
        ax.plot([], [], label="SB (sliding)", **_ss.line_style("sliding_event"))
        ax.plot([], [], label="GB (grazing)", **_ss.line_style("grazing_event"))


def atlas(ax, atlas, y="x", colours=None, events=True, legend=True, measure=None):
    """Every branch of an atlas (Figs. 13: y "phase" or "x"; 14: "abs" or "re"), with the event
    lines (SB dashed, GB dash-dot) and |lambda| = 1 dotted in the eigenvalue panels. With measure
    (a key of Branch.measures, or "amplitude"), that orbit measure instead of y (atlas --measure)."""
    label = _ss.measure_choice(measure)[1] if measure is not None else None
    if measure is None:
        _check(y)
    else:
        y = "measure"
    colours = colours if colours is not None else _ss.StructureColours()
    titled = set()  # one legend entry per structure, as the program's legends
    for b in atlas.branches:
        name = str(b.branch.structure)
        branch(ax, b.branch, y, colours, label=name not in titled, measure=measure)
        titled.add(name)
    marks = _ss.event_marks(atlas) if events else []
    _event_lines(ax, marks)
    if y == "abs":
        ax.axhline(1.0, **_ss.line_style("unit_circle"))
    elif y == "re":
        for level in (1.0, -1.0):
            ax.axhline(level, **_ss.line_style("unit_circle"))
    if y == "phase":
        ax.set_ylim(0, 2 * math.pi)
    if atlas.low > 0 and atlas.high / atlas.low > 8:  # the program's rule (plot_axis): positive and wide
        ax.set_xscale("log")
    ax.set_xlabel(atlas.param)
    ax.set_ylabel(label if measure is not None else _YLABEL[y])
    if legend:
        _line_code_keys(ax, marks, any(not b.branch.stable.all() for b in atlas.branches))
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small", frameon=False)
    return colours


def _one_label_each(regions):
    """Each structure's label nearest the window's middle line (the atlas lines label it once each)."""
    w = regions.window
    mid = math.sqrt(w.y0 * w.y1) if w.log_y else (w.y0 + w.y1) / 2
    best = {}
    for l in regions.labels:
        if l.structure not in best or abs(l.y - mid) < abs(best[l.structure].y - mid):
            best[l.structure] = l
    return list(best.values())


def regions(ax, regions, colours=None, nx=200, ny=140, legend=True):
    """A region map (Fig. 15): the regions filled in the structures' light colours (from
    regions.grid(nx, ny); a map read by stickslip.load has no atlas lines to label cells, so its
    regions are named at their label points instead), the event curves (SB dashed, GB dash-dot)
    and the codimension-two points (hollow circles)."""
    colours = colours if colours is not None else _ss.StructureColours()
    w = regions.window
    grid = regions.grid(nx, ny)
    decided = (grid.index >= 0).any()
    if decided:
        from matplotlib.colors import ListedColormap
        names = list(grid.names)
        colours.prepare(names)
        cmap = ListedColormap(["#ffffff"] + [colours.fill(n) for n in names])
        ax.pcolormesh(grid.x, grid.y, grid.index + 1, cmap=cmap, vmin=0, vmax=len(names), shading="nearest")
        if legend:
            from matplotlib.patches import Patch
            handles = [Patch(facecolor=colours.fill(n), label=n.replace(", N = 1", "")) for n in names]
    else:
        handles = []
        for l in _one_label_each(regions):
            ax.text(l.x, l.y, l.structure, ha="center", va="center", fontsize="small",
                    bbox=dict(boxstyle="round", facecolor=colours.fill(l.structure), edgecolor="none"))
    for c in regions.curves:
        p = c.points
        grazing = str(c.kind) == "grazing"
        ax.plot(p[:, 0], p[:, 1], **_ss.line_style("grazing_curve" if grazing else "sliding_curve"))
    # The curves of local bifurcations, each kind its own dash (the program's LP, PD, NS).
    kinds = {"fold": ("fold_curve", "LP (fold)"), "saddle-node": ("fold_curve", "LP (fold)"),
             "period-doubling": ("period_doubling_curve", "PD (period doubling)"),
             "neimark-sacker": ("neimark_sacker_curve", "NS (Neimark-Sacker)")}
    drawn = []
    for c in getattr(regions, "bifurcations", []):
        code, name = kinds[str(c.kind)]
        p = c.points
        ax.plot(p[:, 0], p[:, 1], **_ss.line_style(code))
        m = p[len(p) // 2]
        ax.annotate(name.split()[0], (m[0], m[1]), xytext=(3, 3), textcoords="offset points", fontsize="small",
                    color=_ss.line_style(code).get("color", "black"))
        if (code, name) not in drawn:
            drawn.append((code, name))
    codim2 = regions.codim2
    if len(codim2):  # hollow black circles, as the program's
        ax.plot(codim2[:, 0], codim2[:, 1], "o", mfc="none", color="black", ms=5, label="codimension-two points")
    # The program's rule (plot_regions.cpp): a log axis where positive and wider than a decade.
    if w.log_x and w.x1 / w.x0 > 10:
        ax.set_xscale("log")
    if w.log_y and w.y1 / w.y0 > 10:
        ax.set_yscale("log")
    ax.set_xlim(w.x0, w.x1)
    ax.set_ylim(w.y0, w.y1)
    ax.set_xlabel(w.x)
    ax.set_ylabel(w.y)
    if legend:
        handles += [ax.plot([], [], label="SB (sliding)", **_ss.line_style("sliding_curve"))[0],
                    ax.plot([], [], label="GB (grazing)", **_ss.line_style("grazing_curve"))[0]]
        handles += [ax.plot([], [], label=name, **_ss.line_style(code))[0] for code, name in sorted(drawn, key=lambda d: "LPN".index(d[1][0]))]
        if len(codim2):
            handles.append(ax.plot([], [], "o", mfc="none", color="black", ms=5, label="codimension-two points")[0])
        ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small", frameon=False)
    return colours
