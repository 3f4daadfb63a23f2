"""Where the shipped case files and data tables live, and readers for the tables.

The tables in ``cases/data/`` are copies of the specification's machine-readable data. They
are installed with the package as ``t2t_mdao.cases`` so that an installed ``t2t`` finds its
defaults; in a source checkout the same folder is used directly.
"""

import csv
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from t2t_mdao.components.constants import DEFAULT_DESIGN_PRESSURE
from t2t_mdao.components.hx.geometry import FIN_DIMENSIONS
from t2t_mdao.components.properties.fluids import FLUIDS
from t2t_mdao.errors import UserInputError

#: The 11 per-HX sizing variables: five fin dimensions per side (mm) and the core length (m).
SIZING_VARIABLES = FIN_DIMENSIONS + ("L",)


def cases_dir():
    """Folder of the shipped case files (``cases/``)."""
    return Path(str(resources.files("t2t_mdao.cases")))


def data_path(name):
    """Path of a shipped data table, e.g. ``data_path('hx_design_points.csv')``."""
    return cases_dir() / "data" / name


def _read_csv(path):
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"data file '{path}' does not exist")
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise UserInputError(f"{path}: no rows")
    return rows


def _number(row, key, path, where, positive=False):
    raw = row.get(key)
    if raw is None:
        raise UserInputError(f"{path}: column {key} is missing; it is required")
    try:
        value = float(raw)
    except ValueError:
        raise UserInputError(f"{path}: {where} {key} = {raw!r} is not a number") from None
    if not math.isfinite(value):
        raise UserInputError(f"{path}: {where} {key} = {raw!r} is not finite")
    if positive and value <= 0.0:
        raise UserInputError(f"{path}: {where} {key} = {raw} is out of range; allowed {key} > 0")
    return value


@dataclass
class DesignPoint:
    """Design point of one heat exchanger (docs/model.md §7.1). Side 0 cold, side 1 hot."""

    id: str
    name: str
    subsystem: str
    fluids: tuple
    T_in: np.ndarray  # K
    mdot: np.ndarray  # kg/s
    Q: float  # W
    P: np.ndarray = field(default_factory=lambda: np.full(2, DEFAULT_DESIGN_PRESSURE))  # Pa


def read_design_points(path=None, gas_pressure=DEFAULT_DESIGN_PRESSURE, pressures=None):
    """Read and check the HX design-point table.

    Parameters
    ----------
    path : path-like, optional
        CSV with the columns of ``hx_design_points.csv``; the shipped table by default.
    gas_pressure : float
        Pressure of gas streams, Pa (liquids are incompressible here).
    pressures : dict, optional
        ``{id: [P_cold, P_hot]}`` overrides, Pa.

    Returns
    -------
    dict of DesignPoint, keyed by id (str), in file order.
    """
    path = Path(path) if path is not None else data_path("hx_design_points.csv")
    points = {}
    for row in _read_csv(path):
        hx_id = str(row.get("id", "")).strip()
        where = f"hx {hx_id}:"
        if not hx_id:
            raise UserInputError(f"{path}: a row has an empty id")
        if hx_id in points:
            raise UserInputError(f"{path}: hx id {hx_id} appears twice; ids must be unique")
        fluids = []
        for side in ("cold", "hot"):
            name = str(row.get(f"{side}_fluid", "")).strip().lower()
            if name not in FLUIDS:
                raise UserInputError(f"{path}: {where} {side}_fluid = {name!r} is unknown; "
                                     f"allowed: {', '.join(FLUIDS)}")
            fluids.append(name)
        T_in = np.array(
            [_number(row, f"T_{s}_K", path, where, positive=True) for s in ("cold", "hot")]
        )
        mdot = np.array([_number(row, f"mdot_{s}_kg_s", path, where, positive=True)
                         for s in ("cold", "hot")])
        Q = _number(row, "Q_design_W", path, where, positive=True)
        for side, name, T in zip(("cold", "hot"), fluids, T_in):
            fl = FLUIDS[name]
            if not fl.T_min <= T <= fl.T_max:
                raise UserInputError(f"{path}: {where} T_{side}_K = {T:g} is outside the {name} "
                                     f"property range; allowed {fl.T_min:g} <= T_{side}_K <= "
                                     f"{fl.T_max:g}")
        if T_in[1] <= T_in[0]:
            raise UserInputError(f"{path}: {where} T_hot_K = {T_in[1]:g} must exceed "
                                 f"T_cold_K = {T_in[0]:g}")
        P = np.array(
            [gas_pressure if FLUIDS[f].is_gas else DEFAULT_DESIGN_PRESSURE for f in fluids]
        )
        if pressures and hx_id in pressures:
            P = np.asarray(pressures[hx_id], dtype=float)
        points[hx_id] = DesignPoint(id=hx_id, name=str(row.get("name", f"HX {hx_id}")).strip(),
                                    subsystem=str(row.get("subsystem", "")).strip(),
                                    fluids=tuple(fluids), T_in=T_in, mdot=mdot, Q=Q, P=P)
    return points


