"""One mission simulation of a case (``t2t run``): summary, recorder, N2, plots, report."""

import time
from pathlib import Path

import numpy as np
import openmdao.api as om

from .mission_case import MissionCase, load_mission_case
from .output import ScratchFile, atomic_write_json, prepare_out_dir
from .problems import build_mission_problem, initialize_mission
from .reports import load_final_case, plot_mission, write_report_html
from .thermal import HX_IDS


def _phase_values(prob, case, name, units=None):
    vals = [prob.get_val(f"traj.{s.name}.timeseries.{name}", units=units) for s in case.segments]
    return np.concatenate([np.asarray(v).reshape(len(v), -1) for v in vals])


def hx_summary(prob, case):
    """Per-HX mass, pressure drops and design variables (the ``hx`` block of summary.json)."""
    from .problems import hx_inputs

    points, _, _ = hx_inputs(case)
    out = {}
    for hx_id, dp in points.items():
        g = f"pre_mission.hx{hx_id}"
        s = prob.get_val(f"pre_mission.design.hx{hx_id}_s", units="mm")
        dP = prob.get_val(f"{g}.dP", units="Pa")
        out[hx_id] = {"name": dp.name, "mass_kg": float(prob.get_val(f"{g}.m_hx", units="kg")[0]),
                      "dP_cold_Pa": float(dP[0]), "dP_hot_Pa": float(dP[1]),
                      "s_cold_mm": float(s[0]), "s_hot_mm": float(s[1]),
                      "L_m": float(prob.get_val(f"pre_mission.design.hx{hx_id}_L", units="m")[0])}
    return out


def thermal_summary(prob, case):
    """Limit temperatures, IPP speed and entropy generation of a thermal run (else empty)."""
    thermal = getattr(prob, "thermal", None)
    if thermal is None:
        return {}

    def peak(name, units):
        return float(np.max(_phase_values(prob, case, name, units)))

    sgen = np.concatenate([_phase_values(prob, case, f"hx{i}_Sgen", "W/K")
                           for i in HX_IDS])
    return {
        "max_K": {"fuel_tank": peak("T_tank", "K"), "fuel_feed": peak("T_fuel_feed", "K"),
                  "LCA": peak("T_lca", "K"), "ACA": peak("T_aca", "K"),
                  "cockpit_exit": peak("T_cockpit", "K"), "IPP_TIT": peak("ipp_TIT", "K")},
        "limits_K": {"fuel": thermal.params.ftms.fuel.T_limit,
                     "IPP_TIT": thermal.params.aptms.ipp.TIT_max},
        "ipp_max_speed_rpm": peak("N_ipp", "rpm"),
        "ipp_speed_limit_rpm": thermal.params.aptms.ipp.N_max,
        "min_entropy_generation_W_per_K": float(np.min(sgen)),
    }


def mission_summary(prob, case, wall_s):
    """The ``summary.json`` of a mission run (INTERFACES.md), from a run problem."""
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
        "fuel_remaining_kg": float(prob.get_val(f"traj.{final}.timeseries.m_fuel", units="kg")[-1, 0]),
        "hx_mass_total_kg": float(prob.get_val("pre_mission.m_hx_total", units="kg")[0]),
        "hx": hx_summary(prob, case),
        **thermal_summary(prob, case),
        "nodes": int(sum(prob.get_val(f"traj.{s.name}.timeseries.time").size for s in case.segments)),
        "wall_s": wall_s,
    }
    return summary


def run_case(case, out=None, engine_builder=None, verbose=False):
    """Fly one mission of a case and write its outputs (the ``t2t run`` command).

    Parameters
    ----------
    case : path-like, dict or MissionCase
    out : path-like, optional
        Output folder (``reports/<case name>/`` by default).
    engine_builder : callable, optional
        Replace the turbofan model (see :class:`~t2t_mdao.mission.T2TMissionODE`).
    verbose : bool
        Print progress.

    Returns
    -------
    dict
        The content of ``summary.json``.
    """
    t0 = time.perf_counter()
    if not isinstance(case, MissionCase):
        case = load_mission_case(case)
    prob = build_mission_problem(case, engine_builder=engine_builder, name=f"t2t_run_{case.name}")
    out_dir = prepare_out_dir(out, default=case.name)
    with ScratchFile(out_dir / "cases.sql") as scratch:
        rec = om.SqliteRecorder(str(scratch.path))
        prob.add_recorder(rec)
        prob.recording_options["includes"] = ["*"]
        prob.recording_options["record_inputs"] = False
        prob.setup()
        initialize_mission(prob, case)
        if verbose:
            print(f"{case.name}: {len(case.segments)} phases set up in "
                  f"{time.perf_counter() - t0:.1f} s; solving", flush=True)
        prob.run_model()
        wall = time.perf_counter() - t0
        prob.record("final")
        om.n2(prob, outfile=str(out_dir / "n2.html"), show_browser=False,
              title=f"t2t-mdao: {case.name}")
        summary = mission_summary(prob, case, wall)
        prob.cleanup()
    atomic_write_json(out_dir / "summary.json", summary)
    plots = plot_mission(load_final_case(out_dir), out_dir)
    write_report_html(out_dir, summary, plots)
    return summary
