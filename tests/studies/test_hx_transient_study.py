"""Single-HX transient study (docs/model.md §7.6): dymos GaussLobatto phase vs SciPy BDF
re-integration."""

import json

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.hx.transient import transient_hx_steady_state
from t2t_mdao.config.data import read_design_points
from t2t_mdao.errors import UserInputError
from t2t_mdao.studies.hx_transient import SmoothRampInputs, run_single_hx_study

from helpers import shipped_global_geometry

POINTS = read_design_points()


@pytest.fixture(scope="module")
def geometry_1():
    return shipped_global_geometry("1")


@pytest.fixture(scope="module")
def study_1(geometry_1, tmp_path_factory):
    out = tmp_path_factory.mktemp("hx1")
    return run_single_hx_study("1", n_axial=10, num_segments=30, out=out, geometry=geometry_1)


def test_collocation_agrees_with_bdf_simulation(study_1):
    # GaussLobatto (order 3, 30 segments of 20 s, solve_segments='forward') re-integrated
    # by traj.simulate(method='BDF', rtol 1e-9) from the same initial state: outlet
    # temperatures agree within 0.2 K at every node (the figure; measured ~5e-3 K).
    r = study_1
    assert r["max_abs_diff_K"] < 0.2
    assert r["T_out"].shape == r["T_out_sim"].shape == (r["time"].size, 2)
    # the ramps really moved the exchanger: hot inlet +10 K and hot flow x0.6
    assert np.ptp(r["T_out"][:, 0]) > 5.0 and np.ptp(r["Q"]) > 0.1 * r["design_Q_W"]


def test_study_starts_at_the_design_steady_state_and_stays_physical(study_1, geometry_1):
    # the fixed initial state is the model's own equilibrium (outlets equal to the steady
    # state's to 1e-9 K), the initial duty is the design duty within 3 % (HX 1: -1.7 % at 10
    # nodes, property variation), and Sgen >= 0 at every node of the whole transient
    r = study_1
    dp = POINTS["1"]
    ss = transient_hx_steady_state(geometry_1, dp.T_in, dp.mdot, dp.P, n_axial=10,
                                   fluids=dp.fluids, return_outputs=True)["outputs"]
    assert_near_equal(r["T_out"][0], ss["T_out"], 1e-11)
    assert abs(r["initial_Q_W"] / dp.Q - 1.0) < 0.03
    assert r["min_Sgen_W_per_K"] >= 0.0
    assert r["solve_s"] > 0.0 and r["simulate_s"] > 0.0


def test_study_writes_its_plots_and_summary(study_1):
    names = {p.name for p in study_1["plots"]}
    assert names == {"hx_outlet_temperatures.png", "hx_duty.png", "hx_temperature_profiles.png"}
    for p in study_1["plots"]:
        assert p.stat().st_size > 20_000  # a rendered figure, not an empty canvas
    data = json.loads((study_1["out_dir"] / "hx_transient_study.json").read_text())
    assert data["hx_id"] == "1" and data["max_abs_diff_K"] == pytest.approx(
        study_1["max_abs_diff_K"])


def test_lumped_model_through_the_same_study(geometry_1, tmp_path):
    # the original lumped model runs through the same phase; its outlet states are slow
    # (c_p m_hx), so collocation and BDF agree even better than 0.2 K
    geom = dict(geometry_1, m_hx=geometry_1["m_hx"])
    r = run_single_hx_study("1", model="original_lumped", num_segments=30, out=tmp_path,
                            geometry=geom)
    assert r["max_abs_diff_K"] < 0.2
    assert r["min_Sgen_W_per_K"] >= 0.0
    assert len(r["plots"]) == 2  # no axial profiles for a lumped model


def test_ramp_inputs_partials():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("bc", SmoothRampInputs(
        num_nodes=7, T_in0=[280.0, 320.0], mdot0=[2.0, 1.0],
        T_ramps=[(1, 10.0, 50.0, 10.0), (0, 20.0, 30.0, -3.0)],
        mdot_ramps=[(1, 30.0, 60.0, 0.6)]), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("time", np.linspace(0.0, 70.0, 7) + 1.3)
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10,
                          rtol=1e-10)


def test_unknown_exchanger_is_a_user_error(tmp_path):
    with pytest.raises(UserInputError, match="allowed: 1, 2, 3, 4, 5, 6"):
        run_single_hx_study("7", out=tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("hx_id", list(POINTS))
@pytest.mark.parametrize("model", ["transient_osf", "original_lumped"])
def test_every_exchanger_through_the_study(hx_id, model, tmp_path):
    # all six sized exchangers, both models: collocation within 0.2 K of BDF, Sgen >= 0
    r = run_single_hx_study(hx_id, model=model, n_axial=10, num_segments=30, out=tmp_path)
    assert r["max_abs_diff_K"] < 0.2
    assert r["min_Sgen_W_per_K"] >= 0.0
