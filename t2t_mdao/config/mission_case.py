"""Mission case files: schema, loading and validation of the profile and duty-cycle tables.

A mission case (``cases/*.toml``) names its data tables relative to itself. Everything is
validated before anything is built or written; a problem is a one-line
:class:`~t2t_mdao.errors.UserInputError` naming the field and the allowed range.
"""

from dataclasses import dataclass, field
from pathlib import Path

from t2t_mdao.components.constants import DEFAULT_FAN_PR_MAX, FT
from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.config.casefile import (
    Field,
    case_section,
    check_number,
    read_toml,
    resolve_includes,
    resolve_path,
    validate,
)
from t2t_mdao.config.data import cases_dir, read_csv, read_hx_sizes, read_jp8_surrogate
from t2t_mdao.config.doe_case import DOE_SCHEMA
from t2t_mdao.config.drag_polar import check_polar_covers, read_polar_csv
from t2t_mdao.config.optimize_case import OPTIMIZE_SCHEMA
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.errors import UserInputError

#: The exchanger models a mission flies (``hx.model``, ``thermal.models``): the transient
#: offset-strip-fin core, or the original's lumped model.
HX_MODELS = ("transient_osf", "original_lumped")

#: Case-file schema of the ``[thermal]`` section.
THERMAL_SCHEMA = {
    "enabled": Field(bool, False, doc="fly the APTMS, FTMS and the six exchangers"),
    "cooling_air": Field(str, "ram", choices=("ram", "fan_bleed"),
                         doc="source of the HX 1-3 and VCS cooling air"),
    "ipp_electrical_share": Field(float, 0.8, lo=0.0, hi=1.0,
                                  doc="share of the electrical demand the IPP generator supplies"),
    "ipp_loads": Field(str, "all", choices=("duty", "all"),
                       doc="loads the IPP generator shares: the duty cycles, or also the "
                           "thermal systems' pumps, fans and VCS"),
    "ipp_generator_rating_W": Field(float, 8.0e5, lo=1.0e4, hi=5.0e6,
                                    doc="electrical rating of the IPP starter-generator: its "
                                        "share is capped there (smoothly), the engines "
                                        "supply the rest"),
    "n_axial": Field(int, 6, lo=1, hi=40, doc="axial nodes of each transient exchanger"),
    "hx_dynamics": Field(str, "quasi_steady", choices=("quasi_steady", "transient"),
                         doc="exchanger wall and fluid temperatures: at their steady state at "
                             "every node (their time constants, 0.03-0.4 s, are far below the "
                             "segments: docs/numerics.md) or as dymos states"),
    "correlation": Field(str, "manglik_bergles", choices=("manglik_bergles", "gnielinski"),
                         doc="film-coefficient correlation of the transient exchangers"),
    "pumping_efficiency": Field(float, 0.7, lo=0.1, hi=1.0,
                                doc="fans and pumps that push the streams through the exchangers"),
    "fan_pressure_ratio_max": Field(float, DEFAULT_FAN_PR_MAX, lo=1.0, hi=3.0,
                                    doc="largest pressure ratio of a cooling-air fan: a "
                                        "mission limit and an optimization constraint with "
                                        "the engineering physics (hx_sizing.physics, "
                                        "docs/model.md §7.11)"),
    "models": Field(dict, {}, doc="per-HX model overrides: keys the ids of the sizing case's "
                                  "design points, values the models hx.model allows, e.g. "
                                  "{ \"4\" = \"original_lumped\" }"),
    "bleed_T_max_K": Field(float, 450.0, lo=300.0, hi=900.0,
                           doc="precooler outlet limit of the HPC bleed"),
    "bleed_P_max_Pa": Field(float, 3.5e5, lo=1.5e5, hi=3.0e6,
                            doc="PRSOV regulated pressure of the HPC bleed"),
    "T_tank_initial_K": Field(float, 0.0, lo=0.0, hi=420.0,
                              doc="initial fuel temperature; 0 = ambient at the mission start"),
    "parameters": Field(dict, {}, doc="overrides of the APTMS/FTMS parameters "
                                      "(components/thermal/parameters.py)"),
}

