"""Design-space studies of a mission case (``t2t doe``, docs/doe.md).

A design of experiments over numbers a case file sets (the ``[doe]`` section,
:data:`~t2t_mdao.config.doe_case.DOE_SCHEMA`): every point is a whole mission, the base case
with the point's values set, validated by the case file's own machinery
(:func:`~t2t_mdao.config.mission_case.load_mission_case`) before any mission flies and flown
as ``t2t run`` flies it. A point whose mission fails (``om.AnalysisError``, a mission the
model cannot fly) is recorded as failed; the others' responses (numbers of their
``summary.json``) are collected.

Points come from OpenMDAO's generators (``om.FullFactorialGenerator``,
``om.LatinHypercubeGenerator``) on a small problem whose design variables are the factors,
or from a CSV table read by the case machinery (every cell checked against its factor's
range). Under MPI (``mpiexec -n N t2t doe CASE``) the points are dealt round-robin to the
ranks (mpi4py, imported only then); each rank flies its missions as serial OpenMDAO
problems and writes them to ``points/<index>/``; rank 0 gathers the results and writes
``doe.csv``, ``doe.sql``, ``doe.json``, the plots and ``report.html``
(:mod:`t2t_mdao.post.doe_report`), after fitting a surrogate to every response and checking
it on held-back points.
"""

import copy
import csv
import dataclasses
import difflib
import io
import json
import math
import time
import warnings
from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao import output as _output
from t2t_mdao.components.hx.geometry import DESIGN_RANGES, FIN_DIMENSIONS
from t2t_mdao.components.parameters import number_text
from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.config.casefile import check_number, one_line, resolve_path, validate
from t2t_mdao.config.data import cases_dir, read_csv
from t2t_mdao.config.doe_case import DOE_SCHEMA, FACTOR_SCHEMA
from t2t_mdao.config.mission_case import MISSION_SCHEMA, load_mission_case, read_case_file
from t2t_mdao.config.reference import schema_fields
from t2t_mdao.errors import UserInputError
from t2t_mdao.mission.problem import build_mission_problem, hx_inputs
from t2t_mdao.mission.thermal import HX_IDS, ThermalSystem
from t2t_mdao.output import RunFolder, ScratchFile, atomic_write_json
from t2t_mdao.post.doe_report import write_doe_report
from t2t_mdao.post.reports import key_units
from t2t_mdao.studies.parallel import gather, mpi_world, staging
from t2t_mdao.studies.run import (
    StepTimer,
    mission_summary,
    run_case,
    solve_mission,
    solver_summary,
)

#: The default folder of a DOE is ``reports/<case name><DOE_SUFFIX>/``.
DOE_SUFFIX = "_doe"
#: The results file that marks a DOE's folder (:data:`t2t_mdao.output.FOLDER_KINDS`): one
#: `t2t doe` replaces another's folder, no other command's.
DOE_MARKER = _output.FOLDER_KINDS["doe"]

#: Point status in doe.csv: the mission flew; it failed (``om.AnalysisError`` or a mission
#: the model cannot fly); an unexpected error (its traceback in the point's error.log).
STATUSES = ("ok", "failed", "error")
#: Keys of an exchanger's design in an hx_sizing.json (``hx.sizes``): fin dimensions per side
#: (mm) and the core length (m), with the dimension whose range they take.
HX_DESIGN_KEYS = {**{f"{dim.replace('t_f', 'tf')}_{side}_mm": dim for dim in FIN_DIMENSIONS
                     for side in ("cold", "hot")}, "L_m": "L"}


def units_of(name):
    """OpenMDAO units of a dotted name by the project's suffix convention (its last part
    that has a unit suffix, :func:`~t2t_mdao.post.reports.key_units`; None: none)."""
    for part in reversed(name.split(".")):
        units = key_units(part)
        if units:
            return units
    return None


def _var(name):
    """The OpenMDAO variable name of a dotted name (a variable name cannot hold a dot)."""
    return name.replace(".", ":")


# ------------------------------------------------------------------------------------------
# factors
# ------------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Factor:
    """One factor of a DOE: a number of the case file and the range the design spans.

    Attributes
    ----------
    name : str
        Dotted case-file name (``vehicle.m_empty_payload_kg``, ``hx.sizes.3.L_m``).
    kind : type
        ``float`` or ``int`` (generated values of an integer field are rounded).
    lower, upper : float
        The design's range (for ``values``: their smallest and largest), in ``units``.
    values : tuple
        The factor's levels themselves; empty for a range.
    levels : int
        Full-factorial levels of a range (0: the section's ``levels``).
    units : str or None
        OpenMDAO units of the field (doe.sql), None where it has none.
    allowed : dict
        The field's own allowed range (``lo``, ``hi``, ``lo_open``, ``hi_open``).
    """

    name: str
    kind: type
    lower: float
    upper: float
    values: tuple = ()
    levels: int = 0
    units: str = None
    allowed: dict = dataclasses.field(default_factory=dict)

    @property
    def var(self):
        """The OpenMDAO name of the factor (doe.sql): dots become colons."""
        return _var(self.name)

    @property
    def hx(self):
        """``(hx id, design key)`` of an exchanger's design factor, else None."""
        parts = self.name.split(".")
        return (parts[2], parts[3]) if parts[:2] == ["hx", "sizes"] else None

    def cast(self, value):
        """A generated value as the case file takes it (an integer field's rounded)."""
        return int(round(float(value))) if self.kind is int else float(value)


def _numeric_fields(schema):
    """Names of the number fields and of the sub-tables of a schema table."""
    return [k for k, v in schema.items() if isinstance(v, dict)
            or (getattr(v, "kind", None) in (float, int))]


