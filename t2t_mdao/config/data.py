"""Where the shipped case files and data tables live, and readers for the tables.

The tables in ``cases/data/`` are copies of the specification's machine-readable data. They
are installed with the package as ``t2t_mdao.cases`` so that an installed ``t2t`` finds its
defaults; in a source checkout the same folder is used directly.

Every reader checks what it reads (:func:`read_csv` for any table; every number finite and
inside its physical range with :func:`~t2t_mdao.config.casefile.check_number`) and reports a
problem as a one-line :class:`~t2t_mdao.errors.UserInputError` naming the file, the row (or
its id) and the column.
"""

import csv
import json
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Optional

import numpy as np

from t2t_mdao.components.constants import DEFAULT_DESIGN_PRESSURE
from t2t_mdao.components.hx.geometry import DESIGN_RANGES, FIN_DIMENSIONS
from t2t_mdao.components.parameters import number_text
from t2t_mdao.components.properties.fluids import FLUIDS
from t2t_mdao.config.casefile import (
    Field,
    check_number,
    check_readable,
    one_line,
    unicode_error_text,
)
from t2t_mdao.errors import UserInputError

#: The 11 per-HX sizing variables: five fin dimensions per side (mm) and the core length (m).
SIZING_VARIABLES = FIN_DIMENSIONS + ("L",)


def cases_dir():
    """Folder of the shipped case files (``cases/``)."""
    return Path(str(resources.files("t2t_mdao.cases")))


def data_path(name):
    """Path of a shipped data table, e.g. ``data_path('hx_design_points.csv')``."""
    return cases_dir() / "data" / name


def read_csv(path, required=()):
    """The rows of a CSV table; every failure is a one-line :class:`UserInputError` naming
    the file.

    Parameters
    ----------
    path : path-like
        The table: UTF-8 text (a byte-order mark is allowed), a header row, data rows.
    required : sequence of str
        Columns the table must have.

    Returns
    -------
    list of dict
        One ``{column: cell}`` per data row, cells stripped of surrounding blanks, ``""``
        for a cell a short row lacks. Blank lines are skipped; messages number the data rows
        from 1 (``row 1`` is the line after the header).
    """
    path = Path(path)
    check_readable(path, "data file")
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            table = [cells for cells in csv.reader(fh) if any(c.strip() for c in cells)]
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{path}: is not UTF-8 text ({unicode_error_text(exc)})") from None
    except csv.Error as exc:
        raise UserInputError(f"{path}: malformed CSV ({one_line(exc)})") from None
    except OSError as exc:
        raise UserInputError(f"{path}: cannot be read ({one_line(exc.strerror or exc)})") \
            from None
    if not table:
        raise UserInputError(f"{path}: no rows (the file is empty; expected a header row "
                             f"and data rows)")
    for k, cells in enumerate(table):
        broken = next((c for c in cells if "\n" in c or "\r" in c), None)
        if broken is not None:  # a quoted cell over several lines: no table of ours has one
            raise UserInputError(f"{path}: {f'row {k}' if k else 'the header'} has a line "
                                 f"break inside the cell {broken!r}")
    header = [c.strip() for c in table[0]]
    for k, name in enumerate(header, start=1):
        if not name:
            raise UserInputError(f"{path}: column {k} of the header has no name")
        if header.count(name) > 1:
            raise UserInputError(f"{path}: column {name} appears twice in the header")
    missing = [c for c in required if c not in header]
    if missing:
        raise UserInputError(f"{path}: column {missing[0]} is missing; required: "
                             f"{', '.join(required)}")
    rows = []
    for k, cells in enumerate(table[1:], start=1):
        cells = [c.strip() for c in cells]
        if any(cells[len(header):]):
            raise UserInputError(f"{path}: row {k} has {len(cells)} cells, more than the "
                                 f"{len(header)} columns of the header")
        rows.append(dict(zip(header, cells + [""] * (len(header) - len(cells)))))
    if not rows:
        raise UserInputError(f"{path}: no rows (a header only)")
    return rows


