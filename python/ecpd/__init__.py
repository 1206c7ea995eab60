"""ecpd from Python: the robot model's dynamics, closed-loop scenarios, campaigns and tuning.

The numbers come from the same library as the ``ecpd`` command line, on the same inputs:

    import ecpd
    arm = ecpd.Model()                                    # the bundled TALOS right arm
    M = arm.mass_matrix([0, -1, 0, 0, 0, 0, 0])           # numpy, 7×7, kg·m²
    run = ecpd.simulate("scenarios/sim-adaptive-30N.yaml", controller__kd_max=30)
    run.trace["L"], run.summary["peak_energy_J"]          # trace.csv's columns, summary.json
    ecpd.verify("scenarios/thesis-campaign.yaml", out="out/verify")["verdict"]

Bad input raises ValueError with ecpd's message (the file and field named); a numerical
failure (an integrator or Ipopt gave up) raises ecpd.NumericalError, whose ``result`` holds
what was computed. The GIL is released while a scenario, campaign or tuning runs.
"""
import json as _json
import os as _os

from ._ecpd import Model, NumericalError, __version__, git_revision  # noqa: F401
from . import _ecpd

__all__ = ["Model", "NumericalError", "Simulation", "Trace", "simulate", "verify", "tune"]


class Trace(dict):
    """A CSV's columns by name (trace.csv: ``t``, ``q_<joint>``, ..., ``L``, ``P_ext``), each a
    numpy array holding the values the command line writes (10 significant digits)."""

    def to_pandas(self):
        """The columns as a pandas DataFrame (needs pandas)."""
        import pandas
        return pandas.DataFrame(dict(self))


class Simulation:
    """One scenario's run: ``trace`` (trace.csv's columns), ``summary`` (summary.json's content)
    and ``budget`` (budget.csv's columns: V's change per tick and its power-budget terms, J)."""

    def __init__(self, trace, budget, summary):
        self.trace = Trace(trace)
        self.budget = Trace(budget)
        self.summary = summary

    def __repr__(self):
        s = self.summary
        return (f"<ecpd.Simulation {s['scenario']!r}: {len(self.trace['t'])} rows, "
                f"peak L {s['peak_energy_J']:.4g} J, limit {s['energy_limit_J']:g} J>")


def _json_text(value):
    """JSON text (which is YAML) of a value; numpy arrays and scalars as their lists and numbers."""
    def plain(o):
        if hasattr(o, "tolist"):
            return o.tolist()
        raise TypeError(f"{type(o).__name__} is not a number, string, list or dict")
    return _json.dumps(value, allow_nan=False, default=plain)


def _overrides(overrides, fields):
    """`--set` strings from a dict of dotted paths and from keywords (``__`` for ``.``); each
    value is written as JSON, which is YAML."""
    merged = {}
    if overrides is not None:
        if not isinstance(overrides, dict):
            raise ValueError("overrides: expected a dict of dotted.path: value")
        merged.update(overrides)
    merged.update({key.replace("__", "."): value for key, value in fields.items()})
    out = []
    for key, value in merged.items():
        if not isinstance(key, str) or not key:
            raise ValueError(f"overrides: {key!r}: expected a dotted path such as controller.kd_max")
        try:
            text = _json_text(value)
        except (TypeError, ValueError) as e:
            raise ValueError(f"overrides: {key}: {e}") from None
        out.append(f"{key}={text}")
    return out


def _path(value, name):
    if not isinstance(value, (str, _os.PathLike)):
        raise ValueError(f"{name}: expected a file path")
    return _os.fspath(value)


def _optional_path(value, name):
    return None if value is None else _path(value, name)


def simulate(scenario, overrides=None, *, out=None, **fields):
    """Runs one closed-loop scenario, like ``ecpd simulate``.

    scenario: a scenario file (YAML), or a dict with the file's content (relative model paths
    are then relative to the current folder). overrides: a dict ``{"controller.kd_max": 30}``;
    keywords do the same with ``__`` for ``.`` (``controller__kd_max=30``). out: a folder to
    write trace.csv, budget.csv and summary.json into, as the command line does.
    Returns a Simulation; raises NumericalError (``.result`` the Simulation up to the failure)
    when the integrator gave up.
    """
    sets = _overrides(overrides, fields)
    if isinstance(scenario, dict):
        if "name" not in scenario:  # a file's default name is its stem; a dict has none
            scenario = {"name": "scenario", **scenario}
        try:
            text, is_path = _json_text(scenario), False
        except (TypeError, ValueError) as e:
            raise ValueError(f"scenario: not expressible as a scenario file: {e}") from None
    else:
        text, is_path = _path(scenario, "scenario"), True
    trace, budget, summary, failure = _ecpd._simulate(text, is_path, sets, _optional_path(out, "out"))
    result = Simulation(trace, budget, _json.loads(summary))
    if failure:
        error = NumericalError(f"{failure} (the trace up to t = {result.trace['t'][-1]:g} s is kept)")
        error.result = result
        raise error
    return result


def verify(campaign, out=None, overrides=None, *, threads=0, **fields):
    """Runs a campaign and checks every property, like ``ecpd verify``; returns
    verification.json's content (a dict). out: a folder to write verification.json,
    report.html and one folder per scenario into. overrides and keywords apply to every
    scenario, as ``--set``. threads: 0 = one per core (the result is the same for any number).
    Raises NumericalError (``.result`` the dict) when an integrator gave up somewhere."""
    sets = _overrides(overrides, fields)
    text, numerical_failure = _ecpd._verify(_path(campaign, "campaign"), sets, _optional_path(out, "out"), int(threads))
    result = _json.loads(text)
    if numerical_failure:
        error = NumericalError("an integrator gave up in at least one scenario (see its summary)")
        error.result = result
        raise error
    return result


def tune(tuning, out=None, *, threads=0):
    """Tunes the law's parameters with Ipopt on a tuning file, then re-verifies, like
    ``ecpd tune``; returns tuning.json's content (a dict). out: a folder for tuned.yaml,
    tuning.json, report.html and the re-verification, as the command line writes them. Raises NumericalError (``.result`` the dict) when Ipopt did not succeed or the
    re-verification failed numerically."""
    text, failure = _ecpd._tune(_path(tuning, "tuning"), _optional_path(out, "out"), int(threads))
    result = _json.loads(text)
    if failure:
        error = NumericalError(failure)
        error.result = result
        raise error
    return result


def falsify(spec, out, *, runs=None, seed=None, resume=False, threads=0):
    """Samples a class of pushes and searches for the worst, like ``ecpd falsify SPEC --out OUT``;
    returns falsification.json's content (a dict). out: the folder for falsification.json,
    runs.sqlite, report.html and the counterexamples (required: runs.sqlite records every
    finished run, and resume=True completes an interrupted falsification from it). runs and
    seed override the spec's sampling.runs and sampling.seed, as --runs and --seed do."""
    text = _ecpd._falsify(_path(spec, "spec"), _path(out, "out"), None if runs is None else int(runs),
                          None if seed is None else int(seed), bool(resume), int(threads))
    return _json.loads(text)
