"""APTMS: adaptive power and thermal management (docs/model.md §6), without its exchangers.

Architecture (docs/model.md §6.1, with the choices below)::

    fan bleed (T_cooling_air, P_cooling_air) --+-- HX1 cold (valve: LCA controller) ---> overboard
                               +-- HX2 cold (scheduled: hx2_ratio * W_acm) -----> overboard
                               +-- HX3 cold (scheduled: hx3_ratio * W_acm) -----> overboard
    HPC bleed (T_hpc, P_hpc) --+-- W_acm: HX2 hot -> ACM compressor -> HX3 hot -> cooling turbine
                               |           -> conditioned air at the cabin-plenum pressure:
                               |              cockpit_fraction -> cockpit mixing valve -> cockpit
                               |              rest -> ACA valve -> ACA ; unused air -> overboard
                               +-- W_trim (cockpit mixing valve, hot trim air) -> cockpit
                               +-- W_ipp_air -> IPP combustor (+ IPP fuel) -> power turbine
                                                                           -> overboard
    shaft: J w dw/dt = P_cooling_turbine + P_power_turbine - P_compressor - P_load - P_loss
    LCA loop: PAO reservoir (T_lca) -> HX1 hot -> LCA heat -> reservoir (flow 1.8144 kg/s)

Choices and deviations (documented in the parameters too):

* HX 2 and HX 3 cooling-air flows are scheduled proportional to the air-cycle flow with the
  design-point ratios; the air-cycle flow itself is held constant by its flow-control valve.
* The cockpit supply temperature is set by a *mixing* valve adding hot trim air (HPC bleed)
  to the cold turbine air; the ACA valve sets the ACA's share of the remaining turbine air
  (the rest is dumped): both controllers act on the temperature of their thermal mass.
* The IPP shaft carries a starter-generator/accessory load ``P_ipp_load`` (input): without
  it the cooling turbine and the bleed air's own expansion would drive the compressor and
  the IPP would burn no fuel. In the mission it is the IPP generator's share of the
  electrical demand (``components/electrical/power_balance.py``), the calibration knob of
  the IPP fuel.
* The turbine exhausts to a conditioned-air plenum at ``max(P_amb, P_cabin_min) + dP``
  (smooth max), the IPP power turbine to ``exhaust_pressure_ratio * P_amb``.
* The VCS is in the FTMS group (it sits on the fuel recirculation line); its condenser fan
  air enters here as ``W_cooling_air_other`` so that ``W_cooling_air`` is the total.
* Fan air at low altitude is hotter than the LCA set point (e.g. ~345 K at sea level,
  M 0.45 for a fan pressure ratio of 1.6): there the HX 1 valve saturates open and the LCA
  PAO runs above its set point. The set point is reachable at altitude.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.smooth import smooth_max
from t2t_mdao.components.thermal.air_cycle import (
    CompressorMap,
    IPPCombustor,
    ShaftDynamics,
    Turbomachine,
)
from t2t_mdao.components.thermal.controllers import PIController, SetPoints
from t2t_mdao.components.thermal.elements import (
    AeroHeating,
    AirCooledMass,
    HeatLoad,
    HxPort,
    LiquidReservoir,
    StreamMixer,
)
from t2t_mdao.components.thermal.parameters import AptmsParameters
from t2t_mdao.components.variables import add_shared_input, add_shared_output


class AptmsFlows(om.ExplicitComponent):
    """Valve flows of the APTMS and the engine bleed they add up to.

    Inputs
    ------
    u_hx1, u_aca, u_trim : (nn,), -, valve commands (0..1)
    W_cooling_air_other : (nn,), kg/s, other fan-bleed users (the VCS condenser air)

    Outputs
    -------
    W_hx1_air, W_hx2_air, W_hx3_air : (nn,), kg/s, fan-bleed cooling air of HX 1-3
    W_acm, W_ipp_air, W_trim : (nn,), kg/s, HPC-bleed users
    W_cockpit_cold, W_aca, W_dump : (nn,), kg/s, split of the cooling-turbine air
    W_lca_pao : (nn,), kg/s; P_lca_loop : (nn,), Pa
    W_cooling_air, W_bleed_hpc_total : (nn,), kg/s, totals (all engines)
    W_cooling_air_per_engine, W_bleed_hpc_per_engine : (nn,), kg/s
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", types=AptmsParameters, desc="APTMS parameters")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        p = self.options["params"]
        for n, d in (("u_hx1", "HX1 cooling-air valve"), ("u_aca", "ACA supply valve"),
                     ("u_trim", "cockpit trim-air valve")):
            self.add_input(n, val=0.5 * np.ones(nn), desc=f"{d} command (0..1)")
        # shared variables (components/variables.py); the IPP's air valve follows W_fuel_ipp
        add_shared_input(self, "W_cooling_air_other", val=np.zeros(nn))
        add_shared_input(self, "T_cooling_air", val=288.15 * np.ones(nn))
        add_shared_input(self, "P_cooling_air", val=101325.0 * np.ones(nn))
        add_shared_input(self, "W_fuel_ipp", val=0.035 * np.ones(nn))
        # None: a shared variable (the cooling air and the HPC bleed the engines supply)
        outs = {
            "W_hx1_air": "HX1 cooling air", "W_hx2_air": "HX2 cooling air",
            "W_hx3_air": "HX3 cooling air", "W_acm": "air-cycle flow",
            "W_ipp_air": "IPP combustor air", "W_trim": "cockpit trim air",
            "W_cockpit_cold": "cooling-turbine air to the cockpit",
            "W_aca": "cooling-turbine air to the ACA", "W_dump": "unused turbine air dumped",
            "W_lca_pao": "LCA PAO loop flow", "W_cooling_air": None,
            "W_bleed_hpc_total": None, "W_cooling_air_per_engine": None,
            "W_bleed_hpc_per_engine": None,
        }
        for n, d in outs.items():
            if d is None:
                add_shared_output(self, n, val=np.ones(nn))
            else:
                self.add_output(n, val=np.ones(nn), units="kg/s", desc=d)
        self.add_output("P_lca_loop", val=p.lca.loop_pressure * np.ones(nn), units="Pa",
                        desc="LCA loop pressure")
        ne = float(p.n_engines)
        c = self._coeffs()
        dens_in = ["T_cooling_air", "P_cooling_air"]
        self.declare_partials("W_hx1_air", ["u_hx1"] + dens_in, rows=ar, cols=ar)
        self.declare_partials(["W_hx2_air", "W_hx3_air"], dens_in, rows=ar, cols=ar)
        self.declare_partials("W_trim", "u_trim", rows=ar, cols=ar, val=c["trim"])
        k_ipp = 1.0 / p.ipp.FAR_design
        self.declare_partials("W_ipp_air", "W_fuel_ipp", rows=ar, cols=ar, val=k_ipp)
        self.declare_partials("W_aca", "u_aca", rows=ar, cols=ar, val=c["aca"])
        self.declare_partials("W_dump", "u_aca", rows=ar, cols=ar, val=-c["aca"])
        for air, hpc, scale in (("W_cooling_air", "W_bleed_hpc_total", 1.0),
                                ("W_cooling_air_per_engine", "W_bleed_hpc_per_engine", 1.0 / ne)):
            self.declare_partials(air, ["u_hx1"] + dens_in, rows=ar, cols=ar)
            self.declare_partials(air, "W_cooling_air_other", rows=ar, cols=ar, val=scale)
            self.declare_partials(hpc, "u_trim", rows=ar, cols=ar, val=c["trim"] * scale)
            self.declare_partials(hpc, "W_fuel_ipp", rows=ar, cols=ar, val=k_ipp * scale)

    def _coeffs(self):
        p = self.options["params"]
        return {"hx1": p.lca.hx1_air_max, "trim": p.cabin.W_trim_max,
                "aca": (1.0 - p.cabin.cockpit_fraction) * p.air_cycle.W_acm,
                "hx2": p.cooling_air.hx2_ratio * p.air_cycle.W_acm,
                "hx3": p.cooling_air.hx3_ratio * p.air_cycle.W_acm}

    def compute(self, inputs, outputs):
        p = self.options["params"]
        c = self._coeffs()
        Wacm = p.air_cycle.W_acm
        one = np.ones(self.options["num_nodes"])
        dens = self._density_ratio(inputs)[0]
        outputs["W_hx1_air"] = c["hx1"] * inputs["u_hx1"] * dens
        outputs["W_hx2_air"] = c["hx2"] * dens
        outputs["W_hx3_air"] = c["hx3"] * dens
        outputs["W_acm"] = Wacm * one
        W_ipp = p.ipp.W_air_min + inputs["W_fuel_ipp"] / p.ipp.FAR_design
        outputs["W_ipp_air"] = W_ipp
        outputs["W_trim"] = c["trim"] * inputs["u_trim"]
        outputs["W_cockpit_cold"] = p.cabin.cockpit_fraction * Wacm * one
        outputs["W_aca"] = c["aca"] * inputs["u_aca"]
        outputs["W_dump"] = c["aca"] * (1.0 - inputs["u_aca"])
        outputs["W_lca_pao"] = p.lca.pao_flow * one
        outputs["P_lca_loop"] = p.lca.loop_pressure * one
        fan = (outputs["W_hx1_air"] + outputs["W_hx2_air"] + outputs["W_hx3_air"]
               + inputs["W_cooling_air_other"])
        hpc = Wacm + W_ipp + outputs["W_trim"]
        outputs["W_cooling_air"] = fan
        outputs["W_bleed_hpc_total"] = hpc
        outputs["W_cooling_air_per_engine"] = fan / p.n_engines
        outputs["W_bleed_hpc_per_engine"] = hpc / p.n_engines

    def _density_ratio(self, inputs):
        """Cooling-air density over rho_ref (ideal gas) and its T and P derivatives."""
        from t2t_mdao.components.constants import R_AIR

        rr = self.options["params"].cooling_air.rho_ref
        T, P = inputs["T_cooling_air"], inputs["P_cooling_air"]
        d = P / (R_AIR * T * rr)
        return d, -d / T, d / P

    def compute_partials(self, inputs, partials):
        p = self.options["params"]
        c = self._coeffs()
        dens, dT, dP = self._density_ratio(inputs)
        u = inputs["u_hx1"]
        partials["W_hx1_air", "u_hx1"] = c["hx1"] * dens
        total = c["hx1"] * u + c["hx2"] + c["hx3"]
        for name, dd in (("T_cooling_air", dT), ("P_cooling_air", dP)):
            partials["W_hx1_air", name] = c["hx1"] * u * dd
            partials["W_hx2_air", name] = c["hx2"] * dd
            partials["W_hx3_air", name] = c["hx3"] * dd
        for air, scale in (("W_cooling_air", 1.0), ("W_cooling_air_per_engine", 1.0 / p.n_engines)):
            partials[air, "u_hx1"] = c["hx1"] * dens * scale
            partials[air, "T_cooling_air"] = total * dT * scale
            partials[air, "P_cooling_air"] = total * dP * scale