def _positive(row, key, where, hi):
    """A number of a table row, ``0 < value <= hi``."""
    value = check_number(row[key], key, where)
    if value <= 0.0:
        raise UserInputError(f"{where}{key} = {row[key]} is out of range; allowed {key} > 0")
    return check_number(row[key], key, where, 0.0, hi, lo_open=True)


#: Columns of the design-point table (``name`` and ``subsystem`` are optional).
DESIGN_POINT_COLUMNS = ("id", "cold_fluid", "T_cold_K", "mdot_cold_kg_s", "hot_fluid",
                        "T_hot_K", "mdot_hot_kg_s", "Q_design_W")
#: Upper ends of the design-point flows (kg/s) and duty (W): the exchangers' streams are
#: 0.7-14 kg/s and their duties 30-130 kW; 1,000 kg/s is the whole airflow of a large
#: turbofan and 100 MW beyond an aircraft's total heat load. (Temperatures are bounded by
#: each fluid's property range.)
MDOT_MAX = 1.0e3
Q_MAX = 1.0e8
#: Range of a design flight condition: altitude (ft) and Mach number
#: (``[hx_sizing.flight_condition]`` and the design-point table's optional columns).
FLIGHT_ALTITUDE_FT = (0.0, 60000.0)
FLIGHT_MACH = (0.0, 2.0)
#: Largest pressure drop of a stream, Pa (10 bar): above the design pressure of every stream
#: of the exchangers (1-4 bar); the upper end of every pressure-drop bound.
DP_MAX_PA = 1.0e6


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
    #: pressure each side must leave at, Pa (NaN: none; ambient for cooling air sized at a
    #: flight condition, ``[hx_sizing.flight_condition]``)
    P_exit: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    #: which operating condition of the exchanger this is: ``"design"`` (the design-point
    #: table) or the name of a further condition (``[hx_sizing.conditions]``)
    condition: str = "design"
    #: ``(altitude_ft, mach)`` of the design point's own flight condition (the table's
    #: optional columns), or None for the case's ``[hx_sizing.flight_condition]``
    flight: Optional[tuple] = None
    #: further operating conditions the core this point sizes must also serve (rated on
    #: that core: ``[hx_sizing.conditions]``), each a DesignPoint of its own
    conditions: tuple = ()


def _operating_point(row, fluids, where, duty):
    """Inlet temperatures (K), flows (kg/s) and duty (W, column ``duty``) of a table row,
    checked: temperatures inside the fluids' property ranges, the hot inlet above the cold,
    a duty below the largest the inlets allow."""
    T_in = np.array([check_number(row[f"T_{s}_K"], f"T_{s}_K", where)
                     for s in ("cold", "hot")])
    mdot = np.array([_positive(row, f"mdot_{s}_kg_s", where, MDOT_MAX)
                     for s in ("cold", "hot")])
    Q = _positive(row, duty, where, Q_MAX)
    for side, name, T in zip(("cold", "hot"), fluids, T_in):
        fl = FLUIDS[name]
        if not fl.T_min <= T <= fl.T_max:
            raise UserInputError(f"{where}T_{side}_K = {T:g} is outside the {name} "
                                 f"property range; allowed {fl.T_min:g} <= T_{side}_K <= "
                                 f"{fl.T_max:g}")
    if T_in[1] <= T_in[0]:
        raise UserInputError(f"{where}T_hot_K = {T_in[1]:g} must exceed "
                             f"T_cold_K = {T_in[0]:g}")
    # the duty's physical limit: no exchanger transfers more than C_min (T_hot - T_cold)
    cp = np.array([FLUIDS[f].cp(T)[0] for f, T in zip(fluids, T_in)])
    q_max = float((mdot * cp).min() * (T_in[1] - T_in[0]))
    if not Q < q_max:
        raise UserInputError(f"{where}{duty} = {Q:g} is an impossible duty "
                             f"(effectiveness {Q / q_max:.4g}); allowed 0 < {duty} < "
                             f"{q_max:.6g} for these inlet temperatures and flows")
    return T_in, mdot, Q


