"""kfvs from Python: the solver's runs as numpy arrays and their summary.

Three functions, each the command of the same name read exactly as the
command line reads it (so its values, defaults and messages are the CLI's):

- ``riemann(**flags)``: ``kfvs riemann`` (a 1D shock tube, every method
  against the exact solution);
- ``run(scene, **flags)``: ``kfvs run SCENE`` (a scene file, 1D or 2D; the
  flags override the file);
- ``exact(x=None, t=None, **flags)``: the exact Riemann solution of the
  problem ``riemann(**flags)`` sets up, at the points ``x`` (default: its cell
  centres) and time ``t`` (default: its ``t_end``).

A keyword is the flag with ``_`` for ``-`` (``t_end=0.1`` is
``--t-end 0.1``); ``None`` leaves it to the file, the case or the default. A
value is what the flag takes: a number, a string, ``True``/``False``, a
sequence for a comma list (``left=(1, 0, 1)``, ``flux=["kaniel",
"maxwell"]``, ``order=(1, 2)``) and a sequence of sequences for
``particle_regions``. Runs are in memory; with ``out=FOLDER`` they also write
every file the CLI writes there.

``riemann`` and ``run`` return a dict:

- ``summary``: the content of ``summary.json`` (a dict);
- ``methods``: method name (``kaniel``, ``kaniel-o2``, ``kaniel-particles``
  ...) -> a dict of that method's last state, numpy arrays ``rho, u, p, T``
  (2D: ``rho, u, v, p, T`` of shape ``(ny, nx)``, ``[j, i]`` the cell at
  ``(x[i], y[j])``; 1D: ``x`` too), and its record of ``summary["runs"]``
  (``l1``, ``status``, ``steps``, ``totals_change`` ...);
- ``x`` (and ``y`` in 2D): the cell centres;
- ``exact`` (1D): the exact solution on the cells, ``x, rho, u, p, T``.

A run of one method is also that method: its entries are at the top level
too, so ``riemann(flux="kaniel")["l1"]["rho"]`` is its L1 error of density.

A bad value raises ``ValueError`` with the message ``kfvs`` prints after
``error:``; an unknown keyword raises ``TypeError``; what the CLI prints as a
warning, and a run that stopped on a non-physical state (the CLI's exit 3;
its method's ``status`` is ``failed``), are ``RuntimeWarning``.
"""

import json
import os
import warnings

import numpy as np

from . import _kfvs

__all__ = ["riemann", "run", "exact"]


def _word(value):
    """A keyword's value as the text of its flag."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        items = list(value)
        if items and all(isinstance(i, (list, tuple, np.ndarray)) for i in items):
            return ";".join(_word(i) for i in items)
        return ",".join(_word(i) for i in items)
    return str(value)


def _argv(command, function, head, flags):
    """The command line ``kfvs COMMAND HEAD --flag=value ...`` of ``flags``."""
    given = {key: value for key, value in flags.items() if value is not None}
    _kfvs.check_keywords(command, function, list(given))
    words = [f"--{key.replace('_', '-')}={_word(value)}" for key, value in given.items()]
    return ["kfvs", command, *head, *words]


def _run(argv, files):
    raw = _kfvs.run_argv(argv, files)
    summary = json.loads(raw["summary"])
    states = raw["states"]
    methods = {r["method"]: {**states[r["method"]], **r} for r in summary["runs"]}
    result = {"summary": summary, "methods": methods}
    for key in ("x", "y", "exact"):
        if key in raw:
            result[key] = raw[key]
    if len(methods) == 1:
        result.update(next(iter(methods.values())))
    for warning in raw["warnings"]:
        warnings.warn(warning, RuntimeWarning, stacklevel=3)
    return result


def riemann(**flags):
    """``kfvs riemann`` with ``flags`` (see the module's doc and, below, the CLI's help)."""
    return _run(_argv("riemann", "riemann", [], flags), flags.get("out") is not None)


def run(scene, **flags):
    """``kfvs run SCENE`` with ``flags`` overriding the file (see the module's doc)."""
    argv = _argv("run", "run", [os.fspath(scene)], flags)
    return _run(argv, flags.get("out") is not None)


def exact(x=None, t=None, **flags):
    """The exact solution of ``riemann(**flags)``'s problem at ``x`` and ``t``:
    a dict of arrays ``x, rho, u, p, T`` (``T = p/rho``)."""
    argv = _argv("riemann", "exact", [], flags)
    if x is not None:
        x = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
    return _kfvs.exact_argv(argv, x, None if t is None else float(t))


riemann.__doc__ += "\n" + _kfvs.help("riemann")
run.__doc__ += "\n" + _kfvs.help("run")
