"""Mission-integrated design optimization of the six exchangers (``t2t optimize``,
docs/model.md §10.2).

Design variables: ``s_cold``, ``s_hot`` and ``L`` of each exchanger (18 values, the
``pre_mission.design`` outputs; the other fin dimensions stay at their per-HX optimum).
Objective: the mission fuel (engines + IPP, kg) or the total vehicle exergy destroyed (GJ,
the Riggins balance of :mod:`t2t_mdao.components.exergy.balance`). Constraints: both
pressure drops of every exchanger in ``[dP_min, dP_max]`` and every mission limit of the
thermal systems (fuel temperatures, IPP TIT and speed) through their smooth mission maxima
(``limits.<name>.max``, a KS aggregate of every node of every phase: conservative by at most
~0.3 K / 1 K / 100 rpm). Derivatives are analytic (adjoint) through the whole transient
mission.

Driver (:mod:`t2t_mdao.studies.drivers`, ``optimize.optimizer`` or ``--optimizer``): by
default ``om.pyOptSparseDriver`` with SNOPT or IPOPT when pyOptSparse has them (they back off
from failed evaluations themselves), otherwise
:class:`~t2t_mdao.studies.drivers.BackOffScipyDriver`, OpenMDAO's SLSQP driver taught to back off
from a failed model evaluation (a phase's Newton solve that does not converge, an exchanger
that cannot be sized): the model returns to its last converged state and the optimizer sees
a penalized objective there, so its line search shortens the step. ``IPOPT`` without
pyOptSparse is :class:`~t2t_mdao.studies.ipopt_driver.IpoptDriver` (cyipopt), which returns
the model to its last converged state and lets IPOPT cut its step back.
"""

import contextlib
import io
import json
import sys
import time
from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.components.hx.osf_correlations import MB_RANGE
from t2t_mdao.config.casefile import validate
from t2t_mdao.config.mission_case import MissionCase, load_mission_case
from t2t_mdao.config.optimize_case import DEFAULT_BOUNDS, OPTIMIZE_SCHEMA
from t2t_mdao.errors import UserInputError
from t2t_mdao.mission.premission import HX_DESIGN_VARIABLES
from t2t_mdao.mission.problem import (
    MISSION_LIMITS,
    OBJECTIVE_OUTPUTS,
    build_mission_problem,
    initialize_mission,
)
from t2t_mdao.mission.thermal import HX_IDS
from t2t_mdao.output import Recorder, RunFolder, ScratchFile, atomic_write_json
from t2t_mdao.post.convergence import max_violation, plot_convergence
from t2t_mdao.studies.drivers import make_optimizer_driver, resolve_optimizer, scipy_result
from t2t_mdao.studies.parallel import deal, gather, mpi_world, staging
from t2t_mdao.studies.run import (
    FloatingPointCounter,
    StepTimer,
    add_problem_recorder,
    finish_run,
    write_run_files,
)

#: Objective scaling (the optimizer sees ~1): the mission's order of magnitude.
OBJECTIVE_REF = {"fuel": 1.0e4, "exergy": 500.0}

#: The default folder of an optimization is ``reports/<case name><OPTIMIZED_SUFFIX>/``, so
#: that ``t2t run`` and ``t2t optimize`` of the same case never replace each other's results.
OPTIMIZED_SUFFIX = "_optimized"


def optimize_settings(case, **overrides):
    """The validated ``[optimize]`` section of a case with command-line overrides applied.

    Bounds left empty take the objective's defaults; returns a dict with ``bounds``
    ``{"s": (lo, hi) mm, "L": (lo, hi) m}`` added.
    """
    where = f"{case.path}: " if case.path is not None else "case: "
    raw = dict(case.data.get("optimize", {}))
    given = {k: v for k, v in overrides.items() if v is not None}
    for key, value in given.items():  # a command-line value is named as the user typed it
        OPTIMIZE_SCHEMA[key].validate(value, f"--{key}")
    raw.update(given)
    opt = validate(OPTIMIZE_SCHEMA, raw, prefix="optimize.", where=where)
    bounds = {}
    for var, field, units in (("s", "s_bounds_mm", "mm"), ("L", "L_bounds_m", "m")):
        vals = opt[field] or list(DEFAULT_BOUNDS[opt["objective"]][var])
        if len(vals) != 2 or not 0.0 < vals[0] < vals[1]:
            raise UserInputError(f"{where}optimize.{field} = {vals} is not allowed; expected "
                                 f"[lower, upper] with 0 < lower < upper ({units})")
        bounds[var] = tuple(vals)
    if not opt["dP_min_Pa"] < opt["dP_max_Pa"]:
        raise UserInputError(f"{where}optimize.dP_min_Pa = {opt['dP_min_Pa']} must be below "
                             f"optimize.dP_max_Pa = {opt['dP_max_Pa']}")
    if not case.data["thermal"]["enabled"]:
        raise UserInputError(f"{where}thermal.enabled = false; allowed: true (the exchangers "
                             f"are designed for the thermal mission)")
    opt["bounds"] = bounds
    return opt