def _schema_field(name, where):
    """The :class:`~t2t_mdao.config.casefile.Field` of a number field of the mission schema."""
    node, table = MISSION_SCHEMA, "the case"
    parts = name.split(".")
    for k, part in enumerate(parts):
        if not isinstance(node, dict) or part not in node:
            known = ", ".join(_numeric_fields(node)) if isinstance(node, dict) else ""
            raise UserInputError(f"{where}doe.factors: {name!r} names no field of {table}; "
                                 f"allowed: {known or 'the number fields of the case'}")
        node, table = node[part], f"[{'.'.join(parts[:k + 1])}]"
    if isinstance(node, dict):
        raise UserInputError(f"{where}doe.factors: {name!r} is a table; allowed: one of its "
                             f"number fields: {', '.join(_numeric_fields(node))}")
    if node.kind not in (float, int):
        kind = getattr(node.kind, "__name__", str(node.kind))
        raise UserInputError(f"{where}doe.factors: {name!r} is a {kind} field; allowed: a "
                             f"number field (float or int)")
    return node.kind, {"lo": node.lo, "hi": node.hi, "lo_open": node.lo_open,
                       "hi_open": node.hi_open}, units_of(name)


def _parameter_field(obj, parts, name, where):
    """Kind, allowed range and units of a number of a parameter dataclass (nested)."""
    prefix = ".".join(name.split(".")[:2])
    for k, part in enumerate(parts):
        fields = {f.name: f for f in dataclasses.fields(obj)}
        table = ".".join([prefix] + parts[:k])
        if part not in fields:
            raise UserInputError(f"{where}doe.factors: {name!r} names no parameter of {table}; "
                                 f"allowed: {', '.join(fields)}")
        value = getattr(obj, part)
        if dataclasses.is_dataclass(value):
            if k == len(parts) - 1:
                inner = ", ".join(f.name for f in dataclasses.fields(value))
                raise UserInputError(f"{where}doe.factors: {name!r} is a table of parameters; "
                                     f"allowed: one of {inner}")
            obj = value
            continue
        if k != len(parts) - 1:
            raise UserInputError(f"{where}doe.factors: {name!r}: {table}.{part} is a number, "
                                 f"not a table")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserInputError(f"{where}doe.factors: {name!r} is not a number parameter; "
                                 f"allowed: a float or int parameter")
        meta = fields[part].metadata
        return type(value), {k: meta.get(k) for k in ("lo", "hi", "lo_open", "hi_open")}, \
            meta.get("units")
    raise UserInputError(f"{where}doe.factors: {name!r} names a table; allowed: a parameter")


def _hx_field(name, hx_ids, where):
    """Kind, allowed range and units of an exchanger's design value ``hx.sizes.<id>.<key>``."""
    parts = name.split(".")
    if len(parts) != 4 or parts[2] not in hx_ids or parts[3] not in HX_DESIGN_KEYS:
        raise UserInputError(f"{where}doe.factors: {name!r} is not an exchanger's design value; "
                             f"allowed: hx.sizes.<id>.<key> with id one of {', '.join(hx_ids)} "
                             f"and key one of {', '.join(HX_DESIGN_KEYS)}")
    lo, hi = DESIGN_RANGES[HX_DESIGN_KEYS[parts[3]]]
    return float, {"lo": lo, "hi": hi, "lo_open": False, "hi_open": False}, units_of(parts[3])


def field_of(name, hx_ids, where=""):
    """What a factor name is: ``(kind, allowed range, units)`` of the case's number it names.

    A field of the mission schema (``vehicle.m_empty_payload_kg``), an engine parameter
    (``engine.parameters.<name>``), a thermal parameter (``thermal.parameters.<...>``) or
    an exchanger's design in ``hx.sizes`` (``hx.sizes.<id>.<key>``).

    Raises
    ------
    UserInputError
        The name is none of these, or names a text, a switch or a table.
    """
    parts = name.split(".")
    if parts[:2] == ["engine", "parameters"] and len(parts) > 2:
        return _parameter_field(TurbofanParameters(), parts[2:], name, where)
    if parts[:2] == ["thermal", "parameters"] and len(parts) > 2:
        return _parameter_field(ThermalParameters(), parts[2:], name, where)
    if parts[:2] == ["hx", "sizes"] and len(parts) > 2:
        return _hx_field(name, hx_ids, where)
    return _schema_field(name, where)


def _flat_factors(table, where, prefix=""):
    """``[(dotted name, factor table)]`` of ``[doe.factors]``, nested tables flattened."""
    out = []
    for key, value in table.items():
        name = f"{prefix}{key}"
        if not isinstance(value, dict):
            raise UserInputError(f"{where}doe.factors.{name} = {value!r} is not a table; "
                                 f"allowed: {{ lower = ..., upper = ... }} or "
                                 f"{{ values = [...] }}")
        if not value or set(value) & set(FACTOR_SCHEMA):
            out.append((name, value))
        else:
            out.extend(_flat_factors(value, where, f"{name}."))
    return out


def _checked_value(value, name, factor_kind, allowed, where, what):
    """A bound or level of a factor inside its field's allowed range (and whole for an int)."""
    value = check_number(value, name, f"{where}doe.factors: {what} of ", **allowed)
    if factor_kind is int and not float(value).is_integer():
        raise UserInputError(f"{where}doe.factors: {what} of {name} = {number_text(value)} is "
                             f"not a whole number; allowed: an integer (the field is an int)")
    return value


