"""The cost of calling from Python (issue 14's speed bar): a P21 branch through the module against
the library's own timing of the same run (Branch.summary.time_ms, measured inside C++), and an
atlas against converting all of it to numpy arrays. Minimum over repetitions (the machine is
shared: wall-clock times are noisy).

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [repetitions]
"""

import sys
import time

import stickslip as ss


def p21_branch(reps):
    p = ss.Parameters(omega=10.0)
    orbit = ss.solve("21", p)
    seed = ss.SolveOptions(unknowns=orbit.unknowns, use_simulation=False, use_search=False)
    total, inside = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        b = ss.continue_branch("21", p, 10.0, seed=seed)
        total.append(1e3 * (time.perf_counter() - t0))
        inside.append(b.summary.time_ms)
    return min(total), min(inside), len(b.points)


def atlas_arrays(reps):
    run, convert = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        a = ss.atlas(ss.Parameters.paper(), (0.536, 90.33))
        t1 = time.perf_counter()
        arrays = [a.ranges, a.no_contact]
        for ab in a.branches:
            b = ab.branch
            arrays += [b.values, b.x, b.phase, b.duration, b.unknowns, b.eigenvalues, b.stable]
        t2 = time.perf_counter()
        run.append(1e3 * (t1 - t0))
        convert.append(1e3 * (t2 - t1))
    return min(run), min(convert), sum(x.size for x in arrays)


if __name__ == "__main__":
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    total, inside, points = p21_branch(reps)
    print(f"P21 branch ({points} points): {total:.3f} ms from Python, {inside:.3f} ms inside C++ "
          f"(+{100 * (total / inside - 1):.1f} %); min of {reps}")
    run, convert, values = atlas_arrays(max(3, reps // 4))
    print(f"atlas of Table 1: {run:.1f} ms; to numpy ({values} values): {convert:.2f} ms; min of {max(3, reps // 4)}")
