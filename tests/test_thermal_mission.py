"""The complete tip-to-tail model in the mission: APTMS + FTMS + six exchangers + engines.

A short mission (the first three segments of the profile: acceleration, climb to 35 kft,
cruise; 1,000 s) flown with each exchanger model keeps the default run in minutes; the
12-segment cases are exercised by the ``slow`` tests and ``t2t run``.

Tolerances: the loop energy balances at every collocation node to 1e-6 relative (the
issue's figure; the components close them to round-off, ~1e-12); entropy generation of
every exchanger positive at every node (second law, no tolerance).
"""

import json

import numpy as np
import pytest

from t2t_mdao.casefile import read_toml
from t2t_mdao.data import cases_dir
from t2t_mdao.mission_case import load_mission_case
from t2t_mdao.problems import build_mission_problem, initialize_mission
from t2t_mdao.run import run_case
from t2t_mdao.thermal import HX_IDS
from test_aptms import _balances as aptms_balances
from test_ftms import _balances as ftms_balances

SHORT_SEGMENTS = 3


def short_case_data(tmp_path, case="integrated.toml", **sections):
    """A thermal case's data with the profile and duty tables cut to their first segments."""
    data = read_toml(cases_dir() / case)
    for key, name, extra in (("profile", "mission_profile", 0), ("reps_duty", "reps_duty", 1),
                             ("hpeas_duty", "hpeas_duty", 1)):
        lines = (cases_dir() / "data" / f"{name}.csv").read_text().splitlines()
        short = tmp_path / f"{name}.csv"
        short.write_text("\n".join(lines[:SHORT_SEGMENTS + 1 + extra]) + "\n")
        data["mission"][key] = str(short)
    for section, values in sections.items():
        data.setdefault(section, {}).update(values)
    return data


def _solve(data):
    case = load_mission_case(data)
    prob = build_mission_problem(case)
    prob.setup()
    initialize_mission(prob, case)
    prob.run_model()
    return prob, case


@pytest.fixture(scope="module", params=["transient_osf", "original_lumped"])
def short_mission(request, tmp_path_factory):
    data = short_case_data(tmp_path_factory.mktemp(request.param),
                           hx={"model": request.param})
    return _solve(data)


class _NodeValues:
    """``get_val`` of one phase's ODE at its state-discretization nodes, with the names of
    the subsystem tests (``hx4_model.Q`` there is ``hx4.Q`` in the mission)."""

    def __init__(self, prob, phase):
        self.prob, self.path = prob, f"traj.phases.{phase}.rhs_disc"

    def get_val(self, name, units=None):
        name = name.replace("_model.", ".")
        return self.prob.get_val(f"{self.path}.{name}", units=units)


def test_loop_energy_balances_close_at_every_node(short_mission):
    prob, case = short_mission
    for seg in case.segments:
        nodes = _NodeValues(prob, seg.name)
        for name, r in {**aptms_balances(nodes), **ftms_balances(nodes)}.items():
            assert np.all(np.isfinite(r)), (seg.name, name)
            assert np.max(np.abs(r)) < 1e-6, (seg.name, name, np.max(np.abs(r)))


def test_states_finite_physical_and_second_law(short_mission):
    prob, case = short_mission
    thermal = prob.thermal
    thermal.check_temperatures(prob, case)  # exchanger outlets inside the property fits
    for seg in case.segments:
        ts = f"traj.{seg.name}.timeseries"
        for name in thermal.states():
            v = prob.get_val(f"{ts}.{name}")
            assert np.all(np.isfinite(v)), (seg.name, name)
        for name in ("T_lca", "T_aca", "T_cockpit", "T_tank", "T_ftms_pao", "T_eftms_pao"):
            T = prob.get_val(f"{ts}.{name}", units="K")
            assert np.all((T > 250.0) & (T < 360.0)), (seg.name, name, T.min(), T.max())
        for i in HX_IDS:
            assert np.all(prob.get_val(f"{ts}.hx{i}_Sgen", units="W/K") > 0.0), (seg.name, i)
        N = prob.get_val(f"{ts}.N_ipp", units="rpm")
        assert np.all(np.abs(N - thermal.params.aptms.ipp.N_set) < 0.05 * thermal.params.aptms.ipp.N_set)
        assert np.all(prob.get_val(f"{ts}.ipp_TIT", units="K") < thermal.params.aptms.ipp.TIT_max)


def test_ipp_fuel_counts_in_the_mission_fuel(short_mission):
    prob, case = short_mission
    final = f"traj.{case.segments[-1].name}.timeseries"
    used = (prob.get_val(f"{final}.fuel_used_engine", units="kg")[-1, 0]
            + prob.get_val(f"{final}.fuel_used_ipp", units="kg")[-1, 0])
    m0 = case.data["vehicle"]["m_fuel_initial_kg"]
    # the tank loses exactly what the engines and the IPP burn (recirculation returns)
    assert abs(m0 - prob.get_val(f"{final}.m_fuel", units="kg")[-1, 0] - used) < 1e-6 * m0
    assert prob.get_val(f"{final}.fuel_used_ipp", units="kg")[-1, 0] > 0.0


def test_run_writes_thermal_summary_and_plots(tmp_path):
    data = short_case_data(tmp_path, case="baseline.toml")
    out = tmp_path / "run"
    summary = run_case(data, out=out)
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["hx_model"] == "original_lumped"
    for key in ("fuel_tank", "LCA", "ACA", "cockpit_exit", "IPP_TIT"):
        assert np.isfinite(on_disk["max_K"][key])
    assert 250.0 < summary["max_K"]["LCA"] < 360.0
    assert summary["ipp_max_speed_rpm"] < summary["ipp_speed_limit_rpm"]
    assert summary["min_entropy_generation_W_per_K"] > 0.0
    assert abs(summary["fuel_total_kg"] - summary["fuel_engine_kg"] - summary["fuel_ipp_kg"]) < 1e-9
    for png in ("ipp_speed", "ipp_tit", "aptms_temperatures", "fuel_temperature", "hx_duty",
                "hx_outlet_cold", "hx_outlet_hot", "fuel_used", "fuel_flow"):
        assert (out / f"{png}.png").stat().st_size > 1000, png