#: Schema of a mission case (sections and fields; every default is documented here once).
MISSION_SCHEMA = {
    "case": case_section(),
    "mission": {
        "profile": Field(str, "data/mission_profile.csv", path=True,
                         doc="segment table (docs/model.md §3.1)"),
        "reps_duty": Field(str, "data/reps_duty.csv", path=True, doc="REPS duty cycle"),
        "hpeas_duty": Field(str, "data/hpeas_duty.csv", path=True, doc="HPEAS duty cycle"),
        "segments": Field(int, 0, lo=0, hi=1000,
                          doc="fly only the first N segments of the profile (0: all of them); "
                              "for quick studies and the benchmarks"),
        "segment_length_s": Field(float, 100.0, lo=5.0, hi=5000.0,
                                  doc="target length of a collocation segment, s"),
        "min_segments": Field(int, 4, lo=1, hi=1000,
                              doc="minimum segments per phase (segment 1, 78 s from Mach 0, "
                                  "needs 4)"),
        "order": Field(int, 3, choices=(3, 5, 7), doc="Gauss-Lobatto transcription order"),
        "acceleration_term": Field(bool, False,
                                   doc="add m dV/dt to the thrust requirement (docs/model.md §4)"),
        "dead_state": Field(str, "local_ambient", choices=("local_ambient", "fixed"),
                            doc="exergy dead state: local ambient or 298.15 K / 101.325 kPa"),
        "fuel_exergy": Field(str, "lhv", choices=("lhv", "surrogate"),
                             doc="fuel flow exergy H*: the LHV or the JP-8 surrogate's Gibbs "
                                 "energy at the dead state (docs/model.md §8)"),
        "fuel_surrogate": Field(str, "data/jp8_surrogate.csv", path=True,
                                doc="surrogate mixture of the 'surrogate' fuel exergy (its "
                                    "formation data: jp8_surrogate_thermo.csv beside it)"),
    },
    "vehicle": {
        "S_ref_m2": Field(float, 478.0, lo=1.0, hi=5000.0, doc="reference area, m^2"),
        "m_empty_payload_kg": Field(float, 92000.0, lo=1.0e3, hi=1.0e6,
                                    doc="empty plus payload mass, kg"),
        "m_fuel_initial_kg": Field(float, 25000.0, lo=0.0, hi=5.0e5, lo_open=True,
                                   doc="fuel at the start of the mission, kg"),
        "drag_polar": Field(str, "data/drag_polar.csv", path=True, doc="C_D(Mach, C_L) table"),
        "CL_max": Field(float, 1.0, lo=0.2, hi=3.0, doc="maximum lift coefficient"),
        "mach_floor": Field(float, 0.05, lo=1e-3, hi=0.3,
                            doc="smooth floor of the aerodynamic Mach number"),
    },
    "electrical": {
        "generator_efficiency": Field(float, 0.90, lo=0.3, hi=1.0,
                                      doc="engine-driven generators, shaft to electric"),
    },
    "engine": {
        "n_engines": Field(int, 4, lo=1, hi=16, doc="installed engines"),
        "parameters": Field(dict, {}, doc="overrides of the turbofan's cycle parameters"),
    },
    "hx": {
        "model": Field(str, "transient_osf", choices=HX_MODELS,
                       doc="heat-exchanger model flown in the mission"),
        "sizes": Field(str, "data/hx_sizes_global.json", path=True,
                       doc="hx_sizing.json of `t2t size-hx` giving each exchanger's design"),
        "sizing_method": Field(str, "global", choices=("local", "global"),
                               doc="which method's design to take from the sizes file"),
        "sizing_case": Field(str, "hx_sizing.toml", path=True,
                             doc="sizing case: design points, eta_0, material, ntu split"),
    },
    "solver": {
        "newton_maxiter": Field(int, 50, lo=1, hi=1000, doc="Newton iterations per phase"),
        "newton_atol": Field(float, 1e-8, lo=0.0, hi=1.0, lo_open=True, doc="Newton atol"),
        "newton_rtol": Field(float, 1e-10, lo=0.0, hi=1.0, lo_open=True, doc="Newton rtol"),
        "newton_floor_atol": Field(float, 1e-7, lo=0.0, hi=1.0, lo_open=True,
                                   doc="a phase whose residual norm stalls for 5 iterations "
                                       "at or below this norm has reached the round-off "
                                       "floor of its arithmetic and is converged (counted: "
                                       "round_off_stops); a stall above it fails"),
        "ode_solver": Field(str, "newton", choices=("newton", "none"),
                            doc="thermal cases: a Newton solve of each ODE's own loops (bleed, "
                                "offtake, fuel temperature, quasi-steady exchangers) inside "
                                "every phase iteration ('none': the phase's Newton alone)"),
        "predictor": Field(bool, True,
                           doc="thermal cases with ode_solver = 'newton': a predictor stage "
                               "before each phase's nested solve (t2t_mdao/mission/solvers.py): "
                               "the loops solved inside its first predictor_sub_solves iterations "
                               "only, then Newton on the whole phase to predictor_atol"),
        "predictor_sub_solves": Field(int, 2, lo=0, hi=1000,
                                      doc="predictor iterations with the ODE's loops solved "
                                          "inside"),
        "predictor_warm_sub_solves": Field(int, 0, lo=0, hi=1000,
                                           doc="the same for a phase started from its own "
                                               "converged solution (an optimizer's next "
                                               "iterate, a re-run): 0 is plain Newton from "
                                               "the start"),
        "predictor_atol": Field(float, 1e-6, lo=0.0, hi=1.0, lo_open=True,
                                doc="residual norm where the predictor hands over to the "
                                    "nested solve (above the plain Newton norm's round-off, "
                                    "~5e-8 in the integrated case)"),
        "predictor_maxiter": Field(int, 20, lo=1, hi=1000,
                                   doc="predictor iterations before it is given up (the "
                                       "phase then solved nested from its seeds)"),
    },
    "thermal": THERMAL_SCHEMA,
}

