"""APTMS components and group: partials, first and second laws, closed-loop steady states."""

import numpy as np
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

from t2t_mdao.components.constants import LHV_JP8
from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.thermal.air_cycle import (
    CompressorMap,
    IPPCombustor,
    ShaftDynamics,
    Turbomachine,
)
from t2t_mdao.components.thermal.aptms import (
    APTMS_ENTROPY_SOURCES,
    AptmsFlows,
    AptmsPressures,
    aptms_initial_guess,
    aptms_path_constraints,
    aptms_state_info,
)
from t2t_mdao.components.thermal.elements import (
    AeroHeating,
    AirCooledMass,
    HeatLoad,
    HxPort,
    LiquidReservoir,
    RamAir,
    StreamMixer,
)
from t2t_mdao.components.thermal.equilibrium import solve_equilibrium
from t2t_mdao.components.thermal.parameters import AptmsParameters

from helpers import component_problem as _problem
from thermal_balances import aptms_balances as _balances
from thermal_balances import assert_entropy_sources
from thermal_standins import closed_loop

NN = 4
# complex step is exact to round-off; 1e-8 allows the Newton inversions inside (converged
# to ~1e-13 relative) and large-magnitude entries (powers ~1e5 W).
TOL = 1e-8


def _partials_ok(prob, tol=TOL, includes=None):
    data = prob.check_partials(method="cs", out_stream=None, includes=includes)
    assert_check_partials(data, atol=tol, rtol=tol)


AIR = get_medium("air")
GAS = get_medium("combustion_gas", cp=1150.0)


@pytest.mark.parametrize("kind,medium", [("compressor", "air"), ("turbine", "air"),
                                         ("turbine", "combustion_gas")])
def test_turbomachine_laws_and_partials(kind, medium):
    T = np.array([300.0, 350.0, 420.0, 1200.0 if medium != "air" else 500.0])
    vals = dict(T_in=T, P_in=np.array([2e5, 3e5, 4e5, 5e5]), mdot=np.array([0.5, 0.9, 1.0, 1.6]))
    if kind == "compressor":
        vals["PR"] = np.array([1.5, 2.2, 3.0, 4.0])
    else:
        vals["P_out"] = np.array([8e4, 9e4, 1.2e5, 1.0e5])
    m = AIR if medium == "air" else GAS
    eta = 0.8
    prob = _problem(Turbomachine(num_nodes=NN, kind=kind, medium=medium, efficiency=eta), **vals)
    T2, W = prob["T_out"], vals["mdot"]
    dh = m.h(T2)[0] - m.h(T)[0]
    sign = 1.0 if kind == "compressor" else -1.0
    assert_near_equal(prob["power"], sign * W * dh, 1e-12)  # first law
    PR = vals["PR"] if kind == "compressor" else vals["P_in"] / vals["P_out"]
    # second law: Sgen = mdot (s2 - s1) > 0; the ideal machine would generate none
    s1 = m.s(T, vals["P_in"])[0]
    s2 = m.s(T2, vals["P_in"] * PR ** sign)[0]
    assert_near_equal(prob["Sgen"], W * (s2 - s1), 1e-9)
    assert np.all(prob["Sgen"] > 0.0)
    ideal = _problem(Turbomachine(num_nodes=NN, kind=kind, medium=medium, efficiency=1.0), **vals)
    assert np.max(np.abs(ideal["Sgen"] / (W * 1005.0))) < 1e-12
    if medium == "combustion_gas":  # constant c_p: closed form
        T2s = T * PR ** (sign * m.R / m.cp)
        assert_near_equal(ideal["T_out"], T2s, 1e-13)
    _partials_ok(prob)


def test_turbine_pressure_ratio_floor_is_smooth():
    prob = _problem(Turbomachine(num_nodes=3, kind="turbine", medium="air", efficiency=0.8),
                    T_in=300.0, P_in=np.array([0.9e5, 1.0e5, 1.2e5]), P_out=1.0e5, mdot=1.0)
    assert np.all(prob["power"] >= 0.0) and np.all(np.isfinite(prob["T_out"]))
    _partials_ok(prob)


