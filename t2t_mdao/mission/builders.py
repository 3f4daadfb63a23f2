"""The subsystems of the mission ODE, each a builder (in the spirit of Aviary's
``SubsystemBuilderBase``).

A builder adds its subsystem to the ODE of every phase (:meth:`SubsystemBuilder.add_to_ode`)
and declares what the trajectory needs of it: its states, its static parameters and the
outputs worth recording. :func:`mission_builders` lists them in the order the ODE adds
them; the couplings between them are made in one place, the ODE's table
(:data:`~t2t_mdao.mission.ode.AIRCRAFT_COUPLINGS` and the thermal ones), never by a builder.

==========================  =================================================================
builder                     subsystem (ODE systems)
==========================  =================================================================
:class:`FlightCondition`    prescribed profile, 1976 standard atmosphere, exergy dead state
                            (``profile``, ``atmos``, ``dead_state``)
:class:`AirVehicleBuilder`  air vehicle, AVS (``avs``)
:class:`ElectricalBuilder`  electrical power, REPS and HPEAS loads (``reps``)
:class:`PropulsionBuilder`  the installed engines (``thrust_split``, ``engine``)
``ThermalSystem``           APTMS, FTMS and the six exchangers
                            (:class:`~t2t_mdao.mission.thermal.ThermalSystem`)
:class:`FuelAccounting`     the fuel states (``fuel``)
:class:`ExergyBookkeeping`  fuel exergy, each subsystem's exergy destruction, the vehicle
                            balance (``fuel_exergy``, ``exergy_*``, ``exergy``)
==========================  =================================================================
"""

from dymos.models.atmosphere import USatm1976Comp

from t2t_mdao.components.electrical.power_balance import DUTY_LOADS, ElectricalPowerBalance
from t2t_mdao.components.exergy.balance import SubsystemExergyDestruction, VehicleExergyBalance
from t2t_mdao.components.exergy.dead_state import DeadState
from t2t_mdao.components.exergy.fuel_exergy import FuelExergy
from t2t_mdao.components.propulsion.thrust_split import ThrustSplit
from t2t_mdao.components.vehicle.air_vehicle import AirVehicle
from t2t_mdao.components.vehicle.fuel_consumption import FuelConsumption
from t2t_mdao.components.vehicle.segment_profile import SegmentProfile
from t2t_mdao.mission.domain import DomainLimit


class SubsystemBuilder:
    """One subsystem of the mission ODE: what it adds at every node, what it declares.

    Subclasses implement :meth:`add_to_ode` and override the declarations they have.
    """

    #: Name of the subsystem (messages and docs).
    name = "subsystem"

    def add_to_ode(self, ode, nn, segment):
        """Add the subsystem's systems to ``ode`` (``nn`` nodes of ``segment``), their
        variables promoted under the ODE's names."""
        raise NotImplementedError

    def states(self):
        """Dymos states: ``{name: {"rate_source", "targets", "shape", "units", "ref",
        "defect_ref"}}``, paths relative to the ODE."""
        return {}

    def parameters(self):
        """Static inputs of every node, trajectory parameters: ``{ODE input: {"units",
        "shape", "val", "source"}}``; ``source`` is the problem output feeding it (the
        pre-mission sizing) or None for the fixed value ``val``."""
        return {}

    def timeseries(self):
        """ODE outputs recorded in every phase's timeseries."""
        return ()

    def domain_limits(self):
        """Bounds of the timeseries that every converged phase must respect: a sequence of
        :class:`~t2t_mdao.mission.domain.DomainLimit` (:mod:`t2t_mdao.mission.domain`)."""
        return ()


#: Descriptions of the duty-cycle signals (column names of the duty tables).
DUTY_DESC = {
    "P_elec_W": "REPS electrical load on the generators",
    "Q_LCA_W": "liquid-cooled avionics heat",
    "Q_ACA_W": "air-cooled avionics heat",
    "Q_cockpit_W": "cockpit equipment and crew heat",
    "Q_PTMSC_W": "PTMSC/ICC power-electronics heat",
    "Q_FADEC_W": "FADEC heat (fuel cooled)",
    "P_actuator_W": "HPEAS actuator electrical load",
    "Q_actuator_W": "HPEAS actuator heat",
    "T_hydraulic_K": "hydraulic fluid temperature",
}


def duty_signal_name(column):
    """ODE name of a duty-table column: ``Q_LCA_W`` -> ``Q_LCA``."""
    return column.rsplit("_", 1)[0]