PROFILE_COLUMNS = ("segment", "description", "duration_s", "mach_start", "mach_end",
                   "alt_start_ft", "alt_end_ft")


@dataclass
class Segment:
    """One mission segment: a dymos phase with linear altitude and Mach ramps."""

    index: int
    description: str
    t_start: float  # s
    duration: float  # s
    mach: tuple  # (start, end)
    alt_m: tuple  # (start, end), m
    duty: dict = field(default_factory=dict)  # {signal: (start, end)}

    @property
    def name(self):
        return f"seg{self.index:02d}"


@dataclass
class MissionCase:
    """A validated mission case."""

    name: str
    data: dict  # the validated TOML sections
    segments: list
    polar: dict
    duty_units: dict
    path: Path = None
    fuel_surrogate: object = None  # SurrogateFuel of the 'surrogate' fuel exergy

    @property
    def duration(self):
        return sum(s.duration for s in self.segments)


#: Physical range of each kind of profile cell: segment durations up to a day, the Mach
#: numbers of this (subsonic) vehicle model, altitudes from below sea level (Dead Sea
#: airfields) to the ceiling of the standard atmosphere used (dymos' 1976 tables).
PROFILE_RANGES = {"duration_s": (0.0, 86400.0), "mach": (0.0, 0.95),
                  "alt_ft": (-1000.0, 60000.0)}
#: Physical range of the duty-cycle signals by units: powers 0-100 MW, temperatures of
#: coolants and hydraulics 150-600 K.
DUTY_RANGES = {"W": (0.0, 1.0e8), "K": (150.0, 600.0)}


def read_profile(path):
    """Read and check a mission profile table; returns a list of :class:`Segment`.

    Every cell a finite number inside :data:`PROFILE_RANGES`, the segments numbered 1, 2, ...
    and continuous in Mach and altitude.
    """
    rows = read_csv(path, required=PROFILE_COLUMNS)
    segments, t = [], 0.0
    for k, r in enumerate(rows, start=1):
        w = f"{path}: segment {r['segment']} "
        if r["segment"] != str(k):
            raise UserInputError(f"{path}: segments must be numbered 1, 2, ... in order; "
                                 f"row {k} has segment = {r['segment']!r}")
        dur = check_number(r["duration_s"], "duration_s", w)
        if dur <= 0:
            raise UserInputError(f"{w}duration_s = {dur:g} is out of range; "
                                 "allowed duration_s > 0")
        dur = check_number(r["duration_s"], "duration_s", w, *PROFILE_RANGES["duration_s"],
                           lo_open=True)
        mach = tuple(check_number(r[f"mach_{e}"], f"mach_{e}", w, *PROFILE_RANGES["mach"])
                     for e in ("start", "end"))
        alt = tuple(check_number(r[f"alt_{e}_ft"], f"alt_{e}_ft", w, *PROFILE_RANGES["alt_ft"])
                    for e in ("start", "end"))
        if segments:
            prev = segments[-1]
            if abs(prev.mach[1] - mach[0]) > 1e-9 or abs(prev.alt_m[1] / FT - alt[0]) > 1e-6:
                raise UserInputError(f"{w}starts at Mach {mach[0]:g}, {alt[0]:g} ft but segment "
                                     f"{prev.index} ends at Mach {prev.mach[1]:g}, "
                                     f"{prev.alt_m[1] / FT:g} ft; segments must be continuous")
        segments.append(Segment(index=k, description=r["description"], t_start=t,
                                duration=dur, mach=mach, alt_m=(alt[0] * FT, alt[1] * FT)))
        t += dur
    return segments


