"""One convention across the result classes: what a result is (ok, converged, its ends, its
label) is a property, so that `if orbit.ok:` means what it says; every result has a repr that says
what it holds; a progress callback never hears a NaN fraction."""

import math

import stickslip as ss

# Argument-less queries of a result's state: properties wherever a class has one of them.
STATE = ("ok", "converged", "empty", "rate", "low", "high", "label", "reason", "log_x", "log_y", "first_failure", "tightest")


def bound_classes():
    return [(n, getattr(ss, n)) for n in ss.__all__
            if isinstance(getattr(ss, n), type) and not hasattr(getattr(ss, n), "__members__")
            and not issubclass(getattr(ss, n), BaseException)]


def test_state_queries_are_properties():
    methods = [f"{n}.{q}" for n, c in bound_classes() for q in STATE if q in vars(c) and not isinstance(vars(c)[q], property)]
    assert methods == []


def test_orbit_ok_is_a_truth_value():
    p = ss.Parameters(omega=1.35)
    orbit = ss.solve("(02)^2 01", p)
    assert orbit.ok is True and orbit.solver.converged is True
    bad = ss.solve("201", p, ss.SolveOptions(guess=(0.0, 0.0), use_simulation=False, use_search=False))
    assert bad.ok is False and bad.reason  # a method object would be truthy here
    assert orbit.admissibility.first_failure is None and orbit.admissibility.tightest.margin > 0


def test_every_result_class_has_its_own_repr():
    # Options classes get theirs from keyword_init; every other class defines one.
    missing = [n for n, c in bound_classes() if "__repr__" not in vars(c)]
    assert missing == []


def test_reprs_say_what_they_hold():
    p = ss.Parameters.paper()
    sweep = ss.sweep(p, (1.0, 2.0), ss.SweepOptions(points=2, periods=60))
    assert repr(sweep).startswith("SweepResult(2 values in [1, 2]")
    assert "SweepSample(1:" in repr(sweep.samples[0])
    orbit = ss.solve("(02)^2 01", p.replace(omega=1.35))
    assert repr(orbit.solver).startswith("SolverSummary(") and "object at" not in repr(orbit.solver)
    assert repr(orbit.admissibility).startswith("Admissibility(ok, ")
    b = ss.continue_branch("201", p, 52.6, ss.ContinuationOptions(direction="up", max_steps=3))
    assert repr(b.summary).startswith("ContinuationSummary(")


def test_progress_fraction_is_never_nan():
    seen = []

    def watch(report):
        seen.append(report.fraction)

    p = ss.Parameters(omega=60)
    ss.solve("201", p, progress=watch)  # a solve cannot tell its share: the library says NaN
    ss.continue_branch("201", ss.Parameters.paper(), 52.6, ss.ContinuationOptions(direction="up"), progress=watch)
    ss.sweep(ss.Parameters.paper(), (1.0, 2.0), ss.SweepOptions(points=2, periods=60), progress=watch)
    assert seen, "no progress was reported"
    assert all(isinstance(f, float) and not math.isnan(f) and 0.0 <= f <= 1.0 for f in seen), seen