def parse_factors(table, generator, hx_ids, where=""):
    """The :class:`Factor` list of a ``[doe.factors]`` table, each checked against its field.

    Parameters
    ----------
    table : dict
        The ``doe.factors`` table of the case file.
    generator : str
        The section's generator (a CSV design's factors need no range).
    hx_ids : sequence of str
        The exchangers of the case (``hx.sizes.<id>...`` factors).
    where : str
        Message prefix (the case file and a colon).

    Raises
    ------
    UserInputError
        One line naming the factor and, for a value, its field's allowed range.
    """
    factors, seen = [], set()
    for name, spec in _flat_factors(table, where):
        if name in seen:
            raise UserInputError(f"{where}doe.factors: {name!r} is given twice; allowed: each "
                                 f"factor once")
        seen.add(name)
        kind, allowed, units = field_of(name, hx_ids, where)
        spec = validate(FACTOR_SCHEMA, spec, prefix=f"doe.factors.{name}.", where=where)
        lower, upper, values = spec["lower"], spec["upper"], spec["values"]
        if values:
            if lower is not None or upper is not None:
                raise UserInputError(f"{where}doe.factors.{name}: give lower and upper, or "
                                     f"values; allowed: one of the two")
            values = [_checked_value(v, name, kind, allowed, where, f"values[{k}]")
                      for k, v in enumerate(values)]
            if len(set(values)) != len(values):
                raise UserInputError(f"{where}doe.factors.{name}.values = {values} repeats a "
                                     f"value; allowed: distinct values")
            lower, upper = min(values), max(values)
        elif lower is None and upper is None and generator == "csv":
            pass  # the range of the CSV's cells (load_doe)
        else:
            for bound, label in ((lower, "lower"), (upper, "upper")):
                if bound is None:
                    raise UserInputError(f"{where}doe.factors.{name}.{label} is missing; "
                                         f"allowed: lower and upper, or values")
            lower = _checked_value(lower, name, kind, allowed, where, "lower")
            upper = _checked_value(upper, name, kind, allowed, where, "upper")
            if not lower < upper:
                raise UserInputError(f"{where}doe.factors.{name}: lower = {number_text(lower)} "
                                     f"must be below upper = {number_text(upper)}")
        factors.append(Factor(name=name, kind=kind, lower=lower, upper=upper,
                              values=tuple(values), levels=spec["levels"], units=units,
                              allowed=allowed))
    if not factors:
        raise UserInputError(f"{where}doe.factors is empty; allowed: at least one factor, e.g. "
                             f"\"vehicle.m_empty_payload_kg\" = {{ lower = 85000.0, upper = "
                             f"99000.0 }}")
    return factors


# ------------------------------------------------------------------------------------------
# responses
# ------------------------------------------------------------------------------------------
def response_catalogue(case):
    """The dotted names of the numbers a mission of ``case`` writes in its summary.json.

    Mirrors :func:`~t2t_mdao.studies.run.mission_summary` (tests/studies/test_doe.py compares
    it with a flown mission's summary): the fuel, the exchangers' designs, the exergy
    analysis, a thermal case's limit temperatures and IPP speed, the solver and timing.
    """
    thermal = case.data["thermal"]["enabled"]
    points, settings, _ = hx_inputs(case)
    series = ThermalSystem(case, points, settings).timeseries() if thermal else ()
    engineering = thermal and settings.physics == "engineering"
    names = ["mission_duration_s", "fuel_total_kg", "fuel_engine_kg", "fuel_ipp_kg",
             "thrust_shortfall_max_N", "fuel_remaining_kg", "hx_mass_total_kg"]
    for hx_id in points:
        names += [f"hx.{hx_id}.{k}" for k in ("mass_kg", "dP_cold_Pa", "dP_hot_Pa", "s_cold_mm",
                                               "s_hot_mm", "L_m")]
        if f"hx{hx_id}.mach_out" in series:
            names += [f"hx.{hx_id}.mach_out_max_cold", f"hx.{hx_id}.mach_out_max_hot"]
        if f"hx{hx_id}_fan_pr" in series:
            names.append(f"hx.{hx_id}.fan_pressure_ratio_max")
    if thermal:
        names += [f"max_K.{k}" for k in ("fuel_tank", "fuel_feed", "LCA", "ACA", "cockpit_exit",
                                         "IPP_TIT")]
        names += ["limits_K.fuel", "limits_K.IPP_TIT", "ipp_max_speed_rpm",
                  "ipp_speed_limit_rpm"]
        if engineering:
            names += ["fan_pressure_ratio_limit", "mach_out_limit"]
    subsystems = ("PS", "AVS", "APTMS", "FTMS")
    names += [f"exergy_destroyed_GJ.{k}" for k in ("total",) + subsystems + ("wake_unmodelled",)]
    names += [f"exergy_share_of_total.{k}" for k in subsystems + ("wake_unmodelled",)]
    names += ["exergy_GJ.fuel_in", "exergy_GJ.mechanical_work",
              "exergy_GJ.PS_exhaust_flow_engine_frame"]
    if thermal:
        names += [f"exergy_GJ.HX{i}_destroyed" for i in HX_IDS]
    names += ["fuel_exergy.H_star_over_LHV_min", "fuel_exergy.H_star_over_LHV_max",
              "min_entropy_generation_W_per_K"]
    flown = subsystems if thermal else subsystems[:2]
    names += [f"min_entropy_generation_by_subsystem_W_per_K.{k}"
              for k in flown + ("wake_unmodelled",) + (tuple(f"HX{i}" for i in HX_IDS)
                                                        if thermal else ())]
    names += ["nodes", "wall_s"]
    names += [f"solver.{k}" for k in ("newton_iterations", "line_search_backoffs",
                                      "predictor_fallbacks", "round_off_stops",
                                      "floating_point_warnings")]
    names += [f"timing_s.{k}" for k in ("setup", "seeding", "solve", "derivatives", "reports",
                                        "total")]
    return names


def _compact(names):
    """The names, those of one table written once: ``hx.<1..6>.{mass_kg,...}``."""
    groups = {}
    for name in names:
        head, _, tail = name.rpartition(".")
        groups.setdefault(head, []).append(tail)
    parts = []
    for head, tails in groups.items():
        if not head:
            parts.extend(tails)
        else:
            parts.append(f"{head}.{{{','.join(tails)}}}" if len(tails) > 1 else
                         f"{head}.{tails[0]}")
    return ", ".join(parts)


