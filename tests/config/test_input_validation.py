"""Every input is checked where it is loaded: a bad value is one line naming the field.

The loaders (``load_mission_case``, ``load_sizing_case``) and the readers they call turn every
problem of a case file or a data table (bad bytes, missing columns and cells, non-numbers,
NaN/inf, values outside their physical range, folders, unreadable files) into a one-line
:class:`~t2t_mdao.errors.UserInputError` that names the file, the field and the allowed range.
No mission is built here.
"""

import dataclasses
import functools
import json
import math
import shutil

import pytest

from t2t_mdao.components.hx.geometry import DESIGN_RANGES
from t2t_mdao.components.propulsion.turbofan import TurbofanParameters
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.config import data as data_module
from t2t_mdao.config.casefile import Field, read_toml
from t2t_mdao.config.data import cases_dir, data_path, read_bounds
from t2t_mdao.config.mission_case import MISSION_SCHEMA, THERMAL_SCHEMA, load_mission_case
from t2t_mdao.config.optimize_case import OPTIMIZE_SCHEMA
from t2t_mdao.config.reference import parameter_fields, schema_fields
from t2t_mdao.config.sizing_case import SIZING_SCHEMA, load_sizing_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.mission.premission import read_hx_sizes

#: The shipped tables a mission case in tmp_path gets copies of (in tmp_path/data).
TABLES = ("mission_profile.csv", "reps_duty.csv", "hpeas_duty.csv", "drag_polar.csv",
          "hx_sizes_global.json", "hx_design_points.csv", "hx_bounds.csv", "jp8_surrogate.csv",
          "jp8_surrogate_thermo.csv")
GOOD = '[case]\nname = "t"\n'
SURROGATE = GOOD + '[mission]\nfuel_exergy = "surrogate"\n'
THERMAL = GOOD + "[thermal]\nenabled = true\n"


def _edit(path, change):
    """Apply ``change`` to a copied table: bytes or text (the whole file), or
    ``{line index: new line or None (deleted)}``, or a callable of the text."""
    if isinstance(change, bytes):
        path.write_bytes(change)
    elif isinstance(change, str):
        path.write_text(change)
    elif callable(change):
        path.write_text(change(path.read_text()))
    else:
        lines = path.read_text().splitlines()
        for i in sorted(change, reverse=True):
            if change[i] is None:
                del lines[i]
            else:
                lines[i] = change[i]
        path.write_text("\n".join(lines) + "\n")


def _case(tmp_path, text=GOOD, **tables):
    """A mission case in tmp_path with (edited) copies of the shipped tables; a table is
    named by its file name without the extension (``mission_profile={3: None}``)."""
    (tmp_path / "data").mkdir(exist_ok=True)
    for name in TABLES:
        shutil.copy(data_path(name), tmp_path / "data" / name)
    shutil.copy(cases_dir() / "hx_sizing.toml", tmp_path / "hx_sizing.toml")
    for name, change in tables.items():
        target = next(tmp_path / "data" / f for f in TABLES if f.rsplit(".", 1)[0] == name)
        _edit(target, change)
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def _fails(load, *fragments):
    """``load()`` raises a one-line UserInputError holding every fragment."""
    with pytest.raises(UserInputError) as info:
        load()
    message = str(info.value)
    assert "\n" not in message, message
    for fragment in fragments:
        assert fragment in message, message
    return message


def _replace_cell(row, column, value):
    """A table edit: in line ``row``, the cell of ``column`` replaced by ``value``."""
    def change(text):
        lines = text.splitlines()
        header = lines[0].split(",")
        cells = lines[row].split(",")
        cells[header.index(column)] = value
        lines[row] = ",".join(cells)
        return "\n".join(lines) + "\n"
    return change


def _drop_column(column):
    def change(text):
        lines = [line.split(",") for line in text.splitlines()]
        k = lines[0].index(column)
        return "\n".join(",".join(c for i, c in enumerate(cells) if i != k)
                         for cells in lines) + "\n"
    return change


def _rows(keep=None, drop=()):
    """A table edit: only the lines starting with one of ``keep``, or none of ``drop``."""
    def change(text):
        return "\n".join(line for line in text.splitlines()
                         if (keep is None or line.startswith(keep))
                         and not line.startswith(drop or ("\0",))) + "\n"
    return change


