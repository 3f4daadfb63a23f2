"""The 12-segment mission (AVS + PS + REPS/HPEAS): accuracy checks and outputs.

Tolerances: the issue's figures. Collocation against an independent BDF re-integration
of every phase, and against a grid with twice the segments, both within 0.1 % in fuel;
the total derivative against central finite differences to 1e-5 relative, with the Newton
tolerances tightened so that the differences are not solver noise (a 1 kg step changes the
fuel by 0.02 kg; Newton's 1e-10 residual is far below that). The default run checks the
accuracy on the first three segments (acceleration, the transonic climb with its thrust
shortfall, cruise) and the outputs on the whole mission, written once by ``run_case``; the
accuracy checks of all twelve segments are ``slow``.
"""

import json

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import load_mission_case, read_case_file
from t2t_mdao.studies.run import run_case

from helpers import solved_mission

CASE = cases_dir() / "mission.toml"
SHORT_SEGMENTS = 3


def _solved(overrides=None, segments=0):
    data = read_case_file(CASE)
    data["mission"]["segments"] = segments
    for section, values in (overrides or {}).items():
        data.setdefault(section, {}).update(values)
    return solved_mission(data)


def _fuel(prob, case):
    return prob.get_val(f"traj.{case.segments[-1].name}.timeseries.fuel_used_engine", units="kg")[
        -1, 0
    ]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """``t2t run cases/mission.toml``: its output folder, summary and the recorded final
    case (``get_val`` like a problem's), with the case it flew."""
    out = tmp_path_factory.mktemp("mission") / "run"
    summary = run_case(CASE, out=out)
    final = om.CaseReader(str(out / "cases.sql")).get_case("final")
    return out, summary, final, load_mission_case(CASE)


@pytest.fixture(scope="module")
def mission(run):
    """The whole mission's final case and the case."""
    return run[2], run[3]


@pytest.fixture(scope="module")
def short_mission():
    """The first three segments, solved."""
    return _solved(segments=SHORT_SEGMENTS)


def test_engine_fuel_in_range(mission):
    prob, case = mission
    # the window; calibration to the thesis figure completes with the thermal model
    assert 9500.0 < _fuel(prob, case) < 12500.0
    m_fuel = prob.get_val("traj.seg12.timeseries.m_fuel", units="kg")[-1, 0]
    assert m_fuel == pytest.approx(case.data["vehicle"]["m_fuel_initial_kg"] - _fuel(prob, case))


def test_thrust_met_or_shortfall_reported(mission):
    prob, case = mission
    for seg in case.segments:
        ts = f"traj.{seg.name}.timeseries."
        req, thr = prob.get_val(ts + "thrust_required"), prob.get_val(ts + "thrust")
        tmax, tidle = prob.get_val(ts + "thrust_max"), prob.get_val(ts + "thrust_idle")
        short = prob.get_val(ts + "thrust_shortfall")
        ok = (req > tidle * 1.05) & (req < tmax * 0.95)
        # met where it can be (the smooth idle/max clipping blends within 1e-4 relative)
        assert np.allclose(thr[ok], req[ok], rtol=1e-4)
        # never hidden: delivered + shortfall covers the requirement where it exceeds the max
        over = req > tmax * 1.05
        assert np.all(thr[over] + short[over] >= 0.99 * req[over])
    # the transonic climb to 35 kft at M 0.8 asks for more than four engines give
    assert np.max(prob.get_val("traj.seg02.timeseries.thrust_shortfall")) > 1e4


def _bdf_fuel_ratio(prob, case, tol):
    """Engine fuel of the BDF re-integration of every phase over that of the collocation."""
    sim = prob.model.traj.simulate(method="BDF", atol=tol, rtol=tol)
    colloc, simulated = 0.0, 0.0
    for seg in case.segments:
        c = prob.get_val(f"traj.{seg.name}.timeseries.fuel_used_engine")
        s = sim.get_val(f"traj.{seg.name}.timeseries.fuel_used_engine")
        colloc += c[-1, 0] - c[0, 0]
        simulated += s[-1, 0] - s[0, 0]
    return simulated / colloc


def test_collocation_matches_bdf_simulation_short(short_mission):
    # BDF tolerances of 1e-7: the fuel ratio moves by 5e-7 between 1e-7 and 1e-9 (measured
    # 2.6076e-4 against 2.6030e-4 from 1), 2,000 times below the 1e-3 it is checked to, at
    # 60 % of the cost
    assert abs(_bdf_fuel_ratio(*short_mission, tol=1e-7) - 1.0) < 1e-3


@pytest.mark.slow
def test_collocation_matches_bdf_simulation():
    assert abs(_bdf_fuel_ratio(*_solved(), tol=1e-9) - 1.0) < 1e-3


def _grid_convergence(prob, case, segments):
    fine, fine_case = _solved({"mission": {"segment_length_s": 50.0, "min_segments": 8}},
                              segments=segments)
    assert abs(_fuel(fine, fine_case) / _fuel(prob, case) - 1.0) < 1e-3


def test_grid_convergence_short(short_mission):
    _grid_convergence(*short_mission, segments=SHORT_SEGMENTS)


