"""Operating conditions taken from a mission run (``t2t_mdao.post.conditions``), and a sizing
over them (``[hx_sizing.conditions]``, docs/model.md §7.11).

One segment of the integrated engineering case: each selected row is the node of its series'
mission maximum, with that node's recorded inlets, pressures and duty (exact: the values are
copied from the recorder); written and read back as a sizing case's conditions table they are
the same numbers (``repr`` round trip); and a local sizing over them meets every condition's
constraints (its optimizer's tolerance, 1e-6 relative)."""

import numpy as np
import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.post.conditions import mission_conditions, write_conditions
from t2t_mdao.post.reports import load_final_case, timeseries
from t2t_mdao.studies.hx_sizing import size_hx
from t2t_mdao.studies.run import run_case

from helpers import short_case_data


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("engineering") / "run"
    run_case(short_case_data("integrated_engineering.toml", mission={"segments": 1}), out=out)
    return out


def test_each_condition_is_the_node_of_its_series_maximum(run_dir):
    rows = mission_conditions(run_dir, select=("fan_pr_max", "duty_max"))
    # every cooling-air exchanger has a fan (4 rows), every exchanger a duty (6 rows), but
    # HX 4's PAO enters warmer than its fuel in the first segment: its heat flows the other
    # way and it is left out
    assert [r["condition"] for r in rows] == (
        [f"fan_pr_max_hx{i}" for i in ("1", "2", "3", "5")]
        + [f"duty_max_hx{i}" for i in ("1", "2", "3", "5", "6")])
    case = load_final_case(run_dir)
    for row in rows:
        series = (f"hx{row['id']}_fan_pr" if row["condition"].startswith("fan")
                  else f"hx{row['id']}_Q")
        t, y = timeseries(case, series)
        k = int(np.argmax(y[:, 0]))
        assert row["value"] == y[k, 0] and row["time_s"] == t[k]
        if series.endswith("_Q"):
            assert row["Q_W"] == abs(y[k, 0])
        # an overboard stream leaves at the ambient pressure, below what reaches the core
        assert (row["P_exit_cold_Pa"] != "") == (row["id"] in ("1", "2", "3", "5"))
        if row["P_exit_cold_Pa"] != "":
            assert 0.0 < row["P_exit_cold_Pa"] <= row["P_cold_Pa"]
        assert row["P_exit_hot_Pa"] == ""
        assert row["T_hot_K"] > row["T_cold_K"]


def test_a_sizing_over_mission_conditions_meets_each_of_them(run_dir, tmp_path):
    rows = [r for r in mission_conditions(run_dir, select=("fan_pr_max",)) if r["id"] == "1"]
    table = write_conditions(rows, tmp_path / "conditions.csv")
    case = {"hx_sizing": {"physics": "engineering", "fin_efficiency": "variable",
                          "design_points": str(cases_dir() / "data" / "hx_design_points.csv"),
                          "bounds": str(cases_dir() / "data" / "hx_bounds.csv"),
                          "conditions": {"table": str(table), "fan_pressure_ratio": 1.3}}}
    points, bounds, settings = load_sizing_case(case)
    (cond,) = points["1"].conditions
    row = rows[0]
    assert cond.Q == row["Q_W"] and cond.T_in[0] == row["T_cold_K"]
    assert cond.mdot[1] == row["mdot_hot_kg_s"] and cond.P_exit[0] == row["P_exit_cold_Pa"]
    assert cond.P[0] == 1.3 * row["P_cold_Pa"] and cond.P[1] == row["P_hot_Pa"]
    result = size_hx(hx="1", method="local", case=case, out=tmp_path / "size")["1"]["local"]
    assert result["success"]
    rated = result["conditions"][cond.condition]
    assert rated["duty_margin"] >= -1e-6
    assert rated["dP_cold_Pa"] <= min(3.0e4, cond.P[0] - cond.P_exit[0]) * (1.0 + 1e-6)
    assert rated["mach_out_cold"] <= settings.mach_max * (1.0 + 1e-6)
    assert (tmp_path / "size" / "report.html").read_text().count("fan_pr_max_hx1") == 1