def test_the_shipped_cases_load():
    for name in ("mission", "baseline", "integrated", "optimize_fuel", "optimize_exergy"):
        assert load_mission_case(cases_dir() / f"{name}.toml").name == name
    points, bounds, _ = load_sizing_case()
    assert len(points) == 6 and bounds.dP == (1.0, 30000.0)


# ------------------------------------------------------------------------------------------
# CSV tables: the readers never raise anything but a one-line UserInputError
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("tables, fragments", [
    # mission profile
    ({"mission_profile": b"segment,duration_s\n1,\xff\xfe\n"},
     ["mission_profile.csv: is not UTF-8 text", "byte 0xff"]),
    ({"mission_profile": "segment,description,duration_s,mach_start,mach_end,alt_start_ft,"
                         "alt_end_ft\n"}, ["mission_profile.csv: no rows"]),
    ({"mission_profile": ""}, ["mission_profile.csv: no rows"]),
    ({"mission_profile": _drop_column("mach_end")},
     ["mission_profile.csv: column mach_end is missing", "required: segment"]),
    ({"mission_profile": _replace_cell(2, "duration_s", "fast")},
     ["segment 2 duration_s = 'fast' is not a number"]),
    ({"mission_profile": _replace_cell(2, "duration_s", "")},
     ["segment 2 duration_s is empty; expected a number"]),
    ({"mission_profile": _replace_cell(2, "alt_end_ft", "nan")},
     ["segment 2 alt_end_ft = nan is not finite", "allowed -1000 <= alt_end_ft <= 60000"]),
    ({"mission_profile": _replace_cell(2, "duration_s", "inf")},
     ["segment 2 duration_s = inf is not finite"]),
    ({"mission_profile": _replace_cell(2, "duration_s", "1e6")},
     ["segment 2 duration_s = 1e6 is out of range", "allowed 0 < duration_s <= 86400"]),
    ({"mission_profile": _replace_cell(1, "alt_start_ft", "70000")},
     ["segment 1 alt_start_ft = 70000 is out of range"]),
    ({"mission_profile": {1: "1,subsonic acceleration,78,0.0,0.8,1000,1000,7"}},
     ["mission_profile.csv: row 1 has 8 cells, more than the 7 columns"]),
    ({"mission_profile": {1: "1,subsonic acceleration,78,0.0,0.8,1000"}},
     ["segment 1 alt_end_ft is empty"]),
    ({"mission_profile": lambda t: t.replace("1,subsonic", '1,"sub\nsonic')},
     ["mission_profile.csv: row 1 has a line break inside the cell"]),
    # duty cycles
    ({"reps_duty": lambda t: t.replace("Q_ACA_W", "Q_LCA_W")},
     ["reps_duty.csv: column Q_LCA_W appears twice in the header"]),
    ({"reps_duty": _replace_cell(3, "Q_LCA_W", "lots")},
     ["reps_duty.csv: segment 2 Q_LCA_W = 'lots' is not a number"]),
    ({"reps_duty": _replace_cell(3, "Q_LCA_W", "")}, ["reps_duty.csv: segment 2 Q_LCA_W is empty"]),
    ({"reps_duty": _replace_cell(3, "Q_LCA_W", "-1")},
     ["segment 2 Q_LCA_W = -1 is out of range", "allowed 0 <= Q_LCA_W <= 1e+08"]),
    ({"hpeas_duty": _replace_cell(2, "T_hydraulic_K", "nan")},
     ["hpeas_duty.csv: segment 1 T_hydraulic_K = nan is not finite",
      "allowed 150 <= T_hydraulic_K <= 600"]),
    ({"hpeas_duty": _replace_cell(2, "T_hydraulic_K", "900")},
     ["segment 1 T_hydraulic_K = 900 is out of range"]),
    ({"hpeas_duty": _drop_column("time_s")}, ["hpeas_duty.csv: column time_s is missing"]),
    ({"hpeas_duty": lambda t: t.replace("T_hydraulic_K", "Q_LCA_W")},
     ["mission.hpeas_duty: column Q_LCA_W is also in mission.reps_duty"]),
    # drag polar
    ({"drag_polar": _replace_cell(5, "CD", "x")},
     ["vehicle.drag_polar:", "drag_polar.csv: row 5 CD = 'x' is not a number"]),
    ({"drag_polar": _replace_cell(5, "CD", "")}, ["vehicle.drag_polar:", "row 5 CD is empty"]),
    ({"drag_polar": _replace_cell(5, "CD", "nan")}, ["row 5 CD = nan is not finite"]),
    ({"drag_polar": _replace_cell(5, "CD", "0")},
     ["row 5 CD = 0 is out of range; allowed 0 < CD <= 2"]),
    ({"drag_polar": _replace_cell(5, "CD", "85")}, ["row 5 CD = 85 is out of range"]),
    ({"drag_polar": _replace_cell(5, "mach", "inf")}, ["row 5 mach = inf is not finite"]),
    ({"drag_polar": _replace_cell(5, "CL", "-nan")}, ["row 5 CL = -nan is not finite"]),
    ({"drag_polar": {5: None}},
     ["vehicle.drag_polar:", "do not form a full grid: mach = 0, CL = 0.2 is missing"]),
    ({"drag_polar": _drop_column("CD")}, ["drag_polar.csv: column CD is missing"]),
    ({"drag_polar": _rows(drop=("0.9", "0.85", "0.8"))},
     ["vehicle.drag_polar:", "column mach covers 0 to 0.75", "the mission flies Mach 0.05 to 0.8"]),
    ({"drag_polar": _rows(keep=("mach", "0.0000", "0.5000", "0.9000"))},
     ["column mach has 3 distinct values; allowed: at least 4"]),
])
def test_a_bad_mission_table_is_one_line_naming_file_row_and_column(tmp_path, tables, fragments):
    case = _case(tmp_path, **tables)
    _fails(lambda: load_mission_case(case), *fragments)


