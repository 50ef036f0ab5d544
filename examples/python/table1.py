#!/usr/bin/python3
"""Table 1 of Luo & Gegg (2006) from Python: the atlas of the paper's scene over the paper's range
of omega, printed beside the paper's intervals, and Figs. 13 (switching phases and displacements
along every branch) and 14 (the eigenvalues of DP along every branch) drawn with matplotlib.
Stable stretches of a branch are solid, unstable ones dashed; thin grey lines mark the events.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/table1.py [--out DIR] [--table table1.csv]
"""

import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stickslip as ss  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def paper_table(path):
    """The paper's rows (structure, low, high) from tests/reference/table1.csv."""
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return [(r[0], float(r[1]), float(r[2])) for r in rows[1:] if "k" not in r[0]]


def print_table(atlas, paper):
    """Prints our branches beside the paper's; returns how many branches the paper has no row for."""
    print(f"atlas of omega over [{atlas.low}, {atlas.high}]: {len(atlas.branches)} branches, "
          f"{len(atlas.events)} events, {atlas.end.name}")
    missing = 0
    print(f"{'structure':<10} {'ours':<29} {'paper':<17} {'ends':<36} stable")
    for b in (ab.branch for ab in atlas.branches):
        s = b.structure
        row = [p for p in paper if ss.Structure(p[0]) == s and p[2] > b.low and p[1] < b.high]
        printed = f"({row[0][1]:.3f}, {row[0][2]:.3f})" if row else "-"
        ends = " .. ".join(str(e.event.kind) for e in sorted(b.ends, key=lambda e: e.event.value))
        stable = "yes" if b.stable.all() else "no" if not b.stable.any() else "partly"
        ours = f"({b.low:.10g}, {b.high:.10g})"
        print(f"{s.str():<10} {ours:<29} {printed:<17} {ends:<36} {stable}")
        missing += not row
    return missing


def colours(atlas):
    """One colour per structure, in the order of first appearance."""
    names = list(dict.fromkeys(atlas.structures))
    cycle = [c for i, c in enumerate(plt.get_cmap("tab10").colors) if i != 7]  # not tab10's grey: the events are grey
    return {n: cycle[i % len(cycle)] for i, n in enumerate(names)}


def pieces(values, y, stable):
    """The stable and the unstable stretches of one curve, as (omega, y) with NaN gaps (a change of
    stability shares its point, so the line stays connected), broken where a phase wraps."""
    wraps = np.flatnonzero(np.abs(np.diff(y)) > math.pi) + 1
    values, y = np.insert(values, wraps, np.nan), np.insert(y, wraps, np.nan)
    stable = np.insert(stable, wraps, stable[np.maximum(wraps - 1, 0)])
    near = lambda m: m | np.concatenate(([False], m[:-1])) | np.concatenate((m[1:], [False]))  # noqa: E731
    return [(values, np.where(near(stable), y, np.nan), True), (values, np.where(near(~stable), y, np.nan), False)]


def draw(ax, atlas, colour, column, ylabel):
    """One panel: column(branch) -> (m, k) array against omega for every branch."""
    seen = set()
    for b in (ab.branch for ab in atlas.branches):
        name = b.structure.str()
        ys = column(b)
        for k in range(ys.shape[1]):
            for w, y, stable in pieces(b.values, ys[:, k], b.stable):
                if np.isnan(y).all():
                    continue
                label = name if name not in seen else None
                seen.add(name)
                ax.plot(w, y, "-" if stable else "--", color=colour[name], lw=1.1, label=label)
    for e in atlas.events:
        ax.axvline(e.value, color="0.6", lw=0.5, ls=":")
    ax.set_xscale("log")
    ax.set_xlim(atlas.low, atlas.high)
    ax.set_xlabel(r"excitation frequency $\Omega$")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)


def two_panels(atlas, colour, title, path, top_panel, bottom_panel):
    """Two panels over omega sharing one legend; each panel is (column, ylabel, horizontal lines, ylim or None)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.4), sharex=True)
    for ax, (column, ylabel, hlines, ylim) in ((top, top_panel), (bottom, bottom_panel)):
        draw(ax, atlas, colour, column, ylabel)
        for h in hlines:
            ax.axhline(h, color="k", lw=0.6)
        if ylim:
            ax.set_ylim(*ylim)
    top.set_xlabel("")
    fig.suptitle(title)
    bottom.plot([], [], "k-", lw=1.1, label="stable")
    bottom.plot([], [], "k--", lw=1.1, label="unstable")
    bottom.plot([], [], color="0.6", lw=0.5, ls=":", label="events")
    fig.legend(*bottom.get_legend_handles_labels(), loc="center right", fontsize=8, frameon=False)
    fig.subplots_adjust(right=0.8, hspace=0.08)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig13(atlas, colour, path):
    two_panels(atlas, colour, "Fig. 13: the periodic motions of Table 1 (atlas)", path,
               (lambda b: np.mod(b.phase, 2 * math.pi), r"switching phase $\Omega t$ mod $2\pi$", (), (0, 2 * math.pi)),
               (lambda b: b.x, "switching displacement $x$", (), None))


def fig14(atlas, colour, path):
    two_panels(atlas, colour, "Fig. 14: eigenvalues of DP along every branch (stable: |λ| < 1)", path,
               (lambda b: np.abs(b.eigenvalues[:, :1]), r"largest $|\lambda|$ of $DP$", (1.0,), (0, 1.1)),
               (lambda b: b.eigenvalues.real, r"Re $\lambda$ of $DP$", (-1.0, 1.0), None))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=".", help="directory for fig13.png and fig14.png (default: here)")
    ap.add_argument("--table", default=os.path.join(HERE, "../../tests/reference/table1.csv"), help="the paper's Table 1")
    args = ap.parse_args()
    atlas = ss.atlas(ss.Parameters.paper(), (0.536, 90.33))
    missing = print_table(atlas, paper_table(args.table))
    colour = colours(atlas)
    os.makedirs(args.out, exist_ok=True)
    fig13(atlas, colour, os.path.join(args.out, "fig13.png"))
    fig14(atlas, colour, os.path.join(args.out, "fig14.png"))
    print(f"wrote {os.path.join(args.out, 'fig13.png')} and fig14.png")
    if missing:
        raise SystemExit(f"table1: {missing} branches have no row in the paper's Table 1")


if __name__ == "__main__":
    main()
