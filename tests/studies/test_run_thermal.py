"""`t2t run` of a thermal case: the summary, its solver and exergy blocks, and the plots.

Two segments of the baseline case (the original's lumped exchangers): the files of a thermal
run, not the mission's physics (``tests/mission/test_thermal_mission.py``). Tolerances: the
fuel and exergy sums close to round-off (1e-9 relative); the plots exist and are not empty.
"""

import json

import numpy as np

from t2t_mdao.studies.run import run_case

from helpers import short_case_data


def test_run_writes_thermal_summary_and_plots(tmp_path):
    # two segments: the files and plots of a thermal run, not the mission's physics (the
    # climb of the second: at the first one's constant altitude W_mech is zero and the
    # fuel's exergy all counted destroyed, so that fuel_in > total would not hold)
    data = short_case_data(case="baseline.toml", mission={"segments": 2})
    out = tmp_path / "run"
    summary = run_case(data, out=out)
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["hx_model"] == "original_lumped"
    # every phase converged, and by its predictor (one given up costs a whole nested solve)
    assert all(p["converged"] for p in on_disk["solver"]["phases"])
    assert on_disk["solver"]["predictor_fallbacks"] == 0
    for key in ("fuel_tank", "LCA", "ACA", "cockpit_exit", "IPP_TIT"):
        assert np.isfinite(on_disk["max_K"][key])
    assert 250.0 < summary["max_K"]["LCA"] < 360.0
    assert summary["ipp_max_speed_rpm"] < summary["ipp_speed_limit_rpm"]
    assert summary["min_entropy_generation_W_per_K"] > 0.0
    assert abs(summary["fuel_total_kg"] - summary["fuel_engine_kg"] - summary["fuel_ipp_kg"]) < 1e-9
    x = on_disk["exergy_destroyed_GJ"]
    assert set(x) == {"total", "PS", "AVS", "APTMS", "FTMS", "wake_unmodelled"}
    assert abs(x["total"] - sum(v for k, v in x.items() if k != "total")) < 1e-9 * x["total"]
    assert on_disk["exergy_GJ"]["fuel_in"] > x["total"] > 0.0
    for png in ("ipp_speed", "ipp_tit", "aptms_temperatures", "fuel_temperature", "hx_duty",
                "hx_outlet_cold", "hx_outlet_hot", "fuel_used", "fuel_flow",
                "exergy_destruction_rate", "exergy_cumulative", "exergy_dead_state"):
        assert (out / f"{png}.png").stat().st_size > 1000, png