@pytest.mark.parametrize("tables, fragments", [
    ({"jp8_surrogate": _replace_cell(1, "mole_fraction", "0")},
     ["mission.fuel_surrogate:", "jp8_surrogate.csv: compound isooctane mole_fraction = 0 is out "
      "of range; allowed 0 < mole_fraction <= 1"]),
    ({"jp8_surrogate": _replace_cell(1, "mole_fraction", "1.5")},
     ["compound isooctane mole_fraction = 1.5 is out of range"]),
    ({"jp8_surrogate": _replace_cell(1, "mole_fraction", "nan")},
     ["compound isooctane mole_fraction = nan is not finite"]),
    ({"jp8_surrogate": _replace_cell(1, "mole_fraction", "0.5")},
     ["jp8_surrogate.csv: column mole_fraction: the mole fractions sum to 1.38",
      "allowed 0.98 <= sum <= 1.02"]),
    ({"jp8_surrogate": _replace_cell(2, "density_kg_m3", "-794.1")},
     ["compound methylcyclohexane density_kg_m3 = -794.1 is out of range"]),
    ({"jp8_surrogate": _replace_cell(2, "molar_mass_g_mol", "abc")},
     ["compound methylcyclohexane molar_mass_g_mol = 'abc' is not a number"]),
    ({"jp8_surrogate": _replace_cell(2, "molar_mass_g_mol", "inf")},
     ["compound methylcyclohexane molar_mass_g_mol = inf is not finite"]),
    ({"jp8_surrogate": _replace_cell(3, "formula", "C8H10O")},
     ["compound m-xylene formula = 'C8H10O' is not allowed; expected CaHb"]),
    ({"jp8_surrogate": _replace_cell(3, "compound", "isooctane")},
     ["jp8_surrogate.csv: compound isooctane appears twice"]),
    ({"jp8_surrogate_thermo": {6: None}},
     ["jp8_surrogate_thermo.csv: compound n-tetradecane (of jp8_surrogate.csv) is missing"]),
    ({"jp8_surrogate_thermo": _replace_cell(1, "cp_gas_298_J_per_mol_K", "")},
     ["jp8_surrogate_thermo.csv: compound isooctane cp_gas_298_J_per_mol_K is empty"]),
    ({"jp8_surrogate_thermo": _drop_column("dh_f0_gas_kJ_per_mol")},
     ["jp8_surrogate_thermo.csv: column dh_f0_gas_kJ_per_mol is missing"]),
])
def test_a_bad_fuel_surrogate_is_one_line_naming_file_compound_and_column(tmp_path, tables,
                                                                          fragments):
    case = _case(tmp_path, SURROGATE, **tables)
    _fails(lambda: load_mission_case(case), *fragments)


def test_the_shipped_surrogate_loads_with_its_rounded_fractions(tmp_path):
    # the specification's six fractions (two decimals) sum to 0.99: accepted, normalized
    fuel = load_mission_case(_case(tmp_path, SURROGATE)).fuel_surrogate
    assert math.isclose(fuel.x.sum(), 1.0)