def make_driver(opt, what=None):
    """The optimization driver of the settings: pyOptSparse, the back-off SciPy SLSQP or IPOPT
    through cyipopt (:func:`~t2t_mdao.studies.drivers.make_optimizer_driver`).

    ``what`` names where the optimizer was chosen in the error of one that is not installed
    (``optimize.optimizer = '<name>'`` by default).
    """
    name = opt["optimizer"]
    name = resolve_optimizer(name, what or f"optimize.optimizer = {name!r}")
    return make_optimizer_driver(maxiter=opt["maxiter"], tol=opt["tol"], optimizer=name,
                                 back_off={"max_failures": opt["max_failures"],
                                           "penalty": opt["penalty"]})


def constraint_bounds(prob, opt):
    """Every constraint of the optimization: ``{output: (lower, upper, units)}``."""
    cons = {}
    for i in HX_IDS:
        cons[f"pre_mission.hx{i}.dP"] = (opt["dP_min_Pa"], opt["dP_max_Pa"], "Pa")
    for name, (lo, hi, units) in prob.thermal.path_limits().items():
        if name in MISSION_LIMITS:
            cons[f"limits.{name}.max"] = (lo, hi, units)
    # the engineering physics' fans and outlet Mach numbers (docs/model.md §7.11)
    for name, lim in prob.thermal.mission_limits().items():
        cons[f"limits.{name}.max"] = (None, lim.upper, lim.units)
    if opt["correlation_range"] == "constrain":
        # every exchanger's fin ratios and design-point Re inside the Manglik-Bergles data
        for i in HX_IDS:
            for name, (lo, hi) in MB_RANGE.items():
                cons[f"pre_mission.hx{i}.{name}"] = (lo, hi, None)
    return cons


def build_optimization_problem(case, opt=None):
    """An unconfigured mission problem with the 18 design variables, constraints and objective.

    No driver (see :func:`make_driver`), not set up. ``opt`` is the result of
    :func:`optimize_settings` (the case's ``[optimize]`` section by default).
    """
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    opt = opt or optimize_settings(case)
    prob = build_mission_problem(case, name=f"t2t_optimize_{opt['objective']}_{case.name}")
    final = f"traj.{case.segments[-1].name}.timeseries"
    prob.model.add_subsystem("mission_fuel", om.ExecComp(
        "fuel_total = fuel_engine + fuel_ipp",
        fuel_total={"units": "kg", "desc": "mission fuel, engines + IPP"},
        fuel_engine={"units": "kg", "desc": "engine fuel at the end of the mission"},
        fuel_ipp={"units": "kg", "desc": "IPP fuel at the end of the mission"}))
    for part in ("engine", "ipp"):
        prob.model.connect(f"{final}.fuel_used_{part}", f"mission_fuel.fuel_{part}",
                           src_indices=[-1], flat_src_indices=True)
    for i in HX_IDS:
        for var, units in HX_DESIGN_VARIABLES.items():
            lo, hi = opt["bounds"][var]
            prob.model.add_design_var(f"pre_mission.design.hx{i}_{var}", lower=lo, upper=hi,
                                      units=units)
    for name, (lo, hi, units) in constraint_bounds(prob, opt).items():
        ref = hi if hi else 1.0
        prob.model.add_constraint(name, lower=lo, upper=hi, units=units, ref=ref)
    obj, units, _ = OBJECTIVE_OUTPUTS[opt["objective"]]
    prob.model.add_objective(obj, units=units, ref=OBJECTIVE_REF[opt["objective"]])
    prob.optimization = opt
    return prob


