"""Side-by-side tables of several runs (``t2t compare DIR DIR...``).

Reads each folder's ``summary.json`` (and ``optimization.json`` when the folder was written by
``t2t optimize``) and tabulates the mission fuel (engines/IPP), the exergy destroyed by
subsystem and, per exchanger, the design variables, mass and pressure drops.
"""

import html
from pathlib import Path

from t2t_mdao.errors import UserInputError
from t2t_mdao.output import RunFolder, atomic_write_json
from t2t_mdao.post.reports import REPORT_CSS, format_value, nested_get
from t2t_mdao.post.results import load_run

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
    ("max fuel feed, K", ("max_K", "fuel_feed"), "{:.1f}"),
    ("max IPP TIT, K", ("max_K", "IPP_TIT"), "{:.1f}"),
    ("max IPP speed, rpm", ("ipp_max_speed_rpm",), "{:.0f}"),
    ("fuel remaining, kg", ("fuel_remaining_kg",), "{:.1f}"),
)
#: Per-HX rows: (label, key of summary["hx"][id], format).
HX_ROWS = (("s_cold, mm", "s_cold_mm", "{:.3f}"), ("s_hot, mm", "s_hot_mm", "{:.3f}"),
           ("L, m", "L_m", "{:.3f}"), ("mass, kg", "mass_kg", "{:.2f}"),
           ("dP cold, kPa", "dP_cold_Pa", "{:.2f}"), ("dP hot, kPa", "dP_hot_Pa", "{:.2f}"),
           ("max outlet Mach cold", "mach_out_max_cold", "{:.3f}"),
           ("max outlet Mach hot", "mach_out_max_hot", "{:.3f}"),
           ("max fan pressure ratio", "fan_pressure_ratio_max", "{:.3f}"))


def _run_summary(run_dir):
    """A run folder's summary with its ``optimization`` block when it has one
    (:func:`~t2t_mdao.post.results.load_run`: the recorder is not read)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UserInputError(f"compare: '{run_dir}' is not a folder; allowed: folders written "
                             f"by `t2t run` or `t2t optimize`")
    run = load_run(run_dir)
    summary = dict(run.summary)
    if run.optimization is not None:
        summary["optimization"] = run.optimization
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
    runs = [_run_summary(d) for d in run_dirs]
    labels = [Path(d).resolve().name for d in run_dirs]
    table = {"runs": labels, "mission": {}, "hx": {}}
    for label, path, _ in MISSION_ROWS:
        table["mission"][label] = [nested_get(r, path) for r in runs]
    ids = sorted({i for r in runs for i in r.get("hx", {})})
    for i in ids:
        table["hx"][i] = {}
        for label, key, _ in HX_ROWS:
            vals = [nested_get(r, ("hx", i, key)) for r in runs]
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


def _rows(table):
    """(section title, [(label, [formatted values])]) of a comparison."""
    fmts = {label: fmt for label, _, fmt in MISSION_ROWS}
    sections = [("Mission", [(k, [format_value(v, fmts[k]) for v in vals])
                             for k, vals in table["mission"].items()
                             if any(v is not None for v in vals)])]
    hx_fmts = {label: fmt for label, _, fmt in HX_ROWS}
    for i, rows in table["hx"].items():
        sections.append((f"HX {i}", [(k, [format_value(v, hx_fmts[k]) for v in vals])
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


def _split_units(label):
    """``("fuel total", "kg")`` of the row label ``"fuel total, kg"`` (units ``""`` if none)."""
    name, sep, units = label.rpartition(", ")
    return (name, units) if sep else (label, "")


def _number(val):
    return isinstance(val, (int, float)) and not isinstance(val, bool)


def _cells(raw, fmt):
    """The cells of one row: the first run's value, then each other run's with its
    difference from the first (class ``diff`` where the shown values differ)."""
    ref = raw[0]
    shown = [format_value(v, fmt) for v in raw]
    cells = [f"<td>{html.escape(shown[0])}</td>"]
    for v, text in zip(raw[1:], shown[1:]):
        if text == shown[0]:
            cells.append(f"<td>{html.escape(text)}</td>")
            continue
        delta = ""
        if _number(v) and _number(ref):
            d = format_value(v - ref, fmt.replace("{:", "{:+", 1))
            pct = f", {100.0 * (v - ref) / abs(ref):+.2f} %" if ref else ""
            delta = f"<span class='delta'>Δ {html.escape(d)}{pct}</span>"
        cells.append(f"<td class='diff'>{html.escape(text)}{delta}</td>")
    return "".join(cells)


def comparison_html(table):
    """``comparison.html``: the runs side by side, one table per section (the mission, each
    exchanger) with a units column; a value that differs from the first run's is
    highlighted with its difference (absolute and in percent of the first run's)."""
    fmts = {label: fmt for label, _, fmt in MISSION_ROWS}
    fmts.update({label: fmt for label, _, fmt in HX_ROWS})
    sections = [("Mission", table["mission"])] + [(f"HX {i}", rows)
                                                  for i, rows in table["hx"].items()]
    runs = table["runs"]
    head = ("<tr><th class='t'>quantity</th><th class='t'>units</th>"
            + "".join(f"<th>{html.escape(r)}{' (reference)' if k == 0 else ''}</th>"
                      for k, r in enumerate(runs)) + "</tr>")
    parts = []
    for title, rows in sections:
        body = []
        for label, vals in rows.items():
            if all(v is None for v in vals):
                continue
            name, units = _split_units(label)
            body.append(f"<tr><td class='t'>{html.escape(name)}</td>"
                        f"<td class='t'>{html.escape(units)}</td>"
                        f"{_cells(vals, fmts.get(label, '{}'))}</tr>")
        if body:
            parts.append(f"<div class='scroll'><table><caption>{html.escape(title)}</caption>"
                         f"{head}{''.join(body)}</table></div>")
    note = ("<p class='note'>Differences against the first run (the reference) are highlighted, "
            "with the difference (run - reference) in the units of the row and in percent of "
            "the reference. dP: design-point pressure drops; s: fin spacing; L: core "
            "length.</p>")
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>t2t-mdao comparison</title><style>{REPORT_CSS}</style></head><body>"
            f"<h1>t2t-mdao comparison</h1><p class='sub'>{html.escape(', '.join(runs))}</p>"
            f"{note}<div class='flow'>{''.join(parts)}</div></body></html>\n")
