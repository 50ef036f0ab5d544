"""Shared helpers: the stickslip program (the independent route the module is compared with) and
the example scenes. ctest sets STICKSLIP_BINARY, STICKSLIP_EXAMPLES_DIR, STICKSLIP_REFERENCE_DIR and
PYTHONPATH (python/CMakeLists.txt)."""

import json
import os
import subprocess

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
