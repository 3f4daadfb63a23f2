"""Sizing case files (``cases/hx_sizing.toml``): the ``[hx_sizing]`` schema and its loading.

Read by the sizing studies (``t2t size-hx``) and by every mission case, whose exchangers are
sized at the design points of its sizing case.
"""

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Optional

import numpy as np
import openmdao.api as om
from dymos.models.atmosphere import USatm1976Comp

from t2t_mdao.components.constants import (
    DEFAULT_DESIGN_PRESSURE,
    DEFAULT_ETA_0,
    DEFAULT_FAN_PR_MAX,
    DEFAULT_MACH_MAX,
    DEFAULT_MATERIAL,
    DEFAULT_RAM_RECOVERY,
    FT,
    MATERIALS,
)
from t2t_mdao.components.hx.sizing import FIN_EFFICIENCY_MODES, NTU_SPLITS, PHYSICS
from t2t_mdao.components.hx.stack import DEFAULT_LAYER_PATTERN
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.thermal.elements import ram_total_pressure
from t2t_mdao.config.casefile import (
    Field,
    case_section,
    read_toml,
    resolve_includes,
    resolve_path,
    validate,
)
from t2t_mdao.config.data import (
    FLIGHT_ALTITUDE_FT,
    FLIGHT_MACH,
    cases_dir,
    read_bounds,
    read_conditions,
    read_design_points,
)
from t2t_mdao.errors import UserInputError

#: Case-file schema of the ``[hx_sizing]`` section (all optional).
#: What the sizing does with the Manglik-Bergles data range (``MB_RANGE``): report whether
#: each side lies inside it, or also constrain the optimizer to stay inside.
CORRELATION_RANGE_MODES = ("report", "constrain")

