"""Plots, tables and ``report.html`` of a mission run, rebuilt from its recorder.

Everything here reads the run's ``cases.sql`` (the problem case ``final``) and
``summary.json``, so ``t2t report DIR`` regenerates the same figures without the model.
"""

import html
from pathlib import Path
from typing import NamedTuple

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
    """Cumulative exergy destruction by subsystem, the bar charts of
    :func:`plot_exergy_destroyed` and the dead-state comparison (PNG names).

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
    written += plot_exergy_destroyed(case, out_dir)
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


#: Stems of the plots report.html places outside its plot groups: the bar charts of
#: :func:`plot_exergy_destroyed` (headline) and an optimization's convergence.
HEADLINE_PLOT, CONVERGENCE_PLOT = "exergy_destroyed", "convergence"
#: Bars of :func:`plot_exergy_destroyed`: (mission total of the ``exergy`` group, label).
EXERGY_BARS = (("X_des_PS", "PS (propulsion)"), ("X_des_AVS", "AVS (airframe)"),
               ("X_des_APTMS", "APTMS"), ("X_des_FTMS", "FTMS"),
               ("X_des_wake_unmodelled", "wake/unmodelled"))


def _total(case, name, units):
    try:
        return float(np.asarray(case.get_val(f"exergy.{name}", units=units)).ravel()[0])
    except KeyError:
        return None


def plot_exergy_destroyed(case, out_dir):
    """``exergy_destroyed.png``: bar charts of the exergy destroyed over the mission (GJ), by
    subsystem and, in a thermal run, by exchanger (the ``exergy`` group's mission totals,
    docs/model.md §8); returns ``[file name]``, or ``[]`` when the case has no totals."""
    plt = pyplot()
    subs = [(label, _total(case, name, "GJ")) for name, label in EXERGY_BARS]
    subs = [(label, v) for label, v in subs if v is not None]
    if not subs:
        return []
    hxs = [(f"HX {i}", _total(case, f"X_des_hx{i}", "GJ")) for i in "123456"]
    hxs = [(label, v) for label, v in hxs if v is not None]
    panels = [(subs, "by subsystem", "GJ")] + ([(hxs, "by heat exchanger", "GJ")] if hxs else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(9, 3.6), squeeze=False)
    for ax, (bars, title, units) in zip(axes[0], panels):
        labels = [b[0] for b in bars][::-1]
        vals = np.array([b[1] for b in bars][::-1])
        ax.barh(labels, vals, color="C0" if title == "by subsystem" else "C1")
        for y, v in enumerate(vals):
            ax.annotate(f"{v:.3g}", (v, y), xytext=(3, 0), textcoords="offset points",
                        va="center", fontsize=8)
        ax.set_xlim(0.0, max(float(vals.max()), 1e-12) * 1.2)
        ax.set_xlabel(f"exergy destroyed, {units}")
        ax.set_title(f"Exergy destroyed {title}")
        ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(Path(out_dir) / f"{HEADLINE_PLOT}.png", dpi=110)
    plt.close(fig)
    return [f"{HEADLINE_PLOT}.png"]


# ------------------------------------------------------------------------------------------
# report.html
# ------------------------------------------------------------------------------------------
#: The report's plot groups, in page order: (title, ((file stem, caption), ...)). Plots of
#: other stems go to a last group; ``convergence`` to the optimization section and
#: ``exergy_destroyed`` to the headline.
PLOT_GROUPS = (
    ("Mission profile", (
        ("altitude", "Altitude of the flight path. The thin grey lines in every mission plot "
                     "are the phase boundaries."),
        ("mach", "Flight Mach number."),
        ("thrust", "Installed thrust: required by the flight path, delivered, and the "
                   "engines' maximum and idle at the flight condition. Where the requirement "
                   "exceeds the maximum the engines deliver their maximum and the shortfall "
                   "is reported (headline)."),
    )),
    ("Fuel", (
        ("fuel_flow", "Fuel flow of the four engines and of the IPP."),
        ("fuel_used", "Fuel used since take-off, engines and IPP."),
    )),
    ("Integrated power package (IPP)", (
        ("ipp_speed", "IPP shaft speed and its set point."),
        ("ipp_tit", "IPP turbine inlet temperature (limit in the headline)."),
    )),
    ("Thermal management (APTMS, FTMS)", (
        ("aptms_temperatures", "APTMS loop temperatures and their set points: the liquid "
                               "(LCA) and air (ACA) cooling loops and the cockpit exit."),
        ("fuel_temperature", "Fuel temperatures in the tank and at the engine feed (limit in "
                             "the headline)."),
    )),
    ("Heat exchangers", (
        ("hx_duty", "Heat duty of each exchanger."),
        ("hx_outlet_cold", "Cold-side outlet temperature of each exchanger."),
        ("hx_outlet_hot", "Hot-side outlet temperature of each exchanger."),
        ("hx_exergy_destruction", "Exergy destruction rate of each exchanger."),
    )),
    ("Exergy", (
        ("exergy_destruction_rate", "Exergy destruction rate of the vehicle (Riggins "
                                    "balance) and of each subsystem (docs/model.md §8)."),
        ("exergy_cumulative", "Exergy destroyed since take-off by subsystem (the mission "
                              "integrals of the headline's bar chart)."),
        ("exergy_dead_state", "Total exergy destruction rate for both dead states: the "
                              "entropy generation is the run's, only T0 changes."),
    )),
)

#: Units of a summary or case-file key from its suffix (longest first), as OpenMDAO's unit
#: strings (the DOE declares its responses with them); ``_max``/``_min`` are dropped before
#: the look-up (``ipp_max_speed_rpm``, ``H_star_over_LHV_min``).
KEY_UNITS = (("_W_per_K", "W/K"), ("_percent", "percent"), ("_GJ", "GJ"), ("_MJ", "MJ"),
             ("_kPa", "kPa"), ("_Pa", "Pa"), ("_rpm", "rpm"), ("_kg", "kg"), ("_kW", "kW"),
             ("_MW", "MW"), ("_mm", "mm"), ("_m2", "m**2"), ("_kN", "kN"), ("_K", "K"),
             ("_s", "s"), ("_N", "N"), ("_W", "W"), ("_m", "m"))
#: How a page writes the units of :data:`KEY_UNITS` that are not plain text.
SHOWN_UNITS = {"percent": "%", "m**2": "m²"}
#: Keys without a unit suffix whose values are fractions.
FRACTION_KEYS = ("exergy_share_of_total",)

#: The limits of the headline: (label, summary path of the mission maximum, summary path
#: of the limit or None, units, timeseries of the 'where').
LIMITS = (
    ("Fuel tank temperature", ("max_K", "fuel_tank"), ("limits_K", "fuel"), "K", "T_tank"),
    ("Engine fuel-feed temperature", ("max_K", "fuel_feed"), ("limits_K", "fuel"), "K",
     "T_fuel_feed"),
    ("IPP turbine inlet temperature", ("max_K", "IPP_TIT"), ("limits_K", "IPP_TIT"), "K",
     "ipp_TIT"),
    ("IPP shaft speed", ("ipp_max_speed_rpm",), ("ipp_speed_limit_rpm",), "rpm", "N_ipp"),
    ("LCA reservoir temperature", ("max_K", "LCA"), None, "K", "T_lca"),
    ("ACA temperature", ("max_K", "ACA"), None, "K", "T_aca"),
    ("Cockpit exit temperature", ("max_K", "cockpit_exit"), None, "K", "T_cockpit"),
)
#: Formats of the limits' values by units.
LIMIT_FORMATS = {"K": "{:.1f}", "rpm": "{:,.0f}", "kN": "{:.2f}", "kg": "{:,.1f}", "-": "{:.3f}"}
#: A margin below this fraction of its limit is "tight".
TIGHT_MARGIN = 0.03
#: The thrust shortfall is a smooth max(required - maximum, 0): above the exact value by at
#: most half the case's ``engine.thrust_smoothing`` (25 N by default); above this, kN, the
#: engines cannot fly the path.
SHORTFALL_TOLERANCE_KN = 0.1

#: The exchanger table: (column, units, key of ``summary["hx"][id]``, scale, format).
HX_COLUMNS = (("mass", "kg", "mass_kg", 1.0, "{:.2f}"),
              ("dP cold", "kPa", "dP_cold_Pa", 1e-3, "{:.2f}"),
              ("dP hot", "kPa", "dP_hot_Pa", 1e-3, "{:.2f}"),
              ("s cold", "mm", "s_cold_mm", 1.0, "{:.3f}"),
              ("s hot", "mm", "s_hot_mm", 1.0, "{:.3f}"),
              ("L", "m", "L_m", 1.0, "{:.3f}"),
              ("fan PR max", "-", "fan_pressure_ratio_max", 1.0, "{:.3f}"),
              ("outlet Mach max, cold", "-", "mach_out_max_cold", 1.0, "{:.3f}"),
              ("outlet Mach max, hot", "-", "mach_out_max_hot", 1.0, "{:.3f}"))

#: Summary keys the headline shows (the details show the others).
HEADLINE_KEYS = ("case", "hx_model", "mission_duration_s", "fuel_total_kg", "fuel_engine_kg",
                 "fuel_ipp_kg", "fuel_remaining_kg", "thrust_shortfall_max_N",
                 "hx_mass_total_kg", "hx", "max_K", "limits_K", "ipp_max_speed_rpm",
                 "ipp_speed_limit_rpm", "fan_pressure_ratio_limit", "mach_out_limit",
                 "exergy_destroyed_GJ", "exergy_share_of_total")

#: The page's style (inline: the page is self-contained).
REPORT_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 auto;
 padding:1em 2em 3em;max-width:1200px;color:#222;line-height:1.35}
h1{font-size:1.6em;margin:.4em 0 .1em}h2{border-bottom:2px solid #ddd;padding-bottom:.2em;
 margin-top:1.6em}h3{margin:1.2em 0 .4em}
.sub{color:#555;margin:0 0 .6em}nav a{margin-right:1em}
.cards{display:flex;flex-wrap:wrap;gap:.8em;margin:.6em 0}
.card{border:1px solid #ccc;border-radius:6px;padding:.5em .9em;min-width:9em;background:#fafafa}
.card .v{font-size:1.5em;font-weight:600}.card .l{color:#555;font-size:.85em}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:13px}
td,th{border:1px solid #bbb;padding:3px 7px;text-align:right;vertical-align:top}
th{background:#f0f0f0}td.t,th.t{text-align:left}tr.units th{font-weight:normal;color:#555}
caption{font-weight:600;text-align:left;padding:.2em 0}
.ok{background:#e6f4e6}.tight{background:#fff3cd}.bad{background:#f8d7da}
.info{background:#fff}td.diff{background:#fff3cd;font-weight:600}
.delta{display:block;font-size:11px;font-weight:normal;color:#555}
.note{color:#555;font-size:.85em;max-width:60em}
figure{margin:.6em 0 1.2em}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{color:#444;font-size:.9em;max-width:60em}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(520px,100%),1fr));
 gap:.4em 1.2em}
details{margin:.5em 0}summary{cursor:pointer}
.flow{display:flex;flex-wrap:wrap;gap:0 2em;align-items:flex-start}
.flow .scroll{overflow:visible}
"""