#: Units of the duty-cycle signals, by column-name suffix.
_DUTY_UNITS = {"_W": "W", "_K": "K"}
#: Columns of a duty-cycle table besides its signals.
DUTY_COLUMNS = ("segment", "time_s")


def read_duty(path, segments):
    """Read a duty-cycle table keyed by segment end; attach (start, end) values to segments.

    Every signal cell a finite number inside :data:`DUTY_RANGES` (by the units its column's
    suffix gives). Returns ``{signal: units}``.
    """
    rows = read_csv(path, required=DUTY_COLUMNS)
    n = len(segments)
    if len(rows) != n + 1:
        raise UserInputError(f"{path}: needs {n + 1} rows (segment 0 = mission start, then "
                             f"1..{n}); it has {len(rows)}")
    signals = [c for c in rows[0] if c not in DUTY_COLUMNS]
    units = {}
    for sig in signals:
        unit = next((u for suf, u in _DUTY_UNITS.items() if sig.endswith(suf)), None)
        if unit is None:
            raise UserInputError(f"{path}: column {sig} must end in _W (power) or _K "
                                 f"(temperature) so that its units are known")
        units[sig] = unit
    t_ends = [0.0] + [s.t_start + s.duration for s in segments]
    values = []
    for k, r in enumerate(rows):
        w = f"{path}: segment {k} "
        if r["segment"] != str(k):
            raise UserInputError(f"{path}: row {k + 1} must have segment = {k}")
        t = check_number(r["time_s"], "time_s", w)
        if abs(t - t_ends[k]) > 1e-6:
            raise UserInputError(f"{w}time_s = {t:g} does not match the profile; "
                                 f"allowed time_s = {t_ends[k]:g}")
        values.append({sig: check_number(r[sig], sig, w, *DUTY_RANGES[units[sig]])
                       for sig in signals})
    for seg in segments:
        for sig in signals:
            seg.duty[sig] = (values[seg.index - 1][sig], values[seg.index][sig])
    return units


def read_case_file(path):
    """The content of a mission case file, with the case files it includes underneath
    (:func:`~t2t_mdao.config.casefile.resolve_includes`): a dict :func:`load_mission_case`
    takes (for a case in ``cases/``, whose relative paths it resolves from there)."""
    path = Path(path)
    return resolve_includes(read_toml(path), path.parent, MISSION_SCHEMA, f"{path}: ",
                            chain=(path.resolve(),))


def _check_polar(data, base, where, segments):
    """The drag polar of ``vehicle.drag_polar``, read and checked, its Mach grid covering the
    aerodynamic Mach numbers of the flown segments (floored at ``vehicle.mach_floor``)."""
    path = resolve_path(data["vehicle"]["drag_polar"], base, "vehicle.drag_polar", where)
    machs = [m for seg in segments for m in seg.mach]
    try:
        polar = read_polar_csv(path)
        check_polar_covers(polar, max(min(machs), data["vehicle"]["mach_floor"]), max(machs),
                           path)
    except UserInputError as exc:
        raise UserInputError(f"{where}vehicle.drag_polar: {exc}") from None
    return polar


def _check_parameters(data, where):
    """``engine.parameters`` and ``thermal.parameters`` built as the model builds them, every
    override checked against its declared range, and the APTMS's engines those of the case."""
    try:
        TurbofanParameters.from_mapping(data["engine"]["parameters"], where="engine.parameters")
        thermal = ThermalParameters.from_dict(data["thermal"]["parameters"],
                                              where="thermal.parameters")
    except ValueError as exc:
        raise UserInputError(f"{where}{exc}") from None
    n_eng = data["engine"]["n_engines"]
    if data["thermal"]["enabled"] and thermal.aptms.n_engines != n_eng:
        raise UserInputError(f"{where}thermal.parameters.aptms.n_engines = "
                             f"{thermal.aptms.n_engines} must equal engine.n_engines = {n_eng}")


