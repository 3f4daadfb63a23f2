"""Builders of unconfigured ``om.Problem`` objects for the mission (no driver, not set up).

Users who want to wire their own driver call :func:`build_mission_problem`, add design
variables/objectives (the HX design variables are ``pre_mission.design.hx<id>_s`` and
``pre_mission.design.hx<id>_L``), then ``setup`` and :func:`initialize_mission`.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.config.casefile import resolve_path
from t2t_mdao.config.mission_case import MissionCase, load_mission_case
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.mission.builders import FUEL_STATES, mission_builders, turbofan_builder
from t2t_mdao.mission.ode import build_trajectory, phase_grids
from t2t_mdao.mission.premission import HXDesignBank, read_hx_sizes
from t2t_mdao.mission.solvers import SolveLog
from t2t_mdao.mission.thermal import HX_IDS, ThermalSystem

#: The mission's objectives, outputs of every problem :func:`build_mission_problem` builds:
#: name -> (problem output, units, description).
OBJECTIVE_OUTPUTS = {"fuel": ("mission_fuel.fuel_total", "kg", "mission fuel, engines + IPP"),
                     "exergy": ("exergy.X_des_total", "GJ", "total vehicle exergy destroyed")}


def _base_dir(case):
    from t2t_mdao.config.data import cases_dir

    return case.path.parent if case.path is not None else cases_dir()


def hx_inputs(case):
    """Design points, sizing settings and per-HX designs of a mission case's exchangers."""
    where = f"{case.path}: " if case.path is not None else "case: "
    h = case.data["hx"]
    base = _base_dir(case)
    sizing_case = resolve_path(h["sizing_case"], base, "hx.sizing_case", where)
    points, _, settings = load_sizing_case(sizing_case)
    sizes = resolve_path(h["sizes"], base, "hx.sizes", where)
    designs = read_hx_sizes(sizes, method=h["sizing_method"], ids=list(points))
    return points, settings, designs


class MissionProblem(om.Problem):
    """An ``om.Problem`` flying one mission case, and what the studies need to know of it.

    Built by :func:`build_mission_problem` (unconfigured: no driver, not set up); an
    ``om.Problem`` in every other respect.

    Attributes
    ----------
    case : MissionCase
        The case the problem flies.
    thermal : ThermalSystem or None
        The builder of the thermal subsystems, None for a mission without them.
    engine_builder : callable
        ``engine_builder(num_nodes, case) -> (system, promoted outputs)``
        (:func:`~t2t_mdao.mission.ode.turbofan_builder` by default).
    solve_log : SolveLog
        Every phase solve and line-search back-off (:mod:`t2t_mdao.mission.solvers`).
    optimization : dict or None
        The ``[optimize]`` settings of an optimization problem
        (:func:`~t2t_mdao.studies.optimize.build_optimization_problem`), else None.
    """

    def __init__(self, case, thermal, engine_builder, name=None):
        super().__init__(name=name, reports=False)
        self.case = case
        self.thermal = thermal
        self.engine_builder = engine_builder
        self.solve_log = SolveLog()
        self.optimization = None


def static_parameters(prob):
    """The static parameters every subsystem of ``prob`` declares (``{ODE input: {"units",
    "shape", "val", "source"}}``, :meth:`~t2t_mdao.mission.builders.SubsystemBuilder.
    parameters`)."""
    return {name: info for b in mission_builders(prob.case, prob.engine_builder, prob.thermal)
            for name, info in b.parameters().items()}


def build_mission_problem(case, engine_builder=None, name=None):
    """An unconfigured :class:`MissionProblem` flying ``case`` (a path, dict or
    :class:`MissionCase`).

    Model: ``pre_mission`` (:class:`~t2t_mdao.mission.premission.HXDesignBank`) then ``traj``
    (:func:`~t2t_mdao.mission.ode.build_trajectory`), the exchanger mass connected to the
    trajectory parameter ``m_hx``.
    """
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    points, settings, designs = hx_inputs(case)
    thermal = (ThermalSystem(case, points, settings) if case.data["thermal"]["enabled"]
               else None)
    prob = MissionProblem(case, thermal, engine_builder or turbofan_builder, name=name)
    prob.model.add_subsystem("pre_mission", HXDesignBank(points=points, designs=designs,
                                                         settings=settings))
    traj = build_trajectory(case, prob.engine_builder, thermal=thermal, log=prob.solve_log)
    prob.model.add_subsystem("traj", traj)
    for pname, info in static_parameters(prob).items():
        if info["source"] is not None:  # fed by the pre-mission sizing
            prob.model.connect(info["source"], f"traj.parameters:{pname}")
    if thermal is not None:
        _add_mission_limits(prob, case)
    _add_exergy_totals(prob, case, thermal)
    return prob