@pytest.mark.parametrize("tables, fragments", [
    ({"hx_bounds": _drop_column("variable")}, ["hx_bounds.csv: column variable is missing"]),
    ({"hx_bounds": _replace_cell(1, "mission_fuel_lower", "small")},
     ["hx_bounds.csv: variable s: mission_fuel_lower = 'small' is not a number"]),
    ({"hx_bounds": _replace_cell(1, "mission_fuel_lower", "")},
     ["variable s: mission_fuel_lower is empty; the mission bounds are given in pairs"]),
    ({"hx_bounds": _replace_cell(1, "upper", "nan")}, ["variable s: upper = nan is not finite"]),
    ({"hx_bounds": _replace_cell(6, "upper", "25")},
     ["variable L: upper = 25 is outside the physical range of L; allowed 0.005 <= L <= 5 (m)"]),
    ({"hx_bounds": _replace_cell(5, "units", "m")},
     ["variable t: units = 'm' is not allowed; allowed: 'mm'"]),
    ({"hx_bounds": _replace_cell(7, "upper", "5e7")},
     ["variable dP: upper = 5e7 is out of range; allowed 0 <= upper <= 1e+06"]),
    ({"hx_bounds": _replace_cell(2, "variable", "width")},
     ["hx_bounds.csv: row 2 variable = 'width' is unknown"]),
    ({"hx_bounds": b"variable,lower\n\x80\n"}, ["hx_bounds.csv: is not UTF-8 text"]),
    ({"hx_design_points": _replace_cell(2, "mdot_cold_kg_s", "")},
     ["hx_design_points.csv: hx 2: mdot_cold_kg_s is empty"]),
    ({"hx_design_points": _replace_cell(2, "T_hot_K", "inf")},
     ["hx 2: T_hot_K = inf is not finite"]),
    ({"hx_design_points": _replace_cell(2, "mdot_cold_kg_s", "4e4")},
     ["hx 2: mdot_cold_kg_s = 4e4 is out of range; allowed 0 < mdot_cold_kg_s <= 1000"]),
    ({"hx_design_points": _replace_cell(2, "Q_design_W", "1e9")},
     ["hx 2: Q_design_W = 1e9 is out of range"]),
    ({"hx_design_points": _replace_cell(5, "Q_design_W", "90000")},
     ["hx 5: Q_design_W = 90000 is an impossible duty", "allowed 0 < Q_design_W < 64588.9"]),
    ({"hx_design_points": _drop_column("hot_fluid")},
     ["hx_design_points.csv: column hot_fluid is missing"]),
])
def test_a_bad_sizing_table_is_one_line_for_both_loaders(tmp_path, tables, fragments):
    case = _case(tmp_path, **tables)
    _fails(lambda: load_sizing_case(tmp_path / "hx_sizing.toml"), *fragments)
    # a mission case reads its sizing case before anything is built
    _fails(lambda: load_mission_case(case), "case.toml: hx.sizing_case:", *fragments)


def test_a_folder_or_an_unreadable_table_is_one_line(tmp_path, monkeypatch):
    case = _case(tmp_path, GOOD + '[mission]\nprofile = "data"\n')
    _fails(lambda: load_mission_case(case), "mission.profile = 'data' names a folder")
    _fails(lambda: read_bounds(tmp_path / "data"), "is a folder, not a file")
    _fails(lambda: read_toml(tmp_path / "data"), "case file", "is a folder, not a file")

    real_open = open

    def refuse(path, *args, **kwargs):
        if str(path).endswith("hx_bounds.csv"):
            raise PermissionError(13, "Permission denied")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(data_module, "open", refuse, raising=False)
    _fails(lambda: read_bounds(tmp_path / "data" / "hx_bounds.csv"),
           "hx_bounds.csv: cannot be read (Permission denied)")


def test_a_case_file_that_is_not_utf8_or_not_readable_is_one_line(tmp_path, monkeypatch):
    bad = tmp_path / "case.toml"
    bad.write_bytes(b'[case]\nname = "\xe9t\xe9"\n')
    _fails(lambda: load_mission_case(bad), "case.toml: is not UTF-8 text", "byte 0xe9")
    _fails(lambda: load_sizing_case(bad), "case.toml: is not UTF-8 text")
    import t2t_mdao.config.casefile as casefile

    def refuse(path, *args, **kwargs):
        raise PermissionError(13, "Permission denied")

    (tmp_path / "ok").mkdir()
    good = _case(tmp_path / "ok")
    monkeypatch.setattr(casefile, "open", refuse, raising=False)
    _fails(lambda: load_mission_case(good), "case.toml: cannot be read (Permission denied)")