def _flight_columns(row, where):
    """``(altitude_ft, mach)`` of a design-point row's optional columns, None when both are
    blank or absent."""
    cells = [row.get("altitude_ft", ""), row.get("mach", "")]
    if not any(cells):
        return None
    if not all(cells):
        missing = ("altitude_ft", "mach")[cells.index("")]
        raise UserInputError(f"{where}{missing} is empty; allowed: altitude_ft and mach both "
                             f"given (the design point's flight condition) or both blank")
    return (check_number(cells[0], "altitude_ft", where, *FLIGHT_ALTITUDE_FT),
            check_number(cells[1], "mach", where, *FLIGHT_MACH))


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
    for row in read_csv(path, required=DESIGN_POINT_COLUMNS):
        hx_id = row["id"]
        where = f"{path}: hx {hx_id}: "
        if not hx_id:
            raise UserInputError(f"{path}: a row has an empty id")
        if hx_id in points:
            raise UserInputError(f"{path}: hx id {hx_id} appears twice; ids must be unique")
        fluids = []
        for side in ("cold", "hot"):
            name = row[f"{side}_fluid"].lower()
            if name not in FLUIDS:
                raise UserInputError(f"{where}{side}_fluid = {name!r} is unknown; "
                                     f"allowed: {', '.join(FLUIDS)}")
            fluids.append(name)
        T_in, mdot, Q = _operating_point(row, fluids, where, "Q_design_W")
        P = np.array(
            [gas_pressure if FLUIDS[f].is_gas else DEFAULT_DESIGN_PRESSURE for f in fluids]
        )
        if pressures and hx_id in pressures:
            P = np.asarray(pressures[hx_id], dtype=float)
        points[hx_id] = DesignPoint(id=hx_id, name=row.get("name") or f"HX {hx_id}",
                                    subsystem=row.get("subsystem", ""),
                                    fluids=tuple(fluids), T_in=T_in, mdot=mdot, Q=Q, P=P,
                                    flight=_flight_columns(row, where))
    return points


#: Columns of a table of further operating conditions (``[hx_sizing.conditions]``);
#: ``P_exit_<side>_Pa`` may be blank (a stream with no exit pressure to meet), ``time_s``
#: (where in a mission the condition was taken) is optional.
CONDITION_COLUMNS = ("condition", "id", "T_cold_K", "mdot_cold_kg_s", "P_cold_Pa",
                     "P_exit_cold_Pa", "T_hot_K", "mdot_hot_kg_s", "P_hot_Pa", "P_exit_hot_Pa",
                     "Q_W")


