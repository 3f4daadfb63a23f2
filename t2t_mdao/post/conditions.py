"""Operating conditions of the exchangers taken from a mission run, for sizing over them.

A run's recorder (``cases.sql``) holds every exchanger's inlet temperatures, flows and
pressures, its duty and the ambient pressure at every collocation node. This module picks the
nodes that matter for a design (the highest pressure ratio a cooling-air fan needed, the
highest duty) and writes them as a table of further operating conditions
(:data:`~t2t_mdao.config.data.CONDITION_COLUMNS`) that ``[hx_sizing.conditions]`` reads, so
that the next sizing serves the mission the last design flew (docs/model.md §7.11).

Functions
---------
mission_conditions
    ``[row, ...]`` of the selected nodes of a run folder.
write_conditions
    The rows as a conditions CSV.
"""

from pathlib import Path

import numpy as np

from t2t_mdao.config.data import CONDITION_COLUMNS
from t2t_mdao.errors import UserInputError
from t2t_mdao.mission.thermal import PUMPING
from t2t_mdao.output import atomic_write_text
from t2t_mdao.post.reports import load_final_case, phase_names

#: What each selection picks in every exchanger that has the series: the node of the
#: series' maximum over the mission; (timeseries name, ODE output) of the series.
SELECTIONS = {"fan_pr_max": ("hx{id}_fan_pr", "hx{id}_fan_pr"),
              "duty_max": ("hx{id}_Q", "hx{id}.Q")}
#: Sides whose stream is dumped overboard, by exchanger (the mission's
#: :data:`~t2t_mdao.mission.thermal.PUMPING`): they must leave at the ambient pressure (the
#: cooling air of HX 1, 2, 3 and 5).
OVERBOARD = {hx_id: tuple(mode == "overboard" for mode in modes)
             for hx_id, modes in PUMPING.items()}


def _ode_node(case, phase, series, value):
    """The ODE evaluation (``rhs_all``, or ``rhs_disc``/``rhs_col`` of a Gauss-Lobatto
    phase) and node at which ``series`` has the timeseries' ``value`` (the timeseries copies
    the ODE's values: they match bit for bit)."""
    for rhs in ("rhs_all", "rhs_disc", "rhs_col"):
        try:
            val = np.asarray(case.get_val(f"traj.{phase}.{rhs}.{series}")).ravel()
        except KeyError:
            continue
        hits = np.flatnonzero(val == value)
        if hits.size:
            return rhs, int(hits[0])
    raise KeyError(f"{phase}: no ODE node of {series} holds its timeseries maximum {value!r}")


def _node_values(case, phase, rhs, name, node, units):
    """One ODE output of a phase, in ``units``, at one node of one of its ODE evaluations."""
    val = np.asarray(case.get_val(f"traj.{phase}.{rhs}.{name}", units=units))
    return val.reshape(val.shape[0], -1)[node]


def mission_conditions(run_dir, select=("fan_pr_max",), hx_ids=None):
    """The exchangers' operating conditions at selected nodes of a mission run.

    Parameters
    ----------
    run_dir : path-like
        A folder written by ``t2t run`` or ``t2t optimize`` of a thermal case.
    select : sequence of str
        Keys of :data:`SELECTIONS`: for each, every exchanger that has its series
        contributes its node of the mission maximum (the fan pressure ratio exists with the
        engineering physics only).
    hx_ids : sequence of str, optional
        The exchangers (default: all that have the series).

    Returns
    -------
    list of dict
        One row per (selection, exchanger), except where the exchanger's "hot" stream
        enters colder than its "cold" one at that node (its heat flows the other way: not an
        operating condition of the design's sides), with the columns of
        :data:`~t2t_mdao.config.data.CONDITION_COLUMNS` plus ``time_s``, ``phase`` and
        ``value`` (the selected series' maximum). Pressures in Pa: the cold side's as it
        reaches the exchanger before its fan (the ram or fan-bleed pressure), and for an
        overboard stream the ambient pressure as its exit pressure.
    """
    unknown = [s for s in select if s not in SELECTIONS]
    if unknown:
        raise UserInputError(f"select {unknown[0]!r} is not known; allowed: "
                             f"{', '.join(SELECTIONS)}")
    case = load_final_case(run_dir)
    phases = phase_names(case)
    if not phases:
        raise UserInputError(f"{run_dir}: the recorder holds no mission phases; allowed: a "
                             f"folder written by `t2t run` or `t2t optimize`")
    ids = list(hx_ids) if hx_ids is not None else list(OVERBOARD)
    rows = []
    for key in select:
        for hx_id in ids:
            series, ode_series = (name.format(id=hx_id) for name in SELECTIONS[key])
            best = None
            for ph in phases:
                try:
                    val = np.asarray(case.get_val(f"traj.{ph}.timeseries.{series}"))
                except KeyError:
                    break
                node = int(np.argmax(val.ravel()))
                if best is None or val.ravel()[node] > best[0]:
                    best = (float(val.ravel()[node]), ph, node)
            if best is None:
                continue  # this exchanger has no such series (no fan, original physics)
            value, ph, node = best
            time = float(np.asarray(case.get_val(f"traj.{ph}.timeseries.time",
                                                 units="s")).ravel()[node])
            rhs, k = _ode_node(case, ph, ode_series, value)
            T, mdot, P = (_node_values(case, ph, rhs, f"hx{hx_id}_{port}", k, units)
                          for port, units in (("T_in", "K"), ("mdot", "kg/s"), ("P_in", "Pa")))
            P_amb = float(_node_values(case, ph, rhs, "P_amb", k, "Pa")[0])
            Q = float(_node_values(case, ph, rhs, f"hx{hx_id}.Q", k, "W")[0])
            if not T[1] > T[0]:
                continue  # heat flows the other way there: not a condition of this design
            row = {"condition": f"{key}_hx{hx_id}", "id": hx_id, "time_s": time,
                   "phase": ph.split(".")[-1], "value": value, "Q_W": abs(Q)}
            for i, side in enumerate(("cold", "hot")):
                row[f"T_{side}_K"] = float(T[i])
                row[f"mdot_{side}_kg_s"] = float(mdot[i])
                row[f"P_{side}_Pa"] = float(P[i])
                row[f"P_exit_{side}_Pa"] = P_amb if OVERBOARD[hx_id][i] else ""
            rows.append(row)
    return rows


def write_conditions(rows, path):
    """Write condition rows (:func:`mission_conditions`) as a conditions CSV, atomically."""
    columns = list(CONDITION_COLUMNS) + ["time_s", "phase", "value"]
    lines = [",".join(columns)]
    for row in rows:
        lines.append(",".join(_cell(row.get(c, "")) for c in columns))
    atomic_write_text(Path(path), "\n".join(lines) + "\n")
    return Path(path)


def _cell(value):
    """A table cell: floats to full precision (``repr``), the rest as text (names, ids:
    no commas)."""
    return repr(value) if isinstance(value, float) else str(value)
