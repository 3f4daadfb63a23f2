"""Bad input to the five `t2t` commands: a user error, told in one line, that harms nothing.

A table of probes (:data:`PROBES`), each one bad input to ``size-hx``, ``run``, ``optimize``,
``report`` or ``compare``: a command-line flag, a case file, a data table, the ``hx.sizes``
JSON, the engine and thermal parameters, an output folder, a run folder to report or compare,
and a few missions that run out of fuel. Every probe is built from the shipped case files and
tables (copied into the test's folder, then one thing edited) and checks that ``t2t``

* exits with status 2 (a user error);
* prints exactly one line on stderr, ``t2t <command>: error: ...``, naming the field (the
  probe's fragments: the dotted case field, the flag, the table and its column), and no
  traceback anywhere;
* prints nothing on stdout when the error is found before any work starts (all probes but
  the ``runtime`` ones, which fly part of a mission first);
* leaves every file it was given as it was: a copy of a real run folder (the session
  fixture :func:`run_dir`, one short mission) stands where a probe writes, and after the
  probe every file of the test's folder has the same bytes, none added, none removed, and
  nothing appeared beside that folder or at the absolute paths a probe names.

The table is plain data (:class:`Probe`) so that a script can run the same probes as
subprocesses against another version of the code; :func:`prepare`, :func:`snapshot` and
:func:`problems` are what it shares with the test.
"""

import csv
import io
import json
import math
import os
import re
import shutil
import tomllib
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import pytest

from t2t_mdao.config.data import cases_dir, data_path

from helpers import folder_snapshot

#: Data tables a probe folder gets a copy of (``data/`` beside its case files).
DATA_FILES = ("mission_profile.csv", "reps_duty.csv", "hpeas_duty.csv", "drag_polar.csv",
              "hx_sizes_global.json", "hx_design_points.csv", "hx_bounds.csv",
              "jp8_surrogate.csv", "jp8_surrogate_thermo.csv")
#: Case files a probe folder gets a copy of (a mission case names its sizing case).
CASE_FILES = ("hx_sizing.toml",)
#: Marks a case field to delete (:meth:`Ctx.case`).
DELETE = object()
#: A byte that is not UTF-8 (Latin-1 e-acute).
NOT_UTF8 = b"\xe9"