#: Smooth mission maxima of a thermal run (``limits.<name>.max``): timeseries, units and KS
#: sharpness (1/units; the overestimate is below ln(nodes)/rho, ~0.3 K, ~1 K, ~100 rpm).
MISSION_LIMITS = {"T_fuel_feed": ("K", 20.0), "T_tank": ("K", 20.0), "T_lca": ("K", 20.0),
                  "ipp_TIT": ("K", 5.0), "N_ipp": ("rpm", 0.05)}


def _add_mission_limits(prob, case):
    """``limits.<name>.max``: :data:`MISSION_LIMITS` and the thermal physics' own
    (:meth:`~t2t_mdao.mission.thermal.ThermalSystem.mission_limits`: one column of a
    two-sided series, e.g. an exchanger's cold-side outlet Mach number)."""
    from t2t_mdao.components.mission_aggregates import MissionMaximum

    limits = prob.model.add_subsystem("limits", om.Group())
    sizes = [g.num_nodes for g in phase_grids(case)]
    series = {name: (name, None, units, rho, name) for name, (units, rho) in MISSION_LIMITS.items()}
    series.update({name: (lim.series, lim.column, lim.units, lim.rho, lim.what)
                   for name, lim in prob.thermal.mission_limits().items()})
    for name, (ts, column, units, rho, what) in series.items():
        limits.add_subsystem(name, MissionMaximum(sizes=sizes, units=units, rho=rho, desc=what))
        for k, seg in enumerate(case.segments):
            kw = {} if column is None else {"src_indices": om.slicer[:, column:column + 1]}
            prob.model.connect(f"traj.{seg.name}.timeseries.{ts}", f"limits.{name}.x_{k}", **kw)


#: Mission totals of the exergy analysis (``exergy.<name>``, J): timeseries and description.
EXERGY_TOTALS = {
    "X_fuel": ("Xdot_fuel", "fuel exergy flow"),
    "W_mech": ("P_mech", "mechanical power"),
    "X_des_total": ("Xdot_des_total", "total exergy destruction rate"),
    "X_des_PS": ("Xdot_des_PS", "PS exergy destruction rate"),
    "X_des_AVS": ("Xdot_des_AVS", "AVS exergy destruction rate"),
    "X_des_wake_unmodelled": ("Xdot_des_wake_unmodelled", "wake and unmodelled destruction rate"),
    "X_exhaust_PS": ("exhaust_exergy_PS", "engines' exhaust flow exergy"),
}
#: ... and those of the thermal subsystems.
THERMAL_EXERGY_TOTALS = {
    "X_des_APTMS": ("Xdot_des_APTMS", "APTMS exergy destruction rate"),
    "X_des_FTMS": ("Xdot_des_FTMS", "FTMS exergy destruction rate"),
    **{f"X_des_hx{i}": (f"hx{i}_Xdot_des", f"HX {i} exergy destruction rate") for i in HX_IDS},
}


def _add_exergy_totals(prob, case, thermal):
    """Mission integrals of the exergy rates (``exergy.<name>``, J; docs/model.md §8)."""
    from t2t_mdao.components.mission_aggregates import MissionIntegral, segment_weights

    totals = {**EXERGY_TOTALS, **(THERMAL_EXERGY_TOTALS if thermal is not None else {})}
    weights = [segment_weights(g.node_ptau, g.segment_indices, seg.duration)
               for g, seg in zip(phase_grids(case), case.segments)]
    prob.model.add_subsystem("exergy", MissionIntegral(
        weights=weights, quantities={k: ("W", "J", desc) for k, (_, desc) in totals.items()}))
    for name, (series, _) in totals.items():
        for k, seg in enumerate(case.segments):
            prob.model.connect(f"traj.{seg.name}.timeseries.{series}", f"exergy.{name}_{k}")


#: Fuel burn rate of the initial guess, kg/s (the mission's average).
GUESS_BURN_RATE = 1.45


