"""A run folder as data: :func:`load_run` and the :class:`RunResults` it returns.

A folder written by ``t2t run`` or ``t2t optimize`` holds ``summary.json``, the problem
recorder ``cases.sql`` (its case ``final``: every output of the solved mission) and, after
an optimization, ``optimization.json`` and the driver recorder. :func:`load_run` reads the
JSON files at once (checked as ``t2t report`` checks them) and opens the recorder on the
first use of a timeseries, so that a folder's summary can be read without it::

    run = load_run("reports/baseline")
    run.summary["fuel_total_kg"]                  # kg
    t, T, units = run.timeseries("T_tank", units="degC")
    run.names()                                   # every recorded timeseries
    df = run.to_dataframe(["h", "mach", "T_tank"])  # with pandas

Timeseries
----------
:meth:`RunResults.timeseries` concatenates the phases in flight order, every recorded node
of each. Every phase's timeseries holds both of its end nodes, so the node where one phase
ends and the next begins appears twice, once for each phase, at the same time (dymos'
timeseries also repeat the node shared by two consecutive collocation segments of a phase):
**the duplicates are kept**. The time is therefore non-decreasing (not increasing), and at a
phase boundary the two values may differ where a quantity jumps between phases (a control
or duty-cycle step); a trapezoidal integral over the concatenation is still exact (a
zero-length interval adds nothing). :meth:`RunResults.node_phases` names the phase of every
node, to select a phase or drop a boundary's first or second copy (``np.diff(time) > 0``
keeps one node per time).
"""

import difflib
from pathlib import Path
from typing import NamedTuple

import numpy as np

from t2t_mdao.errors import UserInputError
from t2t_mdao.output import read_json_object
from t2t_mdao.post.reports import (
    OPTIMIZATION_WHAT,
    load_final_case,
    load_summary,
    phase_names,
    timeseries,
)

#: A copy of the case a run folder may hold (the case's validated data as JSON).
CASE_FILE = "case.json"
#: What a run folder is, for messages.
RUN_WHAT = "a folder written by `t2t run` or `t2t optimize`"


class Timeseries(NamedTuple):
    """One mission timeseries, every phase concatenated in flight order.

    Attributes
    ----------
    time : numpy.ndarray
        Mission time of every node, s, shape ``(n,)``; non-decreasing (a phase boundary's
        node appears twice, see :mod:`t2t_mdao.post.results`).
    values : numpy.ndarray
        The values at those nodes in ``units``: shape ``(n,)`` for a scalar series,
        ``(n, k)`` for one of ``k`` columns (e.g. an exchanger's cold and hot outlets).
    units : str or None
        Units of ``values`` (None: dimensionless).
    """

    time: np.ndarray
    values: np.ndarray
    units: str | None


class Peak(NamedTuple):
    """The largest (or smallest) value of a timeseries over the mission and where it occurs.

    Attributes
    ----------
    value : float
        The maximum (minimum), in ``units``.
    time : float
        Mission time of that extreme, s (the first node that attains it).
    phase : str
        The phase holding that node.
    units : str or None
    """

    value: float
    time: float
    phase: str
    units: str | None


