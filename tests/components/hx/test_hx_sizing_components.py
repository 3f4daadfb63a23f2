"""The sizing algorithm (docs/model.md §7.4) against the physics it must satisfy."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.hx.osf_correlations import manglik_bergles
from t2t_mdao.components.hx.sizing import (
    CoreMassAndArea,
    DesignPointNtu,
    FlowAreaSizing,
    HXSizing,
    InfeasibleDutyError,
    counterflow_ntu,
)
from t2t_mdao.config.data import read_design_points


def counterflow_eps(ntu, cr):
    """Textbook counter-flow effectiveness (Shah & Sekulic 2003, table 3.3)."""
    if abs(cr - 1.0) < 1e-12:
        return ntu / (1.0 + ntu)
    e = np.exp(-ntu * (1.0 - cr))
    return (1.0 - e) / (1.0 - cr * e)


@pytest.mark.parametrize("cr", [0.0, 0.25, 0.8, 0.99, 0.999999, 1.0])
@pytest.mark.parametrize("eps", [0.1, 0.6, 0.95])
def test_counterflow_ntu_inverts_effectiveness(eps, cr):
    ntu, dntu_deps, dntu_dcr = counterflow_ntu(eps, cr)
    # exact inverse (round trip to 1e-10), smooth and exact through C* = 1
    assert_near_equal(counterflow_eps(float(ntu), cr), eps, 1e-10)
    h = 1e-30
    assert_near_equal(dntu_deps, counterflow_ntu(eps + 1j * h, cr)[0].imag / h, 1e-9)
    assert_near_equal(dntu_dcr, counterflow_ntu(eps, cr + 1j * h)[0].imag / h, 1e-8)


def test_counterflow_ntu_is_continuous_across_series_switch():
    # the series branch (|a z| < 1e-2) and the closed form agree where they meet
    z = 0.9 / 0.1
    a = np.array([1e-2 / z * (1 - 1e-9), 1e-2 / z * (1 + 1e-9)])
    ntu = np.array([counterflow_ntu(0.9, 1.0 - ai)[0] for ai in a])
    assert_near_equal(ntu[0], ntu[1], 1e-9)


def _sizing_problem(hx_id="5", mode="fixed", ntu_split="equal_resistance"):
    dp = read_design_points()[hx_id]
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("hx", HXSizing(fluids=dp.fluids, fin_efficiency=mode,
                                            ntu_split=ntu_split), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("T_in", dp.T_in)
    prob.set_val("mdot", dp.mdot)
    prob.set_val("Q", dp.Q)
    prob.set_val("P", dp.P)
    geom = dict(s=[1.1, 1.6], h=[7.0, 4.0], l=[4.0, 3.0], t_f=[0.2, 0.15], t=[1.0, 2.0])
    for name, val in geom.items():
        prob.set_val(name, val, units="mm")
    prob.set_val("L", 0.35)
    prob.run_model()
    return prob, dp


@pytest.mark.parametrize("mode", ["fixed", "variable"])
@pytest.mark.parametrize("hx_id", ["1", "2", "4", "5", "6"])
def test_both_sides_solved_to_tight_tolerance(hx_id, mode):
    prob, _ = _sizing_problem(hx_id, mode)
    Re, A_c = prob["Re"], prob["A_c"]
    _, j, _, _ = manglik_bergles(Re, prob["alpha"], prob["delta"], prob["gamma"])
    Pr = prob["cp"] * prob["mu"] / prob["k"]
    lhs = prob["eta_0"] * j * 4.0 * prob["L"] / prob["D_h"] * Pr ** (-2.0 / 3.0)
    assert_near_equal(lhs, prob["ntu_side"], 1e-10)  # both sides, not either
    assert_near_equal(A_c, prob["mdot"] * prob["D_h"] / (prob["mu"] * Re), 1e-12)


@pytest.mark.parametrize("mode", ["fixed", "variable"])
def test_sized_core_delivers_the_design_duty(mode):
    # the overall UA of the sized sides gives back the design effectiveness exactly
    prob, dp = _sizing_problem("4", mode)
    hA = prob["eta_0"] * prob["h_film"] * prob["A_s"]
    UA = 1.0 / np.sum(1.0 / hA)
    C = prob["C"]
    eps = counterflow_eps(UA / C.min(), C.min() / C.max())
    assert_near_equal(eps, dp.Q / (C.min() * (dp.T_in[1] - dp.T_in[0])), 1e-9)


def test_equal_ntu_split_is_the_originals_rule_and_oversizes():
    prob, _ = _sizing_problem("4", ntu_split="equal_ntu")
    assert_near_equal(prob["ntu_side"], 2.0 * prob["NTU"] * np.ones(2), 1e-14)
    hA = prob["eta_0"] * prob["h_film"] * prob["A_s"]
    assert 1.0 / np.sum(1.0 / hA) > 1.05 * prob["NTU"][0] * prob["C"].min()


def test_pressure_drop_matches_the_originals_fixed_point_relations():
    # G = sqrt(2 rho dP j / (f Pr^(2/3) N)) holds at the solution (docs/model.md §7.4 step 5)
    prob, _ = _sizing_problem("1")
    G = prob["mdot"] / prob["A_c"]
    Pr = prob["cp"] * prob["mu"] / prob["k"]
    N = prob["ntu_side"] / prob["eta_0"]
    G_fp = np.sqrt(2 * prob["rho"] * prob["dP"] * prob["j"] / (prob["f"] * Pr ** (2 / 3) * N))
    assert_near_equal(G, G_fp, 1e-10)


def test_mass_volume_area_relations():
    prob, _ = _sizing_problem("6")
    A_c, sigma, L, D_h = prob["A_c"], prob["sigma"], prob["L"], prob["D_h"]
    assert_near_equal(prob["V_metal"], L * np.sum(A_c * (1 - sigma) / sigma), 1e-14)
    assert_near_equal(prob["m_hx"], 2707.0 * prob["V_metal"], 1e-14)
    assert_near_equal(prob["A_s"], prob["beta"] * L * A_c / sigma, 1e-12)
    assert_near_equal(prob["A_s"], 4 * L * A_c / D_h, 1e-14)
    assert np.all(prob["V_core"] > prob["V_metal"])


def test_impossible_duty_raises():
    prob, dp = _sizing_problem("5")
    prob.set_val("Q", 2.0 * dp.Q)
    with pytest.raises(InfeasibleDutyError, match=r"effectiveness .* must lie in \(0, 1\)"):
        prob.run_model()


@pytest.mark.parametrize("mode", ["fixed", "variable"])
@pytest.mark.parametrize("hx_id", ["1", "5"])
def test_sizing_group_partials(hx_id, mode):
    prob, _ = _sizing_problem(hx_id, mode)
    data = prob.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-9, rtol=1e-8)


@pytest.mark.parametrize("split", ["equal_resistance", "equal_ntu"])
def test_ntu_partials_with_hot_side_min(split):
    # C_hot < C_cold branch and both split rules
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ntu", DesignPointNtu(ntu_split=split), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("T_in", [280.0, 330.0])
    prob.set_val("mdot", [3.0, 0.7])
    prob.set_val("cp", [1005.0, 2100.0])
    prob.set_val("Q", 50e3)
    prob.run_model()
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-9)


def test_core_mass_with_holdup_partials():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("core", CoreMassAndArea(include_fluid_holdup=True,
                                                     material="copper"), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.set_val("A_c", [0.02, 0.05])
    prob.set_val("sigma", [0.6, 0.4])
    prob.set_val("rho", [1.2, 800.0])
    prob.run_model()
    assert_near_equal(prob["m_hx"], prob["m_metal"] + np.sum(prob["m_fluid"]), 1e-14)
    assert_check_partials(prob.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-9)


def test_flow_area_unconverged_raises_analysis_error():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("fa", FlowAreaSizing(), promotes=["*"])
    prob.setup()
    prob.set_val("ntu_side", [np.nan, 2.0])
    with pytest.raises(om.AnalysisError, match="did not converge"):
        prob.run_model()
