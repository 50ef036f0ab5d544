#!/usr/bin/python3
"""Table 1 of Luo & Gegg (2006) from Python: the atlas of the paper's scene over the paper's range
of omega, printed beside the paper's intervals, and Figs. 13 (switching phases and displacements
along every branch) and 14 (the eigenvalues of DP along every branch) drawn with matplotlib in the
program's colours and line code (stickslip.plot, as paper_figures.py draws them).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/table1.py [--out DIR] [--table table1.csv]
"""

import argparse
import csv
import os

import stickslip as ss
from paper_figures import branch_figure  # the figures of the atlas, in the program's style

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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=".", help="directory for fig13.png and fig14.png (default: here)")
    ap.add_argument("--table", default=os.path.join(HERE, "../../tests/reference/table1.csv"), help="the paper's Table 1")
    args = ap.parse_args()
    atlas = ss.atlas(ss.Parameters.paper(), (0.536, 90.33))
    missing = print_table(atlas, paper_table(args.table))
    os.makedirs(args.out, exist_ok=True)
    branch_figure(atlas, ("phase", "x"), "Fig. 13: the periodic motions of Table 1 (atlas)", os.path.join(args.out, "fig13.png"))
    branch_figure(atlas, ("abs", "re"), "Fig. 14: eigenvalues of DP along every branch", os.path.join(args.out, "fig14.png"))
    print(f"wrote {os.path.join(args.out, 'fig13.png')} and fig14.png")
    if missing:
        raise SystemExit(f"table1: {missing} branches have no row in the paper's Table 1")


if __name__ == "__main__":
    main()