# ------------------------------------------------------------------------------------------
# hx.sizes
# ------------------------------------------------------------------------------------------
def _sizes(change):
    """An hx_sizes_global.json edit: ``change(data)`` edits the parsed file (or returns a
    replacement)."""
    def edit(text):
        data = json.loads(text)
        new = change(data)
        return json.dumps(data if new is None else new)
    return edit


def _set_design(key, value, hx="1"):
    return _sizes(lambda d: d[hx]["global"]["design"].__setitem__(key, value))


@pytest.mark.parametrize("change, fragments", [
    (_sizes(lambda d: list(d.values())), ["the top level is a JSON list; expected {hx id:"]),
    (_sizes(lambda d: d.__setitem__("2", [1, 2])), ["hx 2 is a JSON list"]),
    (_sizes(lambda d: d["3"]["global"].__setitem__("design", "none")),
     ["hx 3 global has no design object"]),
    (_sizes(lambda d: d["4"].pop("global") and None), ["no 'global' design for hx 4"]),
    (_set_design("L_m", "0.3"), ["hx 1 global design L_m = '0.3' has the wrong type",
                                 "allowed 0.005 <= L_m <= 5"]),
    (_set_design("L_m", 5000), ["hx 1 global design L_m = 5000.0 is out of range; "
                                "allowed 0.005 <= L_m <= 5"]),
    (_set_design("s_hot_mm", 50.0, hx="5"),
     ["hx 5 global design s_hot_mm = 50.0 is out of range; allowed 0.1 <= s_hot_mm <= 20"]),
    (_set_design("tf_cold_mm", 0.0), ["tf_cold_mm = 0.0 is out of range; allowed 0.02 <= "
                                      "tf_cold_mm <= 2"]),
    (_set_design("h_cold_mm", True), ["h_cold_mm = True has the wrong type"]),
    (_set_design("t_hot_mm", None), ["t_hot_mm = None has the wrong type"]),
    (lambda t: t.replace('"L_m": 0.29400429722718646', '"L_m": NaN'),
     ["hx 1 global design L_m = nan is not finite"]),
    (lambda t: t.replace('"L_m": 0.29400429722718646', '"L_m": Infinity'),
     ["L_m = inf is not finite"]),
    (_sizes(lambda d: d["6"]["global"]["design"].pop("l_hot_mm") and None),
     ["hx 6 design lacks l_hot_mm"]),
    ("{not json", ["not a valid hx_sizing.json (Expecting property name"]),
    (b'{"1": "\xff"}', ["is not UTF-8 text"]),
])
def test_bad_hx_sizes_are_one_line_naming_file_hx_and_key(tmp_path, change, fragments):
    case = _case(tmp_path, hx_sizes_global=change)
    sizes = tmp_path / "data" / "hx_sizes_global.json"
    message = _fails(lambda: load_mission_case(case), f"hx.sizes {sizes}:", *fragments)
    assert message.startswith(f"{case}: ")
    # the pre-mission sizing reads the same way
    _fails(lambda: read_hx_sizes(sizes, ids=[str(i) for i in range(1, 7)]), *fragments)


def test_hx_sizes_that_is_a_folder(tmp_path):
    _fails(lambda: read_hx_sizes(tmp_path), "hx.sizes", "is a folder")


def test_the_design_ranges_hold_every_shipped_design_and_sizing_bound():
    bounds = read_bounds()
    for var, (lo, hi) in DESIGN_RANGES.items():
        assert lo <= bounds.lower[var] < bounds.upper[var] <= hi, var
    designs = read_hx_sizes(data_path("hx_sizes_global.json"))
    for d in designs.values():
        for var, (lo, hi) in DESIGN_RANGES.items():
            assert lo <= min(d[var] if var != "L" else [d[var]]) and \
                max(d[var] if var != "L" else [d[var]]) <= hi, var


