"""The thermal subsystems in the mission: APTMS, FTMS and the six heat exchangers.

:class:`ThermalSystem` is a subsystem builder (in the spirit of Aviary's): from a mission
case it knows what it adds at every node of the ODE, which states it has (with their
scaling and whether they start at equilibrium), which static parameters the exchangers read
from the pre-mission sizing, which outputs to record, and which limits can be constrained.

Its couplings with the rest of the aircraft (docs/model.md §6.1, §10.2), made in the ODE's coupling
table (:data:`~t2t_mdao.mission.ode.THERMAL_COUPLINGS`, ``t2t_mdao/mission/ode.py``):

* HPC bleed of the air cycle and the IPP is taken from the engines (costs fuel), through a
  precooler and pressure-regulating valve (``components/thermal/bleed.py``);
* cooling air of HX 1-3 and the VCS condenser is ram air (default) or fan bleed
  (``thermal.cooling_air``), its momentum drag or its bleed costing the engines;
* the exchangers' pressure drops cost fan/pump power, an electrical load;
* the electrical demand (duty cycles, pumps, fans, VCS) is supplied by the engine
  generators and, for ``thermal.ipp_electrical_share`` of the ``thermal.ipp_loads``, by the
  IPP starter-generator, whose shaft load sets the IPP fuel flow (the IPP fuel
  calibration: 80 % of every load, see cases/baseline.toml);
* IPP fuel counts in the mission fuel; engine-bearing heat (one engine's loop, HX 6) and
  the fuel temperature at the engines close the loop with the propulsion model.

Deviation from the original (docs/model.md §6.1, and in the case files): the reference
architecture takes the HX 1-3 cooling air from the fan exit, but this engine's fan pressure
ratio (3.3) puts fan-exit air at 350 K in cruise and 430 K at sea level, while the design
points' cooling-air inlets (270-284 K) are ram-air total temperatures near 20 kft, M 0.7-0.8.
The default is therefore ram air; ``cooling_air = "fan_bleed"`` restores the reference.
"""

from typing import NamedTuple, Optional

import openmdao.api as om

from t2t_mdao.components.constants import SIDES
from t2t_mdao.components.electrical.power_balance import DUTY_LOADS
from t2t_mdao.components.exergy.balance import SubsystemExergyDestruction
from t2t_mdao.components.hx.interface import (
    CORE_STATIC_INPUTS,
    FIN_STATIC_INPUTS,
    STATIC_INPUTS,
    SteadyExchanger,
)
from t2t_mdao.components.hx.lumped import LumpedHX
from t2t_mdao.components.hx.transient import TransientOSFHX
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.components.thermal.aptms import (
    APTMS_ENTROPY_SOURCES,
    AptmsGroup,
    aptms_path_constraints,
    aptms_state_info,
)
from t2t_mdao.components.thermal.bleed import BleedConditioning
from t2t_mdao.components.thermal.ftms import (
    FTMS_ENTROPY_SOURCES,
    FtmsGroup,
    ftms_path_constraints,
    ftms_state_info,
)
from t2t_mdao.components.thermal.parameters import ThermalParameters
from t2t_mdao.components.thermal.systems_power import (
    CoolingAirFan,
    CoolingAirFanBalance,
    PumpingPower,
    SystemsDrag,
)
from t2t_mdao.components.variables import SHARED_VARIABLES
from t2t_mdao.config.sizing_case import SizingSettings
from t2t_mdao.mission.builders import SubsystemBuilder
from t2t_mdao.mission.domain import DomainLimit

