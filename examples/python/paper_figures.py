#!/usr/bin/python3
"""Figs. 13, 14 and 15(a) of the paper with matplotlib, from files the program saved: an atlas
(Figs. 13 and 14: switching phases and displacements, and the eigenvalues of DP, along every
branch) and a region map (Fig. 15(a): the regions of the (omega, A0) plane). The colours and line
code are the program's own (stickslip.plot), so these figures match its gnuplot ones.

    build/stickslip atlas --from 0.536 --to 90.33 --json > atlas.json
    build/stickslip regions --y A0 --xrange 0.5,100 --yrange 40,200 --json > regions.json
    PYTHONPATH=build/python /usr/bin/python3 examples/python/paper_figures.py \\
        --atlas atlas.json --regions regions.json [--out DIR]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import stickslip as ss  # noqa: E402
from stickslip import plot  # noqa: E402


def branch_figure(atlas, panels, title, path):
    """Two panels of the atlas's branches stacked over the shared parameter axis."""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 7))
    colours = ss.StructureColours()  # one figure, one set of colours
    for ax, y in zip(axes, panels):
        plot.atlas(ax, atlas, y, colours=colours, legend=ax is axes[0])
        ax.grid(True, color="0.9")
    axes[0].set_xlabel("")
    fig.suptitle(title)
    fig.subplots_adjust(right=0.78, hspace=0.08)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def region_figure(regions, title, path):
    fig, ax = plt.subplots(figsize=(9, 6))
    plot.regions(ax, regions)
    ax.set_title(title)
    fig.subplots_adjust(right=0.75)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--atlas", required=True, help="atlas --json output (Figs. 13 and 14)")
    ap.add_argument("--regions", required=True, help="regions --json output (Fig. 15(a))")
    ap.add_argument("--out", default=".", help="directory for fig13.png, fig14.png and fig15a.png (default: here)")
    args = ap.parse_args()
    atlas, regions = ss.load(args.atlas), ss.load(args.regions)
    if not isinstance(atlas, ss.Atlas) or not isinstance(regions, ss.RegionMap):
        raise SystemExit(f"paper_figures: --atlas reads an atlas ({atlas!r}), --regions a region map ({regions!r})")
    os.makedirs(args.out, exist_ok=True)
    out = {name: os.path.join(args.out, name + ".png") for name in ("fig13", "fig14", "fig15a")}
    branch_figure(atlas, ("phase", "x"), "Fig. 13: switching phases and displacements of the atlas's branches", out["fig13"])
    branch_figure(atlas, ("abs", "re"), "Fig. 14: eigenvalues of DP along the branches", out["fig14"])
    region_figure(regions, "Fig. 15(a): regions of the stable periodic motions", out["fig15a"])
    print(f"{atlas!r}, {regions!r}: wrote {', '.join(out.values())}")


if __name__ == "__main__":
    main()
