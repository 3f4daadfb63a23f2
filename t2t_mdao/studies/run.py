"""One mission simulation of a case (``t2t run``): summary, recorder, N2, plots, report."""

import time
from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import SIDES
from t2t_mdao.components.hx.osf_correlations import MB_RANGE, correlation_range_flags
from t2t_mdao.config.mission_case import MissionCase, load_mission_case
from t2t_mdao.mission.problem import build_mission_problem, initialize_mission
from t2t_mdao.mission.thermal import HX_IDS
from t2t_mdao.output import Recorder, RunFolder, ScratchFile, atomic_write_json
from t2t_mdao.post.reports import load_final_case, plot_mission, write_report_html
from t2t_mdao.post.results import CASE_FILE


def _phase_values(prob, case, name, units=None):
    vals = [prob.get_val(f"traj.{s.name}.timeseries.{name}", units=units) for s in case.segments]
    return np.concatenate([np.asarray(v).reshape(len(v), -1) for v in vals])


def hx_summary(prob, case):
    """Per-HX mass, pressure drops and design variables (the ``hx`` block of summary.json)."""
    from t2t_mdao.mission.problem import hx_inputs

    points, _, _ = hx_inputs(case)
    series = prob.thermal.timeseries() if prob.thermal is not None else ()
    out = {}
    for hx_id, dp in points.items():
        g = f"pre_mission.hx{hx_id}"
        s = prob.get_val(f"pre_mission.design.hx{hx_id}_s", units="mm")
        dP = prob.get_val(f"{g}.dP", units="Pa")
        out[hx_id] = {"name": dp.name, "mass_kg": float(prob.get_val(f"{g}.m_hx", units="kg")[0]),
                      "dP_cold_Pa": float(dP[0]), "dP_hot_Pa": float(dP[1]),
                      "s_cold_mm": float(s[0]), "s_hot_mm": float(s[1]),
                      "L_m": float(prob.get_val(f"pre_mission.design.hx{hx_id}_L", units="m")[0])}
        # what of the design lies outside the Manglik-Bergles data (fin ratios and the
        # design-point Reynolds numbers), e.g. ["cold alpha", "hot Re"]
        flags = correlation_range_flags({n: prob.get_val(f"{g}.{n}") for n in MB_RANGE})
        out[hx_id]["outside_correlation_range"] = [
            f"{side} {n}" for n, inside in flags.items() for x, side in enumerate(SIDES)
            if not inside[x]]
        if f"hx{hx_id}.mach_out" in series:
            # the highest core-outlet Mach number of each side over the mission (0 for a
            # liquid; 1 or more: that side could not pass its flow there)
            mach = _phase_values(prob, case, f"hx{hx_id}_mach_out")
            out[hx_id]["mach_out_max_cold"] = float(np.max(mach[:, 0]))
            out[hx_id]["mach_out_max_hot"] = float(np.max(mach[:, 1]))
        if f"hx{hx_id}_fan_pr" in series:
            # the highest pressure ratio its cooling-air fan needed (1: ram pressure sufficed)
            out[hx_id]["fan_pressure_ratio_max"] = float(
                np.max(_phase_values(prob, case, f"hx{hx_id}_fan_pr")))
    return out


def thermal_summary(prob, case):
    """Limit temperatures, IPP speed and entropy generation of a thermal run (else empty)."""
    thermal = prob.thermal
    if thermal is None:
        return {}

    def peak(name, units):
        return float(np.max(_phase_values(prob, case, name, units)))

    return {
        "max_K": {"fuel_tank": peak("T_tank", "K"), "fuel_feed": peak("T_fuel_feed", "K"),
                  "LCA": peak("T_lca", "K"), "ACA": peak("T_aca", "K"),
                  "cockpit_exit": peak("T_cockpit", "K"), "IPP_TIT": peak("ipp_TIT", "K")},
        "limits_K": {"fuel": thermal.params.ftms.fuel.T_limit,
                     "IPP_TIT": thermal.params.aptms.ipp.TIT_max},
        "ipp_max_speed_rpm": peak("N_ipp", "rpm"),
        "ipp_speed_limit_rpm": thermal.params.aptms.ipp.N_max,
        # the engineering physics' limits of the fans and outlet Mach numbers
        **({"fan_pressure_ratio_limit": thermal.config["fan_pressure_ratio_max"],
            "mach_out_limit": thermal.sizing.mach_max}
           if thermal.physics == "engineering" else {}),
    }