def _e(text):
    return html.escape(str(text))


def nested_get(d, path):
    """``d[path[0]][path[1]]...``, or None where a key is missing or a level is no dict."""
    for key in path:
        if not isinstance(d, dict) or key not in d:
            return None
        d = d[key]
    return d


def format_value(val, fmt="{:.6g}"):
    """A table cell's text: a number by ``fmt``, ``-`` for None, a list joined, else text."""
    if val is None:
        return "-"
    if isinstance(val, bool) or not isinstance(val, (int, float)):
        if isinstance(val, (list, tuple)):
            return ", ".join(str(v) for v in val) or "-"
        return str(val)
    try:
        return fmt.format(val)
    except (ValueError, TypeError):
        return str(val)


def shown_units(key):
    """The units of a summary key as a page writes them (:func:`key_units`,
    :data:`SHOWN_UNITS`)."""
    units = key_units(key)
    return SHOWN_UNITS.get(units, units)


def key_units(key):
    """OpenMDAO units of a summary key from its suffix (:data:`KEY_UNITS`); ``""`` when it
    has none."""
    base = key
    for tail in ("_max", "_min"):
        if base.endswith(tail):
            base = base[:-len(tail)]
    for suffix, units in KEY_UNITS:
        if base.endswith(suffix):
            return units
    return ""


