"""The 12-segment transient mission in dymos with the whole T2T model as the ODE.

One dymos phase per mission segment (GaussLobatto, ``solve_segments='forward'``, a Newton
solver per phase: ``docs/numerics.md`` says why), time prescribed, altitude,
Mach and duty-cycle loads ramping linearly within each segment (built into each phase's
ODE as options), states linked across phases by connection. Static quantities that every
phase needs (vehicle data, the heat-exchanger masses and sizes) are trajectory parameters
fed from a pre-mission group, which is where the heat-exchanger design variables live.
"""

import dymos as dm
import numpy as np
import openmdao.api as om
from dymos.models.atmosphere import USatm1976Comp

from t2t_mdao.components.constants import P_STD, T_STD
from t2t_mdao.components.electrical.power_balance import DUTY_LOADS, ElectricalPowerBalance
from t2t_mdao.components.exergy.balance import SubsystemExergyDestruction, VehicleExergyBalance
from t2t_mdao.components.exergy.fuel_exergy import FuelExergy
from t2t_mdao.components.vehicle.air_vehicle import AirVehicle
from t2t_mdao.components.vehicle.fuel_consumption import FuelConsumption
from t2t_mdao.components.vehicle.segment_profile import SegmentProfile
from t2t_mdao.mission.solvers import ErrorBackoffLS, FullStep, PhaseNewton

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

#: Mission states common to every case: name -> (rate source, target, units, ref).
FUEL_STATES = {
    "m_fuel": ("fuel.m_fuel_rate", "m_fuel", "kg", 1.0e4),
    "fuel_used_engine": ("fuel.fuel_used_engine_rate", None, "kg", 1.0e4),
    "fuel_used_ipp": ("fuel.fuel_used_ipp_rate", None, "kg", 1.0e2),
}


def duty_signal_name(column):
    """ODE name of a duty-table column: ``Q_LCA_W`` -> ``Q_LCA``."""
    return column.rsplit("_", 1)[0]


class DeadState(om.ExplicitComponent):
    """Exergy dead state: local ambient (default) or fixed 298.15 K / 101.325 kPa.

    Inputs
    ------
    T_amb, P_amb : (nn,), K, Pa

    Outputs
    -------
    T0, P0 : (nn,), K, Pa

    Options
    -------
    num_nodes : int
    mode : 'local_ambient' or 'fixed'
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("mode", default="local_ambient", values=("local_ambient", "fixed"),
                             desc="dead-state definition")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("T_amb", val=288.15 * np.ones(nn), units="K", desc="ambient temperature")
        self.add_input("P_amb", val=P_STD * np.ones(nn), units="Pa", desc="ambient pressure")
        self.add_output("T0", val=288.15 * np.ones(nn), units="K", desc="dead-state temperature")
        self.add_output("P0", val=P_STD * np.ones(nn), units="Pa", desc="dead-state pressure")
        if self.options["mode"] == "local_ambient":
            self.declare_partials("T0", "T_amb", rows=ar, cols=ar, val=1.0)
            self.declare_partials("P0", "P_amb", rows=ar, cols=ar, val=1.0)

    def compute(self, inputs, outputs):
        if self.options["mode"] == "local_ambient":
            outputs["T0"] = inputs["T_amb"]
            outputs["P0"] = inputs["P_amb"]
        else:
            outputs["T0"] = T_STD
            outputs["P0"] = P_STD


class ThrustSplit(om.ExplicitComponent):
    """Thrust required of each engine: ``thrust_req = thrust_required / n_engines``.

    Inputs
    ------
    thrust_required : (nn,), N, installed
    Outputs
    -------
    thrust_req : (nn,), N, per engine
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="installed engines")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("thrust_required", val=np.ones(nn), units="N",
                       desc="installed thrust required")
        self.add_output("thrust_req", val=np.ones(nn), units="N", desc="thrust required per engine")
        self.declare_partials("thrust_req", "thrust_required", rows=ar, cols=ar,
                              val=1.0 / self.options["n_engines"])

    def compute(self, inputs, outputs):
        outputs["thrust_req"] = inputs["thrust_required"] / self.options["n_engines"]