@pytest.mark.slow
def test_grid_convergence(mission):
    _grid_convergence(*mission, segments=0)


def test_total_derivative_against_finite_differences():
    prob, case = _solved({"solver": {"newton_atol": 1e-10, "newton_rtol": 1e-12}},
                         segments=SHORT_SEGMENTS)
    of = f"traj.{case.segments[-1].name}.timeseries.fuel_used_engine"
    data = prob.check_totals(of=[of], wrt=["traj.parameters:m_empty_payload"], method="fd",
                             form="central", step=1.0, out_stream=None)
    for entry in data.values():
        assert entry["rel error"].forward < 1e-5
        assert entry["J_fwd"][-1, 0] > 0.0  # heavier vehicle burns more fuel


def test_run_case_writes_outputs(run):
    out, summary, final, _ = run
    data = json.loads((out / "summary.json").read_text())
    assert data == json.loads(json.dumps(summary))
    for key in ("case", "mission_duration_s", "fuel_total_kg", "fuel_engine_kg", "fuel_ipp_kg",
                "thrust_shortfall_max_N", "wall_s", "hx"):
        assert key in data
    # the timing breakdown: every step named, a run computes no derivatives
    timing = data["timing_s"]
    assert set(timing) == {"setup", "seeding", "solve", "derivatives", "reports", "total"}
    assert timing["derivatives"] == 0.0 and timing["solve"] > 0.0
    # consecutive steps: they add up to the whole run (wall_s is taken before the reports)
    assert sum(v for k, v in timing.items() if k != "total") == pytest.approx(timing["total"],
                                                                              abs=0.5)
    assert timing["total"] >= data["wall_s"]
    assert data["mission_duration_s"] == 7700.0
    for name in ("n2.html", "cases.sql", "report.html", "altitude.png", "mach.png", "thrust.png",
                 "fuel_flow.png", "fuel_used.png"):
        assert (out / name).is_file(), name
    assert final.get_val("traj.seg12.timeseries.time")[-1, 0] == pytest.approx(7700.0)
    assert data["fuel_engine_kg"] == pytest.approx(
        final.get_val("traj.seg12.timeseries.fuel_used_engine", units="kg")[-1, 0], rel=1e-12)


def _series(prob, case, name, units=None):
    return np.concatenate([prob.get_val(f"traj.{s.name}.timeseries.{name}", units=units).ravel()
                           for s in case.segments])


def test_exergy_destruction_of_the_propulsion_and_the_airframe(mission):
    # mission only (no thermal systems): PS and AVS destroy most of the fuel exergy (the
    # original's preliminary analysis: PS ~48 %, AVS ~18 %, the rest wake); the balance's
    # parts add up to the mission integrals (round-off)
    prob, case = mission
    x = {
        k: prob.get_val(f"exergy.{k}", units="GJ")[0]
        for k in (
            "X_fuel",
            "W_mech",
            "X_des_total",
            "X_des_PS",
            "X_des_AVS",
            "X_des_wake_unmodelled",
        )
    }
    assert abs(x["X_fuel"] - x["W_mech"] - x["X_des_total"]) < 1e-9 * x["X_fuel"]
    assert abs(x["X_des_total"] - x["X_des_PS"] - x["X_des_AVS"] - x["X_des_wake_unmodelled"]) \
        < 1e-9 * x["X_fuel"]
    assert 0.35 < x["X_des_PS"] / x["X_des_total"] < 0.65
    assert 0.10 < x["X_des_AVS"] / x["X_des_total"] < 0.35
    assert np.all(_series(prob, case, "Sgen_PS", "W/K") > 0.0)
    assert np.all(_series(prob, case, "Xdot_des_wake_unmodelled", "W") > 0.0)
    assert np.all(_series(prob, case, "H_star_over_LHV") == 1.0)


def test_fixed_dead_state_and_surrogate_fuel_exergy(short_mission):
    # the options change the exergy accounting, not the flight: same fuel to round-off;
    # surrogate H* within a few percent of the LHV (the original: within 2 %); destruction
    # against 298.15 K = (298.15 / T_amb) x the local-ambient figure of the same entropy
    prob, case = short_mission
    alt, acase = _solved({"mission": {"dead_state": "fixed", "fuel_exergy": "surrogate"}},
                         segments=SHORT_SEGMENTS)
    assert abs(_fuel(alt, acase) - _fuel(prob, case)) < 1e-9 * _fuel(prob, case)
    ratio = _series(alt, acase, "H_star_over_LHV")
    assert np.all((ratio > 1.0) & (ratio < 1.05)), (ratio.min(), ratio.max())
    assert np.all(_series(alt, acase, "T0", "K") == 298.15)
    S = _series(alt, acase, "S_gen_vehicle", "W/K")
    assert np.allclose(_series(alt, acase, "Xdot_des_total", "W"), 298.15 * S, rtol=1e-12)
    Ta = _series(prob, case, "T_amb", "K")
    S_local = _series(prob, case, "S_gen_vehicle", "W/K")
    assert np.allclose(_series(prob, case, "Xdot_des_total", "W"), Ta * S_local, rtol=1e-12)