def exergy_summary(prob, case):
    """Exergy destroyed by subsystem (GJ), shares, fuel exergy and entropy-generation minima.

    ``exergy_destroyed_GJ`` are the mission integrals of :func:`~t2t_mdao.mission.problem.
    build_mission_problem`'s ``exergy`` group; ``min_entropy_generation_W_per_K`` is the
    smallest rate of any subsystem, exchanger or of the wake at any node (>= 0: second law).
    """
    thermal = prob.thermal is not None

    def gj(name):
        return float(prob.get_val(f"exergy.{name}", units="GJ")[0])

    subsystems = ("PS", "AVS") + (("APTMS", "FTMS") if thermal else ())
    destroyed = {"total": gj("X_des_total")}
    destroyed.update({sub: gj(f"X_des_{sub}") if sub in subsystems else 0.0
                      for sub in ("PS", "AVS", "APTMS", "FTMS")})
    destroyed["wake_unmodelled"] = gj("X_des_wake_unmodelled")
    T0 = _phase_values(prob, case, "T0", "K")
    rates = {sub: _phase_values(prob, case, f"Xdot_des_{sub}", "W") / T0 for sub in subsystems}
    rates["wake_unmodelled"] = _phase_values(prob, case, "Xdot_des_wake_unmodelled", "W") / T0
    if thermal:
        rates.update({f"HX{i}": _phase_values(prob, case, f"hx{i}_Sgen", "W/K") for i in HX_IDS})
    minima = {k: float(np.min(v)) for k, v in rates.items()}
    ratio = _phase_values(prob, case, "H_star_over_LHV")
    m = case.data["mission"]
    return {
        "exergy_destroyed_GJ": destroyed,
        "exergy_share_of_total": {k: v / destroyed["total"] for k, v in destroyed.items()
                                  if k != "total"},
        "exergy_GJ": {"fuel_in": gj("X_fuel"), "mechanical_work": gj("W_mech"),
                      "PS_exhaust_flow_engine_frame": gj("X_exhaust_PS"),
                      **({f"HX{i}_destroyed": gj(f"X_des_hx{i}") for i in HX_IDS} if thermal
                         else {})},
        "fuel_exergy": {"model": m["fuel_exergy"], "H_star_over_LHV_min": float(np.min(ratio)),
                        "H_star_over_LHV_max": float(np.max(ratio))},
        "dead_state": m["dead_state"],
        "min_entropy_generation_W_per_K": min(minima.values()),
        "min_entropy_generation_by_subsystem_W_per_K": minima,
    }


def mission_summary(prob, case, wall_s):
    """The ``summary.json`` of a mission run (its fields: README, `t2t run`), from a run problem."""
    final = case.segments[-1].name
    engine = float(prob.get_val(f"traj.{final}.timeseries.fuel_used_engine", units="kg")[-1, 0])
    ipp = float(prob.get_val(f"traj.{final}.timeseries.fuel_used_ipp", units="kg")[-1, 0])
    summary = {
        "case": case.name,
        "hx_model": case.data["hx"]["model"],
        "mission_duration_s": float(case.duration),
        "fuel_total_kg": engine + ipp,
        "fuel_engine_kg": engine,
        "fuel_ipp_kg": ipp,
        "thrust_shortfall_max_N": float(np.max(_phase_values(prob, case, "thrust_shortfall", "N"))),
        "fuel_remaining_kg": float(
            prob.get_val(f"traj.{final}.timeseries.m_fuel", units="kg")[-1, 0]
        ),
        "hx_mass_total_kg": float(prob.get_val("pre_mission.m_hx_total", units="kg")[0]),
        "hx": hx_summary(prob, case),
        **thermal_summary(prob, case),
        **exergy_summary(prob, case),
        "nodes": int(
            sum(prob.get_val(f"traj.{s.name}.timeseries.time").size for s in case.segments)
        ),
        "wall_s": wall_s,
    }
    return summary


def run_case(case, out=None, engine_builder=None, verbose=False):
    """Fly one mission of a case and write its outputs (the ``t2t run`` command).

    Parameters
    ----------
    case : path-like, dict or MissionCase
    out : path-like, optional
        Output folder (``reports/<case name>/`` by default). It is replaced only when the
        run succeeds; a failed run leaves it as it was and writes ``<out>.failed/``
        (:class:`~t2t_mdao.output.RunFolder`).
    engine_builder : callable, optional
        Replace the turbofan model (see :class:`~t2t_mdao.mission.ode.T2TMissionODE`).
    verbose : bool
        Print progress.

    Returns
    -------
    dict
        The content of ``summary.json``.
    """
    timer = StepTimer()
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    folder = RunFolder(out, default=case.name, kind="run")
    prob = build_mission_problem(case, engine_builder=engine_builder, name=f"t2t_run_{case.name}")
    prob.solve_log.verbose = verbose
    with folder, ScratchFile(folder.path / "cases.sql") as scratch:
        add_problem_recorder(prob, scratch.path)
        fp = solve_mission(prob, case, timer, verbose=verbose)
        summary = finish_run(prob, case, folder.path, timer.total())
        timer.lap("reports")
        scratch.finish()
        summary = write_run_files(folder.path, summary, solver=solver_summary(prob, fp.count),
                                  timing=timer)
    if verbose:
        print(timer.line(), flush=True)
    return summary