def read_conditions(path, points, pressure_range=(1.0e3, 1.0e7)):
    """Read and check a table of further operating conditions of the exchangers.

    Each row is one exchanger (``id``, a design point of ``points``, whose fluids it keeps)
    at one named ``condition``: inlet temperatures, flows and pressures of both streams, the
    pressure a stream must leave at (``P_exit_<side>_Pa``: ambient for cooling air dumped
    overboard; blank for none) and the duty ``Q_W`` the core must deliver there
    (docs/model.md §7.11, sizing over several conditions).

    Parameters
    ----------
    path : path-like
    points : dict of DesignPoint
        The design points, for the ids and fluids.
    pressure_range : (float, float)
        Allowed inlet pressures, Pa.

    Returns
    -------
    dict
        ``{id: [DesignPoint, ...]}`` in file order, ``DesignPoint.condition`` the row's name.
    """
    path = Path(path)
    out = {}
    lo, hi = pressure_range
    for row in read_csv(path, required=CONDITION_COLUMNS):
        hx_id, name = row["id"], row["condition"]
        where = f"{path}: condition {name!r}, hx {hx_id}: "
        if hx_id not in points:
            raise UserInputError(f"{where}id {hx_id!r} names no exchanger of the design "
                                 f"points; allowed ids: {', '.join(points)}")
        if not name or not name.isidentifier():
            raise UserInputError(f"{where}condition {name!r} is not a name; allowed: letters, "
                                 f"digits and underscores, not starting with a digit")
        if name == "design" or any(c.condition == name for c in out.get(hx_id, [])):
            raise UserInputError(f"{where}condition {name!r} appears twice for this exchanger "
                                 f"(or is the reserved name 'design'); names must be unique")
        dp = points[hx_id]
        T_in, mdot, Q = _operating_point(row, dp.fluids, where, "Q_W")
        P = np.array([check_number(row[f"P_{s}_Pa"], f"P_{s}_Pa", where, lo, hi)
                      for s in ("cold", "hot")])
        P_exit = np.full(2, np.nan)
        for i, side in enumerate(("cold", "hot")):
            key = f"P_exit_{side}_Pa"
            if row[key]:
                # at most the inlet pressure (a fan may raise the inlet: the sizing case
                # checks that a drop is left after it)
                P_exit[i] = check_number(row[key], key, where, 0.0, float(P[i]), lo_open=True)
        out.setdefault(hx_id, []).append(replace(dp, T_in=T_in, mdot=mdot, Q=Q, P=P,
                                                 P_exit=P_exit, condition=name,
                                                 conditions=()))
    return out


@dataclass
class SizingBounds:
    """Bounds and start point of the 11 sizing variables (mm for fins, m for L) and of dP."""

    lower: dict
    upper: dict
    start: dict
    units: dict
    dP: tuple
    mission: dict = field(default_factory=dict)  # {objective: {var: (lo, hi)}}


#: Columns of the bounds table (``units`` and the ``mission_*`` columns are optional).
BOUNDS_COLUMNS = ("variable", "lower", "upper", "local_start")
#: Units of each row of the bounds table.
BOUNDS_UNITS = {**{var: "mm" for var in FIN_DIMENSIONS}, "L": "m", "dP": "Pa"}


def _design_value(row, key, var, where):
    """A bound or start of sizing variable ``var``: a number inside its physical range
    (:data:`~t2t_mdao.components.hx.geometry.DESIGN_RANGES`)."""
    lo, hi = DESIGN_RANGES[var]
    value = check_number(row[key], key, where)
    if not lo <= value <= hi:
        raise UserInputError(f"{where}{key} = {row[key]} is outside the physical range of "
                             f"{var}; allowed {number_text(lo)} <= {var} <= {number_text(hi)} "
                             f"({BOUNDS_UNITS[var]})")
    return value