# ------------------------------------------------------------------------------------------
# engine and thermal parameters, thermal.models
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, fragments", [
    (GOOD + "[engine.parameters]\nOPR = 100.0\n",
     ["case.toml: engine.parameters.OPR = 100.0 is out of range; allowed 5 <= OPR <= 60"]),
    (GOOD + "[engine.parameters]\nBPR = \"2\"\n",
     ["engine.parameters.BPR = '2' must be a finite number"]),
    (GOOD + "[engine.parameters]\nT4_max = nan\n",
     ["engine.parameters.T4_max = nan must be a finite number"]),
    (GOOD + "[engine.parameters]\nbpr = 2.0\n",
     ["engine.parameters.bpr is not an engine parameter"]),
    (GOOD + "[engine.parameters]\nOPR = 20.0\nhpc_PR_idle = 19.0\n",
     ["engine.parameters.hpc_PR_idle = 19 must be well below"]),
    (GOOD + "[thermal.parameters.aptms.lca]\nT_supply_set = nan\n",
     ["thermal.parameters.aptms.lca.T_supply_set = nan must be a finite number"]),
    (GOOD + "[thermal.parameters.ftms.vcs]\nT_fuel_set = -4.0\n",
     ["thermal.parameters.ftms.vcs.T_fuel_set = -4.0 is out of range; allowed 0 < T_fuel_set"]),
    (GOOD + "[thermal.parameters.aptms.aca.controller]\nbias = nan\n",
     ["thermal.parameters.aptms.aca.controller.bias = nan must be a finite number"]),
    (GOOD + "[thermal.parameters.aptms.aca]\nt_step = inf\n",
     ["thermal.parameters.aptms.aca.t_step = inf must be a finite number"]),
    (GOOD + "[thermal.parameters.ftms.fuel]\nW_pump = \"14\"\n",
     ["thermal.parameters.ftms.fuel.W_pump = '14' must be a number"]),
    (GOOD + "[thermal.parameters.aptms]\nn_engines = 4.0\n",
     ["thermal.parameters.aptms.n_engines = 4.0 must be a whole number"]),
    (GOOD + "[thermal.parameters.ftms.vcs.controller]\nincrease_when = 1\n",
     ["thermal.parameters.ftms.vcs.controller.increase_when = 1 must be a text"]),
    (GOOD + "[thermal.parameters.ftms]\nvcs = 3.0\n",
     ["thermal.parameters.ftms.vcs must be a table"]),
    (THERMAL + "[engine]\nn_engines = 2\n",
     ["thermal.parameters.aptms.n_engines = 4 must equal engine.n_engines = 2"]),
    (THERMAL + 'models = { "4" = "lumped" }\n',
     ["thermal.models.4 = 'lumped' is not allowed; allowed: transient_osf, original_lumped"]),
    (THERMAL + 'models = { "0" = "original_lumped" }\n',
     ["thermal.models.0 names no HX; allowed ids: 1, 2, 3, 4, 5, 6"]),
])
def test_bad_parameters_are_caught_when_the_case_is_loaded(tmp_path, text, fragments):
    _fails(lambda: load_mission_case(_case(tmp_path, text)), *fragments)


def _nested(dotted, value):
    """``{"a": {"b": value}}`` of ``"a.b"``."""
    for key in reversed(dotted.split(".")):
        value = {key: value}
    return value


def test_nan_and_inf_are_refused_for_every_numeric_parameter():
    # every number of the thermal parameters (controller set points, gains, limits included)
    # and of the engine goes through components/parameters.check
    names = [n.split(".", 1)[1] for n in parameter_fields(ThermalParameters(), "x")]
    numeric = [n for n in names if isinstance(
        functools.reduce(getattr, n.split("."), ThermalParameters()), (int, float))]
    assert len(numeric) > 100 and "aptms.lca.T_supply_set" in numeric
    for name in numeric:
        for bad in (math.nan, math.inf):
            with pytest.raises(ValueError, match=rf"^thermal\.parameters\.{name} = (nan|inf) "
                                                 r"must be a (finite|whole) number"):
                ThermalParameters.from_dict(_nested(name, bad), where="thermal.parameters")
    for f in dataclasses.fields(TurbofanParameters):
        with pytest.raises(ValueError, match=rf"^engine\.{f.name} = nan must be a finite"):
            TurbofanParameters.from_mapping({f.name: math.nan})


def test_engines_may_differ_from_the_aptms_default_in_a_mission_without_thermal_systems(
        tmp_path):
    assert load_mission_case(_case(tmp_path, GOOD + "[engine]\nn_engines = 2\n"))


# ------------------------------------------------------------------------------------------
# case.name, the schemas' ranges, list items
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["", "a/b", "..", "/tmp/x", ".hidden", "-x", "a b", "x" * 101,
                                  "caf\u00e9", "a\\b"])
