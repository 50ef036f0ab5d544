#!/usr/bin/python3
"""A two-parameter region map from Python: the regions of the (omega, A0) plane in which each
structure is the stable periodic motion (the paper's Fig. 15(b) window by default), filled from
the map's label grid, with the event curves continued between them (sliding bifurcations solid
blue, grazing dashed red) and the codimension-two points.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/region_map.py [--out FILE.png]
        [--y A0] [--xrange 0.5,3] [--yrange 40,150] [--lines 12] [--columns 12] [--check 0]
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import stickslip as ss  # noqa: E402


def pair(text):
    a, b = (float(v) for v in text.split(","))
    return a, b


def log_ticks(lo, hi):
    decades = range(int(np.floor(np.log10(lo))), int(np.ceil(np.log10(hi))) + 1)
    ticks = [m * 10.0**k for k in decades for m in (1, 1.5, 2, 3, 4, 5, 7)]
    return [t for t in ticks if lo * (1 - 1e-12) <= t <= hi * (1 + 1e-12)]


def fill_colours(names):
    """A light colour per label (NM grey), in the order of the grid's names."""
    cycle = plt.get_cmap("Pastel1").colors + plt.get_cmap("Pastel2").colors
    out, k = [], 0
    for n in names:
        if n == "NM":
            out.append((0.89, 0.89, 0.89))
        else:
            out.append(cycle[k % len(cycle)])
            k += 1
    return out


def draw(m, path, title):
    g = m.grid(200, 140)
    colours = fill_colours(g.names)
    fig, ax = plt.subplots(figsize=(8, 5.6))
    if g.names:
        index = np.ma.masked_less(g.index, 0)  # undecided cells stay white
        ax.pcolormesh(g.x, g.y, index, cmap=ListedColormap(colours), vmin=-0.5, vmax=len(g.names) - 0.5, shading="nearest")
    for c in m.curves:
        grazing = c.kind == ss.EventKind.grazing
        ax.plot(c.points[:, 0], c.points[:, 1], "--" if grazing else "-", color="#c0392b" if grazing else "#1f4e9c", lw=1.2)
    if len(m.codim2):
        ax.plot(m.codim2[:, 0], m.codim2[:, 1], "k.", ms=4)
    w = m.window
    if w.log_x:
        ax.set_xscale("log")
    if w.log_y:
        ax.set_yscale("log")
    ax.set_xlim(w.x0, w.x1)
    ax.set_ylim(w.y0, w.y1)
    ax.set_xlabel({"omega": r"excitation frequency $\Omega$", "A0": r"excitation amplitude $A_0$"}.get(w.x, w.x))
    ax.set_ylabel({"omega": r"excitation frequency $\Omega$", "A0": r"excitation amplitude $A_0$"}.get(w.y, w.y))
    for axis, log, lo, hi in ((ax.xaxis, w.log_x, w.x0, w.x1), (ax.yaxis, w.log_y, w.y0, w.y1)):
        if log:  # tics at 1, 1.5, 2, 3, 4, 5, 7 times the powers of ten (a log axis's own show one or two here)
            axis.set_ticks(log_ticks(lo, hi))
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    handles = [Patch(facecolor=c, edgecolor="0.5", lw=0.3, label=n.replace(", N = 1", "")) for n, c in zip(g.names, colours)]
    handles += [plt.Line2D([], [], color="#1f4e9c", lw=1.2, label="sliding bifurcation"),
                plt.Line2D([], [], color="#c0392b", ls="--", lw=1.2, label="grazing bifurcation"),
                plt.Line2D([], [], color="k", marker=".", ls="", label="codimension-two point")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="regions.png")
    ap.add_argument("--x", default="omega")
    ap.add_argument("--y", default="A0")
    ap.add_argument("--xrange", type=pair, default=(0.5, 3.0))
    ap.add_argument("--yrange", type=pair, default=(40.0, 150.0))
    ap.add_argument("--lines", type=int, default=12)
    ap.add_argument("--columns", type=int, default=12)
    ap.add_argument("--check", type=int, default=0, help="random points to simulate and compare with the map")
    args = ap.parse_args()
    options = ss.RegionsOptions(lines=args.lines, columns=args.columns, check_points=args.check)
    m = ss.regions(ss.Parameters.paper(), args.xrange, args.yrange, x=args.x, y=args.y, options=options)
    w = m.window
    print(f"regions in ({w.x}, {w.y}) over [{w.x0:g}, {w.x1:g}] x [{w.y0:g}, {w.y1:g}]: {len(m.curves)} event curves, "
          f"{len(m.codim2)} codimension-two points, {len(m.lines)} atlas lines, {m.end.name}")
    kinds = {}
    for c in m.curves:
        kinds[str(c.kind)] = kinds.get(str(c.kind), 0) + 1
    print("  curves by event:", ", ".join(f"{k} {n}" for k, n in sorted(kinds.items())))
    g = m.grid(200, 140)
    shares = [(np.count_nonzero(g.index == i) / g.index.size, n.replace(", N = 1", "")) for i, n in enumerate(g.names)]
    print("  share of the 200 x 140 grid:", ", ".join(f"{n} {100 * s:.1f}%" for s, n in sorted(shares, reverse=True)),
          f"(undecided {100 * np.count_nonzero(g.index < 0) / g.index.size:.1f}%)")
    if m.check:
        print(f"  check: {m.check.agree} of {m.check.points} random points agree with the simulator")
    draw(m, args.out, f"regions of periodic motions in ({w.x}, {w.y}): event curves by continuation")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