def check_responses(names, catalogue, where=""):
    """The response names, each a number of summary.json (:func:`response_catalogue`)."""
    if not names:
        raise UserInputError(f"{where}doe.responses is empty; allowed: numbers of summary.json, "
                             f"e.g. fuel_total_kg")
    for k, name in enumerate(names):
        if name not in catalogue:
            close = difflib.get_close_matches(name, catalogue, n=3)
            hint = f"closest: {', '.join(close)}; " if close else ""
            raise UserInputError(f"{where}doe.responses[{k}] = {name!r} is not a number of a "
                                 f"mission's summary.json; {hint}allowed: {_compact(catalogue)}")
    if len(set(names)) != len(names):
        raise UserInputError(f"{where}doe.responses = {names} repeats a name; allowed: each "
                             f"response once")
    return list(names)


def summary_value(summary, name):
    """The number ``name`` (dotted) of a summary, NaN where the summary has none."""
    node = summary
    for part in name.split("."):
        if not isinstance(node, dict) or part not in node:
            return math.nan
        node = node[part]
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        return math.nan
    return float(node)


# ------------------------------------------------------------------------------------------
# the study: settings, points, cases
# ------------------------------------------------------------------------------------------
@dataclasses.dataclass
class DOEStudy:
    """A validated DOE: the base case, its settings, factors, responses and points.

    Attributes
    ----------
    case : MissionCase
        The base case (the case file without its ``[doe]`` section).
    base : dict
        The base case's content, includes resolved and file paths absolute: every point's
        case is a copy of it with the point's values set (:meth:`point_case`).
    settings : dict
        The validated ``[doe]`` section.
    factors : list of Factor
    responses : list of str
    points : list of dict
        ``{factor name: value}`` of every point (int or float as the case file takes it).
    path : Path or None
        The case file.
    """

    case: object
    base: dict
    settings: dict
    factors: list
    responses: list
    points: list
    path: Path = None

    @property
    def where(self):
        return f"{self.path}: " if self.path is not None else "case: "

    def point_case(self, values, hx_sizes=None):
        """The case (a dict :func:`~t2t_mdao.studies.run.run_case` flies) of one point.

        Parameters
        ----------
        values : dict
            ``{factor name: value}`` of the point.
        hx_sizes : path-like, optional
            The hx_sizing.json holding the point's exchanger designs (written by
            :meth:`write_hx_sizes`); without it the base case's designs.
        """
        case = copy.deepcopy(self.base)
        for f in self.factors:
            if f.hx is not None:
                continue
            *tables, key = f.name.split(".")
            node = case
            for t in tables:
                node = node.setdefault(t, {})
            node[key] = values[f.name]
        if hx_sizes is not None:
            case.setdefault("hx", {})["sizes"] = str(hx_sizes)
        return case

    def write_hx_sizes(self, values, path):
        """Write the hx_sizing.json of a point whose factors change exchanger designs: the
        base case's file with the point's design values; returns ``path`` (None: no such
        factor)."""
        hx = [f for f in self.factors if f.hx is not None]
        if not hx:
            return None
        h = self.case.data["hx"]
        sizes = resolve_path(h["sizes"], self.base_dir, "hx.sizes", self.where)
        data = json.loads(sizes.read_text(encoding="utf-8"))
        for f in hx:
            hx_id, key = f.hx
            data[hx_id][h["sizing_method"]]["design"][key] = values[f.name]
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_json(path, data)
        return path

    @property
    def base_dir(self):
        """The folder relative file names of the case start from (a dict case's: the
        shipped ``cases/``)."""
        return self.path.parent if self.path is not None else cases_dir()


def _absolute_paths(raw, base_dir):
    """``raw`` with every relative file path of the mission schema made absolute."""
    out = copy.deepcopy(raw)
    for dotted, spec in schema_fields(MISSION_SCHEMA).items():
        if not spec.path:
            continue
        *tables, key = dotted.split(".")
        node = out
        for t in tables:
            node = node.get(t) if isinstance(node, dict) else None
        if isinstance(node, dict) and isinstance(node.get(key), str) \
                and not Path(node[key]).is_absolute():
            node[key] = str(Path(base_dir) / node[key])
    return out


def _describe_point(values):
    return ", ".join(f"{name} = {number_text(v)}" for name, v in values.items())


def load_doe(case):
    """Read and validate a DOE case: settings, factors, responses, every point's case.

    Parameters
    ----------
    case : path-like or dict
        A mission case file with a ``[doe]`` section (a dict: relative paths from the
        shipped ``cases/`` folder, as :func:`~t2t_mdao.config.mission_case.load_mission_case`
        takes them).

    Returns
    -------
    DOEStudy

    Raises
    ------
    UserInputError
        One line naming the file, the field (a factor, a response, a point) and the allowed
        range; nothing has flown or been written.
    """
    if isinstance(case, dict):
        path, raw, where = None, copy.deepcopy(case), "case: "
        base = raw
    else:
        path = Path(case)
        where = f"{path}: "
        raw = read_case_file(path)
        base = _absolute_paths(raw, path.parent.resolve())
    section = base.pop("doe", None)
    if section is None:
        raise UserInputError(f"{where}has no [doe] section; allowed: a mission case with a "
                             f"[doe] table of factors (docs/doe.md)")
    settings = validate(DOE_SCHEMA, section, prefix="doe.", where=where)
    mission = load_mission_case(base)
    if path is not None:
        mission.path = path
    points, _, _ = hx_inputs(mission)
    factors = parse_factors(settings["factors"], settings["generator"], list(points), where)
    responses = check_responses(settings["responses"], response_catalogue(mission), where)
    study = DOEStudy(case=mission, base=base, settings=settings, factors=factors,
                     responses=responses, points=[], path=path)
    study.points = generate_points(study)
    study.factors = [f if f.lower is not None else dataclasses.replace(
        f, lower=min(p[f.name] for p in study.points), upper=max(p[f.name] for p in study.points))
        for f in study.factors]
    for k, values in enumerate(study.points, start=1):
        try:
            load_mission_case(study.point_case(values))
        except UserInputError as exc:
            text = str(exc).removeprefix("case: ")
            raise UserInputError(f"{where}doe point {k} ({_describe_point(values)}): "
                                 f"{text}") from None
    return study