def design_values(prob):
    """The 18 design variables by HX id: s_cold_mm, s_hot_mm, L_m."""
    out = {}
    for i in HX_IDS:
        s = prob.get_val(f"pre_mission.design.hx{i}_s", units="mm")
        out[i] = {"s_cold_mm": float(s[0]), "s_hot_mm": float(s[1]),
                  "L_m": float(prob.get_val(f"pre_mission.design.hx{i}_L", units="m")[0])}
    return out


def center_start(case, opt):
    """A second start: every ``s`` at the centre of its bounds, every ``L`` the longest core
    (up to the centre of its bounds) whose pressure drops stay at 90 % of the limit.

    (The centre of the length bounds itself is no start: at a fixed duty the drops grow
    roughly as L^5, to 10^4-10^7 times the limit there, where the mission cannot be flown.)
    Returns ``{id: {"s": (2,) mm, "L": m}}``.
    """
    from t2t_mdao.mission.premission import HXDesignBank
    from t2t_mdao.mission.problem import hx_inputs

    points, settings, designs = hx_inputs(case)
    (s_lo, s_hi), (L_lo, L_hi) = opt["bounds"]["s"], opt["bounds"]["L"]
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("bank", HXDesignBank(points=points, designs=designs,
                                                  settings=settings))
    prob.setup()
    start = {}
    for i in HX_IDS:
        s_i = 0.5 * (s_lo + s_hi) * np.ones(2)
        prob.set_val(f"bank.design.hx{i}_s", s_i, units="mm")
        L_i = _feasible_length(prob, i, 0.5 * (L_lo + L_hi), (L_lo, L_hi),
                               0.9 * opt["dP_max_Pa"])
        start[i] = {"s": s_i, "L": L_i}
    return start


def individual_start(case, opt):
    """The individually optimized designs, re-sized inside the optimization's bounds.

    A per-HX optimum outside the bounds (the exergy problem's are tighter than the sizing
    study's) is not a start: clipped to the bounds its pressure drops can exceed the limit
    many times over. Those exchangers are sized again for minimum mass over their ``s`` and
    ``L`` within the bounds, with the pressure-drop limits (the per-HX study restricted to
    the mission's design variables; milliseconds per exchanger). Returns
    ``{id: {"s": (2,) mm, "L": m}}`` and the ids that were re-sized.
    """
    from t2t_mdao.mission.premission import HXDesignBank
    from t2t_mdao.mission.problem import hx_inputs

    points, settings, designs = hx_inputs(case)
    (s_lo, s_hi), (L_lo, L_hi) = opt["bounds"]["s"], opt["bounds"]["L"]
    start = {i: {"s": np.array(d["s"], dtype=float), "L": float(d["L"])}
             for i, d in designs.items()}
    outside = [i for i, d in start.items()
               if np.any(d["s"] < s_lo) or np.any(d["s"] > s_hi) or not L_lo <= d["L"] <= L_hi]
    if not outside:
        return start, outside
    # one problem for all of them: the bank is separable, its total mass the objective
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("bank", HXDesignBank(points=points, designs=designs,
                                                  settings=settings))
    for i in outside:
        prob.model.add_design_var(f"bank.design.hx{i}_s", lower=s_lo, upper=s_hi, units="mm")
        prob.model.add_design_var(f"bank.design.hx{i}_L", lower=L_lo, upper=L_hi, units="m")
        prob.model.add_constraint(f"bank.hx{i}.dP", lower=opt["dP_min_Pa"],
                                  upper=opt["dP_max_Pa"], ref=opt["dP_max_Pa"], units="Pa")
    prob.model.add_objective("bank.m_hx_total", units="kg", ref=10.0)
    prob.driver = make_optimizer_driver(maxiter=200, tol=1e-9, optimizer="SLSQP")
    prob.setup()
    feasible = {}
    for i in outside:
        s_i = np.clip(start[i]["s"], s_lo, s_hi)
        prob.set_val(f"bank.design.hx{i}_s", s_i, units="mm")
        L_i = _feasible_length(prob, i, np.clip(start[i]["L"], L_lo, L_hi), (L_lo, L_hi),
                               0.9 * opt["dP_max_Pa"])
        prob.set_val(f"bank.design.hx{i}_L", L_i, units="m")
        feasible[i] = (s_i, L_i)
    try:
        prob.run_driver()
        prob.run_model()
        ok = all(np.all(prob.get_val(f"bank.hx{i}.dP", units="Pa") <= opt["dP_max_Pa"] * (1 + 1e-6))
                 for i in outside)
    except om.AnalysisError:
        ok = False
    if not ok:
        # SLSQP may stall on the steep pressure drops: the feasible lengths are the start
        for i, (s_i, L_i) in feasible.items():
            prob.set_val(f"bank.design.hx{i}_s", s_i, units="mm")
            prob.set_val(f"bank.design.hx{i}_L", L_i, units="m")
        prob.run_model()
    bad = [i for i in outside
           if np.any(prob.get_val(f"bank.hx{i}.dP", units="Pa") > opt["dP_max_Pa"] * (1 + 1e-6))]
    if bad:
        i = bad[0]
        prob.set_val(f"bank.design.hx{i}_s", [s_hi, s_hi], units="mm")
        prob.set_val(f"bank.design.hx{i}_L", L_lo, units="m")
        prob.run_model()
        least = float(np.max(prob.get_val(f"bank.hx{i}.dP", units="Pa")))
        raise UserInputError(
            f"optimize: HX {i} exceeds optimize.dP_max_Pa = {opt['dP_max_Pa']:g} everywhere "
            f"inside the bounds (its smallest drop, at s = {s_hi} mm and L = {L_lo} m, is "
            f"{least:.4g} Pa); allowed: bounds with a feasible design (widen "
            f"optimize.s_bounds_mm or optimize.L_bounds_m)")
    for i in outside:
        start[i] = {"s": prob.get_val(f"bank.design.hx{i}_s", units="mm").copy(),
                    "L": float(prob.get_val(f"bank.design.hx{i}_L", units="m")[0])}
    return start, outside