def _table(rows, head, caption=None, cls=None):
    """An HTML table in a horizontally scrolling box: ``rows`` of ``(cells, tr class)``,
    each cell ``(text, td class)`` (text escaped here); ``head`` a list of header rows of
    ``(text, th class, colspan)``."""
    out = [f"<div class='scroll'><table{f' class={cls!r}' if cls else ''}>"]
    if caption:
        out.append(f"<caption>{_e(caption)}</caption>")
    for k, hrow in enumerate(head):
        out.append("<tr class='units'>" if k else "<tr>")
        for text, hcls, span in hrow:
            attrs = (f" class='{hcls}'" if hcls else "") + (f" colspan='{span}'" if span > 1
                                                            else "")
            out.append(f"<th{attrs}>{_e(text)}</th>")
        out.append("</tr>")
    for cells, rcls in rows:
        out.append(f"<tr class='{rcls}'>" if rcls else "<tr>")
        out.extend(f"<td class='{c}'>{t}</td>" if c else f"<td>{t}</td>" for t, c in cells)
        out.append("</tr>")
    out.append("</table></div>")
    return "".join(out)


class LimitRow(NamedTuple):
    """One row of the headline's limits (:func:`limit_rows`).

    Attributes
    ----------
    label : str
    value : float
        The mission maximum (``kind='max'``) or minimum (``'min'``), in ``units``.
    limit : float or None
        The limit (None: the quantity has none; it is shown for information).
    units : str
    kind : {'max', 'min'}
        ``value`` must stay below (``'max'``) or above (``'min'``) ``limit``.
    margin : float or None
        ``limit - value`` (``'max'``) or ``value - limit`` (``'min'``), in ``units``:
        negative when the limit is exceeded.
    margin_percent : float or None
        The margin in percent of the limit (of the reference for a limit of zero).
    status : {'ok', 'tight', 'bad', 'info'}
        ``'tight'``: a margin below :data:`TIGHT_MARGIN` of the limit; ``'info'``: no limit.
    phase : str or None
        Where the extreme occurs: the phase, and ...
    time : float or None
        ... the mission time, s (None when the run's recorder is not available).
    """

    label: str
    value: float
    limit: float | None
    units: str
    kind: str
    margin: float | None
    margin_percent: float | None
    status: str
    phase: str | None
    time: float | None


