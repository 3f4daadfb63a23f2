"""FTMS components and group: partials, VCS second law, loop energy balances, steady states."""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.thermal.equilibrium import solve_equilibrium
from t2t_mdao.components.thermal.ftms import (
    FTMS_ENTROPY_SOURCES,
    BoostPump,
    FtmsFlows,
    FuelTank,
    VaporCycle,
    ftms_initial_guess,
    ftms_path_constraints,
    ftms_state_info,
)
from t2t_mdao.components.thermal.parameters import FtmsParameters, VcsParams

from helpers import component_problem as _problem
from thermal_balances import assert_entropy_sources
from thermal_balances import ftms_balances as _balances
from thermal_standins import closed_loop

NN = 4
# complex step is exact to round-off; 1e-8 covers the Newton inversions (~1e-13 relative)
TOL = 1e-8
JP8, PAO, AIR = get_medium("jp8"), get_medium("pao"), get_medium("air")


def _partials_ok(prob, includes=None):
    assert_check_partials(prob.check_partials(method="cs", out_stream=None, includes=includes),
                          atol=TOL, rtol=TOL)


def test_tank_pump_flows_partials_and_laws():
    T = np.array([288.0, 300.0, 320.0, 335.0])
    prob = _problem(FuelTank(num_nodes=NN, UA=2000.0), m_fuel=np.array([2e4, 1e4, 50.0, 5e3]),
                    T_tank=T, mdot_out=14.0, mdot_return=np.array([12.0, 12.5, 13.0, 10.0]),
                    T_return=T[::-1] + 2.0, T_wall=np.array([247.0, 300.0, 320.0, 260.0]))
    me = np.array([2e4, 1e4, 0.0, 5e3])
    ok = me > 0  # the smooth 100 kg floor only matters for the nearly empty tank
    lhs = me * JP8.h(T)[1] * prob["T_tank_rate"]
    rhs = prob["mdot_return"] * (JP8.h(T[::-1] + 2.0)[0] - JP8.h(T)[0]) + prob["Q_wall"]
    assert_near_equal(lhs[ok], rhs[ok], 1e-9)
    assert np.all(prob["Sgen"] >= 0.0)
    assert_near_equal(prob["m_fuel_rate"], prob["mdot_return"] - 14.0, 1e-15)
    _partials_ok(prob)
    prob = _problem(BoostPump(num_nodes=NN, dP=3.5e5, efficiency=0.6), mdot=14.0, T_in=T)
    rho = JP8.fluid.rho(T)[0]
    assert_near_equal(prob["P_elec"], 14.0 * 3.5e5 / (rho * 0.6), 1e-14)
    assert_near_equal(14.0 * (JP8.h(prob["T_out"])[0] - JP8.h(T)[0]), prob["P_elec"], 1e-10)
    assert np.all(prob["Sgen"] > 0.0)
    _partials_ok(prob)
    p = FtmsParameters()
    prob = _problem(
        FtmsFlows(num_nodes=NN, params=p),
        W_fuel_engines=np.array([1.0, 2.0, 3.0, 4.0]),
        W_fuel_ipp=0.035,
        u_hx5=np.array([0.05, 0.5, 1.0, 0.3]),
        V=236.0,
    )
    assert_near_equal(prob["W_burn"] + prob["W_recirc"], prob["W_pump"], 1e-14)
    assert_near_equal(prob["W_hx6_fuel"] + prob["W_hx6_bypass"], prob["W_pump"], 1e-14)
    assert_near_equal(prob["F_ram_drag"], prob["W_ram_air"] * 236.0, 1e-14)
    _partials_ok(prob)


def test_vapor_cycle_first_and_second_law():
    vp = VcsParams()
    vals = dict(
        mdot_fuel=np.array([12.0, 12.0, 2.0, 10.0]),
        T_fuel_in=np.array([330.0, 320.0, 325.0, 300.0]),
        u=np.array([0.0, 0.3, 1.0, 0.7]),
        T_air_in=np.array([348.0, 286.0, 300.0, 250.0]),
    )
    prob = _problem(VaporCycle(num_nodes=NN, params=vp), **vals)
    Q, P = prob["Q_evap"], prob["P_elec"]
    assert_near_equal(Q, vals["u"] * vp.Q_max, 1e-15)
    # first law of both streams
    assert_near_equal(
        vals["mdot_fuel"] * (JP8.h(vals["T_fuel_in"])[0] - JP8.h(prob["T_fuel_out"])[0]), Q, 1e-9
    )
    qa = prob["mdot_air"] * (AIR.h(prob["T_air_out"])[0] - AIR.h(vals["T_air_in"])[0])
    assert np.max(np.abs(qa - (Q + P))) < 1e-9 * vp.Q_max
    # COP below Carnot between the streams; Sgen >= 0 (zero when idle)
    Te = prob["T_fuel_out"] - vp.dT_evaporator
    Tc = prob["T_air_out"] + vp.dT_condenser
    assert np.all(prob["COP"] <= Te / np.maximum(Tc - Te, vp.dT_lift_min) + 1e-12)
    assert np.all(prob["Sgen"] >= 0.0) and abs(prob["Sgen"][0]) < 1e-12
    _partials_ok(prob)


