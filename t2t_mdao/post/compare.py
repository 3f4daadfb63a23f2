"""Side-by-side tables of several runs (``t2t compare DIR DIR...``).

Reads each folder's ``summary.json`` (and ``optimization.json`` when the folder was written by
``t2t optimize``) and tabulates the mission fuel (engines/IPP), the exergy destroyed by
subsystem and, per exchanger, the design variables, mass and pressure drops.
"""

import html
from pathlib import Path

from t2t_mdao.errors import UserInputError
from t2t_mdao.output import RunFolder, atomic_write_json, read_json_object
from t2t_mdao.post.reports import OPTIMIZATION_WHAT, load_summary

#: Mission rows of the comparison: (label, summary key path, format).
MISSION_ROWS = (
    ("case", ("case",), "{}"),
    ("HX model", ("hx_model",), "{}"),
    ("objective (optimized for)", ("optimization", "objective"), "{}"),
    ("fuel total, kg", ("fuel_total_kg",), "{:.1f}"),
    ("fuel engines, kg", ("fuel_engine_kg",), "{:.1f}"),
    ("fuel IPP, kg", ("fuel_ipp_kg",), "{:.1f}"),
    ("HX mass total, kg", ("hx_mass_total_kg",), "{:.2f}"),
    *((f"exergy destroyed {k}, GJ", ("exergy_destroyed_GJ", k), "{:.2f}")
      for k in ("total", "PS", "AVS", "APTMS", "FTMS", "wake_unmodelled")),
    ("max fuel tank, K", ("max_K", "fuel_tank"), "{:.1f}"),
    ("max LCA, K", ("max_K", "LCA"), "{:.1f}"),
    ("max IPP TIT, K", ("max_K", "IPP_TIT"), "{:.1f}"),
)
#: Per-HX rows: (label, key of summary["hx"][id], format).
HX_ROWS = (("s_cold, mm", "s_cold_mm", "{:.3f}"), ("s_hot, mm", "s_hot_mm", "{:.3f}"),
           ("L, m", "L_m", "{:.3f}"), ("mass, kg", "mass_kg", "{:.2f}"),
           ("dP cold, kPa", "dP_cold_Pa", "{:.2f}"), ("dP hot, kPa", "dP_hot_Pa", "{:.2f}"),
           ("max outlet Mach cold", "mach_out_max_cold", "{:.3f}"),
           ("max outlet Mach hot", "mach_out_max_hot", "{:.3f}"),
           ("max fan pressure ratio", "fan_pressure_ratio_max", "{:.3f}"))


def _get(d, path):
    for key in path:
        if not isinstance(d, dict) or key not in d:
            return None
        d = d[key]
    return d


def load_run(run_dir):
    """A run folder's summary (with its ``optimization`` block when it has one)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UserInputError(f"compare: '{run_dir}' is not a folder; allowed: folders written "
                             f"by `t2t run` or `t2t optimize`")
    summary = load_summary(run_dir)
    opt = run_dir / "optimization.json"
    if opt.is_file():
        summary["optimization"] = read_json_object(opt, OPTIMIZATION_WHAT)
    return summary


def compare_runs(run_dirs, out=None):
    """Compare run folders; returns (and with ``out`` writes) the ``comparison.json`` dict.

    Returns
    -------
    dict
        ``{"runs": [folder names], "mission": {row: [values]}, "hx": {id: {row: [values]}}}``
        (values None where a run lacks the entry).
    """
    if len(run_dirs) < 1:
        raise UserInputError("compare: give at least one run folder")
    folder = RunFolder(out, default="comparison", kind="compare") if out is not None else None
    runs = [load_run(d) for d in run_dirs]
    labels = [Path(d).resolve().name for d in run_dirs]
    table = {"runs": labels, "mission": {}, "hx": {}}
    for label, path, _ in MISSION_ROWS:
        table["mission"][label] = [_get(r, path) for r in runs]
    ids = sorted({i for r in runs for i in r.get("hx", {})})
    for i in ids:
        table["hx"][i] = {}
        for label, key, _ in HX_ROWS:
            vals = [_get(r, ("hx", i, key)) for r in runs]
            if all(v is None for v in vals):
                continue  # a quantity no run has for this exchanger (a liquid's fan)
            if key.startswith("dP"):
                vals = [None if v is None else v / 1e3 for v in vals]
            table["hx"][i][label] = vals
    if folder is not None:
        with folder:
            atomic_write_json(folder.path / "comparison.json", table)
            (folder.path / "comparison.html").write_text(comparison_html(table))
    return table


def _fmt(val, fmt):
    if val is None:
        return "-"
    try:
        return fmt.format(val)
    except (ValueError, TypeError):
        return str(val)


def _rows(table):
    """(section title, [(label, [formatted values])]) of a comparison."""
    fmts = {label: fmt for label, _, fmt in MISSION_ROWS}
    sections = [("Mission", [(k, [_fmt(v, fmts[k]) for v in vals])
                             for k, vals in table["mission"].items()
                             if any(v is not None for v in vals)])]
    hx_fmts = {label: fmt for label, _, fmt in HX_ROWS}
    for i, rows in table["hx"].items():
        sections.append((f"HX {i}", [(k, [_fmt(v, hx_fmts[k]) for v in vals])
                                     for k, vals in rows.items()
                                     if any(v is not None for v in vals)]))
    return sections


def format_comparison(table):
    """The comparison as a plain-text table (what ``t2t compare`` prints)."""
    sections = _rows(table)
    width = max(len(label) for _, rows in sections for label, _ in rows) + 2
    cols = [max(len(r), 10) + 2 for r in table["runs"]]
    for _, rows in sections:
        for _, vals in rows:
            cols = [max(c, len(v) + 2) for c, v in zip(cols, vals)]
    head = " " * width + "".join(r.rjust(c) for r, c in zip(table["runs"], cols))
    lines = [head]
    for title, rows in sections:
        lines.append(title)
        for label, vals in rows:
            cells = "".join(v.rjust(c) for v, c in zip(vals, cols))
            lines.append(f"  {label}".ljust(width) + cells)
    return "\n".join(lines)


def comparison_html(table):
    """``comparison.html``: one table per section."""
    head = "<tr><th></th>" + "".join(f"<th>{html.escape(r)}</th>" for r in table["runs"]) + "</tr>"
    parts = []
    for title, rows in _rows(table):
        body = "".join("<tr><th>" + html.escape(label) + "</th>"
                       + "".join(f"<td>{html.escape(v)}</td>" for v in vals) + "</tr>"
                       for label, vals in rows)
        parts.append(f"<table><caption>{html.escape(title)}</caption>{head}{body}</table>")
    style = ("<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
             "margin:1em 0;font-size:12px}td,th{border:1px solid #999;padding:3px 6px;"
             "text-align:right}caption{font-weight:bold;text-align:left}</style>")
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>t2t-mdao comparison"
            f"</title>{style}</head><body><h1>t2t-mdao comparison</h1>{''.join(parts)}"
            f"</body></html>\n")