def _where(run, series, units, column=None, lowest=False):
    if run is None:
        return None, None
    try:
        p = run.peak(series, units, column=column, lowest=lowest)
    except KeyError:
        return None, None
    return p.phase, p.time


def _limit_row(label, value, limit, units, where, kind="max", reference=None):
    if limit is None:
        margin = pct = None
        status = "info"
    else:
        margin = (limit - value) if kind == "max" else (value - limit)
        ref = abs(limit) if limit else reference
        pct = 100.0 * margin / ref if ref else None
        status = ("bad" if margin < 0.0 else
                  "tight" if ref and margin < TIGHT_MARGIN * ref else "ok")
    return LimitRow(label, float(value), limit, units, kind, margin, pct, status, *where)


def limit_rows(summary, run=None):
    """The mission limits of a run, each with its margin and where it was closest.

    Parameters
    ----------
    summary : dict
        A run's ``summary.json``.
    run : RunResults, optional
        The run's results (:func:`t2t_mdao.post.results.load_run`), for the phase and time
        of each extreme; without it they are None.

    Returns
    -------
    list of LimitRow
        The thermal limits of :data:`LIMITS` the summary has, every exchanger's fan
        pressure ratio and gas-side outlet Mach numbers, the thrust shortfall (kN) and the
        fuel remaining (kg), in that order.
    """
    rows = []
    for label, path, lim_path, units, series in LIMITS:
        value = nested_get(summary, path)
        if value is None:
            continue
        limit = nested_get(summary, lim_path) if lim_path else None
        rows.append(_limit_row(label, value, limit, units, _where(run, series, units)))
    fan_limit, mach_limit = summary.get("fan_pressure_ratio_limit"), summary.get("mach_out_limit")
    for i, hx in summary.get("hx", {}).items():
        if hx.get("fan_pressure_ratio_max") is not None:
            rows.append(_limit_row(f"HX {i} cooling-air fan pressure ratio",
                                   hx["fan_pressure_ratio_max"], fan_limit, "-",
                                   _where(run, f"hx{i}_fan_pr", None)))
        for col, side in enumerate(("cold", "hot")):
            mach = hx.get(f"mach_out_max_{side}")
            if mach:  # 0: a liquid side
                rows.append(_limit_row(f"HX {i} {side}-side outlet Mach number", mach,
                                       mach_limit, "-",
                                       _where(run, f"hx{i}_mach_out", None, column=col)))
    if "thrust_shortfall_max_N" in summary:
        value = summary["thrust_shortfall_max_N"] / 1e3
        where = _where(run, "thrust_shortfall", "kN")
        rows.append(LimitRow("Thrust shortfall (required - maximum)", value, 0.0, "kN", "max",
                             -value, None, "bad" if value > SHORTFALL_TOLERANCE_KN else "ok",
                             *where))
    if "fuel_remaining_kg" in summary:
        initial = summary["fuel_remaining_kg"] + summary["fuel_total_kg"]
        rows.append(_limit_row("Fuel remaining (mission minimum)", summary["fuel_remaining_kg"],
                               0.0, "kg", _where(run, "m_fuel", "kg", lowest=True), kind="min",
                               reference=initial))
    return rows


