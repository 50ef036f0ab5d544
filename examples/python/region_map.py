#!/usr/bin/python3
"""A two-parameter region map from Python: the regions of the (omega, A0) plane in which each
structure is the stable periodic motion (the paper's Fig. 15(b) window by default), filled from
the map's label grid, with the event curves continued between them and the codimension-two
points, in the program's colours and line code (stickslip.plot: sliding bifurcations dashed blue,
grazing dash-dot red, as `stickslip regions --plot` draws them).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/region_map.py [--out FILE.png]
        [--y A0] [--xrange 0.5,3] [--yrange 40,150] [--lines 12] [--columns 12] [--check 0]
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import stickslip as ss  # noqa: E402
from stickslip import plot  # noqa: E402


def pair(text):
    a, b = (float(v) for v in text.split(","))
    return a, b


def log_ticks(lo, hi):
    decades = range(int(np.floor(np.log10(lo))), int(np.ceil(np.log10(hi))) + 1)
    ticks = [m * 10.0**k for k in decades for m in (1, 1.5, 2, 3, 4, 5, 7)]
    return [t for t in ticks if lo * (1 - 1e-12) <= t <= hi * (1 + 1e-12)]


def draw(m, path, title):
    fig, ax = plt.subplots(figsize=(8, 5.6))
    plot.regions(ax, m, nx=200, ny=140)  # the program's colours and line code
    w = m.window
    names = {"omega": r"excitation frequency $\Omega$", "A0": r"excitation amplitude $A_0$"}
    ax.set_xlabel(names.get(w.x, w.x))
    ax.set_ylabel(names.get(w.y, w.y))
    for axis, scale, lo, hi in ((ax.xaxis, ax.get_xscale(), w.x0, w.x1), (ax.yaxis, ax.get_yscale(), w.y0, w.y1)):
        if scale == "log":  # tics at 1, 1.5, 2, 3, 4, 5, 7 times the powers of ten (a log axis's own show one or two here)
            axis.set_ticks(log_ticks(lo, hi))
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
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