# ------------------------------------------------------------------------------------------
# generators
# ------------------------------------------------------------------------------------------
def _design_variables(bounds):
    """The design-variable metadata of a problem whose design variables are the factors
    (``{var: (lower, upper)}``): what OpenMDAO's generators draw from."""
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("factors", om.IndepVarComp(), promotes=["*"])
    for var, (lo, hi) in bounds.items():
        ivc.add_output(var, val=lo)
        prob.model.add_design_var(var, lower=lo, upper=hi)
    prob.setup()
    prob.final_setup()
    return prob.model.get_design_vars(recurse=True, get_sizes=True, use_prom_ivc=True), \
        prob.model


def full_factorial_count(study):
    """Number of points of the full factorial of a study's factors."""
    n = 1
    for f in study.factors:
        n *= len(f.values) or f.levels or study.settings["levels"]
    return n


def generate_points(study):
    """Every point of the design: ``[{factor name: value}]``, in the generator's order.

    ``full_factorial``: ``om.FullFactorialGenerator`` (the first factor varies fastest),
    each range at its levels (evenly spaced, bounds included), each ``values`` factor at its
    values. ``latin_hypercube``: ``om.LatinHypercubeGenerator`` with the section's samples,
    criterion and seed; a ``values`` factor takes the value of the equal share of [0, 1) its
    sample falls in. ``csv``: the rows of ``doe.points``. Integer fields are rounded.
    """
    s, where = study.settings, study.where
    gen = s["generator"]
    if gen == "csv":
        points = _csv_points(study)
    else:
        if gen == "full_factorial":
            count = full_factorial_count(study)
        else:
            count = s["samples"]
        if count > s["max_points"]:
            raise UserInputError(f"{where}doe: the {gen.replace('_', ' ')} has {count} points, "
                                 f"more than doe.max_points = {s['max_points']}; allowed: fewer "
                                 f"levels or samples, or a larger max_points")
        bounds, levels = {}, {}
        for f in study.factors:
            if f.values:  # drawn as an index into the values
                n = len(f.values)
                bounds[f.var] = (0.0, n - 1.0) if gen == "full_factorial" else (0.0, float(n))
                levels[f.var] = n
            else:
                bounds[f.var] = (f.lower, f.upper)
                levels[f.var] = f.levels or s["levels"]
        design_vars, model = _design_variables(bounds)
        if gen == "full_factorial":
            generator = om.FullFactorialGenerator(levels=levels)
        else:
            generator = om.LatinHypercubeGenerator(
                samples=s["samples"], seed=s["seed"],
                criterion=None if s["criterion"] == "none" else s["criterion"])
        with warnings.catch_warnings():
            # pyDOE's deprecation of the seed OpenMDAO passes it as random_state
            warnings.simplefilter("ignore", DeprecationWarning)
            cases = list(generator(design_vars, model))
        points = []
        for case in cases:
            drawn = {var: float(np.asarray(val).ravel()[0]) for var, val in case}
            point = {}
            for f in study.factors:
                x = drawn[f.var]
                if f.values:
                    k = int(round(x)) if gen == "full_factorial" else int(math.floor(x))
                    point[f.name] = f.cast(f.values[min(max(k, 0), len(f.values) - 1)])
                else:
                    point[f.name] = f.cast(x)
            points.append(point)
    return points


def _csv_points(study):
    """The points of ``doe.points``: one column per factor, every cell in its range."""
    s, where = study.settings, study.where
    if not s["points"]:
        raise UserInputError(f"{where}doe.points is empty; allowed: the CSV table of points "
                             f"of generator = 'csv'")
    path = resolve_path(s["points"], study.base_dir, "doe.points", where)
    names = [f.name for f in study.factors]
    rows = read_csv(path, required=names)
    if rows:
        extra = [c for c in rows[0] if c not in names]
        if extra:
            raise UserInputError(f"{path}: column {extra[0]} is not a factor; allowed: the "
                                 f"factors of doe.factors: {', '.join(names)}")
    if not rows:
        raise UserInputError(f"{path}: has no points; allowed: one row per point")
    if len(rows) > s["max_points"]:
        raise UserInputError(f"{path}: has {len(rows)} points, more than doe.max_points = "
                             f"{s['max_points']}; allowed: fewer rows or a larger max_points")
    points = []
    for k, row in enumerate(rows, start=1):
        point = {}
        for f in study.factors:
            w = f"{path}: row {k} "
            x = check_number(row[f.name], f.name, w, **f.allowed)
            x = check_number(row[f.name], f.name, w, lo=f.lower, hi=f.upper)
            if f.values:
                match = [v for v in f.values if math.isclose(v, x, rel_tol=1e-12, abs_tol=0.0)]
                if not match:
                    raise UserInputError(f"{w}{f.name} = {row[f.name]} is not one of its values; "
                                         f"allowed: {', '.join(number_text(v) for v in f.values)}")
                x = match[0]
            if f.kind is int and not float(x).is_integer():
                raise UserInputError(f"{w}{f.name} = {row[f.name]} is not a whole number; "
                                     f"allowed: an integer")
            point[f.name] = f.cast(x)
        points.append(point)
    return points


# ------------------------------------------------------------------------------------------
# flying the points
# ------------------------------------------------------------------------------------------
def point_label(index, n):
    """Folder name of point ``index`` (1-based) of ``n``: ``0003``."""
    return f"{index:0{max(4, len(str(n)))}d}"