class FlightCondition(SubsystemBuilder):
    """The prescribed flight and the air it is flown in: altitude, Mach and the duty-cycle
    loads ramping linearly over the segment (``profile``), dymos' 1976 US standard atmosphere
    (``atmos``), and the exergy dead state (``dead_state``). Every subsystem reads them."""

    name = "flight condition"

    def __init__(self, case):
        self.case = case

    def add_to_ode(self, ode, nn, segment):
        case = self.case
        signals = {"h": (segment.alt_m[0], segment.alt_m[1], "m", "altitude"),
                   "mach": (segment.mach[0], segment.mach[1], None, "flight Mach number")}
        for col, (y0, y1) in segment.duty.items():
            signals[duty_signal_name(col)] = (y0, y1, case.duty_units[col],
                                              DUTY_DESC.get(col, col))
        ode.add_subsystem("profile", SegmentProfile(num_nodes=nn, duration=segment.duration,
                                                    signals=signals),
                          promotes_outputs=["*"])
        ode.add_subsystem("atmos", USatm1976Comp(num_nodes=nn, h_def="geodetic",
                                                 output_dsos_dh=True),
                          promotes_inputs=["h"],
                          promotes_outputs=[("temp", "T_amb"), ("pres", "P_amb"), "rho", "sos",
                                            "dsos_dh"])
        ode.add_subsystem("dead_state", DeadState(num_nodes=nn,
                                                  mode=case.data["mission"]["dead_state"]),
                          promotes=["*"])

    def timeseries(self):
        return ("h", "mach", "h_rate", "T_amb", "P_amb", "rho")


class AirVehicleBuilder(SubsystemBuilder):
    """The air vehicle (AVS): lift, drag and the thrust the profile requires of the engines,
    with the thermal systems' drag when there are thermal systems."""

    name = "air vehicle"

    def __init__(self, case, systems_drag=False):
        self.case = case
        self.systems_drag = systems_drag

    def add_to_ode(self, ode, nn, segment):
        d = self.case.data
        v = d["vehicle"]
        ode.add_subsystem(
            "avs", AirVehicle(num_nodes=nn, polar=self.case.polar, CL_max=v["CL_max"],
                              mach_floor=v["mach_floor"],
                              acceleration_term=d["mission"]["acceleration_term"],
                              systems_drag=self.systems_drag),
            promotes_inputs=["mach", "mach_rate", "h_rate", "sos", "dsos_dh", "rho", "T_amb",
                             "T0", "m_fuel", "m_empty_payload", "m_hx", "S_ref"]
            + (["drag_systems"] if self.systems_drag else []),
            promotes_outputs=["*"])

    def parameters(self):
        v = self.case.data["vehicle"]
        return {"m_empty_payload": {"units": "kg", "shape": (1,),
                                    "val": v["m_empty_payload_kg"], "source": None},
                "S_ref": {"units": "m**2", "shape": (1,), "val": v["S_ref_m2"], "source": None},
                "m_hx": {"units": "kg", "shape": (1,), "val": 0.0,
                         "source": "pre_mission.m_hx_total"}}

    def timeseries(self):
        return ("V", "q", "gamma", "mass", "CL", "CL_required", "CD", "drag", "thrust_required",
                "Xdot_des_AVS")


class ElectricalBuilder(SubsystemBuilder):
    """Electrical power (REPS): the duty-cycle loads (REPS and HPEAS) and, with the thermal
    systems, their pumps, fans and VCS, supplied by the engines' generators and the IPP's
    starter-generator."""

    name = "electrical power"

    def __init__(self, case, thermal=None):
        self.case = case
        self.thermal = thermal

    def add_to_ode(self, ode, nn, segment):
        d, thermal = self.case.data, self.thermal
        loads = DUTY_LOADS + (thermal.electrical_loads if thermal else ())
        ode.add_subsystem("reps", ElectricalPowerBalance(
            num_nodes=nn, n_engines=d["engine"]["n_engines"],
            efficiency=d["electrical"]["generator_efficiency"],
            ipp_share=thermal.ipp_share if thermal else 0.0, loads=loads,
            ipp_rating=thermal.ipp_rating if thermal else None,
            ipp_loads=thermal.ipp_loads if thermal else DUTY_LOADS),
            promotes=["*"])

    def timeseries(self):
        return ("P_offtake", "Q_generator")


#: Promoted outputs of the engine system: (engine output, ODE name).
ENGINE_OUTPUTS = (("fuel_flow_total", "W_fuel_engines"), ("thrust_total", "thrust"),
                  ("thrust_max_total", "thrust_max"), ("thrust_idle_total", "thrust_idle"),
                  ("thrust_shortfall_total", "thrust_shortfall"), ("oil_heat", "oil_heat"),
                  ("S_gen_installed", "Sgen_engines"),
                  ("exhaust_exergy_installed", "exhaust_exergy_PS"),
                  ("Tt13", "T_fan_exit"), ("Pt13", "P_fan_exit"),
                  ("Tt3", "T_hpc_exit"), ("Pt3", "P_hpc_exit"), ("T4", "T4"), ("TSFC", "TSFC"),
                  ("throttle", "throttle"))


def turbofan_builder(num_nodes, case):
    """The four installed turbofans of a case
    (:class:`~t2t_mdao.components.propulsion.turbofan.Turbofan`).

    Per-engine outputs are promoted as ``engine.<name>``; the installed totals and the
    states the thermal subsystems need are promoted under the names of :data:`ENGINE_OUTPUTS`.
    """
    from t2t_mdao.components.propulsion.turbofan import Turbofan

    e = case.data["engine"]
    comp = Turbofan(num_nodes=num_nodes, n_engines=e["n_engines"], params=e["parameters"] or None)
    return comp, list(ENGINE_OUTPUTS)


