"""The APTMS and FTMS energy balances, recomputed from a solved problem's values.

Each function returns the relative residual of every loop's first law, per node: the
subsystem tests check them on single-node problems, the mission tests at every node of a
solved mission.
"""

import numpy as np

from t2t_mdao.components.constants import LHV_JP8
from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.thermal.parameters import AptmsParameters, FtmsParameters

AIR = get_medium("air")
GAS = get_medium("combustion_gas", cp=1150.0)
JP8, PAO = get_medium("jp8"), get_medium("pao")


def aptms_balances(prob):
    """Residuals (relative) of every APTMS energy balance, per node."""
    p = AptmsParameters()
    pao = get_medium("pao")
    v = lambda n: prob.get_val(n)
    res = {}
    # LCA loop: stored + Q_hx1 (PAO side) = Q_LCA
    T = v("T_lca")
    Wp = v("hx1_mdot")[:, 1]
    Q1 = Wp * (pao.h(v("hx1_T_in")[:, 1])[0] - pao.h(v("hx1_T_out")[:, 1])[0])
    stored = (p.lca.pao_mass * pao.h(T)[1] + p.lca.metal_heat_capacity) * v("T_lca_rate")
    res["lca"] = (stored + Q1 - v("Q_LCA")) / v("Q_LCA")
    # air cycle (HPC bleed in -> conditioned air out): h drop = HX2 + HX3 hot-side duty + net
    # shaft work of the two wheels
    Wa = v("W_acm")
    q2 = Wa * (AIR.h(v("hx2_T_in")[:, 1])[0] - AIR.h(v("hx2_T_out")[:, 1])[0])
    q3 = Wa * (AIR.h(v("hx3_T_in")[:, 1])[0] - AIR.h(v("hx3_T_out")[:, 1])[0])
    drop = Wa * (AIR.h(v("T_hpc"))[0] - AIR.h(v("T_turbine_exit"))[0])
    res["air_cycle"] = (drop - q2 - q3 - v("P_cooling_turbine") + v("P_compressor")) / drop
    # IPP: fuel + bleed enthalpy in = exhaust enthalpy + power-turbine work
    Wf, Wi = v("W_fuel_ipp"), v("W_ipp_air")
    ein = Wi * AIR.h(v("T_hpc"))[0] + Wf * p.ipp.eta_burner * LHV_JP8
    eout = (Wi + Wf) * GAS.h(v("T_ipp_exhaust"))[0] + v("P_power_turbine")
    res["ipp"] = (ein - eout) / v("P_power_turbine")
    # shaft: J w dw/dt = sum of powers
    w = v("N_ipp") * np.pi / 30.0
    net = v("P_cooling_turbine") + v("P_power_turbine") - v("P_compressor") - v("P_ipp_load") \
        - v("P_shaft_loss")
    res["shaft"] = (p.ipp.J_eff * w * v("N_ipp_rate") * np.pi / 30.0 - net) / v("P_power_turbine")
    # cockpit and ACA: stored = loads - heat carried by the air
    Wc = v("W_trim") + p.cabin.cockpit_fraction * p.air_cycle.W_acm
    ck = p.cabin.cockpit_heat_capacity * v("T_cockpit_rate") - (
        v("Q_cockpit") + v("Q_aero") - Wc * (AIR.h(v("T_cockpit"))[0]
                                             - AIR.h(v("T_cockpit_supply"))[0]))
    res["cockpit"] = ck / v("Q_cockpit")
    aca = p.aca.heat_capacity * v("T_aca_rate") - (
        v("Q_ACA") - v("W_aca") * (AIR.h(v("T_aca_exit"))[0] - AIR.h(v("T_turbine_exit"))[0]))
    res["aca"] = aca / v("Q_ACA")
    return res


def ftms_balances(prob):
    """Relative residuals of the three loop energy balances, per node."""
    p = FtmsParameters()
    v = prob.get_val
    q4, q5, q6 = (v(f"hx{i}_model.Q") for i in (4, 5, 6))
    res = {}
    # FTMS PAO: stored = PTMSC + HX4 (fuel to PAO) - HX5 (PAO to ram air)
    T = v("T_ftms_pao")
    st = (p.pao.pao_mass * PAO.h(T)[1] + p.pao.metal_heat_capacity) * v("T_ftms_pao_rate")
    res["ftms_pao"] = (st - (v("Q_PTMSC") + q4 - q5)) / v("Q_PTMSC")
    # engine PAO: stored = bearings - HX6
    T = v("T_eftms_pao")
    st = (p.eftms.pao_mass * PAO.h(T)[1] + p.eftms.metal_heat_capacity) * v("T_eftms_pao_rate")
    res["eftms_pao"] = (st - (v("Q_bearing") - q6)) / v("Q_bearing")
    # fuel (tank + line): d(m h)/dt + burn h_feed = pump + loads + HX6 - HX4 - VCS + wall
    Tt = v("T_tank")
    dmh = v("m_fuel") * JP8.h(Tt)[1] * v("T_tank_rate") + JP8.h(Tt)[0] * v("m_fuel_rate_tank")
    out = v("W_burn") * JP8.h(v("T_fuel_feed"))[0]
    inn = (v("P_pump_elec") + v("Q_actuator") + v("Q_generator") + v("Q_FADEC") + q6 - q4
           - v("Q_vcs") + v("Q_tank_wall"))
    res["fuel"] = (dmh + out - inn) / v("Q_generator")
    return res


def assert_entropy_sources(prob, sources):
    """The promoted ``Sgen_*`` outputs of ``prob`` are exactly ``sources`` (the exergy
    bookkeeping lists every entropy source of the subsystem), and none is negative."""
    outputs = prob.model.list_outputs(prom_name=True, out_stream=None)
    promoted = {meta["prom_name"] for _, meta in outputs if meta["prom_name"].startswith("Sgen_")}
    assert promoted == set(sources), promoted ^ set(sources)
    for s in sources:
        assert np.all(prob.get_val(s) >= -1e-9), s