class AptmsPressures(om.ExplicitComponent):
    """Back pressures: the conditioned-air plenum and the IPP exhaust.

    ``P_supply = smooth_max(P_amb, P_cabin_min) + dP_distribution`` (1 kPa rounding),
    ``P_ipp_exhaust = exhaust_pressure_ratio P_amb``.

    Inputs
    ------
    P_amb : (nn,), Pa

    Outputs
    -------
    P_supply, P_ipp_exhaust : (nn,), Pa
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", types=AptmsParameters, desc="APTMS parameters")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        add_shared_input(self, "P_amb", val=101325.0 * np.ones(nn))
        self.add_output("P_supply", val=1.06e5 * np.ones(nn), units="Pa",
                        desc="conditioned-air plenum pressure (cooling-turbine exit)")
        self.add_output("P_ipp_exhaust", val=1.06e5 * np.ones(nn), units="Pa",
                        desc="IPP power-turbine back pressure")
        self.declare_partials("P_supply", "P_amb", rows=ar, cols=ar)
        self.declare_partials("P_ipp_exhaust", "P_amb", rows=ar, cols=ar,
                              val=self.options["params"].ipp.exhaust_pressure_ratio)

    def _eval(self, inputs):
        ac = self.options["params"].air_cycle
        return smooth_max(inputs["P_amb"], ac.P_cabin_min, 1000.0)

    def compute(self, inputs, outputs):
        p = self.options["params"]
        v, _ = self._eval(inputs)
        outputs["P_supply"] = v + p.air_cycle.dP_distribution
        outputs["P_ipp_exhaust"] = p.ipp.exhaust_pressure_ratio * inputs["P_amb"]

    def compute_partials(self, inputs, partials):
        partials["P_supply", "P_amb"] = self._eval(inputs)[1]


#: Entropy-generation outputs of the group (W/K) and what each covers: with its exchangers'
#: entropy generation, the subsystem's exergy destruction (docs/model.md §8).
APTMS_ENTROPY_SOURCES = {
    "Sgen_lca_load": "LCA avionics heat into the PAO loop",
    "Sgen_lca_reservoir": "LCA PAO reservoir (thermal mass and mixing)",
    "Sgen_acm_compressor": "air-cycle compressor",
    "Sgen_cooling_turbine": "air-cycle cooling turbine",
    "Sgen_ipp_combustor": "IPP combustor",
    "Sgen_power_turbine": "IPP power turbine",
    "Sgen_cockpit_mixer": "cockpit supply mixer",
    "Sgen_cockpit": "cockpit (heat loads, thermal mass)",
    "Sgen_aca": "air-cooled avionics bay",
}


def aptms_state_info(params=None):
    """States of :class:`AptmsGroup`: local name -> rate output, target input, units, scaling.

    ``tau_s`` is the time constant with the default parameters; ``equilibrium`` says whether
    the state starts at its steady value (all APTMS states do).
    """
    p = params or AptmsParameters()
    info = {
        "T_lca": ("K", 300.0, 10.0, 31.0, "LCA PAO reservoir temperature"),
        "T_cockpit": ("K", 300.0, 5.0, 1100.0, "cockpit temperature (exit air)"),
        "T_aca": ("K", 300.0, 5.0, 330.0, "air-cooled avionics temperature"),
        "N_ipp": ("rpm", p.ipp.N_set, 1000.0, 15.0, "IPP/air-cycle shaft speed"),
        "xi_hx1": (None, 1.0, 0.1, 30.0, "integral of the HX1 cooling-air valve controller"),
        "xi_ipp": ("kg/s", 0.05, 0.005, 20.0, "integral of the IPP speed controller"),
        "xi_cockpit": (None, 1.0, 0.1, 200.0, "integral of the cockpit trim-air controller"),
        "xi_aca": (None, 1.0, 0.1, 200.0, "integral of the ACA valve controller"),
    }
    return {name: {"rate_source": f"{name}_rate", "targets": [name], "shape": (1,),
                   "units": u, "ref": ref, "defect_ref": dref, "tau_s": tau,
                   "equilibrium": True, "desc": desc}
            for name, (u, ref, dref, tau, desc) in info.items()}


def aptms_initial_guess(params=None):
    """A starting point of the APTMS states for :func:`~.thermal_equilibrium.solve_equilibrium`."""
    p = params or AptmsParameters()
    return {"T_lca": p.lca.T_supply_set + 15.0, "T_cockpit": p.cabin.T_cockpit_set,
            "T_aca": p.aca.T_set_before, "N_ipp": p.ipp.N_set, "xi_hx1": 0.0, "xi_ipp": 0.0,
            "xi_cockpit": 0.0, "xi_aca": 0.0}


def aptms_path_constraints(params=None):
    """Limits usable as path constraints: ``{output: (lower, upper, units)}``."""
    p = params or AptmsParameters()
    return {"N_ipp": (None, p.ipp.N_max, "rpm"), "ipp_TIT": (None, p.ipp.TIT_max, "K")}


class AptmsGroup(om.Group):
    """The APTMS at every node, with the exchangers HX 1-3 left as connection points.

    Promoted inputs (all (nn,) unless noted)
    -----------------------------------------
    flight : T_amb (K), P_amb (Pa), V (m/s), rho (kg/m**3), T0 (K, dead state),
        time (s, mission time: the ACA set-point step)
    engine : T_cooling_air, P_cooling_air (K, Pa: fan-exit total state, the cooling air),
        T_hpc, P_hpc (K, Pa: HPC bleed total state)
    loads : Q_LCA, Q_ACA, Q_cockpit (W, duty cycle), P_ipp_load (W, IPP shaft load)
    other : W_cooling_air_other (kg/s, the VCS condenser air from the FTMS)
    exchangers : hx1_T_out, hx2_T_out, hx3_T_out ((nn, 2), K, [cold, hot] outlets);
        hx2_dP, hx3_dP ((nn, 2), Pa, pressure drops; they set the air-cycle pressures)
    states : T_lca (K), T_cockpit (K), T_aca (K), N_ipp (rpm), xi_hx1 (-), xi_ipp (kg/s),
        xi_cockpit (-), xi_aca (-)

    Promoted outputs
    ----------------
    exchangers : hx{1,2,3}_T_in, hx{1,2,3}_mdot, hx{1,2,3}_P_in ((nn, 2), K, kg/s, Pa)
    state rates : <state>_rate (K/s, rpm/s, 1/s, kg/s/s)
    engine : W_cooling_air, W_bleed_hpc_total (kg/s, totals), W_cooling_air_per_engine,
        W_bleed_hpc_per_engine (kg/s)
    fuel : W_fuel_ipp (kg/s, IPP fuel flow: counts in the mission fuel), Q_fuel_ipp (W)
    limits and set points : ipp_TIT (K, <= 1,500), N_ipp is the state (<= 60,000 rpm),
        N_ipp_set (rpm), T_lca_supply, T_lca_set, T_lca_return, T_cockpit_set,
        T_cockpit_supply, T_aca_set, T_aca_exit, T_turbine_exit (K)
    power : P_compressor, P_cooling_turbine, P_power_turbine, P_shaft_loss, P_shaft_net (W)
    valves : u_hx1, u_trim, u_aca (-); flows W_hx1_air, W_acm, W_trim, W_aca, W_ipp_air (kg/s)
    heat : Q_aero (W, into the cockpit)
    entropy generation (W/K) : Sgen_lca_load, Sgen_lca_reservoir, Sgen_acm_compressor,
        Sgen_cooling_turbine, Sgen_ipp_combustor, Sgen_power_turbine, Sgen_cockpit_mixer,
        Sgen_cockpit, Sgen_aca

    Options
    -------
    num_nodes : int
    params : AptmsParameters
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("params", types=AptmsParameters, default=AptmsParameters(),
                             desc="APTMS parameters")

    def setup(self):
        nn = self.options["num_nodes"]
        p = self.options["params"]
        add = self.add_subsystem
        add("setpoints", SetPoints(num_nodes=nn, signals={
            "T_lca_set": (p.lca.T_supply_set, p.lca.T_supply_set, 0.0, 1.0, "K",
                          "LCA PAO supply set point"),
            "T_cockpit_set": (p.cabin.T_cockpit_set, p.cabin.T_cockpit_set, 0.0, 1.0, "K",
                              "cockpit set point"),
            "T_aca_set": (p.aca.T_set_before, p.aca.T_set_after, p.aca.t_step, p.aca.step_width,
                          "K", "ACA set point"),
            "N_ipp_set": (p.ipp.N_set, p.ipp.N_set, 0.0, 1.0, "rpm", "IPP speed set point")}),
            promotes=["*"])
        add("press", AptmsPressures(num_nodes=nn, params=p), promotes=["*"])
        # controllers
        # (feed-forward signals: the IPP's fuel anticipates its shaft load)
        for name, cp, y, ysp, uy, uu, u, ff in (
                ("ctrl_hx1", p.lca.controller, "T_lca_supply", "T_lca_set", "K", None, "u_hx1",
                 None),
                ("ctrl_ipp", p.ipp.controller, "N_ipp", "N_ipp_set", "rpm", "kg/s",
                 "W_fuel_ipp", ("P_ipp_load", "W")),
                ("ctrl_cockpit", p.cabin.cockpit_controller, "T_cockpit", "T_cockpit_set", "K",
                 None, "u_trim", None),
                ("ctrl_aca", p.aca.controller, "T_aca", "T_aca_set", "K", None, "u_aca", None)):
            xi = "xi_" + name.split("_", 1)[1]
            with_ff = [("ff", ff[0])] if ff and cp.Kff != 0.0 else []
            add(name, PIController(num_nodes=nn, params=cp, units_y=uy, units_u=uu,
                                   units_ff=ff[1] if ff else None, state_name=xi),
                promotes_inputs=[("y", y), ("y_set", ysp), ("xi", xi)] + with_ff,
                promotes_outputs=[("u", u), ("xi_rate", f"{xi}_rate"),
                                  ("error", f"{name}_error")])
        add("flows", AptmsFlows(num_nodes=nn, params=p),
            promotes_inputs=["W_cooling_air_other", "T_cooling_air", "P_cooling_air",
                             "W_fuel_ipp"],
            promotes_outputs=["W_cooling_air", "W_bleed_hpc_total", "W_cooling_air_per_engine",
                              "W_bleed_hpc_per_engine", "W_hx1_air", "W_acm", "W_trim",
                              "W_aca", "W_ipp_air"])
        self.connect("u_hx1", "flows.u_hx1")
        self.connect("u_trim", "flows.u_trim")
        self.connect("u_aca", "flows.u_aca")
        # LCA loop
        add("lca_reservoir", LiquidReservoir(num_nodes=nn, fluid="pao", mass=p.lca.pao_mass,
                                             metal_heat_capacity=p.lca.metal_heat_capacity,
                                             state_name="T_lca"),
            promotes_inputs=[("T", "T_lca")],
            promotes_outputs=[("T_rate", "T_lca_rate"), ("Sgen", "Sgen_lca_reservoir")])
        add("lca_load", HeatLoad(num_nodes=nn, medium="pao", loads=("Q_LCA",)),
            promotes_inputs=["Q_LCA", ("T_in", "T_lca_supply")],
            promotes_outputs=[("T_out", "T_lca_return"), ("Sgen", "Sgen_lca_load")])
        self.connect("flows.W_lca_pao", ["lca_reservoir.mdot", "lca_load.mdot", "hx1.mdot_hot"])
        self.connect("T_lca_return", "lca_reservoir.T_in")
        # exchanger ports
        add("hx1", HxPort(num_nodes=nn, T_guess=(284.0, 320.0)),
            promotes_inputs=[("T_cold_in", "T_cooling_air"), ("P_cold_in", "P_cooling_air"),
                             ("T_hot_in", "T_lca"), ("T_out", "hx1_T_out")],
            promotes_outputs=[("T_in", "hx1_T_in"), ("mdot", "hx1_mdot"), ("P_in", "hx1_P_in"),
                              ("T_hot_out", "T_lca_supply")])
        self.connect("W_hx1_air", "hx1.mdot_cold")
        self.connect("flows.P_lca_loop", "hx1.P_hot_in")
        add("hx2", HxPort(num_nodes=nn, with_dP=True, T_guess=(284.0, 354.0)),
            promotes_inputs=[("T_cold_in", "T_cooling_air"), ("P_cold_in", "P_cooling_air"),
                             ("T_hot_in", "T_hpc"), ("P_hot_in", "P_hpc"),
                             ("T_out", "hx2_T_out"), ("dP", "hx2_dP")],
            promotes_outputs=[("T_in", "hx2_T_in"), ("mdot", "hx2_mdot"), ("P_in", "hx2_P_in")])
        self.connect("flows.W_hx2_air", "hx2.mdot_cold")
        self.connect("W_acm", ["hx2.mdot_hot", "compressor.mdot", "hx3.mdot_hot",
                                     "cooling_turbine.mdot"])
        # air cycle
        add("compressor_map", CompressorMap(num_nodes=nn, PR_design=p.air_cycle.PR_design,
                                            N_design=p.air_cycle.N_design),
            promotes_inputs=[("N", "N_ipp")])
        add("compressor", Turbomachine(num_nodes=nn, kind="compressor", medium="air",
                                       efficiency=p.air_cycle.eta_compressor),
            promotes_outputs=[("power", "P_compressor"), ("Sgen", "Sgen_acm_compressor")])
        self.connect("compressor_map.PR", "compressor.PR")
        self.connect("hx2.T_hot_out", "compressor.T_in")
        self.connect("hx2.P_hot_out", "compressor.P_in")
        add("hx3", HxPort(num_nodes=nn, with_dP=True, T_guess=(284.0, 400.0)),
            promotes_inputs=[("T_cold_in", "T_cooling_air"), ("P_cold_in", "P_cooling_air"),
                             ("T_out", "hx3_T_out"), ("dP", "hx3_dP")],
            promotes_outputs=[("T_in", "hx3_T_in"), ("mdot", "hx3_mdot"), ("P_in", "hx3_P_in")])
        self.connect("flows.W_hx3_air", "hx3.mdot_cold")
        self.connect("compressor.T_out", "hx3.T_hot_in")
        self.connect("compressor.P_out", "hx3.P_hot_in")
        add("cooling_turbine", Turbomachine(num_nodes=nn, kind="turbine", medium="air",
                                            efficiency=p.air_cycle.eta_turbine),
            promotes_inputs=[("P_out", "P_supply")],
            promotes_outputs=[("power", "P_cooling_turbine"), ("T_out", "T_turbine_exit"),
                              ("Sgen", "Sgen_cooling_turbine")])
        self.connect("hx3.T_hot_out", "cooling_turbine.T_in")
        self.connect("hx3.P_hot_out", "cooling_turbine.P_in")
        # cockpit and ACA
        add("cockpit_mixer", StreamMixer(num_nodes=nn, medium="air"),
            promotes_inputs=[("T_1", "T_turbine_exit"), ("P_1", "P_supply"), ("T_2", "T_hpc"),
                             ("P_2", "P_hpc"), ("P_out", "P_supply")],
            promotes_outputs=[("T_out", "T_cockpit_supply"), ("Sgen", "Sgen_cockpit_mixer")])
        self.connect("flows.W_cockpit_cold", "cockpit_mixer.mdot_1")
        self.connect("W_trim", "cockpit_mixer.mdot_2")
        add("aero_heating", AeroHeating(num_nodes=nn, area=p.cabin.aero_area,
                                        wall_resistance=p.cabin.aero_wall_resistance,
                                        length=p.cabin.aero_length,
                                        recovery_factor=p.cabin.recovery_factor,
                                        V_floor=p.cabin.V_floor),
            promotes_inputs=["V", "rho", "T_amb", ("T", "T_cockpit")],
            promotes_outputs=["Q_aero"])
        add("cockpit", AirCooledMass(num_nodes=nn, heat_capacity=p.cabin.cockpit_heat_capacity,
                                     effectiveness=p.cabin.effectiveness, has_external=True,
                                     state_name="T_cockpit"),
            promotes_inputs=[("T", "T_cockpit"), ("T_sup", "T_cockpit_supply"),
                             ("Q_load", "Q_cockpit"), ("Q_ext", "Q_aero")],
            promotes_outputs=[("T_rate", "T_cockpit_rate"), ("Sgen", "Sgen_cockpit")])
        self.connect("cockpit_mixer.mdot_out", "cockpit.mdot")
        self.connect("aero_heating.T_rec", "cockpit.T_ext")
        add("aca", AirCooledMass(num_nodes=nn, heat_capacity=p.aca.heat_capacity,
                                 effectiveness=p.cabin.effectiveness, state_name="T_aca"),
            promotes_inputs=[("T", "T_aca"), ("T_sup", "T_turbine_exit"), ("Q_load", "Q_ACA")],
            promotes_outputs=[("T_rate", "T_aca_rate"), ("Sgen", "Sgen_aca"),
                              ("T_exit", "T_aca_exit")])
        self.connect("W_aca", "aca.mdot")
        # IPP
        add("ipp_combustor", IPPCombustor(num_nodes=nn, eta_burner=p.ipp.eta_burner,
                                          dP_frac=p.ipp.dP_burner_frac, cp_gas=p.ipp.cp_gas),
            promotes_inputs=[("T_in", "T_hpc"), ("P_in", "P_hpc"), "T0"],
            promotes_outputs=[("TIT", "ipp_TIT"), ("Sgen", "Sgen_ipp_combustor"),
                              ("Q_fuel", "Q_fuel_ipp")])
        self.connect("W_ipp_air", "ipp_combustor.mdot_air")
        self.connect("W_fuel_ipp", "ipp_combustor.mdot_fuel")
        add("power_turbine", Turbomachine(num_nodes=nn, kind="turbine", medium="combustion_gas",
                                          cp_gas=p.ipp.cp_gas,
                                          efficiency=p.ipp.eta_power_turbine),
            promotes_inputs=[("P_out", "P_ipp_exhaust")],
            promotes_outputs=[("power", "P_power_turbine"), ("Sgen", "Sgen_power_turbine"),
                              ("T_out", "T_ipp_exhaust")])
        self.connect("ipp_TIT", "power_turbine.T_in")
        self.connect("ipp_combustor.P_out", "power_turbine.P_in")
        self.connect("ipp_combustor.mdot_gas", "power_turbine.mdot")
        add("shaft", ShaftDynamics(num_nodes=nn, J=p.ipp.J_eff, P_loss_design=p.ipp.P_loss_design,
                                   N_design=p.air_cycle.N_design,
                                   drivers=("P_cooling_turbine", "P_power_turbine"),
                                   loads=("P_compressor", "P_ipp_load"), state_name="N_ipp"),
            promotes_inputs=[("N", "N_ipp"), "P_cooling_turbine", "P_power_turbine",
                             "P_compressor", "P_ipp_load"],
            promotes_outputs=[("N_rate", "N_ipp_rate"), ("P_loss", "P_shaft_loss"),
                              ("P_net", "P_shaft_net")])
        defaults = {"P_ipp_load": (p.ipp.P_load, "W"), "N_ipp": (p.ipp.N_set, "rpm"),
                    "T_hpc": (354.0, "K"), "P_hpc": (1.1e5, "Pa"), "T_cooling_air": (284.0, "K"),
                    "P_cooling_air": (5.8e4, "Pa"), "T_lca": (p.lca.T_supply_set + 15.0, "K"),
                    "T_cockpit": (p.cabin.T_cockpit_set, "K"), "T_aca": (p.aca.T_set_before, "K"),
                    "T_amb": (288.15, "K")}
        for name, (val, units) in defaults.items():
            self.set_input_defaults(name, val * np.ones(nn), units=units)