def test_ipp_combustor_first_and_second_law():
    vals = dict(
        mdot_air=np.array([1.6, 1.6, 1.0, 2.0]),
        T_in=np.array([357.0, 434.0, 400.0, 300.0]),
        P_in=np.array([1.1e5, 3.6e5, 2e5, 1.5e5]),
        mdot_fuel=np.array([0.0, 0.02, 0.035, 0.06]),
        T0=np.array([218.8, 288.15, 250.0, 288.0]),
    )
    prob = _problem(IPPCombustor(num_nodes=NN, eta_burner=0.99, dP_frac=0.05), **vals)
    Wg = vals["mdot_air"] + vals["mdot_fuel"]
    lhs = vals["mdot_air"] * AIR.h(vals["T_in"])[0] + vals["mdot_fuel"] * 0.99 * LHV_JP8
    assert_near_equal(Wg * GAS.h(prob["TIT"])[0], lhs, 1e-12)
    assert_near_equal(prob["P_out"], 0.95 * vals["P_in"], 1e-15)
    assert np.all(prob["Sgen"] > 0.0)
    _partials_ok(prob)


def test_shaft_and_map_partials():
    prob = _problem(ShaftDynamics(num_nodes=NN, J=0.5, P_loss_design=5e3, N_design=5e4,
                                  drivers=("a", "b"), loads=("c",)),
                    N=np.array([3e4, 5e4, 6e4, 5.5e4]), a=1e5, b=np.array([1e5, 2e5, 3e5, 0.0]),
                    c=2e5)
    w = prob["N"] * np.pi / 30.0
    # J w dw/dt = P_net, with dw/dt = (pi/30) dN/dt
    assert_near_equal(0.5 * w * prob["N_rate"] * np.pi / 30.0, prob["P_net"], 1e-12)
    assert_near_equal(prob["P_loss"], 5e3 * (prob["N"] / 5e4) ** 2, 1e-14)
    _partials_ok(prob)
    prob = _problem(CompressorMap(num_nodes=NN, PR_design=3.0, N_design=5e4),
                    N=np.array([0.0, 2.5e4, 5e4, 6e4]))
    assert_near_equal(prob["PR"], [1.0, 1.5, 3.0, 1 + 2 * 1.44], 1e-14)
    _partials_ok(prob)


def test_generic_thermal_components_partials_and_laws():
    T = np.array([290.0, 300.0, 320.0, 340.0])
    # liquid reservoir: stored = mdot (h_in - h)
    prob = _problem(LiquidReservoir(num_nodes=NN, fluid="pao", mass=45.0, metal_heat_capacity=2e4),
                    T=T, mdot=1.8, T_in=T[::-1])
    pao = get_medium("pao")
    C = 45.0 * pao.h(T)[1] + 2e4
    assert_near_equal(C * prob["T_rate"], 1.8 * (pao.h(T[::-1])[0] - pao.h(T)[0]), 1e-12)
    assert np.all(prob["Sgen"] >= 0.0)
    _partials_ok(prob)
    # heat load: exact enthalpy rise, entropy generated
    for med in ("pao", "jp8", "air"):
        prob = _problem(HeatLoad(num_nodes=NN, medium=med, loads=("Q1", "Q2")), mdot=2.0, T_in=T,
                        Q1=np.array([0.0, 1e4, 5e4, 1.2e5]), Q2=3e3)
        m = get_medium(med)
        assert_near_equal(2.0 * (m.h(prob["T_out"])[0] - m.h(T)[0]), prob["Q_total"], 1e-10)
        assert np.all(prob["Sgen"] > 0.0)
        _partials_ok(prob)
    # mixers: air with throttling, and a liquid
    prob = _problem(StreamMixer(num_nodes=NN, medium="air"), mdot_1=np.array([0.2, 0.2, 0.5, 1.0]),
                    T_1=230.0, P_1=9e4, mdot_2=np.array([0.0, 0.1, 0.25, 1e-3]), T_2=434.0,
                    P_2=3.6e5, P_out=8.5e4)
    h = (prob["mdot_out"] * AIR.h(prob["T_out"])[0] - prob["mdot_1"] * AIR.h(230.0)[0]
         - prob["mdot_2"] * AIR.h(434.0)[0])
    assert np.max(np.abs(h)) < 1e-9 * 1e5
    assert np.all(prob["Sgen"] > 0.0)
    _partials_ok(prob)
    prob = _problem(StreamMixer(num_nodes=NN, medium="pao"), mdot_1=0.7, T_1=T, mdot_2=2.9,
                    T_2=T[::-1])
    assert np.all(prob["Sgen"] >= 0.0)
    _partials_ok(prob)
    # air-cooled mass with an external heat source
    prob = _problem(
        AirCooledMass(num_nodes=NN, heat_capacity=3e5, effectiveness=0.9, has_external=True),
        T=np.array([298.0, 300.0, 290.0, 305.0]),
        mdot=0.3,
        T_sup=np.array([240.0, 280.0, 300.0, 250.0]),
        Q_load=1.2e4,
        Q_ext=np.array([-7e3, 0.0, 3e3, 1e4]),
        T_ext=np.array([244.0, 300.0, 320.0, 330.0]),
    )
    net = 1.2e4 + prob["Q_ext"] - 0.3 * (AIR.h(prob["T_exit"])[0] - AIR.h(prob["T_sup"])[0])
    assert_near_equal(3e5 * prob["T_rate"], net, 1e-12)
    assert np.all(prob["Sgen"] > 0.0)
    _partials_ok(prob)
    prob = _problem(AeroHeating(num_nodes=NN, area=8.0, wall_resistance=0.05, length=5.0),
                    V=np.array([0.0, 150.0, 236.0, 272.0]), rho=np.array([1.2, 1.2, 0.38, 1.2]),
                    T_amb=np.array([288.0, 288.0, 218.8, 288.0]), T=298.0)
    assert prob["Q_aero"][0] < 0.0 and prob["Q_aero"][2] < 0.0 < prob["Q_aero"][3]
    _partials_ok(prob)
    prob = _problem(RamAir(num_nodes=NN), T_amb=T, P_amb=5e4, mach=np.array([0.0, 0.45, 0.8, 0.7]))
    _partials_ok(prob)
    prob = _problem(HxPort(num_nodes=NN, with_dP=True), T_cold_in=280.0, T_hot_in=T,
                    T_out=np.tile([290.0, 300.0], (NN, 1)), dP=np.tile([1e3, 2e3], (NN, 1)),
                    P_hot_in=3e5)
    assert_near_equal(prob["T_in"][:, 1], T, 0.0)
    assert_near_equal(prob["P_hot_out"], (3e5 - 2e3) * np.ones(NN), 1e-15)
    _partials_ok(prob)