def solve_mission(prob, case, timer, verbose=False):
    """Set up, seed and solve a mission problem, charging ``timer`` (a :class:`StepTimer`)
    the ``setup``, ``seeding`` and ``solve`` steps; returns the :class:`FloatingPointCounter`
    of the seeding and the solve."""
    prob.setup()
    prob.final_setup()
    timer.lap("setup")
    with FloatingPointCounter() as fp:
        initialize_mission(prob, case)
        timer.lap("seeding")
        if verbose:
            print(f"{case.name}: {len(case.segments)} phases set up in "
                  f"{timer['setup']:.1f} s, seeded in {timer['seeding']:.1f} s; solving",
                  flush=True)
        prob.run_model()
    timer.lap("solve")
    return fp


def solver_summary(prob, floating_point_warnings):
    """The ``solver`` block of summary.json: every phase solve, Newton iterations,
    line-search back-offs and the NumPy floating-point warnings of trial points (counted,
    not printed)."""
    return {**prob.solve_log.summary(),
            "floating_point_warnings": int(floating_point_warnings)}


#: The steps of ``timing_s`` (summary.json), always present (0 where a run has none).
TIMING_STEPS = ("setup", "seeding", "solve", "derivatives", "reports")


class StepTimer:
    """Wall time of the consecutive steps of a run (``timing_s`` in summary.json)."""

    def __init__(self):
        self._t0 = self._last = time.perf_counter()
        self.steps = dict.fromkeys(TIMING_STEPS, 0.0)

    def lap(self, step):
        """Charge the time since the last lap to ``step`` (accumulating)."""
        now = time.perf_counter()
        self.steps[step] = self.steps.get(step, 0.0) + now - self._last
        self._last = now

    def move(self, seconds, source, target):
        """Charge ``seconds`` of step ``source`` to step ``target`` instead."""
        self.steps[source] -= seconds
        self.steps[target] = self.steps.get(target, 0.0) + seconds

    def __getitem__(self, step):
        return self.steps.get(step, 0.0)

    def total(self):
        return time.perf_counter() - self._t0

    def as_dict(self):
        return {**{k: round(v, 3) for k, v in self.steps.items()}, "total": round(self.total(), 3)}

    def line(self):
        return "timing: " + ", ".join(f"{k} {v:.1f} s" for k, v in self.as_dict().items())


class FloatingPointCounter:
    """Count NumPy floating-point warnings (overflow, invalid, division by zero) instead of
    printing them: a Newton trial point outside a fit's domain raises them harmlessly."""

    def __init__(self):
        self.count = 0

    def _call(self, kind, flag):
        self.count += 1

    def __enter__(self):
        self._state = np.errstate(all="call")
        self._old_call = np.seterrcall(self._call)
        self._state.__enter__()
        return self

    def __exit__(self, *exc):
        self._state.__exit__(*exc)
        np.seterrcall(self._old_call)
        return False


def add_problem_recorder(prob, path):
    """Record every output of the problem's final case (``prob.record('final')``)."""
    # the N2 is written once, as n2.html (finish_run): the recorder does not store its data
    prob.add_recorder(Recorder(str(path), record_viewer_data=False))
    prob.recording_options["includes"] = ["*"]
    prob.recording_options["record_inputs"] = False


def finish_run(prob, case, out_dir, wall):
    """Record the ``final`` case, write the N2 and the case as run (``case.json``: its
    validated sections, for :func:`~t2t_mdao.post.results.load_run`) and return the
    summary (recorder still open)."""
    prob.record("final")
    atomic_write_json(Path(out_dir) / CASE_FILE, case.data)
    om.n2(prob, outfile=str(Path(out_dir) / "n2.html"), show_browser=False,
          title=f"t2t-mdao: {case.name}")
    summary = mission_summary(prob, case, wall)
    prob.cleanup()
    return summary


def write_run_files(out_dir, summary, extra_plots=(), solver=None, timing=None):
    """``summary.json``, the plots and ``report.html`` of a finished run; returns the summary.

    ``solver`` (:func:`solver_summary`) and ``timing`` (a :class:`StepTimer`, charged the
    plots and report too) are added to the summary when given.
    """
    if solver is not None:
        summary["solver"] = solver
    out_dir = Path(out_dir)
    plots = list(extra_plots) + plot_mission(load_final_case(out_dir), out_dir)
    if timing is not None:
        timing.lap("reports")
        summary["timing_s"] = timing.as_dict()
    atomic_write_json(out_dir / "summary.json", summary)
    write_report_html(out_dir, summary, plots)
    return summary
