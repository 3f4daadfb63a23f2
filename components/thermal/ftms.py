"""FTMS: fuel thermal management (docs/model.md §6), without its exchangers, plus the VCS.

Architecture (docs/model.md §6.1, with the choices below)::

    tank (m_fuel, T_tank) -> boost pump -> fuel-cooled loads (actuators/hydraulics, generator,
        FADEC) -> HX4 hot -> split: hx6_fraction -> HX6 cold -+-> engine feed (T_fuel_feed)
                                    rest (bypass) ------------+     |- burn: engines + IPP
                                                                    |- recirculation -> VCS
                                                                       evaporator -> tank
    FTMS PAO loop: PTMSC/ICC heat -> reservoir (T_ftms_pao) -> split: hx5_fraction -> HX5 hot
        (ram air, valve: PAO controller) -+-> HX4 cold -> PTMSC/ICC (T_ptmsc_supply controlled)
        rest (bypass) --------------------+
    engine PAO loop: bearings (Q_bearing) -> reservoir (T_eftms_pao) -> HX6 hot -> bearings

Choices and deviations:

* HX 6 carries the design fraction 9.8025/13.99 of the line flow and HX 5 the design
  fraction 0.7257/3.63 of the FTMS PAO flow; the rest bypasses them (fixed splits). With
  these the six design points are mutually consistent (the mixed HX 5 outlet and bypass
  give the 287.6 K HX 4 PAO inlet of the design point).
* The VCS (an APTMS component in the original, docs/model.md §6.1) sits on the recirculation
  line here, because it cools the recirculated fuel; its condenser rejects to fan air, whose flow
  ``W_vcs_air`` goes to the APTMS bleed total (``W_cooling_air_other``). It only cools: its
  controller idles it while the engine-feed fuel is below ``T_fuel_set``.
* The tank's heat exchange with the skin (at the ram recovery temperature) is optional
  (``UA_tank``, default 0: adiabatic).
* ``Q_bearing`` is the heat into the one engine PAO loop that HX 6 serves (its design duty
  24.8 kW is one engine's bearing heat).
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.properties.media import get_medium
from t2t_mdao.components.smooth import smooth_max
from t2t_mdao.components.thermal.controllers import PIController, SetPoints
from t2t_mdao.components.thermal.elements import (
    HeatLoad,
    HxPort,
    LiquidReservoir,
    RamAir,
    StreamMixer,
)
from t2t_mdao.components.thermal.parameters import FtmsParameters
from t2t_mdao.components.variables import add_shared_input, add_shared_output


def _nodes(comp):
    nn = comp.options["num_nodes"]
    return nn, np.arange(nn)


class FuelTank(om.ExplicitComponent):
    """Fuel tank: mass and energy of the well-mixed fuel.

    ``dm/dt = mdot_return - mdot_out``;
    ``m c_p dT/dt = mdot_return (h_return - h(T)) + UA (T_wall - T)`` (the outflow leaves at
    the tank temperature); entropy generation of mixing and wall heat,
    ``Sgen = m c_p T'/T + mdot_return (s - s_return) - Q_wall/T_wall >= 0``. The mass in the
    heat capacity is floored smoothly at 100 kg (an empty tank has no temperature).

    Inputs
    ------
    m_fuel : (nn,), kg (state); T_tank : (nn,), K (state)
    mdot_out, mdot_return : (nn,), kg/s, pump flow and recirculation
    T_return : (nn,), K
    T_wall : (nn,), K, skin temperature

    Outputs
    -------
    T_tank_rate : (nn,), K/s; m_fuel_rate : (nn,), kg/s
    Q_wall : (nn,), W; Sgen : (nn,), W/K
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("UA", types=float, default=0.0, desc="tank-to-skin conductance, W/K")

    def setup(self):
        nn, ar = _nodes(self)
        self._f = get_medium("jp8")
        self.add_input("m_fuel", val=2e4 * np.ones(nn), units="kg", desc="fuel in the tank")
        self.add_input("T_tank", val=288.0 * np.ones(nn), units="K", desc="tank temperature")
        self.add_input("mdot_out", val=14.0 * np.ones(nn), units="kg/s", desc="pump flow")
        self.add_input("mdot_return", val=12.0 * np.ones(nn), units="kg/s",
                       desc="recirculated flow")
        self.add_input("T_return", val=300.0 * np.ones(nn), units="K",
                       desc="recirculated-fuel temperature")
        self.add_input("T_wall", val=288.0 * np.ones(nn), units="K", desc="skin temperature")
        self.add_output("T_tank_rate", val=np.zeros(nn), units="K/s",
                        desc="tank temperature rate",
                        tags=["dymos.state_rate_source:T_tank", "dymos.state_units:K"])
        self.add_output("m_fuel_rate", val=np.zeros(nn), units="kg/s", desc="tank mass rate")
        self.add_output("Q_wall", val=np.zeros(nn), units="W", desc="heat from the skin")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        ins = ["m_fuel", "T_tank", "mdot_return", "T_return", "T_wall"]
        self.declare_partials(["T_tank_rate", "Sgen"], ins, rows=ar, cols=ar)
        self.declare_partials("m_fuel_rate", "mdot_return", rows=ar, cols=ar, val=1.0)
        self.declare_partials("m_fuel_rate", "mdot_out", rows=ar, cols=ar, val=-1.0)
        UA = self.options["UA"]
        if UA != 0.0:  # an adiabatic tank has no Q_wall partials to declare
            self.declare_partials("Q_wall", "T_wall", rows=ar, cols=ar, val=UA)
            self.declare_partials("Q_wall", "T_tank", rows=ar, cols=ar, val=-UA)

    def _eval(self, inputs):
        f, UA = self._f, self.options["UA"]
        m, T, Wr, Tr, Tw = (inputs[n] for n in ("m_fuel", "T_tank", "mdot_return", "T_return",
                                                "T_wall"))
        me, dme = smooth_max(m, 100.0, 10.0)
        h, cp = f.h(T)
        hr, cpr = f.h(Tr)
        s, _ = f.s0(T)
        sr, _ = f.s0(Tr)
        Qw = UA * (Tw - T)
        N = Wr * (hr - h) + Qw
        C = me * cp
        return m, T, Wr, Tr, Tw, me, dme, h, cp, hr, cpr, s, sr, Qw, N, C

    def compute(self, inputs, outputs):
        m, T, Wr, Tr, Tw, me, dme, h, cp, hr, cpr, s, sr, Qw, N, C = self._eval(inputs)
        outputs["T_tank_rate"] = N / C
        outputs["m_fuel_rate"] = Wr - inputs["mdot_out"]
        outputs["Q_wall"] = Qw
        outputs["Sgen"] = N / T + Wr * (s - sr) - Qw / Tw

    def compute_partials(self, inputs, partials):
        UA = self.options["UA"]
        m, T, Wr, Tr, Tw, me, dme, h, cp, hr, cpr, s, sr, Qw, N, C = self._eval(inputs)
        dC = me * self._f.dcp(T)
        partials["T_tank_rate", "T_tank"] = ((-Wr * cp - UA) * C - N * dC) / C**2
        partials["T_tank_rate", "m_fuel"] = -N * cp * dme / C**2
        partials["T_tank_rate", "T_return"] = Wr * cpr / C
        partials["T_tank_rate", "mdot_return"] = (hr - h) / C
        partials["T_tank_rate", "T_wall"] = UA / C
        partials["Sgen", "T_tank"] = -UA / T - N / T**2 + UA / Tw
        partials["Sgen", "m_fuel"] = 0.0 * T
        partials["Sgen", "T_return"] = Wr * cpr * (1.0 / T - 1.0 / Tr)
        partials["Sgen", "mdot_return"] = (hr - h) / T + s - sr
        partials["Sgen", "T_wall"] = UA / T - UA / Tw + Qw / Tw**2