def fly_summary_only(case, out, name):
    """Fly one mission as ``t2t run`` flies it and write only its ``summary.json``.

    The run folder ``out`` (:class:`~t2t_mdao.output.RunFolder`) holds ``summary.json`` and
    ``case.json`` (the point's case); a failed run leaves ``<out>.failed/`` with
    ``case.json`` and ``error.log``. Returns the summary.
    """
    timer = StepTimer()
    case_dict = case
    case = load_mission_case(case_dict)
    folder = RunFolder(out, default=case.name, kind="run")
    prob = build_mission_problem(case, name=name)
    with folder:
        atomic_write_json(folder.path / "case.json", case_dict)
        fp = solve_mission(prob, case, timer)
        summary = mission_summary(prob, case, timer.total())
        summary["solver"] = solver_summary(prob, fp.count)
        prob.cleanup()
        timer.lap("reports")
        summary["timing_s"] = timer.as_dict()
        atomic_write_json(folder.path / "summary.json", summary)
    return summary


def fly_point(study, index, staging):
    """Fly point ``index`` (1-based) into ``staging/points/<index>/``; never raises for a
    mission that fails.

    Returns
    -------
    dict
        ``{"point", "inputs", "responses", "status", "message", "wall_s", "fuel_total_kg"}``;
        ``status`` one of :data:`STATUSES`, ``message`` the failure in one line.
    """
    values = study.points[index - 1]
    n = len(study.points)
    label = point_label(index, n)
    t0 = time.perf_counter()
    status, message, summary = "ok", "", {}
    try:
        sizes = study.write_hx_sizes(values, Path(staging) / "hx_sizes" / f"{label}.json")
        case = study.point_case(values, sizes)
        out = Path(staging) / "points" / label
        with warnings.catch_warnings():
            # each mission is an OpenMDAO problem of its own, several of one name per process
            warnings.filterwarnings("ignore", message=".*problem name .* already exists")
            if study.settings["point_files"] == "all":
                summary = run_case(case, out=out)
            else:
                summary = fly_summary_only(case, out, f"t2t_doe_{study.case.name}_{label}")
    except (UserInputError, om.AnalysisError) as exc:  # a mission the model cannot fly
        status, message = "failed", one_line(exc)
    except Exception as exc:  # the point's error.log holds the traceback
        status, message = "error", f"{type(exc).__name__}: {one_line(exc)}"
    return {"point": index, "inputs": dict(values),
            "responses": {r: summary_value(summary, r) for r in study.responses},
            "status": status, "message": message, "wall_s": time.perf_counter() - t0,
            "fuel_total_kg": summary_value(summary, "fuel_total_kg")}


def progress_line(result, n, factors, rank=None):
    """One line of a flown point: ``point 3/8: m_empty_payload_kg 90000, ... -> fuel 1234.5
    kg, 2.1 s``."""
    short = [f.name.rsplit(".", 1)[-1] for f in factors]
    if len(set(short)) < len(short):  # two factors of one name in different tables
        short = [f.name for f in factors]
    inputs = ", ".join(f"{label} {result['inputs'][f.name]:.6g}"
                       for label, f in zip(short, factors))
    if result["status"] == "ok":
        outcome = f"fuel {result['fuel_total_kg']:.1f} kg"
    else:
        msg = result["message"]
        outcome = f"{result['status']}: {msg if len(msg) <= 80 else msg[:77] + '...'}"
    where = f" [rank {rank}]" if rank is not None else ""
    return (f"point {result['point']}/{n}{where}: {inputs} -> {outcome}, "
            f"{result['wall_s']:.1f} s")


# ------------------------------------------------------------------------------------------
# surrogate
# ------------------------------------------------------------------------------------------
def holdout_split(n_ok, holdout, seed):
    """``(train, test)``: positions 0..n_ok-1 of the successful points, ``round(holdout *
    n_ok)`` of them (at least one when holdout > 0 and there are 3 or more) held back at
    random (``seed``)."""
    n_test = int(round(holdout * n_ok))
    if holdout > 0 and n_ok >= 3:
        n_test = max(n_test, 1)
    rng = np.random.default_rng(seed)
    test = sorted(int(k) for k in rng.choice(n_ok, size=n_test, replace=False)) if n_test \
        else []
    train = [k for k in range(n_ok) if k not in test]
    return train, test


def _make_surrogate(kind):
    return om.KrigingSurrogate() if kind == "kriging" else om.ResponseSurface()


def fit_surrogates(x, y, kind, holdout, seed, names, points=None):
    """Fit a surrogate to every response on the training points, predict the held-back ones.

    Parameters
    ----------
    x : ndarray (n, n_factors)
        The successful points' factors, scaled to [0, 1] by their ranges.
    y : ndarray (n, n_responses)
        Their responses.
    kind : {'kriging', 'response_surface'}
        ``om.KrigingSurrogate`` or ``om.ResponseSurface`` (a full quadratic).
    holdout : float
        Share of the points held back (:func:`holdout_split`).
    seed : int
        Seed of the hold-out choice.
    names : sequence of str
        The responses' names.
    points : sequence of int, optional
        The points' numbers (doe.csv), for the result (default 1..n).

    Returns
    -------
    dict
        ``{"kind", "train", "holdout", "responses": {name: {"status", "r2", "rms",
        "max_abs_error", "rms_relative", "predicted", "actual"}}}``: ``r2`` = 1 - SS_res /
        SS_tot over the held-back points (None with fewer than 2 or no spread), ``rms`` the
        root-mean-square prediction error in the response's units, ``rms_relative`` that
        over the response's range on all points; ``status`` ``"ok"``, ``"constant"``, ``"too
        few points (...)"`` or ``"fit failed: ..."``.
    """
    x, y = np.atleast_2d(np.asarray(x, float)), np.asarray(y, float).reshape(len(x), -1)
    n, n_in = x.shape
    points = list(points) if points is not None else list(range(1, n + 1))
    train, test = holdout_split(n, holdout, seed)
    need = 2 if kind == "kriging" else (n_in + 1) * (n_in + 2) // 2
    out = {"kind": kind, "train": [points[k] for k in train],
           "holdout": [points[k] for k in test], "responses": {}}
    for j, name in enumerate(names):
        yt = y[train, j]
        entry = {"status": "ok", "r2": None, "rms": None, "max_abs_error": None,
                 "rms_relative": None, "predicted": [], "actual": [float(v) for v in y[test, j]]}
        out["responses"][name] = entry
        if len(train) < need:
            entry["status"] = f"too few points ({len(train)} to train, {need} needed)"
            continue
        if np.ptp(yt) == 0.0:
            entry["status"] = "constant"
            continue
        model = _make_surrogate(kind)
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                model.train(x[train], yt.reshape(-1, 1))
                pred = np.array([np.asarray(model.predict(x[k])).ravel()[0] for k in test])
        except Exception as exc:  # an ill-posed fit (coincident points, ...)
            entry["status"] = f"fit failed: {one_line(exc)}"
            continue
        entry["predicted"] = [float(v) for v in pred]
        if test:
            err = pred - y[test, j]
            entry["rms"] = float(np.sqrt(np.mean(err ** 2)))
            entry["max_abs_error"] = float(np.max(np.abs(err)))
            spread = float(np.ptp(y[:, j]))
            entry["rms_relative"] = entry["rms"] / spread if spread > 0 else None
            ss_tot = float(np.sum((y[test, j] - np.mean(y[test, j])) ** 2))
            if len(test) >= 2 and ss_tot > 0:
                entry["r2"] = 1.0 - float(np.sum(err ** 2)) / ss_tot
    return out