@pytest.fixture(scope="module")
def equilibria():
    out = {}
    p = FtmsParameters()
    for cond, Tt in (("35kft_M0.8", 300.0), ("SL_M0.45", 288.15), ("hot_fuel", 334.0)):
        prob = closed_loop("ftms", 1, "SL_M0.45" if cond == "hot_fuel" else cond, T_tank=Tt)
        solve_equilibrium(prob, ftms_state_info(p), guess=ftms_initial_guess(p, Tt), tol=1e-10)
        out[cond] = prob
    return out


def _v(prob, n):
    return prob.get_val(n).ravel()


def test_energy_balances_close_at_every_node_off_equilibrium():
    prob = closed_loop("ftms", NN, "35kft_M0.8", params=FtmsParameters.from_dict(
        {"fuel": {"UA_tank": 2000.0}}))
    prob.set_val("T_tank", [290.0, 300.0, 320.0, 334.0])
    prob.set_val("T_ftms_pao", [290.0, 300.0, 310.0, 320.0])
    prob.set_val("T_eftms_pao", [300.0, 310.0, 320.0, 340.0])
    prob.set_val("xi_vcs", [0.0, 0.2, 0.5, 2.0])
    prob.set_val("Q_PTMSC", [5e4, 5.5e4, 6e4, 5.2e4])
    prob.run_model()
    for name, r in _balances(prob).items():
        assert np.max(np.abs(r)) < 1e-9, name
    # the exergy bookkeeping lists every entropy source of the subsystem
    assert_entropy_sources(prob, FTMS_ENTROPY_SOURCES)
    _partials_ok(prob, includes=["ftms.*"])


def test_steady_states(equilibria):
    lim = ftms_path_constraints()
    for cond, prob in equilibria.items():
        for name, r in _balances(prob).items():
            assert np.max(np.abs(r)) < 1e-9, (cond, name)
        st = ftms_state_info()
        names = [n for n in st if st[n]["equilibrium"]]
        for n in names:
            assert (
                abs(_v(prob, st[n]["rate_source"])[0]) * st[n]["tau_s"] < 1e-8 * st[n]["defect_ref"]
            )
        J = prob.compute_totals(of=[st[n]["rate_source"] for n in names], wrt=names,
                                return_format="array")
        ev = np.linalg.eigvals(J)
        assert np.all(ev.real < 0.0) and np.min(-1.0 / ev.real) > 10.0
    cold = equilibria["35kft_M0.8"]
    # cool fuel: below the limit, VCS idle (its leak through the smooth limit is negligible)
    assert _v(cold, "T_fuel_feed")[0] < lim["T_fuel_feed"][1] - 20.0
    assert _v(cold, "Q_vcs")[0] < 1.0
    # at altitude the ram air cools the PAO loop, which in turn cools the fuel in HX4
    assert _v(cold, "T_fuel_hx4_out")[0] < _v(cold, "T_fuel_loads_out")[0]
    assert _v(cold, "hx5_T_out")[0, ] < _v(cold, "T_ftms_pao")[0]
    hot = equilibria["hot_fuel"]
    # hot fuel in the tank: the VCS runs (saturated on) and returns colder fuel to the tank
    assert _v(hot, "u_vcs")[0] > 0.98 and _v(hot, "Q_vcs")[0] > 0.98 * 6e4
    assert _v(hot, "T_fuel_return")[0] < _v(hot, "T_fuel_feed")[0] - 0.3
    assert _v(hot, "P_vcs_elec")[0] > 0.0 and _v(hot, "W_vcs_air")[0] > 0.0
    sl = equilibria["SL_M0.45"]
    assert _v(sl, "T_fuel_feed")[0] < lim["T_fuel_feed"][1]