def _feasible_length(prob, i, L, bounds, dP_target):
    """A core length of HX ``i`` (at its set ``s``) whose larger pressure drop is at most
    ``dP_target``: ``L`` if it is, else the root found by bisection in ``ln L`` (the drop
    rises steeply and monotonically with the length at a fixed duty)."""
    def excess(length):
        prob.set_val(f"bank.design.hx{i}_L", length, units="m")
        prob.run_model()
        return float(np.max(prob.get_val(f"bank.hx{i}.dP", units="Pa"))) - dP_target

    if excess(L) <= 0.0 or excess(bounds[0]) > 0.0:
        return L if excess(L) <= 0.0 else bounds[0]
    lo, hi = np.log(bounds[0]), np.log(L)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if excess(np.exp(mid)) <= 0.0 else (lo, mid)
    return float(np.exp(lo))


def _set_start(prob, start):
    for i, d in start.items():
        prob.set_val(f"pre_mission.design.hx{i}_s", d["s"], units="mm")
        prob.set_val(f"pre_mission.design.hx{i}_L", d["L"], units="m")


def _constraint_values(prob, cons):
    return {name: prob.get_val(name, units=units) for name, (_, _, units) in cons.items()}




def optimize_case(case, objective=None, out=None, start=None, maxiter=None, optimizer=None,
                  verbose=False):
    """Mission-integrated optimization of the exchangers of a case (``t2t optimize``).

    Parameters
    ----------
    case : path-like, dict or MissionCase
        A thermal mission case; its ``[optimize]`` section sets the defaults.
    objective : {'fuel', 'exergy'}, optional
    out : path-like, optional
        Output folder (``reports/<case name>_optimized/`` by default, beside the plain
        run's ``reports/<case name>/``). Replaced only when the optimization ends (converged
        or not); a failure leaves it as it was and writes ``<out>.failed/``
        (:class:`~t2t_mdao.output.RunFolder`).
    start : {'individual', 'center'}, optional
    maxiter : int, optional
    optimizer : {'auto', 'slsqp', 'ipopt', 'snopt'}, optional
        Overrides ``optimize.optimizer`` (any letter case): ``ipopt`` is pyOptSparse's IPOPT
        where pyOptSparse has it, else IPOPT through cyipopt (``pip install
        "t2t-mdao[ipopt]"``).
    verbose : bool

    Returns
    -------
    dict
        The content of ``optimization.json``; the run's ``summary.json`` at the optimum,
        the problem and driver recorders, plots and ``report.html`` are written too.
    """
    timer = StepTimer()
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    what = None
    if optimizer is not None:  # the case field's spelling: 'auto' or upper case
        what = f"--optimizer {optimizer!r}"
        optimizer = "auto" if str(optimizer).lower() == "auto" else str(optimizer).upper()
    opt = optimize_settings(case, objective=objective, start=start, maxiter=maxiter,
                            optimizer=optimizer)
    driver = make_driver(opt, what)  # before anything is built: a missing optimizer is said now
    folder = RunFolder(out, default=f"{case.name}{OPTIMIZED_SUFFIX}", kind="optimize")
    prob = build_optimization_problem(case, opt)
    prob.driver = driver
    obj_name, obj_units, _ = OBJECTIVE_OUTPUTS[opt["objective"]]
    cons = constraint_bounds(prob, opt)
    progress = OptimizationProgress(prob, opt["objective"], cons,
                                    stream=sys.stdout if verbose else None)
    with folder:
        out_dir = folder.path
        with ScratchFile(out_dir / "cases.sql") as scratch, \
                ScratchFile(out_dir / "driver_cases.sql") as driver_sql, \
                FloatingPointCounter() as fp:
            add_problem_recorder(prob, scratch.path)
            prob.driver.add_recorder(Recorder(str(driver_sql.path), record_viewer_data=False,
                                              on_iteration=progress.evaluation,
                                              on_derivatives=progress.gradient))
            # the design, objective, constraints and gradients of every evaluation (the whole
            # mission is in the problem recorder's final case)
            for key in ("record_desvars", "record_objectives", "record_constraints",
                        "record_derivatives"):
                prob.driver.recording_options[key] = True
            prob.driver.recording_options["includes"] = []
            prob.setup(mode="rev")
            prob.final_setup()
            timer.lap("setup")
            if opt["start"] == "center":
                start_designs, resized = center_start(case, opt), []
            else:
                start_designs, resized = individual_start(case, opt)
            _set_start(prob, start_designs)
            initialize_mission(prob, case)
            timer.lap("seeding")
            prob.run_model()
            timer.lap("solve")
            start_solve = timer["solve"]
            initial = float(prob.get_val(obj_name, units=obj_units)[0])
            start_design = design_values(prob)
            if verbose:
                print(f"{case.name}: start {opt['start']}, {opt['objective']} = {initial:.6g} "
                      f"{obj_units} ({timer.total():.1f} s); optimizing", flush=True)
            message = ""
            progress.start()
            try:
                # SciPy's driver prints its own verdict ("Optimization FAILED." ...), which the
                # summary line gives as `message`: the progress lines go to the stream saved above
                with contextlib.redirect_stdout(io.StringIO()):
                    prob.run_driver()
                res = scipy_result(prob.driver)
                message = str(getattr(res, "message", "")) if res is not None else ""
            except om.AnalysisError as exc:
                message = f"stopped: the model could not be evaluated ({exc})"
                if hasattr(prob.driver, "restore_last_good"):
                    prob.driver.restore_last_good()
            timer.lap("solve")
            timer.move(sum(g["seconds"] for g in progress.gradients), "solve", "derivatives")
            message = solve_final_design(prob, message)
            timer.lap("solve")
            final = float(prob.get_val(obj_name, units=obj_units)[0])
            violation = max_violation(_constraint_values(prob, cons), cons)
            # model_evaluations: the missions the driver evaluated, as its recorder saw them
            # (driver.result.model_evals also counts its run of the post-optimization components)
            result = prob.driver.result
            res = scipy_result(prob.driver)
            iterations = int(getattr(res, "nit", result.iter_count)) if res is not None \
                else int(result.iter_count)
            success = (bool(result.success) and violation <= 1e-6
                       and not message.startswith("stopped"))
            summary = finish_run(prob, case, out_dir, timer.total())
        optimization = {
            "objective": opt["objective"], "objective_units": obj_units,
            "initial": initial, "final": final,
            "improvement_percent": 100.0 * (initial - final) / initial,
            "start": opt["start"], "start_design": start_design,
            "start_resized_hx": resized, "design": design_values(prob),
            "bounds": {"s_mm": list(opt["bounds"]["s"]), "L_m": list(opt["bounds"]["L"])},
            "constraints": {name: list(b) for name, b in cons.items()},
            "iterations": iterations, "model_evaluations": len(progress.evaluations),
            "gradient_evaluations": int(result.deriv_evals),
            "model_time_s": float(result.model_time), "gradient_time_s": float(result.deriv_time),
            "start_solve_s": start_solve,
            "failed_evaluations": int(getattr(prob.driver, "failed_evaluations", 0)),
            "success": success, "message": message, "max_constraint_violation": violation,
            "driver": type(prob.driver).__name__,
            "optimizer": prob.driver.options["optimizer"],
            "evaluations": progress.evaluations, "gradients": progress.gradients,
            "floating_point_warnings": int(fp.count),
        }
        # written before the reports (a failing plot leaves the result in <out>.failed/), and
        # again with the reports' time in timing_s
        optimization["wall_s"] = timer.total()
        atomic_write_json(out_dir / "optimization.json", optimization)
        plots = [plot_convergence(out_dir / "driver_cases.sql", opt["objective"],
                                  OBJECTIVE_OUTPUTS[opt["objective"]], cons, out_dir)]
        write_run_files(out_dir, summary, extra_plots=plots, timing=timer)
        optimization["timing_s"] = summary["timing_s"]
        optimization["wall_s"] = timer.total()
        atomic_write_json(out_dir / "optimization.json", optimization)
    if verbose:
        print(timer.line(), flush=True)
    return optimization