def scaled_inputs(results, factors):
    """The factors of some points scaled to [0, 1] by the factors' ranges."""
    lo = np.array([f.lower for f in factors], float)
    span = np.array([f.upper - f.lower for f in factors], float)
    x = np.array([[r["inputs"][f.name] for f in factors] for r in results], float)
    return (x - lo) / np.where(span > 0, span, 1.0)


# ------------------------------------------------------------------------------------------
# outputs
# ------------------------------------------------------------------------------------------
def csv_columns(study):
    """The columns of doe.csv."""
    return (["point"] + [f.name for f in study.factors] + list(study.responses)
            + ["status", "wall_s", "rank", "message"])


def _cell(value):
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)


def write_doe_csv(path, study, results):
    """doe.csv: one row per point, its factors, responses (empty where it failed), status,
    wall time (s), rank and failure message; numbers written exactly (``repr``)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(csv_columns(study))
    for r in results:
        writer.writerow([r["point"]] + [_cell(r["inputs"][f.name]) for f in study.factors]
                        + [_cell(r["responses"][name]) for name in study.responses]
                        + [r["status"], f"{r['wall_s']:.3f}", r["rank"], r["message"]])
    Path(path).write_text(buf.getvalue())


class _MissionResults(om.ExplicitComponent):
    """The responses of the DOE's missions, flown beforehand (on every rank), by their
    factors: what doe.sql records of each point. A failed point raises ``om.AnalysisError``
    (its responses NaN), so the recorder marks its case failed."""

    def initialize(self):
        self.options.declare("factors", types=list, desc="[(variable, units)] of the factors")
        self.options.declare("responses", types=list,
                             desc="[(variable, units)] of the responses")
        self.options.declare("results", types=dict,
                             desc="{factor values: (point, status, message, response values)}")

    def setup(self):
        for var, units in self.options["factors"]:
            self.add_input(var, val=0.0, units=units)
        for var, units in self.options["responses"]:
            self.add_output(var, val=np.nan, units=units)

    def compute(self, inputs, outputs):
        key = tuple(float(inputs[var][0]) for var, _ in self.options["factors"])
        point, status, message, values = self.options["results"][key]
        for (var, _), value in zip(self.options["responses"], values):
            outputs[var] = value
        if status != "ok":
            raise om.AnalysisError(f"point {point} {status}: {message}")


class _RecordingDOEDriver(om.DOEDriver):
    """``om.DOEDriver`` that records each case's success flag and message: OpenMDAO 3.45's
    keeps them (``_run_case``) but records every case as a success."""

    def _get_recorder_metadata(self, case_name):
        meta = super()._get_recorder_metadata(case_name)
        run = getattr(self, "_metadata", None)
        if run:
            meta["success"] = run["success"]
            lines = [line for line in run["msg"].splitlines() if line.strip()]
            meta["msg"] = lines[-1].removeprefix("openmdao.core.analysis_error.") if lines \
                else ""
        return meta


def write_doe_sql(path, study, results):
    """doe.sql: the points as OpenMDAO's own DOE records them.

    An ``om.DOEDriver`` (``om.ListGenerator`` of the points) on a problem of the factors
    (an ``om.IndepVarComp``, the design variables) and the missions' responses
    (:class:`_MissionResults`): ``om.CaseReader(path).get_cases("driver")`` gives one case
    per point in order, ``case.get_design_vars()`` its factors, ``case[response]`` its
    responses, ``case.success`` / ``case.msg`` whether it flew. Names are the dotted names
    with colons for dots (``vehicle:m_empty_payload_kg``, ``max_K:fuel_tank``).
    """
    factors = [(f.var, f.units) for f in study.factors]
    responses = [(_var(r), units_of(r)) for r in study.responses]
    table = {}
    for r in results:
        key = tuple(float(r["inputs"][f.name]) for f in study.factors)
        table.setdefault(key, (r["point"], r["status"], r["message"],
                               [r["responses"][name] for name in study.responses]))
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("factors", om.IndepVarComp(), promotes=["*"])
    for f in study.factors:
        ivc.add_output(f.var, val=float(f.lower), units=f.units)
        prob.model.add_design_var(f.var, lower=f.lower, upper=f.upper)
    prob.model.add_subsystem("missions", _MissionResults(factors=factors, responses=responses,
                                                         results=table), promotes=["*"])
    cases = [[(f.var, float(r["inputs"][f.name])) for f in study.factors] for r in results]
    prob.driver = _RecordingDOEDriver(om.ListGenerator(cases))
    with ScratchFile(path) as scratch:
        prob.driver.add_recorder(om.SqliteRecorder(str(scratch.path), record_viewer_data=False))
        prob.driver.recording_options["includes"] = ["*"]
        prob.setup()
        prob.run_driver()
        prob.cleanup()


def doe_record(study, results, surrogate, wall_s, ranks):
    """The content of doe.json: the study's settings, factors, responses, points (a failed
    point's responses null), the surrogate's check, the number of ranks and ``wall_s``, the
    seconds from the command's start to the gathered results (validation and missions)."""
    counts = {s: sum(r["status"] == s for r in results) for s in STATUSES}
    return {
        "case": study.case.name,
        "case_file": str(study.path) if study.path is not None else None,
        "generator": study.settings["generator"],
        "settings": {k: v for k, v in study.settings.items() if k != "factors"},
        "factors": [{"name": f.name, "kind": f.kind.__name__, "lower": f.lower,
                     "upper": f.upper, "values": list(f.values), "units": f.units}
                    for f in study.factors],
        "responses": [{"name": r, "units": units_of(r)} for r in study.responses],
        "points": [{**{k: v for k, v in r.items() if k != "fuel_total_kg"},
                    "responses": {n: (None if math.isnan(v) else v)
                                  for n, v in r["responses"].items()}} for r in results],
        "counts": counts,
        "surrogate": surrogate,
        "ranks": ranks,
        "wall_s": wall_s,
    }


