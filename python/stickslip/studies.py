"""Studies: many independent runs of one command (a region map, an atlas) over a grid or a sample
of parameters, on local threads or on a Dask cluster (docs/studies.md).

    import stickslip as ss
    s = ss.study("b-maps.study.toml")                 # threads; or client=distributed.Client(...)
    s.table                                           # a pandas DataFrame, one row per run
    s.dataset()                                       # an xarray Dataset over the grid's axes

``stickslip study FILE`` runs this module's main() with the module's interpreter: the program and the
module share one implementation. Each finished run is one JSON file in OUT/runs/ named by a hash
of what it computes (command, scene, values), so a restarted study computes only what is missing;
the table OUT/study.csv (with OUT/study.csv.provenance.json) gathers them.
"""

import argparse
import concurrent.futures as cf
import hashlib
import json
import math
import os
import re
import sys
import tempfile
import threading
import time
import tomllib

from . import _stickslip as ss

COMMANDS = ("regions", "atlas")
SAMPLERS = ("latin-hypercube", "sobol")
STUDY_KEYS = ("scene", "command", "cells", "out")
RANGE_KEYS = ("from", "to", "count")
SAMPLE_KEYS = ("method", "count", "seed", "bounds")


class StudyError(ValueError):
    """Bad input to a study: the message is one line naming the value and what is allowed."""


# --- the study file -------------------------------------------------------------------------

class Spec:
    """A study as read from its file: the scene's text, the command, and the runs' values."""

    def __init__(self, path, command, scene_path, scene_text, points, axes, method, cells, out, table):
        self.path, self.command, self.scene_path, self.scene_text = path, command, scene_path, scene_text
        self.points = points      # list of {name: value}, in study order
        self.axes = axes          # grid: {name: [values]} in file order; a sample: None
        self.method = method      # "grid", "latin-hypercube" or "sobol"
        self.cells = cells        # regions: (nx, ny) of the label grid kept per run
        self.out = out
        self.table = table        # the file's tables, for the provenance


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _allowed(what, key, allowed):
    if key not in allowed:
        raise StudyError(f"{what}: unknown key '{key}'; allowed: {', '.join(allowed)}")


def _param_names():
    return [n.strip() for n in ss.param_names().split(",")]


def _check_param(where, name, axes_taken):
    if name not in _param_names():
        raise StudyError(f"{where} '{name}' is not a parameter; allowed: {ss.param_names()}")
    if name in axes_taken:
        raise StudyError(f"{where} '{name}' is {axes_taken[name]}; vary another parameter")


def _grid_axis(name, v):
    where = f"study: [grid] {name}"
    if isinstance(v, list):
        if not v:
            raise StudyError(f"{where} = [] is empty; give at least one value")
        bad = [x for x in v if not _number(x)]
        if bad:
            raise StudyError(f"{where}: {bad[0]!r} is not a number; a list of numbers or {{from, to, count}} is allowed")
        return [float(x) for x in v]
    if isinstance(v, dict):
        for k in v:
            _allowed(where, k, RANGE_KEYS)
        if not all(k in v for k in RANGE_KEYS):
            raise StudyError(f"{where}: a range needs from, to and count, e.g. {{from = 20, to = 40, count = 5}}")
        n = v["count"]
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise StudyError(f"{where}: count = {n!r} must be a whole number >= 1")
        if not (_number(v["from"]) and _number(v["to"])):
            raise StudyError(f"{where}: from and to must be numbers")
        a, b = float(v["from"]), float(v["to"])
        return [a] if n == 1 else [a + (b - a) * i / (n - 1) for i in range(n)]
    raise StudyError(f"{where} = {v!r}: a list of numbers or {{from, to, count}} is allowed")


