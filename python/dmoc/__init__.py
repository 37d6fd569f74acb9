"""dmoc from Python: optimal control of planar multibody systems in descriptor coordinates.

The command line's library (the same reader, validation, solver and outputs) without files:

    import dmoc
    p = dmoc.load("problems/pd-2b.yaml", set={"parameters.m": 5})
    print(p.check())
    r = p.solve(threads=1)
    r.J, r.converged, r.stop_reason, r.history["cost"], r.trajectory["rod.theta"]
    p.simulate(controls=r).J == r.J
    p.reference().J
    d = dmoc.load("problems/ds-1.yaml"); d.solve(method="ipopt").design
    dmoc.batch("study.yaml", jobs=2, out="out/study")

Errors: dmoc.InputError (the command line's exit code 2; .file, .field, .problem) and
dmoc.NumericalError (exit code 1; .stop_reason, .result), both dmoc.Error. A solve releases
the GIL (threads run solves at once) and stops on Ctrl-C with KeyboardInterrupt.
See docs/python.md.
"""

import csv as _csv
import os as _os

from ._dmoc import DesignProblem, DesignResult, Error, InputError, NumericalError, Problem, Result
from ._dmoc import _batch, _load

__all__ = ["load", "batch", "Problem", "Result", "DesignProblem", "DesignResult", "Error",
           "InputError", "NumericalError"]


def _format_value(value):
    """A Python value as the YAML text `--set PATH=VALUE` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_format_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back as the same double
    return str(value)


def _assignments(set):
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{path}={_format_value(value)}" for path, value in set.items()]
    return [str(a) for a in set]


def load(file, set=None):
    """Reads, overrides and validates a problem file, as every dmoc command does first.

    file: a problem file (YAML or JSON), or a design file (top-level `design:`).
    set: overrides by dotted path, as `--set PATH=VALUE` (applied in order): a dict
        {"parameters.m": 5, "control.bounds.u": [-50, 50]} or a list of "PATH=VALUE" strings.
    Returns a Problem, or a DesignProblem for a design file. Raises InputError with the command line's message (file, path, what),
    e.g. a misspelt path with its "did you mean".
    """
    return _load(_os.fspath(file), _assignments(set))


def batch(manifest, jobs=1, out=None, shard=None, verbose=False):
    """Runs `dmoc batch MANIFEST --jobs JOBS --out OUT` and returns results.csv's rows.

    shard: "i/n" runs only shard i of n, as `--shard i/n` (docs/batches.md).
    Each row is a dict keyed by results.csv's header (status, J, ... as strings); a failed job
    is a row with its status, not an exception. The batch resumes like the command line's: a
    re-run on the same `out` skips the jobs already done. It releases the GIL but cannot be
    interrupted (Ctrl-C takes effect when it ends; a re-run resumes). verbose: print its
    progress to stdout. Raises InputError for an invalid manifest or arguments.
    """
    if out is None:
        raise TypeError("batch() needs out=DIR, the directory of results.csv and the jobs")
    out = _os.fspath(out)
    _batch(_os.fspath(manifest), int(jobs), out, "" if shard is None else str(shard), bool(verbose))
    with open(_os.path.join(out, "results.csv"), newline="") as f:
        return list(_csv.DictReader(f))