SIZING_SCHEMA = {
    "physics": Field(str, "original", choices=PHYSICS,
                     doc="original: the original's sizing (inlet properties, core friction at "
                         "the inlet density); engineering: bulk-mean properties and the "
                         "compressible header-to-header pressure drop (docs/model.md §7.11)"),
    "mach_max": Field(float, DEFAULT_MACH_MAX, lo=0.05, hi=0.95,
                      doc="largest core-outlet Mach number of a gas side (engineering physics)"),
    "layer_pattern": Field(list, list(DEFAULT_LAYER_PATTERN), length=2, item=int, lo=1, hi=10,
                           doc="cold and hot layers per repeating cell of the engineering "
                               "physics' stack ([1, 1] alternating, [2, 1] two cold per hot)"),
    "correlation_range": Field(str, "report", choices=CORRELATION_RANGE_MODES,
                               doc="report the Manglik-Bergles range flags, or also constrain "
                                   "alpha, delta, gamma and Re to the range"),
    "design_points": Field(str, "data/hx_design_points.csv", path=True,
                           doc="CSV of design points, relative to the case file"),
    "bounds": Field(str, "data/hx_bounds.csv", path=True, doc="CSV of bounds and start point"),
    "fin_efficiency": Field(str, "fixed", choices=FIN_EFFICIENCY_MODES,
                            doc="fixed eta_0 or straight-fin efficiency (docs/model.md §7.5)"),
    "eta_0": Field(float, DEFAULT_ETA_0, lo=0.0, hi=1.0, lo_open=True,
                   doc="overall surface efficiency when fixed"),
    "material": Field(str, DEFAULT_MATERIAL, choices=tuple(MATERIALS), doc="core material"),
    "ntu_split": Field(str, "equal_resistance", choices=NTU_SPLITS,
                       doc="split of the overall Ntu between the sides"),
    "include_fluid_holdup": Field(bool, False, doc="count fluid hold-up in the mass"),
    "gas_pressure_Pa": Field(float, DEFAULT_DESIGN_PRESSURE, lo=1.0e3, hi=1.0e7,
                             doc="pressure of gas streams at the design points, Pa"),
    "pressure_Pa": Field(dict, {}, doc="per-HX [P_cold, P_hot] overrides, Pa, each inside the "
                                       "range of gas_pressure_Pa"),
    "flight_condition": {
        "cooling_air_hx": Field(list, [], item=str,
                                doc="exchangers whose cold side is cooling air sized at this "
                                    "flight condition (e.g. [\"1\", \"2\", \"3\", \"5\"]): "
                                    "it enters at the ram pressure times the fan's pressure "
                                    "ratio and must leave at ambient pressure; [] (default): "
                                    "every gas at gas_pressure_Pa"),
        "altitude_ft": Field(float, 20000.0, lo=FLIGHT_ALTITUDE_FT[0], hi=FLIGHT_ALTITUDE_FT[1],
                             doc="altitude of the design flight condition, ft (1976 standard "
                                 "atmosphere); a design point's own altitude_ft and mach "
                                 "columns take precedence"),
        "mach": Field(float, 0.75, lo=FLIGHT_MACH[0], hi=FLIGHT_MACH[1],
                      doc="Mach number of the design condition"),
        "ram_recovery": Field(float, DEFAULT_RAM_RECOVERY, lo=0.0, hi=1.0,
                              doc="share of the isentropic dynamic-pressure rise the cooling-air "
                                  "inlet recovers"),
        "fan_pressure_ratio": Field(float, DEFAULT_FAN_PR_MAX, lo=1.0, hi=3.0,
                                    doc="pressure ratio of the cooling-air fan at the design "
                                        "condition"),
    },
    "conditions": {
        "table": Field(str, "", path=True,
                       doc="CSV of further operating conditions each exchanger's core must "
                           "also serve, relative to the case file (columns: condition, id, "
                           "inlet T, flow and P of both sides, exit pressures, duty Q_W; "
                           "docs/model.md §7.11); \"\" (default): the design point alone. "
                           "Engineering physics only"),
        "fan_pressure_ratio": Field(float, DEFAULT_FAN_PR_MAX, lo=1.0, hi=3.0,
                                    doc="pressure ratio of the cooling-air fan at those "
                                        "conditions: it raises the inlet pressure of every "
                                        "side that must leave at an exit pressure"),
    },
    "local": {
        "maxiter": Field(int, 300, lo=1, hi=100000, doc="optimizer iteration limit"),
        "tol": Field(float, 1e-9, lo=0.0, hi=1e-2, lo_open=True, doc="optimizer tolerance"),
    },
    "global": {
        "samples": Field(int, 200, lo=10, hi=1000000, doc="Latin-hypercube samples"),
        "starts": Field(int, 12, lo=1, hi=10000, doc="gradient searches from the best samples"),
        "seed": Field(int, 0, lo=0, hi=2**31 - 1, doc="random seed of the DOE"),
        "criterion": Field(str, "maximin", choices=("maximin", "center", "centermaximin",
                                                    "correlation", "random"),
                           doc="Latin-hypercube criterion"),
    },
}

#: Schema of the ``[case]`` table of a sizing case (optional; its name is not used for an
#: output folder by ``t2t size-hx``, but follows the same rule as a mission case's).
SIZING_CASE_SCHEMA = case_section(name_default="hx_sizing")


@dataclass
class SizingSettings:
    """Validated settings of a sizing study (see :data:`SIZING_SCHEMA`)."""

    physics: str = "original"
    mach_max: float = DEFAULT_MACH_MAX
    layer_pattern: tuple = DEFAULT_LAYER_PATTERN
    correlation_range: str = "report"
    fin_efficiency: str = "fixed"
    eta_0: float = DEFAULT_ETA_0
    material: str = DEFAULT_MATERIAL
    ntu_split: str = "equal_resistance"
    include_fluid_holdup: bool = False
    local_maxiter: int = 300
    local_tol: float = 1e-9
    samples: int = 200
    starts: int = 12
    seed: int = 0
    criterion: str = "maximin"
    #: gradient optimizer of the local searches (``t2t size-hx --optimizer``): a name of
    #: :func:`~t2t_mdao.studies.drivers.make_optimizer_driver`, None for its default
    optimizer: Optional[str] = None

    @classmethod
    def from_section(cls, sec):
        return cls(physics=sec["physics"], mach_max=sec["mach_max"],
                   layer_pattern=tuple(int(p) for p in sec["layer_pattern"]),
                   correlation_range=sec["correlation_range"],
                   fin_efficiency=sec["fin_efficiency"], eta_0=sec["eta_0"],
                   material=sec["material"], ntu_split=sec["ntu_split"],
                   include_fluid_holdup=sec["include_fluid_holdup"],
                   local_maxiter=sec["local"]["maxiter"], local_tol=sec["local"]["tol"],
                   samples=sec["global"]["samples"], starts=sec["global"]["starts"],
                   seed=sec["global"]["seed"], criterion=sec["global"]["criterion"])

    def hx_options(self):
        """Keyword options of :class:`~t2t_mdao.components.hx.sizing.HXSizing` (beside fluids)."""
        return {"physics": self.physics, "fin_efficiency": self.fin_efficiency,
                "eta_0": float(self.eta_0), "material": self.material,
                "ntu_split": self.ntu_split, "include_fluid_holdup": self.include_fluid_holdup,
                "layer_pattern": tuple(self.layer_pattern)}