def read_bounds(path=None):
    """Read and check ``hx_bounds.csv`` (docs/model.md §9 and §10.2).

    Every bound and start lies inside the physical range of its variable
    (:data:`~t2t_mdao.components.hx.geometry.DESIGN_RANGES`; pressure drops
    ``0 <= dP <= DP_MAX_PA``), lower below upper, the start between them; the optional mission
    bounds (``mission_<objective>_lower`` / ``_upper``) are given in pairs.
    """
    path = Path(path) if path is not None else data_path("hx_bounds.csv")
    rows = {}
    for k, r in enumerate(read_csv(path, required=BOUNDS_COLUMNS), start=1):
        var = r["variable"]
        if var not in BOUNDS_UNITS:
            raise UserInputError(f"{path}: row {k} variable = {var!r} is unknown; allowed: "
                                 f"{', '.join(BOUNDS_UNITS)}")
        if var in rows:
            raise UserInputError(f"{path}: variable {var} appears twice")
        units = r.get("units", "")
        if units and units != BOUNDS_UNITS[var]:
            raise UserInputError(f"{path}: variable {var}: units = {units!r} is not allowed; "
                                 f"allowed: {BOUNDS_UNITS[var]!r}")
        rows[var] = r
    lower, upper, start, units, mission = {}, {}, {}, {}, {"fuel": {}, "exergy": {}}
    for var in SIZING_VARIABLES:
        if var not in rows:
            raise UserInputError(f"{path}: row for variable {var} is missing; required rows: "
                                 f"{', '.join(SIZING_VARIABLES + ('dP',))}")
        r = rows[var]
        where = f"{path}: variable {var}: "
        lo = _design_value(r, "lower", var, where)
        hi = _design_value(r, "upper", var, where)
        st = _design_value(r, "local_start", var, where)
        if lo >= hi:
            raise UserInputError(f"{where}lower = {lo:g} must be below upper = {hi:g}")
        if not lo <= st <= hi:
            raise UserInputError(f"{where}local_start = {st:g} is outside the bounds; "
                                 f"allowed {lo:g} <= local_start <= {hi:g}")
        lower[var], upper[var], start[var] = lo, hi, st
        units[var] = BOUNDS_UNITS[var]
        for obj in ("fuel", "exergy"):
            keys = (f"mission_{obj}_lower", f"mission_{obj}_upper")
            given = [bool(r.get(key)) for key in keys]
            if not any(given):
                continue
            if not all(given):
                raise UserInputError(f"{where}{keys[given.index(False)]} is empty; the mission "
                                     f"bounds are given in pairs (or both left empty)")
            lo_m, hi_m = (_design_value(r, key, var, where) for key in keys)
            if lo_m >= hi_m:
                raise UserInputError(f"{where}{keys[0]} = {lo_m:g} must be below "
                                     f"{keys[1]} = {hi_m:g}")
            mission[obj][var] = (lo_m, hi_m)
    if "dP" not in rows:
        raise UserInputError(f"{path}: row for variable dP is missing")
    where = f"{path}: variable dP: "
    dP = tuple(check_number(rows["dP"][key], key, where, 0.0, DP_MAX_PA)
               for key in ("lower", "upper"))
    if not dP[0] < dP[1]:
        raise UserInputError(f"{where}bounds must satisfy 0 <= lower < upper")
    return SizingBounds(lower=lower, upper=upper, start=start, units=units, dP=dP, mission=mission)


def _compounds(path, ranges, required=()):
    """``{compound: row}`` of a surrogate table, every cell of ``ranges`` checked."""
    out = {}
    for k, r in enumerate(read_csv(path, required=("compound",) + tuple(required) +
                                   tuple(ranges)), start=1):
        name = r["compound"]
        if not name:
            raise UserInputError(f"{path}: row {k} compound is empty")
        if name in out:
            raise UserInputError(f"{path}: compound {name} appears twice")
        for col, rng in ranges.items():
            r[col] = check_number(r[col], f"compound {name} {col}", f"{path}: ", **rng)
        out[name] = r
    return out


def read_jp8_surrogate(path=None, thermo_path=None):
    """The JP-8 surrogate of docs/model.md §8 with its formation enthalpies and heat capacities.

    Every number finite and inside its range
    (:data:`~t2t_mdao.components.exergy.fuel_exergy.SURROGATE_RANGES` and ``THERMO_RANGES``),
    the mole fractions summing to 1 (within ``MOLE_FRACTION_SUM_TOL``), every formula
    ``CaHb``, every compound in the formation-data table.

    Returns
    -------
    SurrogateFuel
    """
    from t2t_mdao.components.exergy.fuel_exergy import (
        SURROGATE_RANGES,
        THERMO_RANGES,
        SurrogateFuel,
        check_mole_fractions,
        parse_formula,
    )

    path = Path(path or data_path("jp8_surrogate.csv"))
    thermo_path = Path(thermo_path or data_path("jp8_surrogate_thermo.csv"))
    mixture = _compounds(path, SURROGATE_RANGES, required=("formula",))
    thermo = _compounds(thermo_path, THERMO_RANGES)
    for name, r in mixture.items():
        try:
            parse_formula(r["formula"])
        except ValueError:
            raise UserInputError(f"{path}: compound {name} formula = {r['formula']!r} is not "
                                 f"allowed; expected CaHb (e.g. C12H26)") from None
        if name not in thermo:
            raise UserInputError(f"{thermo_path}: compound {name} (of {path.name}) is missing; "
                                 f"every compound of the surrogate needs its formation data")
        r.update(thermo[name])
    try:
        check_mole_fractions([r["mole_fraction"] for r in mixture.values()])
    except ValueError as exc:
        raise UserInputError(f"{path}: column mole_fraction: {exc}") from None
    return SurrogateFuel(list(mixture.values()))