#: Promoted outputs of the engine system: (engine output, ODE name).
ENGINE_OUTPUTS = (("fuel_flow_total", "W_fuel_engines"), ("thrust_total", "thrust"),
                  ("thrust_max_total", "thrust_max"), ("thrust_idle_total", "thrust_idle"),
                  ("thrust_shortfall_total", "thrust_shortfall"), ("oil_heat", "oil_heat"),
                  ("S_gen_installed", "Sgen_engines"),
                  ("exhaust_exergy_installed", "exhaust_exergy_PS"),
                  ("Tt13", "T_fan_exit"), ("Pt13", "P_fan_exit"),
                  ("Tt3", "T_hpc_exit"), ("Pt3", "P_hpc_exit"), ("T4", "T4"), ("TSFC", "TSFC"),
                  ("throttle", "throttle"))


#: Every coupling between the ODE's subsystems, read top to bottom: ``(source, target, what
#: flows)``, both promoted names of the ODE. Where the two names are the same, promotion makes
#: the connection; otherwise :class:`T2TMissionODE` connects them. Not listed: the flight
#: condition (``profile``, ``atmos``, ``dead_state``: altitude, Mach, ambient and dead state,
#: promoted to every subsystem), the states and static parameters (dymos feeds them), the
#: exergy bookkeeping (it reads every subsystem's entropy generation), and each exchanger's
#: ports to its loop (``hx<id>_T_in`` ... ``hx<id>_T_out``, inside the thermal builder
#: :meth:`~t2t_mdao.mission.thermal.ThermalSystem.add_to_ode`). ``tests/mission/
#: test_couplings.py`` checks that the set-up ODE has exactly these couplings.
AIRCRAFT_COUPLINGS = (
    ("thrust_required", "thrust_required", "air vehicle -> thrust split: installed thrust the "
                                           "profile needs"),
    ("thrust_req", "thrust_req", "thrust split -> engines: thrust required of each engine"),
    ("P_offtake", "P_offtake", "REPS -> engines: generator shaft power taken from each engine"),
    ("W_fuel_engines", "W_fuel_engines", "engines -> fuel accounting, exergy balance, FTMS: "
                                         "engine fuel flow"),
)

#: ... and those of the thermal subsystems (APTMS, FTMS, the exchangers' fans and pumps).
THERMAL_COUPLINGS = (
    # HPC bleed: the engines' HPC exit air, conditioned (precooler, PRSOV), feeds the air
    # cycle and the IPP; the bleed they draw is taken from the engines
    ("T_hpc_exit", "T_hpc_exit", "engines -> bleed conditioning: HPC exit temperature"),
    ("P_hpc_exit", "P_hpc_exit", "engines -> bleed conditioning: HPC exit pressure"),
    ("W_bleed_hpc_total", "bleed.W_bleed", "APTMS -> bleed conditioning: HPC bleed of the air "
                                           "cycle and the IPP (all engines)"),
    ("T_bleed", "T_hpc", "bleed conditioning -> APTMS: bleed temperature at the air cycle, IPP "
                         "and cockpit mixer"),
    ("P_bleed", "P_hpc", "bleed conditioning -> APTMS: bleed pressure"),
    ("W_bleed_hpc_per_engine", "W_bleed_hpc", "APTMS -> engines: HPC bleed drawn from each "
                                              "engine"),
    # fuel: the engines burn the FTMS's fuel at its feed temperature; the IPP's fuel is drawn
    # through the same system; the engines' bearing heat goes to the fuel-oil loop (HX 6)
    ("T_fuel_feed", "T_fuel", "FTMS -> engines: fuel temperature at the engines"),
    ("oil_heat", "Q_bearing", "engines -> FTMS: bearing heat into the oil loop"),
    ("W_fuel_ipp", "W_fuel_ipp", "APTMS -> FTMS, fuel accounting, exergy balance: IPP fuel "
                                 "flow"),
    # electrical power: the IPP generator carries its share of the load; the generators'
    # heat goes into the fuel; pumps, fans and the VCS are electrical loads
    ("P_ipp_load", "P_ipp_load", "REPS -> APTMS: IPP generator load (sets the IPP fuel flow)"),
    ("Q_generator", "Q_generator", "REPS -> FTMS: generator heat into the fuel"),
    ("P_pump_elec", "P_pump_elec", "FTMS -> REPS: electrical power of the liquid pumps"),
    ("P_vcs_elec", "P_vcs_elec", "FTMS -> REPS: electrical power of the VCS compressor"),
    ("P_hx_pumping", "P_hx_pumping", "exchangers' fans and pumps -> REPS: pumping power"),
    # air vehicle: flight speed in; the cooling and ram air's momentum drag out
    ("V", "V", "air vehicle -> APTMS, FTMS, systems drag: flight speed"),
    ("F_ram_drag", "F_ram_drag", "FTMS -> systems drag: HX 5 ram-air momentum drag"),
    ("drag_systems", "drag_systems", "systems drag -> air vehicle: drag of the thermal "
                                     "systems"),
    ("W_vcs_air", "W_cooling_air_other", "FTMS -> APTMS: VCS condenser air, part of the "
                                         "cooling-air flow"),
)

