"""A case file builds on another with ``include`` (t2t_mdao/config/casefile.py)."""

import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.errors import UserInputError

BASELINE = cases_dir() / "baseline.toml"
#: The fields of a mission case that name files.
PATH_FIELDS = ("mission.profile", "mission.reps_duty", "mission.hpeas_duty",
               "mission.fuel_surrogate", "vehicle.drag_polar", "hx.sizes", "hx.sizing_case")


def _changed(a, b, prefix=""):
    """Dotted names of the fields in which two validated cases differ."""
    out = []
    for key in sorted(set(a) | set(b)):
        x, y = a.get(key), b.get(key)
        if isinstance(x, dict) and isinstance(y, dict):
            out += _changed(x, y, f"{prefix}{key}.")
        elif x != y:
            out.append(prefix + key)
    return out


def test_the_shipped_cases_differ_from_what_they_include_only_where_they_say():
    base = load_mission_case(BASELINE).data
    integrated = load_mission_case(cases_dir() / "integrated.toml").data
    fuel = load_mission_case(cases_dir() / "optimize_fuel.toml").data
    exergy = load_mission_case(cases_dir() / "optimize_exergy.toml").data
    assert _changed(base, integrated) == ["case.description", "case.name", "hx.model"]
    assert _changed(integrated, fuel) == ["case.description", "case.name",
                                          "mission.segment_length_s", "optimize"]
    assert _changed(fuel, exergy) == ["case.description", "case.name", "optimize.L_bounds_m",
                                      "optimize.objective", "optimize.s_bounds_mm"]


def test_a_table_merges_field_by_field(tmp_path):
    case = tmp_path / "warm_tank.toml"
    case.write_text(f'include = "{BASELINE.as_posix()}"\n[thermal]\nT_tank_initial_K = 300.0\n')
    base, warm = load_mission_case(BASELINE).data, load_mission_case(case).data
    # (the baseline's file paths, included from another folder, become absolute)
    assert sorted(set(_changed(base, warm)) - set(PATH_FIELDS)) == ["thermal.T_tank_initial_K"]
    assert warm["thermal"]["cooling_air"] == "ram" and warm["thermal"]["enabled"]


def test_an_included_file_in_another_folder_keeps_its_file_paths(tmp_path):
    # the baseline's data files are named relative to cases/: included from elsewhere they
    # are still found there (tmp_path has no data/ folder)
    case = tmp_path / "sub" / "case.toml"
    case.parent.mkdir()
    case.write_text(f'include = "{BASELINE.as_posix()}"\n')
    loaded = load_mission_case(case)
    assert len(loaded.segments) == 12
    assert loaded.data["vehicle"]["drag_polar"] == str(cases_dir() / "data" / "drag_polar.csv")
    # a path the including file gives is its own, relative to its folder
    (tmp_path / "sub" / "short.csv").write_text((cases_dir() / "data" /
                                                 "mission_profile.csv").read_text())
    case.write_text(f'include = "{BASELINE.as_posix()}"\n[mission]\nprofile = "short.csv"\n')
    assert load_mission_case(case).data["mission"]["profile"] == "short.csv"


@pytest.mark.parametrize("files, message", [
    ({"a.toml": 'include = "a.toml"\n'}, r"include = 'a.toml' is not allowed: a.toml -> a.toml"),
    ({"a.toml": 'include = "b.toml"\n', "b.toml": 'include = "a.toml"\n'},
     r"a.toml -> b.toml -> a.toml is a cycle"),
    ({"a.toml": 'include = "missing.toml"\n'}, r"include = 'missing.toml' names a file that"),
    ({"a.toml": "include = 3\n"}, r"include = 3 is not allowed; expected the path of a case"),
])
def test_a_bad_include_is_a_one_line_error_naming_it(tmp_path, files, message):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    with pytest.raises(UserInputError, match=message):
        load_mission_case(tmp_path / "a.toml")


def test_the_path_fields_are_those_the_schema_marks():
    from t2t_mdao.config.casefile import Field
    from t2t_mdao.config.mission_case import MISSION_SCHEMA

    def marked(schema, prefix=""):
        for key, sub in schema.items():
            if isinstance(sub, dict):
                yield from marked(sub, f"{prefix}{key}.")
            elif isinstance(sub, Field) and sub.path:
                yield prefix + key

    assert sorted(marked(MISSION_SCHEMA)) == sorted(PATH_FIELDS)


def test_the_engine_file_is_a_mission_case_fragment(tmp_path):
    # cases/engine.toml's [engine] table means what a mission case's does: a case includes it
    from t2t_mdao.components.propulsion.turbofan import (
        DEFAULT_PARAMETERS,
        ENGINE_CASE,
        TurbofanParameters,
        load_engine_parameters,
    )

    case = load_mission_case({"include": ENGINE_CASE.name, "case": {"name": "engine_only"}})
    engine = case.data["engine"]
    assert engine["n_engines"] == 4
    assert TurbofanParameters.from_mapping(engine["parameters"]) == DEFAULT_PARAMETERS
    assert load_engine_parameters(ENGINE_CASE) == DEFAULT_PARAMETERS
    # the cycle parameters belong in [engine.parameters]: a flat [engine] table is an error
    flat = tmp_path / "flat.toml"
    flat.write_text("[engine]\nBPR = 2.5\n")
    with pytest.raises(ValueError, match=r"engine.BPR is not allowed; allowed: n_engines, "
                                         r"parameters \(the cycle parameters go in"):
        load_engine_parameters(flat)
