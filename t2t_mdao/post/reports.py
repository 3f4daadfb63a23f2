"""Plots, tables and ``report.html`` of a mission run, rebuilt from its recorder.

Everything here reads the run's ``cases.sql`` (the problem case ``final``) and
``summary.json``, so ``t2t report DIR`` regenerates the same figures without the model.
"""

import html
from pathlib import Path

import numpy as np

from t2t_mdao.errors import UserInputError
from t2t_mdao.output import open_case_reader, read_json_object
from t2t_mdao.post.figures import pyplot

#: Mission plots: file stem -> (title, y label, [(timeseries name, units, label, scale[,
#: column of a 2-D series])]).
MISSION_PLOTS = {
    "altitude": ("Altitude", "altitude, ft", [("h", "ft", "altitude", 1.0)]),
    "mach": ("Mach number", "Mach", [("mach", None, "Mach", 1.0)]),
    "thrust": ("Thrust (installed)", "thrust, kN", [
        ("thrust_required", "kN", "required", 1.0), ("thrust", "kN", "delivered", 1.0),
        ("thrust_max", "kN", "available (max)", 1.0), ("thrust_idle", "kN", "idle", 1.0)]),
    "fuel_flow": ("Fuel flow", "fuel flow, kg/s", [
        ("W_fuel_engines", "kg/s", "engines", 1.0), ("W_fuel_ipp", "kg/s", "IPP", 1.0)]),
    "fuel_used": ("Fuel used", "fuel, kg", [
        ("fuel_used_engine", "kg", "engines", 1.0), ("fuel_used_ipp", "kg", "IPP", 1.0)]),
    # thermal runs (skipped when the series are not recorded)
    "ipp_speed": ("IPP shaft speed", "speed, rpm", [
        ("N_ipp", "rpm", "N", 1.0), ("N_ipp_set", "rpm", "set point", 1.0)]),
    "ipp_tit": ("IPP turbine inlet temperature", "TIT, K", [("ipp_TIT", "K", "TIT", 1.0)]),
    "aptms_temperatures": ("APTMS temperatures and set points", "temperature, K", [
        ("T_lca", "K", "LCA reservoir", 1.0), ("T_lca_supply", "K", "LCA supply", 1.0),
        ("T_lca_set", "K", "LCA set point", 1.0), ("T_aca", "K", "ACA", 1.0),
        ("T_aca_set", "K", "ACA set point", 1.0), ("T_cockpit", "K", "cockpit exit", 1.0),
        ("T_cockpit_set", "K", "cockpit set point", 1.0)]),
    "fuel_temperature": ("Fuel temperatures", "temperature, K", [
        ("T_tank", "K", "tank", 1.0), ("T_fuel_feed", "K", "engine feed", 1.0)]),
    "hx_duty": ("Heat-exchanger duties", "duty, kW", [
        (f"hx{i}_Q", "kW", f"HX {i}", 1.0) for i in "123456"]),
    "hx_outlet_cold": ("Heat-exchanger cold-side outlet temperatures", "temperature, K", [
        (f"hx{i}_T_out", "K", f"HX {i}", 1.0, 0) for i in "123456"]),
    "hx_outlet_hot": ("Heat-exchanger hot-side outlet temperatures", "temperature, K", [
        (f"hx{i}_T_out", "K", f"HX {i}", 1.0, 1) for i in "123456"]),
    # exergy (docs/model.md §8)
    "exergy_destruction_rate": ("Exergy destruction rate by subsystem", "rate, MW",
                                [("Xdot_des_total", "MW", "total (Riggins)", 1.0)]
                                + [(f"Xdot_des_{s}", "MW", s, 1.0)
                                   for s in ("PS", "AVS", "APTMS", "FTMS")]
                                + [("Xdot_des_wake_unmodelled", "MW", "wake/unmodelled", 1.0)]),
    "hx_exergy_destruction": ("Heat-exchanger exergy destruction rate", "rate, kW", [
        (f"hx{i}_Xdot_des", "kW", f"HX {i}", 1.0) for i in "123456"]),
}

#: Subsystem destruction rates of the cumulative plot: (timeseries, label).
EXERGY_SERIES = (("Xdot_des_PS", "PS"), ("Xdot_des_AVS", "AVS"), ("Xdot_des_APTMS", "APTMS"),
                 ("Xdot_des_FTMS", "FTMS"), ("Xdot_des_wake_unmodelled", "wake/unmodelled"))


def phase_names(case):
    """Names of the phases recorded in a case, in mission order."""
    names = set()
    for abs_name in case.outputs.keys():
        parts = abs_name.split(".")
        if (
            len(parts) >= 4
            and parts[0] == "traj"
            and parts[2] == "timeseries"
            and parts[3] == "time"
        ):
            names.add(parts[1])
    return sorted(names)