#: ... and, by ``[thermal] cooling_air``, where the cooling air of HX 1-3 comes from.
COOLING_AIR_COUPLINGS = {
    "ram": (
        ("T_ram", "T_cooling_air", "FTMS ram-air inlet -> APTMS: cooling-air temperature"),
        ("P_ram", "P_cooling_air", "FTMS ram-air inlet -> APTMS: cooling-air pressure"),
        ("W_cooling_air", "W_cooling_air", "APTMS -> systems drag: ram cooling air (momentum "
                                           "drag)"),
    ),
    "fan_bleed": (
        ("T_fan_exit", "T_cooling_air", "engines' fan exit -> APTMS: cooling-air temperature"),
        ("P_fan_exit", "P_cooling_air", "engines' fan exit -> APTMS: cooling-air pressure"),
        ("W_cooling_air_per_engine", "W_bleed_fan", "APTMS -> engines: fan bleed of each "
                                                    "engine"),
    ),
}


def ode_couplings(thermal=None):
    """The couplings of an ODE with or without the thermal subsystems: ``(source, target,
    what flows)`` (:data:`AIRCRAFT_COUPLINGS`, :data:`THERMAL_COUPLINGS`,
    :data:`COOLING_AIR_COUPLINGS`)."""
    if thermal is None:
        return AIRCRAFT_COUPLINGS
    return (AIRCRAFT_COUPLINGS + THERMAL_COUPLINGS
            + COOLING_AIR_COUPLINGS[thermal.config["cooling_air"]])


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