def _check_exchangers(data, base, where):
    """The sizing case (``hx.sizing_case``), the designs (``hx.sizes``) of its exchangers and
    the per-HX models (``thermal.models``: ids of its design points, models ``hx.model``
    allows), all read and checked as the mission's pre-mission sizing reads them."""
    h = data["hx"]
    sizing_path = resolve_path(h["sizing_case"], base, "hx.sizing_case", where)
    try:
        points, _, settings = load_sizing_case(sizing_path)
    except UserInputError as exc:
        raise UserInputError(f"{where}hx.sizing_case: {exc}") from None
    if settings.physics == "engineering":
        # the original's lumped model has no pressure drop of its own to make compressible
        models = {**{i: h["model"] for i in points}, **data["thermal"]["models"]}
        lumped = sorted(i for i, m in models.items() if m == "original_lumped")
        if lumped:
            raise UserInputError(f"{where}HX {lumped[0]} flies the original_lumped model, "
                                 f"which needs hx_sizing.physics = 'original' in "
                                 f"hx.sizing_case; allowed with 'engineering': transient_osf")
    sizes_path = resolve_path(h["sizes"], base, "hx.sizes", where)
    try:
        read_hx_sizes(sizes_path, method=h["sizing_method"], ids=list(points))
    except UserInputError as exc:
        raise UserInputError(f"{where}{exc}") from None
    for hx_id, model in data["thermal"]["models"].items():
        if hx_id not in points:
            raise UserInputError(f"{where}thermal.models.{hx_id} names no HX; allowed ids: "
                                 f"{', '.join(points)}")
        if model not in HX_MODELS:
            raise UserInputError(f"{where}thermal.models.{hx_id} = {model!r} is not allowed; "
                                 f"allowed: {', '.join(HX_MODELS)}")


def load_mission_case(case):
    """Load and validate a mission case from a TOML path or a dict.

    Everything the case names is read and checked here, before anything is built or
    written: the schema's fields (and an ``[optimize]`` section's), the profile and duty
    tables, the drag polar (covering the flown Mach numbers), the fuel surrogate, the engine
    and thermal parameters, the sizing case and the exchangers' designs.

    Parameters
    ----------
    case : path-like or dict
        Dict cases resolve relative paths from the shipped ``cases/`` folder. A case may
        build on another (``include = "other.toml"``:
        :func:`~t2t_mdao.config.casefile.resolve_includes`).

    Returns
    -------
    MissionCase

    Raises
    ------
    UserInputError
        One line naming the file, the field and the allowed range.
    """
    if isinstance(case, dict):
        raw, base, where, path = case, cases_dir(), "case: ", None
    else:
        path = Path(case)
        raw, base, where = read_case_file(path), path.parent, f"{path}: "
    raw = resolve_includes(raw, base, MISSION_SCHEMA, where)  # a dict's include
    data = validate(MISSION_SCHEMA, raw, where=where, allow_extra=True)
    for key in raw:
        if key not in MISSION_SCHEMA and key not in EXTRA_SECTIONS:
            raise UserInputError(f"{where}{key} is not a known section; allowed: "
                                 f"{', '.join(list(MISSION_SCHEMA) + list(EXTRA_SECTIONS))}")
    for key, schema in EXTRA_SECTIONS.items():  # checked again with the study's overrides
        validate(schema, raw.get(key, {}), prefix=f"{key}.", where=where)
    m = data["mission"]
    segments = read_profile(resolve_path(m["profile"], base, "mission.profile", where))
    units = {}
    for key in ("reps_duty", "hpeas_duty"):
        duty = read_duty(resolve_path(m[key], base, f"mission.{key}", where), segments)
        twice = sorted(set(duty) & set(units))
        if twice:
            raise UserInputError(f"{where}mission.{key}: column {twice[0]} is also in "
                                 f"mission.reps_duty; allowed: each signal in one table")
        units.update(duty)
    if m["segments"] > len(segments):
        raise UserInputError(f"{where}mission.segments = {m['segments']} exceeds the profile's "
                             f"{len(segments)} segments; allowed 0..{len(segments)}")
    if m["segments"]:
        segments = segments[:m["segments"]]
    polar = _check_polar(data, base, where, segments)
    surrogate = None
    if m["fuel_exergy"] == "surrogate":
        sur_path = resolve_path(m["fuel_surrogate"], base, "mission.fuel_surrogate", where)
        try:
            surrogate = read_jp8_surrogate(sur_path, sur_path.parent / "jp8_surrogate_thermo.csv")
        except UserInputError as exc:
            raise UserInputError(f"{where}mission.fuel_surrogate: {exc}") from None
    _check_parameters(data, where)
    _check_exchangers(data, base, where)
    return MissionCase(name=data["case"]["name"], data=data, segments=segments, polar=polar,
                       duty_units=units, path=path, fuel_surrogate=surrogate)


#: Sections a mission case may hold that the study reading them validates (with its
#: command-line overrides): name -> schema.
EXTRA_SECTIONS = {"optimize": OPTIMIZE_SCHEMA, "doe": DOE_SCHEMA}