def _where_text(phase, time):
    return "-" if phase is None else f"{phase}, t = {time:,.0f} s"


def _limits_html(rows):
    head = [[("quantity", "t", 1), ("units", "t", 1), ("mission extreme", None, 1),
             ("limit", None, 1), ("margin", None, 1), ("margin, % of limit", None, 1),
             ("where (phase, time)", "t", 1)]]
    body = []
    for r in rows:
        fmt = LIMIT_FORMATS.get(r.units, "{:.4g}")
        sign = "≤" if r.kind == "max" else "≥"
        lim = "-" if r.limit is None else f"{sign} {format_value(r.limit, fmt)}"
        body.append(([(_e(r.label), "t"), (_e(r.units), "t"),
                      (_e(format_value(r.value, fmt)), None),
                      (_e(lim), None), (_e(format_value(r.margin, fmt)), None),
                      (_e(format_value(r.margin_percent, "{:.1f}")), None),
                      (_e(_where_text(r.phase, r.time)), "t")], r.status))
    note = (f"<p class='note'>Green: within the limit; amber: a margin below "
            f"{100 * TIGHT_MARGIN:.0f} % of the limit; red: exceeded. Quantities without a limit "
            f"are shown for information. 'Where' is the node of the mission extreme (the "
            f"first, if several). The thrust shortfall is a smooth max(required - maximum, 0) "
            f"(above the exact value by at most half the case's engine.thrust_smoothing): "
            f"red above {SHORTFALL_TOLERANCE_KN} kN.</p>")
    return _table(body, head, caption="Limits and margins") + note


def _hx_html(summary):
    hx = summary.get("hx", {})
    cols = [c for c in HX_COLUMNS if any(r.get(c[2]) is not None for r in hx.values())]
    head = [[("HX", "t", 1), ("name", "t", 1)] + [(c[0], None, 1) for c in cols]
            + [("outside the correlation data", "t", 1)],
            [("", "t", 1), ("", "t", 1)] + [(c[1], None, 1) for c in cols] + [("", "t", 1)]]
    body = []
    for i, r in hx.items():
        cells = [(_e(i), "t"), (_e(r.get("name", "")), "t")]
        for _, _, key, scale, fmt in cols:
            v = r.get(key)
            cells.append((_e(format_value(None if v is None else v * scale, fmt)), None))
        cells.append((_e(format_value(r.get("outside_correlation_range")) or "-"), "t"))
        body.append((cells, None))
    if "hx_mass_total_kg" in summary and cols and cols[0][2] == "mass_kg":
        body.append(([("all", "t"), ("", "t"), (f"<b>{summary['hx_mass_total_kg']:.2f}</b>", None)]
                     + [("", None)] * (len(cols) - 1) + [("", "t")], None))
    note = ("<p class='note'>dP: the design-point pressure drops; s: fin spacing, L: core "
            "length (the design variables of <code>t2t optimize</code>); the maxima are over "
            "the mission. The last column names what of the design lies outside the "
            "Manglik-Bergles data (fin ratios alpha, design-point Re).</p>")
    return _table(body, head) + note