class UnknownTimeseriesError(UserInputError, KeyError):
    """A timeseries name a run did not record: a ``KeyError`` with a one-line message
    (also a :class:`~t2t_mdao.errors.UserInputError`)."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


def close_matches(name, names, n=6):
    """Names of ``names`` close to ``name``: containing it (case-insensitive), then similar
    spellings (:func:`difflib.get_close_matches`)."""
    low = name.lower()
    found = [m for m in names if low and low in m.lower()]
    found += [m for m in difflib.get_close_matches(name, names, n=n, cutoff=0.6)
              if m not in found]
    return found[:n]


class RunResults:
    """The results of a run folder (made by :func:`load_run`).

    Attributes
    ----------
    path : pathlib.Path
        The folder.
    summary : dict
        ``summary.json`` (checked as ``t2t report`` checks it).
    optimization : dict or None
        ``optimization.json`` of a ``t2t optimize`` folder, None for a ``t2t run`` folder.
    case : dict or None
        The case as it was run, when the folder holds a copy (``case.json``: the validated
        sections of the case file). Folders written by ``t2t run`` and ``t2t optimize`` so
        far hold none: what they store of the case is its name (:attr:`case_name`), the
        exchanger model (``summary["hx_model"]``), the fuel-exergy model
        (``summary["fuel_exergy"]["model"]``) and the dead state (``summary["dead_state"]``);
        the case itself is then None.
    case_name : str
        ``summary["case"]``.
    """

    def __init__(self, path, summary, optimization=None, case=None):
        self.path = Path(path)
        self.summary = summary
        self.optimization = optimization
        self.case = case
        self.case_name = summary["case"]
        self._final = None
        self._phases = None
        self._meta = None

    def __repr__(self):
        kind = "optimize" if self.optimization is not None else "run"
        return f"<RunResults {kind} {self.case_name!r} at {str(self.path)!r}>"

    # ---- the recorder ---------------------------------------------------------------------
    @property
    def final_case(self):
        """The recorder's ``final`` case (an OpenMDAO ``Case``: every output of the solved
        mission), opened on first use."""
        if self._final is None:
            self._final = load_final_case(self.path)
        return self._final

    @property
    def phases(self):
        """Names of the mission's phases in flight order (by their start time), a tuple."""
        if self._phases is None:
            case = self.final_case
            names = phase_names(case)
            start = {ph: float(case.get_val(f"traj.{ph}.timeseries.time", units="s").ravel()[0])
                     for ph in names}
            self._phases = tuple(sorted(names, key=lambda ph: (start[ph], ph)))
        return self._phases

    def _metadata(self):
        """``{phase: {timeseries name: (units, shape)}}`` of the recorded timeseries."""
        if self._meta is None:
            meta = self.final_case.get_io_metadata(iotypes="output",
                                                   metadata_keys=["units", "shape"],
                                                   includes="traj.*.timeseries.*")
            out = {ph: {} for ph in self.phases}
            for m in meta.values():
                parts = m["prom_name"].split(".")
                if len(parts) == 4 and parts[0] == "traj" and parts[2] == "timeseries" \
                        and parts[1] in out:
                    out[parts[1]][parts[3]] = (m["units"], tuple(m["shape"]))
            self._meta = out
        return self._meta

    def names(self):
        """Sorted names of the timeseries recorded in every phase (``time`` among them)."""
        per_phase = [set(v) for v in self._metadata().values()]
        return sorted(set.intersection(*per_phase)) if per_phase else []

    def units(self, name):
        """The recorded units of a timeseries (None: dimensionless)."""
        return self._lookup(name)[0]

    def _lookup(self, name):
        meta = self._metadata()
        where = [ph for ph in self.phases if name in meta[ph]]
        if len(where) == len(self.phases) and where:
            return meta[where[0]][name]
        if where:
            raise UnknownTimeseriesError(
                f"timeseries {name!r} is recorded in phases {', '.join(where)} only, not in "
                f"every phase of {self.path}")
        near = close_matches(name, self.names())
        hint = f"close matches: {', '.join(near)}" if near else "no close match"
        raise UnknownTimeseriesError(
            f"no timeseries {name!r} in {self.path / 'cases.sql'} ({hint}; "
            f"RunResults.names() lists all {len(self.names())})")

    # ---- timeseries -----------------------------------------------------------------------
    def timeseries(self, name, units=None):
        """A timeseries over the whole mission, the phases concatenated in flight order.

        Parameters
        ----------
        name : str
            The timeseries' name in every phase (``traj.<phase>.timeseries.<name>``), e.g.
            ``"T_tank"``, ``"h"``, ``"hx1_T_out"`` (see :meth:`names`).
        units : str, optional
            Units of the returned values (default: the recorded ones), e.g. ``"degC"``.

        Returns
        -------
        Timeseries
            ``(time s, values, units)``; each phase boundary's node is kept twice (see
            :mod:`t2t_mdao.post.results`).

        Raises
        ------
        UnknownTimeseriesError
            A ``KeyError`` naming ``name`` and its close matches, when it was not recorded.
        UserInputError
            ``units`` unknown or not convertible from the recorded ones.
        """
        recorded, shape = self._lookup(name)
        try:
            t, y = timeseries(self.final_case, name, units, list(self.phases))
        except (TypeError, ValueError) as exc:
            given = f"recorded in {recorded}" if recorded else "dimensionless"
            raise UserInputError(f"timeseries {name!r} ({given}) cannot be given in units "
                                 f"{units!r}: {' '.join(str(exc).split())}") from None
        if len(shape) <= 1 or int(np.prod(shape[1:])) == 1:
            y = y[:, 0]
        else:
            y = y.reshape((len(t),) + tuple(shape[1:]))
        return Timeseries(t, y, units if units is not None else recorded)

    def node_phases(self):
        """The phase of every node of a concatenated timeseries (a string array, ``(n,)``)."""
        case = self.final_case
        return np.concatenate([
            np.full(case.get_val(f"traj.{ph}.timeseries.time").size, ph, dtype=object)
            for ph in self.phases])

    def peak(self, name, units=None, column=None, lowest=False):
        """The mission maximum of a timeseries and where it occurs (:class:`Peak`).

        Parameters
        ----------
        name, units : str
            As for :meth:`timeseries`.
        column : int, optional
            The column of a series of several (e.g. ``0``: an exchanger's cold side); such a
            series needs it.
        lowest : bool
            The minimum instead.
        """
        t, y, u = self.timeseries(name, units)
        if y.ndim > 1:
            if column is None:
                raise UserInputError(f"timeseries {name!r} has {y.shape[1]} columns: give "
                                     f"the column of its peak (0..{y.shape[1] - 1})")
            y = y[:, column]
        k = int(np.argmin(y) if lowest else np.argmax(y))
        return Peak(float(y[k]), float(t[k]), str(self.node_phases()[k]), u)

    def to_dataframe(self, names=None):
        """The timeseries as a ``pandas.DataFrame``, one row per node (pandas required).

        Parameters
        ----------
        names : sequence of str, optional
            The timeseries (default: every one of :meth:`names`).

        Returns
        -------
        pandas.DataFrame
            Columns ``time`` (s), ``phase`` and one per timeseries in its recorded units
            (``name[k]`` for column ``k`` of a series of several); ``df.attrs["units"]``
            maps every column to its units. Phase-boundary nodes appear twice, as in
            :meth:`timeseries`.
        """
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("RunResults.to_dataframe needs pandas, which t2t-mdao does not "
                              "install: `pip install pandas` (RunResults.timeseries gives "
                              "the same data as numpy arrays)") from None
        names = [n for n in self.names() if n != "time"] if names is None else list(names)
        columns = {"time": None, "phase": self.node_phases()}
        units = {"time": "s", "phase": None}
        for name in names:
            t, y, u = self.timeseries(name)
            if columns["time"] is None:
                columns["time"] = t
            if y.ndim == 1:
                columns[name], units[name] = y, u
            else:
                for k, col in enumerate(y.reshape(len(t), -1).T):
                    columns[f"{name}[{k}]"], units[f"{name}[{k}]"] = col, u
        if columns["time"] is None:
            columns["time"] = self.timeseries("time", "s").values
        df = pd.DataFrame(columns)
        df.attrs["units"] = units
        return df


def load_run(run_dir):
    """The results of a folder written by ``t2t run`` or ``t2t optimize``.

    Parameters
    ----------
    run_dir : path-like

    Returns
    -------
    RunResults
        ``.summary``, ``.optimization``, ``.case``, ``.phases``, ``.timeseries(name,
        units=None)``, ``.names()``, ``.peak(name)``, ``.to_dataframe()``. The JSON files
        are read now, the recorder ``cases.sql`` on the first use of a timeseries.

    Raises
    ------
    UserInputError
        ``run_dir`` is not a folder, or its ``summary.json`` (or ``optimization.json``,
        ``case.json``) is missing, unreadable or malformed (one line naming the file).
    """
    path = Path(run_dir)
    if not path.is_dir():
        raise UserInputError(f"'{path}' is not a folder; allowed: {RUN_WHAT}")
    summary = load_summary(path)
    opt_path = path / "optimization.json"
    optimization = (read_json_object(opt_path, OPTIMIZATION_WHAT) if opt_path.is_file()
                    else None)
    case_path = path / CASE_FILE
    case = (read_json_object(case_path, f"the copy of the case of {RUN_WHAT}")
            if case_path.is_file() else None)
    return RunResults(path, summary, optimization, case)
