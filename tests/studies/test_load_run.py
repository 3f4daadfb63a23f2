"""`t2t_mdao.load_run`: a run folder as data (t2t_mdao/post/results.py).

One real run of ``cases/mission.toml`` (12 phases, no thermal systems; ~15 s), read back:
the concatenated timeseries against the recorder read directly (exact: the same numbers),
unit conversion (to round-off), the errors of unknown names and units, and the data frame
when pandas is installed.
"""

import json
import shutil
import sys

import numpy as np
import openmdao.api as om
import pytest

import t2t_mdao
from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.post.results import RunResults, Timeseries, UnknownTimeseriesError, load_run
from t2t_mdao.studies.run import run_case


@pytest.fixture(scope="module")
def mission_run(tmp_path_factory):
    """A run folder of ``cases/mission.toml`` and its summary."""
    out = tmp_path_factory.mktemp("load_run") / "mission"
    summary = run_case(cases_dir() / "mission.toml", out=out)
    return out, summary


@pytest.fixture(scope="module")
def run(mission_run):
    return load_run(mission_run[0])


def test_the_package_exports_load_run(mission_run):
    assert t2t_mdao.load_run is load_run and "load_run" in t2t_mdao.__all__
    assert "load_run" in t2t_mdao.__doc__


def test_summary_optimization_and_case(run, mission_run):
    out, summary = mission_run
    assert isinstance(run, RunResults)
    assert run.summary == json.loads((out / "summary.json").read_text())
    assert run.summary["fuel_total_kg"] == pytest.approx(summary["fuel_total_kg"], rel=1e-15)
    # a `t2t run` folder: no optimization; the case as run (case.json: its validated
    # sections, the shipped case's own values)
    assert run.optimization is None
    assert run.case_name == "mission"
    assert run.case == json.loads((out / "case.json").read_text())
    shipped = load_mission_case(cases_dir() / "mission.toml")
    assert run.case == json.loads(json.dumps(shipped.data, default=str))


def test_phases_are_in_flight_order(run):
    # the order in which the phases were solved, one after the other (summary.json)
    assert run.phases == tuple(p["phase"] for p in run.summary["solver"]["phases"])
    assert run.phases == tuple(f"seg{k:02d}" for k in range(1, 13))


def test_time_is_the_whole_mission(run):
    t, values, units = run.timeseries("h")
    assert units == "m"
    assert t.shape == values.shape == (run.summary["nodes"],)
    assert t[0] == 0.0
    assert t[-1] == pytest.approx(run.summary["mission_duration_s"], rel=1e-12)
    assert np.all(np.diff(t) >= 0.0)
    # each phase boundary's node is kept, once for each phase: the same time twice
    phases = run.node_phases()
    for before, after in zip(run.phases[:-1], run.phases[1:]):
        last = np.flatnonzero(phases == before)[-1]
        assert phases[last + 1] == after and t[last + 1] == t[last]


def test_values_are_the_recorders(run, mission_run):
    final = om.CaseReader(str(mission_run[0] / "cases.sql")).get_case("final")
    phases = run.node_phases()
    assert len(phases) == run.summary["nodes"]
    for name in ("h", "W_fuel_engines", "thrust"):
        ts = run.timeseries(name)
        for ph in ("seg01", "seg07", "seg12"):
            direct = final.get_val(f"traj.{ph}.timeseries.{name}").ravel()
            np.testing.assert_array_equal(ts.values[phases == ph], direct)
            np.testing.assert_array_equal(ts.time[phases == ph],
                                          final.get_val(f"traj.{ph}.timeseries.time").ravel())
    # the engine fuel at the end of the last phase is the summary's
    assert run.timeseries("fuel_used_engine", units="kg").values[-1] == pytest.approx(
        run.summary["fuel_engine_kg"], rel=1e-12)