def _json_key(dim, side):
    """Key of a fin dimension in an ``hx_sizing.json`` design: ``t_f``, cold -> ``tf_cold_mm``."""
    return f"{dim.replace('t_f', 'tf')}_{side}_mm"


def read_hx_sizes(path, method="global", ids=None):
    """Read and check the per-HX designs of an ``hx_sizing.json`` (written by ``t2t size-hx``).

    Every failure is a one-line :class:`UserInputError` naming ``hx.sizes``, the file, the
    exchanger and the key: the file missing, not UTF-8, not JSON, not an object of objects, a
    design value that is not a finite number (JSON's ``NaN`` included) or lies outside its
    physical range (:data:`~t2t_mdao.components.hx.geometry.DESIGN_RANGES`).

    Parameters
    ----------
    path : path-like
    method : {'global', 'local'}
        Which method's design to take.
    ids : sequence of str, optional
        The exchangers to read (every one in the file by default).

    Returns
    -------
    dict
        ``{id: {"s": (2,), "h": (2,), "l": (2,), "t_f": (2,), "t": (2,), "L": float}}`` (mm, m).
    """
    path = Path(path)
    where = f"hx.sizes {path}: "
    if path.is_dir():
        raise UserInputError(f"hx.sizes = '{path}' is a folder; expected the hx_sizing.json "
                             f"of `t2t size-hx --method {method}`")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UserInputError(f"hx.sizes = '{path}' does not exist; create it with "
                             f"`t2t size-hx --method {method}`") from None
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{where}is not UTF-8 text ({unicode_error_text(exc)})") from None
    except json.JSONDecodeError as exc:
        raise UserInputError(f"{where}not a valid hx_sizing.json ({exc.msg} at line "
                             f"{exc.lineno}, column {exc.colno})") from None
    except OSError as exc:
        raise UserInputError(f"{where}cannot be read ({one_line(exc.strerror or exc)})") \
            from None
    layout = "expected {hx id: {method: {\"design\": {...}}}} as `t2t size-hx` writes it"
    if not isinstance(data, dict):
        raise UserInputError(f"{where}the top level is a JSON {type(data).__name__}; {layout}")
    out = {}
    for hx_id in ids or data:
        entry = data.get(hx_id)
        if entry is not None and not isinstance(entry, dict):
            raise UserInputError(f"{where}hx {hx_id} is a JSON {type(entry).__name__}; {layout}")
        if entry is None or method not in entry:
            raise UserInputError(f"{where}no '{method}' design for hx {hx_id}; allowed: the "
                                 f"ids and methods written by `t2t size-hx`")
        record = entry[method]
        design = record.get("design") if isinstance(record, dict) else None
        if not isinstance(design, dict):
            raise UserInputError(f"{where}hx {hx_id} {method} has no design object; {layout}")
        keys = {(dim, side): _json_key(dim, side) for dim in FIN_DIMENSIONS
                for side in ("cold", "hot")}
        keys["L", None] = "L_m"
        values = {}
        for (dim, side), key in keys.items():
            if key not in design:
                raise UserInputError(f"{where}hx {hx_id} design lacks {key}")
            lo, hi = DESIGN_RANGES[dim]
            values[dim, side] = Field(float, lo=lo, hi=hi).validate(
                design[key], f"hx {hx_id} {method} design {key}", where)
        out[hx_id] = {dim: np.array([values[dim, side] for side in ("cold", "hot")])
                      for dim in FIN_DIMENSIONS}
        out[hx_id]["L"] = values["L", None]
    return out