def _grid_points(grid, axes_taken):
    if not grid:
        raise StudyError("study: [grid] is empty; give at least one parameter with its values")
    axes = {}
    for name, v in grid.items():
        _check_param("study: [grid]", name, axes_taken)
        axes[name] = _grid_axis(name, v)
    points = [{}]
    for name, values in axes.items():  # the first axis varies slowest
        points = [dict(p, **{name: x}) for p in points for x in values]
    return points, axes


def _sample_points(sample, axes_taken):
    for k in sample:
        _allowed("study: [sample]", k, SAMPLE_KEYS)
    method = sample.get("method")
    if method not in SAMPLERS:
        raise StudyError(f"study: [sample] method {method!r} is not a sampler; allowed: {', '.join(SAMPLERS)}")
    n, seed = sample.get("count"), sample.get("seed", 1)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise StudyError(f"study: [sample] count = {n!r} must be a whole number >= 1")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise StudyError(f"study: [sample] seed = {seed!r} must be a whole number >= 0")
    bounds = sample.get("bounds")
    if not isinstance(bounds, dict) or not bounds:
        raise StudyError("study: [sample.bounds] is missing or empty; give each parameter's [low, high]")
    for name, b in bounds.items():
        _check_param("study: [sample.bounds]", name, axes_taken)
        if not (isinstance(b, list) and len(b) == 2 and all(map(_number, b)) and b[0] < b[1]):
            raise StudyError(f"study: [sample.bounds] {name} = {b!r}: [low, high] with low < high is allowed")
    import warnings
    from scipy.stats import qmc
    d = len(bounds)
    engine = qmc.Sobol(d, scramble=True, seed=seed) if method == "sobol" else qmc.LatinHypercube(d, seed=seed)
    with warnings.catch_warnings():  # Sobol's balance wants a power of two; any count is allowed
        warnings.simplefilter("ignore")
        u = engine.random(n)
    lo, hi = [b[0] for b in bounds.values()], [b[1] for b in bounds.values()]
    x = qmc.scale(u, lo, hi)
    return [{name: float(row[j]) for j, name in enumerate(bounds)} for row in x]


def _base_run(command, scene):
    """The command's run on the scene, as the program reads it from its table (ValueError as the program says)."""
    return scene.regions_run() if command == "regions" else scene.atlas_run()


def _axes_taken(command, run):
    if command == "regions":
        return {run.x: "the region map's x axis", run.y: "the region map's y axis"}
    return {run.options.param: "the atlas's parameter"}


def read_study(path):
    """The study file at path read and checked (StudyError, one line, for bad input)."""
    if not os.path.isfile(path):
        raise StudyError(f"study: {path}: no such file")
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"study: {path}: not TOML ({e})") from None
    for k in doc:
        _allowed(f"study: {path}", k, ("study", "grid", "sample"))
    head = doc.get("study", {})
    for k in head:
        _allowed("study: [study]", k, STUDY_KEYS)
    command = head.get("command")
    if command not in COMMANDS:
        raise StudyError(f"study: [study] command {command!r} is not allowed; allowed: {', '.join(COMMANDS)}")
    if not isinstance(head.get("scene"), str):
        raise StudyError("study: [study] scene is missing: the run file (a scene with its [regions] or [atlas] table) each run starts from")
    scene_path = os.path.join(os.path.dirname(os.path.abspath(path)), head["scene"])
    if not os.path.isfile(scene_path):
        raise StudyError(f"study: [study] scene {head['scene']!r}: no such file ({scene_path})")
    with open(scene_path) as f:
        scene_text = f.read()
    try:
        run = _base_run(command, ss.Scene.load(scene_path))
    except ValueError as e:
        raise StudyError(f"study: {e}") from None
    cells = head.get("cells", [64, 48])
    if not (isinstance(cells, list) and len(cells) == 2 and all(isinstance(c, int) and 1 <= c <= 1000 for c in cells)):
        raise StudyError(f"study: [study] cells = {cells!r}: [nx, ny], whole numbers in [1, 1000], is allowed")
    if ("grid" in doc) == ("sample" in doc):
        raise StudyError("study: give either [grid] (values per parameter) or [sample] (a sampler with bounds), not "
                         + ("both" if "grid" in doc else "neither"))
    taken = _axes_taken(command, run)
    if "grid" in doc:
        points, axes = _grid_points(doc["grid"], taken)
        method = "grid"
    else:
        points, axes = _sample_points(doc["sample"], taken), None
        method = doc["sample"]["method"]
    for p in points:
        try:
            run.params.replace(**p).validate()
        except ValueError as e:
            raise StudyError(f"study: at {_values_text(p)}: {e}") from None
    out = head.get("out")
    if out is not None and not isinstance(out, str):
        raise StudyError(f"study: [study] out = {out!r} must be a directory name")
    if out is not None:
        out = os.path.join(os.path.dirname(os.path.abspath(path)), out)
    return Spec(os.path.abspath(path), command, scene_path, scene_text, points, axes, method, tuple(cells), out,
                {k: doc[k] for k in ("study", "grid", "sample") if k in doc})