def timeseries(case, name, units=None, phases=None):
    """A timeseries concatenated over the phases: (time s, values) or None if absent."""
    phases = phases or phase_names(case)
    t, y = [], []
    for ph in phases:
        key = f"traj.{ph}.timeseries.{name}"
        try:
            val = case.get_val(key, units=units) if units else case.get_val(key)
        except KeyError:
            return None
        t.append(case.get_val(f"traj.{ph}.timeseries.time", units="s").ravel())
        y.append(np.asarray(val).reshape(len(t[-1]), -1))
    return np.concatenate(t), np.concatenate(y)


def load_final_case(run_dir):
    """The ``final`` problem case of a run folder's ``cases.sql``."""
    path = Path(run_dir) / "cases.sql"
    what = "the cases.sql of a folder written by `t2t run` or `t2t optimize`"
    reader = open_case_reader(path, what)
    try:
        names = reader.list_cases("problem", out_stream=None)
    except Exception as exc:  # a database with other tables, cut short, ...
        raise UserInputError(f"{path} is not a readable OpenMDAO recorder "
                             f"({' '.join(str(exc).split())}); allowed: {what}") from None
    if "final" not in names:
        raise UserInputError(f"{path}: no 'final' case; the run did not finish")
    return reader.get_case("final")


#: Keys every run's ``summary.json`` has (``t2t report`` and ``t2t compare`` need them), and
#: the type of their values.
SUMMARY_KEYS = {"case": str, "fuel_total_kg": float, "fuel_engine_kg": float,
                "fuel_ipp_kg": float}
#: Tables a summary may hold: each a JSON object (``hx``: of objects, one per exchanger).
SUMMARY_TABLES = ("hx", "max_K", "limits_K", "exergy_destroyed_GJ", "exergy_GJ", "solver",
                  "timing_s")
#: What a run folder's JSON files are, for messages.
SUMMARY_WHAT = "a summary.json written by `t2t run` or `t2t optimize`"
OPTIMIZATION_WHAT = "an optimization.json written by `t2t optimize`"


def load_summary(run_dir):
    """A run folder's ``summary.json``, checked: a JSON object with :data:`SUMMARY_KEYS` of
    their types and :data:`SUMMARY_TABLES` objects (a one-line UserInputError otherwise)."""
    path = Path(run_dir) / "summary.json"
    summary = read_json_object(path, SUMMARY_WHAT, tuple(SUMMARY_KEYS))
    for key, kind in SUMMARY_KEYS.items():
        value = summary[key]
        ok = (isinstance(value, (int, float)) and not isinstance(value, bool)
              if kind is float else isinstance(value, kind))
        if not ok:
            raise UserInputError(f"{path}: {key} = {value!r} is not a {kind.__name__}; "
                                 f"allowed: {SUMMARY_WHAT}")
    for key in SUMMARY_TABLES:
        table = summary.get(key, {})
        if not isinstance(table, dict) or (key == "hx" and not all(
                isinstance(v, dict) for v in table.values())):
            raise UserInputError(f"{path}: {key} is not a JSON object of the expected form; "
                                 f"allowed: {SUMMARY_WHAT}")
    return summary


def _finish(fig, ax, case, phases, out_dir, stem, title, ylabel, legend):
    plt = pyplot()
    bounds = [case.get_val(f"traj.{ph}.timeseries.time", units="s").ravel()[0] for ph in phases]
    for b in bounds[1:]:
        ax.axvline(b, color="0.85", lw=0.6, zorder=0)
    ax.set_xlabel("mission time, s")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.set_xlim(0.0, None)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(Path(out_dir) / f"{stem}.png", dpi=110)
    plt.close(fig)
    return f"{stem}.png"


def plot_mission(case, out_dir, plots=None):
    """Write one PNG per entry of ``plots`` (default :data:`MISSION_PLOTS`, then the exergy
    plots of :func:`plot_exergy`); return the file names."""
    plt = pyplot()
    out_dir = Path(out_dir)
    phases = phase_names(case)
    written = []
    for stem, (title, ylabel, series) in (plots or MISSION_PLOTS).items():
        fig, ax = plt.subplots(figsize=(9, 3.6))
        drawn = False
        for name, units, label, scale, *col in series:
            ts = timeseries(case, name, units, phases)
            if ts is None:
                continue
            t, y = ts
            ax.plot(t, y[:, col[0] if col else 0] * scale, label=label, lw=1.4)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        written.append(_finish(fig, ax, case, phases, out_dir, stem, title, ylabel,
                               len(series) > 1))
    if plots is None:
        written += plot_exergy(case, out_dir, phases)
    return written