def _exergy_html(summary, plots):
    x = summary.get("exergy_destroyed_GJ", {})
    share = summary.get("exergy_share_of_total", {})
    body = [([(_e(k), "t"), (_e(format_value(v, "{:.2f}")), None),
              (_e(format_value(None if share.get(k) is None else 100 * share[k], "{:.1f}")), None)],
             None) for k, v in x.items() if k != "total"]
    if "total" in x:
        body.append(([("<b>total</b>", "t"), (f"<b>{x['total']:.2f}</b>", None), ("100", None)],
                     None))
    fuel_in = nested_get(summary, ("exergy_GJ", "fuel_in"))
    if fuel_in is not None:
        body.append(([(_e("fuel exergy in"), "t"), (_e(format_value(fuel_in, "{:.2f}")), None),
                      ("", None)], None))
    table = _table(body, [[("subsystem", "t", 1), ("destroyed", None, 1), ("share", None, 1)],
                          [("", "t", 1), ("GJ", None, 1), ("% of total", None, 1)]],
                   caption="Exergy destroyed over the mission")
    img = ""
    if f"{HEADLINE_PLOT}.png" in plots:
        img = _figure(f"{HEADLINE_PLOT}.png", "Exergy destroyed over the mission by subsystem "
                      "(PS: propulsion, AVS: airframe, APTMS and FTMS: the thermal systems; "
                      "wake/unmodelled: the rest of the Riggins balance) and, for a thermal "
                      "run, by exchanger.")
    return f"<div class='grid'><div>{table}</div><div>{img}</div></div>"


def _figure(png, caption):
    return (f"<figure><img src='{_e(png)}' alt='{_e(Path(png).stem)}'>"
            f"<figcaption>{_e(caption)}</figcaption></figure>")


def _cards(summary):
    cards = [("fuel, total", summary.get("fuel_total_kg"), "kg"),
             ("fuel, engines", summary.get("fuel_engine_kg"), "kg"),
             ("fuel, IPP", summary.get("fuel_ipp_kg"), "kg"),
             ("fuel remaining", summary.get("fuel_remaining_kg"), "kg"),
             ("HX mass", summary.get("hx_mass_total_kg"), "kg"),
             ("exergy destroyed", nested_get(summary, ("exergy_destroyed_GJ", "total")), "GJ")]
    return "<div class='cards'>" + "".join(
        f"<div class='card'><div class='v'>{_e(format_value(v, '{:,.1f}'))} {_e(u)}</div>"
        f"<div class='l'>{_e(label)}</div></div>" for label, v, u in cards if v is not None
    ) + "</div>"


def _plots_html(plots):
    stems = {Path(p).stem: p for p in plots}
    known = {s for _, group in PLOT_GROUPS for s, _ in group} | {HEADLINE_PLOT, CONVERGENCE_PLOT}
    out = []
    for title, group in PLOT_GROUPS:
        figs = [_figure(stems[s], cap) for s, cap in group if s in stems]
        if figs:
            out.append(f"<h3>{_e(title)}</h3><div class='grid'>{''.join(figs)}</div>")
    other = [_figure(p, Path(p).stem.replace("_", " ")) for s, p in stems.items()
             if s not in known]
    if other:
        out.append(f"<h3>Other plots</h3><div class='grid'>{''.join(other)}</div>")
    return "".join(out)


def _details_html(summary):
    """The summary keys the headline does not show: a table of the scalars, one per table
    of the summary (units from the key suffixes, :func:`key_units`), the solver's phases."""
    out = []
    rest = {k: v for k, v in summary.items() if k not in HEADLINE_KEYS}
    scalars = [(k, v) for k, v in rest.items() if not isinstance(v, dict)]
    head = [[("key", "t", 1), ("value", None, 1), ("units", "t", 1)]]

    def rows(items, table_units=""):
        return [([(_e(k), "t"), (_e(format_value(v)), None),
                  (_e(shown_units(k) or table_units), "t")], None) for k, v in items]

    if scalars:
        out.append(_table(rows(scalars), head, caption="Run"))
    for key, val in rest.items():
        if not isinstance(val, dict):
            continue
        units = "fraction" if key in FRACTION_KEYS else shown_units(key)
        items = [(k, v) for k, v in val.items() if not isinstance(v, (dict, list))
                 or (isinstance(v, list) and not any(isinstance(e, dict) for e in v))]
        if items:
            out.append(_table(rows(items, units), head, caption=key))
        for k, v in val.items():
            if isinstance(v, list) and v and all(isinstance(e, dict) for e in v):
                cols = list(dict.fromkeys(c for e in v for c in e))
                body = [([(_e(format_value(e.get(c))), "t" if c == cols[0] else None)
                          for c in cols], None) for e in v]
                sub = _table(body, [[(c, None, 1) for c in cols],
                                    [(shown_units(c), None, 1) for c in cols]])
                out.append(f"<details><summary>{_e(key)}: {_e(k)} ({len(v)})</summary>"
                           f"{sub}</details>")
    return f"<div class='flow'>{''.join(out)}</div>"