def test_a_case_name_that_is_no_folder_name_is_refused(tmp_path, name):
    case = _case(tmp_path, f"[case]\nname = {json.dumps(name)}\n")
    rule = "1 to 100 characters: ASCII letters, digits, '.', '_' and '-', starting with a"
    _fails(lambda: load_mission_case(case), f"case.name = {name!r} is not allowed", rule)
    sizing = tmp_path / "sizing.toml"
    sizing.write_text(f"[case]\nname = {json.dumps(name)}\n")
    _fails(lambda: load_sizing_case(sizing), "sizing.toml: case.name", rule)


@pytest.mark.parametrize("name", ["t", "integrated_v2", "run-1.5", "A" * 100, "9lives"])
def test_a_folder_name_is_a_case_name(tmp_path, name):
    assert load_mission_case(_case(tmp_path, f'[case]\nname = "{name}"\n')).name == name
    sizing = tmp_path / "hx_sizing.toml"
    sizing.write_text(sizing.read_text().replace('name = "hx_sizing"', f'name = "{name}"'))
    assert len(load_sizing_case(sizing)[0]) == 6


def test_every_numeric_field_declares_its_physical_range():
    missing = []
    for title, schema in (("mission", MISSION_SCHEMA), ("thermal", THERMAL_SCHEMA),
                          ("hx_sizing", SIZING_SCHEMA), ("optimize", OPTIMIZE_SCHEMA)):
        for name, spec in schema_fields(schema).items():
            kind = spec.item if spec.kind is list else spec.kind
            numeric = isinstance(kind, type) and issubclass(kind, (int, float)) \
                and kind is not bool
            if numeric and spec.choices is None and (spec.lo is None or spec.hi is None):
                missing.append(f"{title}: {name}")
    assert not missing, missing


@pytest.mark.parametrize("extra, fragments", [
    ("pressure_Pa = { '2' = [101325.0, nan] }\n",
     ["hx_sizing.pressure_Pa.2[1] = nan is not finite; allowed 1000 <= pressure_Pa <= 1e+07"]),
    ("pressure_Pa = { '2' = [101325.0] }\n", ["hx_sizing.pressure_Pa.2 must have 2 entries"]),
    ("pressure_Pa = { '2' = [101325.0, 5e7] }\n", ["hx_sizing.pressure_Pa.2[1] = 50000000.0 is "
                                                   "out of range"]),
    ("pressure_Pa = { '2' = 3.0 }\n", ["hx_sizing.pressure_Pa.2 = 3.0 must be a list"]),
    ("pressure_Pa = { '2' = ['1e5', 1e5] }\n", ["hx_sizing.pressure_Pa.2[0] = '1e5' has the "
                                                "wrong type"]),
    ("pressure_Pa = { '9' = [1e5, 1e5] }\n", ["hx_sizing.pressure_Pa.9 names no HX"]),
    ("gas_pressure_Pa = nan\n", ["hx_sizing.gas_pressure_Pa = nan is not finite"]),
    ("eta_0 = inf\n", ["hx_sizing.eta_0 = inf is not finite"]),
])
def test_sizing_overrides_are_finite_pressures_in_range(tmp_path, extra, fragments):
    case = tmp_path / "sizing.toml"
    data = data_path("hx_design_points.csv")
    case.write_text(f'[hx_sizing]\ndesign_points = "{data.as_posix()}"\n'
                    f'bounds = "{data_path("hx_bounds.csv").as_posix()}"\n{extra}')
    _fails(lambda: load_sizing_case(case), *fragments)


@pytest.mark.parametrize("text, fragments", [
    ("[optimize]\ns_bounds_mm = [0.5, 50.0]\n",
     ["optimize.s_bounds_mm[1] = 50.0 is out of range; allowed 0.1 <= s_bounds_mm <= 20"]),
    ("[optimize]\nL_bounds_m = [nan, 1.0]\n", ["optimize.L_bounds_m[0] = nan is not finite"]),
    ("[optimize]\ndP_min_Pa = 1e9\n", ["optimize.dP_min_Pa = 1000000000.0 is out of range"]),
    ("[optimize]\nobjective = \"mass\"\n", ["optimize.objective = 'mass' is not allowed"]),
    ("[vehicle]\nS_ref_m2 = nan\n", ["vehicle.S_ref_m2 = nan is not finite"]),
    ("[thermal]\nmodels = 3\n", ["thermal.models = 3 has the wrong type"]),
])
def test_case_fields_are_checked_at_load(tmp_path, text, fragments):
    _fails(lambda: load_mission_case(_case(tmp_path, GOOD + text)), *fragments)