def _values_text(values):
    return ", ".join(f"{k} = {v!r}" for k, v in values.items())


def run_key(spec, values):
    """The run's file name: a hash of everything it computes from (command, scene text, cells, values)."""
    canonical = json.dumps({"command": spec.command, "scene": spec.scene_text, "cells": list(spec.cells),
                            "values": {k: repr(float(v)) for k, v in sorted(values.items())}}, sort_keys=True)
    return hashlib.sha256(canonical.encode()).hexdigest()[:20]


# --- one run (on a thread or a Dask worker: plain data in, plain data out) ------------------

def _joined(names):
    """'201; (02)^2 01 (N = 2)': no commas, so that the CSV needs no quoting (N = 1 is the structures' default)."""
    plain = (re.sub(r", N = (\d+)", lambda m: "" if m.group(1) == "1" else f" (N = {m.group(1)})", n) for n in names)
    return "; ".join(n.replace(",", ";") for n in plain)


def _regions_record(m, cells):
    g = m.grid(*cells)
    index = g.index
    shown = sorted({int(i) for i in index.ravel() if i >= 0})
    row = {"curves": len(m.curves), "codim2": int(m.codim2.shape[0]), "labels": len(shown),
           "structures": _joined(g.names[i] for i in shown),
           "undecided": float((index < 0).mean()),
           "check_agree": m.check.agree if m.check is not None else -1,
           "check_points": m.check.points if m.check is not None else 0,
           "time_ms": m.time_ms}
    grid = {"x": g.x.tolist(), "y": g.y.tolist(), "names": list(g.names), "index": index.tolist()}
    return row, grid


def _atlas_record(a):
    nm = float(sum(hi - lo for lo, hi in a.no_contact.tolist()))
    row = {"branches": len(a.branches), "structures": _joined(a.structures), "events": len(a.events),
           "nm_share": nm / (a.high - a.low), "unresolved": len(a.unresolved), "time_ms": a.time_ms}
    return row, None


def run_one(command, scene_text, values, cells, stop=None):
    """One run: the scene's command with values set; a record of plain data (None when stopped).
    Module-level and picklable, for Dask workers that have neither the study nor the scene file."""
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(scene_text)
    try:
        run = _base_run(command, ss.Scene.load(f.name))
    finally:
        os.unlink(f.name)
    p = run.params.replace(**values)
    progress = (lambda report: "stop" if stop.is_set() else None) if stop is not None else None
    if command == "regions":
        result = ss.regions(p, run.xrange, run.yrange, x=run.x, y=run.y, options=run.options, progress=progress)
        if result.end == ss.RegionMapEnd.stopped:
            return None
        row, grid = _regions_record(result, cells)
    else:
        result = ss.atlas(p, run.range, run.options, start=run.start, progress=progress)
        if result.end == ss.AtlasEnd.stopped:
            return None
        row, grid = _atlas_record(result)
    return {"command": command, "values": dict(values), "row": row, "grid": grid, "result": result.to_dict()}


