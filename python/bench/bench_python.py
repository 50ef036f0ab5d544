"""The cost of calling from Python (issue 14's speed bar).

1. A P21 branch through the module against the same branch in C++: bench/bench_continuation's
   BM_P21Branch/0 (continue_from the P21 orbit at omega = 4 with the default options, Newton
   corrector), run by this script when its path is given. Python's continue_branch() also builds
   the equation system and seeds the orbit with one Newton solve from the known orbit, which the
   C++ benchmark does once outside its loop, so the comparison counts them against Python.
   Branch.summary.time_ms (the continuation as timed inside C++) is printed too.
2. The Table 1 atlas against converting all of it to numpy arrays (every branch's values, x,
   phase, duration, unknowns, eigenvalues and stable, the ranges and no-contact intervals).

CPU time of the calling thread (time.thread_time; Google Benchmark's cpu_time for C++), minimum
over repetitions: the machine is shared, and descheduling inflates wall-clock times.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [--reps N] [--cxx build/bench/bench_continuation]
"""

import argparse
import json
import subprocess
import time

import stickslip as ss


def p21_branch(reps):
    p = ss.Parameters.paper()  # omega = 4
    orbit = ss.solve("21", p)
    seed = ss.SolveOptions(unknowns=orbit.unknowns, use_simulation=False, use_search=False)
    total, inside = [], []
    for _ in range(reps):
        t0 = time.thread_time()
        b = ss.continue_branch("21", p, 4.0, seed=seed)
        total.append(1e3 * (time.thread_time() - t0))
        inside.append(b.summary.time_ms)
    return min(total), min(inside), b


def cxx_p21_branch(binary, reps):
    out = subprocess.run([binary, "--benchmark_filter=BM_P21Branch/0$", f"--benchmark_repetitions={reps}",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True).stdout
    runs = [r for r in json.loads(out)["benchmarks"] if r.get("run_type") == "iteration"]
    return min(r["cpu_time"] for r in runs), int(runs[0]["points"])


def atlas_arrays(reps):
    run, convert = [], []
    for _ in range(reps):
        t0 = time.thread_time()
        a = ss.atlas(ss.Parameters.paper(), (0.536, 90.33))
        t1 = time.thread_time()
        arrays = [a.ranges, a.no_contact]
        for ab in a.branches:
            b = ab.branch
            arrays += [b.values, b.x, b.phase, b.duration, b.unknowns, b.eigenvalues, b.stable]
        t2 = time.thread_time()
        run.append(1e3 * (t1 - t0))
        convert.append(1e3 * (t2 - t1))
    return min(run), min(convert), sum(x.size for x in arrays)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--cxx", help="bench/bench_continuation, to time the same branch from C++")
    args = ap.parse_args()
    total, inside, b = p21_branch(args.reps)
    print(f"P21 branch from omega = 4 ({len(b.points)} points, ends {b.low:.10g} and {b.high:.10g}): "
          f"{total:.3f} ms CPU from Python (min of {args.reps}); the continuation inside it {inside:.3f} ms")
    if args.cxx:
        cxx, points = cxx_p21_branch(args.cxx, 5)
        print(f"  the same branch from C++ (BM_P21Branch/0, {points} points): {cxx:.3f} ms CPU (min of 5 repetitions); "
              f"Python {100 * (total / cxx - 1):+.1f} %")
    reps = max(3, args.reps // 4)
    run, convert, values = atlas_arrays(reps)
    print(f"atlas of Table 1: {run:.1f} ms CPU; to numpy ({values} values): {convert:.2f} ms CPU "
          f"({100 * convert / run:.2f} % of the atlas); min of {reps}")
