"""Docstrings on every public function, class, method and property of the module, so that
help(stickslip.X) says what X is and does."""

import inspect

import stickslip as ss


def undocumented():
    missing = []
    for name in ss.__all__:
        obj = getattr(ss, name)
        if inspect.ismodule(obj):
            continue
        doc = (getattr(obj, "__doc__", None) or "").strip()
        if not isinstance(obj, type):
            if callable(obj) and not doc:
                missing.append(name)
            continue
        if not doc or doc.startswith("Members:"):  # pybind11's enum docstring without ours
            missing.append(name)
        if hasattr(obj, "__members__"):
            continue  # an enum's values are self-describing
        for key, member in vars(obj).items():
            if key.startswith("_"):
                continue
            d = (member.__doc__ or "").strip()
            # pybind11 writes the signature alone (one line "name(...) -> ...") when no doc was given.
            if not d or (d.startswith(key + "(") and "\n" not in d):
                missing.append(f"{name}.{key}")
    return missing


def test_everything_has_a_docstring():
    assert undocumented() == []


def test_help_of_the_long_runs_is_useful():
    for run in (ss.simulate, ss.sweep, ss.solve, ss.continue_branch, ss.atlas, ss.regions):
        doc = run.__doc__
        assert "ValueError" in doc and "progress" in doc and "KeyboardInterrupt" in doc, run.__name__
        assert "Options()" in doc  # the options' default shown short, not as a field dump