# --- files ----------------------------------------------------------------------------------

def _write_atomic(path, text):
    """Written under a temporary name and renamed: a run's file is whole or absent."""
    d = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _run_path(out, key):
    return os.path.join(out, "runs", key + ".json")


def _read_record(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None  # not a finished run's file: computed again


# --- progress -------------------------------------------------------------------------------

class _Progress:
    """'study: 12/50 runs, 3.1 runs/s, ETA 12 s' on stderr: in place on a terminal, else a line a second."""

    def __init__(self, total, done, enabled):
        self.total, self.done, self.start_done = total, done, done
        self.start, self.last = time.monotonic(), 0.0
        self.enabled, self.tty = enabled, sys.stderr.isatty()

    def tick(self, final=False):
        self.done += 1 if not final else 0
        now = time.monotonic()
        if not self.enabled or (not final and now - self.last < (0.2 if self.tty else 1.0)):
            return
        self.last = now
        rate = (self.done - self.start_done) / max(now - self.start, 1e-9)
        left = self.total - self.done
        eta = f", ETA {left / rate:.0f} s" if rate > 0 and left > 0 else ""
        speed = f", {rate:.2f} runs/s{eta}" if self.done > self.start_done else f" ({self.start_done} found on disk)"
        text = f"study: {self.done}/{self.total} runs{speed}"
        sys.stderr.write(("\r" + text.ljust(60)) if self.tty else text + "\n")
        if self.tty and final:
            sys.stderr.write("\n")
        sys.stderr.flush()


# --- the study ------------------------------------------------------------------------------

class StudyResult:
    """A study's runs: records (one per finished run, in study order), the table (pandas DataFrame),
    computed (the keys computed by this call; the others were found on disk), missing (keys not
    finished: after an interrupt)."""

    def __init__(self, spec, out, records, computed, missing, interrupted):
        self.spec, self.out, self.records = spec, out, records
        self.computed, self.missing, self.interrupted = computed, missing, interrupted

    def __repr__(self):
        state = ", interrupted" if self.interrupted else ""
        return (f"StudyResult({self.spec.command}, {len(self.records)} of {len(self.records) + len(self.missing)} runs, "
                f"{len(self.computed)} computed{state}, in {self.out!r})")

    @property
    def table(self):
        """The runs as a pandas DataFrame: the values, then the run's numbers and names (study.csv's columns)."""
        import pandas as pd
        return pd.DataFrame([dict(r["values"], **r["row"]) for r in self.records])

    def dataset(self):
        """A grid study as an xarray Dataset over the grid's axes (the rows' numbers; for regions also
        the label grid, 'label' indexing the attribute 'labels'); NaN where a run is missing."""
        import numpy as np
        import xarray as xr
        if self.spec.axes is None:
            raise StudyError("study: dataset() is for a grid; a sample's runs are in .table")
        axes = self.spec.axes
        shape = tuple(len(v) for v in axes.values())
        at = {tuple(r["values"][n] for n in axes): r for r in self.records}

        def where(key):
            return tuple(axes[n].index(v) for n, v in zip(axes, key))

        numeric = [k for k, v in (self.records[0]["row"].items() if self.records else []) if _number(v)]
        data = {k: np.full(shape, np.nan) for k in numeric}
        for key, r in at.items():
            for k in numeric:
                data[k][where(key)] = r["row"][k]
        ds = xr.Dataset({k: (list(axes), v) for k, v in data.items()}, coords={n: v for n, v in axes.items()})
        if self.spec.command == "regions" and self.records:
            labels = sorted({n for r in self.records for n in r["grid"]["names"]})
            g0 = self.records[0]["grid"]
            ny, nx = len(g0["y"]), len(g0["x"])
            codes = np.full(shape + (ny, nx), -2, dtype=np.int32)  # -2: no run, -1: undecided
            for key, r in at.items():
                remap = np.array([labels.index(n) for n in r["grid"]["names"]] + [-1], dtype=np.int32)
                codes[where(key)] = remap[np.array(r["grid"]["index"], dtype=np.int64)]
            run = _base_run(self.spec.command, ss.Scene.load(self.spec.scene_path))
            ds["label"] = (list(axes) + [run.y, run.x], codes)
            ds = ds.assign_coords({run.x: g0["x"], run.y: g0["y"]})
            ds["label"].attrs["labels"] = labels
        return ds


def _connect(scheduler, timeout):
    try:
        import distributed
    except ImportError:
        raise StudyError(f"study: --scheduler {scheduler}: Dask's distributed is not installed (Debian: python3-distributed)") from None
    try:
        return distributed.Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as e:
        raise StudyError(f"study: --scheduler {scheduler}: no Dask scheduler answered within {timeout:g} s "
                         f"({type(e).__name__}); a running scheduler's address, e.g. tcp://host:8786, is allowed") from None


def study(path, out=None, client=None, threads=None, progress=True, on_run=None, command_line=None):
    """Runs the study of the file at path (a Spec from read_study also does): each run not yet in
    out/runs/ on `threads` local threads (default: the machine's cores), or on the Dask cluster of
    `client` (a distributed.Client). on_run(record) is called after each run is kept; Ctrl-C (or a
    KeyboardInterrupt from on_run) stops the study, keeping what is done. Returns a StudyResult and
    writes out/study.csv with its provenance."""
    spec = path if isinstance(path, Spec) else read_study(path)
    out = out or spec.out or os.path.splitext(spec.path)[0] + "-runs"
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise StudyError(f"study: threads = {threads!r} must be a whole number >= 1")
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    keys = [run_key(spec, p) for p in spec.points]
    found = {k: r for k in set(keys) if (r := _read_record(_run_path(out, k))) is not None}
    todo = [(k, p) for k, p in zip(keys, spec.points) if k not in found]
    todo = list({k: (k, p) for k, p in todo}.values())  # a repeated point runs once
    meter = _Progress(len(set(keys)), len(found), progress)
    computed, interrupted = [], False
    stop = threading.Event()
    # One loop for both engines: a Client's executor hands out concurrent.futures futures.
    executor = client.get_executor(pure=False) if client is not None else cf.ThreadPoolExecutor(threads or os.cpu_count() or 1)
    local = client is None
    futures, failed = {}, None

    def keep(fut):
        """Writes a finished run's record; None for a run that was stopped or cancelled."""
        k, p = futures[fut]
        record = fut.result()
        if record is None or k in found:
            return None
        record["key"] = k
        _write_atomic(_run_path(out, k), json.dumps(record, indent=1) + "\n")
        found[k] = record
        computed.append(k)
        meter.tick()
        return record

    try:
        for k, p in todo:
            futures[executor.submit(run_one, spec.command, spec.scene_text, p, spec.cells, *((stop,) if local else ()))] = k, p
        for fut in cf.as_completed(futures):
            try:
                record = keep(fut)
            except ValueError as e:  # the library refused this run: the others stop, what is done stays
                failed = StudyError(f"study: the run at {_values_text(futures[fut][1])}: {e}")
                break
            if record is not None and on_run is not None:
                on_run(record)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        stop.set()  # runs in flight stop (and are not kept); those not started are cancelled
        for fut in futures:
            fut.cancel()
        if local:
            executor.shutdown(wait=True, cancel_futures=True)
    for fut in futures:  # what finished while stopping is kept too
        if fut.done() and not fut.cancelled() and fut.exception() is None:
            keep(fut)
    meter.tick(final=True)
    records = [found[k] for k in dict.fromkeys(keys) if k in found]
    missing = [k for k in dict.fromkeys(keys) if k not in found]
    result = StudyResult(spec, out, records, computed, missing, interrupted)
    _write_table(result, command_line or f"stickslip.study({spec.path!r})")
    if failed is not None:
        raise failed
    return result


def _write_table(result, command_line):
    csv = os.path.join(result.out, "study.csv")
    text = result.table.to_csv(index=False) if result.records else ""
    _write_atomic(csv, text)
    spec = result.spec
    run = _base_run(spec.command, ss.Scene.load(spec.scene_path))
    options = {"study": spec.table, "scene": spec.scene_path, "command": spec.command, "method": spec.method,
               "runs": len(set(run_key(spec, p) for p in spec.points)), "finished": len(result.records),
               "run_options": ss.options_dict(run.options), "package": os.path.dirname(os.path.abspath(__file__))}
    prov = ss.provenance(run.params, options, command_line)
    _write_atomic(csv + ".provenance.json", json.dumps(prov, indent=2) + "\n")


# --- the program's `stickslip study` --------------------------------------------------------

def _parser():
    p = argparse.ArgumentParser(prog="stickslip study", description=(
        "Many independent runs of a scene's regions or atlas over a grid or a sample of parameters (docs/studies.md): "
        "one file per finished run in OUT/runs/, the table OUT/study.csv; a restarted study computes only what is missing."))
    p.add_argument("file", help="the study file (TOML: [study] scene and command, then [grid] or [sample])")
    p.add_argument("--scheduler", metavar="ADDR", help="run on the Dask cluster of this scheduler (tcp://host:8786) instead of local threads")
    p.add_argument("--threads", metavar="N", help="local threads (default: the machine's cores)")
    p.add_argument("--out", metavar="DIR", help="where the runs and the table go (default: [study] out, else FILE without .toml plus -runs)")
    p.add_argument("--timeout", metavar="SECONDS", default="10", help="how long to wait for the scheduler (10)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def _whole(text, what, low):
    try:
        v = int(text)
    except ValueError:
        v = None
    if v is None or v < low:
        raise StudyError(f"study: {what} {text}: a whole number >= {low} is allowed")
    return v


def _seconds(text):
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not (v > 0 and math.isfinite(v)):
        raise StudyError(f"study: --timeout {text}: a positive number of seconds is allowed")
    return v


def main(argv=None):
    parser = _parser()
    parser.error = lambda message: (_ for _ in ()).throw(StudyError(f"study: {message}"))
    argv = sys.argv[1:] if argv is None else argv
    client = None
    try:
        a = parser.parse_args(argv)
        threads = _whole(a.threads, "--threads", 1) if a.threads is not None else None
        if threads is not None and a.scheduler:
            raise StudyError(f"study: --threads {a.threads} is for local runs; with --scheduler the cluster's workers run them")
        timeout = _seconds(a.timeout)
        spec = read_study(a.file)
        if a.scheduler:
            client = _connect(a.scheduler, timeout)
        words = " ".join(w if w and all(c.isalnum() or c in "-_./:=," for c in w) else repr(w) for w in argv)
        r = study(spec, out=a.out, client=client, threads=threads, progress=not a.quiet, command_line="stickslip study " + words)
    except StudyError as e:
        print(f"stickslip: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stickslip: study: interrupted", file=sys.stderr)
        return 130
    except OSError as e:  # the program's status for an output it could not write
        print(f"stickslip: study: cannot write {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return 1
    finally:
        if client is not None:
            client.close()
    total = len(r.records) + len(r.missing)
    if r.interrupted:
        print(f"stickslip: study: interrupted; {len(r.records)} of {total} runs kept in {r.out} (run again for the rest)", file=sys.stderr)
        return 130
    print(f"study: {total} runs ({len(r.computed)} computed, {total - len(r.computed)} found) in {r.out}; table {os.path.join(r.out, 'study.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