#: An optimum closer to a bound than this fraction of the bounds' range is "at the bound".
AT_BOUND = 1e-4


def optimization_section(optimization, start_design=None, convergence_png="convergence.png"):
    """The optimization section of a ``t2t optimize`` report (HTML, an ``<section>``).

    Parameters
    ----------
    optimization : dict
        The content of ``optimization.json`` (the keys it lacks are left out).
    start_design : dict, optional
        The start ``{hx id: {"s_cold_mm", "s_hot_mm", "L_m"}}`` (default:
        ``optimization["start_design"]``).
    convergence_png : str or None
        The convergence plot's file, relative to the page (None: the section has none).

    Returns
    -------
    str
        The result (objective start and optimum, convergence, constraint violation), the
        convergence plot and a table of every exchanger's design variables at
        the start and the optimum, their change and the optima at a bound.
    """
    opt = optimization
    start = start_design if start_design is not None else opt.get("start_design", {})
    design = opt.get("design", {})
    units = opt.get("objective_units", "")
    rows = [("objective", opt.get("objective"), ""),
            ("start", opt.get("initial"), units), ("optimum", opt.get("final"), units),
            ("improvement", None if opt.get("improvement_percent") is None
             else round(opt["improvement_percent"], 3), "%"),
            ("converged", opt.get("success"), ""), ("message", opt.get("message"), ""),
            ("max constraint violation", opt.get("max_constraint_violation"),
             "relative to the bound"),
            ("iterations", opt.get("iterations"), ""),
            ("model evaluations", opt.get("model_evaluations"), ""),
            ("gradient evaluations", opt.get("gradient_evaluations"), ""),
            ("failed evaluations", opt.get("failed_evaluations"), ""),
            ("start design", opt.get("start"), ""), ("driver", opt.get("driver"), ""),
            ("optimizer", opt.get("optimizer"), ""),
            ("wall time", None if opt.get("wall_s") is None else round(opt["wall_s"], 1), "s")]
    status = "ok" if opt.get("success") else "bad" if "success" in opt else None
    body = [([(_e(k), "t"), (_e(format_value(v)), None), (_e(u), "t")],
             status if k == "converged" else None) for k, v, u in rows if v is not None]
    result = _table(body, [[("", "t", 1), ("value", None, 1), ("units", "t", 1)]],
                    caption="Result")
    bounds = opt.get("bounds", {})
    var_bounds = {"s_cold_mm": bounds.get("s_mm"), "s_hot_mm": bounds.get("s_mm"),
                  "L_m": bounds.get("L_m")}
    variables = (("s cold", "mm", "s_cold_mm", "{:.3f}"), ("s hot", "mm", "s_hot_mm", "{:.3f}"),
                 ("L", "m", "L_m", "{:.4f}"))
    head = [[("HX", "t", 1)] + [(f"{n}, {u}", None, 3) for n, u, _, _ in variables],
            [("", "t", 1)] + [(c, None, 1) for _ in variables
                              for c in ("start", "optimum", "change %")]]
    body = []
    for i in sorted(set(start) | set(design)):
        cells = [(_e(i), "t")]
        for _, _, key, fmt in variables:
            a, b = nested_get(start, (i, key)), nested_get(design, (i, key))
            lim = var_bounds[key]
            at = (lim is not None and b is not None and
                  min(abs(b - lim[0]), abs(b - lim[1])) <= AT_BOUND * (lim[1] - lim[0]))
            # rounded first: no "-0.0"
            change = round(100.0 * (b - a) / a, 1) + 0.0 if a and b is not None else None
            cells += [(_e(format_value(a, fmt)), None),
                      (_e(format_value(b, fmt)) + (" †" if at else ""), "tight" if at else None),
                      (_e(format_value(change, "{:+.1f}")), None)]
        body.append((cells, None))
    bound_text = ", ".join(f"{n} in [{lo:.4g}, {hi:.4g}] {u}" for n, u, (lo, hi) in
                           (("s", "mm", bounds.get("s_mm") or (None, None)),
                            ("L", "m", bounds.get("L_m") or (None, None))) if lo is not None)
    changes = _table(body, head, caption="Design changes per exchanger (start → optimum)")
    note = (f"<p class='note'>† at a bound of the design variable (within "
            f"{100 * AT_BOUND:g} % of its range)"
            f"{f'; bounds: {_e(bound_text)}' if bound_text else ''}. The summary, limits and "
            f"plots of this page are the optimum's.</p>")
    plot = "" if convergence_png is None else _figure(
        convergence_png, "Objective and largest constraint violation (relative to its bound) "
        "at every model evaluation of the driver.")
    return (f"<section id='optimization'><h2>Optimization</h2><div class='grid'><div>{result}"
            f"</div><div>{plot}</div></div>{changes}{note}</section>")