def test_flows_and_pressures():
    p = AptmsParameters()
    prob = _problem(AptmsFlows(num_nodes=NN, params=p), u_hx1=np.array([0.05, 0.5, 1.0, 0.7]),
                    u_aca=0.5, u_trim=np.array([0.0, 0.2, 1.0, 0.4]), W_cooling_air_other=1.0)
    W_ipp = p.ipp.W_air_min + prob["W_fuel_ipp"] / p.ipp.FAR_design
    assert_near_equal(prob["W_bleed_hpc_total"], p.air_cycle.W_acm + W_ipp + prob["W_trim"], 1e-14)
    assert_near_equal(prob["W_cooling_air_per_engine"] * p.n_engines, prob["W_cooling_air"], 1e-14)
    assert_near_equal(prob["W_cockpit_cold"] + prob["W_aca"] + prob["W_dump"],
                      p.air_cycle.W_acm * np.ones(NN), 1e-14)
    _partials_ok(prob)
    prob = _problem(AptmsPressures(num_nodes=NN, params=p),
                    P_amb=np.array([101325.0, 75260.0, 46500.0, 23842.0]))
    assert np.all(prob["P_supply"] >= 75260.0 + 5e3)
    _partials_ok(prob)


@pytest.fixture(scope="module")
def equilibria():
    """APTMS steady states at the two test flight conditions (with design-UA stand-ins)."""
    out = {}
    p = AptmsParameters()
    for cond in ("35kft_M0.8", "SL_M0.45"):
        prob = closed_loop("aptms", 1, cond)
        solve_equilibrium(prob, aptms_state_info(p), guess=aptms_initial_guess(p), tol=1e-10)
        out[cond] = prob
    return out


def _v(prob, name):
    return prob.get_val(name).ravel()


def test_steady_state_at_altitude_meets_every_set_point(equilibria):
    prob = equilibria["35kft_M0.8"]
    lim = aptms_path_constraints()
    for state, info in aptms_state_info().items():
        assert abs(_v(prob, info["rate_source"])[0]) * info["tau_s"] < 1e-8 * info["defect_ref"]
    assert_near_equal(_v(prob, "T_lca_supply"), _v(prob, "T_lca_set"), 1e-6)
    assert_near_equal(_v(prob, "T_cockpit"), _v(prob, "T_cockpit_set"), 1e-6)
    assert_near_equal(_v(prob, "T_aca"), _v(prob, "T_aca_set"), 1e-6)
    assert_near_equal(_v(prob, "N_ipp"), _v(prob, "N_ipp_set"), 1e-8)
    assert _v(prob, "N_ipp")[0] < lim["N_ipp"][1] and _v(prob, "ipp_TIT")[0] < lim["ipp_TIT"][1]
    # the valves have authority left (not saturated)
    for u in ("u_hx1", "u_trim", "u_aca"):
        assert 0.1 < _v(prob, u)[0] < 0.98
    # IPP fuel of the calibration order (~0.037 kg/s average over the mission)
    assert 0.025 < _v(prob, "W_fuel_ipp")[0] < 0.05
    assert _v(prob, "T_turbine_exit")[0] < 250.0  # well below ambient: an air cycle