def test_a_field_reports_its_range_with_the_exact_bounds():
    field = Field(int, 0, lo=0, hi=2**31 - 1)
    _fails(lambda: field.validate(-1, "hx_sizing.global.seed"),
           "hx_sizing.global.seed = -1 is out of range; allowed 0 <= seed <= 2147483647")


@pytest.mark.parametrize("text, tables, fragment", [
    (GOOD, {"hx_sizes_global": _set_design("L_m", 5000)}, "L_m = 5000.0 is out of range"),
    (GOOD + "[engine.parameters]\nBPR = 80.0\n", {}, "engine.parameters.BPR = 80.0"),
    (GOOD, {"drag_polar": _replace_cell(9, "CD", "-0.01")}, "row 9 CD = -0.01 is out of range"),
    ('[case]\nname = "../up"\n', {}, "case.name = '../up' is not allowed"),
])
def test_t2t_run_stops_with_one_line_and_writes_nothing(tmp_path, capsys, text, tables,
                                                        fragment):
    from t2t_mdao.cli import main

    out = tmp_path / "out"
    rc = main(["run", str(_case(tmp_path, text, **tables)), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith("t2t run: error: ") and fragment in err, err
    assert not out.exists()


CONDITIONS_HEADER = ("condition,id,T_cold_K,mdot_cold_kg_s,P_cold_Pa,P_exit_cold_Pa,T_hot_K,"
                     "mdot_hot_kg_s,P_hot_Pa,P_exit_hot_Pa,Q_W\n")
CRUISE_ROW = "cruise,1,250.0,3.0,30000.0,24000.0,330.0,1.8144,300000.0,,100000.0\n"


@pytest.mark.parametrize("rows, fragments", [
    (CRUISE_ROW.replace(",1,", ",9,"), ("condition 'cruise', hx 9", "allowed ids")),
    (CRUISE_ROW + CRUISE_ROW, ("appears twice",)),
    (CRUISE_ROW.replace("cruise", "design"), ("reserved name 'design'",)),
    (CRUISE_ROW.replace("cruise", "2nd"), ("condition '2nd'", "not a name")),
    (CRUISE_ROW.replace("30000.0,24000.0", "30000.0,31000.0"),
     ("P_exit_cold_Pa", "allowed 0 < P_exit_cold_Pa <= 30000")),
    (CRUISE_ROW.replace("30000.0,24000.0", "50.0,24000.0"), ("P_cold_Pa", "allowed")),
    (CRUISE_ROW.replace("100000.0", "9.0e6"), ("Q_W", "impossible duty")),
    (CRUISE_ROW.replace("250.0", "340.0"), ("T_hot_K", "must exceed")),
])
def test_a_bad_conditions_table_is_one_line_naming_file_condition_and_column(tmp_path, rows,
                                                                            fragments):
    table = tmp_path / "conditions.csv"
    table.write_text(CONDITIONS_HEADER + rows)
    case = {"hx_sizing": {"physics": "engineering", "design_points": str(data_path(
        "hx_design_points.csv")), "bounds": str(data_path("hx_bounds.csv")),
        "conditions": {"table": str(table)}}}
    with pytest.raises(UserInputError) as info:
        load_sizing_case(case)
    message = str(info.value)
    assert "\n" not in message and "conditions.csv" in message
    for fragment in fragments:
        assert fragment in message


@pytest.mark.parametrize("cells, fragments", [
    ("35000,", ("mach is empty", "both blank")),
    (",0.8", ("altitude_ft is empty",)),
    ("90000,0.8", ("altitude_ft = 90000", "allowed 0 <= altitude_ft <= 60000")),
    ("35000,2.5", ("mach = 2.5", "allowed 0 <= mach <= 2")),
])
def test_a_bad_design_point_flight_condition_is_one_line(tmp_path, cells, fragments):
    lines = data_path("hx_design_points.csv").read_text().splitlines()
    rows = [lines[0] + ",altitude_ft,mach"] + [
        line + ("," + cells if line.startswith("5,") else ",,") for line in lines[1:]]
    table = tmp_path / "points.csv"
    table.write_text("\n".join(rows) + "\n")
    with pytest.raises(UserInputError) as info:
        load_sizing_case({"hx_sizing": {"design_points": str(table),
                                        "bounds": str(data_path("hx_bounds.csv"))}})
    message = str(info.value)
    assert "\n" not in message and "points.csv: hx 5" in message
    for fragment in fragments:
        assert fragment in message