def load_sizing_case(case=None):
    """Read a sizing case (path, dict or None for the shipped default).

    Everything is checked here: the ``[case]`` table (:data:`SIZING_CASE_SCHEMA`), the
    ``[hx_sizing]`` fields, the pressure overrides (two finite pressures each, in the range
    of ``gas_pressure_Pa``), the design-point and bounds tables
    (:func:`~t2t_mdao.config.data.read_design_points`,
    :func:`~t2t_mdao.config.data.read_bounds`).

    Returns
    -------
    points : dict of DesignPoint
    bounds : SizingBounds
    settings : SizingSettings

    Raises
    ------
    UserInputError
        One line naming the file, the field and the allowed range.
    """
    if case is None:
        case = cases_dir() / "hx_sizing.toml"
    if isinstance(case, dict):
        data, base, where = case, Path.cwd(), "case: "
    else:
        data, base, where = read_toml(case), Path(case).parent, f"{case}: "
    data = resolve_includes(data, base, {"hx_sizing": SIZING_SCHEMA}, where)
    extra = set(data) - {"hx_sizing", "case"}
    if extra:
        raise UserInputError(f"{where}{sorted(extra)[0]} is not a known section; "
                             f"allowed: case, hx_sizing")
    validate(SIZING_CASE_SCHEMA, data.get("case", {}), prefix="case.", where=where)
    sec = validate(SIZING_SCHEMA, data.get("hx_sizing", {}), prefix="hx_sizing.", where=where)
    gas = SIZING_SCHEMA["gas_pressure_Pa"]
    pressure = Field(list, length=2, item=float, lo=gas.lo, hi=gas.hi)  # gas_pressure_Pa's range
    pressures = {str(hx_id): pressure.validate(val, f"hx_sizing.pressure_Pa.{hx_id}", where)
                 for hx_id, val in sec["pressure_Pa"].items()}
    dp_path = resolve_path(sec["design_points"], base, "hx_sizing.design_points", where)
    b_path = resolve_path(sec["bounds"], base, "hx_sizing.bounds", where)
    points = read_design_points(dp_path, gas_pressure=sec["gas_pressure_Pa"], pressures=pressures)
    unknown = set(pressures) - set(points)
    if unknown:
        raise UserInputError(f"{where}hx_sizing.pressure_Pa.{sorted(unknown)[0]} names no HX; "
                             f"allowed ids: {', '.join(points)}")
    points = at_flight_condition(points, sec["flight_condition"], where)
    if sec["conditions"]["table"]:
        points = with_conditions(points, sec, base, where)
    bounds = read_bounds(b_path)
    for dp in points.values():
        for point in (dp,) + dp.conditions:
            _check_exit_drop(point, bounds, sec, where)
    return points, bounds, SizingSettings.from_section(sec)


