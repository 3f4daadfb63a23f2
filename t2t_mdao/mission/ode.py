"""The 12-segment transient mission in dymos with the whole T2T model as the ODE.

One dymos phase per mission segment (GaussLobatto, ``solve_segments='forward'``, a Newton
solver per phase: ``docs/numerics.md`` says why), time prescribed, altitude,
Mach and duty-cycle loads ramping linearly within each segment (built into each phase's
ODE as options), states linked across phases by connection. Static quantities that every
phase needs (vehicle data, the heat-exchanger masses and sizes) are trajectory parameters
fed from a pre-mission group, which is where the heat-exchanger design variables live.
"""

from functools import partial

import dymos as dm
import openmdao.api as om

from t2t_mdao.mission.builders import mission_builders, turbofan_builder
from t2t_mdao.mission.domain import check_phase
from t2t_mdao.mission.solvers import ErrorBackoffLS, FullStep, PhaseNewton, ResolvedNewton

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


class T2TMissionODE(om.Group):
    """The tip-to-tail model at every node of one mission segment.

    The subsystems of :func:`~t2t_mdao.mission.builders.mission_builders`, in order: the
    flight condition (``profile``, ``atmos``, ``dead_state``), the air vehicle (``avs``),
    electrical power (``reps``), the engines (``thrust_split``, ``engine``), the thermal
    subsystems when the ``thermal`` option gives them, the fuel accounting (``fuel``) and the
    exergy bookkeeping (``fuel_exergy``, ``exergy_ps``, ``exergy_aptms``, ``exergy_ftms``,
    ``exergy``). Every coupling between them is made at the end of :meth:`setup`, from the
    table of :func:`ode_couplings`.

    Options
    -------
    num_nodes : int
    segment : Segment
        The segment this phase flies (ramps are built from it).
    case : MissionCase
    engine_builder : callable
        ``engine_builder(num_nodes, case) -> (om.System, promoted outputs)``
        (:class:`~t2t_mdao.mission.builders.PropulsionBuilder` says what it must promote).
        Default: :func:`~t2t_mdao.mission.builders.turbofan_builder`.
    thermal : ThermalSystem or None
    cycle_solver : 'none' or 'newton'
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("segment", desc="the Segment of this phase")
        self.options.declare("case", desc="the MissionCase")
        self.options.declare("engine_builder", default=turbofan_builder,
                             desc="callable building the engine system")
        self.options.declare("thermal", default=None,
                             desc="ThermalSystem adding APTMS, FTMS and the exchangers, or None")
        self.options.declare("cycle_solver", default="none", values=("none", "newton"),
                             desc="solver of the ODE's own algebraic loops: none (a phase's "
                                  "Newton converges them) or newton (the ODE used alone)")

    def setup(self):
        nn = self.options["num_nodes"]
        thermal = self.options["thermal"]
        for builder in mission_builders(self.options["case"], self.options["engine_builder"],
                                        thermal):
            builder.add_to_ode(self, nn, self.options["segment"])
        if thermal is not None and self.options["cycle_solver"] == "newton":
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
            engineering = thermal.physics == "engineering"
            newton = (ResolvedNewton if engineering else om.NewtonSolver)(
                solve_subsystems=True, max_sub_solves=100, maxiter=30, atol=1e-7, rtol=1e-10,
                iprint=-1, err_on_non_converge=True)
            # full (bounded) steps: with the engine's own solver re-converged inside
            # every iteration, a backtracking line search would judge the step on the
            # engine's unconverged residuals and halve every step; the iteration
            # evaluates the model after the step, the step itself need not
            newton.linesearch = FullStep(bound_enforcement="vector")
            if engineering:
                # a fan balance's iterate below its solution can choke an exchanger's flow
                # (ChokedFlowError): back off from such a step instead of failing. The step
                # is judged re-solved: the choke may show only once the exchanger's flow and
                # friction are recomputed, not at their linear extrapolation (a seeded
                # phase's first step, linearized at the previous end's ram pressure, which is
                # computed downstream of the fan balances, drops them to the ram pressure of
                # a climb's upper nodes: tests/mission/test_phase_seeding.py)
                newton.linesearch = ErrorBackoffLS(maxiter=12, retry_on_analysis_error=True,
                                                   bound_enforcement="vector", iprint=-1,
                                                   subsolve_trial=True)
            self.nonlinear_solver = newton
            self.linear_solver = om.DirectSolver()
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

    The states, static parameters and timeseries are those the subsystems' builders declare
    (:func:`~t2t_mdao.mission.builders.mission_builders`).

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
    builders = mission_builders(case, engine_builder, thermal)
    states = {k: v for b in builders for k, v in b.states().items()}
    params = {k: v for b in builders for k, v in b.parameters().items()}
    series = tuple(n for b in builders for n in b.timeseries()) + tuple(timeseries)
    limits = tuple(lim for b in builders for lim in b.domain_limits())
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
        for name, info in states.items():
            phase.add_state(name, rate_source=info["rate_source"], targets=info["targets"],
                            units=info["units"] or "unitless", shape=tuple(info["shape"]),
                            fix_initial=first, ref=info["ref"], defect_ref=info["defect_ref"])
        nested = thermal is not None and sol["ode_solver"] == "newton"
        predictor = ({"sub_solves": sol["predictor_sub_solves"], "atol": sol["predictor_atol"],
                      "maxiter": sol["predictor_maxiter"],
                      "warm_sub_solves": sol["predictor_warm_sub_solves"]}
                     if nested and sol["predictor"] else None)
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
        if limits:
            newton.after_solve = partial(check_phase, segment=seg, limits=limits)
        phase.nonlinear_solver = newton
        phase.linear_solver = om.DirectSolver()
        for name, info in params.items():
            phase.add_parameter(name, units=info["units"], shape=tuple(info["shape"]),
                                opt=False, static_target=True)
        for name in series:
            phase.add_timeseries_output(name, output_name=name.replace(".", "_"))
        traj.add_phase(seg.name, phase)
        names.append(seg.name)
    for name, info in params.items():
        value = {} if info["val"] is None else {"val": info["val"]}
        traj.add_parameter(name, units=info["units"], shape=tuple(info["shape"]), opt=False,
                           static_target=True, **value)
    if len(names) > 1:  # `[mission] segments = 1` flies one phase: nothing to link
        traj.link_phases(names, vars=list(states), connected=True)
    return traj