def analyse(study, results):
    """The surrogate check of a DOE's results (None: no surrogate asked for)."""
    s = study.settings
    if s["surrogate"] == "none":
        return None
    ok = [r for r in results if r["status"] == "ok"
          and all(math.isfinite(r["responses"][n]) for n in study.responses)]
    if not ok:
        return {"kind": s["surrogate"], "train": [], "holdout": [], "responses": {
            n: {"status": "no successful point"} for n in study.responses}}
    y = np.array([[r["responses"][n] for n in study.responses] for r in ok], float)
    return fit_surrogates(scaled_inputs(ok, study.factors), y, s["surrogate"], s["holdout"],
                          s["seed"], study.responses, points=[r["point"] for r in ok])


def write_outputs(folder, study, results, wall_s, ranks):
    """doe.csv, doe.sql, doe.json, the plots and report.html of a finished DOE in
    ``folder``; returns the doe.json content."""
    folder = Path(folder)
    surrogate = analyse(study, results)
    write_doe_csv(folder / "doe.csv", study, results)
    write_doe_sql(folder / "doe.sql", study, results)
    record = doe_record(study, results, surrogate, wall_s, ranks)
    record["plots"] = write_doe_report(folder, record)
    atomic_write_json(folder / DOE_MARKER, record)
    return record


# ------------------------------------------------------------------------------------------
# the command
# ------------------------------------------------------------------------------------------
def run_doe(case, out=None, verbose=False):
    """Run the design of experiments of a case file (the ``t2t doe`` command).

    Parameters
    ----------
    case : path-like or dict
        A mission case with a ``[doe]`` section (:func:`load_doe`).
    out : path-like, optional
        Output folder (``reports/<case name>_doe/`` by default), replaced only when the DOE
        finishes; a failed or interrupted one leaves it as it was and keeps what it wrote
        as ``<out>.failed/`` (:class:`~t2t_mdao.output.RunFolder`).
    verbose : bool
        Print one line per point and where the results are.

    Returns
    -------
    dict or None
        The content of doe.json (on rank 0 of a parallel DOE; None on the other ranks).

    Notes
    -----
    Under MPI (``mpiexec -n N t2t doe ...``) rank r flies points r+1,
    r+1+N, ... (round-robin), each a serial OpenMDAO problem, into the shared staging
    folder; rank 0 gathers the results and writes the outputs (:func:`mpi_world`).
    """
    t0 = time.perf_counter()
    comm = mpi_world()
    rank, size = (comm.rank, comm.size) if comm is not None else (0, 1)
    study = load_doe(case)
    folder = RunFolder(out, default=f"{study.case.name}{DOE_SUFFIX}", kind="doe")
    n = len(study.points)
    if verbose and rank == 0:
        ranks = f" on {size} MPI ranks" if size > 1 else ""
        print(f"doe {study.case.name}: {n} points ({study.settings['generator']}, "
              f"{len(study.factors)} factors){ranks}", flush=True)
    with staging(folder, comm) as staged:
        mine = []
        for index in range(rank + 1, n + 1, size):
            result = fly_point(study, index, staged)
            result["rank"] = rank
            mine.append(result)
            if verbose:
                print(progress_line(result, n, study.factors, rank if size > 1 else None),
                      flush=True)
        gathered = gather(comm, mine) if comm is not None else [mine]
        if rank != 0:
            return None
        results = sorted((r for part in gathered for r in part), key=lambda r: r["point"])
        record = write_outputs(staged, study, results, time.perf_counter() - t0, size)
    if verbose:
        print(format_doe(record, folder.final), flush=True)
    return record


def format_doe(record, where):
    """A few lines of a finished DOE for the terminal."""
    c = record["counts"]
    lines = [f"doe {record['case']}: {len(record['points'])} points ({c['ok']} ok, "
             f"{c['failed']} failed, {c['error']} errors) flown in {record['wall_s']:.1f} s on "
             f"{record['ranks']} process{'es' if record['ranks'] > 1 else ''} -> {where}"]
    sur = record.get("surrogate")
    if sur:
        parts = []
        for name, e in sur["responses"].items():
            if e.get("rms") is not None:
                r2 = f"R^2 {e['r2']:.4f}, " if e.get("r2") is not None else ""
                parts.append(f"{name} {r2}RMS {e['rms']:.4g}")
            else:
                parts.append(f"{name} {e['status']}")
        lines.append(f"  surrogate ({sur['kind']}, {len(sur['holdout'])} held back): "
                     + "; ".join(parts))
    return "\n".join(lines)