# ------------------------------------------------------------------------------------------
# TOML: the shipped cases read, edited and written back
# ------------------------------------------------------------------------------------------
def _toml_key(key):
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def toml_value(value):
    """``value`` as a TOML value (tables inline)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        if not value:
            return "{}"
        return "{ " + ", ".join(f"{_toml_key(k)} = {toml_value(v)}"
                                for k, v in value.items()) + " }"
    raise TypeError(f"no TOML form for {value!r}")


def dump_toml(data):
    """A case (nested dict) as TOML text: top-level tables as sections, deeper ones inline."""
    lines = [f"{_toml_key(k)} = {toml_value(v)}" for k, v in data.items()
             if not isinstance(v, dict)]
    for key, table in data.items():
        if isinstance(table, dict):
            lines.append(f"\n[{_toml_key(key)}]")
            lines += [f"{_toml_key(k)} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def _merge(base, over):
    out = dict(base)
    for key, value in over.items():
        out[key] = (_merge(out[key], value) if isinstance(value, dict)
                    and isinstance(out.get(key), dict) else value)
    return out


def shipped_case(name):
    """A shipped case file (``cases/<name>``) as a dict, the files it includes merged in."""
    data = tomllib.loads((cases_dir() / name).read_text())
    parent = data.pop("include", None)
    return _merge(shipped_case(parent), data) if parent else data


def set_field(data, dotted, value):
    """Set (or with :data:`DELETE` remove) the dotted field of a case dict, in place."""
    *tables, key = dotted.split(".")
    for name in tables:
        data = data.setdefault(name, {})
    if value is DELETE:
        data.pop(key, None)
    else:
        data[key] = value


# ------------------------------------------------------------------------------------------
# CSV: one cell, row or column of a copied table edited
# ------------------------------------------------------------------------------------------
def read_rows(path):
    """The rows of a CSV file, header first (lists of str)."""
    return list(csv.reader(io.StringIO(Path(path).read_text())))


def write_rows(path, rows):
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    Path(path).write_text(buf.getvalue())


def set_cell(path, row, column, value):
    """Data row ``row`` (1 = the first after the header), column named ``column``."""
    rows = read_rows(path)
    rows[row][rows[0].index(column)] = value
    write_rows(path, rows)


def find_row(path, column, value):
    """Index of the first data row whose ``column`` is ``value``."""
    rows = read_rows(path)
    col = rows[0].index(column)
    return next(i for i, r in enumerate(rows) if i and r[col] == value)


def drop_row(path, row):
    rows = read_rows(path)
    del rows[row]
    write_rows(path, rows)


def drop_column(path, column):
    rows = read_rows(path)
    col = rows[0].index(column)
    write_rows(path, [r[:col] + r[col + 1:] for r in rows])


def rename_column(path, column, new):
    rows = read_rows(path)
    rows[0][rows[0].index(column)] = new
    write_rows(path, rows)


def keep_rows(path, n):
    """The header and the first ``n`` data rows only."""
    write_rows(path, read_rows(path)[:n + 1])


def spoil_utf8(path, text):
    """Replace the first ``text`` in a file by itself with a non-UTF-8 byte in it."""
    raw = Path(path).read_bytes()
    assert text.encode() in raw
    Path(path).write_bytes(raw.replace(text.encode(), text.encode() + NOT_UTF8, 1))


# ------------------------------------------------------------------------------------------
# a probe's folder
# ------------------------------------------------------------------------------------------
class Ctx:
    """The folder a probe builds its input in, and what it must leave alone.

    Parameters
    ----------
    tmp : Path
        The probe's folder (also the current folder of the command).
    run_dir : Path
        A finished run folder (the session fixture), copied where a probe writes.
    name : str
        Case name of the probe's cases (unique per probe: one process runs them all).
    """

    def __init__(self, tmp, run_dir, name):
        self.tmp = Path(tmp)
        self.run_dir = run_dir
        self.name = name
        #: absolute paths outside ``tmp`` that must not exist after the probe
        self.forbidden = []
        #: copies of the run folder (relative to ``tmp``) that must stay as they are
        self.guarded = []
        self._copied = False

    def path(self, rel):
        return self.tmp / rel

    def data(self, name=None):
        """Copy the shipped tables (once); return ``data/`` or the copy of table ``name``."""
        if not self._copied:
            (self.tmp / "data").mkdir(parents=True, exist_ok=True)
            for fname in DATA_FILES:
                shutil.copy(data_path(fname), self.tmp / "data" / fname)
            for fname in CASE_FILES:
                shutil.copy(cases_dir() / fname, self.tmp / fname)
            self._copied = True
        return self.tmp / "data" / name if name else self.tmp / "data"

    def case_data(self, edits=None, base="mission.toml", segments=1):
        """A shipped case (dict) with the dotted ``edits`` applied.

        ``[mission] segments`` is ``segments`` (None: left alone), so that a probe wrongly
        accepted flies briefly, and ``case.name`` the probe's unless the edits say otherwise.
        """
        data = shipped_case(base)
        set_field(data, "case.name", self.name)
        if segments is not None:
            set_field(data, "mission.segments", segments)
        for dotted, value in (edits or {}).items():
            set_field(data, dotted, value)
        return data

    def case(self, edits=None, base="mission.toml", file="case.toml", segments=1):
        """The file ``file`` of :meth:`case_data`, beside copies of the tables."""
        self.data()
        return self.write(file, dump_toml(self.case_data(edits, base, segments)))

    def sizing_case(self, edits=None, file="sizing.toml"):
        """A sizing case from the shipped ``hx_sizing.toml`` with the dotted ``edits``."""
        return self.case(edits, base="hx_sizing.toml", file=file, segments=None)

    def sizes(self, edit):
        """``data/sizes.json``: the shipped ``hx_sizes_global.json`` passed through ``edit``
        (a function of the dict returning the new content: a dict, a list or raw text)."""
        new = edit(json.loads(data_path("hx_sizes_global.json").read_text()))
        path = self.data() / "sizes.json"
        if isinstance(new, bytes):
            path.write_bytes(new)
        else:
            path.write_text(new if isinstance(new, str) else json.dumps(new, indent=1))
        return "data/sizes.json"

    def write(self, rel, content):
        """Write text or bytes at ``rel``; return its path."""
        path = self.tmp / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
        return path

    def prev(self, rel="prev"):
        """A copy of the fixture run folder at ``rel`` (a previous run that must survive)."""
        dst = self.tmp / rel
        shutil.copytree(self.run_dir, dst)
        self.guarded.append(rel)
        return dst

    def forbid(self, path):
        """Register an absolute path outside the folder that the probe must not create."""
        path = Path(path)
        assert not path.exists(), path
        self.forbidden.append(path)
        return path


@dataclass(frozen=True)
class Probe:
    """One bad input.

    Attributes
    ----------
    id : str
        Readable, unique test id.
    group : str
        What kind of input is bad (the classes of :data:`GROUPS`).
    command : str
        The sub-command (the message starts ``t2t <command>: error:``); ``""`` for the
        top-level parser.
    build : callable
        ``build(ctx) -> argv`` (list of str) writes the probe's files in ``ctx``.
    fragments : tuple of str
        Texts the one-line message must contain (the field, flag, table, column).
    code : int
        Expected exit status.
    runtime : bool
        The error shows only after part of a mission is flown (stdout may hold progress).
    """

    id: str
    group: str
    command: str
    build: Callable = field(repr=False)
    fragments: tuple = ()
    code: int = 2
    runtime: bool = False


#: The classes of bad input, in the order of the table.
GROUPS = ("flags", "case_file", "tables", "hx_sizes", "parameters", "out", "run_folders",
          "runtime")


# ------------------------------------------------------------------------------------------
# argv builders: a probe's command with its edited input, pointed at a copy of a run folder
# ------------------------------------------------------------------------------------------
def run_with(edits=None, base="mission.toml", tables=None, flags=()):
    """``t2t run`` of an edited case, ``--out`` a previous run; ``tables(ctx)`` edits the
    copied tables first."""
    def build(ctx):
        case = ctx.case(edits, base=base)
        if tables:
            tables(ctx)
        return ["run", str(case), "--out", str(ctx.prev()), *flags]
    return build


def thermal_with(edits):
    """``t2t run`` of the thermal baseline case edited (``[thermal] enabled = true``)."""
    return run_with({"thermal.enabled": True, **edits}, base="baseline.toml")


def optimize_with(edits=None, flags=(), base="optimize_fuel.toml", maxiter=True):
    """``t2t optimize`` of an edited case, ``--out`` a previous run, one iteration."""
    def build(ctx):
        case = ctx.case(edits, base=base)
        more = ["--maxiter", "1"] if maxiter else []
        return ["optimize", str(case), *more, "--out", str(ctx.prev()), *flags]
    return build


#: The quickest sizing (if a probe is wrongly accepted): one exchanger, the local method.
ONE_HX = ("--hx", "3", "--method", "local")


def size_hx_with(edits=None, tables=None, case=None):
    """``t2t size-hx --case`` of an edited sizing case (or of ``case(ctx)``), ``--out`` a
    previous run folder."""
    def build(ctx):
        ctx.data()
        path = case(ctx) if case else ctx.sizing_case(edits)
        if tables:
            tables(ctx)
        return ["size-hx", "--case", str(path), *ONE_HX, "--out", str(ctx.prev())]
    return build


def size_hx_flags(*flags):
    """``t2t size-hx`` of the shipped sizing case with ``flags``, ``--out`` a previous run."""
    return lambda ctx: ["size-hx", *flags, "--out", str(ctx.prev())]


def raw_case(text):
    """``t2t run`` of a case file holding ``text`` (str, bytes or ``text(ctx)``), beside the
    tables."""
    def build(ctx):
        ctx.data()
        case = ctx.write("case.toml", text(ctx) if callable(text) else text)
        return ["run", str(case), "--out", str(ctx.prev())]
    return build


def table_edit(fn, name, *args):
    """``tables(ctx)`` that applies ``fn(copy of table name, *args)``."""
    return lambda ctx: fn(ctx.data(name), *args)


def good_case_text(ctx):
    """The text of a good case (the probe's mission case)."""
    return dump_toml(ctx.case_data())


# ------------------------------------------------------------------------------------------
# the probes
# ------------------------------------------------------------------------------------------
def _p(group, pid, command, build, *fragments, **kw):
    return Probe(id=pid, group=group, command=command, build=build, fragments=fragments, **kw)


def _flag_probes():
    opt = lambda *flags: optimize_with(flags=flags, maxiter=False)
    seed = lambda value: size_hx_flags("--hx", "3", "--method", "global", "--seed", value)
    g = "flags"
    return [
        _p(g, "cli-unknown-command", "", lambda c: ["frobnicate"], "frobnicate"),
        _p(g, "cli-no-command", "", lambda c: [], "command"),
        _p(g, "run-no-case", "run", lambda c: ["run"], "case"),
        _p(g, "run-unknown-flag", "run", run_with(flags=("--bogus",)), "--bogus"),
        _p(g, "optimize-no-case", "optimize", lambda c: ["optimize"], "case"),
        _p(g, "optimize-maxiter-negative", "optimize", opt("--maxiter", "-1"), "--maxiter"),
        _p(g, "optimize-maxiter-zero", "optimize", opt("--maxiter", "0"), "--maxiter"),
        _p(g, "optimize-maxiter-abc", "optimize", opt("--maxiter", "abc"), "--maxiter"),
        _p(g, "optimize-maxiter-huge", "optimize", opt("--maxiter", "100000"), "--maxiter"),
        _p(g, "optimize-objective-foo", "optimize", opt("--maxiter", "1", "--objective", "foo"),
           "--objective"),
        _p(g, "optimize-start-x", "optimize", opt("--maxiter", "1", "--start", "x"), "--start"),
        _p(g, "size-hx-hx-9", "size-hx", size_hx_flags("--hx", "9", "--method", "local"), "--hx"),
        _p(g, "size-hx-hx-empty", "size-hx", size_hx_flags("--hx", "", "--method", "local"),
           "--hx"),
        _p(g, "size-hx-method-x", "size-hx", size_hx_flags("--hx", "3", "--method", "x"),
           "--method"),
        _p(g, "size-hx-seed-negative", "size-hx", seed("-1"), "--seed"),
        _p(g, "size-hx-seed-2**31", "size-hx", seed("2147483648"), "--seed"),
        _p(g, "size-hx-seed-abc", "size-hx", seed("abc"), "--seed"),
        _p(g, "size-hx-fin-efficiency-x", "size-hx",
           size_hx_flags(*ONE_HX, "--fin-efficiency", "x"), "--fin-efficiency"),
        _p(g, "report-no-dir", "report", lambda c: ["report"], "dir"),
        _p(g, "compare-no-dirs", "compare", lambda c: ["compare"], "dirs"),
    ]


def _case_name_probe(pid, name, fragments=("case.name",), forbid=None):
    """``t2t run`` of a case named ``name`` into its default folder ``reports/<name>/``."""
    def build(ctx):
        if forbid:
            ctx.forbid(forbid)
        return ["run", str(ctx.case({"case.name": name}))]
    return _p("case_file", pid, "run", build, *fragments)


def _include_cycle(ctx):
    ctx.write("b.toml", 'include = "case.toml"\n')
    return 'include = "b.toml"\n' + good_case_text(ctx)


def _include_malformed(ctx):
    ctx.write("base.toml", "[case\n")
    return 'include = "base.toml"\n' + good_case_text(ctx)


def _folder_case(ctx):
    ctx.path("folder.toml").mkdir()
    return ["run", str(ctx.path("folder.toml")), "--out", str(ctx.prev())]


def _case_file_probes():
    g, run = "case_file", "run"
    field_probes = {
        # id -> (edits of the shipped mission case, the field named)
        "unknown-field": ({"mission.bogus": 1}, "mission.bogus"),
        "unknown-field-vehicle": ({"vehicle.span_m": 52.4}, "vehicle.span_m"),
        "unknown-section": ({"wings": {"span": 3}}, "wings"),
        "section-not-a-table": ({"vehicle": 5}, "vehicle"),
        "segments-string": ({"mission.segments": "one"}, "mission.segments"),
        "segments-float": ({"mission.segments": 1.5}, "mission.segments"),
        "acceleration-term-string": ({"mission.acceleration_term": "yes"},
                                     "mission.acceleration_term"),
        "predictor-int": ({"solver.predictor": 1}, "solver.predictor"),
        "profile-list": ({"mission.profile": ["data/mission_profile.csv"]}, "mission.profile"),
        "hx-sizes-int": ({"hx.sizes": 5}, "hx.sizes"),
        "name-int": ({"case.name": 5}, "case.name"),
        "S_ref-zero": ({"vehicle.S_ref_m2": 0.0}, "vehicle.S_ref_m2"),
        "S_ref-nan": ({"vehicle.S_ref_m2": math.nan}, "vehicle.S_ref_m2"),
        "m_empty-huge": ({"vehicle.m_empty_payload_kg": 5.0e6}, "vehicle.m_empty_payload_kg"),
        "m_fuel-zero": ({"vehicle.m_fuel_initial_kg": 0.0}, "vehicle.m_fuel_initial_kg"),
        "m_fuel-inf": ({"vehicle.m_fuel_initial_kg": math.inf}, "vehicle.m_fuel_initial_kg"),
        "CL_max-5": ({"vehicle.CL_max": 5.0}, "vehicle.CL_max"),
        "mach_floor-zero": ({"vehicle.mach_floor": 0.0}, "vehicle.mach_floor"),
        "generator-efficiency-1.5": ({"electrical.generator_efficiency": 1.5},
                                     "electrical.generator_efficiency"),
        "n_engines-zero": ({"engine.n_engines": 0}, "engine.n_engines"),
        "n_engines-17": ({"engine.n_engines": 17}, "engine.n_engines"),
        "n_engines-float": ({"engine.n_engines": 2.5}, "engine.n_engines"),
        "newton_maxiter-zero": ({"solver.newton_maxiter": 0}, "solver.newton_maxiter"),
        "newton_atol-negative": ({"solver.newton_atol": -1.0}, "solver.newton_atol"),
        "newton_rtol-2": ({"solver.newton_rtol": 2.0}, "solver.newton_rtol"),
        "ode_solver-magic": ({"solver.ode_solver": "magic"}, "solver.ode_solver"),
        "segments-negative": ({"mission.segments": -1}, "mission.segments"),
        "segments-13": ({"mission.segments": 13}, "mission.segments"),
        "segment_length-1": ({"mission.segment_length_s": 1.0}, "mission.segment_length_s"),
        "min_segments-zero": ({"mission.min_segments": 0}, "mission.min_segments"),
        "order-4": ({"mission.order": 4}, "mission.order"),
        "dead_state-moon": ({"mission.dead_state": "moon"}, "mission.dead_state"),
        "fuel_exergy-gibbs": ({"mission.fuel_exergy": "gibbs"}, "mission.fuel_exergy"),
        "hx-model-magic": ({"hx.model": "magic"}, "hx.model"),
        "hx-sizing-method-best": ({"hx.sizing_method": "best"}, "hx.sizing_method"),
        "hx-sizing-case-missing": ({"hx.sizing_case": "missing.toml"}, "hx.sizing_case"),
        "hx-sizing-case-engineering-lumped": (
            {"hx.sizing_case": str(cases_dir() / "hx_sizing_engineering.toml"),
             "hx.model": "original_lumped"}, "hx_sizing.physics"),
        "profile-missing": ({"mission.profile": "nope.csv"}, "mission.profile"),
        "thermal-n_axial-zero": ({"thermal.enabled": True, "thermal.n_axial": 0},
                                 "thermal.n_axial"),
        "thermal-cooling-air-water": ({"thermal.enabled": True, "thermal.cooling_air": "water"},
                                      "thermal.cooling_air"),
        "thermal-T_tank-500": ({"thermal.enabled": True, "thermal.T_tank_initial_K": 500.0},
                               "thermal.T_tank_initial_K"),
        "thermal-pumping-efficiency-zero": ({"thermal.enabled": True,
                                             "thermal.pumping_efficiency": 0.0},
                                            "thermal.pumping_efficiency"),
        "thermal-enabled-string": ({"thermal.enabled": "yes"}, "thermal.enabled"),
        "thermal-fan-pr-below-one": ({"thermal.enabled": True,
                                      "thermal.fan_pressure_ratio_max": 0.9},
                                     "thermal.fan_pressure_ratio_max"),
    }
    probes = [_p(g, f"case-{pid}", run, run_with(edits), frag)
              for pid, (edits, frag) in field_probes.items()]
    opt_probes = {
        "s_bounds-reversed": ({"optimize.s_bounds_mm": [2.08, 0.83]}, "optimize.s_bounds_mm"),
        "s_bounds-one-value": ({"optimize.s_bounds_mm": [0.83]}, "optimize.s_bounds_mm"),
        "L_bounds-zero": ({"optimize.L_bounds_m": [0.0, 1.0]}, "optimize.L_bounds_m"),
        "dP_max-zero": ({"optimize.dP_max_Pa": 0.0}, "optimize.dP_max_Pa"),
        "dP_min-above-max": ({"optimize.dP_min_Pa": 5.0e4}, "optimize.dP_min_Pa"),
        "tol-zero": ({"optimize.tol": 0.0}, "optimize.tol"),
        "optimizer-magic": ({"optimize.optimizer": "magic"}, "optimize.optimizer"),
        "objective-speed": ({"optimize.objective": "speed"}, "optimize.objective"),
        "unknown-field": ({"optimize.bogus": 1}, "optimize.bogus"),
        "thermal-disabled": ({"thermal.enabled": False}, "thermal.enabled"),
    }
    probes += [_p(g, f"optimize-{pid}", "optimize", optimize_with(edits), frag)
               for pid, (edits, frag) in opt_probes.items()]
    sizing_probes = {
        "eta_0-zero": ({"hx_sizing.eta_0": 0.0}, "hx_sizing.eta_0"),
        "physics-exact": ({"hx_sizing.physics": "exact"}, "hx_sizing.physics"),
        "mach_max-one": ({"hx_sizing.mach_max": 1.0}, "hx_sizing.mach_max"),
        "correlation_range-ignore": ({"hx_sizing.correlation_range": "ignore"},
                                     "hx_sizing.correlation_range"),
        "material-wood": ({"hx_sizing.material": "wood"}, "hx_sizing.material"),
        "samples-1": ({"hx_sizing.global.samples": 1}, "hx_sizing.global.samples"),
        "unknown-section": ({"hx_sizingg": {"eta_0": 0.8}}, "hx_sizingg"),
        "pressure-unknown-hx": ({"hx_sizing.pressure_Pa": {"9": [1.0e5, 1.0e5]}},
                                "hx_sizing.pressure_Pa"),
        "design-points-missing": ({"hx_sizing.design_points": "nope.csv"},
                                  "hx_sizing.design_points"),
        "flight-cooling-air-liquid": ({"hx_sizing.flight_condition.cooling_air_hx": ["4"]},
                                      "hx_sizing.flight_condition.cooling_air_hx"),
        "flight-cooling-air-unknown": ({"hx_sizing.flight_condition.cooling_air_hx": ["9"]},
                                       "hx_sizing.flight_condition.cooling_air_hx"),
        "flight-no-drop-left": ({"hx_sizing.flight_condition.cooling_air_hx": ["1"],
                                 "hx_sizing.flight_condition.mach": 0.0,
                                 "hx_sizing.flight_condition.fan_pressure_ratio": 1.0},
                                "hx_sizing.flight_condition.fan_pressure_ratio"),
        "flight-mach-3": ({"hx_sizing.flight_condition.mach": 3.0},
                          "hx_sizing.flight_condition.mach"),
        "conditions-original-physics": ({"hx_sizing.conditions.table": "conditions.csv"},
                                        "hx_sizing.conditions.table"),
        "conditions-table-missing": ({"hx_sizing.physics": "engineering",
                                      "hx_sizing.conditions.table": "none.csv"},
                                     "hx_sizing.conditions.table"),
        "conditions-fan-below-one": ({"hx_sizing.conditions.fan_pressure_ratio": 0.5},
                                     "hx_sizing.conditions.fan_pressure_ratio"),
    }
    probes += [_p(g, f"size-hx-case-{pid}", "size-hx", size_hx_with(edits), frag)
               for pid, (edits, frag) in sizing_probes.items()]
    probes += [
        _p(g, "case-file-missing", run,
           lambda c: ["run", str(c.path("none.toml")), "--out", str(c.prev())], "none.toml"),
        _p(g, "case-file-is-a-folder", run, _folder_case, "folder.toml"),
        _p(g, "case-toml-syntax", run, raw_case('[case\nname = "x"\n'), "case.toml"),
        _p(g, "case-toml-not-utf8", run,
           raw_case(lambda c: b"# caf" + NOT_UTF8 + b"\n" + good_case_text(c).encode()),
           "case.toml"),
        _p(g, "case-toml-empty", run, raw_case(""), "case.name"),
        _p(g, "case-include-missing", run,
           raw_case(lambda c: 'include = "missing_base.toml"\n' + good_case_text(c)),
           "include", "missing_base.toml"),
        _p(g, "case-include-cycle", run, raw_case(_include_cycle), "include"),
        _p(g, "case-include-int", run, raw_case(lambda c: "include = 5\n" + good_case_text(c)),
           "include"),
        _p(g, "case-include-malformed", run, raw_case(_include_malformed), "base.toml"),
        _p(g, "size-hx-case-missing", "size-hx", size_hx_with(case=lambda c: c.path("none.toml")),
           "none.toml"),
        _p(g, "size-hx-case-toml-syntax", "size-hx",
           size_hx_with(case=lambda c: c.write("sizing.toml", "[hx_sizing\n")), "sizing.toml"),
        _case_name_probe("case-name-missing", DELETE),
        _case_name_probe("case-name-empty", ""),
        _case_name_probe("case-name-blank", "   "),
        _case_name_probe("case-name-dotdot", ".."),
        _case_name_probe("case-name-escape", "../../escape"),
        _case_name_probe("case-name-slash", "a/b"),
        _case_name_probe("case-name-300-chars", "n" * 300),
    ]
    abs_name = f"/tmp/t2t_probe_abs_{uuid.uuid4().hex[:8]}"
    probes.append(_case_name_probe("case-name-absolute", abs_name, forbid=abs_name))
    return probes


def _table_probes():
    g, run = "tables", "run"
    prof, polar, sur = "mission_profile.csv", "drag_polar.csv", "jp8_surrogate.csv"
    mission_tables = {
        # id -> (tables(ctx), fragments)
        "profile-missing-column": (table_edit(drop_column, prof, "mach_end"),
                                   (prof, "mach_end")),
        "profile-non-numeric": (table_edit(set_cell, prof, 1, "duration_s", "fast"),
                                (prof, "duration_s")),
        "profile-nan": (table_edit(set_cell, prof, 1, "duration_s", "nan"),
                        (prof, "duration_s")),
        "profile-mach-2": (table_edit(set_cell, prof, 1, "mach_end", "2.0"), (prof, "mach_end")),
        "profile-discontinuous": (table_edit(set_cell, prof, 2, "alt_start_ft", "2000"),
                                  (prof,)),
        "profile-header-only": (table_edit(keep_rows, prof, 0), (prof,)),
        "profile-empty-file": (lambda c: c.data(prof).write_text(""), (prof,)),
        "profile-not-utf8": (table_edit(spoil_utf8, prof, "subsonic acc"), (prof,)),
        "reps-duty-row-missing": (table_edit(drop_row, "reps_duty.csv", 13), ("reps_duty.csv",)),
        "reps-duty-column-suffix": (table_edit(rename_column, "reps_duty.csv", "Q_LCA_W",
                                               "Q_LCA_kW"), ("reps_duty.csv", "Q_LCA_kW")),
        "reps-duty-negative-power": (table_edit(set_cell, "reps_duty.csv", 1, "P_elec_W", "-5"),
                                     ("reps_duty.csv", "P_elec_W")),
        "hpeas-duty-non-numeric": (table_edit(set_cell, "hpeas_duty.csv", 1, "T_hydraulic_K",
                                              "hot"), ("hpeas_duty.csv", "T_hydraulic_K")),
        "hpeas-duty-no-time-column": (table_edit(drop_column, "hpeas_duty.csv", "time_s"),
                                      ("hpeas_duty.csv", "time_s")),
        "polar-header-only": (table_edit(keep_rows, polar, 0), (polar,)),
        "polar-cd-inf": (table_edit(set_cell, polar, 5, "CD", "inf"), (polar, "CD")),
        "polar-cd-nan": (table_edit(set_cell, polar, 5, "CD", "nan"), (polar, "CD")),
        "polar-cd-negative": (table_edit(set_cell, polar, 5, "CD", "-0.01"), (polar, "CD")),
        "polar-cd-zero": (table_edit(set_cell, polar, 5, "CD", "0"), (polar, "CD")),
        "polar-cd-non-numeric": (table_edit(set_cell, polar, 5, "CD", "low"), (polar, "CD")),
        "polar-no-cd-column": (table_edit(rename_column, polar, "CD", "C_D"), (polar, "CD")),
        "polar-not-a-grid": (table_edit(drop_row, polar, 7), (polar,)),
        "polar-not-utf8": (table_edit(spoil_utf8, polar, "mach"), (polar,)),
    }
    probes = [_p(g, pid, run, run_with(tables=tables), *frags)
              for pid, (tables, frags) in mission_tables.items()]
    surrogate = {
        "surrogate-fraction-zero": ("mole_fraction", "0"),
        "surrogate-fraction-negative": ("mole_fraction", "-0.1"),
        "surrogate-fraction-above-1": ("mole_fraction", "1.5"),
        "surrogate-fractions-sum": ("mole_fraction", "0.05"),
        "surrogate-fraction-non-numeric": ("mole_fraction", "some"),
    }
    fuel = {"mission.fuel_exergy": "surrogate"}
    probes += [_p(g, pid, run, run_with(fuel, tables=table_edit(set_cell, sur, 1, col, val)),
                  sur, col) for pid, (col, val) in surrogate.items()]
    probes.append(_p(g, "surrogate-compound-not-in-thermo", run,
                     run_with(fuel, tables=table_edit(set_cell, sur, 1, "compound", "unobtainium")),
                     "unobtainium", "jp8_surrogate_thermo.csv"))
    bounds, points = "hx_bounds.csv", "hx_design_points.csv"
    sizing_tables = {
        "bounds-no-variable-column": (table_edit(rename_column, bounds, "variable", "var"),
                                      (bounds, "variable")),
        "bounds-non-numeric": (table_edit(set_cell, bounds, 2, "upper", "big"),
                               (bounds, "upper")),
        "bounds-lower-above-upper": (table_edit(set_cell, bounds, 2, "lower", "11.0"),
                                     (bounds, "lower")),
        "bounds-row-missing": (lambda c: drop_row(c.data(bounds),
                                                  find_row(c.data(bounds), "variable", "t_f")),
                               (bounds, "t_f")),
        "bounds-not-utf8": (table_edit(spoil_utf8, bounds, "units"), (bounds,)),
        "points-negative-flow": (table_edit(set_cell, points, 2, "mdot_cold_kg_s", "-4.1"),
                                 (points, "mdot_cold_kg_s")),
        "points-unknown-fluid": (table_edit(set_cell, points, 2, "cold_fluid", "water"),
                                 (points, "cold_fluid")),
        "points-hot-below-cold": (table_edit(set_cell, points, 2, "T_hot_K", "260.0"),
                                  (points, "T_hot_K")),
        "points-duplicate-id": (table_edit(set_cell, points, 2, "id", "1"), (points, "id")),
        "points-not-utf8": (table_edit(spoil_utf8, points, "Air-Air"), (points,)),
        "points-header-only": (table_edit(keep_rows, points, 0), (points,)),
    }
    probes += [_p(g, f"size-hx-{pid}", "size-hx", size_hx_with(tables=tables), *frags)
               for pid, (tables, frags) in sizing_tables.items()]
    # the same tables read by a mission case through its hx.sizing_case
    probes += [
        _p(g, "run-sizing-bounds-lower-above-upper", run,
           run_with(tables=sizing_tables["bounds-lower-above-upper"][0]), bounds, "lower"),
        _p(g, "run-sizing-impossible-duty", run,
           run_with(tables=table_edit(set_cell, points, 5, "Q_design_W", "90000")),
           "Q_design_W"),
    ]
    return probes


def _sizes_probe(pid, edit, *fragments):
    def build(ctx):
        return run_with({"hx.sizes": ctx.sizes(edit)})(ctx)
    return _p("hx_sizes", pid, "run", build, *fragments)


def _entry(hx_id, key, value):
    """Edit of the sizes dict: the dotted ``key`` of HX ``hx_id``'s entry set or deleted."""
    def edit(data):
        set_field(data, f"{hx_id}.{key}", value)
        return data
    return edit


def _design(hx_id, key, value):
    """Edit of the sizes dict: global design of ``hx_id`` with ``key`` set or deleted."""
    return _entry(hx_id, f"global.design.{key}", value)


def _hx_sizes_probes():
    sizes = "sizes.json"
    return [
        _p("hx_sizes", "sizes-missing-file", "run", run_with({"hx.sizes": "data/none.json"}),
           "hx.sizes"),
        _sizes_probe("sizes-invalid-json", lambda d: json.dumps(d)[:-20], sizes),
        _sizes_probe("sizes-empty-file", lambda d: "", sizes),
        _sizes_probe("sizes-not-utf8", lambda d: json.dumps(d).encode().replace(
            b"Air-Air", b"Air-Air" + NOT_UTF8, 1), sizes),
        _sizes_probe("sizes-json-list", lambda d: list(d.values()), sizes),
        _sizes_probe("sizes-design-not-object", _entry("2", "global.design", "small"), sizes),
        _sizes_probe("sizes-L-string", _design("2", "L_m", "0.3"), "L_m"),
        _sizes_probe("sizes-s_cold-negative", _design("2", "s_cold_mm", -1.0), "s_cold_mm"),
        _sizes_probe("sizes-s_cold-zero", _design("2", "s_cold_mm", 0.0), "s_cold_mm"),
        _sizes_probe("sizes-L-kilometres", _design("2", "L_m", 5000.0), "L_m"),
        _sizes_probe("sizes-L-nan", lambda d: json.dumps(_design("2", "L_m", math.nan)(d)),
                     "L_m"),
        _sizes_probe("sizes-h_hot-missing", _design("2", "h_hot_mm", DELETE), "h_hot_mm"),
        _sizes_probe("sizes-hx-missing", lambda d: {k: v for k, v in d.items() if k != "4"},
                     sizes),
        _sizes_probe("sizes-method-missing", _entry("2", "global", DELETE), sizes, "global"),
    ]


def _parameter_probes():
    g, run = "parameters", "run"
    engine = {
        "engine-unknown-name": ({"bogus_ratio": 2.0}, ("engine.parameters", "bogus_ratio")),
        "engine-OPR-100": ({"OPR": 100.0}, ("engine.parameters", "OPR")),
        "engine-BPR-string": ({"BPR": "high"}, ("engine.parameters", "BPR")),
        "engine-T4-nan": ({"T4_max": math.nan}, ("engine.parameters", "T4_max")),
        "engine-e_fan-bool": ({"e_fan": True}, ("engine.parameters", "e_fan")),
        "engine-idle-above-design": ({"hpc_PR_idle": 19.0, "OPR": 20.0},
                                     ("engine.parameters", "hpc_PR_idle")),
    }
    probes = [_p(g, pid, run, run_with({"engine.parameters": params}), *frags)
              for pid, (params, frags) in engine.items()]
    probes.append(_p(g, "engine-parameters-not-a-table", run,
                     run_with({"engine.parameters": 5}), "engine.parameters"))
    thermal = {
        "thermal-unknown-name": ({"aptms": {"bogus": 1.0}}, ("thermal.parameters", "bogus")),
        "thermal-eta_pump-2": ({"ftms": {"fuel": {"eta_pump": 2.0}}},
                               ("thermal.parameters", "eta_pump")),
        "thermal-set-point-nan": ({"aptms": {"lca": {"T_supply_set": math.nan}}},
                                  ("thermal.parameters", "T_supply_set")),
        "thermal-N_set-string": ({"aptms": {"ipp": {"N_set": "fast"}}},
                                 ("thermal.parameters", "N_set")),
        "thermal-n_engines-mismatch": ({"aptms": {"n_engines": 2}},
                                       ("thermal.parameters", "n_engines")),
        "thermal-controller-hi-below-lo": ({"ftms": {"vcs": {"controller": {"lo": 0.8,
                                                                           "hi": 0.2}}}},
                                           ("thermal.parameters", "controller")),
        "thermal-increase-when-sideways": ({"aptms": {"aca": {"controller": {
            "increase_when": "sideways"}}}}, ("thermal.parameters", "increase_when")),
        "thermal-aptms-not-a-table": ({"aptms": 5}, ("thermal.parameters", "aptms")),
    }
    probes += [_p(g, pid, run, thermal_with({"thermal.parameters": params}), *frags)
               for pid, (params, frags) in thermal.items()]
    probes += [
        _p(g, "thermal-parameters-not-a-table", run,
           thermal_with({"thermal.parameters": "x"}), "thermal.parameters"),
        _p(g, "thermal-models-unknown-hx", run,
           thermal_with({"thermal.models": {"9": "original_lumped"}}), "thermal.models"),
        _p(g, "thermal-models-unknown-model", run,
           thermal_with({"thermal.models": {"4": "magic"}}), "thermal.models"),
    ]
    return probes


def _out_probe(pid, command, out):
    """``t2t <command>`` of a good input with ``--out out(ctx)``."""
    def build(ctx):
        target = out(ctx)
        if command == "run":
            return ["run", str(ctx.case()), "--out", target]
        if command == "optimize":
            return ["optimize", str(ctx.case(base="optimize_fuel.toml")), "--maxiter", "1",
                    "--out", target]
        if command == "size-hx":
            return ["size-hx", *ONE_HX, "--out", target]
        return ["compare", str(ctx.prev()), "--out", target]
    return _p("out", pid, command, build, "--out")


def _a_file(ctx):
    return str(ctx.write("taken.txt", "not a folder\n"))


def _under_a_file(ctx):
    return str(ctx.write("taken.txt", "not a folder\n") / "sub")


def _notes_folder(ctx):
    return str(ctx.write("mine/notes.txt", "my notes, not t2t's\n").parent)


def _optimize_result(ctx):
    folder = ctx.prev("opt_result")
    (folder / "optimization.json").write_text(json.dumps({"objective": "fuel"}) + "\n")
    return str(folder)


def _out_probes():
    long_name = lambda c: str(c.tmp / ("x" * 300))
    empty = lambda c: ""
    cases = [
        ("run-out-empty", "run", empty),
        ("run-out-file", "run", _a_file),
        ("run-out-under-file", "run", _under_a_file),
        ("run-out-name-too-long", "run", long_name),
        ("run-out-foreign-folder", "run", _notes_folder),
        ("run-out-optimize-result", "run", _optimize_result),
        ("optimize-out-empty", "optimize", empty),
        ("optimize-out-file", "optimize", _a_file),
        ("optimize-out-foreign-folder", "optimize", _notes_folder),
        ("optimize-out-name-too-long", "optimize", long_name),
        ("size-hx-out-empty", "size-hx", empty),
        ("size-hx-out-file", "size-hx", _a_file),
        ("size-hx-out-under-file", "size-hx", _under_a_file),
        ("size-hx-out-foreign-folder", "size-hx", _notes_folder),
        ("compare-out-file", "compare", _a_file),
        ("compare-out-under-file", "compare", _under_a_file),
        ("compare-out-empty", "compare", empty),
    ]
    return [_out_probe(*c) for c in cases]


def _spoil(rel, content):
    """A run folder copy with file ``rel`` replaced by ``content`` (None: deleted)."""
    def make(ctx):
        folder = ctx.prev("bad_run")
        if content is None:
            (folder / rel).unlink()
        else:
            ctx.write(f"bad_run/{rel}", content)
        return str(folder)
    return make


def _empty_sqlite(ctx):
    import sqlite3

    folder = ctx.prev("bad_run")
    (folder / "cases.sql").unlink()
    with sqlite3.connect(folder / "cases.sql") as db:
        db.execute("CREATE TABLE notes (text TEXT)")
    db.close()
    return str(folder)


def _empty_folder(ctx):
    ctx.path("empty").mkdir()
    return str(ctx.path("empty"))


def _wrong_types(ctx):
    summary = json.loads((ctx.run_dir / "summary.json").read_text())
    summary.update(fuel_total_kg="lots", hx=[1, 2])
    return _spoil("summary.json", json.dumps(summary))(ctx)


def _bad_optimization(ctx):
    """A run folder with a driver recorder and a malformed ``optimization.json``."""
    folder = _spoil("optimization.json", '{"objective": ')(ctx)
    shutil.copy(Path(folder) / "cases.sql", Path(folder) / "driver_cases.sql")
    return folder


def _run_folder_probes():
    folders = {
        # id -> (folder(ctx), fragments)
        "missing": (lambda c: str(c.path("nope")), ("nope",)),
        "empty-folder": (_empty_folder, ("summary.json",)),
        "a-file": (lambda c: str(c.write("not_a_run.txt", "hello\n")), ("not_a_run.txt",)),
        "summary-malformed": (_spoil("summary.json", '{"case": "x", '), ("summary.json",)),
        "summary-list": (_spoil("summary.json", "[1, 2, 3]\n"), ("summary.json",)),
        "summary-missing-keys": (_spoil("summary.json", '{"case": "x"}\n'), ("summary.json",)),
        "summary-not-utf8": (_spoil("summary.json", b'{"case": "caf' + NOT_UTF8 + b'"}'),
                             ("summary.json",)),
        "summary-wrong-types": (_wrong_types, ("summary.json",)),
        "optimization-json-malformed": (_bad_optimization, ("optimization.json",)),
    }
    probes = []
    for command in ("report", "compare"):
        probes += [_p("run_folders", f"{command}-{pid}", command,
                      (lambda folder, command: lambda c: [command, folder(c)])(folder, command),
                      *frags) for pid, (folder, frags) in folders.items()]
    report_only = {
        "cases-sql-garbage": (_spoil("cases.sql", os.urandom(4096)), ("cases.sql",)),
        "cases-sql-empty": (_spoil("cases.sql", b""), ("cases.sql",)),
        "cases-sql-missing": (_spoil("cases.sql", None), ("cases.sql",)),
        "cases-sql-no-cases": (_empty_sqlite, ("cases.sql",)),
    }
    probes += [_p("run_folders", f"report-{pid}", "report",
                  (lambda folder: lambda c: ["report", folder(c)])(folder), *frags)
               for pid, (folder, frags) in report_only.items()]
    probes += [
        _p("run_folders", "compare-second-folder-missing", "compare",
           lambda c: ["compare", str(c.prev()), str(c.path("nope"))], "nope"),
    ]
    return probes


def _runtime_probes():
    def fuel(segments, kg, default_folder=False):
        def build(ctx):
            case = ctx.case({"vehicle.m_fuel_initial_kg": kg}, segments=segments)
            if default_folder:
                ctx.prev(f"reports/{ctx.name}")
                return ["run", str(case)]
            return ["run", str(case), "--out", str(ctx.prev())]
        return build
    frags = ("m_fuel_initial_kg", "fuel")
    return [
        _p("runtime", "runtime-fuel-exhausted", "run", fuel(2, 50.0), *frags, runtime=True),
        _p("runtime", "runtime-fuel-exhausted-first-segment", "run", fuel(1, 20.0), *frags,
           runtime=True),
        _p("runtime", "runtime-fuel-just-short-default-folder", "run", fuel(1, 100.0, True),
           *frags, runtime=True),
    ]


#: Every probe, by class.
PROBES = (_flag_probes() + _case_file_probes() + _table_probes() + _hx_sizes_probes()
          + _parameter_probes() + _out_probes() + _run_folder_probes() + _runtime_probes())
assert len({p.id for p in PROBES}) == len(PROBES), "probe ids must be unique"
assert {p.group for p in PROBES} == set(GROUPS)


# ------------------------------------------------------------------------------------------
# running a probe and judging what it did
# ------------------------------------------------------------------------------------------
def slug(text):
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_")


def prepare(probe, tmp, run_dir):
    """Build a probe's input in ``tmp``; returns ``(ctx, argv)``."""
    ctx = Ctx(tmp, run_dir, f"p_{slug(probe.id)}")
    return ctx, [str(a) for a in probe.build(ctx)]


snapshot = folder_snapshot


def changes(before, after):
    """Files changed, added or removed between two snapshots."""
    return sorted([f"changed {k}" for k in before if k in after and before[k] != after[k]]
                  + [f"added {k}" for k in after if k not in before]
                  + [f"removed {k}" for k in before if k not in after])


def harmful_changes(probe, ctx, before, after):
    """What a probe must not have changed in its folder (snapshots ``before``, ``after``).

    An error found before any work starts writes nothing at all. A runtime error may leave
    its diagnosis beside the output folder, but adds nothing to the previous runs (the
    copies of :meth:`Ctx.prev`) and changes or removes no file.
    """
    found = changes(before, after)
    if not probe.runtime:
        return found

    def guarded(rel):
        return any(rel == g or rel.startswith(f"{g}/") for g in ctx.guarded)
    return [c for c in found if not c.startswith("added ") or guarded(c.split(" ", 1)[1])]


@dataclass
class Outcome:
    """What a probe did: exit status (None on a timeout), output, and what it touched."""

    code: object
    out: str
    err: str
    changed: list = field(default_factory=list)  # in the probe's folder
    outside: list = field(default_factory=list)  # created beside it or at forbidden paths


def problems(probe, outcome):
    """``[(class, text)]`` of what the outcome breaks of the contract; empty when clean.

    Classes: ``traceback``, ``accepted`` (exit 0), ``data_loss`` (files changed or created),
    ``other`` (wrong status, stderr not one line, a fragment missing, output on stdout, a
    timeout). The message checks are left out when a traceback or a success explains them.
    """
    found = []
    if "Traceback" in outcome.out or "Traceback" in outcome.err:
        found.append(("traceback", outcome.err.strip().splitlines()[-1:]))
    if outcome.code == 0 and probe.code != 0:
        found.append(("accepted", "exit 0"))
    if outcome.changed or outcome.outside:
        found.append(("data_loss", outcome.changed + outcome.outside))
    if found and found[0][0] in ("traceback", "accepted"):
        return found
    if outcome.code is None:
        return found + [("other", "timeout")]
    if outcome.code != probe.code:
        found.append(("other", f"exit {outcome.code}, expected {probe.code}"))
    lines = outcome.err.strip().splitlines()
    if len(lines) != 1:
        found.append(("other", f"{len(lines)} lines on stderr: {lines[:3]}"))
    elif probe.code != 0:
        prefix = f"t2t {probe.command}: error:" if probe.command else "t2t: error:"
        if not lines[0].startswith(prefix):
            found.append(("other", f"message does not start with {prefix!r}: {lines[0]}"))
        missing = [f for f in probe.fragments if f not in lines[0]]
        if missing:
            found.append(("other", f"message lacks {missing}: {lines[0]}"))
    if outcome.out.strip() and not probe.runtime:
        found.append(("other", f"stdout not empty: {outcome.out.strip().splitlines()[:2]}"))
    return found


def outside_changes(ctx, beside_before):
    """Entries created beside the probe's folder, and forbidden paths that now exist."""
    new = sorted(set(os.listdir(ctx.tmp.parent)) - beside_before)
    return ([f"created beside the folder: {n}" for n in new]
            + [f"created {p}" for p in ctx.forbidden if p.exists() or p.is_symlink()])


def remove_forbidden(ctx):
    """Remove what t2t wrongly wrote at the absolute paths a probe named (none when clean)."""
    for path in ctx.forbidden:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        elif path.exists() or path.is_symlink():
            path.unlink()


# ------------------------------------------------------------------------------------------
# the test
# ------------------------------------------------------------------------------------------
def call_main(argv):
    """``t2t_mdao.cli.main(argv)`` in this process: its status (argparse exits too)."""
    from t2t_mdao.cli import main

    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)