class T2TMissionODE(om.Group):
    """The tip-to-tail model at every node of one mission segment.

    Subsystems: ``profile`` (prescribed altitude, Mach and duty loads), ``atmos`` (dymos'
    1976 US standard atmosphere), ``dead_state``, ``avs`` (air vehicle), ``reps``
    (generator offtake), ``engine`` (turbofans), ``fuel`` (fuel accounting), the exergy
    bookkeeping (``fuel_exergy``, ``exergy_ps``, the thermal systems' ``exergy_aptms`` and
    ``exergy_ftms``, ``exergy``: the vehicle balance); the thermal subsystems join through the
    ``thermal`` option. Every coupling between the subsystems is made at the end of
    :meth:`setup`, from the table of :func:`ode_couplings`.

    Options
    -------
    num_nodes : int
    segment : Segment
        The segment this phase flies (ramps are built from it).
    case : MissionCase
    engine_builder : callable
        ``engine_builder(num_nodes, case) -> (om.System, promoted outputs)``; the system
        takes the promoted inputs T_amb, P_amb, mach, thrust_req, W_bleed_fan, W_bleed_hpc,
        P_offtake (per engine) and T_fuel, and promotes (at least) W_fuel_engines,
        thrust, thrust_max, thrust_idle, thrust_shortfall, Sgen_engines and exhaust_exergy_PS
        (installed totals).
        Default: :func:`turbofan_builder`.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("segment", desc="the Segment of this phase")
        self.options.declare("case", desc="the MissionCase")
        self.options.declare("engine_builder", desc="callable building the engine system")
        self.options.declare("thermal", default=None,
                             desc="ThermalSystem adding APTMS, FTMS and the exchangers, or None")
        self.options.declare("cycle_solver", default="none", values=("none", "newton"),
                             desc="solver of the ODE's own algebraic loops: none (a phase's "
                                  "Newton converges them) or newton (the ODE used alone)")

    def setup(self):
        nn = self.options["num_nodes"]
        seg = self.options["segment"]
        case = self.options["case"]
        d = case.data
        signals = {"h": (seg.alt_m[0], seg.alt_m[1], "m", "altitude"),
                   "mach": (seg.mach[0], seg.mach[1], None, "flight Mach number")}
        for col, (y0, y1) in seg.duty.items():
            signals[duty_signal_name(col)] = (y0, y1, case.duty_units[col], DUTY_DESC.get(col, col))
        self.add_subsystem("profile", SegmentProfile(num_nodes=nn, duration=seg.duration,
                                                     signals=signals),
                           promotes_outputs=["*"])
        self.add_subsystem("atmos", USatm1976Comp(num_nodes=nn, h_def="geodetic",
                                                  output_dsos_dh=True),
                           promotes_inputs=["h"],
                           promotes_outputs=[("temp", "T_amb"), ("pres", "P_amb"), "rho", "sos",
                                             "dsos_dh"])
        self.add_subsystem("dead_state", DeadState(num_nodes=nn, mode=d["mission"]["dead_state"]),
                           promotes=["*"])
        v = d["vehicle"]
        thermal = self.options["thermal"]
        self.add_subsystem("avs", AirVehicle(num_nodes=nn, polar=case.polar, CL_max=v["CL_max"],
                                             mach_floor=v["mach_floor"],
                                             acceleration_term=d["mission"]["acceleration_term"],
                                             systems_drag=thermal is not None),
                           promotes_inputs=["mach", "mach_rate", "h_rate", "sos", "dsos_dh", "rho",
                                            "T_amb", "T0", "m_fuel", "m_empty_payload", "m_hx",
                                            "S_ref"] + (["drag_systems"] if thermal else []),
                           promotes_outputs=["*"])
        n_eng = d["engine"]["n_engines"]
        loads = DUTY_LOADS + (thermal.electrical_loads if thermal else ())
        self.add_subsystem("reps", ElectricalPowerBalance(
            num_nodes=nn, n_engines=n_eng, efficiency=d["electrical"]["generator_efficiency"],
            ipp_share=thermal.ipp_share if thermal else 0.0, loads=loads,
            ipp_rating=thermal.ipp_rating if thermal else None,
            ipp_loads=thermal.ipp_loads if thermal else DUTY_LOADS),
            promotes=["*"])
        self.add_subsystem("thrust_split", ThrustSplit(num_nodes=nn, n_engines=n_eng),
                           promotes=["*"])
        engine, outputs = self.options["engine_builder"](nn, case)
        self.add_subsystem("engine", engine, promotes_inputs=["*"], promotes_outputs=outputs)
        if thermal:
            thermal.add_to_ode(self, nn)
            if self.options["cycle_solver"] == "newton":
                # the thermal systems close loops through the engine (bleed, electrical
                # offtake, fuel temperature, ram drag); in a phase the phase's Newton solve
                # converges them with the states, alone the ODE needs its own
                # every iteration re-solves the subsystems in order (each explicit output
                # computed from its inputs) before the residuals are evaluated. Sub-solves
                # before the first step only (plain Newton steps on every output after it)
                # cost fewer evaluations where the loops are mild but made the phases with
                # hard loops need many more iterations: the integrated case's seg11 at the
                # fuel optimum took 38 phase iterations instead of 7 (the cold solve 188 s
                # instead of 144 s)
                newton = om.NewtonSolver(solve_subsystems=True, max_sub_solves=100, maxiter=30,
                                         atol=1e-7, rtol=1e-10, iprint=-1,
                                         err_on_non_converge=True)
                # full (bounded) steps: with the engine's own solver re-converged inside
                # every iteration, a backtracking line search would judge the step on the
                # engine's unconverged residuals and halve every step; the iteration
                # evaluates the model after the step, the step itself need not
                newton.linesearch = FullStep(bound_enforcement="vector")
                self.nonlinear_solver = newton
                self.linear_solver = om.DirectSolver()
        self.add_subsystem("fuel", FuelConsumption(num_nodes=nn), promotes_inputs=["*"])
        # exergy (docs/model.md §8): fuel exergy, subsystem destruction, the vehicle balance
        self.add_subsystem("fuel_exergy", FuelExergy(
            num_nodes=nn, model=d["mission"]["fuel_exergy"], surrogate=case.fuel_surrogate),
            promotes=["*"])
        self.add_subsystem("exergy_ps", SubsystemExergyDestruction(
            num_nodes=nn, name="PS", terms={"Sgen_engines": "entropy generation of the engines' "
                                                         "components (installed)"}),
            promotes=["*"])
        if thermal:
            thermal.add_exergy(self, nn)
        self.add_subsystem("exergy", VehicleExergyBalance(
            num_nodes=nn, acceleration_term=d["mission"]["acceleration_term"]), promotes=["*"])
        # the couplings between the subsystems, all in one table (same names: by promotion)
        for source, target, _ in ode_couplings(thermal):
            if source != target:
                self.connect(source, target)


def _num_segments(seg, mission):
    return max(mission["min_segments"], int(round(seg.duration / mission["segment_length_s"])))


def segment_transcription(seg, case):
    """The dymos transcription of one mission segment's phase."""
    m = case.data["mission"]
    return dm.GaussLobatto(num_segments=_num_segments(seg, m), order=m["order"],
                           solve_segments="forward")