def report_html(summary, plots, run=None, optimization=None, files=(), title=None):
    """The text of a run's ``report.html`` (see :func:`write_report_html`)."""
    title = title or f"t2t-mdao run: {summary.get('case', '')}"
    sub = [f"case {summary.get('case')}"]
    if "hx_model" in summary:
        sub.append(f"HX model {summary['hx_model']}")
    if "mission_duration_s" in summary:
        sub.append(f"mission {summary['mission_duration_s']:,.0f} s")
    if run is not None:
        sub.append(f"{len(run.phases)} phases")
    if "nodes" in summary:
        sub.append(f"{summary['nodes']} nodes")
    if "wall_s" in summary:
        sub.append(f"run {summary['wall_s']:.0f} s")
    links = "".join(f"<a href='{_e(f)}'>{_e(f)}</a> " for f in files)
    nav = ("<nav><a href='#headline'>Headline</a>"
           + ("<a href='#optimization'>Optimization</a>" if optimization else "")
           + "<a href='#plots'>Mission plots</a><a href='#details'>Details</a></nav>")
    where = ("" if run is not None else
             "<p class='note'>The run's recorder (cases.sql) was not read: no 'where'.</p>")
    headline = (f"<section id='headline'><h2>Headline</h2>{_cards(summary)}"
                f"{_limits_html(limit_rows(summary, run))}{where}"
                f"<h3>Exergy</h3>{_exergy_html(summary, plots)}"
                f"<h3>Heat exchangers</h3>{_hx_html(summary)}</section>")
    opt = ""
    if optimization:
        png = f"{CONVERGENCE_PLOT}.png"
        opt = optimization_section(optimization, convergence_png=png if png in plots else None)
    body = (f"<h1>{_e(title)}</h1><p class='sub'>{_e(' · '.join(sub))}</p>{nav}"
            f"<p class='sub'>Files: {links}· cases.sql (om.CaseReader, or "
            f"<code>t2t_mdao.load_run</code>)</p>{headline}{opt}"
            f"<section id='plots'><h2>Mission plots</h2>{_plots_html(plots)}</section>"
            f"<section id='details'><h2>Details</h2>{_details_html(summary)}</section>")
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{_e(title)}</title><style>{REPORT_CSS}</style></head>"
            f"<body>{body}</body></html>\n")


def write_report_html(out_dir, summary, plots, title=None, optimization=None):
    """``report.html`` of a run folder: what an engineer opens first.

    The headline (fuel; every limit with its margin and the phase and time of the mission
    extreme; the exergy destroyed by subsystem; the exchangers with units), the optimization
    (a ``t2t optimize`` folder), the mission plots grouped by subsystem with captions, and
    the details (the other summary keys, units from their suffixes). Self-contained: the
    plots are the PNG files next to the page, the style is inline.

    Parameters
    ----------
    out_dir : path-like
        The run folder; its ``cases.sql`` gives the 'where' of the limits (left out when
        the folder has none).
    summary : dict
        The run's summary.
    plots : list of str
        PNG file names in ``out_dir``.
    title : str, optional
    optimization : dict, optional
        The optimization's result (default: the folder's ``optimization.json``, if any).
    """
    from t2t_mdao.post.results import RunResults

    out_dir = Path(out_dir)
    run = RunResults(out_dir, summary) if (out_dir / "cases.sql").is_file() else None
    if optimization is None and (out_dir / "optimization.json").is_file():
        optimization = read_json_object(out_dir / "optimization.json", OPTIMIZATION_WHAT)
    files = [f for f in ("summary.json", "optimization.json", "n2.html")
             if (out_dir / f).is_file()]
    (out_dir / "report.html").write_text(
        report_html(summary, plots, run, optimization, files, title))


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
    # read before anything is written: a malformed file leaves the folder as it was
    opt = read_json_object(opt_path, OPTIMIZATION_WHAT) if opt_path.is_file() else None
    if opt is not None and (run_dir / "driver_cases.sql").is_file():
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
    write_report_html(run_dir, summary, plots, optimization=opt)
    return plots