def test_steady_state_at_sea_level(equilibria):
    prob = equilibria["SL_M0.45"]
    assert_near_equal(_v(prob, "T_cockpit"), _v(prob, "T_cockpit_set"), 1e-4)
    assert_near_equal(_v(prob, "T_aca"), _v(prob, "T_aca_set"), 1e-6)
    assert_near_equal(_v(prob, "N_ipp"), _v(prob, "N_ipp_set"), 1e-8)
    assert _v(prob, "ipp_TIT")[0] < 1500.0
    # fan air (~348 K here) is hotter than the LCA set point: the HX1 valve saturates open
    # and the PAO floats above the fan-air temperature (documented limitation of fan-air
    # cooling at low altitude); the controller's integral stays bounded (anti-windup).
    assert _v(prob, "u_hx1")[0] > 0.999
    assert _v(prob, "T_lca_supply")[0] > _v(prob, "T_cooling_air")[0] > _v(prob, "T_lca_set")[0]
    assert abs(_v(prob, "xi_hx1")[0]) < 5.0


def test_time_constants_at_equilibrium(equilibria):
    """Every closed-loop mode is slower than 10 s (docs/numerics.md 2) and stable."""
    for prob in equilibria.values():
        st = aptms_state_info()
        J = prob.compute_totals(of=[st[n]["rate_source"] for n in st], wrt=list(st),
                                return_format="array")
        ev = np.linalg.eigvals(J)
        assert np.all(ev.real < 0.0)
        assert np.min(-1.0 / ev.real) > 10.0


def test_energy_balances_close_at_every_node_off_equilibrium():
    """Off equilibrium (states away from steady values, loads varying per node), every
    balance holds at every node to round-off (1e-6 relative asked; ~1e-12 achieved)."""
    prob = closed_loop("aptms", NN, "35kft_M0.8")
    prob.set_val("T_lca", [300.0, 320.0, 330.0, 340.0])
    prob.set_val("T_cockpit", [290.0, 298.0, 305.0, 300.0])
    prob.set_val("T_aca", [295.0, 300.0, 310.0, 302.0])
    prob.set_val("N_ipp", [45000.0, 50000.0, 55000.0, 52000.0])
    prob.set_val("xi_ipp", [-0.01, 0.0, 0.005, 0.0])
    prob.set_val("xi_aca", [0.3, 0.0, -0.2, 0.1])
    prob.set_val("Q_LCA", [7e4, 9e4, 1.1e5, 1.22e5])
    prob.set_val("time", [0.0, 990.0, 1010.0, 5000.0])
    prob.run_model()
    for name, r in _balances(prob).items():
        assert np.max(np.abs(r)) < 1e-9, name
    # entropy generation of every component is positive (or zero for a reservoir in balance)
    # the exergy bookkeeping lists every entropy source of the subsystem
    assert_entropy_sources(prob, APTMS_ENTROPY_SOURCES)
    # the ACA set point follows its smooth step
    sp = prob.get_val("T_aca_set")
    assert sp[0] > 304.99 and sp[3] < 300.01 and 300.0 < sp[2] < sp[1] < 305.0
    _partials_ok(prob, includes=["aptms.*"])


def test_equilibrium_balances(equilibria):
    for prob in equilibria.values():
        for name, r in _balances(prob).items():
            assert np.max(np.abs(r)) < 1e-9, name
        # at equilibrium the shaft powers balance: turbines = compressor + load + loss
        P = {n: _v(prob, n)[0] for n in ("P_cooling_turbine", "P_power_turbine",
                                          "P_compressor", "P_ipp_load", "P_shaft_loss")}
        assert abs(P["P_cooling_turbine"] + P["P_power_turbine"] - P["P_compressor"]
                   - P["P_ipp_load"] - P["P_shaft_loss"]) < 1e-6 * P["P_power_turbine"]