class BoostPump(om.ExplicitComponent):
    """Boost pump: electrical power ``P = mdot dP/(rho eta)``, all of it ending as fuel heat.

    The pressure rise is spent in the line's losses downstream, so with incompressible fuel
    the whole input power heats the fuel: ``h_out = h_in + P/mdot``;
    ``Sgen = mdot (s_out - s_in)``.

    Inputs
    ------
    mdot, T_in : (nn,), kg/s, K

    Outputs
    -------
    T_out : (nn,), K; P_elec : (nn,), W; Sgen : (nn,), W/K
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("dP", types=float, desc="pressure rise, Pa")
        self.options.declare("efficiency", types=float, desc="overall efficiency")

    def setup(self):
        nn, ar = _nodes(self)
        self._f = get_medium("jp8")
        self._rho = self._f.fluid.rho
        self.add_input("mdot", val=14.0 * np.ones(nn), units="kg/s", desc="pump flow")
        self.add_input("T_in", val=288.0 * np.ones(nn), units="K", desc="inlet temperature")
        self.add_output("T_out", val=288.0 * np.ones(nn), units="K", desc="outlet temperature")
        self.add_output("P_elec", val=np.zeros(nn), units="W", desc="electrical power")
        self.add_output("Sgen", val=np.zeros(nn), units="W/K", desc="entropy generation rate")
        self.declare_partials("T_out", "T_in", rows=ar, cols=ar)
        self.declare_partials(["P_elec", "Sgen"], ["mdot", "T_in"], rows=ar, cols=ar)

    def _eval(self, inputs):
        o, f = self.options, self._f
        W, Ti = inputs["mdot"], inputs["T_in"]
        rho, drho, _ = self._rho(Ti)
        w = o["dP"] / (rho * o["efficiency"])  # J/kg
        dw = -w * drho / rho
        hi, cpi = f.h(Ti)
        To = f.T_from_h(hi + w, Ti)
        _, cpo = f.h(To)
        so, _ = f.s0(To)
        si, _ = f.s0(Ti)
        return W, Ti, w, dw, cpi, To, cpo, so, si

    def compute(self, inputs, outputs):
        W, Ti, w, dw, cpi, To, cpo, so, si = self._eval(inputs)
        outputs["T_out"] = To
        outputs["P_elec"] = W * w
        outputs["Sgen"] = W * (so - si)

    def compute_partials(self, inputs, partials):
        W, Ti, w, dw, cpi, To, cpo, so, si = self._eval(inputs)
        dTo = (cpi + dw) / cpo
        partials["T_out", "T_in"] = dTo
        partials["P_elec", "mdot"] = w
        partials["P_elec", "T_in"] = W * dw
        partials["Sgen", "mdot"] = so - si
        partials["Sgen", "T_in"] = W * (cpo / To * dTo - cpi / Ti)


class VaporCycle(om.ExplicitComponent):
    """Vapor-compression cooler of a fuel stream, rejecting to (fan) air; COP model.

    Evaporator duty ``Q = u Q_max``; fuel outlet ``h_out = h_in - Q/mdot_fuel``;
    evaporating temperature ``T_e = T_fuel,out - dT_evaporator``; condenser air heated by
    ``dT_air`` (its flow follows the condenser duty), condensing temperature
    ``T_c = T_air,in + dT_air + dT_condenser``; ``COP = eta_carnot T_e / lift`` with the lift
    ``smooth_max(T_c - T_e, dT_lift_min)`` (1 K rounding); electrical power ``Q/COP``;
    condenser duty ``Q + P``. Since ``T_e`` is below every fuel temperature and ``T_c``
    above every air temperature, ``Sgen = mdot_f (s_f,out - s_f,in) + mdot_a (s_a,out -
    s_a,in) >= 0`` for ``eta_carnot <= 1``.

    Inputs
    ------
    mdot_fuel, T_fuel_in : (nn,), kg/s, K
    u : (nn,), -, command (0..1)
    T_air_in : (nn,), K

    Outputs
    -------
    T_fuel_out, T_air_out : (nn,), K
    Q_evap, P_elec : (nn,), W
    mdot_air : (nn,), kg/s
    COP : (nn,), -
    Sgen : (nn,), W/K
    """

    _INS = ("mdot_fuel", "T_fuel_in", "u", "T_air_in")

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", desc="VcsParams")

    def setup(self):
        nn, ar = _nodes(self)
        self._f, self._a = get_medium("jp8"), get_medium("air")
        self.add_input("mdot_fuel", val=12.0 * np.ones(nn), units="kg/s", desc="fuel flow")
        self.add_input(
            "T_fuel_in", val=310.0 * np.ones(nn), units="K", desc="fuel inlet temperature"
        )
        self.add_input("u", val=np.zeros(nn), desc="cooling command (0..1)")
        self.add_input("T_air_in", val=290.0 * np.ones(nn), units="K",
                       desc="condenser-air inlet temperature")
        outs = {"T_fuel_out": ("K", 310.0, "fuel outlet temperature"),
                "T_air_out": ("K", 310.0, "condenser-air outlet temperature"),
                "Q_evap": ("W", 0.0, "heat taken from the fuel"),
                "P_elec": ("W", 0.0, "electrical power"),
                "mdot_air": ("kg/s", 0.0, "condenser-air flow"),
                "COP": (None, 3.0, "coefficient of performance"),
                "Sgen": ("W/K", 0.0, "entropy generation rate")}
        for n, (u, v, d) in outs.items():
            self.add_output(n, val=v * np.ones(nn), units=u, desc=d)
        self.declare_partials("T_fuel_out", ["mdot_fuel", "T_fuel_in", "u"], rows=ar, cols=ar)
        self.declare_partials("T_air_out", "T_air_in", rows=ar, cols=ar, val=1.0)
        self.declare_partials("Q_evap", "u", rows=ar, cols=ar, val=self.options["params"].Q_max)
        for n in ("P_elec", "mdot_air", "COP", "Sgen"):
            self.declare_partials(n, list(self._INS), rows=ar, cols=ar)

    def _eval(self, inputs):
        """Values and forward derivatives ``{output: (value, {input: d})}``."""
        p, f, a = self.options["params"], self._f, self._a
        z = 0.0 * inputs["u"]
        Wf, Tfi, u, Tai = (inputs[n] for n in self._INS)
        Q = u * p.Q_max
        dQ = {"u": p.Q_max + z}
        hfi, cpfi = f.h(Tfi)
        Tfo = f.T_from_h(hfi - Q / Wf, Tfi)
        _, cpfo = f.h(Tfo)
        dTfo = {"mdot_fuel": Q / (Wf**2 * cpfo), "T_fuel_in": cpfi / cpfo,
                "u": -p.Q_max / (Wf * cpfo)}
        Te = Tfo - p.dT_evaporator
        Tao = Tai + p.dT_air
        x = Tao + p.dT_condenser - Te
        L, dL = smooth_max(x, p.dT_lift_min, 1.0)
        dx = {"T_air_in": 1.0 + z}
        for k, v in dTfo.items():
            dx[k] = dx.get(k, z) - v
        eta = p.eta_carnot
        COP = eta * Te / L
        P = Q * L / (eta * Te)
        ha_i, cpa_i = a.h(Tai)
        ha_o, cpa_o = a.h(Tao)
        dh = ha_o - ha_i
        Qc = Q + P
        Wa = Qc / dh
        sfo, _ = f.s0(Tfo)
        sfi, _ = f.s0(Tfi)
        sao, _ = a.s0(Tao)
        sai, _ = a.s0(Tai)
        dsa = sao - sai
        d = {n: {} for n in ("P_elec", "mdot_air", "COP", "Sgen")}
        for k in self._INS:
            dTe = dTfo.get(k, z)
            dLk = dL * dx.get(k, z)
            dQk = dQ.get(k, z)
            dP = L / (eta * Te) * dQk + Q / (eta * Te) * dLk - Q * L / (eta * Te**2) * dTe
            d["P_elec"][k] = dP
            d["COP"][k] = eta * dTe / L - eta * Te * dLk / L**2
            ddh = (cpa_o - cpa_i) if k == "T_air_in" else z
            dWa = (dQk + dP) / dh - Qc * ddh / dh**2
            d["mdot_air"][k] = dWa
            dS = (Wf * cpfo / Tfo * dTfo.get(k, z) + dsa * dWa)
            if k == "mdot_fuel":
                dS = dS + sfo - sfi
            elif k == "T_fuel_in":
                dS = dS - Wf * cpfi / Tfi
            elif k == "T_air_in":
                dS = dS + Wa * (cpa_o / Tao - cpa_i / Tai)
            d["Sgen"][k] = dS
        vals = {"T_fuel_out": Tfo, "T_air_out": Tao, "Q_evap": Q, "P_elec": P, "mdot_air": Wa,
                "COP": COP, "Sgen": Wf * (sfo - sfi) + Wa * dsa}
        return vals, d, dTfo

    def compute(self, inputs, outputs):
        vals, _, _ = self._eval(inputs)
        for n, v in vals.items():
            outputs[n] = v

    def compute_partials(self, inputs, partials):
        _, d, dTfo = self._eval(inputs)
        for k, v in dTfo.items():
            partials["T_fuel_out", k] = v
        for n, dd in d.items():
            for k, v in dd.items():
                partials[n, k] = v


class FtmsFlows(om.ExplicitComponent):
    """Flows of the FTMS: fuel line split, PAO loops, ram air, and the ram drag.

    Inputs
    ------
    W_fuel_engines, W_fuel_ipp : (nn,), kg/s, burn flows
    u_hx5 : (nn,), -, HX 5 ram-air valve command
    V : (nn,), m/s, airspeed

    Outputs
    -------
    W_pump, W_hx6_fuel, W_hx6_bypass, W_burn, W_recirc : (nn,), kg/s
    W_ftms_pao, W_hx5_pao, W_hx5_bypass, W_eftms_pao, W_ram_air : (nn,), kg/s
    F_ram_drag : (nn,), N, momentum drag of the HX 5 ram air (mdot V; exit thrust neglected)
    P_line, P_ftms_loop, P_eftms_loop : (nn,), Pa, nominal pressures for the exchangers
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", types=FtmsParameters, desc="FTMS parameters")

    def setup(self):
        nn, ar = _nodes(self)
        add_shared_input(self, "W_fuel_engines", val=np.ones(nn))
        add_shared_input(self, "W_fuel_ipp", val=0.035 * np.ones(nn))
        self.add_input("u_hx5", val=0.5 * np.ones(nn), desc="HX5 ram-air valve command")
        add_shared_input(self, "V", val=200.0 * np.ones(nn))
        add_shared_input(self, "T_ram", val=288.15 * np.ones(nn))
        add_shared_input(self, "P_ram", val=101325.0 * np.ones(nn))
        flows = {"W_pump": "boost-pump flow", "W_hx6_fuel": "fuel through HX6",
                 "W_hx6_bypass": "fuel bypassing HX6", "W_burn": "burn flow (engines + IPP)",
                 "W_recirc": "recirculated fuel", "W_ftms_pao": "FTMS PAO loop flow",
                 "W_hx5_pao": "PAO through HX5", "W_hx5_bypass": "PAO bypassing HX5",
                 "W_eftms_pao": "engine PAO loop flow", "W_ram_air": "HX5 ram air"}
        for n, d in flows.items():
            self.add_output(n, val=np.ones(nn), units="kg/s", desc=d)
        add_shared_output(self, "F_ram_drag", val=np.zeros(nn))
        for n, d in (("P_line", "fuel-line pressure"), ("P_ftms_loop", "FTMS PAO loop pressure"),
                     ("P_eftms_loop", "engine PAO loop pressure")):
            self.add_output(n, val=3e5 * np.ones(nn), units="Pa", desc=d)
        for src in ("W_fuel_engines", "W_fuel_ipp"):
            self.declare_partials("W_burn", src, rows=ar, cols=ar, val=1.0)
            self.declare_partials("W_recirc", src, rows=ar, cols=ar, val=-1.0)
        self.declare_partials("W_ram_air", ["u_hx5", "T_ram", "P_ram"], rows=ar, cols=ar)
        self.declare_partials("F_ram_drag", ["u_hx5", "V", "T_ram", "P_ram"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        p = self.options["params"]
        one = np.ones(self.options["num_nodes"])
        Wp = p.fuel.W_pump * one
        outputs["W_pump"] = Wp
        outputs["W_hx6_fuel"] = p.fuel.hx6_fraction * Wp
        outputs["W_hx6_bypass"] = (1.0 - p.fuel.hx6_fraction) * Wp
        burn = inputs["W_fuel_engines"] + inputs["W_fuel_ipp"]
        outputs["W_burn"] = burn
        outputs["W_recirc"] = Wp - burn
        outputs["W_ftms_pao"] = p.pao.pao_flow * one
        outputs["W_hx5_pao"] = p.pao.hx5_fraction * p.pao.pao_flow * one
        outputs["W_hx5_bypass"] = (1.0 - p.pao.hx5_fraction) * p.pao.pao_flow * one
        outputs["W_eftms_pao"] = p.eftms.pao_flow * one
        Wr = p.pao.ram_air_max * inputs["u_hx5"] * self._density_ratio(inputs)[0]
        outputs["W_ram_air"] = Wr
        outputs["F_ram_drag"] = Wr * inputs["V"]
        outputs["P_line"] = p.fuel.line_pressure * one
        outputs["P_ftms_loop"] = p.pao.loop_pressure * one
        outputs["P_eftms_loop"] = p.eftms.loop_pressure * one

    def compute_partials(self, inputs, partials):
        p = self.options["params"]
        k = p.pao.ram_air_max
        d, dT, dP = self._density_ratio(inputs)
        u, V = inputs["u_hx5"], inputs["V"]
        partials["W_ram_air", "u_hx5"] = k * d
        partials["W_ram_air", "T_ram"] = k * u * dT
        partials["W_ram_air", "P_ram"] = k * u * dP
        partials["F_ram_drag", "u_hx5"] = k * d * V
        partials["F_ram_drag", "T_ram"] = k * u * dT * V
        partials["F_ram_drag", "P_ram"] = k * u * dP * V
        partials["F_ram_drag", "V"] = k * u * d

    def _density_ratio(self, inputs):
        """Ram-air density over rho_ref (ideal gas) and its T and P derivatives."""
        from t2t_mdao.components.constants import R_AIR

        T, P = inputs["T_ram"], inputs["P_ram"]
        d = P / (R_AIR * T * self.options["params"].pao.rho_ref)
        return d, -d / T, d / P


#: Entropy-generation outputs of the group (W/K) and what each covers: with its exchangers'
#: entropy generation, the subsystem's exergy destruction (docs/model.md §8).
FTMS_ENTROPY_SOURCES = {
    "Sgen_tank": "fuel tank (recirculation mixing, wall heat)",
    "Sgen_pump": "fuel pumps",
    "Sgen_fuel_loads": "fuel-cooled loads (hydraulics, ESG, FADEC)",
    "Sgen_hx6_mixer": "HX 6 bypass mixer",
    "Sgen_vcs": "vapour-cycle system",
    "Sgen_ptmsc": "PTMSC/ICC heat into the FTMS PAO loop",
    "Sgen_ftms_reservoir": "FTMS PAO reservoir",
    "Sgen_hx5_mixer": "HX 5 bypass mixer",
    "Sgen_bearings": "engine-bearing heat into the EFTMS PAO loop",
    "Sgen_eftms_reservoir": "EFTMS PAO reservoir",
}


def ftms_state_info(params=None):
    """States of :class:`FtmsGroup`: local name -> rate output, target input, units, scaling.

    ``T_tank`` starts at its given value (the fuel starts at ambient temperature), not at an
    equilibrium; the tank mass ``m_fuel`` is the mission's fuel state (its rate is
    ``m_fuel_rate_tank``, equal to minus the burn flow).
    """
    info = {
        "T_tank": ("K", 300.0, 5.0, 1400.0, False, "fuel tank temperature"),
        "T_ftms_pao": ("K", 300.0, 10.0, 13.0, True, "FTMS PAO reservoir temperature"),
        "T_eftms_pao": ("K", 300.0, 10.0, 15.0, True, "engine PAO reservoir temperature"),
        "xi_hx5": (None, 1.0, 0.1, 30.0, True, "integral of the HX5 ram-air valve controller"),
        "xi_vcs": (None, 1.0, 0.1, 50.0, True, "integral of the VCS fuel-temperature controller"),
    }
    return {name: {"rate_source": f"{name}_rate", "targets": [name], "shape": (1,),
                   "units": u, "ref": ref, "defect_ref": dref, "tau_s": tau,
                   "equilibrium": eq, "desc": desc}
            for name, (u, ref, dref, tau, eq, desc) in info.items()}


def ftms_initial_guess(params=None, T_fuel=288.15):
    """A starting point of the FTMS states for :func:`~.thermal_equilibrium.solve_equilibrium`."""
    p = params or FtmsParameters()
    return {"T_ftms_pao": p.pao.T_supply_set + 5.0, "T_eftms_pao": T_fuel + 5.0,
            "xi_hx5": 0.0, "xi_vcs": 0.0}


def ftms_path_constraints(params=None):
    """Limits usable as path constraints: ``{output: (lower, upper, units)}``."""
    p = params or FtmsParameters()
    return {"T_tank": (None, p.fuel.T_limit, "K"), "T_fuel_feed": (None, p.fuel.T_limit, "K")}


class FtmsGroup(om.Group):
    """The FTMS (and the VCS) at every node, with HX 4-6 left as connection points.

    Promoted inputs (all (nn,) unless noted)
    -----------------------------------------
    flight : T_amb (K), P_amb (Pa), mach (-), V (m/s), time (s)
    engine : T_cooling_air (K, condenser air of the VCS), W_fuel_engines (kg/s), W_fuel_ipp (kg/s),
        Q_bearing (W, heat into the engine PAO loop)
    loads : Q_PTMSC, Q_actuator, Q_generator, Q_FADEC (W)
    exchangers : hx4_T_out, hx5_T_out, hx6_T_out ((nn, 2), K, [cold, hot] outlets)
    states : m_fuel (kg, the mission's fuel state), T_tank (K), T_ftms_pao (K),
        T_eftms_pao (K), xi_hx5 (-), xi_vcs (-)

    Promoted outputs
    ----------------
    exchangers : hx{4,5,6}_T_in, hx{4,5,6}_mdot, hx{4,5,6}_P_in ((nn, 2), K, kg/s, Pa)
    state rates : T_tank_rate, T_ftms_pao_rate, T_eftms_pao_rate (K/s), xi_hx5_rate,
        xi_vcs_rate (1/s), m_fuel_rate_tank (kg/s)
    limits and set points : T_fuel_feed (K, engine-feed fuel, <= 332 K), T_tank (state,
        <= 332 K), T_fuel_set, T_ptmsc_supply, T_ftms_pao_set, T_fuel_hx4_out, T_fuel_loads_out,
        T_eftms_supply (K)
    engine/electrical : P_pump_elec, P_vcs_elec (W), W_vcs_air (kg/s, fan bleed of the VCS
        condenser), F_ram_drag (N), W_ram_air, W_recirc, W_burn (kg/s)
    VCS : Q_vcs (W), COP_vcs (-), u_hx5, u_vcs (-)
    entropy generation (W/K) : Sgen_tank, Sgen_pump, Sgen_fuel_loads, Sgen_hx6_mixer,
        Sgen_vcs, Sgen_ptmsc, Sgen_ftms_reservoir, Sgen_hx5_mixer, Sgen_bearings,
        Sgen_eftms_reservoir

    Options
    -------
    num_nodes : int
    params : FtmsParameters
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", types=FtmsParameters, default=FtmsParameters(),
                             desc="FTMS parameters")

    def setup(self):
        nn = self.options["num_nodes"]
        p = self.options["params"]
        add = self.add_subsystem
        add("setpoints", SetPoints(num_nodes=nn, signals={
            "T_ftms_pao_set": (p.pao.T_supply_set, p.pao.T_supply_set, 0.0, 1.0, "K",
                               "PTMSC/ICC PAO supply set point"),
            "T_fuel_set": (p.vcs.T_fuel_set, p.vcs.T_fuel_set, 0.0, 1.0, "K",
                           "engine-feed fuel temperature set point (VCS)")}),
            promotes=["*"])
        add("ram", RamAir(num_nodes=nn, recovery=p.pao.ram_recovery),
            promotes_inputs=["T_amb", "P_amb", "mach"], promotes_outputs=["T_ram", "P_ram"])
        for name, cp, y, ysp, u in (
                ("ctrl_hx5", p.pao.controller, "T_ptmsc_supply", "T_ftms_pao_set", "u_hx5"),
                ("ctrl_vcs", p.vcs.controller, "T_fuel_feed", "T_fuel_set", "u_vcs")):
            xi = "xi_" + name.split("_", 1)[1]
            add(name, PIController(num_nodes=nn, params=cp, units_y="K", units_u=None,
                                   state_name=xi),
                promotes_inputs=[("y", y), ("y_set", ysp), ("xi", xi)],
                promotes_outputs=[("u", u), ("xi_rate", f"{xi}_rate"),
                                  ("error", f"{name}_error")])
        add("flows", FtmsFlows(num_nodes=nn, params=p),
            promotes_inputs=["W_fuel_engines", "W_fuel_ipp", "u_hx5", "V", "T_ram", "P_ram"],
            promotes_outputs=["W_pump", "W_burn", "W_recirc", "W_ram_air", "F_ram_drag",
                              "W_ftms_pao", "W_eftms_pao"])
        # main fuel line
        add("tank", FuelTank(num_nodes=nn, UA=p.fuel.UA_tank),
            promotes_inputs=["m_fuel", "T_tank", ("mdot_out", "W_pump"),
                             ("mdot_return", "W_recirc"), ("T_wall", "T_ram")],
            promotes_outputs=["T_tank_rate", ("m_fuel_rate", "m_fuel_rate_tank"),
                              ("Sgen", "Sgen_tank"), ("Q_wall", "Q_tank_wall")])
        add("pump", BoostPump(num_nodes=nn, dP=p.fuel.dP_pump, efficiency=p.fuel.eta_pump),
            promotes_inputs=[("mdot", "W_pump"), ("T_in", "T_tank")],
            promotes_outputs=[("P_elec", "P_pump_elec"), ("Sgen", "Sgen_pump"),
                              ("T_out", "T_fuel_pump_out")])
        add("fuel_loads", HeatLoad(num_nodes=nn, medium="jp8",
                                   loads=("Q_actuator", "Q_generator", "Q_FADEC")),
            promotes_inputs=[("mdot", "W_pump"), ("T_in", "T_fuel_pump_out"), "Q_actuator",
                             "Q_generator", "Q_FADEC"],
            promotes_outputs=[("T_out", "T_fuel_loads_out"), ("Sgen", "Sgen_fuel_loads")])
        add("hx4", HxPort(num_nodes=nn, T_guess=(288.0, 295.0)),
            promotes_inputs=[("T_hot_in", "T_fuel_loads_out"), ("mdot_hot", "W_pump"),
                             ("mdot_cold", "W_ftms_pao"), ("T_out", "hx4_T_out")],
            promotes_outputs=[("T_in", "hx4_T_in"), ("mdot", "hx4_mdot"), ("P_in", "hx4_P_in"),
                              ("T_cold_out", "T_ptmsc_supply"), ("T_hot_out", "T_fuel_hx4_out")])
        self.connect("flows.P_line", ["hx4.P_hot_in", "hx6.P_cold_in"])
        self.connect("flows.P_ftms_loop", ["hx4.P_cold_in", "hx5.P_hot_in"])
        self.connect("hx5_mixer.T_out", "hx4.T_cold_in")
        add("hx6", HxPort(num_nodes=nn, T_guess=(290.0, 296.0)),
            promotes_inputs=[("T_cold_in", "T_fuel_hx4_out"), ("T_hot_in", "T_eftms_pao"),
                             ("mdot_hot", "W_eftms_pao"), ("T_out", "hx6_T_out")],
            promotes_outputs=[("T_in", "hx6_T_in"), ("mdot", "hx6_mdot"), ("P_in", "hx6_P_in"),
                              ("T_hot_out", "T_eftms_supply")])
        self.connect("flows.W_hx6_fuel", ["hx6.mdot_cold", "hx6_mixer.mdot_1"])
        self.connect("flows.P_eftms_loop", "hx6.P_hot_in")
        add("hx6_mixer", StreamMixer(num_nodes=nn, medium="jp8"),
            promotes_inputs=[("T_2", "T_fuel_hx4_out")],
            promotes_outputs=[("T_out", "T_fuel_feed"), ("Sgen", "Sgen_hx6_mixer")])
        self.connect("hx6.T_cold_out", "hx6_mixer.T_1")
        self.connect("flows.W_hx6_bypass", "hx6_mixer.mdot_2")
        add("vcs", VaporCycle(num_nodes=nn, params=p.vcs),
            promotes_inputs=[("mdot_fuel", "W_recirc"), ("T_fuel_in", "T_fuel_feed"),
                             ("u", "u_vcs"), ("T_air_in", "T_cooling_air")],
            promotes_outputs=[("P_elec", "P_vcs_elec"), ("mdot_air", "W_vcs_air"),
                              ("Sgen", "Sgen_vcs"), ("Q_evap", "Q_vcs"), ("COP", "COP_vcs"),
                              ("T_fuel_out", "T_fuel_return")])
        self.connect("T_fuel_return", "tank.T_return")
        # FTMS PAO loop
        add("ptmsc", HeatLoad(num_nodes=nn, medium="pao", loads=("Q_PTMSC",)),
            promotes_inputs=[("mdot", "W_ftms_pao"), ("T_in", "T_ptmsc_supply"), "Q_PTMSC"],
            promotes_outputs=[("T_out", "T_ptmsc_return"), ("Sgen", "Sgen_ptmsc")])
        add("ftms_reservoir", LiquidReservoir(num_nodes=nn, fluid="pao", mass=p.pao.pao_mass,
                                              metal_heat_capacity=p.pao.metal_heat_capacity,
                                              state_name="T_ftms_pao"),
            promotes_inputs=[("T", "T_ftms_pao"), ("mdot", "W_ftms_pao"),
                             ("T_in", "T_ptmsc_return")],
            promotes_outputs=[("T_rate", "T_ftms_pao_rate"), ("Sgen", "Sgen_ftms_reservoir")])
        add("hx5", HxPort(num_nodes=nn, T_guess=(254.0, 295.0)),
            promotes_inputs=[("T_cold_in", "T_ram"), ("P_cold_in", "P_ram"),
                             ("mdot_cold", "W_ram_air"), ("T_hot_in", "T_ftms_pao"),
                             ("T_out", "hx5_T_out")],
            promotes_outputs=[("T_in", "hx5_T_in"), ("mdot", "hx5_mdot"), ("P_in", "hx5_P_in")])
        self.connect("flows.W_hx5_pao", ["hx5.mdot_hot", "hx5_mixer.mdot_1"])
        add("hx5_mixer", StreamMixer(num_nodes=nn, medium="pao"),
            promotes_inputs=[("T_2", "T_ftms_pao")],
            promotes_outputs=[("Sgen", "Sgen_hx5_mixer")])
        self.connect("hx5.T_hot_out", "hx5_mixer.T_1")
        self.connect("flows.W_hx5_bypass", "hx5_mixer.mdot_2")
        # engine PAO loop
        add("bearings", HeatLoad(num_nodes=nn, medium="pao", loads=("Q_bearing",)),
            promotes_inputs=[("mdot", "W_eftms_pao"), ("T_in", "T_eftms_supply"), "Q_bearing"],
            promotes_outputs=[("T_out", "T_eftms_return"), ("Sgen", "Sgen_bearings")])
        add("eftms_reservoir", LiquidReservoir(num_nodes=nn, fluid="pao", mass=p.eftms.pao_mass,
                                               metal_heat_capacity=p.eftms.metal_heat_capacity,
                                               state_name="T_eftms_pao"),
            promotes_inputs=[("T", "T_eftms_pao"), ("mdot", "W_eftms_pao"),
                             ("T_in", "T_eftms_return")],
            promotes_outputs=[("T_rate", "T_eftms_pao_rate"), ("Sgen", "Sgen_eftms_reservoir")])
        defaults = {
            "T_tank": (288.15, "K"),
            "T_ftms_pao": (p.pao.T_supply_set + 5.0, "K"),
            "T_eftms_pao": (296.0, "K"),
            "T_cooling_air": (284.0, "K"),
            "T_amb": (288.15, "K"),
            "W_fuel_engines": (1.4, "kg/s"),
            "W_fuel_ipp": (0.035, "kg/s"),
            "V": (200.0, "m/s"),
        }
        for name, (val, units) in defaults.items():
            self.set_input_defaults(name, val * np.ones(nn), units=units)