def phase_grids(case):
    """Grid data of every phase (node positions, segment indices), before any setup."""
    grids = []
    for seg in case.segments:
        tx = segment_transcription(seg, case)
        tx.init_grid()
        grids.append(tx.grid_data)
    return grids


def build_trajectory(case, engine_builder, thermal=None, timeseries=(), log=None):
    """The dymos trajectory of a case: one phase per segment, every state linked.

    Parameters
    ----------
    case : MissionCase
    engine_builder : callable
    thermal : ThermalSystem, optional
        Adds the thermal subsystems, their states and the exchangers' static parameters.
    timeseries : sequence of str
        Extra ODE outputs to add to every phase's timeseries.
    log : SolveLog, optional
        Told of every phase solve (iterations, residual, seconds) and line-search back-off.
    """
    sol = case.data["solver"]
    traj = dm.Trajectory()
    names = []
    for seg in case.segments:
        tx = segment_transcription(seg, case)
        phase = dm.Phase(ode_class=T2TMissionODE, transcription=tx,
                         ode_init_kwargs={"segment": seg, "case": case,
                                          "engine_builder": engine_builder, "thermal": thermal,
                                          "cycle_solver": sol["ode_solver"] if thermal
                                          else "none"})
        phase.set_time_options(fix_initial=True, fix_duration=True, initial_val=seg.t_start,
                               duration_val=seg.duration, units="s",
                               time_phase_targets=["profile.t_phase"],
                               targets=["time"] if thermal else [])
        first = seg.index == 1
        for name, (rate, target, units, ref) in FUEL_STATES.items():
            phase.add_state(name, rate_source=rate, targets=[target] if target else [],
                            units=units, fix_initial=first, ref=ref, defect_ref=ref)
        for name, info in (thermal.states() if thermal else {}).items():
            phase.add_state(name, rate_source=info["rate_source"], targets=info["targets"],
                            units=info["units"] or "unitless", shape=tuple(info["shape"]),
                            fix_initial=first, ref=info["ref"], defect_ref=info["defect_ref"])
        nested = thermal is not None and sol["ode_solver"] == "newton"
        predictor = ({"sub_solves": sol["predictor_sub_solves"], "atol": sol["predictor_atol"],
                      "maxiter": sol["predictor_maxiter"]} if nested and sol["predictor"]
                     else None)
        newton = PhaseNewton(log=log, predictor=predictor, floor_atol=sol["newton_floor_atol"],
                             solve_subsystems=True,
                             max_sub_solves=sol["newton_maxiter"], maxiter=sol["newton_maxiter"],
                             atol=sol["newton_atol"], rtol=sol["newton_rtol"],
                             stall_limit=5, iprint=-1, err_on_non_converge=True)
        if thermal is None:
            newton.linesearch = om.BoundsEnforceLS()
        else:
            # Newton also moves the explicit outputs of the thermal loops: full steps (a
            # backtracking line search rejects good steps here, t2t_mdao/mission/solvers.py), an
            # iterate where a component has no physical answer (a negative flow, a
            # non-positive wall temperature) backed off instead of failing the solve
            newton.linesearch = ErrorBackoffLS(maxiter=12, retry_on_analysis_error=True,
                                               iprint=-1)
            newton.linesearch.log = log
        phase.nonlinear_solver = newton
        phase.linear_solver = om.DirectSolver()
        for name, units in STATIC_PARAMETERS.items():
            phase.add_parameter(name, units=units, opt=False, static_target=True)
        statics = thermal.static_parameters() if thermal else {}
        for name, (_, _, shape, units) in statics.items():
            phase.add_parameter(name, units=units, shape=shape, opt=False, static_target=True)
        extra = tuple(thermal.timeseries()) if thermal else ()
        for name in DEFAULT_TIMESERIES + extra + tuple(timeseries):
            phase.add_timeseries_output(name, output_name=name.replace(".", "_"))
        traj.add_phase(seg.name, phase)
        names.append(seg.name)
    v = case.data["vehicle"]
    traj.add_parameter("m_empty_payload", val=v["m_empty_payload_kg"], units="kg",
                       opt=False, static_target=True)
    traj.add_parameter("S_ref", val=v["S_ref_m2"], units="m**2", opt=False, static_target=True)
    traj.add_parameter("m_hx", val=0.0, units="kg", opt=False, static_target=True)
    for name, (_, _, shape, units) in statics.items():
        traj.add_parameter(name, units=units, shape=shape, opt=False, static_target=True)
    states = list(FUEL_STATES) + list(thermal.states() if thermal else ())
    if len(names) > 1:  # `[mission] segments = 1` flies one phase: nothing to link
        traj.link_phases(names, vars=states, connected=True)
    return traj


#: Static inputs of every phase's ODE, fed from trajectory parameters: name -> units.
STATIC_PARAMETERS = {"m_empty_payload": "kg", "S_ref": "m**2", "m_hx": "kg"}

#: ODE outputs recorded in every phase's timeseries.
DEFAULT_TIMESERIES = (("h", "mach", "h_rate", "T_amb", "P_amb", "rho", "V", "q", "gamma", "mass",
                       "CL", "CL_required", "CD", "drag", "thrust_required", "Xdot_des_AVS",
                       "P_offtake", "Q_generator", "T0", "H_star", "H_star_over_LHV",
                       "Xdot_fuel", "P_mech", "S_gen_vehicle", "Xdot_des_total",
                       "Xdot_des_wake_unmodelled", "Sgen_PS", "Xdot_des_PS")
                      + tuple(n for _, n in ENGINE_OUTPUTS))