def test_units_conversion(run):
    kelvin = run.timeseries("T_amb", units="K")
    celsius = run.timeseries("T_amb", units="degC")
    assert isinstance(celsius, Timeseries)
    assert (kelvin.units, celsius.units) == ("K", "degC")
    np.testing.assert_allclose(celsius.values, kelvin.values - 273.15, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(celsius.time, kelvin.time)
    # without units: the recorded ones (dymos' atmosphere gives its temperature in degR)
    recorded = run.timeseries("T_amb")
    assert recorded.units == run.units("T_amb") == "degR"
    np.testing.assert_allclose(recorded.values * 5.0 / 9.0, kelvin.values, rtol=1e-12)
    assert 210.0 < kelvin.values.min() < kelvin.values.max() < 320.0


def test_peak_and_where(run):
    top = run.peak("h", units="ft")
    t, h, _ = run.timeseries("h", units="ft")
    assert top.value == h.max() == pytest.approx(35000.0, rel=1e-6)
    assert top.time == t[np.argmax(h)] and top.units == "ft"
    low = run.peak("m_fuel", units="kg", lowest=True)
    assert low.value == pytest.approx(run.summary["fuel_remaining_kg"], rel=1e-12)
    assert (low.phase, low.time) == ("seg12", pytest.approx(7700.0))


def test_names(run):
    names = run.names()
    assert names == sorted(names)
    assert {"time", "h", "mach", "T_amb", "thrust", "m_fuel", "Xdot_des_PS"} <= set(names)
    assert "T_tank" not in names  # no thermal systems in this case


def test_unknown_name_is_a_one_line_key_error_with_close_matches(run):
    with pytest.raises(KeyError) as info:
        run.timeseries("T_ambient")
    message = str(info.value)
    assert isinstance(info.value, UnknownTimeseriesError)
    assert isinstance(info.value, UserInputError)  # the CLI's one-line error
    assert "'T_ambient'" in message and "T_amb" in message and "\n" not in message
    assert not message.startswith("'")  # not KeyError's quoted repr
    with pytest.raises(KeyError, match="no close match"):
        run.timeseries("zzqqx")
    with pytest.raises(KeyError, match="fuel_used_engine"):
        run.peak("fuel_used")


def test_bad_units_name_the_series(run):
    with pytest.raises(UserInputError, match="'mach' \\(dimensionless\\).*'degC'"):
        run.timeseries("mach", units="degC")
    with pytest.raises(UserInputError, match="'T_amb' \\(recorded in degR\\).*'furlong'"):
        run.timeseries("T_amb", units="furlong")


def test_dataframe(run):
    pd = pytest.importorskip("pandas")
    df = run.to_dataframe(["h", "T_amb"])
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["time", "phase", "h", "T_amb"]
    assert len(df) == run.summary["nodes"]
    np.testing.assert_array_equal(df["h"].to_numpy(), run.timeseries("h").values)
    np.testing.assert_array_equal(df["time"].to_numpy(), run.timeseries("h").time)
    assert df.attrs["units"] == {"time": "s", "phase": None, "h": "m", "T_amb": "degR"}
    assert list(df["phase"].unique()) == list(run.phases)
    every = run.to_dataframe()
    assert set(every.columns) == {"time", "phase"} | (set(run.names()) - {"time"})


def test_dataframe_without_pandas_says_so(run, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` raises ImportError
    with pytest.raises(ImportError, match="needs pandas.*pip install pandas"):
        run.to_dataframe()


def test_folder_copy_with_case_and_optimization(mission_run, tmp_path):
    # the JSON files alone: the recorder is read on the first timeseries only
    folder = tmp_path / "copy"
    folder.mkdir()
    shutil.copy(mission_run[0] / "summary.json", folder / "summary.json")
    (folder / "optimization.json").write_text(json.dumps({"objective": "fuel", "final": 1.0}))
    (folder / "case.json").write_text(json.dumps({"case": {"name": "mission"}}))
    run = load_run(folder)
    assert run.optimization == {"objective": "fuel", "final": 1.0}
    assert run.case == {"case": {"name": "mission"}}
    with pytest.raises(UserInputError, match="cases.sql does not exist"):
        run.timeseries("h")


@pytest.mark.parametrize("make, fragment", [
    (lambda p: p / "nope", "is not a folder"),
    (lambda p: p, "summary.json does not exist"),
])
def test_not_a_run_folder(tmp_path, make, fragment):
    with pytest.raises(UserInputError, match=fragment):
        load_run(make(tmp_path))