def solve_final_design(prob, message=""):
    """Solve the driver's final design once more (the summary's state); return the message.

    From the driver's last state this takes no iteration unless its last evaluation failed.
    Where the final design cannot be solved, the model returns to the driver's last
    converged evaluation (``restore_last_good``) and the message says so (``stopped: ...``:
    not a success); a driver that cannot restore lets the error through.
    """
    try:
        prob.run_model()
    except om.AnalysisError as exc:
        restore = getattr(prob.driver, "restore_last_good", None)
        if restore is None or not restore():
            raise
        return (f"stopped: the final design could not be solved ({exc}); the last converged "
                f"evaluation is reported")
    return message


class OptimizationProgress:
    """Every model evaluation and gradient of an optimization, as the driver's recorder
    reports them: a record each (``evaluations`` and ``gradients`` of optimization.json) and,
    given a ``stream``, one progress line each.

    An evaluation's record: the objective and the largest constraint violation (None where
    the model could not be evaluated: the driver backs off), the Newton iterations,
    line-search back-offs and predictor fallbacks of its phase solves, its wall time and
    whether every phase converged. A gradient ends an optimizer iteration: its line gives
    the iterate's objective and violation, and the gradient's wall time.
    """

    def __init__(self, prob, objective, cons, stream=None):
        self.prob, self.cons, self.stream = prob, cons, stream
        self.objective = objective
        self.obj_name, self.obj_units, _ = OBJECTIVE_OUTPUTS[objective]
        self.evaluations, self.gradients = [], []
        self.start()

    def start(self):
        """Start counting from here (the driver's first evaluation)."""
        self._mark = (time.perf_counter(), self.prob.solve_log.mark())

    def _since_mark(self):
        """Seconds and solver statistics since the last mark; marks anew."""
        t, mark = self._mark
        self.start()
        return time.perf_counter() - t, self.prob.solve_log.since(mark)

    def _point(self):
        obj = float(self.prob.get_val(self.obj_name, units=self.obj_units)[0])
        return obj, max_violation(_constraint_values(self.prob, self.cons), self.cons)

    def _print(self, line):
        if self.stream is not None:
            print(line, file=self.stream, flush=True)

    def evaluation(self):
        seconds, stats = self._since_mark()
        converged = stats["converged"]
        obj, viol = self._point() if converged else (None, None)
        self.evaluations.append({"objective": obj, "max_constraint_violation": viol,
                                 **stats, "seconds": seconds})
        what = (f"{self.objective} {obj:.6g} {self.obj_units}, max violation {viol:.2e}"
                if converged else "not converged: backed off")
        self._print(f"  evaluation {len(self.evaluations)}: {what}, "
                    f"{stats['newton_iterations']} Newton iterations, {seconds:.1f} s")

    def gradient(self):
        seconds, _ = self._since_mark()
        obj, viol = self._point()
        self.gradients.append({"after_evaluation": len(self.evaluations), "seconds": seconds})
        self._print(f"  iteration {len(self.gradients)}: {self.objective} {obj:.6g} "
                    f"{self.obj_units}, max violation {viol:.2e}, gradient {seconds:.1f} s")


