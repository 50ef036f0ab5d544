"""stickslip: stick and non-stick periodic motions of a periodically forced oscillator with dry
friction, after Luo & Gegg (2006).

A mapping structure such as ``(02)^2 01`` (P0 stick, P1 flight above the belt speed, P2 flight
below it; the rightmost map is applied first) compiles to the paper's equations, whose solution
is the orbit's switching points::

    import stickslip as ss
    p = ss.Parameters(omega=1.35)            # the paper's scene with omega = 1.35
    orbit = ss.solve("(02)^2 01", p)          # orbit.ok, orbit.points["x"], orbit.stability
    branch = ss.continue_branch("201", p, 52.6)
    branch.values, branch.x, branch.eigenvalues   # numpy arrays
    atlas = ss.atlas(p, (0.536, 90.33))

Input errors raise ValueError with the library's one-line message (ParseError, a ValueError, for
a structure's text); a computation that finds nothing returns a result that says why. Long runs
release the GIL, take a ``progress`` callback that may return ``"stop"``, and stop on Ctrl-C
(KeyboardInterrupt). ``study(file)`` runs many of them over a grid or a sample of parameters, on
threads or a Dask cluster (docs/studies.md). See docs/python.md.
"""

from ._stickslip import *  # noqa: F401,F403
from ._stickslip import __doc__ as _doc  # noqa: F401
from . import plot  # noqa: F401  (figures with matplotlib in the program's style)
from .studies import StudyError, StudyResult, read_study, study  # noqa: F401  (docs/studies.md)

__all__ = [name for name in dir() if not name.startswith("_")]