def _cumulative(t, y):
    """Running trapezoidal integral (the timeseries repeats the nodes shared by phases)."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])


def plot_exergy(case, out_dir, phases=None):
    """Cumulative exergy destruction by subsystem and the dead-state comparison (PNG names).

    The dead-state plot draws the vehicle's total destruction rate ``T0 S_gen,vehicle`` for
    both dead states of docs/model.md §8: the entropy generation is the run's; only ``T0``
    changes (local ambient or 298.15 K).
    """
    plt = pyplot()
    from t2t_mdao.components.constants import T_STD

    phases = phases or phase_names(case)
    written = []
    fig, ax = plt.subplots(figsize=(9, 3.6))
    drawn = 0
    for name, label in EXERGY_SERIES:
        ts = timeseries(case, name, "W", phases)
        if ts is None:
            continue
        t, y = ts
        ax.plot(t, _cumulative(t, y[:, 0]) / 1e9, label=label, lw=1.4)
        drawn += 1
    if drawn:
        written.append(_finish(fig, ax, case, phases, out_dir, "exergy_cumulative",
                               "Cumulative exergy destruction", "destroyed, GJ", True))
    else:
        plt.close(fig)
    S = timeseries(case, "S_gen_vehicle", "W/K", phases)
    Ta = timeseries(case, "T_amb", "K", phases)
    if S is not None and Ta is not None:
        fig, ax = plt.subplots(figsize=(9, 3.6))
        t, s = S[0], S[1][:, 0]
        ax.plot(t, Ta[1][:, 0] * s / 1e6, lw=1.4, label="dead state: local ambient")
        ax.plot(t, T_STD * s / 1e6, lw=1.4, label=f"dead state: fixed {T_STD} K / 101.325 kPa")
        written.append(_finish(fig, ax, case, phases, out_dir, "exergy_dead_state",
                               "Total exergy destruction rate: dead-state choice",
                               "rate, MW", True))
    return written


def _summary_table(summary):
    rows = []
    for key, val in summary.items():
        if isinstance(val, dict):
            continue
        rows.append(f"<tr><th>{html.escape(key)}</th><td>{html.escape(_fmt(val))}</td></tr>")
    out = [f"<table><caption>Summary</caption>{''.join(rows)}</table>"]
    for key, val in summary.items():
        if isinstance(val, dict) and val and not isinstance(next(iter(val.values())), dict):
            sub = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(_fmt(v))}</td></tr>"
                          for k, v in val.items())
            out.append(f"<table><caption>{html.escape(key)}</caption>{sub}</table>")
    if "hx" in summary:
        # every key any exchanger has (a model may add its own, e.g. the outlet Mach numbers)
        keys = list(dict.fromkeys(k for r in summary["hx"].values() for k in r))
        head = "<tr><th>HX</th>" + "".join(f"<th>{html.escape(k)}</th>" for k in keys) + "</tr>"
        body = "".join(
            "<tr><td>"
            + html.escape(i)
            + "</td>"
            + "".join(f"<td>{html.escape(_fmt(r.get(k, '-')))}</td>" for k in keys)
            + "</tr>"
            for i, r in summary["hx"].items()
        )
        out.append(f"<table><caption>Heat exchangers</caption>{head}{body}</table>")
    return "".join(out)


def _fmt(val):
    if isinstance(val, float):
        return f"{val:.6g}"
    return str(val)


def write_report_html(out_dir, summary, plots, title=None):
    """``report.html``: the summary tables and every plot."""
    out_dir = Path(out_dir)
    style = ("<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
             "margin:1em 0;font-size:12px}td,th{border:1px solid #999;padding:3px 6px;"
             "text-align:left}caption{font-weight:bold;text-align:left}img{max-width:100%}</style>")
    title = title or f"t2t-mdao run: {summary.get('case', out_dir.name)}"
    imgs = "".join(f'<div><img src="{html.escape(p)}" alt="{html.escape(p)}"></div>' for p in plots)
    links = ('<p>Files: <a href="summary.json">summary.json</a>, <a href="n2.html">n2.html</a>, '
             'cases.sql (om.CaseReader)</p>')
    (out_dir / "report.html").write_text(
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"{style}</head><body><h1>{html.escape(title)}</h1>{links}{_summary_table(summary)}"
        f"{imgs}</body></html>\n")


def rebuild_report(run_dir):
    """Regenerate the plots and ``report.html`` of a run folder (``t2t report DIR``)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UserInputError(f"report: '{run_dir}' is not a folder; allowed: a folder written by "
                             f"`t2t run` or `t2t optimize`")
    summary = load_summary(run_dir)
    case = load_final_case(run_dir)
    plots = []
    opt_path = run_dir / "optimization.json"
    if opt_path.is_file() and (run_dir / "driver_cases.sql").is_file():
        # a `t2t optimize` folder: its convergence plot from the driver recorder
        from t2t_mdao.mission.problem import OBJECTIVE_OUTPUTS
        from t2t_mdao.post.convergence import plot_convergence

        opt = read_json_object(opt_path, OPTIMIZATION_WHAT, ("objective", "constraints"))
        if opt["objective"] not in OBJECTIVE_OUTPUTS or not isinstance(opt["constraints"], dict):
            raise UserInputError(f"{opt_path}: objective or constraints malformed; allowed: "
                                 f"{OPTIMIZATION_WHAT}")
        cons = {k: tuple(v) for k, v in opt["constraints"].items()}
        plots.append(plot_convergence(run_dir / "driver_cases.sql", opt["objective"],
                                      OBJECTIVE_OUTPUTS[opt["objective"]], cons, run_dir))
    plots += plot_mission(case, run_dir)
    write_report_html(run_dir, summary, plots)
    return plots