def load_optimization(run_dir):
    """The ``optimization.json`` of a ``t2t optimize`` folder."""
    return json.loads((Path(run_dir) / "optimization.json").read_text())


#: The start points of an optimization (``[optimize] start``, ``t2t optimize --start``).
STARTS = OPTIMIZE_SCHEMA["start"].choices
#: Largest constraint violation of a start's optimum that counts as feasible.
FEASIBLE_VIOLATION = 1e-6


def best_start(results):
    """The name of the best of several optimizations of the same problem: the lowest final
    objective among the feasible ones (violation at most :data:`FEASIBLE_VIOLATION`), else
    the least infeasible.

    Parameters
    ----------
    results : dict
        ``{start: optimization.json content}``.
    """
    feasible = {k: r for k, r in results.items()
                if r["max_constraint_violation"] <= FEASIBLE_VIOLATION}
    if feasible:
        return min(feasible, key=lambda k: feasible[k]["final"])
    return min(results, key=lambda k: results[k]["max_constraint_violation"])


def optimize_multistart(case, starts=STARTS, objective=None, out=None, maxiter=None,
                        optimizer=None, verbose=False):
    """The optimization from several start points (``t2t optimize --start individual,center``).

    Each start's optimization is a whole :func:`optimize_case` written to
    ``<out>/starts/<start>/``; the best (:func:`best_start`) is copied to ``<out>`` itself
    (its ``optimization.json``, summary, recorders, plots and report), whose
    ``optimization.json`` adds ``multistart``: every start's final objective, violation,
    success, wall time and rank, and the ``best``. Under MPI (``mpiexec -n N t2t optimize``,
    the ``[mpi]`` extra) the starts are shared among the ranks round-robin
    (:mod:`t2t_mdao.studies.parallel`, as ``t2t doe``); rank 0 writes the result.

    Returns
    -------
    dict or None
        The best start's ``optimization.json`` with ``multistart`` (None on the ranks
        other than 0).
    """
    import shutil

    starts = list(dict.fromkeys(starts))
    unknown = [s for s in starts if s not in STARTS]
    if unknown or not starts:
        raise UserInputError(f"--start {','.join(starts)!r} is not allowed; allowed: one or "
                             f"more of {', '.join(STARTS)}, separated by commas")
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    comm = mpi_world()
    folder = RunFolder(out, default=f"{case.name}{OPTIMIZED_SUFFIX}", kind="optimize")
    with staging(folder, comm) as root:
        mine = {}
        for start in deal(starts, comm):
            t0 = time.perf_counter()
            res = optimize_case(case, objective=objective, out=root / "starts" / start,
                                start=start, maxiter=maxiter, optimizer=optimizer,
                                verbose=verbose)
            mine[start] = {**res, "rank": comm.rank if comm is not None else 0,
                           "multistart_wall_s": time.perf_counter() - t0}
        if comm is not None:
            gathered = gather(comm, mine)
            if comm.rank != 0:
                return None
            mine = {k: r for part in gathered for k, r in part.items()}
        results = {s: mine[s] for s in starts}
        best = best_start(results)
        shutil.copytree(root / "starts" / best, root, dirs_exist_ok=True)
        optimization = dict(results[best])
        for key in ("rank", "multistart_wall_s"):
            optimization.pop(key)
        optimization["multistart"] = {
            "best": best,
            "starts": {s: {"initial": r["initial"], "final": r["final"], "success": r["success"],
                           "max_constraint_violation": r["max_constraint_violation"],
                           "iterations": r["iterations"], "wall_s": r["multistart_wall_s"],
                           "rank": r["rank"]} for s, r in results.items()}}
        atomic_write_json(root / "optimization.json", optimization)
    if verbose:
        lines = [f"  start {s}: {r['final']:.6g} {r['objective_units']}, violation "
                 f"{r['max_constraint_violation']:.2e}" for s, r in results.items()]
        print("\n".join([f"multistart: best start {best}"] + lines), flush=True)
    return optimization