def _check_exit_drop(dp, bounds, sec, where):
    """A side that must leave at an exit pressure leaves more than the smallest drop."""
    section = "flight_condition" if dp.condition == "design" else "conditions"
    for i, side in enumerate(("cold", "hot")):
        left = dp.P[i] - dp.P_exit[i]  # NaN where there is no exit pressure
        if left <= bounds.dP[0]:
            raise UserInputError(
                f"{where}hx_sizing.{section}: HX {dp.id}'s {side} stream at the "
                f"{dp.condition} condition enters at {dp.P[i]:.6g} Pa and leaves at "
                f"{dp.P_exit[i]:.6g} Pa, no more than the smallest pressure drop "
                f"({bounds.dP[0]:g} Pa); raise hx_sizing.{section}.fan_pressure_ratio "
                f"(allowed 1 to 3)")


def with_conditions(points, sec, base, where=""):
    """The design points with the further operating conditions of
    ``[hx_sizing.conditions]`` (:func:`~t2t_mdao.config.data.read_conditions`) as their
    ``conditions``; the fan's ``fan_pressure_ratio`` raises the inlet pressure of every side
    that must leave at an exit pressure (cooling air dumped overboard)."""
    if sec["physics"] != "engineering":
        raise UserInputError(f"{where}hx_sizing.conditions.table needs hx_sizing.physics = "
                             f"\"engineering\" (the original's sides are sized on their own, "
                             f"with no common core to rate); allowed: engineering")
    cond = sec["conditions"]
    path = resolve_path(cond["table"], base, "hx_sizing.conditions.table", where)
    gas = SIZING_SCHEMA["gas_pressure_Pa"]
    table = read_conditions(path, points, pressure_range=(gas.lo, gas.hi))
    fan = np.array(cond["fan_pressure_ratio"])
    out = dict(points)
    for hx_id, conds in table.items():
        raised = tuple(replace(c, P=np.where(np.isnan(c.P_exit), c.P, c.P * fan))
                       for c in conds)
        out[hx_id] = replace(points[hx_id], conditions=raised)
    return out


def standard_atmosphere(altitude_m):
    """Static temperature (K) and pressure (Pa) of the 1976 US standard atmosphere at a
    geodetic altitude: dymos' tables, the mission's own atmosphere."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("atmos", USatm1976Comp(num_nodes=1, h_def="geodetic"),
                             promotes=["*"])
    prob.setup()
    prob.set_val("h", altitude_m, units="m")
    prob.run_model()
    return float(prob.get_val("temp", units="K")[0]), float(prob.get_val("pres", units="Pa")[0])


def at_flight_condition(points, sec, where=""):
    """The design points with each cooling-air side of ``sec["cooling_air_hx"]`` at its
    flight condition (docs/model.md §7.11): the design point's own (``DesignPoint.flight``,
    the table's ``altitude_ft`` and ``mach`` columns) or else that of
    ``[hx_sizing.flight_condition]``; its inlet at the recovered ram pressure times the fan's
    pressure ratio, its exit at the ambient pressure (``DesignPoint.P_exit``, a limit of its
    pressure drop). The design-point temperatures stay the table's."""
    ids = [str(i) for i in sec["cooling_air_hx"]]
    if not ids:
        return points
    for hx_id in ids:
        if hx_id not in points:
            raise UserInputError(f"{where}hx_sizing.flight_condition.cooling_air_hx names HX "
                                 f"{hx_id!r}; allowed ids: {', '.join(points)}")
        if not get_fluid(points[hx_id].fluids[0]).is_gas:
            raise UserInputError(f"{where}hx_sizing.flight_condition.cooling_air_hx: the cold "
                                 f"side of HX {hx_id} is {points[hx_id].fluids[0]}, not a gas; "
                                 f"allowed: exchangers with a gas cold side")
    out = dict(points)
    for hx_id in ids:
        dp = points[hx_id]
        altitude_ft, mach = dp.flight or (sec["altitude_ft"], sec["mach"])
        _, P_amb = standard_atmosphere(altitude_ft * FT)
        P_in = ram_total_pressure(P_amb, mach, sec["ram_recovery"]) * sec["fan_pressure_ratio"]
        out[hx_id] = replace(dp, P=np.array([P_in, dp.P[1]]), P_exit=np.array([P_amb, np.nan]))
    return out