def fixture_case(folder):
    """The shipped mission case, one segment, with copies of its tables, in ``folder``."""
    ctx = Ctx(folder, None, "fixture_run")
    return ctx.case()


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory):
    """A real run folder (the shipped mission case, one segment): what a probe must not harm."""
    root = tmp_path_factory.mktemp("bad_inputs_fixture")
    out = root / "run"
    assert call_main(["run", str(fixture_case(root / "case")), "--out", str(out)]) == 0
    assert {"summary.json", "cases.sql", "report.html"} <= set(os.listdir(out))
    return out


@pytest.mark.parametrize("probe", PROBES, ids=[p.id for p in PROBES])
def test_bad_input(probe, run_dir, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    ctx, argv = prepare(probe, tmp_path, run_dir)
    before, beside = snapshot(tmp_path), set(os.listdir(tmp_path.parent))
    capsys.readouterr()
    try:
        code = call_main(argv)
        out, err = capsys.readouterr()
        outcome = Outcome(code, out, err, harmful_changes(probe, ctx, before, snapshot(tmp_path)),
                          outside_changes(ctx, beside))
    finally:
        remove_forbidden(ctx)
    found = problems(probe, outcome)
    assert not found, (f"t2t {' '.join(argv)}\n" + "\n".join(f"{k}: {v}" for k, v in found)
                       + f"\n--- stderr:\n{err[-3000:]}")
