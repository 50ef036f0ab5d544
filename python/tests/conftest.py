"""Shared helpers: the stickslip program (the independent route the module is compared with) and
the example scenes. ctest sets STICKSLIP_BINARY, STICKSLIP_EXAMPLES_DIR, STICKSLIP_REFERENCE_DIR and
PYTHONPATH (python/CMakeLists.txt)."""

import json
import re
import os
import signal
import subprocess
import threading
import time

import pytest

EXAMPLES = os.environ.get("STICKSLIP_EXAMPLES_DIR", os.path.join(os.path.dirname(__file__), "../../examples"))
REFERENCE = os.environ.get("STICKSLIP_REFERENCE_DIR", os.path.join(os.path.dirname(__file__), "../../tests/reference"))


class Run:
    def __init__(self, status, out, err):
        self.status, self.out, self.err = status, out, err

    def json(self):
        return json.loads(self.out)


def run_cli(*args):
    """Runs the program with args; its exit status, stdout and stderr."""
    binary = os.environ.get("STICKSLIP_BINARY")
    if not binary:
        pytest.skip("STICKSLIP_BINARY is not set (run through ctest)")
    p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=600)
    return Run(p.returncode, p.stdout, p.stderr)


def same_as_program(error, *args):
    """The program, run with args, refuses them (exit status 2) with the error's message as its one
    line; the program may name the flag that carried the value ("regions: --xrange 3,0.5: ..."),
    which the library, knowing no flags, cannot."""
    cli = run_cli(*args)
    assert cli.status == 2, cli.err
    assert cli.err.count("\n") == 1
    line = cli.err.strip()
    m = re.fullmatch(r"stickslip: (\w+): --[\w-]+ [^:]*: (.*)", line)
    flagless = f"stickslip: {m.group(1)}: {m.group(2)}" if m else line
    assert str(error) in (line[len("stickslip: "):], flagless[len("stickslip: "):]), line


def without_times(d):
    """A JSON document without its wall-clock fields (time_ms, and the reports that quote them) and
    the CLI's provenance (its command line and build: a library result has no command line)."""
    if isinstance(d, dict):
        return {k: without_times(v) for k, v in d.items() if k not in ("time_ms", "report", "provenance")}
    if isinstance(d, list):
        return [without_times(v) for v in d]
    return d


def example(*parts):
    return os.path.join(EXAMPLES, *parts)


def _schedstat(tid):
    """(seconds on a CPU, seconds runnable but waiting for one) of thread tid, or None (no schedstats)."""
    try:
        with open(f"/proc/self/task/{tid}/schedstat") as f:
            run, wait = f.read().split()[:2]
        return int(run) / 1e9, int(wait) / 1e9
    except (OSError, ValueError):
        return None


def ctrl_c_answer_time(run, after=0.3):
    """Calls run(progress) and sends SIGINT to the process `after` seconds into it; checks that it
    raises KeyboardInterrupt. Returns (wall, waiting): the seconds from the run's last progress
    call before the signal to the exception, and how many of them the calling thread spent
    runnable but without a CPU (the kernel's run delay, /proc/self/task/<tid>/schedstat; 0 where
    the kernel keeps none). wall - waiting is the time the run had to notice Ctrl-C: descheduling
    on a loaded machine is not the run's delay, but a run that computes on, or blocks, is. The
    start is read by the calling thread itself (so its run delay is up to date: a thread's delay
    is only accounted when it gets a CPU) and lies before the signal, so the bar errs long."""
    me = threading.get_native_id()
    calls, sent = [], {}

    def progress(report):
        calls.append((time.monotonic(), _schedstat(me)))

    def send():
        sent["wall"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(after, send)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run(progress)
        end, stat = time.monotonic(), _schedstat(me)
    finally:
        timer.cancel()
        timer.join()
    before = [c for c in calls if c[0] <= sent["wall"]]
    start, start_stat = before[-1] if before else (sent["wall"], None)
    waiting = stat[1] - start_stat[1] if stat and start_stat else 0.0
    return end - start, waiting