@dataclass
class SizingBounds:
    """Bounds and start point of the 11 sizing variables (mm for fins, m for L) and of dP."""

    lower: dict
    upper: dict
    start: dict
    units: dict
    dP: tuple
    mission: dict = field(default_factory=dict)  # {objective: {var: (lo, hi)}}


def read_bounds(path=None):
    """Read and check ``hx_bounds.csv`` (docs/model.md §9 and §10.2)."""
    path = Path(path) if path is not None else data_path("hx_bounds.csv")
    rows = {r["variable"].strip(): r for r in _read_csv(path)}
    lower, upper, start, units, mission = {}, {}, {}, {}, {"fuel": {}, "exergy": {}}
    for var in SIZING_VARIABLES:
        if var not in rows:
            raise UserInputError(f"{path}: row for variable {var} is missing; required rows: "
                                 f"{', '.join(SIZING_VARIABLES + ('dP',))}")
        r = rows[var]
        where = f"variable {var}:"
        lo = _number(r, "lower", path, where, positive=True)
        hi = _number(r, "upper", path, where, positive=True)
        st = _number(r, "local_start", path, where, positive=True)
        if lo >= hi:
            raise UserInputError(f"{path}: {where} lower = {lo:g} must be below upper = {hi:g}")
        if not lo <= st <= hi:
            raise UserInputError(f"{path}: {where} local_start = {st:g} is outside the bounds; "
                                 f"allowed {lo:g} <= local_start <= {hi:g}")
        lower[var], upper[var], start[var] = lo, hi, st
        units[var] = r.get("units", "").strip() or ("m" if var == "L" else "mm")
        for obj in ("fuel", "exergy"):
            lo_m, hi_m = r.get(f"mission_{obj}_lower", ""), r.get(f"mission_{obj}_upper", "")
            if lo_m and hi_m:
                mission[obj][var] = (float(lo_m), float(hi_m))
    if "dP" not in rows:
        raise UserInputError(f"{path}: row for variable dP is missing")
    dP = (_number(rows["dP"], "lower", path, "variable dP:"),
          _number(rows["dP"], "upper", path, "variable dP:", positive=True))
    if not 0.0 <= dP[0] < dP[1]:
        raise UserInputError(f"{path}: variable dP: bounds must satisfy 0 <= lower < upper")
    return SizingBounds(lower=lower, upper=upper, start=start, units=units, dP=dP, mission=mission)


def read_jp8_surrogate(path=None, thermo_path=None):
    """The JP-8 surrogate of docs/model.md §8 with its formation enthalpies and heat capacities.

    Returns
    -------
    SurrogateFuel
    """
    from t2t_mdao.components.exergy.fuel_exergy import SurrogateFuel

    rows = _read_csv(path or data_path("jp8_surrogate.csv"))
    thermo = {
        r["compound"]: r for r in _read_csv(thermo_path or data_path("jp8_surrogate_thermo.csv"))
    }
    for r in rows:
        if r["compound"] not in thermo:
            raise UserInputError(f"jp8 surrogate: no formation enthalpy for {r['compound']} in "
                                 f"jp8_surrogate_thermo.csv")
        r.update(thermo[r["compound"]])
    return SurrogateFuel(rows)