class PropulsionBuilder(SubsystemBuilder):
    """The installed engines (PS): the thrust required split over them (``thrust_split``) and
    the engine system of ``engine_builder`` (``engine``).

    ``engine_builder(num_nodes, case) -> (om.System, promoted outputs)`` (default
    :func:`turbofan_builder`): the system takes the promoted inputs T_amb, P_amb, mach,
    thrust_req, W_bleed_fan, W_bleed_hpc, P_offtake (per engine) and T_fuel, and promotes (at
    least) W_fuel_engines, thrust, thrust_max, thrust_idle, thrust_shortfall, Sgen_engines
    and exhaust_exergy_PS (installed totals).
    """

    name = "propulsion"

    def __init__(self, case, engine_builder=turbofan_builder):
        self.case = case
        self.engine_builder = engine_builder

    def add_to_ode(self, ode, nn, segment):
        ode.add_subsystem("thrust_split", ThrustSplit(
            num_nodes=nn, n_engines=self.case.data["engine"]["n_engines"]), promotes=["*"])
        engine, outputs = self.engine_builder(nn, self.case)
        ode.add_subsystem("engine", engine, promotes_inputs=["*"], promotes_outputs=outputs)

    def timeseries(self):
        return tuple(name for _, name in ENGINE_OUTPUTS)


#: The fuel states: name -> (rate source, ODE target, units, ref).
FUEL_STATES = {
    "m_fuel": ("fuel.m_fuel_rate", "m_fuel", "kg", 1.0e4),
    "fuel_used_engine": ("fuel.fuel_used_engine_rate", None, "kg", 1.0e4),
    "fuel_used_ipp": ("fuel.fuel_used_ipp_rate", None, "kg", 1.0e2),
}


class FuelAccounting(SubsystemBuilder):
    """The fuel states: the fuel on board (the vehicle's mass) and the fuel used by the
    engines and the IPP (``fuel``)."""

    name = "fuel"

    def __init__(self, case=None):
        self.case = case

    def add_to_ode(self, ode, nn, segment):
        ode.add_subsystem("fuel", FuelConsumption(num_nodes=nn), promotes_inputs=["*"])

    def states(self):
        return {name: {"rate_source": rate, "targets": [target] if target else [],
                       "shape": (1,), "units": units, "ref": ref, "defect_ref": ref}
                for name, (rate, target, units, ref) in FUEL_STATES.items()}

    def domain_limits(self):
        m0 = (f" = {self.case.data['vehicle']['m_fuel_initial_kg']:g} kg"
              if self.case is not None else "")
        return (DomainLimit("m_fuel", "kg", lo=0.0, what="the fuel on board",
                            remedy=f"the fuel runs out: vehicle.m_fuel_initial_kg{m0} is not "
                                   f"enough for this mission"),)


class ExergyBookkeeping(SubsystemBuilder):
    """The exergy analysis (docs/model.md §8): the fuel's flow exergy (``fuel_exergy``), the
    exergy destruction of the engines (``exergy_ps``) and of the thermal systems (theirs,
    :meth:`~t2t_mdao.mission.thermal.ThermalSystem.add_exergy`), and the vehicle balance
    (``exergy``)."""

    name = "exergy"

    def __init__(self, case, thermal=None):
        self.case = case
        self.thermal = thermal

    def add_to_ode(self, ode, nn, segment):
        m = self.case.data["mission"]
        ode.add_subsystem("fuel_exergy", FuelExergy(num_nodes=nn, model=m["fuel_exergy"],
                                                    surrogate=self.case.fuel_surrogate),
                          promotes=["*"])
        ode.add_subsystem("exergy_ps", SubsystemExergyDestruction(
            num_nodes=nn, name="PS",
            terms={"Sgen_engines": "entropy generation of the engines' components (installed)"}),
            promotes=["*"])
        if self.thermal is not None:
            self.thermal.add_exergy(ode, nn)
        ode.add_subsystem("exergy", VehicleExergyBalance(
            num_nodes=nn, acceleration_term=m["acceleration_term"]), promotes=["*"])

    def timeseries(self):
        return ("T0", "H_star", "H_star_over_LHV", "Xdot_fuel", "P_mech", "S_gen_vehicle",
                "Xdot_des_total", "Xdot_des_wake_unmodelled", "Sgen_PS", "Xdot_des_PS")


def mission_builders(case, engine_builder=turbofan_builder, thermal=None):
    """The builders of a mission ODE, in the order the ODE adds their systems.

    ``thermal`` is the case's :class:`~t2t_mdao.mission.thermal.ThermalSystem`, or None for a
    mission without thermal systems.
    """
    builders = [FlightCondition(case), AirVehicleBuilder(case, systems_drag=thermal is not None),
                ElectricalBuilder(case, thermal), PropulsionBuilder(case, engine_builder)]
    if thermal is not None:
        builders.append(thermal)
    return builders + [FuelAccounting(case), ExergyBookkeeping(case, thermal)]