HX_IDS = ("1", "2", "3", "4", "5", "6")
#: KS sharpness of the fan pressure ratio's and the outlet Mach numbers' mission maxima
#: (their overestimate is below ln(nodes)/rho, ~0.03 for a mission's ~1,000 nodes).
FAN_PR_SHARPNESS = MACH_SHARPNESS = 200.0
#: Factor on the previous phase's final fan pressures that starts a phase's fan balances.
FAN_SEED_MARGIN = 1.25
APTMS_HX = ("1", "2", "3")
FTMS_HX = ("4", "5", "6")
#: Entropy sources of each thermal subsystem besides its exchangers (promoted ODE outputs).
SUBSYSTEM_SOURCES = {
    "APTMS": {**APTMS_ENTROPY_SOURCES,
              "Sgen_bleed": "HPC bleed conditioning (precooler, PRSOV) for the air cycle and IPP"},
    "FTMS": FTMS_ENTROPY_SOURCES,
}
SUBSYSTEM_HX = {"APTMS": APTMS_HX, "FTMS": FTMS_HX}
#: How each exchanger's streams are driven (PumpingPower, components/thermal/systems_power.py):
#: cooling air dumped overboard (fans make up what ram or fan pressure does not give), liquid loops
#: pumped, the air cycle's bleed air driven by the HPC (its pressure drop is in the cycle).
PUMPING = {"1": ("overboard", "pump"), "2": ("overboard", "none"), "3": ("overboard", "none"),
           "4": ("pump", "pump"), "5": ("overboard", "pump"), "6": ("pump", "pump")}


class MissionLimit(NamedTuple):
    """A mission maximum and its limit: the timeseries (and its column, for a (nn, 2)
    series), units, KS sharpness (1/units), the upper limit, what it is."""

    series: str
    column: Optional[int]
    units: Optional[str]
    rho: float
    upper: float
    what: str