def isa_temperature(h):
    """ISA temperature at geometric altitude ``h`` (m) below 20 km (the initial tank state)."""
    return 288.15 - 0.0065 * min(h, 11000.0)


def initialize_mission(prob, case=None, verbose=False):
    """Initial values after ``setup``: every state's guess, the first phase's initial state.

    Fuel states follow a burn guess (the first phase's value is the fixed initial fuel). With
    the thermal subsystems, their states are set to the quasi-steady solution at every node
    (:mod:`t2t_mdao.mission.initial`): the fuel tank at ambient temperature, everything else at
    equilibrium with the flight condition.
    """
    case = case or prob.case
    traj = prob.model.traj
    m0 = case.data["vehicle"]["m_fuel_initial_kg"]
    for seg in case.segments:
        phase = getattr(traj.phases, seg.name)
        t = np.array([seg.t_start, seg.t_start + seg.duration])
        guess = {"m_fuel": m0 - GUESS_BURN_RATE * t, "fuel_used_engine": GUESS_BURN_RATE * t,
                 "fuel_used_ipp": 0.0 * t}
        for name in FUEL_STATES:
            phase.set_state_val(name, guess[name], time_vals=t)
    if prob.thermal is not None:
        _initialize_thermal(prob, case, prob.thermal, verbose)


def _thermal_start(prob, case, thermal):
    """Static ODE inputs, start guesses of the states and collocation node times."""
    prob.final_setup()
    prob.model.pre_mission.run_solve_nonlinear()
    v = case.data["vehicle"]
    static = {name: info["val"] if info["source"] is None
              else prob.get_val(info["source"], units=info["units"])
              for name, info in static_parameters(prob).items()}
    T_tank0 = thermal.config["T_tank_initial_K"] or isa_temperature(case.segments[0].alt_m[0])
    x0 = {"m_fuel": v["m_fuel_initial_kg"], "fuel_used_engine": 0.0, "fuel_used_ipp": 0.0,
          "T_tank": T_tank0}
    x0.update(thermal.initial_guess())
    for name in thermal.states():
        if name.startswith("hx"):
            x0[name] = T_tank0
    traj = prob.model.traj
    node_times = {}
    for seg in case.segments:
        ptau = getattr(traj.phases, seg.name).options["transcription"].grid_data.node_ptau
        node_times[seg.name] = np.unique(0.5 * (ptau + 1.0) * seg.duration)
    return static, x0, node_times


def simulate_bdf(prob, case=None):
    """Independent re-integration of a thermal mission with SciPy's stiff BDF method.

    From the same settled initial state, with exact Jacobians (:mod:`t2t_mdao.mission.initial`).
    Returns ``{segment name: (times since the segment start, {state: values})}`` at the
    collocation nodes of each phase. Minutes for the 12 segments.
    """
    from t2t_mdao.mission.initial import initial_states

    case = case or prob.case
    thermal = prob.thermal
    static, x0, node_times = _thermal_start(prob, case, thermal)
    sol = initial_states(case, thermal, prob.engine_builder, static, x0, node_times, march=True)
    return {seg.name: (node_times[seg.name], sol[seg.name]) for seg in case.segments}


def _initialize_thermal(prob, case, thermal, verbose):
    """Seed the states: the first phase at the model's settled steady state of the mission
    start, every later phase, just before it is solved, at the converged end of the phase
    before it (:func:`~t2t_mdao.mission.initial.seed_from_predecessor`); the fuel states follow the
    burn guess of :func:`initialize_mission`."""
    from functools import partial

    from t2t_mdao.mission.initial import initial_states, seed_from_predecessor

    static, x0, node_times = _thermal_start(prob, case, thermal)
    traj = prob.model.traj
    first = case.segments[0]
    sol = initial_states(case, thermal, prob.engine_builder, static, x0, node_times,
                         verbose=verbose)
    phase = getattr(traj.phases, first.name)
    times = first.t_start + node_times[first.name]
    for name, val in sol[first.name].items():
        phase.set_state_val(name, val, time_vals=times)
    for prev, seg in zip(case.segments, case.segments[1:]):
        newton = getattr(traj.phases, seg.name).nonlinear_solver
        newton.before_solve = partial(seed_from_predecessor, prob, seg.name, prev.name,
                                      list(thermal.states()), thermal.seeded_outputs())
