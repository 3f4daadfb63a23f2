"""`t2t run` and `t2t report`: bad input is one line, exit 2, nothing written."""

import shutil

import pytest

from t2t_mdao.cli import main
from t2t_mdao.config.data import cases_dir, data_path


def _case(tmp_path, text, profile_rows=None, duty_rows=None):
    """A mission case in tmp_path with (edited) copies of the shipped tables."""
    (tmp_path / "data").mkdir(exist_ok=True)
    for name in ("mission_profile.csv", "reps_duty.csv", "hpeas_duty.csv", "drag_polar.csv",
                 "hx_sizes_global.json", "hx_design_points.csv", "hx_bounds.csv"):
        shutil.copy(data_path(name), tmp_path / "data" / name)
    shutil.copy(cases_dir() / "hx_sizing.toml", tmp_path / "hx_sizing.toml")
    for fname, rows in (("mission_profile.csv", profile_rows), ("reps_duty.csv", duty_rows)):
        if rows:
            lines = (tmp_path / "data" / fname).read_text().splitlines()
            for i, row in rows.items():
                if row is None:
                    del lines[i]
                else:
                    lines[i] = row
            (tmp_path / "data" / fname).write_text("\n".join(lines) + "\n")
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


GOOD = '[case]\nname = "t"\n'


@pytest.mark.parametrize("text,profile,duty,fragments", [
    ('[mission]\norder = 3\n', None, None, ["case.name is missing"]),
    (GOOD + '[mission]\nsegment_length_s = 1.0\n', None, None,
     ["mission.segment_length_s = 1.0", "allowed 5 <= segment_length_s <= 5000"]),
    (GOOD + '[mission]\nsegments = 13\n', None, None,
     ["mission.segments = 13 exceeds the profile's 12 segments", "allowed 0..12"]),
    (GOOD + '[solver]\npredictor_atol = 0.0\n', None, None,
     ["solver.predictor_atol = 0.0", "allowed 0 < predictor_atol <= 1"]),
    (GOOD + '[vehicle]\nm_fuel_initial_kg = -5.0\n', None, None,
     ["vehicle.m_fuel_initial_kg = -5.0", "allowed 0 < m_fuel_initial_kg"]),
    (GOOD + '[wings]\nspan = 3\n', None, None, ["wings is not a known section"]),
    (GOOD + '[mission]\nprofile = "nope.csv"\n', None, None, ["mission.profile = 'nope.csv'",
                                                              "does not exist"]),
    (GOOD, {3: "3,transonic cruise,517,0.8,0.8,33000,35000"}, None,
     ["segment 3 starts at Mach 0.8, 33000 ft", "segments must be continuous"]),
    (GOOD, {2: "2,transonic climb,-405,0.8,0.8,1000,35000"}, None,
     ["segment 2 duration_s = -405", "allowed duration_s > 0"]),
    (GOOD, {1: "1,subsonic acceleration,78,0.0,1.3,1000,1000"}, None,
     ["segment 1 mach_end = 1.3", "allowed 0 <= mach_end <= 0.95"]),
    (GOOD, None, {13: None}, ["reps_duty.csv: needs 13 rows"]),
    (GOOD, None, {3: "2,400,290000,105000,36000,12000,56000,4000"}, ["segment 2 time_s = 400",
                                                                   "allowed time_s = 483"]),
    (GOOD + '[hx]\nsizes = "data/missing.json"\n', None, None, ["hx.sizes = 'data/missing.json'"]),
    (GOOD + '[thermal]\nenabled = true\nipp_electrical_share = 1.6\n', None, None,
     ["thermal.ipp_electrical_share = 1.6", "allowed 0 <= ipp_electrical_share <= 1"]),
    (GOOD + '[thermal]\nenabled = true\nipp_loads = "fans"\n', None, None,
     ["thermal.ipp_loads = 'fans'", "allowed: 'duty', 'all'"]),
    (GOOD + '[thermal]\nenabled = true\nipp_generator_rating_W = 0.0\n', None, None,
     ["thermal.ipp_generator_rating_W = 0.0", "allowed 10000 <= ipp_generator_rating_W"]),
    (GOOD + '[thermal]\nenabled = true\nmodels = { "9" = "original_lumped" }\n', None, None,
     ["thermal.models.9 names no HX", "allowed ids: 1, 2, 3, 4, 5, 6"]),
    (GOOD + '[mission]\nfuel_exergy = "gibbs"\n', None, None,
     ["mission.fuel_exergy = 'gibbs'", "allowed: 'lhv', 'surrogate'"]),
    (GOOD + '[mission]\nfuel_exergy = "surrogate"\nfuel_surrogate = "none.csv"\n', None, None,
     ["mission.fuel_surrogate = 'none.csv'", "does not exist"]),
])
def test_bad_mission_case(tmp_path, capsys, text, profile, duty, fragments):
    case = _case(tmp_path, text, profile, duty)
    out = tmp_path / "out"
    rc = main(["run", str(case), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for frag in fragments:
        assert frag in lines[0], lines[0]
    assert not out.exists()


def test_report_of_a_folder_that_is_not_a_run(tmp_path, capsys):
    rc = main(["report", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "summary.json does not exist" in err and len(err.strip().splitlines()) == 1


def _fake_run(folder, fuel, exergy_total, s_cold, optimized=None):
    import json

    folder.mkdir()
    summary = {"case": folder.name, "hx_model": "transient_osf", "fuel_total_kg": fuel,
               "fuel_engine_kg": fuel - 80.0, "fuel_ipp_kg": 80.0,
               "exergy_destroyed_GJ": {"total": exergy_total, "PS": 0.5 * exergy_total,
                                       "AVS": 0.2 * exergy_total, "APTMS": 1.0, "FTMS": 0.2,
                                       "wake_unmodelled": 0.3 * exergy_total - 1.2},
               "hx": {"1": {"name": "Air-Air", "mass_kg": 19.0, "dP_cold_Pa": 3.0e4,
                            "dP_hot_Pa": 1.2e4, "s_cold_mm": s_cold, "s_hot_mm": 1.1, "L_m": 0.3}}}
    (folder / "summary.json").write_text(json.dumps(summary))
    if optimized:
        (folder / "optimization.json").write_text(json.dumps({"objective": optimized}))


def test_compare_tabulates_runs_and_writes_its_files(tmp_path, capsys):
    import json

    _fake_run(tmp_path / "integrated", 11020.0, 450.0, 0.9)
    _fake_run(tmp_path / "opt_fuel", 10990.0, 449.0, 1.4, optimized="fuel")
    out = tmp_path / "cmp"
    rc = main(["compare", str(tmp_path / "integrated"), str(tmp_path / "opt_fuel"),
               "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    assert "integrated" in text and "opt_fuel" in text and "11020.0" in text and "10990.0" in text
    assert "exergy destroyed PS, GJ" in text and "HX 1" in text and "1.400" in text
    table = json.loads((out / "comparison.json").read_text())
    assert table["runs"] == ["integrated", "opt_fuel"]
    assert table["mission"]["objective (optimized for)"] == [None, "fuel"]
    assert table["hx"]["1"]["dP cold, kPa"] == [30.0, 30.0]
    # a quantity neither run has (these summaries have no outlet Mach or fan) is left out
    assert "max fan pressure ratio" not in table["hx"]["1"]
    assert "<table>" in (out / "comparison.html").read_text()


def test_compare_of_a_folder_that_is_not_a_run(tmp_path, capsys):
    rc = main(["compare", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "summary.json does not exist" in err and len(err.strip().splitlines()) == 1