class ThermalSystem(SubsystemBuilder):
    """Builder of the thermal subsystems of a mission case.

    Parameters
    ----------
    case : MissionCase
        With ``case.data['thermal']['enabled']`` true.
    points : dict of DesignPoint
        The exchangers' design points (for their fluids).
    settings : SizingSettings, optional
        The sizing settings of the case's ``[hx] sizing_case`` (their ``fin_efficiency`` and
        ``material`` are the multi-node exchangers' too); the defaults of
        :class:`~t2t_mdao.config.sizing_case.SizingSettings` if omitted.
    """

    def __init__(self, case, points, settings=None):
        t = case.data["thermal"]
        self.case = case
        self.config = t
        self.sizing = settings or SizingSettings()
        # the case's loader (load_mission_case) checked the parameters, their engine count
        # and the models
        self.params = ThermalParameters.from_dict(t["parameters"])
        self.fluids = {i: points[i].fluids for i in HX_IDS}
        default = case.data["hx"]["model"]
        self.models = {i: t["models"].get(i, default) for i in HX_IDS}
        self.ipp_share = t["ipp_electrical_share"]
        # the loads the IPP generator shares: the duty cycles, or every electrical load
        self.ipp_loads = DUTY_LOADS + (self.electrical_loads if t["ipp_loads"] == "all" else ())
        self.ipp_rating = t["ipp_generator_rating_W"]
        self.ram = t["cooling_air"] == "ram"
        #: the exchangers' physics, their sizing case's (docs/model.md §7.11)
        self.physics = self.sizing.physics

    #: electrical loads the thermal systems add to the REPS balance
    electrical_loads = ("P_pump_elec", "P_vcs_elec", "P_hx_pumping")

    # ---- models --------------------------------------------------------------------------
    def _model(self, hx_id, nn):
        # the property fits extrapolate smoothly: inside the phases' Newton solves an iterate
        # may step a few kelvin beyond their range; domain_limits check a converged
        # mission against the ranges
        fl = self.fluids[hx_id]
        if self.models[hx_id] == "original_lumped":
            return LumpedHX(num_nodes=nn, fluids=fl, state_tags=False, check_range=False)
        return TransientOSFHX(num_nodes=nn, n_axial=self.config["n_axial"], fluids=fl,
                              correlation=self.config["correlation"], state_tags=False,
                              check_range=False, material=self.sizing.material,
                              fin_efficiency=self.sizing.fin_efficiency, physics=self.physics,
                              on_choke="raise")

    @property
    def quasi_steady(self):
        return self.config["hx_dynamics"] == "quasi_steady"

    def exchanger(self, hx_id, nn):
        """The exchanger model of one HX for ``nn`` nodes (quasi-steady or with states)."""
        model = self._model(hx_id, nn)
        if not self.quasi_steady:
            return model
        # loose bounds (SteadyExchanger's defaults) only keep iterates physical: bounds at the
        # property fits' range make the line search truncate Newton steps that cross it on the
        # way to the solution (the fits extrapolate smoothly; domain_limits check it)
        return SteadyExchanger(model=model, states=model.state_info(), num_nodes=nn)

    def _probe(self, hx_id):
        """An exchanger model instance (not set up) to query its states and static inputs."""
        return self._model(hx_id, 1)

    # ---- what the builder declares -------------------------------------------------------
    def states(self):
        """Dymos states: ``{name: dict(rate_source, targets, shape, units, ref, defect_ref,
        equilibrium)}``, paths relative to the ODE."""
        out = {}
        for name, info in {**aptms_state_info(self.params.aptms),
                           **ftms_state_info(self.params.ftms)}.items():
            out[name] = dict(info, targets=list(info["targets"]))
        if self.quasi_steady:
            return out
        for i in HX_IDS:
            for local, info in self._probe(i).state_info().items():
                out[f"hx{i}_{local}"] = dict(info, rate_source=f"hx{i}.{info['rate_source']}",
                                             targets=[f"hx{i}_{local}"], equilibrium=True,
                                             tau_s=1.0)
        return out

    def parameters(self):
        """Static exchanger inputs fed from the pre-mission sizing (see
        :meth:`SubsystemBuilder.parameters`)."""
        table = {k: (v[0], v[1]) for k, v in {**STATIC_INPUTS, **FIN_STATIC_INPUTS,
                                              **CORE_STATIC_INPUTS}.items()}
        table["m_hx"] = ((1,), "kg")
        out = {}
        for i in HX_IDS:
            for name in self._probe(i).static_inputs():
                # L and t_f are sizing inputs: their source is the design's IVC
                src = (f"pre_mission.design.hx{i}_{name}" if name in ("L", "t_f")
                       else f"pre_mission.hx{i}.{name}")
                shape, units = table[name]
                out[f"hx{i}_{name}"] = {"units": units, "shape": shape, "val": None,
                                        "source": src}
        return out

    def timeseries(self):
        """ODE outputs recorded in every phase's timeseries."""
        # (states are in the timeseries already)
        names = ["Sgen_APTMS", "Xdot_des_APTMS", "Sgen_FTMS", "Xdot_des_FTMS",
                 "T_lca_supply", "T_lca_set", "T_cockpit_set", "T_cockpit_supply",
                 "T_aca_set", "T_aca_exit", "ipp_TIT", "N_ipp_set", "W_fuel_ipp",
                 "T_fuel_feed", "T_fuel_set", "T_ptmsc_supply", "T_ftms_pao_set",
                 "W_bleed_hpc_total", "W_cooling_air", "P_demand", "P_ipp_load", "drag_systems",
                 "P_pump_elec", "P_vcs_elec", "P_hx_pumping", "Q_vcs", "W_recirc"]
        for i in HX_IDS:
            names += [f"hx{i}.Q", f"hx{i}.T_out", f"hx{i}.dP", f"hx{i}.Sgen", f"hx{i}.Xdot_des"]
            if self.models[i] == "transient_osf":
                names.append(f"hx{i}.mach_out")
            if PUMPING[i][0] == "overboard":
                names.append(f"hx{i}_fan_pr")
        return names

    def domain_limits(self):
        """Every exchanger's outlet temperatures inside their fluids' property fits (the
        components do not check them during the solves: an iterate may step beyond)."""
        limits = []
        for i in HX_IDS:
            for x, name in enumerate(self.fluids[i]):
                fluid = get_fluid(name)
                limits.append(DomainLimit(
                    f"hx{i}_T_out", "K", lo=fluid.T_min, hi=fluid.T_max, column=x,
                    what=f"the HX {i} {('cold', 'hot')[x]}-side ({name}) outlet temperature",
                    remedy=f"outside the {name} property fit; the exchanger design (hx.sizes) "
                           f"or thermal.parameters drive it there"))
                if (self.physics == "engineering" and fluid.is_gas
                        and self.models[i] == "transient_osf"):
                    limits.append(DomainLimit(
                        f"hx{i}_mach_out", None, hi=1.0, column=x,
                        what=f"the HX {i} {SIDES[x]}-side core-outlet Mach number",
                        remedy=f"the {name} flow chokes in the core: a larger free-flow area "
                               f"or a shorter core (hx.sizes)"))
        return limits

    def path_limits(self):
        """Limits usable as path constraints: ``{ODE output: (lower, upper, units)}``."""
        return {**aptms_path_constraints(self.params.aptms),
                **ftms_path_constraints(self.params.ftms)}

    def seeded_outputs(self):
        """How a phase starts its ODE outputs (:func:`~t2t_mdao.mission.initial.
        seed_from_predecessor`): None, at their defaults (the original physics), or all at
        the previous phase's end with the factors ``{path in the ODE: factor}``. The
        engineering physics needs the latter: its compressible drops choke on defaults (a
        cooling flow of the default's size at the default's pressure) at the phase's first
        evaluation, where there is no iterate to back off to; its fan balances start
        :data:`FAN_SEED_MARGIN` above the previous end (a start below the solution can
        choke, one above converges down; where the first step undershoots into a choke, as
        it does at a climb's upper nodes, the ODE's line search backs it off:
        :class:`~t2t_mdao.mission.solvers.ResolvedNewton`)."""
        if self.physics != "engineering":
            return None
        return {f"hx{i}_fan.P_hx": FAN_SEED_MARGIN for i in HX_IDS
                if PUMPING[i][0] == "overboard"}

    def pumping_modes(self, hx_id):
        """How the streams of an exchanger are driven (:data:`PUMPING`); with the engineering
        physics the cooling-air fans' work is adiabatic compression (``'fan'``)."""
        modes = PUMPING[hx_id]
        if self.physics == "engineering":
            modes = tuple("fan" if m == "overboard" else m for m in modes)
        return modes

    def mission_limits(self):
        """Mission maxima this physics adds to the limits of every thermal run
        (:data:`~t2t_mdao.mission.problem.MISSION_LIMITS`): ``{name: MissionLimit}``.

        With the engineering physics (docs/model.md §7.11): the pressure ratio of each
        cooling-air fan, below ``thermal.fan_pressure_ratio_max``, and the core-outlet Mach
        number of each gas side, below the sizing's ``mach_max``. Both are also constraints
        of an optimization. The original physics adds none (its fans are unlimited).
        """
        if self.physics != "engineering":
            return {}
        out = {}
        for i in HX_IDS:
            if PUMPING[i][0] == "overboard":
                out[f"hx{i}_fan_pr"] = MissionLimit(
                    f"hx{i}_fan_pr", None, None, FAN_PR_SHARPNESS,
                    self.config["fan_pressure_ratio_max"],
                    f"HX {i} cooling-air fan pressure ratio")
            if self.models[i] != "transient_osf":
                continue
            for x, fluid in enumerate(self.fluids[i]):
                if get_fluid(fluid).is_gas:
                    out[f"hx{i}_mach_{SIDES[x]}"] = MissionLimit(
                        f"hx{i}_mach_out", x, None, MACH_SHARPNESS, self.sizing.mach_max,
                        f"HX {i} {SIDES[x]}-side core-outlet Mach number")
        return out

    # ---- the ODE -------------------------------------------------------------------------
    def add_to_ode(self, ode, nn, segment=None):
        """Add APTMS, FTMS and the exchangers, each with its fan and pumping power, to a
        mission ODE group.

        Only the exchangers' own ports are connected here (each exchanger to its loop in the
        APTMS or FTMS, its fan and its pumping power); every coupling between subsystems is in
        the ODE's table (:data:`~t2t_mdao.mission.ode.THERMAL_COUPLINGS`).
        """
        p = self.params
        ode.add_subsystem("bleed", BleedConditioning(num_nodes=nn,
                                                     T_max=self.config["bleed_T_max_K"],
                                                     P_max=self.config["bleed_P_max_Pa"]),
                          promotes_inputs=["T_hpc_exit", "P_hpc_exit", "T_amb"],
                          promotes_outputs=["T_bleed", "P_bleed", "Q_precooler", "Sgen_bleed"])
        ode.add_subsystem("aptms", AptmsGroup(num_nodes=nn, params=p.aptms), promotes=["*"])
        ode.add_subsystem("ftms", FtmsGroup(num_nodes=nn, params=p.ftms), promotes=["*"])
        for i in HX_IDS:
            hx = self.exchanger(i, nn)
            states = list(self._probe(i).state_info())
            statics = self._probe(i).static_inputs()
            # states are inputs (dymos states) or, quasi-steady, outputs of the exchanger
            state_io = [(s, f"hx{i}_{s}") for s in states]
            ode.add_subsystem(
                f"hx{i}", hx,
                promotes_inputs=["T0"] + [(s, f"hx{i}_{s}") for s in statics]
                + ([] if self.quasi_steady else state_io),
                promotes_outputs=state_io if self.quasi_steady else [])
            for port in ("T_in", "mdot"):
                ode.connect(f"hx{i}_{port}", f"hx{i}.{port}")
            fan = PUMPING[i][0] == "overboard"
            if fan and self.physics == "engineering":
                # the compressible drop depends on the inlet pressure: a balance, converged
                # with the phase
                ode.add_subsystem(f"hx{i}_fan", CoolingAirFanBalance(num_nodes=nn),
                                  promotes_inputs=["P_amb"])
                ode.connect(f"hx{i}.dP", f"hx{i}_fan.dP")
            elif fan:
                ode.add_subsystem(f"hx{i}_fan", CoolingAirFan(num_nodes=nn),
                                  promotes_inputs=["P_amb"])
                ode.connect(f"hx{i}.dP_P_in", f"hx{i}_fan.dP_P_in")
            if fan:
                ode.connect(f"hx{i}_P_in", f"hx{i}_fan.P_port")
                ode.connect(f"hx{i}_fan.P_hx", f"hx{i}.P_in")
            else:
                ode.connect(f"hx{i}_P_in", f"hx{i}.P_in")
            ode.connect(f"hx{i}.T_out", f"hx{i}_T_out")
            ode.add_subsystem(f"hx{i}_pumping", PumpingPower(
                num_nodes=nn, fluids=tuple(self.fluids[i]), sides=self.pumping_modes(i),
                efficiency=self.config["pumping_efficiency"]),
                promotes_inputs=["P_amb"] if fan else [],
                promotes_outputs=[("fan_pressure_ratio", f"hx{i}_fan_pr")] if fan else [])
            for port in ("T_in", "mdot", "P_in"):
                ode.connect(f"hx{i}_{port}", f"hx{i}_pumping.{port}")
            ode.connect(f"hx{i}.dP", f"hx{i}_pumping.dP")
        for i in ("2", "3"):
            ode.connect(f"hx{i}.dP", f"hx{i}_dP")
        total = ode.add_subsystem("hx_pumping", om.AddSubtractComp())
        pumping = SHARED_VARIABLES["P_hx_pumping"]
        total.add_equation("P_hx_pumping", [f"P_{i}" for i in HX_IDS], vec_size=nn,
                           units=pumping.units, desc=pumping.desc)
        for i in HX_IDS:
            ode.connect(f"hx{i}_pumping.P_pumping", f"hx_pumping.P_{i}")
        ode.promotes("hx_pumping", outputs=["P_hx_pumping"])
        # the thermal systems' drag; ram cooling air adds its momentum drag
        ode.add_subsystem("systems_drag", SystemsDrag(
            num_nodes=nn, ram_flows=("W_cooling_air",) if self.ram else (),
            forces=("F_ram_drag",)), promotes=["*"])

    def add_exergy(self, ode, nn):
        """Entropy generation and exergy destruction of the APTMS and FTMS (docs/model.md §8).

        Each is the sum of its components' entropy generation (:data:`SUBSYSTEM_SOURCES`) and
        its exchangers' (``hx<id>.Sgen``), times the dead-state temperature.
        """
        for name, sources in SUBSYSTEM_SOURCES.items():
            terms = {**sources, **{f"Sgen_hx{i}": f"HX {i}" for i in SUBSYSTEM_HX[name]}}
            sub = f"exergy_{name.lower()}"
            ode.add_subsystem(sub, SubsystemExergyDestruction(num_nodes=nn, name=name, terms=terms),
                              promotes_inputs=["T0"] + list(sources), promotes_outputs=["*"])
            for i in SUBSYSTEM_HX[name]:
                ode.connect(f"hx{i}.Sgen", f"{sub}.Sgen_hx{i}")

    # ---- initial values ------------------------------------------------------------------
    def initial_guess(self):
        """Start values of the states for the equilibrium solve (APTMS/FTMS; HX from ports)."""
        from t2t_mdao.components.thermal.aptms import aptms_initial_guess
        from t2t_mdao.components.thermal.ftms import ftms_initial_guess

        return {**aptms_initial_guess(self.params.aptms), **ftms_initial_guess(self.params.ftms)}
