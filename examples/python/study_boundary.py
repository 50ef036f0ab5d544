#!/usr/bin/python3
"""A study's result: the boundary between 201 and 21 (stick-vanishing) in (omega, A0) at each of
the 50 values of b of examples/study/b-maps.study.toml, and where it crosses A0 = 85 against b.
Runs the study (or finds its runs in --runs) on threads, or on a Dask scheduler.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/study_boundary.py [--out FILE.png]
        [--runs DIR] [--scheduler tcp://host:8786]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import stickslip as ss  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, "..", "study", "b-maps.study.toml")


def boundary(record):
    """The stick-vanishing curve between 201 and 21 of one run's map, (k, 2), or None."""
    for c in record["result"]["curves"]:
        if c["event"] == "stick-vanishing":
            return np.array(c["points"])
    return None


def crossing(points, level):
    """omega where the curve crosses A0 = level (linear between the points around it), or NaN."""
    for (x0, y0), (x1, y1) in zip(points[:-1], points[1:]):
        if (y0 - level) * (y1 - level) <= 0 and y0 != y1:
            return x0 + (level - y0) * (x1 - x0) / (y1 - y0)
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="study-boundary.png")
    ap.add_argument("--runs", default=None, help="the study's directory (default: a -runs directory beside --out)")
    ap.add_argument("--scheduler", default=None)
    a = ap.parse_args()
    client = None
    if a.scheduler:
        import distributed
        client = distributed.Client(a.scheduler)
    runs = a.runs or os.path.splitext(a.out)[0] + "-runs"
    s = ss.study(STUDY, out=runs, client=client)
    bs = np.array([r["values"]["b"] for r in s.records])
    curves = [boundary(r) for r in s.records]
    fig, (left, right) = plt.subplots(1, 2, figsize=(8, 3.2), gridspec_kw={"width_ratios": [1.4, 1]})
    colours = plt.get_cmap("viridis")((bs - bs.min()) / (bs.max() - bs.min()))
    for b, c, colour in zip(bs, curves, colours):
        if c is not None:
            left.plot(c[:, 0], c[:, 1], color=colour, lw=0.9)
    left.set_xlim(3, 5)
    left.set_ylim(80, 90)
    left.set_xlabel(r"excitation frequency $\Omega$")
    left.set_ylabel(r"excitation amplitude $A_0$")
    left.set_title("201 (left) | 21 (right), one curve per b", fontsize=9)
    sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(bs.min(), bs.max()))
    fig.colorbar(sm, ax=left, label="b (b1 = b, b2 = -b)")
    right.plot(bs, [crossing(c, 85.0) if c is not None else np.nan for c in curves], "o", ms=2.5, color="#1f4e79")
    right.set_xlabel("b")
    right.set_ylabel(r"$\Omega$ of the boundary at $A_0$ = 85")
    right.set_title(f"{len(s.records)} region maps", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=80)
    plt.close(fig)
    if client is not None:
        client.close()


if __name__ == "__main__":
    main()
